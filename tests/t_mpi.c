/* ranks: 1 2 3 4 8 */
/* t_mpi.c - the MPI communicator (src/communication/mpi.c) with real data:
 * creation, every operation through the Dev wrappers, in-place collectives,
 * requests, subsets and duplicates, the registered probe, and MPI errors
 * turned into IceT errors instead of aborts. */

#include "harness.h"

#include <IceTDevCommunication.h>
#include <IceTDevContext.h>
#include <IceTMPI.h>

#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#define REQUEST_MAGIC 0xD7168B00u

static int g_rank, g_size;

static IceTContext begin(const char *name)
{
    IceTContext context;
    th_config("%s", name);
    context = icetCreateContext(th_comm());
    icetGetError();
    return context;
}

static void end(IceTContext context)
{
    TH_CHECK_NO_ICET_ERROR();
    icetDestroyContext(context);
    th_config_end();
}

static void creation(void)
{
    IceTCommunicator comm;
    MPI_Errhandler handler;
    MPI_Comm mpi;
    int result = MPI_UNEQUAL, size = 0, rank = -1;

    th_config("create: MPI_COMM_NULL gives ICET_COMM_NULL");
    TH_CHECK(icetCreateMPICommunicator(MPI_COMM_NULL) == ICET_COMM_NULL,
             "MPI_COMM_NULL was wrapped");
    icetDestroyMPICommunicator(ICET_COMM_NULL); /* a no-op */
    th_config_end();

    th_config("create: private duplicate with MPI_ERRORS_RETURN and probe");
    comm = icetCreateMPICommunicator(MPI_COMM_WORLD); /* under test */
    if (TH_CHECK(comm != ICET_COMM_NULL && comm->data != NULL,
                 "no communicator")) {
        mpi = *(MPI_Comm *)comm->data;
        TH_CHECK(mpi != MPI_COMM_WORLD, "data is MPI_COMM_WORLD itself");
        MPI_Comm_compare(mpi, MPI_COMM_WORLD, &result);
        TH_CHECK_INT(result, MPI_CONGRUENT);
        MPI_Comm_get_errhandler(mpi, &handler);
        TH_CHECK(handler == MPI_ERRORS_RETURN, "error handler not RETURN");
        if (handler != MPI_ERRORS_RETURN) MPI_Errhandler_free(&handler);
        TH_CHECK(icetCommFindProbe(comm) != NULL, "no probe registered");
        size = comm->Comm_size(comm);
        rank = comm->Comm_rank(comm);
        TH_CHECK_INT(size, g_size);
        TH_CHECK_INT(rank, g_rank);
        icetDestroyMPICommunicator(comm);
    }
    th_config_end();
}

