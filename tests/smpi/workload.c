/* workload.c - see workload.h. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif

#include "workload.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <stdio.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

static uint64_t hash64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double unit(uint64_t seed, int b, int k)
{
    uint64_t h = hash64(seed ^ hash64((uint64_t)b * 8u + (uint64_t)k));
    return (double)(h >> 11) * (1.0 / 9007199254740992.0);
}

/* Most cubic Bx*By*Bz = total with every block >= 2 cells per axis;
 * fewer cuts along z break ties. */
static int choose_grid(long total, int cells, int grid[3])
{
    double best = 0.0;
    int found = 0, g0, g1;
    for (g0 = 1; g0 <= total && 2 * g0 <= cells; g0++) {
        if (total % g0) continue;
        for (g1 = 1; g1 <= total / g0 && 2 * g1 <= cells; g1++) {
            long g2 = total / g0 / g1;
            int lo, hi;
            double score;
            if ((total / g0) % g1 || 2 * g2 > cells) continue;
            lo = g0 < g1 ? g0 : g1;
            if (g2 < lo) lo = (int)g2;
            hi = g0 > g1 ? g0 : g1;
            if (g2 > hi) hi = (int)g2;
            score = (double)hi / lo + 1e-3 * (double)g2;
            if (!found || score < best) {
                best = score;
                grid[0] = g0;
                grid[1] = g1;
                grid[2] = (int)g2;
                found = 1;
            }
        }
    }
    return found ? 0 : -1;
}

int wl_scene_create(const wl_params *p, int ranks, const int *owner, wl_scene *s)
{
    int vol[3];
    memset(s, 0, sizeof(*s));
    if (!p || ranks < 1 || p->blocks_per_rank < 1 || p->vol < 3 || p->width < 1
        || p->height < 1)
        return -1;
    s->p = *p;
    s->ranks = ranks;
    vol[0] = vol[1] = vol[2] = p->vol;
    if (choose_grid((long)ranks * p->blocks_per_rank, p->vol - 1, s->grid)) return -1;
    if (scene_decomp_create(vol, s->grid, ranks,
                            owner ? SCENE_ASSIGN_ROUND_ROBIN : (scene_assign)p->deal,
                            p->seed, &s->decomp))
        return -1;
    if (owner)
        memcpy(s->decomp.owner, owner, sizeof(int) * (size_t)s->decomp.num_blocks);
    if (scene_camera_orbit(&s->cam, vol, p->width, p->height, p->azimuth,
                           p->elevation, p->distance, 1)
        || scene_camera_zoom(&s->cam, p->zoom)) {
        scene_decomp_free(&s->decomp);
        return -1;
    }
    return 0;
}

void wl_scene_free(wl_scene *s)
{
    scene_decomp_free(&s->decomp);
    free(s->rects);
    memset(s, 0, sizeof(*s));
}

void wl_block_rect(const wl_scene *s, int b, int rect[4])
{
    int lo[3], hi[3], c;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    scene_decomp_block_box(&s->decomp, b, lo, hi);
    for (c = 0; c < 8; c++) {
        double pt[3], px, py;
        pt[0] = (c & 1) ? hi[0] : lo[0];
        pt[1] = (c & 2) ? hi[1] : lo[1];
        pt[2] = (c & 4) ? hi[2] : lo[2];
        if (!scene_camera_project(&s->cam, pt, &px, &py)) {
            /* A corner behind the eye: take the whole image. */
            x0 = y0 = -1e300;
            x1 = y1 = 1e300;
            break;
        }
        if (px < x0) x0 = px;
        if (px > x1) x1 = px;
        if (py < y0) y0 = py;
        if (py > y1) y1 = py;
    }
    /* One pixel of margin: the hull of the corners holds every crossing
     * ray's centre, the margin absorbs rounding. */
    x0 = floor(x0) - 1.0;
    y0 = floor(y0) - 1.0;
    x1 = ceil(x1) + 2.0;
    y1 = ceil(y1) + 2.0;
    rect[0] = x0 < 0 ? 0 : (int)x0;
    rect[1] = y0 < 0 ? 0 : (int)y0;
    rect[2] = x1 > s->p.width ? s->p.width : (int)x1;
    rect[3] = y1 > s->p.height ? s->p.height : (int)y1;
    if (rect[2] < rect[0]) rect[2] = rect[0];
    if (rect[3] < rect[1]) rect[3] = rect[1];
}

