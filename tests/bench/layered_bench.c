/* layered_bench.c - time of icetCompositeLayeredImage against the classic
 * icetCompositeImage baseline (BLEND, RGBA_FLOAT, ordered compositing, no
 * depth), SEQUENTIAL strategy, a chosen single-image strategy.
 *
 *   mpiexec -n 2 layered_bench [-w 1920] [-h 1080] [-layers 1] [-frames 10]
 *                              [-si radixk|bswap|tree|radixkr|folding|auto]
 *                              (or any name of apps/strategy_names.h)
 *
 * Every pixel of every rank is active (the dearest case for both): the
 * classic image has one fragment of alpha 1/2 per pixel, the layered one
 * `layers` fragments whose depths interleave with the other ranks'.  The
 * time of a frame is the largest ICET_TOTAL_DRAW_TIME over the ranks;
 * the median over the frames is printed (LAYERED_BENCH_PHASES=1 adds the
 * median of each phase's slowest rank).
 */

#include "strategy_names.h"

#include <IceT.h>
#include <IceTMPI.h>

#include <mpi.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static const IceTEnum phases[] = {
    ICET_COMPRESS_TIME, ICET_INTERLACE_TIME, ICET_BLEND_TIME,
    ICET_LAYER_MERGE_TIME, ICET_COLLECT_TIME, ICET_TOTAL_DRAW_TIME
};
static const char *const phase_names[] = {
    "compress", "interlace", "blend", "merge", "collect", "total"
};
#define NUM_PHASES ((int)(sizeof(phases)/sizeof(phases[0])))

static double median_of(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), cmp_double);
    return v[n/2];
}

/* Median over frames of the slowest rank's draw time, in seconds.  With
 * LAYERED_BENCH_PHASES set, rank 0 also prints the median over frames of
 * each phase's slowest rank. */
static double time_frames(int frames, int layered, int layers,
                          const float *color, const float *depth)
{
    static const float background[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    double *times = malloc(sizeof(double)*(size_t)frames*(NUM_PHASES + 1));
    double *phase_times = times + frames;
    double median;
    int f, k, rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    for (f = -1; f < frames; f++) {       /* frame -1 warms up */
        double mine[NUM_PHASES], slowest[NUM_PHASES];
        if (layered) {
            icetCompositeLayeredImage(color, depth, layers, NULL, NULL, NULL,
                                      background);
        } else {
            icetCompositeImage(color, NULL, NULL, NULL, NULL, background);
        }
        for (k = 0; k < NUM_PHASES; k++) {
            IceTDouble t = 0.0;
            icetGetDoublev(phases[k], &t);
            mine[k] = t;
        }
        MPI_Allreduce(mine, slowest, NUM_PHASES, MPI_DOUBLE, MPI_MAX,
                      MPI_COMM_WORLD);
        if (f < 0) continue;
        times[f] = slowest[NUM_PHASES - 1];
        for (k = 0; k < NUM_PHASES; k++) {
            phase_times[k*frames + f] = slowest[k];
        }
    }
    if (getenv("LAYERED_BENCH_PHASES") != NULL && rank == 0) {
        printf("  %s:", layered ? "layered" : "classic");
        for (k = 0; k < NUM_PHASES; k++) {
            printf(" %s %.2f", phase_names[k],
                   1000.0*median_of(phase_times + k*frames, frames));
        }
        printf(" ms\n");
    }
    median = median_of(times, frames);
    free(times);
    return median;
}

/* The names of strategy_names.h, "folding" and "auto"; radix-k else. */
static IceTEnum parse_si(const char *name)
{
    IceTEnum si = ICET_SINGLE_IMAGE_STRATEGY_RADIXK;
    if (strcmp(name, "folding") == 0) {
        return ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING;
    }
    if (strcmp(name, "auto") == 0) return ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC;
    named_enum_lookup(icet_single_image_names(), name, &si);
    return si;
}

int main(int argc, char **argv)
{
    int width = 1920, height = 1080, layers = 1, frames = 10, rank, size, i;
    const char *si = "radixk";
    IceTCommunicator comm;
    IceTContext context;
    float *classic, *color, *depth;
    size_t n;
    double t_classic, t_layered;

    MPI_Init(&argc, &argv);
    for (i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "-w") == 0) width = atoi(argv[i + 1]);
        else if (strcmp(argv[i], "-h") == 0) height = atoi(argv[i + 1]);
        else if (strcmp(argv[i], "-layers") == 0) layers = atoi(argv[i + 1]);
        else if (strcmp(argv[i], "-frames") == 0) frames = atoi(argv[i + 1]);
        else if (strcmp(argv[i], "-si") == 0) si = argv[i + 1];
    }
    if (frames < 1) frames = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    comm = icetCreateMPICommunicator(MPI_COMM_WORLD); /* duplicated */
    context = icetCreateContext(comm);
    icetDestroyMPICommunicator(comm);

    n = (size_t)width*(size_t)height;
    classic = malloc(4*sizeof(float)*n);
    color = malloc(4*sizeof(float)*n*(size_t)layers);
    depth = malloc(sizeof(float)*n*(size_t)layers);
    if (classic == NULL || color == NULL || depth == NULL) {
        fprintf(stderr, "out of memory\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    for (i = 0; i < (int)n; i++) {
        int l, c;
        for (c = 0; c < 3; c++) classic[4*i + c] = 0.5f*(float)((rank + c) % 2);
        classic[4*i + 3] = 0.5f;
        for (l = 0; l < layers; l++) {
            size_t e = (size_t)i*(size_t)layers + (size_t)l;
            for (c = 0; c < 4; c++) color[4*e + c] = classic[4*i + c];
            /* Ranks interleave in depth: l-th fragment of every rank. */
            depth[e] = (float)(l*size + rank + 1)/(float)(layers*size + 2);
        }
    }

    icetResetTiles();
    icetAddTile(0, 0, width, height, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetSingleImageStrategy(parse_si(si));
    icetCompositeMode(ICET_COMPOSITE_MODE_BLEND); /* both paths */
    icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_FLOAT); /* the baseline's */
    icetEnable(ICET_ORDERED_COMPOSITE);
    {
        IceTInt *order = malloc(sizeof(IceTInt)*(size_t)size);
        for (i = 0; i < size; i++) order[i] = i;
        icetCompositeOrder(order);
        free(order);
    }

    icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE); /* classic: colour only */
    t_classic = time_frames(frames, 0, 0, classic, NULL);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT); /* fragments carry depth */
    t_layered = time_frames(frames, 1, layers, color, depth);

    if (rank == 0) {
        printf("%d ranks, %dx%d, %s, %d frames (median of slowest rank)\n",
               size, width, height, icetGetSingleImageStrategyName(), frames);
        printf("classic blend RGBA_FLOAT: %8.2f ms\n", 1000.0*t_classic);
        printf("layered, %d layer(s):     %8.2f ms  (%.2fx classic)\n",
               layers, 1000.0*t_layered, t_layered/t_classic);
    }
    free(classic);
    free(color);
    free(depth);
    icetDestroyContext(context);
    MPI_Finalize();
    return 0;
}
