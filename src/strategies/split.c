/* split.c - the SPLIT strategy: the pixels of each tile are cut into
 * pieces, one per rank of a group assigned to the tile; every contributor
 * sends each piece of its compressed tile image to the piece's owner,
 * owners composite what they receive (rank order: SPLIT does not order)
 * and send the result to the display rank, which assembles the tile.
 *
 * Groups: each tile that some rank draws into gets one rank, its display
 * rank, and the ranks that display no tile are shared out in proportion
 * to the tiles' contributor counts (never more pieces than pixels).  Every rank
 * computes the same plan from everyone's contained-tile masks, and owns
 * at most one piece.  Without ICET_COLLECT_IMAGES the owners keep their
 * pieces (ICET_VALID_PIXELS_* say which); a tile nobody draws into is
 * background on its display rank either way.  Layered images (doc/layered.md)
 * take the same path: pieces are kept in a store that grows, travel as
 * sized messages and are merged by the same chain.
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include "common.h"
#include "tile_exchange.h"
#include "../ice-t/image_layout.h"
#include "../ice-t/layered_private.h"

#include <stddef.h>
#include <string.h>

#define SPLIT_RESULT_BUF    ICET_STRATEGY_BUFFER_0
#define SPLIT_SEND_BUF      ICET_STRATEGY_BUFFER_1
#define SPLIT_REQUEST_BUF   ICET_STRATEGY_BUFFER_2
#define SPLIT_RECV_BUF_A    ICET_STRATEGY_BUFFER_3
#define SPLIT_RECV_BUF_B    ICET_STRATEGY_BUFFER_4
#define SPLIT_CHAIN_BUF_A   ICET_STRATEGY_BUFFER_5
#define SPLIT_CHAIN_BUF_B   ICET_STRATEGY_BUFFER_6
#define SPLIT_PLAN_BUF      ICET_STRATEGY_BUFFER_7
#define SPLIT_PARTS_BUF     ICET_STRATEGY_BUFFER_8
#define SPLIT_OFFSETS_BUF   ICET_STRATEGY_BUFFER_9
#define SPLIT_SCRATCH_BUF   ICET_STRATEGY_BUFFER_10
#define SPLIT_STORE_BUF_B   ICET_STRATEGY_BUFFER_11
#define SPLIT_INDEX_BUF     ICET_STRATEGY_BUFFER_12
#define SPLIT_COLLECT_BUF   ICET_STRATEGY_BUFFER_13
#define SPLIT_BLENDED_BUF   ICET_STRATEGY_BUFFER_14

typedef struct {
    IceTTileFrame t;               /* the frame's tiles and ranks */
    /* The plan: tile t has num_pieces[t] pieces, owned by
     * owners[first_piece[t] .. + num_pieces[t]). */
    IceTInt *num_pieces;
    IceTInt *first_piece;
    IceTInt *owners;
    IceTInt my_tile, my_piece;     /* the piece this rank owns, or -1 */
} split_frame;

static IceTSizeType tile_pixels(const split_frame *f, IceTInt tile)
{
    return icetTileNumPixels(f->t.viewports[4*tile + 2],
                             f->t.viewports[4*tile + 3]);
}

/* Dimensions of piece k of tile: the whole tile when it is not cut (as
 * compressed), else a row of pixels (as icetSparseImageSplit makes). */
static void piece_dims(const split_frame *f, IceTInt tile, IceTInt k,
                       IceTSizeType *width, IceTSizeType *height)
{
    IceTInt n = f->num_pieces[tile];
    if (n == 1) {
        *width = f->t.viewports[4*tile + 2];
        *height = f->t.viewports[4*tile + 3];
    } else {
        *width = icetTilePieceSize(tile_pixels(f, tile), n, k);
        *height = 1;
    }
}

/* Pieces per tile: one for every tile with contributors (its display
 * rank), the ranks that display nothing in proportion to the contributor
 * counts (largest remainder first). */
