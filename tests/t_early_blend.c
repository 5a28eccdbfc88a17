/* ranks: 1 2 3 4 5 8 */
/* t_early_blend.c - early blending (ICET_IMAGE_DEPTH_FLOAT_INTERVAL)
 * against the serial double reference of tests/reference.c.
 *
 * Scenes are decomposition-like (ref_random_intervals): per pixel a depth
 * range cut into consecutive intervals of nonzero length sharing their
 * float end points, with gaps, dealt to random ranks (at most L_r a rank,
 * L_r differing per rank, empty slots behind alpha 0 holding garbage and
 * NaN depths).  Every rank remakes the scene from its seed and checks it
 * is valid input (ref_intervals_valid: 0 <= front < back <= 1, nothing
 * overlapping).
 *
 * Each scene runs with SEQUENTIAL and every single-image strategy, and
 * with DIRECT, SPLIT, REDUCE (one single-image strategy by seed) and
 * VTREE over the tile layouts of t_layered_frame (one tile; two displayed
 * by ranks 0, 1 or by the last two; three).  For each frame:
 *  - early (DEPTH_FLOAT_INTERVAL): every display pixel of n fragments
 *    within the documented bound of ref_blend_intervals (FLOAT n*2^-21;
 *    UBYTE (n - 0.5)/255 + 1e-6; an empty pixel the background exactly,
 *    up to 1e-6 for UBYTE), and its depth the front of its front-most
 *    fragment (1 if empty);
 *  - late (DEPTH_FLOAT, the fronts): within the late bound of
 *    ref_blend_fragments (FLOAT n*2^-21; UBYTE 0.5/255 + 1e-6), the same
 *    depth;
 *  - ICET_LAYER_FRAGMENTS_BLENDED summed over the ranks (the inputs of the
 *    final blends, doc/layered.md "Cost"): late = every fragment;
 *    chains <= early <= late, where chains is what is left when every
 *    meeting pair is joined.  Where the final blend is a pass of its own
 *    over fully merged lists (1 rank, DIRECT, VTREE, a coloured
 *    background) early = chains.  Where the last merge of a piece blends
 *    in the same pass (SEQUENTIAL with the single-image strategies, SPLIT,
 *    REDUCE, transparent background) it counts both its inputs, so early <
 *    late is asserted only where some meeting pair must be joined before
 *    that merge whatever the strategy (ref_intervals_join_forced: a rank's
 *    own fragments meet, or meetings close an odd cycle of ranks, which
 *    takes 3 ranks); at 2 ranks with meetings only across ranks early =
 *    late there.
 * The counts are configurations of their own ("...:
 * ICET_LAYER_FRAGMENTS_BLENDED"), apart from the colours.
 * Then icetDrawFrame with a layered callback and intervals (SEQUENTIAL,
 * REDUCE, VTREE: the bound, and the bits of icetCompositeLayeredImage);
 * the errors (at 1-4 ranks): bad depths and overlap in one rank's list on
 * that rank, zero-length fragments (invalid input: alone, meeting a
 * fragment of the same rank, at the depth where fragments of other ranks
 * meet, and scattered over a random scene) on the rank that has them,
 * every output pixel written and the pixels without one still right;
 * overlap across ranks on every rank with the pixels still blended;
 * Z_BUFFER and classic frames refusing intervals, ICET_DEPTH_FORMAT
 * reading 0xD0F2, DEPTH_FLOAT frames unchanged after interval frames; the
 * layer-count overflow rule after early blending.
 *
 * History: written at commit addf8c1, where these checks found library
 * bugs fixed in 43a803d (UBYTE early blends reading colour bytes as
 * signed; no fragment count from the decompress path; no overlap report
 * from a final merge-and-blend), and a rule question settled there: a
 * zero-length fragment where two fragments of other ranks meet cannot be
 * placed by any merge order, so zero-length fragments are invalid input. */

#include "harness.h"
#include "reference.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FRAGS 12
#define MAX_RANKS 64

static const IceTEnum si_list[] = {
    ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC,
    ICET_SINGLE_IMAGE_STRATEGY_BSWAP,
    ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING,
    ICET_SINGLE_IMAGE_STRATEGY_TREE,
    ICET_SINGLE_IMAGE_STRATEGY_RADIXK,
    ICET_SINGLE_IMAGE_STRATEGY_RADIXKR,
};
#define NUM_SI_LIST (int)(sizeof(si_list)/sizeof(si_list[0]))

static const IceTEnum multi_list[] = {
    ICET_STRATEGY_DIRECT, ICET_STRATEGY_SPLIT, ICET_STRATEGY_REDUCE,
    ICET_STRATEGY_VTREE,
};
#define NUM_MULTI_LIST (int)(sizeof(multi_list)/sizeof(multi_list[0]))

/* A frame setting: SEQUENTIAL with each single-image strategy, then the
 * multi-tile ones (REDUCE with one single-image strategy by seed). */
#define NUM_FRAME_STRATEGIES (NUM_SI_LIST + NUM_MULTI_LIST)
static void use_strategy(int k, unsigned long long seed)
{
    if (k < NUM_SI_LIST) {
        icetStrategy(ICET_STRATEGY_SEQUENTIAL);
        icetSingleImageStrategy(si_list[k]);
    } else {
        icetStrategy(multi_list[k - NUM_SI_LIST]);
        icetSingleImageStrategy(si_list[seed % (unsigned long long)
                                        NUM_SI_LIST]);
    }
}

