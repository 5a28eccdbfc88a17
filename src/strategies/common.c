/* common.c - moving, cutting and compositing sparse images for the
 * single-image strategies, and collecting their pieces on one rank.
 *
 * Images travel as sized messages (icetCommSendSized / RecvSized): the
 * receiver bounds every message by the largest image it expects, so a rank
 * that passed a wrong-sized image makes an error, not an overrun.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include "../ice-t/frame_state.h"
#include "../ice-t/layered_private.h"

#include <stddef.h>

/* ---- A running composite --------------------------------------------- */

void icetChainInit(IceTCompositeChain *chain,
                   IceTEnum pa,
                   IceTEnum pb,
                   IceTSparseImage start)
{
    chain->pnames[0] = pa;
    chain->pnames[1] = pb;
    chain->last = -1;
    chain->image = start;
    chain->last_stage = ICET_FALSE;
    chain->blend_next = ICET_FALSE;
    chain->cut_parts = NULL;
    chain->cut_offsets = NULL;
    chain->unchecked = ICET_FALSE;
}

void icetChainInitCut(IceTCompositeChain *chain,
                      IceTEnum pa,
                      IceTEnum pb,
                      IceTSparseImage whole,
                      IceTSparseImage *parts,
                      IceTSizeType *offsets)
{
    icetChainInit(chain, pa, pb, whole);
    chain->cut_parts = parts;
    chain->cut_offsets = offsets;
}

/* Layered images (doc/layered.md) go through the same steps; only their
 * buffers are sized from the images themselves (a layer count is not
 * known in advance) and their receives are not bounded.  Both facts are
 * the frame's (frame_state.h). */
void icetStrategySetLayered(IceTBoolean layered)
{
    IceTFrameState *frame = icetFrameState();
    if (frame != NULL) frame->si_layered = layered ? ICET_TRUE : ICET_FALSE;
}

void icetStrategySetBlendPieces(IceTBoolean blend)
{
    IceTFrameState *frame = icetFrameState();
    if (frame != NULL) frame->blend_pieces = blend ? ICET_TRUE : ICET_FALSE;
}

static IceTBoolean strategy_layered(void)
{
    const IceTFrameState *frame = icetFrameState();
    return frame != NULL && frame->si_layered;
}

static IceTBoolean blend_pieces(void)
{
    const IceTFrameState *frame = icetFrameState();
    return frame != NULL && frame->blend_pieces;
}

void icetChainBlendNext(IceTCompositeChain *chain)
{
    chain->blend_next = ICET_TRUE;
}

void icetChainLastStage(IceTCompositeChain *chain)
{
    chain->last_stage = ICET_TRUE;
}

/* Composites `added` in front of or behind chain->image.  A layered image
 * is checked run by run as the merge loads it where nothing checked it:
 * added with check_added, the chain's image if marked unchecked. */
static void chainComposite(IceTCompositeChain *chain,
                           IceTSparseImage added,
                           IceTBoolean in_front,
                           IceTBoolean check_added)
{
    int next = (chain->last == 0) ? 1 : 0;
    const IceTSparseImage front = in_front ? added : chain->image;
    const IceTSparseImage back = in_front ? chain->image : added;
    const IceTBoolean check_front = in_front ? check_added : chain->unchecked;
    const IceTBoolean check_back = in_front ? chain->unchecked : check_added;
    IceTSparseImage dest;
    if (chain->blend_next) {
        chain->blend_next = ICET_FALSE;
        if (blend_pieces() && icetSparseImageIsLayered(front)
            && icetSparseImageIsLayered(back)) {
            /* Null when this frame cannot: then merged as usual. */
            dest = icetSparseLayeredMergeBlendAlloc(front, back,
                                                    chain->pnames[next],
                                                    check_front, check_back);
            if (!icetSparseImageIsNull(dest)) {
                chain->last = next;
                chain->image = dest;
                chain->unchecked = ICET_FALSE;
                return;
            }
        }
    }
    if (icetSparseImageIsLayered(front) || icetSparseImageIsLayered(back)) {
        dest = icetSparseLayeredMergeAlloc(front, back, chain->pnames[next],
                                           check_front, check_back);
        if (icetSparseImageIsNull(dest)) return;
        chain->last = next;
        chain->image = dest;
        chain->unchecked = ICET_FALSE;
        return;
    }
    dest = icetGetStateBufferSparseImage(
        chain->pnames[next],
        icetSparseImageGetWidth(front),
        icetSparseImageGetHeight(front));
    if (icetSparseImageIsNull(dest)) return;
    icetCompressedCompressedComposite(front, back, dest);
    chain->last = next;
    chain->image = dest;
}

