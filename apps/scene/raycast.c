/* raycast.c - the layered ray caster (see raycast.h for the contract). */
#include "raycast.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Opacity is left below this distance from 1 only by float rounding. */
#define SATURATED (1.0 / 16777216.0)

/* ---- transfer function --------------------------------------------------- */

int scene_tf_default(scene_tf *tf, float step, float opacity)
{
    /* Cool-warm ramp: light fluid blue, interface pale, heavy fluid red. */
    static const float ramp[3][3] = {
        {0.23f, 0.30f, 0.75f}, {0.87f, 0.87f, 0.87f}, {0.71f, 0.02f, 0.15f}};
    int i;
    if (!tf || !(step > 0.0f && step <= 16.0f)
        || !(opacity > 0.0f && opacity <= 1.0f))
        return -1;
    tf->step = step;
    for (i = 0; i < SCENE_TF_SIZE; i++) {
        double rho = (double)i / (SCENE_TF_SIZE - 1), u, hat, alpha, w;
        double rgb[3];
        int c, seg;
        u = (rho - 0.04) / 0.92;
        hat = (u <= 0.0 || u >= 1.0) ? 0.0 : 4.0 * u * (1.0 - u);
        /* Opacity of one sample of length `step` from a per-voxel opacity. */
        alpha = hat > 0.0 ? 1.0 - pow(1.0 - opacity * hat, (double)step) : 0.0;
        seg = rho < 0.5 ? 0 : 1;
        w = rho < 0.5 ? rho * 2.0 : rho * 2.0 - 1.0;
        for (c = 0; c < 3; c++) {
            rgb[c] = ramp[seg][c] + w * (ramp[seg + 1][c] - ramp[seg][c]);
            tf->rgba[i][c] = (float)(rgb[c] * alpha);
        }
        tf->rgba[i][3] = (float)alpha;
    }
    return 0;
}

int scene_tf_range_empty(const scene_tf *tf, float lo, float hi)
{
    /* Lookups interpolate between two entries; widen by one for rounding. */
    int i0 = (int)floorf(lo * (SCENE_TF_SIZE - 1)) - 1;
    int i1 = (int)ceilf(hi * (SCENE_TF_SIZE - 1)) + 1, i;
    if (i0 < 0) i0 = 0;
    if (i1 > SCENE_TF_SIZE - 1) i1 = SCENE_TF_SIZE - 1;
    for (i = i0; i <= i1; i++)
        if (tf->rgba[i][3] != 0.0f) return 0;
    return 1;
}

/* ---- domains --------------------------------------------------------------- */

static int make_piece(const scene_volume_params *p, int block, const int lo[3],
                      const int hi[3], int threads, scene_piece *out)
{
    int dim[3], a;
    for (a = 0; a < 3; a++) {
        out->lo[a] = lo[a];
        out->hi[a] = hi[a];
        dim[a] = hi[a] - lo[a] + 1;
    }
    out->block = block;
    return scene_volume_generate_threads(p, lo, dim, threads, &out->brick);
}

int scene_domain_for_rank(const scene_volume_params *p, const scene_decomp *d,
                          int rank, scene_domain *out)
{
    int n, i, *ids;
    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (!p || !d || scene_volume_params_check(p)) return -1;
    for (i = 0; i < 3; i++)
        if (d->vol_dim[i] != p->dim[i]) return -1;
    n = scene_decomp_rank_blocks(d, rank, NULL);
    if (n == 0) return 0;
    ids = (int *)malloc(sizeof(int) * (size_t)n);
    out->pieces = (scene_piece *)calloc((size_t)n, sizeof(scene_piece));
    if (!ids || !out->pieces) { free(ids); free(out->pieces); out->pieces = NULL; return -1; }
    scene_decomp_rank_blocks(d, rank, ids);
    for (i = 0; i < n; i++) {
        int lo[3], hi[3];
        scene_decomp_block_box(d, ids[i], lo, hi);
        out->num_pieces = i + 1;
        if (make_piece(p, ids[i], lo, hi, 1, &out->pieces[i])) {
            free(ids);
            scene_domain_free(out);
            return -1;
        }
    }
    free(ids);
    return 0;
}

