/* reference.c - reference images, compositing and format conversion in
 * double precision.  Deliberately plain: one pixel at a time, no tricks,
 * nothing shared with the library. */

#include "reference.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ref_image_init(ref_image *img, int width, int height)
{
    size_t n, i;
    img->width = 0;
    img->height = 0;
    img->color = NULL;
    img->depth = NULL;
    if (width < 0 || height < 0) {
        return 0;
    }
    n = (size_t)width * (size_t)height;
    /* +1 so a 0-pixel image still owns valid (unused) memory */
    img->color = (double *)calloc(4 * n + 1, sizeof(double));
    img->depth = (double *)malloc((n + 1) * sizeof(double));
    if (!img->color || !img->depth) {
        ref_image_free(img);
        return 0;
    }
    for (i = 0; i < n; i++) {
        img->depth[i] = 1.0;
    }
    img->width = width;
    img->height = height;
    return 1;
}

void ref_image_free(ref_image *img)
{
    free(img->color);
    free(img->depth);
    img->color = NULL;
    img->depth = NULL;
    img->width = img->height = 0;
}

int ref_image_copy(ref_image *dest, const ref_image *src)
{
    size_t n = (size_t)ref_num_pixels(src);
    if (!ref_image_init(dest, src->width, src->height)) {
        return 0;
    }
    memcpy(dest->color, src->color, 4 * n * sizeof(double));
    memcpy(dest->depth, src->depth, n * sizeof(double));
    return 1;
}

/* ---- compositing ---- */

void ref_over(const double front[4], const double back[4], double out[4])
{
    double t = 1.0 - front[3];
    double r = front[0] + back[0] * t;
    double g = front[1] + back[1] * t;
    double b = front[2] + back[2] * t;
    double a = front[3] + back[3] * t;
    out[0] = r;
    out[1] = g;
    out[2] = b;
    out[3] = a;
}

void ref_z_composite(const ref_image *a, const ref_image *b, ref_image *out)
{
    int p, n = ref_num_pixels(a);
    for (p = 0; p < n; p++) {
        const ref_image *win = b->depth[p] < a->depth[p] ? b : a;
        double c[4], d = win->depth[p];
        memcpy(c, win->color + 4 * p, sizeof(c));
        memcpy(out->color + 4 * p, c, sizeof(c));
        out->depth[p] = d;
    }
}

void ref_blend_composite(const ref_image *front, const ref_image *back,
                         ref_image *out)
{
    int p, n = ref_num_pixels(front);
    for (p = 0; p < n; p++) {
        ref_over(front->color + 4 * p, back->color + 4 * p,
                 out->color + 4 * p);
    }
}

void ref_blend_ordered(const ref_image *images, const int *order, int n,
                       ref_image *out)
{
    int p, k, np = ref_num_pixels(out);
    for (p = 0; p < np; p++) {
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        /* back to front: acc = image over acc */
        for (k = n - 1; k >= 0; k--) {
            ref_over(images[order[k]].color + 4 * p, acc, acc);
        }
        memcpy(out->color + 4 * p, acc, sizeof(acc));
        out->depth[p] = 1.0;
    }
}

void ref_z_ordered(const ref_image *images, const int *order, int n,
                   ref_image *out)
{
    int p, k, np = ref_num_pixels(out);
    for (p = 0; p < np; p++) {
        int best = -1;
        for (k = 0; k < n; k++) {
            const ref_image *img = &images[order[k]];
            if (best < 0 || img->depth[p] < images[best].depth[p]) {
                best = order[k];
            }
        }
        if (best < 0) {
            out->depth[p] = 1.0;
            memset(out->color + 4 * p, 0, 4 * sizeof(double));
        } else {
            out->depth[p] = images[best].depth[p];
            memcpy(out->color + 4 * p, images[best].color + 4 * p,
                   4 * sizeof(double));
        }
    }
}

void ref_correct_background(ref_image *img, const double bg[4])
{
    int p, n = ref_num_pixels(img);
    for (p = 0; p < n; p++) {
        ref_over(img->color + 4 * p, bg, img->color + 4 * p);
    }
}

void ref_fill_empty(ref_image *img, const double bg[4])
{
    int p, n = ref_num_pixels(img);
    for (p = 0; p < n; p++) {
        if (img->depth[p] >= 1.0) {
            memcpy(img->color + 4 * p, bg, 4 * sizeof(double));
            img->depth[p] = 1.0;
        }
    }
}