/* Backgrounds exact in both formats (k/255, premultiplied). */
static const float bg_clear[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
static const float bg_colored[4] = {
    64.0f/255.0f, 128.0f/255.0f, 32.0f/255.0f, 192.0f/255.0f
};

/* ---- tile layouts (columns of the image) ---- */

enum { LAYOUT_ONE, LAYOUT_HALVES, LAYOUT_HALVES_LAST, LAYOUT_THIRDS };
#define MAX_TILES 3

typedef struct {
    int num;
    int x0[MAX_TILES], w[MAX_TILES], display[MAX_TILES];
} tiles;

static void make_tiles(int layout, int width, int ranks, tiles *t)
{
    int k;
    if (layout != LAYOUT_ONE && ranks < (layout == LAYOUT_THIRDS ? 3 : 2)) {
        layout = LAYOUT_ONE;
    }
    t->num = 1;
    t->x0[0] = 0;
    t->w[0] = width;
    t->display[0] = 0;
    if (layout == LAYOUT_HALVES || layout == LAYOUT_HALVES_LAST) {
        t->num = 2;
        t->w[0] = width/2;
        t->x0[1] = width/2;
        t->w[1] = width - width/2;
        t->display[0] = layout == LAYOUT_HALVES ? 0 : ranks - 1;
        t->display[1] = layout == LAYOUT_HALVES ? 1 : ranks - 2;
    } else if (layout == LAYOUT_THIRDS) {
        t->num = 3;
        for (k = 0; k < 3; k++) {
            t->x0[k] = k*width/3;
            t->w[k] = (k + 1)*width/3 - t->x0[k];
        }
        t->display[0] = ranks - 1;
        t->display[1] = 0;
        t->display[2] = 1;
    }
}

static void set_tiles(const tiles *t, int height)
{
    int k;
    icetResetTiles();
    for (k = 0; k < t->num; k++) {
        icetAddTile(t->x0[k], 0, t->w[k], height, t->display[k]);
    }
}

static int my_tile(const tiles *t)
{
    int k;
    for (k = 0; k < t->num; k++) if (t->display[k] == th_rank()) return k;
    return -1;
}

/* ---- scenes ---- */

typedef struct {
    int n;
    ref_interval f[MAX_FRAGS];
    int zero;            /* holds a zero-length fragment (invalid input:
                            the pixel's result is unspecified) */
} pixel;

typedef struct {
    IceTEnum color_format;
    int width, height;
    int layout;
    int colored_bg;
    int across;          /* meetings only across ranks: consecutive
                            intervals on different ranks */
    int interlace;
    unsigned long long seed;
} early_case;

typedef struct {
    int width, height;
    pixel *px;
    int layers[MAX_RANKS];       /* L_r of every rank */
    /* this rank's buffers (NULL when L_r is 0) */
    unsigned char *color;
    float *depth2;               /* {front, back} per element */
    float *depth1;               /* the fronts: the late frame's depth */
} scene;

static void scene_free(scene *s)
{
    free(s->px);
    free(s->color);
    free(s->depth2);
    free(s->depth1);
    memset(s, 0, sizeof(*s));
}

/* This rank's buffers of the scene's pixels for layers[rank] layers. */
static int scene_buffers(scene *s, IceTEnum cf)
{
    const size_t cb = ref_color_bytes(cf);
    const int L = s->layers[th_rank()];
    const size_t elems = (size_t)(s->width*s->height)*(size_t)L;
    size_t e;
    int p;
    s->color = NULL;
    s->depth2 = NULL;
    s->depth1 = NULL;
    if (L == 0) return 1;
    s->color = malloc(cb*elems);
    s->depth2 = malloc(2*sizeof(float)*elems);
    s->depth1 = malloc(sizeof(float)*elems);
    if (!s->color || !s->depth2 || !s->depth1) return 0;
    for (p = 0; p < s->width*s->height; p++) {
        const size_t at = (size_t)p*(size_t)L;
        if (ref_export_intervals(cf, s->px[p].f, s->px[p].n, th_rank(), L, 1,
                                 s->color + cb*at, s->depth2 + 2*at) < 0) {
            return 0;
        }
    }
    for (e = 0; e < elems; e++) s->depth1[e] = s->depth2[2*e];
    return 1;
}

/* The scene's pixels (every rank the same), no buffers yet. */
static int scene_generate(const early_case *c, scene *s)
{
    const int ranks = th_size();
    ref_interval_spec spec;
    th_rng rng;
    int r, p, total = 0;
    memset(s, 0, sizeof(*s));
    s->width = c->width;
    s->height = c->height;
    s->px = calloc((size_t)(c->width*c->height), sizeof(pixel));
    if (!s->px || ranks > MAX_RANKS) return 0;
    th_rng_seed(&rng, c->seed);
    for (r = 0; r < ranks; r++) {
        /* L differs per rank; some rank may have none (NULL buffers) */
        s->layers[r] = c->across ? th_rng_range(&rng, 2, 4)
                                 : th_rng_range(&rng, 0, 4);
        total += s->layers[r];
    }
    if (total == 0) {
        s->layers[0] = 2;
        total = 2;
    }
    spec.color_format = c->color_format;
    spec.num_ranks = ranks;
    spec.max_layers = s->layers;
    spec.max_intervals = total < MAX_FRAGS ? total : MAX_FRAGS;
    spec.density = 0.85;
    spec.gap = c->across ? 0.15 : 0.25;
    spec.alternate = c->across;
    for (p = 0; p < c->width*c->height; p++) {
        s->px[p].n = ref_random_intervals(&rng, &spec, s->px[p].f);
    }
    return 1;
}

static int scene_make(const early_case *c, scene *s)
{
    return scene_generate(c, s) && scene_buffers(s, c->color_format);
}

/* ---- the reference's own helpers, on hand-made pixels ---- */

/* Consecutive fragments 1/16 long, meeting, of the ranks given (-1: a gap
 * of 1/16 instead); colours irrelevant here. */
static int hand_pixel(const int *ranks, int n, ref_interval *f)
{
    float z = 0.0f;
    int i, m = 0;
    for (i = 0; i < n; i++) {
        if (ranks[i] < 0) {
            z += 1.0f/16.0f;
            continue;
        }
        memset(f[m].color, 0, sizeof(f[m].color));
        f[m].color[3] = 1;
        f[m].front = z;
        f[m].back = z + 1.0f/16.0f;
        f[m].rank = ranks[i];
        z = f[m].back;
        m++;
    }
    return m;
}

static void reference_helpers(void)
{
    static const struct {
        int ranks[8], n, forced;
    } cases[] = {
        { { 0, 1, 0, 1 }, 4, 0 },           /* alternating: 2 groups */
        { { 0, 0 }, 2, 1 },                 /* a rank's own meet */
        { { 0, 1, 2 }, 3, 0 },              /* a path */
        { { 0, 1, 2, 0 }, 4, 1 },           /* odd cycle 0-1-2-0 */
        { { 0, 1, 2, 3, 0 }, 5, 0 },        /* even cycle */
        { { 0, 1, -1, 1, 2, -1, 2, 0 }, 8, 1 }, /* the cycle over gaps */
        { { 0, -1, 0 }, 3, 0 },             /* own, but a gap between */
    };
    ref_interval f[8];
    size_t i;
    th_config("early: reference helpers (ref_intervals_join_forced,"
              " ref_intervals_valid) on hand-made pixels");
    for (i = 0; i < sizeof(cases)/sizeof(cases[0]); i++) {
        const int n = hand_pixel(cases[i].ranks, cases[i].n, f);
        TH_CHECK(ref_intervals_join_forced(ICET_IMAGE_COLOR_RGBA_UBYTE, f, n)
                 == cases[i].forced, "case %d: join forced should be %d",
                 (int)i, cases[i].forced);
        TH_CHECK(ref_intervals_valid(ICET_IMAGE_COLOR_RGBA_UBYTE, f, n),
                 "case %d: should be valid", (int)i);
    }
    /* zero length, reversed, overlapping: not valid */
    {
        const int r[2] = { 0, 1 };
        int n = hand_pixel(r, 2, f);
        f[1].back = f[1].front;
        TH_CHECK(!ref_intervals_valid(ICET_IMAGE_COLOR_RGBA_UBYTE, f, n),
                 "a zero-length fragment passes as valid");
        n = hand_pixel(r, 2, f);
        f[0].back = 0.1f;
        TH_CHECK(!ref_intervals_valid(ICET_IMAGE_COLOR_RGBA_UBYTE, f, n),
                 "an overlap passes as valid");
        n = hand_pixel(r, 2, f);
        f[0].front = NAN;
        TH_CHECK(!ref_intervals_valid(ICET_IMAGE_COLOR_RGBA_UBYTE, f, n),
                 "a NaN front passes as valid");
    }
    th_config_end();
}

/* ---- checks ---- */

static double early_bound(IceTEnum cf, int n)
{
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        return n == 0 ? 1e-6 : (n - 0.5)/255.0 + 1e-6;
    }
    return n*ldexp(1.0, -21);
}

static double late_bound(IceTEnum cf, int n)
{
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        return n == 0 ? 1e-6 : 0.5/255.0 + 1e-6;
    }
    return n*ldexp(1.0, -21);
}

/* The late reference: the fronts as depths, raw colours. */
static void late_reference(IceTEnum cf, const ref_interval *f, int n,
                           const double bg[4], double out[4])
{
    unsigned char cols[MAX_FRAGS*16];
    float deps[MAX_FRAGS];
    const size_t cb = ref_color_bytes(cf);
    int i;
    for (i = 0; i < n && i < MAX_FRAGS; i++) {
        memcpy(cols + cb*(size_t)i, f[i].color, cb);
        deps[i] = f[i].front;
    }
    ref_blend_fragments(cf, cols, deps, n, bg, out);
}

static void got_color(IceTEnum cf, IceTImage img, int p, double out[4])
{
    int ch;
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        const IceTUByte *c = icetImageGetColorcub(img);
        for (ch = 0; ch < 4; ch++) out[ch] = c[4*p + ch]/255.0;
    } else {
        const IceTFloat *c = icetImageGetColorcf(img);
        for (ch = 0; ch < 4; ch++) out[ch] = c[4*p + ch];
    }
}

