/* mainjob.c - the project's main job (doc/mainjob.md).
 *
 * A Rayleigh-Taylor-like volume cut into blocks dealt to the ranks so that
 * every rank's domain is non-convex (apps/scene).  Per frame along an
 * orbit, every rank ray-casts its blocks into a layered image (one
 * fragment per block a ray crosses, with its entry and exit depths) and
 * the frame is composited up to three times:
 *
 *   late     icetCompositeLayeredImage, depth FLOAT: fragments merged by
 *            depth, all blended at the last stage - equal to the ground
 *            truth up to float rounding;
 *   early    the same with DEPTH_FLOAT_INTERVAL: fragments whose intervals
 *            meet (one's exit depth is the next one's entry, bit for bit)
 *            are blended as soon as a merge brings them together, so fewer
 *            reach the last stage - equal to the ground truth up to
 *            rounding as well (-blend late|early|both, default both);
 *   classic  icetCompositeImage, ordered BLEND, each rank's fragments
 *            pre-blended and the ranks ordered by the camera's distance to
 *            their blocks' centroid - what applications do today, wrong
 *            wherever the ranks' blocks interleave in depth.
 *
 * Rank 0 renders the whole volume alone as ground truth, measures the
 * errors, writes the pictures and prints the report; the run fails if a
 * layered error exceeds its rounding bound (mj_layered_bound,
 * mj_early_bound), IceT reported an error, or early blending left more
 * fragments to the last stage than late blending.  Ends with
 * "mainjob: ok" or "mainjob: FAILED".
 */
#include "mainjob.h"

#include "compare.h"
#include "exr_io.h"
#include "store.h"

#include <mpi.h>
#include <IceTMPI.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PATH_SIZE 4200

typedef struct job {
    mj_options opt;
    int rank, size, threads, truth_threads;
    scene_volume_params vp;
    scene_decomp dec;
    scene_tf tf;
    scene_domain mine, whole;       /* bricks (not when loading) */
    size_t pixels;
    float *flat;                    /* this rank's pre-blended image */
    float *lay, *ear, *cls, *truth, *truth_depth;   /* rank 0 */
    int *order;
    mj_run run;
} job;

static void progress(const job *j, const char *format, ...)
{
    va_list ap;
    if (j->rank != 0 || j->opt.quiet) return;
    va_start(ap, format);
    vfprintf(stderr, format, ap);
    va_end(ap);
    fflush(stderr);
}

