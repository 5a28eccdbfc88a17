/* ranks: 1 */
/* t_image_convert.c - icetImageCopyColorub / icetImageCopyColorf for all
 * nine source/destination colour format pairs and icetImageCopyDepthf,
 * against hand-computed values.  float -> ubyte is (ubyte)(255*v) with
 * 255*v clamped to [0, 255] first (NaN -> 0); ubyte -> float is c/255. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevImage.h>

#include <math.h>
#include <string.h>

#define UB   ICET_IMAGE_COLOR_RGBA_UBYTE
#define RGBA ICET_IMAGE_COLOR_RGBA_FLOAT
#define RGB  ICET_IMAGE_COLOR_RGB_FLOAT
#define DEPTH_F ICET_IMAGE_DEPTH_FLOAT
#define DEPTH_0 ICET_IMAGE_DEPTH_NONE
#define NPIX 3
#define GUARD 0x5A

/* Source pixels of each format. */
static const IceTUByte src_ub[NPIX*4] = {
    0, 51, 255, 128,   255, 102, 1, 0,   17, 34, 68, 255 };
static IceTFloat src_rgba[NPIX*4];   /* set in fill_sources (has a NaN) */
static const IceTFloat src_rgb[NPIX*3] = {
    0.25f, 1.0f, 0.0f,   0.1f, 3.0f, -1.0f,   0.5f, 0.9f, 1.0f };

/* Expected results, worked out by hand. */
static const IceTUByte ub_from_ub[NPIX*4] = {
    0, 51, 255, 128,   255, 102, 1, 0,   17, 34, 68, 255 };
/* 0.5*255 = 127.5 -> 127; 0.25*255 = 63.75 -> 63; 1.5 -> 255 (clamped);
 * -0.25 -> 0; 0.999*255 = 254.7 -> 254; NaN -> 0; 0.1*255 = 25.5 -> 25;
 * 0.9*255 = 229.5 -> 229; 2 -> 255; -1e30 -> 0. */
static const IceTUByte ub_from_rgba[NPIX*4] = {
    0, 127, 255, 63,   255, 0, 254, 0,   25, 229, 255, 0 };
static const IceTUByte ub_from_rgb[NPIX*4] = {
    63, 255, 0, 255,   25, 255, 0, 255,   127, 229, 255, 255 };
static const double rgba_from_ub[NPIX*4] = {
    0.0, 0.2, 1.0, 0.50196078,   1.0, 0.4, 0.00392157, 0.0,
    0.06666667, 0.13333333, 0.26666667, 1.0 };
static const double rgb_from_ub[NPIX*3] = {
    0.0, 0.2, 1.0,   1.0, 0.4, 0.00392157,   0.06666667, 0.13333333,
    0.26666667 };
static const double rgb_from_rgba[NPIX*3] = {
    0.0, 0.5, 1.0,   1.5, -0.25, 0.999,   0.1, 0.9, 2.0 };
static const double rgba_from_rgb[NPIX*4] = {
    0.25, 1.0, 0.0, 1.0,   0.1, 3.0, -1.0, 1.0,   0.5, 0.9, 1.0, 1.0 };

static void fill_sources(void)
{
    const IceTFloat v[NPIX*4] = {
        0.0f, 0.5f, 1.0f, 0.25f,   1.5f, -0.25f, 0.999f, 0.0f,
        0.1f, 0.9f, 2.0f, -1e30f };
    memcpy(src_rgba, v, sizeof(v));
    src_rgba[7] = (IceTFloat)NAN;
}

static const char *name(IceTEnum format)
{
    return format == UB ? "RGBA_UBYTE"
         : format == RGBA ? "RGBA_FLOAT" : "RGB_FLOAT";
}

static int channels(IceTEnum format) { return format == RGB ? 3 : 4; }

/* An image of NPIX pixels in the given colour format holding the source. */
static IceTImage source_image(IceTEnum format, IceTInt *storage)
{
    IceTImage image;
    icetSetColorFormat(format);
    icetSetDepthFormat(DEPTH_F);
    image = icetImageAssignBuffer(storage, NPIX, 1);
    if (format == UB) {
        memcpy(icetImageGetColorub(image), src_ub, sizeof(src_ub));
    } else if (format == RGBA) {
        memcpy(icetImageGetColorf(image), src_rgba, sizeof(src_rgba));
    } else {
        memcpy(icetImageGetColorf(image), src_rgb, sizeof(src_rgb));
    }
    return image;
}