static void count_pieces(split_frame *f, const IceTInt *counts)
{
    IceTInt total = 0, spare, given = 0;
    IceTInt tile;

    for (tile = 0; tile < f->t.num_tiles; tile++) {
        if (counts[tile] > 0) total += counts[tile];
    }
    /* Display ranks are never spare, even of empty tiles: they have their
     * background to write (and a slice to show without collecting). */
    spare = f->t.num_proc - f->t.num_tiles;
    for (tile = 0; tile < f->t.num_tiles; tile++) {
        IceTInt extra = 0;
        if (counts[tile] > 0 && spare > 0) {
            extra = (IceTInt)(((IceTInt64)spare*counts[tile])/total);
        }
        f->num_pieces[tile] = counts[tile] > 0 ? 1 + extra : 0;
        given += extra;
    }
    /* What the rounding down left goes to the largest remainders, one
     * each (fewer than the tiles with contributors are left). */
    while (given < spare) {
        IceTInt best = -1;
        IceTInt64 best_rest = -1;
        for (tile = 0; tile < f->t.num_tiles; tile++) {
            IceTInt64 share = (IceTInt64)spare*counts[tile];
            if (counts[tile] <= 0
                || f->num_pieces[tile] > 1 + share/total) {
                continue;
            }
            if (share % total > best_rest) {
                best_rest = share % total;
                best = tile;
            }
        }
        if (best < 0) break;
        f->num_pieces[best]++;
        given++;
    }
    /* A piece holds at least one pixel. */
    for (tile = 0; tile < f->t.num_tiles; tile++) {
        IceTSizeType pixels = tile_pixels(f, tile);
        if (pixels < 1) pixels = 1;
        if (f->num_pieces[tile] > pixels) {
            f->num_pieces[tile] = (IceTInt)pixels;
        }
    }
}

/* Piece 0 of each tile goes to its display rank (no message for it);
 * the rest to the ranks that display nothing, in rank order. */
static IceTBoolean make_plan(split_frame *f)
{
    const IceTInt *counts = icetUnsafeStateGetInteger(ICET_TILE_CONTRIB_COUNTS);
    IceTInt *plan;
    IceTInt *taken;
    IceTInt tile, k, next = 0, num = 0;

    plan = icetGetStateBuffer(SPLIT_PLAN_BUF, (IceTSizeType)(sizeof(IceTInt)
                              *(size_t)(2*f->t.num_tiles + 2*f->t.num_proc)));
    if (plan == NULL || counts == NULL) return ICET_FALSE;
    f->num_pieces = plan;
    f->first_piece = plan + f->t.num_tiles;
    f->owners = plan + 2*f->t.num_tiles;
    taken = plan + 2*f->t.num_tiles + f->t.num_proc;
    memset(taken, 0, sizeof(IceTInt)*(size_t)f->t.num_proc);
    count_pieces(f, counts);

    for (tile = 0; tile < f->t.num_tiles; tile++) {
        f->first_piece[tile] = num;
        num += f->num_pieces[tile];
        taken[f->t.display_nodes[tile]] = 1;
    }
    f->my_tile = -1;
    f->my_piece = -1;
    for (tile = 0; tile < f->t.num_tiles; tile++) {
        for (k = 0; k < f->num_pieces[tile]; k++) {
            IceTInt owner = f->t.display_nodes[tile];
            if (k > 0) {
                while (next < f->t.num_proc && taken[next]) next++;
                if (next >= f->t.num_proc) {
                    icetRaiseError(ICET_SANITY_CHECK_FAIL,
                                   "More tile pieces than ranks.");
                    return ICET_FALSE;
                }
                owner = next;
                taken[next] = 1;
            }
            f->owners[f->first_piece[tile] + k] = owner;
            if (owner == f->t.rank) {
                f->my_tile = tile;
                f->my_piece = k;
            }
        }
    }
    return ICET_TRUE;
}

/* Bytes of the store of a classic frame (8-byte aligned bounds of the
 * pieces, so it never grows); 0 for a layered frame, whose store grows;
 * -1 on overflow. */
static IceTSizeType slab_size(const split_frame *f)
{
    const IceTBoolean *mine = f->t.masks + f->t.rank*f->t.num_tiles;
    IceTInt64 total = 0;
    IceTInt tile;
    if (f->t.layered) return 0;
    for (tile = 0; tile < f->t.num_tiles; tile++) {
        IceTInt n = f->num_pieces[tile];
        IceTSizeType width, height, bound;
        if (!mine[tile] || n < 1) continue;
        piece_dims(f, tile, 0, &width, &height);  /* piece 0 is largest */
        bound = icetSparseImageBufferSize(width, height);
        if (bound <= 0) return -1;
        total += ((bound + 7) & ~(IceTInt64)7)*n;
        if (total > 0x7FFFFFFF) return -1;
    }
    return (IceTSizeType)total;
}

/* Cuts image of tile into parts[0..n): classic parts straight into slots
 * of the store, layered ones into a scratch buffer (stored once checked). */