int wl_block_fragment(const wl_scene *s, int b, int x, int y, float rgba[4],
                      float *depth, float *back)
{
    int lo[3], hi[3], a;
    float of[3], df[3];
    double t0 = 0.0, t1 = 1e300, sigma, alpha, entry[3], exit_pt[3];
    scene_decomp_block_box(&s->decomp, b, lo, hi);
    scene_camera_ray(&s->cam, x, y, of, df);
    for (a = 0; a < 3; a++) {
        double o = of[a], d = df[a], ta, tb;
        if (fabs(d) < 1e-15) {
            if (o < lo[a] || o >= hi[a]) return 0;
            continue;
        }
        ta = (lo[a] - o) / d;
        tb = (hi[a] - o) / d;
        if (ta > tb) { double t = ta; ta = tb; tb = t; }
        if (ta > t0) t0 = ta;
        if (tb < t1) t1 = tb;
    }
    if (!(t1 > t0)) return 0;
    sigma = 0.004 + 0.016 * unit(s->p.seed, b, 0);   /* per voxel */
    alpha = 1.0 - exp(-sigma * (t1 - t0));
    if (!((float)alpha > 0.0f)) return 0;
    for (a = 0; a < 3; a++) {
        rgba[a] = (float)(alpha * (0.2 + 0.8 * unit(s->p.seed, b, 1 + a)));
        entry[a] = (double)of[a] + t0 * (double)df[a];
        exit_pt[a] = (double)of[a] + t1 * (double)df[a];
    }
    rgba[3] = (float)alpha;
    *depth = (float)scene_camera_depth(&s->cam, entry);
    {
        const float leave = (float)scene_camera_depth(&s->cam, exit_pt);
        /* A ray that grazes the block (an edge or a corner) crosses it
         * over no length at float depth resolution: no fragment (a
         * zero-length one is not valid early-blending input, and the
         * layered and classic modes see the same fragments). */
        if (!(leave > *depth)) return 0;
        if (back) *back = leave;
    }
    return 1;
}

double wl_rank_distance(const wl_scene *s, int rank)
{
    double c[3], d2 = 0.0;
    int a;
    scene_decomp_rank_centroid(&s->decomp, rank, c);
    for (a = 0; a < 3; a++) d2 += (c[a] - s->cam.eye[a]) * (c[a] - s->cam.eye[a]);
    return sqrt(d2);
}

/* a before b in the library's merge order: nearer first, then colour bytes. */
static int frag_before(const float *ca, float da, const float *cb, float db)
{
    if (da != db) return da < db;
    return memcmp(ca, cb, 4 * sizeof(float)) < 0;
}

/* Buffers read as zero where nothing was written, costing memory only for
 * the pages written.  This machine's kernel gives anonymous memory a real
 * page even on a read, so an anonymous mapping would cost a rank its whole
 * valid viewport as soon as IceT reads it.  Instead every buffer is a
 * private (copy-on-write) mapping of one file of zeros in /dev/shm that all
 * ranks of the process share: reads of unwritten pages share the file's
 * pages, a written page becomes the rank's own.  The contents are exactly
 * those of zero-initialised full-size buffers. */
static int zero_fd = -1;

/* One name per process: the real process id (smpicc makes getpid() the
 * simulated rank's). */
static void zero_path(char *path, size_t n)
{
    snprintf(path, n, "/dev/shm/scale_bench_zero.%ld", (long)syscall(SYS_getpid));
}
static size_t zero_size = 0;

static void *map_zero(size_t bytes)
{
    void *p;
    if (bytes == 0) return NULL;
    if (zero_fd < 0) {
        char path[64];
        zero_path(path, sizeof(path));
        zero_fd = open(path, O_RDWR | O_CREAT, 0600);
        if (zero_fd < 0) return NULL;
    }
    if (bytes > zero_size) {
        struct stat st;
        if (fstat(zero_fd, &st) == 0 && (size_t)st.st_size >= bytes) zero_size = (size_t)st.st_size;
        else if (ftruncate(zero_fd, (off_t)bytes) == 0) zero_size = bytes;
        else return NULL;
    }
    p = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_NORESERVE, zero_fd, 0);
    return p == MAP_FAILED ? NULL : p;
}

void wl_zero_file_release(void)
{
    char path[64];
    zero_path(path, sizeof(path));
    unlink(path);
}

static void unmap(void *p, size_t bytes)
{
    if (p) munmap(p, bytes);
}

