/* tree.c - binary tree: pairs of neighbours composite whole images, level
 * by level, until one rank holds the image.
 *
 * At level L the members form blocks of 2^(L+1) positions; the holder of
 * each half block (the root if the half contains it, else its first
 * position) hands its image to the holder of the other half, which keeps
 * front and back in position order.  So any member count works (a half
 * block without a partner waits for the next level), and the image ends
 * on the root without a final transfer.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>

/* The member of [lo, hi) that holds the block's image. */
static IceTInt blockHolder(IceTInt lo, IceTInt hi, IceTInt root_pos)
{
    return (root_pos >= lo && root_pos < hi) ? root_pos : lo;
}

IceTBoolean icetTreeReduce(IceTCompositeChain *chain,
                           const IceTInt *ranks,
                           IceTInt count,
                           IceTInt my_pos,
                           IceTInt root_pos,
                           int tag)
{
    IceTInt span;   /* size of the half blocks merged at this level */
    int level = 0;
    const IceTBoolean last_stage = chain->last_stage;

    chain->last_stage = ICET_FALSE;

    for (span = 1; span < count; span *= 2, level++) {
        IceTInt start = my_pos - my_pos%(2*span);
        IceTInt mid = start + span;
        IceTInt end = (count - start > 2*span) ? start + 2*span : count;
        IceTInt front_holder, back_holder, receiver, sender;

        if (mid >= count) continue;  /* no partner block at this level */
        front_holder = blockHolder(start, mid, root_pos);
        back_holder = blockHolder(mid, end, root_pos);
        if (root_pos >= mid && root_pos < end) {
            receiver = back_holder;
            sender = front_holder;
        } else {
            receiver = front_holder;
            sender = back_holder;
        }

        if (my_pos == sender) {
            icetStrategySendImage(chain->image, ranks[receiver],
                                  tag + level);
            return ICET_FALSE;
        } else {
            IceTSparseImage received = icetStrategyRecvImage(
                ICET_SI_RECEIVE_BUF_A, chain->image, ranks[sender],
                tag + level);
            /* The top level's merge is the root's last. */
            if (last_stage && span >= count - span) {
                icetChainBlendNext(chain);
            }
            if (my_pos == front_holder) {
                icetChainAddBack(chain, received);
            } else {
                icetChainAddFront(chain, received);
            }
        }
        if (span > count/2) break;  /* span*2 would pass count */
    }
    return ICET_TRUE;
}

void
icetTreeCompose(const IceTInt *compose_group,
                IceTInt group_size,
                IceTInt image_dest,
                IceTSparseImage input_image,
                IceTSparseImage *result_image,
                IceTSizeType *piece_offset)
{
    IceTCompositeChain chain;
    IceTInt me = icetFindMyRankInGroup(compose_group, group_size);

    icetChainInit(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                  input_image);
    icetChainLastStage(&chain);
    *piece_offset = 0;
    if (icetTreeReduce(&chain, compose_group, group_size, me, image_dest,
                       ICET_TREE_TAG)) {
        *result_image = chain.image;
    } else {
        *result_image = icetStrategyEmptyPiece();
    }
}
