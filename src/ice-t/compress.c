/* compress.c - active-pixel encoding: full images (or pixel ranges of
 * them, or a region of one placed in a larger image) to sparse images.
 *
 * One instantiation of compress_body.h per colour format x mode, so that the
 * activity test and the record layout are constants in every loop.
 * Sparse records hold colour then depth in Z_BUFFER mode and colour only in
 * BLEND mode (the sparse image's depth format is then DEPTH_NONE).
 */

#include "sparse_records.h"
#include "layered_private.h"

#include <IceTDevImage.h>
#include <IceTDevTiming.h>

/* ---- Instantiations ---------------------------------------------------- */

#define ICETC_Z_ACTIVE(cp, dp) (icetLoadF32(dp) < 1.0f)

#define ICETC_FUNCTION      icetCompressZUByte
#define ICETC_COLOR_BYTES   4
#define ICETC_DEPTH_BYTES   4
#define ICETC_ACTIVE(cp, dp) ICETC_Z_ACTIVE(cp, dp)
#include "compress_body.h"

#define ICETC_FUNCTION      icetCompressZFloat
#define ICETC_COLOR_BYTES   16
#define ICETC_DEPTH_BYTES   4
#define ICETC_ACTIVE(cp, dp) ICETC_Z_ACTIVE(cp, dp)
#include "compress_body.h"

#define ICETC_FUNCTION      icetCompressZRGBFloat
#define ICETC_COLOR_BYTES   12
#define ICETC_DEPTH_BYTES   4
#define ICETC_ACTIVE(cp, dp) ICETC_Z_ACTIVE(cp, dp)
#include "compress_body.h"

#define ICETC_FUNCTION      icetCompressZDepthOnly
#define ICETC_COLOR_BYTES   0
#define ICETC_DEPTH_BYTES   4
#define ICETC_ACTIVE(cp, dp) ICETC_Z_ACTIVE(cp, dp)
#include "compress_body.h"

#define ICETC_FUNCTION      icetCompressBlendUByte
#define ICETC_COLOR_BYTES   4
#define ICETC_DEPTH_BYTES   0
#define ICETC_ACTIVE(cp, dp) ((cp)[3] != 0)
#include "compress_body.h"

#define ICETC_FUNCTION      icetCompressBlendFloat
#define ICETC_COLOR_BYTES   16
#define ICETC_DEPTH_BYTES   0
#define ICETC_ACTIVE(cp, dp) (icetLoadF32((cp) + 12) != 0.0f)
#include "compress_body.h"

#undef ICETC_Z_ACTIVE

/* ---- Layered instantiations ---------------------------------------------
 *
 * The source is the caller's fragment buffers: element p*L + l is layer l
 * of pixel p.  A fragment is empty iff its alpha is exactly 0; a pixel's
 * fragments count up to the first empty one, and nothing after it is
 * read.  The depths read are checked as they are read (finite, in [0, 1],
 * non-decreasing); problems are noted in the walk's findings and raised
 * once per image. */

#define ICET_FOUND_BAD_DEPTH 1u     /* NaN or outside [0, 1] */
#define ICET_FOUND_BAD_ORDER 2u     /* a depth before its predecessor */
#define ICET_FOUND_TIES      4u     /* equal depths in one pixel */
#define ICET_FOUND_OVERLAP   8u     /* intervals: a front before the
                                       previous back */

static inline void icetLayeredCheckDepth(IceTFloat d, IceTFloat prev,
                                         unsigned *findings)
{
    if (!(d >= 0.0f && d <= 1.0f)) {
        *findings |= ICET_FOUND_BAD_DEPTH;
    } else if (d < prev) {
        *findings |= ICET_FOUND_BAD_ORDER;
    } else if (d == prev) {
        *findings |= ICET_FOUND_TIES;
    }
}

static inline IceTSizeType icetLayeredCount(const IceTByte *cp,
                                            const IceTByte *dp,
                                            IceTSizeType layers,
                                            unsigned *findings,
                                            IceTSizeType color_bytes,
                                            IceTSizeType alpha_offset,
                                            int is_float)
{
    IceTSizeType n = 0;
    IceTFloat prev = 0.0f;
    while (n < layers) {
        const IceTByte *alpha = cp + n*color_bytes + alpha_offset;
        IceTFloat d;
        if (is_float ? icetLoadF32(alpha) == 0.0f : *alpha == 0) break;
        d = icetLoadF32(dp + 4*n);
        if (n == 0) {
            if (!(d >= 0.0f && d <= 1.0f)) *findings |= ICET_FOUND_BAD_DEPTH;
        } else {
            icetLayeredCheckDepth(d, prev, findings);
        }
        prev = d;
        n++;
    }
    return n;
}

/* A pixel's whole record for up to ICET_LAYERED_FIXED_MAX layers, in loops
 * of L steps and no branch on the data: the counts of a scene's pixels
 * differ at random, and a loop that stops at the first empty fragment
 * mispredicts its exit at nearly every pixel.  The empty fragments are
 * found as a bit mask, all L fragments are copied (the ones past the count
 * lie in the record's share of the bound and the next record overwrites
 * them), and the checks of icetLayeredCount are masks cut to the count.
 * Measured (one rank, 1920x1080, counts uniform in 1..L): encoding 25-30%
 * faster at L = 2 and 4; at L = 8 copying all of them costs more than the
 * mispredictions when the checks are scalar, and a mask count followed by
 * a copy loop of n was slower still, so more layers keep
 * icetLayeredCount's loop.  With SSE2, 2, 4 and 8 layers have encoders of
 * their own (icetCompressLayeredFixed, below) whose checks are four at a
 * time and which copy all fragments at 8 layers too. */
#define ICET_LAYERED_FIXED_MAX 4
#if defined(__GNUC__)
#define icetLowestSetBit(x) __builtin_ctz(x)
#else
static int icetLowestSetBit(unsigned x)    /* x != 0 */
{
    int n = 0;
    while (!(x & 1u)) {
        x >>= 1;
        n++;
    }
    return n;
}
#endif
/* The end of a record whose checks were made as masks over its slots
 * (bit i for fragment i; empty has a bit set past the last slot): the
 * findings of the fragments before the first empty one, and the count
 * stored.  Returns the end of the record. */