/* ---- conversion ---- */

size_t ref_color_bytes(IceTEnum cformat)
{
    if (cformat == ICET_IMAGE_COLOR_RGBA_UBYTE) return 4;
    if (cformat == ICET_IMAGE_COLOR_RGBA_FLOAT) return 16;
    if (cformat == ICET_IMAGE_COLOR_RGB_FLOAT) return 12;
    return 0;
}

size_t ref_depth_bytes(IceTEnum dformat)
{
    return dformat == ICET_IMAGE_DEPTH_FLOAT ? 4 : 0;
}

unsigned char ref_to_ubyte(double v)
{
    double s = floor(v * 255.0 + 0.5);
    if (!(s > 0.0)) {   /* also catches NaN */
        return 0;
    }
    if (s > 255.0) {
        return 255;
    }
    return (unsigned char)s;
}

void ref_image_export(const ref_image *img, IceTEnum cformat,
                      IceTEnum dformat, void *color_out,
                      float *depth_out)
{
    int p, c, n = ref_num_pixels(img);
    for (p = 0; p < n && color_out; p++) {
        const double *src = img->color + 4 * p;
        if (cformat == ICET_IMAGE_COLOR_RGBA_UBYTE) {
            unsigned char *dst = (unsigned char *)color_out + 4 * p;
            for (c = 0; c < 4; c++) dst[c] = ref_to_ubyte(src[c]);
        } else if (cformat == ICET_IMAGE_COLOR_RGBA_FLOAT) {
            float f[4];
            for (c = 0; c < 4; c++) f[c] = (float)src[c];
            memcpy((unsigned char *)color_out + 16 * (size_t)p, f, 16);
        } else if (cformat == ICET_IMAGE_COLOR_RGB_FLOAT) {
            float f[3];
            for (c = 0; c < 3; c++) f[c] = (float)src[c];
            memcpy((unsigned char *)color_out + 12 * (size_t)p, f, 12);
        }
    }
    if (depth_out && dformat == ICET_IMAGE_DEPTH_FLOAT) {
        for (p = 0; p < n; p++) {
            depth_out[p] = (float)img->depth[p];
        }
    }
}

void ref_image_import(ref_image *img, IceTEnum cformat,
                      IceTEnum dformat, const void *color,
                      const float *depth)
{
    int p, c, n = ref_num_pixels(img);
    for (p = 0; p < n && color; p++) {
        double *dst = img->color + 4 * p;
        if (cformat == ICET_IMAGE_COLOR_RGBA_UBYTE) {
            const unsigned char *src = (const unsigned char *)color + 4 * p;
            for (c = 0; c < 4; c++) dst[c] = src[c] / 255.0;
        } else if (cformat == ICET_IMAGE_COLOR_RGBA_FLOAT) {
            float f[4];
            memcpy(f, (const unsigned char *)color + 16 * (size_t)p, 16);
            for (c = 0; c < 4; c++) dst[c] = f[c];
        } else if (cformat == ICET_IMAGE_COLOR_RGB_FLOAT) {
            float f[3];
            memcpy(f, (const unsigned char *)color + 12 * (size_t)p, 12);
            for (c = 0; c < 3; c++) dst[c] = f[c];
            dst[3] = 1.0;
        } else {
            for (c = 0; c < 4; c++) dst[c] = 0.0;
        }
    }
    for (p = 0; p < n && depth; p++) {
        img->depth[p] = dformat == ICET_IMAGE_DEPTH_FLOAT
                      ? (double)depth[p] : 1.0;
    }
}

double ref_max_color_diff(const ref_image *a, const ref_image *b)
{
    int i, n = 4 * ref_num_pixels(a);
    double m = 0.0;
    for (i = 0; i < n; i++) {
        double d = fabs(a->color[i] - b->color[i]);
        if (d != d) return INFINITY;
        if (d > m) m = d;
    }
    return m;
}

double ref_max_depth_diff(const ref_image *a, const ref_image *b)
{
    int i, n = ref_num_pixels(a);
    double m = 0.0;
    for (i = 0; i < n; i++) {
        double d = fabs(a->depth[i] - b->depth[i]);
        if (d != d) return INFINITY;
        if (d > m) m = d;
    }
    return m;
}

