/* corrupt_comm.c - a communicator that damages what one rank sends (see
 * corrupt_comm.h).
 *
 * Every call goes to the wrapped communicator.  On the victim, a send whose
 * bytes start with a sparse image header (classic or layered magic) goes
 * out as a damaged copy instead; the copies live until the next
 * th_corrupt_set, by when every frame's requests are complete.  The
 * wrapper registers the wrapped communicator's probe and received-count
 * functions as its own, so the library takes the same paths as with the
 * plain MPI communicator.  Images must stay below one sized-message chunk
 * (4 MiB), so that an image is one message whose first bytes are its
 * header. */

#include "corrupt_comm.h"

#include "harness.h"
#include "image_layout.h"
#include "layered_private.h"

#include <IceTDevCommunication.h>

#include <stdlib.h>
#include <string.h>

typedef struct {
    IceTCommunicator inner;
} cc_data;

/* Shared by every wrapper of the process. */
static th_corruption cc_mode = TH_CORRUPT_NONE;
static int cc_victim = -1;
static int cc_count = 0;
static void **cc_copies = NULL;
static int cc_num_copies = 0, cc_copies_capacity = 0;

#define CC_INNER(self) (((cc_data *)(self)->data)->inner)

const char *th_corruption_name(th_corruption mode)
{
    switch (mode) {
    case TH_CORRUPT_NONE: return "none";
    case TH_CORRUPT_USED_MORE: return "used bytes +64";
    case TH_CORRUPT_USED_HEADER: return "used bytes = header";
    case TH_CORRUPT_SHORT: return "short message";
    case TH_CORRUPT_ZERO_RUN: return "zero-length first run";
    case TH_CORRUPT_HUGE_RUN: return "first run of 2^30 pixels";
    case TH_CORRUPT_PIXEL_COUNT: return "pixel count 250";
    case TH_CORRUPT_LIE_LAYERS: return "declared layer count 1";
    default: return "?";
    }
}

void th_corrupt_set(th_corruption mode, int victim)
{
    int i;
    for (i = 0; i < cc_num_copies; i++) free(cc_copies[i]);
    free(cc_copies);
    cc_copies = NULL;
    cc_num_copies = cc_copies_capacity = 0;
    cc_mode = mode;
    cc_victim = victim;
    cc_count = 0;
}

int th_corrupt_count(void)
{
    return cc_count;
}

static IceTSizeType type_bytes(IceTEnum type)
{
    switch (type) {
    case ICET_SHORT: return 2;
    case ICET_INT: case ICET_FLOAT: return 4;
    case ICET_DOUBLE: return 8;
    default: return 1;
    }
}

static void put_u32(IceTByte *at, IceTUInt value)
{
    memcpy(at, &value, 4);
}

static IceTUInt get_u32(const IceTByte *at)
{
    IceTUInt value;
    memcpy(&value, at, 4);
    return value;
}

/* The first active record of layered runs, or NULL. */
static IceTByte *first_active_record(IceTByte *runs, IceTSizeType bytes)
{
    IceTSizeType pos = 0;
    while (bytes - pos >= ICET_LAYERED_RUN_HEADER_BYTES) {
        IceTUInt active = get_u32(runs + pos + 4);
        IceTUInt frags = get_u32(runs + pos + 8);
        pos += ICET_LAYERED_RUN_HEADER_BYTES;
        if (active > 0) return bytes - pos >= ICET_LAYER_COUNT_BYTES
                               ? runs + pos : NULL;
        if (frags != 0) return NULL;
    }
    return NULL;
}

/* The damaged copy of an image send and its byte count, or NULL when this
 * send is left alone. */
