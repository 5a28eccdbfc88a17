/* ranks: 1 */
/* t_early_bytes.c - the sparse layered encoding of intervals
 * (ICET_IMAGE_DEPTH_FLOAT_INTERVAL) byte for byte, expected bytes worked
 * out by hand from the format (src/include/IceTDevImage.h,
 * doc/layered.md): header depth format 0xD0F2, a fragment is its colour
 * bytes, float front, float back, nothing aligned; two fragments of a pixel
 * that meet (back == next front) are ONE fragment, blended (A + (1 - A.a)*B,
 * UBYTE widened by /255 and rounded once), with the first's front and the
 * second's back; a gap keeps two.  Through icetCompressImage of a layered
 * pointer image (the encoder: one rank's own list) and
 * icetCompressedCompressedCompositeAlloc (a merge: lists of two ranks),
 * either argument order the same bytes.  Zero-length fragments (front ==
 * back) are invalid input (doc/layered.md, "Early blending", item 6): the
 * encoder raises ICET_INVALID_VALUE, and the bytes are not specified, so
 * those cases check the error, the header and that nothing crashes. */

#include "harness.h"
#include "sparse_util.h"

#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#define LAYERED_MAGIC 0x004D6001
#define INTERVAL 0xD0F2

/* Room for 4 pixels of 2 layers. */
typedef struct {
    IceTEnum cf;
    int width, layers;
    unsigned char color[4*2*16];
    float depth[4*2*2];
} ibuf;

static void ibuf_init(ibuf *b, IceTEnum cf, int width, int layers)
{
    int i;
    memset(b, 0, sizeof(*b));
    b->cf = cf;
    b->width = width;
    b->layers = layers;
    /* unread slots: alpha 0 (all zero), NaN depths */
    for (i = 0; i < 4*2*2; i++) b->depth[i] = NAN;
}

static void put_ub(ibuf *b, int p, int l, int r, int g, int bl, int a,
                   float front, float back)
{
    unsigned char *c = b->color + 4*(p*b->layers + l);
    c[0] = (unsigned char)r; c[1] = (unsigned char)g;
    c[2] = (unsigned char)bl; c[3] = (unsigned char)a;
    b->depth[2*(p*b->layers + l)] = front;
    b->depth[2*(p*b->layers + l) + 1] = back;
}

static void put_f(ibuf *b, int p, int l, float r, float g, float bl, float a,
                  float front, float back)
{
    float c[4];
    c[0] = r; c[1] = g; c[2] = bl; c[3] = a;
    memcpy(b->color + 16*(p*b->layers + l), c, 16);
    b->depth[2*(p*b->layers + l)] = front;
    b->depth[2*(p*b->layers + l) + 1] = back;
}

static IceTSparseImage compress(const ibuf *b, IceTEnum pname,
                                IceTEnum pointer_pname)
{
    IceTImage image = icetGetStatePointerLayeredImage(
        pointer_pname, b->width, 1, (IceTLayerCount)b->layers, b->color,
        b->depth);
    IceTSparseImage sparse = icetGetStateBufferSparseLayeredImage(
        pname, b->width, 1, (IceTLayerCount)b->layers);
    icetCompressImage(image, sparse);
    return sparse;
}

/* Expected fragments, written out by hand. */
static void frag_ub(su_bytes *e, int r, int g, int bl, int a, float front,
                    float back)
{
    su_u8(e, (unsigned)r); su_u8(e, (unsigned)g);
    su_u8(e, (unsigned)bl); su_u8(e, (unsigned)a);
    su_f32(e, front);
    su_f32(e, back);
}

static void frag_f(su_bytes *e, float r, float g, float bl, float a,
                   float front, float back)
{
    su_f32(e, r); su_f32(e, g); su_f32(e, bl); su_f32(e, a);
    su_f32(e, front);
    su_f32(e, back);
}

/* SU_CHECK_SPARSE, and on a difference both streams after the header in
 * hex (run headers and fragments), for the report. */
#define CHECK_BYTES(image, expected) \
    check_bytes((image), (expected), __FILE__, __LINE__)
static void check_bytes(IceTSparseImage image, const su_bytes *expected,
                        const char *file, int line)
{
    size_t n, i;
    const unsigned char *got;
    if (su_check_sparse(image, expected, file, line)) return;
    if (icetSparseImageIsNull(image)) return;
    got = su_sparse_bytes(image, &n);
    fprintf(stderr, "  got:     ");
    for (i = 28; i < n; i++) fprintf(stderr, "%02x", got[i]);
    fprintf(stderr, "\n  expected:");
    for (i = 28; i < expected->n; i++) fprintf(stderr, "%02x", expected->b[i]);
    fprintf(stderr, "\n");
}

