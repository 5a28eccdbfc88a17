/* tile_image.c - a rank's own image of one tile, before compositing:
 * rendered through the draw callback or read from the caller's buffers
 * (icetCompositeImage).  Only the part of the tile the geometry bounds
 * cover (ICET_CONTAINED_VIEWPORT) is read; the rest is background.
 *
 * With the floating viewport, geometry that spans several tiles but fits
 * in the render size is rendered once, in a window at the corner of its
 * bounds, and every tile is cut from that one image.
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevMatrix.h>
#include <IceTDevProjections.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include "frame_private.h"
#include "frame_state.h"
#include "layered_private.h"

#include <stddef.h>

/* The frame notes while the draw callback runs (frame_state.h): a callback
 * asking for a tile image would otherwise render itself forever. */
static IceTBoolean in_callback(void)
{
    const IceTFrameState *frame = icetFrameState();
    return frame != NULL && frame->in_callback;
}

static void set_in_callback(IceTFrameState *frame, IceTBoolean running)
{
    if (frame != NULL) frame->in_callback = running;
}

IceTLayeredDrawCallbackType icetTileLayeredCallback(void)
{
    if (icetStateGetType(ICET_LAYERED_DRAW_FUNCTION) != ICET_POINTER
        || icetStateGetNumEntries(ICET_LAYERED_DRAW_FUNCTION) < 1) {
        return NULL;
    }
    return (IceTLayeredDrawCallbackType)
        icetUnsafeStateGetPointer(ICET_LAYERED_DRAW_FUNCTION)[0];
}

IceTSizeType icetTileSparseLayers(void)
{
    IceTBoolean pre_rendered = ICET_FALSE;
    IceTEnum mode = 0;
    IceTImage buffers = icetImageNull();
    icetGetBooleanv(ICET_PRE_RENDERED, &pre_rendered);
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if (mode != ICET_COMPOSITE_MODE_BLEND) return -1;
    if (icetStateGetType(ICET_RENDER_BUFFER) == ICET_VOID) {
        buffers = icetRetrieveStateImage(ICET_RENDER_BUFFER);
    }
    if (!pre_rendered && icetTileLayeredCallback() != NULL) {
        /* Drawn layered; a tile not rendered gets a cleared image. */
        return icetImageIsLayered(buffers)
            ? icetLayeredImageGetNumLayers(buffers) : 0;
    }
    if (!pre_rendered || !icetImageIsLayered(buffers)) return -1;
    return icetLayeredImageGetNumLayers(buffers);
}

typedef struct {
    IceTInt viewport[4];   /* the tile, global coordinates */
    IceTInt region[4];     /* contained viewport within it; may be empty */
    IceTBoolean contained; /* the bounds touch the tile */
} tile_info;

/* No render of this frame may be reused. */
static void forget_render(void)
{
    const IceTInt *nothing = NULL;
    icetStateSetIntegerv(ICET_RENDERED_VIEWPORT, 0, nothing);
}

static IceTBoolean get_tile_info(IceTInt tile, tile_info *info,
                                 const char *who)
{
    IceTInt tile_count = 0;
    IceTBoolean drawing = ICET_FALSE, pre_rendered = ICET_FALSE;
    const IceTInt *all_viewports;
    const IceTBoolean *mask;
    const IceTInt *contained;
    int i;

    icetGetIntegerv(ICET_NUM_TILES, &tile_count);
    if (tile < 0 || tile >= tile_count) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: tile %d does not exist"
                       " (%d tiles).", who, (int)tile, (int)tile_count);
        return ICET_FALSE;
    }
    /* The contained tiles come from a frame.  After one, the callback
     * may render again (tests set ICET_CONTAINED_VIEWPORT by hand and
     * ask for a tile), but the caller's buffers of icetCompositeImage
     * are gone by then. */
    icetGetBooleanv(ICET_IS_DRAWING_FRAME, &drawing);
    if (in_callback()) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s called from the draw callback.", who);
        return ICET_FALSE;
    }
    if (!drawing) icetGetBooleanv(ICET_PRE_RENDERED, &pre_rendered);
    if ((!drawing && (pre_rendered
                      || icetStateGetType(ICET_PRE_RENDERED) != ICET_BOOLEAN))
        || icetStateGetNumEntries(ICET_CONTAINED_TILES_MASK) != tile_count
        || icetStateGetType(ICET_CONTAINED_VIEWPORT) != ICET_INT
        || icetStateGetNumEntries(ICET_CONTAINED_VIEWPORT) != 4) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s called outside of a frame.", who);
        return ICET_FALSE;
    }
    all_viewports = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    mask = icetUnsafeStateGetBoolean(ICET_CONTAINED_TILES_MASK);
    contained = icetUnsafeStateGetInteger(ICET_CONTAINED_VIEWPORT);
    for (i = 0; i < 4; i++) info->viewport[i] = all_viewports[4*tile + i];
    if (drawing) {
        info->contained = mask[tile] ? ICET_TRUE : ICET_FALSE;
    } else {
        /* Outside a frame the viewport may have been set by hand: it
         * alone decides, and the last frame's render is stale. */
        IceTInt overlap[4];
        icetIntersectViewports(contained, info->viewport, overlap);
        info->contained = overlap[2] > 0 && overlap[3] > 0;
        forget_render();
    }
    if (info->contained) {
        icetIntersectViewports(contained, info->viewport, info->region);
    } else {
        info->region[0] = info->viewport[0];
        info->region[1] = info->viewport[1];
        info->region[2] = 0;
        info->region[3] = 0;
    }
    return ICET_TRUE;
}