static void *alloc_or_die(const job *j, size_t bytes)
{
    void *p = malloc(bytes > 0 ? bytes : 1);
    if (!p) {
        fprintf(stderr, "mainjob: rank %d: out of memory\n", j->rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return p;
}

/* This rank's layered image of the frame: rendered (and saved) or loaded. */
static void get_render(job *j, const scene_camera *cam, int frame, scene_layered *img,
                       double *seconds)
{
    char key[SCENE_STORE_KEY_MAX], path[PATH_SIZE], stem[32];
    scene_render_stats st;
    mj_render_key(&j->opt, j->size, j->rank, frame, key, sizeof(key));
    snprintf(stem, sizeof(stem), "render_rank%d", j->rank);
    if (j->opt.load_dir) {
        double t0 = MPI_Wtime();
        mj_path(path, sizeof(path), j->opt.load_dir, stem, frame, j->opt.frames, "bin");
        if (scene_store_read(path, key, img) || img->width != j->opt.width
            || img->height != j->opt.height)
            MPI_Abort(MPI_COMM_WORLD, 1);
        *seconds = MPI_Wtime() - t0;
        return;
    }
    if (scene_render_layered(&j->mine, cam, &j->tf, j->threads, img, &st)) {
        fprintf(stderr, "mainjob: rank %d: render failed\n", j->rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    *seconds = st.seconds;
    if (img->num_layers == 0) {     /* keep the size for the store and EXR */
        img->width = j->opt.width;
        img->height = j->opt.height;
    }
    if (j->opt.save_dir) {
        mj_path(path, sizeof(path), j->opt.save_dir, stem, frame, j->opt.frames, "bin");
        if (scene_store_write_back(path, key, img)) MPI_Abort(MPI_COMM_WORLD, 1);
    }
}

/* Rank 0: the ground truth of the frame into j->truth. */
static double get_truth(job *j, const scene_camera *cam, int frame)
{
    char key[SCENE_STORE_KEY_MAX], path[PATH_SIZE];
    scene_layered t;
    double t0 = MPI_Wtime();
    mj_render_key(&j->opt, j->size, -1, frame, key, sizeof(key));
    if (j->opt.load_dir) {
        mj_path(path, sizeof(path), j->opt.load_dir, "render_truth", frame, j->opt.frames, "bin");
        if (scene_store_read(path, key, &t) || t.num_layers != 1
            || t.width != j->opt.width || t.height != j->opt.height)
            MPI_Abort(MPI_COMM_WORLD, 1);
        memcpy(j->truth, t.color, sizeof(float) * 4 * j->pixels);
        scene_layered_free(&t);
        return MPI_Wtime() - t0;
    }
    if (j->whole.num_pieces == 0) {
        if (scene_domain_whole_threads(&j->vp, j->truth_threads, &j->whole))
            MPI_Abort(MPI_COMM_WORLD, 1);
        j->run.truth_generate = MPI_Wtime() - t0;
        t0 = MPI_Wtime();
    }
    if (scene_render_flat(&j->whole, cam, &j->tf, j->truth_threads, j->truth,
                          j->truth_depth, NULL))
        MPI_Abort(MPI_COMM_WORLD, 1);
    if (j->opt.save_dir) {
        t.width = j->opt.width;
        t.height = j->opt.height;
        t.num_layers = 1;
        t.color = j->truth;
        t.depth = j->truth_depth;
        mj_path(path, sizeof(path), j->opt.save_dir, "render_truth", frame, j->opt.frames, "bin");
        if (scene_store_write(path, key, &t)) MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return MPI_Wtime() - t0;
}

/* 1 if b holds exactly a's active fragments (a file keeps no empty slots),
 * exit depths too where a has them. */
static int same_fragments(const scene_layered *a, const scene_layered *b)
{
    const size_t pixels = (size_t)a->width * (size_t)a->height;
    size_t p;
    if (b->width != a->width || b->height != a->height || b->num_layers > a->num_layers)
        return 0;
    for (p = 0; p < pixels; p++) {
        int l;
        for (l = 0; l < a->num_layers; l++) {
            const size_t sa = p * (size_t)a->num_layers + (size_t)l;
            const size_t sb = p * (size_t)b->num_layers + (size_t)l;
            const int in_a = a->color[sa * 4 + 3] != 0.0f;
            const int in_b = l < b->num_layers && b->color[sb * 4 + 3] != 0.0f;
            if (in_a != in_b) return 0;
            if (!in_a) break;
            if (memcmp(a->color + sa * 4, b->color + sb * 4, 4 * sizeof(float))
                || memcmp(a->depth + sa, b->depth + sb, sizeof(float)))
                return 0;
            if (a->back && (!b->back || memcmp(a->back + sa, b->back + sb, sizeof(float))))
                return 0;
        }
    }
    return 1;
}

/* Each rank's deep EXR (Z and ZBack when the render has exit depths);
 * with -check-deep read back and compared. */
static void write_deep(job *j, int frame, const scene_layered *img)
{
    char path[PATH_SIZE], stem[32];
    scene_layered back;
    if (j->opt.write != MJ_WRITE_ALL) return;
    snprintf(stem, sizeof(stem), "rank%d_layers", j->rank);
    mj_path(path, sizeof(path), j->opt.out_dir, stem, frame, j->opt.frames, "exr");
    if (img->num_layers > 0 && !img->back ? scene_exr_write_deep(path, img)
                                          : scene_exr_write_deep_volume(path, img)) {
        fprintf(stderr, "mainjob: rank %d: cannot write %s\n", j->rank, path);
        j->run.failures++;
        return;
    }
    if (!j->opt.check_deep) return;
    if (scene_exr_read_deep(path, &back) || !same_fragments(img, &back)) {
        fprintf(stderr, "mainjob: rank %d: %s does not read back as written\n", j->rank, path);
        j->run.failures++;
    }
    scene_layered_free(&back);
}

static size_t worst_pixel(const float *a, const float *b, size_t pixels)
{
    size_t p, worst = 0;
    double most = -1.0;
    for (p = 0; p < 4 * pixels; p++) {
        double d = fabs((double)a[p] - (double)b[p]);
        if (d > most) {
            most = d;
            worst = p / 4;
        }
    }
    return worst;
}

/* Rank 0: a layered composite's error against the ground truth and its
 * bound; counts a failure (message naming the mode) if it is above. */
static void judge_layered(job *j, int frame, const char *mode, const float *img,
                          const mj_composite *c, double err[2], double bound)
{
    const mj_options *o = &j->opt;
    scene_image_error(img, j->truth, j->pixels, &err[0], &err[1]);
    if (c->icet_error) {
        fprintf(stderr, "mainjob: frame %d: IceT reported an error (%s composite)\n", frame,
                mode);
        j->run.failures++;
    }
    if (err[1] > bound) {
        const size_t p = worst_pixel(img, j->truth, j->pixels);
        const float *a = img + 4 * p, *b = j->truth + 4 * p;
        fprintf(stderr, "mainjob: frame %d: %s max error %.3g exceeds %.3g; worst pixel"
                " (%d, %d): %.6g %.6g %.6g %.6g, ground truth %.6g %.6g %.6g %.6g\n", frame,
                mode, err[1], bound, (int)(p % (size_t)o->width),
                (int)(p / (size_t)o->width), a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]);
        j->run.failures++;
    }
}

/* Rank 0: errors, the checks and the pictures of a finished frame. */
static void judge_frame(job *j, int frame, mj_frame *fr)
{
    const mj_options *o = &j->opt;
    const int late = (o->blend & MJ_BLEND_LATE) != 0, early = (o->blend & MJ_BLEND_EARLY) != 0;
    /* The layered error classic is held against: late's, or early's alone. */
    const double *ref = late ? fr->err_layered : fr->err_early;
    const double ref_bound = late ? fr->bound : fr->bound_early;
    scene_image_error(j->cls, j->truth, j->pixels, &fr->err_classic[0], &fr->err_classic[1]);
    if (late)
        judge_layered(j, frame, "late layered", j->lay, &fr->layered, fr->err_layered, fr->bound);
    if (early)
        judge_layered(j, frame, "early layered", j->ear, &fr->early, fr->err_early,
                      fr->bound_early);
    if (fr->classic.icet_error) {
        fprintf(stderr, "mainjob: frame %d: IceT reported an error (classic composite)\n", frame);
        j->run.failures++;
    }
    /* Early blending can only take fragments away from the last stage. */
    if (late && early && fr->early.fragments_blended > fr->layered.fragments_blended) {
        fprintf(stderr, "mainjob: frame %d: early blending left %.0f fragments to the last"
                " stage, late %.0f\n", frame, fr->early.fragments_blended,
                fr->layered.fragments_blended);
        j->run.failures++;
    }
    /* "Clearly larger": ten times the layered error (largest and RMSE)
     * and above the layered bound. */
    if (o->check_classic && !(fr->err_classic[1] > 10.0 * ref[1]
                              && fr->err_classic[1] > ref_bound
                              && fr->err_classic[0] > 10.0 * ref[0])) {
        fprintf(stderr, "mainjob: frame %d: classic error (RMSE %.3g, max %.3g) is not clearly"
                " larger than the layered one\n", frame, fr->err_classic[0], fr->err_classic[1]);
        j->run.failures++;
    }
    if (o->write != MJ_WRITE_NONE
        && mj_write_frame_images(o, frame, j->truth, late ? j->lay : NULL,
                                 early ? j->ear : NULL, j->cls)) {
        fprintf(stderr, "mainjob: frame %d: cannot write the pictures\n", frame);
        j->run.failures++;
    }
}

static void run_frame(job *j, int frame)
{
    const mj_options *o = &j->opt;
    mj_frame *fr = &j->run.frames[frame];
    scene_camera cam;
    scene_layered img;
    double mine[2], slowest[2], t0;
    int L, r, *layers = j->rank == 0 ? (int *)alloc_or_die(j, sizeof(int) * (size_t)j->size)
                                     : NULL;

    fr->azimuth = o->azimuth + 360.0 * frame / o->frames;
    if (scene_camera_orbit(&cam, j->vp.dim, o->width, o->height, fr->azimuth, o->elevation,
                           o->distance, 1)
        || scene_camera_zoom(&cam, o->zoom))
        MPI_Abort(MPI_COMM_WORLD, 1);
    progress(j, "mainjob: frame %d/%d: ray casting...", frame + 1, o->frames);
    get_render(j, &cam, frame, &img, &mine[0]);
    t0 = MPI_Wtime();
    if (img.num_layers > 0) scene_layered_flatten(&img, j->flat, NULL);
    else memset(j->flat, 0, sizeof(float) * 4 * j->pixels);
    mine[1] = MPI_Wtime() - t0;
    MPI_Reduce(mine, slowest, 2, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    fr->render = slowest[0];
    fr->preblend = slowest[1];
    L = img.num_layers;
    MPI_Gather(&L, 1, MPI_INT, layers, 1, MPI_INT, 0, MPI_COMM_WORLD);
    progress(j, " %.2f s; compositing...", fr->render);

    if (o->blend & MJ_BLEND_LATE)
        mj_composite_layered(o, &j->dec, &cam, &img, 0, j->lay, &fr->layered);
    if (o->blend & MJ_BLEND_EARLY)
        mj_composite_layered(o, &j->dec, &cam, &img, 1, j->ear, &fr->early);
    scene_rank_order(&j->dec, &cam, j->order);
    mj_composite_classic(o, &j->dec, &cam, j->flat, j->order, j->cls, &fr->classic);
    write_deep(j, frame, &img);
    scene_layered_free(&img);

    if (j->rank == 0) {
        int total = 0;
        for (r = 0; r < j->size; r++) {
            total += layers[r];
            if (layers[r] > j->run.layers[r]) j->run.layers[r] = layers[r];
        }
        if (total > j->run.total_layers) j->run.total_layers = total;
        fr->bound = mj_layered_bound(total, o->float_colour);
        fr->bound_early = mj_early_bound(total, o->float_colour);
        progress(j, " ground truth...");
        fr->truth = get_truth(j, &cam, frame);
        progress(j, " %.2f s; writing...", fr->truth);
        judge_frame(j, frame, fr);
        progress(j, " done\n");
    }
    free(layers);
    MPI_Barrier(MPI_COMM_WORLD);
}

static void set_up(job *j)
{
    const mj_options *o = &j->opt;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    double t0, t, slowest = 0.0;
    if (ncpu < 1) ncpu = 1;
    /* The ranks share the cores; rank 0 has them all for the ground truth. */
    j->threads = o->threads > 0 ? o->threads : (ncpu > j->size ? (int)(ncpu / j->size) : 1);
    j->truth_threads = o->threads > 0 ? o->threads : (int)ncpu;
    scene_volume_params_default(&j->vp);
    memcpy(j->vp.dim, o->vol, sizeof(j->vp.dim));
    j->vp.seed = o->seed;
    if (scene_volume_params_check(&j->vp)
        || scene_decomp_create(j->vp.dim, o->blocks, j->size, o->assign, o->seed, &j->dec)
        || scene_tf_default(&j->tf, o->step, o->opacity)) {
        if (j->rank == 0) fprintf(stderr, "mainjob: bad volume, blocks or transfer function\n");
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    if (j->rank == 0) {
        if (mj_make_directory(o->out_dir) || (o->save_dir && mj_make_directory(o->save_dir)))
            MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    j->pixels = (size_t)o->width * (size_t)o->height;
    j->flat = (float *)alloc_or_die(j, sizeof(float) * 4 * j->pixels);
    j->order = (int *)alloc_or_die(j, sizeof(int) * (size_t)j->size);
    j->run.opt = o;
    j->run.num_ranks = j->size;
    j->run.face_contacts = scene_decomp_face_contacts(&j->dec, -1);
    j->run.order = j->order;
    j->run.frames = (mj_frame *)calloc((size_t)o->frames, sizeof(mj_frame));
    j->run.layers = (int *)calloc((size_t)j->size, sizeof(int));
    if (!j->run.frames || !j->run.layers) MPI_Abort(MPI_COMM_WORLD, 1);
    if (j->rank == 0) {
        j->lay = (float *)alloc_or_die(j, sizeof(float) * 4 * j->pixels);
        j->ear = (float *)alloc_or_die(j, sizeof(float) * 4 * j->pixels);
        j->cls = (float *)alloc_or_die(j, sizeof(float) * 4 * j->pixels);
        j->truth = (float *)alloc_or_die(j, sizeof(float) * 4 * j->pixels);
        j->truth_depth = (float *)alloc_or_die(j, sizeof(float) * j->pixels);
    }
    if (o->load_dir) return;
    progress(j, "mainjob: generating the volume's blocks...");
    t0 = MPI_Wtime();
    if (scene_domain_for_rank(&j->vp, &j->dec, j->rank, &j->mine)) {
        fprintf(stderr, "mainjob: rank %d: cannot generate its blocks\n", j->rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    t = MPI_Wtime() - t0;
    MPI_Reduce(&t, &slowest, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    progress(j, " %.2f s\n", slowest);
    if (j->rank == 0) {
        int f;
        for (f = 0; f < o->frames; f++) j->run.frames[f].generate = slowest;
    }
}

static void tear_down(job *j)
{
    scene_domain_free(&j->mine);
    scene_domain_free(&j->whole);
    scene_decomp_free(&j->dec);
    free(j->flat);
    free(j->lay);
    free(j->ear);
    free(j->cls);
    free(j->truth);
    free(j->truth_depth);
    free(j->order);
    free(j->run.frames);
    free(j->run.layers);
}

int main(int argc, char **argv)
{
    job j;
    IceTCommunicator comm;
    IceTContext context;
    int f, failures = 0;

    MPI_Init(&argc, &argv);
    memset(&j, 0, sizeof(j));
    MPI_Comm_rank(MPI_COMM_WORLD, &j.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &j.size);
    if (mj_parse_options(argc, argv, &j.opt, j.rank == 0)) {
        if (j.rank == 0) mj_usage(argv[0]);
        MPI_Finalize();
        return 2;
    }
    set_up(&j);
    comm = icetCreateMPICommunicator(MPI_COMM_WORLD);    /* IceT keeps a duplicate */
    context = icetCreateContext(comm);
    icetDestroyMPICommunicator(comm);
    mj_icet_setup(&j.opt);
    {
        IceTBoolean ordering = ICET_TRUE;
        icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &ordering);
        j.run.unordered = !ordering;
    }
    if (icetGetError() != ICET_NO_ERROR) j.run.failures++;

    for (f = 0; f < j.opt.frames; f++) run_frame(&j, f);

    icetDestroyContext(context);
    MPI_Reduce(&j.run.failures, &failures, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
    if (j.rank == 0) {
        j.run.failures = failures;
        mj_print_report(&j.run);
        if (mj_write_json(&j.run)) failures++;
        if (failures) printf("mainjob: FAILED (%d problems)\n", failures);
        else printf("mainjob: ok; pictures and report.json in %s\n", j.opt.out_dir);
    }
    MPI_Bcast(&failures, 1, MPI_INT, 0, MPI_COMM_WORLD);
    tear_down(&j);
    MPI_Finalize();
    return failures ? 1 : 0;
}
