/* reduce.c - the REDUCE strategy: the ranks split into one group per
 * tile, every tile image goes to a member of its tile's group, and each
 * group composites its tile with the single-image strategy.
 *
 * 1. Groups.  Every tile with contributors gets a group of at least one
 *    rank, its display rank among them; the other ranks are handed out
 *    one at a time to the tile with the most contributors per member
 *    (never more members than contributors).  Display ranks of tiles
 *    nobody draws into only show the background and stay out of groups.
 * 2. Chunks.  A tile's contributors, in visibility order (the composite
 *    order with ICET_ORDERED_COMPOSITE, else rank order), are cut into as
 *    many consecutive chunks as the group has members; member j receives
 *    chunk j and composites it front to back, and the group lists its
 *    members in chunk order.  So each member's image is a consecutive
 *    run of the visibility order and the single-image strategy, which
 *    composites in group order, keeps the order.  A member is picked
 *    from its own chunk when possible: its own image then stays home.
 * 3. Each group runs ICET_SINGLE_IMAGE_STRATEGY and collects on the
 *    display rank (or, without ICET_COLLECT_IMAGES, every member keeps
 *    its piece of the group's tile).
 *
 * Layered images (doc/layered.md) take the same path: the receives of
 * step 2 are sized by probing, and cleared images are layered ones.
 *
 * Every rank derives the whole plan from everyone's contained tiles, so
 * the transfers of step 2 can follow one global order (tile, chunk,
 * position): each rank sends and receives in that order, and the first
 * unfinished transfer always has both ends waiting for it, so blocking
 * messages cannot deadlock.
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>
#include <IceTDevTiming.h>

#include "common.h"
#include "tile_exchange.h"
#include "tile_masks.h"
#include "../ice-t/sparse_records.h"

#include <stddef.h>
#include <string.h>

#define REDUCE_RESULT_BUF   ICET_STRATEGY_BUFFER_0
#define REDUCE_PLAN_BUF     ICET_STRATEGY_BUFFER_1
#define REDUCE_CHAIN_BUF_A  ICET_STRATEGY_BUFFER_2
#define REDUCE_CHAIN_BUF_B  ICET_STRATEGY_BUFFER_3
#define REDUCE_RECV_BUF_A   ICET_STRATEGY_BUFFER_4
#define REDUCE_RECV_BUF_B   ICET_STRATEGY_BUFFER_5
#define REDUCE_OWN_BUF      ICET_STRATEGY_BUFFER_6

#define REDUCE_TAG 0x2700

/* Marks in rank_tile[]. */
#define RANK_FREE      (-1)
#define RANK_EXCLUDED  (-2)

typedef struct {
    IceTInt num_tiles, num_proc;
    const IceTInt *display;   /* display rank of each tile */
    IceTInt *contrib;         /* each tile's contributors, front first */
    IceTInt *contrib_start;   /* num_tiles + 1 offsets into contrib */
    IceTInt *group_size;      /* members per tile, 0 for empty tiles */
    IceTInt *members;         /* each tile's members in chunk order */
    IceTInt *member_start;    /* num_tiles + 1 offsets into members */
    IceTInt *rank_tile;       /* the group a rank is in, or a mark */
} reduce_plan;

static IceTInt num_contrib(const reduce_plan *p, IceTInt tile)
{
    return p->contrib_start[tile + 1] - p->contrib_start[tile];
}

/* Chunk j of n contributors shared by m members starts here. */
static IceTInt chunk_begin(IceTInt n, IceTInt m, IceTInt j)
{
    return (IceTInt)((IceTInt64)j*n/m);
}

static IceTInt chunk_of(IceTInt n, IceTInt m, IceTInt index)
{
    IceTInt j = (IceTInt)((IceTInt64)index*m/n);
    /* Floor rounding may put the index one chunk early. */
    while (j + 1 < m && chunk_begin(n, m, j + 1) <= index) j++;
    while (j > 0 && chunk_begin(n, m, j) > index) j--;
    return j;
}

