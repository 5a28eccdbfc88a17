/* ranks: 1 2 4 */
/* t_ubyte_rounding.c - how far RGBA_UBYTE blending lands from the exact
 * blend, measured through real frames (doc/compatibility.md, "UBYTE
 * blending rounds to nearest").
 *
 * Random premultiplied UBYTE fragments (alpha 1..255 or faint, 1..32;
 * each colour channel 0..alpha) are composited by the library and the
 * display rank compares every channel of every covered pixel, in units of
 * one byte step (LSB), with
 *   - the exact blend: doubles, acc = c/255 + (1 - a/255)*acc back to
 *     front from transparent black, times 255;
 *   - IceT 2.2's byte "over" written plainly: acc = acc*(255 - a)/255 + c
 *     per channel in integers, the division truncated, back to front.
 * It prints the maximum and mean error of both, and how often and by how
 * much the library's bytes differ from the truncating ones.
 *
 * Layered frames (icetCompositeLayeredImage, SEQUENTIAL with the default
 * single-image strategy and with radix-k, whose last merge blends as it
 * merges): up to 16 fragments a pixel in all, dealt to random ranks with
 * distinct depths.  The blend is float, rounded once, so the bound
 * asserted is 0.5 + (4n + 2)*2^-24*255 for n fragments (at most four float
 * roundings of values <= 1 a fragment, none amplified since 1 - a <= 1,
 * plus the widening and the final scale): 0.5010 at n = 16.
 *
 * Classic frames (icetCompositeImage, BLEND, ordered, SEQUENTIAL with
 * every single-image strategy): one pixel a rank, an eighth of them
 * transparent.  Each blend of two pixels rounds once, by at most c =
 * 127/255: at 2 ranks the result must be front + round(back*(255 - a)/255),
 * clamped, bit for bit, hence within c of exact.  Blending composites
 * carries their errors on: A over B is off by at most eA_colour +
 * eA_alpha + eB + c (the back colour, <= 255, multiplies the error of A's
 * alpha; 1 - a <= 1 scales eB; the clamp only moves towards the exact
 * value, which is <= 255).  Over the worst association of n images that
 * is (2^(n-1) - 1)*c, the bound asserted: 0, c, 7c = 3.49 at 1, 2, 4
 * ranks. */

#include "harness.h"

#include <IceT.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 128
#define H 128
#define NPIX (W*H)
#define MAX_TOTAL 16          /* fragments a pixel, all ranks together */

typedef struct {
    unsigned char c[4];
    float depth;
} ufrag;

/* One frame's data, the same on every rank: per pixel the merged list
 * (front first) and the rank that owns each fragment. */
typedef struct {
    int total[NPIX];
    ufrag frag[NPIX][MAX_TOTAL];
    int owner[NPIX][MAX_TOTAL];
} scene;

typedef struct {
    double max_round, sum_round;    /* library against exact */
    double max_trunc, sum_trunc;    /* truncating blend against exact */
    long long channels, differ;     /* channels; library != truncating */
    int max_differ;
} stats;

static void random_fragment(th_rng *rng, int max_alpha, ufrag *f)
{
    int a = th_rng_range(rng, 1, max_alpha), i;
    for (i = 0; i < 3; i++) f->c[i] = (unsigned char)th_rng_range(rng, 0, a);
    f->c[3] = (unsigned char)a;
}

/* Exact and truncating blends of n fragments, front first. */
static void exact_blend(const ufrag *f, int n, double out[4])
{
    int i, k;
    for (k = 0; k < 4; k++) out[k] = 0.0;
    for (i = n - 1; i >= 0; i--) {
        const double keep = 1.0 - f[i].c[3]/255.0;
        for (k = 0; k < 4; k++) out[k] = f[i].c[k]/255.0 + keep*out[k];
    }
    for (k = 0; k < 4; k++) out[k] *= 255.0;
}

static void truncating_blend(const ufrag *f, int n, unsigned out[4])
{
    int i, k;
    for (k = 0; k < 4; k++) out[k] = 0;
    for (i = n - 1; i >= 0; i--) {
        for (k = 0; k < 4; k++) {
            out[k] = (out[k]*(255u - f[i].c[3])/255u + f[i].c[k]) & 0xFFu;
        }
    }
}

static void add_pixel(stats *s, const unsigned char *got, const ufrag *f,
                      int n)
{
    double exact[4];
    unsigned trunc[4];
    int k;
    exact_blend(f, n, exact);
    truncating_blend(f, n, trunc);
    for (k = 0; k < 4; k++) {
        const double er = fabs(got[k] - exact[k]);
        const double et = fabs(trunc[k] - exact[k]);
        const int d = abs((int)got[k] - (int)trunc[k]);
        if (er > s->max_round) s->max_round = er;
        if (et > s->max_trunc) s->max_trunc = et;
        s->sum_round += er;
        s->sum_trunc += et;
        s->channels++;
        if (d != 0) s->differ++;
        if (d > s->max_differ) s->max_differ = d;
    }
}

