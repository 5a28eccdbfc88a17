/* image_layered.c - buffers of the layered formats: size bounds, layered
 * pointer images (the caller's fragment buffers), sparse layered images,
 * and the checks of received ones.  Layouts are in layered_private.h.
 */

#include "layered_private.h"

#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <string.h>

#define SIZE_TYPE_MAX ((IceTInt64)0x7FFFFFFF)

static IceTBoolean size_ok(IceTSizeType width, IceTSizeType height,
                           IceTInt64 num_layers)
{
    return width >= 0 && height >= 0 && num_layers >= 0
        && (IceTInt64)width*height <= SIZE_TYPE_MAX;
}

static void valid_formats(IceTEnum *color_format, IceTEnum *depth_format)
{
    if (!icetColorFormatValid(*color_format)) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid colour format 0x%X.",
                       (unsigned)*color_format);
        *color_format = ICET_IMAGE_COLOR_NONE;
    }
    if (!icetLayeredDepthFormatValid(*depth_format)) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid depth format 0x%X.",
                       (unsigned)*depth_format);
        *depth_format = ICET_IMAGE_DEPTH_NONE;
    }
}

/* The state's formats as layered images take them: the depth format may
 * also be DEPTH_FLOAT_INTERVAL (icetImageStateFormats gives classic images
 * DEPTH_FLOAT for it). */
static void layered_state_formats(IceTEnum *color_format,
                                  IceTEnum *depth_format)
{
    icetGetEnumv(ICET_COLOR_FORMAT, color_format);
    icetGetEnumv(ICET_DEPTH_FORMAT, depth_format);
    valid_formats(color_format, depth_format);
}

/* ---- Layered (full) images ---------------------------------------------- */

IceTSizeType
icetLayeredImageBufferSizeType(IceTEnum color_format,
                               IceTEnum depth_format,
                               IceTSizeType width,
                               IceTSizeType height,
                               IceTLayerCount num_layers)
{
    IceTInt64 bytes;
    valid_formats(&color_format, &depth_format);
    if (!size_ok(width, height, (IceTInt64)num_layers)) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid layered image size"
                       " %dx%d.", (int)width, (int)height);
        return 0;
    }
    bytes = ICET_IMAGE_HEADER_BYTES + ICET_LAYER_COUNT_BYTES
          + (IceTInt64)width*height*(IceTInt64)num_layers
            *(icetColorFormatBytes(color_format)
              + icetLayeredDepthBytes(depth_format));
    if (bytes > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "A layered image of %dx%dx%d does"
                       " not fit in IceTSizeType.", (int)width, (int)height,
                       (int)num_layers);
        return 0;
    }
    return (IceTSizeType)bytes;
}

IceTSizeType
icetLayeredImageBufferSize(IceTSizeType width, IceTSizeType height,
                           IceTLayerCount num_layers)
{
    IceTEnum color_format, depth_format;
    layered_state_formats(&color_format, &depth_format);
    return icetLayeredImageBufferSizeType(color_format, depth_format, width,
                                          height, num_layers);
}

IceTSizeType
icetLayeredImagePointerBufferSize(void)
{
    return ICET_LAYERED_POINTER_DEPTH_OFFSET + ICET_LAYERED_POINTER_ALIGN;
}

IceTImage
icetLayeredImagePointerAssignBuffer(IceTVoid *buffer,
                                    IceTSizeType width,
                                    IceTSizeType height,
                                    IceTLayerCount num_layers,
                                    const IceTVoid *color_buffer,
                                    const IceTVoid *depth_buffer)
{
    IceTImage image;
    IceTInt *header = (IceTInt *)buffer;
    IceTEnum color_format, depth_format;

    image.opaque_internals = NULL;
    if (buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "Image buffer is NULL.");
        return image;
    }
    if (!size_ok(width, height, (IceTInt64)num_layers)
        || (IceTInt64)width*height*(IceTInt64)num_layers > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid layered image size"
                       " %dx%dx%d.", (int)width, (int)height,
                       (int)num_layers);
        return image;
    }
    layered_state_formats(&color_format, &depth_format);
    /* Buffers are read only where layers exist. */
    if (num_layers > 0
        && ((color_format != ICET_IMAGE_COLOR_NONE && color_buffer == NULL)
            || (depth_format != ICET_IMAGE_DEPTH_NONE
                && depth_buffer == NULL))) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "A buffer is needed for every format that is not"
                       " NONE.");
        return image;
    }
    if (color_format == ICET_IMAGE_COLOR_NONE) color_buffer = NULL;
    if (depth_format == ICET_IMAGE_DEPTH_NONE) depth_buffer = NULL;
    header[ICET_IMAGE_MAGIC_NUM_INDEX] =
        (IceTInt)ICET_LAYERED_IMAGE_POINTERS_MAGIC_NUM;
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = width*height;
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] = -1;  /* no pixels inside */
    memset((IceTByte *)buffer + ICET_IMAGE_HEADER_BYTES, 0,
           (size_t)(ICET_LAYERED_POINTER_COLOR_OFFSET
                    - ICET_IMAGE_HEADER_BYTES));
    icetStoreLayerCount((IceTByte *)buffer + ICET_IMAGE_HEADER_BYTES,
                        (IceTSizeType)num_layers);
    memcpy((IceTByte *)buffer + ICET_LAYERED_POINTER_COLOR_OFFSET,
           &color_buffer, sizeof(color_buffer));
    memcpy((IceTByte *)buffer + ICET_LAYERED_POINTER_DEPTH_OFFSET,
           &depth_buffer, sizeof(depth_buffer));
    image.opaque_internals = buffer;
    return image;
}

