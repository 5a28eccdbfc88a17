/* main.c - an IceT application in miniature: a context over
 * MPI_COMM_WORLD must report the same size and rank as MPI. */

#include <IceT.h>
#include <IceTMPI.h>

#include <stdio.h>

int main(int argc, char **argv)
{
    int mpi_rank, mpi_size, ok;
    IceTCommunicator world;
    IceTContext context;
    IceTInt icet_size = -1, icet_rank = -1;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);

    world = icetCreateMPICommunicator(MPI_COMM_WORLD);
    context = icetCreateContext(world);
    icetDestroyMPICommunicator(world);   /* the context keeps a duplicate */

    icetGetIntegerv(ICET_NUM_PROCESSES, &icet_size);
    icetGetIntegerv(ICET_RANK, &icet_rank);
    ok = context != NULL && icet_size == mpi_size && icet_rank == mpi_rank
         && icetGetError() == ICET_NO_ERROR;
#ifdef ICET_LAYERED_VERSION
    /* How an application tests for the layered extension. */
    printf("consumer: rank %d: ICET_NUM_PROCESSES %d, ICET_RANK %d"
           " (IceT %s, layered %d.%d): %s\n",
           mpi_rank, (int)icet_size, (int)icet_rank, ICET_VERSION,
           ICET_LAYERED_VERSION_MAJOR, ICET_LAYERED_VERSION_MINOR,
           ok ? "ok" : "WRONG");
#else
    printf("consumer: rank %d: ICET_NUM_PROCESSES %d, ICET_RANK %d (IceT %s): %s\n",
           mpi_rank, (int)icet_size, (int)icet_rank, ICET_VERSION,
           ok ? "ok" : "WRONG");
#endif
    icetDestroyContext(context);

    MPI_Finalize();
    return ok ? 0 : 1;
}