static void split_image(const split_frame *f, IceTInt tile,
                        IceTSparseImage image, IceTTileStore *store,
                        IceTSparseImage *parts, IceTSizeType *offsets)
{
    const IceTInt n = f->num_pieces[tile];
    const IceTInt first = f->first_piece[tile];
    IceTSizeType width, height, slot;
    IceTInt k;

    if (f->t.layered) {
        icetSparseImageSplitAlloc(image, 0, n, n, SPLIT_SCRATCH_BUF, parts,
                                  offsets);
        return;
    }
    piece_dims(f, tile, 0, &width, &height);
    slot = icetSparseImageBufferSize(width, height);
    /* All slots first: a reservation may move the others. */
    for (k = 0; k < n; k++) {
        if (icetTileStoreReserve(store, first + k, slot) == NULL) return;
    }
    for (k = 0; k < n; k++) {
        parts[k] = icetSparseImageAssignBuffer(
            icetTileStoreBytes(store, first + k), width, height);
    }
    icetSparseImageSplit(image, 0, n, n, parts, offsets);
}

/* Cuts image of tile into its pieces, stored as entries first_piece[tile]
 * + k; an entry left empty (after an error) is sent as a placeholder. */
static void cut_pieces(const split_frame *f, IceTInt tile,
                       IceTSparseImage image, IceTTileStore *store,
                       IceTSparseImage *parts)
{
    const IceTInt n = f->num_pieces[tile];
    const IceTInt first = f->first_piece[tile];
    const IceTSizeType pixels = tile_pixels(f, tile);
    IceTSizeType *offsets;
    IceTInt k;

    for (k = 0; k < n; k++) parts[k] = icetSparseImageNull();
    if (n == 1) {
        icetTileStorePut(store, first, image);
        return;
    }
    offsets = icetGetStateBuffer(SPLIT_OFFSETS_BUF,
                            (IceTSizeType)(sizeof(IceTSizeType)*(size_t)n));
    if (offsets == NULL) return;
    split_image(f, tile, image, store, parts, offsets);
    for (k = 0; k < n; k++) {
        /* Owners and the display rank compute the same offsets. */
        if (icetSparseImageIsNull(parts[k])
            || offsets[k] != icetTilePieceOffset(pixels, n, k)
            || icetSparseImageGetNumPixels(parts[k])
                   != icetTilePieceSize(pixels, n, k)) {
            icetRaiseError(ICET_SANITY_CHECK_FAIL,
                           "Piece %d of tile %d is not where expected.",
                           (int)k, (int)tile);
            icetTileStoreDrop(store, first + k);
        } else if (f->t.layered) {
            icetTileStorePut(store, first + k, parts[k]);
        }
    }
}

/* Cuts this rank's image of every contained tile into the store. */
static void store_pieces(const split_frame *f, IceTTileStore *store)
{
    const IceTBoolean *mine = f->t.masks + f->t.rank*f->t.num_tiles;
    IceTBoolean render_empty = icetIsEnabled(ICET_RENDER_EMPTY_IMAGES);
    IceTSizeType size = slab_size(f);
    IceTSparseImage *parts;
    IceTBoolean ok = ICET_FALSE;
    IceTInt tile, total = 0;

    for (tile = 0; tile < f->t.num_tiles; tile++) total += f->num_pieces[tile];
    parts = icetGetStateBuffer(SPLIT_PARTS_BUF,
              (IceTSizeType)(sizeof(IceTSparseImage)*(size_t)f->t.num_proc));
    if (size < 0) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "The pieces of this rank's tiles do not fit a"
                       " buffer.");
    } else {
        ok = icetTileStoreInit(store, SPLIT_SEND_BUF, SPLIT_STORE_BUF_B,
                               SPLIT_INDEX_BUF, total, size);
    }
    if (!ok || parts == NULL) store->num_entries = 0;  /* all empty */
    for (tile = 0; tile < f->t.num_tiles; tile++) {
        IceTSparseImage image;
        if (!mine[tile] || f->num_pieces[tile] < 1) {
            if (render_empty) icetGetCompressedTileImage(tile);
            continue;
        }
        image = icetGetCompressedTileImage(tile);
        if (icetSparseImageIsNull(image)) {
            image = icetTileClearedImage(f->t.viewports[4*tile + 2],
                                         f->t.viewports[4*tile + 3],
                                         f->t.layered);
        }
        if (store->num_entries > 0 && !icetSparseImageIsNull(image)) {
            cut_pieces(f, tile, image, store, parts);
        }
    }
}

/* Posts the sends of the stored pieces; *own is the piece this rank owns
 * itself. */
