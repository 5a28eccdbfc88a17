/* layered_timing.c - compositing time of the scene's layered images
 * (icetCompositeLayeredImage) beside the classic baseline
 * (icetCompositeImage of per-rank pre-blended images, ranks in visibility
 * order by block-centroid distance, ordered BLEND), in one process.
 *
 * For every zoom and every blocks-per-rank count: the volume is cut into
 * ranks*blocks blocks (diagonal assignment, so a rank's blocks never share
 * a face), every rank ray-casts its blocks from `views` cameras spaced
 * over a 360 degree orbit, and each view is composited `repeat` times
 * (after `warmup` untimed frames) for every single-image strategy, colour
 * format and layer count asked for.  Rendering is done once per view,
 * not per frame (it costs seconds, compositing milliseconds).
 *
 * A frame's time is the slowest rank's ICET_TOTAL_DRAW_TIME; phases are
 * each the largest over ranks; rows give mean and sample deviation over
 * all frames of every view.  Bytes: the largest and the sum over ranks of
 * ICET_BYTES_SENT.  Error: the composite on rank 0 against a single-rank
 * render of the whole volume (RMSE and largest difference over RGBA,
 * premultiplied, no background), mean RMSE and largest error over views.
 *
 *   mpiexec -n 4 layered_timing [-size WxH] [-volume N|XxYxZ]
 *       [-blocks 1,2,4,8,16] [-si radixk,bswap,tree,radixkr,automatic,
 *       bswap-folding] [-formats float,ubyte] [-layers tight,blocks,+8]
 *       [-formats-si radixk] [-zoom 1.2,2]
 *       [-views V] [-repeat R] [-warmup W] [-band LO:HI] [-opacity A]
 *       [-step S] [-mix F] [-seed S] [-azimuth DEG] [-elevation DEG]
 *       [-distance R] [-threads T] [-no-accuracy] [-csv FILE] [-q]
 *
 * -layers says how many layers each rank passes: `tight` the count its
 * ray caster needed (the most of its blocks one ray crosses), `blocks` one
 * per block it owns (as the seed paper's figure; at least the tight
 * count), `+K` the tight count and K empty layers.  -formats-si names
 * the strategies that run every format of -formats (default: all); the
 * others run the first format only.  Output: '#' lines describe the run, then
 * a header and one row per (zoom, blocks, strategy, method, format, layers);
 * -q leaves out the '#' lines and the header, -csv appends rows to FILE
 * (with a header line if FILE is new or empty).
 */

#define _POSIX_C_SOURCE 200809L

#include <IceT.h>
#include <IceTMPI.h>

#include "compare.h"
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

/* One row of the table: a method (classic, or layered in a layer mode) in
 * one format with one single-image strategy. */
typedef struct run {
    int si, ubyte, layered, pad;
    double *totals;                /* per timed frame (rank 0) */
    int frames;
    double sum[T_COUNT], bytes_sum, rmse_sum, max_err;
    int error_views, icet_errors, layers_passed;
} run;

/* ---- compositing --------------------------------------------------------- */

/* What one rank hands to IceT for one method and format. */
typedef struct frame_input {
    const void *color;
    const float *depth;
    int layers;
} frame_input;

/* Composites one frame; on rank 0 records it (timed) and its error
 * against gt (when given; out is scratch for the composite). */
