/* IceTDevCommunication.h - collective and point-to-point operations on the
 * current context's communicator.
 *
 * Counts are in elements of `datatype` (ICET_BOOLEAN, ICET_BYTE, ICET_SHORT,
 * ICET_INT, ICET_FLOAT or ICET_DOUBLE; others raise ICET_INVALID_ENUM).
 * Every wrapper checks its arguments before they reach the communicator: a
 * negative count, a NULL buffer for a non-empty message, a negative tag or
 * a rank outside the communicator raises ICET_INVALID_VALUE and the call
 * does nothing (returning ICET_COMM_REQUEST_NULL / ICET_COMM_NULL / -1).
 * Counts above 2^30 raise a warning.
 *
 * ICET_BYTES_SENT grows by the bytes this rank hands over: count elements
 * for Send, Isend and Sendrecv, sendcount elements for Gather, Gatherv and
 * Allgather (also when in place), sendcount elements per rank for
 * Alltoall.  It saturates at the largest int.
 */

#ifndef ICET_DEV_COMMUNICATION_H
#define ICET_DEV_COMMUNICATION_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

/* As sendbuf of Gather, Gatherv or Allgather: "my part is already in place
 * in recvbuf" (at my slot: rank*sendcount elements, or recvoffsets[rank]
 * for Gatherv), so recvbuf is needed on every rank.  For Alltoall: recvbuf
 * holds what I send and is overwritten with what I receive. */
#define ICET_IN_PLACE_COLLECT ((void *)(-1))

ICET_EXPORT IceTCommunicator icetCommDuplicate(void);
ICET_EXPORT IceTCommunicator icetCommSubset(int count, const IceTInt32 *ranks);
ICET_EXPORT void icetCommBarrier(void);
ICET_EXPORT void icetCommSend(const void *buf,
                              IceTSizeType count,
                              IceTEnum datatype,
                              int dest,
                              int tag);
ICET_EXPORT void icetCommRecv(void *buf,
                              IceTSizeType count,
                              IceTEnum datatype,
                              int src,
                              int tag);
ICET_EXPORT void icetCommSendrecv(const void *sendbuf,
                                  IceTSizeType sendcount,
                                  IceTEnum sendtype,
                                  int dest,
                                  int sendtag,
                                  void *recvbuf,
                                  IceTSizeType recvcount,
                                  IceTEnum recvtype,
                                  int src,
                                  int recvtag);
ICET_EXPORT void icetCommGather(const void *sendbuf,
                                IceTSizeType sendcount,
                                IceTEnum datatype,
                                void *recvbuf,
                                int root);
ICET_EXPORT void icetCommGatherv(const void *sendbuf,
                                 IceTSizeType sendcount,
                                 IceTEnum datatype,
                                 void *recvbuf,
                                 const IceTSizeType *recvcounts,
                                 const IceTSizeType *recvoffsets,
                                 int root);
ICET_EXPORT void icetCommAllgather(const void *sendbuf,
                                   IceTSizeType sendcount,
                                   IceTEnum type,
                                   void *recvbuf);
ICET_EXPORT void icetCommAlltoall(const void *sendbuf,
                                  IceTSizeType sendcount,
                                  IceTEnum type,
                                  void *recvbuf);
ICET_EXPORT IceTCommRequest icetCommIsend(const void *buf,
                                          IceTSizeType count,
                                          IceTEnum datatype,
                                          int dest,
                                          int tag);
ICET_EXPORT IceTCommRequest icetCommIrecv(void *buf,
                                          IceTSizeType count,
                                          IceTEnum datatype,
                                          int src,
                                          int tag);
/* Waiting frees the request and sets it to ICET_COMM_REQUEST_NULL; waiting
 * on ICET_COMM_REQUEST_NULL returns at once. */
ICET_EXPORT void icetCommWait(IceTCommRequest *request);
/* Index of the finished request, or -1 if none was active. */
ICET_EXPORT int icetCommWaitany(int count, IceTCommRequest *array_of_requests);
ICET_EXPORT void icetCommWaitall(int count, IceTCommRequest *array_of_requests);
ICET_EXPORT int icetCommSize(void);
ICET_EXPORT int icetCommRank(void);