static const void *damage(const void *buf, int count, IceTEnum type,
                          int *out_count)
{
    IceTSizeType bytes = (IceTSizeType)count*type_bytes(type);
    IceTInt header[ICET_IMAGE_DATA_START_INDEX];
    IceTByte *copy, *runs;
    IceTSizeType used;
    IceTBoolean layered;

    if (cc_mode == TH_CORRUPT_NONE || cc_mode == TH_CORRUPT_LIE_LAYERS
        || th_rank() != cc_victim || type != ICET_BYTE
        || bytes < ICET_IMAGE_HEADER_BYTES) {
        return NULL;
    }
    memcpy(header, buf, sizeof(header));
    if ((header[ICET_IMAGE_MAGIC_NUM_INDEX] & ~ICET_IMAGE_FLAG_LAYERED)
        != ICET_SPARSE_IMAGE_MAGIC_NUM) {
        return NULL;
    }
    layered = (header[ICET_IMAGE_MAGIC_NUM_INDEX]
               & ICET_IMAGE_FLAG_LAYERED) != 0;
    used = header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
    if (used < ICET_IMAGE_HEADER_BYTES || used > bytes) return NULL;
    if (cc_mode == TH_CORRUPT_PIXEL_COUNT && !layered) return NULL;

    if (cc_num_copies == cc_copies_capacity) {
        int capacity = cc_copies_capacity ? 2*cc_copies_capacity : 16;
        void **grown = realloc(cc_copies, sizeof(void *)*(size_t)capacity);
        if (grown == NULL) return NULL;
        cc_copies = grown;
        cc_copies_capacity = capacity;
    }
    copy = malloc((size_t)bytes);
    if (copy == NULL) return NULL;
    memcpy(copy, buf, (size_t)bytes);
    runs = copy + ICET_IMAGE_HEADER_BYTES;
    *out_count = count;

    switch (cc_mode) {
    case TH_CORRUPT_USED_MORE:
        header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] = (IceTInt)used + 64;
        memcpy(copy, header, sizeof(header));
        break;
    case TH_CORRUPT_USED_HEADER:
        if (used == ICET_IMAGE_HEADER_BYTES) goto unchanged;
        header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] = ICET_IMAGE_HEADER_BYTES;
        memcpy(copy, header, sizeof(header));
        break;
    case TH_CORRUPT_SHORT:
        if (used - ICET_IMAGE_HEADER_BYTES < 2) goto unchanged;
        *out_count = (int)(ICET_IMAGE_HEADER_BYTES
                           + (used - ICET_IMAGE_HEADER_BYTES)/2);
        break;
    case TH_CORRUPT_ZERO_RUN:
        if (used - ICET_IMAGE_HEADER_BYTES < 8) goto unchanged;
        put_u32(runs, 0);
        put_u32(runs + 4, 0);
        if (layered && used - ICET_IMAGE_HEADER_BYTES >= 12) {
            put_u32(runs + 8, 0);
        }
        break;
    case TH_CORRUPT_HUGE_RUN:
        if (used - ICET_IMAGE_HEADER_BYTES < 8) goto unchanged;
        put_u32(runs, 1u << 30);
        break;
    case TH_CORRUPT_PIXEL_COUNT: {
        IceTByte *record = first_active_record(
            runs, used - ICET_IMAGE_HEADER_BYTES);
        IceTLayerCount lie = (IceTLayerCount)(ICET_LAYER_COUNT_MAX < 250
                                              ? ICET_LAYER_COUNT_MAX : 250);
        if (record == NULL) goto unchanged;
        memcpy(record, &lie, sizeof(lie));
        break;
    }
    default:
        goto unchanged;
    }
    cc_copies[cc_num_copies++] = copy;
    cc_count++;
    return copy;

unchanged:
    free(copy);
    return NULL;
}

/* ---- Delegation ----------------------------------------------------- */

static IceTCommunicator cc_duplicate(IceTCommunicator self)
{
    IceTCommunicator inner = CC_INNER(self)->Duplicate(CC_INNER(self));
    return inner == ICET_COMM_NULL ? ICET_COMM_NULL : th_corrupt_comm(inner);
}
static void cc_destroy(IceTCommunicator self)
{
    IceTCommunicator inner = CC_INNER(self);
    icetCommUnregisterProbe(self);
    inner->Destroy(inner);
    free(self->data);
    free(self);
}
static IceTCommunicator cc_subset(IceTCommunicator self, int count,
                                  const IceTInt32 *ranks)
{
    IceTCommunicator inner =
        CC_INNER(self)->Subset(CC_INNER(self), count, ranks);
    return inner == ICET_COMM_NULL ? ICET_COMM_NULL : th_corrupt_comm(inner);
}
static void cc_barrier(IceTCommunicator self)
{
    CC_INNER(self)->Barrier(CC_INNER(self));
}
static void cc_send(IceTCommunicator self, const void *buf, int count,
                    IceTEnum type, int dest, int tag)
{
    int n = count;
    const void *bad = damage(buf, count, type, &n);
    CC_INNER(self)->Send(CC_INNER(self), bad ? bad : buf, n, type, dest,
                         tag);
}
static void cc_recv(IceTCommunicator self, void *buf, int count,
                    IceTEnum type, int src, int tag)
{
    CC_INNER(self)->Recv(CC_INNER(self), buf, count, type, src, tag);
}
static void cc_sendrecv(IceTCommunicator self, const void *sendbuf,
                        int sendcount, IceTEnum sendtype, int dest,
                        int sendtag, void *recvbuf, int recvcount,
                        IceTEnum recvtype, int src, int recvtag)
{
    int n = sendcount;
    const void *bad = damage(sendbuf, sendcount, sendtype, &n);
    CC_INNER(self)->Sendrecv(CC_INNER(self), bad ? bad : sendbuf, n,
                             sendtype, dest, sendtag, recvbuf, recvcount,
                             recvtype, src, recvtag);
}
static void cc_gather(IceTCommunicator self, const void *sendbuf, int count,
                      IceTEnum type, void *recvbuf, int root)
{
    CC_INNER(self)->Gather(CC_INNER(self), sendbuf, count, type, recvbuf,
                           root);
}
static void cc_gatherv(IceTCommunicator self, const void *sendbuf,
                       int count, IceTEnum type, void *recvbuf,
                       const int *counts, const int *offsets, int root)
{
    CC_INNER(self)->Gatherv(CC_INNER(self), sendbuf, count, type, recvbuf,
                            counts, offsets, root);
}
/* The lie: a one-int allgather (the frame's layer counts among them)
 * shows the victim's value as 1 wherever it was larger, on every rank, as
 * a peer that sent 1 would (all ranks see the same gathered values). */
