/* communication.c - the checked wrappers around the context's communicator.
 *
 * Each wrapper validates what a communicator could not survive (negative
 * counts, unknown types, ranks outside the group, NULL buffers), accounts
 * the bytes it hands over in ICET_BYTES_SENT, and forwards to the
 * communicator's function table.  Sized messages live in
 * communication_sized.c.
 */

#include <IceTDevCommunication.h>

#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <limits.h>
#include <stdlib.h>

#define LARGE_COUNT ((IceTSizeType)1 << 30)

/* A function rather than a comparison in place: IceTSizeType and int are
 * both 32 bits here and the compiler would call the test always true. */
static int fits_int(IceTInt64 value)
{
    return value >= INT_MIN && value <= INT_MAX;
}

static IceTCommunicator current_comm(const char *fn)
{
    IceTCommunicator self = icetGetCommunicator();
    if (self == ICET_COMM_NULL) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: the context has no communicator", fn);
    }
    return self;
}

/* Bytes per element, or 0 after raising ICET_INVALID_ENUM. */
static int type_size(IceTEnum type, const char *fn)
{
    switch (type) {
    case ICET_BOOLEAN:
    case ICET_BYTE: return 1;
    case ICET_SHORT: return 2;
    case ICET_INT:
    case ICET_FLOAT: return 4;
    case ICET_DOUBLE: return 8;
    default:
        icetRaiseError(ICET_INVALID_ENUM, "%s: unknown datatype 0x%X", fn,
                       (unsigned)type);
        return 0;
    }
}

static int check_count(IceTSizeType count, const char *fn)
{
    if (count < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative count %d", fn,
                       (int)count);
        return 0;
    }
    if (!fits_int(count)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: count %lld overflows int",
                       fn, (long long)count);
        return 0;
    }
    if (count > LARGE_COUNT) {
        icetRaiseWarning(ICET_INVALID_VALUE,
                         "%s: count %d is above 2^30; messages this large "
                         "may break some MPI implementations", fn, (int)count);
    }
    return 1;
}

static int check_rank(IceTCommunicator self, int rank, const char *what,
                      const char *fn)
{
    int size = self->Comm_size(self);
    if (rank < 0 || rank >= size) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %s %d outside 0..%d", fn,
                       what, rank, size - 1);
        return 0;
    }
    return 1;
}

static int check_tag(int tag, const char *fn)
{
    if (tag < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative tag %d", fn, tag);
        return 0;
    }
    return 1;
}

static int check_buffer(const void *buf, IceTSizeType count, const char *what,
                        const char *fn)
{
    if (buf == NULL && count > 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %s is NULL", fn, what);
        return 0;
    }
    return 1;
}

/* The common checks of a point-to-point call; returns the element size or 0
 * if the call must not proceed. */
static int check_p2p(IceTCommunicator self, const void *buf,
                     IceTSizeType count, IceTEnum type, int peer,
                     const char *peer_name, int tag, const char *fn)
{
    int size = type_size(type, fn);
    if (size == 0) return 0;
    if (!check_count(count, fn)) return 0;
    if (!check_buffer(buf, count, "buffer", fn)) return 0;
    if (!check_rank(self, peer, peer_name, fn)) return 0;
    if (!check_tag(tag, fn)) return 0;
    return size;
}

/* Saturating, because an int counter of a frame's traffic can overflow
 * with large images and a wrapped count is worse than a capped one. */
static void add_bytes_sent(IceTInt64 bytes)
{
    IceTInt64 total = bytes;
    if (icetStateGetType(ICET_BYTES_SENT) == ICET_INT
        && icetStateGetNumEntries(ICET_BYTES_SENT) >= 1) {
        total += *icetUnsafeStateGetInteger(ICET_BYTES_SENT);
    }
    if (total > INT_MAX) total = INT_MAX;
    if (total < 0) total = 0;
    icetStateSetInteger(ICET_BYTES_SENT, (IceTInt)total);
}

