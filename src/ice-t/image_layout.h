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
#define ICET_IMAGE_MAX_NUM_PIXELS_INDEX     5
#define ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX 6
#define ICET_IMAGE_DATA_START_INDEX         7

#define ICET_IMAGE_HEADER_BYTES \
    ((IceTSizeType)(ICET_IMAGE_DATA_START_INDEX*sizeof(IceTInt)))

/* The counts at the head of every run of a sparse image. */
typedef IceTUnsignedInt32 IceTRunLengthType;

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
      case ICET_IMAGE_COLOR_RGBA_UBYTE: return 4;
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

#endif /* ICET_IMAGE_LAYOUT_H */
