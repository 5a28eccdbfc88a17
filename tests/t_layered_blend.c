/* ranks: 1 */
/* t_layered_blend.c - the owner-side final blend and the overflow test
 * switch of the layered merge (src/ice-t/layered_private.h):
 *  - icetSparseLayeredBlend turns a sparse layered image into a classic
 *    sparse image whose decompression has the bits of decompressing the
 *    layered one (colour, and the front-most depth without
 *    ICET_COMPOSITE_ONE_BUFFER), over zero and coloured backgrounds, for
 *    random images with empty pixels, 1 and 3 layers and merges of them;
 *  - its bytes for a hand-computed 3-pixel image;
 *  - icetSparseLayeredMergeBlendAlloc (a piece's last merge, blended in
 *    the same pass) decompresses to the bits of the merge, in either
 *    argument order, and declines where it must;
 *  - merges with the per-pixel overflow test off give the bytes of merges
 *    with it on when the counts fit, and with it on an overflowing pixel
 *    keeps its front-most IceTLayerCount fragments and is noted. */

#include "harness.h"
#include "sparse_util.h"

#include "layered_private.h"

#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <stdio.h>
#include <string.h>

#define CLASSIC_MAGIC 0x004D6000
#define W 13
#define H 7
#define MAX_L 3

/* Caller buffers of one random layered image, element p*L + l. */
typedef struct {
    unsigned char color[W*H*MAX_L*16];
    float depth[W*H*MAX_L];
    int layers;
} buffers;

/* Random fragments: a pixel has 0..layers of them, front to back, some
 * with equal depths; unread slots hold garbage behind an alpha 0. */
static void make_buffers(buffers *b, IceTEnum format, int layers,
                         unsigned long long seed)
{
    const int ubyte = format == ICET_IMAGE_COLOR_RGBA_UBYTE;
    th_rng rng;
    int p, l;
    th_rng_seed(&rng, seed);
    memset(b, 0xAB, sizeof(*b));
    b->layers = layers;
    for (p = 0; p < W*H; p++) {
        int n = th_rng_range(&rng, 0, layers);
        float d = (float)th_rng_unit(&rng)*0.5f;
        if (layers == 1 && th_rng_range(&rng, 0, 3) > 0) n = 1;
        for (l = 0; l < layers; l++) {
            const int e = p*layers + l;
            float rgba[4];
            int c;
            if (l >= n) {
                if (ubyte) {
                    b->color[4*e + 3] = 0;
                } else {
                    rgba[3] = 0.0f;
                    memcpy(b->color + 16*e + 12, &rgba[3], 4);
                }
                continue;
            }
            rgba[3] = (float)(th_rng_range(&rng, 1, 255))/255.0f;
            for (c = 0; c < 3; c++) {
                rgba[c] = rgba[3]*(float)th_rng_unit(&rng);
            }
            if (ubyte) {
                for (c = 0; c < 4; c++) {
                    b->color[4*e + c] = (unsigned char)(rgba[c]*255.0f);
                }
                if (b->color[4*e + 3] == 0) b->color[4*e + 3] = 1;
            } else {
                memcpy(b->color + 16*e, rgba, 16);
            }
            if (th_rng_range(&rng, 0, 3) > 0) {
                d += (float)th_rng_unit(&rng)*0.1f;
            }
            b->depth[e] = d;
        }
    }
}

static IceTSparseImage compress_buffers(const buffers *b, IceTEnum pname)
{
    IceTImage image = icetGetStatePointerLayeredImage(
        ICET_STRATEGY_BUFFER_0, W, H, (IceTLayerCount)b->layers, b->color,
        b->depth);
    IceTSparseImage sparse = icetGetStateBufferSparseLayeredImage(
        pname, W, H, (IceTLayerCount)b->layers);
    icetCompressImage(image, sparse);
    return sparse;
}