/* The region relative to a corner. */
static void shift_viewport(const IceTInt *viewport, IceTInt x, IceTInt y,
                           IceTInt *out)
{
    out[0] = viewport[0] - x;
    out[1] = viewport[1] - y;
    out[2] = viewport[2];
    out[3] = viewport[3];
}

static IceTBoolean already_rendered(const IceTInt *window)
{
    const IceTInt *rendered;
    if (icetStateGetType(ICET_RENDERED_VIEWPORT) != ICET_INT
        || icetStateGetNumEntries(ICET_RENDERED_VIEWPORT) != 4) {
        return ICET_FALSE;
    }
    rendered = icetUnsafeStateGetInteger(ICET_RENDERED_VIEWPORT);
    return rendered[0] == window[0] && rendered[1] == window[1]
        && rendered[2] == window[2] && rendered[3] == window[3];
}

/* The layered draw callback for a window; its buffers become the render
 * buffer (a layered pointer image).  Bad answers raise an error and count
 * as no layers, so the frame still completes on every rank. */
static IceTImage render_layered(const IceTInt *window,
                                const IceTInt *readback,
                                IceTInt render_width,
                                IceTInt render_height)
{
    IceTDouble projection[16];
    const IceTVoid *color = NULL, *depth = NULL;
    IceTFrameState *frame = icetFrameState();
    IceTInt layers;
    icetGetViewportProject(window[0], window[1], window[2], window[3],
                           projection);
    icetMatrixPostMultiply(projection,
                           icetUnsafeStateGetDouble(ICET_PROJECTION_MATRIX));
    icetTimingRenderBegin();
    set_in_callback(frame, ICET_TRUE);
    layers = icetTileLayeredCallback()(
        projection, icetUnsafeStateGetDouble(ICET_MODELVIEW_MATRIX),
        readback, &color, &depth);
    set_in_callback(frame, ICET_FALSE);
    icetTimingRenderEnd();
    if (layers < 0 || (IceTInt64)layers > ICET_LAYER_COUNT_MAX
        || (layers > 0 && (color == NULL || depth == NULL))) {
        icetRaiseError(ICET_INVALID_VALUE, "Layered draw callback gave %d"
                       " layers (buffers %p, %p); IceTLayerCount (CMake"
                       " ICET_LAYER_COUNT_T) holds at most %d.", (int)layers,
                       color, depth, (int)ICET_LAYER_COUNT_MAX);
        layers = 0;
    }
    return icetGetStatePointerLayeredImage(ICET_RENDER_BUFFER, render_width,
                                           render_height,
                                           (IceTLayerCount)layers,
                                           layers > 0 ? color : NULL,
                                           layers > 0 ? depth : NULL);
}

/* Calls the draw callback for a render-size window of the display and
 * returns the image, or the null image if the tile needs no rendering.
 * source_viewport receives the tile region's place in the image. */
