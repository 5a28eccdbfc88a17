/* count_comm.c - see count_comm.h. */
#include "count_comm.h"

#include <IceTDevCommunication.h>

#include <stdlib.h>
#include <string.h>

typedef struct cc_data {
    IceTCommunicator inner;
    cc_counts *counts;
} cc_data;

#define INNER(self) (((cc_data *)(self)->data)->inner)

static long long type_bytes(IceTEnum type)
{
    switch (type) {
    case ICET_BYTE: case ICET_BOOLEAN: return 1;
    case ICET_SHORT: return 2;
    case ICET_INT: case ICET_FLOAT: return 4;
    case ICET_DOUBLE: return 8;
    case ICET_POINTER: return (long long)sizeof(void *);
    default: return 1;
    }
}

static void count(IceTCommunicator self, int tag, long long bytes)
{
    cc_counts *c = ((cc_data *)self->data)->counts;
    int i;
    for (i = 0; i < c->num; i++)
        if (c->tag[i] == tag) break;
    if (i == c->num) {
        if (c->num == CC_MAX_TAGS) i = CC_MAX_TAGS - 1; /* overflow bin */
        else {
            c->num++;
            c->tag[i] = tag;
            c->messages[i] = 0;
            c->bytes[i] = 0;
        }
    }
    c->messages[i]++;
    c->bytes[i] += bytes;
}

void cc_reset(cc_counts *counts)
{
    counts->num = 0;
}

static IceTCommunicator wrap_new(IceTCommunicator inner, cc_counts *counts);

static IceTCommunicator w_duplicate(IceTCommunicator self)
{
    IceTCommunicator inner = INNER(self)->Duplicate(INNER(self));
    return inner ? wrap_new(inner, ((cc_data *)self->data)->counts) : NULL;
}

static void w_destroy(IceTCommunicator self)
{
    IceTCommunicator inner = INNER(self);
    icetCommUnregisterProbe(self);
    free(self->data);
    free(self);
    inner->Destroy(inner);
}

static IceTCommunicator w_subset(IceTCommunicator self, int n, const IceTInt32 *ranks)
{
    IceTCommunicator inner = INNER(self)->Subset(INNER(self), n, ranks);
    return inner ? wrap_new(inner, ((cc_data *)self->data)->counts) : NULL;
}

static void w_barrier(IceTCommunicator self) { INNER(self)->Barrier(INNER(self)); }

static void w_send(IceTCommunicator self, const void *buf, int n, IceTEnum type,
                   int dest, int tag)
{
    count(self, tag, n * type_bytes(type));
    INNER(self)->Send(INNER(self), buf, n, type, dest, tag);
}

static void w_recv(IceTCommunicator self, void *buf, int n, IceTEnum type,
                   int src, int tag)
{
    INNER(self)->Recv(INNER(self), buf, n, type, src, tag);
}

static void w_sendrecv(IceTCommunicator self, const void *sbuf, int sn, IceTEnum stype,
                       int dest, int stag, void *rbuf, int rn, IceTEnum rtype,
                       int src, int rtag)
{
    count(self, stag, sn * type_bytes(stype));
    INNER(self)->Sendrecv(INNER(self), sbuf, sn, stype, dest, stag, rbuf, rn,
                          rtype, src, rtag);
}

static void w_gather(IceTCommunicator self, const void *sbuf, int n, IceTEnum type,
                     void *rbuf, int root)
{
    count(self, CC_TAG_COLLECTIVE, n * type_bytes(type));
    INNER(self)->Gather(INNER(self), sbuf, n, type, rbuf, root);
}

static void w_gatherv(IceTCommunicator self, const void *sbuf, int n, IceTEnum type,
                      void *rbuf, const int *counts, const int *offsets, int root)
{
    count(self, CC_TAG_COLLECTIVE, n * type_bytes(type));
    INNER(self)->Gatherv(INNER(self), sbuf, n, type, rbuf, counts, offsets, root);
}

static void w_allgather(IceTCommunicator self, const void *sbuf, int n,
                        IceTEnum type, void *rbuf)
{
    count(self, CC_TAG_COLLECTIVE, n * type_bytes(type));
    INNER(self)->Allgather(INNER(self), sbuf, n, type, rbuf);
}

static void w_alltoall(IceTCommunicator self, const void *sbuf, int n,
                       IceTEnum type, void *rbuf)
{
    count(self, CC_TAG_COLLECTIVE, n * type_bytes(type));
    INNER(self)->Alltoall(INNER(self), sbuf, n, type, rbuf);
}

static IceTCommRequest w_isend(IceTCommunicator self, const void *buf, int n,
                               IceTEnum type, int dest, int tag)
{
    count(self, tag, n * type_bytes(type));
    return INNER(self)->Isend(INNER(self), buf, n, type, dest, tag);
}

static IceTCommRequest w_irecv(IceTCommunicator self, void *buf, int n,
                               IceTEnum type, int src, int tag)
{
    return INNER(self)->Irecv(INNER(self), buf, n, type, src, tag);
}

static void w_wait(IceTCommunicator self, IceTCommRequest *req)
{
    INNER(self)->Wait(INNER(self), req);
}

static int w_waitany(IceTCommunicator self, int n, IceTCommRequest *reqs)
{
    return INNER(self)->Waitany(INNER(self), n, reqs);
}

static int w_size(IceTCommunicator self) { return INNER(self)->Comm_size(INNER(self)); }
static int w_rank(IceTCommunicator self) { return INNER(self)->Comm_rank(INNER(self)); }

static IceTSizeType w_probe(IceTCommunicator self, int src, int tag)
{
    IceTCommProbeFunction f = icetCommFindProbe(INNER(self));
    return f ? f(INNER(self), src, tag) : -1;
}

static IceTSizeType w_received(IceTCommunicator self, IceTCommRequest *req)
{
    IceTCommReceivedFunction f = icetCommFindReceived(INNER(self));
    return f ? f(INNER(self), req) : -1;
}

static IceTCommunicator wrap_new(IceTCommunicator inner, cc_counts *counts)
{
    IceTCommunicator self = (IceTCommunicator)calloc(1, sizeof(*self));
    cc_data *d = (cc_data *)malloc(sizeof(*d));
    if (!self || !d) {
        free(self);
        free(d);
        inner->Destroy(inner);
        return NULL;
    }
    d->inner = inner;
    d->counts = counts;
    self->Duplicate = w_duplicate;
    self->Destroy = w_destroy;
    self->Subset = w_subset;
    self->Barrier = w_barrier;
    self->Send = w_send;
    self->Recv = w_recv;
    self->Sendrecv = w_sendrecv;
    self->Gather = w_gather;
    self->Gatherv = w_gatherv;
    self->Allgather = w_allgather;
    self->Alltoall = w_alltoall;
    self->Isend = w_isend;
    self->Irecv = w_irecv;
    self->Wait = w_wait;
    self->Waitany = w_waitany;
    self->Comm_size = w_size;
    self->Comm_rank = w_rank;
    self->data = d;
    if (icetCommFindProbe(inner)) icetCommRegisterProbe(self, w_probe);
    if (icetCommFindReceived(inner)) icetCommRegisterReceived(self, w_received);
    return self;
}

IceTCommunicator cc_wrap(IceTCommunicator inner, cc_counts *counts)
{
    if (!inner || !counts) return NULL;
    return wrap_new(inner, counts);
}