/* 4x1, 2 layers, UBYTE:
 *  p0: (128,0,0,128) [.25,.5] meets (0,100,0,200) [.5,.75]: one fragment,
 *      keep = 1 - 128/255 = 127/255;
 *      R 128/255 -> 128; G 127/255*100/255*255 = 49.80 -> 50; B 0;
 *      A (128*255 + 127*200)/65025*255 = 227.61 -> 228; [.25, .75]
 *  p1: empty
 *  p2: (10,20,30,40) [.1,.2], gap, (50,60,70,80) [.3,.4]: two
 *  p3: (0,0,64,64) [.25,.5] meets (0,128,0,255) [.5,1] (opaque behind):
 *      keep = 191/255; R 0; G 191*128/255 = 95.87 -> 96; B 64;
 *      A 64/255 + 191/255 = 1 -> 255; [.25, 1]
 * Runs (0, 1, 1) [1 frag] (1, 2, 3) [2 frags] [1 frag]:
 * 28 + (12 + 1 + 12) + (12 + 1 + 2*12 + 1 + 12) = 103 bytes. */
static void encode_ubyte(void)
{
    ibuf b;
    su_bytes e;
    IceTSparseImage s;
    th_config("early bytes: encoder, UBYTE, meet / gap / opaque behind,"
              " input bytes of 128 and more");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    ibuf_init(&b, ICET_IMAGE_COLOR_RGBA_UBYTE, 4, 2);
    put_ub(&b, 0, 0, 128, 0, 0, 128, 0.25f, 0.5f);
    put_ub(&b, 0, 1, 0, 100, 0, 200, 0.5f, 0.75f);
    put_ub(&b, 2, 0, 10, 20, 30, 40, 0.1f, 0.2f);
    put_ub(&b, 2, 1, 50, 60, 70, 80, 0.3f, 0.4f);
    put_ub(&b, 3, 0, 0, 0, 64, 64, 0.25f, 0.5f);
    put_ub(&b, 3, 1, 0, 128, 0, 255, 0.5f, 1.0f);
    s = compress(&b, ICET_STRATEGY_BUFFER_1, ICET_STRATEGY_BUFFER_0);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, INTERVAL, 4, 1,
              4);
    su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, 1);
    su_u8(&e, 1); frag_ub(&e, 128, 50, 0, 228, 0.25f, 0.75f);
    su_u32(&e, 1); su_u32(&e, 2); su_u32(&e, 3);
    su_u8(&e, 2); frag_ub(&e, 10, 20, 30, 40, 0.1f, 0.2f);
    frag_ub(&e, 50, 60, 70, 80, 0.3f, 0.4f);
    su_u8(&e, 1); frag_ub(&e, 0, 96, 64, 255, 0.25f, 1.0f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 103);
    CHECK_BYTES(s, &e);
    su_end();
    th_config_end();
}

/* 2x1, 2 layers, UBYTE, every input byte below 128 (a byte of 128 or more
 * read as a signed IceTByte would be negative):
 *  p0: (100,0,0,100) [.25,.5] meets (0,100,0,120) [.5,.75]:
 *      keep = 155/255; R 100; G 155*100/255 = 60.78 -> 61; B 0;
 *      A 100 + 155*120/255 = 172.94 -> 173; [.25, .75]
 *  p1: (10,20,30,40) [.1,.2], gap, (50,60,70,80) [.3,.4]: two
 * One run (0, 2, 3): 28 + 12 + (1 + 12) + (1 + 2*12) = 78 bytes. */
static void encode_ubyte_small(void)
{
    ibuf b;
    su_bytes e;
    IceTSparseImage s;
    th_config("early bytes: encoder, UBYTE, input bytes below 128");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    ibuf_init(&b, ICET_IMAGE_COLOR_RGBA_UBYTE, 2, 2);
    put_ub(&b, 0, 0, 100, 0, 0, 100, 0.25f, 0.5f);
    put_ub(&b, 0, 1, 0, 100, 0, 120, 0.5f, 0.75f);
    put_ub(&b, 1, 0, 10, 20, 30, 40, 0.1f, 0.2f);
    put_ub(&b, 1, 1, 50, 60, 70, 80, 0.3f, 0.4f);
    s = compress(&b, ICET_STRATEGY_BUFFER_1, ICET_STRATEGY_BUFFER_0);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, INTERVAL, 2, 1,
              2);
    su_u32(&e, 0); su_u32(&e, 2); su_u32(&e, 3);
    su_u8(&e, 1); frag_ub(&e, 100, 61, 0, 173, 0.25f, 0.75f);
    su_u8(&e, 2); frag_ub(&e, 10, 20, 30, 40, 0.1f, 0.2f);
    frag_ub(&e, 50, 60, 70, 80, 0.3f, 0.4f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 78);
    CHECK_BYTES(s, &e);
    su_end();
    th_config_end();
}