static void report(const char *what, const stats *s)
{
    if (th_rank() != 0 || s->channels == 0) return;
    printf("ubyte_rounding: %s: rounded max %.4f mean %.4f LSB;"
           " truncating max %.4f mean %.4f LSB; bytes differing from"
           " truncation %.1f%%, by up to %d\n",
           what, s->max_round, s->sum_round/(double)s->channels,
           s->max_trunc, s->sum_trunc/(double)s->channels,
           100.0*(double)s->differ/(double)s->channels, s->max_differ);
    fflush(stdout);
}

static void one_tile(void)
{
    icetResetTiles();
    icetAddTile(0, 0, W, H, 0);
}

/* ---- Layered ------------------------------------------------------------ */

/* Deals 0..per_rank fragments of each pixel to each rank, in a random
 * interleaving of depths. */
static void make_layered(scene *sc, unsigned long long seed, int per_rank,
                         int max_alpha)
{
    const int n = th_size();
    th_rng rng;
    int p, r, i;
    th_rng_seed(&rng, seed);
    for (p = 0; p < NPIX; p++) {
        int t = 0;
        for (r = 0; r < n; r++) {
            int count = th_rng_range(&rng, 0, per_rank);
            for (i = 0; i < count; i++) sc->owner[p][t++] = r;
        }
        for (i = t - 1; i > 0; i--) {            /* shuffle the owners */
            int j = th_rng_range(&rng, 0, i), tmp = sc->owner[p][i];
            sc->owner[p][i] = sc->owner[p][j];
            sc->owner[p][j] = tmp;
        }
        sc->total[p] = t;
        for (i = 0; i < t; i++) {
            random_fragment(&rng, max_alpha, &sc->frag[p][i]);
            sc->frag[p][i].depth = (float)(i + 1)/(float)(t + 1);
        }
    }
}

static void layered_case(scene *sc, IceTEnum si, const char *si_name,
                         int max_alpha, unsigned long long seed)
{
    const int n = th_size(), me = th_rank();
    const int per_rank = MAX_TOTAL/n;
    const double bound = 0.5 + (4.0*MAX_TOTAL + 2.0)*ldexp(1.0, -24)*255.0;
    unsigned char *color;
    float *depth;
    stats s;
    IceTImage image;
    char what[120];
    int p, i;

    snprintf(what, sizeof(what), "layered %d ranks x %d layers, alpha"
             " 1..%d, %s", n, per_rank, max_alpha, si_name);
    th_config("%s", what);
    memset(&s, 0, sizeof(s));
    make_layered(sc, seed, per_rank, max_alpha);
    color = calloc((size_t)NPIX*(size_t)per_rank, 4);
    depth = calloc((size_t)NPIX*(size_t)per_rank, sizeof(float));
    if (!TH_CHECK(color != NULL && depth != NULL, "out of memory")) {
        free(color);
        free(depth);
        th_config_end();
        return;
    }
    for (p = 0; p < NPIX; p++) {
        int l = 0;
        for (i = 0; i < sc->total[p]; i++) {
            if (sc->owner[p][i] != me) continue;
            memcpy(color + 4*((size_t)p*per_rank + l), sc->frag[p][i].c, 4);
            depth[(size_t)p*per_rank + l] = sc->frag[p][i].depth;
            l++;
        }
        /* The slots left are empty: alpha 0 (calloc). */
    }

    TH_COLOR(RGBA_UBYTE);
    TH_DEPTH(FLOAT);
    TH_MODE(BLEND);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetSingleImageStrategy(si);
    one_tile();
    image = icetCompositeLayeredImage(color, depth, per_rank, NULL, NULL,
                                      NULL, NULL);
    TH_CHECK_NO_ICET_ERROR();
    if (me == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
        const unsigned char *got = icetImageGetColorcub(image);
        TH_CHECK(got != NULL, "no colour");
        for (p = 0; got != NULL && p < NPIX; p++) {
            if (sc->total[p] == 0) {
                static const unsigned char zero[4] = { 0, 0, 0, 0 };
                TH_CHECK_BYTES(got + 4*p, zero, 4);
                continue;
            }
            add_pixel(&s, got + 4*p, sc->frag[p], sc->total[p]);
        }
        TH_CHECK(s.max_round <= bound, "%s: rounded blend off by %.4f LSB,"
                 " bound %.4f", what, s.max_round, bound);
    }
    report(what, &s);
    free(color);
    free(depth);
    th_config_end();
}

/* ---- Classic ------------------------------------------------------------ */

/* front + round(back*(255 - a)/255), clamped: the documented byte over. */
static unsigned char round_over(unsigned front, unsigned back, unsigned a)
{
    unsigned v = front + (back*(255u - a) + 127u)/255u;
    return (unsigned char)(v > 255u ? 255u : v);
}

