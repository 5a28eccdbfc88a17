/* tile_masks.c - everyone's contained tiles, gathered once per frame for
 * the strategies that plan their messages from them.
 *
 * The masks are current when they were written after this rank's own
 * contained mask (which the frame sets first thing, before any
 * strategy), so a second strategy call in the same frame, or masks that
 * the frame code already gathered, cost nothing.  Every rank takes the
 * same branch: all ranks run the same frame code.
 */

#include "tile_masks.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <stddef.h>

static IceTBoolean masks_current(IceTInt rank_count, IceTInt tile_count)
{
    IceTTimeStamp mine = icetStateGetTime(ICET_CONTAINED_TILES_MASK);
    return icetStateGetType(ICET_ALL_CONTAINED_TILES_MASKS) == ICET_BOOLEAN
        && icetStateGetNumEntries(ICET_ALL_CONTAINED_TILES_MASKS)
               == (IceTSizeType)rank_count*tile_count
        && icetStateGetTime(ICET_ALL_CONTAINED_TILES_MASKS) > mine
        && icetStateGetType(ICET_TILE_CONTRIB_COUNTS) == ICET_INT
        && icetStateGetNumEntries(ICET_TILE_CONTRIB_COUNTS) == tile_count
        && icetStateGetTime(ICET_TILE_CONTRIB_COUNTS) > mine
        && icetStateGetType(ICET_TOTAL_IMAGE_COUNT) == ICET_INT
        && icetStateGetTime(ICET_TOTAL_IMAGE_COUNT) > mine;
}

const IceTBoolean *icetStrategyAllTileMasks(void)
{
    IceTInt rank_count = 0, tile_count = 0, total = 0;
    IceTBoolean *all;
    IceTInt *counts;
    IceTInt proc, tile;

    icetGetIntegerv(ICET_NUM_PROCESSES, &rank_count);
    icetGetIntegerv(ICET_NUM_TILES, &tile_count);
    if (rank_count < 1 || tile_count < 1
        || icetStateGetNumEntries(ICET_CONTAINED_TILES_MASK) != tile_count) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "No contained tiles for %d tiles on %d ranks.",
                       (int)tile_count, (int)rank_count);
        return NULL;
    }
    if ((IceTInt64)rank_count*tile_count > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "%d tiles on %d ranks: too many masks.",
                       (int)tile_count, (int)rank_count);
        return NULL;
    }
    if (masks_current(rank_count, tile_count)) {
        return icetUnsafeStateGetBoolean(ICET_ALL_CONTAINED_TILES_MASKS);
    }

    all = icetStateAllocateBoolean(ICET_ALL_CONTAINED_TILES_MASKS,
                                   rank_count*tile_count);
    counts = icetStateAllocateInteger(ICET_TILE_CONTRIB_COUNTS, tile_count);
    if (all == NULL || counts == NULL) return NULL;
    icetCommAllgather(icetUnsafeStateGetBoolean(ICET_CONTAINED_TILES_MASK),
                      tile_count, ICET_BOOLEAN, all);
    for (tile = 0; tile < tile_count; tile++) {
        IceTInt count = 0;
        for (proc = 0; proc < rank_count; proc++) {
            if (all[proc*tile_count + tile]) count++;
        }
        counts[tile] = count;
        total += count;
    }
    icetStateSetInteger(ICET_TOTAL_IMAGE_COUNT, total);
    return all;
}