/* Images added by the strategies come from their receives, which checked
 * them (icetStrategyRecvImage), or from this rank: checking them again
 * would only cost.  icetStrategyExchangeParts adds what it received for
 * merges with the check. */
void icetChainAddFront(IceTCompositeChain *chain, IceTSparseImage front)
{
    chainComposite(chain, front, ICET_TRUE, ICET_FALSE);
}

void icetChainAddBack(IceTCompositeChain *chain, IceTSparseImage back)
{
    chainComposite(chain, back, ICET_FALSE, ICET_FALSE);
}

/* ---- Moving images ---------------------------------------------------- */

void icetStrategySendImage(IceTSparseImage image, int rank, int tag)
{
    IceTVoid *buffer;
    IceTSizeType size;
    icetSparseImagePackageForSend(image, &buffer, &size);
    icetCommSendSized(buffer, size, rank, tag);
}

/* Turns received bytes into an image with like's dimensions, or a cleared
 * one (after an error) if they are not such an image. */
/* Bound of a received image of like's size: layered images have none. */
static IceTSizeType receiveBound(IceTSparseImage like)
{
    if (icetSparseImageIsLayered(like)) return 0x7FFFFFFF;
    return icetSparseImageBufferSize(icetSparseImageGetWidth(like),
                                     icetSparseImageGetHeight(like));
}

/* A cleared image of like's size and kind in pname. */
static IceTSparseImage icetStrategyClearedImageIn(IceTEnum pname,
                                                  IceTSparseImage like)
{
    IceTSizeType width = icetSparseImageGetWidth(like);
    IceTSizeType height = icetSparseImageGetHeight(like);
    if (icetSparseImageIsLayered(like)) {
        return icetGetStateBufferSparseLayeredImage(pname, width, height, 0);
    }
    return icetGetStateBufferSparseImage(pname, width, height);
}

/* for_merge: the image goes into a merge and nowhere else
 * (icetSparseImageUnpackageForMerge). */
static IceTSparseImage unpackReceived(IceTEnum pname,
                                      IceTVoid *buffer,
                                      IceTSizeType num_bytes,
                                      IceTSparseImage like,
                                      int rank,
                                      IceTBoolean for_merge)
{
    IceTSizeType width = icetSparseImageGetWidth(like);
    IceTSizeType height = icetSparseImageGetHeight(like);
    IceTSparseImage image = icetSparseImageNull();

    if (buffer != NULL) {
        image = for_merge
              ? icetSparseImageUnpackageForMerge(buffer, num_bytes)
              : icetSparseImageUnpackageReceived(buffer, num_bytes);
    }
    if (icetSparseImageIsNull(image)) {
        /* Unpackage or the receive already raised the error. */
        return icetStrategyClearedImageIn(pname, like);
    }
    if (   icetSparseImageGetWidth(image) != width
        || icetSparseImageGetHeight(image) != height
        || icetSparseImageGetCompressedBufferSize(image) > num_bytes) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Image from rank %d is %dx%d, expected %dx%d"
                       " (do all ranks pass images of the same size?)",
                       rank,
                       (int)icetSparseImageGetWidth(image),
                       (int)icetSparseImageGetHeight(image),
                       (int)width, (int)height);
        return icetStrategyClearedImageIn(pname, like);
    }
    if (icetSparseImageIsLayered(image) != icetSparseImageIsLayered(like)) {
        icetRaiseError(ICET_INVALID_VALUE, "Image from rank %d is%s layered,"
                       " this rank's is%s.", rank,
                       icetSparseImageIsLayered(image) ? "" : " not",
                       icetSparseImageIsLayered(like) ? "" : " not");
        return icetStrategyClearedImageIn(pname, like);
    }
    return image;
}

