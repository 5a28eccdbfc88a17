/* IceTDevCommunication.h - collective and point-to-point operations on the
 * current context's communicator.
 *
 * Counts are in elements of `datatype`.  Every wrapper adds the bytes it
 * sends to ICET_BYTES_SENT and checks its arguments before they reach the
 * communicator.
 */

#ifndef ICET_DEV_COMMUNICATION_H
#define ICET_DEV_COMMUNICATION_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

/* As sendbuf of a gather: "my part is already in place in recvbuf". */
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
ICET_EXPORT void icetCommWait(IceTCommRequest *request);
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
 * For a communicator without a registered probe (one written for upstream)
 * the sized send/receive below fall back to sending the byte count first.
 * Both ends of a message use the same communicator type, so they agree on
 * the protocol.
 * ------------------------------------------------------------------ */

/* Blocks until a message from src with tag is ready; returns its size in
 * bytes, or -1 on failure (after raising an error). */
typedef IceTSizeType (*IceTCommProbeFunction)(IceTCommunicator self,
                                              int src,
                                              int tag);

ICET_EXPORT void icetCommRegisterProbe(IceTCommunicator comm,
                                       IceTCommProbeFunction probe);
ICET_EXPORT void icetCommUnregisterProbe(IceTCommunicator comm);
/* NULL if comm has none. */
ICET_EXPORT IceTCommProbeFunction icetCommFindProbe(IceTCommunicator comm);

/* Sends num_bytes bytes that the receiver takes with icetCommRecvSized. */
ICET_EXPORT void icetCommSendSized(const void *buf,
                                   IceTSizeType num_bytes,
                                   int dest,
                                   int tag);
/* Receives a message sent with icetCommSendSized into state buffer
 * buf_pname, grown to fit at most max_bytes (a larger message raises
 * ICET_INVALID_VALUE, is drained, and NULL is returned).  Stores the size in
 * *num_bytes. */
ICET_EXPORT void *icetCommRecvSized(IceTEnum buf_pname,
                                    int src,
                                    int tag,
                                    IceTSizeType max_bytes,
                                    IceTSizeType *num_bytes);
/* Both at once, without deadlock when two ranks exchange. */
ICET_EXPORT void *icetCommSendrecvSized(const void *sendbuf,
                                        IceTSizeType send_bytes,
                                        int dest,
                                        int sendtag,
                                        IceTEnum recvbuf_pname,
                                        int src,
                                        int recvtag,
                                        IceTSizeType max_bytes,
                                        IceTSizeType *recv_bytes);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_COMMUNICATION_H */