static IceTImage render_tile(const tile_info *info,
                             IceTInt *source_viewport)
{
    IceTInt render_width, render_height, num_contained = 0;
    IceTInt contained[4] = { 0, 0, 0, 0 };
    IceTInt window[4], readback[4];
    IceTBoolean floating;
    IceTDouble projection[16];
    IceTDrawCallbackType callback;
    const IceTVoid **stored;
    IceTFrameState *frame = icetFrameState();
    IceTImage image;

    if (!info->contained && !icetIsEnabled(ICET_RENDER_EMPTY_IMAGES)) {
        return icetImageNull();
    }
    icetFrameRenderSize(&render_width, &render_height);
    icetGetIntegerv(ICET_CONTAINED_VIEWPORT, contained);
    icetGetIntegerv(ICET_NUM_CONTAINED_TILES, &num_contained);
    floating = icetIsEnabled(ICET_FLOATING_VIEWPORT) && num_contained > 1
        && contained[2] <= render_width && contained[3] <= render_height;

    window[2] = render_width;
    window[3] = render_height;
    if (floating) {
        /* The one image of this frame holds nothing for other tiles. */
        if (!info->contained) return icetImageNull();
        window[0] = contained[0];
        window[1] = contained[1];
        shift_viewport(contained, window[0], window[1], readback);
    } else {
        window[0] = info->viewport[0];
        window[1] = info->viewport[1];
        shift_viewport(info->region, window[0], window[1], readback);
    }
    shift_viewport(info->region, window[0], window[1], source_viewport);
    if (floating && already_rendered(window)) {
        return icetRetrieveStateImage(ICET_RENDER_BUFFER); /* already drawn */
    }

    if (icetTileLayeredCallback() != NULL) {
        image = render_layered(window, readback, render_width,
                               render_height);
        icetStateSetIntegerv(ICET_RENDERED_VIEWPORT, 4, window);
        return image;
    }
    stored = icetUnsafeStateGetPointer(ICET_DRAW_FUNCTION);
    if (stored == NULL || stored[0] == NULL) {
        icetRaiseError(ICET_INVALID_OPERATION, "Drawing function not set.");
        return icetImageNull();
    }
    callback = (IceTDrawCallbackType)stored[0];
    image = icetGetStateBufferImage(ICET_RENDER_BUFFER, render_width,
                                    render_height);
    if (icetImageIsNull(image)) return image;
    icetGetViewportProject(window[0], window[1], window[2], window[3],
                           projection);
    icetMatrixPostMultiply(projection,
                           icetUnsafeStateGetDouble(ICET_PROJECTION_MATRIX));

    icetTimingRenderBegin();
    set_in_callback(frame, ICET_TRUE);
    callback(projection, icetUnsafeStateGetDouble(ICET_MODELVIEW_MATRIX),
             icetUnsafeStateGetFloat(ICET_BACKGROUND_COLOR), readback, image);
    set_in_callback(frame, ICET_FALSE);
    icetTimingRenderEnd();
    icetStateSetIntegerv(ICET_RENDERED_VIEWPORT, 4, window);
    return image;
}

/* The image holding the tile's pixels and where they are in it; the null
 * image when there is nothing to read. */
static IceTImage tile_source(const tile_info *info,
                             IceTInt *source_viewport)
{
    IceTBoolean pre_rendered = ICET_FALSE;
    IceTImage source;

    icetGetBooleanv(ICET_PRE_RENDERED, &pre_rendered);
    if (!pre_rendered) {
        source = render_tile(info, source_viewport);
    } else if (!info->contained) {
        source = icetImageNull();
    } else {
        /* The caller's buffers cover the global viewport. */
        IceTInt global[4];
        icetGetIntegerv(ICET_GLOBAL_VIEWPORT, global);
        shift_viewport(info->region, global[0], global[1], source_viewport);
        source = icetRetrieveStateImage(ICET_RENDER_BUFFER);
    }
    if (info->region[2] < 1 || info->region[3] < 1) return icetImageNull();
    return source;
}

IceTSparseImage
icetGetCompressedTileImage(IceTInt tile)
{
    tile_info info;
    IceTSparseImage sparse;
    IceTImage source;
    IceTInt source_viewport[4], target_viewport[4];
    IceTSizeType layers;

    if (!get_tile_info(tile, &info, "icetGetCompressedTileImage")) {
        return icetSparseImageNull();
    }
    source = tile_source(&info, source_viewport);
    layers = icetTileSparseLayers();
    if (layers >= 0) {
        sparse = icetGetStateBufferSparseLayeredImage(
            ICET_SPARSE_TILE_BUFFER, info.viewport[2], info.viewport[3],
            (IceTLayerCount)layers);
    } else {
        sparse = icetGetStateBufferSparseImage(ICET_SPARSE_TILE_BUFFER,
                                               info.viewport[2],
                                               info.viewport[3]);
    }
    if (icetSparseImageIsNull(sparse)) return sparse;
    if (icetImageIsNull(source)) return sparse;  /* stays cleared */
    shift_viewport(info.region, info.viewport[0], info.viewport[1],
                   target_viewport);
    icetCompressImageRegion(source, source_viewport, target_viewport,
                            info.viewport[2], info.viewport[3], sparse);
    return sparse;
}

