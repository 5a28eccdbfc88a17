/* ranks: 1 2 3 4 5 8 */
/* t_layered_frame.c - icetCompositeLayeredImage against the serial
 * reference, with every multi-tile strategy and, for those that use one
 * (SEQUENTIAL, REDUCE), every single-image strategy; one to three tiles,
 * displayed by rank 0 or by others, one of them drawn by nobody.
 *
 * A scene is a list of fragments per pixel (premultiplied colour, depth
 * on a few levels so that equal depths occur across ranks).  Fragments
 * are dealt to random ranks (a non-convex decomposition: ranks interleave
 * in depth), so layer counts differ per rank and a rank may hold none.
 * Every rank remakes the whole scene from the seed.  Slots after a
 * pixel's fragments hold garbage (colour behind alpha 0, NaN depth) and
 * pixels outside a rank's valid viewport hold garbage fragments: neither
 * may reach the result.
 *
 * Checks on the display rank: colour within 1e-5 (FLOAT) or one step
 * (UBYTE) of ref_blend_fragments in double precision; depth exactly the
 * front-most fragment's (1 where empty); and the bits equal to a float
 * model of the documented blend (fragments in the tie order, front to
 * back, C += T*c and T *= 1 - a from C = 0, T = 1, then C += T*background,
 * without contraction, UBYTE widened by /255 and rounded once) - the same
 * for every strategy and rank count. */

#include "harness.h"
#include "reference.h"
#include "upstream_comm.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const IceTEnum si_strategies[] = {
    ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC,
    ICET_SINGLE_IMAGE_STRATEGY_BSWAP,
    ICET_SINGLE_IMAGE_STRATEGY_TREE,
    ICET_SINGLE_IMAGE_STRATEGY_RADIXK,
    ICET_SINGLE_IMAGE_STRATEGY_RADIXKR,
    ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING,
};
#define NUM_SI (int)(sizeof(si_strategies)/sizeof(si_strategies[0]))

#define MAX_FRAGS 8

typedef struct {
    double color[4];
    float depth;
    int rank;
} frag;

typedef struct {
    IceTEnum color_format;
    int width, height;
    int empty_rank;          /* rank that gets no fragment (-1: none) */
    int use_viewports;
    int colored_bg;
    int interlace;
    int layout;              /* a LAYOUT_* */
    unsigned long long seed;
    int options;             /* OPT_* bits */
} scene_case;

/* Ordered compositing with a rotated order (which must change nothing);
 * ICET_COLLECT_IMAGES off (one tile: each rank checks the pixels it
 * keeps, ICET_VALID_PIXELS_*). */
#define OPT_ORDERED     1
#define OPT_NO_COLLECT  2

/* Tiles are columns of the image.  HALVES: left half on rank 0, right half
 * on rank 1.  HALVES_LAST: displayed by the last two ranks.  THIRDS: three
 * columns on the last rank, rank 0 and rank 1; every valid viewport (and
 * so every fragment that counts) is left of the third column, which
 * nobody draws into.  A layout needing more ranks than there are falls
 * back to one tile on rank 0. */
enum { LAYOUT_ONE, LAYOUT_HALVES, LAYOUT_HALVES_LAST, LAYOUT_THIRDS };
#define MAX_TILES 3

typedef struct {
    int num;
    int x0[MAX_TILES], w[MAX_TILES], display[MAX_TILES];
} tile_layout;

static void layout_of(const scene_case *c, int num_ranks, tile_layout *t)
{
    int layout = c->layout;
    if ((layout == LAYOUT_HALVES || layout == LAYOUT_HALVES_LAST)
        && num_ranks < 2) {
        layout = LAYOUT_ONE;
    }
    if (layout == LAYOUT_THIRDS && num_ranks < 3) layout = LAYOUT_ONE;
    t->num = 1;
    t->x0[0] = 0;
    t->w[0] = c->width;
    t->display[0] = 0;
    if (layout == LAYOUT_HALVES || layout == LAYOUT_HALVES_LAST) {
        t->num = 2;
        t->w[0] = c->width/2;
        t->x0[1] = c->width/2;
        t->w[1] = c->width - c->width/2;
        t->display[0] = layout == LAYOUT_HALVES ? 0 : num_ranks - 1;
        t->display[1] = layout == LAYOUT_HALVES ? 1 : num_ranks - 2;
    } else if (layout == LAYOUT_THIRDS) {
        int k;
        t->num = 3;
        for (k = 0; k < 3; k++) {
            t->x0[k] = k*c->width/3;
            t->w[k] = (k + 1)*c->width/3 - t->x0[k];
        }
        t->display[0] = num_ranks - 1;
        t->display[1] = 0;
        t->display[2] = 1;
    }
}

/* Whole image for the other layouts; left of the third column for
 * THIRDS (the fragments right of it belong to nobody's viewport). */
static int drawn_width(const scene_case *c)
{
    return c->layout == LAYOUT_THIRDS ? 2*c->width/3 : c->width;
}

typedef struct {
    int n;
    frag f[MAX_FRAGS];
} pixel;

static const float bg_colored[4] = { 0.25f, 0.5f, 0.125f, 0.75f };

/* Values exact in both formats: k/255. */
static double level255(th_rng *rng, int max)
{
    return (double)th_rng_range(rng, 0, max)/255.0;
}

static void make_scene(const scene_case *c, pixel *px, int num_ranks)
{
    th_rng rng;
    int p, k;
    th_rng_seed(&rng, c->seed);
    for (p = 0; p < c->width*c->height; p++) {
        pixel *q = &px[p];
        q->n = th_rng_unit(&rng) < 0.2 ? 0 : th_rng_range(&rng, 1, MAX_FRAGS);
        for (k = 0; k < q->n; k++) {
            frag *f = &q->f[k];
            int a = th_rng_range(&rng, 1, 255), ch;
            f->color[3] = a/255.0;
            for (ch = 0; ch < 3; ch++) f->color[ch] = level255(&rng, a);
            /* Four levels: many ties, 0 and just below 1 among them. */
            switch (th_rng_range(&rng, 0, 3)) {
              case 0: f->depth = 0.0f; break;
              case 1: f->depth = 0.5f; break;
              case 2: f->depth = 0.25f; break;
              default: f->depth = nextafterf(1.0f, 0.0f); break;
            }
            do {
                f->rank = th_rng_range(&rng, 0, num_ranks - 1);
            } while (num_ranks > 1 && f->rank == c->empty_rank);
        }
    }
}

