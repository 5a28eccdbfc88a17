/* ranks: 1 */
/* t_body_layered.c - the sparse bodies are ready for layered images: this
 * test instantiates compress_body.h, sparse_walk_body.h and cc_composite_body.h
 * with layered definitions only (no edit of a body) and checks the bytes
 * of the layered sparse format (as in src/include/IceTDevImage.h):
 *
 *   run      := u32 inactive_pixels, u32 active_pixels, u32 active_fragments,
 *               active_pixels * (IceTLayerCount n, n * fragment)
 *   fragment := colour bytes, then the 4-byte float depth; nothing aligned
 *
 * Input layout: colour and depth of (pixel p, layer l) at element p*L + l;
 * a fragment is empty iff its alpha is 0 and a pixel's fragments count up
 * to the first empty one.  The library's own layered instantiations are
 * tested through its calls elsewhere (t_layered_*). */

#include "harness.h"
#include "sparse_util.h"

#include "sparse_records.h"

#include <string.h>

#define LAYERED_MAGIC 0x004D6001
#define FRAG 8                       /* RGBA8 colour + float depth */
#define COUNT_BYTES ((IceTSizeType)sizeof(IceTLayerCount))

/* Layer count of the image being compressed (a run-time value: the body
 * only needs ICETC_PIXEL_ELEMENTS to be an expression). */
static IceTSizeType layers;

/* ---- Layered compress --------------------------------------------------- */

#define ICETC_FUNCTION        layeredCompress
#define ICETC_COLOR_BYTES     4
#define ICETC_DEPTH_BYTES     4
#define ICETC_ACTIVE(cp, dp)  ((cp)[3] != 0)
#define ICETC_PIXEL_ELEMENTS  layers
#define ICETC_RUN_HEADER_BYTES 12
#define ICETC_WRITE_RUN_EXTRA(p, fragments) \
    icetStoreU32((p), (IceTUInt)(fragments))
#define ICETC_COUNT_FRAGMENTS(cp, dp, n)                                     \
    do {                                                                     \
        (n) = 1;                                                             \
        while ((n) < layers && (cp)[4*(n) + 3] != 0) (n)++;                  \
    } while (0)
#define ICETC_WRITE_FRAGMENT_COUNT(out, n)                                   \
    do {                                                                     \
        const IceTLayerCount icet_n_ = (IceTLayerCount)(n);                  \
        memcpy((out), &icet_n_, sizeof(icet_n_));                            \
        (out) += sizeof(icet_n_);                                            \
    } while (0)
#include "compress_body.h"

/* ---- Layered split (cursor, writer) ------------------------------------- */

static IceTLayerCount load_count(const IceTByte *p)
{
    IceTLayerCount n;
    memcpy(&n, p, sizeof(n));
    return n;
}

/* Bytes and fragments of the next k records: a whole rest of run from the
 * run's fragment total, a part by walking the counts (clamped to the
 * total, so that corrupt counts cannot lead past the validated run). */
static void layered_skip(const IceTSparseCursor *c, IceTSizeType k,
                         IceTSizeType *bytes, IceTSizeType *frags)
{
    IceTSizeType i, f = 0, b = 0;
    if (k == c->active_left) {
        *bytes = k*COUNT_BYTES + c->frags_left*c->unit;
        *frags = c->frags_left;
        return;
    }
    for (i = 0; i < k; i++) {
        IceTSizeType n = load_count(c->pos + b);
        if (n > c->frags_left - f) n = c->frags_left - f;
        f += n;
        b += COUNT_BYTES + n*c->unit;
    }
    *bytes = b;
    *frags = f;
}

#define ICETS_NAME(x) x##Layered
#define ICETS_RUN_HEADER_BYTES 12
#define ICETS_READ_RUN_EXTRA(p, c) \
    ((c)->frags_left = (IceTSizeType)icetLoadU32(p))
#define ICETS_WRITE_RUN_EXTRA(p, w) icetStoreU32((p), (IceTUInt)(w)->frags)
#define ICETS_SECTION_BYTES(c, active) \
    ((IceTInt64)(active)*COUNT_BYTES + (IceTInt64)(c)->frags_left*(c)->unit)
#define ICETS_SKIP_RECORDS(c, k, bytes, frags) \
    layered_skip((c), (k), &(bytes), &(frags))
#include "sparse_walk_body.h"