/* ---- layered pixels ---- */

typedef struct {
    const unsigned char *color;
    double depth;
} ref_frag;

/* nearest first; equal depths by colour bytes */
static int frag_before(const ref_frag *x, const ref_frag *y, size_t bytes)
{
    if (x->depth != y->depth) {
        return x->depth < y->depth;
    }
    return memcmp(x->color, y->color, bytes) < 0;
}

void ref_blend_fragments(IceTEnum cformat, const void *colors,
                         const float *depths, int n, const double bg[4],
                         double out[4])
{
    size_t bytes = ref_color_bytes(cformat);
    ref_frag local[64], *f = local;
    double acc[4];
    int i, j;

    memcpy(acc, bg, sizeof(acc));
    if (n > 64) {
        f = (ref_frag *)malloc((size_t)n * sizeof(ref_frag));
        if (!f) {
            memcpy(out, acc, sizeof(acc));
            return;
        }
    }
    /* insertion sort: plain and stable */
    for (i = 0; i < n; i++) {
        ref_frag x;
        x.color = (const unsigned char *)colors + (size_t)i * bytes;
        x.depth = depths[i];
        for (j = i; j > 0 && frag_before(&x, &f[j - 1], bytes); j--) {
            f[j] = f[j - 1];
        }
        f[j] = x;
    }
    for (i = n - 1; i >= 0; i--) {
        ref_image one;
        double c[4] = { 0.0, 0.0, 0.0, 0.0 };  /* set by the import */
        one.width = one.height = 1;
        one.color = c;
        one.depth = NULL;
        ref_image_import(&one, cformat, ICET_IMAGE_DEPTH_NONE,
                         f[i].color, NULL);
        ref_over(c, acc, acc);
    }
    memcpy(out, acc, sizeof(acc));
    if (f != local) {
        free(f);
    }
}

/* ---- intervals ---- */

int ref_interval_before(IceTEnum cformat, const ref_interval *a,
                        const ref_interval *b)
{
    int c;
    /* float compares: -0 == +0 */
    if (a->front != b->front) {
        return a->front < b->front;
    }
    if (a->back != b->back) {
        return a->back < b->back;
    }
    c = memcmp(a->color, b->color, ref_color_bytes(cformat));
    if (c != 0) {
        return c < 0;
    }
    return signbit(a->front) && !signbit(b->front);
}

void ref_sort_intervals(IceTEnum cformat, ref_interval *f, int n)
{
    int i, j;
    /* insertion sort: plain and stable */
    for (i = 1; i < n; i++) {
        ref_interval x = f[i];
        for (j = i; j > 0 && ref_interval_before(cformat, &x, &f[j - 1]);
             j--) {
            f[j] = f[j - 1];
        }
        f[j] = x;
    }
}

/* A sorted copy in `local` if it fits, else on the heap; NULL if out of
 * memory. */
static ref_interval *sorted_copy(IceTEnum cformat, const ref_interval *f,
                                 int n, ref_interval *local, int room)
{
    ref_interval *s = local;
    if (n > room) {
        s = (ref_interval *)malloc((size_t)n * sizeof(ref_interval));
        if (!s) {
            return NULL;
        }
    }
    if (n > 0) {
        memcpy(s, f, (size_t)n * sizeof(ref_interval));
    }
    ref_sort_intervals(cformat, s, n);
    return s;
}

void ref_blend_intervals(IceTEnum cformat, const ref_interval *f, int n,
                         const double bg[4], double out[4])
{
    ref_interval local[64], *s;
    double acc[4] = { 0.0, 0.0, 0.0, 0.0 };
    double through = 1.0;   /* light that still gets through */
    int i, c;

    s = sorted_copy(cformat, f, n, local, 64);
    if (!s) {
        for (c = 0; c < 4; c++) out[c] = NAN;
        return;
    }
    /* front to back */
    for (i = 0; i < n; i++) {
        ref_image one;
        double col[4] = { 0.0, 0.0, 0.0, 0.0 };
        one.width = one.height = 1;
        one.color = col;
        one.depth = NULL;
        ref_image_import(&one, cformat, ICET_IMAGE_DEPTH_NONE, s[i].color,
                         NULL);
        for (c = 0; c < 4; c++) {
            acc[c] += through * col[c];
        }
        through *= 1.0 - col[3];
    }
    for (c = 0; c < 4; c++) {
        out[c] = acc[c] + through * bg[c];
    }
    if (s != local) {
        free(s);
    }
}

