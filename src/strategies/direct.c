/* direct.c - the DIRECT strategy: every rank sends its compressed image of
 * each tile its geometry touches straight to the tile's display rank,
 * which composites them front to back (the composite order when ordered
 * compositing is on, else rank order) and decompresses the result.
 *
 * Who sends what follows from everyone's contained-tile masks, so ranks
 * whose geometry misses a tile send nothing for it and a tile nobody
 * touches is plain background.  All sends are posted before the display
 * rank blocks in its receives (see tile_exchange.h), so ranks that are
 * both senders and display ranks cannot deadlock.  The image is always
 * on the display rank, so ICET_COLLECT_IMAGES changes nothing here;
 * other ranks get the null image.  Layered images (doc/layered.md) take
 * the same path: they are kept in a store that grows, travel as sized
 * messages and are merged by the same chain.
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include "common.h"
#include "tile_exchange.h"

#include <stddef.h>
#include <string.h>

#define DIRECT_RESULT_BUF   ICET_STRATEGY_BUFFER_0
#define DIRECT_SEND_BUF     ICET_STRATEGY_BUFFER_1
#define DIRECT_REQUEST_BUF  ICET_STRATEGY_BUFFER_2
#define DIRECT_RECV_BUF_A   ICET_STRATEGY_BUFFER_3
#define DIRECT_RECV_BUF_B   ICET_STRATEGY_BUFFER_4
#define DIRECT_CHAIN_BUF_A  ICET_STRATEGY_BUFFER_5
#define DIRECT_CHAIN_BUF_B  ICET_STRATEGY_BUFFER_6
#define DIRECT_ORDER_BUF    ICET_STRATEGY_BUFFER_7
#define DIRECT_STORE_BUF_B  ICET_STRATEGY_BUFFER_8
#define DIRECT_INDEX_BUF    ICET_STRATEGY_BUFFER_9

typedef IceTTileFrame direct_frame;

/* Bytes of the store of a classic frame: the bound of each contained
 * tile, 8-byte aligned, so it never grows.  0 for a layered frame (which
 * has no bound: the store grows), -1 on overflow. */
static IceTSizeType slab_size(const direct_frame *f)
{
    const IceTBoolean *mine = f->masks + f->rank*f->num_tiles;
    IceTInt64 total = 0;
    IceTInt tile;
    if (f->layered) return 0;
    for (tile = 0; tile < f->num_tiles; tile++) {
        IceTSizeType bound;
        if (!mine[tile]) continue;
        bound = icetSparseImageBufferSize(f->viewports[4*tile + 2],
                                          f->viewports[4*tile + 3]);
        if (bound <= 0) return -1;
        total += (bound + 7) & ~(IceTInt64)7;
        if (total > 0x7FFFFFFF) return -1;
    }
    return (IceTSizeType)total;
}

/* Compresses this rank's image of every contained tile into the store
 * (entry = tile); an entry left empty is sent as a placeholder. */
static void store_images(const direct_frame *f, IceTTileStore *store)
{
    const IceTBoolean *mine = f->masks + f->rank*f->num_tiles;
    IceTBoolean render_empty = icetIsEnabled(ICET_RENDER_EMPTY_IMAGES);
    IceTSizeType size = slab_size(f);
    IceTBoolean ok = ICET_FALSE;
    IceTInt tile;

    if (size < 0) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "The images of this rank's tiles do not fit a"
                       " buffer.");
    } else {
        ok = icetTileStoreInit(store, DIRECT_SEND_BUF, DIRECT_STORE_BUF_B,
                               DIRECT_INDEX_BUF, f->num_tiles, size);
    }
    for (tile = 0; tile < f->num_tiles; tile++) {
        IceTSparseImage image;
        if (!mine[tile]) {
            /* Only for the callback's sake: nothing is sent. */
            if (render_empty) icetGetCompressedTileImage(tile);
            continue;
        }
        image = icetGetCompressedTileImage(tile);
        if (icetSparseImageIsNull(image)) {
            image = icetTileClearedImage(f->viewports[4*tile + 2],
                                         f->viewports[4*tile + 3],
                                         f->layered);
        }
        if (ok) icetTileStorePut(store, tile, image);
    }
    if (!ok) store->num_entries = 0;   /* every entry empty */
}

