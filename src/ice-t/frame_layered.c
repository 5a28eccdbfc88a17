/* frame_layered.c - icetCompositeLayeredImage (and the fork's name for it):
 * a frame of icetCompositeImage whose buffers hold several fragments a
 * pixel.
 *
 * The frame itself is icetCompositeImage's; this file checks what is
 * particular to layered input (collectively, so that a bad argument on one
 * rank stops every rank instead of leaving the others waiting), makes the
 * buffers a layered pointer image, and reports a layer-count overflow to
 * every rank at the end.  BLEND mode blends over the requested background
 * in the last stage (decompress_layered.c), so there is no background
 * correction afterwards.  Z_BUFFER mode composites each rank's front-most
 * fragments as an ordinary image.
 */

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>

#include "frame_private.h"
#include "layered_private.h"

#include <stddef.h>

#define LAYERED_COUNTS_BUF ICET_STRATEGY_BUFFER_15

/* Set by icetCompositeLayeredImage for the icetCompositeImage it runs. */
static IceTBoolean pending = ICET_FALSE;
static IceTSizeType pending_layers = 0;
static const IceTVoid *pending_color = NULL;
static const IceTVoid *pending_depth = NULL;

IceTImage icetFrameCallerBuffers(IceTSizeType width,
                                 IceTSizeType height,
                                 const IceTVoid *color_buffer,
                                 const IceTVoid *depth_buffer)
{
    IceTEnum mode = 0;
    const IceTBoolean correct = ICET_FALSE;
    if (!pending) {
        return icetGetStatePointerImage(ICET_RENDER_BUFFER, width, height,
                                        color_buffer, depth_buffer);
    }
    pending = ICET_FALSE;
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        /* The final blend already puts the true background under. */
        icetStateSetBoolean(ICET_NEED_BACKGROUND_CORRECTION, correct);
    }
    return icetGetStatePointerLayeredImage(ICET_RENDER_BUFFER, width, height,
                                           (IceTLayerCount)pending_layers,
                                           pending_color, pending_depth);
}

IceTSizeType icetFrameLayeredSparseLayers(void)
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
    if (!pre_rendered && icetFrameLayeredCallback() != NULL) {
        /* Drawn layered; a tile not rendered gets a cleared image. */
        return icetImageIsLayered(buffers)
            ? icetLayeredImageGetNumLayers(buffers) : 0;
    }
    if (!pre_rendered || !icetImageIsLayered(buffers)) return -1;
    return icetLayeredImageGetNumLayers(buffers);
}

/* ---- The layered draw callback ------------------------------------------ */

void icetLayeredDrawCallback(IceTLayeredDrawCallbackType callback)
{
    /* A data pointer, as for icetDrawCallback. */
    icetStateSetPointer(ICET_LAYERED_DRAW_FUNCTION, (const IceTVoid *)callback);
}

IceTLayeredDrawCallbackType icetFrameLayeredCallback(void)
{
    if (icetStateGetType(ICET_LAYERED_DRAW_FUNCTION) != ICET_POINTER
        || icetStateGetNumEntries(ICET_LAYERED_DRAW_FUNCTION) < 1) {
        return NULL;
    }
    return (IceTLayeredDrawCallbackType)
        icetUnsafeStateGetPointer(ICET_LAYERED_DRAW_FUNCTION)[0];
}

/* Formats and strategy of the current state can composite layered
 * images; raises ICET_INVALID_OPERATION naming who if not. */
static IceTBoolean layered_settings_valid(const char *who)
{
    IceTEnum formats[2] = { 0, 0 }, strategy = 0;
    icetGetEnumv(ICET_COLOR_FORMAT, &formats[0]);
    icetGetEnumv(ICET_DEPTH_FORMAT, &formats[1]);
    icetGetEnumv(ICET_STRATEGY, &strategy);
    if ((formats[0] != ICET_IMAGE_COLOR_RGBA_UBYTE
         && formats[0] != ICET_IMAGE_COLOR_RGBA_FLOAT)
        || formats[1] != ICET_IMAGE_DEPTH_FLOAT) {
        icetRaiseError(ICET_INVALID_OPERATION, "%s: layered images need"
                       " colour RGBA_UBYTE or RGBA_FLOAT and depth"
                       " DEPTH_FLOAT.", who);
        return ICET_FALSE;
    }
    if (icetStrategySupportsLayeredImages(strategy) != ICET_TRUE) {
        icetRaiseError(ICET_INVALID_OPERATION, "%s: strategy %s does not"
                       " composite layered images.", who,
                       icetStrategyNameFromEnum(strategy));
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

IceTBoolean icetFrameLayeredDrawAllowed(void)
{
    return icetFrameLayeredCallback() == NULL
        || layered_settings_valid("icetDrawFrame");
}

void icetFrameLayeredDrawBegin(void)
{
    IceTEnum mode = 0;
    const IceTBoolean correct = ICET_FALSE;
    if (icetFrameLayeredCallback() == NULL) return;
    icetLayeredResetOverflow();
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        /* As for icetCompositeLayeredImage: the blend starts from it. */
        icetStateSetBoolean(ICET_NEED_BACKGROUND_CORRECTION, correct);
    }
}

void icetFrameLayeredDrawEnd(void)
{
    IceTInt flag, ranks = 1, i;
    IceTInt *flags;
    IceTBoolean any = ICET_FALSE;
    if (icetFrameLayeredCallback() == NULL) return;
    /* Layer counts are known only once drawn: always ask everyone. */
    icetGetIntegerv(ICET_NUM_PROCESSES, &ranks);
    flags = icetGetStateBuffer(LAYERED_COUNTS_BUF,
                    (IceTSizeType)(sizeof(IceTInt)*(size_t)ranks));
    if (flags == NULL) return;
    flag = icetLayeredOverflowed() ? 1 : 0;
    icetCommAllgather(&flag, 1, ICET_INT, flags);
    for (i = 0; i < ranks; i++) {
        if (flags[i]) any = ICET_TRUE;
    }
    if (any) {
        icetRaiseError(ICET_INVALID_VALUE, "icetDrawFrame: a pixel collected"
                       " more fragments than IceTLayerCount holds (%d); it"
                       " keeps its front-most ones.  Configure with a wider"
                       " ICET_LAYER_COUNT_T.", (int)ICET_LAYER_COUNT_MAX);
    }
}

/* What this rank brings: its layer count, or -1 if its arguments are bad
 * (reported here, on the rank that made the mistake). */
static IceTInt own_count(const IceTVoid *color_buffer,
                         const IceTVoid *depth_buffer,
                         IceTInt num_layers,
                         const char *who)
{
    if (num_layers < 0 || (IceTInt64)num_layers > ICET_LAYER_COUNT_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %d layers do not fit"
                       " IceTLayerCount (CMake ICET_LAYER_COUNT_T, at most"
                       " %d).", who, (int)num_layers,
                       (int)ICET_LAYER_COUNT_MAX);
        return -1;
    }
    if (num_layers > 0 && (color_buffer == NULL || depth_buffer == NULL)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %d layers need colour and"
                       " depth buffers.", who, (int)num_layers);
        return -1;
    }
    return num_layers;
}

