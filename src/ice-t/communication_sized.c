/* communication_sized.c - messages whose size the receiver learns on arrival.
 *
 * The protocol (probe, or size first with a chunked payload) is described
 * in IceTDevCommunication.h.  The probe table is process-wide because
 * communicators are created before, and destroyed after, contexts.
 */

#include <IceTDevCommunication.h>

#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <stdio.h>
#include <stdlib.h>


typedef struct {
    IceTCommunicator comm;
    IceTCommProbeFunction probe;
    IceTCommReceivedFunction received;
} ProbeEntry;

static ProbeEntry *probe_table = NULL;
static int probe_count = 0;
static int probe_capacity = 0;

static int find_probe_entry(IceTCommunicator comm)
{
    int i;
    for (i = 0; i < probe_count; i++) {
        if (probe_table[i].comm == comm) return i;
    }
    return -1;
}

/* comm's entry, made (with nothing registered) if it has none; -1 if no
 * memory. */
static int probe_entry(IceTCommunicator comm)
{
    int index = find_probe_entry(comm);
    if (index < 0) {
        if (probe_count == probe_capacity) {
            int capacity = probe_capacity > 0 ? 2 * probe_capacity : 8;
            ProbeEntry *grown =
                realloc(probe_table, (size_t)capacity * sizeof(ProbeEntry));
            if (grown == NULL) {
                /* Often no context exists yet, so icetRaiseError could not
                 * report it. */
                fprintf(stderr, "IceT: no memory to register a probe\n");
                return -1;
            }
            probe_table = grown;
            probe_capacity = capacity;
        }
        index = probe_count++;
        probe_table[index].comm = comm;
        probe_table[index].probe = NULL;
        probe_table[index].received = NULL;
    }
    return index;
}

void icetCommRegisterProbe(IceTCommunicator comm, IceTCommProbeFunction probe)
{
    int index;
    if (comm == ICET_COMM_NULL) return;
    if (probe == NULL) {
        icetCommUnregisterProbe(comm);
        return;
    }
    index = probe_entry(comm);
    if (index >= 0) probe_table[index].probe = probe;
}

void icetCommRegisterReceived(IceTCommunicator comm,
                              IceTCommReceivedFunction received)
{
    int index;
    if (comm == ICET_COMM_NULL) return;
    index = received != NULL ? probe_entry(comm) : find_probe_entry(comm);
    if (index >= 0) probe_table[index].received = received;
}

void icetCommUnregisterProbe(IceTCommunicator comm)
{
    int index = find_probe_entry(comm);
    if (index < 0) return;
    probe_table[index] = probe_table[--probe_count];
    if (probe_count == 0) {
        free(probe_table);
        probe_table = NULL;
        probe_capacity = 0;
    }
}

IceTCommProbeFunction icetCommFindProbe(IceTCommunicator comm)
{
    int index = find_probe_entry(comm);
    return index < 0 ? NULL : probe_table[index].probe;
}

IceTCommReceivedFunction icetCommFindReceived(IceTCommunicator comm)
{
    int index = find_probe_entry(comm);
    return index < 0 ? NULL : probe_table[index].received;
}


static IceTSizeType chunk_length(IceTSizeType total, IceTSizeType offset)
{
    IceTSizeType rest = total - offset;
    return rest < ICET_COMM_SIZED_CHUNK ? rest : ICET_COMM_SIZED_CHUNK;
}

/* Checks up front so that a bad call sends or receives nothing at all
 * rather than a header without its payload. */
static int check_peer(int rank, int tag, const char *what, const char *fn)
{
    int size = icetCommSize();
    if (rank < 0 || rank >= size) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %s %d outside 0..%d", fn,
                       what, rank, size - 1);
        return 0;
    }
    if (tag < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative tag %d", fn, tag);
        return 0;
    }
    return 1;
}

static int check_send_args(const void *buf, IceTSizeType num_bytes, int dest,
                           int tag, const char *fn)
{
    if (num_bytes < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative size %d", fn,
                       (int)num_bytes);
        return 0;
    }
    if (buf == NULL && num_bytes > 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: buffer is NULL", fn);
        return 0;
    }
    return check_peer(dest, tag, "dest", fn);
}

static int check_recv_args(int src, int tag, IceTSizeType max_bytes,
                           const char *fn)
{
    if (max_bytes < 0) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: negative max_bytes %d", fn,
                       (int)max_bytes);
        return 0;
    }
    return check_peer(src, tag, "src", fn);
}

static IceTCommunicator sized_comm(const char *fn)
{
    IceTCommunicator comm = icetGetCommunicator(); /* may be NULL */
    if (comm == ICET_COMM_NULL) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: the context has no communicator", fn);
    }
    return comm;
}

