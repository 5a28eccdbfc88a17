/* ranks: 1 */
/* t_split_interlace.c - work on sparse images without decoding them:
 * copy-pixels equals compressing the same range, byte for byte, over many
 * ranges; split part sizes follow the rule of expected_sizes (each of p
 * parts gets (n/e)*(e/p) pixels, the n % e left over go e/p at a time to
 * the first parts; hand-worked cases below) and the parts reassemble the
 * image, in place too; interlace + split + decompress at
 * icetGetInterlaceOffset reproduces the image (e = 13, 97); e < 2 is a
 * plain copy; bad arguments raise ICET_INVALID_VALUE. */

#include "harness.h"
#include "sparse_util.h"

#include <IceTDevImage.h>

#include <string.h>

#define MAGIC 0x004D6000

/* A w x h image of the current formats whose active pixels come in runs
 * (activity flips with probability 1/4), with random values. */
static IceTImage random_image(IceTEnum mode, int w, int h,
                              unsigned long long seed)
{
    IceTImage image = su_image(w, h);
    IceTSizeType cb;
    unsigned char *c = (unsigned char *)icetImageGetColorVoid(image, &cb);
    float *d = icetImageGetDepthFormat(image) == ICET_IMAGE_DEPTH_FLOAT
             ? icetImageGetDepthf(image) : NULL;
    th_rng rng;
    int i, active = 0;
    th_rng_seed(&rng, seed);
    for (i = 0; i < w*h; i++) {
        IceTSizeType k;
        if (th_rng_range(&rng, 0, 3) == 0) active = !active;
        for (k = 0; k < cb; k++) {
            c[i*cb + k] = (unsigned char)th_rng_range(&rng, 1, 255);
        }
        if (cb == 16) {
            /* Floats: keep them finite and the alpha non-zero. */
            float f[4] = {0.5f, 0.25f, 0.125f, 0.75f};
            f[0] = (float)th_rng_unit(&rng);
            memcpy(c + i*cb, f, 16);
        }
        if (mode == ICET_COMPOSITE_MODE_BLEND && !active) {
            if (cb == 4) c[i*cb + 3] = 0;
            else memset(c + i*cb + 12, 0, 4);
        }
        if (d != NULL) {
            d[i] = mode == ICET_COMPOSITE_MODE_Z_BUFFER && !active
                 ? 1.0f : (float)th_rng_unit(&rng)*0.9f;
        }
    }
    return image;
}

static int same_sparse_bytes(IceTSparseImage a, IceTSparseImage b)
{
    size_t na, nb;
    const unsigned char *pa = su_sparse_bytes(a, &na);
    const unsigned char *pb = su_sparse_bytes(b, &nb);
    return na == nb && memcmp(pa, pb, na) == 0;
}

static void copy_ranges(IceTEnum mode, IceTEnum color, IceTEnum depth,
                        const char *name)
{
    const int w = 11, h = 5, n = w*h;
    IceTImage image;
    IceTSparseImage whole, copied, direct;
    int offset, count, bad_offset = -1, bad_count = -1;

    th_config("copy pixels == compress of the range, %s, all ranges of 55",
              name);
    su_begin(mode, color, depth);
    image = random_image(mode, w, h, 5);
    whole = su_sparse(w, h);
    copied = su_sparse(w, h);
    direct = su_sparse(w, h);
    icetCompressImage(image, whole);
    for (offset = 0; offset <= n && bad_offset < 0; offset++) {
        for (count = 0; offset + count <= n; count++) {
            icetSparseImageCopyPixels(whole, offset, count, copied);
            /* The whole image is copied raw, keeping its w x h. */
            if (offset == 0 && count == n) {
                icetCompressImage(image, direct);
            } else {
                icetCompressSubImage(image, offset, count, direct);
            }
            if (!same_sparse_bytes(copied, direct)) {
                bad_offset = offset;
                bad_count = count;
                break;
            }
        }
    }
    TH_CHECK(bad_offset < 0, "range [%d, +%d) differs", bad_offset,
             bad_count);
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

/* Whole copies are raw byte copies: a non-canonical stream (zero-length
 * runs) survives a whole copy and is made canonical by a partial one. */
static void whole_copy_is_raw(void)
{
    static const IceTUByte px[4] = {1, 2, 3, 4};
    su_bytes in, want;
    IceTSparseImage src, out;
    void *buffer;
    th_config("whole copy is a raw byte copy; partial copies canonical");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_NONE);
    /* (0,0)(1,1)[px](0,1)[px](2,0) over 5 pixels. */
    su_header(&in, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_NONE,
              5, 1, 5);
    su_u32(&in, 0); su_u32(&in, 0);
    su_u32(&in, 1); su_u32(&in, 1); su_raw(&in, px, 4);
    su_u32(&in, 0); su_u32(&in, 1); su_raw(&in, px, 4);
    su_u32(&in, 2); su_u32(&in, 0);
    su_finish(&in);
    buffer = su_alloc(in.n);
    memcpy(buffer, in.b, in.n);
    src = icetSparseImageNull();
    src.opaque_internals = buffer;
    out = su_sparse(5, 1);
    icetSparseImageCopyPixels(src, 0, 5, out);
    TH_CHECK_NO_ICET_ERROR();
    SU_CHECK_SPARSE(out, &in);
    /* Pixels [0,4): (1,2)[px][px](1,0), the 4-pixel header. */
    icetSparseImageCopyPixels(src, 0, 4, out);
    su_header(&want, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_NONE, 4, 1, 5);
    su_u32(&want, 1); su_u32(&want, 2); su_raw(&want, px, 4);
    su_raw(&want, px, 4);
    su_u32(&want, 1); su_u32(&want, 0);
    su_finish(&want);
    SU_CHECK_SPARSE(out, &want);
    su_end();
    th_config_end();
}