ICET_ALWAYS_INLINE IceTByte *icetLayeredEndRecord(IceTByte *out,
                                                 IceTSizeType *num,
                                                 unsigned *findings,
                                                 unsigned empty,
                                                 unsigned bad,
                                                 unsigned order,
                                                 unsigned ties,
                                                 const IceTSizeType frag)
{
    const IceTSizeType n = (IceTSizeType)icetLowestSetBit(empty);
    const unsigned live = (1u << n) - 1u;
    if (bad & live) *findings |= ICET_FOUND_BAD_DEPTH;
    if (order & live) *findings |= ICET_FOUND_BAD_ORDER;
    if (ties & live) *findings |= ICET_FOUND_TIES;
    icetStoreLayerCount(out, n);
    *num = n;
    return out + ICET_LAYER_COUNT_BYTES + n*frag;
}

/* Fragments 0 .. count-1 of the source pixel at cp, dp as record fragments
 * (colour, then depth) from rec on. */
ICET_ALWAYS_INLINE void icetLayeredCopyFragments(IceTByte *rec,
                                                 const IceTByte *cp,
                                                 const IceTByte *dp,
                                                 IceTSizeType count,
                                                 const IceTSizeType color_bytes)
{
    const IceTSizeType frag = color_bytes + 4;
    IceTSizeType i;
    for (i = 0; i < count; i++) {
        memcpy(rec + i*frag, cp + i*color_bytes, (size_t)color_bytes);
        memcpy(rec + i*frag + color_bytes, dp + 4*i, 4);
    }
}

#if defined(__SSE2__)
#include <emmintrin.h>
/* The checks of four depths d, each against the depth before it in
 * before: bit i of *ok when depth i is in [0, 1] (NaN is not), of *order
 * when it lies in front of the one before, of *ties when it equals it. */
ICET_ALWAYS_INLINE void icetSseDepthChecks(__m128 d, __m128 before,
                                           unsigned *ok, unsigned *order,
                                           unsigned *ties)
{
    *ok = (unsigned)_mm_movemask_ps(_mm_and_ps(
              _mm_cmpge_ps(d, _mm_setzero_ps()),
              _mm_cmple_ps(d, _mm_set1_ps(1.0f))));
    *order = (unsigned)_mm_movemask_ps(_mm_cmplt_ps(d, before));
    *ties = (unsigned)_mm_movemask_ps(_mm_cmpeq_ps(d, before));
}

/* Bit i set when UBYTE fragment i of the four in c has alpha 0 (bytes 3,
 * 7, 11 and 15 are the alphas). */
ICET_ALWAYS_INLINE unsigned icetSseUByteEmpty(__m128i c)
{
    const unsigned m = (unsigned)_mm_movemask_epi8(
        _mm_cmpeq_epi8(c, _mm_setzero_si128()));
    return ((m >> 3) & 1u) | ((m >> 6) & 2u) | ((m >> 9) & 4u)
         | ((m >> 12) & 8u);
}

/* Four or eight layers (groups = 1 or 2) of RGBA_FLOAT or RGBA_UBYTE
 * colour (is_float), both constants at each call: the same record and
 * findings as the loops of icetLayeredPutRecord, four fragments and their
 * depths at a time in registers.  The alphas are gathered by shuffles
 * (float) or a byte compare (UBYTE), and every check is one compare of
 * four depths (each against the one before it for the order and ties;
 * lane 0 of the first group has none).  NaN fails every compare, as in
 * the loops.  All fragments are copied, as in the fixed loop; a UBYTE
 * group's four records (colour, depth, colour, depth...) are two
 * interleaving stores.  Measured (icetCompressImage on one rank,
 * 1920x1080, counts uniform in 1..L on half the pixels, against the loops
 * with a run-time layer count): float 10.2 to 5.1 ms at four layers and
 * 28-30 to 14.7 ms at eight (with the prefetch; 17.1 ms without); UBYTE
 * 9.3 to 3.2 ms at four and 20.0 to 7.5 ms at eight. */
ICET_ALWAYS_INLINE IceTByte *icetLayeredPutRecordSse(IceTByte *out,
                                                    const IceTByte *cp,
                                                    const IceTByte *dp,
                                                    IceTSizeType *num,
                                                    unsigned *findings,
                                                    const int groups,
                                                    const int is_float)
{
    const IceTSizeType frag = is_float ? 20 : 8;
    IceTByte *rec = out + ICET_LAYER_COUNT_BYTES;
    const __m128 zero = _mm_setzero_ps();
    unsigned empty = 1u << 4*groups, ok = 0, order = 0, ties = 0;
    __m128 last = zero;
    int g, i;
    for (g = 0; g < groups; g++) {
        const __m128 d =
            _mm_loadu_ps((const float *)(const void *)(dp + 16*g));
        /* Lane i: the depth before the group's fragment i. */
        const __m128 before = g == 0
            ? _mm_shuffle_ps(d, d, _MM_SHUFFLE(2, 1, 0, 0))
            : _mm_shuffle_ps(_mm_shuffle_ps(last, d, _MM_SHUFFLE(0, 0, 3, 3)),
                             d, _MM_SHUFFLE(2, 1, 2, 0));
        const int shift = 4*g;
        unsigned zeros, ok_g, order_g, ties_g;
        if (is_float) {
            const IceTByte *c = cp + 64*g;
            IceTByte *r = rec + 80*g;
            const __m128 c0 = _mm_loadu_ps((const float *)(const void *)c);
            const __m128 c1 =
                _mm_loadu_ps((const float *)(const void *)(c + 16));
            const __m128 c2 =
                _mm_loadu_ps((const float *)(const void *)(c + 32));
            const __m128 c3 =
                _mm_loadu_ps((const float *)(const void *)(c + 48));
            /* Lanes 0-3: the alphas of the group's fragments. */
            const __m128 alphas = _mm_shuffle_ps(
                _mm_shuffle_ps(c0, c1, _MM_SHUFFLE(3, 3, 3, 3)),
                _mm_shuffle_ps(c2, c3, _MM_SHUFFLE(3, 3, 3, 3)),
                _MM_SHUFFLE(2, 0, 2, 0));
            zeros = (unsigned)_mm_movemask_ps(_mm_cmpeq_ps(alphas, zero));
            _mm_storeu_ps((float *)(void *)r, c0);
            _mm_storeu_ps((float *)(void *)(r + 20), c1);
            _mm_storeu_ps((float *)(void *)(r + 40), c2);
            _mm_storeu_ps((float *)(void *)(r + 60), c3);
            for (i = 0; i < 4; i++) {
                memcpy(r + 20*i + 16, dp + 16*g + 4*i, 4);
            }
        } else {
            const __m128i c =
                _mm_loadu_si128((const __m128i *)(const void *)(cp + 16*g));
            const __m128i di = _mm_castps_si128(d);
            zeros = icetSseUByteEmpty(c);
            _mm_storeu_si128((__m128i *)(void *)(rec + 32*g),
                             _mm_unpacklo_epi32(c, di));
            _mm_storeu_si128((__m128i *)(void *)(rec + 32*g + 16),
                             _mm_unpackhi_epi32(c, di));
        }
        icetSseDepthChecks(d, before, &ok_g, &order_g, &ties_g);
        empty |= zeros << shift;
        ok |= ok_g << shift;
        order |= order_g << shift;
        ties |= ties_g << shift;
        last = d;
    }
    return icetLayeredEndRecord(out, num, findings, empty, ~ok,
                                order & ok & ~1u, ties & ok & ~1u, frag);
}