void wl_image_free(wl_image *img)
{
    unmap(img->color, img->color_bytes);
    unmap(img->depth, img->depth_bytes);
    unmap(img->interval, img->interval_bytes);
    unmap(img->flat, img->flat_bytes);
    memset(img, 0, sizeof(*img));
}

int wl_render_rank(const wl_scene *s, int rank, wl_image *img)
{
    int W = s->p.width, H = s->p.height, nb, i, L = 0, x, y;
    int *blocks, (*rects)[4], u[4] = {0, 0, 0, 0};
    unsigned char *cnt;
    size_t pixels = (size_t)W * (size_t)H, uw, uh;

    memset(img, 0, sizeof(*img));
    nb = scene_decomp_rank_blocks(&s->decomp, rank, NULL);
    blocks = (int *)malloc(sizeof(int) * (size_t)(nb + 1));
    rects = (int (*)[4])malloc(sizeof(int[4]) * (size_t)(nb + 1));
    if (!blocks || !rects) { free(blocks); free(rects); return -1; }
    scene_decomp_rank_blocks(&s->decomp, rank, blocks);
    for (i = 0; i < nb; i++) {
        wl_block_rect(s, blocks[i], rects[i]);
        if (rects[i][2] <= rects[i][0] || rects[i][3] <= rects[i][1]) continue;
        if (u[2] <= u[0]) memcpy(u, rects[i], sizeof(u));
        else {
            if (rects[i][0] < u[0]) u[0] = rects[i][0];
            if (rects[i][1] < u[1]) u[1] = rects[i][1];
            if (rects[i][2] > u[2]) u[2] = rects[i][2];
            if (rects[i][3] > u[3]) u[3] = rects[i][3];
        }
    }
    uw = (size_t)(u[2] - u[0]);
    uh = (size_t)(u[3] - u[1]);
    /* Pass 1: fragments per pixel of the union rectangle. */
    cnt = (unsigned char *)calloc(uw * uh + 1, 1);
    if (!cnt) { free(blocks); free(rects); return -1; }
    for (i = 0; i < nb; i++) {
        for (y = rects[i][1]; y < rects[i][3]; y++)
            for (x = rects[i][0]; x < rects[i][2]; x++) {
                float c[4], d;
                if (wl_block_fragment(s, blocks[i], x, y, c, &d, NULL)) {
                    unsigned char *n = &cnt[(size_t)(y - u[1]) * uw + (size_t)(x - u[0])];
                    if (*n < 255) (*n)++;
                    if (*n > L) L = *n;
                }
            }
    }
    img->layers = L;
    img->viewport[0] = u[0];
    img->viewport[1] = u[1];
    img->viewport[2] = (int)uw;
    img->viewport[3] = (int)uh;
    img->flat_bytes = pixels * 4 * sizeof(float);
    img->flat = (float *)map_zero(img->flat_bytes);
    if (L > 0) {
        img->color_bytes = pixels * (size_t)L * 4 * sizeof(float);
        img->depth_bytes = pixels * (size_t)L * sizeof(float);
        img->color = (float *)map_zero(img->color_bytes);
        img->depth = (float *)map_zero(img->depth_bytes);
        img->interval_bytes = 2 * img->depth_bytes;
        img->interval = (float *)map_zero(img->interval_bytes);
    }
    if (!img->flat || (L > 0 && (!img->color || !img->depth || !img->interval))) {
        free(cnt); free(blocks); free(rects);
        wl_image_free(img);
        return -1;
    }
    /* Pass 2: insert each fragment into its pixel's list by depth. */
    memset(cnt, 0, uw * uh + 1);
    for (i = 0; i < nb; i++) {
        for (y = rects[i][1]; y < rects[i][3]; y++)
            for (x = rects[i][0]; x < rects[i][2]; x++) {
                float c[4], d, e;
                size_t p = (size_t)y * (size_t)W + (size_t)x;
                unsigned char *n;
                float *pc, *pd, *pi;
                int k;
                if (!wl_block_fragment(s, blocks[i], x, y, c, &d, &e)) continue;
                n = &cnt[(size_t)(y - u[1]) * uw + (size_t)(x - u[0])];
                pc = img->color + p * (size_t)L * 4;
                pd = img->depth + p * (size_t)L;
                pi = img->interval + p * (size_t)L * 2;
                for (k = *n; k > 0 && frag_before(c, d, pc + 4 * (k - 1), pd[k - 1]); k--) {
                    memcpy(pc + 4 * k, pc + 4 * (k - 1), 4 * sizeof(float));
                    pd[k] = pd[k - 1];
                    pi[2 * k] = pi[2 * (k - 1)];
                    pi[2 * k + 1] = pi[2 * (k - 1) + 1];
                }
                memcpy(pc + 4 * k, c, 4 * sizeof(float));
                pd[k] = d;
                pi[2 * k] = d;
                pi[2 * k + 1] = e;
                (*n)++;
                img->fragments++;
            }
    }
    /* The classic image: each pixel's fragments blended front to back. */
    for (y = u[1]; y < u[3]; y++)
        for (x = u[0]; x < u[2]; x++) {
            int n = cnt[(size_t)(y - u[1]) * uw + (size_t)(x - u[0])], k, a;
            size_t p = (size_t)y * (size_t)W + (size_t)x;
            double acc[4] = {0.0, 0.0, 0.0, 0.0};
            if (n == 0) continue;
            img->active_pixels++;
            for (k = 0; k < n; k++) {
                const float *c = img->color + (p * (size_t)L + (size_t)k) * 4;
                double t = 1.0 - acc[3];
                for (a = 0; a < 4; a++) acc[a] += t * c[a];
            }
            for (a = 0; a < 4; a++) img->flat[p * 4 + (size_t)a] = (float)acc[a];
        }
    free(cnt);
    free(blocks);
    free(rects);
    return 0;
}

