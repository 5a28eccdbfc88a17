/* tile_exchange.c - sends, receives and bookkeeping shared by the
 * multi-tile strategies (see tile_exchange.h).
 */

#include "tile_exchange.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include "common.h"
#include "tile_masks.h"
#include "../ice-t/frame_private.h"
#include "../ice-t/image_layout.h"
#include "../ice-t/layered_private.h"

#include <stddef.h>
#include <string.h>

/* ---- Messages ----------------------------------------------------------- */

IceTBoolean icetTileFrameLayered(void)
{
    return icetTileSparseLayers() >= 0 ? ICET_TRUE : ICET_FALSE;
}

IceTBoolean icetTileFrameBegin(IceTTileFrame *f)
{
    f->masks = icetStrategyAllTileMasks();
    if (f->masks == NULL) return ICET_FALSE;
    f->displayed = -1;
    f->correct = ICET_FALSE;
    icetGetIntegerv(ICET_NUM_TILES, &f->num_tiles);
    icetGetIntegerv(ICET_NUM_PROCESSES, &f->num_proc);
    icetGetIntegerv(ICET_RANK, &f->rank);
    icetGetIntegerv(ICET_TILE_DISPLAYED, &f->displayed);
    icetGetBooleanv(ICET_NEED_BACKGROUND_CORRECTION, &f->correct);
    f->viewports = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    f->display_nodes = icetUnsafeStateGetInteger(ICET_DISPLAY_NODES);
    f->layered = icetTileFrameLayered();
    icetTileSetValidPixels(-1, 0, 0);
    return ICET_TRUE;
}

IceTSparseImage icetTileClearedImage(IceTSizeType width, IceTSizeType height,
                                     IceTBoolean layered)
{
    if (layered) {
        return icetGetStateBufferSparseLayeredImage(ICET_SI_EMPTY_BUF, width,
                                                    height, 0);
    }
    return icetStrategyClearedImage(width, height);
}

/* Too short to be an image, so the receiver rejects it. */
static const IceTInt no_image[8] = { 0 };

/* The bytes a send of image carries: its package, or the placeholder. */
static void payload(IceTSparseImage image, const IceTVoid **bytes,
                    IceTSizeType *size)
{
    IceTVoid *package = NULL;
    *bytes = no_image;
    *size = (IceTSizeType)sizeof(no_image);
    if (icetSparseImageIsNull(image)) return;
    icetSparseImagePackageForSend(image, &package, size);
    if (package == NULL || *size <= 0) {
        *size = (IceTSizeType)sizeof(no_image);
        return;
    }
    *bytes = package;
}

IceTInt icetTileSendCount(IceTSparseImage image, IceTBoolean layered)
{
    const IceTVoid *bytes;
    IceTSizeType size;
    if (!layered) return 1;
    payload(image, &bytes, &size);
    return icetCommIsendSizedCount(size);
}

IceTBoolean icetTileSendsInit(IceTTileSends *sends, IceTEnum pname,
                              IceTInt num_messages, IceTInt max_requests)
{
    IceTInt64 bytes;
    IceTInt i;
    IceTByte *buffer;

    sends->requests = NULL;
    sends->headers = NULL;
    sends->num_requests = sends->max_requests = 0;
    sends->num_headers = sends->max_headers = 0;
    if (num_messages < 1) num_messages = 1;
    if (max_requests < 1) max_requests = 1;
    bytes = (IceTInt64)max_requests*(IceTInt64)sizeof(IceTCommRequest)
          + (IceTInt64)num_messages*(IceTInt64)sizeof(IceTInt);
    if (max_requests < 0 || bytes > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%d messages are too many.",
                       (int)num_messages);
        return ICET_FALSE;
    }
    buffer = icetGetStateBuffer(pname, (IceTSizeType)bytes);
    if (buffer == NULL) return ICET_FALSE;
    sends->requests = (IceTCommRequest *)(void *)buffer;
    sends->headers = (IceTInt *)(void *)(sends->requests + max_requests);
    for (i = 0; i < max_requests; i++) {
        sends->requests[i] = ICET_COMM_REQUEST_NULL;
    }
    sends->max_requests = max_requests;
    sends->max_headers = num_messages;
    return ICET_TRUE;
}

void icetTileSendImage(IceTTileSends *sends, IceTSparseImage image,
                       IceTBoolean layered, int dest, int tag)
{
    const IceTVoid *bytes;
    IceTSizeType size;
    IceTInt count;

    payload(image, &bytes, &size);
    count = layered ? icetCommIsendSizedCount(size) : 1;
    if (sends->requests == NULL
        || sends->num_requests + count > sends->max_requests
        || sends->num_headers >= sends->max_headers) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "No room to post a send to"
                       " rank %d.", dest);
        return;
    }
    if (!layered) {
        sends->requests[sends->num_requests++] =
            icetCommIsend(bytes, size, ICET_BYTE, dest, tag);
        return;
    }
    sends->num_requests += icetCommIsendSized(bytes, size, dest, tag,
                               &sends->headers[sends->num_headers++],
                               sends->requests + sends->num_requests);
}