/* Sizes of section 10: s = e/p sub-parts a part; each part gets (n/e)*s
 * plus min(s, what is left of r = n mod e). */
static void expected_sizes(int n, int p, int e, int *sizes)
{
    int s = e/p, r = n % e, i;
    for (i = 0; i < p; i++) {
        int extra = r < s ? r : s;
        sizes[i] = (n/e)*s + extra;
        r -= extra;
    }
}

static void split_case(int p, int e, int in_place)
{
    const int w = 10, h = 1, n = w*h;
    IceTImage image, whole_out, parts_out;
    IceTSparseImage whole, outs[16];
    IceTSizeType offsets[16];
    int sizes[16], i, start = 0;

    th_config("split n=%d p=%d e=%d%s", n, p, e, in_place ? " in place" : "");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    image = random_image(ICET_COMPOSITE_MODE_Z_BUFFER, w, h, 11 + p*e);
    whole = su_sparse(w, h);
    icetCompressImage(image, whole);
    whole_out = su_image(w, h);
    icetDecompressImage(whole, whole_out);
    for (i = 0; i < p; i++) outs[i] = su_sparse(w, h);
    if (in_place) outs[0] = whole;
    icetSparseImageSplit(whole, 100, p, e, outs, offsets);
    TH_CHECK_NO_ICET_ERROR();
    expected_sizes(n, p, e, sizes);
    parts_out = su_image(w, h);
    for (i = 0; i < p; i++) {
        IceTSparseImage direct = su_sparse(w, h);
        TH_CHECK_INT(offsets[i], 100 + start);
        TH_CHECK_INT(icetSparseImageGetNumPixels(outs[i]), sizes[i]);
        TH_CHECK(sizes[i] <= icetSparseImageSplitPartitionNumPixels(n, p, e),
                 "part %d larger than the bound", i);
        icetCompressSubImage(image, start, sizes[i], direct);
        if (!in_place || i > 0) {
            /* Field 5 (made-for pixel count) is the same: w*h. */
            TH_CHECK(same_sparse_bytes(outs[i], direct),
                     "part %d differs from compressing its range", i);
        } else {
            size_t na, nb;
            const unsigned char *a = su_sparse_bytes(outs[i], &na);
            const unsigned char *b = su_sparse_bytes(direct, &nb);
            TH_CHECK(na == nb && memcmp(a + 28, b + 28, na - 28) == 0,
                     "in-place part 0 runs differ");
        }
        icetDecompressSubImage(outs[i], start, parts_out);
        start += sizes[i];
    }
    TH_CHECK_INT(start, n);
    TH_CHECK_BYTES(icetImageGetColorcub(parts_out),
                   icetImageGetColorcub(whole_out), 4*(size_t)n);
    TH_CHECK_BYTES(icetImageGetDepthcf(parts_out),
                   icetImageGetDepthcf(whole_out), 4*(size_t)n);
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

static void split_rules(void)
{
    /* Hand-worked: n=10, p=3, e=6: s=2, n/e=1, r=4 -> 4, 4, 2. */
    int sizes[16];
    IceTSparseImage outs[3];
    IceTSizeType offsets[3];
    IceTSparseImage in;
    th_config("split sizes by hand and errors");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    expected_sizes(10, 3, 6, sizes);
    TH_CHECK(sizes[0] == 4 && sizes[1] == 4 && sizes[2] == 2,
             "rule gives %d %d %d", sizes[0], sizes[1], sizes[2]);
    /* n=10, p=2, e=4: s=2, n/e=2, r=2 -> 6, 4. */
    expected_sizes(10, 2, 4, sizes);
    TH_CHECK(sizes[0] == 6 && sizes[1] == 4, "rule gives %d %d", sizes[0],
             sizes[1]);
    /* Bound n/p + e/p. */
    TH_CHECK_INT(icetSparseImageSplitPartitionNumPixels(10, 3, 6), 3 + 2);
    TH_CHECK_INT(icetSparseImageSplitPartitionNumPixels(1000, 4, 16), 254);

    in = su_sparse(10, 1);
    outs[0] = su_sparse(10, 1);
    outs[1] = su_sparse(10, 1);
    outs[2] = su_sparse(10, 1);
    icetDiagnostics(ICET_DIAG_OFF);
    icetSparseImageSplit(in, 0, 1, 1, outs, offsets);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    outs[1] = in;
    icetSparseImageSplit(in, 0, 2, 2, outs, offsets);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    su_end();
    th_config_end();

    split_case(2, 2, 0);
    split_case(2, 4, 0);
    split_case(3, 6, 0);
    split_case(3, 9, 0);
    split_case(4, 4, 0);
    split_case(5, 10, 0);
    split_case(7, 14, 0);    /* e > n: parts of 0, 1 or 2 pixels */
    split_case(2, 4, 1);
    split_case(3, 6, 1);
}

static void interlace_offsets_by_hand(void)
{
    th_config("interlace offsets by hand");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    /* e=4, n=8: 2 bits, 0->0 1->2 2->1 3->3, blocks of 2 pixels. */
    TH_CHECK_INT(icetGetInterlaceOffset(0, 4, 8), 0);
    TH_CHECK_INT(icetGetInterlaceOffset(1, 4, 8), 4);
    TH_CHECK_INT(icetGetInterlaceOffset(2, 4, 8), 2);
    TH_CHECK_INT(icetGetInterlaceOffset(3, 4, 8), 6);
    /* e=3, n=7: 0->0 1->2 2->1; interlaced block 0 has 3 pixels, the
     * others 2: original blocks o0 [0,3), o1 [3,5), o2 [5,7). */
    TH_CHECK_INT(icetGetInterlaceOffset(0, 3, 7), 0);
    TH_CHECK_INT(icetGetInterlaceOffset(1, 3, 7), 5);
    TH_CHECK_INT(icetGetInterlaceOffset(2, 3, 7), 3);
    /* e=5, n=5: 3 bits, 1->4 2->2 3->6 (>= 5, kept 3) 4->1. */
    TH_CHECK_INT(icetGetInterlaceOffset(1, 5, 5), 4);
    TH_CHECK_INT(icetGetInterlaceOffset(2, 5, 5), 2);
    TH_CHECK_INT(icetGetInterlaceOffset(3, 5, 5), 3);
    TH_CHECK_INT(icetGetInterlaceOffset(4, 5, 5), 1);
    su_end();
    th_config_end();
}

/* e=5 over 5 single pixels: the interlaced image is pixels 0,4,2,3,1. */
static void interlace_bytes_by_hand(void)
{
    static const float depths[5] = {0.1f, 1.0f, 0.3f, 1.0f, 0.5f};
    su_bytes e;
    IceTImage image;
    IceTSparseImage sparse, out;
    IceTUByte c[5][4];
    int i;
    th_config("interlace bytes by hand, e=5 n=5");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    image = su_image(5, 1);
    for (i = 0; i < 5; i++) {
        c[i][0] = c[i][1] = c[i][2] = (IceTUByte)(i + 1);
        c[i][3] = 255;
        icetImageGetDepthf(image)[i] = depths[i];
    }
    memcpy(icetImageGetColorub(image), c, sizeof(c));
    sparse = su_sparse(5, 1);
    out = su_sparse(5, 1);
    icetCompressImage(image, sparse);
    icetSparseImageInterlace(sparse, 5, ICET_STRATEGY_BUFFER_0, out);
    TH_CHECK_NO_ICET_ERROR();
    /* order 0(A) 4(A) 2(A) 3(I) 1(I): (0,3)[p0][p4][p2] (2,0) */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              5, 1, 5);
    su_u32(&e, 0); su_u32(&e, 3);
    su_raw(&e, c[0], 4); su_f32(&e, 0.1f);
    su_raw(&e, c[4], 4); su_f32(&e, 0.5f);
    su_raw(&e, c[2], 4); su_f32(&e, 0.3f);
    su_u32(&e, 2); su_u32(&e, 0);
    su_finish(&e);
    SU_CHECK_SPARSE(out, &e);
    su_end();
    th_config_end();
}

