/* select.c - the tables of strategies: names, ordering and layered
 * support, and running one.  Multi-tile strategies (ICET_STRATEGY_*) come
 * last; single-image strategies are run after checking their arguments,
 * so the strategies themselves can trust them.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>

#include <stddef.h>
#include <string.h>

typedef void (*IceTSingleImageComposeFunction)(const IceTInt *compose_group,
                                               IceTInt group_size,
                                               IceTInt image_dest,
                                               IceTSparseImage input_image,
                                               IceTSparseImage *result_image,
                                               IceTSizeType *piece_offset);

static const struct {
    IceTEnum strategy;
    const char *name;
    IceTSingleImageComposeFunction compose;
} single_image_strategies[] = {
    { ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC,     "Automatic",
      icetAutomaticCompose },
    { ICET_SINGLE_IMAGE_STRATEGY_BSWAP,         "Binary Swap",
      icetBswapCompose },
    { ICET_SINGLE_IMAGE_STRATEGY_TREE,          "Binary Tree",
      icetTreeCompose },
    { ICET_SINGLE_IMAGE_STRATEGY_RADIXK,        "Radix-k",
      icetRadixkCompose },
    { ICET_SINGLE_IMAGE_STRATEGY_RADIXKR,       "Radix-kr",
      icetRadixkrCompose },
    { ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING, "Folded Binary Swap",
      icetBswapFoldingCompose },
};

#define NUM_SINGLE_IMAGE_STRATEGIES \
    (sizeof(single_image_strategies)/sizeof(single_image_strategies[0]))

static int find_single_image_strategy(IceTEnum strategy)
{
    size_t i;
    for (i = 0; i < NUM_SINGLE_IMAGE_STRATEGIES; i++) {
        if (single_image_strategies[i].strategy == strategy) return (int)i;
    }
    return -1;
}

IceTBoolean
icetSingleImageStrategyValid(IceTEnum strategy)
{
    return find_single_image_strategy(strategy) >= 0 ? ICET_TRUE : ICET_FALSE;
}

const char *
icetSingleImageStrategyNameFromEnum(IceTEnum strategy)
{
    int index = find_single_image_strategy(strategy);
    if (index < 0) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Invalid single image strategy 0x%X.",
                       (unsigned)strategy);
        return "<Invalid>";
    }
    return single_image_strategies[index].name;
}

/* Ranks must be distinct ranks of the communicator and include mine:
 * anything else would leave some member waiting forever. */
static IceTBoolean groupValid(const IceTInt *compose_group,
                              IceTInt group_size)
{
    IceTInt num_ranks = icetCommSize();
    IceTInt my_rank = icetCommRank();
    IceTBoolean found_me = ICET_FALSE;
    IceTByte *seen;
    IceTInt i;

    if (num_ranks < 1) return ICET_FALSE;  /* the comm raised the error */
    seen = icetGetStateBuffer(ICET_SI_CHECK_BUF, num_ranks);
    if (seen == NULL) return ICET_FALSE;
    memset(seen, 0, (size_t)num_ranks);
    for (i = 0; i < group_size; i++) {
        IceTInt rank = compose_group[i];
        if (rank < 0 || rank >= num_ranks || seen[rank]) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "Compose group entry %d is rank %d: not a"
                           " distinct rank of the %d processes.",
                           (int)i, (int)rank, (int)num_ranks);
            return ICET_FALSE;
        }
        seen[rank] = 1;
        if (rank == my_rank) found_me = ICET_TRUE;
    }
    if (!found_me) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Rank %d composes with a group it is not part of.",
                       (int)my_rank);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

IceTBoolean
icetSingleImageFirstCut(IceTEnum strategy,
                        IceTInt group_size,
                        IceTInt *num_parts,
                        IceTInt *eventual_parts,
                        IceTBoolean *interlace)
{
    if (strategy != ICET_SINGLE_IMAGE_STRATEGY_RADIXK || group_size < 2) {
        return ICET_FALSE;
    }
    return icetRadixkFirstCut(group_size, num_parts, eventual_parts,
                              interlace);
}

/* icetInvokeSingleImageStrategy, or with parts != NULL its variant for an
 * input already cut (icetInvokeSingleImageStrategyCut). */
static void invokeSingleImage(IceTEnum strategy,
                              const IceTInt *compose_group,
                              IceTInt group_size,
                              IceTInt image_dest,
                              IceTSparseImage input_image,
                              IceTSparseImage *parts,
                              IceTSizeType *offsets,
                              IceTSparseImage *result_image,
                              IceTSizeType *piece_offset)
{
    int index = find_single_image_strategy(strategy);

    if (result_image == NULL || piece_offset == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Single image strategy given no place for results.");
        return;
    }
    *result_image = icetSparseImageNull();
    *piece_offset = 0;
    if (index < 0) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Invalid single image strategy 0x%X.",
                       (unsigned)strategy);
        return;
    }
    if (icetSparseImageIsNull(input_image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Single image strategy given a null image.");
        return;
    }
    icetStrategySetLayered(icetSparseImageIsLayered(input_image));
    if (group_size == 0) {
        /* Nobody to composite with: every strategy gives a cleared
         * image, as automatic does. */
        icetAutomaticCompose(compose_group, 0, 0, input_image,
                             result_image, piece_offset);
        icetStrategySetLayered(ICET_FALSE);
        return;
    }
    if (group_size < 0 || compose_group == NULL
        || image_dest < 0 || image_dest >= group_size) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Bad compose group: %d ranks at %p, destination %d.",
                       (int)group_size, (const void *)compose_group,
                       (int)image_dest);
        icetStrategySetLayered(ICET_FALSE);
        return;
    }
    if (!groupValid(compose_group, group_size)) {
        icetStrategySetLayered(ICET_FALSE);
        return;
    }

    if (parts != NULL) {
        icetRadixkComposeCut(compose_group, group_size, image_dest,
                             input_image, parts, offsets, result_image,
                             piece_offset);
    } else {
        single_image_strategies[index].compose(compose_group, group_size,
                                               image_dest, input_image,
                                               result_image, piece_offset);
    }
    icetStrategySetLayered(ICET_FALSE);
}