/* Two layers: as above with the two fragments in the low lanes (UBYTE
 * colour and the depths are 8-byte loads, so nothing past the pixel is
 * read).  icetCompressImage as above: UBYTE 5.8 to 2.8 ms, float 5.2 to
 * 3.7 ms. */
ICET_ALWAYS_INLINE IceTByte *icetLayeredPutRecordSse2(IceTByte *out,
                                                     const IceTByte *cp,
                                                     const IceTByte *dp,
                                                     IceTSizeType *num,
                                                     unsigned *findings,
                                                     const int is_float)
{
    const IceTSizeType frag = is_float ? 20 : 8;
    IceTByte *rec = out + ICET_LAYER_COUNT_BYTES;
    const __m128 zero = _mm_setzero_ps();
    double dd;
    __m128 d, before;
    unsigned empty, ok, order, ties;
    memcpy(&dd, dp, 8);         /* 8-byte loads at any alignment */
    d = _mm_castpd_ps(_mm_set_sd(dd));
    before = _mm_shuffle_ps(d, d, _MM_SHUFFLE(1, 1, 0, 0));
    if (is_float) {
        const __m128 c0 = _mm_loadu_ps((const float *)(const void *)cp);
        const __m128 c1 = _mm_loadu_ps((const float *)(const void *)(cp + 16));
        /* Lanes 0 and 2 hold the alphas of fragments 0 and 1. */
        const __m128 alphas = _mm_shuffle_ps(c0, c1, _MM_SHUFFLE(3, 3, 3, 3));
        const unsigned m =
            (unsigned)_mm_movemask_ps(_mm_cmpeq_ps(alphas, zero));
        empty = (m & 1u) | ((m >> 1) & 2u);
        _mm_storeu_ps((float *)(void *)rec, c0);
        memcpy(rec + 16, dp, 4);
        _mm_storeu_ps((float *)(void *)(rec + 20), c1);
        memcpy(rec + 36, dp + 4, 4);
    } else {
        double cc;
        __m128i c;
        memcpy(&cc, cp, 8);
        c = _mm_castpd_si128(_mm_set_sd(cc));
        empty = icetSseUByteEmpty(c) & 3u;
        _mm_storeu_si128((__m128i *)(void *)rec,
                         _mm_unpacklo_epi32(c, _mm_castps_si128(d)));
    }
    icetSseDepthChecks(d, before, &ok, &order, &ties);
    ok &= 3u;
    return icetLayeredEndRecord(out, num, findings, empty | 4u, ~ok,
                                order & ok & 2u, ties & ok & 2u, frag);
}
#endif

ICET_ALWAYS_INLINE IceTByte *icetLayeredPutRecord(IceTByte *out,
                                                 const IceTByte *cp,
                                                 const IceTByte *dp,
                                                 IceTSizeType *num,
                                                 const IceTSizeType layers,
                                                 unsigned *findings,
                                                 const IceTSizeType color_bytes,
                                                 const IceTSizeType alpha_offset,
                                                 const int is_float)
{
    const IceTSizeType frag = color_bytes + 4;
    IceTByte *rec = out + ICET_LAYER_COUNT_BYTES;
    unsigned empty, bad = 0, order = 0, ties = 0;
    IceTFloat prev;
    IceTSizeType n, i;
    if (layers > ICET_LAYERED_FIXED_MAX) {
        n = icetLayeredCount(cp, dp, layers, findings, color_bytes,
                             alpha_offset, is_float);
        icetLayeredCopyFragments(rec, cp, dp, n, color_bytes);
        icetStoreLayerCount(out, n);
        *num = n;
        return rec + n*frag;
    }
    empty = 1u << layers;
    for (i = 0; i < layers; i++) {
        const IceTByte *alpha = cp + i*color_bytes + alpha_offset;
        const unsigned zero = is_float ? (unsigned)(icetLoadF32(alpha) == 0.0f)
                                       : (unsigned)(*alpha == 0);
        empty |= zero << i;
    }
    icetLayeredCopyFragments(rec, cp, dp, layers, color_bytes);
    prev = icetLoadF32(dp);
    bad = (unsigned)!(prev >= 0.0f && prev <= 1.0f);
    for (i = 1; i < layers; i++) {
        const IceTFloat d = icetLoadF32(dp + 4*i);
        const unsigned ok = (unsigned)(d >= 0.0f) & (unsigned)(d <= 1.0f);
        bad |= (ok ^ 1u) << i;
        order |= (ok & (unsigned)(d < prev)) << i;
        ties |= (ok & (unsigned)(d == prev)) << i;
        prev = d;
    }
    return icetLayeredEndRecord(out, num, findings, empty, bad, order, ties,
                                frag);
}

