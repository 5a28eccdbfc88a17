/* image_pixels.c - pixel copies between images, clears, and the correction
 * that blends the true background under a BLEND-mode result.
 *
 * Every function that writes pixels refuses images of pointers
 * (ICET_SANITY_CHECK_FAIL, through the non-const accessors).
 */

#include "image_layout.h"

#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <string.h>

/* A background in both the byte and the float form. */
typedef struct {
    IceTUByte ub[4];
    IceTFloat f[4];
} background_t;

/* Reads a colour and its packed word from state; an unset variable (the
 * true background before the first frame) reads as transparent black. */
static void read_background(IceTEnum color_pname,
                            IceTEnum word_pname,
                            background_t *bg)
{
    memset(bg, 0, sizeof(*bg));
    if (icetStateGetType(color_pname) == ICET_FLOAT
        && icetStateGetNumEntries(color_pname) >= 4) {
        memcpy(bg->f, icetUnsafeStateGetFloat(color_pname), sizeof(bg->f));
    }
    if (icetStateGetType(word_pname) == ICET_INT
        && icetStateGetNumEntries(word_pname) >= 1) {
        /* The word holds bytes R, G, B, A in memory order. */
        memcpy(bg->ub, icetUnsafeStateGetInteger(word_pname), sizeof(bg->ub));
    }
}

/* Pixels [first, first + count) get the background colour and depth 1. */
static void fill_pixels(IceTImage image,
                        IceTSizeType first,
                        IceTSizeType count,
                        const background_t *bg)
{
    IceTEnum cformat = icetImageGetColorFormat(image);
    IceTSizeType i;

    if (count <= 0) return;
    if (cformat == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        IceTUByte *c = (IceTUByte *)icetImageGetColorVoid(image, NULL) + 4*first;
        for (i = 0; i < count; i++) memcpy(c + 4*i, bg->ub, 4);
    } else if (cformat == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        IceTFloat *c = (IceTFloat *)icetImageGetColorVoid(image, NULL) + 4*first;
        for (i = 0; i < count; i++) memcpy(c + 4*i, bg->f, 4*sizeof(IceTFloat));
    } else if (cformat == ICET_IMAGE_COLOR_RGB_FLOAT) {
        IceTFloat *c = (IceTFloat *)icetImageGetColorVoid(image, NULL) + 3*first;
        for (i = 0; i < count; i++) memcpy(c + 3*i, bg->f, 3*sizeof(IceTFloat));
    }
    if (ICET_IMAGE_DEPTH_FLOAT == icetImageGetDepthFormat(image)) {
        IceTFloat *d = (IceTFloat *)icetImageGetDepthVoid(image, NULL) + first;
        for (i = 0; i < count; i++) d[i] = 1.0f;
    }
}

/* Null images have no pixels; pointer images may not be written. */
static IceTBoolean writable_nonnull(const IceTImage image)
{
    if (icetImageIsNull(image)) return ICET_FALSE;
    if (icetImageIsPointerImage(image)) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "Images of pointers are read-only.");
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

void icetClearImage(IceTImage image)
{
    background_t bg;
    if (!writable_nonnull(image)) return;
    read_background(ICET_BACKGROUND_COLOR, ICET_BACKGROUND_COLOR_WORD, &bg);
    fill_pixels(image, 0, icetImageGetNumPixels(image), &bg);
}

void
icetClearImageTrueBackground(IceTImage image)
{
    background_t bg;
    if (!writable_nonnull(image)) return;
    read_background(ICET_TRUE_BACKGROUND_COLOR,
                    ICET_TRUE_BACKGROUND_COLOR_WORD, &bg);
    fill_pixels(image, 0, icetImageGetNumPixels(image), &bg);
}

void
icetImageCorrectBackground(IceTImage image)
{
    background_t bg;
    IceTSizeType n, i;
    IceTEnum cformat;

    if (!writable_nonnull(image)) return;
    read_background(ICET_TRUE_BACKGROUND_COLOR,
                    ICET_TRUE_BACKGROUND_COLOR_WORD, &bg);
    n = icetImageGetNumPixels(image);
    cformat = icetImageGetColorFormat(image);
    if (cformat == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        IceTUByte *c = (IceTUByte *)icetImageGetColorVoid(image, NULL);
        for (i = 0; i < n; i++, c += 4) ICET_BLEND_UBYTE(c, bg.ub, c);
    } else if (cformat == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        IceTFloat *c = (IceTFloat *)icetImageGetColorVoid(image, NULL);
        for (i = 0; i < n; i++, c += 4) ICET_BLEND_FLOAT(c, bg.f, c);
    }
    /* RGB_FLOAT has no alpha to blend with; NONE has no colour. */
}

