/* tile_exchange.h - moving tile images and their pieces between ranks for
 * the multi-tile strategies (private to src/strategies).
 *
 * Deadlock freedom: every rank first posts all the sends of a phase as
 * non-blocking sends, and only then blocks in receives; a receive waits
 * only for sends already posted (or posted by a rank that never blocks
 * on this one), so no cycle of waiting ranks can form.
 *
 * A classic image travels as one ICET_BYTE message of its packaged
 * bytes: the receiver knows its dimensions, so it receives into a buffer
 * of the bound for that size and checks the header before trusting it.
 * A layered image travels as a sized message (non-blocking pieces).
 */

#ifndef ICET_STRATEGY_TILE_EXCHANGE_H
#define ICET_STRATEGY_TILE_EXCHANGE_H

#include <IceT.h>
#include <IceTDevImage.h>

#include "tile_store.h"

/* Message tags of the two strategies. */
#define ICET_DIRECT_TAG         0x2600
#define ICET_SPLIT_PIECE_TAG    0x2640
#define ICET_SPLIT_COLLECT_TAG  0x2680

/* ---- Messages ---------------------------------------------------------- */

/* Whether this frame composites layered images (frame_layered.c): then
 * every image of the frame is layered, and images travel as sized
 * messages (IceTDevCommunication.h) since no receiver can bound them. */
IceTBoolean icetTileFrameLayered(void);

/* What the multi-tile strategies read of the frame before they start. */
typedef struct {
    IceTInt num_tiles, num_proc, rank;
    IceTInt displayed;             /* tile this rank shows, or -1 */
    IceTBoolean correct;           /* ICET_NEED_BACKGROUND_CORRECTION */
    const IceTInt *viewports;      /* x, y, w, h per tile */
    const IceTInt *display_nodes;
    const IceTBoolean *masks;      /* contained tiles, row per rank */
    IceTBoolean layered;           /* icetTileFrameLayered() */
} IceTTileFrame;

/* Fills f and clears ICET_VALID_PIXELS_*; ICET_FALSE if the tile masks
 * could not be had (the error is raised). */
IceTBoolean icetTileFrameBegin(IceTTileFrame *f);

/* A cleared image of width x height of the frame's kind. */
IceTSparseImage icetTileClearedImage(IceTSizeType width, IceTSizeType height,
                                     IceTBoolean layered);

/* The non-blocking sends of a phase, waited on together. */
typedef struct {
    IceTCommRequest *requests;
    IceTInt *headers;         /* size headers of sized messages */
    IceTInt num_requests, max_requests;
    IceTInt num_headers, max_headers;
} IceTTileSends;

/* Requests a send of image takes (a null image goes as a placeholder). */
IceTInt icetTileSendCount(IceTSparseImage image, IceTBoolean layered);
/* Room for num_messages sends of max_requests requests in all, in state
 * buffer pname; ICET_FALSE after an error (then no send is posted). */
IceTBoolean icetTileSendsInit(IceTTileSends *sends, IceTEnum pname,
                              IceTInt num_messages, IceTInt max_requests);
/* Packages image and posts its send; the image's buffer must stay
 * untouched until the sends are waited on.  A null image (one that could
 * not be made) goes as a placeholder, so the receiver still gets its
 * message (and rejects it) instead of waiting.  Classic images go as one
 * ICET_BYTE message, layered ones (layered set) as a sized message. */
void icetTileSendImage(IceTTileSends *sends, IceTSparseImage image,
                       IceTBoolean layered, int dest, int tag);
void icetTileSendsWait(IceTTileSends *sends);

/* Receives an image of width x height from src into state buffer pname:
 * classic ones into a buffer of the bound for that size, layered ones
 * sized by probing.  A message that is not such an image raises an error
 * and yields a cleared image of that size, so the composite goes on. */
IceTSparseImage icetTileRecvImage(IceTEnum pname,
                                  IceTSizeType width,
                                  IceTSizeType height,
                                  IceTBoolean layered,
                                  int src,
                                  int tag);

/* Front-to-back order of the ranks: the composite order when ordered
 * compositing is on and the strategy supports it, else rank order
 * (pname holds the latter). */
const IceTInt *icetTileComposeOrder(IceTEnum pname, IceTInt num_proc);

/* Pixels of a tile: w*h, or -1 after raising an error if it overflows. */
IceTSizeType icetTileNumPixels(IceTSizeType width, IceTSizeType height);

/* Piece k of n equal pieces of num_pixels pixels, as icetSparseImageSplit
 * cuts them with eventual parts = n: sizes differ by at most one, the
 * larger first. */
IceTSizeType icetTilePieceSize(IceTSizeType num_pixels, IceTInt n,
                               IceTInt k);
IceTSizeType icetTilePieceOffset(IceTSizeType num_pixels, IceTInt n,
                                 IceTInt k);

/* Decompresses image into result at offset, correcting the background
 * when this frame needs it (ICET_NEED_BACKGROUND_CORRECTION). */
void icetTileDecompress(IceTSparseImage image, IceTSizeType offset,
                        IceTImage result, IceTBoolean correct);

/* ICET_VALID_PIXELS_TILE, _OFFSET and _NUM. */
void icetTileSetValidPixels(IceTInt tile, IceTSizeType offset,
                            IceTSizeType num);

#endif /* ICET_STRATEGY_TILE_EXCHANGE_H */
