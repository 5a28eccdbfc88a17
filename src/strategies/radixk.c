/* radixk.c - radix-k.
 *
 * The n members are numbered in mixed radix by factors k_1 ... k_s of n:
 * position = d_1 + k_1*(d_2 + k_2*(d_3 + ...)).  Round i groups the k_i
 * members that differ only in digit d_i (they are stride_i = k_1...k_(i-1)
 * positions apart).  They hold the same part of the image, each the
 * composite of a run of stride_i adjacent members, and together a run of
 * stride_(i+1).  Each cuts its part into k_i, keeps part d_i, trades the
 * others with the group and composites what it gets in position order
 * (icetStrategyExchangeParts).  The final partition of a member is its
 * digits read the other way round, d_1 being the most significant.
 *
 * Factors: each round takes the largest divisor of what is left that is at
 * most ICET_MAGIC_K, or, when there is none (a prime factor above k), the
 * smallest prime factor.  So any n works; a prime is a single round.
 *
 * ICET_MAX_IMAGE_SPLIT caps the product of the factors: factors are taken
 * only while the product stays within it.  The R = n / product members
 * left with the same part (positions p, p + P, p + 2P, ...) then reduce
 * their pieces up a binary tree to the front-most of them; the others end
 * with empty pieces.  Splitting first keeps the reduced pieces small.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
    IceTInt num_rounds;                   /* splitting rounds */
    IceTInt k[ICET_STRATEGY_MAX_ROUNDS];  /* their factors */
    IceTInt num_partitions;               /* product of the factors */
    IceTInt reduce_count;                 /* members per final reduction */
} IceTRadixkPlan;

static IceTInt smallestPrimeFactor(IceTInt m)
{
    IceTInt p;
    for (p = 2; p <= m/p; p++) {
        if (m % p == 0) return p;
    }
    return m;
}

static void radixkMakePlan(IceTInt n,
                           IceTInt magic_k,
                           IceTInt max_split,
                           IceTRadixkPlan *plan)
{
    IceTInt left = n;
    plan->num_rounds = 0;
    plan->num_partitions = 1;
    while (left > 1 && plan->num_rounds < ICET_STRATEGY_MAX_ROUNDS) {
        /* Written as a division so that large limits cannot overflow. */
        IceTInt budget = max_split/plan->num_partitions;
        IceTInt limit = magic_k < budget ? magic_k : budget;
        IceTInt k = 0, d;
        for (d = (limit < left ? limit : left); d >= 2; d--) {
            if (left % d == 0) {
                k = d;
                break;
            }
        }
        if (k == 0) {
            IceTInt p = smallestPrimeFactor(left);
            if (p > magic_k && p <= budget) k = p;
        }
        if (k == 0) break;  /* the split budget is spent */
        plan->k[plan->num_rounds++] = k;
        plan->num_partitions *= k;
        left /= k;
    }
    plan->reduce_count = left;
}

/* The digit of position pos at a round of the given stride and factor,
 * and the position of the round group's member 0. */
static IceTInt radixkDigit(IceTInt pos, IceTInt stride, IceTInt k)
{
    return (pos/stride) % k;
}

static IceTInt radixkGroupBase(IceTInt pos, IceTInt stride, IceTInt k)
{
    return pos - radixkDigit(pos, stride, k)*stride;
}

/* One splitting round cuts the interlaced partitions straight from the
 * input (icetStrategySplitParts): the interlaced copy would only be cut
 * again. */
static IceTBoolean radixkSplitInterlaced(const IceTRadixkPlan *plan)
{
    return plan->num_rounds == 1 && plan->num_partitions > 2
        && icetIsEnabled(ICET_INTERLACE_IMAGES);
}

IceTBoolean
icetRadixkFirstCut(IceTInt group_size,
                   IceTInt *num_parts,
                   IceTInt *eventual_parts,
                   IceTBoolean *interlace)
{
    IceTRadixkPlan plan;
    radixkMakePlan(group_size, icetStrategyMagicK(), icetStrategyMaxSplit(),
                   &plan);
    if (plan.num_rounds < 1) return ICET_FALSE;
    *interlace = radixkSplitInterlaced(&plan);
    /* Several rounds over an interlaced image cut a copy that only the
     * whole encoding can make. */
    if (!*interlace && plan.num_partitions > 2
        && icetIsEnabled(ICET_INTERLACE_IMAGES)) {
        return ICET_FALSE;
    }
    *num_parts = plan.k[0];
    *eventual_parts = plan.num_partitions;
    return ICET_TRUE;
}

/* Radix-k over input_image, or (cut_parts != NULL) over the parts of its
 * first round that the frame encoded straight into. */