/* ---- Layered sparse-with-sparse: merge fragment lists by depth ---------- */

static void layered_merge(IceTSparseCursor *f, IceTSparseCursor *b,
                          IceTSparseWriter *w)
{
    const IceTSizeType nf = load_count(f->pos), nb = load_count(b->pos);
    const IceTByte *pf = f->pos + COUNT_BYTES, *pb = b->pos + COUNT_BYTES;
    const IceTByte *ef = pf + nf*FRAG, *eb = pb + nb*FRAG;
    const IceTLayerCount total = (IceTLayerCount)(nf + nb);
    memcpy(w->out, &total, sizeof(total));
    w->out += COUNT_BYTES;
    while (pf < ef || pb < eb) {
        /* Front first on equal depth. */
        const IceTByte **from =
            pb >= eb || (pf < ef && icetLoadF32(pf + 4) <= icetLoadF32(pb + 4))
            ? &pf : &pb;
        memcpy(w->out, *from, FRAG);
        w->out += FRAG;
        *from += FRAG;
    }
    f->pos = ef;
    b->pos = eb;
    f->frags_left -= nf;
    b->frags_left -= nb;
    w->frags += nf + nb;
}

#define ICETCC_FUNCTION      layeredSparseComposite
#define ICETCC_SPLIT_NAME(x) x##Layered
#define ICETCC_MERGE(f, b, w) layered_merge((f), (b), (w))
#include "cc_composite_body.h"

/* ---- Helpers ------------------------------------------------------------ */

typedef struct {
    IceTUByte color[64][4][4];      /* [pixel][layer] RGBA */
    float depth[64][4];
    int n, layers;
} layered_input;

static void input_init(layered_input *in, int n, int num_layers)
{
    memset(in, 0, sizeof(*in));
    in->n = n;
    in->layers = num_layers;
}

/* Fragment (p, l): colour (p+1)*16 + l + 1 in every channel but alpha. */
static void input_set(layered_input *in, int p, int l, float depth)
{
    IceTUByte v = (IceTUByte)((p + 1)*16 + l + 1);
    in->color[p][l][0] = v;
    in->color[p][l][1] = (IceTUByte)(v + 1);
    in->color[p][l][2] = (IceTUByte)(v + 2);
    in->color[p][l][3] = 255;
    in->depth[p][l] = depth;
}

/* Packs the input to the element layout p*L + l. */
static void input_pack(const layered_input *in, IceTUByte *color,
                       float *depth)
{
    int p, l;
    for (p = 0; p < in->n; p++) {
        for (l = 0; l < in->layers; l++) {
            memcpy(color + 4*(p*in->layers + l), in->color[p][l], 4);
            depth[p*in->layers + l] = in->depth[p][l];
        }
    }
}

static void expect_fragment(su_bytes *e, const layered_input *in, int p,
                            int l)
{
    su_raw(e, in->color[p][l], 4);
    su_f32(e, in->depth[p][l]);
}

/* Layered compress of pixels [first, first + count) into buffer; writes
 * the header the library would (magic with the layered bit). */
static void compress_layered(const layered_input *in, int first, int count,
                             IceTByte *buffer)
{
    static IceTUByte color[64*4*4];
    static float depth[64*4];
    IceTCompressWalk walk;
    IceTInt header[7];
    IceTByte *end;
    input_pack(in, color, depth);
    layers = in->layers;
    walk.color = (const IceTByte *)color;
    walk.depth = (const IceTByte *)depth;
    walk.source_width = in->n;
    walk.width = in->n;
    walk.region[0] = 0; walk.region[1] = 0;
    walk.region[2] = in->n; walk.region[3] = 1;
    walk.source_x = 0; walk.source_y = 0;
    walk.first = first;
    walk.count = count;
    end = layeredCompress(&walk, buffer + 28);
    header[0] = LAYERED_MAGIC;
    header[1] = ICET_IMAGE_COLOR_RGBA_UBYTE;
    header[2] = ICET_IMAGE_DEPTH_FLOAT;
    header[3] = count;
    header[4] = 1;
    header[5] = in->n;
    header[6] = (IceTInt)(end - buffer);
    memcpy(buffer, header, sizeof(header));
}

static IceTInt used_bytes(const IceTByte *buffer)
{
    IceTInt n;
    memcpy(&n, buffer + 24, 4);
    return n;
}