/* A blocking send, or a posted one whose request goes to requests[*n]. */
static void send_piece(const void *piece, IceTSizeType count, IceTEnum type,
                       int dest, int tag, IceTCommRequest *requests, int *n)
{
    if (requests != NULL) {
        requests[(*n)++] = icetCommIsend(piece, count, type, dest, tag);
    } else {
        icetCommSend(piece, count, type, dest, tag);
    }
}

/* Sends one sized message; with requests != NULL every piece is posted
 * non-blocking and its request stored there.  header must live until the
 * requests finish.  Returns the number of requests. */
static int send_sized(IceTCommunicator comm, const void *buf,
                      IceTSizeType num_bytes, int dest, int tag,
                      IceTInt *header, IceTCommRequest *requests)
{
    const IceTByte *bytes = buf;
    IceTSizeType offset, length;
    int n = 0;

    if (icetCommFindProbe(comm) != NULL) {
        if (num_bytes > 0 && num_bytes < ICET_COMM_SIZED_CHUNK) {
            send_piece(bytes, num_bytes, ICET_BYTE, dest, tag, requests, &n);
            return n;
        }
        /* Empty announcement: "size first follows". */
        send_piece(header, 0, ICET_BYTE, dest, tag, requests, &n);
    }
    *header = num_bytes;
    send_piece(header, 1, ICET_INT, dest, tag, requests, &n);
    for (offset = 0; offset < num_bytes; offset += length) {
        length = chunk_length(num_bytes, offset);
        send_piece(bytes + offset, length, ICET_BYTE, dest, tag, requests, &n);
    }
    return n;
}

void icetCommSendSized(const void *buf, IceTSizeType num_bytes, int dest,
                       int tag)
{
    IceTCommunicator comm = sized_comm(__func__);
    IceTInt header;
    if (comm == ICET_COMM_NULL) return;
    if (!check_send_args(buf, num_bytes, dest, tag, __func__)) return;
    send_sized(comm, buf, num_bytes, dest, tag, &header, NULL);
}

int icetCommIsendSizedCount(IceTSizeType num_bytes)
{
    IceTCommunicator comm = icetGetCommunicator(); /* may be NULL */
    IceTSizeType chunks;
    int pieces = 1;  /* the size header */
    if (num_bytes < 0) return 0;
    chunks = num_bytes/ICET_COMM_SIZED_CHUNK
           + (num_bytes % ICET_COMM_SIZED_CHUNK != 0 ? 1 : 0);
    if (comm != ICET_COMM_NULL && icetCommFindProbe(comm) != NULL) {
        if (num_bytes > 0 && num_bytes < ICET_COMM_SIZED_CHUNK) return 1;
        pieces = 2;  /* the announcement too */
    }
    return pieces + (int)chunks;
}

int icetCommIsendSized(const void *buf, IceTSizeType num_bytes, int dest,
                       int tag, IceTInt *header, IceTCommRequest *requests)
{
    IceTCommunicator comm = sized_comm(__func__);
    if (comm == ICET_COMM_NULL) return 0;
    if (header == NULL || requests == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: no room for the header or"
                       " the requests", __func__);
        return 0;
    }
    if (!check_send_args(buf, num_bytes, dest, tag, __func__)) return 0;
    return send_sized(comm, buf, num_bytes, dest, tag, header, requests);
}

static void refuse(IceTSizeType size, IceTSizeType max_bytes, int src,
                   const char *fn)
{
    icetRaiseError(ICET_INVALID_VALUE,
                   "%s: message of %d bytes from rank %d exceeds the limit "
                   "of %d and was discarded", fn, (int)size, src,
                   (int)max_bytes);
}

/* Receives a payload of size bytes into buf_pname, either as chunks or as
 * one message, or drains it piece by piece if size > max_bytes. */