/* 3x1, 2 layers, FLOAT (values exact in float):
 *  p0: (.25,0,0,.5) [.25,.5] meets (0,.5,0,.5) [.5,.75]:
 *      (.25, .5*.5, 0, .5 + .5*.5) = (.25,.25,0,.75) [.25,.75]
 *  p1: (.125,0,0,.25) [0,.125], gap, (0,0,.5,.5) [.25,1]: two
 *  p2: (0,0,.25,.25) [-0,.5] meets (.5,0,0,1) [.5,.75] (opaque):
 *      (.75*.5, 0, .25, .25 + .75) = (.375,0,.25,1) [-0,.75]
 * One run (0, 3, 4): 28 + 12 + 3 + 4*24 = 139 bytes. */
static void encode_float(void)
{
    ibuf b;
    su_bytes e;
    IceTSparseImage s;
    th_config("early bytes: encoder, FLOAT, meet / gap / -0 front");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
             ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    ibuf_init(&b, ICET_IMAGE_COLOR_RGBA_FLOAT, 3, 2);
    put_f(&b, 0, 0, 0.25f, 0.0f, 0.0f, 0.5f, 0.25f, 0.5f);
    put_f(&b, 0, 1, 0.0f, 0.5f, 0.0f, 0.5f, 0.5f, 0.75f);
    put_f(&b, 1, 0, 0.125f, 0.0f, 0.0f, 0.25f, 0.0f, 0.125f);
    put_f(&b, 1, 1, 0.0f, 0.0f, 0.5f, 0.5f, 0.25f, 1.0f);
    put_f(&b, 2, 0, 0.0f, 0.0f, 0.25f, 0.25f, -0.0f, 0.5f);
    put_f(&b, 2, 1, 0.5f, 0.0f, 0.0f, 1.0f, 0.5f, 0.75f);
    s = compress(&b, ICET_STRATEGY_BUFFER_1, ICET_STRATEGY_BUFFER_0);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_FLOAT, INTERVAL, 3, 1,
              3);
    su_u32(&e, 0); su_u32(&e, 3); su_u32(&e, 4);
    su_u8(&e, 1); frag_f(&e, 0.25f, 0.25f, 0.0f, 0.75f, 0.25f, 0.75f);
    su_u8(&e, 2); frag_f(&e, 0.125f, 0.0f, 0.0f, 0.25f, 0.0f, 0.125f);
    frag_f(&e, 0.0f, 0.0f, 0.5f, 0.5f, 0.25f, 1.0f);
    su_u8(&e, 1); frag_f(&e, 0.375f, 0.0f, 0.25f, 1.0f, -0.0f, 0.75f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 139);
    CHECK_BYTES(s, &e);
    su_end();
    th_config_end();
}

/* Merges of two ranks' lists, 3x1, one layer each:
 *  p0: a (.25,0,0,.5) [.25,.5], b (0,.5,0,.5) [.5,.75]: one fragment
 *      (.25,.25,0,.75) [.25,.75] (b is the back one whichever argument);
 *  p1: a (.125,0,0,.25) [0,.125], b (0,0,.5,.5) [.25,1]: two, a first;
 *  p2: a (0,0,.5,.5) [.5,.625], b (.5,0,0,1) [.25,.5]: b ends where a
 *      starts, so b first and a blended behind it: b is opaque, so
 *      (.5,0,0,1) [.25,.625].
 * One run (0, 3, 4): 28 + 12 + 3 + 4*24 = 139 bytes.  UBYTE: p0 only,
 * a (128,0,0,128) [.25,.5] b (0,100,0,200) [.5,.75] -> (128,50,0,228)
 * [.25,.75] (as the encoder's p0): 28 + 12 + 1 + 12 = 53 bytes. */
