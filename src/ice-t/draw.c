/* draw.c - what a frame is drawn with: the draw callback, the strategies,
 * the composite order, the geometry bounds and the data replication
 * groups.
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>


#include <stddef.h>
#include <stdlib.h>
#include <string.h>

void icetDrawCallback(IceTDrawCallbackType callback)
{
    /* Kept as a data pointer, as upstream does (POSIX guarantees the
     * round trip). */
    icetStateSetPointer(ICET_DRAW_FUNCTION, (const IceTVoid *)callback);
}

void icetStrategy(IceTEnum which)
{
    if (!icetStrategyValid(which)) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "0x%X is not a multi-tile strategy.",
                       (unsigned)which);
        return;
    }
    icetStateSetInteger(ICET_STRATEGY, (IceTInt)which);
    /* Read back by the frame to decide whether ordering applies. */
    icetStateSetBoolean(ICET_STRATEGY_SUPPORTS_ORDERING, icetStrategySupportsOrdering(which));
}

const char *icetGetStrategyName(void)
{
    IceTEnum which = 0;
    icetGetEnumv(ICET_STRATEGY, &which);
    if (!icetStrategyValid(which)) {
        icetRaiseError(ICET_INVALID_ENUM, "Strategy not defined.");
        return NULL;
    }
    return icetStrategyNameFromEnum(which);
}

void
icetSingleImageStrategy(IceTEnum which)
{
    if (!icetSingleImageStrategyValid(which)) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "Invalid single image strategy 0x%X.",
                       (unsigned)which);
        return;
    }
    icetStateSetInteger(ICET_SINGLE_IMAGE_STRATEGY, (IceTInt)which);
}

const char *
icetGetSingleImageStrategyName(void)
{
    IceTEnum which = 0;
    icetGetEnumv(ICET_SINGLE_IMAGE_STRATEGY, &which);
    return icetSingleImageStrategyNameFromEnum(which);
}

void
icetCompositeOrder(const IceTInt *process_ranks)
{
    IceTInt rank_count = 0;
    IceTInt *inverse;
    IceTInt i;

    icetGetIntegerv(ICET_NUM_PROCESSES, &rank_count);
    if (process_ranks == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "icetCompositeOrder: NULL ranks.");
        return;
    }
    if (rank_count < 1) return;
    /* Built aside and stored only if the list is a permutation, so a bad
     * list changes nothing. */
    inverse = malloc(sizeof(IceTInt)*(size_t)rank_count);
    if (inverse == NULL) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "icetCompositeOrder: no memory for %d ranks.",
                       (int)rank_count);
        return;
    }
    for (i = 0; i < rank_count; i++) inverse[i] = -1;
    for (i = 0; i < rank_count; i++) {
        IceTInt rank = process_ranks[i];
        if (rank < 0 || rank >= rank_count || inverse[rank] != -1) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "icetCompositeOrder: entry %d is %d; the order"
                           " must list each of the %d ranks once.",
                           (int)i, (int)rank, (int)rank_count);
            free(inverse);
            return;
        }
        inverse[rank] = i;
    }
    icetStateSetIntegerv(ICET_COMPOSITE_ORDER, rank_count, process_ranks);
    icetStateSetIntegerv(ICET_PROCESS_ORDERS, rank_count, inverse);
    free(inverse);
}

/* ---- Bounds ------------------------------------------------------------- */

static IceTDouble read_component(const IceTByte *p, IceTEnum type)
{
    switch (type) {
    case ICET_SHORT:  { IceTShort v;  memcpy(&v, p, sizeof(v)); return v; }
    case ICET_INT:    { IceTInt v;    memcpy(&v, p, sizeof(v)); return v; }
    case ICET_FLOAT:  { IceTFloat v;  memcpy(&v, p, sizeof(v)); return v; }
    default:          { IceTDouble v; memcpy(&v, p, sizeof(v)); return v; }
    }
}