/* Index of rank_to_find in group, or -1. */
ICET_EXPORT int icetFindRankInGroup(const int *group,
                                    IceTSizeType group_size,
                                    int rank_to_find);
ICET_EXPORT int icetFindMyRankInGroup(const int *group,
                                      IceTSizeType group_size);

/* ------------------------------------------------------------------
 * Messages of unknown size (an extension of this library).
 *
 * A receiver cannot always know how big a message will be (layered images
 * differ in layer count per rank).  A communicator implementation that can
 * probe (the MPI layer does, with MPI_Probe) registers a probe function for
 * each communicator it creates; the core keeps a table keyed by the
 * communicator pointer, so IceTCommunicatorStruct keeps upstream's layout.
 * Both ends of a message use the same communicator type, so they agree on
 * the protocol.  All pieces of one message carry the same tag.
 *
 *   Size first (the general form): one ICET_INT message holding num_bytes,
 *   then the payload as ceil(num_bytes / ICET_COMM_SIZED_CHUNK) ICET_BYTE
 *   messages (none for an empty payload).
 *
 *   With a probe, a payload of 1 .. ICET_COMM_SIZED_CHUNK-1 bytes travels
 *   as that one ICET_BYTE message, whose size the receiver probes.  Any
 *   other payload (empty, or a chunk or more) is announced by an empty
 *   ICET_BYTE message followed by the size-first form.
 *
 * So no piece exceeds one chunk unless the receiver accepted its size: a
 * message larger than the receiver's max_bytes is drained piece by piece
 * through a buffer of at most one chunk (MPI cannot receive part of a
 * message, and truncated receives are not safe in every MPI), the receive
 * returns NULL with ICET_INVALID_VALUE, and the next message arrives
 * intact.  The receiver checks a size before it allocates anything; a
 * negative size header means the peers disagree on the protocol: an error
 * is raised and nothing more is received.
 *
 * ICET_BYTES_SENT grows by num_bytes for a one-message payload and by
 * num_bytes + 4 (the header) otherwise.
 * ------------------------------------------------------------------ */

/* Largest piece of a sized message (bounds the drain buffer). */
#define ICET_COMM_SIZED_CHUNK ((IceTSizeType)(1 << 22))

/* Blocks until a message from src with tag is ready and returns its size in
 * bytes without receiving it, or -1 on failure (after raising an error). */
typedef IceTSizeType (*IceTCommProbeFunction)(IceTCommunicator self,
                                              int src,
                                              int tag);

/* The table is process-wide (communicators outlive contexts).  Registering
 * again replaces the function; registering NULL unregisters.  A
 * communicator must unregister before it is freed, or a later one at the
 * same address would inherit its entry. */
ICET_EXPORT void icetCommRegisterProbe(IceTCommunicator comm,
                                       IceTCommProbeFunction probe);
ICET_EXPORT void icetCommUnregisterProbe(IceTCommunicator comm);
/* NULL if comm has none. */
ICET_EXPORT IceTCommProbeFunction icetCommFindProbe(IceTCommunicator comm);

/* Waits for a receive request (from Irecv) and returns how many bytes
 * arrived, or -1 on failure (after raising an error).  A communicator that
 * can tell (the MPI layer does, from the status) registers one beside its
 * probe, in the same table; unregistering the probe removes both. */
typedef IceTSizeType (*IceTCommReceivedFunction)(IceTCommunicator self,
                                                 IceTCommRequest *request);
ICET_EXPORT void icetCommRegisterReceived(IceTCommunicator comm,
                                          IceTCommReceivedFunction received);
/* NULL if comm has none. */
ICET_EXPORT IceTCommReceivedFunction
icetCommFindReceived(IceTCommunicator comm);
/* Waits for a receive that icetCommIrecv posted for posted_bytes bytes and
 * returns the bytes that arrived: as the current communicator reports
 * them, or posted_bytes where it cannot tell (then a short message leaves
 * the rest of the buffer as it was).  -1 on failure. */