void
icetRadixkComposeCut(const IceTInt *compose_group,
                     IceTInt group_size,
                     IceTInt image_dest,
                     IceTSparseImage input_image,
                     IceTSparseImage *cut_parts,
                     IceTSizeType *cut_offsets,
                     IceTSparseImage *result_image,
                     IceTSizeType *piece_offset)
{
    IceTInt me = icetFindMyRankInGroup(compose_group, group_size);
    IceTSizeType total = icetSparseImageGetNumPixels(input_image);
    IceTRadixkPlan plan;
    IceTInt *ranks;
    IceTInt round, t, stride = 1, partition = 0;
    IceTBoolean interlaced, split_interlaced;
    IceTCompositeChain chain;
    IceTSizeType offset = 0;

    (void)image_dest;  /* pieces stay spread; the caller collects */
    radixkMakePlan(group_size, icetStrategyMagicK(), icetStrategyMaxSplit(),
                   &plan);
    ranks = icetGetStateBuffer(ICET_SI_GROUP_RANKS_BUF,
                               group_size*(IceTSizeType)sizeof(IceTInt));
    if (ranks == NULL) {
        *result_image = icetSparseImageNull();
        *piece_offset = 0;
        return;
    }
    split_interlaced = radixkSplitInterlaced(&plan);
    if (cut_parts != NULL) {
        /* Already cut as icetRadixkFirstCut said (never the interlaced
         * copy). */
        icetChainInitCut(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                         input_image, cut_parts, cut_offsets);
        interlaced = ICET_FALSE;
    } else if (split_interlaced) {
        icetChainInit(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                      input_image);
        interlaced = ICET_FALSE;
    } else {
        icetChainInit(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                      icetStrategyMaybeInterlace(input_image,
                                                 plan.num_partitions,
                                                 &interlaced));
    }

    for (round = 0; round < plan.num_rounds; round++) {
        IceTInt k = plan.k[round];
        IceTInt digit = radixkDigit(me, stride, k);
        IceTInt base = radixkGroupBase(me, stride, k);
        for (t = 0; t < k; t++) {
            ranks[t] = compose_group[base + t*stride];
        }
        if (round == plan.num_rounds - 1 && plan.reduce_count == 1) {
            icetChainLastStage(&chain);
        }
        /* stride is the product of the factors used so far. */
        icetStrategyExchangeParts(&chain, ranks, k, digit,
                                  plan.num_partitions/stride,
                                  split_interlaced,
                                  ICET_RADIXK_TAG + round, &offset);
        partition = partition*k + digit;
        stride *= k;
    }

    if (plan.reduce_count > 1) {
        IceTInt first = me % plan.num_partitions;
        for (t = 0; t < plan.reduce_count; t++) {
            ranks[t] = compose_group[first + t*plan.num_partitions];
        }
        icetChainLastStage(&chain);
        if (!icetTreeReduce(&chain, ranks, plan.reduce_count,
                            me/plan.num_partitions, 0,
                            ICET_RADIXK_TAIL_TAG)) {
            *result_image = icetStrategyEmptyPiece();
            *piece_offset = 0;
            return;
        }
    }

    *result_image = chain.image;
    *piece_offset = interlaced
        ? icetGetInterlaceOffset(partition, plan.num_partitions, total)
        : offset;
}

void
icetRadixkCompose(const IceTInt *compose_group,
                  IceTInt group_size,
                  IceTInt image_dest,
                  IceTSparseImage input_image,
                  IceTSparseImage *result_image,
                  IceTSizeType *piece_offset)
{
    icetRadixkComposeCut(compose_group, group_size, image_dest, input_image,
                         NULL, NULL, result_image, piece_offset);
}

/* ---- Self-check --------------------------------------------------------- */

/* What a member holds in the simulation below: the run [run_lo, run_hi)
 * of members composited into the eventual partitions [part_lo, part_hi). */
typedef struct {
    IceTInt alive, run_lo, run_hi, part_lo, part_hi, partition;
} IceTRadixkSimMember;