/* Intervals (DEPTH_FLOAT_INTERVAL, two floats a fragment): the pixel's
 * fragments up to its first empty one, each checked (0 <= front < back
 * <= 1, front not before the previous back) and blended into the one
 * before when it starts exactly where that one ends: early blending
 * within a rank's own list (doc/layered.md), so what is sent is already
 * as short as this rank can make it.  A fragment that overlaps its
 * predecessor is kept as it is and noted. */
ICET_ALWAYS_INLINE IceTByte *icetLayeredPutInterval(IceTByte *out,
                                                   const IceTByte *cp,
                                                   const IceTByte *dp,
                                                   IceTSizeType *num,
                                                   const IceTSizeType layers,
                                                   unsigned *findings,
                                                   const IceTSizeType color_bytes,
                                                   const IceTSizeType alpha_offset,
                                                   const int is_float)
{
    const IceTSizeType frag = color_bytes + 8;
    IceTByte *first = out + ICET_LAYER_COUNT_BYTES, *rec = first;
    IceTFloat prev_back = 0.0f;
    IceTSizeType l;
    for (l = 0; l < layers; l++) {
        const IceTByte *color = cp + l*color_bytes;
        const IceTFloat front = icetLoadF32(dp + 8*l);
        const IceTFloat back = icetLoadF32(dp + 8*l + 4);
        if (is_float ? icetLoadF32(color + alpha_offset) == 0.0f
                     : color[alpha_offset] == 0) {
            break;
        }
        if (!(front >= 0.0f && front < back && back <= 1.0f)) {
            /* A piece crossed over no length has no opacity: an active
             * fragment of zero length is not from a decomposition, and
             * where two fragments meet at its depth no rule could place
             * it exactly (doc/layered.md). */
            *findings |= ICET_FOUND_BAD_DEPTH;
        } else if (rec != first && front < prev_back) {
            *findings |= ICET_FOUND_OVERLAP;
        }
        if (rec != first && front == prev_back) {
            IceTByte held[24];
            memcpy(held, color, (size_t)color_bytes);
            memcpy(held + color_bytes, dp + 8*l, 8);
            icetFragmentAbsorb(rec - frag, held, color_bytes);
        } else {
            memcpy(rec, color, (size_t)color_bytes);
            memcpy(rec + color_bytes, dp + 8*l, 8);
            rec += frag;
        }
        prev_back = back;
    }
    *num = (IceTSizeType)((rec - first)/frag);
    icetStoreLayerCount(out, *num);
    return rec;
}

/* Z_BUFFER with layered input: the front-most fragment is the pixel. */
static inline int icetLayeredFrontActive(const IceTByte *cp,
                                         const IceTByte *dp,
                                         IceTSizeType layers,
                                         unsigned *findings,
                                         IceTSizeType alpha_offset,
                                         int is_float)
{
    IceTFloat d;
    if (layers == 0) return 0;
    if (is_float ? icetLoadF32(cp + alpha_offset) == 0.0f
                 : cp[alpha_offset] == 0) {
        return 0;
    }
    d = icetLoadF32(dp);
    if (!(d >= 0.0f && d <= 1.0f)) *findings |= ICET_FOUND_BAD_DEPTH;
    return 1;
}

/* Eight RGBA_FLOAT layers are 128 bytes of colour a pixel, and the
 * encoder reads a pixel only up to its first empty fragment: the hardware
 * sees a stream with holes in it and stops fetching ahead.  So that
 * encoder asks for the pixel ICET_LAYERED_PREFETCH_AHEAD ahead (its two
 * lines of colour and its depths) while it encodes this one; only within
 * the stretch, so every address is one the walk will read.  Measured on
 * one rank, 1920x1080, counts uniform in 1..8 on half the pixels: 22 ms
 * to 17 ms for the loop of the time.  At 3, 5, 6 and 16 layers it cost
 * 5-10% (the hardware kept up, or the lines a pixel were too many to
 * name), so only the 8-layer float encoder has it. */
#define ICET_LAYERED_PREFETCH_AHEAD 32
ICET_ALWAYS_INLINE void icetLayeredPrefetch(const IceTByte *cp,
                                            const IceTByte *dp,
                                            IceTSizeType remaining,
                                            const IceTSizeType color_step,
                                            const IceTSizeType depth_step)
{
#if defined(__GNUC__)
    if (remaining > ICET_LAYERED_PREFETCH_AHEAD) {
        const IceTByte *c = cp + ICET_LAYERED_PREFETCH_AHEAD*color_step;
        __builtin_prefetch(c);
        __builtin_prefetch(c + 64);
        __builtin_prefetch(dp + ICET_LAYERED_PREFETCH_AHEAD*depth_step);
    }
#else
    (void)cp; (void)dp; (void)remaining; (void)color_step; (void)depth_step;
#endif
}

/* The hooks every layered encoding shares: a run header ends with the
 * run's fragment total, a record starts with its count (for one layer the
 * count is the constant 1 its fragment counter returns). */
#define ICET_LAYERED_RUN_EXTRA_(p, fragments) \
    icetStoreU32((p), (IceTUInt)(fragments))
#define ICET_LAYERED_WRITE_COUNT_(out, n)                                    \
    do {                                                                     \
        icetStoreLayerCount((out), (n));                                     \
        (out) += ICET_LAYER_COUNT_BYTES;                                     \
    } while (0)

#define ICETC_FUNCTION        icetCompressLayeredUByte
#define ICETC_COLOR_BYTES     4
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  (walk->layers > 0 && (cp)[3] != 0)
#define ICETC_PIXEL_ELEMENTS  walk->layers
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) \
    ((n) = icetLayeredCount((cp), (dp), walk->layers, walk->findings, 4, 3, 0))
#define ICETC_PUT_RECORD(out, cp, dp, n)                                     \
    ((out) = icetLayeredPutRecord((out), (cp), (dp), &(n), walk->layers,    \
                                  walk->findings, 4, 3, 0))
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressLayeredFloat
#define ICETC_COLOR_BYTES     16
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  \
    (walk->layers > 0 && icetLoadF32((cp) + 12) != 0.0f)