static IceTImage composite_layered(const IceTVoid *color_buffer,
                                   const IceTVoid *depth_buffer,
                                   IceTInt num_layers,
                                   const IceTInt *valid_pixels_viewport,
                                   const IceTDouble *projection_matrix,
                                   const IceTDouble *modelview_matrix,
                                   const IceTFloat *background_color,
                                   const char *who)
{
    /* Never read: stands in for NULL buffers of a rank without layers. */
    static const IceTFloat nothing[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTInt ranks = 1, mine, i;
    IceTInt *counts;
    IceTInt64 total = 0;
    IceTBoolean bad = ICET_FALSE, may_overflow;
    IceTImage image;

    icetGetIntegerv(ICET_NUM_PROCESSES, &ranks);

    /* Everyone's count: tells whether merged counts can overflow, and
     * stops every rank together when one was given bad arguments or has
     * settings that cannot take layered images. */
    mine = layered_settings_valid(who)
         ? own_count(color_buffer, depth_buffer, num_layers, who) : -1;
    counts = icetGetStateBuffer(LAYERED_COUNTS_BUF,
                    (IceTSizeType)(sizeof(IceTInt)*(size_t)ranks));
    if (counts == NULL) return icetImageNull();
    icetCommAllgather(&mine, 1, ICET_INT, counts);
    for (i = 0; i < ranks; i++) {
        if (counts[i] < 0) bad = ICET_TRUE;
        else total += counts[i];
    }
    if (bad) {
        if (mine >= 0) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: another rank passed bad"
                           " layers; no frame is drawn.", who);
        }
        return icetImageNull();
    }
    may_overflow = total > ICET_LAYER_COUNT_MAX;

    icetLayeredResetOverflow();
    /* Merges test each pixel only when the counts could overflow. */
    icetLayeredSetOverflowCheck(may_overflow);
    pending = ICET_TRUE;
    pending_layers = num_layers;
    pending_color = num_layers > 0 ? color_buffer : NULL;
    pending_depth = num_layers > 0 ? depth_buffer : NULL;
    image = icetCompositeImage(num_layers > 0 ? color_buffer : nothing,
                               num_layers > 0 ? depth_buffer : nothing,
                               valid_pixels_viewport, projection_matrix,
                               modelview_matrix, background_color);
    pending = ICET_FALSE;
    icetLayeredSetOverflowCheck(ICET_TRUE);

    if (may_overflow) {
        /* The pixel that overflowed may be on any rank; all report it. */
        IceTInt flag = icetLayeredOverflowed() ? 1 : 0;
        IceTBoolean any = ICET_FALSE;
        icetCommAllgather(&flag, 1, ICET_INT, counts);
        for (i = 0; i < ranks; i++) {
            if (counts[i]) any = ICET_TRUE;
        }
        if (any) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: a pixel collected more"
                           " fragments than IceTLayerCount holds (%d); it"
                           " keeps its front-most ones.  Configure with a"
                           " wider ICET_LAYER_COUNT_T.", who,
                           (int)ICET_LAYER_COUNT_MAX);
        }
    }
    return image;
}

IceTImage
icetCompositeLayeredImage(const IceTVoid *color_buffer,
                          const IceTVoid *depth_buffer,
                          IceTInt num_layers,
                          const IceTInt *valid_pixels_viewport,
                          const IceTDouble *projection_matrix,
                          const IceTDouble *modelview_matrix,
                          const IceTFloat *background_color)
{
    return composite_layered(color_buffer, depth_buffer, num_layers,
                             valid_pixels_viewport, projection_matrix,
                             modelview_matrix, background_color,
                             "icetCompositeLayeredImage");
}

IceTImage
icetCompositeImageLayered(const IceTVoid *color_buffer,
                          const IceTVoid *depth_buffer,
                          IceTInt num_layers,
                          const IceTInt *valid_pixels_viewport,
                          const IceTDouble *projection_matrix,
                          const IceTDouble *modelview_matrix,
                          const IceTFloat *background_color)
{
    return composite_layered(color_buffer, depth_buffer, num_layers,
                             valid_pixels_viewport, projection_matrix,
                             modelview_matrix, background_color,
                             "icetCompositeImageLayered");
}
