/* mpi.c - an IceT communicator over MPI.
 *
 * Each communicator owns a private MPI_Comm (MPI_Comm_dup of the caller's)
 * with MPI_ERRORS_RETURN, so a failing MPI call becomes an IceT error
 * instead of an abort.  The communicator registers an MPI_Probe based
 * probe with the core, which lets messages of unknown size travel without
 * a size header.
 */

#include <IceTMPI.h>

#include <IceTDevCommunication.h>
#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>

#include <stdio.h>
#include <stdlib.h>

#define ICET_MPI_REQUEST_MAGIC_NUMBER ((IceTEnum)0xD7168B00u)

/* A request is one allocation: the public header, then the MPI handle that
 * internals points to. */
typedef struct {
    struct IceTCommRequestStruct head;
    MPI_Request mpi;
} MPIRequest;

#define MPI_COMM_OF(self) (*(MPI_Comm *)(self)->data)

/* Turns an MPI error code into an IceT error; returns 1 on success.  With
 * no current context (around create/destroy) icetRaiseError has nowhere to
 * record, so the message goes to stderr. */
static int check_mpi(int code, const char *what)
{
    char message[MPI_MAX_ERROR_STRING];
    int length = 0, error_class = MPI_ERR_OTHER;
    IceTEnum icet_error;

    if (code == MPI_SUCCESS) return 1;
    if (MPI_Error_string(code, message, &length) != MPI_SUCCESS) length = 0;
    message[length < MPI_MAX_ERROR_STRING ? length : 0] = '\0';
    MPI_Error_class(code, &error_class);
    switch (error_class) {
    case MPI_ERR_COUNT:
    case MPI_ERR_RANK:
    case MPI_ERR_TAG:
    case MPI_ERR_ROOT:
    case MPI_ERR_BUFFER:
    case MPI_ERR_ARG:
    case MPI_ERR_TRUNCATE:
    case MPI_ERR_GROUP:
        icet_error = ICET_INVALID_VALUE;
        break;
    case MPI_ERR_TYPE:
        icet_error = ICET_INVALID_ENUM;
        break;
    case MPI_ERR_NO_MEM:
        icet_error = ICET_OUT_OF_MEMORY;
        break;
    default:
        icet_error = ICET_SANITY_CHECK_FAIL;
        break;
    }
    if (icetGetContext() != NULL) {
        icetRaiseError(icet_error, "MPI error in %s: %s", what, message);
    } else {
        fprintf(stderr, "IceT: MPI error in %s: %s\n", what, message);
    }
    return 0;
}

static MPI_Datatype mpi_type(IceTEnum type)
{
    switch (type) {
    case ICET_BOOLEAN:
    case ICET_BYTE: return MPI_BYTE;
    case ICET_SHORT: return MPI_SHORT;
    case ICET_INT: return MPI_INT;
    case ICET_FLOAT: return MPI_FLOAT;
    case ICET_DOUBLE: return MPI_DOUBLE;
    default:
        icetRaiseError(ICET_INVALID_ENUM,
                       "MPI communicator: unknown datatype 0x%X, sent as "
                       "bytes", (unsigned)type);
        return MPI_BYTE;
    }
}

static int type_extent(MPI_Datatype type)
{
    int size = 1;
    MPI_Type_size(type, &size);
    return size;
}

static IceTCommunicator wrap_mpi_comm(MPI_Comm mpi_comm);

static IceTCommunicator mpi_duplicate(IceTCommunicator self)
{
    return icetCreateMPICommunicator(MPI_COMM_OF(self));
}

static void mpi_destroy(IceTCommunicator self)
{
    icetCommUnregisterProbe(self);
    check_mpi(MPI_Comm_free((MPI_Comm *)self->data), "MPI_Comm_free");
    free(self->data);
    free(self);
}

static IceTCommunicator mpi_subset(IceTCommunicator self, int count,
                                   const IceTInt32 *ranks)
{
    MPI_Comm comm = MPI_COMM_OF(self), sub_comm = MPI_COMM_NULL;
    MPI_Group group, sub_group;
    IceTCommunicator result;
    int ok;

    if (!check_mpi(MPI_Comm_group(comm, &group), "MPI_Comm_group")) {
        return ICET_COMM_NULL;
    }
    ok = check_mpi(MPI_Group_incl(group, count, ranks, &sub_group),
                   "MPI_Group_incl");
    MPI_Group_free(&group);
    if (!ok) return ICET_COMM_NULL;
    ok = check_mpi(MPI_Comm_create(comm, sub_group, &sub_comm),
                   "MPI_Comm_create");
    MPI_Group_free(&sub_group);
    if (!ok || sub_comm == MPI_COMM_NULL) return ICET_COMM_NULL;

    result = wrap_mpi_comm(sub_comm);
    if (result == ICET_COMM_NULL) MPI_Comm_free(&sub_comm);
    return result;
}