/* Decompressing the blended image gives the layered decode's bits. */
static void check_same_decode(IceTSparseImage layered, IceTEnum format,
                              int one_buffer, const char *what)
{
    const size_t cb = format == ICET_IMAGE_COLOR_RGBA_UBYTE ? 4 : 16;
    IceTImage want = su_image(W, H), got = su_image(W, H);
    IceTSparseImage blended;
    blended = icetSparseLayeredBlend(layered, ICET_STRATEGY_BUFFER_6);
    TH_CHECK_NO_ICET_ERROR();
    if (!TH_CHECK(!icetSparseImageIsNull(blended), "%s: null", what)) return;
    TH_CHECK(!icetSparseImageIsLayered(blended), "%s: still layered", what);
    TH_CHECK_INT(icetSparseImageGetDepthFormat(blended),
                 one_buffer ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT);
    icetDecompressImage(layered, want);
    icetDecompressImage(blended, got);
    TH_CHECK_NO_ICET_ERROR();
    if (!TH_CHECK(icetImageGetColorConstVoid(got, NULL) != NULL
                  && icetImageGetColorConstVoid(want, NULL) != NULL,
                  "%s: no colour", what)) {
        return;
    }
    TH_CHECK_BYTES(icetImageGetColorConstVoid(got, NULL),
                   icetImageGetColorConstVoid(want, NULL), cb*W*H);
    if (!one_buffer) {
        TH_CHECK_BYTES(icetImageGetDepthcf(got), icetImageGetDepthcf(want),
                       4*W*H);
    }
}

/* The one-pass merge and blend of a and b (either order) decompresses
 * to the bits of their merge; it declines (null, no error) while merges
 * test for overflow and when the background fills empty pixels. */
static void check_merge_blend(IceTSparseImage a, IceTSparseImage b,
                              IceTSparseImage merged, IceTEnum format,
                              int colored, int one_buffer, const char *what)
{
    const size_t cb = format == ICET_IMAGE_COLOR_RGBA_UBYTE ? 4 : 16;
    IceTImage want = su_image(W, H), got = su_image(W, H);
    IceTSparseImage fused;
    int order;
    fused = icetSparseLayeredMergeBlendAlloc(a, b, ICET_STRATEGY_BUFFER_5,
                                             ICET_TRUE, ICET_TRUE);
    TH_CHECK(icetSparseImageIsNull(fused),
             "%s: blended although merges test for overflow", what);
    icetLayeredSetOverflowCheck(ICET_FALSE);
    icetDecompressImage(merged, want);
    for (order = 0; order < 2; order++) {
        fused = icetSparseLayeredMergeBlendAlloc(order ? b : a, order ? a : b,
                                                 ICET_STRATEGY_BUFFER_5,
                                                 ICET_TRUE, ICET_TRUE);
        TH_CHECK_NO_ICET_ERROR();
        if (colored) {
            TH_CHECK(icetSparseImageIsNull(fused), "%s: blended although"
                     " empty pixels need the background", what);
            continue;
        }
        if (!TH_CHECK(!icetSparseImageIsNull(fused), "%s: null", what)
            || !TH_CHECK(!icetSparseImageIsLayered(fused), "%s: layered",
                         what)) {
            continue;
        }
        TH_CHECK_INT(icetSparseImageGetDepthFormat(fused),
                     one_buffer ? ICET_IMAGE_DEPTH_NONE
                                : ICET_IMAGE_DEPTH_FLOAT);
        icetClearImage(got);
        icetDecompressImage(fused, got);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_BYTES(icetImageGetColorConstVoid(got, NULL),
                       icetImageGetColorConstVoid(want, NULL), cb*W*H);
        if (!one_buffer) {
            TH_CHECK_BYTES(icetImageGetDepthcf(got),
                           icetImageGetDepthcf(want), 4*W*H);
        }
    }
    icetLayeredSetOverflowCheck(ICET_TRUE);
}