static void ring_send_recv(void)
{
    IceTContext context = begin("send/recv: ring of ints, doubles, shorts, "
                                "bytes, booleans, floats");
    int next = (g_rank + 1) % g_size, prev = (g_rank + g_size - 1) % g_size;
    IceTInt ints[5], rints[5];
    IceTDouble dbl[3], rdbl[3];
    IceTShort shorts[4], rshorts[4];
    IceTByte bytes[7], rbytes[7];
    IceTBoolean bools[2], rbools[2];
    IceTFloat flts[6], rflts[6];
    int i;

    for (i = 0; i < 5; i++) ints[i] = 1000 * g_rank + i;
    for (i = 0; i < 3; i++) dbl[i] = g_rank + 0.25 * i;
    for (i = 0; i < 4; i++) shorts[i] = (IceTShort)(-100 * g_rank - i);
    for (i = 0; i < 7; i++) bytes[i] = (IceTByte)(g_rank * 7 + i);
    bools[0] = (IceTBoolean)(g_rank & 1);
    bools[1] = (IceTBoolean)!(g_rank & 1);
    for (i = 0; i < 6; i++) flts[i] = 0.5f * (float)(g_rank * 6 + i);

    /* Rank 0 sends first, the others receive first: no cycle of blocked
     * sends.  With one rank every message goes to itself non-blocking. */
    if (g_size == 1) {
        IceTCommRequest r[6];
        r[0] = icetCommIsend(ints, 5, ICET_INT, 0, 11);
        r[1] = icetCommIsend(dbl, 3, ICET_DOUBLE, 0, 12);
        r[2] = icetCommIsend(shorts, 4, ICET_SHORT, 0, 13);
        r[3] = icetCommIsend(bytes, 7, ICET_BYTE, 0, 14);
        r[4] = icetCommIsend(bools, 2, ICET_BOOLEAN, 0, 15);
        r[5] = icetCommIsend(flts, 6, ICET_FLOAT, 0, 16);
        icetCommRecv(rints, 5, ICET_INT, 0, 11);
        icetCommRecv(rdbl, 3, ICET_DOUBLE, 0, 12);
        icetCommRecv(rshorts, 4, ICET_SHORT, 0, 13);
        icetCommRecv(rbytes, 7, ICET_BYTE, 0, 14);
        icetCommRecv(rbools, 2, ICET_BOOLEAN, 0, 15);
        icetCommRecv(rflts, 6, ICET_FLOAT, 0, 16);
        icetCommWaitall(6, r);
    } else {
        int phase;
        for (phase = 0; phase < 2; phase++) {
            if ((phase == 0) == (g_rank == 0)) {
                icetCommSend(ints, 5, ICET_INT, next, 11);
                icetCommSend(dbl, 3, ICET_DOUBLE, next, 12);
                icetCommSend(shorts, 4, ICET_SHORT, next, 13);
                icetCommSend(bytes, 7, ICET_BYTE, next, 14);
                icetCommSend(bools, 2, ICET_BOOLEAN, next, 15);
                icetCommSend(flts, 6, ICET_FLOAT, next, 16);
            } else {
                icetCommRecv(rints, 5, ICET_INT, prev, 11);
                icetCommRecv(rdbl, 3, ICET_DOUBLE, prev, 12);
                icetCommRecv(rshorts, 4, ICET_SHORT, prev, 13);
                icetCommRecv(rbytes, 7, ICET_BYTE, prev, 14);
                icetCommRecv(rbools, 2, ICET_BOOLEAN, prev, 15);
                icetCommRecv(rflts, 6, ICET_FLOAT, prev, 16);
            }
        }
    }
    for (i = 0; i < 5; i++) TH_CHECK_INT(rints[i], 1000 * prev + i);
    for (i = 0; i < 3; i++) {
        TH_CHECK(rdbl[i] == prev + 0.25 * i, "double %d = %g", i, rdbl[i]);
    }
    for (i = 0; i < 4; i++) TH_CHECK_INT(rshorts[i], -100 * prev - i);
    for (i = 0; i < 7; i++) TH_CHECK_INT(rbytes[i], prev * 7 + i);
    TH_CHECK_INT(rbools[0], prev & 1);
    TH_CHECK_INT(rbools[1], !(prev & 1));
    for (i = 0; i < 6; i++) {
        TH_CHECK(rflts[i] == 0.5f * (float)(prev * 6 + i), "float %d = %g", i,
                 (double)rflts[i]);
    }
    end(context);
}

static void sendrecv_exchange(void)
{
    IceTContext context = begin("sendrecv: pairwise exchange and ring shift");
    int partner = (g_rank ^ 1) < g_size ? (g_rank ^ 1) : g_rank;
    int next = (g_rank + 1) % g_size, prev = (g_rank + g_size - 1) % g_size;
    IceTInt out[64], in[64];
    int i;

    for (i = 0; i < 64; i++) {
        out[i] = g_rank * 64 + i;
        in[i] = -1;
    }
    icetCommSendrecv(out, 64, ICET_INT, partner, 3, in, 64, ICET_INT,
                     partner, 3);
    for (i = 0; i < 64; i++) TH_CHECK_INT(in[i], partner * 64 + i);

    icetCommSendrecv(out, 10, ICET_INT, next, 4, in, 10, ICET_INT, prev, 4);
    for (i = 0; i < 10; i++) TH_CHECK_INT(in[i], prev * 64 + i);
    end(context);
}

static void gathers(void)
{
    IceTContext context = begin("gather: every root, copied and in place");
    IceTInt mine[3], *all = malloc(sizeof(IceTInt) * 3 * (size_t)g_size);
    int root, i, r;

    for (i = 0; i < 3; i++) mine[i] = g_rank * 100 + i;
    for (root = 0; root < g_size; root++) {
        for (i = 0; i < 3 * g_size; i++) all[i] = -7;
        icetCommGather(mine, 3, ICET_INT, all, root);
        if (g_rank == root) {
            for (r = 0; r < g_size; r++) {
                for (i = 0; i < 3; i++) TH_CHECK_INT(all[3 * r + i], r * 100 + i);
            }
        }
        /* In place: my part already sits at my slot of recvbuf. */
        for (i = 0; i < 3 * g_size; i++) all[i] = -7;
        memcpy(all + 3 * g_rank, mine, sizeof(mine));
        icetCommGather(ICET_IN_PLACE_COLLECT, 3, ICET_INT, all, root);
        if (g_rank == root) {
            for (r = 0; r < g_size; r++) {
                for (i = 0; i < 3; i++) TH_CHECK_INT(all[3 * r + i], r * 100 + i);
            }
        }
    }
    free(all);
    end(context);
}

