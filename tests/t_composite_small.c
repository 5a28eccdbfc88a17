/* ranks: 1 */
/* t_composite_small.c - compositing on a handful of pixels with results
 * worked out by hand: Z_BUFFER (strictly nearer wins; full and sparse-into-
 * full targets keep the destination on ties, sparse-with-sparse keeps the
 * FRONT argument), BLEND "front over back" on premultiplied colours with
 * the library's byte rule (round to nearest, clamp at 255) and in float,
 * for icetComposite, icetCompressedComposite, icetCompressedSubComposite
 * and icetCompressedCompressedComposite; format and mode errors. */

#include "harness.h"
#include "sparse_util.h"

#include <IceTDevImage.h>

#include <math.h>
#include <string.h>

#define MAGIC 0x004D6000

static void set_ub(IceTImage image, const IceTUByte (*c)[4], int n)
{
    memcpy(icetImageGetColorub(image), c, 4*(size_t)n);
}
static void set_depth(IceTImage image, const float *d, int n)
{
    memcpy(icetImageGetDepthf(image), d, 4*(size_t)n);
}
static IceTSparseImage compress(IceTImage image)
{
    IceTSparseImage s = su_sparse(icetImageGetWidth(image),
                                  icetImageGetHeight(image));
    icetCompressImage(image, s);
    return s;
}

/* ---- Z_BUFFER ----------------------------------------------------------- */

static const IceTUByte zd_c[3][4] = {{1, 1, 1, 1}, {2, 2, 2, 2}, {3, 3, 3, 3}};
static const float zd_d[3] = {0.5f, 0.5f, 1.0f};
static const IceTUByte zs_c[3][4] = {{7, 7, 7, 7}, {8, 8, 8, 8}, {9, 9, 9, 9}};
static const float zs_d[3] = {0.25f, 0.5f, 0.75f};
/* px0 source nearer, px1 tie keeps the destination, px2 source. */
static const IceTUByte z_want_c[3][4] = {
    {7, 7, 7, 7}, {2, 2, 2, 2}, {9, 9, 9, 9}};
static const float z_want_d[3] = {0.25f, 0.5f, 0.75f};

static void z_into_full(void)
{
    int on_top;
    th_config("Z: full and sparse into full, ties keep the destination");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    for (on_top = 0; on_top < 2; on_top++) {
        IceTImage dest = su_image(3, 1), src = su_image(3, 1);
        IceTImage dest2 = su_image(3, 1), dest4 = su_image(4, 1);
        static const IceTUByte d4_c[4][4] = {
            {5, 5, 5, 5}, {1, 1, 1, 1}, {2, 2, 2, 2}, {3, 3, 3, 3}};
        static const float d4_d[4] = {0.1f, 0.5f, 0.5f, 1.0f};
        set_ub(dest, zd_c, 3); set_depth(dest, zd_d, 3);
        set_ub(dest2, zd_c, 3); set_depth(dest2, zd_d, 3);
        set_ub(dest4, d4_c, 4); set_depth(dest4, d4_d, 4);
        set_ub(src, zs_c, 3); set_depth(src, zs_d, 3);
        icetComposite(dest, src, on_top);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_BYTES(icetImageGetColorcub(dest), z_want_c, 12);
        TH_CHECK_BYTES(icetImageGetDepthcf(dest), z_want_d, 12);
        icetCompressedComposite(dest2, compress(src), on_top);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_BYTES(icetImageGetColorcub(dest2), z_want_c, 12);
        TH_CHECK_BYTES(icetImageGetDepthcf(dest2), z_want_d, 12);
        /* At offset 1 of 4 pixels; pixel 0 untouched. */
        icetCompressedSubComposite(dest4, 1, compress(src), on_top);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_BYTES(icetImageGetColorcub(dest4), d4_c[0], 4);
        TH_CHECK_BYTES(icetImageGetColorcub(dest4) + 4, z_want_c, 12);
        TH_CHECK_BYTES(icetImageGetDepthcf(dest4) + 1, z_want_d, 12);
    }
    su_end();
    th_config_end();
}

