/* common.h - what the single-image strategies share (private to
 * src/strategies).
 *
 * Every strategy composites contiguous runs of compose-group members in
 * group order, front image first, so BLEND is ordered and Z_BUFFER ties
 * resolve the same way whatever the strategy: all pixel combination
 * happens in icetCompressedCompressedComposite(front, back, dest).
 *
 * Scratch state buffers (contents live for one invocation):
 *   ICET_SI_STRATEGY_BUFFER_0      interlace scratch
 *   ICET_SI_STRATEGY_BUFFER_1      the interlaced input image
 *   ICET_SI_STRATEGY_BUFFER_2      parts cut from this rank's piece
 *   ICET_SI_STRATEGY_BUFFER_3      handles of those parts
 *   ICET_SI_STRATEGY_BUFFER_4      offsets of those parts
 *   ICET_SI_STRATEGY_BUFFER_5, 6   received images (used alternately)
 *   ICET_SI_STRATEGY_BUFFER_7, 8   this rank's running composite
 *   ICET_SI_STRATEGY_BUFFER_9, 10  composite of images behind this rank's
 *   ICET_SI_STRATEGY_BUFFER_11     ranks of a round's group or set
 *   ICET_SI_STRATEGY_BUFFER_13     empty and cleared results
 *   ICET_SI_STRATEGY_BUFFER_14     argument checks (select.c)
 *   ICET_SI_STRATEGY_BUFFER_12     requests of a round's messages
 *   ICET_SI_STRATEGY_BUFFER_15     a round's peers (groups of more than
 *                                  ICET_STRATEGY_MAX_GROUP)
 * icetSingleImageCollect uses ICET_STRATEGY_COMMON_BUF_0 (received
 * pieces).
 */

#ifndef ICET_STRATEGY_COMMON_H
#define ICET_STRATEGY_COMMON_H

#include <IceT.h>
#include <IceTDevImage.h>

#define ICET_SI_INTERLACE_SCRATCH_BUF  ICET_SI_STRATEGY_BUFFER_0
#define ICET_SI_INTERLACED_BUF         ICET_SI_STRATEGY_BUFFER_1
#define ICET_SI_PARTS_BUF              ICET_SI_STRATEGY_BUFFER_2
#define ICET_SI_PART_HANDLES_BUF       ICET_SI_STRATEGY_BUFFER_3
#define ICET_SI_PART_OFFSETS_BUF       ICET_SI_STRATEGY_BUFFER_4
#define ICET_SI_RECEIVE_BUF_A          ICET_SI_STRATEGY_BUFFER_5
#define ICET_SI_RECEIVE_BUF_B          ICET_SI_STRATEGY_BUFFER_6
#define ICET_SI_RESULT_BUF_A           ICET_SI_STRATEGY_BUFFER_7
#define ICET_SI_RESULT_BUF_B           ICET_SI_STRATEGY_BUFFER_8
#define ICET_SI_BEHIND_BUF_A           ICET_SI_STRATEGY_BUFFER_9
#define ICET_SI_BEHIND_BUF_B           ICET_SI_STRATEGY_BUFFER_10
#define ICET_SI_GROUP_RANKS_BUF        ICET_SI_STRATEGY_BUFFER_11
#define ICET_SI_EMPTY_BUF              ICET_SI_STRATEGY_BUFFER_13
#define ICET_SI_CHECK_BUF              ICET_SI_STRATEGY_BUFFER_14

/* Message tags: a block per strategy, the round number is added. */
#define ICET_BSWAP_TAG          0x2100
#define ICET_BSWAP_MERGE_TAG    0x2140
#define ICET_BSWAP_FOLD_TAG     0x2180
#define ICET_TREE_TAG           0x2200
#define ICET_RADIXK_TAG         0x2300
#define ICET_RADIXK_TAIL_TAG    0x2340
#define ICET_RADIXKR_TAG        0x2400
#define ICET_RADIXKR_FOLD_TAG   0x2440
#define ICET_RADIXKR_TAIL_TAG   0x2480
#define ICET_COLLECT_TAG        0x2500

/* Rounds never exceed the bits of a group size. */
#define ICET_STRATEGY_MAX_ROUNDS 32
/* Round groups up to this size keep their peers on the stack. */
#define ICET_STRATEGY_MAX_GROUP 64

