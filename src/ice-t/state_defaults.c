/* state_defaults.c - the state of a freshly created context: the values
 * IceT 2.2 gives one, and this library's own layered state. */

#include <IceT.h>
#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevPorting.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include "context_private.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>

/* Reads an integer environment variable that must exceed `minimum`.
 * Unset gives the default silently; anything unusable is an error. */
static IceTInt
env_integer(const char *name, long minimum, IceTInt fallback)
{
    char text[64];
    char *end;
    long value;

    if (!icetGetEnv(name, text, (IceTSizeType)sizeof(text))) return fallback;
    errno = 0;
    value = strtol(text, &end, 10);
    while (*end == ' ' || *end == '\t' || *end == '\n') end++;
    if (end == text || *end != '\0' || errno != 0
        || value <= minimum || value > INT_MAX) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Environment variable %s must be an integer greater "
                       "than %ld, not \"%s\"; using %d",
                       name, minimum, text, (int)fallback);
        return fallback;
    }
    return (IceTInt)value;
}

static void
set_identity_orders(IceTInt num_proc)
{
    IceTInt *order = icetStateAllocateInteger(ICET_COMPOSITE_ORDER, num_proc);
    IceTInt *inverse;
    IceTInt i;
    if (order == NULL) return;
    for (i = 0; i < num_proc; i++) order[i] = i;
    inverse = icetStateAllocateInteger(ICET_PROCESS_ORDERS, num_proc);
    if (inverse == NULL) return;
    for (i = 0; i < num_proc; i++) inverse[i] = i;
}

static void
set_process_defaults(void)
{
    IceTCommunicator communicator = icetGetCommunicator();
    const IceTInt one = 1;
    IceTInt rank = 0;
    IceTInt num_proc = 1;
    if (communicator != NULL) {
        rank = communicator->Comm_rank(communicator);
        num_proc = communicator->Comm_size(communicator);
    }
    if (num_proc < 1 || rank < 0 || rank >= num_proc) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "Communicator reports rank %d of %d processes",
                       (int)rank, (int)num_proc);
        rank = 0;
        num_proc = 1;
    }
    icetStateSetInteger(ICET_RANK, rank);
    icetStateSetInteger(ICET_NUM_PROCESSES, num_proc);
    set_identity_orders(num_proc);
    /* Alone in its group until told otherwise. */
    icetStateSetIntegerv(ICET_DATA_REPLICATION_GROUP, 1, &rank);
    icetStateSetIntegerv(ICET_DATA_REPLICATION_GROUP_SIZE, 1, &one);
}

/* One-value defaults, grouped as IceT.h declares them.  Enumerations are
 * stored as int; ICET_STRATEGY_UNDEFINED (0xFFFFFFFF) reads back as -1. */
static const struct { IceTEnum pname; IceTInt value; } int_defaults[] = {
    { ICET_BACKGROUND_COLOR_WORD,  0 },
    { ICET_PHYSICAL_RENDER_WIDTH,  0 },
    { ICET_PHYSICAL_RENDER_HEIGHT, 0 },
    { ICET_COLOR_FORMAT,           (IceTInt)ICET_IMAGE_COLOR_RGBA_UBYTE },
    { ICET_DEPTH_FORMAT,           (IceTInt)ICET_IMAGE_DEPTH_FLOAT },
    { ICET_NUM_TILES,              0 },
    { ICET_TILE_MAX_WIDTH,         0 },
    { ICET_TILE_MAX_HEIGHT,        0 },
    { ICET_TILE_DISPLAYED,         -1 },
    { ICET_NUM_BOUNDING_VERTS,     0 },
    { ICET_STRATEGY,               -1 },
    { ICET_SINGLE_IMAGE_STRATEGY,
      (IceTInt)ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC },
    { ICET_COMPOSITE_MODE,         (IceTInt)ICET_COMPOSITE_MODE_Z_BUFFER },
    { ICET_FRAME_COUNT,            0 },
    { ICET_VALID_PIXELS_TILE,      -1 },
    { ICET_VALID_PIXELS_OFFSET,    0 },
    { ICET_VALID_PIXELS_NUM,       0 },
    { ICET_DRAW_TIME_ID,           0 },
    { ICET_SUBFUNC_TIME_ID,        0 },
};