IceTCommunicator icetCommDuplicate(void)
{
    IceTCommunicator self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return ICET_COMM_NULL;
    return self->Duplicate(self);
}

IceTCommunicator
icetCommSubset(int count, const IceTInt32 *ranks)
{
    IceTCommunicator self = current_comm(__func__);
    IceTCommunicator result = ICET_COMM_NULL;
    unsigned char *seen;
    int size, i;

    if (self == ICET_COMM_NULL) return ICET_COMM_NULL;
    size = self->Comm_size(self);
    if (count < 0 || count > size) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: count %d outside 0..%d", __func__, count, size);
        return ICET_COMM_NULL;
    }
    if (!check_buffer(ranks, count, "ranks", __func__)) return ICET_COMM_NULL;

    /* MPI (and any sane group) requires distinct members. */
    seen = calloc((size_t)size, 1);
    if (seen == NULL) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%s: no memory", __func__);
        return ICET_COMM_NULL;
    }
    for (i = 0; i < count; i++) {
        if (ranks[i] < 0 || ranks[i] >= size) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: rank %d outside 0..%d",
                           __func__, (int)ranks[i], size - 1);
            break;
        }
        if (seen[ranks[i]]) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: rank %d listed twice",
                           __func__, (int)ranks[i]);
            break;
        }
        seen[ranks[i]] = 1;
    }
    free(seen);
    if (i == count) result = self->Subset(self, count, ranks);
    return result;
}

void icetCommBarrier(void)
{
    IceTCommunicator self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return;
    self->Barrier(self);
}

void icetCommSend(const void *buf, IceTSizeType count, IceTEnum datatype,
                  int dest, int tag)
{
    IceTCommunicator self = current_comm(__func__);
    int size;
    if (self == ICET_COMM_NULL) return;
    size = check_p2p(self, buf, count, datatype, dest, "dest", tag, __func__);
    if (size == 0) return;
    add_bytes_sent((IceTInt64)count * size);
    self->Send(self, buf, (int)count, datatype, dest, tag);
}

void icetCommRecv(void *buf, IceTSizeType count, IceTEnum datatype, int src,
                  int tag)
{
    IceTCommunicator self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return;
    if (!check_p2p(self, buf, count, datatype, src, "src", tag, __func__)) {
        return;
    }
    self->Recv(self, buf, (int)count, datatype, src, tag);
}

void icetCommSendrecv(const void *sendbuf, IceTSizeType sendcount,
                      IceTEnum sendtype, int dest, int sendtag, void *recvbuf,
                      IceTSizeType recvcount, IceTEnum recvtype, int src,
                      int recvtag)
{
    IceTCommunicator self = current_comm(__func__);
    int size;
    if (self == ICET_COMM_NULL) return;
    size = check_p2p(self, sendbuf, sendcount, sendtype, dest, "dest", sendtag,
                     __func__);
    if (size == 0) return;
    if (!check_p2p(self, recvbuf, recvcount, recvtype, src, "src", recvtag,
                   __func__)) {
        return;
    }
    add_bytes_sent((IceTInt64)sendcount * size);
    self->Sendrecv(self, sendbuf, (int)sendcount, sendtype, dest, sendtag,
                   recvbuf, (int)recvcount, recvtype,
                   src, recvtag);
}

/* Checks shared by the collectives; returns the element size or 0. */
static int check_collective(const void *sendbuf, IceTSizeType sendcount,
                            IceTEnum type, const void *recvbuf,
                            int need_recvbuf, const char *fn)
{
    int size = type_size(type, fn);
    if (size == 0) return 0;
    if (!check_count(sendcount, fn)) return 0;
    if (sendbuf == ICET_IN_PLACE_COLLECT) {
        need_recvbuf = 1;
    } else if (!check_buffer(sendbuf, sendcount, "sendbuf", fn)) {
        return 0;
    }
    if (need_recvbuf && !check_buffer(recvbuf, sendcount, "recvbuf", fn)) {
        return 0;
    }
    return size;
}

