/* tiles.c - the display: tiles of the global logical display, which rank
 * shows each, and the size of the image the draw callback renders into.
 *
 * A rank displays at most one tile.  The global viewport is the bounding
 * box of all tiles; the physical render size grows to the largest tile.
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <limits.h>
#include <stddef.h>

void icetResetTiles(void)
{
    /* No tiles: empty lists, an empty global viewport, no render size. */
    static const IceTInt no_viewport[4] = { 0, 0, 0, 0 };
    static const struct { IceTEnum pname; IceTInt value; } cleared[] = {
        { ICET_NUM_TILES, 0 },        { ICET_TILE_DISPLAYED, -1 },
        { ICET_TILE_MAX_WIDTH, 0 },   { ICET_TILE_MAX_HEIGHT, 0 },
        { ICET_PHYSICAL_RENDER_WIDTH, 0 }, { ICET_PHYSICAL_RENDER_HEIGHT, 0 },
    };
    size_t i;
    for (i = 0; i < sizeof(cleared)/sizeof(cleared[0]); i++) {
        icetStateSetInteger(cleared[i].pname, cleared[i].value);
    }
    icetStateSetIntegerv(ICET_TILE_VIEWPORTS, 0, NULL);   /* 4 per tile */
    icetStateSetIntegerv(ICET_DISPLAY_NODES, 0, NULL);    /* 1 per tile */
    icetStateSetIntegerv(ICET_GLOBAL_VIEWPORT, 4, no_viewport);
}

static IceTInt get_int(IceTEnum pname)
{
    IceTInt value = 0;
    icetGetIntegerv(pname, &value);
    return value;
}

int icetAddTile(IceTInt x, IceTInt y,
                IceTSizeType width, IceTSizeType height,
                int display_rank)
{
    const IceTInt num_tiles = get_int(ICET_NUM_TILES);
    const IceTInt num_processes = get_int(ICET_NUM_PROCESSES);
    const IceTInt rank = get_int(ICET_RANK);
    const IceTInt *old_viewports;
    const IceTInt *old_nodes;
    IceTInt *viewports;
    IceTInt *nodes;
    IceTInt global[4];
    IceTInt64 right, top;
    IceTInt i;

    if (width < 1 || height < 1) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Tile size %dx%d: width and height must be at least 1.",
                       (int)width, (int)height);
        return -1;
    }
    /* Every pixel coordinate of the display must fit an IceTInt. */
    if ((IceTInt64)x + width > INT_MAX || (IceTInt64)y + height > INT_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Tile at %d,%d of %dx%d leaves the integer range.",
                       (int)x, (int)y, (int)width, (int)height);
        return -1;
    }
    if (display_rank < 0 || display_rank >= num_processes) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Display rank %d is not one of the %d processes.",
                       display_rank, (int)num_processes);
        return -1;
    }
    old_nodes = icetUnsafeStateGetInteger(ICET_DISPLAY_NODES);
    for (i = 0; i < num_tiles; i++) {
        if (old_nodes[i] == display_rank) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "Rank %d already displays tile %d.",
                           display_rank, (int)i);
            return -1;
        }
    }

    /* The new lists are built in scratch first: the old ones are read
     * while the slots are resized. */
    viewports = icetGetStateBuffer(ICET_CONTAINED_LIST_BUF,
                  (IceTSizeType)(sizeof(IceTInt)*(4*(size_t)num_tiles + 4)));
    nodes = icetGetStateBuffer(ICET_CONTAINED_MASK_BUF,
                  (IceTSizeType)(sizeof(IceTInt)*((size_t)num_tiles + 1)));
    if (viewports == NULL || nodes == NULL) return -1;
    old_viewports = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    old_nodes = icetUnsafeStateGetInteger(ICET_DISPLAY_NODES);
    for (i = 0; i < 4*num_tiles; i++) viewports[i] = old_viewports[i];
    for (i = 0; i < num_tiles; i++) nodes[i] = old_nodes[i];
    viewports[4*num_tiles + 0] = x;
    viewports[4*num_tiles + 1] = y;
    viewports[4*num_tiles + 2] = width;
    viewports[4*num_tiles + 3] = height;
    nodes[num_tiles] = display_rank;

    /* Bounding box of every tile. */
    global[0] = x;
    global[1] = y;
    right = (IceTInt64)x + width;
    top = (IceTInt64)y + height;
    for (i = 0; i < num_tiles; i++) {
        const IceTInt *v = viewports + 4*i;
        if (v[0] < global[0]) global[0] = v[0];
        if (v[1] < global[1]) global[1] = v[1];
        if ((IceTInt64)v[0] + v[2] > right) right = (IceTInt64)v[0] + v[2];
        if ((IceTInt64)v[1] + v[3] > top) top = (IceTInt64)v[1] + v[3];
    }
    if (right - global[0] > INT_MAX || top - global[1] > INT_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Tile at %d,%d of %dx%d makes the display too large.",
                       (int)x, (int)y, (int)width, (int)height);
        return -1;
    }
    global[2] = (IceTInt)(right - global[0]);
    global[3] = (IceTInt)(top - global[1]);

    icetStateSetIntegerv(ICET_TILE_VIEWPORTS, 4*(num_tiles + 1), viewports);
    icetStateSetIntegerv(ICET_DISPLAY_NODES, num_tiles + 1, nodes);
    icetStateSetInteger(ICET_NUM_TILES, num_tiles + 1);
    icetStateSetIntegerv(ICET_GLOBAL_VIEWPORT, 4, global);
    if (display_rank == rank) {
        icetStateSetInteger(ICET_TILE_DISPLAYED, num_tiles); /* new index */
    }
    if (width > get_int(ICET_TILE_MAX_WIDTH)) {
        icetStateSetInteger(ICET_TILE_MAX_WIDTH, width);
    }
    if (height > get_int(ICET_TILE_MAX_HEIGHT)) {
        icetStateSetInteger(ICET_TILE_MAX_HEIGHT, height);
    }
    /* Grow the render size to hold every tile (never shrink it). */
    {
        IceTInt render_width = get_int(ICET_PHYSICAL_RENDER_WIDTH);
        IceTInt render_height = get_int(ICET_PHYSICAL_RENDER_HEIGHT);
        IceTInt max_width = get_int(ICET_TILE_MAX_WIDTH);
        IceTInt max_height = get_int(ICET_TILE_MAX_HEIGHT);
        if (render_width < max_width || render_height < max_height) {
            icetPhysicalRenderSize(
                render_width < max_width ? max_width : render_width,
                render_height < max_height ? max_height : render_height);
        }
    }
    return num_tiles;
}

void
icetPhysicalRenderSize(IceTInt width, IceTInt height)
{
    const IceTInt max_width = get_int(ICET_TILE_MAX_WIDTH);
    const IceTInt max_height = get_int(ICET_TILE_MAX_HEIGHT);
    if (width < 0 || height < 0) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Physical render size %dx%d is negative.",
                       (int)width, (int)height);
        return;
    }
    /* Stored anyway: the tiles may be reset before the next frame. */
    if (width < max_width || height < max_height) {
        icetRaiseWarning(ICET_INVALID_VALUE,
                         "Physical render size %dx%d is smaller than the"
                         " largest tile (%dx%d).", (int)width, (int)height,
                         (int)max_width, (int)max_height);
    }
    /* Stored even when too small: the warning is the caller's notice. */
    icetStateSetInteger(ICET_PHYSICAL_RENDER_WIDTH, (IceTInt)width);
    icetStateSetInteger(ICET_PHYSICAL_RENDER_HEIGHT, (IceTInt)height);
}
