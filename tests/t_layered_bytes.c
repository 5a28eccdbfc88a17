/* ranks: 1 */
/* t_layered_bytes.c - the library's layered formats byte for byte
 * (src/include/IceTDevImage.h; values worked out here): sizes of the layered
 * buffers, compression of caller fragment buffers (the 95-byte example,
 * empty-fragment rules, unread slots), copy/split of sparse layered
 * images, the merge of fragment lists with its tie rule (the same bytes
 * whatever the argument order), the final blend, and the depth errors. */

#include "harness.h"
#include "reference.h"
#include "sparse_util.h"

#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LAYERED_MAGIC 0x004D6001

/* Fragment colours of pixel p layer l (RGBA8, alpha 255 or given). */
typedef struct {
    IceTUByte color[16][4][4];
    float depth[16][4];
    int n, layers;
} frags;

static void frags_init(frags *f, int n, int layers)
{
    int p, l;
    memset(f, 0, sizeof(*f));
    f->n = n;
    f->layers = layers;
    /* Unread slots hold garbage: colour and NaN depth behind an alpha 0. */
    for (p = 0; p < n; p++) {
        for (l = 0; l < layers; l++) {
            f->color[p][l][0] = 0xEE;
            f->depth[p][l] = NAN;
        }
    }
}

static void frags_set(frags *f, int p, int l, float depth, int alpha)
{
    IceTUByte v = (IceTUByte)((p + 1)*16 + l + 1);
    f->color[p][l][0] = (IceTUByte)(v < alpha ? v : alpha);
    f->color[p][l][1] = (IceTUByte)(v/2);
    f->color[p][l][2] = 0;
    f->color[p][l][3] = (IceTUByte)alpha;
    f->depth[p][l] = depth;
}

static void frag_bytes(su_bytes *e, const frags *f, int p, int l)
{
    su_raw(e, f->color[p][l], 4);
    su_f32(e, f->depth[p][l]);
}

/* Packs to element p*L + l and compresses with the library. */
static IceTSparseImage compress(const frags *f, IceTEnum pname)
{
    /* One pair per state buffer name: the pointer image refers to them. */
    static IceTUByte colors[8][16*4*4];
    static float depths[8][16*4];
    IceTUByte *color = colors[(pname - ICET_STRATEGY_BUFFER_0) & 7];
    float *depth = depths[(pname - ICET_STRATEGY_BUFFER_0) & 7];
    IceTImage image;
    IceTSparseImage sparse;
    int p, l;
    for (p = 0; p < f->n; p++) {
        for (l = 0; l < f->layers; l++) {
            memcpy(color + 4*(p*f->layers + l), f->color[p][l], 4);
            depth[p*f->layers + l] = f->depth[p][l];
        }
    }
    image = icetGetStatePointerLayeredImage(ICET_STRATEGY_BUFFER_0, f->n, 1,
                                            (IceTLayerCount)f->layers,
                                            color, depth);
    sparse = icetGetStateBufferSparseLayeredImage(pname, f->n, 1,
                                                  (IceTLayerCount)f->layers);
    icetCompressImage(image, sparse);
    return sparse;
}

static void example(frags *f)
{
    frags_init(f, 4, 2);
    frags_set(f, 0, 0, 0.1f, 255);
    frags_set(f, 0, 1, 0.2f, 255);
    frags_set(f, 2, 0, 0.3f, 255);
    frags_set(f, 3, 0, 0.4f, 255);
    frags_set(f, 3, 1, 0.5f, 255);
}

static void sizes(void)
{
    th_config("layered buffer sizes");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    TH_CHECK_INT(sizeof(IceTLayerCount), 1);
    TH_CHECK_INT(icetLayeredImagePointerBufferSize(),
                 sizeof(void *) == 8 ? 52 : 40);
    /* 28 + 1 + 4*3*2*(4 + 4) */
    TH_CHECK_INT(icetLayeredImageBufferSize(4, 3, 2), 28 + 1 + 24*8);
    /* 40 + 12*(1 + 2*8) */
    TH_CHECK_INT(icetSparseLayeredImageBufferSize(4, 3, 2), 40 + 12*17);
    /* pixel of 1 byte: + 11 * 6 */
    TH_CHECK_INT(icetSparseLayeredImageBufferSizeType(
                     ICET_IMAGE_COLOR_RGBA_FLOAT, ICET_IMAGE_DEPTH_FLOAT,
                     4, 3, 0), 40 + 12 + 11*6);
    {
        IceTSparseImage s = icetGetStateBufferSparseLayeredImage(
            ICET_STRATEGY_BUFFER_1, 3, 2, 1);
        su_bytes e;
        TH_CHECK(icetSparseImageIsLayered(s), "not layered");
        su_reset(&e);
        su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
                  ICET_IMAGE_DEPTH_FLOAT, 3, 2, 6);
        su_u32(&e, 6); su_u32(&e, 0); su_u32(&e, 0);
        su_finish(&e);
        TH_CHECK_INT(e.n, 40);
        SU_CHECK_SPARSE(s, &e);
    }
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