void icetCommGather(const void *sendbuf, IceTSizeType sendcount,
                    IceTEnum datatype, void *recvbuf, int root)
{
    IceTCommunicator self = current_comm(__func__);
    int size;
    if (self == ICET_COMM_NULL) return;
    if (!check_rank(self, root, "root", __func__)) return;
    size = check_collective(sendbuf, sendcount, datatype, recvbuf,
                            self->Comm_rank(self) == root, __func__);
    if (size == 0) return;
    add_bytes_sent((IceTInt64)sendcount * size);
    self->Gather(self, sendbuf, (int)sendcount, datatype, recvbuf, root);
}

/* Copies IceTSizeType counts or offsets into an int state buffer, checking
 * each value; NULL after an error. */
static int *convert_to_int(IceTEnum pname, const IceTSizeType *values, int n,
                           const char *what, const char *fn)
{
    int *out = icetGetStateBuffer(pname, (IceTSizeType)(n * sizeof(int)));
    int i;
    if (out == NULL) return NULL;
    for (i = 0; i < n; i++) {
        if (values[i] < 0 || !fits_int(values[i])) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: %s[%d] = %lld invalid",
                           fn, what, i, (long long)values[i]);
            return NULL;
        }
        out[i] = (int)values[i];
    }
    return out;
}

void icetCommGatherv(const void *sendbuf, IceTSizeType sendcount,
                     IceTEnum datatype, void *recvbuf,
                     const IceTSizeType *recvcounts,
                     const IceTSizeType *recvoffsets, int root)
{
    IceTCommunicator self = current_comm(__func__);
    const int *counts = NULL, *offsets = NULL;
    int size, nprocs, rank, in_place, i;
    if (self == ICET_COMM_NULL) return;
    if (!check_rank(self, root, "root", __func__)) return;
    nprocs = self->Comm_size(self);
    rank = self->Comm_rank(self);
    in_place = (sendbuf == ICET_IN_PLACE_COLLECT);
    size = check_collective(sendbuf, sendcount, datatype, recvbuf,
                            rank == root, __func__);
    if (size == 0) return;

    /* Layouts matter at the root; an in-place rank needs its own slot. */
    if ((rank == root || in_place)
        && (recvcounts == NULL || recvoffsets == NULL)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: recvcounts and recvoffsets are required here",
                       __func__);
        return;
    }
    /* Elsewhere the layout is ignored and not checked: an error raised on
     * only some ranks of a collective would leave the others waiting. */
    if (rank == root || in_place) {
        counts = convert_to_int(ICET_COMM_COUNT_BUF, recvcounts, nprocs,
                                "recvcounts", __func__);
        if (counts == NULL) return;
        offsets = convert_to_int(ICET_COMM_OFFSET_BUF, recvoffsets, nprocs,
                                 "recvoffsets", __func__);
        if (offsets == NULL) return;
        for (i = 0; i < nprocs; i++) {
            if (!fits_int((IceTInt64)offsets[i] + counts[i])) {
                icetRaiseError(ICET_INVALID_VALUE,
                               "%s: slot %d ends beyond int range", __func__,
                               i);
                return;
            }
        }
    }
    add_bytes_sent((IceTInt64)sendcount * size);
    self->Gatherv(self, sendbuf, (int)sendcount, datatype, recvbuf, counts,
                  offsets, root);
}

void icetCommAllgather(const void *sendbuf, IceTSizeType sendcount,
                       IceTEnum type, void *recvbuf)
{
    IceTCommunicator self = current_comm(__func__);
    int size;
    if (self == ICET_COMM_NULL) return;
    size = check_collective(sendbuf, sendcount, type, recvbuf, 1,
                            __func__);
    if (size == 0) return;
    add_bytes_sent((IceTInt64)sendcount * size);
    self->Allgather(self, sendbuf, (int)sendcount, type, recvbuf);
}

