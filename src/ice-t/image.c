/* image.c - IceTImage buffers: creation, headers, accessors, packaging.
 *
 * The byte layout is in image_layout.h.  Pixel copies, clears and the
 * background correction are in image_pixels.c; format conversions to
 * caller buffers in image_convert.c.
 */

#include "image_layout.h"
#include "layered_private.h"

#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <string.h>

#define SIZE_TYPE_MAX ((IceTInt64)0x7FFFFFFF)

/* An unknown format raises ICET_INVALID_ENUM and counts as NONE, as
 * icetImageAssignBuffer stamps. */
static void check_formats(IceTEnum *color_format, IceTEnum *depth_format)
{
    if (!icetColorFormatValid(*color_format)) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid colour format 0x%X.",
                       (unsigned)*color_format);
        *color_format = ICET_IMAGE_COLOR_NONE;
    }
    if (!icetDepthFormatValid(*depth_format)) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid depth format 0x%X.",
                       (unsigned)*depth_format);
        *depth_format = ICET_IMAGE_DEPTH_NONE;
    }
}

void icetImageStateFormats(IceTEnum *color_format, IceTEnum *depth_format)
{
    icetGetEnumv(ICET_COLOR_FORMAT, color_format);
    icetGetEnumv(ICET_DEPTH_FORMAT, depth_format);
    /* A classic pixel has one depth: the front one of a layered frame's
     * intervals. */
    if (*depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL) {
        *depth_format = ICET_IMAGE_DEPTH_FLOAT;
    }
    check_formats(color_format, depth_format);
}

/* Bytes of an inline image; formats must be valid. */
static IceTInt64 image_bytes64(IceTEnum color_format,
                               IceTEnum depth_format,
                               IceTInt64 num_pixels)
{
    return (IceTInt64)ICET_IMAGE_HEADER_BYTES
        + num_pixels*(icetColorFormatBytes(color_format)
                      + icetDepthFormatBytes(depth_format));
}

static IceTBoolean dimensions_valid(IceTSizeType width, IceTSizeType height)
{
    return width >= 0 && height >= 0
        && (IceTInt64)width*(IceTInt64)height <= SIZE_TYPE_MAX;
}

/* ---- The null image and getters ---------------------------------------- */

IceTImage icetImageNull(void)
{
    IceTImage image;
    image.opaque_internals = NULL;
    return image;
}

IceTBoolean
icetImageIsNull(const IceTImage image)
{
    return image.opaque_internals == NULL;
}

IceTEnum
icetImageGetColorFormat(const IceTImage image)
{
    if (icetImageIsNull(image)) return ICET_IMAGE_COLOR_NONE;
    return (IceTEnum)icetImageHeaderConst(image)[ICET_IMAGE_COLOR_FORMAT_INDEX];
}

IceTEnum
icetImageGetDepthFormat(const IceTImage image)
{
    if (icetImageIsNull(image)) return ICET_IMAGE_DEPTH_NONE;
    return (IceTEnum)icetImageHeaderConst(image)[ICET_IMAGE_DEPTH_FORMAT_INDEX];
}

IceTSizeType
icetImageGetWidth(const IceTImage image)
{
    if (icetImageIsNull(image)) return 0;
    return icetImageHeaderConst(image)[ICET_IMAGE_WIDTH_INDEX];
}

IceTSizeType
icetImageGetHeight(const IceTImage image)
{
    if (icetImageIsNull(image)) return 0;
    return icetImageHeaderConst(image)[ICET_IMAGE_HEIGHT_INDEX];
}

IceTSizeType
icetImageGetNumPixels(const IceTImage image)
{
    return icetImageGetWidth(image)*icetImageGetHeight(image);
}

IceTBoolean
icetImageEqual(const IceTImage image1, const IceTImage image2)
{
    return (image1.opaque_internals == image2.opaque_internals)
        ? ICET_TRUE : ICET_FALSE;
}

/* ---- Pixel data accessors ---------------------------------------------- */

/* With a NONE format the returned pointer has nothing behind it (and is
 * NULL for pointer images): never dereference it. */
static const IceTVoid *color_data(const IceTImage image)
{
    if (icetImageIsPointerImage(image)) {
        return icetImagePointerAt(image, icetImageIsLayered(image)
                                  ? ICET_LAYERED_POINTER_COLOR_OFFSET
                                  : ICET_IMAGE_POINTER_COLOR_OFFSET);
    }
    return (const IceTByte *)image.opaque_internals + ICET_IMAGE_HEADER_BYTES;
}

