/* tile_exchange.h - moving tile images and their pieces between ranks for
 * the DIRECT and SPLIT strategies (private to src/strategies).
 *
 * Deadlock freedom: every rank first posts all the sends of a phase as
 * non-blocking sends, and only then blocks in receives; a receive waits
 * only for sends already posted (or posted by a rank that never blocks
 * on this one), so no cycle of waiting ranks can form.
 *
 * An image travels as one ICET_BYTE message of its packaged bytes.  The
 * receiver knows the image's dimensions, so it receives into a buffer of
 * the bound for that size and checks the header before trusting it.
 */

#ifndef ICET_STRATEGY_TILE_EXCHANGE_H
#define ICET_STRATEGY_TILE_EXCHANGE_H

#include <IceT.h>
#include <IceTDevImage.h>

/* Message tags of the two strategies. */
#define ICET_DIRECT_TAG         0x2600
#define ICET_SPLIT_PIECE_TAG    0x2640
#define ICET_SPLIT_COLLECT_TAG  0x2680

/* Packages image and posts a non-blocking send of it; the image's buffer
 * must stay untouched until the request is waited on.  A null image
 * raises an error and posts nothing (the request stays null). */
IceTCommRequest icetTileSendImage(IceTSparseImage image, int dest, int tag);

/* As icetTileSendImage, but a null image (one that could not be made) goes
 * as a placeholder message, so the receiver still gets its message (and
 * rejects it) instead of waiting. */
IceTCommRequest icetTileSendOrPlaceholder(IceTSparseImage image, int dest,
                                          int tag);

/* Receives an image of width x height from src into state buffer pname.
 * A message that is not such an image raises an error and yields a
 * cleared image of that size, so the composite goes on. */
IceTSparseImage icetTileRecvImage(IceTEnum pname,
                                  IceTSizeType width,
                                  IceTSizeType height,
                                  int src,
                                  int tag);

/* A state buffer of count requests, all null; NULL after an error. */
IceTCommRequest *icetTileRequests(IceTEnum pname, IceTInt count);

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
