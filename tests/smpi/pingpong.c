/* pingpong.c - intra-node MPI bandwidth and latency between two ranks,
 * the figure the simulated platform's shared-memory link is set to
 * (tests/smpi/platform/*.xml, doc/scale.md "Platform").
 *
 *   mpicc -O2 -o pingpong tests/smpi/pingpong.c
 *   mpiexec -n 2 ./pingpong [max_bytes] [reps]
 *
 * For message sizes 8 B .. max_bytes (x4 steps) rank 0 sends to rank 1 and
 * back, reps times after 3 untimed round trips; one line per size: bytes,
 * one-way time (half the median round trip, us), bandwidth (bytes / one-way
 * time, GB/s).  Also a plain memcpy of max_bytes in one process for
 * comparison.  Output is whitespace-separated with '#' comment lines.
 */
#define _POSIX_C_SOURCE 200809L

#include <mpi.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    long max_bytes = argc > 1 ? atol(argv[1]) : 16L << 20;
    int reps = argc > 2 ? atoi(argv[2]) : 30, rank, size, r;
    char *buf;
    double *rt;
    long n;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size != 2 || max_bytes < 8 || reps < 1) {
        if (rank == 0) fprintf(stderr, "pingpong: run on 2 ranks\n");
        MPI_Finalize();
        return 1;
    }
    buf = malloc((size_t)max_bytes);
    rt = malloc(sizeof(double) * (size_t)reps);
    memset(buf, 1, (size_t)max_bytes);
    if (rank == 0) printf("# bytes one_way_us GBps\n");
    for (n = 8; n <= max_bytes; n *= 4) {
        for (r = -3; r < reps; r++) {
            double t0;
            MPI_Barrier(MPI_COMM_WORLD);
            t0 = now();
            if (rank == 0) {
                MPI_Send(buf, (int)n, MPI_BYTE, 1, 0, MPI_COMM_WORLD);
                MPI_Recv(buf, (int)n, MPI_BYTE, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            } else {
                MPI_Recv(buf, (int)n, MPI_BYTE, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                MPI_Send(buf, (int)n, MPI_BYTE, 0, 0, MPI_COMM_WORLD);
            }
            if (r >= 0) rt[r] = now() - t0;
        }
        if (rank == 0) {
            double one_way;
            qsort(rt, (size_t)reps, sizeof(double), cmp_double);
            one_way = rt[reps / 2] / 2.0;
            printf("%ld %.2f %.3f\n", n, one_way * 1e6, (double)n / one_way * 1e-9);
        }
    }
    if (rank == 0) {
        char *dst = malloc((size_t)max_bytes);
        double best = 1e30, t0;
        memset(dst, 0, (size_t)max_bytes);
        for (r = 0; r < reps; r++) {
            t0 = now();
            memcpy(dst, buf, (size_t)max_bytes);
            t0 = now() - t0;
            if (t0 < best) best = t0;
        }
        printf("# memcpy %ld bytes: best %.1f us, %.3f GB/s (check %d)\n", max_bytes,
               best * 1e6, (double)max_bytes / best * 1e-9, dst[max_bytes - 1]);
        free(dst);
    }
    free(rt);
    free(buf);
    MPI_Finalize();
    return 0;
}