IceTImage
icetGetStatePointerLayeredImage(IceTEnum pname,
                                IceTSizeType width,
                                IceTSizeType height,
                                IceTLayerCount num_layers,
                                const IceTVoid *color_buffer,
                                const IceTVoid *depth_buffer)
{
    IceTVoid *buffer = icetGetStateBuffer(pname,
                                          icetLayeredImagePointerBufferSize());
    return icetLayeredImagePointerAssignBuffer(buffer, width, height,
                                               num_layers, color_buffer,
                                               depth_buffer);
}

IceTBoolean
icetImageIsLayered(const IceTImage image)
{
    const IceTInt *header = icetImageHeaderConst(image);
    if (header == NULL) return ICET_FALSE;
    return (header[ICET_IMAGE_MAGIC_NUM_INDEX] & ICET_IMAGE_FLAG_LAYERED)
        ? ICET_TRUE : ICET_FALSE;
}

IceTSizeType icetLayeredImageGetNumLayers(const IceTImage image)
{
    const IceTInt *header = icetImageHeaderConst(image);
    if (header == NULL
        || header[ICET_IMAGE_MAGIC_NUM_INDEX]
               != (IceTInt)ICET_LAYERED_IMAGE_POINTERS_MAGIC_NUM) {
        return 0;
    }
    return icetLoadLayerCount((const IceTByte *)header
                              + ICET_IMAGE_HEADER_BYTES);
}

void
icetImageSwap(IceTImage *image1, IceTImage *image2)
{
    IceTImage t;
    if (image1 == NULL || image2 == NULL) return;
    t = *image1;
    *image1 = *image2;
    *image2 = t;
}

/* ---- Sparse layered images ---------------------------------------------- */

IceTSizeType
icetSparseLayeredImageBufferSizeType(IceTEnum color_format,
                                     IceTEnum depth_format,
                                     IceTSizeType width,
                                     IceTSizeType height,
                                     IceTLayerCount num_layers)
{
    IceTInt64 n, pixel, bytes;
    valid_formats(&color_format, &depth_format);
    if (!size_ok(width, height, (IceTInt64)num_layers)) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid layered image size"
                       " %dx%d.", (int)width, (int)height);
        return 0;
    }
    n = (IceTInt64)width*height;
    pixel = ICET_LAYER_COUNT_BYTES
          + (IceTInt64)num_layers*icetLayeredFragmentBytes(
                                  color_format,
                                  icetLayeredSparseDepthFormat(depth_format));
    bytes = ICET_SPARSE_LAYERED_CLEARED_BYTES + n*pixel;
    /* Alternating single pixels cost a run header every two pixels. */
    if (pixel < ICET_LAYERED_RUN_HEADER_BYTES) {
        bytes += (ICET_LAYERED_RUN_HEADER_BYTES - pixel)*((n + 1)/2);
    }
    if (bytes > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "A sparse layered image of"
                       " %dx%dx%d does not fit in IceTSizeType.", (int)width,
                       (int)height, (int)num_layers);
        return 0;
    }
    return (IceTSizeType)bytes;
}

IceTSizeType
icetSparseLayeredImageBufferSize(IceTSizeType width, IceTSizeType height,
                                 IceTLayerCount num_layers)
{
    IceTEnum formats[2];
    layered_state_formats(&formats[0], &formats[1]);
    return icetSparseLayeredImageBufferSizeType(formats[0], formats[1],
                                                width, height, num_layers);
}