static IceTSparseImage recvImage(IceTEnum pname,
                                 IceTSparseImage like,
                                 int rank,
                                 int tag,
                                 IceTBoolean for_merge)
{
    IceTSizeType max_bytes = receiveBound(like);
    IceTSizeType num_bytes = 0;
    IceTVoid *buffer = icetCommRecvSized(pname, rank, tag,
                                         max_bytes, &num_bytes);
    return unpackReceived(pname, buffer, num_bytes, like, rank, for_merge);
}

IceTSparseImage icetStrategyRecvImage(IceTEnum pname,
                                      IceTSparseImage like,
                                      int rank,
                                      int tag)
{
    return recvImage(pname, like, rank, tag, ICET_FALSE);
}

IceTSparseImage icetStrategySendRecvImage(IceTSparseImage send_image,
                                          int dest_rank,
                                          IceTEnum recv_pname,
                                          IceTSparseImage like,
                                          int src_rank,
                                          int tag)
{
    IceTVoid *send_buffer;
    IceTSizeType send_size;
    IceTSizeType max_bytes = receiveBound(like);
    IceTSizeType num_bytes = 0;
    IceTVoid *buffer;

    icetSparseImagePackageForSend(send_image, &send_buffer, &send_size);
    buffer = icetCommSendrecvSized(send_buffer, send_size, dest_rank, tag,
                                   recv_pname, src_rank, tag,
                                   max_bytes, &num_bytes);
    return unpackReceived(recv_pname, buffer, num_bytes, like, src_rank,
                          ICET_FALSE);
}

/* ---- Splitting -------------------------------------------------------- */

IceTBoolean icetStrategySplit(IceTSparseImage image,
                              IceTSizeType offset,
                              IceTInt num_parts,
                              IceTInt eventual_parts,
                              IceTSparseImage **parts,
                              IceTSizeType **offsets)
{
    return icetStrategySplitParts(image, offset, num_parts, eventual_parts,
                                  ICET_FALSE, parts, offsets);
}

IceTBoolean icetStrategySplitParts(IceTSparseImage image,
                                   IceTSizeType offset,
                                   IceTInt num_parts,
                                   IceTInt eventual_parts,
                                   IceTBoolean interlace,
                                   IceTSparseImage **parts,
                                   IceTSizeType **offsets)
{
    IceTSizeType part_pixels;
    IceTSizeType slot_bytes;
    IceTByte *slots;
    IceTInt i;

    *parts = icetGetStateBuffer(ICET_SI_PART_HANDLES_BUF,
                    (IceTSizeType)(num_parts*sizeof(IceTSparseImage)));
    *offsets = icetGetStateBuffer(ICET_SI_PART_OFFSETS_BUF,
                    (IceTSizeType)(num_parts*sizeof(IceTSizeType)));
    if (*parts == NULL || *offsets == NULL) return ICET_FALSE;
    if (num_parts < 2) {
        (*parts)[0] = image;
        (*offsets)[0] = offset;
        return ICET_TRUE;
    }
    if (interlace) eventual_parts = num_parts;
    if (icetSparseImageIsLayered(image)) {
        icetSparseImageSplitPartsAlloc(image, offset, num_parts,
                                       eventual_parts, interlace,
                                       ICET_SI_PARTS_BUF, *parts, *offsets);
        return icetSparseImageIsNull((*parts)[0]) ? ICET_FALSE : ICET_TRUE;
    }

    /* All parts in one buffer: their count has no bound (radix-k may use
     * a prime group size). Slots are 8-byte aligned for the headers. */
    part_pixels = icetSparseImageSplitPartitionNumPixels(
        icetSparseImageGetNumPixels(image), num_parts, eventual_parts);
    slots = icetStateBufferSlots(ICET_SI_PARTS_BUF,
                                 icetSparseImageBufferSize(part_pixels, 1),
                                 num_parts, &slot_bytes,
                                 "icetStrategySplitParts");
    if (slots == NULL) return ICET_FALSE;
    for (i = 0; i < num_parts; i++) {
        (*parts)[i] = icetSparseImageAssignBuffer(slots + i*slot_bytes,
                                                  part_pixels, 1);
    }
    icetSparseImageSplitParts(image, offset, num_parts, eventual_parts,
                              interlace, *parts, *offsets);
    return ICET_TRUE;
}

