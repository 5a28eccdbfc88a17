/* tile_exchange.c - sends, receives and bookkeeping shared by the DIRECT
 * and SPLIT strategies (see tile_exchange.h).
 */

#include "tile_exchange.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include "../ice-t/image_layout.h"

#include <stddef.h>
#include <string.h>

IceTCommRequest icetTileSendImage(IceTSparseImage image, int dest, int tag)
{
    IceTVoid *buffer = NULL;
    IceTSizeType size = 0;
    icetSparseImagePackageForSend(image, &buffer, &size);
    if (buffer == NULL || size <= 0) return ICET_COMM_REQUEST_NULL;
    return icetCommIsend(buffer, size, ICET_BYTE, dest, tag);
}

/* Too short to be an image, so the receiver rejects it. */
static const IceTInt no_image[8] = { 0 };

IceTCommRequest icetTileSendOrPlaceholder(IceTSparseImage image, int dest,
                                          int tag)
{
    if (icetSparseImageIsNull(image)) {
        return icetCommIsend(no_image, (IceTSizeType)sizeof(no_image),
                             ICET_BYTE, dest, tag);
    }
    return icetTileSendImage(image, dest, tag);
}

/* The header must describe an image of the expected size in the current
 * formats that fits the bytes we could receive, before anyone reads runs
 * from it. */
static IceTBoolean header_fits(const IceTVoid *buffer,
                               IceTSizeType width,
                               IceTSizeType height,
                               IceTSizeType max_bytes)
{
    IceTInt header[ICET_IMAGE_DATA_START_INDEX];
    IceTEnum color_format = ICET_IMAGE_COLOR_NONE;
    IceTEnum depth_format = ICET_IMAGE_DEPTH_NONE;

    memcpy(header, buffer, sizeof(header));
    icetGetEnumv(ICET_COLOR_FORMAT, &color_format); /* of this frame */
    icetGetEnumv(ICET_DEPTH_FORMAT, &depth_format);  /* of this frame */
    return header[ICET_IMAGE_MAGIC_NUM_INDEX] == ICET_SPARSE_IMAGE_MAGIC_NUM
        && (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX] == color_format
        && (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX] == depth_format
        && header[ICET_IMAGE_WIDTH_INDEX] == width
        && header[ICET_IMAGE_HEIGHT_INDEX] == height
        && header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX]
               >= ICET_IMAGE_HEADER_BYTES
        && header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] <= max_bytes;
}

IceTSparseImage icetTileRecvImage(IceTEnum pname,
                                  IceTSizeType width,
                                  IceTSizeType height,
                                  int src,
                                  int tag)
{
    IceTSizeType max_bytes = icetSparseImageBufferSize(width, height);
    IceTVoid *buffer;
    IceTSparseImage image = icetSparseImageNull();

    if (max_bytes < ICET_IMAGE_HEADER_BYTES) {
        return icetGetStateBufferSparseImage(pname, width, height);
    }
    buffer = icetGetStateBuffer(pname, max_bytes);
    if (buffer == NULL) return icetSparseImageNull();
    /* A short or failed receive must not leave an old image behind. */
    memset(buffer, 0, (size_t)ICET_IMAGE_HEADER_BYTES);
    icetCommRecv(buffer, max_bytes, ICET_BYTE, src, tag);
    if (header_fits(buffer, width, height, max_bytes)) {
        image = icetSparseImageUnpackageFromReceive(buffer);
    }
    if (icetSparseImageIsNull(image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Rank %d did not send a %dx%d image in this frame's"
                       " formats (do all ranks define the same tiles?).",
                       src, (int)width, (int)height);
        return icetGetStateBufferSparseImage(pname, width, height);
    }
    return image;
}

IceTCommRequest *icetTileRequests(IceTEnum pname, IceTInt count)
{
    IceTCommRequest *requests;
    IceTInt i;
    if (count < 1) count = 1;
    if ((IceTInt64)count*(IceTInt64)sizeof(IceTCommRequest) > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%d messages are too many.",
                       (int)count);
        return NULL;
    }
    requests = icetGetStateBuffer(pname,
                   (IceTSizeType)(sizeof(IceTCommRequest)*(size_t)count));
    if (requests == NULL) return NULL;
    for (i = 0; i < count; i++) requests[i] = ICET_COMM_REQUEST_NULL;
    return requests;
}

const IceTInt *icetTileComposeOrder(IceTEnum pname, IceTInt num_proc)
{
    IceTBoolean supports_ordering = ICET_FALSE;
    IceTInt *order;
    IceTInt i;

    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &supports_ordering);
    if (icetIsEnabled(ICET_ORDERED_COMPOSITE) && supports_ordering
        && icetStateGetNumEntries(ICET_COMPOSITE_ORDER) == num_proc) {
        return icetUnsafeStateGetInteger(ICET_COMPOSITE_ORDER);
    }
    order = icetGetStateBuffer(pname,
                        (IceTSizeType)(sizeof(IceTInt)*(size_t)num_proc));
    if (order == NULL) return NULL;
    for (i = 0; i < num_proc; i++) order[i] = i;
    return order;
}

IceTSizeType icetTileNumPixels(IceTSizeType width, IceTSizeType height)
{
    IceTInt64 pixels = (IceTInt64)width*height;
    if (width < 0 || height < 0 || pixels > 0x7FFFFFFF) {
        icetRaiseError(ICET_INVALID_VALUE, "A %dx%d tile is too large.",
                       (int)width, (int)height);
        return -1;
    }
    return (IceTSizeType)pixels;
}

IceTSizeType icetTilePieceSize(IceTSizeType num_pixels, IceTInt n,
                               IceTInt k)
{
    if (n < 1) return 0;
    return num_pixels/n + (k < num_pixels%n ? 1 : 0);
}

IceTSizeType icetTilePieceOffset(IceTSizeType num_pixels, IceTInt n,
                                 IceTInt k)
{
    IceTSizeType remainder;
    if (n < 1) return 0;
    remainder = num_pixels%n;
    return k*(num_pixels/n) + (k < remainder ? k : remainder);
}

void icetTileDecompress(IceTSparseImage image, IceTSizeType offset,
                        IceTImage result, IceTBoolean correct)
{
    if (correct) {
        icetDecompressSubImageCorrectBackground(image, offset, result);
    } else {
        icetDecompressSubImage(image, offset, result);
    }
}

void icetTileSetValidPixels(IceTInt tile, IceTSizeType offset,
                            IceTSizeType num)
{
    /* The three travel together: which tile, and which of its pixels. */
    const IceTEnum names[3] = {
        ICET_VALID_PIXELS_TILE, ICET_VALID_PIXELS_OFFSET, ICET_VALID_PIXELS_NUM
    };
    const IceTInt values[3] = { tile, offset, num };
    int i;
    for (i = 0; i < 3; i++) icetStateSetInteger(names[i], values[i]);
}