static void random_images(IceTEnum format, int colored, int one_buffer)
{
    static const IceTFloat zero[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    static const IceTFloat tinted[4] = { 0.25f, 0.5f, 0.75f, 1.0f };
    static const IceTUByte zero_ub[4] = { 0, 0, 0, 0 };
    static buffers a, b;
    int layers, s;
    th_config("owner blend %s, %s background, %s", format
              == ICET_IMAGE_COLOR_RGBA_UBYTE ? "ubyte" : "float",
              colored ? "coloured" : "zero",
              one_buffer ? "colour only" : "with depth");
    su_begin(ICET_COMPOSITE_MODE_BLEND, format, ICET_IMAGE_DEPTH_FLOAT);
    /* As in a layered frame: classic decoding fills with 0, the blend
     * starts from the true background. */
    su_background(zero_ub, zero);
    icetStateSetFloatv(ICET_TRUE_BACKGROUND_COLOR, 4,
                       colored ? tinted : zero);
    if (one_buffer) icetEnable(ICET_COMPOSITE_ONE_BUFFER);
    else icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    for (layers = 1; layers <= MAX_L; layers += 2) {
        for (s = 0; s < 3; s++) {
            IceTSparseImage sa, sb, merged;
            char what[64];
            make_buffers(&a, format, layers, 100u*(unsigned)layers + s);
            make_buffers(&b, format, layers, 200u*(unsigned)layers + s);
            sa = compress_buffers(&a, ICET_STRATEGY_BUFFER_2);
            sb = compress_buffers(&b, ICET_STRATEGY_BUFFER_3);
            TH_CHECK_NO_ICET_ERROR();
            sprintf(what, "%d layers, seed %d", layers, s);
            check_same_decode(sa, format, one_buffer, what);
            merged = icetCompressedCompressedCompositeAlloc(
                sa, sb, ICET_STRATEGY_BUFFER_4);
            sprintf(what, "%d layers merged, seed %d", layers, s);
            check_same_decode(merged, format, one_buffer, what);
            sprintf(what, "%d layers merged and blended, seed %d", layers,
                    s);
            check_merge_blend(sa, sb, merged, format, colored, one_buffer,
                              what);
        }
    }
    su_end();
    th_config_end();
}

/* The documented blend of n UBYTE fragments (front first) over bg, as an
 * independent float model: front to back, C += T*c and T *= 1 - a from
 * C = 0, T = 1, then C += T*bg, no contraction (volatile), rounded
 * once. */
static void model(const IceTUByte (*frag)[4], int n, const float bg[4],
                  IceTUByte out[4])
{
    float acc[4];
    volatile float through = 1.0f;
    int i, c;
    for (c = 0; c < 4; c++) acc[c] = 0.0f;
    for (i = 0; i < n; i++) {
        for (c = 0; c < 4; c++) {
            volatile float t = through*((float)frag[i][c]/255.0f);
            acc[c] = acc[c] + t;
        }
        through = through*(1.0f - (float)frag[i][3]/255.0f);
    }
    for (c = 0; c < 4; c++) {
        volatile float t = through*bg[c];
        acc[c] = acc[c] + t;
    }
    for (c = 0; c < 4; c++) {
        volatile float v = acc[c]*255.0f;
        const float r = v + 0.5f;
        out[c] = r >= 255.0f ? 255 : (r > 0.0f ? (IceTUByte)r : 0);
    }
}

/* Pixels: none; (100,0,0,200)@0.5; (100,0,0,200)@0.25 over (0,50,0,255)
 * @0.75.  Over 0 the second pixel is its fragment and the third, per
 * channel c + (1 - 200/255)*back, is (100, 11, 0, 255). */
static void hand_bytes(int colored, int one_buffer)
{
    static const IceTFloat zero[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    static const IceTFloat grey[4] = { 0.5f, 0.5f, 0.5f, 1.0f };
    static const IceTUByte zero_ub[4] = { 0, 0, 0, 0 };
    static const IceTUByte frags[2][4] = { { 100, 0, 0, 200 },
                                           { 0, 50, 0, 255 } };
    static const IceTUByte third_over_zero[4] = { 100, 11, 0, 255 };
    /* 0.5 scaled and rounded (alpha 1). */
    static const IceTUByte grey_ub[4] = { 128, 128, 128, 255 };
    const float *bg = colored ? grey : zero;
    IceTUByte color[3*2*4], second[4], third[4];
    float depth[3*2];
    IceTImage image;
    IceTSparseImage sparse, blended;
    su_bytes e;
    th_config("owner blend bytes, %s background, %s",
              colored ? "grey" : "zero", one_buffer ? "colour only"
                                                   : "with depth");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    su_background(zero_ub, zero);
    icetStateSetFloatv(ICET_TRUE_BACKGROUND_COLOR, 4, bg);
    if (one_buffer) icetEnable(ICET_COMPOSITE_ONE_BUFFER);
    else icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    memset(color, 0, sizeof(color));
    memcpy(color + 8, frags[0], 4);
    memcpy(color + 16, frags[0], 4);
    memcpy(color + 20, frags[1], 4);
    depth[0] = depth[1] = depth[3] = 0.0f;
    depth[2] = 0.5f;
    depth[4] = 0.25f;
    depth[5] = 0.75f;
    image = icetGetStatePointerLayeredImage(ICET_STRATEGY_BUFFER_0, 3, 1, 2,
                                            color, depth);
    sparse = icetGetStateBufferSparseLayeredImage(ICET_STRATEGY_BUFFER_2, 3,
                                                  1, 2);
    icetCompressImage(image, sparse);
    blended = icetSparseLayeredBlend(sparse, ICET_STRATEGY_BUFFER_3);
    TH_CHECK_NO_ICET_ERROR();
    model(frags, 1, bg, second);
    model(frags, 2, bg, third);
    if (!colored) {
        TH_CHECK_BYTES(second, frags[0], 4);
        TH_CHECK_BYTES(third, third_over_zero, 4);
    }

    su_reset(&e);
    su_header(&e, CLASSIC_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              one_buffer ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT,
              3, 1, 3);
    if (colored) {
        /* Grey is not what classic decoding fills with (0): every pixel
         * is a record, in one run; the empty one has depth 1. */
        su_u32(&e, 0); su_u32(&e, 3);
        su_raw(&e, grey_ub, 4);
        if (!one_buffer) su_f32(&e, 1.0f);
    } else {
        su_u32(&e, 1); su_u32(&e, 2);
    }
    su_raw(&e, second, 4);
    if (!one_buffer) su_f32(&e, 0.5f);
    su_raw(&e, third, 4);
    if (!one_buffer) su_f32(&e, 0.25f);
    su_finish(&e);
    SU_CHECK_SPARSE(blended, &e);
    su_end();
    th_config_end();
}

/* n fragments in one pixel, depths base + i/1024, alpha 1/255. */
static IceTSparseImage many(int n, float base, IceTEnum pname,
                            IceTUByte *color, float *depth)
{
    IceTImage image;
    IceTSparseImage sparse;
    int i;
    for (i = 0; i < n; i++) {
        color[4*i + 0] = (IceTUByte)(i & 0xFF);
        color[4*i + 1] = 0;
        color[4*i + 2] = 0;
        color[4*i + 3] = 1;
        depth[i] = base + (float)i/1024.0f;
    }
    image = icetGetStatePointerLayeredImage(ICET_STRATEGY_BUFFER_0, 1, 1,
                                            (IceTLayerCount)n, color, depth);
    sparse = icetGetStateBufferSparseLayeredImage(pname, 1, 1,
                                                  (IceTLayerCount)n);
    icetCompressImage(image, sparse);
    return sparse;
}

static void overflow_switch(void)
{
    static buffers a, b;
    static IceTUByte ca[255*4], cb[255*4];
    static float da[255], db[255];
    IceTSparseImage sa, sb, on, off, big_a, big_b, cut;
    const unsigned char *bon, *boff, *bcut;
    size_t non, noff, ncut;
    int checked;
    th_config("layered merge: overflow test off gives the same bytes");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    make_buffers(&a, ICET_IMAGE_COLOR_RGBA_UBYTE, 3, 7);
    make_buffers(&b, ICET_IMAGE_COLOR_RGBA_UBYTE, 3, 8);
    sa = compress_buffers(&a, ICET_STRATEGY_BUFFER_2);
    sb = compress_buffers(&b, ICET_STRATEGY_BUFFER_3);
    icetLayeredResetOverflow();
    on = icetCompressedCompressedCompositeAlloc(sa, sb,
                                                ICET_STRATEGY_BUFFER_4);
    icetLayeredSetOverflowCheck(ICET_FALSE);
    off = icetCompressedCompressedCompositeAlloc(sa, sb,
                                                 ICET_STRATEGY_BUFFER_5);
    icetLayeredSetOverflowCheck(ICET_TRUE);
    TH_CHECK_NO_ICET_ERROR();
    bon = su_sparse_bytes(on, &non);
    boff = su_sparse_bytes(off, &noff);
    TH_CHECK(non == noff && non > 28
             && memcmp(bon + 28, boff + 28, non - 28) == 0,
             "merges with and without the overflow test differ");
    TH_CHECK(!icetLayeredOverflowed(), "overflow noted where none was");

    /* 200 + 100 fragments in one pixel: 255 are kept, the front-most. */
    big_a = many(200, 0.0f, ICET_STRATEGY_BUFFER_2, ca, da);
    big_b = many(100, 0.5f/1024.0f, ICET_STRATEGY_BUFFER_3, cb, db);
    /* Checked, and then in a frame whose gathered counts said nothing
     * could overflow (a peer sent more than it declared): the same cut,
     * not a count that wrapped to 300 - 256 = 44 over 300 fragments, and
     * there the lie is an error. */
    for (checked = 1; checked >= 0; checked--) {
        icetLayeredSetOverflowCheck(checked ? ICET_TRUE : ICET_FALSE);
        cut = icetCompressedCompressedCompositeAlloc(big_a, big_b,
                                                     ICET_STRATEGY_BUFFER_4);
        icetLayeredSetOverflowCheck(ICET_TRUE);
        if (checked) {
            TH_CHECK_NO_ICET_ERROR();
        } else {
            TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        }
        TH_CHECK(icetLayeredOverflowed(), "cut not noted");
        bcut = su_sparse_bytes(cut, &ncut);
        if (TH_CHECK(ncut == 28 + 12 + 1 + 255*8, "%s merge: size %d",
                     checked ? "checked" : "unchecked", (int)ncut)) {
            float last;
            /* Run (0, 1, 255), the count 255, then a0 b0 a1 b1 ... a99
             * b99 (200 fragments) and a100 .. a154: the front-most 255. */
            TH_CHECK_INT(bcut[28 + 8], 255);
            TH_CHECK_INT(bcut[28 + 12], 255);
            memcpy(&last, bcut + 28 + 13 + 254*8 + 4, 4);
            TH_CHECK(last == da[154], "last kept depth %g, expected %g",
                     (double)last, (double)da[154]);
        }
        icetLayeredResetOverflow();
    }
    su_end();
    th_config_end();
}

int t_layered_blend(void)
{
    int colored, one_buffer;
    for (colored = 0; colored < 2; colored++) {
        for (one_buffer = 0; one_buffer < 2; one_buffer++) {
            random_images(ICET_IMAGE_COLOR_RGBA_UBYTE, colored, one_buffer);
            random_images(ICET_IMAGE_COLOR_RGBA_FLOAT, colored, one_buffer);
            hand_bytes(colored, one_buffer);
        }
    }
    overflow_switch();
    return th_failures() == 0 ? 0 : 1;
}