/* ---- A running composite --------------------------------------------- */

/* This rank's current image and the two buffers its composites go to.
 * Each composite writes the buffer not written last, so the running
 * image is never overwritten by the composite that reads it. */
typedef struct {
    IceTEnum pnames[2];
    int last;               /* index into pnames written last, -1 if none */
    IceTSparseImage image;  /* the running result */
    IceTBoolean last_stage; /* see icetChainLastStage */
    IceTBoolean blend_next; /* see icetChainBlendNext */
    IceTSparseImage *cut_parts;   /* see icetChainInitCut */
    IceTSizeType *cut_offsets;
    IceTBoolean unchecked;  /* image is a layered image received for a
                               merge, whose runs nothing checked yet */
} IceTCompositeChain;

/* start must not live in pa or pb (the input, a part, a received image). */
void icetChainInit(IceTCompositeChain *chain,
                   IceTEnum pa,
                   IceTEnum pb,
                   IceTSparseImage start);
/* A chain whose image comes already cut for its first exchange: parts and
 * offsets are what icetStrategySplitParts would give for that exchange
 * (the frame encoded the tile straight into them, in ICET_SI_PARTS_BUF,
 * ICET_SI_PART_HANDLES_BUF and ICET_SI_PART_OFFSETS_BUF), and whole (a
 * cleared image of the full size) stands for the image they cut. */
void icetChainInitCut(IceTCompositeChain *chain,
                      IceTEnum pa,
                      IceTEnum pb,
                      IceTSparseImage whole,
                      IceTSparseImage *parts,
                      IceTSizeType *offsets);
/* chain = front over chain. */
void icetChainAddFront(IceTCompositeChain *chain, IceTSparseImage front);
/* chain = chain over back. */
void icetChainAddBack(IceTCompositeChain *chain, IceTSparseImage back);

/* Layered pieces blended as they are made.  A piece is blended (its
 * fragments composited, front-most on top) once all of its fragments are
 * on its rank, which happens at its last merge.  When the caller of a single-image
 * strategy will blend the pieces anyway before using them
 * (icetSingleImageCollect), icetStrategySetBlendPieces(ICET_TRUE) lets
 * that last merge blend in the same pass (icetSparseLayeredMergeBlendAlloc,
 * same bits): the piece comes out classic.  The strategies say which
 * merge is the last: icetChainBlendNext before it, or icetChainLastStage
 * before the exchange or reduction (icetStrategyExchangeParts,
 * icetTreeReduce) whose last merge it is.  Classic images ignore both. */
void icetStrategySetBlendPieces(IceTBoolean blend);
void icetChainBlendNext(IceTCompositeChain *chain);
void icetChainLastStage(IceTCompositeChain *chain);

/* Whether the current single-image invocation composites layered images
 * (set around each one by icetInvokeSingleImageStrategy): empty and
 * cleared results are then layered too. */
void icetStrategySetLayered(IceTBoolean layered);

/* ---- Moving images ---------------------------------------------------- */

/* Sends image to rank; the receiver takes it with icetStrategyRecvImage. */
void icetStrategySendImage(IceTSparseImage image, int rank, int tag);
/* Receives an image that must have like's width and height into state
 * buffer pname.  A bad message raises an error and yields a cleared image
 * (so the composite goes on). */
IceTSparseImage icetStrategyRecvImage(IceTEnum pname,
                                      IceTSparseImage like,
                                      int rank,
                                      int tag);
/* Both at once (no deadlock when two ranks trade). */
IceTSparseImage icetStrategySendRecvImage(IceTSparseImage send_image,
                                          int dest_rank,
                                          IceTEnum recv_pname,
                                          IceTSparseImage like,
                                          int src_rank,
                                          int tag);

/* ---- Splitting -------------------------------------------------------- */

/* Cuts image (whose first pixel is at offset) into num_parts parts that
 * can be cut further into eventual_parts/num_parts parts each (see
 * icetSparseImageSplit).  parts and offsets point to arrays in
 * ICET_SI_PART_*_BUF; the parts themselves live in ICET_SI_PARTS_BUF.
 * num_parts 1 gives the image itself.  Returns ICET_FALSE on error. */
IceTBoolean icetStrategySplit(IceTSparseImage image,
                              IceTSizeType offset,
                              IceTInt num_parts,
                              IceTInt eventual_parts,
                              IceTSparseImage **parts,
                              IceTSizeType **offsets);

