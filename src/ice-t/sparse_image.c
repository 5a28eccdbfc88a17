/* sparse_image.c - IceTSparseImage buffers: size bound, creation, header
 * access, clearing and packaging.  The run encoding itself (compress,
 * decompress, split, interlace, composite) lives in the encoder files.
 *
 * Record size rule (image_layout.h): the header's formats say what a
 * record holds, and in BLEND mode a sparse image gets depth format NONE.
 */

#include "image_layout.h"
#include "layered_private.h"

#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <string.h>

#define SIZE_TYPE_MAX ((IceTInt64)0x7FFFFFFF)

static IceTBoolean blend_mode(void)
{
    IceTEnum mode;
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    return mode == ICET_COMPOSITE_MODE_BLEND;
}

static IceTBoolean dimensions_valid(IceTSizeType width, IceTSizeType height)
{
    return width >= 0 && height >= 0
        && (IceTInt64)width*(IceTInt64)height <= SIZE_TYPE_MAX;
}

IceTSizeType
icetSparseImageBufferSizeType(IceTEnum color_format,
                              IceTEnum depth_format,
                              IceTSizeType width,
                              IceTSizeType height)
{
    IceTInt64 bound;
    if (!icetImageSizeArgsValid(&color_format, &depth_format,
                                width, height)) {
        return 0;
    }
    if (blend_mode()) depth_format = ICET_IMAGE_DEPTH_NONE;
    bound = icetSparseImageBound64(
        (IceTInt64)width*height,
        icetColorFormatBytes(color_format) + icetDepthFormatBytes(depth_format));
    if (bound > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "A sparse image of %dx%d does not fit in IceTSizeType.",
                       (int)width, (int)height);
        return 0;
    }
    return (IceTSizeType)bound;
}

IceTSizeType
icetSparseImageBufferSize(IceTSizeType width, IceTSizeType height)
{
    IceTEnum cformat, dformat;
    icetImageStateFormats(&cformat, &dformat);
    return icetSparseImageBufferSizeType(cformat, dformat, width, height);
}

/* ---- Null image, getters ----------------------------------------------- */

IceTSparseImage
icetSparseImageNull(void)
{
    IceTSparseImage image;
    image.opaque_internals = NULL;
    return image;
}

IceTBoolean
icetSparseImageIsNull(const IceTSparseImage image)
{
    return image.opaque_internals == NULL;
}

IceTEnum
icetSparseImageGetColorFormat(const IceTSparseImage image)
{
    if (icetSparseImageIsNull(image)) return ICET_IMAGE_COLOR_NONE;
    return (IceTEnum)
        icetSparseImageHeaderConst(image)[ICET_IMAGE_COLOR_FORMAT_INDEX];
}

IceTEnum
icetSparseImageGetDepthFormat(const IceTSparseImage image)
{
    if (icetSparseImageIsNull(image)) return ICET_IMAGE_DEPTH_NONE;
    return (IceTEnum)
        icetSparseImageHeaderConst(image)[ICET_IMAGE_DEPTH_FORMAT_INDEX];
}

IceTSizeType
icetSparseImageGetWidth(const IceTSparseImage image)
{
    if (icetSparseImageIsNull(image)) return 0;
    return icetSparseImageHeaderConst(image)[ICET_IMAGE_WIDTH_INDEX];
}

IceTSizeType
icetSparseImageGetHeight(const IceTSparseImage image)
{
    if (icetSparseImageIsNull(image)) return 0;
    return icetSparseImageHeaderConst(image)[ICET_IMAGE_HEIGHT_INDEX];
}

IceTSizeType
icetSparseImageGetNumPixels(const IceTSparseImage image)
{
    return icetSparseImageGetWidth(image)*icetSparseImageGetHeight(image);
}

IceTSizeType
icetSparseImageGetCompressedBufferSize(
                                       const IceTSparseImage image)
{
    if (icetSparseImageIsNull(image)) return 0;
    return icetSparseImageHeaderConst(image)
        [ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
}

IceTBoolean
icetSparseImageEqual(const IceTSparseImage image1,
                     const IceTSparseImage image2)
{
    return (image1.opaque_internals == image2.opaque_internals)
        ? ICET_TRUE : ICET_FALSE;
}

/* ---- Creation and clearing ---------------------------------------------- */

void
icetClearSparseImage(IceTSparseImage image)
{
    IceTInt *header = icetSparseImageHeader(image);
    IceTRunLengthType run[3];
    if (header == NULL) return;
    run[0] = (IceTRunLengthType)icetSparseImageGetNumPixels(image);
    run[1] = 0;
    run[2] = 0;
    if (header[ICET_IMAGE_MAGIC_NUM_INDEX]
            == (IceTInt)ICET_SPARSE_LAYERED_IMAGE_MAGIC_NUM) {
        /* Layered runs carry a fragment total: (n, 0, 0). */
        memcpy(header + ICET_IMAGE_DATA_START_INDEX, run, sizeof(run));
        header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] =
            ICET_SPARSE_LAYERED_CLEARED_BYTES;
        return;
    }
    memcpy(header + ICET_IMAGE_DATA_START_INDEX, run, 2*sizeof(run[0]));
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] =
        ICET_SPARSE_IMAGE_CLEARED_BYTES;
}