int scene_domain_whole(const scene_volume_params *p, scene_domain *out)
{
    return scene_domain_whole_threads(p, 1, out);
}

int scene_domain_whole_threads(const scene_volume_params *p, int threads, scene_domain *out)
{
    int lo[3] = {0, 0, 0}, hi[3], a;
    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (!p || scene_volume_params_check(p)) return -1;
    for (a = 0; a < 3; a++) hi[a] = p->dim[a] - 1;
    out->pieces = (scene_piece *)calloc(1, sizeof(scene_piece));
    if (!out->pieces) return -1;
    out->num_pieces = 1;
    if (make_piece(p, -1, lo, hi, threads, &out->pieces[0])) {
        scene_domain_free(out);
        return -1;
    }
    return 0;
}

void scene_domain_free(scene_domain *dom)
{
    int i;
    if (!dom) return;
    for (i = 0; i < dom->num_pieces; i++) scene_brick_free(&dom->pieces[i].brick);
    free(dom->pieces);
    memset(dom, 0, sizeof(*dom));
}

/* ---- rendering ------------------------------------------------------------- */

typedef struct prepared {
    const scene_brick *brick;
    float lo[3], hi[3];          /* owned box [lo, hi) */
    float alo[3], ahi[3];        /* inside it, every cell that can show */
    int x0, x1, y0, y1;          /* screen rectangle, inclusive */
} prepared;

typedef struct segment {
    long first, last;            /* sample indices, inclusive */
    long mfirst, mlast;          /* those that may have opacity */
    int piece;
} segment;

typedef struct job {
    const scene_camera *cam;
    const scene_tf *tf;
    const prepared *pieces;
    int num_pieces, tid, num_threads, counting;
    scene_layered *out;
    segment *segs;
    int *row_pieces;
    int max_layers;
    long long samples, fragments;
} job;

/* The box of cells that can show: per axis, the cell slabs whose two node
 * planes are not empty under the transfer function.  Samples outside it
 * have opacity exactly 0 and add nothing, so skipping them changes no bit.
 * Returns 0 if no cell can show. */
static int active_box(const scene_brick *b, const scene_tf *tf, const float lo[3],
                      float alo[3], float ahi[3])
{
    float *pmin[3], *pmax[3];
    const int nx = b->dim[0], ny = b->dim[1], nz = b->dim[2];
    int a, i, j, k, any = 1;
    size_t idx = 0;
    for (a = 0; a < 3; a++) {
        pmin[a] = (float *)malloc(sizeof(float) * (size_t)b->dim[a]);
        pmax[a] = (float *)malloc(sizeof(float) * (size_t)b->dim[a]);
    }
    for (a = 0; a < 3; a++) {
        if (!pmin[a] || !pmax[a]) {
            /* No memory: every cell may show (still exact, only slower). */
            for (a = 0; a < 3; a++) {
                free(pmin[a]); free(pmax[a]);
                alo[a] = lo[a];
                ahi[a] = lo[a] + (float)(b->dim[a] - 1);
            }
            return 1;
        }
        for (i = 0; i < b->dim[a]; i++) { pmin[a][i] = 2.0f; pmax[a][i] = -1.0f; }
    }
    for (k = 0; k < nz; k++)
        for (j = 0; j < ny; j++)
            for (i = 0; i < nx; i++) {
                const float v = b->data[idx++];
                if (v < pmin[0][i]) pmin[0][i] = v;
                if (v > pmax[0][i]) pmax[0][i] = v;
                if (v < pmin[1][j]) pmin[1][j] = v;
                if (v > pmax[1][j]) pmax[1][j] = v;
                if (v < pmin[2][k]) pmin[2][k] = v;
                if (v > pmax[2][k]) pmax[2][k] = v;
            }
    for (a = 0; a < 3; a++) {
        int c0 = -1, c1 = -1;
        for (i = 0; i + 1 < b->dim[a]; i++) {
            float l = pmin[a][i] < pmin[a][i + 1] ? pmin[a][i] : pmin[a][i + 1];
            float h = pmax[a][i] > pmax[a][i + 1] ? pmax[a][i] : pmax[a][i + 1];
            if (scene_tf_range_empty(tf, l, h)) continue;
            if (c0 < 0) c0 = i;
            c1 = i;
        }
        if (c0 < 0) any = 0;
        alo[a] = lo[a] + (float)(c0 < 0 ? 0 : c0);
        ahi[a] = lo[a] + (float)(c0 < 0 ? 0 : c1 + 1);
        free(pmin[a]);
        free(pmax[a]);
    }
    return any;
}