static void viewport_of(const scene_case *c, int rank, int vp[4])
{
    const int w = drawn_width(c);
    th_rng rng;
    vp[0] = 0; vp[1] = 0; vp[2] = w; vp[3] = c->height;
    if (!c->use_viewports) return;
    th_rng_seed(&rng, c->seed*31ull + (unsigned long long)rank);
    vp[0] = th_rng_range(&rng, 0, w/2);
    vp[1] = th_rng_range(&rng, 0, c->height/2);
    vp[2] = th_rng_range(&rng, 1, w - vp[0]);
    vp[3] = th_rng_range(&rng, 1, c->height - vp[1]);
}

/* Whether a rank passes a valid viewport (garbage lies outside it). */
static int has_viewport(const scene_case *c)
{
    return c->use_viewports || c->layout == LAYOUT_THIRDS;
}

static int inside(const int vp[4], int x, int y)
{
    return x >= vp[0] && x < vp[0] + vp[2] && y >= vp[1] && y < vp[1] + vp[3];
}

/* Raw colour of a fragment in the format. */
static void raw_color(IceTEnum format, const double c[4], unsigned char *out)
{
    int ch;
    if (ICET_IMAGE_COLOR_RGBA_UBYTE == format) {
        for (ch = 0; ch < 4; ch++) out[ch] = ref_to_ubyte(c[ch]);
    } else {
        float f[4];
        for (ch = 0; ch < 4; ch++) f[ch] = (float)c[ch];
        memcpy(out, f, 16);
    }
}

/* This rank's buffers; returns its layer count (0: NULL buffers). */
static int make_buffers(const scene_case *c, const pixel *px, int rank,
                        unsigned char **color, float **depth)
{
    const size_t cb = ref_color_bytes(c->color_format);
    int vp[4], layers = 0, p, k, l;
    viewport_of(c, rank, vp);
    for (p = 0; p < c->width*c->height; p++) {
        int mine = 0;
        for (k = 0; k < px[p].n; k++) mine += px[p].f[k].rank == rank;
        if (mine > layers) layers = mine;
    }
    if (has_viewport(c) && layers < 1) layers = 1;   /* room for garbage */
    *color = NULL;
    *depth = NULL;
    if (layers == 0) return 0;
    *color = malloc(cb*(size_t)(c->width*c->height*layers));
    *depth = malloc(sizeof(float)*(size_t)(c->width*c->height*layers));
    if (*color == NULL || *depth == NULL) return -1;
    for (p = 0; p < c->width*c->height; p++) {
        unsigned char *cp = *color + cb*(size_t)(p*layers);
        float *dp = *depth + p*layers;
        l = 0;
        if (inside(vp, p % c->width, p / c->width)) {
            for (k = 0; k < px[p].n; k++) {
                if (px[p].f[k].rank != rank) continue;
                raw_color(c->color_format, px[p].f[k].color, cp + cb*l);
                dp[l] = px[p].f[k].depth;
                l++;
            }
        } else {
            /* Outside the viewport: an active fragment never to be read. */
            double junk[4] = { 1.0, 1.0, 1.0, 1.0 };
            raw_color(c->color_format, junk, cp);
            dp[0] = 0.0f;
            l = 1;
        }
        /* Stable by depth: the reference sorts all fragments anyway. */
        {
            int i, j;
            for (i = 1; i < l; i++) {
                unsigned char held[16];
                float hd = dp[i];
                memcpy(held, cp + cb*i, cb);
                for (j = i; j > 0 && dp[j - 1] > hd; j--) {
                    memcpy(cp + cb*j, cp + cb*(j - 1), cb);
                    dp[j] = dp[j - 1];
                }
                memcpy(cp + cb*j, held, cb);
                dp[j] = hd;
            }
        }
        for (; l < layers; l++) {
            memset(cp + cb*l, 0x5A, cb);
            if (c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE) {
                cp[cb*l + 3] = 0;
            } else {
                float zero = 0.0f;
                memcpy(cp + cb*l + 12, &zero, 4);
            }
            dp[l] = NAN;
        }
    }
    return layers;
}

/* The fragments of pixel p that count (inside their rank's viewport). */
static int pixel_fragments(const scene_case *c, const pixel *q, int p,
                           unsigned char *cols, float *deps)
{
    const size_t cb = ref_color_bytes(c->color_format);
    int k, n = 0;
    for (k = 0; k < q->n; k++) {
        int vp[4];
        viewport_of(c, q->f[k].rank, vp);
        if (!inside(vp, p % c->width, p / c->width)) continue;
        raw_color(c->color_format, q->f[k].color, cols + cb*n);
        deps[n] = q->f[k].depth;
        n++;
    }
    return n;
}

