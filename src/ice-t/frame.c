/* frame.c - drawing a frame: icetDrawFrame (render through the callback)
 * and icetCompositeImage (composite the caller's buffers) share one
 * routine that sets up the frame's state, runs the strategy and finishes
 * the returned image.
 *
 * Background rule, the same for every strategy: Z_BUFFER fills empty
 * pixels with the requested colour; BLEND composites over transparent
 * black and, only if ICET_CORRECT_COLORED_BACKGROUND is enabled and the
 * requested colour is not transparent black, blends the result over it
 * at the end (ICET_NEED_BACKGROUND_CORRECTION).
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevMatrix.h>
#include <IceTDevProjections.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include "frame_private.h"
#include <IceTDevStrategySelect.h>

#include <stddef.h>
#include <string.h>

static IceTInt get_int(IceTEnum pname)
{
    IceTInt value = 0;
    icetGetIntegerv(pname, &value);
    return value;
}

/* A frame call from inside a frame (a draw callback) is refused at once,
 * without a collective: the ranks are in the middle of the outer frame. */
static IceTBoolean frame_not_nested(const char *who)
{
    IceTBoolean drawing = ICET_FALSE;
    icetGetBooleanv(ICET_IS_DRAWING_FRAME, &drawing);
    if (drawing) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s called while drawing a frame.", who);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* Every rank's checks of a frame call, agreed before any rank goes on:
 * ICET_TRUE if all passed.  A rank whose own checks passed raises
 * ICET_INVALID_OPERATION when another's did not (that rank has raised its
 * own error), so every rank leaves the call with an error and none waits
 * in a collective that the others never reach.  One allgather of an int
 * per rank, whatever the frame. */
#define FRAME_AGREE_STACK 256
static IceTBoolean frame_agree(IceTBoolean ok, const char *who)
{
    IceTInt ranks = get_int(ICET_NUM_PROCESSES), i, mine = ok ? 1 : 0;
    IceTInt stack[FRAME_AGREE_STACK];
    IceTInt *all = stack;
    if (ranks <= 1) return ok;
    if (ranks > FRAME_AGREE_STACK) {
        all = icetGetStateBuffer(ICET_STRATEGY_BUFFER_15,
                    (IceTSizeType)(sizeof(IceTInt)*(size_t)ranks));
        if (all == NULL) return ICET_FALSE;   /* raised */
    }
    icetCommAllgather(&mine, 1, ICET_INT, all);
    for (i = 0; i < ranks; i++) {
        if (all[i] != 1) {
            if (ok) {
                icetRaiseError(ICET_INVALID_OPERATION, "%s: rank %d refused"
                               " its arguments or state; no frame is drawn.",
                               who, (int)i);
            }
            return ICET_FALSE;
        }
    }
    return ok;
}

/* A classic frame's images have one depth a pixel: two (intervals) are
 * for layered frames.  Raises ICET_INVALID_OPERATION naming who if the
 * state asks for them. */
