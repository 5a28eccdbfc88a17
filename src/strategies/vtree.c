/* vtree.c - the VTREE (virtual tree) strategy: whole tile images move
 * up one binary tree per tile, all trees in the same rounds, until every
 * display rank holds its tile.
 *
 * The tree of a tile: its holders are the display rank (position 0) and
 * then the tile's contributors in cyclic rank order after the display
 * (so neighbouring ranks, which tend to share tiles, are paired, and the
 * pairs differ from tile to tile).  In round L, with span = 2^L, the
 * holder at position p with p mod 2*span == span sends everything it has
 * composited of the tile to position p - span, which merges it into its
 * own image and goes on; the sender is done with the tile.  After
 * ceil(log2(holders)) rounds position 0, the display rank, has the whole
 * tile.  A rank sends one tile while it receives another, so no rank
 * idles while it still holds images, and a display rank that draws
 * nothing into its tile starts from a cleared image.
 *
 * Composites keep the lower position in front, but positions follow the
 * display rank, not the composite order: VTREE ignores
 * ICET_ORDERED_COMPOSITE.  The result is always the whole tile on its
 * display rank, so ICET_COLLECT_IMAGES changes nothing.
 *
 * Layered images (doc/layered.md) take the same path; as no bound sizes
 * them, the held images live in a store that grows, and each merge goes
 * to a buffer sized from its two inputs.
 *
 * Every rank derives all trees from everyone's contained tiles and walks
 * the transfers in one global order (round, tile): the first unfinished
 * transfer always has both ends waiting for it, so blocking messages
 * cannot deadlock.
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include "common.h"
#include "tile_exchange.h"
#include "tile_masks.h"
#include "../ice-t/sparse_records.h"

#include <stddef.h>
#include <string.h>

#define VTREE_RESULT_BUF  ICET_STRATEGY_BUFFER_0
#define VTREE_PLAN_BUF    ICET_STRATEGY_BUFFER_1
#define VTREE_HELD_BUF    ICET_STRATEGY_BUFFER_2
#define VTREE_POOL_BUF    ICET_STRATEGY_BUFFER_3
#define VTREE_RECV_BUF    ICET_STRATEGY_BUFFER_4
#define VTREE_MERGE_BUF   ICET_STRATEGY_BUFFER_5
#define VTREE_STORE_BUF_B ICET_STRATEGY_BUFFER_6
#define VTREE_INDEX_BUF   ICET_STRATEGY_BUFFER_7

#define VTREE_TAG 0x2740

typedef struct {
    IceTInt num_tiles, num_proc;
    const IceTInt *viewports;
    IceTInt *holders;        /* each tile's tree: display, contributors */
    IceTInt *holder_start;   /* num_tiles + 1 offsets into holders */
    IceTInt *my_pos;         /* this rank's position in each tree, or -1 */
    IceTBoolean layered;     /* the frame's images are layered */
    IceTTileStore store;     /* held images of a layered frame, by tile */
} vtree_plan;

/* This rank's partial image of a tile, in a slot of the pool (classic
 * frames; layered ones keep it in the store). */
typedef struct {
    IceTByte *slot;
    IceTSparseImage image;
} held_image;

static IceTBoolean make_plan(vtree_plan *p, const IceTBoolean *masks,
                             IceTInt total_images, IceTInt rank)
{
    const IceTInt *display = icetUnsafeStateGetInteger(ICET_DISPLAY_NODES);
    IceTInt64 count = (IceTInt64)total_images + 3*(IceTInt64)p->num_tiles + 1;
    IceTInt *ints;
    IceTInt tile, k, fill = 0;

    if (display == NULL) return ICET_FALSE;
    if (count*(IceTInt64)sizeof(IceTInt) > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "Virtual tree for %d images does not fit a buffer.",
                       (int)total_images);
        return ICET_FALSE;
    }
    ints = icetGetStateBuffer(VTREE_PLAN_BUF,
                              (IceTSizeType)(count*(IceTInt64)sizeof(IceTInt)));
    if (ints == NULL) return ICET_FALSE;
    p->holders = ints;
    p->holder_start = p->holders + total_images + p->num_tiles;
    p->my_pos = p->holder_start + p->num_tiles + 1;

    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt d = display[tile];
        p->holder_start[tile] = fill;
        p->my_pos[tile] = -1;
        p->holders[fill++] = d;
        for (k = 1; k < p->num_proc; k++) {
            IceTInt r = (d + k) % p->num_proc;
            if (masks[r*p->num_tiles + tile]) p->holders[fill++] = r;
        }
        for (k = p->holder_start[tile]; k < fill; k++) {
            if (p->holders[k] == rank) {
                p->my_pos[tile] = k - p->holder_start[tile];
            }
        }
    }
    p->holder_start[p->num_tiles] = fill;
    return ICET_TRUE;
}