/* The documented float blend, as a model of the exact bits. */
static void float_model(IceTEnum format, unsigned char *cols, float *deps,
                        int n, const float bg[4], unsigned char *out)
{
    const size_t cb = ref_color_bytes(format);
    int i, j, ch;
    volatile float acc[4];
    /* The tie order: depth, then colour bytes. */
    for (i = 1; i < n; i++) {
        unsigned char held[16];
        float hd = deps[i];
        memcpy(held, cols + cb*i, cb);
        for (j = i; j > 0 && (deps[j - 1] > hd
                              || (deps[j - 1] == hd
                                  && memcmp(cols + cb*(j - 1), held, cb) > 0));
             j--) {
            memcpy(cols + cb*j, cols + cb*(j - 1), cb);
            deps[j] = deps[j - 1];
        }
        memcpy(cols + cb*j, held, cb);
        deps[j] = hd;
    }
    {
        volatile float through = 1.0f;
        for (ch = 0; ch < 4; ch++) acc[ch] = 0.0f;
        for (i = 0; i < n; i++) {
            float f[4];
            if (ICET_IMAGE_COLOR_RGBA_UBYTE == format) {
                for (ch = 0; ch < 4; ch++) {
                    f[ch] = (float)cols[cb*i + ch]/255.0f;
                }
            } else {
                memcpy(f, cols + cb*i, 16);
            }
            for (ch = 0; ch < 4; ch++) {
                volatile float t = through*f[ch];
                acc[ch] = acc[ch] + t;
            }
            through = through*(1.0f - f[3]);
        }
        for (ch = 0; ch < 4; ch++) {
            volatile float t = through*bg[ch];
            acc[ch] = acc[ch] + t;
        }
    }
    if (ICET_IMAGE_COLOR_RGBA_UBYTE == format) {
        for (ch = 0; ch < 4; ch++) {
            volatile float s = acc[ch]*255.0f;
            float v = s + 0.5f;
            out[ch] = v >= 255.0f ? 255 : (v > 0.0f ? (unsigned char)v : 0);
        }
    } else {
        float f[4];
        for (ch = 0; ch < 4; ch++) f[ch] = acc[ch];
        memcpy(out, f, 16);
    }
}

/* Checks pixels first .. first + count - 1 of a tile of width tile_w
 * whose first column is x0. */
static void check_pixels(const scene_case *c, const pixel *px, IceTImage img,
                         const float bg[4], int x0, int tile_w, int first,
                         int count)
{
    const size_t cb = ref_color_bytes(c->color_format);
    const unsigned char *got = icetImageGetColorConstVoid(img, NULL);
    const float *gd = icetImageGetDepthcf(img);
    double bgd[4];
    int p, ch, bad_color = -1, bad_depth = -1, bad_bits = -1;
    double worst = 0.0;
    for (ch = 0; ch < 4; ch++) bgd[ch] = bg[ch];
    if (!TH_CHECK(got != NULL && gd != NULL, "no colour or depth")) return;
    for (p = first; p < first + count; p++) {
        unsigned char cols[MAX_FRAGS*16], model[16];
        float deps[MAX_FRAGS], front = 1.0f;
        double exact[4];
        const int g = (p/tile_w)*c->width + x0 + p % tile_w;  /* global */
        int n = pixel_fragments(c, &px[g], g, cols, deps), k;
        ref_blend_fragments(c->color_format, cols, deps, n, bgd, exact);
        for (k = 0; k < n; k++) if (deps[k] < front) front = deps[k];
        for (ch = 0; ch < 4; ch++) {
            double v;
            if (c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE) {
                v = got[cb*p + ch]/255.0;
                if (fabs(v - exact[ch]) > 1.0/255.0 + 1e-9) bad_color = p;
            } else {
                float fv;
                memcpy(&fv, got + cb*p + 4*ch, 4);
                v = fv;
                if (fabs(v - exact[ch]) > 1e-5) bad_color = p;
            }
            if (fabs(v - exact[ch]) > worst) worst = fabs(v - exact[ch]);
        }
        if (gd[p] != front) bad_depth = p;
        float_model(c->color_format, cols, deps, n, bg, model);
        if (memcmp(model, got + cb*p, cb) != 0) bad_bits = p;
    }
    TH_CHECK(bad_color < 0, "pixel %d off the reference (worst %g)",
             bad_color, worst);
    TH_CHECK(bad_depth < 0, "pixel %d: depth %g is not the front-most",
             bad_depth, bad_depth >= 0 ? gd[bad_depth] : 0.0);
    TH_CHECK(bad_bits < 0, "pixel %d: bits differ from the float model",
             bad_bits);
}

static void check_image(const scene_case *c, const pixel *px, IceTImage img,
                        const float bg[4], int x0, int tile_w)
{
    check_pixels(c, px, img, bg, x0, tile_w, 0, tile_w*c->height);
}

static const IceTEnum strategies[] = {
    ICET_STRATEGY_SEQUENTIAL, ICET_STRATEGY_DIRECT, ICET_STRATEGY_SPLIT,
    ICET_STRATEGY_REDUCE, ICET_STRATEGY_VTREE,
};
#define NUM_STRATEGIES (int)(sizeof(strategies)/sizeof(strategies[0]))

/* The single-image strategies a multi-tile strategy is run with: all for
 * SEQUENTIAL; for REDUCE one per case, in turn by seed (the cases cover
 * all six); none that matters for the others. */
static int si_count(IceTEnum strategy)
{
    return strategy == ICET_STRATEGY_SEQUENTIAL ? NUM_SI : 1;
}

static IceTEnum si_of(const scene_case *c, IceTEnum strategy, int s)
{
    if (strategy == ICET_STRATEGY_REDUCE) {
        return si_strategies[c->seed % (unsigned long long)NUM_SI];
    }
    return si_strategies[s];
}

/* Sets the tiles of layout t and, if asked, a rotated composite order
 * (which must change nothing). */
static void set_frame(const scene_case *c, const tile_layout *t, int n)
{
    int k;
    icetResetTiles();
    for (k = 0; k < t->num; k++) {
        icetAddTile(t->x0[k], 0, t->w[k], c->height, t->display[k]);
    }
    if (c->options & OPT_ORDERED) {
        IceTInt order[8];
        for (k = 0; k < n && k < 8; k++) order[k] = (k + n/2 + 1) % n;
        icetCompositeOrder(order);
        icetEnable(ICET_ORDERED_COMPOSITE);
    } else {
        icetDisable(ICET_ORDERED_COMPOSITE);
    }
}