static const IceTVoid *depth_data(const IceTImage image)
{
    if (icetImageIsPointerImage(image)) {
        return icetImagePointerAt(image, icetImageIsLayered(image)
                                  ? ICET_LAYERED_POINTER_DEPTH_OFFSET
                                  : ICET_IMAGE_POINTER_DEPTH_OFFSET);
    }
    return (const IceTByte *)image.opaque_internals + ICET_IMAGE_HEADER_BYTES
        + icetImageGetNumPixels(image)
          *icetColorFormatBytes(icetImageGetColorFormat(image));
}

/* Writable access: pointer images reference caller memory given as const. */
static IceTBoolean writable(const IceTImage image)
{
    if (icetImageIsPointerImage(image)) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "Images of pointers are read-only.");
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

const IceTVoid *
icetImageGetColorConstVoid(const IceTImage image,
                           IceTSizeType *pixel_size)
{
    if (pixel_size) {
        *pixel_size = icetColorFormatBytes(icetImageGetColorFormat(image));
    }
    if (icetImageIsNull(image)) return NULL;
    return color_data(image);
}

const IceTVoid *
icetImageGetDepthConstVoid(const IceTImage image,
                           IceTSizeType *pixel_size)
{
    if (pixel_size) {
        const IceTEnum format = icetImageGetDepthFormat(image);
        *pixel_size = icetImageIsLayered(image)
                    ? icetLayeredDepthBytes(format)
                    : icetDepthFormatBytes(format);
    }
    if (icetImageIsNull(image)) return NULL;
    return depth_data(image);
}

IceTVoid *
icetImageGetColorVoid(IceTImage image, IceTSizeType *pixel_size)
{
    const IceTVoid *data = icetImageGetColorConstVoid(image, pixel_size);
    if (data == NULL || !writable(image)) return NULL;
    /* Not a pointer image: the data is in the image's own buffer. */
    return (IceTVoid *)data;
}

IceTVoid *
icetImageGetDepthVoid(IceTImage image, IceTSizeType *pixel_size)
{
    const IceTVoid *data = icetImageGetDepthConstVoid(image, pixel_size);
    if (data == NULL || !writable(image)) return NULL;
    return (IceTVoid *)data;
}

static IceTBoolean has_color_format(const IceTImage image,
                                    IceTBoolean want_float)
{
    IceTEnum format = icetImageGetColorFormat(image);
    IceTBoolean ok = want_float
        ? (format == ICET_IMAGE_COLOR_RGBA_FLOAT
           || format == ICET_IMAGE_COLOR_RGB_FLOAT)
        : format == ICET_IMAGE_COLOR_RGBA_UBYTE;
    if (!ok) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "Colour format 0x%X is not %s.", (unsigned)format,
                       want_float ? "a float format" : "RGBA_UBYTE");
    }
    return ok;
}

static IceTBoolean has_depth_float(const IceTImage image)
{
    IceTEnum format = icetImageGetDepthFormat(image);
    if (format != ICET_IMAGE_DEPTH_FLOAT) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "Depth format 0x%X is not DEPTH_FLOAT.",
                       (unsigned)format);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

IceTUByte *
icetImageGetColorub(IceTImage image)
{
    if (!has_color_format(image, ICET_FALSE)) return NULL;
    return (IceTUByte *)icetImageGetColorVoid(image, NULL);
}

IceTUInt *
icetImageGetColorui(IceTImage image)
{
    if (!has_color_format(image, ICET_FALSE)) return NULL;
    return (IceTUInt *)icetImageGetColorVoid(image, NULL);
}

IceTFloat *
icetImageGetColorf(IceTImage image)
{
    if (!has_color_format(image, ICET_TRUE)) return NULL;
    return (IceTFloat *)icetImageGetColorVoid(image, NULL);
}

IceTFloat *
icetImageGetDepthf(IceTImage image)
{
    if (!has_depth_float(image)) return NULL;
    return (IceTFloat *)icetImageGetDepthVoid(image, NULL);
}

const IceTUByte *
icetImageGetColorcub(const IceTImage image)
{
    if (!has_color_format(image, ICET_FALSE)) return NULL;
    return (const IceTUByte *)icetImageGetColorConstVoid(image, NULL);
}

