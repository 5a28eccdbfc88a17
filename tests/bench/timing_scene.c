/* timing_scene.c - block grids, padded and byte layered images (with
 * their exit depths), fragment counts, the exact per-pixel composite and a
 * narrowed transfer function for layered_timing. */
#include "timing_scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The diagonal owner is (ix + iy + iz) mod ranks; balanced when every
 * residue occurs equally often. */
static int diagonal_balanced(const int g[3], int ranks)
{
    int *count = calloc((size_t)ranks, sizeof(int));
    int ix, iy, iz, r, ok = 1;
    if (count == NULL) return 0;
    for (iz = 0; iz < g[2]; iz++)
        for (iy = 0; iy < g[1]; iy++)
            for (ix = 0; ix < g[0]; ix++) count[(ix + iy + iz) % ranks]++;
    for (r = 1; r < ranks; r++) ok = ok && count[r] == count[0];
    free(count);
    return ok;
}

int ts_choose_grid(int ranks, int blocks_per_rank, const int vol_dim[3],
                   int grid[3])
{
    long total = (long)ranks*(long)blocks_per_rank;
    double best = 0.0;
    int found = 0, g[3];
    if (ranks < 1 || blocks_per_rank < 1 || total > 1L << 20) return -1;
    for (g[0] = 1; g[0] <= total; g[0]++) {
        if (total % g[0]) continue;
        for (g[1] = 1; g[1] <= total/g[0]; g[1]++) {
            int lo, hi, a;
            double score;
            if ((total/g[0]) % g[1]) continue;
            g[2] = (int)(total/g[0]/g[1]);
            for (a = 0; a < 3 && 2*g[a] <= vol_dim[a] - 1; a++) {}
            if (a < 3 || !diagonal_balanced(g, ranks)) continue;
            lo = hi = g[0];
            for (a = 1; a < 3; a++) {
                if (g[a] < lo) lo = g[a];
                if (g[a] > hi) hi = g[a];
            }
            /* Cubic first; z cuts break ties (a fraction below one step). */
            score = (double)hi/lo + 1e-3*g[2];
            if (!found || score < best) {
                best = score;
                memcpy(grid, g, sizeof(g));
                found = 1;
            }
        }
    }
    return found ? 0 : -1;
}

int ts_pad_layers(const scene_layered *in, int num_layers, scene_layered *out)
{
    size_t pixels = (size_t)in->width*(size_t)in->height, p;
    int L = in->num_layers, with_back = in->back != NULL;
    memset(out, 0, sizeof(*out));
    if (num_layers < L || num_layers < 1) return -1;
    if (scene_layered_alloc(out, in->width, in->height, num_layers, with_back)) return -1;
    for (p = 0; p < pixels && L > 0; p++) {
        size_t to = p*(size_t)num_layers, from = p*(size_t)L;
        memcpy(out->color + to*4, in->color + from*4, sizeof(float)*4*(size_t)L);
        memcpy(out->depth + to, in->depth + from, sizeof(float)*(size_t)L);
        if (with_back) memcpy(out->back + to, in->back + from, sizeof(float)*(size_t)L);
    }
    return 0;
}

static unsigned char to_byte(float v)
{
    long q = lroundf(255.0f*v);
    return (unsigned char)(q < 0 ? 0 : q > 255 ? 255 : q);
}

