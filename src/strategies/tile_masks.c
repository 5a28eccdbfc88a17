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

static IceTBoolean masks_current(IceTInt num_proc, IceTInt num_tiles)
{
    IceTTimeStamp mine = icetStateGetTime(ICET_CONTAINED_TILES_MASK);
    return icetStateGetType(ICET_ALL_CONTAINED_TILES_MASKS) == ICET_BOOLEAN
        && icetStateGetNumEntries(ICET_ALL_CONTAINED_TILES_MASKS)
               == (IceTSizeType)num_proc*num_tiles
        && icetStateGetTime(ICET_ALL_CONTAINED_TILES_MASKS) > mine
        && icetStateGetType(ICET_TILE_CONTRIB_COUNTS) == ICET_INT
        && icetStateGetNumEntries(ICET_TILE_CONTRIB_COUNTS) == num_tiles
        && icetStateGetTime(ICET_TILE_CONTRIB_COUNTS) > mine
        && icetStateGetType(ICET_TOTAL_IMAGE_COUNT) == ICET_INT
        && icetStateGetTime(ICET_TOTAL_IMAGE_COUNT) > mine;
}

const IceTBoolean *icetStrategyAllTileMasks(void)
{
    IceTInt num_proc = 0, num_tiles = 0, total = 0;
    IceTBoolean *all;
    IceTInt *counts;
    IceTInt proc, tile;

    icetGetIntegerv(ICET_NUM_PROCESSES, &num_proc);
    icetGetIntegerv(ICET_NUM_TILES, &num_tiles);
    if (num_proc < 1 || num_tiles < 1
        || icetStateGetNumEntries(ICET_CONTAINED_TILES_MASK) != num_tiles) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "No contained tiles for %d tiles on %d ranks.",
                       (int)num_tiles, (int)num_proc);
        return NULL;
    }
    if ((IceTInt64)num_proc*num_tiles > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "%d tiles on %d ranks: too many masks.",
                       (int)num_tiles, (int)num_proc);
        return NULL;
    }
    if (masks_current(num_proc, num_tiles)) {
        return icetUnsafeStateGetBoolean(ICET_ALL_CONTAINED_TILES_MASKS);
    }

    all = icetStateAllocateBoolean(ICET_ALL_CONTAINED_TILES_MASKS,
                                   num_proc*num_tiles);
    counts = icetStateAllocateInteger(ICET_TILE_CONTRIB_COUNTS, num_tiles);
    if (all == NULL || counts == NULL) return NULL;
    icetCommAllgather(icetUnsafeStateGetBoolean(ICET_CONTAINED_TILES_MASK),
                      num_tiles, ICET_BOOLEAN, all);
    for (tile = 0; tile < num_tiles; tile++) {
        IceTInt count = 0;
        for (proc = 0; proc < num_proc; proc++) {
            if (all[proc*num_tiles + tile]) count++;
        }
        counts[tile] = count;
        total += count;
    }
    icetStateSetInteger(ICET_TOTAL_IMAGE_COUNT, total);
    return all;
}
