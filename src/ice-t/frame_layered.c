/* frame_layered.c - icetCompositeLayeredImage (and the fork's name for it):
 * a frame of icetCompositeImage whose buffers hold several fragments a
 * pixel.
 *
 * The frame itself is icetFrameComposite's (frame.c), handed the layered
 * buffers; this file checks what is particular to layered input
 * (collectively, so that a bad argument on one rank stops every rank
 * instead of leaving the others waiting), tells the merges whether lists
 * can overflow, and reports an overflow to every rank at the end.  BLEND mode blends over the requested background
 * in the last stage (blend_layered.c), so there is no background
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

/* ---- The layered draw callback ------------------------------------------ */

void icetLayeredDrawCallback(IceTLayeredDrawCallbackType callback)
{
    /* A data pointer, as for icetDrawCallback. */
    icetStateSetPointer(ICET_LAYERED_DRAW_FUNCTION, (const IceTVoid *)callback);
}

/* Formats and strategy of the current state can composite layered
 * images; raises ICET_INVALID_OPERATION naming who if not. */
static IceTBoolean layered_settings_valid(const char *who)
{
    IceTEnum formats[2] = { 0, 0 }, strategy = 0, mode = 0;
    icetGetEnumv(ICET_COLOR_FORMAT, &formats[0]);
    icetGetEnumv(ICET_DEPTH_FORMAT, &formats[1]);
    icetGetEnumv(ICET_STRATEGY, &strategy);
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if ((formats[0] != ICET_IMAGE_COLOR_RGBA_UBYTE
         && formats[0] != ICET_IMAGE_COLOR_RGBA_FLOAT)
        || (formats[1] != ICET_IMAGE_DEPTH_FLOAT
            && formats[1] != ICET_IMAGE_DEPTH_FLOAT_INTERVAL)) {
        icetRaiseError(ICET_INVALID_OPERATION, "%s: layered images need"
                       " colour RGBA_UBYTE or RGBA_FLOAT and depth"
                       " DEPTH_FLOAT or DEPTH_FLOAT_INTERVAL.", who);
        return ICET_FALSE;
    }
    if (formats[1] == ICET_IMAGE_DEPTH_FLOAT_INTERVAL
        && mode != ICET_COMPOSITE_MODE_BLEND) {
        icetRaiseError(ICET_INVALID_OPERATION, "%s: DEPTH_FLOAT_INTERVAL"
                       " (early blending) needs BLEND compositing; Z_BUFFER"
                       " takes DEPTH_FLOAT.", who);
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
    return icetTileLayeredCallback() == NULL
        || layered_settings_valid("icetDrawFrame");
}

void icetFrameLayeredDrawBegin(void)
{
    IceTEnum mode = 0;
    const IceTBoolean correct = ICET_FALSE;
    if (icetTileLayeredCallback() == NULL) return;
    icetLayeredResetOverflow();
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        /* As for icetCompositeLayeredImage: the blend starts from it. */
        icetStateSetBoolean(ICET_NEED_BACKGROUND_CORRECTION, correct);
    }
}

/* Whether the state's layered images carry intervals (early blending). */
static IceTBoolean frame_has_intervals(void)
{
    IceTEnum dformat = 0;
    icetGetEnumv(ICET_DEPTH_FORMAT, &dformat);
    return dformat == ICET_IMAGE_DEPTH_FLOAT_INTERVAL;
}

/* The findings of the merges, which may be on any rank, told to every rank
 * (one allgather into buf, sized for the ranks): a cut list
 * (ICET_LAYER_COUNT_T too narrow) and overlapping intervals. */
static void report_findings(IceTInt *buf, const char *who)
{
    IceTInt ranks = 1, mine = 0, any = 0, i;
    icetGetIntegerv(ICET_NUM_PROCESSES, &ranks);
    if (icetLayeredOverflowed()) mine |= 1;
    if (icetLayeredOverlapped()) mine |= 2;
    icetCommAllgather(&mine, 1, ICET_INT, buf);
    for (i = 0; i < ranks; i++) any |= buf[i];
    if (any & 1) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: a pixel collected more"
                       " fragments than IceTLayerCount holds (%d); it"
                       " keeps its front-most ones.  Configure with a"
                       " wider ICET_LAYER_COUNT_T.", who,
                       (int)ICET_LAYER_COUNT_MAX);
    }
    if (any & 2) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: fragments of different"
                       " ranks overlap in depth (a front depth before"
                       " another fragment's back); intervals of a domain"
                       " decomposition never do.  They were not blended"
                       " early.", who);
    }
}

void icetFrameLayeredDrawEnd(void)
{
    IceTInt ranks = 1;
    IceTInt *flags;
    if (icetTileLayeredCallback() == NULL) return;
    /* Layer counts are known only once drawn: always ask everyone. */
    icetGetIntegerv(ICET_NUM_PROCESSES, &ranks);
    flags = icetGetStateBuffer(LAYERED_COUNTS_BUF,
                    (IceTSizeType)(sizeof(IceTInt)*(size_t)ranks));
    if (flags == NULL) return;
    report_findings(flags, "icetDrawFrame");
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
    IceTFrameBuffers buffers;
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
    /* Merges need not expect long lists when the counts rule them out. */
    icetLayeredSetOverflowCheck(may_overflow);
    buffers.color = num_layers > 0 ? color_buffer : NULL;
    buffers.depth = num_layers > 0 ? depth_buffer : NULL;
    buffers.layers = num_layers;
    image = icetFrameComposite(&buffers, valid_pixels_viewport,
                               projection_matrix, modelview_matrix,
                               background_color, who);
    icetLayeredSetOverflowCheck(ICET_TRUE);

    if (may_overflow || frame_has_intervals()) {
        /* What a merge found may be on any rank; all report it. */
        report_findings(counts, who);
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