static IceTBoolean classic_depth_format(const char *who)
{
    IceTEnum dformat = 0;
    icetGetEnumv(ICET_DEPTH_FORMAT, &dformat);
    if (dformat == ICET_IMAGE_DEPTH_FLOAT_INTERVAL) {
        icetRaiseError(ICET_INVALID_OPERATION, "%s: DEPTH_FLOAT_INTERVAL is"
                       " a depth format of layered images; classic images"
                       " have DEPTH_FLOAT or DEPTH_NONE.", who);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* Checks that apply to both frame calls; nothing is changed on failure. */
static IceTBoolean frame_allowed(const char *who)
{
    IceTEnum strategy = 0, mode = 0, dformat = 0;

    icetGetEnumv(ICET_STRATEGY, &strategy);
    if (!icetStrategyValid(strategy)) {
        icetRaiseError(ICET_INVALID_ENUM, "%s: strategy not defined.", who);
        return ICET_FALSE;
    }
    if (get_int(ICET_NUM_TILES) < 1) {
        icetRaiseError(ICET_INVALID_OPERATION, "%s: no tiles defined.", who);
        return ICET_FALSE;
    }
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    icetGetEnumv(ICET_DEPTH_FORMAT, &dformat);
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER
        && dformat == ICET_IMAGE_DEPTH_NONE) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: Z buffer compositing needs a depth format.", who);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* A NULL matrix is the identity.  Bounds given in some other space than
 * the one the matrices now describe would cull wrongly, so they go. */
static void store_matrices(const IceTDouble *projection,
                           const IceTDouble *modelview)
{
    IceTDouble identity[16];
    icetMatrixIdentity(identity);
    if ((projection == NULL) != (modelview == NULL)) {
        icetRaiseWarning(ICET_INVALID_VALUE,
                         "Only one of the projection and modelview matrices"
                         " given; the other is taken as the identity.");
    }
    if ((projection == NULL || modelview == NULL)
        && get_int(ICET_NUM_BOUNDING_VERTS) > 0) {
        icetRaiseWarning(ICET_INVALID_VALUE,
                         "Bounds cannot be projected without both matrices;"
                         " they are cleared.");
        icetStateAllocateDouble(ICET_GEOMETRY_BOUNDS, 0);
        icetStateSetInteger(ICET_NUM_BOUNDING_VERTS, 0); /* whole display */
    }
    icetStateSetDoublev(ICET_PROJECTION_MATRIX, 16,
                        projection != NULL ? projection : identity);
    icetStateSetDoublev(ICET_MODELVIEW_MATRIX, 16,
                        modelview != NULL ? modelview : identity);
}

/* Bytes R, G, B, A of the word are (ubyte)(255*c), truncated as upstream
 * (and clamped, so nothing wraps). */
static IceTInt pack_color(const IceTFloat *color)
{
    IceTUByte bytes[4];
    IceTInt word;
    int i;
    for (i = 0; i < 4; i++) {
        IceTFloat scaled = 255.0f*color[i];
        bytes[i] = scaled >= 255.0f ? 255
                 : (scaled > 0.0f ? (IceTUByte)scaled : 0);
    }
    memcpy(&word, bytes, sizeof(word));
    return word;
}

static void store_background(const IceTFloat *requested)
{
    static const IceTFloat transparent[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTEnum mode = 0;
    IceTInt word;
    const IceTFloat *color = requested != NULL ? requested : transparent;

    word = pack_color(color);
    icetStateSetFloatv(ICET_TRUE_BACKGROUND_COLOR, 4, color);
    icetStateSetInteger(ICET_TRUE_BACKGROUND_COLOR_WORD, word);
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        IceTBoolean colored = color[0] != 0.0f || color[1] != 0.0f
                           || color[2] != 0.0f || color[3] != 0.0f;
        icetStateSetFloatv(ICET_BACKGROUND_COLOR, 4, transparent);
        icetStateSetInteger(ICET_BACKGROUND_COLOR_WORD, 0); /* blend over 0 */
        icetStateSetBoolean(ICET_NEED_BACKGROUND_CORRECTION,
            colored && icetIsEnabled(ICET_CORRECT_COLORED_BACKGROUND));
    } else {
        icetStateSetFloatv(ICET_BACKGROUND_COLOR, 4, color);
        icetStateSetInteger(ICET_BACKGROUND_COLOR_WORD, word);
        /* Z_BUFFER: empty pixels take the colour directly. */
        icetStateSetBoolean(ICET_NEED_BACKGROUND_CORRECTION, ICET_FALSE); /* never */
    }
}

/* Every rank's contained-tile mask (a row per rank), how many ranks
 * contribute to each tile and the sum of those counts: what the
 * multi-tile strategies plan with.  SEQUENTIAL composites every tile on
 * every rank and needs none of it. */
static void gather_contained_masks(void)
{
    IceTEnum strategy = 0;
    IceTInt num_tiles = get_int(ICET_NUM_TILES);
    IceTInt num_proc = get_int(ICET_NUM_PROCESSES);
    const IceTBoolean *mine;
    IceTBoolean *all;
    IceTInt *counts;
    IceTInt total = 0;
    IceTInt tile, rank;

    icetGetEnumv(ICET_STRATEGY, &strategy);
    if (strategy == ICET_STRATEGY_SEQUENTIAL) return;
    if ((IceTInt64)num_tiles*num_proc > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%d tiles on %d ranks: too many"
                       " contained-tile flags.", (int)num_tiles,
                       (int)num_proc);
        return;
    }
    all = icetStateAllocateBoolean(ICET_ALL_CONTAINED_TILES_MASKS,
                                   num_tiles*num_proc);
    counts = icetStateAllocateInteger(ICET_TILE_CONTRIB_COUNTS, num_tiles);
    if (all == NULL || counts == NULL) return;
    mine = icetUnsafeStateGetBoolean(ICET_CONTAINED_TILES_MASK);
    icetCommAllgather(mine, num_tiles, ICET_BOOLEAN, all);
    memset(counts, 0, sizeof(IceTInt)*(size_t)num_tiles);
    for (rank = 0; rank < num_proc; rank++) {
        const IceTBoolean *row = all + (IceTInt64)rank*num_tiles;
        for (tile = 0; tile < num_tiles; ++tile) {
            if (row[tile]) {
                counts[tile]++;
                total++;
            }
        }
    }
    icetStateSetInteger(ICET_TOTAL_IMAGE_COUNT, total);
}

/* Runs the strategy with the frame state already set; returns the
 * finished image of the displayed tile (or a slice, or null). */
static IceTImage run_strategy(void)
{
    IceTEnum strategy = 0;
    IceTInt tile = get_int(ICET_TILE_DISPLAYED);
    IceTImage image;

    icetGetEnumv(ICET_STRATEGY, &strategy);
    /* Nothing valid until the strategy says which tile this rank holds. */
    icetStateSetInteger(ICET_VALID_PIXELS_TILE, -1 /* no tile */);
    icetStateSetInteger(ICET_VALID_PIXELS_OFFSET, 0 /* first pixel */);
    icetStateSetInteger(ICET_VALID_PIXELS_NUM, 0 /* pixel count */);

    icetStateSetBoolean(ICET_IS_DRAWING_FRAME, ICET_TRUE);
    image = icetInvokeStrategy(strategy);
    icetStateSetBoolean(ICET_IS_DRAWING_FRAME, ICET_FALSE); /* state may change */

    if (!icetImageIsNull(image) && tile >= 0
        && get_int(ICET_VALID_PIXELS_TILE) == tile) {
        const IceTInt *viewport =
            icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS) + 4*tile;
        if (icetImageGetWidth(image) != viewport[2]
            || icetImageGetHeight(image) != viewport[3]) {
            icetRaiseError(ICET_SANITY_CHECK_FAIL,
                           "Strategy returned a %dx%d image for a %dx%d"
                           " tile.", (int)icetImageGetWidth(image),
                           (int)icetImageGetHeight(image),
                           (int)viewport[2], (int)viewport[3]);
            return icetImageNull();
        }
    }
    if (!icetImageIsNull(image)) icetImageAdjustForOutput(image);
    return image;
}