static int owns(const prepared *pp, const float o[3], const float d[3], float t)
{
    int a;
    for (a = 0; a < 3; a++) {
        float x = o[a] + t * d[a];
        if (!(x >= pp->lo[a] && x < pp->hi[a])) return 0;
    }
    return 1;
}

/* The sample range of a piece on a ray: the slab test gives the interval,
 * one extra sample each side, then the exact ownership test trims it. */
static int piece_range(const prepared *pp, const float o[3], const float d[3],
                       float step, long *first, long *last)
{
    double tin = 0.0, tout = 1e30;
    long k0, k1;
    int a;
    for (a = 0; a < 3; a++) {
        if (d[a] == 0.0f) {
            if (o[a] < pp->lo[a] || o[a] > pp->hi[a]) return 0;
        } else {
            double t1 = ((double)pp->lo[a] - o[a]) / d[a];
            double t2 = ((double)pp->hi[a] - o[a]) / d[a];
            if (t1 > t2) { double s = t1; t1 = t2; t2 = s; }
            if (t1 > tin) tin = t1;
            if (t2 < tout) tout = t2;
        }
    }
    if (tout < tin) return 0;
    k0 = (long)ceil(tin / step) - 1;
    k1 = (long)floor(tout / step) + 1;
    if (k0 < 0) k0 = 0;
    while (k0 <= k1 && !owns(pp, o, d, (float)k0 * step)) k0++;
    while (k1 >= k0 && !owns(pp, o, d, (float)k1 * step)) k1--;
    if (k0 > k1) return 0;
    /* The float positions are monotone along the ray, so the owned samples
     * are one run; make sure it is the whole run even where a slab bound
     * and a rounded position disagree, so that sample last + 1 is the
     * first one the box no longer holds. */
    while (k0 > 0 && owns(pp, o, d, (float)(k0 - 1) * step)) k0--;
    while (owns(pp, o, d, (float)(k1 + 1) * step)) k1++;
    *first = k0;
    *last = k1;
    return 1;
}

/* Window depth of sample k of the ray: the one computation that gives both
 * a fragment's front (its first sample) and its back (the first sample
 * past its piece), so a back and the next piece's front are the same bits. */
static float sample_depth(const scene_camera *cam, const float o[3], const float d[3],
                          float step, long k)
{
    const float t = (float)k * step;
    double p[3];
    int a;
    for (a = 0; a < 3; a++) p[a] = (double)(o[a] + t * d[a]);
    return (float)scene_camera_depth(cam, p);
}

/* Of first..last, the samples that may lie in the active box: the slab
 * interval widened by one sample each side (the positions are rounded). */