static void mpi_barrier(IceTCommunicator self)
{
    check_mpi(MPI_Barrier(MPI_COMM_OF(self)), "MPI_Barrier");
}

static void mpi_send(IceTCommunicator self, const void *buf, int count,
                     IceTEnum datatype, int dest, int tag)
{
    check_mpi(MPI_Send(buf, count, mpi_type(datatype), dest, tag,
                       MPI_COMM_OF(self)),
              "MPI_Send");
}

static void mpi_recv(IceTCommunicator self, void *buf, int count,
                     IceTEnum datatype, int src, int tag)
{
    check_mpi(MPI_Recv(buf, count, mpi_type(datatype), src, tag,
                       MPI_COMM_OF(self), MPI_STATUS_IGNORE),
              "MPI_Recv");
}

static void mpi_sendrecv(IceTCommunicator self, const void *sendbuf,
                         int sendcount, IceTEnum sendtype, int dest,
                         int sendtag, void *recvbuf, int recvcount,
                         IceTEnum recvtype, int src, int recvtag)
{
    check_mpi(MPI_Sendrecv(sendbuf, sendcount, mpi_type(sendtype), dest,
                           sendtag, recvbuf, recvcount, mpi_type(recvtype),
                           src, recvtag, MPI_COMM_OF(self),
                           MPI_STATUS_IGNORE),
              "MPI_Sendrecv");
}

/* MPI_IN_PLACE is legal only at the root of a gather; elsewhere "already
 * in place" means "send my slot of recvbuf". */
static const void *gather_source(IceTCommunicator self, const void *sendbuf,
                                 void *recvbuf, size_t offset,
                                 MPI_Datatype type, int root)
{
    int rank;
    if (sendbuf != ICET_IN_PLACE_COLLECT) return sendbuf;
    MPI_Comm_rank(MPI_COMM_OF(self), &rank);
    if (rank == root) return MPI_IN_PLACE;
    return (const char *)recvbuf + offset * (size_t)type_extent(type);
}

static void mpi_gather(IceTCommunicator self, const void *sendbuf,
                       int sendcount, IceTEnum datatype, void *recvbuf,
                       int root)
{
    MPI_Datatype type = mpi_type(datatype);
    int rank;
    MPI_Comm_rank(MPI_COMM_OF(self), &rank);
    sendbuf = gather_source(self, sendbuf, recvbuf,
                            (size_t)rank * (size_t)sendcount, type, root);
    check_mpi(MPI_Gather(sendbuf, sendcount, type, recvbuf, sendcount, type,
                         root, MPI_COMM_OF(self)),
              "MPI_Gather");
}

static void mpi_gatherv(IceTCommunicator self, const void *sendbuf,
                        int sendcount, IceTEnum datatype, void *recvbuf,
                        const int *recvcounts, const int *recvoffsets,
                        int root)
{
    MPI_Datatype type = mpi_type(datatype);
    int rank;
    MPI_Comm_rank(MPI_COMM_OF(self), &rank);
    if (sendbuf == ICET_IN_PLACE_COLLECT && rank != root
        && recvoffsets == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "MPI_Gatherv in place needs recvoffsets on rank %d",
                       rank);
        sendbuf = NULL;
        sendcount = 0;
    } else {
        sendbuf = gather_source(self, sendbuf, recvbuf,
                                recvoffsets ? (size_t)recvoffsets[rank] : 0,
                                type, root);
    }
    check_mpi(MPI_Gatherv(sendbuf, sendcount, type, recvbuf, recvcounts,
                          recvoffsets, type, root, MPI_COMM_OF(self)),
              "MPI_Gatherv");
}