/* Copy of pixels [first, first + count) with the layered split body. */
static int copy_layered(const IceTByte *in, int first, int count,
                        IceTByte *out)
{
    IceTSparseCursor c;
    IceTSparseWriter w;
    IceTInt header[7];
    memcpy(header, in, sizeof(header));
    CursorInitLayered(&c, in + 28, in + header[6], header[3]*header[4], FRAG);
    if (!SkipLayered(&c, first)) return 0;
    WriterBeginLayered(&w, out + 28);
    if (!CopyLayered(&c, count, &w)) return 0;
    header[3] = count;
    header[4] = 1;
    header[6] = (IceTInt)(WriterEndLayered(&w) - out);
    memcpy(out, header, sizeof(header));
    return 1;
}

/* The 4-pixel example: 2, 0, 1, 2 active fragments, 2 layers. */
static void example_input(layered_input *in)
{
    input_init(in, 4, 2);
    input_set(in, 0, 0, 0.1f);
    input_set(in, 0, 1, 0.2f);
    input_set(in, 2, 0, 0.3f);
    input_set(in, 3, 0, 0.4f);
    input_set(in, 3, 1, 0.5f);
}

/* ---- Tests -------------------------------------------------------------- */

static void layered_example_bytes(void)
{
    static IceTByte buffer[1024];
    layered_input in;
    su_bytes e;
    th_config("layered compress: section 11.2 example, 95 bytes");
    example_input(&in);
    compress_layered(&in, 0, 4, buffer);
    /* (0,1,2)[2 f00 f01] (1,2,3)[1 f20][2 f30 f31] */
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 4, 1, 4);
    su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, 2);
    su_u8(&e, 2); expect_fragment(&e, &in, 0, 0);
    expect_fragment(&e, &in, 0, 1);
    su_u32(&e, 1); su_u32(&e, 2); su_u32(&e, 3);
    su_u8(&e, 1); expect_fragment(&e, &in, 2, 0);
    su_u8(&e, 2); expect_fragment(&e, &in, 3, 0);
    expect_fragment(&e, &in, 3, 1);
    su_finish(&e);
    TH_CHECK_INT(sizeof(IceTLayerCount), 1);
    TH_CHECK_INT(e.n, 95);
    TH_CHECK_INT(used_bytes(buffer), 95);
    TH_CHECK_BYTES(buffer, e.b, e.n);

    /* Pixels [1,4): (1,2,3)[1 f20][2 f30 f31] = 28 + 12 + 9 + 17 = 66. */
    compress_layered(&in, 1, 3, buffer);
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 3, 1, 4);
    su_u32(&e, 1); su_u32(&e, 2); su_u32(&e, 3);
    su_u8(&e, 1); expect_fragment(&e, &in, 2, 0);
    su_u8(&e, 2); expect_fragment(&e, &in, 3, 0);
    expect_fragment(&e, &in, 3, 1);
    su_finish(&e);
    TH_CHECK_INT(e.n, 66);
    TH_CHECK_BYTES(buffer, e.b, e.n);
    th_config_end();
}

/* Fragments after the first empty one are ignored; a pixel whose first
 * fragment is empty is inactive; trailing background is a (n,0,0) run. */
static void layered_empty_rules(void)
{
    static IceTByte buffer[1024];
    layered_input in;
    su_bytes e;
    th_config("layered compress: counts stop at the first empty fragment");
    input_init(&in, 4, 3);
    input_set(&in, 0, 0, 0.1f);     /* A _ A -> 1 fragment */
    input_set(&in, 0, 2, 0.3f);
    input_set(&in, 1, 1, 0.2f);     /* _ A A -> inactive */
    input_set(&in, 1, 2, 0.4f);
    /* pixels 2, 3 empty */
    compress_layered(&in, 0, 4, buffer);
    /* (0,1,1)[1 f00] (3,0,0) = 28 + 12 + 9 + 12 = 61 */
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 4, 1, 4);
    su_u32(&e, 0); su_u32(&e, 1); su_u32(&e, 1);
    su_u8(&e, 1); expect_fragment(&e, &in, 0, 0);
    su_u32(&e, 3); su_u32(&e, 0); su_u32(&e, 0);
    su_finish(&e);
    TH_CHECK_INT(e.n, 61);
    TH_CHECK_BYTES(buffer, e.b, e.n);
    th_config_end();
}