/* One round's messages, all posted before any is waited for, so that no
 * member waits on a partner that is itself still waiting on a third (the
 * lock step that pairwise send-receive steps make, which oversubscribed
 * ranks pay for in scheduler slices).
 *
 * Classic parts have a size bound (a part's pixel count), so each receive
 * is posted at once into its own slot, as one plain message: no probe, no
 * size header, the transfer may start as soon as the sender posts.
 * Layered parts have none: every send is posted, then the receives are
 * sized by probing in the order they are composited. */
typedef struct {
    IceTBoolean layered;
    IceTInt k;
    IceTSizeType bound;         /* classic: bytes of a receive slot */
    IceTByte *slots;            /* classic: k - 1 receive slots */
    IceTCommRequest *recvs;     /* classic: one per step */
    IceTCommRequest *sends;     /* all send requests */
    IceTInt *headers;           /* layered: one size header per step */
    int num_sends;
} IceTRoundMessages;

#define ICET_SI_ROUND_REQUESTS_BUF ICET_SI_STRATEGY_BUFFER_12

/* Posts the round: step s sends send_images[s] to to_ranks[s] and (classic)
 * receives from from_ranks[s], s = 1 .. k-1.  own is this member's part
 * (its size bounds the classic receives). */
static IceTBoolean roundPost(IceTRoundMessages *m,
                             IceTSparseImage own,
                             IceTInt k,
                             IceTSparseImage const *send_images,
                             const IceTInt *to_ranks,
                             const IceTInt *from_ranks,
                             int tag)
{
    IceTSizeType request_count = 0, bytes;
    IceTInt step;
    IceTByte *block;

    m->layered = icetSparseImageIsLayered(own);
    m->k = k;
    m->num_sends = 0;
    m->slots = NULL;
    m->recvs = NULL;
    m->headers = NULL;
    if (m->layered) {
        for (step = 1; step < k; step++) {
            IceTVoid *buffer;
            IceTSizeType size;
            icetSparseImagePackageForSend(send_images[step], &buffer, &size);
            request_count += icetCommIsendSizedCount(size);
        }
    } else {
        request_count = 2*(IceTSizeType)(k - 1);
    }
    bytes = request_count*(IceTSizeType)sizeof(IceTCommRequest)
        + (IceTSizeType)k*(IceTSizeType)sizeof(IceTInt);
    block = icetGetStateBuffer(ICET_SI_ROUND_REQUESTS_BUF, bytes);
    if (block == NULL) return ICET_FALSE;
    m->sends = (IceTCommRequest *)block;
    m->headers = (IceTInt *)(block
        + request_count*(IceTSizeType)sizeof(IceTCommRequest));

    if (!m->layered) {
        m->recvs = m->sends + (k - 1);
        m->slots = icetStateBufferSlots(ICET_SI_RECEIVE_BUF_A,
            icetSparseImageBufferSize(icetSparseImageGetNumPixels(own), 1),
            k - 1, &m->bound, "icetStrategyExchangeParts");
        if (m->slots == NULL) return ICET_FALSE;
        for (step = 1; step < k; step++) {
            m->recvs[step - 1] = icetCommIrecv(
                m->slots + (size_t)(step - 1)*(size_t)m->bound, m->bound,
                ICET_BYTE, from_ranks[step], tag);
        }
    }
    for (step = 1; step < k; step++) {
        IceTVoid *buffer;
        IceTSizeType size;
        icetSparseImagePackageForSend(send_images[step], &buffer, &size);
        if (m->layered) {
            m->num_sends += icetCommIsendSized(buffer, size, to_ranks[step],
                                               tag, &m->headers[step],
                                               m->sends + m->num_sends);
        } else {
            m->sends[m->num_sends++] = icetCommIsend(buffer, size, ICET_BYTE,
                                                     to_ranks[step], tag);
        }
    }
    return ICET_TRUE;
}

