/* ranks: 1 2 3 4 8 */
/* t_comm.c - the core's communication wrappers (src/ice-t/communication*.c).
 *
 * Three communicators, all with upstream's struct layout:
 *  - a recording one (no MPI) that logs what reaches it, for argument
 *    checks, ICET_BYTES_SENT accounting and pass-through;
 *  - the MPI layer (probe registered) and
 *  - a hand-written MPI wrapper that registers no probe, as a communicator
 *    written for upstream would be (upstream_comm.c),
 * the last two running the sized-message protocol with real data. */

#include "harness.h"
#include "upstream_comm.h"

#include <IceTDevCommunication.h>
#include <IceTDevContext.h>
#include <IceTDevState.h>

#include <limits.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#define CHUNK ((int)ICET_COMM_SIZED_CHUNK)

static int g_rank, g_size;

/* ------------------------------------------------------------------ */
/* The recording communicator: size 4, rank 1, touches no buffer.      */

#define REC_SIZE 4
#define REC_RANK 1

typedef struct {
    int calls;
    const char *last;
    const void *sendbuf;
    void *recvbuf;
    int count, recvcount, peer, tag, root;
    IceTEnum type;
    int have_arrays, counts[REC_SIZE], offsets[REC_SIZE];
    int subset_count;
    IceTInt32 subset_ranks[REC_SIZE];
    int waits;
    struct IceTCommRequestStruct request;
    int live;
} Record;

static Record g_rec;

static void note(const char *op)
{
    g_rec.calls++;
    g_rec.last = op;
}

static IceTCommunicator rec_duplicate(IceTCommunicator self);
static void rec_destroy(IceTCommunicator self)
{
    g_rec.live--;
    free(self);
}
static IceTCommunicator rec_subset(IceTCommunicator self, int count,
                                   const IceTInt32 *ranks)
{
    (void)self;
    note("Subset");
    g_rec.subset_count = count;
    memcpy(g_rec.subset_ranks, ranks, sizeof(IceTInt32) * (size_t)count);
    return ICET_COMM_NULL;
}
static void rec_barrier(IceTCommunicator self)
{
    (void)self;
    note("Barrier");
}
static void rec_p2p(const char *op, const void *sendbuf, void *recvbuf,
                    int count, IceTEnum type, int peer, int tag)
{
    note(op);
    g_rec.sendbuf = sendbuf;
    g_rec.recvbuf = recvbuf;
    g_rec.count = count;
    g_rec.type = type;
    g_rec.peer = peer;
    g_rec.tag = tag;
}
static void rec_send(IceTCommunicator self, const void *buf, int count,
                     IceTEnum type, int dest, int tag)
{
    (void)self;
    rec_p2p("Send", buf, NULL, count, type, dest, tag);
}
static void rec_recv(IceTCommunicator self, void *buf, int count,
                     IceTEnum type, int src, int tag)
{
    (void)self;
    rec_p2p("Recv", NULL, buf, count, type, src, tag);
}
static void rec_sendrecv(IceTCommunicator self, const void *sendbuf,
                         int sendcount, IceTEnum sendtype, int dest,
                         int sendtag, void *recvbuf, int recvcount,
                         IceTEnum recvtype, int src, int recvtag)
{
    (void)self;
    (void)recvtype;
    (void)src;
    (void)recvtag;
    rec_p2p("Sendrecv", sendbuf, recvbuf, sendcount, sendtype, dest, sendtag);
    g_rec.recvcount = recvcount;
}
static void rec_gather(IceTCommunicator self, const void *sendbuf, int count,
                       IceTEnum type, void *recvbuf, int root)
{
    (void)self;
    rec_p2p("Gather", sendbuf, recvbuf, count, type, -1, -1);
    g_rec.root = root;
}
static void rec_gatherv(IceTCommunicator self, const void *sendbuf,
                        int count, IceTEnum type, void *recvbuf,
                        const int *counts, const int *offsets, int root)
{
    (void)self;
    rec_p2p("Gatherv", sendbuf, recvbuf, count, type, -1, -1);
    g_rec.root = root;
    g_rec.have_arrays = counts != NULL && offsets != NULL;
    if (g_rec.have_arrays) {
        memcpy(g_rec.counts, counts, sizeof(g_rec.counts));
        memcpy(g_rec.offsets, offsets, sizeof(g_rec.offsets));
    }
}
static void rec_allgather(IceTCommunicator self, const void *sendbuf,
                          int count, IceTEnum type, void *recvbuf)
{
    (void)self;
    rec_p2p("Allgather", sendbuf, recvbuf, count, type, -1, -1);
}
static void rec_alltoall(IceTCommunicator self, const void *sendbuf,
                         int count, IceTEnum type, void *recvbuf)
{
    (void)self;
    rec_p2p("Alltoall", sendbuf, recvbuf, count, type, -1, -1);
}
static IceTCommRequest rec_isend(IceTCommunicator self, const void *buf,
                                 int count, IceTEnum type, int dest, int tag)
{
    (void)self;
    rec_p2p("Isend", buf, NULL, count, type, dest, tag);
    return &g_rec.request;
}
static IceTCommRequest rec_irecv(IceTCommunicator self, void *buf, int count,
                                 IceTEnum type, int src, int tag)
{
    (void)self;
    rec_p2p("Irecv", NULL, buf, count, type, src, tag);
    return &g_rec.request;
}
static void rec_wait(IceTCommunicator self, IceTCommRequest *request)
{
    (void)self;
    note("Wait");
    g_rec.waits++;
    *request = ICET_COMM_REQUEST_NULL;
}
static int rec_waitany(IceTCommunicator self, int count,
                       IceTCommRequest *requests)
{
    int i;
    (void)self;
    note("Waitany");
    for (i = 0; i < count; i++) {
        if (requests[i] != ICET_COMM_REQUEST_NULL) {
            requests[i] = ICET_COMM_REQUEST_NULL;
            return i;
        }
    }
    return -1;
}
static int rec_size(IceTCommunicator self)
{
    (void)self;
    return REC_SIZE;
}
static int rec_rank(IceTCommunicator self)
{
    (void)self;
    return REC_RANK;
}