/* Copy of every range == layered compress of that range, byte for byte
 * (header aside from field 5, which both set to the input's count). */
static void layered_copy_ranges(void)
{
    static IceTByte whole[8192], copied[8192], direct[8192];
    layered_input in;
    th_rng rng;
    int p, l, first, count, bad_first = -1, bad_count = -1;
    th_config("layered split body: copy of every range == compress of it");
    th_rng_seed(&rng, 99);
    input_init(&in, 40, 3);
    for (p = 0; p < in.n; p++) {
        int frags = th_rng_range(&rng, -2, 3);     /* runs of empties */
        for (l = 0; l < frags; l++) {
            input_set(&in, p, l, (float)(l + 1)*0.2f);
        }
    }
    compress_layered(&in, 0, in.n, whole);
    for (first = 0; first <= in.n && bad_first < 0; first++) {
        for (count = 0; first + count <= in.n; count++) {
            compress_layered(&in, first, count, direct);
            if (!copy_layered(whole, first, count, copied)
                || used_bytes(copied) != used_bytes(direct)
                || memcmp(copied, direct, (size_t)used_bytes(direct)) != 0) {
                bad_first = first;
                bad_count = count;
                break;
            }
        }
    }
    TH_CHECK(bad_first < 0, "range [%d, +%d) differs", bad_first, bad_count);

    /* A cut inside an active run walks records: [3,4) of the example is
     * (0,1,2)[2 f30 f31], found by skipping pixel 2 record by record. */
    example_input(&in);
    compress_layered(&in, 0, 4, whole);
    TH_CHECK(copy_layered(whole, 3, 1, copied), "copy failed");
    TH_CHECK_INT(used_bytes(copied), 28 + 12 + 1 + 2*FRAG);
    th_config_end();
}

static void layered_merge_bytes(void)
{
    static IceTByte front[1024], back[1024], out[1024];
    layered_input fi, bi;
    IceTSparseCursor fc, bc;
    IceTByte *end;
    su_bytes e;
    IceTInt header[7];
    th_config("layered sparse with sparse: fragments merged by depth");
    example_input(&fi);
    input_init(&bi, 4, 1);
    input_set(&bi, 0, 0, 0.15f);
    input_set(&bi, 1, 0, 0.6f);
    input_set(&bi, 3, 0, 0.4f);     /* ties with front's 0.4: front first */
    compress_layered(&fi, 0, 4, front);
    compress_layered(&bi, 0, 4, back);
    CursorInitLayered(&fc, front + 28, front + used_bytes(front), 4, FRAG);
    CursorInitLayered(&bc, back + 28, back + used_bytes(back), 4, FRAG);
    end = layeredSparseComposite(&fc, &bc, 4, out + 28);
    TH_CHECK(end != NULL, "merge failed");
    if (end == NULL) {
        th_config_end();
        return;
    }
    memcpy(header, front, sizeof(header));
    header[6] = (IceTInt)(end - out);
    memcpy(out, header, sizeof(header));
    /* (0,4,8) [3: f00 .1, b0 .15, f01 .2] [1: b1 .6] [1: f20 .3]
     *         [3: f30 .4, b3 .4, f31 .5]  = 28 + 12 + 25+9+9+25 = 108 */
    su_header(&e, LAYERED_MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 4, 1, 4);
    su_u32(&e, 0); su_u32(&e, 4); su_u32(&e, 8);
    su_u8(&e, 3); expect_fragment(&e, &fi, 0, 0);
    expect_fragment(&e, &bi, 0, 0); expect_fragment(&e, &fi, 0, 1);
    su_u8(&e, 1); expect_fragment(&e, &bi, 1, 0);
    su_u8(&e, 1); expect_fragment(&e, &fi, 2, 0);
    su_u8(&e, 3); expect_fragment(&e, &fi, 3, 0);
    expect_fragment(&e, &bi, 3, 0); expect_fragment(&e, &fi, 3, 1);
    su_finish(&e);
    TH_CHECK_INT(e.n, 108);
    TH_CHECK_INT(used_bytes(out), 108);
    TH_CHECK_BYTES(out, e.b, e.n);
    th_config_end();
}

int t_body_layered(void)
{
    layered_example_bytes();
    layered_empty_rules();
    layered_copy_ranges();
    layered_merge_bytes();
    return th_failures() == 0 ? 0 : 1;
}