void icetTileSendsWait(IceTTileSends *sends)
{
    if (sends->requests == NULL) return;
    icetCommWaitall(sends->num_requests, sends->requests);
    sends->num_requests = 0;
    sends->num_headers = 0;
}

/* The header must describe an image of the expected size and kind in the
 * current formats that fits the bytes we could receive, before anyone
 * reads runs from it. */
static IceTBoolean header_fits(const IceTVoid *buffer,
                               IceTSizeType width,
                               IceTSizeType height,
                               IceTInt magic,
                               IceTSizeType max_bytes)
{
    IceTInt header[ICET_IMAGE_DATA_START_INDEX];
    IceTEnum color_format = ICET_IMAGE_COLOR_NONE;
    IceTEnum depth_format = ICET_IMAGE_DEPTH_NONE;

    memcpy(header, buffer, sizeof(header));
    icetGetEnumv(ICET_COLOR_FORMAT, &color_format); /* of this frame */
    icetGetEnumv(ICET_DEPTH_FORMAT, &depth_format);  /* of this frame */
    if (magic == ICET_SPARSE_IMAGE_MAGIC_NUM) {
        /* Classic images of a frame of intervals keep the front depth. */
        if (depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL) {
            depth_format = ICET_IMAGE_DEPTH_FLOAT;
        }
    } else {
        depth_format = icetLayeredSparseDepthFormat(depth_format);
    }
    return header[ICET_IMAGE_MAGIC_NUM_INDEX] == magic
        && (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX] == color_format
        && (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX] == depth_format
        && header[ICET_IMAGE_WIDTH_INDEX] == width
        && header[ICET_IMAGE_HEIGHT_INDEX] == height
        && header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX]
               >= ICET_IMAGE_HEADER_BYTES
        && header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] <= max_bytes;
}

/* The bytes of a classic image, bounded by its size; NULL if none. */
static IceTVoid *recv_classic(IceTEnum pname, IceTSizeType width,
                              IceTSizeType height, int src, int tag)
{
    IceTSizeType max_bytes = icetSparseImageBufferSize(width, height);
    IceTVoid *buffer = icetGetStateBuffer(pname, max_bytes);
    IceTCommRequest request;
    IceTSizeType num_bytes;
    if (buffer == NULL) return NULL;
    /* A short or failed receive must not leave an old image behind. */
    memset(buffer, 0, (size_t)ICET_IMAGE_HEADER_BYTES);
    request = icetCommIrecv(buffer, max_bytes, ICET_BYTE, src, tag);
    if (request == ICET_COMM_REQUEST_NULL) return NULL;
    num_bytes = icetCommWaitReceived(&request, max_bytes);
    if (num_bytes < ICET_IMAGE_HEADER_BYTES) return NULL;
    return header_fits(buffer, width, height, ICET_SPARSE_IMAGE_MAGIC_NUM,
                       num_bytes) ? buffer : NULL;
}

/* The bytes of a layered image, sized by probing; NULL if none. */
static IceTVoid *recv_layered(IceTEnum pname, IceTSizeType width,
                              IceTSizeType height, int src, int tag)
{
    IceTSizeType num_bytes = 0;
    IceTVoid *buffer = icetCommRecvSized(pname, src, tag, 0x7FFFFFFF,
                                         &num_bytes);
    if (buffer == NULL || num_bytes < ICET_IMAGE_HEADER_BYTES) return NULL;
    return header_fits(buffer, width, height,
                       (IceTInt)ICET_SPARSE_LAYERED_IMAGE_MAGIC_NUM,
                       num_bytes) ? buffer : NULL;
}

IceTSparseImage icetTileRecvImage(IceTEnum pname,
                                  IceTSizeType width,
                                  IceTSizeType height,
                                  IceTBoolean layered,
                                  int src,
                                  int tag)
{
    IceTVoid *buffer;
    IceTSparseImage image = icetSparseImageNull();

    if (!layered && icetSparseImageBufferSize(width, height)
                        < ICET_IMAGE_HEADER_BYTES) {
        return icetGetStateBufferSparseImage(pname, width, height);
    }
    buffer = layered ? recv_layered(pname, width, height, src, tag)
                     : recv_classic(pname, width, height, src, tag);
    if (buffer != NULL) {
        /* header_fits bounded the used bytes by what arrived; the walk
         * over the runs rejects corrupt ones before any consumer sees
         * them. */
        image = icetSparseImageUnpackageFromReceive(buffer);
    }
    if (icetSparseImageIsNull(image)
        || icetSparseImageIsLayered(image) != layered) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Rank %d did not send a %dx%d image in this frame's"
                       " formats (do all ranks define the same tiles?).",
                       src, (int)width, (int)height);
        if (layered) {
            return icetGetStateBufferSparseLayeredImage(pname, width, height,
                                                        0);
        }
        return icetGetStateBufferSparseImage(pname, width, height);
    }
    return image;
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