#define ICETC_PIXEL_ELEMENTS  walk->layers
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) \
    ((n) = icetLayeredCount((cp), (dp), walk->layers, walk->findings, 16, 12, \
                            1))
#define ICETC_PUT_RECORD(out, cp, dp, n)                                     \
    ((out) = icetLayeredPutRecord((out), (cp), (dp), &(n), walk->layers,    \
                                  walk->findings, 16, 12, 1))
#include "compress_body.h"

/* The encoder of a constant layer count for these layers, or NULL (then
 * the two above, for any count). */
typedef IceTByte *(*IceTLayeredEncoder)(const IceTCompressWalk *,
                                        IceTByte *);

#if defined(__SSE2__)
/* 2, 4 and 8 layers: a constant layer count and the vector records above,
 * chosen once an image (icetCompressLayeredFixed). */
#define ICETF_FUNCTION icetCompressLayered2UByte
#define ICETF_LAYERS   2
#define ICETF_FLOAT    0
#include "compress_fixed.h"
#define ICETF_FUNCTION icetCompressLayered2Float
#define ICETF_LAYERS   2
#define ICETF_FLOAT    1
#include "compress_fixed.h"
#define ICETF_FUNCTION icetCompressLayered4UByte
#define ICETF_LAYERS   4
#define ICETF_FLOAT    0
#include "compress_fixed.h"
#define ICETF_FUNCTION icetCompressLayered4Float
#define ICETF_LAYERS   4
#define ICETF_FLOAT    1
#include "compress_fixed.h"
#define ICETF_FUNCTION icetCompressLayered8UByte
#define ICETF_LAYERS   8
#define ICETF_FLOAT    0
#include "compress_fixed.h"
#define ICETF_FUNCTION icetCompressLayered8Float
#define ICETF_LAYERS   8
#define ICETF_FLOAT    1
#define ICETF_PREFETCH 1
#include "compress_fixed.h"

static IceTLayeredEncoder icetCompressLayeredFixed(IceTSizeType layers,
                                                   int is_float)
{
    switch (layers) {
      case 2: return is_float ? icetCompressLayered2Float
                              : icetCompressLayered2UByte;
      case 4: return is_float ? icetCompressLayered4Float
                              : icetCompressLayered4UByte;
      case 8: return is_float ? icetCompressLayered8Float
                              : icetCompressLayered8UByte;
      default: return NULL;
    }
}
#else
static IceTLayeredEncoder icetCompressLayeredFixed(IceTSizeType layers,
                                                   int is_float)
{
    (void)layers;
    (void)is_float;
    return NULL;
}
#endif

/* One layer (the common case): every active pixel has exactly one
 * fragment, so the count is a constant and the copies have fixed sizes.
 * Its depth is still checked as it is read. */
static inline IceTSizeType icetLayeredCheckOne(const IceTByte *dp,
                                               unsigned *findings)
{
    const IceTFloat d = icetLoadF32(dp);
    if (!(d >= 0.0f && d <= 1.0f)) *findings |= ICET_FOUND_BAD_DEPTH;
    return 1;
}

#define ICETC_FUNCTION        icetCompressLayered1UByte
#define ICETC_COLOR_BYTES     4
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  ((cp)[3] != 0)
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) ((n) = icetLayeredCheckOne((dp), walk->findings))
#define ICETC_WRITE_FRAGMENT_COUNT ICET_LAYERED_WRITE_COUNT_
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressLayered1Float
#define ICETC_COLOR_BYTES     16
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  (icetLoadF32((cp) + 12) != 0.0f)
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) ((n) = icetLayeredCheckOne((dp), walk->findings))
#define ICETC_WRITE_FRAGMENT_COUNT ICET_LAYERED_WRITE_COUNT_
#include "compress_body.h"

/* One layer of intervals: as above, two depths checked and copied. */
static inline IceTSizeType icetIntervalCheckOne(const IceTByte *dp,
                                                unsigned *findings)
{
    const IceTFloat front = icetLoadF32(dp);
    const IceTFloat back = icetLoadF32(dp + 4);
    if (!(front >= 0.0f && front < back && back <= 1.0f)) {
        *findings |= ICET_FOUND_BAD_DEPTH;
    }
    return 1;
}

#define ICETC_FUNCTION        icetCompressInterval1UByte
#define ICETC_COLOR_BYTES     4
#define ICETC_DEPTH_BYTES     8
#define ICETC_ACTIVE(cp, dp)  ((cp)[3] != 0)
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) \
    ((n) = icetIntervalCheckOne((dp), walk->findings))
#define ICETC_WRITE_FRAGMENT_COUNT ICET_LAYERED_WRITE_COUNT_
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressInterval1Float
#define ICETC_COLOR_BYTES     16
#define ICETC_DEPTH_BYTES     8
#define ICETC_ACTIVE(cp, dp)  (icetLoadF32((cp) + 12) != 0.0f)
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) \
    ((n) = icetIntervalCheckOne((dp), walk->findings))
#define ICETC_WRITE_FRAGMENT_COUNT ICET_LAYERED_WRITE_COUNT_
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressLayeredFrontUByte
#define ICETC_COLOR_BYTES     4
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  \
    icetLayeredFrontActive((cp), (dp), walk->layers, walk->findings, 3, 0)
#define ICETC_PIXEL_ELEMENTS  walk->layers
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressLayeredFrontFloat
#define ICETC_COLOR_BYTES     16
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  \
    icetLayeredFrontActive((cp), (dp), walk->layers, walk->findings, 12, 1)
#define ICETC_PIXEL_ELEMENTS  walk->layers
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressIntervalUByte
#define ICETC_COLOR_BYTES     4
#define ICETC_DEPTH_BYTES     8
#define ICETC_ACTIVE(cp, dp)  (walk->layers > 0 && (cp)[3] != 0)
#define ICETC_PIXEL_ELEMENTS  walk->layers
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) ((void)(n))
#define ICETC_PUT_RECORD(out, cp, dp, n)                                     \
    ((out) = icetLayeredPutInterval((out), (cp), (dp), &(n), walk->layers,  \
                                    walk->findings, 4, 3, 0))
