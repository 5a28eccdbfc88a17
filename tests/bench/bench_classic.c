/* bench_classic.c - times classic one-tile compositing through
 * icetCompositeImage.
 *
 * Every rank draws a few overlapping elliptical blobs with spherical depth
 * (scene-like coverage, not noise) whose union covers the requested
 * fraction of the image, then the frame is composited `frames` times after
 * `warmup` untimed frames.  Per frame each timing variable is reduced to
 * its maximum over ranks (the slowest rank decides the frame); the table
 * gives the mean and standard deviation over frames of the slowest
 * ICET_TOTAL_DRAW_TIME and the means of the slowest compress, interlace,
 * blend and collect times and of the largest ICET_BYTES_SENT.
 *
 *   mpiexec -n 4 bench_classic [-s WxH] [-f float|ubyte] [-m zbuffer|blend]
 *       [-t STRATEGY] [-i SINGLE] [-n FRAMES] [-w WARMUP] [-d DENSITY]
 *       [-r SEED] [-q]
 *
 * Output: lines starting with '#' describe the run; then a header line and
 * one data row of whitespace-separated fields (times in milliseconds).
 * -q prints the data row only, so a script can collect rows of many runs.
 */

#define _POSIX_C_SOURCE 200809L

#include "strategy_names.h"

#include <IceT.h>
#include <IceTMPI.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define NUM_BLOBS 4
#define MAX_SIDE 8192

typedef struct options {
    int width, height, float_colour, blend, frames, warmup, quiet;
    const char *strategy, *single_image;
    double density;
    unsigned seed;
} options;

typedef struct blob { double cx, cy, ax, ay, z, rgb[3]; } blob;

/* The timed variables, in table order; ICET_BYTES_SENT comes last. */
enum { T_TOTAL, T_COMPRESS, T_INTERLACE, T_BLEND, T_COLLECT, T_BYTES, T_COUNT };

static void usage(const char *program)
{
    fprintf(stderr,
        "usage: %s [-s WxH] [-f float|ubyte] [-m zbuffer|blend] [-t STRATEGY]\n"
        "          [-i SINGLE_IMAGE_STRATEGY] [-n FRAMES] [-w WARMUP]\n"
        "          [-d DENSITY] [-r SEED] [-q]\n"
        "  defaults: -s 1920x1080 -f float -m zbuffer -t sequential -i radixk\n"
        "            -n 10 -w 2 -d 0.5 -r 1\n", program);
}

static int parse_options(int argc, char **argv, options *opt)
{
    int i;
    opt->width = 1920;
    opt->height = 1080;
    opt->float_colour = 1;
    opt->blend = 0;
    opt->frames = 10;
    opt->warmup = 2;
    opt->quiet = 0;
    opt->strategy = "sequential";
    opt->single_image = "radixk";
    opt->density = 0.5;
    opt->seed = 1;
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i], *value;
        if (strcmp(arg, "-q") == 0) {
            opt->quiet = 1;
            continue;
        }
        if (i + 1 >= argc || arg[0] != '-' || arg[1] == '\0' || arg[2] != '\0') {
            return -1;
        }
        value = argv[++i];
        switch (arg[1]) {
        case 's':
            if (sscanf(value, "%dx%d", &opt->width, &opt->height) != 2
                || opt->width < 1 || opt->width > MAX_SIDE
                || opt->height < 1 || opt->height > MAX_SIDE) return -1;
            break;
        case 'f':
            if (strcmp(value, "float") == 0) opt->float_colour = 1;
            else if (strcmp(value, "ubyte") == 0) opt->float_colour = 0;
            else return -1;
            break;
        case 'm':
            if (strcmp(value, "zbuffer") == 0) opt->blend = 0;
            else if (strcmp(value, "blend") == 0) opt->blend = 1;
            else return -1;
            break;
        case 't':
            if (named_enum_lookup(icet_strategy_names(), value, NULL)) return -1;
            opt->strategy = value;
            break;
        case 'i':
            if (named_enum_lookup(icet_single_image_names(), value, NULL)) return -1;
            opt->single_image = value;
            break;
        case 'n':
            opt->frames = atoi(value);
            if (opt->frames < 1) return -1;
            break;
        case 'w':
            opt->warmup = atoi(value);
            if (opt->warmup < 0) return -1;
            break;
        case 'd':
            opt->density = atof(value);
            if (!(opt->density >= 0.0 && opt->density <= 1.0)) return -1;
            break;
        case 'r':
            opt->seed = (unsigned)strtoul(value, NULL, 10);
            break;
        default:
            return -1;
        }
    }
    return 0;
}

