/* context_private.h - what the core files share about contexts and state.
 *
 * Not installed.  The context struct and quiet state readers live here so
 * diagnostics and timing can look at the state without raising diagnostics
 * of their own (which could recurse or pile up errors).
 */

#ifndef ICET_CONTEXT_PRIVATE_H
#define ICET_CONTEXT_PRIVATE_H

#include <IceT.h>
#include <IceTDevState.h>

#include "frame_state.h"

#define ICET_CONTEXT_MAGIC ((IceTEnum)0x12358D15)

struct IceTContextStruct {
    IceTEnum magic;
    IceTState state;
    IceTCommunicator communicator;
    IceTFrameState frame;       /* the frame being drawn (frame_state.h) */
};

/* The state of the current context, or NULL (no diagnostic raised). */
IceTState icetStateCurrentQuiet(void);

/* First value of an int/boolean (resp. numeric) slot of the current
 * context; ICET_FALSE without a diagnostic if unset or not available. */
IceTBoolean icetStatePeekInteger(IceTEnum pname, IceTInt *value);
IceTBoolean icetStatePeekDouble(IceTEnum pname, IceTDouble *value);

/* Frees every slot of state and marks it unset. */
void icetStateClearAll(IceTState state);

/* The current state, or NULL after raising ICET_INVALID_OPERATION. */
IceTState icetStateCurrentOrError(const char *caller);

#endif /* ICET_CONTEXT_PRIVATE_H */