IceTSparseImage
icetSparseImageAssignBuffer(IceTVoid *buffer,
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
    if (!dimensions_valid(width, height)) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid image size %dx%d.",
                       (int)width, (int)height);
        return image;
    }
    icetImageStateFormats(&color_format, &depth_format);
    /* BLEND records hold colour only; the header says so. */
    if (blend_mode()) depth_format = ICET_IMAGE_DEPTH_NONE;
    if (icetSparseImageBound64((IceTInt64)width*height,
                               icetColorFormatBytes(color_format)
                               + icetDepthFormatBytes(depth_format))
        > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "A sparse image of %dx%d does not fit in IceTSizeType.",
                       (int)width, (int)height);
        return image;
    }
    header[ICET_IMAGE_MAGIC_NUM_INDEX] = (IceTInt)ICET_SPARSE_IMAGE_MAGIC_NUM;
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = width*height;
    image.opaque_internals = buffer;
    icetClearSparseImage(image);
    return image;
}

IceTSparseImage
icetGetStateBufferSparseImage(IceTEnum pname,
                              IceTSizeType width,
                              IceTSizeType height)
{
    IceTSizeType bytes = icetSparseImageBufferSize(width, height);
    if (bytes <= 0) return icetSparseImageNull();
    return icetSparseImageAssignBuffer(icetGetStateBuffer(pname, bytes),
                                       width, height);
}

void
icetSparseImageSetDimensions(IceTSparseImage image,
                             IceTSizeType width,
                             IceTSizeType height)
{
    IceTInt *header = icetSparseImageHeader(image);
    if (header == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Cannot set the dimensions of a null sparse image.");
        return;
    }
    if (!dimensions_valid(width, height)
        || width*height > header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Sparse image size %dx%d is negative or exceeds the %d"
                       " pixels the buffer was made for.", (int)width,
                       (int)height,
                       (int)header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]);
        return;
    }
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    icetClearSparseImage(image);
}

/* ---- Transfer ------------------------------------------------------------ */

void
icetSparseImagePackageForSend(IceTSparseImage image,
                              IceTVoid **buffer,
                              IceTSizeType *size)
{
    if (buffer == NULL || size == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL output of a package call.");
        return;
    }
    *buffer = NULL;
    *size = 0;
    if (icetSparseImageIsNull(image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Cannot package a null sparse image.");
        return;
    }
    *buffer = image.opaque_internals;
    *size = icetSparseImageGetCompressedBufferSize(image);
}

/* Walks the runs of data[0, data_bytes): they must cover exactly
 * num_pixels and end exactly at data_bytes, so decoders may trust them. */
static IceTBoolean runs_valid(const IceTByte *data,
                              IceTInt64 data_bytes,
                              IceTInt64 num_pixels,
                              IceTInt64 record_bytes)
{
    IceTInt64 pos = 0, pixels = 0;
    while (pos < data_bytes) {
        IceTRunLengthType run[2];
        if (data_bytes - pos < ICET_SPARSE_RUN_HEADER_BYTES) return ICET_FALSE;
        memcpy(run, data + pos, sizeof(run));
        pos += ICET_SPARSE_RUN_HEADER_BYTES;
        pixels += (IceTInt64)run[0] + run[1];
        if (pixels > num_pixels) return ICET_FALSE;
        pos += (IceTInt64)run[1]*record_bytes;
        if (pos > data_bytes) return ICET_FALSE;
    }
    return pixels == num_pixels;
}

/* Layered images have no size bound (the layer count is not stored), so
 * every run and count is walked instead. */
static IceTSparseImage unpackage_layered(IceTVoid *buffer, IceTInt *header,
                                         IceTBoolean walk_runs)
{
    IceTSparseImage image = icetSparseImageNull();
    const IceTEnum color_format =
        (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    const IceTEnum depth_format =
        (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    const IceTInt64 used = header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
    IceTInt64 num_pixels;
    if (!icetColorFormatValid(color_format)
        || icetLayeredDepthBytes(depth_format) == 0
        || !dimensions_valid(header[ICET_IMAGE_WIDTH_INDEX],
                             header[ICET_IMAGE_HEIGHT_INDEX])
        || used < ICET_IMAGE_HEADER_BYTES) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Received buffer is not a sparse layered image.");
        return image;
    }
    num_pixels = (IceTInt64)header[ICET_IMAGE_WIDTH_INDEX]
        *header[ICET_IMAGE_HEIGHT_INDEX];
    if (walk_runs && !icetSparseLayeredRunsValid(
            (const IceTByte *)buffer + ICET_IMAGE_HEADER_BYTES,
            used - ICET_IMAGE_HEADER_BYTES, num_pixels,
            icetLayeredFragmentBytes(color_format, depth_format))) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Received sparse layered image of %lld bytes is"
                       " inconsistent with its %lld pixels.",
                       (long long)used, (long long)num_pixels);
        return image;
    }
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = (IceTInt)num_pixels;
    memcpy(buffer, header, ICET_IMAGE_HEADER_BYTES);
    image.opaque_internals = buffer;
    return image;
}