/* Carves the plan's arrays out of one state buffer. */
static IceTBoolean plan_allocate(reduce_plan *p, IceTInt total_images)
{
    IceTInt64 count = (IceTInt64)total_images + 3*(IceTInt64)p->num_tiles
                    + 2 + 2*(IceTInt64)p->num_proc;
    IceTInt *ints;
    if (count*(IceTInt64)sizeof(IceTInt) > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "Reduce plan for %d images does not fit a buffer.",
                       (int)total_images);
        return ICET_FALSE;
    }
    ints = icetGetStateBuffer(REDUCE_PLAN_BUF,
                              (IceTSizeType)(count*(IceTInt64)sizeof(IceTInt)));
    if (ints == NULL) return ICET_FALSE;
    p->contrib = ints;
    p->contrib_start = p->contrib + total_images;
    p->group_size = p->contrib_start + p->num_tiles + 1;
    p->members = p->group_size + p->num_tiles;
    p->member_start = p->members + p->num_proc;
    p->rank_tile = p->member_start + p->num_tiles + 1;
    return ICET_TRUE;
}

/* Contributors of every tile, listed in visibility order. */
static void list_contributors(reduce_plan *p, const IceTBoolean *masks,
                              const IceTInt *order)
{
    IceTInt tile, k, fill = 0;
    for (tile = 0; tile < p->num_tiles; tile++) {
        p->contrib_start[tile] = fill;
        for (k = 0; k < p->num_proc; k++) {
            if (masks[order[k]*p->num_tiles + tile]) {
                p->contrib[fill++] = order[k];
            }
        }
    }
    p->contrib_start[p->num_tiles] = fill;
}

/* Group sizes: one member per tile with contributors, then each spare
 * rank to the tile with the most contributors per member. */
static void size_groups(reduce_plan *p)
{
    IceTInt tile, spare = p->num_proc;
    for (tile = 0; tile < p->num_tiles; tile++) {
        p->group_size[tile] = num_contrib(p, tile) > 0 ? 1 : 0;
        spare -= 1;   /* a member, or an excluded display rank */
    }
    while (spare > 0) {
        IceTInt best = -1;
        for (tile = 0; tile < p->num_tiles; tile++) {
            IceTInt n = num_contrib(p, tile), m = p->group_size[tile];
            if (m == 0 || m >= n) continue;
            if (best < 0 || (IceTInt64)n*p->group_size[best]
                            > (IceTInt64)num_contrib(p, best)*m) {
                best = tile;
            }
        }
        if (best < 0) break;
        p->group_size[best]++;
        spare--;
    }
    p->member_start[0] = 0;
    for (tile = 0; tile < p->num_tiles; tile++) {
        p->member_start[tile + 1] = p->member_start[tile]
                                  + p->group_size[tile];
    }
}

/* Index of rank among the tile's contributors, or -1. */
static IceTInt contrib_index(const reduce_plan *p, IceTInt tile,
                             IceTInt rank)
{
    IceTInt i;
    for (i = p->contrib_start[tile]; i < p->contrib_start[tile + 1]; i++) {
        if (p->contrib[i] == rank) return i - p->contrib_start[tile];
    }
    return -1;
}

/* Fills members[]: display ranks first, then contributors inside their
 * own chunk, then any rank left over. */
