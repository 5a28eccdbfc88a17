/* scale_bench.c - compositing time and traffic of a decomposed volume, at
 * any rank count: the program scripts/scale-sim.sh runs under SimGrid's
 * smpirun (and, for calibration, under a real mpiexec), and the smpi CTest
 * test runs at 16 ranks with every pixel checked.
 *
 *   scale_bench [-s WxH] [-vol N] [-b BLOCKS_PER_RANK] [-modes classic,layered,early]
 *       [-si radixk,bswap,tree] [-frames N] [-warmup N] [-check N|all]
 *       [-csv FILE] [-rounds FILE] [-label NAME] [-rpn RANKS_PER_NODE]
 *       [-deal random|diagonal|roundrobin|slabs] [-q]
 *
 * Workload (workload.h): the volume's blocks (P*B on the most cubic grid,
 * dealt by the scene library's RANDOM assignment, so a rank's B blocks are
 * scattered and its domain non-convex; -deal picks another, e.g.
 * roundrobin, where consecutive ranks own neighbouring blocks, so the
 * partners of a round hold pieces that touch: early blending's good case),
 * each rank's layered image of its blocks and its pre-blended classic
 * image, held in lazily committed mappings and handed to IceT with the
 * blocks' bounding rectangle as the valid-pixels viewport.  Defaults: 1920x1080, vol 256, B 4, orbit camera
 * at azimuth 30, elevation 20, 1.8 radii, zoom 2 (the volume covers about
 * a third of the frame, as layered_timing's default view).
 *
 * Modes (the table `modes` below; one entry per mode, so early blending,
 * issue #15, is one more entry when it exists):
 *   classic  icetCompositeImage, BLEND, colour only, ranks ordered nearest
 *            centroid first (what applications do today; not exact for
 *            non-convex domains, checked against that order's reference)
 *   layered  icetCompositeLayeredImage (late blending: fragments merged by
 *            depth through every round, blended after the last one)
 *   early    the same fragments with their exit depths
 *            (DEPTH_FLOAT_INTERVAL): fragments of blocks that touch along
 *            a ray are blended as soon as they meet (doc/layered.md)
 * Both: SEQUENTIAL, one WxH tile on rank 0, RGBA float, transparent
 * background, the single-image strategies of -si.
 *
 * Per configuration: `warmup` untimed frames, then `frames` timed ones.  A
 * frame's time is the largest ICET_TOTAL_DRAW_TIME over ranks (under smpirun
 * IceT's clock reads the simulated clock); a row gives the median over
 * frames, the phases (largest over ranks, mean over frames), ICET_BYTES_SENT
 * summed over ranks and its largest value, and the check.  The check
 * (first timed frame): rank 0 compares N pixels sampled over the volume's
 * footprint (`all`: every pixel) with the serial reference in double
 * (workload.h), within (n+1)*2^-22 per channel for a pixel of n fragments
 * ((2n+1)*2^-22 with early blending, whose blends follow the rounds).
 * Per-round traffic (count_comm.h): the bytes and messages of the last
 * timed frame per message tag (radix-k has one tag per round), summed over
 * ranks, and the largest rank's bytes.
 *
 * Exit status 0 if every check passed and IceT raised no error, else 1.
 */
#define _POSIX_C_SOURCE 200809L

#include <IceT.h>
#include <IceTMPI.h>

#include "count_comm.h"
#include "workload.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- options ------------------------------------------------------------- */

#define MAX_LIST 8

typedef struct options {
    wl_params wl;
    int modes[MAX_LIST], num_modes;
    int si[MAX_LIST], num_si;
    int frames, warmup, check;  /* check: samples, -1 all pixels */
    int rpn, quiet;
    const char *csv, *rounds, *label;
} options;

typedef struct si_def {
    const char *name;
    IceTEnum value;
} si_def;

static const si_def si_table[] = {
    {"radixk", ICET_SINGLE_IMAGE_STRATEGY_RADIXK},
    {"bswap", ICET_SINGLE_IMAGE_STRATEGY_BSWAP},
    {"tree", ICET_SINGLE_IMAGE_STRATEGY_TREE},
    {"radixkr", ICET_SINGLE_IMAGE_STRATEGY_RADIXKR},
    {"automatic", ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC},
};
#define NUM_SI ((int)(sizeof(si_table) / sizeof(si_table[0])))

