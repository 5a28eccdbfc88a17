/* tile_masks.h - which ranks draw into which tiles, for the multi-tile
 * strategies that need everyone's view (all but SEQUENTIAL).  Private to
 * src/strategies.
 */

#ifndef ICET_STRATEGY_TILE_MASKS_H
#define ICET_STRATEGY_TILE_MASKS_H

#include <IceT.h>

/* Makes sure ICET_ALL_CONTAINED_TILES_MASKS (row per rank, one boolean per
 * tile), ICET_TILE_CONTRIB_COUNTS and ICET_TOTAL_IMAGE_COUNT describe this
 * frame's ICET_CONTAINED_TILES_MASK of every rank, computing them (an
 * allgather, so collective) if the frame code has not.  Returns the
 * masks, or NULL after raising an error. */
const IceTBoolean *icetStrategyAllTileMasks(void);

#endif /* ICET_STRATEGY_TILE_MASKS_H */
