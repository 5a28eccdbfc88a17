/* IceTMPI.h - an IceT communicator over an MPI communicator.
 *
 * Copyright (c) 2026 the layered IceT authors.  BSD 3-Clause License.
 */

#ifndef ICET_MPI_H
#define ICET_MPI_H

#include <IceT.h>
#include <mpi.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Wraps a duplicate of `mpi_comm`; ICET_COMM_NULL for MPI_COMM_NULL. */
ICET_MPI_EXPORT IceTCommunicator icetCreateMPICommunicator(MPI_Comm mpi_comm);
ICET_MPI_EXPORT void icetDestroyMPICommunicator(IceTCommunicator comm);

#ifdef __cplusplus
}
#endif

#endif /* ICET_MPI_H */