static void *receive_payload(IceTEnum buf_pname, int src, int tag,
                             IceTSizeType size, int chunked,
                             IceTSizeType max_bytes, IceTSizeType *num_bytes,
                             const char *fn)
{
    IceTSizeType piece = chunked ? ICET_COMM_SIZED_CHUNK : size;
    IceTSizeType offset, length;
    IceTByte *buf = NULL;

    if (size <= max_bytes) {
        buf = icetGetStateBuffer(buf_pname, size > 0 ? size : 1);
    }
    if (buf == NULL) {
        /* Refused (or no memory): drain so the next message is intact. */
        IceTByte *scratch;
        if (piece > ICET_COMM_SIZED_CHUNK) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "%s: unannounced message of %d bytes from rank %d "
                           "exceeds the limit of %d and one chunk; left "
                           "unreceived", fn, (int)size, src, (int)max_bytes);
            return NULL;
        }
        scratch = icetGetStateBuffer(buf_pname, size < piece ? size + 1
                                                             : piece);
        if (scratch == NULL) return NULL;
        for (offset = 0; offset < size; offset += length) {
            length = size - offset < piece ? size - offset : piece;
            icetCommRecv(scratch, length, ICET_BYTE, src, tag);
        }
        if (size > max_bytes) refuse(size, max_bytes, src, fn);
        return NULL;
    }
    if (size > piece) {
        /* Every chunk's receive posted at once (they match in order), so
         * the transfers overlap instead of waiting on each other. */
        IceTCommRequest requests[ICET_COMM_SIZED_MAX_REQUESTS];
        int n = 0;
        for (offset = 0; offset < size; offset += length) {
            length = size - offset < piece ? size - offset : piece;
            requests[n++] = icetCommIrecv(buf + offset, length, ICET_BYTE,
                                          src, tag);
        }
        icetCommWaitall(n, requests);
    } else if (size > 0) {
        icetCommRecv(buf, size, ICET_BYTE, src, tag);
    }
    *num_bytes = size;
    return buf;
}

/* The receiving half of both protocols; arguments are already checked. */
static void *recv_sized(IceTCommunicator comm, IceTEnum buf_pname, int src,
                        int tag, IceTSizeType max_bytes,
                        IceTSizeType *num_bytes, const char *fn)
{
    IceTCommProbeFunction probe = icetCommFindProbe(comm);
    IceTInt size = -1;

    if (probe != NULL) {
        size = probe(comm, src, tag);
        if (size < 0) return NULL;
        if (size > 0) {
            return receive_payload(buf_pname, src, tag, size, 0, max_bytes,
                                   num_bytes, fn);
        }
        icetCommRecv(NULL, 0, ICET_BYTE, src, tag); /* the announcement */
        size = -1;
    }
    icetCommRecv(&size, 1, ICET_INT, src, tag);
    if (size < 0) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: invalid size header %d from rank %d (do both "
                       "ends use icetCommSendSized?)", fn, (int)size, src);
        return NULL;
    }
    return receive_payload(buf_pname, src, tag, size, 1, max_bytes,
                           num_bytes, fn);
}

void *icetCommRecvSized(IceTEnum buf_pname, int src, int tag,
                        IceTSizeType max_bytes, IceTSizeType *num_bytes)
{
    IceTCommunicator comm = sized_comm(__func__);
    IceTSizeType ignored;
    if (num_bytes == NULL) num_bytes = &ignored;
    *num_bytes = 0;
    if (comm == ICET_COMM_NULL) return NULL;
    if (!check_recv_args(src, tag, max_bytes, __func__)) return NULL;
    return recv_sized(comm, buf_pname, src, tag, max_bytes, num_bytes,
                      __func__);
}

void *icetCommSendrecvSized(const void *sendbuf, IceTSizeType send_bytes,
                            int dest, int sendtag, IceTEnum recvbuf_pname,
                            int src, int recvtag, IceTSizeType max_bytes,
                            IceTSizeType *recv_bytes)
{
    IceTCommunicator comm = sized_comm(__func__);
    IceTCommRequest requests[ICET_COMM_SIZED_MAX_REQUESTS];
    IceTInt header;
    IceTSizeType ignored;
    int num_requests;
    void *result;

    if (recv_bytes == NULL) recv_bytes = &ignored;
    *recv_bytes = 0;
    if (comm == ICET_COMM_NULL) return NULL;
    if (!check_send_args(sendbuf, send_bytes, dest, sendtag, __func__)
        || !check_recv_args(src, recvtag, max_bytes, __func__)) {
        return NULL;
    }
    /* Every piece is posted before the blocking receive, so two ranks that
     * exchange cannot wait on each other. */
    num_requests = send_sized(comm, sendbuf, send_bytes, dest, sendtag,
                              &header, requests);
    result = recv_sized(comm, recvbuf_pname, src, recvtag, max_bytes,
                        recv_bytes, __func__);
    icetCommWaitall(num_requests, requests);
    return result;
}

IceTSizeType icetCommWaitReceived(IceTCommRequest *request,
                                  IceTSizeType posted_bytes)
{
    IceTCommunicator comm;
    IceTCommReceivedFunction received;
    if (request == NULL || *request == ICET_COMM_REQUEST_NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: no request to wait for",
                       __func__);
        return -1;
    }
    comm = sized_comm(__func__);
    if (comm == ICET_COMM_NULL) return -1;
    received = icetCommFindReceived(comm);
    if (received == NULL) {
        icetCommWait(request);
        return posted_bytes;
    }
    return received(comm, request);
}