/* Without collecting (one tile): the pixels this rank keeps are right,
 * and together the ranks keep every pixel. */
static void check_kept(const scene_case *c, const pixel *px, IceTImage image,
                       const float bg[4])
{
    IceTInt tile = -1, offset = 0, num = 0, total = 0;
    IceTInt *all = malloc(sizeof(IceTInt)*(size_t)th_size());
    int r;
    if (!TH_CHECK(all != NULL, "out of memory")) return;
    icetGetIntegerv(ICET_VALID_PIXELS_TILE, &tile);
    icetGetIntegerv(ICET_VALID_PIXELS_OFFSET, &offset);
    icetGetIntegerv(ICET_VALID_PIXELS_NUM, &num);
    if (tile != 0) num = 0;
    if (num > 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
        TH_CHECK(offset >= 0 && offset + num <= c->width*c->height,
                 "kept %d pixels at %d", (int)num, (int)offset);
        check_pixels(c, px, image, bg, 0, c->width, offset, num);
    }
    icetCommAllgather(&num, 1, ICET_INT, all);
    for (r = 0; r < th_size(); r++) total += all[r];
    TH_CHECK(total >= c->width*c->height, "ranks keep %d of %d pixels",
             (int)total, c->width*c->height);
    free(all);
}

/* first_bytes: the displayed tile's colour of the first run, which every
 * other strategy must reproduce bit for bit. */
static void run_case(const scene_case *c, unsigned char **first_bytes)
{
    const int rank = th_rank(), n = th_size();
    const size_t cb = ref_color_bytes(c->color_format);
    pixel *px = malloc(sizeof(pixel)*(size_t)(c->width*c->height));
    unsigned char *color = NULL;
    float *depth = NULL;
    int layers, vp[4], s, m, mine = -1, k;
    tile_layout t;
    float bg[4];
    if (!TH_CHECK(px != NULL, "out of memory")) return;
    make_scene(c, px, n);
    layers = make_buffers(c, px, rank, &color, &depth);
    viewport_of(c, rank, vp);
    layout_of(c, n, &t);
    for (k = 0; k < t.num; k++) if (t.display[k] == rank) mine = k;
    for (s = 0; s < 4; s++) bg[s] = c->colored_bg ? bg_colored[s] : 0.0f;
    TH_MODE(BLEND);
    icetSetColorFormat(c->color_format);
    TH_DEPTH(FLOAT);
    /* Depth is part of the result only without ONE_BUFFER (default on). */
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    if (c->interlace) icetEnable(ICET_INTERLACE_IMAGES);
    else icetDisable(ICET_INTERLACE_IMAGES);
    set_frame(c, &t, n);
    if (c->options & OPT_NO_COLLECT) icetDisable(ICET_COLLECT_IMAGES);
    for (m = 0; m < NUM_STRATEGIES; m++) {
      icetStrategy(strategies[m]);
      for (s = 0; s < si_count(strategies[m]); s++) {
        IceTImage image;
        icetSingleImageStrategy(si_of(c, strategies[m], s));
        th_config("layered %s/%s %dx%d %s bg %s%s%s, %d tile(s)%s%s, seed"
                  " %llu",
                  icetGetStrategyName(), icetGetSingleImageStrategyName(),
                  c->width, c->height,
                  c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
                      ? "ubyte" : "float",
                  c->colored_bg ? "coloured" : "zero",
                  c->use_viewports ? ", viewports" : "",
                  c->interlace ? ", interlaced" : "", t.num,
                  c->options & OPT_ORDERED ? ", ordered" : "",
                  c->options & OPT_NO_COLLECT ? ", not collected" : "",
                  c->seed);
        image = icetCompositeLayeredImage(color, depth, layers,
                                          has_viewport(c) ? vp : NULL,
                                          NULL, NULL, bg);
        TH_CHECK_NO_ICET_ERROR();
        if (c->options & OPT_NO_COLLECT) {
            check_kept(c, px, image, bg);
        } else if (mine < 0) {
            TH_CHECK(icetImageIsNull(image), "non-display rank got an image");
        } else if (TH_CHECK(!icetImageIsNull(image), "no image")) {
            const unsigned char *bytes = icetImageGetColorConstVoid(image,
                                                                    NULL);
            size_t size = cb*(size_t)(t.w[mine]*c->height);
            TH_CHECK_INT(icetImageGetWidth(image), t.w[mine]);
            check_image(c, px, image, bg, t.x0[mine], t.w[mine]);
            /* Bit for bit the same for every strategy. */
            if (*first_bytes == NULL) {
                *first_bytes = malloc(size);
                if (*first_bytes) memcpy(*first_bytes, bytes, size);
            } else {
                TH_CHECK(memcmp(*first_bytes, bytes, size) == 0,
                         "bits differ from the first strategy's");
            }
        }
        th_config_end();
      }
    }
    icetDisable(ICET_ORDERED_COMPOSITE);
    icetEnable(ICET_COLLECT_IMAGES);
    free(color);
    free(depth);
    free(px);
}