/* The unpackage of both entry points.  A sparse image is sent as its first
 * field-6 bytes, so field 6 must lie between the header and the bound for
 * its size, and within max_bytes (what arrived).  walk_runs ICET_FALSE
 * leaves the runs to the consumers, whose walks are bounded.  The capacity
 * (field 5) becomes the received pixel count; the buffer is written only
 * when the image is valid. */
static IceTSparseImage unpackage(IceTVoid *buffer, IceTBoolean walk_runs,
                                 IceTBoolean walk_layered,
                                 IceTInt64 max_bytes)
{
    IceTSparseImage image = icetSparseImageNull();
    IceTInt header[ICET_IMAGE_DATA_START_INDEX];
    IceTEnum color_format, depth_format;
    IceTInt64 num_pixels, used;
    IceTSizeType record_bytes;

    if (buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Received sparse image buffer is NULL.");
        return image;
    }
    memcpy(header, buffer, sizeof(header));
    if (header[ICET_IMAGE_MAGIC_NUM_INDEX]
            == (IceTInt)ICET_SPARSE_LAYERED_IMAGE_MAGIC_NUM) {
        if (header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] > max_bytes) {
            icetRaiseError(ICET_INVALID_VALUE, "Received sparse layered image"
                           " claims %d bytes of a %lld-byte message.",
                           (int)header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                           (long long)max_bytes);
            return image;
        }
        return unpackage_layered(buffer, header, walk_layered);
    }
    color_format = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    depth_format = (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    used = header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
    if (header[ICET_IMAGE_MAGIC_NUM_INDEX] != ICET_SPARSE_IMAGE_MAGIC_NUM
        || !icetColorFormatValid(color_format)
        || !icetDepthFormatValid(depth_format)
        || !dimensions_valid(header[ICET_IMAGE_WIDTH_INDEX],
                             header[ICET_IMAGE_HEIGHT_INDEX])) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Received buffer is not a sparse image.");
        return image;
    }
    num_pixels = (IceTInt64)header[ICET_IMAGE_WIDTH_INDEX]
        *header[ICET_IMAGE_HEIGHT_INDEX];
    record_bytes = icetSparseImageRecordBytes(header);
    if (used < ICET_IMAGE_HEADER_BYTES
        || used > icetSparseImageBound64(num_pixels, record_bytes)
        || used > max_bytes
        || (walk_runs
            && !runs_valid((const IceTByte *)buffer + ICET_IMAGE_HEADER_BYTES,
                           used - ICET_IMAGE_HEADER_BYTES, num_pixels,
                           record_bytes))) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Received sparse image of %lld bytes is inconsistent"
                       " with its %lld pixels.", (long long)used,
                       (long long)num_pixels);
        return image;
    }
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = (IceTInt)num_pixels;
    memcpy(buffer, header, sizeof(header));
    image.opaque_internals = buffer;
    return image;
}

IceTSparseImage
icetSparseImageUnpackageFromReceive(IceTVoid *buffer)
{
    return unpackage(buffer, ICET_TRUE, ICET_TRUE, (IceTInt64)0x7FFFFFFF);
}

IceTSparseImage
icetSparseImageUnpackageReceived(IceTVoid *buffer, IceTSizeType num_bytes)
{
    return unpackage(buffer, ICET_FALSE, ICET_TRUE, (IceTInt64)num_bytes);
}

IceTSparseImage
icetSparseImageUnpackageForMerge(IceTVoid *buffer, IceTSizeType num_bytes)
{
    return unpackage(buffer, ICET_FALSE, ICET_FALSE, (IceTInt64)num_bytes);
}
