/* frame_state.h - the facts of the frame being drawn, kept in the context.
 *
 * A frame call (icetDrawFrame, icetCompositeImage,
 * icetCompositeLayeredImage) sets them at its start for the layers below
 * it: whether the images are layered, what the merges must check, and the
 * findings those layers report back up.  They live in the current context,
 * so contexts do not share them; nothing here is process-wide.  Not
 * installed.
 */

#ifndef ICET_FRAME_STATE_H
#define ICET_FRAME_STATE_H

#include <IceT.h>

typedef struct {
    /* Set by the frame call. */
    IceTBoolean overflow_check;   /* merged counts may exceed the maximum */
    /* Set for a stretch of a strategy or a drawing. */
    IceTBoolean si_layered;       /* the single-image strategy running
                                     composites layered sparse images */
    IceTBoolean blend_pieces;     /* pieces blended before the collect */
    IceTBoolean in_callback;      /* the draw callback runs */
    /* Findings of the layers below, read by the frame at its end. */
    IceTBoolean overflowed;       /* a merge cut a list to the maximum */
    IceTBoolean overlapped;       /* a merge met overlapping intervals */
} IceTFrameState;

/* The current context's frame facts, or NULL without a context (readers
 * then take the defaults of a classic frame). */
IceTFrameState *icetFrameState(void);

/* The facts of no frame: classic images, nothing found. */
void icetFrameStateReset(IceTFrameState *frame);

#endif /* ICET_FRAME_STATE_H */