static IceTBoolean choose_members(reduce_plan *p)
{
    IceTInt tile, j, r, next_free = 0;

    for (r = 0; r < p->num_proc; r++) p->rank_tile[r] = RANK_FREE;
    for (r = 0; r < p->member_start[p->num_tiles]; r++) p->members[r] = -1;
    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt d = p->display[tile];
        IceTInt n = num_contrib(p, tile), m = p->group_size[tile];
        IceTInt i = contrib_index(p, tile, d);
        p->rank_tile[d] = m > 0 ? tile : RANK_EXCLUDED;
        if (m > 0 && i >= 0) {
            p->members[p->member_start[tile] + chunk_of(n, m, i)] = d;
        }
    }
    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt n = num_contrib(p, tile), m = p->group_size[tile];
        IceTInt *members = p->members + p->member_start[tile];
        for (j = 0; j < m; j++) {
            IceTInt i, end = chunk_begin(n, m, j + 1);
            for (i = chunk_begin(n, m, j); i < end && members[j] < 0; i++) {
                IceTInt c = p->contrib[p->contrib_start[tile] + i];
                if (p->rank_tile[c] == RANK_FREE) {
                    members[j] = c;
                    p->rank_tile[c] = tile;
                }
            }
        }
    }
    /* A display rank that draws nothing into its tile takes an open
     * chunk, or the last one from whoever had it. */
    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt d = p->display[tile], m = p->group_size[tile];
        IceTInt *members = p->members + p->member_start[tile];
        if (m == 0 || contrib_index(p, tile, d) >= 0) continue;
        j = 0;
        while (j < m && members[j] >= 0) j++;
        if (j == m) {
            j = m - 1;
            p->rank_tile[members[j]] = RANK_FREE;
        }
        members[j] = d;
    }
    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt *members = p->members + p->member_start[tile];
        for (j = 0; j < p->group_size[tile]; j++) {
            if (members[j] >= 0) continue;
            while (next_free < p->num_proc
                   && p->rank_tile[next_free] != RANK_FREE) {
                next_free++;
            }
            if (next_free == p->num_proc) {
                icetRaiseError(ICET_SANITY_CHECK_FAIL,
                               "Reduce ran out of ranks for tile %d.",
                               (int)tile);
                return ICET_FALSE;
            }
            members[j] = next_free;
            p->rank_tile[next_free] = tile;
        }
    }
    return ICET_TRUE;
}

static IceTBoolean make_plan(reduce_plan *p, const IceTBoolean *masks,
                             IceTInt total_images)
{
    IceTBoolean supports_ordering = ICET_FALSE;
    const IceTInt *order;
    IceTInt r;

    if (!plan_allocate(p, total_images)) return ICET_FALSE;
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &supports_ordering);
    if (icetIsEnabled(ICET_ORDERED_COMPOSITE) && supports_ordering) {
        order = icetUnsafeStateGetInteger(ICET_COMPOSITE_ORDER);
    } else {
        /* rank order; rank_tile is scratch until choose_members */
        for (r = 0; r < p->num_proc; r++) p->rank_tile[r] = r;
        order = p->rank_tile;
    }
    if (order == NULL) return ICET_FALSE;
    list_contributors(p, masks, order);
    if (p->contrib_start[p->num_tiles] != total_images) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "Contained tiles list %d images, counts say %d.",
                       (int)p->contrib_start[p->num_tiles],
                       (int)total_images);
        return ICET_FALSE;
    }
    size_groups(p);
    return choose_members(p);
}

/* ---- Moving the tile images --------------------------------------------- */

/* A copy of image in state buffer pname (the tile image buffer is
 * rewritten by the next icetGetCompressedTileImage). */
static IceTSparseImage copy_sparse(IceTSparseImage image, IceTEnum pname)
{
    IceTVoid *bytes = NULL;
    IceTSizeType size = 0;
    IceTVoid *copy;
    icetSparseImagePackageForSend(image, &bytes, &size);
    if (bytes == NULL) return icetSparseImageNull();
    copy = icetGetStateBuffer(pname, size);
    if (copy == NULL) return icetSparseImageNull();
    memcpy(copy, bytes, (size_t)size);
    return icetSparseImageUnpackageReceived(copy, size);
}

/* The receiver waits for an image of the tile's size whatever happens
 * here, so a failure still sends one. */
static void send_tile_image(IceTInt tile, IceTInt to, IceTBoolean layered)
{
    IceTSparseImage image = icetGetCompressedTileImage(tile);
    if (icetSparseImageIsNull(image)) {
        const IceTInt *viewport =
            icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS) + 4*tile;
        image = icetTileClearedImage(viewport[2], viewport[3], layered);
    }
    icetStrategySendImage(image, to, REDUCE_TAG);
}