ICET_EXPORT IceTSizeType icetCommWaitReceived(IceTCommRequest *request,
                                              IceTSizeType posted_bytes);

/* Sends num_bytes bytes that the receiver takes with icetCommRecvSized. */
ICET_EXPORT void icetCommSendSized(const void *buf,
                                   IceTSizeType num_bytes,
                                   int dest,
                                   int tag);
/* As icetCommSendSized, but every piece is posted as a non-blocking send:
 * stores the requests in requests (room for icetCommIsendSizedCount of
 * them) and returns their number, 0 after an error.  buf and *header must
 * stay untouched until the requests are waited on. */
ICET_EXPORT int icetCommIsendSized(const void *buf,
                                   IceTSizeType num_bytes,
                                   int dest,
                                   int tag,
                                   IceTInt *header,
                                   IceTCommRequest *requests);
/* Requests icetCommIsendSized posts for num_bytes on the current
 * communicator: at most ICET_COMM_SIZED_MAX_REQUESTS (an announcement,
 * the size header and the chunks of the largest message). */
ICET_EXPORT int icetCommIsendSizedCount(IceTSizeType num_bytes);
#define ICET_COMM_SIZED_MAX_REQUESTS \
    ((int)(0x7FFFFFFF/ICET_COMM_SIZED_CHUNK) + 3)
/* Receives a message sent with icetCommSendSized into state buffer
 * buf_pname, grown to fit (at least 1 byte, so an empty message gives a
 * non-NULL pointer).  A message larger than max_bytes raises
 * ICET_INVALID_VALUE, is consumed anyway, and NULL is returned.  Stores the
 * size in *num_bytes (0 on failure; num_bytes may be NULL).  Bad arguments
 * raise an error and receive nothing. */
ICET_EXPORT void *icetCommRecvSized(IceTEnum buf_pname,
                                    int src,
                                    int tag,
                                    IceTSizeType max_bytes,
                                    IceTSizeType *num_bytes);
/* Both at once, without deadlock when two ranks exchange (the sends are
 * posted non-blocking before the receive).  sendbuf must not lie in the
 * state buffer recvbuf_pname, which the receive may reallocate. */
ICET_EXPORT void *icetCommSendrecvSized(const void *sendbuf,
                                        IceTSizeType send_bytes,
                                        int dest,
                                        int sendtag,
                                        IceTEnum recvbuf_pname,
                                        int src,
                                        int recvtag,
                                        IceTSizeType max_bytes,
                                        IceTSizeType *recv_bytes);

/* The layered fork's calls, mapped onto the sized messages above (the
 * communicator struct keeps upstream's layout, so there are no Probe /
 * RecvAlloc / SendrecvAlloc members to call).
 *
 * icetCommProbe blocks until a message from src with tag is ready and
 * reports src, tag and its element count in datatype units; it needs a
 * communicator that registered a probe (else ICET_INVALID_OPERATION and
 * count -1).  src must be a rank and tag not negative: wildcards
 * (MPI_ANY_SOURCE, MPI_ANY_TAG) raise ICET_INVALID_VALUE with count -1,
 * since a sized message of one sender may travel as several pieces and a
 * receive must take them all from that sender.  icetCommRecvAlloc receives a sized message (icetCommSendSized
 * or icetCommSendrecvAlloc on the other side) into state buffer
 * buf_pname, grown to fit; icetCommSendrecvAlloc sends sendcount elements
 * as a sized message and receives one like icetCommRecvAlloc.  Both
 * return NULL after an error. */
ICET_EXPORT void icetCommProbe(IceTEnum datatype, int src, int tag,
                               IceTCommRecvInfo *status);
ICET_EXPORT void *icetCommRecvAlloc(IceTEnum buf_pname,
                                    IceTEnum datatype,
                                    int src,
                                    int tag);
ICET_EXPORT void *icetCommSendrecvAlloc(const void *sendbuf,
                                        IceTSizeType sendcount,
                                        IceTEnum sendtype,
                                        int dest,
                                        int sendtag,
                                        IceTEnum recvbuf_pname,
                                        IceTEnum recvtype,
                                        int src,
                                        int recvtag);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_COMMUNICATION_H */