/* ---- the images ---------------------------------------------------------- */

static double next_uniform(unsigned long long *state)
{
    *state = *state*6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11)/9007199254740992.0;
}

/* Blob shapes of one rank in units of the image, before scaling. */
static void make_blobs(unsigned seed, int rank, blob *blobs)
{
    unsigned long long state = 0xD1B54A32D192ED03ULL*(seed + 1ULL)
                             + 0x8CB92BA72F3D8DD7ULL*(unsigned)(rank + 1);
    const double hue = 0.618034*rank;
    int b, c;
    for (b = 0; b < 4; ++b) next_uniform(&state);
    for (b = 0; b < NUM_BLOBS; ++b) {
        blobs[b].cx = 0.15 + 0.7*next_uniform(&state);
        blobs[b].cy = 0.15 + 0.7*next_uniform(&state);
        blobs[b].ax = 0.6 + 0.6*next_uniform(&state);
        blobs[b].ay = 0.6 + 0.6*next_uniform(&state);
        blobs[b].z = 0.25 + 0.6*next_uniform(&state);
        for (c = 0; c < 3; ++c) {
            blobs[b].rgb[c] = 0.55 + 0.45*sin(6.2831853*(hue + c/3.0) + b);
        }
    }
}

/* Fraction of a coarse grid covered by the blobs scaled by `scale`. */
static double coverage(const blob *blobs, double scale, double aspect)
{
    const int n = 256;
    long inside = 0;
    int i, j, b;
    for (j = 0; j < n; ++j) {
        for (i = 0; i < n; ++i) {
            const double x = (i + 0.5)/n, y = (j + 0.5)/n;
            for (b = 0; b < NUM_BLOBS; ++b) {
                const double dx = (x - blobs[b].cx)*aspect/(scale*blobs[b].ax);
                const double dy = (y - blobs[b].cy)/(scale*blobs[b].ay);
                if (dx*dx + dy*dy < 1.0) { ++inside; break; }
            }
        }
    }
    return (double)inside/((double)n*n);
}

/* Draws this rank's blobs scaled to cover `density` of the image: nearest
 * blob wins, depth rises like a sphere towards the centre, alpha (blend)
 * falls off towards the rim.  Returns the active fraction. */
