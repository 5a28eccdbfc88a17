/* layered_timing.c - compositing time of the scene's layered images
 * (icetCompositeLayeredImage), with late and with early blending, beside
 * the classic baseline (icetCompositeImage of per-rank pre-blended images,
 * ranks in visibility order by block-centroid distance, ordered BLEND), in
 * one process.
 *
 * For every zoom and every blocks-per-rank count: the volume is cut into
 * ranks*blocks blocks (diagonal assignment, so a rank's blocks never share
 * a face), every rank ray-casts its blocks from `views` cameras spaced
 * over a 360 degree orbit, and each view is composited `repeat` times
 * (after `warmup` untimed frames) for every single-image strategy, colour
 * format, layer count and method asked for.  Rendering is done once per
 * view, not per frame (it costs seconds, compositing milliseconds).
 *
 * Methods (-methods, default all three), the same rendered fragments:
 *   classic  per-rank pre-blended image, ordered BLEND, no depth;
 *   layered  late blending: DEPTH_FLOAT (the fragments' front depths), every
 *            fragment kept until the last stage;
 *   early    early blending: ICET_IMAGE_DEPTH_FLOAT_INTERVAL, the depth
 *            buffer the {front, back} pairs (scene_layered_intervals), so
 *            fragments of touching blocks meet and are blended in the
 *            merges; DEPTH_FLOAT is set again after its frames.
 * Per view and strategy classic runs first (with the first layer mode),
 * then layered and early alternate: layered first on even views, early
 * first on odd ones.
 *
 * A frame's time is the slowest rank's ICET_TOTAL_DRAW_TIME; phases are
 * each the largest over ranks; rows give mean and sample deviation over
 * all frames of every view.  Bytes: the largest and the sum over ranks of
 * ICET_BYTES_SENT.  last_frags: ICET_LAYER_FRAGMENTS_BLENDED summed over
 * ranks (the fragments the last stage blended), mean over frames (0 for
 * classic).  Error: the composite on rank 0 against a single-rank render
 * of the whole volume (RMSE and largest difference over RGBA,
 * premultiplied, no background), mean RMSE and largest error over views.
 * Accuracy bound (layered rows; not -no-accuracy): the same composite
 * against the exact one, every fragment of every rank blended in double in
 * front order (the fragments IceT got: in UBYTE the byte fragments), each
 * pixel against the bound for its n fragments over all ranks (doc/layered.md,
 * "Early blending"): float n*2^-21 (late and early); UBYTE late
 * 0.5/255 + 1e-6, early (n - 0.5)/255 + 1e-6.  exact_max_err is the largest
 * difference, bound_ratio the largest difference / bound over pixels with
 * fragments, over_bound the pixels past their bound (all views' first
 * timed frames).
 *
 * Per round (-rounds FILE): the communicator is wrapped twice, by
 * tests/smpi/count_comm.c, which counts bytes and messages per message tag
 * (radix-k has one tag per round, the collection its own), and by
 * fragment_comm.c, which counts the fragments of the sparse layered images
 * sent per tag (the run headers' fragment totals).  One CSV row per (row
 * of the table, tag): messages, bytes and fragments summed over ranks and
 * the largest rank's bytes, each the mean over timed frames.  frags_sent in
 * the main CSV is the fragments sent under every tag, summed over ranks,
 * mean over frames: late blending's bytes plus 4 a fragment sent is what
 * early blending sends when nothing meets.  The wrappers are there for
 * every run, with or without -rounds.
 *
 *   mpiexec -n 4 layered_timing [-size WxH] [-volume N|XxYxZ]
 *       [-blocks 1,2,4,8,16] [-si radixk,bswap,tree,radixkr,automatic,
 *       bswap-folding] [-formats float,ubyte] [-layers tight,blocks,+8]
 *       [-methods classic,layered,early] [-formats-si radixk] [-zoom 1.2,2]
 *       [-views V] [-repeat R] [-warmup W] [-band LO:HI] [-opacity A]
 *       [-step S] [-mix F] [-seed S] [-azimuth DEG] [-elevation DEG]
 *       [-distance R] [-threads T] [-no-accuracy] [-csv FILE]
 *       [-rounds FILE] [-q]
 *
 * -layers says how many layers each rank passes: `tight` the count its
 * ray caster needed (the most of its blocks one ray crosses), `blocks` one
 * per block it owns (as the seed paper's figure; at least the tight
 * count), `+K` the tight count and K empty layers.  -formats-si names
 * the strategies that run every format of -formats (default: all); the
 * others run the first format only.  -methods takes `late` for layered.
 * Output: '#' lines describe the run, then a header and one row per (zoom,
 * blocks, strategy, method, format, layers); -q leaves out the '#' lines
 * and the header, -csv and -rounds append rows to FILE (with a header line
 * if FILE is new or empty).  CSV method names: classic, layered (late),
 * early; ratio_classic = total / classic total, ratio_late = early total /
 * layered total (same format, strategy and layers; nan elsewhere).
 */

#define _POSIX_C_SOURCE 200809L

#include <IceT.h>
#include <IceTMPI.h>

#include "compare.h"
#include "count_comm.h"
#include "fragment_comm.h"
#include "timing_options.h"
#include "timing_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The timers of a frame, in output order; bytes last. */
enum { T_TOTAL, T_COMPRESS, T_INTERLACE, T_MERGE, T_BLEND, T_COLLECT,
       T_COMPOSITE, T_BYTES, T_COUNT };
static const IceTEnum timer_state[T_BYTES] = {
    ICET_TOTAL_DRAW_TIME, ICET_COMPRESS_TIME, ICET_INTERLACE_TIME,
    ICET_LAYER_MERGE_TIME, ICET_BLEND_TIME, ICET_COLLECT_TIME,
    ICET_COMPOSITE_TIME };

enum { METHOD_CLASSIC, METHOD_LATE, METHOD_EARLY };
static const char *const method_name[] = { "classic", "layered", "early" };