static void known_values(void)
{
    /* Hand-worked: 4x1, rank 0 a red fragment at .1, rank 1 two green
     * ones at .2 and .4, alpha .5 premultiplied, RGBA_FLOAT; over, front
     * to back, gives (0.5, 0.375, 0, 0.875). */
    const int rank = th_rank();
    float color[4*4*2];
    float depth[4*2];
    const float zero[4] = { 0, 0, 0, 0 };
    int p, layers = rank == 0 ? 1 : (rank == 1 ? 2 : 0);
    IceTImage image;
    if (th_size() < 2) return;
    th_config("layered known values (two ranks, 4x1, RGBA_FLOAT)");
    memset(color, 0, sizeof(color));
    for (p = 0; p < 8; p++) depth[p] = 1.0f;
    for (p = 0; p < 4; p++) {
        if (rank == 0) {
            color[4*p + 0] = 0.5f; color[4*p + 3] = 0.5f;
            depth[p] = 0.1f;
        } else if (rank == 1) {
            color[8*p + 1] = 0.5f; color[8*p + 3] = 0.5f;
            color[8*p + 5] = 0.5f; color[8*p + 7] = 0.5f;
            depth[2*p] = 0.2f; depth[2*p + 1] = 0.4f;
        }
    }
    TH_MODE(BLEND);
    TH_COLOR(RGBA_FLOAT);
    TH_DEPTH(FLOAT);
    icetResetTiles();
    icetAddTile(0, 0, 4, 1, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_SINGLE_IMAGE(AUTOMATIC);
    image = icetCompositeLayeredImage(layers ? color : NULL,
                                      layers ? depth : NULL, layers, NULL,
                                      NULL, NULL, zero);
    TH_CHECK_NO_ICET_ERROR();
    if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
        const float *c = icetImageGetColorcf(image);
        const float want[4] = { 0.5f, 0.375f, 0.0f, 0.875f };
        for (p = 0; p < 4; p++) {
            TH_CHECK(memcmp(c + 4*p, want, 16) == 0,
                     "pixel %d: %g %g %g %g", p, c[4*p], c[4*p + 1],
                     c[4*p + 2], c[4*p + 3]);
        }
    }
    th_config_end();
}

static void errors(void)
{
    const int rank = th_rank(), n = th_size();
    float color[4*300], depth[300];
    const float zero[4] = { 0, 0, 0, 0 };
    IceTImage image;
    int l;
    th_config("layered errors: layer count, overflow, formats, strategy");
    icetDiagnostics(ICET_DIAG_OFF);
    TH_MODE(BLEND);
    TH_COLOR(RGBA_FLOAT);
    TH_DEPTH(FLOAT);
    icetResetTiles();
    icetAddTile(0, 0, 1, 1, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    for (l = 0; l < 300; l++) {
        color[4*l] = 0.001f; color[4*l + 1] = 0.0f; color[4*l + 2] = 0.0f;
        color[4*l + 3] = 0.001f;
        depth[l] = (float)l/300.0f;
    }
    /* 256 layers do not fit 8-bit counts: every rank gets the error. */
    image = icetCompositeLayeredImage(color, depth, rank == 0 ? 256 : 1,
                                      NULL, NULL, NULL, zero);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetImageIsNull(image), "an image despite the error");

    /* 200 on each rank: one pixel collects more than 255 (n >= 2), on
     * whichever ranks merge; every strategy completes and tells all. */
    for (l = 0; l < NUM_STRATEGIES; l++) {
        icetStrategy(strategies[l]);
        image = icetCompositeLayeredImage(color, depth, 200, NULL, NULL, NULL,
                                          zero);
        TH_CHECK_ICET_ERROR(n >= 2 ? ICET_INVALID_VALUE : ICET_NO_ERROR);
        if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
            /* The front-most 255 (or 200) fragments of alpha .001
             * survive: alpha = 1 - .999^k. */
            const int k = n >= 2 ? 255 : 200;
            const double want = 1.0 - pow(0.999, k);
            TH_CHECK(fabs(icetImageGetColorcf(image)[3] - want) < 1e-5,
                     "%s: alpha %g, want %g", icetGetStrategyName(),
                     icetImageGetColorcf(image)[3], want);
        }
    }
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);

    /* NaN in an active fragment: that rank sees the error. */
    depth[0] = rank == 0 ? NAN : 0.0f;
    image = icetCompositeLayeredImage(color, depth, 1, NULL, NULL, NULL,
                                      zero);
    TH_CHECK_ICET_ERROR(rank == 0 ? ICET_INVALID_VALUE : ICET_NO_ERROR);
    depth[0] = 0.0f;

    TH_COLOR(RGB_FLOAT);
    image = icetCompositeLayeredImage(color, depth, 1, NULL, NULL, NULL,
                                      zero);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageIsNull(image), "an image despite the error");
    icetDiagnostics(ICET_DIAG_FULL);
    th_config_end();
}

/* The layered draw callback of draw_frame_case: the buffers made for
 * icetCompositeLayeredImage, the tile being the whole render window. */
static const unsigned char *draw_color;
static const float *draw_depth;
static int draw_layers;
static int draw_calls;

static IceTInt draw_layered(const IceTDouble *projection,
                            const IceTDouble *modelview,
                            const IceTInt *readback,
                            const IceTVoid **color, const IceTVoid **depth)
{
    (void)projection; (void)modelview; (void)readback;
    draw_calls++;
    *color = draw_color;
    *depth = draw_depth;
    return draw_layers;
}

/* icetDrawFrame with the layered callback gives the bits of
 * icetCompositeLayeredImage for the same buffers. */