static void gathervs(void)
{
    IceTContext context = begin("gatherv: uneven counts with gaps, every root, "
                                "copied and in place");
    IceTSizeType *counts = malloc(sizeof(IceTSizeType) * (size_t)g_size);
    IceTSizeType *offsets = malloc(sizeof(IceTSizeType) * (size_t)g_size);
    IceTDouble mine[8], *all;
    int total = 0, root, r, i, pass;

    /* Rank r sends r+1 values; one unused slot between neighbours. */
    for (r = 0; r < g_size; r++) {
        counts[r] = r + 1;
        offsets[r] = total;
        total += r + 2;
    }
    all = malloc(sizeof(IceTDouble) * (size_t)total);
    for (i = 0; i <= g_rank; i++) mine[i] = g_rank + 0.125 * i;
    for (pass = 0; pass < 2; pass++) {
        for (root = 0; root < g_size; root++) {
            for (i = 0; i < total; i++) all[i] = -1.0;
            if (pass == 0) {
                icetCommGatherv(mine, g_rank + 1, ICET_DOUBLE, all, counts,
                                offsets, root);
            } else {
                memcpy(all + offsets[g_rank], mine,
                       sizeof(IceTDouble) * (size_t)(g_rank + 1));
                icetCommGatherv(ICET_IN_PLACE_COLLECT, g_rank + 1,
                                ICET_DOUBLE, all, counts, offsets, root);
            }
            if (g_rank != root) continue;
            for (r = 0; r < g_size; r++) {
                for (i = 0; i <= r; i++) {
                    TH_CHECK(all[offsets[r] + i] == r + 0.125 * i,
                             "pass %d root %d: value %d of rank %d = %g", pass,
                             root, i, r, all[offsets[r] + i]);
                }
                TH_CHECK(all[offsets[r] + r + 1] == -1.0,
                         "gap after rank %d overwritten", r);
            }
        }
    }
    free(all);
    free(counts);
    free(offsets);
    end(context);
}

static void allgathers(void)
{
    IceTContext context = begin("allgather and alltoall, copied and in place");
    IceTShort mine[2];
    IceTShort *all = malloc(sizeof(IceTShort) * 2 * (size_t)g_size);
    IceTInt *out = malloc(sizeof(IceTInt) * 2 * (size_t)g_size);
    IceTInt *in = malloc(sizeof(IceTInt) * 2 * (size_t)g_size);
    int r, i;

    mine[0] = (IceTShort)(g_rank * 3);
    mine[1] = (IceTShort)(g_rank * 3 + 1);
    for (i = 0; i < 2 * g_size; i++) all[i] = -1;
    icetCommAllgather(mine, 2, ICET_SHORT, all);
    for (r = 0; r < g_size; r++) {
        TH_CHECK_INT(all[2 * r], r * 3);
        TH_CHECK_INT(all[2 * r + 1], r * 3 + 1);
    }
    for (i = 0; i < 2 * g_size; i++) all[i] = -1;
    all[2 * g_rank] = mine[0];
    all[2 * g_rank + 1] = mine[1];
    icetCommAllgather(ICET_IN_PLACE_COLLECT, 2, ICET_SHORT, all);
    for (r = 0; r < g_size; r++) {
        TH_CHECK_INT(all[2 * r], r * 3);
        TH_CHECK_INT(all[2 * r + 1], r * 3 + 1);
    }

    /* Block j of rank r goes to rank j. */
    for (r = 0; r < g_size; r++) {
        out[2 * r] = g_rank * 10 + r;
        out[2 * r + 1] = -(g_rank * 10 + r);
        in[2 * r] = in[2 * r + 1] = 12345;
    }
    icetCommAlltoall(out, 2, ICET_INT, in);
    for (r = 0; r < g_size; r++) {
        TH_CHECK_INT(in[2 * r], r * 10 + g_rank);
        TH_CHECK_INT(in[2 * r + 1], -(r * 10 + g_rank));
    }
    icetCommAlltoall(ICET_IN_PLACE_COLLECT, 2, ICET_INT, out);
    for (r = 0; r < g_size; r++) {
        TH_CHECK_INT(out[2 * r], r * 10 + g_rank);
        TH_CHECK_INT(out[2 * r + 1], -(r * 10 + g_rank));
    }
    free(all);
    free(out);
    free(in);
    end(context);
}