void
icetInvokeSingleImageStrategy(IceTEnum strategy,
                              const IceTInt *compose_group,
                              IceTInt group_size,
                              IceTInt image_dest,
                              IceTSparseImage input_image,
                              IceTSparseImage *result_image,
                              IceTSizeType *piece_offset)
{
    invokeSingleImage(strategy, compose_group, group_size, image_dest,
                      input_image, NULL, NULL, result_image, piece_offset);
}

void
icetInvokeSingleImageStrategyCut(IceTEnum strategy,
                                 const IceTInt *compose_group,
                                 IceTInt group_size,
                                 IceTInt image_dest,
                                 IceTSparseImage whole,
                                 IceTSparseImage *parts,
                                 IceTSizeType *offsets,
                                 IceTSparseImage *result_image,
                                 IceTSizeType *piece_offset)
{
    if (strategy != ICET_SINGLE_IMAGE_STRATEGY_RADIXK || group_size < 2
        || parts == NULL || offsets == NULL) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "Only radix-k over two or"
                       " more ranks takes an input already cut.");
        return;
    }
    invokeSingleImage(strategy, compose_group, group_size, image_dest,
                      whole, parts, offsets, result_image, piece_offset);
}

/* ---- Multi-tile strategies --------------------------------------------- */

/* Names and ordering support are facts of the API. */
typedef IceTImage (*IceTTileComposeFunction)(void);

static const struct {
    IceTEnum strategy;
    const char *name;
    IceTBoolean supports_ordering;
    IceTTileComposeFunction compose;
} tile_strategies[] = {
    { ICET_STRATEGY_DIRECT,     "Direct",       ICET_TRUE,  icetDirectCompose },
    { ICET_STRATEGY_SEQUENTIAL, "Sequential",   ICET_TRUE,  icetSequentialCompose },
    { ICET_STRATEGY_SPLIT,      "Split",        ICET_FALSE, icetSplitCompose },
    { ICET_STRATEGY_REDUCE,     "Reduce",       ICET_TRUE,  icetReduceCompose },
    { ICET_STRATEGY_VTREE,      "Virtual Tree", ICET_FALSE, icetVtreeCompose },
};

#define NUM_TILE_STRATEGIES (sizeof(tile_strategies)/sizeof(tile_strategies[0]))

static int find_tile_strategy(IceTEnum strategy)
{
    size_t i;
    for (i = 0; i < NUM_TILE_STRATEGIES; i++) {
        if (tile_strategies[i].strategy == strategy) return (int)i;
    }
    return -1;
}

IceTBoolean
icetStrategyValid(IceTEnum strategy)
{
    return find_tile_strategy(strategy) >= 0 ? ICET_TRUE : ICET_FALSE;
}

const char *
icetStrategyNameFromEnum(IceTEnum strategy)
{
    int index = find_tile_strategy(strategy);
    if (index < 0) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid strategy 0x%X.",
                       (unsigned)strategy);
        return "<Invalid>";
    }
    return tile_strategies[index].name;
}

IceTBoolean
icetStrategySupportsOrdering(IceTEnum strategy)
{
    int index = find_tile_strategy(strategy);
    if (index < 0) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid strategy 0x%X.",
                       (unsigned)strategy);
        return ICET_FALSE;
    }
    return tile_strategies[index].supports_ordering;
}

IceTImage
icetInvokeStrategy(IceTEnum strategy)
{
    int index = find_tile_strategy(strategy);
    if (index < 0) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid strategy 0x%X.",
                       (unsigned)strategy);
        return icetImageNull();
    }
    return tile_strategies[index].compose();
}

/* ---- Layered images ---------------------------------------------------- */

/* Every strategy composites layered images: the single-image strategies
 * move, cut and combine images only through common.c, which handles both
 * kinds, the multi-tile ones through common.c and tile_exchange.c, which
 * size layered buffers and receives from the images themselves.  A
 * strategy added to a table must be checked with layered images
 * (doc/layered.md) before these answer for it. */
IceTBoolean
icetStrategySupportsLayeredImages(IceTEnum strategy)
{
    if (find_tile_strategy(strategy) < 0) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid strategy 0x%X.",
                       (unsigned)strategy);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

IceTBoolean
icetSingleImageStrategySupportsLayeredImages(IceTEnum strategy)
{
    if (find_single_image_strategy(strategy) < 0) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Invalid single image strategy 0x%X.",
                       (unsigned)strategy);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}