static void interlace_round_trip(IceTEnum mode, IceTEnum color,
                                 IceTEnum depth, int w, int h, int e,
                                 const char *name)
{
    IceTImage image, ref, out;
    IceTSparseImage sparse, inter, *parts;
    IceTSizeType *offsets, pixel_bytes, depth_bytes;
    int k, n = w*h;

    th_config("interlace + split + decompress, %s %dx%d e=%d", name, w, h,
              e);
    su_begin(mode, color, depth);
    image = random_image(mode, w, h, 1000 + e);
    sparse = su_sparse(w, h);
    inter = su_sparse(w, h);
    icetCompressImage(image, sparse);
    ref = su_image(w, h);
    icetDecompressImage(sparse, ref);
    icetSparseImageInterlace(sparse, e, ICET_STRATEGY_BUFFER_0, inter);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(icetSparseImageGetNumPixels(inter), n);
    parts = (IceTSparseImage *)su_alloc(sizeof(IceTSparseImage)*(size_t)e);
    offsets = (IceTSizeType *)su_alloc(sizeof(IceTSizeType)*(size_t)e);
    for (k = 0; k < e; k++) parts[k] = su_sparse(w, h);
    icetSparseImageSplit(inter, 0, e, e, parts, offsets);
    out = su_image(w, h);
    for (k = 0; k < e; k++) {
        icetDecompressSubImage(parts[k], icetGetInterlaceOffset(k, e, n), out);
    }
    TH_CHECK_NO_ICET_ERROR();
    icetImageGetColorConstVoid(ref, &pixel_bytes);
    icetImageGetDepthConstVoid(ref, &depth_bytes);
    TH_CHECK_BYTES(icetImageGetColorConstVoid(out, NULL),
                   icetImageGetColorConstVoid(ref, NULL),
                   (size_t)(n*pixel_bytes));
    TH_CHECK_BYTES(icetImageGetDepthConstVoid(out, NULL),
                   icetImageGetDepthConstVoid(ref, NULL),
                   (size_t)(n*depth_bytes));
    su_end();
    th_config_end();
}