/* The part of a frame both calls share, after their own checks.
 * valid_viewport is in global display coordinates (or NULL). */
static IceTImage draw_frame(const IceTInt *valid_viewport)
{
    IceTDouble total = 0.0, render = 0.0, read = 0.0;
    IceTImage image;

    icetStateSetInteger(ICET_FRAME_COUNT, get_int(ICET_FRAME_COUNT) + 1);
    icetFrameProjectBounds(valid_viewport);
    gather_contained_masks();
    image = run_strategy();

    icetTimingDrawFrameEnd();
    icetGetDoublev(ICET_TOTAL_DRAW_TIME, &total);
    icetGetDoublev(ICET_RENDER_TIME, &render);
    icetGetDoublev(ICET_BUFFER_READ_TIME, &read);
    icetStateSetDouble(ICET_COMPOSITE_TIME, total - render - read);
    return image;
}

/* Timers, matrices and background: the start of every frame. */
static void begin_frame(const IceTDouble *projection,
                        const IceTDouble *modelview,
                        const IceTFloat *background)
{
    icetStateResetTiming();
    icetTimingDrawFrameBegin();
    store_matrices(projection, modelview);
    store_background(background);
}

IceTImage
icetDrawFrame(const IceTDouble *projection_matrix,
              const IceTDouble *modelview_matrix,
              const IceTFloat *background_color)
{
    const IceTVoid **callback;
    IceTBoolean ok;

    if (!frame_not_nested("icetDrawFrame")) return icetImageNull();
    ok = frame_allowed("icetDrawFrame");
    callback = icetUnsafeStateGetPointer(ICET_DRAW_FUNCTION);
    if (ok && (callback == NULL || callback[0] == NULL)
        && icetTileLayeredCallback() == NULL) {
        icetRaiseError(ICET_INVALID_OPERATION, "Drawing function not set.");
        ok = ICET_FALSE;
    }
    if (ok && icetTileLayeredCallback() == NULL
        && !classic_depth_format("icetDrawFrame")) {
        ok = ICET_FALSE;
    }
    if (ok && !icetFrameLayeredDrawAllowed()) ok = ICET_FALSE;
    if (!frame_agree(ok, "icetDrawFrame")) return icetImageNull();
    begin_frame(projection_matrix, modelview_matrix, background_color);
    icetStateSetBoolean(ICET_PRE_RENDERED, ICET_FALSE); /* the callback draws */
    icetStateSetIntegerv(ICET_RENDERED_VIEWPORT, 0, NULL); /* set per render */
    icetFrameLayeredDrawBegin();
    {
        IceTImage image = draw_frame(NULL);
        icetFrameLayeredDrawEnd();
        return image;
    }
}

