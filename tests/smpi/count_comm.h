/* count_comm.h - an IceT communicator that forwards every call to an
 * inner one (the MPI layer's) and counts what this rank sends, per message
 * tag: IceT's strategies give every round of radix-k its own tag
 * (doc/scale.md, "Per round"), so the counts split a frame's traffic by
 * round without touching the library.
 *
 * The wrapper registers a probe and a received-count function for itself
 * that call the inner communicator's, so layered (sized) messages travel
 * exactly as they would over the inner communicator.  Duplicates and
 * subsets are wrapped too and count into the same table; the context
 * works on a duplicate.  Collective calls (gather, allgather, alltoall)
 * count under CC_TAG_COLLECTIVE.
 */
#ifndef SMPI_COUNT_COMM_H
#define SMPI_COUNT_COMM_H

#include <IceT.h>

#define CC_MAX_TAGS 64
#define CC_TAG_COLLECTIVE (-1)

typedef struct cc_counts {
    int num;                    /* used entries */
    int tag[CC_MAX_TAGS];
    long long messages[CC_MAX_TAGS];
    long long bytes[CC_MAX_TAGS];
} cc_counts;

/* A wrapper around inner (which it takes over: destroying the wrapper
 * destroys inner) counting into *counts (kept by the caller). */
IceTCommunicator cc_wrap(IceTCommunicator inner, cc_counts *counts);
void cc_reset(cc_counts *counts);

#endif