/* The fragments of a pixel, for a failure's report. */
static void print_pixel(IceTEnum cf, const pixel *q)
{
    int k;
    for (k = 0; k < q->n; k++) {
        const ref_interval *f = &q->f[k];
        if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
            fprintf(stderr, "  rank %d: [%.9g, %.9g] colour (%d %d %d %d)\n",
                    f->rank, f->front, f->back, f->color[0], f->color[1],
                    f->color[2], f->color[3]);
        } else {
            float v[4];
            memcpy(v, f->color, 16);
            fprintf(stderr, "  rank %d: [%a, %a] colour (%a %a %a %a)\n",
                    f->rank, f->front, f->back, v[0], v[1], v[2], v[3]);
        }
    }
}

/* A pixel whose result is unspecified (invalid input) is still written:
 * finite colour channels and depth in [0, 1]. */
static int written(const double got[4], const float *depth)
{
    int ch;
    for (ch = 0; ch < 4; ch++) {
        if (!(got[ch] >= 0.0 && got[ch] <= 1.0)) return 0;
    }
    return depth == NULL || (*depth >= 0.0f && *depth <= 1.0f);
}

/* Checks the tile pixels of img (tile columns x0 .. x0 + tw - 1); pixels
 * marked zero only for being written. */
static void check_tile(const early_case *c, const scene *s, IceTImage img,
                       const float bg[4], int x0, int tw, int early,
                       const char *what)
{
    const IceTEnum cf = c->color_format;
    const float *depth = icetImageGetDepthFormat(img) == ICET_IMAGE_DEPTH_FLOAT
                       ? icetImageGetDepthcf(img) : NULL;
    double bgd[4], worst = -1.0;
    int p, ch, bad = -1, bad_depth = -1, unwritten = -1;
    double bad_got[4] = { 0, 0, 0, 0 }, bad_want[4] = { 0, 0, 0, 0 };
    double bad_bound = 0.0;
    int bad_n = 0;
    for (ch = 0; ch < 4; ch++) bgd[ch] = bg[ch];
    TH_CHECK(depth != NULL, "%s: no depth in the result", what);
    for (p = 0; p < tw*c->height; p++) {
        const int g = (p/tw)*c->width + x0 + p % tw;
        const pixel *q = &s->px[g];
        double want[4], got[4], bound, err = 0.0;
        float front = 1.0f;
        int k;
        if (q->zero) {
            got_color(cf, img, p, got);
            if (!written(got, depth ? depth + p : NULL) && unwritten < 0) {
                unwritten = p;
            }
            continue;
        }
        if (early) ref_blend_intervals(cf, q->f, q->n, bgd, want);
        else late_reference(cf, q->f, q->n, bgd, want);
        bound = early ? early_bound(cf, q->n) : late_bound(cf, q->n);
        got_color(cf, img, p, got);
        for (ch = 0; ch < 4; ch++) {
            double d = fabs(got[ch] - want[ch]);
            if (!(d <= err)) err = d;      /* NaN sticks */
        }
        if (!(err <= bound) && (bad < 0 || !(err - bound <= worst))) {
            bad = p;
            worst = err - bound;
            memcpy(bad_got, got, sizeof(got));
            memcpy(bad_want, want, sizeof(want));
            bad_bound = bound;
            bad_n = q->n;
        }
        for (k = 0; k < q->n; k++) if (q->f[k].front < front) {
            front = q->f[k].front;
        }
        if (depth != NULL && !(depth[p] == front) && bad_depth < 0) {
            bad_depth = p;
        }
    }
    if (!TH_CHECK(bad < 0, "%s: tile pixel %d (of %d fragments) is (%.9g"
                  " %.9g %.9g %.9g), the reference (%.9g %.9g %.9g %.9g),"
                  " bound %.3g", what, bad, bad_n, bad_got[0], bad_got[1],
                  bad_got[2], bad_got[3], bad_want[0], bad_want[1],
                  bad_want[2], bad_want[3], bad_bound)) {
        print_pixel(cf, &s->px[(bad/tw)*c->width + x0 + bad % tw]);
    }
    TH_CHECK(bad_depth < 0, "%s: tile pixel %d has depth %.9g, not its"
             " front-most fragment's", what, bad_depth,
             bad_depth >= 0 && depth ? depth[bad_depth] : 0.0);
    if (!TH_CHECK(unwritten < 0, "%s: tile pixel %d, with a zero-length"
                  " fragment (unspecified result), is not written: colour"
                  " or depth outside [0, 1]", what, unwritten)) {
        print_pixel(cf, &s->px[(unwritten/tw)*c->width + x0
                               + unwritten % tw]);
    }
}

/* Sum over the ranks of this rank's ICET_LAYER_FRAGMENTS_BLENDED. */
static long long blended_sum(void)
{
    IceTInt mine = -1, all[MAX_RANKS];
    long long sum = 0;
    int r;
    icetGetIntegerv(ICET_LAYER_FRAGMENTS_BLENDED, &mine);
    icetCommAllgather(&mine, 1, ICET_INT, all);
    for (r = 0; r < th_size(); r++) {
        TH_CHECK(all[r] >= 0, "rank %d blended %d fragments", r,
                 (int)all[r]);
        sum += all[r];
    }
    return sum;
}

/* One frame of the scene and its checks; returns the fragments blended
 * over all ranks.  bad_rank (or -1) holds zero-length fragments: it must
 * raise ICET_INVALID_VALUE, the others nothing. */
static long long frame(const early_case *c, const scene *s, const tiles *t,
                       int early, int bad_rank)
{
    const float *bg = c->colored_bg ? bg_colored : bg_clear;
    const int L = s->layers[th_rank()];
    const int mine = my_tile(t);
    IceTImage img;
    if (early) icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    else icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);
    img = icetCompositeLayeredImage(L > 0 ? (const void *)s->color : NULL,
                                    L > 0 ? (early ? s->depth2 : s->depth1)
                                          : NULL,
                                    L, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(th_rank() == bad_rank ? ICET_INVALID_VALUE
                                              : ICET_NO_ERROR);
    if (mine < 0) {
        TH_CHECK(icetImageIsNull(img), "%s: a non-display rank got an image",
                 early ? "early" : "late");
    } else if (TH_CHECK(!icetImageIsNull(img), "%s: no image",
                        early ? "early" : "late")) {
        TH_CHECK_INT(icetImageGetWidth(img), t->w[mine]);
        TH_CHECK_INT(icetImageGetHeight(img), c->height);
        check_tile(c, s, img, bg, t->x0[mine], t->w[mine], early,
                   early ? "early" : "late");
    }
    return blended_sum();
}

/* The final blend is a pass of its own over fully merged lists: one
 * rank, DIRECT and VTREE (they decompress the merged image), or a
 * background that fills empty pixels (doc/layered.md: such frames keep the
 * two passes).  Otherwise the strategy's last merge of a piece blends in
 * the same pass and counts both of its inputs. */
static int final_blend_alone(int k, int colored_bg)
{
    IceTEnum strategy = k < NUM_SI_LIST ? ICET_STRATEGY_SEQUENTIAL
                                        : multi_list[k - NUM_SI_LIST];
    return th_size() == 1 || colored_bg || strategy == ICET_STRATEGY_DIRECT
        || strategy == ICET_STRATEGY_VTREE;
}