static void mpi_allgather(IceTCommunicator self, const void *sendbuf,
                          int sendcount, IceTEnum datatype, void *recvbuf)
{
    MPI_Datatype type = mpi_type(datatype);
    if (sendbuf == ICET_IN_PLACE_COLLECT) sendbuf = MPI_IN_PLACE;
    check_mpi(MPI_Allgather(sendbuf, sendcount, type, recvbuf, sendcount,
                            type, MPI_COMM_OF(self)),
              "MPI_Allgather");
}

static void mpi_alltoall(IceTCommunicator self, const void *sendbuf,
                         int sendcount, IceTEnum datatype, void *recvbuf)
{
    MPI_Datatype type = mpi_type(datatype);
    if (sendbuf == ICET_IN_PLACE_COLLECT) sendbuf = MPI_IN_PLACE;
    check_mpi(MPI_Alltoall(sendbuf, sendcount, type, recvbuf, sendcount,
                           type, MPI_COMM_OF(self)),
              "MPI_Alltoall");
}

static IceTCommRequest new_request(void)
{
    MPIRequest *request = malloc(sizeof(MPIRequest));
    if (request == NULL) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "no memory for an MPI request");
        return ICET_COMM_REQUEST_NULL;
    }
    request->head.magic_number = ICET_MPI_REQUEST_MAGIC_NUMBER;
    request->head.internals = &request->mpi;
    request->mpi = MPI_REQUEST_NULL;
    return &request->head;
}

/* The head is the first member, so the public pointer is the allocation. */
static void free_request(IceTCommRequest *request)
{
    free(*request);
    *request = ICET_COMM_REQUEST_NULL;
}

static int valid_request(IceTCommRequest request)
{
    if (request->magic_number != ICET_MPI_REQUEST_MAGIC_NUMBER
        || request->internals == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "request %p was not made by an MPI communicator",
                       (void *)request);
        return 0;
    }
    return 1;
}

static IceTCommRequest mpi_isend(IceTCommunicator self, const void *buf,
                                 int count, IceTEnum datatype, int dest,
                                 int tag)
{
    IceTCommRequest request = new_request();
    if (request == ICET_COMM_REQUEST_NULL) return request;
    if (!check_mpi(MPI_Isend(buf, count, mpi_type(datatype), dest, tag,
                             MPI_COMM_OF(self), request->internals),
                   "MPI_Isend")) {
        free_request(&request);
    }
    return request;
}

static IceTCommRequest mpi_irecv(IceTCommunicator self, void *buf, int count,
                                 IceTEnum datatype, int src, int tag)
{
    IceTCommRequest request = new_request();
    if (request == ICET_COMM_REQUEST_NULL) return request;
    if (!check_mpi(MPI_Irecv(buf, count, mpi_type(datatype), src, tag,
                             MPI_COMM_OF(self), request->internals),
                   "MPI_Irecv")) {
        free_request(&request);
    }
    return request;
}

static void mpi_wait(IceTCommunicator self, IceTCommRequest *request)
{
    (void)self;
    if (request == NULL || *request == ICET_COMM_REQUEST_NULL) return;
    if (!valid_request(*request)) return;
    check_mpi(MPI_Wait((*request)->internals, MPI_STATUS_IGNORE), "MPI_Wait");
    free_request(request);
}

/* The core's received count (IceTDevCommunication.h): waits like mpi_wait
 * and reads the bytes that arrived from the status. */
static IceTSizeType mpi_received(IceTCommunicator self,
                                 IceTCommRequest *request)
{
    MPI_Status status;
    int count = 0, ok;
    (void)self;
    if (request == NULL || *request == ICET_COMM_REQUEST_NULL) return -1;
    if (!valid_request(*request)) return -1;
    ok = check_mpi(MPI_Wait((*request)->internals, &status), "MPI_Wait")
        && check_mpi(MPI_Get_count(&status, MPI_BYTE, &count),
                     "MPI_Get_count");
    free_request(request);
    if (!ok) return -1;
    if (count == MPI_UNDEFINED || count < 0) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "MPI_Get_count undefined");
        return -1;
    }
    return count;
}