static const struct IceTCommunicatorStruct rec_template = {
    rec_duplicate, rec_destroy, rec_subset, rec_barrier, rec_send, rec_recv,
    rec_sendrecv, rec_gather, rec_gatherv, rec_allgather, rec_alltoall,
    rec_isend, rec_irecv, rec_wait, rec_waitany, rec_size, rec_rank, NULL};

static IceTCommunicator rec_duplicate(IceTCommunicator self)
{
    IceTCommunicator copy = malloc(sizeof(*copy));
    (void)self;
    *copy = rec_template;
    g_rec.live++;
    return copy;
}

static IceTInt bytes_sent(void)
{
    IceTInt value = -1;
    icetGetIntegerv(ICET_BYTES_SENT, &value);
    return value;
}

/* A call that the wrapper must refuse: no forwarding, no bytes counted. */
#define EXPECT_REFUSED(call, error)                                          \
    do {                                                                     \
        int calls_ = g_rec.calls;                                            \
        IceTInt bytes_ = bytes_sent();                                       \
        call;                                                                \
        TH_CHECK_ICET_ERROR(error);                                          \
        TH_CHECK(g_rec.calls == calls_, "%s reached the communicator",       \
                 #call);                                                     \
        TH_CHECK_INT(bytes_sent(), bytes_);                                  \
    } while (0)

static void refused_arguments(void)
{
    IceTInt buf[4] = {0};
    IceTInt32 twice[2] = {0, 0}, outside[2] = {0, REC_SIZE};
    IceTSizeType counts[REC_SIZE] = {1, 1, 1, 1};
    IceTSizeType offsets[REC_SIZE] = {0, 1, -2, 3};
    IceTCommRequest none[2] = {ICET_COMM_REQUEST_NULL, ICET_COMM_REQUEST_NULL};
    int group[3] = {3, 1, 0};

    th_config("wrappers refuse bad arguments with the documented codes");
    EXPECT_REFUSED(icetCommSend(buf, -1, ICET_INT, 0, 0), ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommSend(buf, 1, (IceTEnum)0x1234, 0, 0),
                   ICET_INVALID_ENUM);
    EXPECT_REFUSED(icetCommSend(buf, 1, ICET_POINTER, 0, 0),
                   ICET_INVALID_ENUM);
    EXPECT_REFUSED(icetCommSend(buf, 1, ICET_INT, -1, 0), ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommSend(buf, 1, ICET_INT, REC_SIZE, 0),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommSend(buf, 1, ICET_INT, 0, -3), ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommSend(NULL, 3, ICET_INT, 0, 0), ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommRecv(buf, 1, ICET_INT, REC_SIZE, 0),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommRecv(buf, -5, ICET_BYTE, 0, 0), ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommSendrecv(buf, 1, ICET_INT, 0, 0, buf, 1,
                                    (IceTEnum)0x8009, 0, 0),
                   ICET_INVALID_ENUM);
    EXPECT_REFUSED(icetCommSendrecv(buf, 1, ICET_INT, 0, 0, buf, 1, ICET_INT,
                                    -1, 0),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommGather(buf, 1, ICET_INT, buf, REC_SIZE),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommGather(ICET_IN_PLACE_COLLECT, 1, ICET_INT, NULL, 0),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommGather(buf, 1, ICET_INT, NULL, REC_RANK),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommGatherv(buf, 1, ICET_INT, buf, NULL, offsets,
                                   REC_RANK),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommGatherv(buf, 1, ICET_INT, buf, counts, offsets,
                                   REC_RANK),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommGatherv(ICET_IN_PLACE_COLLECT, 1, ICET_INT, buf,
                                   NULL, NULL, 0),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommAllgather(buf, -2, ICET_INT, buf),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommAllgather(buf, 1, ICET_INT, NULL),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommAlltoall(buf, 1, (IceTEnum)0, buf),
                   ICET_INVALID_ENUM);
    EXPECT_REFUSED(TH_CHECK(icetCommIsend(buf, 1, ICET_INT, 9, 0)
                                == ICET_COMM_REQUEST_NULL,
                            "refused isend gave a request"),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK(icetCommIrecv(NULL, 2, ICET_INT, 0, 0)
                                == ICET_COMM_REQUEST_NULL,
                            "refused irecv gave a request"),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK_INT(icetCommWaitany(-1, none), -1),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommWaitall(-1, none), ICET_INVALID_VALUE);
    EXPECT_REFUSED(icetCommWait(NULL), ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK(icetCommSubset(REC_SIZE + 1, twice)
                                == ICET_COMM_NULL, "subset"),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK(icetCommSubset(2, twice) == ICET_COMM_NULL,
                            "subset"),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK(icetCommSubset(2, outside) == ICET_COMM_NULL,
                            "subset"),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK(icetCommSubset(1, NULL) == ICET_COMM_NULL,
                            "subset"),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK_INT(icetFindRankInGroup(NULL, 3, 0), -1),
                   ICET_INVALID_VALUE);
    EXPECT_REFUSED(TH_CHECK_INT(icetFindRankInGroup(group, -1, 0), -1),
                   ICET_INVALID_VALUE);
    /* An empty message may come without a buffer. */
    icetCommSend(NULL, 0, ICET_INT, 0, 0);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(g_rec.last != NULL && strcmp(g_rec.last, "Send") == 0
                 && g_rec.count == 0,
             "empty send not forwarded");
    th_config_end();
}

#define EXPECT_FORWARDED(op, expected_count, expected_type)                  \
    do {                                                                     \
        TH_CHECK(g_rec.last != NULL && strcmp(g_rec.last, op) == 0,          \
                 "last call %s, expected %s",                                \
                 g_rec.last ? g_rec.last : "none", op);                      \
        TH_CHECK_INT(g_rec.count, expected_count);                           \
        TH_CHECK_INT(g_rec.type, expected_type);                             \
    } while (0)

static void forwarding_and_bytes(void)
{
    IceTByte buf[256];
    IceTSizeType counts[REC_SIZE] = {1, 2, 3, 4};
    IceTSizeType offsets[REC_SIZE] = {0, 1, 3, 6};
    IceTCommRequest reqs[3];
    IceTInt32 sub[2] = {3, 1};
    int group[3] = {3, 1, 0};
    IceTCommunicator dup;
    IceTInt expected = 0;
    int i;

    th_config("wrappers forward arguments and count bytes exactly");
    icetStateSetInteger(ICET_BYTES_SENT, 0); /* count from here */

    icetCommSend(buf, 10, ICET_INT, 3, 7);
    EXPECT_FORWARDED("Send", 10, ICET_INT);
    TH_CHECK(g_rec.sendbuf == buf && g_rec.peer == 3 && g_rec.tag == 7,
             "send arguments changed");
    TH_CHECK_INT(bytes_sent(), expected += 40);

    icetCommRecv(buf, 9, ICET_DOUBLE, 2, 6);
    EXPECT_FORWARDED("Recv", 9, ICET_DOUBLE);
    TH_CHECK(g_rec.recvbuf == buf && g_rec.peer == 2 && g_rec.tag == 6,
             "recv arguments changed");
    TH_CHECK_INT(bytes_sent(), expected);

    icetCommSendrecv(buf, 5, ICET_SHORT, 0, 1, buf + 100, 6, ICET_BYTE, 2, 1);
    EXPECT_FORWARDED("Sendrecv", 5, ICET_SHORT);
    TH_CHECK_INT(g_rec.recvcount, 6);
    TH_CHECK_INT(bytes_sent(), expected += 10);

    icetCommGather(buf, 7, ICET_BYTE, buf + 100, 0);
    EXPECT_FORWARDED("Gather", 7, ICET_BYTE);
    TH_CHECK_INT(bytes_sent(), expected += 7);

    icetCommGather(ICET_IN_PLACE_COLLECT, 7, ICET_BOOLEAN, buf, 0);
    EXPECT_FORWARDED("Gather", 7, ICET_BOOLEAN);
    TH_CHECK(g_rec.sendbuf == ICET_IN_PLACE_COLLECT,
             "in-place marker not passed through");
    TH_CHECK_INT(bytes_sent(), expected += 7);

    icetCommGatherv(buf, 2, ICET_FLOAT, buf + 100, counts, offsets,
                    REC_RANK);
    EXPECT_FORWARDED("Gatherv", 2, ICET_FLOAT);
    TH_CHECK(g_rec.have_arrays, "gatherv arrays dropped at the root");
    for (i = 0; i < REC_SIZE; i++) {
        TH_CHECK_INT(g_rec.counts[i], counts[i]);
        TH_CHECK_INT(g_rec.offsets[i], offsets[i]);
    }
    TH_CHECK_INT(g_rec.root, REC_RANK);
    TH_CHECK_INT(bytes_sent(), expected += 8);

    /* Away from the root the layout is not read, so a bad one passes
     * (an error on one rank only would hang the collective). */
    {
        IceTSizeType bad[REC_SIZE] = {-1, -1, -1, -1};
        icetCommGatherv(buf, 2, ICET_FLOAT, buf + 100, bad, bad, 0);
        EXPECT_FORWARDED("Gatherv", 2, ICET_FLOAT);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK(!g_rec.have_arrays, "layout forwarded away from the root");
        TH_CHECK_INT(bytes_sent(), expected += 8);
    }

    /* Not the root, not in place: layouts are not needed. */
    icetCommGatherv(buf, 3, ICET_INT, NULL, NULL, NULL, 2);
    EXPECT_FORWARDED("Gatherv", 3, ICET_INT);
    TH_CHECK(!g_rec.have_arrays, "invented gatherv arrays");
    TH_CHECK_INT(bytes_sent(), expected += 12);

    icetCommGatherv(ICET_IN_PLACE_COLLECT, 2, ICET_SHORT, buf, counts,
                    offsets, 3);
    EXPECT_FORWARDED("Gatherv", 2, ICET_SHORT);
    TH_CHECK(g_rec.sendbuf == ICET_IN_PLACE_COLLECT, "in-place lost");
    TH_CHECK_INT(bytes_sent(), expected += 4);

    icetCommAllgather(buf, 3, ICET_INT, buf + 100);
    EXPECT_FORWARDED("Allgather", 3, ICET_INT);
    TH_CHECK_INT(bytes_sent(), expected += 12);

    icetCommAlltoall(buf, 2, ICET_DOUBLE, buf + 100);
    EXPECT_FORWARDED("Alltoall", 2, ICET_DOUBLE);
    TH_CHECK_INT(bytes_sent(), expected += 2 * 8 * REC_SIZE);

    reqs[0] = icetCommIsend(buf, 3, ICET_DOUBLE, 1, 2);
    EXPECT_FORWARDED("Isend", 3, ICET_DOUBLE);
    TH_CHECK(reqs[0] == &g_rec.request, "isend request not returned");
    TH_CHECK_INT(bytes_sent(), expected += 24);

    reqs[2] = icetCommIrecv(buf, 4, ICET_FLOAT, 1, 2);
    EXPECT_FORWARDED("Irecv", 4, ICET_FLOAT);
    TH_CHECK_INT(bytes_sent(), expected);

    /* Waitall forwards only live requests; Waitany of none returns -1. */
    reqs[1] = ICET_COMM_REQUEST_NULL;
    g_rec.waits = 0;
    icetCommWaitall(3, reqs);
    TH_CHECK_INT(g_rec.waits, 2);
    TH_CHECK(reqs[0] == NULL && reqs[1] == NULL && reqs[2] == NULL,
             "waitall left requests");
    i = g_rec.calls;
    TH_CHECK_INT(icetCommWaitany(3, reqs), -1);
    TH_CHECK_INT(g_rec.calls, i);
    reqs[2] = &g_rec.request;
    TH_CHECK_INT(icetCommWaitany(3, reqs), 2);
    TH_CHECK(reqs[2] == NULL, "waitany left the request");

    TH_CHECK(icetCommSubset(2, sub) == ICET_COMM_NULL, "subset result");
    TH_CHECK(strcmp(g_rec.last, "Subset") == 0, "subset not forwarded");
    TH_CHECK_INT(g_rec.subset_count, 2);
    TH_CHECK_INT(g_rec.subset_ranks[0], 3);
    TH_CHECK_INT(g_rec.subset_ranks[1], 1);

    icetCommBarrier();
    TH_CHECK(strcmp(g_rec.last, "Barrier") == 0, "barrier not forwarded");
    TH_CHECK_INT(icetCommSize(), REC_SIZE);
    TH_CHECK_INT(icetCommRank(), REC_RANK);
    TH_CHECK_INT(icetFindRankInGroup(group, 3, 0), 2);
    TH_CHECK_INT(icetFindRankInGroup(group, 3, 2), -1);
    TH_CHECK_INT(icetFindRankInGroup(group, 0, 3), -1);
    TH_CHECK_INT(icetFindMyRankInGroup(group, 3), 1);
    TH_CHECK_INT(icetFindMyRankInGroup(group, 1), -1);

    i = g_rec.live;
    dup = icetCommDuplicate();
    TH_CHECK(dup != ICET_COMM_NULL && g_rec.live == i + 1, "no duplicate");
    if (dup) dup->Destroy(dup);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void large_counts(void)
{
    IceTByte tiny[1];

    /* The recording communicator reads nothing, so huge counts are safe. */
    th_config("counts above 2^30 warn; ICET_BYTES_SENT saturates");
    icetStateSetInteger(ICET_BYTES_SENT, 0); /* count from here */
    icetCommSend(tiny, 1 << 30, ICET_BYTE, 0, 0);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(bytes_sent(), 1 << 30);
    icetCommSend(tiny, (1 << 30) + 1, ICET_BYTE, 0, 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE); /* the warning's code */
    EXPECT_FORWARDED("Send", (1 << 30) + 1, ICET_BYTE);
    TH_CHECK_INT(bytes_sent(), INT_MAX);
    icetCommSend(tiny, 1, ICET_BYTE, 0, 0);
    TH_CHECK_INT(bytes_sent(), INT_MAX);

    icetStateSetInteger(ICET_BYTES_SENT, INT_MAX - 10);
    icetCommSend(tiny, 2, ICET_DOUBLE, 0, 0);
    TH_CHECK_INT(bytes_sent(), INT_MAX);

    icetStateSetInteger(ICET_BYTES_SENT, 0); /* count from here */
    icetCommAlltoall(tiny, 1 << 29, ICET_DOUBLE, tiny);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(bytes_sent(), INT_MAX);
    th_config_end();
}

/* A probe that is never called: only its address matters. */
static IceTSizeType token_probe(IceTCommunicator self, int src, int tag)
{
    (void)self;
    (void)src;
    (void)tag;
    return -1;
}

static void probe_table(void)
{
    struct IceTCommunicatorStruct a, b;
    IceTCommProbeFunction mpi_probe = icetCommFindProbe(th_comm());

    th_config("probe table: register, replace, find, unregister");
    TH_CHECK(mpi_probe != NULL, "the harness communicator has no probe");
    TH_CHECK(icetCommFindProbe(&a) == NULL, "stray entry");
    icetCommRegisterProbe(&a, token_probe);
    icetCommRegisterProbe(&b, token_probe);
    TH_CHECK(icetCommFindProbe(&a) == token_probe
                 && icetCommFindProbe(&b) == token_probe,
             "entries not found");
    icetCommRegisterProbe(&b, mpi_probe);
    TH_CHECK(icetCommFindProbe(&b) == mpi_probe, "entry not replaced");
    icetCommUnregisterProbe(&a);
    TH_CHECK(icetCommFindProbe(&a) == NULL, "unregistered entry found");
    TH_CHECK(icetCommFindProbe(&b) == mpi_probe, "other entry lost");
    icetCommRegisterProbe(&b, NULL);
    TH_CHECK(icetCommFindProbe(&b) == NULL, "NULL probe did not unregister");
    icetCommUnregisterProbe(&b); /* absent: a no-op */
    icetCommRegisterProbe(ICET_COMM_NULL, token_probe);
    TH_CHECK(icetCommFindProbe(ICET_COMM_NULL) == NULL, "NULL comm stored");
    TH_CHECK(icetCommFindProbe(th_comm()) == mpi_probe, "harness entry lost");
    th_config_end();
}

static void recording_tests(void)
{
    struct IceTCommunicatorStruct rec = rec_template;
    IceTContext context, previous = icetGetContext();

    memset(&g_rec, 0, sizeof(g_rec));
    g_rec.request.magic_number = 0xABCDu;
    context = icetCreateContext(&rec);
    icetDiagnostics(ICET_DIAG_OFF);
    icetGetError();
    refused_arguments();
    forwarding_and_bytes();
    large_counts();
    icetDestroyContext(context);
    th_config("recording communicator: every duplicate destroyed");
    TH_CHECK_INT(g_rec.live, 0);
    th_config_end();
    if (previous) icetSetContext(previous);
}

/* ------------------------------------------------------------------ */
/* Sized messages with real data, on either kind of communicator.      */

static IceTByte pattern(int sender, int size, int i)
{
    return (IceTByte)((sender * 31 + i * 7 + size) & 0x7F);
}

static IceTByte *make_payload(int size)
{
    IceTByte *buf = malloc((size_t)(size > 0 ? size : 1));
    int i;
    for (i = 0; i < size; i++) buf[i] = pattern(g_rank, size, i);
    return buf;
}

static int check_payload(const IceTByte *buf, int sender, int size)
{
    int i;
    for (i = 0; i < size; i++) {
        if (buf[i] != pattern(sender, size, i)) {
            return th_fail(__FILE__, __LINE__,
                           "byte %d of %d from rank %d is %d, expected %d", i,
                           size, sender, buf[i], pattern(sender, size, i));
        }
    }
    return 1;
}

/* Header bytes the protocol adds to a payload (IceTDevCommunication.h). */
static int overhead(int has_probe, int size)
{
    if (has_probe && size > 0 && size < CHUNK) return 0;
    return (int)sizeof(IceTInt);
}

static int partner_of(int rank)
{
    return (rank ^ 1) < g_size ? (rank ^ 1) : rank;
}

static void sized_exchanges(const char *kind, int has_probe)
{
    static const int sizes[] = {0, 1, 1000, CHUNK - 1, CHUNK, 5 * 1024 * 1024 + 7};
    int next = (g_rank + 1) % g_size, prev = (g_rank + g_size - 1) % g_size;
    int partner = partner_of(g_rank);
    unsigned s;

    for (s = 0; s < sizeof(sizes) / sizeof(sizes[0]); s++) {
        int size = sizes[s];
        IceTByte *out = make_payload(size);
        IceTSizeType got = -1;
        void *in;

        th_config("%s: sendrecv sized %d bytes, pair and ring", kind, size);
        icetStateSetInteger(ICET_BYTES_SENT, 0); /* count from here */
        in = icetCommSendrecvSized(out, size, partner, 30,
                                   ICET_STRATEGY_BUFFER_3, partner, 30,
                                   size, &got);
        TH_CHECK_NO_ICET_ERROR();
        if (TH_CHECK(in != NULL, "pair exchange gave NULL")) {
            TH_CHECK_INT(got, size);
            check_payload(in, partner, size);
        }
        TH_CHECK_INT(bytes_sent(), size + overhead(has_probe, size));

        in = icetCommSendrecvSized(out, size, next, 31,
                                   ICET_STRATEGY_BUFFER_3, prev, 31,
                                   size + 100, &got);
        TH_CHECK_NO_ICET_ERROR();
        if (TH_CHECK(in != NULL, "ring exchange gave NULL")) {
            TH_CHECK_INT(got, size);
            check_payload(in, prev, size);
        }
        TH_CHECK_INT(bytes_sent(), 2 * (size + overhead(has_probe, size)));
        free(out);
        th_config_end();
    }
}

/* Blocking send/receive between pairs (lower rank sends first). */
static void sized_blocking(const char *kind, int has_probe)
{
    int partner = partner_of(g_rank), size = 3000 + g_rank, step;
    IceTByte *out = make_payload(size);

    th_config("%s: blocking send/recv sized between pairs", kind);
    icetStateSetInteger(ICET_BYTES_SENT, 0); /* count from here */
    if (partner != g_rank) {
        for (step = 0; step < 2; step++) {
            if ((step == 0) == (g_rank < partner)) {
                icetCommSendSized(out, size, partner, 32);
            } else {
                IceTSizeType got = 0;
                void *in = icetCommRecvSized(ICET_STRATEGY_BUFFER_4, partner,
                                             32, 1 << 20, &got);
                if (TH_CHECK(in != NULL, "receive gave NULL")) {
                    TH_CHECK_INT(got, 3000 + partner);
                    check_payload(in, partner, 3000 + partner);
                }
            }
        }
        TH_CHECK_INT(bytes_sent(), size + overhead(has_probe, size));
    }
    TH_CHECK_NO_ICET_ERROR();
    free(out);
    th_config_end();
}

static void sized_too_big(const char *kind)
{
    int partner = partner_of(g_rank), big = 2 * CHUNK + 3, i;
    IceTByte *out = make_payload(big), *in;
    IceTSizeType got = 99;
    IceTEnum pname = ICET_STRATEGY_BUFFER_5;

    th_config("%s: too big is refused, consumed, and the next one arrives",
              kind);
    for (i = 0; i < 2; i++) {
        /* 2 chunks + 3 bytes against 1000, then 1001 against 1000. */
        int size = i == 0 ? big : 1001;
        got = 99;
        in = icetCommSendrecvSized(out, size, partner, 33, pname, partner, 33,
                                   1000, &got);
        TH_CHECK(in == NULL, "oversized message (%d) accepted", size);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        TH_CHECK_INT(got, 0);
        /* The refusal never needed a buffer of the message's size. */
        TH_CHECK(icetStateGetNumEntries(pname) <= CHUNK,
                 "drain buffer of %d bytes",
                 (int)icetStateGetNumEntries(pname));
    }
    /* Exactly the limit passes, and the stream is still in step. */
    in = icetCommSendrecvSized(out, 1000, partner, 33, pname, partner, 33,
                               1000, &got);
    TH_CHECK_NO_ICET_ERROR();
    if (TH_CHECK(in != NULL, "message after the refusals lost")) {
        TH_CHECK_INT(got, 1000);
        /* make_payload patterns depend on size: compare against big's. */
        for (i = 0; i < 1000; i++) {
            if (in[i] != pattern(partner, big, i)) {
                th_fail(__FILE__, __LINE__, "byte %d wrong after refusal", i);
                break;
            }
        }
    }
    free(out);
    th_config_end();
}

/* The pieces on the wire, read with plain receives posted in advance (a
 * different layout would fail the receives or hang the test). */
static void sized_wire_format(const char *kind, int has_probe, int size)
{
    int partner = partner_of(g_rank), offset, length, n = 0;
    IceTByte *out = make_payload(size), *in = malloc((size_t)size + 1);
    IceTCommRequest reqs[4];
    IceTInt header = -1;

    th_config("%s: wire format of a %d-byte sized message", kind, size);
    if (has_probe && size > 0 && size < CHUNK) {
        reqs[n++] = icetCommIrecv(in, size, ICET_BYTE, partner, 34);
    } else {
        if (has_probe) {
            reqs[n++] = icetCommIrecv(NULL, 0, ICET_BYTE, partner, 34);
        }
        reqs[n++] = icetCommIrecv(&header, 1, ICET_INT, partner, 34);
        for (offset = 0; offset < size; offset += length) {
            length = size - offset < CHUNK ? size - offset : CHUNK;
            reqs[n++] = icetCommIrecv(in + offset, length, ICET_BYTE,
                                      partner, 34);
        }
    }
    icetCommSendSized(out, size, partner, 34);
    icetCommWaitall(n, reqs);
    TH_CHECK_NO_ICET_ERROR();
    if (!has_probe || size == 0 || size >= CHUNK) TH_CHECK_INT(header, size);
    check_payload(in, partner, size);
    free(out);
    free(in);
    th_config_end();
}

static void sized_bad_input(const char *kind, int has_probe)
{
    int partner = partner_of(g_rank);
    IceTByte byte = 1;
    IceTSizeType got = 5;

    th_config("%s: sized calls refuse bad arguments", kind);
    TH_CHECK(icetCommRecvSized(ICET_STRATEGY_BUFFER_3, partner, 35, -1, &got)
                 == NULL, "negative max_bytes accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(got, 0);
    TH_CHECK(icetCommRecvSized(ICET_STRATEGY_BUFFER_3, g_size, 35, 10, NULL)
                 == NULL, "bad source accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCommSendSized(&byte, -1, partner, 35);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCommSendSized(NULL, 4, partner, 35);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCommSendSized(&byte, 1, -1, 35);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetCommSendrecvSized(&byte, 1, partner, -2,
                                   ICET_STRATEGY_BUFFER_3, partner, 35, 10,
                                   NULL) == NULL, "negative tag accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);

    /* Size-first only: a header that cannot be a size is refused. */
    if (!has_probe) {
        IceTInt negative = -5;
        IceTCommRequest req = icetCommIsend(&negative, 1, ICET_INT, partner,
                                            36);
        TH_CHECK(icetCommRecvSized(ICET_STRATEGY_BUFFER_3, partner, 36, 100,
                                   &got) == NULL, "negative header accepted");
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        icetCommWait(&req);
    }
    th_config_end();
}

static void sized_suite(IceTCommunicator comm, const char *kind,
                        int expect_probe)
{
    IceTContext context = icetCreateContext(comm);

    th_config("%s: probe registered = %d", kind, expect_probe);
    TH_CHECK_INT(icetCommFindProbe(icetGetCommunicator()) != NULL,
                 expect_probe);
    th_config_end();
    icetDiagnostics(ICET_DIAG_OFF);
    icetGetError();
    sized_exchanges(kind, expect_probe);
    sized_blocking(kind, expect_probe);
    sized_too_big(kind);
    sized_wire_format(kind, expect_probe, 100);
    sized_wire_format(kind, expect_probe, 0);
    sized_wire_format(kind, expect_probe, CHUNK + 10);
    sized_bad_input(kind, expect_probe);
    icetDestroyContext(context);
}

int t_comm(void)
{
    IceTCommunicator upstream;
    MPI_Comm world_dup;

    g_rank = th_rank();
    g_size = th_size();
    probe_table();
    recording_tests();

    sized_suite(th_comm(), "mpi", 1);

    MPI_Comm_dup(MPI_COMM_WORLD, &world_dup);
    upstream = th_upstream_comm(world_dup);
    sized_suite(upstream, "upstream-style", 0);
    upstream->Destroy(upstream);
    return th_failures() == 0 ? 0 : 1;
}