static void run_case(const early_case *c)
{
    scene s;
    tiles t;
    long long total = 0, chains = 0;
    int across = 0, forced = 0, invalid = -1, p, k;
    const int ok = scene_make(c, &s);
    for (p = 0; ok && p < c->width*c->height; p++) {
        total += s.px[p].n;
        chains += ref_interval_chains(c->color_format, s.px[p].f, s.px[p].n);
        across |= ref_intervals_meet_across(c->color_format, s.px[p].f,
                                            s.px[p].n);
        forced += ref_intervals_join_forced(c->color_format, s.px[p].f,
                                            s.px[p].n);
        if (invalid < 0 && !ref_intervals_valid(c->color_format, s.px[p].f,
                                                s.px[p].n)) {
            invalid = p;
        }
    }
    th_config("early scene %llu is valid input", c->seed);
    if (!TH_CHECK(ok && invalid < 0, "pixel %d of the scene is not valid"
                  " input (or the scene was not made)", invalid)
        && invalid >= 0) {
        print_pixel(c->color_format, &s.px[invalid]);
    }
    th_config_end();
    make_tiles(c->layout, c->width, th_size(), &t);
    TH_MODE(BLEND);
    icetSetColorFormat(c->color_format);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetDisable(ICET_ORDERED_COMPOSITE);
    if (c->interlace) icetEnable(ICET_INTERLACE_IMAGES);
    else icetDisable(ICET_INTERLACE_IMAGES);
    set_tiles(&t, c->height);
    for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
        long long early, late;
        const int alone = final_blend_alone(k, c->colored_bg);
        use_strategy(k, c->seed);
        th_config("early %s/%s %s %dx%d bg %s, %d tile(s)%s%s, seed %llu",
                  icetGetStrategyName(), icetGetSingleImageStrategyName(),
                  c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
                      ? "ubyte" : "float",
                  c->width, c->height,
                  c->colored_bg ? "coloured" : "transparent", t.num,
                  c->across ? ", meeting across ranks only" : "",
                  c->interlace ? ", interlaced" : "", c->seed);
        if (!TH_CHECK(ok, "scene not made")) {
            th_config_end();
            continue;
        }
        early = frame(c, &s, &t, 1, -1);
        late = frame(c, &s, &t, 0, -1);
        th_config_end();
        /* The counts in a configuration of their own, so that a wrong
         * count and a wrong colour are told apart. */
        th_config("early %s/%s seed %llu: ICET_LAYER_FRAGMENTS_BLENDED",
                  icetGetStrategyName(), icetGetSingleImageStrategyName(),
                  c->seed);
        TH_CHECK(late == total, "ICET_LAYER_FRAGMENTS_BLENDED: the late"
                 " frame's last stage blended %lld fragments, the scene has"
                 " %lld", late, total);
        TH_CHECK(early >= chains && early <= late,
                 "ICET_LAYER_FRAGMENTS_BLENDED: the early frame's last stage"
                 " blended %lld fragments: not in [%lld (every meeting pair"
                 " joined), %lld (late)]", early, chains, late);
        if (alone) {
            TH_CHECK(early == chains, "ICET_LAYER_FRAGMENTS_BLENDED: the"
                     " final blend is a pass of its own over merged lists,"
                     " in which every meeting pair is joined (%lld left),"
                     " yet it blended %lld fragments (late %lld)", chains,
                     early, late);
        }
        if (forced > 0) {
            TH_CHECK(early < late, "ICET_LAYER_FRAGMENTS_BLENDED: in %d"
                     " pixel(s) some meeting pair must be joined before the"
                     " last merge (a rank's own, or an odd cycle of ranks),"
                     " yet the early frame's last stage blended %lld"
                     " fragments, the late one %lld (%lld if every meeting"
                     " pair is joined)", forced, early, late, chains);
        }
        th_config_end();
    }
    if (c->across) {
        /* the scene is what it claims: meetings, none within a rank's own
         * list (which the encoder would join); from 3 ranks some pixel's
         * meetings close an odd cycle of ranks, so that early < late is
         * asserted where the last merge blends too */
        int within = 0;
        th_config("early scene %llu meets across ranks only", c->seed);
        for (p = 0; ok && p < c->width*c->height; p++) {
            for (k = 1; k < s.px[p].n; k++) {
                int j;
                for (j = k - 1; j >= 0 && s.px[p].f[j].rank
                                           != s.px[p].f[k].rank; j--) {
                }
                within += j >= 0 && s.px[p].f[k].front == s.px[p].f[j].back;
            }
        }
        TH_CHECK(th_size() < 2 || (across && within == 0), "across %d,"
                 " within %d", across, within);
        TH_CHECK(th_size() < 3 || forced > 0, "no pixel whose meetings close"
                 " an odd cycle of ranks");
        th_config_end();
    }
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
    icetDisable(ICET_INTERLACE_IMAGES);
    scene_free(&s);
}

/* ---- icetDrawFrame with a layered callback ---- */

static const void *draw_color;
static const float *draw_depth;
static int draw_layers, draw_calls;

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

static void draw_frame_case(IceTEnum cf)
{
    const early_case c = { cf, 6, 5, LAYOUT_ONE, 1, 0, 0, 71 };
    static const IceTEnum strategies[] = {
        ICET_STRATEGY_SEQUENTIAL, ICET_STRATEGY_REDUCE, ICET_STRATEGY_VTREE
    };
    const size_t bytes = ref_color_bytes(cf)*(size_t)(c.width*c.height);
    unsigned char *composited = malloc(bytes);
    scene s;
    tiles t;
    const int ok = scene_make(&c, &s);
    int k;
    make_tiles(c.layout, c.width, th_size(), &t);
    TH_MODE(BLEND);
    icetSetColorFormat(c.color_format);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    set_tiles(&t, c.height);
    TH_SINGLE_IMAGE(AUTOMATIC);
    for (k = 0; k < (int)(sizeof(strategies)/sizeof(strategies[0])); k++) {
        IceTImage img;
        const int L = s.layers[th_rank()];
        icetStrategy(strategies[k]);
        th_config("early icetDrawFrame, layered callback, %s, %s",
                  cf == ICET_IMAGE_COLOR_RGBA_UBYTE ? "ubyte" : "float",
                  icetGetStrategyName());
        if (!TH_CHECK(ok && composited != NULL, "scene not made")) {
            th_config_end();
            continue;
        }
        img = icetCompositeLayeredImage(L ? (const void *)s.color : NULL,
                                        L ? s.depth2 : NULL, L, NULL, NULL,
                                        NULL, bg_colored);
        TH_CHECK_NO_ICET_ERROR();
        if (th_rank() == 0 && TH_CHECK(!icetImageIsNull(img), "no image")) {
            memcpy(composited, icetImageGetColorConstVoid(img, NULL), bytes);
        }
        draw_color = s.color;
        draw_depth = s.depth2;
        draw_layers = L;
        draw_calls = 0;
        icetLayeredDrawCallback(draw_layered);
        img = icetDrawFrame(NULL, NULL, bg_colored);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK(draw_calls == 1, "callback called %d times", draw_calls);
        if (th_rank() == 0 && TH_CHECK(!icetImageIsNull(img), "no image")) {
            check_tile(&c, &s, img, bg_colored, 0, c.width, 1,
                       "icetDrawFrame");
            TH_CHECK(memcmp(composited, icetImageGetColorConstVoid(img, NULL),
                            bytes) == 0, "icetDrawFrame differs from"
                     " icetCompositeLayeredImage of the same buffers");
        } else if (th_rank() != 0) {
            TH_CHECK(icetImageIsNull(img), "non-display rank got an image");
        }
        icetLayeredDrawCallback(NULL);
        th_config_end();
    }
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
    free(composited);
    scene_free(&s);
}

/* ---- errors ---- */

/* A 2x1 frame of RGBA_FLOAT intervals: pixel 0 gets this rank's n0
 * fragments (colour c0[k], depths d0[2k], d0[2k+1]), pixel 1 one valid
 * fragment a rank (rank r: [0.05 + 0.1r, 0.1 + 0.1r], apart from every
 * other).  Checks, on rank 0, that the image is there and pixel 1 right,
 * and with check0 that pixel 0 is the late blend of every rank's pixel-0
 * fragments (as overlapping ones must be). */