static void z_sparse_sparse(void)
{
    static const IceTUByte f_c[5][4] = {
        {10, 0, 0, 255}, {11, 0, 0, 255}, {12, 0, 0, 255}, {13, 0, 0, 255},
        {14, 0, 0, 255}};
    static const float f_d[5] = {0.5f, 1.0f, 0.3f, 1.0f, 0.4f};
    static const IceTUByte b_c[5][4] = {
        {0, 20, 0, 255}, {0, 21, 0, 255}, {0, 22, 0, 255}, {0, 23, 0, 255},
        {0, 24, 0, 255}};
    static const float b_d[5] = {0.5f, 0.2f, 0.6f, 1.0f, 0.1f};
    su_bytes e;
    IceTImage fi, bi;
    IceTSparseImage fs, bs, out;
    th_config("Z: sparse with sparse, ties keep the front argument");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    fi = su_image(5, 1); bi = su_image(5, 1);
    set_ub(fi, f_c, 5); set_depth(fi, f_d, 5);
    set_ub(bi, b_c, 5); set_depth(bi, b_d, 5);
    fs = compress(fi); bs = compress(bi);
    out = su_sparse(5, 1);
    icetCompressedCompressedComposite(fs, bs, out);
    TH_CHECK_NO_ICET_ERROR();
    /* px0 tie -> front, px1 back (front empty), px2 front, px3 empty,
     * px4 back: (0,3)[f0 .5][b1 .2][f2 .3] (1,1)[b4 .1] = 76 bytes. */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              5, 1, 5);
    su_u32(&e, 0); su_u32(&e, 3);
    su_raw(&e, f_c[0], 4); su_f32(&e, 0.5f);
    su_raw(&e, b_c[1], 4); su_f32(&e, 0.2f);
    su_raw(&e, f_c[2], 4); su_f32(&e, 0.3f);
    su_u32(&e, 1); su_u32(&e, 1);
    su_raw(&e, b_c[4], 4); su_f32(&e, 0.1f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 76);
    SU_CHECK_SPARSE(out, &e);
    /* Swapped: the tie now keeps b0. */
    icetCompressedCompressedComposite(bs, fs, out);
    memcpy(e.b + 36, b_c[0], 4);
    SU_CHECK_SPARSE(out, &e);
    su_end();
    th_config_end();
}

/* ---- BLEND, bytes --------------------------------------------------------- */

/* front over back, per channel front + round(back*(255 - fa)/255), clamped:
 *  (100,50,0,128) over (0,255,0,255):   50 + round(127.5 - 0.002) = 177,
 *                                       alpha 128 + 127 = 255
 *  (200,10,10,100) over (255,...,255):  200 + 155 = 355 -> clamp 255
 *  (0,0,0,0) over (10,20,30,40):        unchanged back
 *  (1,1,1,1) over (3,3,3,3):            1 + round(2.988) = 4 (truncating
 *                                       would give 3)
 *  (50,60,70,200) over (100,101,102,103): 55/255 of back = 21.57, 21.79,
 *                                       22.0, 22.2 -> 22 each -> 72, 82, 92,
 *                                       222 (truncating: 71, 81) */
static const IceTUByte bf[5][4] = {
    {100, 50, 0, 128}, {200, 10, 10, 100}, {0, 0, 0, 0}, {1, 1, 1, 1},
    {50, 60, 70, 200}};
static const IceTUByte bb[5][4] = {
    {0, 255, 0, 255}, {255, 255, 255, 255}, {10, 20, 30, 40}, {3, 3, 3, 3},
    {100, 101, 102, 103}};
static const IceTUByte b_want[5][4] = {
    {100, 177, 0, 255}, {255, 165, 165, 255}, {10, 20, 30, 40}, {4, 4, 4, 4},
    {72, 82, 92, 222}};

