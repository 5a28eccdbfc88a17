/* bswap.c - binary swap.
 *
 * In round r every rank trades half of its piece with the rank whose
 * position differs in bit r, so after log2(n) rounds each of n = 2^b ranks
 * holds the finished 1/n of the image.  Partners of round r hold adjacent
 * runs of the group, which keeps blending in order.
 *
 * Other group sizes are cut into power-of-two subgroups, largest first
 * (13 = 8 + 4 + 1).  Each subgroup swaps on its own, cutting the image
 * where the largest one does; then every smaller subgroup cuts its pieces
 * to the largest one's partitions and sends them there, and each rank of
 * the largest subgroup adds them behind its own piece, subgroup by
 * subgroup.  Ranks outside the largest subgroup end with empty pieces.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>

void icetBswapRounds(IceTCompositeChain *chain,
                     const IceTInt *ranks,
                     IceTInt num_rounds,
                     IceTInt my_pos,
                     IceTInt eventual_parts,
                     int tag,
                     IceTSizeType *offset)
{
    const IceTBoolean last_stage = chain->last_stage;
    IceTInt round;
    chain->last_stage = ICET_FALSE;
    for (round = 0; round < num_rounds; round++) {
        IceTInt bit = (IceTInt)1 << round;
        IceTInt pair[2];
        pair[0] = ranks[my_pos & ~bit];   /* front half of the pair */
        pair[1] = ranks[my_pos | bit];
        if (last_stage && round == num_rounds - 1) {
            icetChainLastStage(chain);
        }
        icetStrategyExchangeParts(chain, pair, 2, (my_pos & bit) ? 1 : 0,
                                  eventual_parts >> round, ICET_FALSE,
                                  tag + round, offset);
    }
}

/* floor(log2(n)) for n >= 1. */
static IceTInt floorLog2(IceTInt n)
{
    IceTInt bits = 0;
    while ((n >> bits) > 1) bits++;
    return bits;
}

void
icetBswapCompose(const IceTInt *compose_group,
                 IceTInt group_size,
                 IceTInt image_dest,
                 IceTSparseImage input_image,
                 IceTSparseImage *result_image,
                 IceTSizeType *piece_offset)
{
    IceTInt me = icetFindMyRankInGroup(compose_group, group_size);
    IceTInt main_bits = floorLog2(group_size);
    IceTInt main_size = (IceTInt)1 << main_bits;
    IceTSizeType total = icetSparseImageGetNumPixels(input_image);
    IceTInt sub_start = 0, sub_bits, my_pos;
    IceTBoolean interlaced;
    IceTCompositeChain chain;
    IceTSizeType offset = 0;

    (void)image_dest;  /* pieces stay spread; the caller collects */

    /* Find my subgroup: bit b of group_size is a subgroup of 2^b ranks. */
    for (sub_bits = main_bits; sub_bits > 0; sub_bits--) {
        if (!(group_size & ((IceTInt)1 << sub_bits))) continue;
        if (me < sub_start + ((IceTInt)1 << sub_bits)) break;
        sub_start += (IceTInt)1 << sub_bits;
    }
    my_pos = me - sub_start;

    icetChainInit(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                  icetStrategyMaybeInterlace(input_image, main_size,
                                             &interlaced));
    if (group_size == main_size) icetChainLastStage(&chain);
    icetBswapRounds(&chain, compose_group + sub_start, sub_bits, my_pos,
                    main_size, ICET_BSWAP_TAG, &offset);

    if (sub_start == 0) {
        /* Largest subgroup: add the smaller subgroups' parts of my
         * partition behind mine, nearest subgroup first. */
        IceTInt partition = icetStrategyBitReverse(my_pos, main_bits);
        IceTInt from_start = main_size;
        IceTInt bits;
        for (bits = main_bits - 1; bits >= 0; bits--) {
            IceTInt sender;
            if (!(group_size & ((IceTInt)1 << bits))) continue;
            sender = icetStrategyBitReverse(partition >> (main_bits - bits),
                                            bits);
            /* The smallest subgroup's part is the last merge. */
            if (((IceTInt)1 << bits) == (group_size & -group_size)) {
                icetChainBlendNext(&chain);
            }
            icetChainAddBack(&chain, icetStrategyRecvImage(
                ICET_SI_RECEIVE_BUF_A, chain.image,
                compose_group[from_start + sender],
                ICET_BSWAP_MERGE_TAG + bits));
            from_start += (IceTInt)1 << bits;
        }
        *result_image = chain.image;
        *piece_offset = interlaced
            ? icetGetInterlaceOffset(partition, main_size, total) : offset;
    } else {
        /* Smaller subgroup: my piece spans 2^extra of the largest
         * subgroup's partitions; cut it there and send each part to its
         * holder. */
        IceTInt extra = main_bits - sub_bits;
        IceTInt num_parts = (IceTInt)1 << extra;
        IceTInt first = icetStrategyBitReverse(my_pos, sub_bits) << extra;
        IceTSparseImage *parts;
        IceTSizeType *offsets;
        IceTInt j;
        IceTBoolean split = icetStrategySplit(chain.image, offset, num_parts,
                                              num_parts, &parts, &offsets);
        for (j = 0; j < num_parts; j++) {
            IceTInt holder = icetStrategyBitReverse(first + j, main_bits);
            /* After a failed split (raised already) the holders get empty
             * images rather than waiting forever. */
            icetStrategySendImage(split ? parts[j] : icetStrategyEmptyPiece(),
                                  compose_group[holder],
                                  ICET_BSWAP_MERGE_TAG + sub_bits);
        }
        *result_image = icetStrategyEmptyPiece();
        *piece_offset = 0;
    }
}
