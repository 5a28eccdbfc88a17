/* fragment_comm.h - an IceT communicator that forwards every call to an
 * inner one and counts, per message tag, the fragments of the sparse
 * layered images this rank sends (layered_timing's fragments per round).
 *
 * A sparse layered image (magic 0x004D6001, src/include/IceTDevImage.h)
 * is a 28-byte header, then runs of u32 inactive, u32 active, u32
 * active_fragments, each followed by its pixels' records; the count is the
 * sum of the runs' active_fragments.  Images travel as sized messages
 * (IceTDevCommunication.h): one ICET_BYTE message, or a size and then
 * chunks of at most ICET_COMM_SIZED_CHUNK bytes, all with one tag; so an
 * image is read as a stream per (communicator, destination, tag) that
 * starts with a byte message holding the magic number and ends after the
 * header's byte count.  Messages that start no image (classic images,
 * sizes, headers of other kinds) count nothing.  Like count_comm.h, the
 * wrapper registers a probe and a received-count function that call the
 * inner communicator's, and duplicates and subsets count into the same
 * table.
 */
#ifndef BENCH_FRAGMENT_COMM_H
#define BENCH_FRAGMENT_COMM_H

#include <IceT.h>

#define FC_MAX_TAGS 64
#define FC_MAX_STREAMS 64

typedef struct fc_stream {
    IceTCommunicator comm;
    int dest, tag, open;
    long long left;             /* bytes of the image still to come */
    long long skip;             /* bytes before the next run header */
    unsigned char head[12];     /* a run header split between messages */
    int have;
    int frag_bytes;
} fc_stream;

typedef struct fc_counts {
    int num;                    /* used entries */
    int tag[FC_MAX_TAGS];
    long long fragments[FC_MAX_TAGS];
    long long images[FC_MAX_TAGS];
    fc_stream stream[FC_MAX_STREAMS];
} fc_counts;

/* A wrapper around inner (destroying it destroys inner) counting into
 * *counts (kept by the caller); NULL on failure. */
IceTCommunicator fc_wrap(IceTCommunicator inner, fc_counts *counts);
/* Forgets the counts and any image still open. */
void fc_reset(fc_counts *counts);

#endif