IceTSparseImage
icetSparseLayeredImageAssignBuffer(IceTVoid *buffer,
                                   IceTSizeType width,
                                   IceTSizeType height)
{
    IceTSparseImage image = icetSparseImageNull();
    IceTInt *header = (IceTInt *)buffer;
    IceTEnum color_format, depth_format;
    if (buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "Sparse image buffer is NULL.");
        return image;
    }
    if (!size_ok(width, height, 0)) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid image size %dx%d.",
                       (int)width, (int)height);
        return image;
    }
    layered_state_formats(&color_format, &depth_format);
    header[ICET_IMAGE_MAGIC_NUM_INDEX] =
        (IceTInt)ICET_SPARSE_LAYERED_IMAGE_MAGIC_NUM;
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    /* Every fragment carries its depth (or its two). */
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] =
        (IceTInt)icetLayeredSparseDepthFormat(depth_format);
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = width*height;
    image.opaque_internals = buffer;
    icetClearSparseImage(image);
    return image;
}

IceTSparseImage
icetGetStateBufferSparseLayeredImage(IceTEnum pname,
                                     IceTSizeType width,
                                     IceTSizeType height,
                                     IceTLayerCount num_layers)
{
    IceTSizeType bytes = icetSparseLayeredImageBufferSize(width, height,
                                                          num_layers);
    if (bytes <= 0) return icetSparseImageNull();
    return icetSparseLayeredImageAssignBuffer(
        icetGetStateBuffer(pname, bytes), width, height);
}

IceTBoolean
icetSparseImageIsLayered(const IceTSparseImage image)
{
    return icetSparseImageHeaderIsLayered(icetSparseImageHeaderConst(image));
}

void
icetSparseImageSwap(IceTSparseImage *image1, IceTSparseImage *image2)
{
    IceTSparseImage t;
    if (image1 == NULL || image2 == NULL) return;
    t = *image1;
    *image1 = *image2;
    *image2 = t;
}

IceTBoolean icetSparseLayeredImageUsable(const IceTSparseImage image,
                                         const char *who)
{
    const IceTInt *header = icetSparseImageHeaderConst(image);
    if (header == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null sparse image.", who);
        return ICET_FALSE;
    }
    if (!icetSparseImageHeaderIsLayered(header)
        || header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] < ICET_IMAGE_HEADER_BYTES
        || !icetColorFormatValid(
               (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX])
        || icetLayeredDepthBytes(
               (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX]) == 0
        || header[ICET_IMAGE_WIDTH_INDEX] < 0
        || header[ICET_IMAGE_HEIGHT_INDEX] < 0
        || (IceTInt64)header[ICET_IMAGE_WIDTH_INDEX]
               *header[ICET_IMAGE_HEIGHT_INDEX] > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: not a usable sparse layered image.", who);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

IceTBoolean icetSparseLayeredPrepareOutput(IceTSparseImage out,
                                           IceTEnum color_format,
                                           IceTEnum depth_format,
                                           IceTSizeType width,
                                           IceTSizeType height,
                                           const char *who)
{
    IceTInt *header;
    if (!icetSparseLayeredImageUsable(out, who)) return ICET_FALSE;
    header = icetSparseImageHeader(out);
    if (width < 0 || height < 0
        || (IceTInt64)width*height > header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %dx%d pixels do not fit a"
                       " sparse layered image made for %d.", who, (int)width,
                       (int)height,
                       (int)header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]);
        return ICET_FALSE;
    }
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] =
        (IceTInt)icetLayeredSparseDepthFormat(depth_format);
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    return ICET_TRUE;
}

/* Every count is walked (icetLayeredRunCountsValid): a received image is
 * trusted by what reads it afterwards. */
IceTBoolean icetSparseLayeredRunsValid(const IceTByte *runs,
                                       IceTInt64 bytes,
                                       IceTInt64 num_pixels,
                                       IceTSizeType fragment_bytes)
{
    IceTInt64 pos = 0, pixels = 0;
    while (pos < bytes) {
        IceTInt64 inactive, active, frags, section;
        if (bytes - pos < ICET_LAYERED_RUN_HEADER_BYTES) return ICET_FALSE;
        inactive = icetLoadU32(runs + pos);
        active = icetLoadU32(runs + pos + 4);
        frags = icetLoadU32(runs + pos + 8);
        pos += ICET_LAYERED_RUN_HEADER_BYTES;
        pixels += inactive + active;
        if (pixels > num_pixels) return ICET_FALSE;
        section = active == 0 ? 0
                : active*ICET_LAYER_COUNT_BYTES + frags*fragment_bytes;
        if (section > bytes - pos
            || !icetLayeredRunCountsValid(runs + pos, active, frags,
                                          fragment_bytes)) {
            return ICET_FALSE;
        }
        pos += section;
    }
    return pixels == num_pixels;
}
