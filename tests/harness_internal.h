/* harness_internal.h - the hooks between the driver and harness.c.
 * Tests do not use these. */

#ifndef ICET_TEST_HARNESS_INTERNAL_H
#define ICET_TEST_HARNESS_INTERNAL_H

#include <IceT.h>

/* After MPI_Init: caches rank/size and the communicator of th_comm().
 * `quiet` suppresses the "ok:" lines of passing configurations. */
void th__init(IceTCommunicator comm, int quiet);
/* Resets the per-test counters. */
void th__begin_test(void);
/* Collective.  Closes a configuration left open, reports failures outside
 * configurations, a nonzero `returned` and a `leaked_context`, and gives the
 * configurations passed/failed by the test. */
void th__end_test(const char *name, int returned, int leaked_context,
                  int *passed, int *failed);

#endif
