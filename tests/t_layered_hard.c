/* ranks: 1 2 4 8 */
/* t_layered_hard.c - the hard cases of layered compositing, with the
 * fragments of a pixel spread over the ranks so that every stage merges
 * lists from several ranks: (a) 255 faint fragments in one pixel, (b) an
 * opaque first fragment, (c) runs of equal depths and -0 against +0,
 * (d) depths 0, just below 1 and 1, (e) denormals, (f) layer-count
 * overflow and bad layer counts, (g) NaN and out-of-order depths.  Each
 * scene's comment states its bound.
 *
 * Each scene is a list of fragments (pixel, rank, depth, raw colour).  A
 * rank's buffers hold its fragments of each pixel in the scene's order,
 * then empty slots: the first one has colour behind alpha 0 and a NaN
 * depth, the others look opaque with depth -1; none may be read.
 *
 * What every frame of a scene must give on the display rank:
 *  - colour bits equal to a float model of the documented blend: the
 *    pixel's fragments in the tie order (depth with -0 == +0, then colour
 *    bytes by memcmp, then -0 before +0), cut to the front-most
 *    IceTLayerCount maximum, blended front to back (C = 0, T = 1; per
 *    fragment C += T*c, T *= 1 - a; then C += T*background; no
 *    contraction), UBYTE widened by /255 and rounded once;
 *  - colour within a stated bound of ref_blend_fragments (double):
 *    UBYTE one step (1/255); FLOAT 3*n*2^-24 + n*DENORM_MIN for n
 *    fragments (three roundings a step, each at most 2^-24 of a value
 *    <= 1, none amplified since 1 - a <= 1; plus one denormal step of
 *    slack a fragment);
 *  - depth bits equal to the front-most fragment's (so -0 shows), 1 where
 *    a pixel is empty;
 *  - the same bits for every strategy, dealing of fragments to ranks,
 *    rank order (icetCompositeOrder) and tile layout;
 * and on every rank the documented error code, the null image off the
 * display rank.
 *
 * Each scene runs with SEQUENTIAL and every single-image strategy, once
 * through icetDrawFrame with the layered callback, and with DIRECT,
 * SPLIT, REDUCE and VTREE in multi_tile_frames() (T_LAYERED_HARD_MULTI_TILE
 * 0 leaves those out).  The maximum layer count comes from IceTLayerCount,
 * so a wider ICET_LAYER_COUNT_T moves the overflow cases (and skips them
 * where they would need billions of fragments). */

#include "harness.h"
#include "reference.h"

#include <IceT.h>
#include <IceTDevImage.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The smallest positive float (C11's FLT_TRUE_MIN; the tests are C99). */
#define DENORM_MIN 0x1p-149f

#ifndef T_LAYERED_HARD_MULTI_TILE
#define T_LAYERED_HARD_MULTI_TILE 1
#endif

#if T_LAYERED_HARD_MULTI_TILE
static const IceTEnum multi_strategies[] = {
    ICET_STRATEGY_DIRECT, ICET_STRATEGY_SPLIT, ICET_STRATEGY_REDUCE,
    ICET_STRATEGY_VTREE,
};
#define NUM_MULTI (int)(sizeof(multi_strategies)/sizeof(multi_strategies[0]))
#endif

/* The most fragments a pixel may hold: the largest IceTLayerCount, as
 * the library bounds it (an IceTInt layer count caps wide types). */
static long long layer_max(void)
{
    const int bits = 8*(int)sizeof(IceTLayerCount);
    const int is_signed = !((IceTLayerCount)-1 > 0);
    if (bits - is_signed >= 31) return 0x7FFFFFFFLL;
    return (1LL << (bits - is_signed)) - 1;
}

/* Scenes whose overflow needs more fragments than this are skipped (a
 * 32-bit count cannot be overflowed in a test). */
#define OVERFLOW_TESTABLE_MAX 65535LL

typedef struct {
    int pixel, rank;
    float depth;
    unsigned char color[16];
} hfrag;

typedef struct {
    IceTEnum format;
    int width, height;
    int display;              /* rank of the one-tile layout */
    int extra_layers;         /* empty slots after a rank's fragments */
    float bg[4];
    int num, cap;
    hfrag *frags;
    IceTEnum *want_error;     /* per rank */
    unsigned char *bad;       /* per pixel: result not specified */
    int exact_pixel;          /* this pixel must be exact_color, bitwise */
    unsigned char exact_color[16];
} hscene;

typedef struct {
    unsigned char *color;     /* model bits */
    float *depth;             /* front-most depth, 1 where empty */
    double *exact;            /* reference colour, 4 a pixel */
    int *kept;                /* fragments blended */
} hexpect;

/* The first image of a scene, pixel by pixel, for the identity check. */
typedef struct {
    unsigned char *color;
    float *depth;
    unsigned char *have;
} hfirst;

static int is_ubyte(IceTEnum format)
{
    return format == ICET_IMAGE_COLOR_RGBA_UBYTE;
}

static size_t color_bytes(IceTEnum format)
{
    return is_ubyte(format) ? 4 : 16;
}

static int scene_init(hscene *s, IceTEnum format, int width, int height)
{
    const int n = th_size();
    int r;
    memset(s, 0, sizeof(*s));
    s->format = format;
    s->width = width;
    s->height = height;
    s->exact_pixel = -1;
    s->want_error = malloc(sizeof(IceTEnum)*(size_t)n);
    s->bad = calloc((size_t)(width*height), 1);
    if (s->want_error == NULL || s->bad == NULL) return 0;
    for (r = 0; r < n; r++) s->want_error[r] = ICET_NO_ERROR;
    return 1;
}

static void scene_free(hscene *s)
{
    free(s->frags);
    free(s->want_error);
    free(s->bad);
    memset(s, 0, sizeof(*s));
}