#define ERR_MAX 4
typedef struct {
    int n0;
    float c0[ERR_MAX][4];
    float d0[2*ERR_MAX];
} err_input;

static IceTImage err_frame(const err_input *in, const float bg[4])
{
    const int rank = th_rank();
    const int L = (in->n0 > 1 ? in->n0 : 1);
    float color[2*ERR_MAX*4], depth[2*2*ERR_MAX];
    int l;
    memset(color, 0, sizeof(color));
    for (l = 0; l < 2*2*ERR_MAX; l++) depth[l] = NAN;
    for (l = 0; l < in->n0; l++) {
        memcpy(color + 4*l, in->c0[l], sizeof(in->c0[l]));
        depth[2*l] = in->d0[2*l];
        depth[2*l + 1] = in->d0[2*l + 1];
    }
    /* pixel 1, layer 0 */
    color[4*L + 0] = 0.125f;
    color[4*L + 1] = 0.0625f*(float)(rank % 4);
    color[4*L + 2] = 0.0f;
    color[4*L + 3] = 0.25f;
    depth[2*L] = 0.05f + 0.1f*(float)rank;
    depth[2*L + 1] = 0.1f + 0.1f*(float)rank;
    return icetCompositeLayeredImage(color, depth, L, NULL, NULL, NULL, bg);
}

/* The reference of pixel 1 of err_frame. */
static void err_pixel1(double out[4], const float bg[4])
{
    ref_interval f[MAX_RANKS];
    double bgd[4];
    int r, ch;
    for (ch = 0; ch < 4; ch++) bgd[ch] = bg[ch];
    for (r = 0; r < th_size(); r++) {
        float c[4];
        c[0] = 0.125f; c[1] = 0.0625f*(float)(r % 4); c[2] = 0.0f;
        c[3] = 0.25f;
        memcpy(f[r].color, c, 16);
        f[r].front = 0.05f + 0.1f*(float)r;
        f[r].back = 0.1f + 0.1f*(float)r;
        f[r].rank = r;
    }
    ref_blend_intervals(ICET_IMAGE_COLOR_RGBA_FLOAT, f, th_size(), bgd, out);
}

static void check_err_image(IceTImage img, const float bg[4],
                            const ref_interval *all0, int n_all0)
{
    double want[4], got[4];
    int ch;
    if (th_rank() != 0) return;
    if (!TH_CHECK(!icetImageIsNull(img), "no image on the display rank")) {
        return;
    }
    got_color(ICET_IMAGE_COLOR_RGBA_FLOAT, img, 1, got);
    err_pixel1(want, bg);
    for (ch = 0; ch < 4; ch++) {
        TH_CHECK(fabs(got[ch] - want[ch]) <= th_size()*ldexp(1.0, -21),
                 "pixel 1 channel %d: %.9g, reference %.9g", ch, got[ch],
                 want[ch]);
    }
    if (all0 != NULL) {
        double bgd[4];
        for (ch = 0; ch < 4; ch++) bgd[ch] = bg[ch];
        ref_blend_intervals(ICET_IMAGE_COLOR_RGBA_FLOAT, all0, n_all0, bgd,
                            want);
        got_color(ICET_IMAGE_COLOR_RGBA_FLOAT, img, 0, got);
        for (ch = 0; ch < 4; ch++) {
            TH_CHECK(fabs(got[ch] - want[ch]) <= n_all0*ldexp(1.0, -21),
                     "pixel 0 channel %d: %.9g, its fragments blended in"
                     " front order give %.9g", ch, got[ch], want[ch]);
        }
    }
}

static void set_err_frag(err_input *in, int k, float front, float back)
{
    in->c0[k][0] = 0.25f;
    in->c0[k][1] = 0.125f;
    in->c0[k][2] = 0.0f;
    in->c0[k][3] = 0.5f;
    in->d0[2*k] = front;
    in->d0[2*k + 1] = back;
}

/* Pixel 0 of an err_frame image, whose result is unspecified, is still
 * written (on rank 0; with check_depth its depth too). */
static void check_err_written(IceTImage img, int check_depth)
{
    double got[4];
    const float *depth = NULL;
    if (th_rank() != 0 || icetImageIsNull(img)) return;
    if (check_depth
        && icetImageGetDepthFormat(img) == ICET_IMAGE_DEPTH_FLOAT) {
        depth = icetImageGetDepthcf(img);
    }
    got_color(ICET_IMAGE_COLOR_RGBA_FLOAT, img, 0, got);
    TH_CHECK(written(got, depth), "pixel 0 (unspecified result) is not"
             " written: (%.9g %.9g %.9g %.9g), depth %.9g", got[0], got[1],
             got[2], got[3], depth ? depth[0] : 0.0);
}

/* One rank's list is bad (bad_rank's); the other ranks' are fine.  Kinds
 * from 6 on are zero-length fragments (front == back), invalid input. */
static void own_list_errors(int bad_rank)
{
    static const char *names[] = {
        "back before front", "NaN front", "NaN back", "front below 0",
        "back above 1", "overlap within the list",
        "zero length [.5, .5]", "zero length [-0, +0]", "zero length [1, 1]",
        "zero length meeting the fragment before it",
        "zero length meeting the fragment behind it",
        "zero length where two fragments of the list meet"
    };
    int kind, k;
    for (kind = 0; kind < (int)(sizeof(names)/sizeof(names[0])); kind++) {
        for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
            err_input in;
            IceTImage img;
            memset(&in, 0, sizeof(in));
            if (th_rank() == bad_rank) {
                switch (kind) {
                  case 0: in.n0 = 1; set_err_frag(&in, 0, 0.6f, 0.4f); break;
                  case 1: in.n0 = 1; set_err_frag(&in, 0, NAN, 0.5f); break;
                  case 2: in.n0 = 1; set_err_frag(&in, 0, 0.25f, NAN); break;
                  case 3: in.n0 = 1; set_err_frag(&in, 0, -0.25f, 0.5f);
                          break;
                  case 4: in.n0 = 1; set_err_frag(&in, 0, 0.5f, 1.5f); break;
                  case 5:
                    in.n0 = 2;
                    set_err_frag(&in, 0, 0.2f, 0.5f);
                    set_err_frag(&in, 1, 0.4f, 0.6f);
                    break;
                  case 6: in.n0 = 1; set_err_frag(&in, 0, 0.5f, 0.5f); break;
                  case 7: in.n0 = 1; set_err_frag(&in, 0, -0.0f, 0.0f);
                          break;
                  case 8: in.n0 = 1; set_err_frag(&in, 0, 1.0f, 1.0f); break;
                  case 9:
                    in.n0 = 2;
                    set_err_frag(&in, 0, 0.2f, 0.5f);
                    set_err_frag(&in, 1, 0.5f, 0.5f);
                    break;
                  case 10:
                    in.n0 = 2;
                    set_err_frag(&in, 0, 0.5f, 0.5f);
                    set_err_frag(&in, 1, 0.5f, 0.7f);
                    break;
                  default:
                    in.n0 = 3;
                    set_err_frag(&in, 0, 0.2f, 0.5f);
                    set_err_frag(&in, 1, 0.5f, 0.5f);
                    set_err_frag(&in, 2, 0.5f, 0.7f);
                    break;
                }
            }
            use_strategy(k, (unsigned long long)kind);
            th_config("early error: %s on rank %d, %s/%s", names[kind],
                      bad_rank, icetGetStrategyName(),
                      icetGetSingleImageStrategyName());
            img = err_frame(&in, bg_colored);
            TH_CHECK_ICET_ERROR(th_rank() == bad_rank ? ICET_INVALID_VALUE
                                                      : ICET_NO_ERROR);
            check_err_image(img, bg_colored, NULL, 0);
            /* the output depth is the front-most front: checked where
             * the input's depths are all in [0, 1] */
            check_err_written(img, kind != 1 && kind != 2 && kind != 3);
            th_config_end();
        }
    }
}

