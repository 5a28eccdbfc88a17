/* corrupt_comm.h - a communicator that lies: it wraps another one and, on
 * one rank, damages the sparse images that rank sends (or the layer count
 * it declares), so that tests can play a hostile or broken peer against
 * every strategy.  See corrupt_comm.c. */

#ifndef TH_CORRUPT_COMM_H
#define TH_CORRUPT_COMM_H

#include <IceT.h>

typedef enum {
    TH_CORRUPT_NONE = 0,
    TH_CORRUPT_USED_MORE,     /* header's used bytes claim 64 bytes more */
    TH_CORRUPT_USED_HEADER,   /* header's used bytes leave out every run */
    TH_CORRUPT_SHORT,         /* only half the pixel data is sent */
    TH_CORRUPT_ZERO_RUN,      /* the first run becomes 0 inactive, 0 active */
    TH_CORRUPT_HUGE_RUN,      /* the first run claims 2^30 inactive pixels */
    TH_CORRUPT_PIXEL_COUNT,   /* layered: first active pixel says 250 frags */
    TH_CORRUPT_LIE_LAYERS,    /* layered: the layer count others see is 1 */
    TH_CORRUPT_NUM_MODES
} th_corruption;

/* The name of a mode, for test configurations. */
const char *th_corruption_name(th_corruption mode);

/* Wraps inner (taking ownership: the wrapper's Destroy destroys it).
 * Every copy (Duplicate, Subset) shares one setting: the mode and the
 * victim, the rank (of the communicator the wrapper was made on) whose
 * sends are damaged. */
IceTCommunicator th_corrupt_comm(IceTCommunicator inner);

/* Damage from now on (TH_CORRUPT_NONE: none) and zero the count below. */
void th_corrupt_set(th_corruption mode, int victim);

/* Messages (or declared counts) this process damaged since th_corrupt_set. */
int th_corrupt_count(void);

#endif /* TH_CORRUPT_COMM_H */
