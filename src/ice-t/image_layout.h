/* image_layout.h - the byte layout of image buffers, private to the core.
 *
 * Every image buffer (IceTImage, IceTSparseImage) starts with
 * ICET_IMAGE_DATA_START_INDEX (7) IceTInt header fields:
 *
 *   index 0  magic number (below)
 *   index 1  colour format       index 2  depth format
 *   index 3  width               index 4  height
 *   index 5  pixel count the buffer was created for (an upper bound that
 *            icetImageSetDimensions may not exceed)
 *   index 6  bytes actually used, header included (-1 for pointer images)
 *
 * Layered formats set bit 0 of the magic number (ICET_IMAGE_FLAG_LAYERED);
 * their layout is documented where the layered formats are implemented.
 * The header travels over the wire with sparse images, so every one of its
 * bytes is always written.
 */

#ifndef ICET_IMAGE_LAYOUT_H
#define ICET_IMAGE_LAYOUT_H

#include <IceT.h>
#include <IceTDevImage.h>

#define ICET_IMAGE_MAGIC_NUM                0x004D5000
#define ICET_IMAGE_POINTERS_MAGIC_NUM       0x004D5100
#define ICET_SPARSE_IMAGE_MAGIC_NUM         0x004D6000
#define ICET_IMAGE_FLAG_LAYERED             0x00000001

#define ICET_IMAGE_MAGIC_NUM_INDEX          0
#define ICET_IMAGE_COLOR_FORMAT_INDEX       1
#define ICET_IMAGE_DEPTH_FORMAT_INDEX       2
#define ICET_IMAGE_WIDTH_INDEX              3
#define ICET_IMAGE_HEIGHT_INDEX             4
#define ICET_IMAGE_MAX_NUM_PIXELS_INDEX     (5)
#define ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX (6)
#define ICET_IMAGE_DATA_START_INDEX         7

#define ICET_IMAGE_HEADER_BYTES \
    ((IceTSizeType)(ICET_IMAGE_DATA_START_INDEX*sizeof(IceTInt)))

/* The counts at the head of every run of a sparse image. */
typedef IceTUnsignedInt32  IceTRunLengthType; /* always 4 bytes */

/* Header access.  The header is IceTInt-aligned in every buffer IceT makes. */
static inline IceTInt *icetImageHeader(IceTImage image)
{
    return (IceTInt *)image.opaque_internals;
}
static inline const IceTInt *icetImageHeaderConst(const IceTImage image)
{
    return (const IceTInt *)image.opaque_internals;
}
static inline IceTInt *icetSparseImageHeader(IceTSparseImage image)
{
    return (IceTInt *)image.opaque_internals;
}
static inline const IceTInt *icetSparseImageHeaderConst(
                                                const IceTSparseImage image)
{
    return (const IceTInt *)image.opaque_internals;
}

/* Bytes of one colour / depth value of a format; 0 for NONE and for
 * unknown formats. */
static inline IceTSizeType icetColorFormatBytes(IceTEnum format)
{
    switch (format) {
      case ICET_IMAGE_COLOR_RGBA_UBYTE: return 4;  /* bytes R, G, B, A */
      case ICET_IMAGE_COLOR_RGBA_FLOAT: return 16;
      case ICET_IMAGE_COLOR_RGB_FLOAT:  return 12;
      default:                          return 0;
    }
}
static inline IceTSizeType icetDepthFormatBytes(IceTEnum format)
{
    return format == ICET_IMAGE_DEPTH_FLOAT ? 4 : 0;
}
static inline IceTBoolean icetColorFormatValid(IceTEnum format)
{
    return format == ICET_IMAGE_COLOR_RGBA_UBYTE
        || format == ICET_IMAGE_COLOR_RGBA_FLOAT
        || format == ICET_IMAGE_COLOR_RGB_FLOAT
        || format == ICET_IMAGE_COLOR_NONE;
}
static inline IceTBoolean icetDepthFormatValid(IceTEnum format)
{
    return format == ICET_IMAGE_DEPTH_FLOAT || format == ICET_IMAGE_DEPTH_NONE;
}