/* A zero-length fragment Z = (0,0,.5,.5) [.5,.5] of rank z at the depth
 * where X = (.25,0,0,.5) [.25,.5] and Y = (0,.25,0,.5) [.5,.75] of other
 * ranks meet (pixel 0 of err_frame).  Variants: 0: Z on rank 0, X and Y on
 * rank 1; 1: Z on rank 0, X on 1, Y on 2; 2: Z on the last rank, X and Y
 * on rank 0; 3: Z on rank 1, X on 0, Y on 2.  No merge order could place
 * Z exactly (X over Z over Y, or XY joined first with Z behind), which is
 * why zero-length fragments are invalid: rank z raises
 * ICET_INVALID_VALUE; the others may report the overlap that Z and a
 * joined XY seem to have (ICET_INVALID_VALUE) or nothing; every pixel is
 * written, pixel 1 right. */
static void zero_between_errors(int variant)
{
    const int last = th_size() - 1;
    const int need = (variant == 1 || variant == 3) ? 3 : 2;
    int z_rank, x_rank, y_rank, k;
    if (th_size() < need) return;
    switch (variant) {
      case 0: z_rank = 0; x_rank = 1; y_rank = 1; break;
      case 1: z_rank = 0; x_rank = 1; y_rank = 2; break;
      case 2: z_rank = last; x_rank = 0; y_rank = 0; break;
      default: z_rank = 1; x_rank = 0; y_rank = 2; break;
    }
    for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
        err_input in;
        IceTImage img;
        IceTEnum error;
        memset(&in, 0, sizeof(in));
        if (th_rank() == x_rank) {
            set_err_frag(&in, in.n0, 0.25f, 0.5f);
            in.c0[in.n0][0] = 0.25f; in.c0[in.n0][1] = 0.0f;
            in.c0[in.n0][2] = 0.0f; in.c0[in.n0][3] = 0.5f;
            in.n0++;
        }
        if (th_rank() == y_rank) {
            set_err_frag(&in, in.n0, 0.5f, 0.75f);
            in.c0[in.n0][0] = 0.0f; in.c0[in.n0][1] = 0.25f;
            in.c0[in.n0][2] = 0.0f; in.c0[in.n0][3] = 0.5f;
            in.n0++;
        }
        if (th_rank() == z_rank) {
            set_err_frag(&in, in.n0, 0.5f, 0.5f);
            in.c0[in.n0][0] = 0.0f; in.c0[in.n0][1] = 0.0f;
            in.c0[in.n0][2] = 0.5f; in.c0[in.n0][3] = 0.5f;
            in.n0++;
        }
        use_strategy(k, 1);
        if (x_rank == y_rank) {
            th_config("early error: zero-length fragment of rank %d where"
                      " fragments of rank %d meet, %s/%s", z_rank, x_rank,
                      icetGetStrategyName(),
                      icetGetSingleImageStrategyName());
        } else {
            th_config("early error: zero-length fragment of rank %d where"
                      " fragments of ranks %d and %d meet, %s/%s", z_rank,
                      x_rank, y_rank, icetGetStrategyName(),
                      icetGetSingleImageStrategyName());
        }
        img = err_frame(&in, bg_clear);
        error = icetGetError();
        if (th_rank() == z_rank) {
            TH_CHECK(error == ICET_INVALID_VALUE, "the rank with the"
                     " zero-length fragment: error 0x%X, want"
                     " ICET_INVALID_VALUE", (unsigned)error);
        } else {
            TH_CHECK(error == ICET_NO_ERROR || error == ICET_INVALID_VALUE,
                     "error 0x%X, want none or ICET_INVALID_VALUE",
                     (unsigned)error);
        }
        check_err_image(img, bg_clear, NULL, 0);
        check_err_written(img, 1);
        th_config_end();
    }
}

/* A random scene (valid) in which one rank's fragments are made zero
 * length (back := front) in about 40% of the pixels where it has any:
 * that rank raises ICET_INVALID_VALUE, no other rank anything (nothing
 * overlaps: each such fragment only leaves a gap behind it); the pixels
 * with one are written, all others within the bound as usual. */
static void zero_length_scene(const early_case *c)
{
    scene s;
    tiles t;
    th_rng rng;
    int bad_rank = -1, marked = 0, r, p, k;
    int ok = scene_generate(c, &s);
    for (r = 0; ok && r < th_size() && bad_rank < 0; r++) {
        const int cand = (int)((c->seed + (unsigned long long)r)
                               % (unsigned long long)th_size());
        for (p = 0; p < c->width*c->height && bad_rank < 0; p++) {
            for (k = 0; k < s.px[p].n; k++) {
                if (s.px[p].f[k].rank == cand) bad_rank = cand;
            }
        }
    }
    th_rng_seed(&rng, c->seed*7u + 1u);
    for (p = 0; ok && p < c->width*c->height; p++) {
        pixel *q = &s.px[p];
        int mine[MAX_FRAGS], m = 0;
        for (k = 0; k < q->n; k++) if (q->f[k].rank == bad_rank) mine[m++] = k;
        if (m > 0 && th_rng_unit(&rng) < 0.4) {
            ref_interval *f = &q->f[mine[th_rng_range(&rng, 0, m - 1)]];
            f->back = f->front;
            q->zero = 1;
            marked++;
        }
    }
    ok = ok && marked > 0 && scene_buffers(&s, c->color_format);
    make_tiles(c->layout, c->width, th_size(), &t);
    TH_MODE(BLEND);
    icetSetColorFormat(c->color_format);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetDisable(ICET_ORDERED_COMPOSITE);
    icetDisable(ICET_INTERLACE_IMAGES);
    set_tiles(&t, c->height);
    for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
        use_strategy(k, c->seed);
        th_config("early error: zero-length fragments of rank %d in %d"
                  " pixel(s) of a random %s scene (seed %llu, bg %s, %d"
                  " tile(s)), %s/%s", bad_rank, marked,
                  c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
                      ? "ubyte" : "float", c->seed,
                  c->colored_bg ? "coloured" : "transparent", t.num,
                  icetGetStrategyName(), icetGetSingleImageStrategyName());
        if (TH_CHECK(ok, "scene not made")) {
            (void)frame(c, &s, &t, 1, bad_rank);
        }
        th_config_end();
    }
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
    scene_free(&s);
}

/* Pixel 0: every rank's fragment [0.1r, 0.1r + 0.15] overlaps rank
 * r+1's (all_ranks), or only ranks 0 and the last hold one, [0, 0.3] and
 * [0.2, 0.5].  The fragments stay apart, blended in front order, and
 * every rank is told. */
static void overlap_across_ranks(int all_ranks)
{
    ref_interval all0[MAX_RANKS];
    const int last = th_size() - 1;
    int r, k, n0 = 0, mine = -1;
    if (th_size() < 2) return;
    for (r = 0; r < th_size(); r++) {
        float c[4] = { 0.0f, 0.0f, 0.0f, 0.375f };
        if (!all_ranks && r != 0 && r != last) continue;
        c[r % 3] = 0.25f;
        memcpy(all0[n0].color, c, 16);
        all0[n0].front = all_ranks ? 0.1f*(float)r : (r == 0 ? 0.0f : 0.2f);
        all0[n0].back = all_ranks ? 0.1f*(float)r + 0.15f
                                  : (r == 0 ? 0.3f : 0.5f);
        all0[n0].rank = r;
        if (r == th_rank()) mine = n0;
        n0++;
    }
    for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
        err_input in;
        IceTImage img;
        memset(&in, 0, sizeof(in));
        if (mine >= 0) {
            in.n0 = 1;
            memcpy(in.c0[0], all0[mine].color, 16);
            in.d0[0] = all0[mine].front;
            in.d0[1] = all0[mine].back;
        }
        use_strategy(k, 5);
        th_config("early error: overlap across %s, %s/%s",
                  all_ranks ? "every two ranks" : "ranks 0 and the last",
                  icetGetStrategyName(), icetGetSingleImageStrategyName());
        img = err_frame(&in, bg_clear);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        check_err_image(img, bg_clear, all0, n0);
        th_config_end();
    }
}