const IceTUInt *
icetImageGetColorcui(const IceTImage image)
{
    if (!has_color_format(image, ICET_FALSE)) return NULL;
    return (const IceTUInt *)icetImageGetColorConstVoid(image, NULL);
}

const IceTFloat *
icetImageGetColorcf(const IceTImage image)
{
    if (!has_color_format(image, ICET_TRUE)) return NULL;
    return (const IceTFloat *)icetImageGetColorConstVoid(image, NULL);
}

const IceTFloat *
icetImageGetDepthcf(const IceTImage image)
{
    if (!has_depth_float(image)) return NULL;
    return (const IceTFloat *)icetImageGetDepthConstVoid(image, NULL);
}

/* ---- Buffers ------------------------------------------------------------ */

IceTBoolean icetImageSizeArgsValid(IceTEnum *color_format,
                                   IceTEnum *depth_format,
                                   IceTSizeType width,
                                   IceTSizeType height)
{
    check_formats(color_format, depth_format);
    if (!dimensions_valid(width, height)) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid image size %dx%d.",
                       (int)width, (int)height);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

IceTSizeType
icetImageBufferSizeType(IceTEnum color_format,
                        IceTEnum depth_format,
                        IceTSizeType width,
                        IceTSizeType height)
{
    IceTInt64 bytes;
    if (!icetImageSizeArgsValid(&color_format, &depth_format,
                                width, height)) {
        return 0;
    }
    bytes = image_bytes64(color_format, depth_format,
                          (IceTInt64)width*height);
    if (bytes > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "An image of %dx%d does not fit in IceTSizeType.",
                       (int)width, (int)height);
        return 0;
    }
    return (IceTSizeType)bytes;
}

IceTSizeType
icetImageBufferSize(IceTSizeType width, IceTSizeType height)
{
    IceTEnum color_format, depth_format;
    icetImageStateFormats(&color_format, &depth_format);
    return icetImageBufferSizeType(color_format, depth_format, width, height);
}

/* Writes the header of a width x height image; NULL if the size is bad. */
static IceTInt *write_header(IceTVoid *buffer,
                             IceTInt magic,
                             IceTSizeType width,
                             IceTSizeType height)
{
    IceTEnum color_format, depth_format;
    IceTInt *header = (IceTInt *)buffer;
    IceTInt64 bytes;

    if (buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "Image buffer is NULL.");
        return NULL;
    }
    if (!dimensions_valid(width, height)) {
        icetRaiseError(ICET_INVALID_VALUE, "Invalid image size %dx%d.",
                       (int)width, (int)height);
        return NULL;
    }
    icetImageStateFormats(&color_format, &depth_format);
    bytes = image_bytes64(color_format, depth_format,
                          (IceTInt64)width*height);
    if (bytes > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "An image of %dx%d does not fit in IceTSizeType.",
                       (int)width, (int)height);
        return NULL;
    }
    header[ICET_IMAGE_MAGIC_NUM_INDEX] = magic;
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = width*height;
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] =
        magic == ICET_IMAGE_POINTERS_MAGIC_NUM ? -1 : (IceTInt)bytes;
    return header;
}

IceTImage
icetImageAssignBuffer(IceTVoid *buffer,
                      IceTSizeType width,
                      IceTSizeType height)
{
    IceTImage image;
    image.opaque_internals =
        write_header(buffer, ICET_IMAGE_MAGIC_NUM, width, height);
    return image;
}

IceTImage
icetGetStateBufferImage(IceTEnum pname,
                        IceTSizeType width,
                        IceTSizeType height)
{
    IceTSizeType bytes = icetImageBufferSize(width, height);
    if (bytes <= 0) return icetImageNull();
    return icetImageAssignBuffer(icetGetStateBuffer(pname, bytes),
                                 width, height);
}

IceTSizeType
icetImagePointerBufferSize(void)
{
    return ICET_IMAGE_POINTER_DEPTH_OFFSET
        + (IceTSizeType)sizeof(const IceTVoid *);
}