#include "compress_body.h"

#define ICETC_FUNCTION        icetCompressIntervalFloat
#define ICETC_COLOR_BYTES     16
#define ICETC_DEPTH_BYTES     8
#define ICETC_ACTIVE(cp, dp)  \
    (walk->layers > 0 && icetLoadF32((cp) + 12) != 0.0f)
#define ICETC_PIXEL_ELEMENTS  walk->layers
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) ((void)(n))
#define ICETC_PUT_RECORD(out, cp, dp, n)                                     \
    ((out) = icetLayeredPutInterval((out), (cp), (dp), &(n), walk->layers,  \
                                    walk->findings, 16, 12, 1))
#include "compress_body.h"

#undef ICET_LAYERED_RUN_EXTRA_
#undef ICET_LAYERED_WRITE_COUNT_

/* Sorting the fragments of one pixel: only runs of equal depths move. */
static void icetSortPixelFragments(IceTByte *first, IceTSizeType n,
                                   IceTSizeType color_bytes)
{
    const IceTSizeType frag = color_bytes + 4;
    IceTByte held[20];
    IceTSizeType i, j;
    for (i = 1; i < n; i++) {
        memcpy(held, first + i*frag, (size_t)frag);
        for (j = i; j > 0 && icetFragmentBefore(held, first + (j - 1)*frag,
                                                color_bytes, 4); j--) {
            memcpy(first + j*frag, first + (j - 1)*frag, (size_t)frag);
        }
        memcpy(first + j*frag, held, (size_t)frag);
    }
}

void icetLayeredCanonicalize(IceTByte *runs, const IceTByte *end,
                             IceTSizeType color_bytes)
{
    const IceTSizeType frag = color_bytes + 4;
    IceTByte *pos = runs;
    while (end - pos >= ICET_LAYERED_RUN_HEADER_BYTES) {
        IceTUInt active = icetLoadU32(pos + 4), i;
        pos += ICET_LAYERED_RUN_HEADER_BYTES;
        for (i = 0; i < active; i++) {
            IceTSizeType n = icetLoadLayerCount(pos);
            pos += ICET_LAYER_COUNT_BYTES;
            if (n > 1) icetSortPixelFragments(pos, n, color_bytes);
            pos += n*frag;
        }
    }
}

/* ---- Dispatch ----------------------------------------------------------- */

/* Stands in for an absent colour or depth array so the bodies never do
 * arithmetic on a null pointer. */
static const IceTByte icet_no_pixels[4] = { 0, 0, 0, 0 };

/* Writes the cleared image (one run of w*h inactive pixels) that an
 * encoding which cannot be done leaves behind. */
static void icetCompressLeaveCleared(IceTSparseImage out)
{
    IceTInt *header = icetSparseImageHeader(out);
    IceTByte *runs = icetSparseImageRuns(out);
    icetStoreU32(runs, (IceTUInt)(header[ICET_IMAGE_WIDTH_INDEX]
                                  *header[ICET_IMAGE_HEIGHT_INDEX]));
    icetStoreU32(runs + 4, 0);
    icetSparseImageSetUsedBytes(out, runs + 8);
}

/* The layered encodings of icetCompressWalkImage: BLEND gives a sparse
 * layered image (out must be one, made for at least the source's layer
 * count); Z_BUFFER the classic sparse image of the front-most fragments. */
static void icetCompressWalkLayered(const IceTImage image,
                                    IceTCompressWalk *walk,
                                    IceTSizeType out_width,
                                    IceTSizeType out_height,
                                    IceTSparseImage out,
                                    const char *who)
{
    const IceTEnum mode = icetCurrentCompositeMode();
    const IceTEnum in_color = icetImageGetColorFormat(image);
    const IceTEnum in_depth = icetImageGetDepthFormat(image);
    const int interval = in_depth == ICET_IMAGE_DEPTH_FLOAT_INTERVAL;
    const IceTSizeType layers = icetLayeredImageGetNumLayers(image);
    IceTByte *end = NULL;
    unsigned findings = 0;
    IceTBoolean ok;

    if ((in_depth != ICET_IMAGE_DEPTH_FLOAT && !interval)
        || (in_color != ICET_IMAGE_COLOR_RGBA_UBYTE
            && in_color != ICET_IMAGE_COLOR_RGBA_FLOAT)) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: layered images need RGBA_UBYTE or RGBA_FLOAT"
                       " colour and DEPTH_FLOAT or DEPTH_FLOAT_INTERVAL"
                       " depth.", who);
        icetSparseImageMakeEmpty(out);
        return;
    }
    if (interval && mode != ICET_COMPOSITE_MODE_BLEND) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: layered images of DEPTH_FLOAT_INTERVAL are"
                       " composited in BLEND mode only.", who);
        icetSparseImageMakeEmpty(out);
        return;
    }
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        ok = icetSparseLayeredPrepareOutput(out, in_color, in_depth,
                                            out_width, out_height, who);
    } else if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        ok = icetSparseImagePrepareOutput(out, in_color,
                                          ICET_IMAGE_DEPTH_FLOAT, out_width,
                                          out_height, who);
    } else {
        icetRaiseError(ICET_INVALID_ENUM, "%s: bad composite mode 0x%X.",
                       who, (unsigned)mode);
        ok = ICET_FALSE;
    }
    if (!ok) {
        icetSparseImageMakeEmpty(out);
        return;
    }
    walk->color = icet_no_pixels;
    walk->depth = icet_no_pixels;
    if (layers > 0) {
        walk->color = (const IceTByte *)icetImageGetColorConstVoid(image,
                                                                   NULL);
        walk->depth = (const IceTByte *)icetImageGetDepthConstVoid(image,
                                                                   NULL);
        if (walk->color == NULL || walk->depth == NULL) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: layered image without"
                           " buffers.", who);
            icetSparseImageMakeEmpty(out);
            return;
        }
    }
    walk->layers = layers;
    walk->findings = &findings;
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        IceTByte *runs = icetSparseImageRuns(out);
        if (interval && layers == 1) {
            end = in_color == ICET_IMAGE_COLOR_RGBA_UBYTE
                ? icetCompressInterval1UByte(walk, runs)
                : icetCompressInterval1Float(walk, runs);
        } else if (interval) {
            end = in_color == ICET_IMAGE_COLOR_RGBA_UBYTE
                ? icetCompressIntervalUByte(walk, runs)
                : icetCompressIntervalFloat(walk, runs);
        } else if (layers == 1) {
            end = in_color == ICET_IMAGE_COLOR_RGBA_UBYTE
                ? icetCompressLayered1UByte(walk, runs)
                : icetCompressLayered1Float(walk, runs);
        } else {
            const IceTLayeredEncoder fixed = icetCompressLayeredFixed(layers,
                in_color != ICET_IMAGE_COLOR_RGBA_UBYTE);
            if (fixed != NULL) {
                end = fixed(walk, runs);
            } else {
                end = in_color == ICET_IMAGE_COLOR_RGBA_UBYTE
                    ? icetCompressLayeredUByte(walk, runs)
                    : icetCompressLayeredFloat(walk, runs);
            }
        }
        if (findings & ICET_FOUND_TIES) {
            icetLayeredCanonicalize(runs, end,
                                    icetColorFormatBytes(in_color));
        }
    } else {
        end = in_color == ICET_IMAGE_COLOR_RGBA_UBYTE
            ? icetCompressLayeredFrontUByte(walk, icetSparseImageRuns(out))
            : icetCompressLayeredFrontFloat(walk, icetSparseImageRuns(out));
    }
    icetSparseImageSetUsedBytes(out, end);
    walk->findings = NULL;
    if (findings & ICET_FOUND_BAD_DEPTH) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: a fragment has a depth that"
                       " is NaN or outside [0, 1]%s.", who,
                       interval ? ", or a back depth not behind its front"
                                  " (zero-length or reversed interval)" : "");
    }
    if (findings & ICET_FOUND_BAD_ORDER) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: the fragments of a pixel"
                       " are not sorted front to back.", who);
    }
    if (findings & ICET_FOUND_OVERLAP) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: the depth intervals of a"
                       " pixel's fragments overlap or are not sorted front"
                       " to back (a front depth before the previous back).",
                       who);
    }
}