void icetCommAlltoall(const void *sendbuf, IceTSizeType sendcount,
                      IceTEnum type, void *recvbuf)
{
    IceTCommunicator self = current_comm(__func__);
    int size;
    if (self == ICET_COMM_NULL) return;
    size = check_collective(sendbuf, sendcount, type, recvbuf, 1,
                            __func__);
    if (size == 0) return;
    add_bytes_sent((IceTInt64)sendcount * size * self->Comm_size(self));
    self->Alltoall(self, sendbuf, (int)sendcount, type, recvbuf);
}

IceTCommRequest icetCommIsend(const void *buf, IceTSizeType count,
                              IceTEnum datatype, int dest, int tag)
{
    IceTCommunicator self = current_comm(__func__);
    int size;
    if (self == ICET_COMM_NULL) return ICET_COMM_REQUEST_NULL;
    size = check_p2p(self, buf, count, datatype, dest, "dest", tag, __func__);
    if (size == 0) return ICET_COMM_REQUEST_NULL;
    add_bytes_sent((IceTInt64)count * size);
    return self->Isend(self, buf, (int)count, datatype, dest, tag);
}

IceTCommRequest icetCommIrecv(void *buf, IceTSizeType count,
                              IceTEnum datatype, int src, int tag)
{
    IceTCommunicator self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return ICET_COMM_REQUEST_NULL;
    if (!check_p2p(self, buf, count, datatype, src, "src", tag, __func__)) {
        return ICET_COMM_REQUEST_NULL;
    }
    return self->Irecv(self, buf, (int)count, datatype, src, tag);
}

void
icetCommWait(IceTCommRequest *request)
{
    IceTCommunicator self;
    if (request == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: request pointer is NULL",
                       __func__);
        return;
    }
    if (*request == ICET_COMM_REQUEST_NULL) return;
    self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return;
    self->Wait(self, request);
}

int
icetCommWaitany(int count, IceTCommRequest *array_of_requests)
{
    IceTCommunicator self = current_comm(__func__);
    int i;
    if (self == ICET_COMM_NULL) return -1;
    if (count < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative count %d", __func__,
                       count);
        return -1;
    }
    if (!check_buffer(array_of_requests, count, "array_of_requests",
                      __func__)) {
        return -1;
    }
    /* Nothing to wait for: answer without bothering the communicator. */
    for (i = 0; i < count; i++) {
        if (array_of_requests[i] != ICET_COMM_REQUEST_NULL) break;
    }
    if (i == count) return -1;
    return self->Waitany(self, count, array_of_requests);
}

void
icetCommWaitall(int count, IceTCommRequest *array_of_requests)
{
    int i;
    if (count < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative count %d", __func__,
                       count);
        return;
    }
    if (!check_buffer(array_of_requests, count, "array_of_requests",
                      __func__)) {
        return;
    }
    for (i = 0; i < count; i++) icetCommWait(&array_of_requests[i]);
}

int icetCommSize(void)
{
    IceTCommunicator self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return 0;
    return self->Comm_size(self);
}

int icetCommRank(void)
{
    IceTCommunicator self = current_comm(__func__);
    if (self == ICET_COMM_NULL) return -1;
    return self->Comm_rank(self);
}

int icetFindRankInGroup(const int *group, IceTSizeType group_size,
                        int rank_to_find)
{
    IceTSizeType i;
    if (group_size < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative group size %d",
                       __func__, (int)group_size);
        return -1;
    }
    if (!check_buffer(group, group_size, "group", __func__)) return -1;
    for (i = 0; i < group_size; i++) {
        if (group[i] == rank_to_find) return (int)i;
    }
    return -1;
}

int icetFindMyRankInGroup(const int *group, IceTSizeType group_size)
{
    return icetFindRankInGroup(group, group_size, icetCommRank());
}