/* ---- references ---------------------------------------------------------- */

#define REF_MAX 512

typedef struct ref_frag {
    float c[4];
    float d;
    int owner;
} ref_frag;

static int ensure_rects(wl_scene *s)
{
    int b;
    if (s->rects) return 0;
    s->rects = (int *)malloc(sizeof(int) * 4 * (size_t)s->decomp.num_blocks);
    if (!s->rects) return -1;
    for (b = 0; b < s->decomp.num_blocks; b++) wl_block_rect(s, b, s->rects + 4 * b);
    return 0;
}

/* Every block's fragment at (x, y), sorted in merge order; returns the count. */
static int gather(const wl_scene *cs, int x, int y, ref_frag *f)
{
    wl_scene *s = (wl_scene *)cs;
    int b, n = 0, i;
    if (ensure_rects(s)) return 0;
    for (b = 0; b < s->decomp.num_blocks && n < REF_MAX; b++) {
        const int *r = s->rects + 4 * b;
        ref_frag g;
        if (x < r[0] || x >= r[2] || y < r[1] || y >= r[3]) continue;
        if (!wl_block_fragment(s, b, x, y, g.c, &g.d, NULL)) continue;
        g.owner = s->decomp.owner[b];
        for (i = n; i > 0 && frag_before(g.c, g.d, f[i - 1].c, f[i - 1].d); i--)
            f[i] = f[i - 1];
        f[i] = g;
        n++;
    }
    return n;
}

void wl_reference_layered(const wl_scene *s, int x, int y, const float bg[4],
                          double out[4], int *n)
{
    ref_frag f[REF_MAX];
    int k, a, m = gather(s, x, y, f);
    for (a = 0; a < 4; a++) out[a] = bg[a];
    for (k = m - 1; k >= 0; k--) {
        double t = 1.0 - f[k].c[3];
        for (a = 0; a < 4; a++) out[a] = f[k].c[a] + t * out[a];
    }
    if (n) *n = m;
}

void wl_reference_classic(const wl_scene *s, const int *order, int x, int y,
                          const float bg[4], double out[4])
{
    ref_frag f[REF_MAX];
    int m = gather(s, x, y, f), i, k, a;
    double acc[4] = {0.0, 0.0, 0.0, 0.0};
    for (i = 0; i < s->ranks; i++) {
        double own[4] = {0.0, 0.0, 0.0, 0.0}, t;
        int any = 0;
        for (k = 0; k < m; k++) {
            if (f[k].owner != order[i]) continue;
            t = 1.0 - own[3];
            for (a = 0; a < 4; a++) own[a] += t * f[k].c[a];
            any = 1;
        }
        if (!any) continue;
        t = 1.0 - acc[3];
        for (a = 0; a < 4; a++) acc[a] += t * (double)(float)own[a];
    }
    for (a = 0; a < 4; a++) out[a] = acc[a] + (1.0 - acc[3]) * bg[a];
}
