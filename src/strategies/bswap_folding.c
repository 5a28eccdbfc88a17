/* bswap_folding.c - binary swap after folding the group to a power of two.
 *
 * With n = 2^b + x ranks, the first 2x ranks pair up as neighbours
 * (0,1), (2,3), ...: the second of each pair sends its whole image to the
 * first, which adds it behind its own.  The 2^b ranks left (pair fronts,
 * then the unpaired ranks) each hold an adjacent run of the group, in
 * order, and run plain binary swap.  Folded-away ranks end with empty
 * pieces.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <stddef.h>

void
icetBswapFoldingCompose(const IceTInt *compose_group,
                        IceTInt group_size,
                        IceTInt image_dest,
                        IceTSparseImage input_image,
                        IceTSparseImage *result_image,
                        IceTSizeType *piece_offset)
{
    IceTInt me = icetFindMyRankInGroup(compose_group, group_size);
    IceTSizeType total = icetSparseImageGetNumPixels(input_image);
    IceTInt bits = 0, swap_size, num_folded, my_pos, pos;
    IceTInt *swap_ranks;
    IceTBoolean interlaced;
    IceTCompositeChain chain;
    IceTSizeType offset = 0;

    (void)image_dest;  /* pieces stay spread; the caller collects */

    while ((group_size >> bits) > 1) bits++;
    swap_size = (IceTInt)1 << bits;
    num_folded = group_size - swap_size;

    /* Interlaced before folding: compositing is per pixel, so folding
     * interlaced images gives the interlaced composite. */
    icetChainInit(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                  icetStrategyMaybeInterlace(input_image, swap_size,
                                             &interlaced));

    /* Fold. */
    if (me < 2*num_folded) {
        if (me % 2 == 1) {
            icetStrategySendImage(chain.image, compose_group[me - 1],
                                  ICET_BSWAP_FOLD_TAG);
            *result_image = icetStrategyEmptyPiece();
            *piece_offset = 0;
            return;
        }
        icetChainAddBack(&chain, icetStrategyRecvImage(
            ICET_SI_RECEIVE_BUF_A, chain.image, compose_group[me + 1],
            ICET_BSWAP_FOLD_TAG));
        my_pos = me/2;
    } else {
        my_pos = me - num_folded;
    }

    /* Swap among the ranks left, by their position after folding. */
    swap_ranks = icetGetStateBuffer(ICET_SI_GROUP_RANKS_BUF,
                                    swap_size*(IceTSizeType)sizeof(IceTInt));
    if (swap_ranks == NULL) {
        *result_image = icetSparseImageNull();
        *piece_offset = 0;
        return;
    }
    for (pos = 0; pos < swap_size; pos++) {
        swap_ranks[pos] = compose_group[pos < num_folded ? 2*pos
                                                         : pos + num_folded];
    }
    icetChainLastStage(&chain);
    icetBswapRounds(&chain, swap_ranks, bits, my_pos, swap_size,
                    ICET_BSWAP_TAG, &offset);

    *result_image = chain.image;
    *piece_offset = interlaced
        ? icetGetInterlaceOffset(icetStrategyBitReverse(my_pos, bits),
                                 swap_size, total)
        : offset;
}