int ts_layered_to_ubyte(const scene_layered *in, int num_layers,
                        unsigned char **color, float **depth, float **intervals)
{
    size_t pixels = (size_t)in->width*(size_t)in->height, p;
    size_t L = (size_t)in->num_layers, N = (size_t)num_layers;
    unsigned char *c_out;
    float *d_out = NULL, *i_out = NULL;
    *color = NULL;
    if (depth) *depth = NULL;
    if (intervals) *intervals = NULL;
    if (num_layers < in->num_layers) return -1;
    if (intervals && L > 0 && in->back == NULL) return -1;
    if (N == 0) return 0;
    if (pixels > ((size_t)-1)/8/N) return -1;
    c_out = calloc(pixels*N*4, 1);
    if (depth) d_out = malloc(pixels*N*sizeof(float));
    if (intervals) i_out = malloc(pixels*N*2*sizeof(float));
    if (c_out == NULL || (depth && d_out == NULL) || (intervals && i_out == NULL)) {
        free(c_out);
        free(d_out);
        free(i_out);
        return -1;
    }
    for (p = 0; p < pixels; p++) {
        size_t l, kept = 0, slot;
        for (l = 0; l < L; l++) {
            const float *c = in->color + (p*L + l)*4;
            unsigned char *o = c_out + (p*N + kept)*4;
            if (c[3] == 0.0f) break;
            o[3] = to_byte(c[3]);
            if (o[3] == 0) continue;
            o[0] = to_byte(c[0]);
            o[1] = to_byte(c[1]);
            o[2] = to_byte(c[2]);
            slot = p*N + kept;
            if (d_out) d_out[slot] = in->depth[p*L + l];
            if (i_out) {
                i_out[2*slot] = in->depth[p*L + l];
                i_out[2*slot + 1] = in->back[p*L + l];
            }
            kept++;
        }
        for (l = kept; l < N; l++) {
            slot = p*N + l;
            memset(c_out + slot*4, 0, 4);
            if (d_out) d_out[slot] = 1.0f;
            if (i_out) i_out[2*slot] = i_out[2*slot + 1] = 1.0f;
        }
    }
    *color = c_out;
    if (depth) *depth = d_out;
    if (intervals) *intervals = i_out;
    return 0;
}

void ts_exact_composite(const size_t *offset, float *frag, size_t pixels,
                        int ubyte, double *rgba, int *count)
{
    size_t p;
    for (p = 0; p < pixels; p++) {
        float *f = frag + 5*offset[p];
        size_t n = offset[p + 1] - offset[p], i, j;
        double acc[4] = { 0.0, 0.0, 0.0, 0.0 };
        int used = 0, a;
        /* Insertion sort by front: few fragments, and stable. */
        for (i = 1; i < n; i++) {
            float t[5];
            memcpy(t, f + 5*i, sizeof(t));
            for (j = i; j > 0 && f[5*(j - 1) + 4] > t[4]; j--) {
                memcpy(f + 5*j, f + 5*(j - 1), sizeof(t));
            }
            memcpy(f + 5*j, t, sizeof(t));
        }
        for (i = 0; i < n; i++) {
            const float *c = f + 5*i;
            double v[4], keep = 1.0 - acc[3];
            if (ubyte) {
                unsigned char alpha = to_byte(c[3]);
                if (alpha == 0) continue;
                for (a = 0; a < 3; a++) v[a] = to_byte(c[a])/255.0;
                v[3] = alpha/255.0;
            } else {
                for (a = 0; a < 4; a++) v[a] = c[a];
            }
            for (a = 0; a < 4; a++) acc[a] += keep*v[a];
            used++;
        }
        for (a = 0; a < 4; a++) rgba[4*p + (size_t)a] = acc[a];
        count[p] = used;
    }
}

void ts_rgba_to_ubyte(const float *rgba, size_t pixels, unsigned char *out)
{
    size_t i;
    for (i = 0; i < 4*pixels; i++) out[i] = to_byte(rgba[i]);
}

void ts_count_fragments(const scene_layered *img, long long *fragments,
                        long long *pixels)
{
    size_t n = (size_t)img->width*(size_t)img->height, p;
    size_t L = (size_t)img->num_layers;
    long long f = 0, a = 0;
    for (p = 0; p < n && L > 0; p++) {
        size_t l;
        for (l = 0; l < L && img->color[(p*L + l)*4 + 3] != 0.0f; l++) {}
        f += (long long)l;
        a += l > 0;
    }
    *fragments = f;
    *pixels = a;
}

void ts_tf_band(scene_tf *tf, float lo, float hi)
{
    int i, c;
    for (i = 0; i < SCENE_TF_SIZE; i++) {
        float rho = (float)i/(SCENE_TF_SIZE - 1);
        if (rho >= lo && rho <= hi) continue;
        for (c = 0; c < 4; c++) tf->rgba[i][c] = 0.0f;
    }
}