/* Encodes with walk (whose first, count and geometry the caller set) into
 * out, which becomes an out_width x out_height sparse image. */
static void icetCompressWalkImage(const IceTImage image,
                                  IceTCompressWalk *walk,
                                  IceTSizeType out_width,
                                  IceTSizeType out_height,
                                  IceTSparseImage out,
                                  const char *who)
{
    const IceTEnum mode = icetCurrentCompositeMode();
    const IceTEnum in_color = icetImageGetColorFormat(image);
    const IceTEnum in_depth = icetImageGetDepthFormat(image);
    const IceTEnum out_depth = mode == ICET_COMPOSITE_MODE_BLEND
                             ? ICET_IMAGE_DEPTH_NONE : in_depth;
    IceTSizeType pixel_size;
    IceTByte *runs;
    IceTByte *end = NULL;

    if (icetImageIsLayered(image)) {
        icetCompressWalkLayered(image, walk, out_width, out_height, out, who);
        return;
    }
    if (!icetSparseImagePrepareOutput(out, in_color, out_depth,
                                      out_width, out_height, who)) {
        icetSparseImageMakeEmpty(out);
        return;
    }
    runs = icetSparseImageRuns(out);

    walk->color = icet_no_pixels;
    walk->depth = icet_no_pixels;
    if (in_color != ICET_IMAGE_COLOR_NONE) {
        walk->color = (const IceTByte *)icetImageGetColorConstVoid(
                                                        image, &pixel_size);
    }
    if (in_depth != ICET_IMAGE_DEPTH_NONE) {
        walk->depth = (const IceTByte *)icetImageGetDepthConstVoid(
                                                        image, &pixel_size);
    }
    if (walk->color == NULL || walk->depth == NULL) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "%s: image without pixels.",
                       who);
        icetCompressLeaveCleared(out);
        return;
    }

    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        if (in_depth != ICET_IMAGE_DEPTH_FLOAT) {
            icetRaiseError(ICET_INVALID_OPERATION,
                           "%s: Z_BUFFER compositing needs a depth buffer.",
                           who);
            icetCompressLeaveCleared(out);
            return;
        }
        switch (in_color) {
          case ICET_IMAGE_COLOR_RGBA_UBYTE:
            end = icetCompressZUByte(walk, runs); break;
          case ICET_IMAGE_COLOR_RGBA_FLOAT:
            end = icetCompressZFloat(walk, runs); break;
          case ICET_IMAGE_COLOR_RGB_FLOAT:
            end = icetCompressZRGBFloat(walk, runs); break;
          default:
            end = icetCompressZDepthOnly(walk, runs); break;
        }
    } else if (mode == ICET_COMPOSITE_MODE_BLEND) {
        switch (in_color) {
          case ICET_IMAGE_COLOR_RGBA_UBYTE:
            end = icetCompressBlendUByte(walk, runs); break;
          case ICET_IMAGE_COLOR_RGBA_FLOAT:
            end = icetCompressBlendFloat(walk, runs); break;
          default:
            icetRaiseError(ICET_INVALID_VALUE,
                           "%s: colour format 0x%X cannot be blended.", who,
                           (unsigned)in_color);
            icetCompressLeaveCleared(out);
            return;
        }
    } else {
        icetRaiseError(ICET_INVALID_ENUM, "%s: bad composite mode 0x%X.",
                       who, (unsigned)mode);
        icetCompressLeaveCleared(out);
        return;
    }
    icetSparseImageSetUsedBytes(out, end);
}

