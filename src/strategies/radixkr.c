/* radixkr.c - radix-k with the remainders handled by reduction.
 *
 * Radix-k needs factors of the group size, so a prime size becomes one
 * all-to-all round.  Radix-kr picks each round's k freely and first folds
 * the members that do not fit away:
 *
 *   A set of m members holds the same part of the image, each a run of
 *   adjacent group members, in visibility order.  With m = q*k + r, the
 *   first 2r members pair up as (0,1), (2,3), ...; the second of each pair
 *   sends its image to the first, which adds it behind its own.  The q*k
 *   members left still hold adjacent runs in order.  Consecutive blocks
 *   of k then trade parts as in radix-k: member t of each block keeps
 *   part t.  For each t, the q members that kept part t (one per block,
 *   in block order) are a set of the next round.
 *
 * k is m itself when m <= ICET_MAGIC_K, else the k in [2, ICET_MAGIC_K]
 * leaving the smallest remainder (the largest such k on ties), so that
 * few members fold.  Every set of a round has the same size, so the plan
 * (k and r of each round) follows from the group size alone, and a
 * member's final partition is its kept parts t_1, t_2, ... read in mixed
 * radix, t_1 most significant.  ICET_MAX_IMAGE_SPLIT caps the product of
 * the k as in radix-k: the members of the last set, which then hold the
 * same part, reduce their pieces up a binary tree to the first of them.
 * Members that folded or were reduced away end with empty pieces.
 */

#include "common.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    IceTInt num_rounds;
    IceTInt k[ICET_STRATEGY_MAX_ROUNDS];     /* blocks of each round */
    IceTInt fold[ICET_STRATEGY_MAX_ROUNDS];  /* pairs folded before it */
    IceTInt num_partitions;                  /* product of the k */
    IceTInt reduce_count;                    /* members of the last set */
} IceTRadixkrPlan;

static void radixkrMakePlan(IceTInt n,
                            IceTInt magic_k,
                            IceTInt max_split,
                            IceTRadixkrPlan *plan)
{
    IceTInt left = n;
    plan->num_rounds = 0;
    plan->num_partitions = 1;
    while (left > 1 && plan->num_rounds < ICET_STRATEGY_MAX_ROUNDS) {
        /* Written as a division so that large limits cannot overflow. */
        IceTInt budget = max_split/plan->num_partitions;
        IceTInt limit = magic_k < budget ? magic_k : budget;
        IceTInt best_k = 0, best_r = left, k;
        if (limit > left) limit = left;
        for (k = limit; k >= 2; k--) {
            if (left % k < best_r) {
                best_r = left % k;
                best_k = k;
            }
        }
        if (best_k == 0) break;  /* the split budget is spent */
        plan->k[plan->num_rounds] = best_k;
        plan->fold[plan->num_rounds] = best_r;
        plan->num_rounds++;
        plan->num_partitions *= best_k;
        left = (left - best_r)/best_k;
    }
    plan->reduce_count = left;
}

/* A member's position in its set once r pairs have folded. */
static IceTInt radixkrFoldedPosition(IceTInt pos, IceTInt r)
{
    return pos < 2*r ? pos/2 : pos - r;
}

/* The set after r pairs folded (in place: entries move to lower
 * indices only).  Returns its size. */
static IceTInt radixkrFoldSet(IceTInt *set, IceTInt m, IceTInt r)
{
    IceTInt f;
    for (f = 0; f < m - r; f++) {
        set[f] = set[f < r ? 2*f : f + r];
    }
    return m - r;
}

/* The next round's set of the members that kept part t (in place). */
static IceTInt radixkrNextSet(IceTInt *set, IceTInt m, IceTInt k, IceTInt t)
{
    IceTInt b;
    for (b = 0; b < m/k; b++) {
        set[b] = set[b*k + t];
    }
    return m/k;
}

