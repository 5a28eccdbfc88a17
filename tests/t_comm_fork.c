/* ranks: 1 2 4 */
/* t_comm_fork.c - the layered fork's probe and self-sizing receives
 * (icetCommProbe, icetCommRecvAlloc, icetCommSendrecvAlloc) over the MPI
 * communicator: the probed count and the received elements are what the
 * peer sent, and wildcards or bad ranks are refused with
 * ICET_INVALID_VALUE and count -1 instead of being passed to MPI. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevState.h>

#define TAG 4711

/* Rank r sends r + 3 ints (value 100*r + i) to rank r - 1 (the last one to
 * nobody), rank 0 probes and receives from rank 1. */
static void probe_and_receive(void)
{
    const int rank = th_rank(), size = th_size();
    IceTInt out[16];
    int i;
    th_config("fork comm: probe reports the count, receive the elements");
    for (i = 0; i < rank + 3; i++) out[i] = 100*rank + i;
    if (rank > 0) {
        icetCommSendSized(out, (IceTSizeType)sizeof(IceTInt)*(rank + 3),
                          rank - 1, TAG);
    }
    if (rank + 1 < size) {
        IceTCommRecvInfo info;
        const IceTInt *got;
        icetCommProbe(ICET_INT, rank + 1, TAG, &info);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(info.src, rank + 1);
        TH_CHECK_INT(info.tag, TAG);
        TH_CHECK_INT(info.count, rank + 4);
        got = icetCommRecvAlloc(ICET_STRATEGY_BUFFER_1, ICET_INT, rank + 1, TAG);
        TH_CHECK(got != NULL, "no elements received");
        for (i = 0; got != NULL && i < rank + 4; i++) {
            TH_CHECK_INT(got[i], 100*(rank + 1) + i);
        }
    }
    th_config_end();
}

/* Every rank sends its rank + 1 floats to the next and receives from the
 * previous one in one call. */
static void sendrecv_ring(void)
{
    const int rank = th_rank(), size = th_size();
    const int next = (rank + 1) % size, prev = (rank + size - 1) % size;
    IceTFloat out[8];
    const IceTFloat *got;
    int i;
    th_config("fork comm: icetCommSendrecvAlloc around a ring");
    for (i = 0; i <= rank; i++) out[i] = 0.5f*(IceTFloat)(rank*10 + i);
    got = icetCommSendrecvAlloc(out, rank + 1, ICET_FLOAT, next, TAG + 1,
                                ICET_STRATEGY_BUFFER_2, ICET_FLOAT, prev,
                                TAG + 1);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(got != NULL, "nothing received from rank %d", prev);
    for (i = 0; got != NULL && i <= prev; i++) {
        TH_CHECK(got[i] == 0.5f*(IceTFloat)(prev*10 + i),
                 "element %d: %g", i, (double)got[i]);
    }
    th_config_end();
}

static void refused(void)
{
    IceTCommRecvInfo info;
    th_config("fork comm: wildcard or bad source and tag are refused");
    icetCommProbe(ICET_INT, -1, TAG, &info);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(info.count, -1);
    icetCommProbe(ICET_INT, th_size(), TAG, &info);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(info.count, -1);
    icetCommProbe(ICET_INT, 0, -1, &info);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(info.count, -1);
    th_config_end();
}

int t_comm_fork(void)
{
    IceTContext context = icetCreateContext(th_comm());
    probe_and_receive();
    sendrecv_ring();
    icetDiagnostics(ICET_DIAG_OFF);
    refused();
    icetDestroyContext(context);
    return 0;
}
