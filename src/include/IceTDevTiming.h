/* IceTDevTiming.h - the timers behind the *_TIME state variables.
 *
 * Begin/End pairs add the elapsed wall time to their variable.  Timers of
 * the phases (render, buffer read/write, compress, interlace, blend,
 * collect, layer merge) do not nest with one another; the draw-frame timer
 * (ICET_TOTAL_DRAW_TIME) encloses them.  A Begin while another phase runs,
 * or an End of a phase that is not running, raises
 * ICET_SANITY_CHECK_FAIL and changes nothing.
 */

#ifndef ICET_DEV_TIMING_H
#define ICET_DEV_TIMING_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Zeroes every timing variable and ICET_BYTES_SENT. */
ICET_EXPORT void icetStateResetTiming(void);

ICET_EXPORT void icetTimingRenderBegin(void);
ICET_EXPORT void icetTimingRenderEnd(void);
ICET_EXPORT void icetTimingBufferReadBegin(void);
ICET_EXPORT void icetTimingBufferReadEnd(void);
ICET_EXPORT void icetTimingBufferWriteBegin(void);
ICET_EXPORT void icetTimingBufferWriteEnd(void);
ICET_EXPORT void icetTimingCompressBegin(void);
ICET_EXPORT void icetTimingCompressEnd(void);
ICET_EXPORT void icetTimingInterlaceBegin(void);
ICET_EXPORT void icetTimingInterlaceEnd(void);
ICET_EXPORT void icetTimingBlendBegin(void);
ICET_EXPORT void icetTimingBlendEnd(void);
ICET_EXPORT void icetTimingCollectBegin(void);
ICET_EXPORT void icetTimingCollectEnd(void);
/* Merging fragment lists of layered images: the time is added to
 * ICET_LAYER_MERGE_TIME and to ICET_BLEND_TIME. */
ICET_EXPORT void icetTimingLayerMergeBegin(void);
ICET_EXPORT void icetTimingLayerMergeEnd(void);
ICET_EXPORT void icetTimingDrawFrameBegin(void);
ICET_EXPORT void icetTimingDrawFrameEnd(void);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_TIMING_H */