static void classic_draw(const IceTDouble *projection,
                         const IceTDouble *modelview,
                         const IceTFloat *background,
                         const IceTInt *readback, IceTImage result)
{
    (void)projection; (void)modelview; (void)background; (void)readback;
    (void)result;
    draw_calls++;
}

static void operation_errors(void)
{
    float color[4*2] = { 0.25f, 0.0f, 0.0f, 0.5f, 0.25f, 0.0f, 0.0f, 0.5f };
    float depth[2*2] = { 0.25f, 0.5f, 0.25f, 0.5f };
    IceTImage img;
    IceTInt value = 0;

    th_config("early error: Z_BUFFER with intervals, classic frames");
    icetResetTiles();
    icetAddTile(0, 0, 2, 1, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_SINGLE_IMAGE(AUTOMATIC);
    TH_COLOR(RGBA_FLOAT);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    icetGetIntegerv(ICET_DEPTH_FORMAT, &value);
    TH_CHECK(value == 0xD0F2, "ICET_DEPTH_FORMAT is 0x%X, set 0xD0F2",
             (unsigned)value);
    TH_CHECK_NO_ICET_ERROR();

    TH_MODE(Z_BUFFER);
    img = icetCompositeLayeredImage(color, depth, 1, NULL, NULL, NULL,
                                    bg_clear);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageIsNull(img), "Z_BUFFER intervals gave an image");
    draw_color = color;
    draw_depth = depth;
    draw_layers = 1;
    draw_calls = 0;
    icetLayeredDrawCallback(draw_layered);
    img = icetDrawFrame(NULL, NULL, bg_clear);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageIsNull(img) && draw_calls == 0, "Z_BUFFER intervals"
             " drawn: %d call(s), image %s", draw_calls,
             icetImageIsNull(img) ? "null" : "not null");
    icetLayeredDrawCallback(NULL);

    TH_MODE(BLEND);
    img = icetCompositeImage(color, depth, NULL, NULL, NULL, bg_clear);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageIsNull(img), "classic icetCompositeImage of intervals"
             " gave an image");
    TH_MODE(Z_BUFFER);
    img = icetCompositeImage(color, depth, NULL, NULL, NULL, bg_clear);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageIsNull(img), "classic Z_BUFFER frame of intervals gave"
             " an image");
    TH_MODE(BLEND);
    draw_calls = 0;
    icetDrawCallback(classic_draw);
    img = icetDrawFrame(NULL, NULL, bg_clear);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageIsNull(img) && draw_calls == 0, "classic icetDrawFrame"
             " of intervals: %d call(s), image %s", draw_calls,
             icetImageIsNull(img) ? "null" : "not null");
    icetDrawCallback(NULL);

    /* the format is still what was set */
    icetGetIntegerv(ICET_DEPTH_FORMAT, &value);
    TH_CHECK(value == 0xD0F2, "ICET_DEPTH_FORMAT is 0x%X after the errors",
             (unsigned)value);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
    th_config_end();
}

/* A DEPTH_FLOAT layered frame, then interval frames (one with an overlap
 * across ranks, one overflowing), then the DEPTH_FLOAT frame again: the
 * same bits, no error, the same fragment count. */
static void no_leftover_state(void)
{
    enum { W = 5, H = 4, L = 3 };
    float color[W*H*L*4], depth[W*H*L];
    float icolor[4*256], idepth[2*256];
    unsigned char first[W*H*16 + W*H*4];
    th_rng rng;
    int k, l, pass;
    th_rng_seed(&rng, 900u + (unsigned)th_rank());
    ref_random_layers(&rng, ICET_IMAGE_COLOR_RGBA_FLOAT, W, H, L, 0.8, color,
                      depth);
    for (l = 0; l < 256; l++) {
        icolor[4*l] = 0.001f; icolor[4*l + 1] = 0.0f; icolor[4*l + 2] = 0.0f;
        icolor[4*l + 3] = 0.002f;
        /* overlapping the other ranks' */
        idepth[2*l] = (float)l/512.0f;
        idepth[2*l + 1] = (float)(l + 1)/512.0f + 0.01f*(float)th_rank();
        if (idepth[2*l + 1] > 1.0f) idepth[2*l + 1] = 1.0f;
    }
    for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
        long long count0 = 0;
        use_strategy(k, 3);
        th_config("early: no state left for DEPTH_FLOAT frames, %s/%s",
                  icetGetStrategyName(), icetGetSingleImageStrategyName());
        TH_MODE(BLEND);
        TH_COLOR(RGBA_FLOAT);
        icetDisable(ICET_COMPOSITE_ONE_BUFFER);
        for (pass = 0; pass < 2; pass++) {
            IceTImage img;
            icetResetTiles();
            icetAddTile(0, 0, W, H, 0);
            icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
            img = icetCompositeLayeredImage(color, depth, L, NULL, NULL,
                                            NULL, bg_colored);
            TH_CHECK_NO_ICET_ERROR();
            if (th_rank() == 0 && TH_CHECK(!icetImageIsNull(img),
                                           "no image")) {
                if (pass == 0) {
                    memcpy(first, icetImageGetColorcf(img), W*H*16);
                    memcpy(first + W*H*16, icetImageGetDepthcf(img), W*H*4);
                } else {
                    TH_CHECK(memcmp(first, icetImageGetColorcf(img), W*H*16)
                             == 0 && memcmp(first + W*H*16,
                                            icetImageGetDepthcf(img), W*H*4)
                             == 0, "the DEPTH_FLOAT frame changed after"
                             " interval frames");
                }
            }
            if (pass == 0) {
                count0 = blended_sum();
            } else {
                TH_CHECK_INT(blended_sum(), count0);
            }
            if (pass == 1) break;
            /* interval frames that leave findings behind */
            icetResetTiles();
            icetAddTile(0, 0, 1, 1, 0);
            icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
            img = icetCompositeLayeredImage(icolor, idepth, 1, NULL, NULL,
                                            NULL, bg_clear);
            /* overlapping across ranks from 2 ranks: the code is
             * overlap_across_ranks()'s to check */
            (void)icetGetError();
            img = icetCompositeLayeredImage(icolor, idepth, 255, NULL, NULL,
                                            NULL, bg_clear);
            (void)img;
            /* own list overlaps at every rank (backs reach over the next
             * front from rank 1 on), overflows at >= 2 ranks */
            TH_CHECK_ICET_ERROR(th_size() >= 2 || th_rank() > 0
                                ? ICET_INVALID_VALUE : ICET_NO_ERROR);
        }
        th_config_end();
    }
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
}

static void errors(void)
{
    static const early_case zero_scenes[] = {
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 7, 5, LAYOUT_ONE, 0, 0, 0, 201 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 6, 4, LAYOUT_HALVES, 1, 0, 0, 202 },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 6, 4, LAYOUT_HALVES_LAST, 0, 1, 0,
          203 },
    };
    int variant;
    size_t i;
    if (th_size() > 4) return;
    icetDiagnostics(ICET_DIAG_OFF);
    TH_MODE(BLEND);
    TH_COLOR(RGBA_FLOAT);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetResetTiles();
    icetAddTile(0, 0, 2, 1, 0);
    own_list_errors(0);
    if (th_size() > 1) own_list_errors(th_size() - 1);
    for (variant = 0; variant < 4; variant++) zero_between_errors(variant);
    overlap_across_ranks(1);
    overlap_across_ranks(0);
    operation_errors();
    no_leftover_state();
    for (i = 0; i < sizeof(zero_scenes)/sizeof(zero_scenes[0]); i++) {
        zero_length_scene(&zero_scenes[i]);
    }
    icetDiagnostics(ICET_DIAG_FULL);
}

