/* upstream_comm.c - a communicator as an application written for upstream
 * IceT would bring: upstream's struct layout, plain MPI underneath, no
 * probe registered with the core, errors left to MPI.  Tests use it to run
 * the core's fallback paths (the size-first sized messages) with real
 * data. */

#include "upstream_comm.h"

#include <IceTDevCommunication.h>

#include <stdlib.h>

static MPI_Datatype up_type(IceTEnum type)
{
    switch (type) {
    case ICET_SHORT: return MPI_SHORT;
    case ICET_INT: return MPI_INT;
    case ICET_FLOAT: return MPI_FLOAT;
    case ICET_DOUBLE: return MPI_DOUBLE;
    default: return MPI_BYTE;
    }
}

#define UP_COMM(self) (*(MPI_Comm *)(self)->data)

static IceTCommunicator up_duplicate(IceTCommunicator self)
{
    MPI_Comm dup;
    MPI_Comm_dup(UP_COMM(self), &dup);
    return th_upstream_comm(dup);
}
static void up_destroy(IceTCommunicator self)
{
    MPI_Comm_free((MPI_Comm *)self->data);
    free(self->data);
    free(self);
}
static IceTCommunicator up_subset(IceTCommunicator self, int count,
                                  const IceTInt32 *ranks)
{
    MPI_Group all, some;
    MPI_Comm sub;
    MPI_Comm_group(UP_COMM(self), &all);
    MPI_Group_incl(all, count, ranks, &some);
    MPI_Comm_create(UP_COMM(self), some, &sub);
    MPI_Group_free(&all);
    MPI_Group_free(&some);
    return sub == MPI_COMM_NULL ? ICET_COMM_NULL : th_upstream_comm(sub);
}
static void up_barrier(IceTCommunicator self)
{
    MPI_Barrier(UP_COMM(self));
}
static void up_send(IceTCommunicator self, const void *buf, int count,
                    IceTEnum type, int dest, int tag)
{
    MPI_Send(buf, count, up_type(type), dest, tag, UP_COMM(self));
}
static void up_recv(IceTCommunicator self, void *buf, int count,
                    IceTEnum type, int src, int tag)
{
    MPI_Recv(buf, count, up_type(type), src, tag, UP_COMM(self),
             MPI_STATUS_IGNORE);
}
static void up_sendrecv(IceTCommunicator self, const void *sendbuf,
                        int sendcount, IceTEnum sendtype, int dest,
                        int sendtag, void *recvbuf, int recvcount,
                        IceTEnum recvtype, int src, int recvtag)
{
    MPI_Sendrecv(sendbuf, sendcount, up_type(sendtype), dest, sendtag,
                 recvbuf, recvcount, up_type(recvtype), src, recvtag,
                 UP_COMM(self), MPI_STATUS_IGNORE);
}
static void up_gather(IceTCommunicator self, const void *sendbuf, int count,
                      IceTEnum type, void *recvbuf, int root)
{
    if (sendbuf == ICET_IN_PLACE_COLLECT) sendbuf = MPI_IN_PLACE;
    MPI_Gather(sendbuf, count, up_type(type), recvbuf, count, up_type(type),
               root, UP_COMM(self));
}
static void up_gatherv(IceTCommunicator self, const void *sendbuf,
                       int count, IceTEnum type, void *recvbuf,
                       const int *counts, const int *offsets, int root)
{
    if (sendbuf == ICET_IN_PLACE_COLLECT) sendbuf = MPI_IN_PLACE;
    MPI_Gatherv(sendbuf, count, up_type(type), recvbuf, counts, offsets,
                up_type(type), root, UP_COMM(self));
}
static void up_allgather(IceTCommunicator self, const void *sendbuf,
                         int count, IceTEnum type, void *recvbuf)
{
    if (sendbuf == ICET_IN_PLACE_COLLECT) sendbuf = MPI_IN_PLACE;
    MPI_Allgather(sendbuf, count, up_type(type), recvbuf, count,
                  up_type(type), UP_COMM(self));
}
static void up_alltoall(IceTCommunicator self, const void *sendbuf,
                        int count, IceTEnum type, void *recvbuf)
{
    if (sendbuf == ICET_IN_PLACE_COLLECT) sendbuf = MPI_IN_PLACE;
    MPI_Alltoall(sendbuf, count, up_type(type), recvbuf, count,
                 up_type(type), UP_COMM(self));
}
static IceTCommRequest up_request(void)
{
    IceTCommRequest request = malloc(sizeof(*request));
    request->magic_number = 0x5550u;
    request->internals = malloc(sizeof(MPI_Request));
    return request;
}
static IceTCommRequest up_isend(IceTCommunicator self, const void *buf,
                                int count, IceTEnum type, int dest, int tag)
{
    IceTCommRequest request = up_request();
    MPI_Isend(buf, count, up_type(type), dest, tag, UP_COMM(self),
              request->internals);
    return request;
}
static IceTCommRequest up_irecv(IceTCommunicator self, void *buf, int count,
                                IceTEnum type, int src, int tag)
{
    IceTCommRequest request = up_request();
    MPI_Irecv(buf, count, up_type(type), src, tag, UP_COMM(self),
              request->internals);
    return request;
}
static void up_wait(IceTCommunicator self, IceTCommRequest *request)
{
    (void)self;
    if (*request == ICET_COMM_REQUEST_NULL) return;
    MPI_Wait((*request)->internals, MPI_STATUS_IGNORE);
    free((*request)->internals);
    free(*request);
    *request = ICET_COMM_REQUEST_NULL;
}
static int up_waitany(IceTCommunicator self, int count,
                      IceTCommRequest *requests)
{
    int i;
    /* Simple, not efficient: this communicator only has to be correct. */
    for (i = 0; i < count; i++) {
        if (requests[i] != ICET_COMM_REQUEST_NULL) {
            up_wait(self, &requests[i]);
            return i;
        }
    }
    return -1;
}
static int up_size(IceTCommunicator self)
{
    int size;
    MPI_Comm_size(UP_COMM(self), &size);
    return size;
}
static int up_rank(IceTCommunicator self)
{
    int rank;
    MPI_Comm_rank(UP_COMM(self), &rank);
    return rank;
}

IceTCommunicator th_upstream_comm(MPI_Comm comm)
{
    IceTCommunicator self = malloc(sizeof(*self));
    self->Duplicate = up_duplicate;
    self->Destroy = up_destroy;
    self->Subset = up_subset;
    self->Barrier = up_barrier;
    self->Send = up_send;
    self->Recv = up_recv;
    self->Sendrecv = up_sendrecv;
    self->Gather = up_gather;
    self->Gatherv = up_gatherv;
    self->Allgather = up_allgather;
    self->Alltoall = up_alltoall;
    self->Isend = up_isend;
    self->Irecv = up_irecv;
    self->Wait = up_wait;
    self->Waitany = up_waitany;
    self->Comm_size = up_size;
    self->Comm_rank = up_rank;
    self->data = malloc(sizeof(MPI_Comm));
    *(MPI_Comm *)self->data = comm;
    return self;
}
