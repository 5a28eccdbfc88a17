/* communication_alloc.c - the layered fork's probe and self-sizing
 * receives, expressed with the sized messages of communication_sized.c so
 * that IceTCommunicatorStruct keeps upstream's layout.
 */

#include <IceTDevCommunication.h>

#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <limits.h>
#include <stddef.h>

static IceTSizeType element_bytes(IceTEnum datatype)
{
    switch (datatype) {
      case ICET_BOOLEAN:
      case ICET_BYTE:   return 1;
      case ICET_SHORT:  return 2;
      case ICET_INT:
      case ICET_FLOAT:  return 4;
      case ICET_DOUBLE: return 8;
      default:
        icetRaiseError(ICET_INVALID_ENUM, "Invalid data type 0x%X.",
                       (unsigned)datatype);
        return 0;
    }
}

void icetCommProbe(IceTEnum datatype, int src, int tag,
                   IceTCommRecvInfo *status)
{
    IceTCommunicator self = icetGetCommunicator();
    IceTCommProbeFunction probe = icetCommFindProbe(self);
    IceTSizeType width = element_bytes(datatype);
    IceTSizeType bytes;
    if (status == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "icetCommProbe: no status.");
        return;
    }
    status->src = src;
    status->tag = tag;
    status->count = -1;
    if (width == 0) return;
    if (src < 0 || src >= icetCommSize() || tag < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "icetCommProbe: source %d, tag"
                       " %d: name one rank and one tag (no wildcards).",
                       src, tag);
        return;
    }
    if (probe == NULL) {
        icetRaiseError(ICET_INVALID_OPERATION, "icetCommProbe: this"
                       " communicator cannot probe.");
        return;
    }
    bytes = probe(self, src, tag);
    if (bytes < 0) return;
    if (bytes % width != 0) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "icetCommProbe: %d bytes are"
                       " not a whole number of elements.", (int)bytes);
        return;
    }
    status->count = (int)(bytes/width);
}

void *icetCommRecvAlloc(IceTEnum buf_pname, IceTEnum datatype, int src,
                        int tag)
{
    IceTSizeType num_bytes = 0;
    void *buffer;
    IceTSizeType width = element_bytes(datatype);
    if (width == 0) return NULL;
    buffer = icetCommRecvSized(buf_pname, src, tag, INT_MAX, &num_bytes);
    if (buffer != NULL && num_bytes % width != 0) {
        icetRaiseError(ICET_INVALID_VALUE, "icetCommRecvAlloc: %d bytes are"
                       " not a whole number of elements.", (int)num_bytes);
        return NULL;
    }
    return buffer;
}

void *icetCommSendrecvAlloc(const void *sendbuf, IceTSizeType sendcount,
                            IceTEnum sendtype, int dest, int sendtag,
                            IceTEnum recvbuf_pname, IceTEnum recvtype,
                            int src, int recvtag)
{
    IceTSizeType send_width = element_bytes(sendtype);
    IceTSizeType recv_width = element_bytes(recvtype);
    IceTSizeType num_bytes = 0;
    void *buffer;
    if (send_width == 0 || recv_width == 0) return NULL;
    if (sendcount < 0 || sendcount > INT_MAX/send_width) {
        icetRaiseError(ICET_INVALID_VALUE, "icetCommSendrecvAlloc: bad"
                       " count %d.", (int)sendcount);
        return NULL;
    }
    buffer = icetCommSendrecvSized(sendbuf, sendcount*send_width, dest,
                                   sendtag, recvbuf_pname, src, recvtag,
                                   INT_MAX, &num_bytes);
    if (buffer != NULL && num_bytes % recv_width != 0) {
        icetRaiseError(ICET_INVALID_VALUE, "icetCommSendrecvAlloc: %d bytes"
                       " are not a whole number of elements.",
                       (int)num_bytes);
        return NULL;
    }
    return buffer;
}