/* icetStrategySplit, or with interlace (eventual_parts is then num_parts)
 * the parts of the interlaced image cut in one pass from image itself
 * (icetSparseImageSplitParts): a strategy with one splitting round gets
 * its interlaced partitions without making the interlaced copy. */
IceTBoolean icetStrategySplitParts(IceTSparseImage image,
                                   IceTSizeType offset,
                                   IceTInt num_parts,
                                   IceTInt eventual_parts,
                                   IceTBoolean interlace,
                                   IceTSparseImage **parts,
                                   IceTSizeType **offsets);

/* Splits chain's image into k parts (interlaced as icetStrategySplitParts
 * says), keeps part my_index, trades the others with the group (member t
 * is ranks[t] and keeps part t) and composites the k images of the kept
 * part in member order into chain.  Every message of the round is posted
 * before any is waited for.  *offset is the pixel offset of the chain's
 * image, updated to the kept part's.  After icetChainLastStage, its last
 * merge is the piece's last. */
void icetStrategyExchangeParts(IceTCompositeChain *chain,
                               const IceTInt *ranks,
                               IceTInt k,
                               IceTInt my_index,
                               IceTInt eventual_parts,
                               IceTBoolean interlace,
                               int tag,
                               IceTSizeType *offset);

/* ---- Results ---------------------------------------------------------- */

/* The state buffer image a tile's pieces are collected into.  Pieces of
 * a layered frame (layered: the tile's input image is) are blended
 * without depth under ICET_COMPOSITE_ONE_BUFFER, and the output drops
 * depth then (icetImageAdjustForOutput): the image has none from the
 * start, so no depth buffer is filled that nobody reads. */
IceTImage icetStrategyCollectImage(IceTEnum pname,
                                   IceTSizeType width,
                                   IceTSizeType height,
                                   IceTBoolean layered);

/* A sparse image of 0 pixels, for ranks that end without a piece. */
IceTSparseImage icetStrategyEmptyPiece(void);
/* A cleared image of width x height. */
IceTSparseImage icetStrategyClearedImage(IceTSizeType width,
                                         IceTSizeType height);
/* Interlaces image for eventual_parts final partitions if
 * ICET_INTERLACE_IMAGES is on and eventual_parts > 2 (two parts keep
 * their order); else returns it. */
IceTSparseImage icetStrategyMaybeInterlace(IceTSparseImage image,
                                           IceTInt eventual_parts,
                                           IceTBoolean *interlaced);
/* ICET_MAGIC_K (at least 2) and ICET_MAX_IMAGE_SPLIT (at least 1). */
IceTInt icetStrategyMagicK(void);
IceTInt icetStrategyMaxSplit(void);

/* bits reversed over num_bits bits. */
IceTInt icetStrategyBitReverse(IceTInt value, IceTInt num_bits);

/* Gathers the pieces held by the members of compose_group (piece starting
 * at pixel piece_offset) into result_image on member image_dest.
 * result_image is used on image_dest only and must hold the whole image.
 * Collective over the group. */
void icetSingleImageCollect(const IceTInt *compose_group,
                            IceTInt group_size,
                            IceTInt image_dest,
                            const IceTSparseImage piece,
                            IceTSizeType piece_offset,
                            IceTImage result_image);

/* ---- Encoding straight into the first cut ---------------------------- */

/* Whether strategy's first exchange over group_size members could take its
 * input already cut, and the cut (num_parts, eventual_parts, interlace as
 * icetStrategySplitParts takes them): radix-k's first round when it is
 * the only one or needs no interlaced copy. */
IceTBoolean icetSingleImageFirstCut(IceTEnum strategy,
                                    IceTInt group_size,
                                    IceTInt *num_parts,
                                    IceTInt *eventual_parts,
                                    IceTBoolean *interlace);
/* icetInvokeSingleImageStrategy for an input encoded straight into the
 * first cut (icetGetCompressedTileImageParts into the buffers named at
 * icetChainInitCut); whole stands for the image.  Only for a strategy and
 * group icetSingleImageFirstCut accepted. */
void icetInvokeSingleImageStrategyCut(IceTEnum strategy,
                                      const IceTInt *compose_group,
                                      IceTInt group_size,
                                      IceTInt image_dest,
                                      IceTSparseImage whole,
                                      IceTSparseImage *parts,
                                      IceTSizeType *offsets,
                                      IceTSparseImage *result_image,
                                      IceTSizeType *piece_offset);