/* ---- modes --------------------------------------------------------------- */

static const IceTFloat transparent[4] = {0.0f, 0.0f, 0.0f, 0.0f};

typedef struct mode_def {
    const char *name;
    int layered;                /* layered: no composite order; depth format
                                   FLOAT (1) or FLOAT_INTERVAL (2) */
    IceTImage (*composite)(const wl_image *img);
    void (*reference)(const wl_scene *s, const int *order, int x, int y,
                      double out[4], int *n);
} mode_def;

static IceTImage composite_classic(const wl_image *img)
{
    return icetCompositeImage(img->flat, NULL, img->viewport, NULL, NULL, transparent);
}

static IceTImage composite_layered(const wl_image *img)
{
    return icetCompositeLayeredImage(img->color, img->depth, img->layers,
                                     img->viewport, NULL, NULL, transparent);
}

static IceTImage composite_early(const wl_image *img)
{
    return icetCompositeLayeredImage(img->color, img->interval, img->layers,
                                     img->viewport, NULL, NULL, transparent);
}

static void reference_classic(const wl_scene *s, const int *order, int x, int y,
                              double out[4], int *n)
{
    wl_reference_layered(s, x, y, transparent, out, n); /* for n */
    wl_reference_classic(s, order, x, y, transparent, out);
}

static void reference_layered(const wl_scene *s, const int *order, int x, int y,
                              double out[4], int *n)
{
    (void)order;
    wl_reference_layered(s, x, y, transparent, out, n);
}

static const mode_def modes[] = {
    {"classic", 0, composite_classic, reference_classic},
    {"layered", 1, composite_layered, reference_layered},
    {"early", 2, composite_early, reference_layered},
};
#define NUM_MODES ((int)(sizeof(modes) / sizeof(modes[0])))

/* ---- parsing ------------------------------------------------------------- */

static int parse_names(const char *arg, const char *const *names, int num_names,
                       int *out)
{
    char buf[256], *tok, *save = NULL;
    int n = 0, k;
    if (strlen(arg) >= sizeof(buf)) return -1;
    strcpy(buf, arg);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        for (k = 0; k < num_names && strcmp(tok, names[k]); k++) {}
        if (k == num_names || n == MAX_LIST) return -1;
        out[n++] = k;
    }
    return n > 0 ? n : -1;
}

static int parse(int argc, char **argv, options *o)
{
    const char *mode_names[NUM_MODES], *si_names[NUM_SI];
    int i;
    for (i = 0; i < NUM_MODES; i++) mode_names[i] = modes[i].name;
    for (i = 0; i < NUM_SI; i++) si_names[i] = si_table[i].name;
    memset(o, 0, sizeof(*o));
    o->wl.width = 1920;
    o->wl.height = 1080;
    o->wl.vol = 256;
    o->wl.blocks_per_rank = 4;
    o->wl.azimuth = 30.0;
    o->wl.elevation = 20.0;
    o->wl.distance = 1.8;
    o->wl.zoom = 2.0;
    o->wl.seed = 1;
    o->wl.deal = SCENE_ASSIGN_RANDOM;
    o->modes[0] = 0; o->modes[1] = 1; o->modes[2] = 2; o->num_modes = 3;
    o->si[0] = 0; o->si[1] = 1; o->si[2] = 2; o->num_si = 3;
    o->frames = 3;
    o->warmup = 1;
    o->check = 1024;
    o->rpn = 0;
    o->label = "-";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "-q")) { o->quiet = 1; continue; }
        if (!v) return -1;
        if (!strcmp(a, "-s")) bad = sscanf(v, "%dx%d", &o->wl.width, &o->wl.height) != 2;
        else if (!strcmp(a, "-vol")) o->wl.vol = atoi(v);
        else if (!strcmp(a, "-b")) o->wl.blocks_per_rank = atoi(v);
        else if (!strcmp(a, "-modes"))
            bad = (o->num_modes = parse_names(v, mode_names, NUM_MODES, o->modes)) < 0;
        else if (!strcmp(a, "-si"))
            bad = (o->num_si = parse_names(v, si_names, NUM_SI, o->si)) < 0;
        else if (!strcmp(a, "-frames")) o->frames = atoi(v);
        else if (!strcmp(a, "-warmup")) o->warmup = atoi(v);
        else if (!strcmp(a, "-check")) o->check = !strcmp(v, "all") ? -1 : atoi(v);
        else if (!strcmp(a, "-csv")) o->csv = v;
        else if (!strcmp(a, "-rounds")) o->rounds = v;
        else if (!strcmp(a, "-label")) o->label = v;
        else if (!strcmp(a, "-rpn")) o->rpn = atoi(v);
        else if (!strcmp(a, "-zoom")) o->wl.zoom = atof(v);
        else if (!strcmp(a, "-deal")) {
            scene_assign d;
            bad = scene_assign_parse(v, &d) != 0;
            if (!bad) o->wl.deal = (int)d;
        }
        else return -1;
        if (bad) return -1;
        i++;
    }
    if (o->frames < 1 || o->frames > 64 || o->warmup < 0 || o->wl.width < 1 || o->wl.height < 1)
        return -1;
    return 0;
}

