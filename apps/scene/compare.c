/* compare.c - serial references and error measures. */
#include "compare.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct frag_ref {
    float depth;
    int image, layer;
    const float *rgba;
} frag_ref;

static int frag_less(const frag_ref *a, const frag_ref *b)
{
    if (a->depth != b->depth) return a->depth < b->depth;
    if (a->image != b->image) return a->image < b->image;
    return a->layer < b->layer;
}

int scene_reference_composite(const scene_layered *images, int num_images,
                              int width, int height, const float bg[4],
                              float *out)
{
    static const float clear[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    size_t pixels = (size_t)width * (size_t)height, p;
    int total = 0, i;
    frag_ref *list;
    if (!bg) bg = clear;
    if (width < 1 || height < 1 || !out || (num_images > 0 && !images)) return -1;
    for (i = 0; i < num_images; i++) {
        if (images[i].num_layers == 0) continue;
        if (images[i].width != width || images[i].height != height) return -1;
        total += images[i].num_layers;
    }
    list = (frag_ref *)malloc(sizeof(frag_ref) * (size_t)(total > 0 ? total : 1));
    if (!list) return -1;
    for (p = 0; p < pixels; p++) {
        double acc[4];
        int n = 0, a, k;
        for (i = 0; i < num_images; i++) {
            const scene_layered *img = &images[i];
            int l;
            for (l = 0; l < img->num_layers; l++) {
                size_t s = p * (size_t)img->num_layers + (size_t)l;
                frag_ref f;
                if (img->color[s * 4 + 3] == 0.0f) break;
                f.depth = img->depth[s];
                f.image = i;
                f.layer = l;
                f.rgba = img->color + s * 4;
                for (k = n; k > 0 && frag_less(&f, &list[k - 1]); k--) list[k] = list[k - 1];
                list[k] = f;
                n++;
            }
        }
        for (a = 0; a < 4; a++) acc[a] = bg[a];
        for (k = n - 1; k >= 0; k--) {
            double keep = 1.0 - (double)list[k].rgba[3];
            for (a = 0; a < 4; a++) acc[a] = (double)list[k].rgba[a] + keep * acc[a];
        }
        for (a = 0; a < 4; a++) out[p * 4 + a] = (float)acc[a];
    }
    free(list);
    return 0;
}

void scene_classic_composite(const float *const *images, const int *order,
                             int num_images, size_t pixels, const float bg[4],
                             float *out)
{
    size_t p;
    for (p = 0; p < pixels; p++) {
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        int i, a;
        for (i = 0; i < num_images; i++) {
            const float *c = images[order[i]] + p * 4;
            double tr = 1.0 - acc[3];
            for (a = 0; a < 4; a++) acc[a] += tr * (double)c[a];
        }
        if (bg) {
            double tr = 1.0 - acc[3];
            for (a = 0; a < 4; a++) acc[a] += tr * (double)bg[a];
        }
        for (a = 0; a < 4; a++) out[p * 4 + a] = (float)acc[a];
    }
}

void scene_rank_order(const scene_decomp *d, const scene_camera *cam, int *order)
{
    int n = d->num_ranks, i, j;
    double *key = (double *)malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    for (i = 0; i < n; i++) order[i] = i;
    if (!key) return;    /* identity order is still an order */
    for (i = 0; i < n; i++) {
        double c[3], v[3], s = 0.0;
        int a;
        scene_decomp_rank_centroid(d, i, c);
        for (a = 0; a < 3; a++) v[a] = c[a] - cam->eye[a];
        if (cam->perspective)
            for (a = 0; a < 3; a++) s += v[a] * v[a];
        else
            for (a = 0; a < 3; a++) s += v[a] * cam->forward[a];
        key[i] = s;
    }
    for (i = 1; i < n; i++) {
        int r = order[i];
        for (j = i; j > 0 && key[order[j - 1]] > key[r]; j--) order[j] = order[j - 1];
        order[j] = r;
    }
    free(key);
}

void scene_image_error(const float *a, const float *b, size_t pixels,
                       double *rmse, double *max_abs)
{
    double sum = 0.0, mx = 0.0;
    size_t i;
    for (i = 0; i < pixels * 4; i++) {
        double e = fabs((double)a[i] - (double)b[i]);
        sum += e * e;
        if (e > mx) mx = e;
    }
    if (rmse) *rmse = pixels ? sqrt(sum / (double)(pixels * 4)) : 0.0;
    if (max_abs) *max_abs = mx;
}

void scene_over_background(const float *rgba, size_t pixels, const float bg[4],
                           float *out)
{
    static const float black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    size_t p;
    if (!bg) bg = black;
    for (p = 0; p < pixels; p++) {
        double tr = 1.0 - (double)rgba[p * 4 + 3];
        int a;
        for (a = 0; a < 4; a++)
            out[p * 4 + a] = (float)((double)rgba[p * 4 + a] + tr * (double)bg[a]);
    }
}

void scene_error_heatmap(const float *a, const float *b, size_t pixels,
                         double scale, float *out)
{
    size_t p;
    for (p = 0; p < pixels; p++) {
        double e = 0.0, v;
        int c;
        for (c = 0; c < 4; c++) {
            double d = fabs((double)a[p * 4 + c] - (double)b[p * 4 + c]);
            if (d > e) e = d;
        }
        v = scale > 0.0 ? e / scale : (e > 0.0 ? 1.0 : 0.0);
        if (v > 1.0) v = 1.0;
        /* black -> red -> yellow -> white in thirds */
        out[p * 4 + 0] = (float)(v * 3.0 > 1.0 ? 1.0 : v * 3.0);
        out[p * 4 + 1] = (float)(v * 3.0 - 1.0 < 0.0 ? 0.0 : (v * 3.0 - 1.0 > 1.0 ? 1.0 : v * 3.0 - 1.0));
        out[p * 4 + 2] = (float)(v * 3.0 - 2.0 < 0.0 ? 0.0 : v * 3.0 - 2.0);
        out[p * 4 + 3] = 1.0f;
    }
}