static void draw_frame_case(void)
{
    static const scene_case c = {
        ICET_IMAGE_COLOR_RGBA_UBYTE, 6, 5, -1, 0, 1, 0, LAYOUT_ONE, 21, 0
    };
    const int rank = th_rank();
    pixel *px = malloc(sizeof(pixel)*(size_t)(c.width*c.height));
    unsigned char *color = NULL;
    float *depth = NULL;
    unsigned char *composited = NULL;
    const size_t bytes = 4*(size_t)(c.width*c.height);
    IceTImage image;
    if (!TH_CHECK(px != NULL, "out of memory")) return;
    th_config("layered icetDrawFrame callback == icetCompositeLayeredImage");
    make_scene(&c, px, th_size());
    draw_layers = make_buffers(&c, px, rank, &color, &depth);
    draw_color = color;
    draw_depth = depth;
    TH_MODE(BLEND);
    icetSetColorFormat(c.color_format);
    TH_DEPTH(FLOAT);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetResetTiles();
    icetAddTile(0, 0, c.width, c.height, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_SINGLE_IMAGE(AUTOMATIC);
    image = icetCompositeLayeredImage(color, depth, draw_layers, NULL, NULL,
                                      NULL, bg_colored);
    if (rank == 0 && !icetImageIsNull(image)) {
        composited = malloc(bytes);
        if (composited) {
            memcpy(composited, icetImageGetColorcub(image), bytes);
        }
        check_image(&c, px, image, bg_colored, 0, c.width);
    }
    icetLayeredDrawCallback(draw_layered);
    draw_calls = 0;
    image = icetDrawFrame(NULL, NULL, bg_colored);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(draw_calls == 1, "callback called %d times", draw_calls);
    if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
        TH_CHECK(composited != NULL
                 && memcmp(composited, icetImageGetColorcub(image), bytes)
                        == 0, "draw frame differs from composite");
        check_image(&c, px, image, bg_colored, 0, c.width);
    }
    /* A colour format layered images do not take: refused before the
     * callback runs, the null image on every rank. */
    TH_COLOR(RGB_FLOAT);
    draw_calls = 0;
    icetDiagnostics(ICET_DIAG_OFF);
    image = icetDrawFrame(NULL, NULL, bg_colored);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_FULL);
    TH_CHECK(icetImageIsNull(image) && draw_calls == 0,
             "RGB_FLOAT layered draw: image %s, %d callback call(s)",
             icetImageIsNull(image) ? "null" : "not null", draw_calls);
    icetSetColorFormat(c.color_format);
    icetLayeredDrawCallback(NULL);
    th_config_end();
    free(composited);
    free(color);
    free(depth);
    free(px);
}

/* icetDrawFrame with the layered callback over two tiles displayed by the
 * last ranks, with culling: rank r draws r % 3 layers (rank 0 none), the
 * same at every pixel, inside bounds over a quarter of the display (even
 * ranks left, odd ranks right), so each rank contributes to one tile.
 * Every strategy gives SEQUENTIAL's bits, with or without
 * ICET_RENDER_EMPTY_IMAGES, and the callback runs once per contained tile
 * (once per tile with ICET_RENDER_EMPTY_IMAGES). */
static void draw_tiles_case(void)
{
    static const scene_case c = {
        ICET_IMAGE_COLOR_RGBA_UBYTE, 8, 4, -1, 0, 1, 0, LAYOUT_HALVES_LAST,
        41, 0
    };
    static const IceTDouble identity[16] = {
        1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1
    };
    const int rank = th_rank(), n = th_size();
    const int layers = rank % 3;
    const size_t pixels = (size_t)(c.width*c.height);
    unsigned char *color = malloc(4*pixels*2 + 1);
    float *depth = malloc(sizeof(float)*pixels*2 + 1);
    unsigned char *first = NULL;
    int mine = -1, k, m, empty, l;
    size_t p;
    tile_layout t;
    if (!TH_CHECK(color != NULL && depth != NULL, "out of memory")) {
        free(color);
        free(depth);
        return;
    }
    for (p = 0; p < pixels; p++) {
        for (l = 0; l < layers; l++) {
            unsigned char *f = color + 4*(p*(size_t)layers + (size_t)l);
            f[3] = (unsigned char)(90 + 40*l);
            f[0] = (unsigned char)((rank*37 + l*11) % (f[3] + 1));
            f[1] = (unsigned char)(f[3]/2);
            f[2] = (unsigned char)((rank*13) % (f[3] + 1));
            depth[p*(size_t)layers + (size_t)l] =
                (float)(l*n + rank + 1)/(float)(2*n + 2);
        }
    }
    layout_of(&c, n, &t);
    for (k = 0; k < t.num; k++) if (t.display[k] == rank) mine = k;
    TH_MODE(BLEND);
    icetSetColorFormat(c.color_format);
    TH_DEPTH(FLOAT);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetDisable(ICET_FLOATING_VIEWPORT);
    TH_SINGLE_IMAGE(AUTOMATIC);
    set_frame(&c, &t, n);
    if (rank % 2 == 0) icetBoundingBoxd(-0.9, -0.6, -0.9, 0.9, -0.5, 0.5);
    else icetBoundingBoxd(0.6, 0.9, -0.9, 0.9, -0.5, 0.5);
    draw_color = color;
    draw_depth = depth;
    draw_layers = layers;
    icetLayeredDrawCallback(draw_layered);
    for (empty = 0; empty < 2; empty++) {
        if (empty) icetEnable(ICET_RENDER_EMPTY_IMAGES);
        else icetDisable(ICET_RENDER_EMPTY_IMAGES);
        for (m = 0; m < NUM_STRATEGIES; m++) {
            IceTImage image;
            icetStrategy(strategies[m]);
            th_config("layered icetDrawFrame %s, %d tile(s), culled%s",
                      icetGetStrategyName(), t.num,
                      empty ? ", ICET_RENDER_EMPTY_IMAGES" : "");
            draw_calls = 0;
            image = icetDrawFrame(identity, identity, bg_colored);
            TH_CHECK_NO_ICET_ERROR();
            TH_CHECK(draw_calls == (empty ? t.num : 1),
                     "callback called %d times", draw_calls);
            if (mine < 0) {
                TH_CHECK(icetImageIsNull(image), "non-display rank got an"
                         " image");
            } else if (TH_CHECK(!icetImageIsNull(image), "no image")) {
                const unsigned char *got = icetImageGetColorcub(image);
                const size_t size = 4*(size_t)(t.w[mine]*c.height);
                TH_CHECK_INT(icetImageGetWidth(image), t.w[mine]);
                if (first == NULL) {
                    /* SEQUENTIAL's, without empty images: the bounds of
                     * a rank with layers show (odd rank 1 on the right
                     * from 2 ranks, even rank 2 on the left from 3). */
                    first = malloc(size);
                    if (first != NULL) memcpy(first, got, size);
                    if (t.num == 2 && n >= (mine == 1 ? 2 : 3)) {
                        size_t i, differ = 0;
                        for (i = 0; i < size; i += 4) {
                            differ += memcmp(got + i, got, 4) != 0;
                        }
                        TH_CHECK(differ > 0, "tile shows nothing but one"
                                 " colour");
                    }
                } else {
                    TH_CHECK(memcmp(first, got, size) == 0,
                             "bits differ from SEQUENTIAL's");
                }
            }
            th_config_end();
        }
    }
    icetDisable(ICET_RENDER_EMPTY_IMAGES);
    icetEnable(ICET_FLOATING_VIEWPORT);
    icetBoundingVertices(3, ICET_DOUBLE, 0, 0, NULL);
    icetLayeredDrawCallback(NULL);
    icetDisable(ICET_ORDERED_COMPOSITE);
    free(first);
    free(color);
    free(depth);
}