static void post_pieces(const split_frame *f, const IceTTileStore *store,
                        IceTTileSends *sends, IceTSparseImage *own)
{
    const IceTBoolean *mine = f->t.masks + f->t.rank*f->t.num_tiles;
    IceTInt num_messages = 0, num_requests = 0;
    IceTInt tile, k, pass;

    *own = icetSparseImageNull();
    /* Pass 0 counts the requests, pass 1 posts them. */
    for (pass = 0; pass < 2; pass++) {
        if (pass == 1 && !icetTileSendsInit(sends, SPLIT_REQUEST_BUF,
                                            num_messages, num_requests)) {
            return;
        }
        for (tile = 0; tile < f->t.num_tiles; tile++) {
            if (!mine[tile]) continue;
            for (k = 0; k < f->num_pieces[tile]; k++) {
                const IceTInt entry = f->first_piece[tile] + k;
                const IceTInt owner = f->owners[entry];
                IceTSparseImage part = icetTileStoreGet(store, entry);
                if (owner == f->t.rank) {
                    *own = part;
                } else if (pass == 0) {
                    num_messages++;
                    num_requests += icetTileSendCount(part, f->t.layered);
                } else {
                    icetTileSendImage(sends, part, f->t.layered, owner,
                                      ICET_SPLIT_PIECE_TAG);
                }
            }
        }
    }
}

/* The composite, in rank order, of every contributor's copy of the piece
 * this rank owns. */
static IceTSparseImage composite_piece(const split_frame *f,
                                       IceTSparseImage own)
{
    const IceTInt tile = f->my_tile;
    IceTSizeType width, height;
    IceTCompositeChain chain;
    IceTInt from, received = 0, count = 0, contributors = 0, seen = 0;

    piece_dims(f, tile, f->my_piece, &width, &height);
    for (from = 0; from < f->t.num_proc; from++) {
        if (f->t.masks[from*f->t.num_tiles + tile]) contributors++;
    }
    for (from = 0; from < f->t.num_proc; from++) {
        IceTSparseImage image;
        if (!f->t.masks[from*f->t.num_tiles + tile]) continue;
        seen++;
        if (from == f->t.rank) {
            image = own;
        } else {
            image = icetTileRecvImage(received % 2 ? SPLIT_RECV_BUF_B
                                                   : SPLIT_RECV_BUF_A,
                                      width, height, f->t.layered, from,
                                      ICET_SPLIT_PIECE_TAG);
            received++;
        }
        if (icetSparseImageIsNull(image)) continue;
        if (count++ == 0) {
            icetChainInit(&chain, SPLIT_CHAIN_BUF_A, SPLIT_CHAIN_BUF_B, image);
        } else {
            /* The last contributor's image completes the piece. */
            if (seen == contributors) icetChainBlendNext(&chain);
            icetChainAddBack(&chain, image);
        }
    }
    if (count == 0) return icetTileClearedImage(width, height, f->t.layered);
    return chain.image;
}

/* A piece its owner blended (icetSparseLayeredBlend): classic, with depth
 * unless ICET_COMPOSITE_ONE_BUFFER, as a sized message bounded by that
 * format.  NULL image after an error (raised). */
static IceTSparseImage recv_blended(IceTSizeType width, IceTSizeType height,
                                    int owner)
{
    IceTEnum blended_color = ICET_IMAGE_COLOR_NONE;
    IceTInt64 bound;
    IceTVoid *buffer;
    IceTSizeType num_bytes = 0;
    IceTSparseImage image = icetSparseImageNull();

    icetGetEnumv(ICET_COLOR_FORMAT, &blended_color); /* of this frame */
    bound = icetBlendedImageBound64((IceTInt64)width*height, blended_color);
    buffer = icetCommRecvSized(SPLIT_RECV_BUF_A, owner,
                               ICET_SPLIT_COLLECT_TAG,
                               bound > 0x7FFFFFFF ? 0x7FFFFFFF
                                                  : (IceTSizeType)bound,
                               &num_bytes);
    if (buffer != NULL) {
        image = icetSparseImageUnpackageReceived(buffer, num_bytes);
    }
    if (!icetSparseImageIsNull(image)
        && (icetSparseImageIsLayered(image)
            || icetSparseImageGetWidth(image) != width
            || icetSparseImageGetHeight(image) != height)) {
        icetRaiseError(ICET_INVALID_VALUE, "Rank %d did not send a blended"
                       " %dx%d piece.", owner, (int)width, (int)height);
        image = icetSparseImageNull();
    }
    return image;
}