/* Appends a fragment; colour channels in [0, 1] (UBYTE: k/255 exactly). */
static hfrag *put(hscene *s, int pixel, int rank, float depth,
                  double r, double g, double b, double a)
{
    const double v[4] = { r, g, b, a };
    hfrag *f;
    int ch;
    if (s->num == s->cap) {
        int cap = s->cap ? 2*s->cap : 64;
        hfrag *grown = realloc(s->frags, sizeof(hfrag)*(size_t)cap);
        if (grown == NULL) return NULL;
        s->frags = grown;
        s->cap = cap;
    }
    f = &s->frags[s->num++];
    memset(f, 0, sizeof(*f));
    f->pixel = pixel;
    f->rank = rank;
    f->depth = depth;
    for (ch = 0; ch < 4; ch++) {
        if (is_ubyte(s->format)) {
            f->color[ch] = (unsigned char)floor(v[ch]*255.0 + 0.5);
        } else {
            float x = (float)v[ch];
            memcpy(f->color + 4*ch, &x, 4);
        }
    }
    return f;
}

/* Ranks of the i-th of T fragments: round robin, reversed round robin,
 * contiguous blocks (ranks do not interleave), all on the last rank. */
#define NUM_DEALINGS 4
static int deal(int i, int T, int dealing, int n)
{
    switch (dealing) {
      case 0: return i % n;
      case 1: return n - 1 - i % n;
      case 2: return (int)((long long)i*n/T);
      default: return n - 1;
    }
}

/* ---- The expectation ---------------------------------------------------- */

static size_t sort_cb;

/* The documented tie rule (pixel first, to group a scene's pixels). */
static int frag_order(const void *pa, const void *pb)
{
    const hfrag *a = pa, *b = pb;
    int c;
    if (a->pixel != b->pixel) return a->pixel < b->pixel ? -1 : 1;
    if (a->depth != b->depth) return a->depth < b->depth ? -1 : 1;
    c = memcmp(a->color, b->color, sort_cb);
    if (c != 0) return c;
    if (signbit(a->depth) != signbit(b->depth)) {
        return signbit(a->depth) ? -1 : 1;
    }
    return 0;
}

static void model_blend(IceTEnum format, const hfrag *f, int n,
                        const float bg[4], unsigned char *out)
{
    volatile float acc[4];
    int i, ch;
    volatile float through = 1.0f;
    for (ch = 0; ch < 4; ch++) acc[ch] = 0.0f;
    for (i = 0; i < n; i++) {
        float c[4];
        if (is_ubyte(format)) {
            for (ch = 0; ch < 4; ch++) c[ch] = (float)f[i].color[ch]/255.0f;
        } else {
            memcpy(c, f[i].color, 16);
        }
        for (ch = 0; ch < 4; ch++) {
            volatile float t = through*c[ch];
            acc[ch] = acc[ch] + t;
        }
        through = through*(1.0f - c[3]);
    }
    for (ch = 0; ch < 4; ch++) {
        volatile float t = through*bg[ch];
        acc[ch] = acc[ch] + t;
    }
    for (ch = 0; ch < 4; ch++) {
        if (is_ubyte(format)) {
            volatile float scaled = acc[ch]*255.0f;
            const float v = scaled + 0.5f;
            out[ch] = !(v > 0.0f) ? 0 : (v >= 255.0f ? 255
                                                      : (unsigned char)v);
        } else {
            const float v = acc[ch];
            memcpy(out + 4*ch, &v, 4);
        }
    }
}

static void expect_free(hexpect *e)
{
    free(e->color);
    free(e->depth);
    free(e->exact);
    free(e->kept);
    memset(e, 0, sizeof(*e));
}

static int expect_make(const hscene *s, hexpect *e)
{
    const size_t cb = color_bytes(s->format);
    const int pixels = s->width*s->height;
    const long long max = layer_max();
    hfrag *sorted = malloc(sizeof(hfrag)*(size_t)(s->num + 1));
    unsigned char *cols = malloc(cb*(size_t)(s->num + 1));
    float *deps = malloc(sizeof(float)*(size_t)(s->num + 1));
    double bgd[4];
    int p, i = 0, ch;
    e->color = malloc(cb*(size_t)pixels);
    e->depth = malloc(sizeof(float)*(size_t)pixels);
    e->exact = malloc(4*sizeof(double)*(size_t)pixels);
    e->kept = malloc(sizeof(int)*(size_t)pixels);
    if (!sorted || !cols || !deps || !e->color || !e->depth || !e->exact
        || !e->kept) {
        free(sorted); free(cols); free(deps);
        return 0;
    }
    if (s->num > 0) memcpy(sorted, s->frags, sizeof(hfrag)*(size_t)s->num);
    sort_cb = cb;
    qsort(sorted, (size_t)s->num, sizeof(hfrag), frag_order);
    for (ch = 0; ch < 4; ch++) bgd[ch] = s->bg[ch];
    for (p = 0; p < pixels; p++) {
        const int first = i;
        int k, n;
        while (i < s->num && sorted[i].pixel == p) i++;
        n = i - first;
        if (n > max) n = (int)max;          /* the front-most survive */
        for (k = 0; k < n; k++) {
            memcpy(cols + cb*(size_t)k, sorted[first + k].color, cb);
            deps[k] = sorted[first + k].depth;
        }
        e->kept[p] = n;
        e->depth[p] = n > 0 ? sorted[first].depth : 1.0f;
        model_blend(s->format, sorted + first, n, s->bg,
                    e->color + cb*(size_t)p);
        ref_blend_fragments(s->format, cols, deps, n, bgd, e->exact + 4*p);
    }
    free(sorted);
    free(cols);
    free(deps);
    return 1;
}

/* ---- A rank's buffers --------------------------------------------------- */

typedef struct {
    int layers;
    unsigned char *color;
    float *depth;
} hbuffers;