static void example_bytes(void)
{
    frags f;
    su_bytes e;
    IceTSparseImage s;
    th_config("layered compress: the 95-byte example, garbage slots unread");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    example(&f);
    s = compress(&f, ICET_STRATEGY_BUFFER_1);
    TH_CHECK_NO_ICET_ERROR();
    su_reset(&e);
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 4, 1, 4);
    su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, 2);
    su_u8(&e, 2); frag_bytes(&e, &f, 0, 0); frag_bytes(&e, &f, 0, 1);
    su_u32(&e, 1); su_u32(&e, 2); su_u32(&e, 3);
    su_u8(&e, 1); frag_bytes(&e, &f, 2, 0);
    su_u8(&e, 2); frag_bytes(&e, &f, 3, 0); frag_bytes(&e, &f, 3, 1);
    su_finish(&e);
    TH_CHECK_INT(e.n, 95);
    SU_CHECK_SPARSE(s, &e);

    /* A zero-alpha fragment with colour is empty; what follows is never
     * read (NaN depths there raise nothing). */
    frags_init(&f, 3, 3);
    frags_set(&f, 0, 0, 0.5f, 255);
    frags_set(&f, 0, 1, 0.25f, 0);       /* empty, colour kept: dropped */
    frags_set(&f, 0, 2, 0.75f, 255);     /* after an empty one: unread */
    frags_set(&f, 2, 0, 1.0f, 10);       /* depth exactly 1 is allowed */
    s = compress(&f, ICET_STRATEGY_BUFFER_1);
    TH_CHECK_NO_ICET_ERROR();
    su_reset(&e);
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 3, 1, 3);
    su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, 1);
    su_u8(&e, 1); frag_bytes(&e, &f, 0, 0);
    su_u32(&e, 1); su_u32(&e, 1); su_u32(&e, 1);
    su_u8(&e, 1); frag_bytes(&e, &f, 2, 0);
    su_finish(&e);
    SU_CHECK_SPARSE(s, &e);
    su_end();
    th_config_end();
}