static void merge(void)
{
    ibuf a, b;
    su_bytes e;
    IceTSparseImage sa, sb, ab, ba;
    th_config("early bytes: merge of two lists, FLOAT, either order");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
             ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    ibuf_init(&a, ICET_IMAGE_COLOR_RGBA_FLOAT, 3, 1);
    ibuf_init(&b, ICET_IMAGE_COLOR_RGBA_FLOAT, 3, 1);
    put_f(&a, 0, 0, 0.25f, 0.0f, 0.0f, 0.5f, 0.25f, 0.5f);
    put_f(&b, 0, 0, 0.0f, 0.5f, 0.0f, 0.5f, 0.5f, 0.75f);
    put_f(&a, 1, 0, 0.125f, 0.0f, 0.0f, 0.25f, 0.0f, 0.125f);
    put_f(&b, 1, 0, 0.0f, 0.0f, 0.5f, 0.5f, 0.25f, 1.0f);
    put_f(&a, 2, 0, 0.0f, 0.0f, 0.5f, 0.5f, 0.5f, 0.625f);
    put_f(&b, 2, 0, 0.5f, 0.0f, 0.0f, 1.0f, 0.25f, 0.5f);
    sa = compress(&a, ICET_STRATEGY_BUFFER_1, ICET_STRATEGY_BUFFER_0);
    sb = compress(&b, ICET_STRATEGY_BUFFER_2, ICET_STRATEGY_BUFFER_6);
    ab = icetCompressedCompressedCompositeAlloc(sa, sb,
                                                ICET_STRATEGY_BUFFER_3);
    ba = icetCompressedCompressedCompositeAlloc(sb, sa,
                                                ICET_STRATEGY_BUFFER_4);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_FLOAT, INTERVAL, 3, 1,
              3);
    su_u32(&e, 0); su_u32(&e, 3); su_u32(&e, 4);
    su_u8(&e, 1); frag_f(&e, 0.25f, 0.25f, 0.0f, 0.75f, 0.25f, 0.75f);
    su_u8(&e, 2); frag_f(&e, 0.125f, 0.0f, 0.0f, 0.25f, 0.0f, 0.125f);
    frag_f(&e, 0.0f, 0.0f, 0.5f, 0.5f, 0.25f, 1.0f);
    su_u8(&e, 1); frag_f(&e, 0.5f, 0.0f, 0.0f, 1.0f, 0.25f, 0.625f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 139);
    /* field 5 (capacity) of a merge's result is its own; compare it too:
     * both are made for 3 pixels */
    CHECK_BYTES(ab, &e);
    CHECK_BYTES(ba, &e);
    su_end();
    th_config_end();

    th_config("early bytes: merge of two lists, UBYTE, either order, input"
              " bytes of 128 and more");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
    ibuf_init(&a, ICET_IMAGE_COLOR_RGBA_UBYTE, 1, 1);
    ibuf_init(&b, ICET_IMAGE_COLOR_RGBA_UBYTE, 1, 1);
    put_ub(&a, 0, 0, 128, 0, 0, 128, 0.25f, 0.5f);
    put_ub(&b, 0, 0, 0, 100, 0, 200, 0.5f, 0.75f);
    sa = compress(&a, ICET_STRATEGY_BUFFER_1, ICET_STRATEGY_BUFFER_0);
    sb = compress(&b, ICET_STRATEGY_BUFFER_2, ICET_STRATEGY_BUFFER_6);
    ab = icetCompressedCompressedCompositeAlloc(sa, sb,
                                                ICET_STRATEGY_BUFFER_3);
    ba = icetCompressedCompressedCompositeAlloc(sb, sa,
                                                ICET_STRATEGY_BUFFER_4);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, INTERVAL, 1, 1,
              1);
    su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, 1);
    su_u8(&e, 1); frag_ub(&e, 128, 50, 0, 228, 0.25f, 0.75f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 53);
    CHECK_BYTES(ab, &e);
    CHECK_BYTES(ba, &e);
    su_end();
    th_config_end();
}

/* Zero-length fragments, invalid input: in a 2x1 image of 2 layers,
 * pixel 0 holds the case, pixel 1 a valid fragment.  The encoder raises
 * ICET_INVALID_VALUE and still gives a layered interval image of the
 * frame's size; merging it with a valid image (either order) does not
 * crash and raises nothing or ICET_INVALID_VALUE.  No bytes checked. */