/* ---- The strategies ---------------------------------------------------- */

/* Signature of every single-image strategy (see IceTDevStrategySelect.h);
 * arguments are checked by icetInvokeSingleImageStrategy. */
/* The multi-tile strategies, run by icetInvokeStrategy during a frame
 * (one file each). */
IceTImage icetSequentialCompose(void);
IceTImage icetDirectCompose(void);
IceTImage icetSplitCompose(void);
IceTImage icetReduceCompose(void);
IceTImage icetVtreeCompose(void);

void icetAutomaticCompose(const IceTInt *compose_group, IceTInt group_size,
                          IceTInt image_dest, IceTSparseImage input_image,
                          IceTSparseImage *result_image,
                          IceTSizeType *piece_offset);
void icetBswapCompose(const IceTInt *compose_group, IceTInt group_size,
                      IceTInt image_dest, IceTSparseImage input_image,
                      IceTSparseImage *result_image,
                      IceTSizeType *piece_offset);
void
icetBswapFoldingCompose(const IceTInt *compose_group,
                        IceTInt group_size, IceTInt image_dest,
                        IceTSparseImage input_image,
                        IceTSparseImage *result_image,
                        IceTSizeType *piece_offset);
void icetTreeCompose(const IceTInt *compose_group, IceTInt group_size,
                     IceTInt image_dest, IceTSparseImage input_image,
                     IceTSparseImage *result_image,
                     IceTSizeType *piece_offset);
void icetRadixkCompose(const IceTInt *compose_group, IceTInt group_size,
                       IceTInt image_dest, IceTSparseImage input_image,
                       IceTSparseImage *result_image,
                       IceTSizeType *piece_offset);
/* Radix-k's first cut (icetSingleImageFirstCut) and radix-k over an input
 * already cut so (parts and offsets of icetChainInitCut; NULL parts: the
 * input is whole, as icetRadixkCompose). */
IceTBoolean icetRadixkFirstCut(IceTInt group_size,
                               IceTInt *num_parts,
                               IceTInt *eventual_parts,
                               IceTBoolean *interlace);
void icetRadixkComposeCut(const IceTInt *compose_group, IceTInt group_size,
                          IceTInt image_dest, IceTSparseImage whole,
                          IceTSparseImage *parts, IceTSizeType *offsets,
                          IceTSparseImage *result_image,
                          IceTSizeType *piece_offset);
void icetRadixkrCompose(const IceTInt *compose_group, IceTInt group_size,
                        IceTInt image_dest, IceTSparseImage input_image,
                        IceTSparseImage *result_image,
                        IceTSizeType *piece_offset);

/* The rounds of binary swap over 2^num_rounds ranks (bswap.c): ranks[i]
 * is the rank at position i; this rank is at my_pos.  Leaves partition
 * bitreverse(my_pos) of eventual_parts' first 2^num_rounds in chain.
 * After icetChainLastStage, its last round is. */
void icetBswapRounds(IceTCompositeChain *chain,
                     const IceTInt *ranks,
                     IceTInt num_rounds,
                     IceTInt my_pos,
                     IceTInt eventual_parts,
                     int tag,
                     IceTSizeType *offset);

/* Binary-tree reduction of whole images (tree.c): ranks[0..count-1] hold
 * images of the same pixels in visibility order; afterwards
 * ranks[root_pos] holds their composite in chain.  Returns ICET_TRUE on
 * the rank holding the result.  After icetChainLastStage, the root's
 * merge at the top of the tree is its last. */
IceTBoolean icetTreeReduce(IceTCompositeChain *chain,
                           const IceTInt *ranks,
                           IceTInt count,
                           IceTInt my_pos,
                           IceTInt root_pos,
                           int tag);

/* Self-checks of the partition bookkeeping, called by the unit tests. */
ICET_EXPORT IceTBoolean icetRadixkPartitionLookupUnitTest(void);
ICET_EXPORT IceTBoolean icetRadixkTelescopeSendReceiveTest(void);
ICET_EXPORT IceTBoolean icetRadixkrPartitionLookupUnitTest(void);

#endif /* ICET_STRATEGY_COMMON_H */