/* The running composite of this member's chunk. */
typedef struct {
    IceTCompositeChain chain;
    IceTBoolean started;
    IceTInt num_received;
} chunk_composite;

static void chunk_add(chunk_composite *acc, IceTSparseImage image)
{
    if (icetSparseImageIsNull(image)) return;
    if (!acc->started) {
        icetChainInit(&acc->chain, REDUCE_CHAIN_BUF_A, REDUCE_CHAIN_BUF_B,
                      image);
        acc->started = ICET_TRUE;
    } else {
        icetChainAddBack(&acc->chain, image);
    }
}

/* Step 2 for this rank: send the images other members need, gather the
 * chunk this rank is a member for.  Returns the chunk's composite, or
 * the null image if this rank is in no group. */
static IceTSparseImage distribute(const reduce_plan *p,
                                  const IceTBoolean *masks, IceTInt rank,
                                  IceTBoolean layered)
{
    const IceTInt *viewports = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    const IceTBoolean render_empty = icetIsEnabled(ICET_RENDER_EMPTY_IMAGES);
    chunk_composite acc;
    IceTInt tile, j, i;

    acc.started = ICET_FALSE;
    acc.num_received = 0;
    for (tile = 0; tile < p->num_tiles; tile++) {
        IceTInt n = num_contrib(p, tile), m = p->group_size[tile];
        const IceTInt *contrib = p->contrib + p->contrib_start[tile];
        const IceTInt *members = p->members + p->member_start[tile];
        IceTSparseImage like = icetSparseImageNull();
        /* Every rank asks for every tile once, in tile order, so the
         * draw callback sees the same sequence everywhere. */
        if (render_empty && !masks[rank*p->num_tiles + tile]) {
            icetGetCompressedTileImage(tile);
        }
        if (p->rank_tile[rank] == tile) {
            /* Tells the receives the size and kind to expect. */
            like = icetTileClearedImage(viewports[4*tile + 2],
                                        viewports[4*tile + 3], layered);
        }
        for (j = 0; j < m; j++) {
            IceTInt end = chunk_begin(n, m, j + 1);
            for (i = chunk_begin(n, m, j); i < end; i++) {
                IceTInt from = contrib[i], to = members[j];
                if (from == rank && to != rank) {
                    send_tile_image(tile, to, layered);
                } else if (to == rank && from == rank) {
                    chunk_add(&acc, copy_sparse(
                        icetGetCompressedTileImage(tile), REDUCE_OWN_BUF));
                } else if (to == rank) {
                    /* Alternate buffers: a chain may start in the last. */
                    IceTEnum pname = (acc.num_received++ % 2)
                                     ? REDUCE_RECV_BUF_B : REDUCE_RECV_BUF_A;
                    chunk_add(&acc, icetStrategyRecvImage(pname, like, from,
                                                          REDUCE_TAG));
                }
            }
        }
    }
    if (p->rank_tile[rank] < 0) return icetSparseImageNull();
    if (!acc.started) {
        /* Only after an error: every chunk has an image.  Not a strategy
         * scratch buffer: this is the single-image strategy's input. */
        tile = p->rank_tile[rank];
        if (layered) {
            return icetGetStateBufferSparseLayeredImage(REDUCE_OWN_BUF,
                viewports[4*tile + 2], viewports[4*tile + 3], 0);
        }
        return icetGetStateBufferSparseImage(REDUCE_OWN_BUF,
                                             viewports[4*tile + 2],
                                             viewports[4*tile + 3]);
    }
    return acc.chain.image;
}

/* ---- Results ------------------------------------------------------------- */

