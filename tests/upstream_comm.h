/* upstream_comm.h - a hand-written MPI communicator of upstream's layout
 * that registers no probe (see upstream_comm.c). */

#ifndef TH_UPSTREAM_COMM_H
#define TH_UPSTREAM_COMM_H

#include <IceT.h>
#include <mpi.h>

/* Wraps comm (taking ownership: Destroy frees it); Duplicate and Subset
 * make new MPI communicators. */
IceTCommunicator th_upstream_comm(MPI_Comm comm);

#endif /* TH_UPSTREAM_COMM_H */