static int mpi_waitany(IceTCommunicator self, int count,
                       IceTCommRequest *array_of_requests)
{
    MPI_Request local[16];
    MPI_Request *handles = local;
    int i, index = MPI_UNDEFINED, ok;
    (void)self;

    if (count <= 0 || array_of_requests == NULL) return -1;
    if (count > 16) {
        handles = malloc((size_t)count * sizeof(MPI_Request));
        if (handles == NULL) {
            icetRaiseError(ICET_OUT_OF_MEMORY, "no memory for MPI_Waitany");
            return -1;
        }
    }
    ok = 1;
    for (i = 0; i < count && ok; i++) {
        IceTCommRequest request = array_of_requests[i];
        if (request == ICET_COMM_REQUEST_NULL) {
            handles[i] = MPI_REQUEST_NULL;
        } else if ((ok = valid_request(request)) != 0) {
            handles[i] = *(MPI_Request *)request->internals;
        }
    }
    if (ok) {
        ok = check_mpi(MPI_Waitany(count, handles, &index, MPI_STATUS_IGNORE),
                       "MPI_Waitany");
    }
    if (handles != local) free(handles);
    if (!ok || index == MPI_UNDEFINED) return -1;
    free_request(&array_of_requests[index]);
    return index;
}

static int mpi_comm_size(IceTCommunicator self)
{
    int size = 0;
    check_mpi(MPI_Comm_size(MPI_COMM_OF(self), &size), "MPI_Comm_size");
    return size;
}

static int mpi_comm_rank(IceTCommunicator self)
{
    int rank = -1;
    check_mpi(MPI_Comm_rank(MPI_COMM_OF(self), &rank), "MPI_Comm_rank");
    return rank;
}

/* The core's probe (see IceTDevCommunication.h): the size of the next
 * matching message, which stays queued for the receive that follows. */
static IceTSizeType mpi_probe(IceTCommunicator self, int src, int tag)
{
    MPI_Status status;
    int count = 0;

    if (!check_mpi(MPI_Probe(src, tag, MPI_COMM_OF(self), &status),
                   "MPI_Probe")
        || !check_mpi(MPI_Get_count(&status, MPI_BYTE, &count),
                      "MPI_Get_count")) {
        return -1;
    }
    if (count == MPI_UNDEFINED || count < 0) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "MPI_Get_count undefined");
        return -1;
    }
    return count;
}

static IceTCommunicator wrap_mpi_comm(MPI_Comm mpi_comm)
{
    IceTCommunicator comm = calloc(1, sizeof(struct IceTCommunicatorStruct));
    MPI_Comm *data = malloc(sizeof(MPI_Comm));

    if (comm == NULL || data == NULL) {
        free(comm);
        free(data);
        check_mpi(MPI_ERR_NO_MEM, "icetCreateMPICommunicator");
        return ICET_COMM_NULL;
    }
    if (!check_mpi(MPI_Comm_set_errhandler(mpi_comm, MPI_ERRORS_RETURN),
                   "MPI_Comm_set_errhandler")) {
        free(comm);
        free(data);
        return ICET_COMM_NULL;
    }
    *data = mpi_comm;
    comm->Duplicate = mpi_duplicate;
    comm->Destroy = mpi_destroy;
    comm->Subset = mpi_subset;
    comm->Barrier = mpi_barrier;
    comm->Send = mpi_send;
    comm->Recv = mpi_recv;
    comm->Sendrecv = mpi_sendrecv;
    comm->Gather = mpi_gather;
    comm->Gatherv = mpi_gatherv;
    comm->Allgather = mpi_allgather;
    comm->Alltoall = mpi_alltoall;
    comm->Isend = mpi_isend;
    comm->Irecv = mpi_irecv;
    comm->Wait = mpi_wait;
    comm->Waitany = mpi_waitany;
    comm->Comm_size = mpi_comm_size;
    comm->Comm_rank = mpi_comm_rank;
    comm->data = data;
    icetCommRegisterProbe(comm, mpi_probe);
    icetCommRegisterReceived(comm, mpi_received);
    return comm;
}

IceTCommunicator
icetCreateMPICommunicator(MPI_Comm mpi_comm)
{
    MPI_Comm private_comm;
    IceTCommunicator comm;

    if (mpi_comm == MPI_COMM_NULL) return ICET_COMM_NULL;
    if (!check_mpi(MPI_Comm_dup(mpi_comm, &private_comm), "MPI_Comm_dup")) {
        return ICET_COMM_NULL;
    }
    comm = wrap_mpi_comm(private_comm);
    if (comm == ICET_COMM_NULL) MPI_Comm_free(&private_comm);
    return comm;
}

void
icetDestroyMPICommunicator(IceTCommunicator comm)
{
    if (comm != ICET_COMM_NULL) comm->Destroy(comm);
}