static void nonblocking(void)
{
    IceTContext context = begin("isend/irecv from every rank, waitany, "
                                "waitall, wait on NULL");
    IceTCommRequest *recvs = malloc(sizeof(IceTCommRequest) * (size_t)g_size);
    IceTCommRequest *sends = malloc(sizeof(IceTCommRequest) * (size_t)g_size);
    IceTInt *in = malloc(sizeof(IceTInt) * 4 * (size_t)g_size);
    IceTInt *out = malloc(sizeof(IceTInt) * 4 * (size_t)g_size);
    int *seen = calloc((size_t)g_size, sizeof(int));
    IceTCommRequest none = ICET_COMM_REQUEST_NULL;
    int r, i, index, completions = 0;

    for (r = 0; r < g_size; r++) {
        recvs[r] = icetCommIrecv(in + 4 * r, 4, ICET_INT, r, 21);
        TH_CHECK(recvs[r] != ICET_COMM_REQUEST_NULL
                     && recvs[r]->magic_number == REQUEST_MAGIC,
                 "irecv request %d malformed", r);
    }
    for (r = 0; r < g_size; r++) {
        for (i = 0; i < 4; i++) out[4 * r + i] = g_rank * 1000 + r * 10 + i;
        sends[r] = icetCommIsend(out + 4 * r, 4, ICET_INT, r, 21);
        TH_CHECK(sends[r] != ICET_COMM_REQUEST_NULL
                     && sends[r]->magic_number == REQUEST_MAGIC,
                 "isend request %d malformed", r);
    }
    while ((index = icetCommWaitany(g_size, recvs)) >= 0) {
        if (!TH_CHECK(index < g_size, "waitany index %d", index)) break;
        TH_CHECK(!seen[index], "request %d completed twice", index);
        TH_CHECK(recvs[index] == ICET_COMM_REQUEST_NULL,
                 "finished request %d not reset", index);
        seen[index] = 1;
        completions++;
        for (i = 0; i < 4; i++) {
            TH_CHECK_INT(in[4 * index + i], index * 1000 + g_rank * 10 + i);
        }
    }
    TH_CHECK_INT(completions, g_size);
    icetCommWaitall(g_size, sends);
    for (r = 0; r < g_size; r++) {
        TH_CHECK(sends[r] == ICET_COMM_REQUEST_NULL, "send %d not reset", r);
    }
    icetCommWait(&none);
    TH_CHECK(none == ICET_COMM_REQUEST_NULL, "NULL request changed");
    free(recvs);
    free(sends);
    free(in);
    free(out);
    free(seen);
    end(context);
}

static void subsets(void)
{
    IceTContext context = begin("subset: even ranks reversed; non-members "
                                "get ICET_COMM_NULL");
    IceTInt32 *ranks = malloc(sizeof(IceTInt32) * (size_t)g_size);
    IceTCommunicator sub;
    int count = 0, r, member = -1;

    for (r = g_size - 1; r >= 0; r--) {
        if (r % 2 == 0) {
            if (r == g_rank) member = count;
            ranks[count++] = r;
        }
    }
    sub = icetCommSubset(count, ranks);
    if (member < 0) {
        TH_CHECK(sub == ICET_COMM_NULL, "non-member %d got a communicator",
                 g_rank);
    } else if (TH_CHECK(sub != ICET_COMM_NULL, "member %d got nothing",
                        g_rank)) {
        IceTContext sub_context;
        IceTInt *all = malloc(sizeof(IceTInt) * (size_t)count);
        IceTInt me = g_rank;
        TH_CHECK(icetCommFindProbe(sub) != NULL, "subset has no probe");
        TH_CHECK_INT(sub->Comm_size(sub), count);
        TH_CHECK_INT(sub->Comm_rank(sub), member);

        /* Talk over the subset through a context of its own. */
        sub_context = icetCreateContext(sub);
        icetCommAllgather(&me, 1, ICET_INT, all);
        for (r = 0; r < count; r++) TH_CHECK_INT(all[r], ranks[r]);
        TH_CHECK_INT(icetCommSize(), count);
        TH_CHECK_INT(icetCommRank(), member);
        TH_CHECK_NO_ICET_ERROR();
        icetDestroyContext(sub_context);
        icetSetContext(context);
        sub->Destroy(sub);
        free(all);
    }
    free(ranks);
    end(context);
}