static void check_floats(const IceTFloat *got, const double *want, int n,
                         const char *what)
{
    int i;
    for (i = 0; i < n; i++) {
        TH_CHECK(fabs(got[i] - want[i]) <= 1e-6, "%s[%d] = %.9g, expected %.9g",
                 what, i, got[i], want[i]);
    }
}

static void conversion(IceTEnum from, IceTEnum to)
{
    IceTInt storage[64];
    IceTImage image;
    union { IceTUByte ub[NPIX*4 + 8]; IceTFloat f[NPIX*4 + 2]; } out;
    int n_out = NPIX*channels(to);

    th_config("convert %s -> %s", name(from), name(to));
    image = source_image(from, storage);
    memset(&out, GUARD, sizeof(out));
    if (to == UB) {
        const IceTUByte *want = from == UB ? ub_from_ub
                              : from == RGBA ? ub_from_rgba : ub_from_rgb;
        icetImageCopyColorub(image, out.ub, UB);
        TH_CHECK_BYTES(out.ub, want, NPIX*4);
        TH_CHECK(out.ub[NPIX*4] == GUARD, "wrote past the buffer");
    } else {
        icetImageCopyColorf(image, out.f, to);
        if (from == to) {
            /* same format: bit-exact copy (NaN included) */
            TH_CHECK_BYTES(out.f, from == RGBA ? src_rgba : src_rgb,
                           (size_t)n_out*sizeof(IceTFloat));
        } else if (from == UB) {
            check_floats(out.f, to == RGBA ? rgba_from_ub : rgb_from_ub,
                         n_out, "ubyte->float");
        } else if (from == RGBA) {
            check_floats(out.f, rgb_from_rgba, n_out, "RGBA->RGB");
        } else {
            check_floats(out.f, rgba_from_rgb, n_out, "RGB->RGBA");
        }
        TH_CHECK(((IceTUByte *)(out.f + n_out))[0] == GUARD,
                 "wrote past the buffer");
    }
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void depth_and_errors(void)
{
    IceTInt storage[64];
    IceTImage image;
    IceTFloat depth[NPIX + 1];
    IceTUByte ub[NPIX*4];
    IceTFloat f[NPIX*4];
    const IceTFloat want_depth[NPIX] = {0.0f, 0.75f, 1.0f};

    th_config("convert: depth copy");
    image = source_image(UB, storage);
    memcpy(icetImageGetDepthf(image), want_depth, sizeof(want_depth));
    depth[NPIX] = -7.0f;
    icetImageCopyDepthf(image, depth, ICET_IMAGE_DEPTH_FLOAT);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(depth, want_depth, sizeof(want_depth));
    TH_CHECK(depth[NPIX] == -7.0f, "depth copy wrote past the buffer");
    th_config_end();

    th_config("convert: wrong formats are refused, buffers untouched");
    icetDiagnostics(ICET_DIAG_OFF);
    memset(ub, GUARD, sizeof(ub));
    memset(f, GUARD, sizeof(f));
    icetImageCopyColorub(image, ub, RGBA);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetImageCopyColorub(image, ub, ICET_IMAGE_COLOR_NONE);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetImageCopyColorf(image, f, UB);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetImageCopyColorf(image, f, ICET_IMAGE_COLOR_NONE);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetImageCopyDepthf(image, depth, ICET_IMAGE_DEPTH_NONE);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetImageCopyColorub(image, NULL, UB);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);

    /* Images without colour / depth. */
    TH_COLOR(NONE); /* depth only */
    icetSetDepthFormat(DEPTH_F);
    image = icetImageAssignBuffer(storage, NPIX, 1);
    icetImageCopyColorub(image, ub, UB);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetImageCopyColorf(image, f, RGBA);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetSetColorFormat(UB);
    icetSetDepthFormat(DEPTH_0);
    image = icetImageAssignBuffer(storage, NPIX, 1);
    icetImageCopyDepthf(image, depth, ICET_IMAGE_DEPTH_FLOAT);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetImageCopyColorub(icetImageNull(), ub, UB);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    {
        IceTUByte guard_ub[NPIX*4];
        IceTFloat guard_f[NPIX*4];
        memset(guard_ub, GUARD, sizeof(guard_ub));
        memset(guard_f, GUARD, sizeof(guard_f));
        TH_CHECK_BYTES(ub, guard_ub, sizeof(ub));
        TH_CHECK_BYTES(f, guard_f, sizeof(f));
    }
    th_config_end();
}

int t_image_convert(void)
{
    static const IceTEnum formats[3] = {UB, RGBA, RGB};
    IceTContext context = icetCreateContext(th_comm());
    int i, j;
    fill_sources();
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) conversion(formats[i], formats[j]);
    }
    depth_and_errors();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