static void march_range(const prepared *pp, const float o[3], const float d[3],
                        float step, long first, long last, long *mfirst, long *mlast)
{
    double tin = 0.0, tout = 1e30;
    long k0, k1;
    int a;
    for (a = 0; a < 3; a++) {
        if (d[a] == 0.0f) {
            if (o[a] < pp->alo[a] || o[a] > pp->ahi[a]) { *mfirst = 1; *mlast = 0; return; }
        } else {
            double t1 = ((double)pp->alo[a] - o[a]) / d[a];
            double t2 = ((double)pp->ahi[a] - o[a]) / d[a];
            if (t1 > t2) { double t = t1; t1 = t2; t2 = t; }
            if (t1 > tin) tin = t1;
            if (t2 < tout) tout = t2;
        }
    }
    if (tout < tin) { *mfirst = 1; *mlast = 0; return; }
    k0 = (long)ceil(tin / step) - 1;
    k1 = (long)floor(tout / step) + 1;
    *mfirst = k0 > first ? k0 : first;
    *mlast = k1 < last ? k1 : last;
}

/* Front to back over samples first..last of one piece; acc is RGBA. */
static long march(const prepared *pp, const scene_tf *tf, const float o[3],
                  const float d[3], float step, long first, long last,
                  double acc[4])
{
    const scene_brick *b = pp->brick;
    const float *v = b->data;
    const size_t sy = (size_t)b->dim[0], sz = (size_t)b->dim[0] * b->dim[1];
    const int mx = b->dim[0] - 2, my = b->dim[1] - 2, mz = b->dim[2] - 2;
    const float scale = (float)(SCENE_TF_SIZE - 1);
    double r = 0.0, g = 0.0, bl = 0.0, al = 0.0;
    long k;
    for (k = first; k <= last; k++) {
        float t = (float)k * step;
        float lx = (o[0] + t * d[0]) - pp->lo[0];
        float ly = (o[1] + t * d[1]) - pp->lo[1];
        float lz = (o[2] + t * d[2]) - pp->lo[2];
        int ix = (int)lx, iy = (int)ly, iz = (int)lz, i;
        float fx, fy, fz, c00, c10, c01, c11, c0, c1, rho, f, w, sa;
        const float *c, *e;
        if (ix > mx) ix = mx;
        if (iy > my) iy = my;
        if (iz > mz) iz = mz;
        if (ix < 0) ix = 0;
        if (iy < 0) iy = 0;
        if (iz < 0) iz = 0;
        fx = lx - (float)ix; fy = ly - (float)iy; fz = lz - (float)iz;
        c = v + (size_t)ix + (size_t)iy * sy + (size_t)iz * sz;
        c00 = c[0] + fx * (c[1] - c[0]);
        c10 = c[sy] + fx * (c[sy + 1] - c[sy]);
        c01 = c[sz] + fx * (c[sz + 1] - c[sz]);
        c11 = c[sz + sy] + fx * (c[sz + sy + 1] - c[sz + sy]);
        c0 = c00 + fy * (c10 - c00);
        c1 = c01 + fy * (c11 - c01);
        rho = c0 + fz * (c1 - c0);
        f = rho * scale;
        if (!(f > 0.0f)) f = 0.0f;
        if (f > scale) f = scale;
        i = (int)f;
        if (i > SCENE_TF_SIZE - 2) i = SCENE_TF_SIZE - 2;
        w = f - (float)i;
        e = tf->rgba[i];
        sa = e[3] + w * (e[7] - e[3]);
        if (sa > 0.0f) {
            double tr = 1.0 - al;
            r += tr * (double)(e[0] + w * (e[4] - e[0]));
            g += tr * (double)(e[1] + w * (e[5] - e[1]));
            bl += tr * (double)(e[2] + w * (e[6] - e[2]));
            al += tr * (double)sa;
            if (1.0 - al < SATURATED) { k++; break; }
        }
    }
    acc[0] = r; acc[1] = g; acc[2] = bl; acc[3] = al;
    return k - first;
}

/* Pieces a ray takes samples from, sorted by first sample. */
static int ray_segments(const job *jb, const int *cand, int ncand, int x,
                        const float o[3], const float d[3], segment *segs)
{
    int n = 0, c;
    for (c = 0; c < ncand; c++) {
        const prepared *pp = &jb->pieces[cand[c]];
        long first, last;
        int j;
        if (x < pp->x0 || x > pp->x1) continue;
        if (!piece_range(pp, o, d, jb->tf->step, &first, &last)) continue;
        for (j = n; j > 0 && segs[j - 1].first > first; j--) segs[j] = segs[j - 1];
        segs[j].first = first;
        segs[j].last = last;
        segs[j].piece = cand[c];
        if (!jb->counting)
            march_range(pp, o, d, jb->tf->step, first, last, &segs[j].mfirst, &segs[j].mlast);
        n++;
    }
    return n;
}