static void classic_case(IceTEnum si, const char *si_name, int max_alpha,
                         unsigned long long seed)
{
    const int n = th_size(), me = th_rank();
    /* (1e-9: the double reference's own rounding) */
    const double bound = 1e-9 + (ldexp(1.0, n - 1) - 1.0)*127.0/255.0;
    unsigned char *pixels;             /* pixel p of rank r at p*n + r */
    int *order = malloc(sizeof(int)*(size_t)n);
    unsigned char *mine = malloc(4*(size_t)NPIX);
    th_rng rng;
    stats s;
    IceTImage image;
    char what[120];
    int p, r, i;

    snprintf(what, sizeof(what), "classic %d ranks, alpha 1..%d, %s", n,
             max_alpha, si_name);
    th_config("%s", what);
    memset(&s, 0, sizeof(s));
    pixels = malloc(4*(size_t)NPIX*(size_t)n);
    if (!TH_CHECK(pixels != NULL && order != NULL && mine != NULL,
                  "out of memory")) {
        free(pixels);
        free(order);
        free(mine);
        th_config_end();
        return;
    }
    th_rng_seed(&rng, seed);
    for (r = 0; r < n; r++) order[r] = r;
    for (r = n - 1; r > 0; r--) {
        int j = th_rng_range(&rng, 0, r), tmp = order[r];
        order[r] = order[j];
        order[j] = tmp;
    }
    for (p = 0; p < NPIX*n; p++) {
        ufrag f;
        if (th_rng_range(&rng, 0, 7) == 0) {
            memset(pixels + 4*p, 0, 4);
            continue;
        }
        random_fragment(&rng, max_alpha, &f);
        memcpy(pixels + 4*p, f.c, 4);
    }
    for (p = 0; p < NPIX; p++) memcpy(mine + 4*p, pixels + 4*(p*n + me), 4);

    TH_COLOR(RGBA_UBYTE);
    TH_DEPTH(NONE);
    TH_MODE(BLEND);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetSingleImageStrategy(si);
    icetCompositeOrder(order);
    icetEnable(ICET_ORDERED_COMPOSITE);
    one_tile();
    image = icetCompositeImage(mine, NULL, NULL, NULL, NULL, NULL);
    TH_CHECK_NO_ICET_ERROR();
    if (me == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
        const unsigned char *got = icetImageGetColorcub(image);
        TH_CHECK(got != NULL, "no colour");
        for (p = 0; got != NULL && p < NPIX; p++) {
            ufrag stack[16];
            int m = 0;
            for (i = 0; i < n && i < 16; i++) {
                const unsigned char *c = pixels + 4*(p*n + order[i]);
                if (c[3] == 0) continue;   /* transparent: not active */
                memcpy(stack[m].c, c, 4);
                stack[m].depth = 0.0f;
                m++;
            }
            if (m == 0) continue;
            add_pixel(&s, got + 4*p, stack, m);
            if (n == 2 && m == 2) {
                unsigned char want[4];
                int k;
                for (k = 0; k < 4; k++) {
                    want[k] = round_over(stack[0].c[k], stack[1].c[k],
                                         stack[0].c[3]);
                }
                TH_CHECK_BYTES(got + 4*p, want, 4);
            }
        }
        TH_CHECK(s.max_round <= bound, "%s: rounded blend off by %.4f LSB,"
                 " bound %.4f", what, s.max_round, bound);
    }
    report(what, &s);
    icetDisable(ICET_ORDERED_COMPOSITE);
    free(pixels);
    free(order);
    free(mine);
    th_config_end();
}

int t_ubyte_rounding(void)
{
    static const struct { IceTEnum si; const char *name; } sis[] = {
        { ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC, "automatic" },
        { ICET_SINGLE_IMAGE_STRATEGY_BSWAP, "bswap" },
        { ICET_SINGLE_IMAGE_STRATEGY_TREE, "tree" },
        { ICET_SINGLE_IMAGE_STRATEGY_RADIXK, "radix-k" },
        { ICET_SINGLE_IMAGE_STRATEGY_RADIXKR, "radix-kr" },
        { ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING, "bswap-folding" },
    };
    static const int alphas[] = { 255, 32 };
    IceTContext context = icetCreateContext(th_comm());
    scene *sc = malloc(sizeof(scene));
    int a, i;

    if (!TH_CHECK(sc != NULL, "out of memory")) {
        icetDestroyContext(context);
        return 0;
    }
    for (a = 0; a < 2; a++) {
        layered_case(sc, sis[0].si, sis[0].name, alphas[a], 1300ull + a);
        layered_case(sc, sis[3].si, sis[3].name, alphas[a], 1300ull + a);
    }
    for (a = 0; a < 2; a++) {
        for (i = 0; i < (int)(sizeof(sis)/sizeof(sis[0])); i++) {
            classic_case(sis[i].si, sis[i].name, alphas[a], 1400ull + a);
        }
    }
    free(sc);
    icetDestroyContext(context);
    return 0;
}