static void blend_ubyte(void)
{
    IceTImage front, back, dest;
    su_bytes e;
    IceTSparseImage out;
    th_config("BLEND ubyte: round to nearest, clamp, both stacking orders");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_NONE);
    front = su_image(5, 1); back = su_image(5, 1);
    set_ub(front, bf, 5); set_ub(back, bb, 5);

    /* Source on top: dest = src over dest. */
    dest = su_image(5, 1); set_ub(dest, bb, 5);
    icetComposite(dest, front, ICET_SRC_ON_TOP);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(icetImageGetColorcub(dest), b_want, sizeof(b_want));
    /* Destination on top: dest = dest over src. */
    dest = su_image(5, 1); set_ub(dest, bf, 5);
    icetComposite(dest, back, ICET_DEST_ON_TOP);
    TH_CHECK_BYTES(icetImageGetColorcub(dest), b_want, sizeof(b_want));

    dest = su_image(5, 1); set_ub(dest, bb, 5);
    icetCompressedComposite(dest, compress(front), ICET_SRC_ON_TOP);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(icetImageGetColorcub(dest), b_want, sizeof(b_want));
    dest = su_image(5, 1); set_ub(dest, bf, 5);
    icetCompressedComposite(dest, compress(back), ICET_DEST_ON_TOP);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(icetImageGetColorcub(dest), b_want, sizeof(b_want));

    /* Sparse with sparse, front = bf: pixel 2 of bf is empty, so its
     * result is bb[2] copied; all 5 active: (0,5)[5 records] = 56. */
    out = su_sparse(5, 1);
    icetCompressedCompressedComposite(compress(front), compress(back), out);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_NONE,
              5, 1, 5);
    su_u32(&e, 0); su_u32(&e, 5);
    su_raw(&e, b_want, sizeof(b_want));
    su_finish(&e);
    TH_CHECK_INT(e.n, 56);
    SU_CHECK_SPARSE(out, &e);
    su_end();
    th_config_end();
}

static void blend_sparse_inactive(void)
{
    static const IceTUByte f[4][4] = {
        {100, 50, 0, 128}, {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 1, 1, 1}};
    static const IceTUByte b[4][4] = {
        {0, 255, 0, 255}, {10, 20, 30, 40}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    IceTImage fi, bi;
    IceTSparseImage out;
    su_bytes e;
    th_config("BLEND ubyte sparse with sparse: one side or none active");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_NONE);
    fi = su_image(4, 1); bi = su_image(4, 1);
    set_ub(fi, f, 4); set_ub(bi, b, 4);
    out = su_sparse(4, 1);
    icetCompressedCompressedComposite(compress(fi), compress(bi), out);
    TH_CHECK_NO_ICET_ERROR();
    /* px0 blended, px1 back only, px2 empty, px3 front only:
     * (0,2)[100,177,0,255][10,20,30,40] (1,1)[1,1,1,1] = 28+16+12 = 56 */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_NONE,
              4, 1, 4);
    su_u32(&e, 0); su_u32(&e, 2);
    su_raw(&e, b_want[0], 4); su_raw(&e, b[1], 4);
    su_u32(&e, 1); su_u32(&e, 1);
    su_raw(&e, f[3], 4);
    su_finish(&e);
    SU_CHECK_SPARSE(out, &e);
    su_end();
    th_config_end();
}

/* ---- BLEND, floats -------------------------------------------------------- */

static int near4(const float *a, const float *b)
{
    int i;
    for (i = 0; i < 4; i++) {
        if (fabsf(a[i] - b[i]) > 1e-6f) return 0;
    }
    return 1;
}

