/* context.c - contexts: a state array plus a private communicator.
 *
 * Unlike upstream, every entry point tolerates the absence of a current
 * context (or a context half torn down): it raises an error and returns.
 */

#include <IceT.h>
#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include "context_private.h"

#include <stdlib.h>

static IceTContext current_context = NULL;

static IceTBoolean
context_valid(const IceTContext context)
{
    return context != NULL && context->magic == ICET_CONTEXT_MAGIC;
}

IceTState
icetStateCurrentQuiet(void)
{
    return current_context ? current_context->state : NULL;
}

IceTContext
icetCreateContext(IceTCommunicator comm)
{
    IceTContext context;
    IceTCommunicator duplicate;

    if (comm == NULL || comm->Duplicate == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetCreateContext needs a communicator");
        return NULL;
    }
    context = malloc(sizeof(*context));
    if (context == NULL) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "Could not allocate a context");
        return NULL;
    }
    duplicate = comm->Duplicate(comm);
    if (duplicate == NULL) {
        free(context);
        icetRaiseError(ICET_INVALID_VALUE,
                       "Could not duplicate the communicator");
        return NULL;
    }
    context->magic = ICET_CONTEXT_MAGIC;
    context->communicator = duplicate;
    icetFrameStateReset(&context->frame);
    context->state = icetStateCreate();
    if (context->state == NULL) {
        duplicate->Destroy(duplicate);
        context->magic = 0;
        free(context);
        return NULL;
    }

    current_context = context;
    icetStateSetDefaults();
    return context;
}

/* Render layers store a void(*)(void) as a pointer state value. */
typedef void (*layer_destructor)(void);

static void
call_render_layer_destructor(void)
{
    const IceTVoid *pointer = NULL;
    if (icetStateGetType(ICET_RENDER_LAYER_DESTRUCTOR) != ICET_POINTER
        || icetStateGetNumEntries(ICET_RENDER_LAYER_DESTRUCTOR) < 1) {
        return;
    }
    pointer = icetUnsafeStateGetPointer(ICET_RENDER_LAYER_DESTRUCTOR)[0];
    if (pointer != NULL) {
        ((layer_destructor)(IceTPointerArithmetic)pointer)();
    }
}

void
icetDestroyContext(IceTContext context)
{
    IceTContext previous = current_context;
    IceTState state;
    IceTCommunicator comm;

    if (context == NULL) return;
    if (!context_valid(context)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetDestroyContext: not an IceT context");
        return;
    }

    current_context = context;
    call_render_layer_destructor();

    /* Detach before freeing so that diagnostics raised while the
     * communicator is destroyed find no dangling state. */
    state = context->state;
    context->state = NULL;
    icetStateDestroy(state);
    comm = context->communicator;
    context->communicator = NULL;
    if (comm != NULL && comm->Destroy != NULL) comm->Destroy(comm);

    context->magic = 0;
    free(context);
    current_context = (previous == context) ? NULL : previous;
}

IceTContext
icetGetContext(void)
{
    return current_context;
}

void
icetSetContext(IceTContext context)
{
    if (context != NULL && !context_valid(context)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetSetContext: not an IceT context");
        return;
    }
    current_context = context;
}

void
icetCopyState(IceTContext dest, const IceTContext src)
{
    if (!context_valid(dest) || !context_valid(src)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetCopyState: not an IceT context");
        return;
    }
    icetStateCopy(dest->state, src->state);
}

IceTState
icetGetState(void)
{
    return icetStateCurrentQuiet();
}

IceTCommunicator
icetGetCommunicator(void)
{
    if (current_context == NULL || current_context->communicator == NULL) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "icetGetCommunicator called without a current "
                       "IceT context");
        return NULL;
    }
    return current_context->communicator;
}

IceTFrameState *icetFrameState(void)
{
    return current_context != NULL ? &current_context->frame : NULL;
}

void icetFrameStateReset(IceTFrameState *frame)
{
    frame->overflow_check = ICET_TRUE;
    frame->si_layered = ICET_FALSE;
    frame->blend_pieces = ICET_FALSE;
    frame->in_callback = ICET_FALSE;
    frame->overflowed = ICET_FALSE;
    frame->overlapped = ICET_FALSE;
}