/* The image of step s (1 .. k-1), waited for or received now.  Layered
 * receives alternate two buffers: an image waits in its buffer for at most
 * one further receive.  Every image received here goes into one merge of
 * the chain, whose cursors check a layered image's counts run by run. */
static IceTSparseImage roundReceive(IceTRoundMessages *m,
                                    IceTInt step,
                                    IceTSparseImage like,
                                    int rank,
                                    int tag)
{
    IceTByte *buffer;
    IceTSizeType num_bytes;
    if (m->layered) {
        return recvImage((step % 2) ? ICET_SI_RECEIVE_BUF_A
                                    : ICET_SI_RECEIVE_BUF_B,
                         like, rank, tag, ICET_TRUE);
    }
    buffer = m->slots + (size_t)(step - 1)*(size_t)m->bound;
    num_bytes = icetCommWaitReceived(&m->recvs[step - 1], m->bound);
    return unpackReceived(ICET_SI_RECEIVE_BUF_B,
                          num_bytes >= 0 ? buffer : NULL, num_bytes, like,
                          rank, ICET_FALSE);
}

static void roundFinish(IceTRoundMessages *m)
{
    if (m->recvs != NULL) icetCommWaitall(m->k - 1, m->recvs);
    icetCommWaitall(m->num_sends, m->sends);
}

/* A round that ends the piece's compositing with k > 2 layered parts:
 * every part received first, then one pass merges and blends them all
 * (icetSparseLayeredMergeBlendManyAlloc) instead of a chain of merges that
 * write lists the next merge reads again.  The result is the same bytes
 * (the merged order of fragments is one whatever the order of merges).
 * The receives need k - 1 buffers at once: the chain's behind buffers are
 * free for it here. */
#define ICET_SI_MANY_RECEIVE_MAX (ICET_MERGE_MANY_MAX - 1)

static IceTBoolean roundMergeMany(IceTCompositeChain *chain,
                                  IceTRoundMessages *m,
                                  IceTSparseImage own,
                                  IceTInt k,
                                  const IceTInt *from,
                                  int tag)
{
    static const IceTEnum pnames[ICET_SI_MANY_RECEIVE_MAX] = {
        ICET_SI_RECEIVE_BUF_A, ICET_SI_RECEIVE_BUF_B, ICET_SI_BEHIND_BUF_A
    };
    IceTSparseImage all[ICET_SI_MANY_RECEIVE_MAX + 1];
    IceTSparseImage merged;
    int next = (chain->last == 0) ? 1 : 0;
    IceTInt step;

    if (!m->layered || k < 3 || k > ICET_MERGE_MANY_MAX || !blend_pieces()
        || !icetLayeredMergeBlendManyFits(own)) {
        return ICET_FALSE;
    }
    all[0] = own;
    for (step = 1; step < k; step++) {
        all[step] = recvImage(pnames[step - 1], own, from[step], tag,
                              ICET_TRUE);
    }
    merged = icetSparseLayeredMergeBlendManyAlloc(all, k,
                                                  chain->pnames[next],
                                                  chain->unchecked);
    if (!icetSparseImageIsNull(merged)) {
        chain->last = next;
        chain->image = merged;
    }   /* else inputs that do not match (raised): the piece stays own, as
         * after a failed merge of the chain */
    return ICET_TRUE;
}