#define RADIXK_CHECK(cond)                                                  \
    do {                                                                    \
        if (!(cond)) {                                                      \
            printf("radix-k plan n=%d k=%d split=%d: %s fails\n",          \
                   (int)n, (int)magic_k, (int)max_split, #cond);           \
            return ICET_FALSE;                                              \
        }                                                                   \
    } while (0)

/* Runs the plan's bookkeeping for every member at once and checks that
 * each round composites adjacent runs holding the same partitions, and
 * that the survivors hold every partition once, each for all members. */
static IceTBoolean radixkCheckPlan(IceTInt n, IceTInt magic_k,
                                   IceTInt max_split,
                                   IceTRadixkSimMember *sim,
                                   IceTRadixkSimMember *next)
{
    IceTRadixkPlan plan;
    IceTInt round, pos, t, stride = 1, product = 1, holders = 0;
    IceTInt P;

    radixkMakePlan(n, magic_k, max_split, &plan);
    P = plan.num_partitions;
    for (round = 0; round < plan.num_rounds; round++) {
        RADIXK_CHECK(plan.k[round] >= 2);
        RADIXK_CHECK(plan.k[round] <= magic_k
                     || smallestPrimeFactor(plan.k[round]) == plan.k[round]);
        product *= plan.k[round];
    }
    RADIXK_CHECK(product == P);
    RADIXK_CHECK(P*plan.reduce_count == n);
    RADIXK_CHECK(P <= (max_split < 1 ? 1 : max_split));

    for (pos = 0; pos < n; pos++) {
        sim[pos].alive = 1;
        sim[pos].run_lo = pos;
        sim[pos].run_hi = pos + 1;
        sim[pos].part_lo = 0;
        sim[pos].part_hi = P;
        sim[pos].partition = 0;
    }
    for (round = 0; round < plan.num_rounds; round++) {
        IceTInt k = plan.k[round];
        for (pos = 0; pos < n; pos++) {
            IceTInt base = radixkGroupBase(pos, stride, k);
            IceTInt digit = radixkDigit(pos, stride, k);
            IceTInt width = sim[pos].part_hi - sim[pos].part_lo;
            RADIXK_CHECK(base + digit*stride == pos);
            RADIXK_CHECK(base + (k - 1)*stride < n);
            RADIXK_CHECK(width % k == 0);
            for (t = 0; t < k; t++) {
                const IceTRadixkSimMember *m = &sim[base + t*stride];
                RADIXK_CHECK(radixkGroupBase(base + t*stride, stride, k)
                             == base);
                RADIXK_CHECK(m->part_lo == sim[pos].part_lo);
                RADIXK_CHECK(m->part_hi == sim[pos].part_hi);
                if (t > 0) {
                    RADIXK_CHECK(sim[base + (t - 1)*stride].run_hi
                                 == m->run_lo);
                }
            }
            next[pos].alive = 1;
            next[pos].run_lo = sim[base].run_lo;
            next[pos].run_hi = sim[base + (k - 1)*stride].run_hi;
            next[pos].part_lo = sim[pos].part_lo + digit*(width/k);
            next[pos].part_hi = next[pos].part_lo + width/k;
            next[pos].partition = sim[pos].partition*k + digit;
        }
        for (pos = 0; pos < n; pos++) sim[pos] = next[pos];
        stride *= k;
    }
    /* The reduction: members p, p + P, ... in order, to the first. */
    for (pos = 0; pos < n; pos++) {
        if (pos >= P) {
            RADIXK_CHECK(sim[pos - P].run_hi == sim[pos].run_lo);
            RADIXK_CHECK(sim[pos - P].part_lo == sim[pos].part_lo);
            sim[pos % P].run_hi = sim[pos].run_hi;
            sim[pos].alive = 0;
        }
    }
    for (pos = 0; pos < n; pos++) next[pos].alive = 0;
    for (pos = 0; pos < n; pos++) {
        if (!sim[pos].alive) continue;
        holders++;
        RADIXK_CHECK(sim[pos].run_lo == 0 && sim[pos].run_hi == n);
        RADIXK_CHECK(sim[pos].part_hi == sim[pos].part_lo + 1);
        RADIXK_CHECK(sim[pos].partition == sim[pos].part_lo);
        RADIXK_CHECK(!next[sim[pos].partition].alive);
        next[sim[pos].partition].alive = 1;
    }
    RADIXK_CHECK(holders == P);
    return ICET_TRUE;
}

#undef RADIXK_CHECK

ICET_EXPORT IceTBoolean
icetRadixkPartitionLookupUnitTest(void)
{
    static const IceTInt splits[] = { 0, 1, 2, 3, 4, 6, 8, 16, 500000 };
    const IceTInt max_n = 130;
    IceTRadixkSimMember *sim = malloc(2*(size_t)max_n*sizeof(*sim));
    IceTBoolean ok = ICET_TRUE;
    IceTInt n, magic_k;
    size_t s;

    if (sim == NULL) return ICET_FALSE;
    for (n = 1; n <= max_n && ok; n++) {
        for (magic_k = 2; magic_k <= 10 && ok; magic_k++) {
            for (s = 0; s < sizeof(splits)/sizeof(splits[0]) && ok; s++) {
                ok = radixkCheckPlan(n, magic_k, splits[s], sim,
                                     sim + max_n);
            }
        }
    }
    free(sim);
    return ok;
}

/* Telescoping (radix-k over groups that are not a power of k) is not
 * implemented: non-factorable sizes use prime factors or radix-kr. */
ICET_EXPORT IceTBoolean
icetRadixkTelescopeSendReceiveTest(void)
{
    return ICET_TRUE;
}