static void blend_float(void)
{
    /* (.5,.25,0,.5) over (.2,.4,.6,.8) = front + back/2 = (.6,.45,.3,.9) */
    static const float f[4] = {0.5f, 0.25f, 0.0f, 0.5f};
    static const float b[4] = {0.2f, 0.4f, 0.6f, 0.8f};
    static const float want[4] = {0.6f, 0.45f, 0.3f, 0.9f};
    IceTImage fi, bi, dest;
    IceTSparseImage out;
    th_config("BLEND float: front + back*(1 - front alpha)");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
             ICET_IMAGE_DEPTH_NONE);
    fi = su_image(1, 1); bi = su_image(1, 1);
    memcpy(icetImageGetColorf(fi), f, 16);
    memcpy(icetImageGetColorf(bi), b, 16);
    dest = su_image(1, 1); memcpy(icetImageGetColorf(dest), b, 16);
    icetComposite(dest, fi, ICET_SRC_ON_TOP);
    TH_CHECK(near4(icetImageGetColorcf(dest), want), "full, src on top");
    dest = su_image(1, 1); memcpy(icetImageGetColorf(dest), f, 16);
    icetCompressedComposite(dest, compress(bi), ICET_DEST_ON_TOP);
    TH_CHECK(near4(icetImageGetColorcf(dest), want), "sparse, dest on top");
    out = su_sparse(1, 1);
    icetCompressedCompressedComposite(compress(fi), compress(bi), out);
    dest = su_image(1, 1);
    icetDecompressImage(out, dest);
    TH_CHECK(near4(icetImageGetColorcf(dest), want), "sparse with sparse");
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

/* ---- Errors --------------------------------------------------------------- */

static void errors(void)
{
    IceTImage ub, fl, small, nodepth, rgb_a, rgb_b;
    IceTSparseImage s_ub, s_small, s_out;
    static const float rgb[3] = {0.1f, 0.2f, 0.3f};
    th_config("composite errors: formats, sizes, modes");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    icetDiagnostics(ICET_DIAG_OFF);
    ub = su_image(2, 1);
    small = su_image(1, 1);
    s_ub = compress(ub);
    s_small = compress(small);
    s_out = su_sparse(2, 1);
    su_formats(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_FLOAT,
               ICET_IMAGE_DEPTH_FLOAT);
    fl = su_image(2, 1);
    su_formats(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
               ICET_IMAGE_DEPTH_NONE);
    nodepth = su_image(2, 1);
    su_formats(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
               ICET_IMAGE_DEPTH_FLOAT);

    icetComposite(ub, fl, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetComposite(ub, small, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCompressedComposite(fl, s_ub, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCompressedComposite(ub, s_small, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCompressedSubComposite(ub, 2, s_small, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCompressedSubComposite(ub, 1, s_small, 1);
    TH_CHECK_NO_ICET_ERROR();
    icetCompressedComposite(nodepth, s_ub, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetComposite(nodepth, nodepth, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetCompressedCompressedComposite(s_ub, s_small, s_out);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCompressedCompressedComposite(s_ub, s_ub, s_ub);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    /* A Z_BUFFER sparse image (with depth) cannot be blended. */
    TH_MODE(BLEND); /* colour-only records */
    icetCompressedCompressedComposite(s_ub, s_ub, s_out);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);

    /* RGB_FLOAT has no alpha: icetComposite warns and keeps the image on
     * top. */
    su_formats(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGB_FLOAT,
               ICET_IMAGE_DEPTH_NONE);
    rgb_a = su_image(1, 1); rgb_b = su_image(1, 1);
    memcpy(icetImageGetColorf(rgb_b), rgb, sizeof(rgb));
    icetComposite(rgb_a, rgb_b, ICET_DEST_ON_TOP);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetImageGetColorcf(rgb_a)[0] == 0.0f, "dest on top changed");
    icetComposite(rgb_a, rgb_b, ICET_SRC_ON_TOP);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_BYTES(icetImageGetColorcf(rgb_a), rgb, sizeof(rgb));
    su_end();
    th_config_end();
}

int t_composite_small(void)
{
    z_into_full();
    z_sparse_sparse();
    blend_ubyte();
    blend_sparse_inactive();
    blend_float();
    errors();
    return th_failures() == 0 ? 0 : 1;
}