static int buffers_make(const hscene *s, int rank, hbuffers *b)
{
    const size_t cb = color_bytes(s->format);
    const int pixels = s->width*s->height;
    int *fill = calloc((size_t)pixels, sizeof(int));
    int i, p, l, most = 0;
    memset(b, 0, sizeof(*b));
    if (fill == NULL) return 0;
    for (i = 0; i < s->num; i++) {
        if (s->frags[i].rank != rank) continue;
        if (++fill[s->frags[i].pixel] > most) most = fill[s->frags[i].pixel];
    }
    b->layers = most + s->extra_layers;
    /* Empty slots only while the count stays legal. */
    if (b->layers > layer_max()) b->layers = most;
    if (b->layers == 0) {
        free(fill);
        return 1;
    }
    b->color = malloc(cb*(size_t)pixels*(size_t)b->layers);
    b->depth = malloc(sizeof(float)*(size_t)pixels*(size_t)b->layers);
    if (b->color == NULL || b->depth == NULL) {
        free(fill);
        return 0;
    }
    memset(fill, 0, sizeof(int)*(size_t)pixels);
    for (i = 0; i < s->num; i++) {
        const hfrag *f = &s->frags[i];
        size_t at;
        if (f->rank != rank) continue;
        at = (size_t)f->pixel*(size_t)b->layers + (size_t)fill[f->pixel]++;
        memcpy(b->color + cb*at, f->color, cb);
        b->depth[at] = f->depth;
    }
    for (p = 0; p < pixels; p++) {
        for (l = fill[p]; l < b->layers; l++) {
            const size_t at = (size_t)p*(size_t)b->layers + (size_t)l;
            unsigned char *c = b->color + cb*at;
            const int first_empty = l == fill[p];
            if (is_ubyte(s->format)) {
                memset(c, first_empty ? 0x5A : 0xFF, 4);
                if (first_empty) c[3] = 0;
            } else {
                const float v[4] = { 0.5f, 0.5f, 0.5f, 0.0f };
                const float opaque[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
                memcpy(c, first_empty ? v : opaque, 16);
            }
            b->depth[at] = first_empty ? NAN : -1.0f;
        }
    }
    free(fill);
    return 1;
}

static void buffers_free(hbuffers *b)
{
    free(b->color);
    free(b->depth);
    memset(b, 0, sizeof(*b));
}

/* ---- Frames ------------------------------------------------------------- */

/* Rank orders: unordered, identity, reversed, rotated by half. */
#define NUM_ORDERS 4
static void set_order(int k)
{
    const int n = th_size();
    IceTInt *order = malloc(sizeof(IceTInt)*(size_t)n);
    int r;
    if (k == 0 || order == NULL) {
        icetDisable(ICET_ORDERED_COMPOSITE);
        free(order);
        return;
    }
    for (r = 0; r < n; r++) {
        order[r] = k == 1 ? r : (k == 2 ? n - 1 - r : (r + n/2) % n);
    }
    icetCompositeOrder(order);
    icetEnable(ICET_ORDERED_COMPOSITE);
    free(order);
}

/* Layouts: the whole image on s->display; two halves on ranks 0, n-1. */
static int set_layout(const hscene *s, int k, int tile_x[2], int tile_w[2],
                      int display[2])
{
    const int n = th_size();
    icetResetTiles();
    if (k == 0) {
        icetAddTile(0, 0, s->width, s->height, s->display);
        tile_x[0] = 0; tile_w[0] = s->width; display[0] = s->display;
        return 1;
    }
    if (n < 2 || s->width < 2) return 0;
    icetAddTile(0, 0, s->width/2, s->height, 0);
    icetAddTile(s->width/2, 0, s->width - s->width/2, s->height, n - 1);
    tile_x[0] = 0; tile_w[0] = s->width/2; display[0] = 0;
    tile_x[1] = s->width/2; tile_w[1] = s->width - s->width/2;
    display[1] = n - 1;
    return 2;
}

static double float_bound(int n)
{
    return 3.0*n*ldexp(1.0, -24) + n*(double)DENORM_MIN;
}

/* The display rank's tile (columns x0 .. x0+w-1 of the scene). */
static void check_tile(const hscene *s, const hexpect *e, hfirst *first,
                       IceTImage image, int x0, int w, const char *what)
{
    const size_t cb = color_bytes(s->format);
    const unsigned char *got;
    const float *gd;
    int x, y, ch;
    int bad_bits = -1, bad_bound = -1, bad_depth = -1, bad_same = -1;
    int bad_range = -1, depth_at = 0;
    double worst = 0.0;
    if (!TH_CHECK(!icetImageIsNull(image), "%s: no image", what)) return;
    if (!TH_CHECK(icetImageGetWidth(image) == w
                  && icetImageGetHeight(image) == s->height,
                  "%s: image %dx%d", what, (int)icetImageGetWidth(image),
                  (int)icetImageGetHeight(image))) {
        return;
    }
    got = icetImageGetColorConstVoid(image, NULL);
    gd = icetImageGetDepthcf(image);
    if (!TH_CHECK(got != NULL && gd != NULL, "%s: no colour or depth",
                  what)) {
        return;
    }
    for (y = 0; y < s->height; y++) {
        for (x = 0; x < w; x++) {
            const int g = y*s->width + x0 + x, t = y*w + x;
            const unsigned char *c = got + cb*(size_t)t;
            for (ch = 0; ch < 4; ch++) {
                double v, err;
                if (is_ubyte(s->format)) {
                    v = c[ch]/255.0;
                } else {
                    float fv;
                    memcpy(&fv, c + 4*ch, 4);
                    v = fv;
                    if (!isfinite(fv)) bad_range = g;
                    if (s->bad[g] && !(fv >= 0.0f && fv <= 1.0f + 1e-5f)) {
                        bad_range = g;
                    }
                }
                if (s->bad[g]) continue;
                err = fabs(v - e->exact[4*g + ch]);
                if (err > worst) worst = err;
                if (is_ubyte(s->format)
                    ? err > 1.0/255.0 + 1e-12
                    : err > float_bound(e->kept[g])) {
                    bad_bound = g;
                }
            }
            if (s->bad[g]) continue;
            if (memcmp(c, e->color + cb*(size_t)g, cb) != 0) bad_bits = g;
            if (memcmp(&gd[t], &e->depth[g], 4) != 0) {
                bad_depth = g;
                depth_at = t;
            }
            if (g == s->exact_pixel && memcmp(c, s->exact_color, cb) != 0) {
                TH_CHECK(0, "%s: pixel %d is not exactly the opaque front",
                         what, g);
            }
            if (first->have[g]) {
                if (memcmp(c, first->color + cb*(size_t)g, cb) != 0
                    || memcmp(&gd[t], &first->depth[g], 4) != 0) {
                    bad_same = g;
                }
            } else {
                memcpy(first->color + cb*(size_t)g, c, cb);
                first->depth[g] = gd[t];
                first->have[g] = 1;
            }
        }
    }
    TH_CHECK(bad_bound < 0, "%s: pixel %d beyond the bound (worst %g)",
             what, bad_bound, worst);
    TH_CHECK(bad_bits < 0, "%s: pixel %d: bits differ from the model", what,
             bad_bits);
    TH_CHECK(bad_depth < 0, "%s: pixel %d: depth %a, front-most is %a", what,
             bad_depth, (double)gd[depth_at],
             bad_depth >= 0 ? (double)e->depth[bad_depth] : 0.0);
    TH_CHECK(bad_same < 0, "%s: pixel %d differs from the first frame", what,
             bad_same);
    TH_CHECK(bad_range < 0, "%s: pixel %d: colour not finite or out of"
             " [0, 1]", what, bad_range);
}

/* The buffers the layered draw callback hands to icetDrawFrame. */
static const hbuffers *draw_buffers;

static IceTInt draw_layered(const IceTDouble *projection,
                            const IceTDouble *modelview,
                            const IceTInt *readback,
                            const IceTVoid **color, const IceTVoid **depth)
{
    (void)projection; (void)modelview; (void)readback;
    *color = draw_buffers->color;
    *depth = draw_buffers->depth;
    return draw_buffers->layers;
}

/* Layout 2: one tile drawn by icetDrawFrame through the layered callback
 * (the render size is the tile's, so the buffers fit). */
#define LAYOUT_DRAW 2

/* One frame of scene s under the current strategies; every rank checks
 * its error and image. */
static void run_frame(const hscene *s, const hexpect *e, hfirst *first,
                      const hbuffers *b, int order, int layout,
                      const char *strategy)
{
    const int rank = th_rank();
    int tile_x[2], tile_w[2], display[2], tiles, t;
    char what[160];
    IceTImage image;
    IceTEnum err;
    tiles = set_layout(s, layout == LAYOUT_DRAW ? 0 : layout, tile_x, tile_w,
                       display);
    if (tiles == 0) return;
    TH_MODE(BLEND);
    icetSetColorFormat(s->format);
    TH_DEPTH(FLOAT);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    snprintf(what, sizeof(what), "%s, order %d, %d tile%s%s", strategy,
             order, tiles, tiles > 1 ? "s" : "",
             layout == LAYOUT_DRAW ? ", icetDrawFrame" : "");
    set_order(order);
    if (order % 2) icetEnable(ICET_INTERLACE_IMAGES);
    else icetDisable(ICET_INTERLACE_IMAGES);
    if (layout == LAYOUT_DRAW) {
        draw_buffers = b;
        icetLayeredDrawCallback(draw_layered);
        image = icetDrawFrame(NULL, NULL, s->bg);
        icetLayeredDrawCallback(NULL);
    } else {
        /* The fork's name on some frames: the same call. */
        image = (order == 2 ? icetCompositeImageLayered
                            : icetCompositeLayeredImage)
            (b->color, b->depth, b->layers, NULL, NULL, NULL, s->bg);
    }
    err = icetGetError();
    TH_CHECK(err == s->want_error[rank], "%s: error 0x%X, want 0x%X", what,
             (unsigned)err, (unsigned)s->want_error[rank]);
    for (t = 0; t < tiles; t++) {
        if (display[t] == rank) {
            check_tile(s, e, first, image, tile_x[t], tile_w[t], what);
            return;
        }
    }
    TH_CHECK(icetImageIsNull(image), "%s: an image off the display", what);
}

/* ---- Scenes ------------------------------------------------------------- *
 * make(s, dealing, variant) fills s for this rank count; returns 0 when
 * the dealing or variant does not exist (or cannot be expressed). */

typedef int (*scene_maker)(hscene *s, int dealing, int variant);

static const float bg_zero[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
static const float bg_grey[4] = { 0.5f, 0.5f, 0.5f, 1.0f };
static const float bg_colored[4] = { 0.25f, 0.5f, 0.125f, 0.75f };

/* (a) 255 faint fragments in one pixel, dealt to the ranks.  FLOAT: alpha
 * 1e-3.  UBYTE: 1e-3 is not representable (it would round to 0, empty),
 * so the faintest there is, 1/255.  Exact alpha 1 - (1 - a)^255; UBYTE
 * within one step, FLOAT within 3*255*2^-24 (about 4.6e-5). */
static int scene_faint(hscene *s, int dealing, int variant)
{
    const int n = th_size(), T = 255;
    const IceTEnum format = variant == 2 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    int i;
    if (dealing > (variant == 2 ? 2 : 1) || variant > 2) return 0;
    if (!scene_init(s, format, 3, 1)) return 0;
    memcpy(s->bg, variant == 0 ? bg_zero : bg_colored, sizeof(s->bg));
    s->display = variant == 1 ? n - 1 : 0;
    s->extra_layers = 2;
    for (i = 0; i < T; i++) {
        const float depth = (float)i/256.0f;
        if (is_ubyte(format)) {
            put(s, 1, deal(i, T, dealing, n), depth, 1/255.0, 0.0, 1/255.0,
                1/255.0);
        } else {
            put(s, 1, deal(i, T, dealing, n), depth, (double)1e-3f, 0.0,
                (double)5e-4f, (double)1e-3f);
        }
    }
    put(s, 2, n - 1, 0.5f, 0.2, 0.4, 0.0, 0.6);
    return 1;
}

/* (b) A first fragment of alpha exactly 1: the pixel is its colour, bit
 * for bit, whatever lies behind (on other ranks) and the background.  A
 * second pixel has the opaque fragment behind three others. */
static int scene_opaque(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const IceTEnum format = variant == 0 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    hfrag *f;
    int i;
    if (dealing > 1 || variant > 1) return 0;
    if (!scene_init(s, format, 2, 1)) return 0;
    memcpy(s->bg, bg_grey, sizeof(s->bg));
    s->display = n/2;
    s->extra_layers = 2;
    /* The opaque fragment on the last rank, then on the first. */
    f = put(s, 0, dealing == 0 ? n - 1 : 0, 0.125f, 0.2, 0.4, 0.6, 1.0);
    if (f == NULL) return 0;
    s->exact_pixel = 0;
    memcpy(s->exact_color, f->color, sizeof(s->exact_color));
    for (i = 1; i < 9; i++) {
        put(s, 0, deal(i, 9, dealing, n), 0.25f + (float)i/32.0f,
            0.1, 0.2, 0.0, 0.2 + 0.05*i);
    }
    for (i = 0; i < 7; i++) {
        const float depth = 0.1f*(float)(i + 1);
        if (i == 3) put(s, 1, deal(i, 7, dealing, n), depth, 0.8, 0.6, 0.4,
                        1.0);
        else put(s, 1, deal(i, 7, dealing, n), depth, 0.0, 0.2, 0.0, 0.25);
    }
    return 1;
}

/* (c) Runs of equal depths with different colours, across ranks and on
 * one rank (put in reverse tie order, so the encoder must reorder them),
 * and -0 against +0.  Float colour bytes compare little end first, so
 * their memcmp order is not their numeric order. */
static int scene_ties(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const IceTEnum format = variant == 0 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    static const double reds[6] = { 0.3, 0.5, 0.125, 0.2, 0.45, 0.05 };
    int i;
    if (dealing >= NUM_DEALINGS || variant > 1) return 0;
    if (!scene_init(s, format, 5, 1)) return 0;
    memcpy(s->bg, bg_colored, sizeof(s->bg));
    s->display = dealing % 2 ? n - 1 : 0;
    s->extra_layers = 2;
    /* Pixel 0: six colours at depth .5. */
    for (i = 0; i < 6; i++) {
        put(s, 0, deal(i, 6, dealing, n), 0.5f, reds[i], 0.1, 0.0, 0.5);
    }
    /* Pixel 1: identical colours at -0 and +0 and a larger colour at -0:
     * the front-most depth is -0.  Put in reverse tie order. */
    put(s, 1, deal(0, 3, dealing, n), -0.0f, 0.4, 0.0, 0.0, 0.5);
    put(s, 1, deal(1, 3, dealing, n), 0.0f, 0.2, 0.0, 0.0, 0.5);
    put(s, 1, deal(2, 3, dealing, n), -0.0f, 0.2, 0.0, 0.0, 0.5);
    /* Pixel 2: the smaller colour at +0 is front: depth +0. */
    put(s, 2, deal(0, 2, dealing, n), -0.0f, 0.4, 0.0, 0.0, 0.5);
    put(s, 2, deal(1, 2, dealing, n), 0.0f, 0.2, 0.0, 0.0, 0.5);
    /* Pixel 3: runs at .25 and .75, interleaved over the ranks. */
    for (i = 0; i < 8; i++) {
        put(s, 3, deal(i, 8, dealing, n), i < 4 ? 0.25f : 0.75f,
            reds[i % 6], 0.3 - 0.03*i, 0.01*i, 0.6);
    }
    /* Pixel 4: three identical fragments and one at -0 of the same colour. */
    for (i = 0; i < 4; i++) {
        put(s, 4, deal(i, 4, dealing, n), i == 3 ? -0.0f : 0.0f, 0.1, 0.2,
            0.3, 0.4);
    }
    return 1;
}

/* (d) Depths at the ends of [0, 1]: 0, just below 1, and 1 itself (the
 * docs allow [0, 1]; a fragment at 1 is active and blended, and the
 * depth of a pixel whose front-most fragment is at 1 is 1). */
static int scene_extremes(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const IceTEnum format = variant == 0 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    const float below1 = nextafterf(1.0f, 0.0f);
    if (dealing > 1 || variant > 1) return 0;
    if (!scene_init(s, format, 4, 1)) return 0;
    memcpy(s->bg, bg_grey, sizeof(s->bg));
    s->display = n - 1;
    s->extra_layers = 2;
    put(s, 0, deal(0, 2, dealing, n), 0.0f, 0.1, 0.2, 0.3, 0.5);
    put(s, 0, deal(1, 2, dealing, n), below1, 0.4, 0.0, 0.2, 0.6);
    put(s, 1, deal(1, 2, dealing, n), 1.0f, 0.3, 0.3, 0.0, 0.7);
    put(s, 2, deal(0, 4, dealing, n), 0.0f, 0.1, 0.0, 0.0, 0.2);
    put(s, 2, deal(1, 4, dealing, n), 0.5f, 0.0, 0.1, 0.0, 0.2);
    put(s, 2, deal(2, 4, dealing, n), below1, 0.0, 0.0, 0.1, 0.2);
    put(s, 2, deal(3, 4, dealing, n), 1.0f, 0.1, 0.1, 0.1, 0.2);
    put(s, 3, deal(0, 3, dealing, n), below1, 0.2, 0.2, 0.2, 0.4);
    put(s, 3, deal(1, 3, dealing, n), 1.0f, 0.5, 0.0, 0.0, 0.5);
    put(s, 3, deal(2, 3, dealing, n), 1.0f, 0.0, 0.5, 0.0, 0.5);
    return 1;
}

/* (e) Denormal colours, alphas and depths (FLOAT): the result is finite
 * and within 3*n*2^-24 + n*DENORM_MIN of the double reference, and
 * equals the float model bit for bit (no flush to zero). */
static int scene_denormal(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const double tiny = (double)DENORM_MIN, d40 = (double)1e-40f;
    if (dealing > 2 || variant > 0) return 0;
    if (!scene_init(s, ICET_IMAGE_COLOR_RGBA_FLOAT, 4, 1)) return 0;
    memcpy(s->bg, bg_grey, sizeof(s->bg));
    s->display = 0;
    s->extra_layers = 2;
    put(s, 0, deal(0, 4, dealing, n), 0.1f, tiny, d40, 0.0, (double)1e-39f);
    put(s, 0, deal(1, 4, dealing, n), 0.2f, d40, tiny, tiny, d40);
    put(s, 0, deal(2, 4, dealing, n), 0.3f, 0.0, 0.0, tiny, tiny);
    put(s, 0, deal(3, 4, dealing, n), 0.4f, (double)FLT_MIN, d40, 0.0,
        (double)FLT_MIN);
    put(s, 1, deal(0, 2, dealing, n), 0.2f, d40, tiny, 0.0, 0.5);
    put(s, 1, deal(1, 2, dealing, n), 0.6f, 0.25, 0.0, 0.125, 0.5);
    put(s, 2, deal(1, 2, dealing, n), 0.5f, 0.0, 0.0, 0.0, tiny);
    /* Depths 0, -0, denormal, FLT_MIN: ordered 0 == -0 < denormals. */
    put(s, 3, deal(0, 6, dealing, n), 0.0f, 0.3, 0.0, 0.0, 0.3);
    put(s, 3, deal(1, 6, dealing, n), -0.0f, 0.0, 0.3, 0.0, 0.3);
    put(s, 3, deal(2, 6, dealing, n), DENORM_MIN, 0.0, 0.0, 0.3, 0.3);
    put(s, 3, deal(3, 6, dealing, n), 2.0f*DENORM_MIN, 0.1, 0.1, 0.0,
        0.3);
    put(s, 3, deal(4, 6, dealing, n), 1e-40f, 0.0, 0.1, 0.1, 0.3);
    put(s, 3, deal(5, 6, dealing, n), FLT_MIN, 0.1, 0.0, 0.1, 0.3);
    return 1;
}

/* (f) More fragments in one pixel than IceTLayerCount holds, over the
 * ranks (8 ranks x 40 with 8-bit counts): every rank gets
 * ICET_INVALID_VALUE, the frame completes, the pixel keeps its front-most
 * maximum (depths distinct, so "front-most" is unambiguous) within the
 * usual bounds, and the other pixel is untouched.  Variant 2 is one
 * fragment over.  Needs two ranks (a rank alone cannot pass more than the
 * maximum) and a count type narrow enough to overflow in a test. */
static int scene_overflow(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const long long max = layer_max();
    const IceTEnum format = variant == 1 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    int T, i, r;
    /* Wide counts make big pixels: one dealing is enough there. */
    if (dealing > (max > 255 ? 0 : 2) || variant > 2 || n < 2
        || max > OVERFLOW_TESTABLE_MAX) {
        return 0;
    }
    T = (int)max + (variant == 2 ? 1 : 65);
    if ((T + n - 1)/n > max) return 0;
    if (!scene_init(s, format, 2, 1)) return 0;
    memcpy(s->bg, bg_colored, sizeof(s->bg));
    s->display = n - 1;
    s->extra_layers = 1;
    for (i = 0; i < T; i++) {
        /* Distinct exact depths in [0, 1/4]. */
        const float depth = (float)ldexp((double)i, -18);
        if (is_ubyte(format)) {
            put(s, 0, deal(i, T, dealing, n), depth, 1/255.0, 0.0, 2/255.0,
                2/255.0);
        } else {
            put(s, 0, deal(i, T, dealing, n), depth, (double)1e-3f, 0.0,
                (double)2e-3f, (double)2e-3f);
        }
    }
    put(s, 1, 0, 0.25f, 0.2, 0.0, 0.0, 0.5);
    put(s, 1, n - 1, 0.75f, 0.0, 0.2, 0.0, 0.5);
    for (r = 0; r < n; r++) s->want_error[r] = ICET_INVALID_VALUE;
    return 1;
}

/* (f) Counts whose sum over the ranks exceeds the maximum (so merging
 * checks every pixel) while no pixel does: pixel 0 holds exactly the
 * maximum, pixel 1 one less.  No error anywhere. */
static int scene_fits(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const long long max = layer_max();
    int i;
    if (dealing > (max > 255 ? 0 : 2) || variant > 0
        || max > OVERFLOW_TESTABLE_MAX) {
        return 0;
    }
    if (!scene_init(s, ICET_IMAGE_COLOR_RGBA_UBYTE, 2, 1)) return 0;
    memcpy(s->bg, bg_zero, sizeof(s->bg));
    s->display = 0;
    /* A rank alone may not pass more than the maximum. */
    s->extra_layers = n > 1 ? 1 : 0;
    for (i = 0; i < (int)max; i++) {
        put(s, 0, deal(i, (int)max, dealing, n), (float)ldexp((double)i, -18),
            0.0, 1/255.0, 1/255.0, 2/255.0);
    }
    for (i = 0; i < (int)max - 1; i++) {
        put(s, 1, deal(i, (int)max - 1, (dealing + 1) % 3, n),
            (float)ldexp((double)i, -18), 1/255.0, 0.0, 0.0, 1/255.0);
    }
    return 1;
}

/* (g) Bad depths in active fragments, each kind on its own rank (rank
 * k % n holds kind k at pixel k): NaN first, NaN later, out of order,
 * above 1, below 0, +Inf.  Those ranks see ICET_INVALID_VALUE, the others
 * nothing (their NaN behind the first empty slot is never read); the
 * frame completes; the pixels without bad fragments are exact, the
 * others are finite and within [0, 1]. */
static int scene_bad_depths(hscene *s, int dealing, int variant)
{
    const int n = th_size();
    const IceTEnum format = variant == 0 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    int k, i;
    if (dealing > 0 || variant > 1) return 0;
    if (!scene_init(s, format, 8, 1)) return 0;
    memcpy(s->bg, bg_grey, sizeof(s->bg));
    s->display = n - 1;
    s->extra_layers = 2;
    for (k = 0; k < 6; k++) {
        const int r = k % n;
        static const float first[6] = { 0, 0.2f, 0.6f, 0.4f, 0, 0.3f };
        const float later[6] = { 0, NAN, 0.3f, 1.5f, 0, INFINITY };
        /* A good fragment in front, from the next rank. */
        put(s, k, (k + 1) % n, 0.05f, 0.1, 0.0, 0.0, 0.25);
        if (k == 0) {
            put(s, k, r, NAN, 0.2, 0.2, 0.0, 0.5);
        } else if (k == 4) {
            put(s, k, r, -0.25f, 0.2, 0.2, 0.0, 0.5);
        } else {
            put(s, k, r, first[k], 0.2, 0.0, 0.2, 0.5);
            put(s, k, r, later[k], 0.0, 0.2, 0.2, 0.5);
        }
        s->bad[k] = 1;
        s->want_error[r] = ICET_INVALID_VALUE;
    }
    for (i = 0; i < 2*n; i++) {
        put(s, 6 + i % 2, i % n, (float)i/(float)(2*n), 0.1, 0.1, 0.1, 0.3);
    }
    return 1;
}

typedef struct {
    const char *name;
    scene_maker make;
} scene_kind;

static const scene_kind kinds[] = {
    { "faint 255", scene_faint },
    { "opaque first", scene_opaque },
    { "equal depths", scene_ties },
    { "depths 0 and 1", scene_extremes },
    { "denormals", scene_denormal },
    { "count overflow", scene_overflow },
    { "counts fit", scene_fits },
    { "bad depths", scene_bad_depths },
};
#define NUM_KINDS (int)(sizeof(kinds)/sizeof(kinds[0]))

static const char *format_name(IceTEnum format)
{
    return is_ubyte(format) ? "ubyte" : "float";
}

/* Every frame of one scene (all dealings) under the strategies of
 * frames_of; the first frame's bits are the ones all others must match. */
typedef void (*frames_fn)(const hscene *s, const hexpect *e, hfirst *first,
                          const hbuffers *b, const char *title,
                          int all_orders, int spin);

/* The frame shape for strategy k of a scene: one tile or two (ranks
 * alone have no second display), unordered or reversed, turned by spin
 * (the dealing) so each strategy meets each shape over the dealings. */
static void pick_shape(int k, int spin, int *order, int *layout)
{
    const int pick = k + spin;
    *layout = th_size() > 1 ? pick % 2 : 0;
    *order = (pick/2) % 2 ? 2 : 0;
}

static void sequential_frames(const hscene *s, const hexpect *e,
                              hfirst *first, const hbuffers *b,
                              const char *title, int all_orders, int spin)
{
    int si, o, order, layout;
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    for (si = 0; si < TH_NUM_SI; si++) {
        const char *name;
        icetSingleImageStrategy(th_si_strategies[si]);
        name = icetGetSingleImageStrategyName();
        th_config("layered hard: %s, sequential/%s", title, name);
        if (all_orders) {
            /* Three of the rank orders, turning with the strategy: two
             * on one tile, one on two tiles. */
            for (o = 0; o < 3; o++) {
                run_frame(s, e, first, b, (si + o) % NUM_ORDERS, o == 1,
                          name);
            }
        } else {
            pick_shape(si, spin, &order, &layout);
            run_frame(s, e, first, b, order, layout, name);
        }
        /* The layered draw callback, with the default strategy. */
        if (si == 0) run_frame(s, e, first, b, 0, LAYOUT_DRAW, name);
        th_config_end();
    }
}

#if T_LAYERED_HARD_MULTI_TILE
/* DIRECT, SPLIT, REDUCE and VTREE on the same scenes and expectations. */
static void multi_tile_frames(const hscene *s, const hexpect *e,
                              hfirst *first, const hbuffers *b,
                              const char *title, int all_orders, int spin)
{
    int m, order, layout;
    TH_SINGLE_IMAGE(AUTOMATIC);
    for (m = 0; m < NUM_MULTI; m++) {
        icetStrategy(multi_strategies[m]);
        th_config("layered hard: %s, %s", title, icetGetStrategyName());
        pick_shape(m, spin, &order, &layout);
        /* The ties meet every order over the strategies. */
        if (all_orders) order = (m + spin) % NUM_ORDERS;
        run_frame(s, e, first, b, order, layout, icetGetStrategyName());
        th_config_end();
    }
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
}
#endif

/* Runs every kind of scene: each variant with all its dealings, through
 * each frames function, sharing one identity reference per variant. */
#define MAX_PIXELS 64
static void run_scenes(const frames_fn *fns, int num_fns)
{
    int k, variant, dealing, f;
    for (k = 0; k < NUM_KINDS; k++) {
        for (variant = 0; ; variant++) {
            hfirst first;
            first.color = calloc(MAX_PIXELS, 16);
            first.depth = calloc(MAX_PIXELS, sizeof(float));
            first.have = calloc(MAX_PIXELS, 1);
            for (dealing = 0; ; dealing++) {
                hscene s;
                hexpect e;
                hbuffers b;
                char title[96];
                /* make may refuse before it initialises s. */
                memset(&s, 0, sizeof(s));
                memset(&e, 0, sizeof(e));
                memset(&b, 0, sizeof(b));
                if (!kinds[k].make(&s, dealing, variant)) {
                    scene_free(&s);
                    break;
                }
                snprintf(title, sizeof(title), "%s %s v%d d%d",
                         kinds[k].name, format_name(s.format), variant,
                         dealing);
                if (TH_CHECK(first.color && first.depth && first.have
                             && s.width*s.height <= MAX_PIXELS
                             && expect_make(&s, &e)
                             && buffers_make(&s, th_rank(), &b),
                             "%s: set-up failed", title)) {
                    for (f = 0; f < num_fns; f++) {
                        fns[f](&s, &e, &first, &b, title,
                               kinds[k].make == scene_ties, dealing);
                    }
                }
                buffers_free(&b);
                expect_free(&e);
                scene_free(&s);
            }
            free(first.color);
            free(first.depth);
            free(first.have);
            if (dealing == 0) break;        /* no such variant */
        }
    }
}

/* ---- Arguments refused on one rank -------------------------------------- */

/* (f) A num_layers IceTLayerCount cannot hold (or negative, or layers
 * without buffers) on one rank: every rank gets ICET_INVALID_VALUE and
 * the null image; the next good frame works. */
static void bad_layer_counts(void)
{
    const int rank = th_rank(), n = th_size();
    const long long max = layer_max();
    const int culprit[3] = { n - 1, 0, n/2 };
    const float zero[4] = { 0, 0, 0, 0 };
    float *color = NULL, *depth = NULL;
    int si, c, big = max < 0x7FFFFFFFLL ? (int)max + 1 : 0;
    /* The big count's buffers must exist; keep them small enough. */
    if (max > OVERFLOW_TESTABLE_MAX) big = 0;
    color = calloc((size_t)(big > 1 ? big : 2), 16);
    depth = calloc((size_t)(big > 1 ? big : 2), sizeof(float));
    TH_MODE(BLEND);
    TH_COLOR(RGBA_FLOAT);
    TH_DEPTH(FLOAT);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetDisable(ICET_ORDERED_COMPOSITE);
    icetResetTiles();
    icetAddTile(0, 0, 1, 1, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetDiagnostics(ICET_DIAG_OFF);
    for (si = 0; si < TH_NUM_SI; si++) {
        icetSingleImageStrategy(th_si_strategies[si]);
        th_config("layered hard: bad layer counts, sequential/%s",
                  icetGetSingleImageStrategyName());
        if (!TH_CHECK(color != NULL && depth != NULL, "out of memory")) {
            th_config_end();
            continue;
        }
        color[0] = 0.25f; color[3] = 0.5f; depth[0] = 0.5f;
        for (c = 0; c < 3; c++) {
            /* The culprit passes: too many layers, -1 layers, 2 layers
             * without a colour buffer. */
            const int guilty = rank == culprit[c];
            IceTImage image;
            if (c == 0 && big == 0) continue;   /* not expressible */
            image = icetCompositeLayeredImage(
                guilty && c == 2 ? NULL : color, depth,
                !guilty ? 1 : (c == 0 ? big : (c == 1 ? -1 : 2)),
                NULL, NULL, NULL, zero);
            TH_CHECK(icetGetError() == ICET_INVALID_VALUE,
                     "case %d: no ICET_INVALID_VALUE", c);
            TH_CHECK(icetImageIsNull(image), "case %d: an image", c);
        }
        {
            /* Everyone recovers: one fragment a rank, alpha .5. */
            IceTImage image = icetCompositeLayeredImage(color, depth, 1, NULL,
                                                        NULL, NULL, zero);
            TH_CHECK(icetGetError() == ICET_NO_ERROR, "good frame: error");
            if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
                const double want = 1.0 - pow(0.5, n);
                TH_CHECK(fabs(icetImageGetColorcf(image)[3] - want) < 1e-6,
                         "alpha %g, want %g", icetImageGetColorcf(image)[3],
                         want);
            }
        }
        th_config_end();
    }
    icetDiagnostics(ICET_DIAG_FULL);
    free(color);
    free(depth);
}

int t_layered_hard(void)
{
    IceTContext context = icetCreateContext(th_comm());
    static const frames_fn fns[] = {
        sequential_frames,
#if T_LAYERED_HARD_MULTI_TILE
        multi_tile_frames,
#endif
    };
    th_config("layered hard: ICET_LAYER_COUNT_MAX is IceTLayerCount's range");
    TH_CHECK((long long)ICET_LAYER_COUNT_MAX == layer_max(),
             "IceTConfig.h says %lld, the type holds %lld",
             (long long)ICET_LAYER_COUNT_MAX, layer_max());
    th_config_end();
    TH_MODE(BLEND);
    TH_DEPTH(FLOAT);
    /* The depth is part of the result only without ONE_BUFFER. */
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    /* Scenes raise errors on purpose (bad depths, overflow). */
    icetDiagnostics(ICET_DIAG_OFF);
    run_scenes(fns, (int)(sizeof(fns)/sizeof(fns[0])));
    icetDiagnostics(ICET_DIAG_FULL);
    bad_layer_counts();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