static void cc_allgather(IceTCommunicator self, const void *sendbuf,
                         int count, IceTEnum type, void *recvbuf)
{
    CC_INNER(self)->Allgather(CC_INNER(self), sendbuf, count, type, recvbuf);
    if (cc_mode == TH_CORRUPT_LIE_LAYERS && count == 1 && type == ICET_INT
        && cc_victim >= 0 && cc_victim < self->Comm_size(self)) {
        IceTInt *values = (IceTInt *)recvbuf;
        if (values[cc_victim] > 1) {
            values[cc_victim] = 1;
            cc_count++;
        }
    }
}
static void cc_alltoall(IceTCommunicator self, const void *sendbuf,
                        int count, IceTEnum type, void *recvbuf)
{
    CC_INNER(self)->Alltoall(CC_INNER(self), sendbuf, count, type, recvbuf);
}
static IceTCommRequest cc_isend(IceTCommunicator self, const void *buf,
                                int count, IceTEnum type, int dest, int tag)
{
    int n = count;
    const void *bad = damage(buf, count, type, &n);
    return CC_INNER(self)->Isend(CC_INNER(self), bad ? bad : buf, n, type,
                                 dest, tag);
}
static IceTCommRequest cc_irecv(IceTCommunicator self, void *buf, int count,
                                IceTEnum type, int src, int tag)
{
    return CC_INNER(self)->Irecv(CC_INNER(self), buf, count, type, src, tag);
}
static void cc_wait(IceTCommunicator self, IceTCommRequest *request)
{
    CC_INNER(self)->Wait(CC_INNER(self), request);
}
static int cc_waitany(IceTCommunicator self, int count,
                      IceTCommRequest *requests)
{
    return CC_INNER(self)->Waitany(CC_INNER(self), count, requests);
}
static int cc_size(IceTCommunicator self)
{
    return CC_INNER(self)->Comm_size(CC_INNER(self));
}
static int cc_rank(IceTCommunicator self)
{
    return CC_INNER(self)->Comm_rank(CC_INNER(self));
}
static IceTSizeType cc_probe(IceTCommunicator self, int src, int tag)
{
    IceTCommProbeFunction probe = icetCommFindProbe(CC_INNER(self));
    return probe ? probe(CC_INNER(self), src, tag) : -1;
}
/* Registered only when the wrapped communicator has one. */
static IceTSizeType cc_received(IceTCommunicator self,
                                IceTCommRequest *request)
{
    return icetCommFindReceived(CC_INNER(self))(CC_INNER(self), request);
}

IceTCommunicator th_corrupt_comm(IceTCommunicator inner)
{
    IceTCommunicator comm = calloc(1, sizeof(struct IceTCommunicatorStruct));
    cc_data *data = malloc(sizeof(cc_data));
    if (comm == NULL || data == NULL) {
        free(comm);
        free(data);
        inner->Destroy(inner);
        return ICET_COMM_NULL;
    }
    data->inner = inner;
    comm->Duplicate = cc_duplicate;
    comm->Destroy = cc_destroy;
    comm->Subset = cc_subset;
    comm->Barrier = cc_barrier;
    comm->Send = cc_send;
    comm->Recv = cc_recv;
    comm->Sendrecv = cc_sendrecv;
    comm->Gather = cc_gather;
    comm->Gatherv = cc_gatherv;
    comm->Allgather = cc_allgather;
    comm->Alltoall = cc_alltoall;
    comm->Isend = cc_isend;
    comm->Irecv = cc_irecv;
    comm->Wait = cc_wait;
    comm->Waitany = cc_waitany;
    comm->Comm_size = cc_size;
    comm->Comm_rank = cc_rank;
    comm->data = data;
    if (icetCommFindProbe(inner) != NULL) {
        icetCommRegisterProbe(comm, cc_probe);
    }
    if (icetCommFindReceived(inner) != NULL) {
        icetCommRegisterReceived(comm, cc_received);
    }
    return comm;
}
