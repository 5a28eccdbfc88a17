/* ranks: 1 2 3 8 */
/* t_context.c - creating, switching and destroying contexts, the
 * communicator each context duplicates, icetSetContext's validity check,
 * and that calls made with no current context fail cleanly. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevContext.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include <stdlib.h>
#include <string.h>

/* A communicator that only counts Duplicate/Destroy calls and answers
 * rank/size from th_comm(). */
struct counting_data {
    int *duplicates;
    int *destroys;
};

static IceTCommunicator counting_duplicate(IceTCommunicator self);

static void counting_destroy(IceTCommunicator self)
{
    struct counting_data *data = self->data;
    (*data->destroys)++;
    free(data);
    free(self);
}

static int counting_rank(IceTCommunicator self)
{
    (void)self;
    return th_rank();
}

static int counting_size(IceTCommunicator self)
{
    (void)self;
    return th_size();
}

static IceTCommunicator counting_make(int *duplicates, int *destroys)
{
    IceTCommunicator comm = calloc(1, sizeof(*comm));
    struct counting_data *data = calloc(1, sizeof(*data));
    if (comm == NULL || data == NULL) {
        free(comm);
        free(data);
        return NULL;
    }
    data->duplicates = duplicates;
    data->destroys = destroys;
    comm->Duplicate = counting_duplicate;
    comm->Destroy = counting_destroy;
    comm->Comm_rank = counting_rank;
    comm->Comm_size = counting_size;
    comm->data = data;
    return comm;
}

static IceTCommunicator counting_duplicate(IceTCommunicator self)
{
    struct counting_data *data = self->data;
    (*data->duplicates)++;
    return counting_make(data->duplicates, data->destroys);
}

static int destructor_calls = 0;
static IceTContext destructor_saw = NULL;

static void render_layer_destructor(void)
{
    destructor_calls++;
    destructor_saw = icetGetContext();
}

static void create_and_switch(void)
{
    IceTContext a, b;
    IceTInt value = 0;

    th_config("context: a new context is current and knows rank and size");
    TH_CHECK(icetGetContext() == NULL, "context current before the test");
    a = icetCreateContext(th_comm());
    TH_CHECK(a != NULL && icetGetContext() == a, "not current");
    icetGetIntegerv(ICET_RANK, &value);
    TH_CHECK_INT(value, th_rank());
    icetGetIntegerv(ICET_NUM_PROCESSES, &value);
    TH_CHECK_INT(value, th_size());
    TH_CHECK(icetGetState() != NULL, "no state");
    TH_CHECK(icetGetCommunicator() != NULL
             && icetGetCommunicator() != th_comm(),
             "communicator was not duplicated");
    TH_CHECK(icetGetCommunicator()->Comm_size(icetGetCommunicator())
             == th_size(), "duplicate has a different size");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("context: two contexts keep separate states");
    b = icetCreateContext(th_comm());
    TH_CHECK(b != NULL && b != a && icetGetContext() == b, "b not current");
    TH_CHECK(icetGetState() != NULL, "no state in b");
    icetStateSetInteger(ICET_MAGIC_K, 3);
    icetSetContext(a);
    TH_CHECK(icetGetContext() == a, "a not current");
    icetGetIntegerv(ICET_MAGIC_K, &value);
    TH_CHECK(value != 3, "b's value seen in a");
    icetSetContext(b);
    icetGetIntegerv(ICET_MAGIC_K, &value);
    TH_CHECK_INT(value, 3);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("context: destroying a non-current context keeps the current");
    icetSetContext(a);
    icetDestroyContext(b);
    TH_CHECK(icetGetContext() == a, "current changed");
    icetGetIntegerv(ICET_RANK, &value);
    TH_CHECK_INT(value, th_rank());
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("context: destroying the current context leaves none");
    icetDestroyContext(a);
    TH_CHECK(icetGetContext() == NULL, "a context is current");
    th_config_end();

    th_config("context: icetSetContext(NULL) is accepted");
    a = icetCreateContext(th_comm());
    icetSetContext(NULL);
    TH_CHECK(icetGetContext() == NULL, "not NULL");
    TH_CHECK_NO_ICET_ERROR();
    icetSetContext(a);
    icetDestroyContext(a);
    th_config_end();
}