void icetStrategyExchangeParts(IceTCompositeChain *chain,
                               const IceTInt *ranks,
                               IceTInt k,
                               IceTInt my_index,
                               IceTInt eventual_parts,
                               IceTBoolean interlace,
                               int tag,
                               IceTSizeType *offset)
{
    IceTSparseImage *parts;
    IceTSizeType *offsets;
    IceTSparseImage own;
    IceTCompositeChain behind;
    IceTBoolean have_behind = ICET_FALSE;
    const IceTBoolean last_stage = chain->last_stage;
    IceTRoundMessages messages;
    IceTSparseImage send_images[ICET_STRATEGY_MAX_GROUP] = { { NULL } };
    IceTInt to_ranks[ICET_STRATEGY_MAX_GROUP] = { 0 };
    IceTInt from_ranks[ICET_STRATEGY_MAX_GROUP] = { 0 };
    IceTSparseImage *sends = send_images;
    IceTInt *to = to_ranks, *from = from_ranks;
    IceTInt step;

    chain->last_stage = ICET_FALSE;
    if (k > ICET_STRATEGY_MAX_GROUP) {
        /* A prime group beyond the stack arrays: state buffer for them. */
        IceTByte *block = icetGetStateBuffer(ICET_SI_STRATEGY_BUFFER_15,
            (IceTSizeType)k*(IceTSizeType)(sizeof(IceTSparseImage)
                                           + 2*sizeof(IceTInt)));
        if (block == NULL) return;
        sends = (IceTSparseImage *)block;
        to = (IceTInt *)(block + (size_t)k*sizeof(IceTSparseImage));
        from = to + k;
    }
    for (step = 1; step < k; step++) {
        to[step] = ranks[(my_index + step) % k];
        from[step] = ranks[(my_index + k - step) % k];
    }

    /* Every part is copied out: cutting part 0 in place walks its runs
     * twice (a skip, then the rewrite) and measured slower than one copy.
     * Better still, the frame encodes straight into the first cut. */
    if (chain->cut_parts != NULL) {
        /* Encoded straight into this cut (icetChainInitCut). */
        parts = chain->cut_parts;
        offsets = chain->cut_offsets;
        chain->cut_parts = NULL;
        chain->cut_offsets = NULL;
    } else if (!icetStrategySplitParts(chain->image, *offset, k,
                                       eventual_parts, interlace, &parts,
                                       &offsets)) {
        /* Out of memory (already raised): still trade, with empty images,
         * so that the partners do not wait forever. */
        for (step = 1; step < k; step++) {
            sends[step] = icetStrategyEmptyPiece();
        }
        if (roundPost(&messages, chain->image, k, sends, to, from, tag)) {
            for (step = 1; step < k; step++) {
                roundReceive(&messages, step, chain->image, from[step], tag);
            }
            roundFinish(&messages);
        }
        return;
    }
    own = parts[my_index];
    *offset = offsets[my_index];
    chain->image = own;
    chain->unchecked = ICET_FALSE;
    for (step = 1; step < k; step++) {
        sends[step] = parts[(my_index + step) % k];
    }
    if (!roundPost(&messages, own, k, sends, to, from, tag)) return;
    if (last_stage && roundMergeMany(chain, &messages, own, k, from, tag)) {
        roundFinish(&messages);
        return;
    }

    /* Step s brings the member s places behind in the ring.  The images in
     * front come nearest first and are added to the front of the chain;
     * the ones behind come farthest first and build their own chain, added
     * at the end.  The order is fixed (not arrival order), so the result
     * does not depend on timing. */
    for (step = 1; step < k; step++) {
        IceTInt source = (my_index + k - step) % k;
        IceTSparseImage received = roundReceive(&messages, step, own,
                                                from[step], tag);
        if (source < my_index) {
            /* The last image in front is the last merge unless some
             * arrived behind. */
            if (last_stage && step == k - 1 && !have_behind) {
                icetChainBlendNext(chain);
            }
            chainComposite(chain, received, ICET_TRUE, messages.layered);
        } else if (!have_behind) {
            icetChainInit(&behind, ICET_SI_BEHIND_BUF_A,
                          ICET_SI_BEHIND_BUF_B, received);
            behind.unchecked = messages.layered;
            have_behind = ICET_TRUE;
        } else {
            chainComposite(&behind, received, ICET_TRUE, messages.layered);
        }
    }
    if (have_behind) {
        if (last_stage) icetChainBlendNext(chain);
        chainComposite(chain, behind.image, ICET_FALSE, behind.unchecked);
    }
    roundFinish(&messages);
}

