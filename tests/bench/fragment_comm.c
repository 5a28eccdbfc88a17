/* fragment_comm.c - see fragment_comm.h. */
#include "fragment_comm.h"

#include <IceTDevCommunication.h>

#include <stdlib.h>
#include <string.h>

#define SPARSE_LAYERED_MAGIC 0x004D6001
#define HEADER_BYTES 28

typedef struct fc_data {
    IceTCommunicator inner;
    fc_counts *counts;
} fc_data;

#define INNER(self) (((fc_data *)(self)->data)->inner)
#define COUNTS(self) (((fc_data *)(self)->data)->counts)

static IceTInt read_int(const unsigned char *p)
{
    IceTInt v;
    memcpy(&v, p, sizeof(v));
    return v;
}

static IceTUInt read_u32(const unsigned char *p)
{
    IceTUInt v;
    memcpy(&v, p, sizeof(v));
    return v;
}

/* The table entry of tag (the last one takes every tag past the table). */
static int tag_entry(fc_counts *c, int tag)
{
    int i;
    for (i = 0; i < c->num; i++) {
        if (c->tag[i] == tag) return i;
    }
    if (c->num == FC_MAX_TAGS) return FC_MAX_TAGS - 1;
    c->tag[c->num] = tag;
    c->fragments[c->num] = 0;
    c->images[c->num] = 0;
    return c->num++;
}

void fc_reset(fc_counts *counts)
{
    counts->num = 0;
    memset(counts->stream, 0, sizeof(counts->stream));
}

/* Reads n more bytes of the image s is in. */
static void feed(fc_counts *c, fc_stream *s, const unsigned char *p, long long n)
{
    if (n > s->left) n = s->left;
    s->left -= n;
    while (n > 0) {
        if (s->skip > 0) {
            long long k = s->skip < n ? s->skip : n;
            s->skip -= k;
            p += k;
            n -= k;
        } else {
            int k = 12 - s->have;
            if ((long long)k > n) k = (int)n;
            memcpy(s->head + s->have, p, (size_t)k);
            s->have += k;
            p += k;
            n -= k;
            if (s->have == 12) {
                long long active = read_u32(s->head + 4);
                long long fragments = read_u32(s->head + 8);
                c->fragments[tag_entry(c, s->tag)] += fragments;
                s->skip = active*(long long)sizeof(IceTLayerCount)
                          + fragments*s->frag_bytes;
                s->have = 0;
            }
        }
    }
    if (s->left == 0) s->open = 0;
}

/* A byte message from self to dest with tag: continues the image open on
 * that stream, or starts one. */
static void look(IceTCommunicator self, const void *buf, int n, IceTEnum type,
                 int dest, int tag)
{
    fc_counts *c = COUNTS(self);
    const unsigned char *p = (const unsigned char *)buf;
    fc_stream *s = NULL, *free_slot = NULL;
    IceTInt color, depth, used;
    int i;
    if (type != ICET_BYTE || n <= 0) return;
    for (i = 0; i < FC_MAX_STREAMS; i++) {
        fc_stream *t = &c->stream[i];
        if (t->open && t->comm == self && t->dest == dest && t->tag == tag) s = t;
        else if (!t->open && free_slot == NULL) free_slot = t;
    }
    if (s != NULL) {
        feed(c, s, p, n);
        return;
    }
    if (n < HEADER_BYTES || read_int(p) != SPARSE_LAYERED_MAGIC || free_slot == NULL) return;
    color = read_int(p + 4);
    depth = read_int(p + 8);
    used = read_int(p + 24);
    if (used < HEADER_BYTES) return;
    s = free_slot;
    memset(s, 0, sizeof(*s));
    s->comm = self;
    s->dest = dest;
    s->tag = tag;
    s->open = 1;
    s->left = used;
    s->skip = HEADER_BYTES;
    s->frag_bytes = (color == ICET_IMAGE_COLOR_RGBA_UBYTE ? 4
                     : color == ICET_IMAGE_COLOR_RGB_FLOAT ? 12 : 16)
                    + (depth == ICET_IMAGE_DEPTH_FLOAT_INTERVAL ? 8 : 4);
    c->images[tag_entry(c, tag)]++;
    feed(c, s, p, n);
}

static IceTCommunicator wrap(IceTCommunicator inner, fc_counts *counts);

static IceTCommunicator w_duplicate(IceTCommunicator self)
{
    IceTCommunicator inner = INNER(self)->Duplicate(INNER(self));
    return inner ? wrap(inner, COUNTS(self)) : NULL;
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
    return inner ? wrap(inner, COUNTS(self)) : NULL;
}

static void w_barrier(IceTCommunicator self) { INNER(self)->Barrier(INNER(self)); }

static void w_send(IceTCommunicator self, const void *buf, int n, IceTEnum type,
                   int dest, int tag)
{
    look(self, buf, n, type, dest, tag);
    INNER(self)->Send(INNER(self), buf, n, type, dest, tag);
}

static void w_recv(IceTCommunicator self, void *buf, int n, IceTEnum type,
                   int src, int tag)
{
    INNER(self)->Recv(INNER(self), buf, n, type, src, tag);
}

static void w_sendrecv(IceTCommunicator self, const void *sbuf, int sn,
                       IceTEnum stype, int dest, int stag, void *rbuf, int rn,
                       IceTEnum rtype, int src, int rtag)
{
    look(self, sbuf, sn, stype, dest, stag);
    INNER(self)->Sendrecv(INNER(self), sbuf, sn, stype, dest, stag, rbuf, rn,
                          rtype, src, rtag);
}

static void w_gather(IceTCommunicator self, const void *sbuf, int n, IceTEnum type,
                     void *rbuf, int root)
{
    INNER(self)->Gather(INNER(self), sbuf, n, type, rbuf, root);
}

static void w_gatherv(IceTCommunicator self, const void *sbuf, int n, IceTEnum type,
                      void *rbuf, const int *counts, const int *offsets, int root)
{
    INNER(self)->Gatherv(INNER(self), sbuf, n, type, rbuf, counts, offsets, root);
}

static void w_allgather(IceTCommunicator self, const void *sbuf, int n,
                        IceTEnum type, void *rbuf)
{
    INNER(self)->Allgather(INNER(self), sbuf, n, type, rbuf);
}

static void w_alltoall(IceTCommunicator self, const void *sbuf, int n,
                       IceTEnum type, void *rbuf)
{
    INNER(self)->Alltoall(INNER(self), sbuf, n, type, rbuf);
}

static IceTCommRequest w_isend(IceTCommunicator self, const void *buf, int n,
                               IceTEnum type, int dest, int tag)
{
    look(self, buf, n, type, dest, tag);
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

static IceTCommunicator wrap(IceTCommunicator inner, fc_counts *counts)
{
    IceTCommunicator self = (IceTCommunicator)calloc(1, sizeof(*self));
    fc_data *d = (fc_data *)malloc(sizeof(*d));
    if (self == NULL || d == NULL) {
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

IceTCommunicator fc_wrap(IceTCommunicator inner, fc_counts *counts)
{
    if (inner == NULL || counts == NULL) return NULL;
    return wrap(inner, counts);
}