/* The display rank puts the composited pieces of its tile together. */
static void assemble_tile(const split_frame *f, IceTInt tile,
                          IceTSparseImage my_piece, IceTImage result,
                          IceTBoolean correct)
{
    const IceTInt n = f->num_pieces[tile];
    const IceTSizeType pixels = tile_pixels(f, tile);
    IceTInt k;

    if (n < 1) {
        icetTileDecompress(icetTileClearedImage(f->t.viewports[4*tile + 2],
                                                f->t.viewports[4*tile + 3],
                                                f->t.layered),
                           0, result, correct);
        return;
    }
    for (k = 0; k < n; k++) {
        const IceTInt owner = f->owners[f->first_piece[tile] + k];
        IceTSparseImage piece = my_piece;
        if (owner != f->t.rank) {
            IceTSizeType width, height;
            piece_dims(f, tile, k, &width, &height);
            icetTimingCollectBegin();
            piece = f->t.layered
                ? recv_blended(width, height, owner)
                : icetTileRecvImage(SPLIT_RECV_BUF_A, width, height,
                                    ICET_FALSE, owner,
                                    ICET_SPLIT_COLLECT_TAG);
            icetTimingCollectEnd();
        }
        if (icetSparseImageIsNull(piece)) continue;
        icetTileDecompress(piece, icetTilePieceOffset(pixels, n, k), result,
                           correct);
    }
}

IceTImage icetSplitCompose(void)
{
    split_frame f;
    IceTInt tile;
    IceTBoolean correct;
    IceTBoolean collect = icetIsEnabled(ICET_COLLECT_IMAGES);
    IceTTileStore store;
    IceTTileSends sends, collect_sends;
    IceTSparseImage own, piece = icetSparseImageNull();
    IceTImage result = icetImageNull();
    IceTInt t;

    if (!icetTileFrameBegin(&f.t)) return result;
    tile = f.t.displayed;
    correct = f.t.correct;
    for (t = 0; t < f.t.num_tiles; t++) {
        if (tile_pixels(&f, t) < 0) return result;
    }
    if (!make_plan(&f)) return result;

    /* All pieces are in before any send is posted: a layered store may
     * move them while it grows. */
    store_pieces(&f, &store);
    post_pieces(&f, &store, &sends, &own);
    collect_sends.requests = NULL;

    if (f.my_tile >= 0) {
        const IceTInt owned = f.my_tile;
        const IceTSizeType pixels = tile_pixels(&f, owned);
        const IceTInt n = f.num_pieces[owned];
        /* Collected pieces are blended first: the last merge may
         * blend (common.h). */
        icetStrategySetBlendPieces(collect);
        piece = composite_piece(&f, own);
        icetStrategySetBlendPieces(ICET_FALSE);
        if (!collect) {
            result = icetGetStateBufferImage(SPLIT_RESULT_BUF,
                                             f.t.viewports[4*owned + 2],
                                             f.t.viewports[4*owned + 3]);
            if (!icetImageIsNull(result)) {
                IceTSizeType offset = icetTilePieceOffset(pixels, n,
                                                          f.my_piece);
                icetTileDecompress(piece, offset, result, correct);
                icetTileSetValidPixels(owned, offset,
                    icetTilePieceSize(pixels, n, f.my_piece));
            }
        } else if (f.t.display_nodes[owned] != f.t.rank) {
            /* Blended here, where the pixels are: the display rank gets
             * classic bytes and the blend is spread over the owners. */
            IceTSparseImage send = piece;
            if (f.t.layered && icetSparseImageIsLayered(piece)) {
                send = icetSparseLayeredBlend(piece, SPLIT_BLENDED_BUF);
            }
            if (icetTileSendsInit(&collect_sends, SPLIT_COLLECT_BUF, 1,
                                  icetTileSendCount(send, f.t.layered))) {
                icetTileSendImage(&collect_sends, send, f.t.layered,
                                  f.t.display_nodes[owned],
                                  ICET_SPLIT_COLLECT_TAG);
            }
        }
    }

    if (tile >= 0 && tile < f.t.num_tiles
        && (collect || f.num_pieces[tile] == 0) && icetImageIsNull(result)) {
        const IceTInt width = f.t.viewports[4*tile + 2];
        const IceTInt height = f.t.viewports[4*tile + 3];
        result = icetStrategyCollectImage(SPLIT_RESULT_BUF, width, height,
                                          f.t.layered);
        if (!icetImageIsNull(result)) {
            assemble_tile(&f, tile, piece, result, correct);
            icetTileSetValidPixels(tile, 0, width*height);
        }
    }
    icetTileSendsWait(&sends);
    icetTileSendsWait(&collect_sends);
    return result;
}
