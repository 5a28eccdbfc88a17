/* image_convert.c - copies of an image's colour or depth into caller
 * buffers, converting between the colour formats.
 *
 * ubyte -> float divides by 255; float -> ubyte is (ubyte)(255*v) after
 * clamping 255*v to [0, 255] (NaN gives 0), so out-of-range floats
 * saturate instead of wrapping or being undefined behaviour.  RGBA -> RGB
 * drops alpha (no un-premultiplying); RGB -> RGBA adds an opaque alpha.
 */

#include "image_layout.h"

#include <IceTDevDiagnostics.h>

#include <string.h>

static inline IceTUByte float_to_ubyte(IceTFloat v)
{
    IceTFloat scaled = 255.0f*v;
    if (!(scaled > 0.0f)) return 0;
    if (scaled >= 255.0f) return 255;
    return (IceTUByte)scaled;
}

/* Colour source of a copy, or NULL (with the error) if it has none. */
static const IceTVoid *color_source(const IceTImage image,
                                    IceTEnum *format,
                                    const IceTVoid *out_buffer)
{
    *format = icetImageGetColorFormat(image);
    if (*format == ICET_IMAGE_COLOR_NONE) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "The image has no colour to copy.");
        return NULL;
    }
    if (out_buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL colour buffer.");
        return NULL;
    }
    return icetImageGetColorConstVoid(image, NULL /* size unused */);
}

void
icetImageCopyColorub(const IceTImage image,
                     IceTUByte *color_buffer,
                     IceTEnum cformat)
{
    IceTSizeType n = icetImageGetNumPixels(image), i;
    IceTEnum in_format;
    const IceTVoid *in;

    if (cformat != ICET_IMAGE_COLOR_RGBA_UBYTE) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Colour format 0x%X is not RGBA_UBYTE.",
                       (unsigned)cformat);
        return;
    }
    in = color_source(image, &in_format, color_buffer);
    if (in == NULL) return;

    if (in_format == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        memcpy(color_buffer, in, (size_t)n*4);
    } else if (in_format == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        const IceTFloat *f = (const IceTFloat *)in;
        for (i = 0; i < 4*n; i++) color_buffer[i] = float_to_ubyte(f[i]);
    } else {
        const IceTFloat *f = (const IceTFloat *)in;
        for (i = 0; i < n; i++, f += 3, color_buffer += 4) {
            color_buffer[0] = float_to_ubyte(f[0]);
            color_buffer[1] = float_to_ubyte(f[1]);
            color_buffer[2] = float_to_ubyte(f[2]);
            color_buffer[3] = 255;
        }
    }
}

void
icetImageCopyColorf(const IceTImage image,
                    IceTFloat *color_buffer,
                    IceTEnum cformat)
{
    IceTSizeType n = icetImageGetNumPixels(image), i;
    IceTEnum in_format;
    const IceTVoid *in;
    IceTBoolean out_rgba = cformat == ICET_IMAGE_COLOR_RGBA_FLOAT;

    if (!out_rgba && cformat != ICET_IMAGE_COLOR_RGB_FLOAT) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Colour format 0x%X is not a float format.",
                       (unsigned)cformat);
        return;
    }
    in = color_source(image, &in_format, color_buffer);
    if (in == NULL) return;

    if (in_format == cformat) {
        memcpy(color_buffer, in,
               (size_t)n*(size_t)icetColorFormatBytes(in_format));
    } else if (in_format == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        const IceTUByte *c = (const IceTUByte *)in;
        if (out_rgba) {
            for (i = 0; i < 4*n; i++) color_buffer[i] = c[i]/255.0f;
        } else {
            for (i = 0; i < n; i++, c += 4, color_buffer += 3) {
                color_buffer[0] = c[0]/255.0f;
                color_buffer[1] = c[1]/255.0f;
                color_buffer[2] = c[2]/255.0f;
            }
        }
    } else if (in_format == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        /* to RGB_FLOAT */
        const IceTFloat *f = (const IceTFloat *)in;
        for (i = 0; i < n; i++, f += 4, color_buffer += 3) {
            memcpy(color_buffer, f, 3*sizeof(IceTFloat));
        }
    } else {
        /* RGB_FLOAT to RGBA_FLOAT */
        const IceTFloat *f = (const IceTFloat *)in;
        for (i = 0; i < n; i++, f += 3, color_buffer += 4) {
            memcpy(color_buffer, f, 3*sizeof(IceTFloat));
            color_buffer[3] = 1.0f;
        }
    }
}

void
icetImageCopyDepthf(const IceTImage image,
                    IceTFloat *depth_buffer,
                    IceTEnum dformat)
{
    if (dformat != ICET_IMAGE_DEPTH_FLOAT) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Depth format 0x%X is not DEPTH_FLOAT.",
                       (unsigned)dformat);
        return;
    }
    if (icetImageGetDepthFormat(image) != ICET_IMAGE_DEPTH_FLOAT) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "The image has no depth to copy.");
        return;
    }
    if (depth_buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL depth buffer.");
        return;
    }
    memcpy(depth_buffer, icetImageGetDepthConstVoid(image, NULL),
           (size_t)icetImageGetNumPixels(image)*sizeof(IceTFloat));
}