void
icetRadixkrCompose(const IceTInt *compose_group,
                   IceTInt group_size,
                   IceTInt image_dest,
                   IceTSparseImage input_image,
                   IceTSparseImage *result_image,
                   IceTSizeType *piece_offset)
{
    IceTInt me = icetFindMyRankInGroup(compose_group, group_size);
    IceTSizeType total = icetSparseImageGetNumPixels(input_image);
    IceTRadixkrPlan plan;
    IceTInt *set;
    IceTInt round, m = group_size, pos = me, partition = 0, eventual;
    IceTBoolean interlaced;
    IceTCompositeChain chain;
    IceTSizeType offset = 0;

    (void)image_dest;  /* pieces stay spread; the caller collects */

    radixkrMakePlan(group_size, icetStrategyMagicK(), icetStrategyMaxSplit(),
                    &plan);
    eventual = plan.num_partitions;
    set = icetGetStateBuffer(ICET_SI_GROUP_RANKS_BUF,
                             group_size*(IceTSizeType)sizeof(IceTInt));
    if (set == NULL) {
        *result_image = icetSparseImageNull();
        *piece_offset = 0;
        return;
    }
    memcpy(set, compose_group, (size_t)group_size*sizeof(IceTInt));
    /* Interlaced before folding: compositing is per pixel, so folding
     * interlaced images gives the interlaced composite. */
    icetChainInit(&chain, ICET_SI_RESULT_BUF_A, ICET_SI_RESULT_BUF_B,
                  icetStrategyMaybeInterlace(input_image, eventual,
                                             &interlaced));

    for (round = 0; round < plan.num_rounds; round++) {
        IceTInt k = plan.k[round];
        IceTInt r = plan.fold[round];
        IceTInt t;

        /* Fold the remainder. */
        if (pos < 2*r) {
            if (pos % 2 == 1) {
                icetStrategySendImage(chain.image, set[pos - 1],
                                      ICET_RADIXKR_FOLD_TAG + round);
                *result_image = icetStrategyEmptyPiece();
                *piece_offset = 0;
                return;
            }
            icetChainAddBack(&chain, icetStrategyRecvImage(
                ICET_SI_RECEIVE_BUF_A, chain.image, set[pos + 1],
                ICET_RADIXKR_FOLD_TAG + round));
        }
        m = radixkrFoldSet(set, m, r);
        pos = radixkrFoldedPosition(pos, r);

        /* Trade parts within my block of k. */
        t = pos % k;
        if (round == plan.num_rounds - 1 && plan.reduce_count <= 1) {
            icetChainLastStage(&chain);
        }
        icetStrategyExchangeParts(&chain, set + (pos - t), k, t, eventual,
                                  ICET_FALSE, ICET_RADIXKR_TAG + round,
                                  &offset);
        partition = partition*k + t;
        eventual /= k;

        m = radixkrNextSet(set, m, k, t);
        pos /= k;
    }

    if (m > 1) {
        icetChainLastStage(&chain);
        if (!icetTreeReduce(&chain, set, m, pos, 0, ICET_RADIXKR_TAIL_TAG)) {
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

/* ---- Self-check --------------------------------------------------------- */

/* What a member holds in the simulation below: the run [run_lo, run_hi)
 * of members composited into the eventual partitions [part_lo, part_hi),
 * and its own view of its set. */
typedef struct {
    IceTInt alive, pos, run_lo, run_hi, part_lo, part_hi, partition;
} IceTRadixkrSimMember;

#define RADIXKR_CHECK(cond)                                                 \
    do {                                                                    \
        if (!(cond)) {                                                      \
            printf("radix-kr plan n=%d k=%d split=%d: %s fails\n",         \
                   (int)n, (int)magic_k, (int)max_split, #cond);           \
            return ICET_FALSE;                                              \
        }                                                                   \
    } while (0)

/* Runs every member's bookkeeping (the functions the composite uses) side
 * by side.  Checks that partners agree on each other's positions, that
 * every fold, trade and reduction composites adjacent runs holding the
 * same partitions, and that the survivors hold each partition once, each
 * for all members.  sets holds n sets of n entries. */
static IceTBoolean radixkrCheckPlan(IceTInt n, IceTInt magic_k,
                                    IceTInt max_split,
                                    IceTRadixkrSimMember *sim,
                                    IceTRadixkrSimMember *next,
                                    IceTInt *sets)
{
    IceTRadixkrPlan plan;
    IceTInt round, me, j, m = n, product = 1, holders = 0;
    IceTInt P;

    radixkrMakePlan(n, magic_k, max_split, &plan);
    P = plan.num_partitions;
    for (round = 0; round < plan.num_rounds; round++) {
        RADIXKR_CHECK(plan.k[round] >= 2 && plan.k[round] <= magic_k);
        RADIXKR_CHECK(plan.fold[round] >= 0
                      && plan.fold[round] < plan.k[round]);
        product *= plan.k[round];
    }
    RADIXKR_CHECK(product == P);
    RADIXKR_CHECK(P <= (max_split < 1 ? 1 : max_split));

    for (me = 0; me < n; me++) {
        IceTRadixkrSimMember *s = &sim[me];
        s->alive = 1;
        s->pos = me;
        s->run_lo = me;
        s->run_hi = me + 1;
        s->part_lo = 0;
        s->part_hi = P;
        s->partition = 0;
        for (j = 0; j < n; j++) sets[me*n + j] = j;
    }

    for (round = 0; round < plan.num_rounds; round++) {
        IceTInt k = plan.k[round];
        IceTInt r = plan.fold[round];

        RADIXKR_CHECK(2*r <= m);
        for (me = 0; me < n; me++) {
            IceTRadixkrSimMember *s = &sim[me];
            IceTInt to;
            if (!s->alive || s->pos >= 2*r || s->pos % 2 == 0) continue;
            to = sets[me*n + s->pos - 1];
            RADIXKR_CHECK(sim[to].alive && sim[to].pos == s->pos - 1);
            RADIXKR_CHECK(sets[to*n + s->pos] == me);
            RADIXKR_CHECK(sim[to].run_hi == s->run_lo);
            RADIXKR_CHECK(sim[to].part_lo == s->part_lo
                          && sim[to].part_hi == s->part_hi);
            sim[to].run_hi = s->run_hi;
            s->alive = 0;
        }
        for (me = 0; me < n; me++) {
            if (!sim[me].alive) continue;
            radixkrFoldSet(sets + me*n, m, r);
            sim[me].pos = radixkrFoldedPosition(sim[me].pos, r);
        }
        m -= r;

        for (me = 0; me < n; me++) {
            const IceTRadixkrSimMember *s = &sim[me];
            IceTInt t, base, width;
            if (!s->alive) continue;
            t = s->pos % k;
            base = s->pos - t;
            width = s->part_hi - s->part_lo;
            RADIXKR_CHECK(base + k <= m);
            RADIXKR_CHECK(width % k == 0);
            RADIXKR_CHECK(sets[me*n + s->pos] == me);
            for (j = 0; j < k; j++) {
                IceTInt other = sets[me*n + base + j];
                RADIXKR_CHECK(sim[other].alive
                              && sim[other].pos == base + j);
                RADIXKR_CHECK(sets[other*n + base] == sets[me*n + base]);
                RADIXKR_CHECK(sim[other].part_lo == s->part_lo
                              && sim[other].part_hi == s->part_hi);
                if (j > 0) {
                    RADIXKR_CHECK(sim[sets[me*n + base + j - 1]].run_hi
                                  == sim[other].run_lo);
                }
            }
            next[me] = *s;
            next[me].run_lo = sim[sets[me*n + base]].run_lo;
            next[me].run_hi = sim[sets[me*n + base + k - 1]].run_hi;
            next[me].part_lo = s->part_lo + t*(width/k);
            next[me].part_hi = next[me].part_lo + width/k;
            next[me].partition = s->partition*k + t;
        }
        for (me = 0; me < n; me++) {
            if (!sim[me].alive) continue;
            sim[me] = next[me];
            radixkrNextSet(sets + me*n, m, k, sim[me].pos % k);
            sim[me].pos /= k;
        }
        m /= k;
    }

    RADIXKR_CHECK(m == plan.reduce_count);
    /* The reduction: the set in order, to its first member. */
    for (me = 0; me < n; me++) {
        const IceTRadixkrSimMember *s = &sim[me];
        IceTInt prev;
        if (!s->alive || s->pos == 0) continue;
        RADIXKR_CHECK(s->pos < m && sets[me*n + s->pos] == me);
        prev = sets[me*n + s->pos - 1];
        RADIXKR_CHECK(sim[prev].alive && sim[prev].pos == s->pos - 1);
        RADIXKR_CHECK(sim[prev].run_hi == s->run_lo);
        RADIXKR_CHECK(sim[prev].part_lo == s->part_lo);
    }
    for (me = 0; me < n; me++) {
        if (sim[me].alive && sim[me].pos == 0) {
            sim[me].run_hi = sim[sets[me*n + m - 1]].run_hi;
        }
    }
    for (me = 0; me < n; me++) {
        if (sim[me].pos != 0) sim[me].alive = 0;
        next[me].alive = 0;
    }
    for (me = 0; me < n; me++) {
        const IceTRadixkrSimMember *s = &sim[me];
        if (!s->alive) continue;
        holders++;
        RADIXKR_CHECK(s->run_lo == 0 && s->run_hi == n);
        RADIXKR_CHECK(s->part_hi == s->part_lo + 1);
        RADIXKR_CHECK(s->partition == s->part_lo);
        RADIXKR_CHECK(!next[s->partition].alive);
        next[s->partition].alive = 1;
    }
    RADIXKR_CHECK(holders == P);
    return ICET_TRUE;
}

#undef RADIXKR_CHECK

ICET_EXPORT IceTBoolean
icetRadixkrPartitionLookupUnitTest(void)
{
    static const IceTInt splits[] = { 0, 1, 2, 3, 4, 6, 8, 16, 500000 };
    static const IceTInt extra_sizes[] = { 97, 128, 131 };
    const IceTInt max_n = 131;
    IceTRadixkrSimMember *sim = malloc(2*(size_t)max_n*sizeof(*sim));
    IceTInt *sets = malloc((size_t)max_n*(size_t)max_n*sizeof(IceTInt));
    IceTBoolean ok = (sim != NULL && sets != NULL);
    IceTInt i, n, magic_k;
    size_t s;

    for (i = 1; i <= 64 + 3 && ok; i++) {
        n = i <= 64 ? i : extra_sizes[i - 65];
        for (magic_k = 2; magic_k <= 10 && ok; magic_k++) {
            for (s = 0; s < sizeof(splits)/sizeof(splits[0]) && ok; s++) {
                ok = radixkrCheckPlan(n, magic_k, splits[s], sim,
                                      sim + max_n, sets);
            }
        }
    }
    free(sim);
    free(sets);
    return ok;
}