static void depth_errors(void)
{
    frags f;
    th_config("layered compress: NaN, out of range and unsorted depths");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    icetDiagnostics(ICET_DIAG_OFF);
    frags_init(&f, 2, 2);
    frags_set(&f, 1, 0, NAN, 255);
    compress(&f, ICET_STRATEGY_BUFFER_1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    frags_init(&f, 2, 2);
    frags_set(&f, 0, 0, 0.5f, 255);
    frags_set(&f, 0, 1, 0.25f, 255);
    compress(&f, ICET_STRATEGY_BUFFER_1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    frags_init(&f, 2, 2);
    frags_set(&f, 0, 0, 0.5f, 255);
    frags_set(&f, 0, 1, 1.5f, 255);
    compress(&f, ICET_STRATEGY_BUFFER_1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    frags_init(&f, 2, 2);
    frags_set(&f, 0, 0, -0.0f, 255);     /* -0 is a depth of 0 */
    frags_set(&f, 0, 1, 0.0f, 255);
    compress(&f, ICET_STRATEGY_BUFFER_1);
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

/* Two, four and eight layers of RGBA_FLOAT or RGBA_UBYTE colour (the encoder's
 * vector path on x86-64, its loops elsewhere: the same bytes and findings
 * either way).  Slots behind the first empty fragment hold garbage, a NaN
 * depth among it, that must neither be sent nor raise anything; a NaN, an
 * out-of-range or an unsorted depth in an active fragment raises
 * ICET_INVALID_VALUE (the unsorted one at fragment L/2: across the two
 * groups of four at L = 8). */
static void vector_layers(int L, int is_float)
{
    static IceTFloat color[5*8*4];
    static IceTUByte bytes[5*8*4];
    static IceTFloat depth[5*8];
    /* Fragments a pixel (pixel 1 is empty). */
    static const int count2[5] = { 2, 0, 1, 2, 1 };
    static const int count4[5] = { 4, 0, 2, 3, 1 };
    static const int count8[5] = { 8, 0, 5, 3, 6 };
    const int *count = L == 2 ? count2 : L == 4 ? count4 : count8;
    const int cb = is_float ? 16 : 4;
    const IceTEnum format = is_float ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                     : ICET_IMAGE_COLOR_RGBA_UBYTE;
    const IceTByte *colors = is_float ? (const IceTByte *)color
                                      : (const IceTByte *)bytes;
    su_bytes e;
    IceTSparseImage s;
    IceTImage image;
    int p, l, bad, rest;

    th_config("layered compress: %d %s layers, bytes and findings", L,
              is_float ? "float" : "ubyte");
    su_begin(ICET_COMPOSITE_MODE_BLEND, format, ICET_IMAGE_DEPTH_FLOAT);
    icetDiagnostics(ICET_DIAG_OFF);
    for (bad = 0; bad < 5; bad++) {
        for (p = 0; p < 5; p++) {
            for (l = 0; l < L; l++) {
                IceTFloat *c = color + 4*(L*p + l);
                IceTUByte *b = bytes + 4*(L*p + l);
                const int live = l < count[p];
                c[0] = 0.125f*(IceTFloat)(p + 1);
                c[1] = 0.0625f*(IceTFloat)(l + 1);
                c[2] = live ? 0.25f : 7.0f;
                c[3] = live ? 0.5f : (l == count[p] ? 0.0f : 1.0f);
                b[0] = (IceTUByte)(16*(p + 1));
                b[1] = (IceTUByte)(l + 1);
                b[2] = live ? 64 : 0xEE;
                b[3] = live ? 128 : (l == count[p] ? 0 : 255);
                depth[L*p + l] = live ? 0.1f*(IceTFloat)(p + 1)
                                        + 0.01f*(IceTFloat)l
                                      : NAN;
            }
        }
        /* bad 1-3 damage an active fragment of pixel 0 or 3; bad 4 puts
         * equal depths in pixel 3 (allowed). */
        if (bad == 1) depth[L*0 + L - 1] = NAN;
        if (bad == 2) depth[L*3 + count[3] - 1] = 1.5f;
        if (bad == 3) depth[L*0 + L/2] = 0.0f;
        if (bad == 4) depth[L*3 + count[3] - 1] = depth[L*3 + count[3] - 2];
        image = icetGetStatePointerLayeredImage(ICET_STRATEGY_BUFFER_0, 5, 1,
                                                (IceTLayerCount)L, colors,
                                                depth);
        s = icetGetStateBufferSparseLayeredImage(ICET_STRATEGY_BUFFER_1, 5,
                                                 1, (IceTLayerCount)L);
        icetCompressImage(image, s);
        if (bad >= 1 && bad <= 3) {
            TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
            continue;
        }
        TH_CHECK_NO_ICET_ERROR();
        if (bad == 4) continue;   /* ties may be reordered: not these bytes */
        su_reset(&e);
        su_header(&e, LAYERED_MAGIC, (IceTInt)format, ICET_IMAGE_DEPTH_FLOAT,
                  5, 1, 5);
        /* Run 1: pixel 0; run 2: pixel 1 empty, pixels 2-4. */
        su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, (unsigned)count[0]);
        su_u8(&e, (unsigned)count[0]);
        for (l = 0; l < count[0]; l++) {
            su_raw(&e, colors + cb*l, (size_t)cb);
            su_f32(&e, depth[l]);
        }
        rest = count[2] + count[3] + count[4];
        su_u32(&e, 1); su_u32(&e, 3); su_u32(&e, (unsigned)rest);
        for (p = 2; p < 5; p++) {
            su_u8(&e, (unsigned)count[p]);
            for (l = 0; l < count[p]; l++) {
                su_raw(&e, colors + cb*(L*p + l), (size_t)cb);
                su_f32(&e, depth[L*p + l]);
            }
        }
        su_finish(&e);
        /* header, two run headers, four counts, a fragment's bytes each */
        TH_CHECK_INT(e.n, 28 + 2*12 + 4 + (cb + 4)*(count[0] + rest));
        SU_CHECK_SPARSE(s, &e);
    }
    su_end();
    th_config_end();
}

/* Copies of ranges equal compressing the range directly. */
static void copy_ranges(void)
{
    frags f;
    th_rng rng;
    int p, l, first, count, bad = -1;
    IceTSparseImage whole;
    th_config("layered copy pixels == compress of the range");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    th_rng_seed(&rng, 7);
    frags_init(&f, 16, 3);
    for (p = 0; p < 16; p++) {
        int n = th_rng_range(&rng, -2, 3);
        for (l = 0; l < n; l++) frags_set(&f, p, l, 0.25f*(float)l, 200);
    }
    whole = compress(&f, ICET_STRATEGY_BUFFER_2);
    for (first = 0; first < 16 && bad < 0; first++) {
        for (count = 1; first + count <= 16; count++) {
            frags part;
            IceTSparseImage direct, copy;
            size_t nd, nc;
            const unsigned char *bd, *bc;
            frags_init(&part, count, 3);
            memcpy(part.color, f.color[first], sizeof(f.color[0])*count);
            memcpy(part.depth, f.depth[first], sizeof(f.depth[0])*count);
            direct = compress(&part, ICET_STRATEGY_BUFFER_3);
            copy = icetGetStateBufferSparseLayeredImage(
                ICET_STRATEGY_BUFFER_4, count, 1, 3);
            icetSparseImageCopyPixels(whole, first, count, copy);
            bd = su_sparse_bytes(direct, &nd);
            bc = su_sparse_bytes(copy, &nc);
            /* field 5 (capacity) may differ; compare the rest */
            if (nd != nc || memcmp(bd, bc, 20) != 0
                || memcmp(bd + 24, bc + 24, nd - 24) != 0) {
                bad = first*100 + count;
                break;
            }
        }
    }
    TH_CHECK(bad < 0, "range first*100+count = %d differs", bad);
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

/* A whole copy of a layered image whose runs include a zero-length one
 * (validation accepts them) into an output sized by
 * icetSparseLayeredImageBufferSize: the copy is canonical and stays inside
 * the output (a raw copy of the used bytes wrote 12 bytes past it). */
static void copy_zero_length_run(void)
{
    const IceTLayerCount one = 1;
    const float fragment[5] = { 0.25f, 0.5f, 0.125f, 0.5f, 0.75f };
    su_bytes in, want;
    IceTSparseImage src, out;
    IceTSizeType bound;
    unsigned char *buffer, *copy;
    size_t i, guard_bad = 0;
    th_config("layered whole copy of zero-length runs stays in its bound");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
             ICET_IMAGE_DEPTH_FLOAT);
    su_header(&in, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_FLOAT,
              ICET_IMAGE_DEPTH_FLOAT, 1, 1, 1);
    su_u32(&in, 0); su_u32(&in, 0); su_u32(&in, 0);     /* (0,0) no frags */
    su_u32(&in, 0); su_u32(&in, 1); su_u32(&in, 1);
    su_raw(&in, &one, sizeof(one));
    su_raw(&in, fragment, sizeof(fragment));
    su_finish(&in);
    copy = su_alloc(in.n);
    memcpy(copy, in.b, in.n);
    src = icetSparseImageNull();
    src.opaque_internals = copy;

    bound = icetSparseLayeredImageBufferSize(1, 1, 1);
    buffer = su_alloc((size_t)bound + 64);
    memset(buffer, 0xA5, (size_t)bound + 64);
    out = icetSparseLayeredImageAssignBuffer(buffer, 1, 1);
    icetSparseImageCopyPixels(src, 0, 1, out);
    TH_CHECK_NO_ICET_ERROR();
    for (i = (size_t)bound; i < (size_t)bound + 64; i++) {
        if (buffer[i] != 0xA5) guard_bad++;
    }
    TH_CHECK(guard_bad == 0, "%d bytes written past the %d-byte bound",
             (int)guard_bad, (int)bound);
    su_header(&want, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_FLOAT,
              ICET_IMAGE_DEPTH_FLOAT, 1, 1, 1);
    su_u32(&want, 0); su_u32(&want, 1); su_u32(&want, 1);
    su_raw(&want, &one, sizeof(one));
    su_raw(&want, fragment, sizeof(fragment));
    su_finish(&want);
    SU_CHECK_SPARSE(out, &want);
    su_end();
    th_config_end();
}

/* Merge: fragments by depth, ties by colour bytes, either argument order
 * the same bytes; then the blend of the merged pixel. */
static void merge(void)
{
    frags a, b;
    IceTSparseImage sa, sb, ab, ba;
    size_t n1, n2;
    const unsigned char *b1, *b2;
    su_bytes e;
    th_config("layered merge: depth order, ties by colour, order-free");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    frags_init(&a, 2, 2);
    frags_init(&b, 2, 1);
    frags_set(&a, 0, 0, 0.25f, 128);
    frags_set(&a, 0, 1, 0.5f, 128);
    frags_set(&b, 0, 0, 0.25f, 64);      /* ties a's first fragment */
    frags_set(&b, 1, 0, 0.75f, 255);
    sa = compress(&a, ICET_STRATEGY_BUFFER_2);
    sb = compress(&b, ICET_STRATEGY_BUFFER_3);
    ab = icetCompressedCompressedCompositeAlloc(sa, sb,
                                                ICET_STRATEGY_BUFFER_4);
    ba = icetCompressedCompressedCompositeAlloc(sb, sa,
                                                ICET_STRATEGY_BUFFER_5);
    TH_CHECK_NO_ICET_ERROR();
    b1 = su_sparse_bytes(ab, &n1);
    b2 = su_sparse_bytes(ba, &n2);
    TH_CHECK(n1 == n2 && memcmp(b1 + 28, b2 + 28, n1 - 28) == 0,
             "merge depends on argument order");
    /* Colours (p=0,l=0) of a: (17,8,0,128); of b: (17,8,0,64): a's bytes
     * are larger at byte 3, so b's fragment comes first. */
    su_reset(&e);
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 2, 1, 2);
    su_u32(&e, 0); su_u32(&e, 2); su_u32(&e, 4);
    su_u8(&e, 3); frag_bytes(&e, &b, 0, 0); frag_bytes(&e, &a, 0, 0);
    frag_bytes(&e, &a, 0, 1);
    su_u8(&e, 1); frag_bytes(&e, &b, 1, 0);
    su_finish(&e);
    TH_CHECK(n1 == e.n && memcmp(b1 + 28, e.b + 28, e.n - 28) == 0,
             "merged bytes differ from the hand-computed ones");

    /* The blend of the merged image, over a coloured background: float
     * back to front, rounded once; checked against the reference. */
    {
        static const IceTFloat bg[4] = { 0.2f, 0.4f, 0.6f, 1.0f };
        IceTImage out = su_image(2, 1);
        const IceTUByte *got;
        double exact[4];
        IceTUByte cols[3][4];
        float deps[3];
        int c;
        icetStateSetFloatv(ICET_TRUE_BACKGROUND_COLOR, 4, bg);
        icetDecompressImage(ab, out);
        TH_CHECK_NO_ICET_ERROR();
        got = icetImageGetColorcub(out);
        memcpy(cols[0], a.color[0][0], 4); deps[0] = 0.25f;
        memcpy(cols[1], a.color[0][1], 4); deps[1] = 0.5f;
        memcpy(cols[2], b.color[0][0], 4); deps[2] = 0.25f;
        {
            double bgd[4] = { 0.2f, 0.4f, 0.6f, 1.0f };
            ref_blend_fragments(ICET_IMAGE_COLOR_RGBA_UBYTE, cols, deps, 3,
                                bgd, exact);
        }
        for (c = 0; c < 4; c++) {
            int want = ref_to_ubyte(exact[c]);
            TH_CHECK(got != NULL && abs((int)got[c] - want) <= 1,
                     "channel %d: %d, reference %d", c,
                     got ? (int)got[c] : -1, want);
        }
        TH_CHECK(icetImageGetDepthcf(out) != NULL
                 && icetImageGetDepthcf(out)[0] == 0.25f
                 && icetImageGetDepthcf(out)[1] == 0.75f,
                 "depth is not the front-most fragment's");
    }
    su_end();
    th_config_end();
}

int t_layered_bytes(void)
{
    sizes();
    example_bytes();
    depth_errors();
    vector_layers(2, 1);
    vector_layers(4, 1);
    vector_layers(8, 1);
    vector_layers(2, 0);
    vector_layers(4, 0);
    vector_layers(8, 0);
    copy_ranges();
    copy_zero_length_run();
    merge();
    return th_failures() == 0 ? 0 : 1;
}