/* One pixel with n fragments on rank 0 (others hold none); returns the
 * display's colour as doubles. */
static int one_pixel(IceTEnum format, const void *color, const float *depth,
                     int n, const float bg[4], double out[4])
{
    const int rank = th_rank();
    IceTImage image;
    int ch;
    TH_MODE(BLEND);
    icetSetColorFormat(format);
    TH_DEPTH(FLOAT);
    icetResetTiles();
    icetAddTile(0, 0, 1, 1, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_SINGLE_IMAGE(AUTOMATIC);
    image = icetCompositeLayeredImage(rank == 0 ? color : NULL,
                                      rank == 0 ? depth : NULL,
                                      rank == 0 ? n : 0, NULL, NULL, NULL,
                                      bg);
    if (rank != 0 || icetImageIsNull(image)) return rank != 0;
    for (ch = 0; ch < 4; ch++) {
        if (ICET_IMAGE_COLOR_RGBA_UBYTE == format) {
            out[ch] = icetImageGetColorcub(image)[ch]/255.0;
        } else {
            out[ch] = icetImageGetColorcf(image)[ch];
        }
    }
    return 1;
}

static void hard_cases(void)
{
    static IceTUByte ub[255][4];
    static float fl[255][4];
    static float dp[255];
    const float zero[4] = { 0, 0, 0, 0 };
    const float grey[4] = { 0.5f, 0.5f, 0.5f, 1.0f };
    double got[4], want;
    int i;

    th_config("layered hard cases: 255 faint fragments (UBYTE, FLOAT)");
    for (i = 0; i < 255; i++) {
        ub[i][0] = 1; ub[i][1] = 0; ub[i][2] = 0; ub[i][3] = 1;
        fl[i][0] = 1e-3f; fl[i][1] = 0.0f; fl[i][2] = 0.0f; fl[i][3] = 1e-3f;
        dp[i] = (float)i/256.0f;
    }
    /* Exact: alpha = 1 - (1 - a)^255.  UBYTE within one step (the fork's
     * error grows with the count); FLOAT within 1e-5. */
    if (one_pixel(ICET_IMAGE_COLOR_RGBA_UBYTE, ub, dp, 255, zero, got)
        && th_rank() == 0) {
        want = 1.0 - pow(254.0/255.0, 255);
        TH_CHECK(fabs(got[3] - want) <= 1.0/255.0 && fabs(got[0] - want)
                 <= 1.0/255.0, "UBYTE alpha %g red %g, exact %g", got[3],
                 got[0], want);
    }
    if (one_pixel(ICET_IMAGE_COLOR_RGBA_FLOAT, fl, dp, 255, zero, got)
        && th_rank() == 0) {
        want = 1.0 - pow(1.0 - (double)1e-3f, 255);
        TH_CHECK(fabs(got[3] - want) <= 1e-5, "FLOAT alpha %g, exact %g",
                 got[3], want);
    }
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("layered hard cases: opaque first fragment, denormals");
    /* A first fragment of alpha exactly 1 hides everything: its colour,
     * bit for bit. */
    fl[0][0] = 0.25f; fl[0][1] = 0.5f; fl[0][2] = 0.75f; fl[0][3] = 1.0f;
    if (one_pixel(ICET_IMAGE_COLOR_RGBA_FLOAT, fl, dp, 5, grey, got)
        && th_rank() == 0) {
        TH_CHECK(got[0] == 0.25 && got[1] == 0.5 && got[2] == 0.75
                 && got[3] == 1.0, "opaque front: %g %g %g %g", got[0],
                 got[1], got[2], got[3]);
    }
    /* Denormal colours add (nearly) nothing to the background. */
    for (i = 0; i < 4; i++) {
        fl[i][0] = 1e-40f; fl[i][1] = 1e-40f; fl[i][2] = 0.0f;
        fl[i][3] = 1e-40f;
        dp[i] = 0.0f;
    }
    if (one_pixel(ICET_IMAGE_COLOR_RGBA_FLOAT, fl, dp, 4, grey, got)
        && th_rank() == 0) {
        TH_CHECK(fabs(got[0] - 0.5) <= 1e-6 && fabs(got[3] - 1.0) <= 1e-6,
                 "denormals: %g %g %g %g", got[0], got[1], got[2], got[3]);
    }
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

/* Z_BUFFER: each rank's front-most fragment, ordinary depth compositing;
 * ONE_BUFFER (the default) leaves no depth in the result. */
static void z_buffer_mode(void)
{
    const int rank = th_rank(), n = th_size();
    float color[2][4], depth[2];
    const float zero[4] = { 0, 0, 0, 0 };
    IceTImage image;
    int m;
    th_config("layered in Z_BUFFER mode: front-most fragments by depth,"
              " every strategy");
    /* Rank r: fragments at (r+1)/(n+2) and then nearer-looking garbage
     * that is behind its first (never taken). */
    color[0][0] = (float)(rank + 1)/16.0f; color[0][1] = 0.0f;
    color[0][2] = 0.0f; color[0][3] = 1.0f;
    depth[0] = (float)(n - rank)/(float)(n + 2);
    color[1][0] = 1.0f; color[1][1] = 1.0f; color[1][2] = 1.0f;
    color[1][3] = 1.0f;
    depth[1] = 0.99f;
    TH_MODE(Z_BUFFER);
    TH_COLOR(RGBA_FLOAT);
    TH_DEPTH(FLOAT);
    icetEnable(ICET_COMPOSITE_ONE_BUFFER);
    icetResetTiles();
    icetAddTile(0, 0, 1, 1, 0);
    TH_SINGLE_IMAGE(AUTOMATIC);
    for (m = 0; m < NUM_STRATEGIES; m++) {
        icetStrategy(strategies[m]);
        image = icetCompositeLayeredImage(color, depth, 2, NULL, NULL, NULL,
                                          zero);
        TH_CHECK_NO_ICET_ERROR();
        if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
            /* The last rank is nearest. */
            TH_CHECK(icetImageGetColorcf(image)[0] == (float)n/16.0f,
                     "%s: red %g, want %g", icetGetStrategyName(),
                     icetImageGetColorcf(image)[0], (float)n/16.0f);
            TH_CHECK_INT(icetImageGetDepthFormat(image),
                         ICET_IMAGE_DEPTH_NONE);
        }
    }
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_MODE(BLEND);
    th_config_end();
}

/* Non-blocking sized messages (what DIRECT and SPLIT post layered images
 * with), sent to this rank itself: the requests posted are the count
 * announced, hand-computed for both protocols (probe: one message below
 * a chunk, else an empty announcement, the size and the chunks; size
 * first: the size and the chunks), and the bytes arrive whole.  Megabytes
 * a rank: run at one and two ranks only. */
static void sized_isend_case(int probing)
{
    const IceTSizeType chunk = ICET_COMM_SIZED_CHUNK;
    const IceTSizeType sizes[6] = {
        0, 1, chunk - 1, chunk, chunk + 1, 2*chunk + 5
    };
    const int with_probe[6] = { 2, 1, 1, 3, 4, 5 };
    const int size_first[6] = { 1, 2, 2, 2, 3, 4 };
    const int rank = th_rank();
    unsigned char *bytes;
    int i;
    if (th_size() > 2) return;
    bytes = malloc((size_t)(2*chunk + 5));
    th_config("layered sized non-blocking sends (%s)",
              probing ? "probe" : "size first");
    if (!TH_CHECK(bytes != NULL, "out of memory")) {
        th_config_end();
        return;
    }
    for (i = 0; i < 2*chunk + 5; i++) bytes[i] = (unsigned char)(i*7 + 3);
    for (i = 0; i < 6; i++) {
        IceTCommRequest requests[ICET_COMM_SIZED_MAX_REQUESTS];
        const int want = probing ? with_probe[i] : size_first[i];
        IceTInt header = -1;
        IceTSizeType got = -1;
        const unsigned char *in;
        int posted;
        TH_CHECK_INT(icetCommIsendSizedCount(sizes[i]), want);
        posted = icetCommIsendSized(bytes, sizes[i], rank, 0x7700 + i,
                                    &header, requests);
        TH_CHECK_INT(posted, want);
        in = icetCommRecvSized(ICET_STRATEGY_BUFFER_0, rank, 0x7700 + i,
                               sizes[i], &got);
        icetCommWaitall(posted, requests);
        TH_CHECK_INT(got, sizes[i]);
        TH_CHECK(in != NULL && (sizes[i] == 0
                                || memcmp(in, bytes, (size_t)sizes[i]) == 0),
                 "%d bytes arrived changed", (int)sizes[i]);
    }
    TH_CHECK_NO_ICET_ERROR();
    free(bytes);
    th_config_end();
}

/* A communicator of upstream's layout (no probe): the sized messages fall
 * back to size first, and layered compositing works the same. */
static void upstream_case(IceTContext main_context)
{
    static const scene_case c = {
        ICET_IMAGE_COLOR_RGBA_FLOAT, 6, 4, -1, 0, 1, 1, LAYOUT_HALVES_LAST,
        31, 0
    };
    unsigned char *first = NULL;
    MPI_Comm dup;
    IceTCommunicator upstream;
    IceTContext context;
    MPI_Comm_dup(MPI_COMM_WORLD, &dup);
    upstream = th_upstream_comm(dup);
    context = icetCreateContext(upstream);
    run_case(&c, &first);
    free(first);
    sized_isend_case(0);
    icetDestroyContext(context);
    upstream->Destroy(upstream);
    icetSetContext(main_context);
}

int t_layered_frame(void)
{
    IceTContext context = icetCreateContext(th_comm());
    static const scene_case cases[] = {
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 7, 5, -1, 0, 0, 0, LAYOUT_ONE, 11, 0 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 7, 5, -1, 0, 1, 1, LAYOUT_HALVES_LAST,
          12, 0 },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 9, 4, 1, 1, 1, 0, LAYOUT_THIRDS, 13, 0 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 5, 3, 0, 1, 0, 1, LAYOUT_ONE, 14,
          OPT_ORDERED },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 11, 6, -1, 1, 1, 1, LAYOUT_HALVES, 15,
          OPT_ORDERED },
        /* Rank 1 has no layers (NULL buffers). */
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 8, 3, 1, 0, 0, 0, LAYOUT_HALVES, 16, 0 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 10, 4, 0, 0, 1, 0, LAYOUT_THIRDS, 17,
          0 },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 9, 5, 2, 1, 1, 1, LAYOUT_ONE, 18,
          OPT_NO_COLLECT },
    };
    size_t i;
    for (i = 0; i < sizeof(cases)/sizeof(cases[0]); i++) {
        unsigned char *first = NULL;
        run_case(&cases[i], &first);
        free(first);
    }
    sized_isend_case(1);
    upstream_case(context);
    known_values();
    draw_frame_case();
    draw_tiles_case();
    hard_cases();
    z_buffer_mode();
    errors();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
