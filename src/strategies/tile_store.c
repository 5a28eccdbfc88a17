/* tile_store.c - copies of images kept by entry number until they are
 * sent, for the multi-tile strategies (see tile_store.h).
 */

#include "tile_store.h"

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include "../ice-t/image_layout.h"
#include "../ice-t/layered_private.h"

#include <stddef.h>
#include <string.h>

IceTBoolean icetTileStoreInit(IceTTileStore *store, IceTEnum pa,
                              IceTEnum pb, IceTEnum index_pname,
                              IceTInt num_entries, IceTSizeType capacity)
{
    IceTSizeType *index;
    IceTInt i;

    store->pnames[0] = pa;
    store->pnames[1] = pb;
    store->current = 0;
    store->bytes = NULL;
    store->used = 0;
    store->capacity = 0;
    store->num_entries = 0;
    if (num_entries < 0 || capacity < 0
        || 2*(IceTInt64)num_entries*(IceTInt64)sizeof(IceTSizeType)
               > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%d images do not fit a store.",
                       (int)num_entries);
        return ICET_FALSE;
    }
    index = icetGetStateBuffer(index_pname,
                (IceTSizeType)(sizeof(IceTSizeType)
                               *(size_t)(num_entries > 0 ? 2*num_entries : 1)));
    if (index == NULL) return ICET_FALSE;
    store->offsets = index;
    store->sizes = index + num_entries;
    for (i = 0; i < num_entries; i++) {
        store->offsets[i] = -1;
        store->sizes[i] = 0;
    }
    store->num_entries = num_entries;
    if (capacity > 0) {
        store->bytes = icetGetStateBuffer(pa, capacity);
        if (store->bytes == NULL) return ICET_FALSE;
        store->capacity = capacity;
    }
    return ICET_TRUE;
}

/* Moves the live entries to the other buffer, with room for need more
 * bytes (twice what is then in use, so growing costs amortized O(1)). */
static IceTBoolean store_grow(IceTTileStore *store, IceTInt64 need)
{
    IceTInt64 live = need, capacity;
    IceTSizeType pos = 0;
    IceTByte *fresh;
    IceTInt i;
    int next = 1 - store->current;

    for (i = 0; i < store->num_entries; i++) {
        if (store->offsets[i] >= 0) live += store->sizes[i];
    }
    if (live > 0x7FFFFFF8) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "Images of %lld bytes do not fit"
                       " a buffer.", (long long)live);
        return ICET_FALSE;
    }
    capacity = 2*live < 0x7FFFFFF8 ? 2*live : 0x7FFFFFF8;
    fresh = icetGetStateBuffer(store->pnames[next], (IceTSizeType)capacity);
    if (fresh == NULL) return ICET_FALSE;
    for (i = 0; i < store->num_entries; i++) {
        if (store->offsets[i] < 0) continue;
        memcpy(fresh + pos, store->bytes + store->offsets[i],
               (size_t)store->sizes[i]);
        store->offsets[i] = pos;
        pos += store->sizes[i];
    }
    store->bytes = fresh;
    store->current = next;
    store->used = pos;
    store->capacity = (IceTSizeType)capacity;
    return ICET_TRUE;
}

IceTByte *icetTileStoreReserve(IceTTileStore *store, IceTInt entry,
                               IceTSizeType num_bytes)
{
    IceTInt64 need = ((IceTInt64)num_bytes + 7) & ~(IceTInt64)7;
    if (entry < 0 || entry >= store->num_entries || num_bytes < 0) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "No entry %d of %d bytes in"
                       " the image store.", (int)entry, (int)num_bytes);
        return NULL;
    }
    icetTileStoreDrop(store, entry);
    if (store->used + need > store->capacity && !store_grow(store, need)) {
        return NULL;
    }
    store->offsets[entry] = store->used;
    store->sizes[entry] = (IceTSizeType)need;
    store->used += (IceTSizeType)need;
    return store->bytes + store->offsets[entry];
}

IceTSparseImage icetTileStorePut(IceTTileStore *store, IceTInt entry,
                                 IceTSparseImage image)
{
    IceTVoid *bytes = NULL;
    IceTSizeType size = 0;
    IceTByte *copy;
    IceTSparseImage stored;

    if (icetSparseImageIsNull(image)) return image;
    icetSparseImagePackageForSend(image, &bytes, &size);
    if (bytes == NULL || size <= 0) return icetSparseImageNull();
    copy = icetTileStoreReserve(store, entry, size);
    if (copy == NULL) return icetSparseImageNull();
    memcpy(copy, bytes, (size_t)size);
    stored = icetSparseImageUnpackageReceived(copy, size);
    if (icetSparseImageIsNull(stored)) icetTileStoreDrop(store, entry);
    return stored;
}

IceTByte *icetTileStoreBytes(const IceTTileStore *store, IceTInt entry)
{
    if (entry < 0 || entry >= store->num_entries
        || store->offsets[entry] < 0) {
        return NULL;
    }
    return store->bytes + store->offsets[entry];
}

IceTSparseImage icetTileStoreGet(const IceTTileStore *store, IceTInt entry)
{
    /* The bytes were an image when they went in (Put unpacked them, or
     * the caller assigned them), and moving them changed none: only the
     * address is new, so no need to check them again. */
    IceTSparseImage image = icetSparseImageNull();
    image.opaque_internals = icetTileStoreBytes(store, entry);
    return image;
}

void icetTileStoreDrop(IceTTileStore *store, IceTInt entry)
{
    if (entry < 0 || entry >= store->num_entries
        || store->offsets[entry] < 0) {
        return;
    }
    /* The last entry's room is reused at once; others wait for a move. */
    if (store->offsets[entry] + store->sizes[entry] == store->used) {
        store->used = store->offsets[entry];
    }
    store->offsets[entry] = -1;
    store->sizes[entry] = 0;
}