/* ---- the overflow rule after early blending ---- */

/* Every rank holds `per_rank` intervals of one pixel.  fits: one chain of
 * per_rank*ranks meeting intervals, dealt round-robin (so no rank's own
 * fragments meet): 400 and more fragments that join into one, no error.
 * Otherwise only ranks 0 and 1 hold 200 each, alternating, of which the
 * first 100 pairs meet and the rest have gaps: 300 after joining, more
 * than 255: the error on every rank, and the front-most 255 (the 100
 * pairs and 155 singles, 355 fragments) kept. */
static void overflow_frame(IceTEnum cf, int fits, int k)
{
    enum { PER_RANK = 200 };
    const int ranks = th_size(), rank = th_rank();
    const size_t cb = ref_color_bytes(cf);
    const int n_all = fits ? PER_RANK*ranks : 2*PER_RANK;
    ref_interval *all = malloc(sizeof(ref_interval)*(size_t)n_all);
    unsigned char *color = malloc(cb*PER_RANK);
    float *depth = malloc(2*sizeof(float)*PER_RANK);
    double bgd[4] = { 0, 0, 0, 0 }, want[4], cut[4], got[4];
    int i, l = 0, kept = n_all, ch;
    long long blended = -1;
    IceTImage img;
    use_strategy(k, (unsigned long long)(fits + 2*(int)cb));
    th_config("early overflow rule: %s, %s, %s/%s",
              fits ? "2+ ranks x 200 meeting, fits after joining"
                   : "300 after joining, overflows",
              cf == ICET_IMAGE_COLOR_RGBA_UBYTE ? "ubyte" : "float",
              icetGetStrategyName(), icetGetSingleImageStrategyName());
    if (!TH_CHECK(all && color && depth, "out of memory")) {
        goto counts;
    }
    {
        float z = 0.0f;
        for (i = 0; i < n_all; i++) {
            ref_interval *f = &all[i];
            memset(f->color, 0, sizeof(f->color));
            if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
                f->color[0] = (unsigned char)(i % 3);
                f->color[2] = 1;
                f->color[3] = 3;
            } else {
                float c[4];
                c[0] = 0.001f*(float)(i % 3); c[1] = 0.0005f; c[2] = 0.0f;
                c[3] = 0.002f;
                memcpy(f->color, c, 16);
            }
            f->rank = fits ? i % ranks : i % 2;
            if (fits) {
                f->front = (float)i/(float)n_all;
                f->back = (float)(i + 1)/(float)n_all;
            } else {
                /* 1/1024 steps: exact floats */
                f->front = z;
                f->back = z + 1.0f/1024.0f;
                /* the pair (2j, 2j+1) meets for j < 100; gaps elsewhere */
                z = (i % 2 == 0 && i < 200) ? f->back
                                            : f->back + 1.0f/2048.0f;
            }
        }
    }
    if (!fits) kept = 355;
    if (fits || rank < 2) {
        for (i = 0; i < n_all; i++) {
            if (all[i].rank != rank) continue;
            memcpy(color + cb*(size_t)l, all[i].color, cb);
            depth[2*l] = all[i].front;
            depth[2*l + 1] = all[i].back;
            l++;
        }
    }
    TH_MODE(BLEND);
    icetSetColorFormat(cf);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    icetResetTiles();
    icetAddTile(0, 0, 1, 1, 0);
    img = icetCompositeLayeredImage(l ? (const void *)color : NULL,
                                    l ? depth : NULL, l, NULL, NULL, NULL,
                                    bg_clear);
    TH_CHECK_ICET_ERROR(fits ? ICET_NO_ERROR : ICET_INVALID_VALUE);
    blended = blended_sum();
    ref_blend_intervals(cf, all, n_all, bgd, want);
    ref_blend_intervals(cf, all, kept, bgd, cut);
    if (rank == 0 && TH_CHECK(!icetImageIsNull(img), "no image")) {
        const double bound = early_bound(cf, kept);
        got_color(cf, img, 0, got);
        for (ch = 0; ch < 4; ch++) {
            TH_CHECK(fabs(got[ch] - cut[ch]) <= bound, "channel %d: %.9g,"
                     " the reference of the front-most %d is %.9g (of all"
                     " %d: %.9g), bound %.3g", ch, got[ch], kept, cut[ch],
                     n_all, want[ch], bound);
        }
        if (!fits && cf == ICET_IMAGE_COLOR_RGBA_FLOAT) {
            /* the cut is visible: the check above can tell */
            TH_CHECK(fabs(want[3] - cut[3]) > 100.0*bound, "cut %.9g, all"
                     " %.9g", cut[3], want[3]);
        }
    }
counts:
    th_config_end();
    th_config("early overflow rule: %s, %s, %s/%s:"
              " ICET_LAYER_FRAGMENTS_BLENDED", fits ? "fits" : "overflows",
              cf == ICET_IMAGE_COLOR_RGBA_UBYTE ? "ubyte" : "float",
              icetGetStrategyName(), icetGetSingleImageStrategyName());
    /* one pixel: every fragment joined, or the 255 kept */
    TH_CHECK(blended == (fits ? 1 : 255), "ICET_LAYER_FRAGMENTS_BLENDED:"
             " the last stage blended %lld fragments, want %d", blended,
             fits ? 1 : 255);
    th_config_end();
    free(all);
    free(color);
    free(depth);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);  /* one depth again */
}

static void overflow_rule(void)
{
    int k, f;
    icetDiagnostics(ICET_DIAG_OFF);
    for (f = 0; f < 2; f++) {
        const IceTEnum cf = f ? ICET_IMAGE_COLOR_RGBA_UBYTE
                              : ICET_IMAGE_COLOR_RGBA_FLOAT;
        for (k = 0; k < NUM_FRAME_STRATEGIES; k++) {
            overflow_frame(cf, 1, k);
            if (th_size() >= 2) overflow_frame(cf, 0, k);
        }
    }
    icetDiagnostics(ICET_DIAG_FULL);
}

int t_early_blend(void)
{
    static const early_case cases[] = {
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 7, 5, LAYOUT_ONE, 0, 0, 0, 101 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 8, 4, LAYOUT_HALVES_LAST, 1, 0, 1,
          102 },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 9, 4, LAYOUT_THIRDS, 1, 0, 0, 103 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 6, 5, LAYOUT_HALVES, 0, 0, 0, 104 },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 6, 4, LAYOUT_ONE, 1, 1, 0, 105 },
        { ICET_IMAGE_COLOR_RGBA_UBYTE, 6, 3, LAYOUT_HALVES, 0, 1, 1, 106 },
        { ICET_IMAGE_COLOR_RGBA_FLOAT, 5, 4, LAYOUT_HALVES_LAST, 0, 1, 0,
          107 },
    };
    IceTContext context = icetCreateContext(th_comm());
    size_t i;
    if (th_size() > MAX_RANKS) {
        th_config("early blending: at most %d ranks", MAX_RANKS);
        TH_CHECK(0, "%d ranks", th_size());
        th_config_end();
    } else {
        reference_helpers();
        for (i = 0; i < sizeof(cases)/sizeof(cases[0]); i++) {
            run_case(&cases[i]);
        }
        draw_frame_case(ICET_IMAGE_COLOR_RGBA_FLOAT);
        draw_frame_case(ICET_IMAGE_COLOR_RGBA_UBYTE);
        errors();
        overflow_rule();
    }
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