/* ---- Results ---------------------------------------------------------- */

IceTImage icetStrategyCollectImage(IceTEnum pname,
                                   IceTSizeType width,
                                   IceTSizeType height,
                                   IceTBoolean layered)
{
    IceTImage image = icetGetStateBufferImage(pname, width, height);
    /* (Layered sparse images exist in BLEND mode only.) */
    if (layered) icetImageAdjustForOutput(image);
    return image;
}

IceTSparseImage icetStrategyEmptyPiece(void)
{
    return icetStrategyClearedImage(0, 0);
}

IceTSparseImage icetStrategyClearedImage(IceTSizeType width,
                                         IceTSizeType height)
{
    if (strategy_layered()) {
        return icetGetStateBufferSparseLayeredImage(ICET_SI_EMPTY_BUF, width,
                                                    height, 0);
    }
    return icetGetStateBufferSparseImage(ICET_SI_EMPTY_BUF, width, height);
}

IceTSparseImage icetStrategyMaybeInterlace(IceTSparseImage image,
                                           IceTInt eventual_parts,
                                           IceTBoolean *interlaced)
{
    IceTSparseImage out;
    *interlaced = ICET_FALSE;
    /* Two parts interlace to the same order (block 1 stays block 1, the
     * bit reversal of one bit): nothing to copy. */
    if (eventual_parts <= 2 || !icetIsEnabled(ICET_INTERLACE_IMAGES)) {
        return image;
    }
    if (icetSparseImageIsLayered(image)) {
        out = icetSparseImageInterlaceAlloc(image, eventual_parts,
                                            ICET_SI_INTERLACE_SCRATCH_BUF,
                                            ICET_SI_INTERLACED_BUF);
        if (icetSparseImageIsNull(out)) return image;
        *interlaced = ICET_TRUE;
        return out;
    }
    out = icetGetStateBufferSparseImage(ICET_SI_INTERLACED_BUF,
                                        icetSparseImageGetWidth(image),
                                        icetSparseImageGetHeight(image));
    if (icetSparseImageIsNull(out)) return image;
    icetSparseImageInterlace(image, eventual_parts,
                             ICET_SI_INTERLACE_SCRATCH_BUF, out);
    *interlaced = ICET_TRUE;
    return out;
}

IceTInt icetStrategyMagicK(void)
{
    IceTInt magic_k = 0;
    icetGetIntegerv(ICET_MAGIC_K, &magic_k); /* > 1, set at context creation */
    /* Groups of one would never finish; treat nonsense as the smallest. */
    return magic_k < 2 ? 2 : magic_k;
}

IceTInt icetStrategyMaxSplit(void)
{
    IceTInt max_split = 0;
    icetGetIntegerv(ICET_MAX_IMAGE_SPLIT, &max_split);
    /* 0 and 1 both mean "never split". */
    return max_split < 1 ? 1 : max_split;
}

IceTInt icetStrategyBitReverse(IceTInt value, IceTInt num_bits)
{
    IceTInt result = 0;
    IceTInt bit;
    for (bit = 0; bit < num_bits; bit++) {
        result = (result << 1) | ((value >> bit) & 1);
    }
    return result;
}

/* ---- Collecting ------------------------------------------------------- */

#define ICET_COLLECT_BLENDED_BUF ICET_STRATEGY_COMMON_BUF_1

/* Checks a piece against the result image and decodes it there. */
static IceTBoolean collectPiece(IceTSparseImage image,
                                IceTSizeType offset,
                                IceTSizeType count,
                                IceTInt member,
                                IceTImage result_image)
{
    IceTSizeType total = icetImageGetNumPixels(result_image);
    if (   icetSparseImageGetNumPixels(image) != count
        || offset < 0 || offset > total - count) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Piece of %d pixels at %d from member %d does"
                       " not fit an image of %d pixels",
                       (int)icetSparseImageGetNumPixels(image),
                       (int)offset, (int)member, (int)total);
        return ICET_FALSE;
    }
    icetDecompressSubImage(image, offset, result_image);
    return ICET_TRUE;
}

