/* refcheck.c - see refcheck.h. */

#include "refcheck.h"

#include <IceTDevState.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

const rc_format rc_formats[] = {
    {ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
     ICET_IMAGE_DEPTH_FLOAT, "Z ubyte+depth"},
    {ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_FLOAT,
     ICET_IMAGE_DEPTH_FLOAT, "Z float+depth"},
    {ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGB_FLOAT,
     ICET_IMAGE_DEPTH_FLOAT, "Z rgb-float+depth"},
    {ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_NONE,
     ICET_IMAGE_DEPTH_FLOAT, "Z depth-only"},
    {ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
     ICET_IMAGE_DEPTH_NONE, "BLEND ubyte"},
    {ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
     ICET_IMAGE_DEPTH_NONE, "BLEND float"},
};
const int rc_num_formats = (int)(sizeof(rc_formats) / sizeof(rc_formats[0]));

void rc_use_format(const rc_format *f)
{
    icetSetColorFormat(f->color_format);
    icetSetDepthFormat(f->depth_format);
    icetCompositeMode(f->mode);
}

void rc_set_background(const double bg[4], int true_background)
{
    IceTFloat c[4];
    unsigned char b[4];
    IceTInt word;
    int i;
    for (i = 0; i < 4; i++) {
        c[i] = (IceTFloat)bg[i];
        b[i] = ref_to_ubyte(bg[i]);
    }
    memcpy(&word, b, sizeof(word));
    icetStateSetFloatv(true_background ? ICET_TRUE_BACKGROUND_COLOR
                                       : ICET_BACKGROUND_COLOR, 4, c);
    icetStateSetInteger(true_background ? ICET_TRUE_BACKGROUND_COLOR_WORD
                                        : ICET_BACKGROUND_COLOR_WORD, word);
}

int rc_image_new(rc_image *img, int width, int height)
{
    IceTSizeType size = icetImageBufferSize(width, height);
    img->image = icetImageNull();
    img->buffer = size > 0 ? malloc((size_t)size) : NULL;
    if (!img->buffer) {
        return 0;
    }
    img->image = icetImageAssignBuffer(img->buffer, width, height);
    return !icetImageIsNull(img->image);
}

void rc_image_free(rc_image *img)
{
    free(img->buffer);
    img->buffer = NULL;
    img->image = icetImageNull();
}

void rc_image_fill(rc_image *img, const ref_image *src)
{
    IceTSizeType ps;
    IceTEnum cf = icetImageGetColorFormat(img->image);
    IceTEnum df = icetImageGetDepthFormat(img->image);
    void *color = cf != ICET_IMAGE_COLOR_NONE
                ? icetImageGetColorVoid(img->image, &ps) : NULL;
    float *depth = df != ICET_IMAGE_DEPTH_NONE
                 ? (float *)icetImageGetDepthVoid(img->image, &ps) : NULL;
    ref_image_export(src, cf, df, color, depth);
}

void rc_image_read(const rc_image *img, ref_image *dst)
{
    IceTSizeType ps;
    IceTEnum cf = icetImageGetColorFormat(img->image);
    IceTEnum df = icetImageGetDepthFormat(img->image);
    const void *color = cf != ICET_IMAGE_COLOR_NONE
                      ? icetImageGetColorConstVoid(img->image, &ps) : NULL;
    const float *depth = df != ICET_IMAGE_DEPTH_NONE
                       ? (const float *)icetImageGetDepthConstVoid(img->image,
                                                                   &ps)
                       : NULL;
    int p, n = ref_num_pixels(dst);
    if (color) {
        ref_image_import(dst, cf, df, color, NULL);
    } else {
        for (p = 0; p < 4 * n; p++) dst->color[p] = 0.0;
    }
    if (depth) {
        ref_image_import(dst, cf, df, NULL, depth);
    } else {
        for (p = 0; p < n; p++) dst->depth[p] = 1.0;
    }
}

int rc_sparse_new(rc_sparse *s, int width, int height)
{
    s->buffer_size = icetSparseImageBufferSize(width, height);
    s->image = icetSparseImageNull();
    s->buffer = s->buffer_size > 0 ? malloc((size_t)s->buffer_size) : NULL;
    if (!s->buffer) {
        return 0;
    }
    s->image = icetSparseImageAssignBuffer(s->buffer, width, height);
    return !icetSparseImageIsNull(s->image);
}

void rc_sparse_free(rc_sparse *s)
{
    free(s->buffer);
    s->buffer = NULL;
    s->image = icetSparseImageNull();
}

const unsigned char *rc_sparse_bytes(const rc_sparse *s, IceTSizeType *size)
{
    IceTVoid *buf = NULL;
    *size = 0;
    icetSparseImagePackageForSend(s->image, &buf, size);
    return (const unsigned char *)buf;
}

int rc_active(const ref_image *img, int p, IceTEnum mode)
{
    return mode == ICET_COMPOSITE_MODE_BLEND ? img->color[4 * p + 3] != 0.0
                                             : img->depth[p] < 1.0;
}

void rc_expect_decompressed(ref_image *img, IceTEnum mode, const double bg[4])
{
    int p, n = ref_num_pixels(img);
    for (p = 0; p < n; p++) {
        if (!rc_active(img, p, mode)) {
            memcpy(img->color + 4 * p, bg, 4 * sizeof(double));
            img->depth[p] = 1.0;
        }
    }
}

int rc_check_colors(const ref_image *actual, const ref_image *expected,
                    IceTEnum color_format, int steps, const char *what,
                    const char *file, int line)
{
    int channels = color_format == ICET_IMAGE_COLOR_RGB_FLOAT ? 3 : 4;
    double tol, worst = 0.0;
    int p, c, worst_p = -1, n = ref_num_pixels(expected);

    if (what[0] == '&') what++;   /* "&got" reads better as "got" */
    if (color_format == ICET_IMAGE_COLOR_NONE) {
        return 1;
    }
    if (ICET_IMAGE_COLOR_RGBA_UBYTE == color_format) {
        tol = (steps + 1e-6) / 255.0;
    } else {
        tol = 1e-6 * steps;
    }
    for (p = 0; p < n; p++) {
        for (c = 0; c < channels; c++) {
            double d = fabs(actual->color[4 * p + c] -
                            expected->color[4 * p + c]);
            if (d != d) d = INFINITY;
            if (d > worst) {
                worst = d;
                worst_p = p;
            }
        }
    }
    if (worst <= tol) {
        return 1;
    }
    return th_fail(file, line, "%s: colour off by %g (tolerance %g) at pixel "
                   "%d: (%g %g %g %g), expected (%g %g %g %g)", what, worst,
                   tol, worst_p, actual->color[4 * worst_p],
                   actual->color[4 * worst_p + 1],
                   actual->color[4 * worst_p + 2],
                   actual->color[4 * worst_p + 3],
                   expected->color[4 * worst_p],
                   expected->color[4 * worst_p + 1],
                   expected->color[4 * worst_p + 2],
                   expected->color[4 * worst_p + 3]);
}

int rc_check_depths(const ref_image *actual, const ref_image *expected,
                    const char *what, const char *file, int line)
{
    int p, n = ref_num_pixels(expected);
    if (what[0] == '&') what++;
    for (p = 0; p < n; p++) {
        if (actual->depth[p] != expected->depth[p]) {
            return th_fail(file, line, "%s: depth of pixel %d is %.9g, "
                           "expected %.9g", what, p, actual->depth[p],
                           expected->depth[p]);
        }
    }
    return 1;
}
