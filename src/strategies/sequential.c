/* sequential.c - the SEQUENTIAL strategy: the tiles one after another,
 * each composited by every rank with the single-image strategy and then
 * collected on the tile's display rank.
 *
 * Per tile: compress this rank's image of the tile, composite it with the
 * compose group (the composite order if ordered compositing is on, else
 * rank order), and gather the pieces on the display rank.  Without
 * ICET_COLLECT_IMAGES (one tile only) each rank keeps its piece, and
 * ICET_VALID_PIXELS_OFFSET/NUM say where it is in the returned image.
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
#include "../ice-t/frame_private.h"

#include <stddef.h>

#define SEQUENTIAL_RESULT_BUF ICET_STRATEGY_BUFFER_0
#define SEQUENTIAL_GROUP_BUF  ICET_STRATEGY_BUFFER_1

/* The compose group: ranks front-most first. */
static const IceTInt *compose_group(IceTInt rank_count)
{
    IceTBoolean supports_ordering = ICET_FALSE;
    IceTInt *group;
    IceTInt i;

    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &supports_ordering);
    if (icetIsEnabled(ICET_ORDERED_COMPOSITE) && supports_ordering) {
        return icetUnsafeStateGetInteger(ICET_COMPOSITE_ORDER);
    }
    group = icetGetStateBuffer(SEQUENTIAL_GROUP_BUF,
                        (IceTSizeType)(sizeof(IceTInt)*(size_t)rank_count));
    if (group == NULL) return NULL;
    for (i = 0; i < rank_count; i++) group[i] = i;
    return group;
}

IceTImage icetSequentialCompose(void)
{
    IceTInt tile_count = 0, rank_count = 0, rank = 0;
    IceTEnum si_strategy = ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC;
    IceTBoolean collect = icetIsEnabled(ICET_COLLECT_IMAGES);
    IceTBoolean correct = ICET_FALSE;
    const IceTInt *group;
    const IceTInt *tiles;
    const IceTInt *displays;
    IceTImage result = icetImageNull();
    IceTInt tile;

    icetGetIntegerv(ICET_NUM_TILES, &tile_count);
    icetGetIntegerv(ICET_NUM_PROCESSES, &rank_count);
    icetGetIntegerv(ICET_RANK, &rank);
    icetGetEnumv(ICET_SINGLE_IMAGE_STRATEGY, &si_strategy);
    icetGetBooleanv(ICET_NEED_BACKGROUND_CORRECTION, &correct);
    group = compose_group(rank_count);
    if (group == NULL) return result;
    if (!collect && tile_count > 1) {
        icetRaiseWarning(ICET_INVALID_OPERATION, "The sequential strategy"
                         " collects the images of"
                         " several tiles even without ICET_COLLECT_IMAGES.");
        collect = ICET_TRUE;
    }
    tiles = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    displays = icetUnsafeStateGetInteger(ICET_DISPLAY_NODES);
    icetTileSetValidPixels(-1, 0, 0);

    for (tile = 0; tile < tile_count; tile++) {
        const IceTInt width = tiles[4*tile + 2];
        const IceTInt height = tiles[4*tile + 3];
        const IceTInt display = displays[tile];
        IceTInt dest = icetFindRankInGroup(group, rank_count, display);
        IceTSparseImage input;
        IceTSparseImage piece;
        IceTSizeType offset = 0;
        IceTSizeType num_pixels;
        IceTSparseImage *cut_parts = NULL;
        IceTSizeType *cut_offsets = NULL;
        IceTInt num_parts = 0, eventual = 0;
        IceTBoolean interlace = ICET_FALSE;

        /* Encoded straight into the strategy's first cut where it takes
         * one: no whole encoding to be cut again. */
        if (dest >= 0
            && icetSingleImageFirstCut(si_strategy, rank_count, &num_parts,
                                       &eventual, &interlace)) {
            cut_parts = icetGetStateBuffer(ICET_SI_PART_HANDLES_BUF,
                (IceTSizeType)(num_parts*sizeof(IceTSparseImage)));
            cut_offsets = icetGetStateBuffer(ICET_SI_PART_OFFSETS_BUF,
                (IceTSizeType)(num_parts*sizeof(IceTSizeType)));
        }
        if (cut_parts != NULL && cut_offsets != NULL) {
            IceTSizeType *sizes = icetGetStateBuffer(ICET_SI_CHECK_BUF,
                (IceTSizeType)(num_parts*sizeof(IceTSizeType)));
            input = sizes == NULL ? icetSparseImageNull()
                : icetGetCompressedTileImageParts(tile, num_parts, eventual,
                      interlace, ICET_SI_PARTS_BUF, cut_parts, cut_offsets,
                      sizes);
        } else {
            cut_parts = NULL;
            input = icetGetCompressedTileImage(tile);
        }

        if (icetSparseImageIsNull(input) || dest < 0) {
            icetRaiseError(ICET_SANITY_CHECK_FAIL,
                           "No image or no display rank for tile %d.",
                           (int)tile);
            return icetImageNull();
        }
        /* Collected pieces are blended first: their last merges may
         * blend (common.h). */
        icetStrategySetBlendPieces(collect);
        if (cut_parts != NULL) {
            icetInvokeSingleImageStrategyCut(si_strategy, group, rank_count,
                                             dest, input, cut_parts,
                                             cut_offsets, &piece, &offset);
        } else {
            icetInvokeSingleImageStrategy(si_strategy, group, rank_count,
                                          dest, input, &piece, &offset);
        }
        icetStrategySetBlendPieces(ICET_FALSE);
        num_pixels = icetSparseImageGetNumPixels(piece);

        if (collect) {
            IceTImage tile_image = icetImageNull();
            if (rank == display) {
                tile_image = icetStrategyCollectImage(
                    SEQUENTIAL_RESULT_BUF, width, height,
                    icetSparseImageIsLayered(input));
            }
            icetSingleImageCollect(group, rank_count, dest, piece, offset,
                                   tile_image);
            if (rank == display) {
                if (correct) {
                    icetTimingBlendBegin();
                    icetImageCorrectBackground(tile_image);
                    icetTimingBlendEnd();
                }
                icetTileSetValidPixels(tile, 0, width*height);
                result = tile_image;
            }
        } else {
            /* One tile: keep the piece where it belongs; the rest of the
             * image is undefined. */
            result = icetGetStateBufferImage(SEQUENTIAL_RESULT_BUF,
                                             width, height);
            if (num_pixels > 0 && !icetImageIsNull(result)) {
                if (correct) {
                    icetDecompressSubImageCorrectBackground(piece, offset,
                                                            result);
                } else {
                    icetDecompressSubImage(piece, offset, result);
                }
                icetTileSetValidPixels(tile, offset, num_pixels);
            }
        }
    }
    return result;
}