/* ---- per-round traffic ----------------------------------------------------- */

/* Bins: IceT's strategy tags 0x2100..0x25FF one each, then collectives,
 * then anything else. */
#define TAG_BASE 0x2100
#define TAG_SPAN 0x500
#define BIN_COLL TAG_SPAN
#define BIN_OTHER (TAG_SPAN + 1)
#define NUM_BINS (TAG_SPAN + 2)

static void tag_name(int bin, char *out, size_t n)
{
    int tag = TAG_BASE + bin;
    if (bin == BIN_COLL) snprintf(out, n, "collective");
    else if (bin == BIN_OTHER) snprintf(out, n, "other");
    else if (tag >= 0x2300 && tag < 0x2340) snprintf(out, n, "radixk round %d", tag - 0x2300);
    else if (tag >= 0x2340 && tag < 0x2380) snprintf(out, n, "radixk tail");
    else if (tag == 0x2100) snprintf(out, n, "bswap rounds");
    else if (tag >= 0x2140 && tag < 0x2180) snprintf(out, n, "bswap merge %d", tag - 0x2140);
    else if (tag >= 0x2180 && tag < 0x21C0) snprintf(out, n, "bswap fold");
    else if (tag >= 0x2200 && tag < 0x2240) snprintf(out, n, "tree levels");
    else if (tag >= 0x2400 && tag < 0x2500) snprintf(out, n, "radixkr 0x%x", tag);
    else if (tag >= 0x2500 && tag < 0x2540) snprintf(out, n, "collect");
    else snprintf(out, n, "tag 0x%x", tag);
}

static void counts_to_bins(const cc_counts *c, double *msgs, double *bytes)
{
    int i;
    for (i = 0; i < NUM_BINS; i++) msgs[i] = bytes[i] = 0.0;
    for (i = 0; i < c->num; i++) {
        int t = c->tag[i], bin;
        if (t == CC_TAG_COLLECTIVE) bin = BIN_COLL;
        else if (t >= TAG_BASE && t < TAG_BASE + TAG_SPAN) bin = t - TAG_BASE;
        else bin = BIN_OTHER;
        msgs[bin] += (double)c->messages[i];
        bytes[bin] += (double)c->bytes[i];
    }
}

/* ---- one configuration --------------------------------------------------- */

enum { T_TOTAL, T_COMPRESS, T_INTERLACE, T_BLEND, T_MERGE, T_COLLECT, T_BYTES, T_COUNT };
static const IceTEnum timer_state[T_BYTES] = {
    ICET_TOTAL_DRAW_TIME, ICET_COMPRESS_TIME, ICET_INTERLACE_TIME,
    ICET_BLEND_TIME, ICET_LAYER_MERGE_TIME, ICET_COLLECT_TIME};

typedef struct result {
    double total[64];           /* per timed frame */
    double phase_sum[T_COUNT];
    double bytes_sum, bytes_max;
    double last_frags;          /* ICET_LAYER_FRAGMENTS_BLENDED, all ranks */
    int checked, failed, icet_errors;
    double max_err;
} result;

/* Memory of this process in MB (under smpirun: of all simulated ranks
 * together): rss as the kernel counts it, and pss, which counts a page
 * mapped several times (the shared file of zeros behind every rank's
 * buffers, workload.c) once: the memory really used.  -1 where unknown. */