/* Posts the send of every stored image but the one of the tile this rank
 * displays, which it returns in *own (if it contributes to it). */
static void post_sends(const direct_frame *f, const IceTTileStore *store,
                       IceTTileSends *sends, IceTSparseImage *own)
{
    const IceTBoolean *mine = f->masks + f->rank*f->num_tiles;
    IceTInt num_messages = 0, num_requests = 0;
    IceTInt tile;

    *own = icetSparseImageNull();
    for (tile = 0; tile < f->num_tiles; tile++) {
        if (!mine[tile] || f->display_nodes[tile] == f->rank) continue;
        num_messages++;
        num_requests += icetTileSendCount(icetTileStoreGet(store, tile),
                                          f->layered);
    }
    if (!icetTileSendsInit(sends, DIRECT_REQUEST_BUF, num_messages,
                           num_requests)) {
        return;
    }
    for (tile = 0; tile < f->num_tiles; tile++) {
        IceTSparseImage copy;
        if (!mine[tile]) continue;
        copy = icetTileStoreGet(store, tile);
        if (f->display_nodes[tile] == f->rank) {
            *own = icetSparseImageIsNull(copy)
                 ? icetTileClearedImage(f->viewports[4*tile + 2],
                                        f->viewports[4*tile + 3], f->layered)
                 : copy;
        } else {
            icetTileSendImage(sends, copy, f->layered,
                              f->display_nodes[tile], ICET_DIRECT_TAG);
        }
    }
}

/* The composite of every contributor's image of tile, front to back. */
static IceTSparseImage composite_tile(const direct_frame *f, IceTInt tile,
                                      IceTSparseImage own)
{
    const IceTInt width = f->viewports[4*tile + 2];
    const IceTInt height = f->viewports[4*tile + 3];
    const IceTInt *order = icetTileComposeOrder(DIRECT_ORDER_BUF,
                                                f->num_proc);
    IceTCompositeChain chain;
    IceTInt received = 0, count = 0;
    IceTInt i;

    if (order == NULL) return icetTileClearedImage(width, height, f->layered);
    for (i = 0; i < f->num_proc; i++) {
        const IceTInt from = order[i];
        IceTSparseImage image;
        if (from < 0 || from >= f->num_proc
            || !f->masks[from*f->num_tiles + tile]) {
            continue;
        }
        if (from == f->rank) {
            image = own;
        } else {
            /* A received image is consumed by the next composite, so two
             * buffers taken in turn suffice. */
            image = icetTileRecvImage(received % 2 ? DIRECT_RECV_BUF_B
                                                   : DIRECT_RECV_BUF_A,
                                      width, height, f->layered, from,
                                      ICET_DIRECT_TAG);
            received++;
        }
        if (icetSparseImageIsNull(image)) continue;  /* out of memory */
        if (count++ == 0) {
            icetChainInit(&chain, DIRECT_CHAIN_BUF_A, DIRECT_CHAIN_BUF_B,
                          image);
        } else {
            icetChainAddBack(&chain, image);
        }
    }
    if (count == 0) return icetTileClearedImage(width, height, f->layered);
    return chain.image;
}

IceTImage icetDirectCompose(void)
{
    direct_frame f;
    IceTInt tile;
    IceTTileStore store;
    IceTTileSends sends;
    IceTSparseImage own;
    IceTImage result = icetImageNull();

    if (!icetTileFrameBegin(&f)) return result;
    tile = f.displayed;

    /* All images are in before any send is posted: a layered store may
     * move them while it grows. */
    store_images(&f, &store);
    post_sends(&f, &store, &sends, &own);

    if (tile >= 0 && tile < f.num_tiles) {
        const IceTInt width = f.viewports[4*tile + 2];
        const IceTInt height = f.viewports[4*tile + 3];
        IceTSparseImage composite = composite_tile(&f, tile, own);
        result = icetGetStateBufferImage(DIRECT_RESULT_BUF, width, height);
        if (!icetImageIsNull(result)) {
            icetTileDecompress(composite, 0, result, f.correct);
            icetTileSetValidPixels(tile, 0, width*height);
        }
    }
    icetTileSendsWait(&sends);
    return result;
}