IceTImage
icetImagePointerAssignBuffer(IceTVoid *buffer,
                             IceTSizeType width,
                             IceTSizeType height,
                             const IceTVoid *color_buf,
                             const IceTVoid *depth_buf)
{
    IceTInt *header =
        write_header(buffer, ICET_IMAGE_POINTERS_MAGIC_NUM, width, height);
    IceTImage image;
    IceTEnum color_format, depth_format;

    image.opaque_internals = NULL;
    if (header == NULL) return image;
    color_format = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    depth_format = (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    if (color_format != ICET_IMAGE_COLOR_NONE && color_buf == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "A colour buffer is needed for colour format 0x%X.",
                       (unsigned)color_format);
        return image;
    }
    if (depth_format != ICET_IMAGE_DEPTH_NONE && depth_buf == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "A depth buffer is needed for depth format 0x%X.",
                       (unsigned)depth_format);
        return image;
    }
    if (color_format == ICET_IMAGE_COLOR_NONE) color_buf = NULL;
    if (depth_format == ICET_IMAGE_DEPTH_NONE) depth_buf = NULL;
    memcpy((IceTByte *)buffer + ICET_IMAGE_POINTER_COLOR_OFFSET,
           &color_buf, sizeof(color_buf));
    memcpy((IceTByte *)buffer + ICET_IMAGE_POINTER_DEPTH_OFFSET,
           &depth_buf, sizeof(depth_buf));
    image.opaque_internals = buffer;
    return image;
}

IceTImage
icetGetStatePointerImage(IceTEnum pname,
                         IceTSizeType width,
                         IceTSizeType height,
                         const IceTVoid *color_buffer,
                         const IceTVoid *depth_buffer)
{
    IceTVoid *buffer = icetGetStateBuffer(pname, icetImagePointerBufferSize());
    return icetImagePointerAssignBuffer(buffer, width, height,
                                        color_buffer, depth_buffer);
}

/* ---- Header changes ------------------------------------------------------ */

void
icetImageSetDimensions(IceTImage image,
                       IceTSizeType width,
                       IceTSizeType height)
{
    IceTInt *header = icetImageHeader(image);
    IceTInt64 bytes;

    if (header == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Cannot set the dimensions of a null image.");
        return;
    }
    if (!writable(image)) return;
    if (!dimensions_valid(width, height)
        || width*height > header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Image size %dx%d is negative or exceeds the %d pixels"
                       " the buffer was made for.", (int)width, (int)height,
                       (int)header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]);
        return;
    }
    bytes = image_bytes64(
        (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX],
        (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX],
        (IceTInt64)width*height);
    if (bytes > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "Image of %dx%d is too large.",
                       (int)width, (int)height);
        return;
    }
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] = (IceTInt)bytes;
}

/* Recomputes field 6 after a format change (pointer images keep -1). */
static void update_byte_size(IceTImage image)
{
    IceTInt *header = icetImageHeader(image);
    if (icetImageIsPointerImage(image)) return;
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] = (IceTInt)image_bytes64(
        (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX],
        (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX],
        (IceTInt64)icetImageGetNumPixels(image));
}

void
icetImageAdjustForOutput(IceTImage image)
{
    IceTInt *header = icetImageHeader(image);
    if (header == NULL) return;
    /* Images handed to the user are never layered. */
    header[ICET_IMAGE_MAGIC_NUM_INDEX] &= ~ICET_IMAGE_FLAG_LAYERED;
    if (icetIsEnabled(ICET_COMPOSITE_ONE_BUFFER)
        && header[ICET_IMAGE_COLOR_FORMAT_INDEX]
               != (IceTInt)ICET_IMAGE_COLOR_NONE) {
        /* The colour array stays where it is; depth is simply forgotten. */
        header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)ICET_IMAGE_DEPTH_NONE;
        update_byte_size(image);
    }
}

/* Undoes icetImageAdjustForOutput: the image gets the context's depth
 * format back.  The buffer must have been made for the current formats
 * (as every state buffer image is); a different colour format means it was
 * not, and is refused. */
void
icetImageAdjustForInput(IceTImage image)
{
    IceTInt *header = icetImageHeader(image);
    IceTEnum color_format, depth_format;
    if (header == NULL) return;
    icetImageStateFormats(&color_format, &depth_format);
    if ((IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX] != color_format) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "Image colour format 0x%X is not the context's 0x%X.",
                       (unsigned)header[ICET_IMAGE_COLOR_FORMAT_INDEX],
                       (unsigned)color_format);
        return;
    }
    if (image_bytes64(color_format, depth_format,
                      (IceTInt64)icetImageGetNumPixels(image))
        > SIZE_TYPE_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "Image is too large.");
        return;
    }
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    update_byte_size(image);
}