static const struct { IceTEnum pname; IceTBoolean value; } flag_defaults[] = {
    { ICET_RENDER_LAYER_HOLDS_BUFFER,  ICET_FALSE },
    { ICET_IS_DRAWING_FRAME,           ICET_FALSE },
    { ICET_FLOATING_VIEWPORT,          ICET_TRUE },
    { ICET_ORDERED_COMPOSITE,          ICET_FALSE },
    { ICET_CORRECT_COLORED_BACKGROUND, ICET_FALSE },
    { ICET_COMPOSITE_ONE_BUFFER,       ICET_TRUE },
    { ICET_INTERLACE_IMAGES,           ICET_TRUE },
    { ICET_COLLECT_IMAGES,             ICET_TRUE },
    { ICET_RENDER_EMPTY_IMAGES,        ICET_FALSE },
};

/* Set but empty: int lists that grow with tiles, and the bounds. */
static const IceTEnum empty_int_lists[] = {
    ICET_TILE_VIEWPORTS, ICET_DISPLAY_NODES
};

/* Pointers that start out NULL. */
static const IceTEnum null_pointers[] = {
    ICET_DRAW_FUNCTION, ICET_RENDER_LAYER_DESTRUCTOR
};

#define COUNT_OF(array) (sizeof(array) / sizeof((array)[0]))

void
icetStateSetDefaults(void)
{
    static const IceTFloat no_color[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    static const IceTInt no_viewport[4] = { 0, 0, 0, 0 };
    IceTState state = icetStateCurrentOrError("icetStateSetDefaults");
    IceTInt magic_k, max_split;
    size_t i;

    if (state == NULL) return;
    /* Start from nothing, so "NOT SET" rows really are unset. */
    icetStateClearAll(state);

    /* Diagnostics first: later defaults may raise errors that print. */
    icetStateSetInteger(ICET_DIAGNOSTIC_LEVEL,
                        (IceTInt)(ICET_DIAG_ALL_NODES | ICET_DIAG_WARNINGS));
    set_process_defaults();

    for (i = 0; i < COUNT_OF(int_defaults); i++) {
        icetStateSetInteger(int_defaults[i].pname, int_defaults[i].value);
    }
    for (i = 0; i < COUNT_OF(flag_defaults); i++) {
        icetStateSetBoolean(flag_defaults[i].pname, flag_defaults[i].value);
    }
    for (i = 0; i < COUNT_OF(empty_int_lists); i++) {
        icetStateSetIntegerv(empty_int_lists[i], 0, NULL);
    }
    for (i = 0; i < COUNT_OF(null_pointers); i++) {
        icetStateSetPointer(null_pointers[i], NULL);
    }
    icetStateAllocateDouble(ICET_GEOMETRY_BOUNDS, 0);
    icetStateSetFloatv(ICET_BACKGROUND_COLOR, 4, no_color);
    icetStateSetIntegerv(ICET_GLOBAL_VIEWPORT, 4, no_viewport);

    /* Read at creation only, as upstream: later env changes need a new
     * context. */
    magic_k = env_integer("ICET_MAGIC_K", 1, ICET_MAGIC_K_DEFAULT);
    max_split = env_integer("ICET_MAX_IMAGE_SPLIT", 0,
                            ICET_MAX_IMAGE_SPLIT_DEFAULT);
    icetStateSetIntegerv(ICET_MAGIC_K, 1, &magic_k);
    icetStateSetIntegerv(ICET_MAX_IMAGE_SPLIT, 1, &max_split);

    icetStateResetTiming();
}