/* Per-round traffic: IceT's strategy tags 0x2100..0x25FF a bin each, then
 * collectives, then any other tag. */
#define TAG_FIRST 0x2100
#define TAG_BINS 0x500
#define BIN_COLLECTIVE TAG_BINS
#define BIN_OTHER (TAG_BINS + 1)
#define NUM_BINS (TAG_BINS + 2)
/* The per-bin figures: messages, bytes and fragments summed over ranks,
 * the largest rank's bytes. */
enum { B_MSGS, B_BYTES, B_FRAGS, B_MAX, B_COUNT };

static cc_counts comm_counts;      /* this rank's sends in the current frame */
static fc_counts frag_counts;      /* their fragments (layered images) */

/* One row of the table: a method (classic, or layered in a layer mode,
 * late or early) in one format with one single-image strategy. */
typedef struct run {
    int si, ubyte, method, pad;
    double *totals;                /* per timed frame (rank 0) */
    int frames;
    double sum[T_COUNT], bytes_sum, frags_sum, sent_sum, rmse_sum, max_err;
    double exact_max, bound_ratio;
    long long over_bound;
    int error_views, exact_views, icet_errors, layers_passed;
    double *bins;                  /* -rounds: B_COUNT*NUM_BINS sums, or NULL */
} run;

/* ---- compositing --------------------------------------------------------- */

/* What one rank hands to IceT for one method and format. */
typedef struct frame_input {
    const void *color;
    const void *depth;             /* NULL, float fronts or {front, back} */
    int layers;
} frame_input;

/* The exact composite of a view on rank 0 (ts_exact_composite). */
typedef struct exact_ref {
    double *rgba;
    int *count;
} exact_ref;

/* The accuracy bound of doc/layered.md for a pixel of n fragments. */
static double error_bound(int method, int ubyte, int n)
{
    if (!ubyte) return n*ldexp(1.0, -21);
    if (n == 0) return 1e-6;
    return (method == METHOD_EARLY ? (n - 0.5)/255.0 : 0.5/255.0) + 1e-6;
}

static void check_exact(run *r, const float *out, const exact_ref *ex, size_t pixels)
{
    size_t p;
    for (p = 0; p < pixels; p++) {
        double err = 0.0, bound = error_bound(r->method, r->ubyte, ex->count[p]);
        int a;
        for (a = 0; a < 4; a++) {
            double e = fabs((double)out[4*p + (size_t)a] - ex->rgba[4*p + (size_t)a]);
            if (e > err || e != e) err = e;        /* a NaN sticks */
        }
        if (err > r->exact_max || err != err) r->exact_max = err;
        if (!(err <= bound)) r->over_bound++;
        if (ex->count[p] > 0 && (err/bound > r->bound_ratio || err != err)) {
            r->bound_ratio = err/bound;
        }
    }
    r->exact_views++;
}

static int tag_bin(int tag)
{
    return tag == CC_TAG_COLLECTIVE ? BIN_COLLECTIVE
           : tag >= TAG_FIRST && tag < TAG_FIRST + TAG_BINS ? tag - TAG_FIRST
           : BIN_OTHER;
}

/* This rank's counted sends by bin: messages, bytes, fragments. */
static void counts_to_bins(double *bins)
{
    int i;
    for (i = 0; i < 3*NUM_BINS; i++) bins[i] = 0.0;
    for (i = 0; i < comm_counts.num; i++) {
        int bin = tag_bin(comm_counts.tag[i]);
        bins[B_MSGS*NUM_BINS + bin] += (double)comm_counts.messages[i];
        bins[B_BYTES*NUM_BINS + bin] += (double)comm_counts.bytes[i];
    }
    for (i = 0; i < frag_counts.num; i++) {
        bins[B_FRAGS*NUM_BINS + tag_bin(frag_counts.tag[i])]
            += (double)frag_counts.fragments[i];
    }
}

/* This rank's fragments sent in the frame (every tag). */
static double fragments_sent(void)
{
    double n = 0.0;
    int i;
    for (i = 0; i < frag_counts.num; i++) n += (double)frag_counts.fragments[i];
    return n;
}

/* Composites one frame; on rank 0 records it (timed) and its errors
 * against gt and ex (when given; out is scratch for the composite). */