static void interlace_small_e(void)
{
    IceTImage image;
    IceTSparseImage sparse, out;
    th_config("interlace with e < 2 is a plain copy; in == out refused");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    image = random_image(ICET_COMPOSITE_MODE_Z_BUFFER, 9, 4, 3);
    sparse = su_sparse(9, 4);
    out = su_sparse(9, 4);
    icetCompressImage(image, sparse);
    icetSparseImageInterlace(sparse, 1, ICET_STRATEGY_BUFFER_0, out);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(same_sparse_bytes(sparse, out), "e=1 is not a plain copy");
    icetClearSparseImage(out);
    icetSparseImageInterlace(sparse, 0, ICET_STRATEGY_BUFFER_0, out);
    TH_CHECK(same_sparse_bytes(sparse, out), "e=0 is not a plain copy");
    icetDiagnostics(ICET_DIAG_OFF);
    icetSparseImageInterlace(sparse, 4, ICET_STRATEGY_BUFFER_0, sparse);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    su_end();
    th_config_end();
}

int t_split_interlace(void)
{
    copy_ranges(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
                ICET_IMAGE_DEPTH_FLOAT, "Z ubyte+depth");
    copy_ranges(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_NONE,
                ICET_IMAGE_DEPTH_FLOAT, "Z depth only");
    copy_ranges(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
                ICET_IMAGE_DEPTH_NONE, "BLEND ubyte");
    copy_ranges(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
                ICET_IMAGE_DEPTH_FLOAT, "BLEND float");
    whole_copy_is_raw();
    split_rules();
    interlace_offsets_by_hand();
    interlace_bytes_by_hand();
    interlace_round_trip(ICET_COMPOSITE_MODE_Z_BUFFER,
                         ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                         37, 23, 13, "Z ubyte+depth");
    interlace_round_trip(ICET_COMPOSITE_MODE_Z_BUFFER,
                         ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                         37, 23, 97, "Z ubyte+depth");
    interlace_round_trip(ICET_COMPOSITE_MODE_BLEND,
                         ICET_IMAGE_COLOR_RGBA_FLOAT, ICET_IMAGE_DEPTH_NONE,
                         37, 23, 97, "BLEND float");
    interlace_round_trip(ICET_COMPOSITE_MODE_Z_BUFFER,
                         ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                         9, 5, 97, "Z ubyte+depth, e > n");
    interlace_small_e();
    return th_failures() == 0 ? 0 : 1;
}