static void magic_and_null(void)
{
    IceTContext a;
    /* Zeroed storage: its first word is not the context magic number. */
    static double fake_storage[16];
    IceTContext fake = (IceTContext)(void *)fake_storage;

    th_config("context: icetSetContext rejects a non-context pointer");
    a = icetCreateContext(th_comm());
    icetDiagnostics(ICET_DIAG_OFF);
    icetSetContext(fake);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetGetContext() == a, "current context changed");
    icetCopyState(fake, a);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCopyState(a, NULL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDestroyContext(fake);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetGetContext() == a, "current context changed");
    icetDestroyContext(a);
    th_config_end();

    th_config("context: a NULL communicator is ICET_INVALID_VALUE");
    icetDiagnostics(ICET_DIAG_OFF); /* no context: global fallback */
    TH_CHECK(icetCreateContext(ICET_COMM_NULL) == NULL, "got a context");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetGetContext() == NULL, "a context is current");
    th_config_end();
}

static void restore_previous(void)
{
    IceTContext a, b, c;

    th_config("context: destroy restores the previously current context");
    a = icetCreateContext(th_comm());
    b = icetCreateContext(th_comm());
    c = icetCreateContext(th_comm());
    icetSetContext(a);
    icetDestroyContext(c);
    TH_CHECK(icetGetContext() == a, "a not restored after destroying c");
    icetSetContext(b);
    icetDestroyContext(a);
    TH_CHECK(icetGetContext() == b, "b not restored after destroying a");
    icetDestroyContext(b);
    TH_CHECK(icetGetContext() == NULL, "context left after destroying b");
    th_config_end();

    th_config("context: render layer destructor runs in its own context");
    destructor_calls = 0;
    destructor_saw = NULL;
    a = icetCreateContext(th_comm());
    b = icetCreateContext(th_comm());
    icetStateSetPointer(ICET_RENDER_LAYER_DESTRUCTOR,
                        (const IceTVoid *)(IceTPointerArithmetic)
                        render_layer_destructor);
    icetSetContext(a);
    icetDestroyContext(b);
    TH_CHECK_INT(destructor_calls, 1);
    TH_CHECK(destructor_saw == b, "destructor ran in another context");
    TH_CHECK(icetGetContext() == a, "a not restored");
    icetDestroyContext(a);
    TH_CHECK_INT(destructor_calls, 1);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void communicator_ownership(void)
{
    int duplicates = 0, destroys = 0;
    IceTCommunicator mine = counting_make(&duplicates, &destroys);
    IceTContext context;
    IceTInt value = -1;

    th_config("context: the context owns a duplicate of the communicator");
    TH_CHECK(mine != NULL, "no communicator");
    if (mine == NULL) return;
    context = icetCreateContext(mine);
    TH_CHECK_INT(duplicates, 1);
    /* The caller may drop its own communicator at once. */
    counting_destroy(mine);
    TH_CHECK_INT(destroys, 1);
    TH_CHECK(icetGetCommunicator() != NULL, "no communicator");
    icetGetIntegerv(ICET_NUM_PROCESSES, &value);
    TH_CHECK_INT(value, th_size());
    icetGetIntegerv(ICET_RANK, &value);
    TH_CHECK_INT(value, th_rank());
    icetDestroyContext(context);
    TH_CHECK_INT(destroys, 2);
    TH_CHECK_INT(duplicates, 1);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void no_context(void)
{
    IceTInt value = 4242;
    IceTBoolean flag = 7;
    IceTVoid *pointer = &value;

    th_config("context: calls without a context fail with an error");
    icetSetContext(NULL);
    icetDiagnostics(ICET_DIAG_OFF);
    icetGetError();
    icetGetIntegerv(ICET_RANK, &value);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetGetBooleanv(ICET_FLOATING_VIEWPORT, &flag);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetGetPointerv(ICET_DRAW_FUNCTION, &pointer);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(value == 4242 && flag == 7 && pointer == &value,
             "outputs written without a context");
    icetEnable(ICET_FLOATING_VIEWPORT);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(!icetIsEnabled(ICET_FLOATING_VIEWPORT), "enabled");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetStateSetInteger(ICET_MAGIC_K, 4);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetGetStateBuffer(ICET_STRATEGY_BUFFER_0, 10) == NULL,
             "buffer without a context");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetUnsafeStateGetInteger(ICET_RANK) == NULL, "state read");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK_INT(icetStateGetType(ICET_RANK), ICET_NULL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetSetColorFormat(0xC002);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetCompositeMode(0x0302);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetTimingRenderBegin();
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetStateResetTiming();
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetStateCheckMemory();
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetGetCommunicator() == NULL, "communicator");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetGetState() == NULL, "state");
    icetDestroyContext(NULL);
    TH_CHECK_NO_ICET_ERROR();
    icetDiagnostics(0x0103);
    th_config_end();
}

int t_context(void)
{
    create_and_switch();
    magic_and_null();
    restore_previous();
    communicator_ownership();
    no_context();
    icetDiagnostics(0x0103); /* restore the context-less default */
    return 0;
}