/* The image of the caller's buffers, of the full global viewport; the null
 * image after an error (raised). */
static IceTImage caller_image(const IceTFrameBuffers *buffers,
                              IceTSizeType width,
                              IceTSizeType height)
{
    IceTEnum mode = 0;
    const IceTBoolean correct = ICET_FALSE;
    if (buffers->layers < 0) {
        return icetGetStatePointerImage(ICET_RENDER_BUFFER, width, height,
                                        buffers->color, buffers->depth);
    }
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        /* The final blend already puts the true background under. */
        icetStateSetBoolean(ICET_NEED_BACKGROUND_CORRECTION, correct);
    }
    return icetGetStatePointerLayeredImage(ICET_RENDER_BUFFER, width, height,
                                           (IceTLayerCount)buffers->layers,
                                           buffers->color, buffers->depth);
}

IceTImage icetFrameComposite(const IceTFrameBuffers *buffers,
                             const IceTInt *valid_pixels_viewport,
                             const IceTDouble *projection_matrix,
                             const IceTDouble *modelview_matrix,
                             const IceTFloat *background_color,
                             const char *who)
{
    IceTEnum cformat = 0, dformat = 0;
    IceTInt global[4] = { 0, 0, 0, 0 };
    IceTInt buffer_rect[4];
    IceTInt valid[4];
    IceTImage image = icetImageNull();
    IceTBoolean ok;

    if (!frame_not_nested(who)) return icetImageNull();
    ok = frame_allowed(who);
    icetGetEnumv(ICET_COLOR_FORMAT, &cformat);
    icetGetEnumv(ICET_DEPTH_FORMAT, &dformat);
    if (ok && buffers->layers < 0 && !classic_depth_format(who)) {
        ok = ICET_FALSE;
    }
    if (ok && buffers->layers < 0
        && ((cformat != ICET_IMAGE_COLOR_NONE && buffers->color == NULL)
            || (dformat != ICET_IMAGE_DEPTH_NONE && buffers->depth == NULL))) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: a buffer is needed for every format that is not"
                       " NONE (colour %p, depth %p).", who, buffers->color,
                       buffers->depth);
        ok = ICET_FALSE;
    }
    if (ok && valid_pixels_viewport != NULL
        && (valid_pixels_viewport[2] < 0 || valid_pixels_viewport[3] < 0)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: valid pixels viewport of negative size %dx%d.",
                       who, (int)valid_pixels_viewport[2],
                       (int)valid_pixels_viewport[3]);
        ok = ICET_FALSE;
    }

    if (ok) {
        begin_frame(projection_matrix, modelview_matrix, background_color);
        icetGetIntegerv(ICET_GLOBAL_VIEWPORT, global);
        icetStateSetBoolean(ICET_PRE_RENDERED, ICET_TRUE); /* caller's */
        /* May refuse (a layered image too large to address): agreed too. */
        image = caller_image(buffers, global[2], global[3]);
    }
    if (!frame_agree(ok && !icetImageIsNull(image), who)) {
        if (ok) icetTimingDrawFrameEnd();
        return icetImageNull();
    }
    if (valid_pixels_viewport != NULL) {
        /* Buffer coordinates: clip to the buffer, then move onto the
         * display. */
        icetStateSetIntegerv(ICET_RENDERED_VIEWPORT, 4,
                             valid_pixels_viewport);
        buffer_rect[0] = 0;
        buffer_rect[1] = 0;
        buffer_rect[2] = global[2];
        buffer_rect[3] = global[3];
        icetIntersectViewports(valid_pixels_viewport, buffer_rect, valid);
        valid[0] += global[0];
        valid[1] += global[1];
    } else {
        icetStateSetIntegerv(ICET_RENDERED_VIEWPORT, 0, NULL); /* all valid */
    }
    return draw_frame(valid_pixels_viewport != NULL ? valid : NULL);
}

IceTImage
icetCompositeImage(const IceTVoid *color_buffer,
                   const IceTVoid *depth_buffer,
                   const IceTInt *valid_pixels_viewport,
                   const IceTDouble *projection_matrix,
                   const IceTDouble *modelview_matrix,
                   const IceTFloat *background_color)
{
    IceTFrameBuffers buffers;
    buffers.color = color_buffer;
    buffers.depth = depth_buffer;
    buffers.layers = -1;
    return icetFrameComposite(&buffers, valid_pixels_viewport,
                              projection_matrix, modelview_matrix,
                              background_color, "icetCompositeImage");
}