IceTSparseImage
icetGetCompressedTileImageParts(IceTInt tile,
                                IceTInt num_parts,
                                IceTInt eventual_parts,
                                IceTBoolean interlace,
                                IceTEnum parts_pname,
                                IceTSparseImage *parts,
                                IceTSizeType *offsets,
                                IceTSizeType *sizes)
{
    static const char who[] = "icetGetCompressedTileImageParts";
    tile_info info;
    IceTSparseImage whole;
    IceTImage source;
    IceTInt source_viewport[4], target_viewport[4];
    IceTSizeType layers, num_pixels, largest = 0, slot;
    IceTByte *slots;
    IceTInt t;

    if (!get_tile_info(tile, &info, who)) return icetSparseImageNull();
    if (num_parts < 2 || eventual_parts < num_parts
        || eventual_parts % num_parts != 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %d parts for %d eventual"
                       " parts.", who, (int)num_parts, (int)eventual_parts);
        return icetSparseImageNull();
    }
    /* Drawn first: a layered callback's layer count, which sizes the
     * parts, is known only then. */
    source = tile_source(&info, source_viewport);
    layers = icetTileSparseLayers();
    if (layers >= 0) {
        whole = icetGetStateBufferSparseLayeredImage(
            ICET_SPARSE_TILE_BUFFER, info.viewport[2], info.viewport[3], 0);
    } else {
        whole = icetGetStateBufferSparseImage(ICET_SPARSE_TILE_BUFFER,
                                              info.viewport[2],
                                              info.viewport[3]);
    }
    if (icetSparseImageIsNull(whole)) return whole;

    num_pixels = (IceTSizeType)info.viewport[2]*info.viewport[3];
    icetSplitPartRanges(num_pixels, num_parts, eventual_parts, interlace,
                        offsets, sizes);
    for (t = 0; t < num_parts; t++) {
        if (sizes[t] > largest) largest = sizes[t];
    }
    slots = icetStateBufferSlots(parts_pname, layers >= 0
        ? icetSparseLayeredImageBufferSize(largest, 1,
                                           (IceTLayerCount)layers)
        : icetSparseImageBufferSize(largest, 1), num_parts, &slot, who);
    if (slots == NULL) return icetSparseImageNull();
    for (t = 0; t < num_parts; t++) {
        IceTByte *at = slots + (size_t)t*(size_t)slot;
        parts[t] = layers >= 0
            ? icetSparseLayeredImageAssignBuffer(at, sizes[t], 1)
            : icetSparseImageAssignBuffer(at, sizes[t], 1);
    }

    if (icetImageIsNull(source)) return whole;  /* the parts stay cleared */
    shift_viewport(info.region, info.viewport[0], info.viewport[1],
                   target_viewport);
    icetCompressImageRegionParts(source, source_viewport, target_viewport,
                                 info.viewport[2], info.viewport[3],
                                 num_parts, offsets, sizes, parts);
    return whole;
}

void
icetGetTileImage(IceTInt tile, IceTImage image)
{
    tile_info info;
    IceTImage source;
    IceTInt source_viewport[4], target_viewport[4];

    if (!get_tile_info(tile, &info, "icetGetTileImage")) return;
    if (icetImageIsNull(image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetGetTileImage: no image to write to.");
        return;
    }
    icetImageSetDimensions(image, info.viewport[2], info.viewport[3]);
    if (icetImageGetNumPixels(image)
        != (IceTInt64)info.viewport[2]*info.viewport[3]) {
        return;  /* too small: SetDimensions raised the error */
    }
    source = tile_source(&info, source_viewport);
    if (icetImageIsNull(source)) {
        icetClearImage(image);
        return;
    }
    shift_viewport(info.region, info.viewport[0], info.viewport[1],
                   target_viewport);
    icetTimingBufferReadBegin();
    icetImageCopyRegion(source, source_viewport, image, target_viewport);
    icetImageClearAroundRegion(image, target_viewport);
    icetTimingBufferReadEnd();
}