/* ---- Retrieval and transfer ---------------------------------------------- */

/* Checks a header that came from elsewhere; buffer_bytes < 0 = unknown. */
static IceTBoolean header_valid(const IceTInt *header,
                                IceTBoolean allow_pointers,
                                IceTInt64 buffer_bytes)
{
    IceTInt magic = header[ICET_IMAGE_MAGIC_NUM_INDEX];
    IceTEnum color_format = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    IceTEnum depth_format = (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    IceTSizeType width = header[ICET_IMAGE_WIDTH_INDEX];
    IceTSizeType height = header[ICET_IMAGE_HEIGHT_INDEX];
    IceTInt64 bytes;

    if (allow_pointers && magic == ICET_LAYERED_IMAGE_POINTERS_MAGIC_NUM) {
        return icetColorFormatValid(color_format)
            && icetLayeredDepthFormatValid(depth_format)
            && dimensions_valid(width, height)
            && header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] == -1
            && (buffer_bytes < 0
                || buffer_bytes >= icetLayeredImagePointerBufferSize());
    }
    if (magic != ICET_IMAGE_MAGIC_NUM
        && !(allow_pointers && magic == ICET_IMAGE_POINTERS_MAGIC_NUM)) {
        return ICET_FALSE;
    }
    if (!icetColorFormatValid(color_format)
        || !icetDepthFormatValid(depth_format)
        || !dimensions_valid(width, height)
        || width*height > header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX]) {
        return ICET_FALSE;
    }
    if (magic == ICET_IMAGE_POINTERS_MAGIC_NUM) {
        return header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] == -1
            && (buffer_bytes < 0
                || buffer_bytes >= icetImagePointerBufferSize());
    }
    bytes = image_bytes64(color_format, depth_format,
                          (IceTInt64)width*height);
    return bytes == header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX]
        && (buffer_bytes < 0 || bytes <= buffer_bytes);
}

IceTImage
icetRetrieveStateImage(IceTEnum pname)
{
    IceTImage image = icetImageNull();
    IceTSizeType bytes;

    if (icetStateGetType(pname) != ICET_VOID) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "State variable 0x%X holds no image buffer.",
                       (unsigned)pname);
        return image;
    }
    bytes = icetStateGetNumEntries(pname);
    image.opaque_internals = (IceTVoid *)icetUnsafeStateGetBuffer(pname);
    if (image.opaque_internals == NULL || bytes < ICET_IMAGE_HEADER_BYTES
        || !header_valid(icetImageHeaderConst(image), ICET_TRUE, bytes)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "State variable 0x%X holds no valid image.",
                       (unsigned)pname);
        return icetImageNull();
    }
    return image;
}

void
icetImagePackageForSend(IceTImage image,
                        IceTVoid **buffer,
                        IceTSizeType *size)
{
    if (buffer == NULL || size == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL output of a package call.");
        return;
    }
    *buffer = NULL;
    *size = 0;
    if (icetImageIsNull(image)) {
        icetRaiseError(ICET_INVALID_VALUE, "Cannot package a null image.");
        return;
    }
    if (icetImageIsPointerImage(image)) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "Images of pointers cannot be sent.");
        return;
    }
    *buffer = image.opaque_internals;
    *size = icetImageHeaderConst(image)[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
}

/* The receiver's buffer holds exactly the image, so the pixel capacity
 * (field 5) becomes the received pixel count; the sender's means nothing
 * here.  The buffer is only written once it is known to be valid. */
IceTImage
icetImageUnpackageFromReceive(IceTVoid *buffer)
{
    IceTImage image;
    IceTInt header[ICET_IMAGE_DATA_START_INDEX];

    image.opaque_internals = NULL;
    if (buffer == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "Received image buffer is NULL.");
        return image;
    }
    memcpy(header, buffer, sizeof(header));
    if (dimensions_valid(header[ICET_IMAGE_WIDTH_INDEX],
                         header[ICET_IMAGE_HEIGHT_INDEX])) {
        header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] =
            header[ICET_IMAGE_WIDTH_INDEX]*header[ICET_IMAGE_HEIGHT_INDEX];
    }
    if (!header_valid(header, ICET_FALSE, -1)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Received buffer is not a valid image.");
        return image;
    }
    memcpy(buffer, header, sizeof(header));
    image.opaque_internals = buffer;
    return image;
}