static void composite_frame(run *r, const frame_input *in, int timed,
                            const float *gt, float *out, size_t pixels,
                            int rank)
{
    static const IceTFloat transparent[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    double mine[T_COUNT], slowest[T_COUNT], bytes_all = 0.0;
    IceTImage image;
    IceTInt bytes = 0;
    int k;

    MPI_Barrier(MPI_COMM_WORLD);
    if (r->layered) {
        image = icetCompositeLayeredImage(in->color, in->depth, in->layers,
                                          NULL, NULL, NULL, transparent);
    } else {
        image = icetCompositeImage(in->color, NULL, NULL, NULL, NULL, transparent);
    }
    if (icetGetError() != ICET_NO_ERROR) r->icet_errors++;
    for (k = 0; k < T_BYTES; k++) icetGetDoublev(timer_state[k], &mine[k]);
    icetGetIntegerv(ICET_BYTES_SENT, &bytes);
    mine[T_BYTES] = (double)bytes;
    MPI_Reduce(mine, slowest, T_COUNT, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(&mine[T_BYTES], &bytes_all, 1, MPI_DOUBLE, MPI_SUM, 0,
               MPI_COMM_WORLD);
    if (rank != 0) return;
    if (timed) {
        r->totals[r->frames++] = slowest[T_TOTAL];
        for (k = 0; k < T_COUNT; k++) r->sum[k] += slowest[k];
        r->bytes_sum += bytes_all;
    }
    if (gt != NULL && !icetImageIsNull(image)) {
        double rmse, max_err;
        icetImageCopyColorf(image, out, ICET_IMAGE_COLOR_RGBA_FLOAT);
        scene_image_error(out, gt, pixels, &rmse, &max_err);
        r->rmse_sum += rmse;
        if (max_err > r->max_err) r->max_err = max_err;
        r->error_views++;
    }
}

/* Warm-up frames, then `repeat` timed ones, the first also measured. */
static void time_view(run *r, const options *o, const frame_input *in,
                      const IceTInt *order, const float *gt, float *out,
                      size_t pixels, int rank)
{
    int f;
    icetSingleImageStrategy(icet_single_image_names()[o->si[r->si]].value);
    icetSetColorFormat(r->ubyte ? ICET_IMAGE_COLOR_RGBA_UBYTE
                                : ICET_IMAGE_COLOR_RGBA_FLOAT);
    /* Layered fragments carry depth and merge in any rank order; the
     * classic images are colour only and blend in visibility order. */
    icetSetDepthFormat(r->layered ? ICET_IMAGE_DEPTH_FLOAT : ICET_IMAGE_DEPTH_NONE);
    if (r->layered) {
        icetDisable(ICET_ORDERED_COMPOSITE);
    } else {
        icetEnable(ICET_ORDERED_COMPOSITE);
        icetCompositeOrder(order);
    }
    for (f = 0; f < o->warmup; f++) composite_frame(r, in, 0, NULL, out, pixels, rank);
    for (f = 0; f < o->repeat; f++) {
        composite_frame(r, in, 1, f == 0 ? gt : NULL, out, pixels, rank);
    }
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
    "composite_ms,bytes_max,bytes_sum,ratio_classic,rmse,max_err,icet_errors";

/* What a configuration shares between its rows. */
typedef struct config_info {
    int ranks, cores, blocks, grid[3], layers_rendered;
    double zoom, fragments, covered, render_s;
} config_info;

static void print_header(void)
{
    printf("%-5s %-6s %-6s %-5s %-4s %-13s %-7s %-5s %-6s %4s %9s %8s %7s"
           " %7s %7s %7s %7s %7s %7s %9s %9s %6s %9s %9s\n",
           "ranks", "blocks", "grid", "zoom", "lay", "single_image", "method",
           "fmt", "layers", "Lpass", "frags", "total_ms", "sd_ms", "compr",
           "inter", "merge", "blend", "collect", "comp", "MB_max", "MB_sum",
           "ratio", "rmse", "max_err");
}

static void print_row(const options *o, const config_info *c, const run *r,
                      double classic_total, FILE *csv)
{
    const double ms = 1000.0, n = r->frames > 0 ? r->frames : 1;
    const double mean = r->sum[T_TOTAL]/n;
    const char *si = icet_single_image_names()[o->si[r->si]].name;
    const char *method = r->layered ? "layered" : "classic";
    const char *fmt = r->ubyte ? "ubyte" : "float";
    double sd = 0.0, ratio = classic_total > 0.0 ? mean/classic_total : 0.0;
    double rmse = r->error_views ? r->rmse_sum/r->error_views : NAN;
    double max_err = r->error_views ? r->max_err : NAN;
    char grid[32], mode[16];
    double *sorted = alloc_or_die(sizeof(double)*(size_t)(r->frames + 1));
    double median = 0.0, least = 0.0;
    int f, m = r->frames;
    if (r->layered) ts_layer_mode_name(r->pad, mode, sizeof(mode));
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
           " %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %9.2f %9.2f %6.2f %9.3g %9.3g\n",
           c->ranks, c->blocks, grid, c->zoom, c->layers_rendered, si, method,
           fmt, mode, r->layers_passed, c->fragments, ms*mean, ms*sd,
           ms*r->sum[T_COMPRESS]/n, ms*r->sum[T_INTERLACE]/n,
           ms*r->sum[T_MERGE]/n, ms*r->sum[T_BLEND]/n, ms*r->sum[T_COLLECT]/n,
           ms*r->sum[T_COMPOSITE]/n, r->sum[T_BYTES]/n/1e6,
           r->bytes_sum/n/1e6, ratio, rmse, max_err);
    if (csv == NULL) return;
    fprintf(csv, "%d,%d,%d,%dx%d,%dx%dx%d,%.3f,%.3f:%.3f,%d,%s,%d,%d,%d,"
            "sequential,%s,%s,%s,%s,%d,%d,%.0f,%.0f,%.3f,"
            "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.0f,%.0f,%.4f,%.6g,%.6g,%d\n",
            c->ranks, c->cores, c->ranks > c->cores, o->width, o->height,
            o->vol[0], o->vol[1], o->vol[2], c->zoom, o->band_lo, o->band_hi,
            c->blocks, grid, o->views, o->repeat, r->frames, si, method, fmt,
            mode, r->layers_passed, c->layers_rendered, c->fragments,
            c->covered, c->render_s, ms*mean, ms*sd, ms*median, ms*least,
            ms*r->sum[T_COMPRESS]/n,
            ms*r->sum[T_INTERLACE]/n, ms*r->sum[T_MERGE]/n,
            ms*r->sum[T_BLEND]/n, ms*r->sum[T_COLLECT]/n,
            ms*r->sum[T_COMPOSITE]/n, r->sum[T_BYTES]/n, r->bytes_sum/n,
            ratio, rmse, max_err, r->icet_errors);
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

/* ---- one configuration --------------------------------------------------- */

static int run_index(const options *o, int format, int si, int method)
{
    return (format*o->num_si + si)*(1 + o->num_pad) + method;
}

/* Times every run of one (zoom, blocks per rank) over all views. */
static void run_config(const options *o, const scene_volume_params *vp,
                       const scene_tf *tf, const scene_camera *cams,
                       float *const *gt, int blocks, double zoom, int rank,
                       int ranks, int cores, int threads, FILE *csv)
{
    const size_t pixels = (size_t)o->width*(size_t)o->height;
    const int num_runs = o->num_formats*o->num_si*(1 + o->num_pad);
    config_info c;
    scene_decomp dec;
    scene_domain dom;
    run *runs = calloc((size_t)num_runs, sizeof(run));
    float *flat = alloc_or_die(pixels*4*sizeof(float));
    float *out = rank == 0 ? alloc_or_die(pixels*4*sizeof(float)) : NULL;
    unsigned char *flat_ub = alloc_or_die(pixels*4);
    IceTInt *order = alloc_or_die(sizeof(IceTInt)*(size_t)ranks);
    int *iorder = alloc_or_die(sizeof(int)*(size_t)ranks);
    int v, f, s, k, i;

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
            for (k = 0; k <= o->num_pad; k++) {
                run *r = &runs[run_index(o, f, s, k)];
                r->si = s;
                r->ubyte = o->ubyte[f];
                r->layered = k > 0;
                r->pad = k > 0 ? o->pad[k - 1] : 0;
                r->totals = alloc_or_die(sizeof(double)*(size_t)(o->views*o->repeat));
                r->layers_passed = r->layered ? 0 : 1;
            }
        }
    }

    for (v = 0; v < o->views; v++) {
        scene_layered img;
        render_view(&dom, &cams[v], tf, threads, &img, &c, rank);
        memset(flat, 0, pixels*4*sizeof(float));
        if (img.num_layers > 0) scene_layered_flatten(&img, flat, NULL);
        ts_rgba_to_ubyte(flat, pixels, flat_ub);
        scene_rank_order(&dec, &cams[v], iorder);
        for (i = 0; i < ranks; i++) order[i] = iorder[i];
        for (f = 0; f < o->num_formats; f++) {
            frame_input classic;
            int used = 0;
            for (s = 0; s < o->num_si; s++) used |= f == 0 || o->all_formats[s];
            if (!used) continue;
            classic.color = o->ubyte[f] ? (const void *)flat_ub : (const void *)flat;
            classic.depth = NULL;
            classic.layers = 0;
            for (k = 1; k <= o->num_pad; k++) {
                scene_layered padded, *src = &img;
                unsigned char *ub_color = NULL;
                float *ub_depth = NULL;
                frame_input layered;
                int passed = 0, want;
                memset(&padded, 0, sizeof(padded));
                want = o->pad[k - 1] == PAD_BLOCKS ? blocks : img.num_layers + o->pad[k - 1];
                if (want < img.num_layers) want = img.num_layers;
                if (o->ubyte[f]) {
                    if (ts_layered_to_ubyte(&img, want, &ub_color, &ub_depth)) {
                        MPI_Abort(MPI_COMM_WORLD, 1);
                    }
                } else if (want > img.num_layers) {
                    if (ts_pad_layers(&img, want, &padded)) MPI_Abort(MPI_COMM_WORLD, 1);
                    src = &padded;
                }
                layered.color = o->ubyte[f] ? (const void *)ub_color : (const void *)src->color;
                layered.depth = o->ubyte[f] ? ub_depth : src->depth;
                layered.layers = want;
                MPI_Allreduce(&layered.layers, &passed, 1, MPI_INT, MPI_MAX,
                              MPI_COMM_WORLD);
                for (s = 0; s < o->num_si; s++) {
                    run *rc = &runs[run_index(o, f, s, 0)];
                    run *rl = &runs[run_index(o, f, s, k)];
                    const float *truth = o->accuracy && rank == 0 ? gt[v] : NULL;
                    if (f > 0 && !o->all_formats[s]) continue;
                    /* Classic right before layered: same machine state. */
                    if (k == 1) time_view(rc, o, &classic, order, truth, out, pixels, rank);
                    time_view(rl, o, &layered, order, truth, out, pixels, rank);
                    if (passed > rl->layers_passed) rl->layers_passed = passed;
                }
                free(ub_color);
                free(ub_depth);
                scene_layered_free(&padded);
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
            const run *base = &runs[run_index(o, i/((1 + o->num_pad)*o->num_si),
                                              runs[i].si, 0)];
            double classic_total = base->frames ? base->sum[T_TOTAL]/base->frames : 0.0;
            if (runs[i].frames > 0) print_row(o, &c, &runs[i], classic_total, csv);
        }
        if (csv != NULL) fflush(csv);
        fflush(stdout);
    }
    for (i = 0; i < num_runs; i++) free(runs[i].totals);
    free(runs);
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
    FILE *csv = NULL;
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

    world = icetCreateMPICommunicator(MPI_COMM_WORLD);
    context = icetCreateContext(world);
    icetDestroyMPICommunicator(world);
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
                   " distance, no depth; ratio = total / classic total (same format"
                   " and strategy); error vs. single-rank render of the whole volume\n");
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
                       cores, threads, csv);
        }
        free_ground_truths(gt, o.views);
    }

    if (csv != NULL) fclose(csv);
    free(cams);
    icetDestroyContext(context);
    MPI_Finalize();
    return 0;
}