/* The collect timer covers the messages only: decompressing runs the
 * compress timer, and phase timers do not nest.  A layered piece is
 * blended by the rank that owns it (doc/layered.md): the others send
 * classic pieces, and the destination decodes its own piece directly,
 * before it waits for theirs (same blend, same bits). */
void icetSingleImageCollect(const IceTInt *compose_group,
                            IceTInt group_size,
                            IceTInt image_dest,
                            const IceTSparseImage piece,
                            IceTSizeType piece_offset,
                            IceTImage result_image)
{
    IceTInt me = icetFindMyRankInGroup(compose_group, group_size);
    IceTSizeType num_pixels = icetSparseImageGetNumPixels(piece);
    const IceTBoolean layered = icetSparseImageIsLayered(piece);
    IceTSizeType total, covered = 0, max_bytes;
    IceTBoolean failed = ICET_FALSE;
    IceTInt member;

    if (me < 0 || image_dest < 0 || image_dest >= group_size) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Bad collect: member %d, destination %d of %d",
                       (int)me, (int)image_dest, (int)group_size);
        return;
    }

    if (me != image_dest) {
        /* Where the piece goes, then (if not empty) the piece. */
        IceTSparseImage send = piece;
        IceTInt header[2];
        if (layered && num_pixels > 0) {
            send = icetSparseLayeredBlend(piece, ICET_COLLECT_BLENDED_BUF);
            if (icetSparseImageIsNull(send)) num_pixels = 0; /* raised */
        }
        header[0] = piece_offset;
        header[1] = num_pixels;
        icetTimingCollectBegin();
        icetCommSend(header, 2, ICET_INT, compose_group[image_dest],
                     ICET_COLLECT_TAG);
        if (num_pixels > 0) {
            icetStrategySendImage(send, compose_group[image_dest],
                                  ICET_COLLECT_TAG + 1);
        }
        icetTimingCollectEnd();
        return;
    }

    total = icetImageGetNumPixels(result_image);
    if (num_pixels > 0) {
        if (collectPiece(piece, piece_offset, num_pixels, me,
                         result_image)) {
            covered += num_pixels;
        } else {
            failed = ICET_TRUE;
        }
    }
    /* Bounded by the whole image in the pieces' format, so a bad header
     * cannot make us allocate more than the image needs. */
    if (layered) {
        IceTInt64 bound = icetBlendedImageBound64(total,
            icetSparseImageGetColorFormat(piece));
        max_bytes = bound > 0x7FFFFFFF ? 0x7FFFFFFF : (IceTSizeType)bound;
    } else {
        max_bytes = icetSparseImageBufferSize(total, 1);
    }
    for (member = 0; member < group_size; member++) {
        IceTSparseImage image;
        IceTInt header[2] = { 0, 0 };
        IceTVoid *buffer = NULL;
        IceTSizeType num_bytes = 0;
        if (member == me) continue;
        icetTimingCollectBegin();
        icetCommRecv(header, 2, ICET_INT, compose_group[member],
                     ICET_COLLECT_TAG);
        if (header[1] > 0) {
            buffer = icetCommRecvSized(
                ICET_STRATEGY_COMMON_BUF_0, compose_group[member],
                ICET_COLLECT_TAG + 1, max_bytes, &num_bytes);
        }
        icetTimingCollectEnd();
        if (header[1] <= 0) continue;
        image = buffer != NULL
              ? icetSparseImageUnpackageReceived(buffer, num_bytes)
              : icetSparseImageNull();
        if (!icetSparseImageIsNull(image)
            && collectPiece(image, header[0], header[1], member,
                            result_image)) {
            covered += header[1];
        } else {
            failed = ICET_TRUE;   /* raised by the receive or the checks */
        }
    }
    if (covered != total && !failed) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "Collected pieces cover %d of %d pixels",
                       (int)covered, (int)total);
    }
    if (covered != total || failed) {
        /* No pixel is left as an earlier frame wrote it: the image after
         * an error is background. */
        icetClearImage(result_image);
    }
}