static double draw_blobs(const options *opt, int rank, void *colour, float *depth)
{
    const double aspect = (double)opt->width/opt->height;
    blob blobs[NUM_BLOBS];
    double lo = 0.0, hi = 2.0, scale;
    long active = 0;
    int x, y, b, c, step;

    make_blobs(opt->seed, rank, blobs);
    for (step = 0; step < 30; ++step) {
        const double mid = 0.5*(lo + hi);
        if (coverage(blobs, mid, aspect) < opt->density) lo = mid; else hi = mid;
    }
    scale = opt->density <= 0.0 ? 0.0 : hi;
    for (y = 0; y < opt->height; ++y) {
        for (x = 0; x < opt->width; ++x) {
            const size_t p = (size_t)y*(size_t)opt->width + (size_t)x;
            const double u = (x + 0.5)/opt->width, v = (y + 0.5)/opt->height;
            double best = 1.0, rgba[4] = { 0.0, 0.0, 0.0, 0.0 };
            for (b = 0; b < NUM_BLOBS && scale > 0.0; ++b) {
                const double dx = (u - blobs[b].cx)*aspect/(scale*blobs[b].ax);
                const double dy = (v - blobs[b].cy)/(scale*blobs[b].ay);
                const double q = dx*dx + dy*dy;
                double bulge, z;
                if (q >= 1.0) continue;
                bulge = sqrt(1.0 - q);
                z = blobs[b].z - 0.2*bulge;
                if (z >= best) continue;
                best = z;
                rgba[3] = opt->blend ? 0.35 + 0.5*bulge : 1.0;
                for (c = 0; c < 3; ++c) {
                    rgba[c] = rgba[3]*blobs[b].rgb[c]*(0.35 + 0.65*bulge);
                }
            }
            if (best < 1.0) ++active;
            for (c = 0; c < 4; ++c) {
                if (opt->float_colour) {
                    ((float *)colour)[4*p + c] = (float)rgba[c];
                } else {
                    ((unsigned char *)colour)[4*p + c] =
                        (unsigned char)lround(255.0*rgba[c]);
                }
            }
            if (depth != NULL) depth[p] = (float)best;
        }
    }
    return (double)active/((double)opt->width*opt->height);
}

/* ---- timing ------------------------------------------------------------- */

static void read_timers(double *values)
{
    IceTInt bytes = 0;
    icetGetDoublev(ICET_TOTAL_DRAW_TIME, &values[T_TOTAL]);
    icetGetDoublev(ICET_COMPRESS_TIME, &values[T_COMPRESS]);
    icetGetDoublev(ICET_INTERLACE_TIME, &values[T_INTERLACE]);
    icetGetDoublev(ICET_BLEND_TIME, &values[T_BLEND]);
    icetGetDoublev(ICET_COLLECT_TIME, &values[T_COLLECT]);
    icetGetIntegerv(ICET_BYTES_SENT, &bytes);
    values[T_BYTES] = (double)bytes;
}