static void composite_frame(run *r, const frame_input *in, int timed,
                            const float *gt, const exact_ref *ex, float *out,
                            size_t pixels, int rank)
{
    static const IceTFloat transparent[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    static double my_bins[3*NUM_BINS], all_bins[B_COUNT*NUM_BINS];
    double mine[T_COUNT], slowest[T_COUNT], counted[3], counted_all[3] = { 0, 0, 0 };
    IceTImage image;
    IceTInt bytes = 0, blended = 0;
    int k;

    MPI_Barrier(MPI_COMM_WORLD);
    cc_reset(&comm_counts);
    fc_reset(&frag_counts);
    if (r->method != METHOD_CLASSIC) {
        image = icetCompositeLayeredImage(in->color, in->depth, in->layers,
                                          NULL, NULL, NULL, transparent);
    } else {
        image = icetCompositeImage(in->color, NULL, NULL, NULL, NULL, transparent);
    }
    if (icetGetError() != ICET_NO_ERROR) r->icet_errors++;
    for (k = 0; k < T_BYTES; k++) icetGetDoublev(timer_state[k], &mine[k]);
    icetGetIntegerv(ICET_BYTES_SENT, &bytes);
    if (r->method != METHOD_CLASSIC) icetGetIntegerv(ICET_LAYER_FRAGMENTS_BLENDED, &blended);
    mine[T_BYTES] = (double)bytes;
    counted[0] = (double)bytes;
    counted[1] = (double)blended;
    counted[2] = fragments_sent();
    MPI_Reduce(mine, slowest, T_COUNT, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(counted, counted_all, 3, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    if (timed && r->bins != NULL) {
        counts_to_bins(my_bins);
        MPI_Reduce(my_bins, all_bins, 3*NUM_BINS, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        MPI_Reduce(my_bins + B_BYTES*NUM_BINS, all_bins + B_MAX*NUM_BINS, NUM_BINS,
                   MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        if (rank == 0) {
            for (k = 0; k < B_COUNT*NUM_BINS; k++) r->bins[k] += all_bins[k];
        }
    }
    if (rank != 0) return;
    if (timed) {
        r->totals[r->frames++] = slowest[T_TOTAL];
        for (k = 0; k < T_COUNT; k++) r->sum[k] += slowest[k];
        r->bytes_sum += counted_all[0];
        r->frags_sum += counted_all[1];
        r->sent_sum += counted_all[2];
    }
    if ((gt != NULL || ex != NULL) && !icetImageIsNull(image)) {
        icetImageCopyColorf(image, out, ICET_IMAGE_COLOR_RGBA_FLOAT);
        if (gt != NULL) {
            double rmse, max_err;
            scene_image_error(out, gt, pixels, &rmse, &max_err);
            r->rmse_sum += rmse;
            if (max_err > r->max_err) r->max_err = max_err;
            r->error_views++;
        }
        if (ex != NULL && r->method != METHOD_CLASSIC) check_exact(r, out, ex, pixels);
    }
}

/* Warm-up frames, then `repeat` timed ones, the first also measured. */
static void time_view(run *r, const options *o, const frame_input *in,
                      const IceTInt *order, const float *gt, const exact_ref *ex,
                      float *out, size_t pixels, int rank)
{
    static const IceTEnum depth_format[] = {
        ICET_IMAGE_DEPTH_NONE, ICET_IMAGE_DEPTH_FLOAT, ICET_IMAGE_DEPTH_FLOAT_INTERVAL };
    int f;
    icetSingleImageStrategy(icet_single_image_names()[o->si[r->si]].value);
    icetSetColorFormat(r->ubyte ? ICET_IMAGE_COLOR_RGBA_UBYTE
                                : ICET_IMAGE_COLOR_RGBA_FLOAT);
    /* Layered fragments carry depth and merge in any rank order; the
     * classic images are colour only and blend in visibility order. */
    icetSetDepthFormat(depth_format[r->method]);
    if (r->method != METHOD_CLASSIC) {
        icetDisable(ICET_ORDERED_COMPOSITE);
    } else {
        icetEnable(ICET_ORDERED_COMPOSITE);
        icetCompositeOrder(order);
    }
    for (f = 0; f < o->warmup; f++) composite_frame(r, in, 0, NULL, NULL, out, pixels, rank);
    for (f = 0; f < o->repeat; f++) {
        composite_frame(r, in, 1, f == 0 ? gt : NULL, f == 0 ? ex : NULL, out,
                        pixels, rank);
    }
    /* Late blending's format again, as every other caller expects. */
    if (r->method == METHOD_EARLY) icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);
}

/* ---- output -------------------------------------------------------------- */

static void *alloc_or_die(size_t bytes);

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static const char *const csv_header =
    "ranks,cores,oversubscribed,image,volume,zoom,band,blocks_per_rank,grid,"
    "views,repeat,frames,strategy,single_image,method,format,layers,"
    "layers_passed,layers_rendered,fragments,covered_pixels,render_s,"
    "total_ms,sd_ms,median_ms,min_ms,compress_ms,interlace_ms,merge_ms,blend_ms,collect_ms,"
    "composite_ms,bytes_max,bytes_sum,ratio_classic,rmse,max_err,icet_errors,"
    "last_frags,exact_max_err,bound_ratio,over_bound,ratio_late,frags_sent";

static const char *const rounds_header =
    "ranks,blocks_per_rank,zoom,single_image,method,format,layers,frames,tag,"
    "round,messages,bytes_sum,bytes_max_rank,fragments";

/* What a configuration shares between its rows. */
typedef struct config_info {
    int ranks, cores, blocks, grid[3], layers_rendered;
    double zoom, fragments, covered, render_s;
} config_info;

static void print_header(void)
{
    printf("%-5s %-6s %-6s %-5s %-4s %-13s %-7s %-5s %-6s %4s %9s %8s %7s"
           " %7s %7s %7s %7s %7s %7s %9s %9s %6s %9s %9s %9s %6s\n",
           "ranks", "blocks", "grid", "zoom", "lay", "single_image", "method",
           "fmt", "layers", "Lpass", "frags", "total_ms", "sd_ms", "compr",
           "inter", "merge", "blend", "collect", "comp", "MB_max", "MB_sum",
           "ratio", "rmse", "max_err", "lastfrags", "bound");
}

/* The name of a tag's bin in the rounds file (the strategy's tag family
 * and the tag, which a family may have several of), and the radix-k round
 * (-1 for anything else). */
static int bin_name(int bin, char *out, size_t size)
{
    static const struct { int first, last; const char *name; } family[] = {
        { 0x2100, 0x2140, "bswap" }, { 0x2140, 0x2180, "bswap merge" },
        { 0x2180, 0x21C0, "bswap fold" }, { 0x2200, 0x2240, "tree" },
        { 0x2340, 0x2380, "radixk tail" }, { 0x2400, 0x2500, "radixkr" },
        { 0x2500, 0x2540, "collect" } };
    const int tag = TAG_FIRST + bin;
    size_t i;
    if (bin == BIN_COLLECTIVE) { snprintf(out, size, "collective"); return -1; }
    if (bin == BIN_OTHER) { snprintf(out, size, "other"); return -1; }
    if (tag >= 0x2300 && tag < 0x2340) {
        snprintf(out, size, "radixk round %d", tag - 0x2300);
        return tag - 0x2300;
    }
    for (i = 0; i < sizeof(family)/sizeof(family[0]); i++) {
        if (tag >= family[i].first && tag < family[i].last) {
            snprintf(out, size, "%s 0x%x", family[i].name, tag);
            return -1;
        }
    }
    snprintf(out, size, "tag 0x%x", tag);
    return -1;
}

static void print_rounds(const options *o, const config_info *c, const run *r,
                         FILE *out)
{
    const double n = r->frames > 0 ? r->frames : 1;
    char mode[16], name[48];
    int b;
    if (r->method != METHOD_CLASSIC) ts_layer_mode_name(r->pad, mode, sizeof(mode));
    else snprintf(mode, sizeof(mode), "-");
    for (b = 0; b < NUM_BINS; b++) {
        int round;
        if (r->bins[B_MSGS*NUM_BINS + b] == 0.0) continue;
        round = bin_name(b, name, sizeof(name));
        fprintf(out, "%d,%d,%.3f,%s,%s,%s,%s,%d,%s,%d,%.1f,%.0f,%.0f,%.0f\n", c->ranks,
                c->blocks, c->zoom, icet_single_image_names()[o->si[r->si]].name,
                method_name[r->method], r->ubyte ? "ubyte" : "float", mode,
                r->frames, name, round, r->bins[B_MSGS*NUM_BINS + b]/n,
                r->bins[B_BYTES*NUM_BINS + b]/n, r->bins[B_MAX*NUM_BINS + b]/n,
                r->bins[B_FRAGS*NUM_BINS + b]/n);
    }
}

static void print_row(const options *o, const config_info *c, const run *r,
                      double classic_total, double late_total, FILE *csv)
{
    const double ms = 1000.0, n = r->frames > 0 ? r->frames : 1;
    const double mean = r->sum[T_TOTAL]/n;
    const char *si = icet_single_image_names()[o->si[r->si]].name;
    const char *method = method_name[r->method];
    const char *fmt = r->ubyte ? "ubyte" : "float";
    double sd = 0.0, ratio = classic_total > 0.0 ? mean/classic_total : 0.0;
    double ratio_late = r->method == METHOD_EARLY && late_total > 0.0
                        ? mean/late_total : NAN;
    double rmse = r->error_views ? r->rmse_sum/r->error_views : NAN;
    double max_err = r->error_views ? r->max_err : NAN;
    double exact = r->exact_views ? r->exact_max : NAN;
    double bound = r->exact_views ? r->bound_ratio : NAN;
    long long over = r->exact_views ? r->over_bound : -1;
    char grid[32], mode[16];
    double *sorted = alloc_or_die(sizeof(double)*(size_t)(r->frames + 1));
    double median = 0.0, least = 0.0;
    int f, m = r->frames;
    if (r->method != METHOD_CLASSIC) ts_layer_mode_name(r->pad, mode, sizeof(mode));
    else snprintf(mode, sizeof(mode), "-");
    for (f = 0; f < r->frames; f++) sd += (r->totals[f] - mean)*(r->totals[f] - mean);
    sd = r->frames > 1 ? sqrt(sd/(r->frames - 1)) : 0.0;
    /* Median and minimum resist the noise of a shared machine. */
    memcpy(sorted, r->totals, sizeof(double)*(size_t)m);
    qsort(sorted, (size_t)m, sizeof(double), cmp_double);
    if (m > 0) {
        median = m % 2 ? sorted[m/2] : 0.5*(sorted[m/2 - 1] + sorted[m/2]);
        least = sorted[0];
    }
    free(sorted);
    snprintf(grid, sizeof(grid), "%dx%dx%d", c->grid[0], c->grid[1], c->grid[2]);
    printf("%-5d %-6d %-6s %-5.2f %-4d %-13s %-7s %-5s %-6s %4d %9.0f %8.2f %7.2f"
           " %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %9.2f %9.2f %6.2f %9.3g %9.3g %9.0f %6.3f\n",
           c->ranks, c->blocks, grid, c->zoom, c->layers_rendered, si, method,
           fmt, mode, r->layers_passed, c->fragments, ms*mean, ms*sd,
           ms*r->sum[T_COMPRESS]/n, ms*r->sum[T_INTERLACE]/n,
           ms*r->sum[T_MERGE]/n, ms*r->sum[T_BLEND]/n, ms*r->sum[T_COLLECT]/n,
           ms*r->sum[T_COMPOSITE]/n, r->sum[T_BYTES]/n/1e6,
           r->bytes_sum/n/1e6, ratio, rmse, max_err, r->frags_sum/n, bound);
    if (csv == NULL) return;
    fprintf(csv, "%d,%d,%d,%dx%d,%dx%dx%d,%.3f,%.3f:%.3f,%d,%s,%d,%d,%d,"
            "sequential,%s,%s,%s,%s,%d,%d,%.0f,%.0f,%.3f,"
            "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.0f,%.0f,%.4f,%.6g,%.6g,%d,"
            "%.0f,%.6g,%.6g,%lld,%.4f,%.0f\n",
            c->ranks, c->cores, c->ranks > c->cores, o->width, o->height,
            o->vol[0], o->vol[1], o->vol[2], c->zoom, o->band_lo, o->band_hi,
            c->blocks, grid, o->views, o->repeat, r->frames, si, method, fmt,
            mode, r->layers_passed, c->layers_rendered, c->fragments,
            c->covered, c->render_s, ms*mean, ms*sd, ms*median, ms*least,
            ms*r->sum[T_COMPRESS]/n,
            ms*r->sum[T_INTERLACE]/n, ms*r->sum[T_MERGE]/n,
            ms*r->sum[T_BLEND]/n, ms*r->sum[T_COLLECT]/n,
            ms*r->sum[T_COMPOSITE]/n, r->sum[T_BYTES]/n, r->bytes_sum/n,
            ratio, rmse, max_err, r->icet_errors, r->frags_sum/n, exact, bound,
            over, ratio_late, r->sent_sum/n);
}

/* ---- the scene ----------------------------------------------------------- */

static void *alloc_or_die(size_t bytes)
{
    void *p = malloc(bytes > 0 ? bytes : 1);
    if (p == NULL) {
        fprintf(stderr, "layered_timing: out of memory (%zu bytes)\n", bytes);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return p;
}

/* Ground truth of every view on rank 0: view v is rendered whole by rank
 * v mod ranks, so the renders run in parallel. */
static float **ground_truths(const options *o, const scene_volume_params *vp,
                             const scene_camera *cams, const scene_tf *tf,
                             int rank, int ranks, int threads)
{
    const size_t pixels = (size_t)o->width*(size_t)o->height;
    float **gt = calloc((size_t)o->views, sizeof(float *));
    scene_domain whole;
    int v;
    if (gt == NULL || scene_domain_whole(vp, &whole)) MPI_Abort(MPI_COMM_WORLD, 1);
    for (v = 0; v < o->views; v++) {
        if (v % ranks != rank) continue;
        gt[v] = alloc_or_die(pixels*4*sizeof(float));
        if (scene_render_flat(&whole, &cams[v], tf, threads, gt[v], NULL, NULL)) {
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
    scene_domain_free(&whole);
    for (v = 0; v < o->views; v++) {
        int owner = v % ranks;
        if (owner == 0) continue;
        if (rank == owner) {
            MPI_Send(gt[v], (int)(pixels*4), MPI_FLOAT, 0, v, MPI_COMM_WORLD);
            free(gt[v]);
            gt[v] = NULL;
        } else if (rank == 0) {
            gt[v] = alloc_or_die(pixels*4*sizeof(float));
            MPI_Recv(gt[v], (int)(pixels*4), MPI_FLOAT, owner, v, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
        }
    }
    return gt;
}

static void free_ground_truths(float **gt, int views)
{
    int v;
    if (gt == NULL) return;
    for (v = 0; v < views; v++) free(gt[v]);
    free(gt);
}

/* Renders view v of this rank's blocks; fills the shared counts (summed
 * over ranks on rank 0, layers and render time as maxima). */
static void render_view(const scene_domain *dom, const scene_camera *cam,
                        const scene_tf *tf, int threads, scene_layered *img,
                        config_info *c, int rank)
{
    const size_t pixels = (size_t)cam->width*(size_t)cam->height;
    scene_render_stats st;
    long long mine[2], all[2] = { 0, 0 };
    unsigned char *mask = alloc_or_die(pixels), *union_mask = NULL;
    double seconds = 0.0;
    int layers = 0;
    size_t p;
    if (scene_render_layered(dom, cam, tf, threads, img, &st)) {
        fprintf(stderr, "layered_timing: rank %d: render failed\n", rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    ts_count_fragments(img, &mine[0], &mine[1]);
    for (p = 0; p < pixels; p++) {
        mask[p] = img->num_layers > 0
                  && img->color[p*(size_t)img->num_layers*4 + 3] != 0.0f;
    }
    if (rank == 0) union_mask = alloc_or_die(pixels);
    MPI_Reduce(mask, union_mask, (int)pixels, MPI_UNSIGNED_CHAR, MPI_MAX, 0,
               MPI_COMM_WORLD);
    MPI_Reduce(mine, all, 2, MPI_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(&img->num_layers, &layers, 1, MPI_INT, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(&st.seconds, &seconds, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Bcast(&layers, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        long long covered = 0;
        for (p = 0; p < pixels; p++) covered += union_mask[p];
        c->fragments += (double)all[0];
        c->covered += (double)covered;
        c->render_s += seconds;
    }
    if (layers > c->layers_rendered) c->layers_rendered = layers;
    free(mask);
    free(union_mask);
}

/* Every rank's active fragments of the view gathered on rank 0 and their
 * exact composites: float into fl, byte fragments into ub (each only when
 * its rgba is not NULL already allocated by the caller, rank 0). */
static void exact_references(const scene_layered *img, int rank, int ranks,
                             exact_ref *fl, exact_ref *ub)
{
    const size_t pixels = (size_t)img->width*(size_t)img->height;
    const size_t L = (size_t)img->num_layers;
    const size_t chunk = (size_t)1 << 26;      /* floats a message */
    unsigned char *mine = alloc_or_die(pixels), *all = NULL;
    size_t *offset = NULL, *cursor = NULL, p, l, own = 0, total = 0, i;
    float *pack, *frag = NULL;
    int r;
    for (p = 0; p < pixels; p++) {
        for (l = 0; l < L && img->color[(p*L + l)*4 + 3] != 0.0f; l++) {}
        if (l > 255) {
            fprintf(stderr, "layered_timing: more than 255 fragments in a pixel\n");
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        mine[p] = (unsigned char)l;
        own += l;
    }
    pack = alloc_or_die(sizeof(float)*5*(own > 0 ? own : 1));
    for (p = 0, i = 0; p < pixels; p++) {
        for (l = 0; l < mine[p]; l++, i++) {
            memcpy(pack + 5*i, img->color + (p*L + l)*4, sizeof(float)*4);
            pack[5*i + 4] = img->depth[p*L + l];
        }
    }
    if (rank == 0) all = alloc_or_die(pixels*(size_t)ranks);
    MPI_Gather(mine, (int)pixels, MPI_UNSIGNED_CHAR, all, (int)pixels,
               MPI_UNSIGNED_CHAR, 0, MPI_COMM_WORLD);
    if (rank != 0) {
        for (i = 0; i < 5*own; i += chunk) {
            size_t n = 5*own - i < chunk ? 5*own - i : chunk;
            MPI_Send(pack + i, (int)n, MPI_FLOAT, 0, 77, MPI_COMM_WORLD);
        }
        free(pack);
        free(mine);
        return;
    }
    offset = alloc_or_die(sizeof(size_t)*(pixels + 1));
    cursor = alloc_or_die(sizeof(size_t)*pixels);
    offset[0] = 0;
    for (p = 0; p < pixels; p++) {
        size_t n = 0;
        for (r = 0; r < ranks; r++) n += all[(size_t)r*pixels + p];
        offset[p + 1] = offset[p] + n;
        cursor[p] = offset[p];
    }
    total = offset[pixels];
    frag = alloc_or_die(sizeof(float)*5*(total > 0 ? total : 1));
    for (r = 0; r < ranks; r++) {
        const unsigned char *cnt = all + (size_t)r*pixels;
        float *src = pack;
        size_t theirs = 0;
        for (p = 0; p < pixels; p++) theirs += cnt[p];
        if (r > 0) {
            free(pack);
            pack = src = alloc_or_die(sizeof(float)*5*(theirs > 0 ? theirs : 1));
            for (i = 0; i < 5*theirs; i += chunk) {
                size_t n = 5*theirs - i < chunk ? 5*theirs - i : chunk;
                MPI_Recv(pack + i, (int)n, MPI_FLOAT, r, 77, MPI_COMM_WORLD,
                         MPI_STATUS_IGNORE);
            }
        }
        for (p = 0, i = 0; p < pixels; p++) {
            memcpy(frag + 5*cursor[p], src + 5*i, sizeof(float)*5*cnt[p]);
            cursor[p] += cnt[p];
            i += cnt[p];
        }
    }
    if (fl->rgba != NULL) ts_exact_composite(offset, frag, pixels, 0, fl->rgba, fl->count);
    if (ub->rgba != NULL) ts_exact_composite(offset, frag, pixels, 1, ub->rgba, ub->count);
    free(frag);
    free(offset);
    free(cursor);
    free(all);
    free(pack);
    free(mine);
}

/* ---- one configuration --------------------------------------------------- */

/* Runs of a (format, strategy): classic, then per layer mode late and
 * early. */
static int run_index(const options *o, int format, int si, int slot)
{
    return (format*o->num_si + si)*(1 + 2*o->num_pad) + slot;
}

static int slot_of(int method, int mode)
{
    return method == METHOD_CLASSIC ? 0 : 1 + 2*mode + (method == METHOD_EARLY);
}

/* The inputs of one layer mode of one view and format: late blending's
 * (fronts) and early blending's (intervals), each only if its method runs. */
typedef struct mode_inputs {
    frame_input late, early;
    scene_layered padded;
    unsigned char *ub_color;
    float *ub_depth, *ub_intervals, *intervals;
} mode_inputs;

static void make_inputs(const options *o, const scene_layered *img, int want,
                        int ubyte, mode_inputs *m)
{
    const scene_layered *src = img;
    const int late = (o->methods & M_LATE) != 0, early = (o->methods & M_EARLY) != 0;
    memset(m, 0, sizeof(*m));
    m->late.layers = m->early.layers = want;
    if (!late && !early) return;
    if (ubyte) {
        if (ts_layered_to_ubyte(img, want, &m->ub_color, late ? &m->ub_depth : NULL,
                                early ? &m->ub_intervals : NULL)) {
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        m->late.color = m->early.color = m->ub_color;
        m->late.depth = m->ub_depth;
        m->early.depth = m->ub_intervals;
        return;
    }
    if (want > img->num_layers) {
        if (ts_pad_layers(img, want, &m->padded)) MPI_Abort(MPI_COMM_WORLD, 1);
        src = &m->padded;
    }
    m->late.color = m->early.color = src->color;
    m->late.depth = src->depth;
    if (early && want > 0) {
        m->intervals = alloc_or_die(sizeof(float)*2*(size_t)img->width
                                    *(size_t)img->height*(size_t)want);
        if (scene_layered_intervals(src, m->intervals)) {
            fprintf(stderr, "layered_timing: the image has no exit depths\n");
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
    m->early.depth = m->intervals;
}

static void free_inputs(mode_inputs *m)
{
    free(m->ub_color);
    free(m->ub_depth);
    free(m->ub_intervals);
    free(m->intervals);
    scene_layered_free(&m->padded);
}

/* Times every run of one (zoom, blocks per rank) over all views. */
static void run_config(const options *o, const scene_volume_params *vp,
                       const scene_tf *tf, const scene_camera *cams,
                       float *const *gt, int blocks, double zoom, int rank,
                       int ranks, int cores, int threads, FILE *csv, FILE *rounds)
{
    const size_t pixels = (size_t)o->width*(size_t)o->height;
    const int num_runs = o->num_formats*o->num_si*(1 + 2*o->num_pad);
    int want_float = 0, want_ubyte = 0;
    config_info c;
    scene_decomp dec;
    scene_domain dom;
    run *runs = calloc((size_t)num_runs, sizeof(run));
    float *flat = alloc_or_die(pixels*4*sizeof(float));
    float *out = rank == 0 ? alloc_or_die(pixels*4*sizeof(float)) : NULL;
    unsigned char *flat_ub = alloc_or_die(pixels*4);
    IceTInt *order = alloc_or_die(sizeof(IceTInt)*(size_t)ranks);
    int *iorder = alloc_or_die(sizeof(int)*(size_t)ranks);
    exact_ref ex_f = { NULL, NULL }, ex_u = { NULL, NULL };
    int v, f, s, k, i, mth;

    memset(&c, 0, sizeof(c));
    c.ranks = ranks;
    c.cores = cores;
    c.blocks = blocks;
    c.zoom = zoom;
    if (runs == NULL) MPI_Abort(MPI_COMM_WORLD, 1);
    if (ts_choose_grid(ranks, blocks, vp->dim, c.grid)) {
        if (rank == 0) {
            printf("# skipped: no balanced block grid for %d ranks x %d blocks"
                   " in a %dx%dx%d volume\n", ranks, blocks, vp->dim[0],
                   vp->dim[1], vp->dim[2]);
        }
        free(runs); free(flat); free(out); free(flat_ub); free(order); free(iorder);
        return;
    }
    if (scene_decomp_create(vp->dim, c.grid, ranks, SCENE_ASSIGN_DIAGONAL,
                            o->seed, &dec)
        || scene_domain_for_rank(vp, &dec, rank, &dom)) {
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    for (f = 0; f < o->num_formats; f++) {
        for (s = 0; s < o->num_si; s++) {
            if (f > 0 && !o->all_formats[s]) continue;
            if (o->ubyte[f]) want_ubyte = 1;
            else want_float = 1;
            for (i = 0; i < 1 + 2*o->num_pad; i++) {
                run *r = &runs[run_index(o, f, s, i)];
                r->si = s;
                r->ubyte = o->ubyte[f];
                r->method = i == 0 ? METHOD_CLASSIC : i % 2 ? METHOD_LATE : METHOD_EARLY;
                r->pad = i > 0 ? o->pad[(i - 1)/2] : 0;
                r->totals = alloc_or_die(sizeof(double)*(size_t)(o->views*o->repeat));
                r->layers_passed = r->method == METHOD_CLASSIC ? 1 : 0;
                if (o->rounds != NULL) {
                    r->bins = calloc((size_t)(B_COUNT*NUM_BINS), sizeof(double));
                    if (r->bins == NULL) MPI_Abort(MPI_COMM_WORLD, 1);
                }
            }
        }
    }
    if (o->accuracy && rank == 0 && (o->methods & (M_LATE | M_EARLY))) {
        if (want_float) {
            ex_f.rgba = alloc_or_die(sizeof(double)*4*pixels);
            ex_f.count = alloc_or_die(sizeof(int)*pixels);
        }
        if (want_ubyte) {
            ex_u.rgba = alloc_or_die(sizeof(double)*4*pixels);
            ex_u.count = alloc_or_die(sizeof(int)*pixels);
        }
    }

    for (v = 0; v < o->views; v++) {
        scene_layered img;
        render_view(&dom, &cams[v], tf, threads, &img, &c, rank);
        if (o->accuracy && (o->methods & (M_LATE | M_EARLY))) {
            exact_references(&img, rank, ranks, &ex_f, &ex_u);
        }
        memset(flat, 0, pixels*4*sizeof(float));
        if (img.num_layers > 0) scene_layered_flatten(&img, flat, NULL);
        ts_rgba_to_ubyte(flat, pixels, flat_ub);
        scene_rank_order(&dec, &cams[v], iorder);
        for (i = 0; i < ranks; i++) order[i] = iorder[i];
        for (f = 0; f < o->num_formats; f++) {
            const exact_ref *ex = rank != 0 || !o->accuracy ? NULL
                                  : o->ubyte[f] ? &ex_u : &ex_f;
            frame_input classic;
            int used = 0;
            for (s = 0; s < o->num_si; s++) used |= f == 0 || o->all_formats[s];
            if (!used) continue;
            if (ex != NULL && ex->rgba == NULL) ex = NULL;
            classic.color = o->ubyte[f] ? (const void *)flat_ub : (const void *)flat;
            classic.depth = NULL;
            classic.layers = 0;
            for (k = 0; k < o->num_pad; k++) {
                mode_inputs in;
                int passed = 0, want;
                want = o->pad[k] == PAD_BLOCKS ? blocks : img.num_layers + o->pad[k];
                if (want < img.num_layers) want = img.num_layers;
                make_inputs(o, &img, want, o->ubyte[f], &in);
                MPI_Allreduce(&want, &passed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
                for (s = 0; s < o->num_si; s++) {
                    const float *truth = o->accuracy && rank == 0 ? gt[v] : NULL;
                    if (f > 0 && !o->all_formats[s]) continue;
                    /* Classic right before layered: same machine state. */
                    if (k == 0 && (o->methods & M_CLASSIC)) {
                        time_view(&runs[run_index(o, f, s, 0)], o, &classic, order,
                                  truth, NULL, out, pixels, rank);
                    }
                    /* Late and early alternate which goes first. */
                    for (i = 0; i < 2; i++) {
                        run *rl;
                        mth = (i + v) % 2 == 0 ? METHOD_LATE : METHOD_EARLY;
                        if (!(o->methods & (mth == METHOD_LATE ? M_LATE : M_EARLY))) continue;
                        rl = &runs[run_index(o, f, s, slot_of(mth, k))];
                        time_view(rl, o, mth == METHOD_LATE ? &in.late : &in.early,
                                  order, truth, ex, out, pixels, rank);
                        if (passed > rl->layers_passed) rl->layers_passed = passed;
                    }
                }
                free_inputs(&in);
            }
        }
        scene_layered_free(&img);
    }

    if (rank == 0) {
        c.fragments /= o->views;
        c.covered /= o->views;
        c.render_s /= o->views;
        printf("# %d ranks, %d blocks per rank (grid %dx%dx%d, diagonal), zoom %.2f:"
               " up to %d layers rendered, %.0f fragments, %.0f covered pixels,"
               " render %.2f s per view (slowest rank)\n", ranks, blocks,
               c.grid[0], c.grid[1], c.grid[2], zoom, c.layers_rendered,
               c.fragments, c.covered, c.render_s);
        for (i = 0; i < num_runs; i++) {
            if (runs[i].icet_errors > 0) {
                printf("# IceT raised errors in %d frames of the next rows\n",
                       runs[i].icet_errors);
                break;
            }
        }
        for (i = 0; i < num_runs; i++) {
            const int per = 1 + 2*o->num_pad, first = i - i % per;
            const run *base = &runs[first];
            const run *late = runs[i].method == METHOD_EARLY ? &runs[i - 1] : NULL;
            double classic_total = base->frames ? base->sum[T_TOTAL]/base->frames : 0.0;
            double late_total = late && late->frames ? late->sum[T_TOTAL]/late->frames : 0.0;
            if (runs[i].frames == 0) continue;
            print_row(o, &c, &runs[i], classic_total, late_total, csv);
            if (rounds != NULL && runs[i].bins != NULL) print_rounds(o, &c, &runs[i], rounds);
        }
        if (csv != NULL) fflush(csv);
        if (rounds != NULL) fflush(rounds);
        fflush(stdout);
    }
    for (i = 0; i < num_runs; i++) {
        free(runs[i].totals);
        free(runs[i].bins);
    }
    free(runs);
    free(ex_f.rgba); free(ex_f.count); free(ex_u.rgba); free(ex_u.count);
    scene_domain_free(&dom);
    scene_decomp_free(&dec);
    free(flat); free(out); free(flat_ub); free(order); free(iorder);
}

/* ---- main ---------------------------------------------------------------- */

int main(int argc, char **argv)
{
    options o;
    scene_volume_params vp;
    scene_tf tf;
    scene_camera *cams;
    IceTCommunicator world;
    IceTContext context;
    FILE *csv = NULL, *rounds = NULL;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    int rank, ranks, cores, threads, z, b, v;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    cores = ncpu > 0 ? (int)ncpu : 1;
    if (ts_parse_options(argc, argv, &o)) {
        if (rank == 0) ts_usage(argv[0]);
        MPI_Finalize();
        return 2;
    }
    scene_volume_params_default(&vp);
    memcpy(vp.dim, o.vol, sizeof(vp.dim));
    vp.seed = o.seed;
    vp.mix_width = o.mix;
    if (scene_volume_params_check(&vp) || scene_tf_default(&tf, o.step, o.opacity)) {
        if (rank == 0) fprintf(stderr, "layered_timing: bad volume, step or opacity\n");
        MPI_Finalize();
        return 2;
    }
    ts_tf_band(&tf, o.band_lo, o.band_hi);
    /* Ranks share the cores; one render thread each unless some are left. */
    threads = o.threads > 0 ? o.threads : (cores > ranks ? cores/ranks : 1);
    cams = alloc_or_die(sizeof(scene_camera)*(size_t)o.views);

    /* Every send is counted by tag: bytes and messages (count_comm.h),
     * fragments of layered images (fragment_comm.h); the context works on
     * a duplicate, which counts into the same tables. */
    world = cc_wrap(fc_wrap(icetCreateMPICommunicator(MPI_COMM_WORLD), &frag_counts),
                    &comm_counts);
    if (world == NULL) MPI_Abort(MPI_COMM_WORLD, 1);
    context = icetCreateContext(world);
    world->Destroy(world);
    icetResetTiles();
    icetAddTile(0, 0, o.width, o.height, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetCompositeMode(ICET_COMPOSITE_MODE_BLEND); /* both methods, every run */

    if (rank == 0) {
        if (o.csv != NULL) {
            csv = fopen(o.csv, "a");
            if (csv == NULL) fprintf(stderr, "layered_timing: cannot open %s\n", o.csv);
            else if (ftell(csv) == 0) fprintf(csv, "%s\n", csv_header);
        }
        if (o.rounds != NULL) {
            rounds = fopen(o.rounds, "a");
            if (rounds == NULL) fprintf(stderr, "layered_timing: cannot open %s\n", o.rounds);
            else if (ftell(rounds) == 0) fprintf(rounds, "%s\n", rounds_header);
        }
        if (!o.quiet) {
            printf("# layered_timing: %d ranks on %d cores%s; image %dx%d, volume"
                   " %dx%dx%d (mix %.2f, seed %llu), step %.2f, opacity %.2f, band"
                   " %.2f:%.2f\n", ranks, cores,
                   ranks > cores ? " (OVERSUBSCRIBED: ranks time-share cores)" : "",
                   o.width, o.height, o.vol[0], o.vol[1], o.vol[2], o.mix, o.seed,
                   o.step, o.opacity, o.band_lo, o.band_hi);
            printf("# each configuration: %d orbit views rendered once (azimuth %.0f +"
                   " k*%.0f deg, elevation %.0f), each composited %d times after %d"
                   " warm-up frames; strategy sequential, one tile\n", o.views,
                   o.azimuth, 360.0/o.views, o.elevation, o.repeat, o.warmup);
            printf("# times in ms: total = slowest rank's ICET_TOTAL_DRAW_TIME, mean"
                   " and sd over frames; phases = mean of the largest over ranks;"
                   " MB_max/MB_sum = ICET_BYTES_SENT largest/summed over ranks\n");
            printf("# classic: per-rank pre-blended image, ordered BLEND by block-centroid"
                   " distance, no depth; layered: late blending (DEPTH_FLOAT); early:"
                   " early blending (DEPTH_FLOAT_INTERVAL, {front, back}); ratio = total"
                   " / classic total (same format and strategy); error vs. single-rank"
                   " render of the whole volume\n");
            printf("# lastfrags = ICET_LAYER_FRAGMENTS_BLENDED summed over ranks, mean"
                   " over frames; bound = largest |composite - exact double blend| /"
                   " bound over pixels (float n*2^-21, ubyte late 0.5/255, early"
                   " (n-0.5)/255, + 1e-6; n = the pixel's fragments on all ranks);"
                   " <= 1 is within the bound\n");
            print_header();
        } else if (ranks > cores) {
            printf("# note: %d ranks on %d cores: oversubscribed\n", ranks, cores);
        }
        fflush(stdout);
    }

    for (z = 0; z < o.num_zoom; z++) {
        float **gt = NULL;
        for (v = 0; v < o.views; v++) {
            if (scene_camera_orbit(&cams[v], vp.dim, o.width, o.height,
                                   o.azimuth + 360.0*v/o.views, o.elevation,
                                   o.distance, 1)
                || scene_camera_zoom(&cams[v], o.zoom[z])) {
                if (rank == 0) fprintf(stderr, "layered_timing: bad camera\n");
                MPI_Abort(MPI_COMM_WORLD, 2);
            }
        }
        if (o.accuracy) {
            int gt_threads = cores/(ranks < o.views ? ranks : o.views);
            gt = ground_truths(&o, &vp, cams, &tf, rank, ranks,
                               gt_threads > 0 ? gt_threads : 1);
        }
        for (b = 0; b < o.num_blocks; b++) {
            run_config(&o, &vp, &tf, cams, gt, o.blocks[b], o.zoom[z], rank, ranks,
                       cores, threads, csv, rounds);
        }
        free_ground_truths(gt, o.views);
    }

    if (csv != NULL) fclose(csv);
    if (rounds != NULL) fclose(rounds);
    free(cams);
    icetDestroyContext(context);
    MPI_Finalize();
    return 0;
}