static IceTInt tree_size(const vtree_plan *p, IceTInt tile)
{
    return p->holder_start[tile + 1] - p->holder_start[tile];
}

/* One slot per tile this rank holds, plus a spare that each merge writes
 * into (the merged-from slot becomes the spare).  Returns the spare, or
 * NULL after an error. */
static IceTByte *make_pool(const vtree_plan *p, held_image *held)
{
    IceTInt64 slot_bytes = 8, total;
    IceTInt tile, num_held = 0;
    IceTByte *pool;

    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt64 bytes;
        if (p->my_pos[tile] < 0) continue;
        num_held++;
        bytes = icetSparseImageBufferSize(p->viewports[4*tile + 2],
                                          p->viewports[4*tile + 3]);
        if (bytes > slot_bytes) slot_bytes = bytes;
    }
    slot_bytes = (slot_bytes + 7) & ~(IceTInt64)7;   /* aligned headers */
    total = slot_bytes*(num_held + 1);
    if (total > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "%d tile images of %d bytes do not fit a buffer.",
                       (int)num_held, (int)slot_bytes);
        return NULL;
    }
    pool = icetGetStateBuffer(VTREE_POOL_BUF, (IceTSizeType)total);
    if (pool == NULL) return NULL;
    for (tile = 0; tile < p->num_tiles; tile++) {
        if (p->my_pos[tile] < 0) continue;
        held[tile].slot = pool;
        pool += slot_bytes;
    }
    return pool;
}

/* A cleared image of the tile: a stand-in for an image this rank cannot
 * provide (so the receiver still gets what it waits for), or the start of
 * a display rank that draws nothing there. */
static IceTSparseImage cleared(const vtree_plan *p, IceTInt tile)
{
    return icetTileClearedImage(p->viewports[4*tile + 2],
                                p->viewports[4*tile + 3], p->layered);
}

/* This rank's own image of the tile, or a cleared one if it draws
 * nothing there (a display rank). */
static IceTSparseImage start_image(vtree_plan *p, IceTInt tile,
                                   IceTByte *slot)
{
    const IceTBoolean *mine = icetUnsafeStateGetBoolean(
                                                ICET_CONTAINED_TILES_MASK);
    const IceTInt width = p->viewports[4*tile + 2];
    const IceTInt height = p->viewports[4*tile + 3];
    IceTSparseImage image;
    IceTVoid *bytes = NULL;
    IceTSizeType size = 0;

    if (p->layered) {
        image = icetSparseImageNull();
        if (mine != NULL && mine[tile]) {
            image = icetGetCompressedTileImage(tile);
        }
        if (icetSparseImageIsNull(image)) image = cleared(p, tile);
        return icetTileStorePut(&p->store, tile, image);
    }
    if (mine == NULL || !mine[tile]) {
        return icetSparseImageAssignBuffer(slot, width, height);
    }
    image = icetGetCompressedTileImage(tile);
    if (!icetSparseImageIsNull(image)) {
        icetSparseImagePackageForSend(image, &bytes, &size);
    }
    if (bytes == NULL
        || size > icetSparseImageBufferSize(width, height)) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "No usable image of tile %d.", (int)tile);
        return icetSparseImageAssignBuffer(slot, width, height);
    }
    /* The tile image buffer is rewritten for the next tile. */
    memcpy(slot, bytes, (size_t)size);
    return icetSparseImageUnpackageReceived(slot, size);
}

/* This rank's current image of the tile. */
static IceTSparseImage held_of(const vtree_plan *p, const held_image *held,
                               IceTInt tile)
{
    return p->layered ? icetTileStoreGet(&p->store, tile) : held[tile].image;
}

/* Receives the image of the tile from `from` and merges it behind ours
 * (layered: into a buffer sized from the two, then kept in the store in
 * place of ours). */
static void merge_from(vtree_plan *p, IceTInt tile, IceTInt from,
                       int tag, held_image *held, IceTByte **spare)
{
    held_image *h = &held[tile];
    IceTSparseImage mine = held_of(p, held, tile);
    IceTSparseImage received = icetStrategyRecvImage(VTREE_RECV_BUF,
                                                     mine, from, tag);
    IceTSparseImage merged;
    IceTByte *old_slot = h->slot;
    if (p->layered) {
        merged = icetCompressedCompressedCompositeAlloc(mine, received,
                                                        VTREE_MERGE_BUF);
        if (!icetSparseImageIsNull(merged)) {
            icetTileStorePut(&p->store, tile, merged);
        }
        return;
    }
    merged = icetSparseImageAssignBuffer(
        *spare, p->viewports[4*tile + 2], p->viewports[4*tile + 3]);
    if (icetSparseImageIsNull(merged)) return;
    icetCompressedCompressedComposite(h->image, received, merged);
    h->image = merged;
    h->slot = *spare;
    *spare = old_slot;
}