/* ---- Added by the image-handling work (image.c, sparse_image.c) -------- */

#include <string.h>

/* Pointer images (magic ICET_IMAGE_POINTERS_MAGIC_NUM) live in one process
 * only, so their layout is ours: the 28-byte header (field 6 = -1), then
 * the colour pointer at byte 28 and the depth pointer right after it, each
 * stored with memcpy so no alignment is assumed (28 is not pointer-aligned
 * on LP64).  Size 28 + 2*sizeof(void *), 44 on LP64, as upstream.  A
 * pointer whose format is NONE is stored as NULL. */
#define ICET_IMAGE_POINTER_COLOR_OFFSET ICET_IMAGE_HEADER_BYTES
#define ICET_IMAGE_POINTER_DEPTH_OFFSET \
    (ICET_IMAGE_HEADER_BYTES + (IceTSizeType)sizeof(const IceTVoid *))

/* Layered pointer images keep their pointers elsewhere (layered work); the
 * mask here only makes them read-only too. */
static inline IceTBoolean icetImageIsPointerImage(const IceTImage image)
{
    const IceTInt *h = icetImageHeaderConst(image);
    return h != NULL
        && (h[ICET_IMAGE_MAGIC_NUM_INDEX] & ~ICET_IMAGE_FLAG_LAYERED)
               == ICET_IMAGE_POINTERS_MAGIC_NUM;
}
static inline const IceTVoid *icetImagePointerAt(const IceTImage image,
                                                 IceTSizeType offset)
{
    const IceTVoid *p;
    memcpy(&p, (const IceTByte *)image.opaque_internals + offset, sizeof(p));
    return p;
}

/* Sparse images.  The header's formats say what a pixel record holds:
 * record = colour bytes of field 1 + depth bytes of field 2, always.  In
 * BLEND mode a sparse image is stamped with depth format NONE
 * (icetSparseImageAssignBuffer, icetGetStateBufferSparseImage) because its
 * records hold colour only, even when the full images carry depth; so
 * encoders and decoders take the record size from the sparse header and
 * never from ICET_COMPOSITE_MODE.  Runs start at byte 28 (IceTInt-aligned);
 * a cleared image is the single run (w*h, 0): 36 bytes. */
static inline IceTSizeType icetSparseImageRecordBytes(const IceTInt *header)
{
    return icetColorFormatBytes((IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX])
        + icetDepthFormatBytes((IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX]);
}
/* ICET_COLOR_FORMAT / ICET_DEPTH_FORMAT of the current context; a value
 * that is not a known format raises ICET_INVALID_ENUM and gives NONE. */
void icetImageStateFormats(IceTEnum *color_format, IceTEnum *depth_format);
/* The argument checks of icetImageBufferSizeType and
 * icetSparseImageBufferSizeType: unknown formats as above (replaced in
 * place); a negative size or a pixel count past IceTSizeType raises
 * ICET_INVALID_VALUE and gives ICET_FALSE. */
IceTBoolean icetImageSizeArgsValid(IceTEnum *color_format,
                                   IceTEnum *depth_format,
                                   IceTSizeType width,
                                   IceTSizeType height);

#define ICET_SPARSE_RUN_HEADER_BYTES \
    ((IceTSizeType)(2*sizeof(IceTRunLengthType)))
#define ICET_SPARSE_IMAGE_CLEARED_BYTES \
    (ICET_IMAGE_HEADER_BYTES + ICET_SPARSE_RUN_HEADER_BYTES)

/* The exact bound of icetSparseImageBufferSize for a record size, in 64
 * bits so callers can check it against IceTSizeType. */
static inline IceTInt64 icetSparseImageBound64(IceTInt64 num_pixels,
                                               IceTInt64 record_bytes)
{
    IceTInt64 bound = (IceTInt64)ICET_SPARSE_IMAGE_CLEARED_BYTES
                    + num_pixels*record_bytes;
    if (record_bytes < 8) {
        bound += (8 - record_bytes)*((num_pixels + 1)/2);
    }
    return bound;
}

#endif /* ICET_IMAGE_LAYOUT_H */