static void *run_job(void *arg)
{
    job *jb = (job *)arg;
    const scene_camera *cam = jb->cam;
    int y;
    for (y = jb->tid; y < cam->height; y += jb->num_threads) {
        int ncand = 0, x, i;
        for (i = 0; i < jb->num_pieces; i++)
            if (y >= jb->pieces[i].y0 && y <= jb->pieces[i].y1) jb->row_pieces[ncand++] = i;
        if (ncand == 0) continue;
        for (x = 0; x < cam->width; x++) {
            float o[3], d[3];
            int n, s, l = 0, L;
            size_t base;
            for (i = 0; i < ncand; i++) {
                const prepared *pp = &jb->pieces[jb->row_pieces[i]];
                if (x >= pp->x0 && x <= pp->x1) break;
            }
            if (i == ncand) continue;
            scene_camera_ray(cam, x, y, o, d);
            n = ray_segments(jb, jb->row_pieces, ncand, x, o, d, jb->segs);
            if (jb->counting) {
                if (n > jb->max_layers) jb->max_layers = n;
                continue;
            }
            L = jb->out->num_layers;
            base = ((size_t)y * cam->width + x) * (size_t)L;
            for (s = 0; s < n && l < L; s++) {
                const segment *sg = &jb->segs[s];
                double acc[4];
                float *col, front, back;
                int a;
                acc[0] = acc[1] = acc[2] = acc[3] = 0.0;
                if (sg->mfirst <= sg->mlast)
                    jb->samples += march(&jb->pieces[sg->piece], jb->tf, o, d,
                                         jb->tf->step, sg->mfirst, sg->mlast, acc);
                if ((float)acc[3] == 0.0f) continue;
                col = jb->out->color + (base + l) * 4;
                for (a = 0; a < 4; a++) col[a] = (float)acc[a];
                front = sample_depth(cam, o, d, jb->tf->step, sg->first);
                /* Exit: the first sample past the piece, wherever the march
                 * stopped (saturation, inactive slabs). */
                back = sample_depth(cam, o, d, jb->tf->step, sg->last + 1);
                if (!(back >= front)) back = front;
                jb->out->depth[base + l] = front;
                jb->out->back[base + l] = back;
                l++;
            }
            jb->fragments += l;
        }
    }
    return NULL;
}

/* Runs one pass on `threads` threads (rows interleaved). */
static void run_pass(job *jobs, int threads)
{
    pthread_t tids[64];
    int started[64], t;
    for (t = 1; t < threads; t++)
        started[t] = pthread_create(&tids[t], NULL, run_job, &jobs[t]) == 0;
    run_job(&jobs[0]);
    for (t = 1; t < threads; t++) {
        if (started[t]) pthread_join(tids[t], NULL);
        else run_job(&jobs[t]);     /* no thread: do its rows here */
    }
}