/* All rounds of all trees; with broken set (no memory) this rank still
 * sends and receives what the others expect, with cleared images. */
static void run_trees(vtree_plan *p, held_image *held,
                      IceTByte *spare, IceTBoolean broken)
{
    IceTInt max_size = 1, tile, span;
    int round = 0;

    for (tile = 0; tile < p->num_tiles; tile++) {
        if (tree_size(p, tile) > max_size) max_size = tree_size(p, tile);
    }
    for (span = 1; span < max_size; span *= 2, round++) {
        int tag = VTREE_TAG + (round % ICET_STRATEGY_MAX_ROUNDS);
        for (tile = 0; tile < p->num_tiles; tile++) {
            const IceTInt *tree = p->holders + p->holder_start[tile];
            IceTInt pos = p->my_pos[tile];
            if (pos < 0) continue;
            if (pos % (2*span) == span) {
                icetStrategySendImage(broken ? cleared(p, tile)
                                             : held_of(p, held, tile),
                                      tree[pos - span], tag);
                p->my_pos[tile] = -1;   /* done with this tile */
                if (p->layered && !broken) icetTileStoreDrop(&p->store, tile);
            } else if (pos % (2*span) == 0 && pos + span < tree_size(p, tile)) {
                if (broken) {
                    icetStrategyRecvImage(VTREE_RECV_BUF, cleared(p, tile),
                                          tree[pos + span], tag);
                } else {
                    merge_from(p, tile, tree[pos + span], tag, held, &spare);
                }
            }
        }
    }
}

IceTImage icetVtreeCompose(void)
{
    vtree_plan plan;
    IceTTileFrame f;
    const IceTBoolean *masks;
    IceTInt total_images = 0, rank, displayed, tile;
    IceTBoolean correct;
    IceTBoolean broken = ICET_FALSE;
    IceTBoolean render_empty = icetIsEnabled(ICET_RENDER_EMPTY_IMAGES);
    held_image *held;
    IceTByte *spare = NULL;
    IceTImage result;

    if (!icetTileFrameBegin(&f)) return icetImageNull();
    masks = f.masks;
    rank = f.rank;
    displayed = f.displayed;
    correct = f.correct;
    icetGetIntegerv(ICET_TOTAL_IMAGE_COUNT, &total_images);
    plan.num_tiles = f.num_tiles;
    plan.num_proc = f.num_proc;
    plan.viewports = f.viewports;
    if (plan.viewports == NULL
        || !make_plan(&plan, masks, total_images, rank)) {
        return icetImageNull();
    }

    plan.layered = f.layered;
    held = icetGetStateBuffer(VTREE_HELD_BUF,
        (IceTSizeType)(sizeof(held_image)*(size_t)plan.num_tiles));
    if (held == NULL) {
        broken = ICET_TRUE;
    } else if (plan.layered) {
        /* No bound to size slots by: a store that grows. */
        for (tile = 0; tile < plan.num_tiles; tile++) held[tile].slot = NULL;
        broken = !icetTileStoreInit(&plan.store, VTREE_POOL_BUF,
                                    VTREE_STORE_BUF_B, VTREE_INDEX_BUF,
                                    plan.num_tiles, 0);
    } else {
        spare = make_pool(&plan, held);
        broken = spare == NULL;
    }
    for (tile = 0; tile < plan.num_tiles && !broken; tile++) {
        /* Tiles in order on every rank, each once, so the draw callback
         * sees the same sequence everywhere. */
        if (render_empty && !masks[rank*plan.num_tiles + tile]) {
            icetGetCompressedTileImage(tile);
        }
        if (plan.my_pos[tile] < 0) continue;
        held[tile].image = start_image(&plan, tile, held[tile].slot);
        if (icetSparseImageIsNull(held[tile].image)) broken = ICET_TRUE;
    }
    run_trees(&plan, held, spare, broken);
    if (displayed < 0 || broken) return icetImageNull();

    result = icetGetStateBufferImage(VTREE_RESULT_BUF,
                                     plan.viewports[4*displayed + 2],
                                     plan.viewports[4*displayed + 3]);
    if (icetImageIsNull(result)) return result;
    if (correct) {
        icetDecompressImageCorrectBackground(held_of(&plan, held, displayed),
                                             result);
    } else {
        icetDecompressImage(held_of(&plan, held, displayed), result);
    }
    icetTileSetValidPixels(displayed, 0, icetImageGetNumPixels(result));
    return result;
}