static void duplicates(void)
{
    IceTContext context = begin("duplicate: same group, separate messages");
    IceTCommunicator dup = icetCommDuplicate();
    IceTCommunicator orig = icetGetCommunicator();
    int partner = (g_rank ^ 1) < g_size ? (g_rank ^ 1) : g_rank;

    if (TH_CHECK(dup != ICET_COMM_NULL && dup != orig, "no duplicate")) {
        IceTCommRequest r[2];
        IceTInt on_orig = -1, on_dup = -1, a = 100 + g_rank, b = 200 + g_rank;
        TH_CHECK(icetCommFindProbe(dup) != NULL, "duplicate has no probe");
        TH_CHECK_INT(dup->Comm_size(dup), g_size);
        TH_CHECK_INT(dup->Comm_rank(dup), g_rank);
        TH_CHECK(*(MPI_Comm *)dup->data != *(MPI_Comm *)orig->data,
                 "duplicate shares the MPI communicator");
        /* Same peer, same tag: only the communicator tells them apart. */
        r[0] = orig->Irecv(orig, &on_orig, 1, ICET_INT, partner, 5);
        r[1] = dup->Irecv(dup, &on_dup, 1, ICET_INT, partner, 5);
        dup->Send(dup, &b, 1, ICET_INT, partner, 5);
        orig->Send(orig, &a, 1, ICET_INT, partner, 5);
        orig->Wait(orig, &r[0]);
        dup->Wait(dup, &r[1]);
        TH_CHECK_INT(on_orig, 100 + partner);
        TH_CHECK_INT(on_dup, 200 + partner);
        dup->Destroy(dup);
    }
    end(context);
}

static void probe_function(void)
{
    IceTContext context = begin("probe: reports the size, leaves the message");
    IceTCommunicator comm = icetGetCommunicator(); /* the context's copy */
    IceTCommProbeFunction probe = icetCommFindProbe(comm);
    IceTByte out[100], in[100];
    IceTInt small = 77, got = 0;
    IceTCommRequest r[2];
    int i;

    if (TH_CHECK(probe != NULL, "no probe on the context communicator")) {
        for (i = 0; i < 100; i++) out[i] = (IceTByte)i;
        r[0] = icetCommIsend(out, 100, ICET_BYTE, g_rank, 8);
        r[1] = icetCommIsend(&small, 1, ICET_INT, g_rank, 8);
        TH_CHECK_INT(probe(comm, g_rank, 8), 100);
        TH_CHECK_INT(probe(comm, g_rank, 8), 100); /* still the first */
        icetCommRecv(in, 100, ICET_BYTE, g_rank, 8);
        TH_CHECK_BYTES(in, out, 100);
        TH_CHECK_INT(probe(comm, g_rank, 8), 4);
        icetCommRecv(&got, 1, ICET_INT, g_rank, 8);
        TH_CHECK_INT(got, 77);
        icetCommWaitall(2, r);
    }
    end(context);
}

static void mpi_errors(void)
{
    IceTContext context = begin("MPI errors become IceT errors; unknown "
                                "types travel as bytes");
    IceTCommunicator comm = icetGetCommunicator(); /* the context's copy */
    IceTByte out[8] = {1, 2, 3, 4, 5, 6, 7, 8}, in[8] = {0};
    struct IceTCommRequestStruct fake = {0x1234u, NULL};
    IceTCommRequest fake_ptr = &fake;
    IceTCommRequest r;
    IceTInt x = 5;

    icetDiagnostics(ICET_DIAG_OFF);
    /* Bypass the wrapper's checks so MPI itself sees the bad rank. */
    comm->Send(comm, &x, 1, ICET_INT, g_size + 3, 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);

    /* Truncation: 8 bytes into a 4-byte receive. */
    r = icetCommIsend(out, 8, ICET_BYTE, g_rank, 9);
    comm->Recv(comm, in, 4, ICET_BYTE, g_rank, 9);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCommWait(&r);

    comm->Sendrecv(comm, out, 8, (IceTEnum)0x1234, g_rank, 10, in, 8,
                   ICET_BYTE, g_rank, 10);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    TH_CHECK_BYTES(in, out, 8);

    icetCommWait(&fake_ptr);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(fake_ptr == &fake, "foreign request was touched");
    TH_CHECK_INT(icetCommWaitany(1, &fake_ptr), -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    end(context);
}

int t_mpi(void)
{
    g_rank = th_rank();
    g_size = th_size();
    creation();
    ring_send_recv();
    sendrecv_exchange();
    gathers();
    gathervs();
    allgathers();
    nonblocking();
    subsets();
    duplicates();
    probe_function();
    mpi_errors();
    return th_failures() == 0 ? 0 : 1;
}
