/* tile_store.h - keeping images until they are sent (private to
 * src/strategies; used by DIRECT, SPLIT and VTREE).
 */

#ifndef ICET_STRATEGY_TILE_STORE_H
#define ICET_STRATEGY_TILE_STORE_H

#include <IceT.h>
#include <IceTDevImage.h>

/* Copies of images (tile images, pieces, partial composites) in one
 * buffer, entry by entry.  A classic frame sizes it up front from the
 * image bounds; a layered image has no bound, so the store grows as
 * entries arrive, moving (and compacting) the live entries into the other
 * of two state buffers.  So hold entries by number, not by address, until
 * the last one is in, and post no send from the store before that. */
typedef struct {
    IceTEnum pnames[2];
    int current;              /* pnames[current] holds the bytes */
    IceTByte *bytes;
    IceTSizeType used, capacity;
    IceTSizeType *offsets;    /* per entry, -1 when empty */
    IceTSizeType *sizes;
    IceTInt num_entries;
} IceTTileStore;

/* num_entries empty entries, capacity bytes to start with (index in
 * state buffer index_pname).  ICET_FALSE after an error. */
IceTBoolean icetTileStoreInit(IceTTileStore *store, IceTEnum pa,
                              IceTEnum pb, IceTEnum index_pname,
                              IceTInt num_entries, IceTSizeType capacity);
/* Room for num_bytes (8-byte aligned) as entry, replacing what it held;
 * NULL after an error.  May move the other entries. */
IceTByte *icetTileStoreReserve(IceTTileStore *store, IceTInt entry,
                               IceTSizeType num_bytes);
/* A copy of image (which must not lie in the store) as entry; the null
 * image after an error. */
IceTSparseImage icetTileStorePut(IceTTileStore *store, IceTInt entry,
                                 IceTSparseImage image);
/* Where entry is now (NULL if empty); its image if it holds one. */
IceTByte *icetTileStoreBytes(const IceTTileStore *store, IceTInt entry);
IceTSparseImage icetTileStoreGet(const IceTTileStore *store, IceTInt entry);
void icetTileStoreDrop(IceTTileStore *store, IceTInt entry);

#endif /* ICET_STRATEGY_TILE_STORE_H */