int main(int argc, char **argv)
{
    static const IceTFloat transparent[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    options opt;
    int rank, num_ranks, frame, i, errors = 0, any_errors = 0;
    size_t num;
    void *colour;
    float *depth = NULL;
    double *slowest, sum[T_COUNT] = { 0 }, sum_sq = 0.0, fraction, fractions;
    IceTInt *order;
    IceTEnum strategy = 0, single_image = 0;
    IceTCommunicator world;
    IceTContext context;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &num_ranks);
    if (parse_options(argc, argv, &opt)) {
        if (rank == 0) usage(argv[0]);
        MPI_Finalize();
        return 2;
    }
    named_enum_lookup(icet_strategy_names(), opt.strategy, &strategy);
    named_enum_lookup(icet_single_image_names(), opt.single_image,
                      &single_image);

    num = (size_t)opt.width*(size_t)opt.height;
    colour = malloc(num*(opt.float_colour ? 16u : 4u));
    if (!opt.blend) depth = malloc(num*sizeof(float));
    slowest = malloc((size_t)opt.frames*T_COUNT*sizeof(double));
    order = malloc((size_t)num_ranks*sizeof(IceTInt));
    if (colour == NULL || (!opt.blend && depth == NULL) || slowest == NULL
        || order == NULL) {
        fprintf(stderr, "bench_classic: rank %d: out of memory\n", rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    fraction = draw_blobs(&opt, rank, colour, depth);
    MPI_Reduce(&fraction, &fractions, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);

    world = icetCreateMPICommunicator(MPI_COMM_WORLD);
    context = icetCreateContext(world);
    icetDestroyMPICommunicator(world);
    icetResetTiles();
    icetAddTile(0, 0, opt.width, opt.height, 0);
    icetStrategy(strategy);
    icetSingleImageStrategy(single_image);
    icetSetColorFormat(opt.float_colour ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                        : ICET_IMAGE_COLOR_RGBA_UBYTE);
    icetSetDepthFormat(opt.blend ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT);
    icetCompositeMode(opt.blend ? ICET_COMPOSITE_MODE_BLEND
                                : ICET_COMPOSITE_MODE_Z_BUFFER);
    if (opt.blend) {
        for (i = 0; i < num_ranks; ++i) order[i] = i;
        icetCompositeOrder(order);
        icetEnable(ICET_ORDERED_COMPOSITE);
    }
    if (icetGetError() != ICET_NO_ERROR) ++errors;

    for (frame = -opt.warmup; frame < opt.frames; ++frame) {
        double mine[T_COUNT];
        MPI_Barrier(MPI_COMM_WORLD);
        icetCompositeImage(colour, depth, NULL, NULL, NULL, transparent);
        if (icetGetError() != ICET_NO_ERROR) ++errors;
        read_timers(mine);
        if (frame < 0) continue;
        MPI_Reduce(mine, slowest + (size_t)frame*T_COUNT, T_COUNT, MPI_DOUBLE,
                   MPI_MAX, 0, MPI_COMM_WORLD);
    }
    MPI_Reduce(&errors, &any_errors, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);

    if (rank == 0) {
        const double ms = 1000.0;
        char size[32];
        double mean, sd = 0.0;
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        for (frame = 0; frame < opt.frames; ++frame) {
            for (i = 0; i < T_COUNT; ++i) sum[i] += slowest[frame*T_COUNT + i];
        }
        mean = sum[T_TOTAL]/opt.frames;
        for (frame = 0; frame < opt.frames; ++frame) {
            const double d = slowest[frame*T_COUNT + T_TOTAL] - mean;
            sum_sq += d*d;
        }
        if (opt.frames > 1) sd = sqrt(sum_sq/(opt.frames - 1));
        snprintf(size, sizeof(size), "%dx%d", opt.width, opt.height);
        if (!opt.quiet) {
            printf("# bench_classic: %dx%d %s %s, %s + %s, %d frames after %d"
                   " warm-up, active pixels %.1f%% per rank (asked %.1f%%)\n",
                   opt.width, opt.height,
                   opt.float_colour ? "RGBA_FLOAT" : "RGBA_UBYTE",
                   opt.blend ? "blend" : "zbuffer", opt.strategy,
                   opt.single_image, opt.frames, opt.warmup,
                   100.0*fractions/num_ranks, 100.0*opt.density);
            printf("# times: slowest rank per frame; total = mean and sample"
                   " stddev over frames, others = means; bytes = largest"
                   " ICET_BYTES_SENT\n");
            if (cores > 0 && num_ranks > cores) {
                printf("# note: %d ranks on %ld cores (oversubscribed)\n",
                       num_ranks, cores);
            }
            if (any_errors) printf("# IceT reported %d problems\n", any_errors);
            printf("%-5s %-10s %-13s %-9s %-5s %-7s %8s %8s %9s %9s %9s %9s %11s\n",
                   "ranks", "strategy", "single_image", "size", "color", "mode",
                   "total_ms", "sd_ms", "compr_ms", "inter_ms", "blend_ms",
                   "collect_ms", "bytes_sent");
        }
        printf("%-5d %-10s %-13s %-9s %-5s %-7s %8.2f %8.2f %9.2f %9.2f %9.2f %9.2f %11.0f\n",
               num_ranks, opt.strategy, opt.single_image,
               size, opt.float_colour ? "float" : "ubyte",
               opt.blend ? "blend" : "zbuffer", ms*mean, ms*sd,
               ms*sum[T_COMPRESS]/opt.frames, ms*sum[T_INTERLACE]/opt.frames,
               ms*sum[T_BLEND]/opt.frames, ms*sum[T_COLLECT]/opt.frames,
               sum[T_BYTES]/opt.frames);
    }
    icetDestroyContext(context);
    free(order);
    free(slowest);
    free(depth);
    free(colour);
    MPI_Finalize();
    return any_errors ? 1 : 0;
}