static void screen_rect(const scene_camera *cam, prepared *pp)
{
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    int corner;
    for (corner = 0; corner < 8; corner++) {
        double p[3], px, py;
        p[0] = (corner & 1) ? pp->hi[0] : pp->lo[0];
        p[1] = (corner & 2) ? pp->hi[1] : pp->lo[1];
        p[2] = (corner & 4) ? pp->hi[2] : pp->lo[2];
        if (!scene_camera_project(cam, p, &px, &py)) {
            pp->x0 = 0; pp->x1 = cam->width - 1;
            pp->y0 = 0; pp->y1 = cam->height - 1;
            return;
        }
        if (px < xmin) xmin = px;
        if (px > xmax) xmax = px;
        if (py < ymin) ymin = py;
        if (py > ymax) ymax = py;
    }
    /* One pixel of margin against rounding; off-screen gives x0 > x1. */
    xmin = floor(xmin) - 1.0; xmax = ceil(xmax) + 1.0;
    ymin = floor(ymin) - 1.0; ymax = ceil(ymax) + 1.0;
    pp->x0 = xmin < 0.0 ? 0 : (xmin > cam->width ? cam->width : (int)xmin);
    pp->x1 = xmax > cam->width - 1 ? cam->width - 1 : (xmax < -1.0 ? -1 : (int)xmax);
    pp->y0 = ymin < 0.0 ? 0 : (ymin > cam->height ? cam->height : (int)ymin);
    pp->y1 = ymax > cam->height - 1 ? cam->height - 1 : (ymax < -1.0 ? -1 : (int)ymax);
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int scene_render_layered(const scene_domain *dom, const scene_camera *cam,
                         const scene_tf *tf, int threads, scene_layered *out,
                         scene_render_stats *stats)
{
    prepared *pieces = NULL;
    job jobs[64];
    int np = 0, i, t, max_layers = 0, empty = 0, rc = -1;
    size_t pixels, slots, s;
    double start = now_seconds();

    if (stats) memset(stats, 0, sizeof(*stats));
    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (!dom || !cam || !tf || cam->width < 1 || cam->height < 1) return -1;
    if (threads <= 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        threads = n > 0 ? (int)n : 1;
    }
    if (threads > 64) threads = 64;
    if (threads > cam->height) threads = cam->height;
    memset(jobs, 0, sizeof(jobs));

    if (dom->num_pieces > 0) {
        pieces = (prepared *)calloc((size_t)dom->num_pieces, sizeof(prepared));
        if (!pieces) return -1;
    }
    for (i = 0; i < dom->num_pieces; i++) {
        const scene_piece *sp = &dom->pieces[i];
        prepared *pp = &pieces[np];
        int a;
        if (!sp->brick.data || scene_tf_range_empty(tf, sp->brick.min, sp->brick.max)) {
            empty++;
            continue;
        }
        pp->brick = &sp->brick;
        for (a = 0; a < 3; a++) {
            pp->lo[a] = (float)sp->lo[a];
            pp->hi[a] = (float)sp->hi[a];
        }
        if (!active_box(&sp->brick, tf, pp->lo, pp->alo, pp->ahi)) {
            empty++;
            continue;
        }
        screen_rect(cam, pp);
        if (pp->x0 <= pp->x1 && pp->y0 <= pp->y1) np++;
    }

    for (t = 0; t < threads; t++) {
        jobs[t].cam = cam;
        jobs[t].tf = tf;
        jobs[t].pieces = pieces;
        jobs[t].num_pieces = np;
        jobs[t].tid = t;
        jobs[t].num_threads = threads;
        jobs[t].counting = 1;
        jobs[t].out = out;
        if (np > 0) {
            jobs[t].segs = (segment *)malloc(sizeof(segment) * (size_t)np);
            jobs[t].row_pieces = (int *)malloc(sizeof(int) * (size_t)np);
            if (!jobs[t].segs || !jobs[t].row_pieces) goto done;
        }
    }
    if (np > 0) run_pass(jobs, threads);
    for (t = 0; t < threads; t++)
        if (jobs[t].max_layers > max_layers) max_layers = jobs[t].max_layers;

    out->width = cam->width;
    out->height = cam->height;
    if (max_layers > 0) {
        pixels = (size_t)cam->width * (size_t)cam->height;
        if (pixels > ((size_t)-1) / 16 / (size_t)max_layers) goto done;
        slots = pixels * (size_t)max_layers;
        out->color = (float *)calloc(slots * 4, sizeof(float));
        /* back shares depth's allocation (raycast.h). */
        out->depth = (float *)malloc(2 * slots * sizeof(float));
        if (!out->color || !out->depth) goto done;
        out->back = out->depth + slots;
        for (s = 0; s < 2 * slots; s++) out->depth[s] = 1.0f;
        out->num_layers = max_layers;
        for (t = 0; t < threads; t++) jobs[t].counting = 0;
        run_pass(jobs, threads);
    }
    rc = 0;
    if (stats) {
        for (t = 0; t < threads; t++) {
            stats->samples += jobs[t].samples;
            stats->fragments += jobs[t].fragments;
        }
        stats->pieces_drawn = np;
        stats->pieces_empty = empty;
    }
done:
    for (t = 0; t < threads; t++) {
        free(jobs[t].segs);
        free(jobs[t].row_pieces);
    }
    free(pieces);
    if (rc) scene_layered_free(out);
    if (stats) stats->seconds = now_seconds() - start;
    return rc;
}

void scene_layered_free(scene_layered *img)
{
    if (!img) return;
    free(img->color);
    free(img->depth);             /* back lives in the same block */
    memset(img, 0, sizeof(*img));
}

int scene_layered_alloc(scene_layered *img, int width, int height, int num_layers,
                        int with_back)
{
    size_t slots, s, nd;
    if (!img) return -1;
    memset(img, 0, sizeof(*img));
    if (width < 1 || height < 1 || num_layers < 0) return -1;
    img->width = width;
    img->height = height;
    if (num_layers == 0) return 0;
    slots = (size_t)width * (size_t)height;
    if (slots > ((size_t)-1) / 16 / (size_t)num_layers) return -1;
    slots *= (size_t)num_layers;
    nd = with_back ? 2 * slots : slots;
    img->color = (float *)calloc(slots * 4, sizeof(float));
    img->depth = (float *)malloc(nd * sizeof(float));
    if (!img->color || !img->depth) {
        scene_layered_free(img);
        return -1;
    }
    for (s = 0; s < nd; s++) img->depth[s] = 1.0f;
    if (with_back) img->back = img->depth + slots;
    img->num_layers = num_layers;
    return 0;
}

int scene_layered_intervals(const scene_layered *img, float *out)
{
    size_t s, slots;
    if (!img || !out || img->num_layers < 0) return -1;
    slots = (size_t)img->width * (size_t)img->height * (size_t)img->num_layers;
    if (slots > 0 && (!img->depth || !img->back)) return -1;
    for (s = 0; s < slots; s++) {
        out[2 * s] = img->depth[s];
        out[2 * s + 1] = img->back[s];
    }
    return 0;
}

void scene_layered_flatten(const scene_layered *img, float *rgba, float *depth)
{
    size_t p, pixels = (size_t)img->width * (size_t)img->height;
    int L = img->num_layers;
    for (p = 0; p < pixels; p++) {
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        float front = 1.0f;
        int l, a;
        for (l = 0; l < L; l++) {
            const float *c = img->color + (p * L + l) * 4;
            double tr = 1.0 - acc[3];
            if (c[3] == 0.0f) break;
            if (l == 0) front = img->depth[p * L];
            for (a = 0; a < 4; a++) acc[a] += tr * (double)c[a];
        }
        for (a = 0; a < 4; a++) rgba[p * 4 + a] = (float)acc[a];
        if (depth) depth[p] = front;
    }
}

int scene_render_flat(const scene_domain *dom, const scene_camera *cam,
                      const scene_tf *tf, int threads, float *rgba,
                      float *depth, scene_render_stats *stats)
{
    scene_layered img;
    size_t p, pixels;
    if (!rgba || !cam) return -1;
    if (scene_render_layered(dom, cam, tf, threads, &img, stats)) return -1;
    pixels = (size_t)cam->width * (size_t)cam->height;
    if (img.num_layers == 0) {
        memset(rgba, 0, pixels * 4 * sizeof(float));
        if (depth) for (p = 0; p < pixels; p++) depth[p] = 1.0f;
    } else {
        scene_layered_flatten(&img, rgba, depth);
    }
    scene_layered_free(&img);
    return 0;
}