static IceTBoolean same_formats(const IceTImage a, const IceTImage b)
{
    if (icetImageGetColorFormat(a) != icetImageGetColorFormat(b)
        || icetImageGetDepthFormat(a) != icetImageGetDepthFormat(b)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Cannot copy pixels between images of different"
                       " formats.");
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* Copies pixel ranges of both arrays; memmove because the images may be
 * one and the same. */
static void move_pixels(const IceTImage in_image,
                        IceTSizeType in_offset,
                        IceTImage out_image,
                        IceTSizeType out_offset,
                        IceTSizeType num_pixels)
{
    IceTSizeType color_bytes, depth_bytes;
    const IceTByte *src;
    IceTByte *dst;

    src = (const IceTByte *)icetImageGetColorConstVoid(in_image, &color_bytes);
    if (color_bytes > 0) {
        dst = (IceTByte *)icetImageGetColorVoid(out_image, NULL);
        memmove(dst + out_offset*color_bytes, src + in_offset*color_bytes,
                (size_t)(num_pixels*color_bytes));
    }
    src = (const IceTByte *)icetImageGetDepthConstVoid(in_image, &depth_bytes);
    if (depth_bytes > 0) {
        dst = (IceTByte *)icetImageGetDepthVoid(out_image, NULL);
        memmove(dst + out_offset*depth_bytes, src + in_offset*depth_bytes,
                (size_t)(num_pixels*depth_bytes));
    }
}

void icetImageCopyPixels(const IceTImage in_image,
                         IceTSizeType in_offset,
                         IceTImage out_image,
                         IceTSizeType out_offset,
                         IceTSizeType num_pixels)
{
    if (!same_formats(in_image, out_image)) return;
    if (in_offset < 0 || out_offset < 0 || num_pixels < 0
        || (IceTInt64)in_offset + num_pixels > icetImageGetNumPixels(in_image)
        || (IceTInt64)out_offset + num_pixels
               > icetImageGetNumPixels(out_image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Pixels %d..%d -> %d..%d are outside the images.",
                       (int)in_offset, (int)(in_offset + num_pixels),
                       (int)out_offset, (int)(out_offset + num_pixels));
        return;
    }
    if (num_pixels == 0 || !writable_nonnull(out_image)) return;
    move_pixels(in_image, in_offset, out_image, out_offset, num_pixels);
}

static IceTBoolean viewport_inside(const IceTInt *vp, const IceTImage image)
{
    return vp[0] >= 0 && vp[1] >= 0 && vp[2] >= 0 && vp[3] >= 0
        && (IceTInt64)vp[0] + vp[2] <= icetImageGetWidth(image)
        && (IceTInt64)vp[1] + vp[3] <= icetImageGetHeight(image);
}

void
icetImageCopyRegion(const IceTImage in_image,
                    const IceTInt *in_viewport,
                    IceTImage out_image,
                    const IceTInt *out_viewport)
{
    IceTSizeType in_width, out_width, row;

    if (!same_formats(in_image, out_image)) return;
    if (in_viewport == NULL || out_viewport == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL viewport.");
        return;
    }
    if (in_viewport[2] != out_viewport[2]
        || in_viewport[3] != out_viewport[3]) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Viewports of a region copy differ in size"
                       " (%dx%d and %dx%d).", (int)in_viewport[2],
                       (int)in_viewport[3], (int)out_viewport[2],
                       (int)out_viewport[3]);
        return;
    }
    if (!viewport_inside(in_viewport, in_image)
        || !viewport_inside(out_viewport, out_image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Region copy viewport lies outside its image.");
        return;
    }
    if (in_viewport[2] == 0 || in_viewport[3] == 0
        || !writable_nonnull(out_image)) {
        return;
    }
    in_width = icetImageGetWidth(in_image);
    out_width = icetImageGetWidth(out_image);
    for (row = 0; row < in_viewport[3]; row++) {
        move_pixels(in_image, (in_viewport[1] + row)*in_width + in_viewport[0],
                    out_image,
                    (out_viewport[1] + row)*out_width + out_viewport[0],
                    in_viewport[2]);
    }
}

static IceTSizeType clamp_to(IceTInt64 v, IceTSizeType hi)
{
    return v < 0 ? 0 : (v > hi ? hi : (IceTSizeType)v);
}

/* The region is clipped to the image; everything outside it is cleared. */
void
icetImageClearAroundRegion(IceTImage image, const IceTInt *region)
{
    IceTSizeType width, height, x0, x1, y0, y1, row;
    background_t bg;

    if (region == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL region.");
        return;
    }
    if (!writable_nonnull(image)) return;
    width = icetImageGetWidth(image);
    height = icetImageGetHeight(image);
    x0 = clamp_to(region[0], width);
    y0 = clamp_to(region[1], height);
    x1 = clamp_to((IceTInt64)region[0] + region[2], width);
    y1 = clamp_to((IceTInt64)region[1] + region[3], height);
    if (x1 < x0) x1 = x0;
    if (y1 < y0) y1 = y0;

    read_background(ICET_BACKGROUND_COLOR, ICET_BACKGROUND_COLOR_WORD, &bg);
    if (x1 == x0 || y1 == y0) {
        fill_pixels(image, 0, width*height, &bg);
        return;
    }
    fill_pixels(image, 0, y0*width, &bg);
    for (row = y0; row < y1; row++) {
        fill_pixels(image, row*width, x0, &bg);
        fill_pixels(image, row*width + x1, width - x1, &bg);
    }
    fill_pixels(image, y1*width, (height - y1)*width, &bg);
}