static void zero_length(void)
{
    static const char *names[] = {
        "alone [.5, .5]", "[-0, +0]", "[1, 1]",
        "meeting the fragment before it", "meeting the fragment behind it"
    };
    int f, kind;
    for (f = 0; f < 2; f++) {
        const IceTEnum cf = f ? ICET_IMAGE_COLOR_RGBA_UBYTE
                              : ICET_IMAGE_COLOR_RGBA_FLOAT;
        for (kind = 0; kind < (int)(sizeof(names)/sizeof(names[0]));
             kind++) {
            float front[2], back[2];
            int n = 1, l;
            ibuf b, v;
            IceTSparseImage s, sv, ab, ba;
            IceTEnum error;
            switch (kind) {
              case 0: front[0] = 0.5f; back[0] = 0.5f; break;
              case 1: front[0] = -0.0f; back[0] = 0.0f; break;
              case 2: front[0] = 1.0f; back[0] = 1.0f; break;
              case 3:
                n = 2;
                front[0] = 0.25f; back[0] = 0.5f;
                front[1] = 0.5f; back[1] = 0.5f;
                break;
              default:
                n = 2;
                front[0] = 0.5f; back[0] = 0.5f;
                front[1] = 0.5f; back[1] = 0.75f;
                break;
            }
            th_config("early bytes: encoder, %s, zero-length fragment %s:"
                      " ICET_INVALID_VALUE", f ? "UBYTE" : "FLOAT",
                      names[kind]);
            su_begin(ICET_COMPOSITE_MODE_BLEND, cf,
                     ICET_IMAGE_DEPTH_FLOAT_INTERVAL);
            icetDiagnostics(ICET_DIAG_OFF);
            ibuf_init(&b, cf, 2, 2);
            ibuf_init(&v, cf, 2, 2);
            for (l = 0; l < n; l++) {
                if (f) put_ub(&b, 0, l, 10*l, 20, 30, 40 + 100*l, front[l],
                              back[l]);
                else put_f(&b, 0, l, 0.125f*(float)l, 0.125f, 0.0f,
                           0.25f + 0.5f*(float)l, front[l], back[l]);
            }
            if (f) {
                put_ub(&b, 1, 0, 10, 20, 30, 40, 0.1f, 0.2f);
                put_ub(&v, 0, 0, 5, 5, 5, 50, 0.0f, 0.25f);
                put_ub(&v, 1, 0, 5, 5, 5, 50, 0.2f, 0.3f);
            } else {
                put_f(&b, 1, 0, 0.125f, 0.0f, 0.0f, 0.25f, 0.1f, 0.2f);
                put_f(&v, 0, 0, 0.0f, 0.0f, 0.125f, 0.5f, 0.0f, 0.25f);
                put_f(&v, 1, 0, 0.0f, 0.0f, 0.125f, 0.5f, 0.2f, 0.3f);
            }
            s = compress(&b, ICET_STRATEGY_BUFFER_1, ICET_STRATEGY_BUFFER_0);
            TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
            if (TH_CHECK(!icetSparseImageIsNull(s), "no sparse image")) {
                size_t bytes = 0;
                const unsigned char *raw = su_sparse_bytes(s, &bytes);
                IceTInt h[7];
                if (TH_CHECK(raw != NULL && bytes >= sizeof(h), "%zu bytes",
                             bytes)) {
                    memcpy(h, raw, sizeof(h));
                    TH_CHECK(h[0] == LAYERED_MAGIC && h[2] == INTERVAL
                             && h[3] == 2 && h[4] == 1 && h[6] >= 28
                             && (size_t)h[6] == bytes, "header: magic"
                             " 0x%X, depth 0x%X, %dx%d, %d bytes (of %zu):"
                             " not a 2x1 layered interval image",
                             (unsigned)h[0], (unsigned)h[2], (int)h[3],
                             (int)h[4], (int)h[6], bytes);
                }
            }
            sv = compress(&v, ICET_STRATEGY_BUFFER_2, ICET_STRATEGY_BUFFER_6);
            TH_CHECK_NO_ICET_ERROR();
            if (!icetSparseImageIsNull(s)) {
                ab = icetCompressedCompressedCompositeAlloc(
                    s, sv, ICET_STRATEGY_BUFFER_3);
                error = icetGetError();
                TH_CHECK(error == ICET_NO_ERROR
                         || error == ICET_INVALID_VALUE, "merge (invalid"
                         " in front): error 0x%X", (unsigned)error);
                ba = icetCompressedCompressedCompositeAlloc(
                    sv, s, ICET_STRATEGY_BUFFER_4);
                error = icetGetError();
                TH_CHECK(error == ICET_NO_ERROR
                         || error == ICET_INVALID_VALUE, "merge (invalid"
                         " behind): error 0x%X", (unsigned)error);
                TH_CHECK(!icetSparseImageIsNull(ab)
                         && !icetSparseImageIsNull(ba), "a merge gave no"
                         " image");
            }
            su_end();
            th_config_end();
        }
    }
}

int t_early_bytes(void)
{
    encode_ubyte_small();
    encode_ubyte();
    encode_float();
    merge();
    zero_length();
    return th_failures() == 0 ? 0 : 1;
}