void
icetBoundingVertices(IceTInt size, IceTEnum type,
                     IceTSizeType stride, IceTSizeType count,
                     const IceTVoid *pointer)
{
    IceTSizeType type_size;
    IceTDouble *verts;
    IceTSizeType i;
    IceTInt c;

    /* No vertices: the bounds are cleared, whatever the other arguments
     * say (IceT 2.2 does the same; icetBoundingVertices(0, ICET_VOID, 0, 0,
     * NULL) is the usual way to say "no bounds"), through the same stores
     * as any other count. */
    if (count < 1) {
        count = 0;
        type_size = 0;
    } else {
        switch (type) {
        case ICET_SHORT:  type_size = (IceTSizeType)sizeof(IceTShort);  break;
        case ICET_INT:    type_size = (IceTSizeType)sizeof(IceTInt);    break;
        case ICET_FLOAT:  type_size = (IceTSizeType)sizeof(IceTFloat);  break;
        case ICET_DOUBLE: type_size = (IceTSizeType)sizeof(IceTDouble); break;
        default:
            icetRaiseError(ICET_INVALID_ENUM,
                           "icetBoundingVertices: bad type 0x%X.",
                           (unsigned)type);
            return;
        }
        if (size < 1 || size > 4 || stride < 0 || pointer == NULL
            || (IceTInt64)count*3
                   > 0x7FFFFFFF/(IceTInt64)sizeof(IceTDouble)) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "icetBoundingVertices: bad vertices (size %d,"
                           " stride %d, count %d, pointer %p).", (int)size,
                           (int)stride, (int)count, pointer);
            return;
        }
        if (stride == 0) stride = size*type_size;
    }

    verts = icetStateAllocateDouble(ICET_GEOMETRY_BOUNDS, 3*count);
    if (verts == NULL && count > 0) return;
    for (i = 0; i < count; i++) {
        const IceTByte *vertex = (const IceTByte *)pointer
                                 + (size_t)i*(size_t)stride;
        IceTDouble w = 1.0;
        for (c = 0; c < 3; c++) {
            verts[3*i + c] = c < size ? read_component(vertex + c*type_size,
                                                       type)
                                      : 0.0;
        }
        /* Homogeneous points: the bounds hold the 3D point. */
        if (size == 4) w = read_component(vertex + 3*type_size, type);
        if (w != 1.0) {
            for (c = 0; c < 3; c++) verts[3*i + c] /= w;
        }
    }
    icetStateSetInteger(ICET_NUM_BOUNDING_VERTS, count);
}

void
icetBoundingBoxd(IceTDouble x_min, IceTDouble x_max,
                 IceTDouble y_min, IceTDouble y_max,
                 IceTDouble z_min, IceTDouble z_max)
{
    IceTDouble corners[8][3];
    int i;
    for (i = 0; i < 8; i++) {
        corners[i][0] = (i & 1) ? x_max : x_min;
        corners[i][1] = (i & 2) ? y_max : y_min;
        corners[i][2] = (i & 4) ? z_max : z_min;
    }
    icetBoundingVertices(3, ICET_DOUBLE, 0, 8, corners);
}

void
icetBoundingBoxf(IceTFloat x_min, IceTFloat x_max,
                 IceTFloat y_min, IceTFloat y_max,
                 IceTFloat z_min, IceTFloat z_max)
{
    icetBoundingBoxd(x_min, x_max, y_min, y_max,
                     z_min, z_max);
}

/* ---- Data replication ---------------------------------------------------- */

void
icetDataReplicationGroup(IceTInt count, const IceTInt *ranks)
{
    IceTInt process_count = 0, rank = 0;
    IceTBoolean found = ICET_FALSE;
    IceTInt i;

    icetGetIntegerv(ICET_NUM_PROCESSES, &process_count);
    icetGetIntegerv(ICET_RANK, &rank);
    if (count < 1 || count > process_count || ranks == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Data replication group of %d ranks (%p) on %d"
                       " processes.", (int)count, (const void *)ranks,
                       (int)process_count);
        return;
    }
    for (i = 0; i < count; i++) {
        if (ranks[i] < 0 || ranks[i] >= process_count) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "Data replication group entry %d is rank %d of"
                           " %d.", (int)i, (int)ranks[i], (int)process_count);
            return;
        }
        if (ranks[i] == rank) found = ICET_TRUE;
    }
    if (!found) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Rank %d is not in its own data replication group.",
                       (int)rank);
        return;
    }
    icetStateSetIntegerv(ICET_DATA_REPLICATION_GROUP, count, ranks);
    icetStateSetInteger(ICET_DATA_REPLICATION_GROUP_SIZE, count);
}

void
icetDataReplicationGroupColor(IceTInt color)
{
    IceTInt process_count = 0;
    IceTInt *colors, *group;
    IceTInt size = 0;
    IceTInt i;

    icetGetIntegerv(ICET_NUM_PROCESSES, &process_count);
    if (process_count < 1) return;
    colors = icetGetStateBuffer(ICET_STRATEGY_BUFFER_0,
                        (IceTSizeType)(sizeof(IceTInt)*(size_t)process_count));
    group = icetGetStateBuffer(ICET_STRATEGY_BUFFER_1,
                        (IceTSizeType)(sizeof(IceTInt)*(size_t)process_count));
    if (colors == NULL || group == NULL) return;
    /* Collective: every rank learns every colour and keeps the ranks of
     * its own, in rank order. */
    icetCommAllgather(&color, 1, ICET_INT, colors);
    for (i = 0; i < process_count; i++) {
        if (colors[i] == color) group[size++] = i;
    }
    icetDataReplicationGroup(size, group);
}