static void process_memory(double *rss, double *pss)
{
    char line[256];
    FILE *f = fopen("/proc/self/smaps_rollup", "r");
    *rss = *pss = -1.0;
    if (!f) return;
    while (fgets(line, sizeof(line), f)) {
        long kb;
        if (sscanf(line, "Rss: %ld", &kb) == 1) *rss = kb / 1024.0;
        else if (sscanf(line, "Pss: %ld", &kb) == 1) *pss = kb / 1024.0;
    }
    fclose(f);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The pixels to check: every one, or n spread over the volume's footprint
 * (the union of all blocks' rectangles) by a fixed hash. */
static void check_frame(const wl_scene *s, const mode_def *m, const int *order,
                        IceTImage image, int samples, result *r)
{
    const IceTFloat *px = icetImageGetColorcf(image);
    int W = s->p.width, H = s->p.height, fp[4] = {W, H, 0, 0}, b, i, total;
    uint64_t h = 0x1234567ull;
    if (samples < 0) total = W * H;
    else {
        for (b = 0; b < s->decomp.num_blocks; b++) {
            int rc[4];
            wl_block_rect(s, b, rc);
            if (rc[2] <= rc[0] || rc[3] <= rc[1]) continue;
            if (rc[0] < fp[0]) fp[0] = rc[0];
            if (rc[1] < fp[1]) fp[1] = rc[1];
            if (rc[2] > fp[2]) fp[2] = rc[2];
            if (rc[3] > fp[3]) fp[3] = rc[3];
        }
        if (fp[2] <= fp[0]) return;
        total = samples;
    }
    for (i = 0; i < total; i++) {
        int x, y, n = 0, a;
        double ref[4], tol;
        if (samples < 0) { x = i % W; y = i / W; }
        else {
            h = h * 6364136223846793005ull + 1442695040888963407ull;
            x = fp[0] + (int)((h >> 33) % (uint64_t)(fp[2] - fp[0]));
            y = fp[1] + (int)((h >> 13) % (uint64_t)(fp[3] - fp[1]));
        }
        m->reference(s, order, x, y, ref, &n);
        tol = ((m->layered == 2 ? 2 * n : n) + 1) * ldexp(1.0, -22);
        for (a = 0; a < 4; a++) {
            double e = fabs((double)px[((size_t)y * (size_t)W + (size_t)x) * 4 + (size_t)a] - ref[a]);
            if (!(e <= tol)) {
                if (r->failed < 5)
                    fprintf(stderr, "scale_bench: %s: pixel (%d,%d) channel %d: %.9g, reference %.9g (%d fragments)\n",
                            m->name, x, y, a,
                            (double)px[((size_t)y * (size_t)W + (size_t)x) * 4 + (size_t)a],
                            ref[a], n);
                r->failed++;
                break;
            }
            if (e > r->max_err) r->max_err = e;
        }
        r->checked++;
    }
}

static void run_config(const options *o, const wl_scene *s, const wl_image *img,
                       const int *order, const mode_def *m, IceTEnum si,
                       cc_counts *counts, int rank, result *r,
                       double *bins_sum, double *bins_max)
{
    int f, k;
    double mine[T_COUNT], slowest[T_COUNT], bytes_all;
    static double my_msgs[NUM_BINS], my_bytes[NUM_BINS];
    memset(r, 0, sizeof(*r));
    icetSingleImageStrategy(si);
    icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_FLOAT);   /* all modes */
    icetSetDepthFormat(m->layered == 2 ? ICET_IMAGE_DEPTH_FLOAT_INTERVAL
                       : m->layered ? ICET_IMAGE_DEPTH_FLOAT : ICET_IMAGE_DEPTH_NONE);
    if (m->layered) icetDisable(ICET_ORDERED_COMPOSITE);
    else {
        icetEnable(ICET_ORDERED_COMPOSITE);
        icetCompositeOrder(order);
    }
    for (f = -o->warmup; f < o->frames; f++) {
        IceTImage image;
        IceTInt bytes = 0, blended = 0;
        double blended_mine, blended_all = 0.0;
        MPI_Barrier(MPI_COMM_WORLD);
        cc_reset(counts);
        image = m->composite(img);
        if (icetGetError() != ICET_NO_ERROR) r->icet_errors++;
        for (k = 0; k < T_BYTES; k++) icetGetDoublev(timer_state[k], &mine[k]);
        icetGetIntegerv(ICET_BYTES_SENT, &bytes);
        mine[T_BYTES] = (double)bytes;
        MPI_Reduce(mine, slowest, T_COUNT, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        MPI_Reduce(&mine[T_BYTES], &bytes_all, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        icetGetIntegerv(ICET_LAYER_FRAGMENTS_BLENDED, &blended);
        blended_mine = (double)blended;
        MPI_Reduce(&blended_mine, &blended_all, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        if (f == o->frames - 1) {
            counts_to_bins(counts, my_msgs, my_bytes);
            MPI_Reduce(my_msgs, bins_sum, NUM_BINS, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
            MPI_Reduce(my_bytes, bins_sum + NUM_BINS, NUM_BINS, MPI_DOUBLE, MPI_SUM, 0,
                       MPI_COMM_WORLD);
            MPI_Reduce(my_bytes, bins_max, NUM_BINS, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        }
        if (rank != 0 || f < 0) continue;
        r->total[f] = slowest[T_TOTAL];
        for (k = 0; k < T_COUNT; k++) r->phase_sum[k] += slowest[k];
        r->bytes_sum += bytes_all;
        r->bytes_max += slowest[T_BYTES];
        r->last_frags += blended_all;
        if (f == 0 && o->check != 0) {
            if (icetImageIsNull(image)) r->failed++;
            else check_frame(s, m, order, image, o->check, r);
        }
    }
}

/* ---- main ---------------------------------------------------------------- */

int main(int argc, char **argv)
{
    options o;
    wl_scene scene;
    wl_image img;
    int rank, size, nb, i, mi, si, status = 0, *owner = NULL, *order = NULL;
    long long stats[3], stats_sum[3], stats_max[3];
    double area, area_max;
    IceTCommunicator world;
    IceTContext context;
    cc_counts counts;
    FILE *csv = NULL, *rounds = NULL;
    static double bins_sum[2 * NUM_BINS], bins_max[NUM_BINS];

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (parse(argc, argv, &o)) {
        if (rank == 0)
            fprintf(stderr, "usage: scale_bench [-s WxH] [-vol N] [-b B] [-modes classic,layered,early]"
                            " [-si radixk,bswap,tree] [-frames N] [-warmup N] [-check N|all]"
                            " [-csv FILE] [-rounds FILE] [-label NAME] [-rpn N] [-zoom Z] [-deal D] [-q]\n");
        MPI_Finalize();
        return 2;
    }

    /* The dealing is done once, on rank 0, and handed to all. */
    if (rank == 0) {
        if (wl_scene_create(&o.wl, size, NULL, &scene)) {
            fprintf(stderr, "scale_bench: no block grid for %d ranks x %d blocks in %d^3\n",
                    size, o.wl.blocks_per_rank, o.wl.vol);
            MPI_Abort(MPI_COMM_WORLD, 2);
        }
        nb = scene.decomp.num_blocks;
    }
    MPI_Bcast(&nb, 1, MPI_INT, 0, MPI_COMM_WORLD);
    owner = (int *)malloc(sizeof(int) * (size_t)nb);
    order = (int *)malloc(sizeof(int) * (size_t)size);
    if (rank == 0) {
        double *dist = (double *)malloc(sizeof(double) * (size_t)size);
        memcpy(owner, scene.decomp.owner, sizeof(int) * (size_t)nb);
        /* Classic order: nearest centroid first (insertion sort by distance). */
        for (i = 0; i < size; i++) {
            int j;
            double d = wl_rank_distance(&scene, i);
            for (j = i; j > 0 && dist[j - 1] > d; j--) {
                dist[j] = dist[j - 1];
                order[j] = order[j - 1];
            }
            dist[j] = d;
            order[j] = i;
        }
        free(dist);
    }
    MPI_Bcast(owner, nb, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast(order, size, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank != 0 && wl_scene_create(&o.wl, size, owner, &scene)) MPI_Abort(MPI_COMM_WORLD, 2);
    free(owner);

    if (wl_render_rank(&scene, rank, &img)) {
        fprintf(stderr, "scale_bench: rank %d: no memory for its image\n", rank);
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    wl_zero_file_release(); /* every rank: under mpiexec each has its own file */
    stats[0] = img.fragments;
    stats[1] = img.active_pixels;
    stats[2] = img.layers;
    area = (double)img.viewport[2] * img.viewport[3];
    MPI_Reduce(stats, stats_sum, 3, MPI_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(stats, stats_max, 3, MPI_LONG_LONG, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(&area, &area_max, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);

    world = cc_wrap(icetCreateMPICommunicator(MPI_COMM_WORLD), &counts);

    if (rank == 0) {
        if (!o.quiet) {
            printf("# scale_bench [%s]: %d ranks, %dx%d RGBA float, volume %d^3 in %dx%dx%d blocks"
                   " (%d a rank, %s dealing, %d face contacts)\n",
                   o.label, size, o.wl.width, o.wl.height, o.wl.vol, scene.grid[0],
                   scene.grid[1], scene.grid[2], o.wl.blocks_per_rank,
                   scene_assign_name((scene_assign)o.wl.deal),
                   scene_decomp_face_contacts(&scene.decomp, -1));
            printf("# fragments %lld (largest rank %lld), active pixels largest rank %lld,"
                   " valid viewport largest %.0f px, layers largest %lld\n",
                   stats_sum[0], stats_max[0], stats_max[1], area_max, stats_max[2]);
            double rss, pss;
            process_memory(&rss, &pss);
            printf("# process memory after every rank made its images: %.0f MB (pss; rss %.0f MB)\n",
                   pss, rss);
            printf("# %d warm-up + %d timed frames; time = median of the slowest rank's"
                   " ICET_TOTAL_DRAW_TIME; phases = slowest rank, mean; bytes = ICET_BYTES_SENT\n",
                   o.warmup, o.frames);
            printf("%-6s %-8s %-8s %10s %9s %9s %9s %9s %9s %9s %12s %11s %10s %6s %s\n", "ranks",
                   "mode", "strategy", "time_ms", "min_ms", "compr_ms", "inter_ms", "blend_ms",
                   "merge_ms", "coll_ms", "MB_sent_sum", "MB_max_rank", "last_frags", "pssMB",
                   "check");
        }
        if (o.csv) {
            FILE *t = fopen(o.csv, "r");
            int fresh = 1;
            if (t) { fresh = fgetc(t) == EOF; fclose(t); }
            csv = fopen(o.csv, "a");
            if (csv && fresh)
                fprintf(csv, "label,ranks,ranks_per_node,mode,strategy,width,height,volume,"
                             "blocks_per_rank,grid,fragments,fragments_max_rank,active_px_max_rank,"
                             "viewport_px_max_rank,layers_max,frames,time_ms,time_min_ms,time_max_ms,"
                             "compress_ms,interlace_ms,blend_ms,merge_ms,collect_ms,bytes_sent_sum,"
                             "bytes_sent_max_rank,checked,failed,max_err,icet_errors,"
                             "last_stage_fragments\n");
        }
        if (o.rounds) {
            FILE *t = fopen(o.rounds, "r");
            int fresh = 1;
            if (t) { fresh = fgetc(t) == EOF; fclose(t); }
            rounds = fopen(o.rounds, "a");
            if (rounds && fresh)
                fprintf(rounds, "label,ranks,mode,strategy,tag,round,messages,bytes_sum,bytes_max_rank\n");
        }
    }

    for (mi = 0; mi < o.num_modes; mi++)
        for (si = 0; si < o.num_si; si++) {
            const mode_def *m = &modes[o.modes[mi]];
            const si_def *sd = &si_table[o.si[si]];
            result r;
            double sorted[64], n = o.frames, median;
            int fr = o.frames < 64 ? o.frames : 64;
            /* A context per configuration: its buffers go with it, so the
             * process holds one configuration's buffers at a time. */
            context = icetCreateContext(world);
            icetResetTiles();
            icetAddTile(0, 0, o.wl.width, o.wl.height, 0);
            icetStrategy(ICET_STRATEGY_SEQUENTIAL);
            icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);  /* every mode */
            run_config(&o, &scene, &img, order, m, sd->value, &counts, rank, &r,
                       bins_sum, bins_max);
            icetDestroyContext(context);
            MPI_Allreduce(MPI_IN_PLACE, &r.icet_errors, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
            if (rank != 0) {
                if (r.icet_errors) status = 1;
                continue;
            }
            memcpy(sorted, r.total, sizeof(double) * (size_t)fr);
            qsort(sorted, (size_t)fr, sizeof(double), cmp_double);
            median = fr % 2 ? sorted[fr / 2] : 0.5 * (sorted[fr / 2 - 1] + sorted[fr / 2]);
            if (r.failed || r.icet_errors) status = 1;
            if (!o.quiet) {
                char chk[64];
                double rss, pss;
                process_memory(&rss, &pss);
                if (o.check == 0) snprintf(chk, sizeof(chk), "-");
                else snprintf(chk, sizeof(chk), "%s %d/%d max %.2g",
                              r.failed || r.icet_errors ? "FAIL" : "ok",
                              r.checked - r.failed, r.checked, r.max_err);
                printf("%-6d %-8s %-8s %10.3f %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %12.2f %11.3f %10.0f %6.0f %s\n",
                       size, m->name, sd->name, 1e3 * median, 1e3 * sorted[0],
                       1e3 * r.phase_sum[T_COMPRESS] / n, 1e3 * r.phase_sum[T_INTERLACE] / n,
                       1e3 * r.phase_sum[T_BLEND] / n, 1e3 * r.phase_sum[T_MERGE] / n,
                       1e3 * r.phase_sum[T_COLLECT] / n, r.bytes_sum / n / 1e6,
                       r.bytes_max / n / 1e6, r.last_frags / n, pss, chk);
                fflush(stdout);
            }
            if (csv) {
                fprintf(csv, "%s,%d,%d,%s,%s,%d,%d,%d,%d,%dx%dx%d,%lld,%lld,%lld,%.0f,%lld,%d,"
                             "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.0f,%.0f,%d,%d,%.3g,%d,%.0f\n",
                        o.label, size, o.rpn, m->name, sd->name, o.wl.width, o.wl.height,
                        o.wl.vol, o.wl.blocks_per_rank, scene.grid[0], scene.grid[1],
                        scene.grid[2], stats_sum[0], stats_max[0], stats_max[1], area_max,
                        stats_max[2], o.frames, 1e3 * median, 1e3 * sorted[0],
                        1e3 * sorted[fr - 1], 1e3 * r.phase_sum[T_COMPRESS] / n,
                        1e3 * r.phase_sum[T_INTERLACE] / n, 1e3 * r.phase_sum[T_BLEND] / n,
                        1e3 * r.phase_sum[T_MERGE] / n, 1e3 * r.phase_sum[T_COLLECT] / n,
                        r.bytes_sum / n, r.bytes_max / n, r.checked, r.failed, r.max_err,
                        r.icet_errors, r.last_frags / n);
                fflush(csv);
            }
            if (rounds) {
                int b;
                for (b = 0; b < NUM_BINS; b++) {
                    char name[48];
                    int round = -1;
                    if (bins_sum[b] == 0.0) continue;
                    tag_name(b, name, sizeof(name));
                    if (b < TAG_SPAN && TAG_BASE + b >= 0x2300 && TAG_BASE + b < 0x2340)
                        round = TAG_BASE + b - 0x2300;
                    fprintf(rounds, "%s,%d,%s,%s,%s,%d,%.0f,%.0f,%.0f\n", o.label, size,
                            m->name, sd->name, name, round, bins_sum[b],
                            bins_sum[NUM_BINS + b], bins_max[b]);
                }
                fflush(rounds);
            }
        }
    if (rank == 0 && !o.quiet) printf("# scale_bench: %s\n", status ? "FAILED" : "ok");
    if (rank == 0 && getenv("SCALE_BENCH_SMAPS")) {
        /* Debugging memory: the process's mappings as they are now. */
        FILE *in = fopen("/proc/self/smaps", "r"), *out = fopen(getenv("SCALE_BENCH_SMAPS"), "w");
        char line[512];
        while (in && out && fgets(line, sizeof(line), in)) fputs(line, out);
        if (in) fclose(in);
        if (out) fclose(out);
    }
    if (csv) fclose(csv);
    if (rounds) fclose(rounds);
    world->Destroy(world);
    wl_image_free(&img);
    wl_scene_free(&scene);
    free(order);
    MPI_Finalize();
    return status;
}