static IceTBoolean icetImageUsable(const IceTImage image, const char *who)
{
    if (image.opaque_internals == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null image.", who);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* ---- Public ------------------------------------------------------------- */

void
icetCompressImage(const IceTImage image,
                  IceTSparseImage compressed_image)
{
    IceTCompressWalk walk;
    const IceTSizeType width = icetImageGetWidth(image);
    const IceTSizeType height = icetImageGetHeight(image);
    if (!icetImageUsable(image, "icetCompressImage")) {
        icetSparseImageMakeEmpty(compressed_image);
        return;
    }
    icetTimingCompressBegin();
    walk.source_width = width;
    walk.width = width;
    walk.region[0] = 0;      walk.region[1] = 0;
    walk.region[2] = width;  walk.region[3] = height;
    walk.source_x = 0;       walk.source_y = 0;
    walk.first = 0;
    walk.count = width*height;
    icetCompressWalkImage(image, &walk, width, height, compressed_image,
                          "icetCompressImage");
    icetTimingCompressEnd();
}

void
icetCompressSubImage(const IceTImage image,
                     IceTSizeType offset,
                     IceTSizeType pixels,
                     IceTSparseImage compressed_image)
{
    IceTCompressWalk walk;
    const IceTSizeType width = icetImageGetWidth(image);
    const IceTSizeType height = icetImageGetHeight(image);
    const IceTSizeType num_pixels = width*height;
    if (!icetImageUsable(image, "icetCompressSubImage")) {
        icetSparseImageMakeEmpty(compressed_image);
        return;
    }
    if (offset < 0 || pixels < 0 || offset > num_pixels
        || pixels > num_pixels - offset) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetCompressSubImage: pixels [%d, %d+%d) are not in"
                       " an image of %d.", (int)offset, (int)offset,
                       (int)pixels, (int)num_pixels);
        icetSparseImageMakeEmpty(compressed_image);
        return;
    }
    icetTimingCompressBegin();
    walk.source_width = width;
    walk.width = width;
    walk.region[0] = 0;      walk.region[1] = 0;
    walk.region[2] = width;  walk.region[3] = height;
    walk.source_x = 0;       walk.source_y = 0;
    walk.first = offset;
    walk.count = pixels;
    icetCompressWalkImage(image, &walk, pixels, 1, compressed_image,
                          "icetCompressSubImage");
    icetTimingCompressEnd();
}

/* The walk of a region (source_viewport of source_image shown at
 * target_viewport of a width x height target), after the checks; ICET_FALSE
 * (raised) if the arguments do not describe one. */
static IceTBoolean icetRegionWalk(const IceTImage source_image,
                                  const IceTInt *sv,
                                  const IceTInt *tv,
                                  IceTSizeType width,
                                  IceTSizeType height,
                                  IceTCompressWalk *walk,
                                  const char *who)
{
    IceTSizeType src_width, src_height;
    if (!icetImageUsable(source_image, who)) return ICET_FALSE;
    src_width = icetImageGetWidth(source_image);
    src_height = icetImageGetHeight(source_image);
    if (sv == NULL || tv == NULL || width < 0 || height < 0
        || (IceTInt64)width*height > 0x7FFFFFFF) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: bad viewports or size.", who);
        return ICET_FALSE;
    }
    /* Both rectangles the same size, inside their images (in 64 bits:
     * x + w of caller data may overflow). */
    if (sv[2] != tv[2] || sv[3] != tv[3] || sv[2] < 0 || sv[3] < 0
        || sv[0] < 0 || sv[1] < 0 || tv[0] < 0 || tv[1] < 0
        || (IceTInt64)sv[0] + sv[2] > src_width
        || (IceTInt64)sv[1] + sv[3] > src_height
        || (IceTInt64)tv[0] + tv[2] > width
        || (IceTInt64)tv[1] + tv[3] > height) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: viewports (%d,%d %dx%d) of a %dx%d image and"
                       " (%d,%d %dx%d) of %dx%d do not match.", who,
                       (int)sv[0], (int)sv[1], (int)sv[2], (int)sv[3],
                       (int)src_width, (int)src_height,
                       (int)tv[0], (int)tv[1], (int)tv[2], (int)tv[3],
                       (int)width, (int)height);
        return ICET_FALSE;
    }
    walk->source_width = src_width;
    walk->width = width;
    walk->region[0] = tv[0];  walk->region[1] = tv[1];
    walk->region[2] = tv[2];  walk->region[3] = tv[3];
    walk->source_x = sv[0];   walk->source_y = sv[1];
    walk->first = 0;
    walk->count = width*height;
    return ICET_TRUE;
}

void
icetCompressImageRegion(const IceTImage source_image,
                        IceTInt *source_viewport,
                        IceTInt *target_viewport,
                        IceTSizeType width,
                        IceTSizeType height,
                        IceTSparseImage compressed_image)
{
    static const char who[] = "icetCompressImageRegion";
    IceTCompressWalk walk;
    if (!icetRegionWalk(source_image, source_viewport, target_viewport,
                        width, height, &walk, who)) {
        icetSparseImageMakeEmpty(compressed_image);
        return;
    }
    icetTimingCompressBegin();
    icetCompressWalkImage(source_image, &walk, width, height,
                          compressed_image, who);
    icetTimingCompressEnd();
}

void
icetCompressImageRegionParts(const IceTImage source_image,
                             const IceTInt *source_viewport,
                             const IceTInt *target_viewport,
                             IceTSizeType width,
                             IceTSizeType height,
                             IceTInt num_parts,
                             const IceTSizeType *offsets,
                             const IceTSizeType *sizes,
                             IceTSparseImage *parts)
{
    static const char who[] = "icetCompressImageRegionParts";
    IceTCompressWalk walk;
    IceTInt t;
    if (!icetRegionWalk(source_image, source_viewport, target_viewport,
                        width, height, &walk, who)) {
        for (t = 0; t < num_parts; t++) icetSparseImageMakeEmpty(parts[t]);
        return;
    }
    icetTimingCompressBegin();
    for (t = 0; t < num_parts; t++) {
        if (offsets[t] < 0 || sizes[t] < 0
            || offsets[t] > width*height - sizes[t]) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: part %d of %d pixels at"
                           " %d is not in the image.", who, (int)t,
                           (int)sizes[t], (int)offsets[t]);
            icetSparseImageMakeEmpty(parts[t]);
            continue;
        }
        walk.first = offsets[t];
        walk.count = sizes[t];
        icetCompressWalkImage(source_image, &walk, sizes[t], 1, parts[t],
                              who);
    }
    icetTimingCompressEnd();
}