int ref_interval_chains(IceTEnum cformat, const ref_interval *f, int n)
{
    ref_interval local[64], *s;
    int i, chains = 0;
    s = sorted_copy(cformat, f, n, local, 64);
    if (!s) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        /* a new chain unless it starts where the one before ends */
        if (i == 0 || s[i].front != s[i - 1].back) {
            chains++;
        }
    }
    if (s != local) {
        free(s);
    }
    return chains;
}

int ref_intervals_meet_across(IceTEnum cformat, const ref_interval *f,
                              int n)
{
    ref_interval local[64], *s;
    int i, across = 0;
    s = sorted_copy(cformat, f, n, local, 64);
    if (!s) {
        return 0;
    }
    for (i = 1; i < n; i++) {
        if (s[i].front == s[i - 1].back && s[i].rank != s[i - 1].rank) {
            across = 1;
        }
    }
    if (s != local) {
        free(s);
    }
    return across;
}

int ref_intervals_valid(IceTEnum cformat, const ref_interval *f, int n)
{
    ref_interval local[64], *s;
    int i, ok = 1;
    s = sorted_copy(cformat, f, n, local, 64);
    if (!s) {
        return 0;
    }
    for (i = 0; i < n && ok; i++) {
        /* written so that NaN fails */
        if (!(s[i].front >= 0.0f && s[i].front < s[i].back
              && s[i].back <= 1.0f)) {
            ok = 0;
        } else if (i > 0 && !(s[i].front >= s[i - 1].back)) {
            ok = 0;
        }
    }
    if (s != local) {
        free(s);
    }
    return ok;
}

/* Parity union-find over the pixel's ranks: root of x, and in *parity
 * whether x's side differs from its root's. */
static int side_find(int *parent, unsigned char *odd, int x, int *parity)
{
    int p = 0;
    while (parent[x] != x) {
        p ^= odd[x];
        x = parent[x];
    }
    *parity = p;
    return x;
}

int ref_intervals_join_forced(IceTEnum cformat, const ref_interval *f,
                              int n)
{
    ref_interval local[64], *s;
    int lrank[64], lparent[64];
    unsigned char lodd[64];
    int *rank = lrank, *parent = lparent;
    unsigned char *odd = lodd;
    int i, k, distinct = 0, forced = 0;

    s = sorted_copy(cformat, f, n, local, 64);
    if (!s) {
        return 0;
    }
    if (n > 64) {
        rank = (int *)malloc((size_t)n * sizeof(int));
        parent = (int *)malloc((size_t)n * sizeof(int));
        odd = (unsigned char *)malloc((size_t)n);
        if (!rank || !parent || !odd) {
            forced = 0;
            goto done;
        }
    }
    /* vertices: the distinct ranks of the pixel */
    for (i = 0; i < n; i++) {
        for (k = 0; k < distinct && rank[k] != s[i].rank; k++) {
        }
        if (k == distinct) {
            rank[distinct] = s[i].rank;
            parent[distinct] = distinct;
            odd[distinct] = 0;
            distinct++;
        }
    }
    /* an edge for every meeting pair: its two ranks on different sides */
    for (i = 1; i < n && !forced; i++) {
        int a, b, ra, rb, pa, pb;
        if (!(s[i].front == s[i - 1].back)) {
            continue;
        }
        for (a = 0; rank[a] != s[i - 1].rank; a++) {
        }
        for (b = 0; rank[b] != s[i].rank; b++) {
        }
        ra = side_find(parent, odd, a, &pa);
        rb = side_find(parent, odd, b, &pb);
        if (ra == rb) {
            /* same side already (a self-loop is a == b): an odd cycle */
            forced = pa == pb;
        } else {
            parent[rb] = ra;
            odd[rb] = (unsigned char)(pa ^ pb ^ 1);
        }
    }
done:
    if (rank != lrank) free(rank);
    if (parent != lparent) free(parent);
    if (odd != lodd) free(odd);
    if (s != local) {
        free(s);
    }
    return forced;
}