/* The displayed tile when nobody draws into it. */
static IceTImage background_tile(IceTInt tile, IceTBoolean correct,
                                 IceTBoolean layered)
{
    const IceTInt *viewports = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    IceTImage image = icetGetStateBufferImage(REDUCE_RESULT_BUF,
                                              viewports[4*tile + 2],
                                              viewports[4*tile + 3]);
    if (icetImageIsNull(image)) return image;
    if (layered) {
        /* The final blend writes the background (as every strategy's
         * empty pixels get it), not the classic clear colour. */
        icetDecompressImage(icetTileClearedImage(viewports[4*tile + 2],
                                                 viewports[4*tile + 3],
                                                 ICET_TRUE), image);
    } else {
        icetClearImage(image);
    }
    if (correct) icetImageCorrectBackground(image);
    icetTileSetValidPixels(tile, 0, icetImageGetNumPixels(image));
    return image;
}

/* Step 3 for a member of tile's group. */
static IceTImage compose_group(const reduce_plan *p, IceTInt tile,
                               IceTInt rank, IceTSparseImage input,
                               IceTBoolean collect, IceTBoolean correct)
{
    const IceTInt *viewports = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    const IceTInt width = viewports[4*tile + 2];
    const IceTInt height = viewports[4*tile + 3];
    const IceTInt *group = p->members + p->member_start[tile];
    const IceTInt size = p->group_size[tile];
    const IceTInt display = p->display[tile];
    IceTInt dest = icetFindRankInGroup(group, size, display);
    IceTEnum si_strategy = ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC;
    IceTSparseImage piece = icetSparseImageNull();
    IceTSizeType offset = 0, num_pixels;
    IceTImage image = icetImageNull();

    icetGetEnumv(ICET_SINGLE_IMAGE_STRATEGY, &si_strategy);
    /* Collected pieces are blended first: their last merges may blend
     * (common.h). */
    icetStrategySetBlendPieces(collect);
    icetInvokeSingleImageStrategy(si_strategy, group, size, dest, input,
                                  &piece, &offset);
    icetStrategySetBlendPieces(ICET_FALSE);
    if (icetSparseImageIsNull(piece)) piece = icetStrategyEmptyPiece();
    num_pixels = icetSparseImageGetNumPixels(piece);

    if (collect) {
        if (rank == display) {
            image = icetStrategyCollectImage(REDUCE_RESULT_BUF, width, height,
                                             icetSparseImageIsLayered(input));
        }
        icetSingleImageCollect(group, size, dest, piece, offset, image);
        if (rank == display && !icetImageIsNull(image)) {
            if (correct) {
                icetTimingBlendBegin();
                icetImageCorrectBackground(image);
                icetTimingBlendEnd();
            }
            icetTileSetValidPixels(tile, 0, width*height);
        }
        return image;
    }
    /* Each member keeps its piece; the rest of the image is undefined. */
    image = icetGetStateBufferImage(REDUCE_RESULT_BUF, width, height);
    if (num_pixels > 0 && !icetImageIsNull(image)) {
        if (correct) {
            icetDecompressSubImageCorrectBackground(piece, offset, image);
        } else {
            icetDecompressSubImage(piece, offset, image);
        }
        icetTileSetValidPixels(tile, offset, num_pixels);
    }
    return image;
}

IceTImage icetReduceCompose(void)
{
    reduce_plan plan;
    IceTTileFrame f;
    IceTInt total_images = 0, tile;
    IceTBoolean collect = icetIsEnabled(ICET_COLLECT_IMAGES);
    IceTSparseImage input;

    if (!icetTileFrameBegin(&f)) return icetImageNull();
    icetGetIntegerv(ICET_TOTAL_IMAGE_COUNT, &total_images);
    plan.num_tiles = f.num_tiles;
    plan.num_proc = f.num_proc;
    plan.display = f.display_nodes;
    if (plan.display == NULL || !make_plan(&plan, f.masks, total_images)) {
        return icetImageNull();
    }

    input = distribute(&plan, f.masks, f.rank, f.layered);
    tile = plan.rank_tile[f.rank];
    if (tile >= 0) {
        return compose_group(&plan, tile, f.rank, input, collect, f.correct);
    }
    if (f.displayed >= 0) {
        return background_tile(f.displayed, f.correct, f.layered);
    }
    return icetImageNull();
}
