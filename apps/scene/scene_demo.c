/* scene_demo.c - the scene end to end with plain MPI, no IceT.
 *
 * Every rank renders its blocks as a layered image (and writes it as a deep
 * EXR); rank 0 gathers all fragments, merges them per pixel by depth,
 * blends back to front in double, compares with a single-rank ground truth
 * render, and does the same for the classic path (per-rank pre-blended
 * images in centroid order).  Writes EXR + PNG images and prints errors,
 * and how the ranks' fragments line up by their intervals [front, back]:
 * how many consecutive pairs meet exactly (back == next front, across ranks
 * or within one), leave a gap, or overlap (never, for the ray caster).
 *
 *   mpiexec -n 4 scene_demo [--image WxH] [--volume N|XxYxZ] [--blocks B|XxYxZ]
 *       [--assign diagonal|random|roundrobin|slabs] [--seed S] [--mix F]
 *       [--azimuth DEG] [--elevation DEG] [--distance R] [--zoom F] [--ortho]
 *       [--step S] [--opacity A] [--threads T] [--out DIR]
 */
#include <mpi.h>

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "compare.h"
#include "exr_io.h"
#include "png_io.h"
#include "raycast.h"

typedef struct options {
    int width, height, vol[3], blocks[3], perspective, threads;
    scene_assign assign;
    unsigned long long seed;
    double azimuth, elevation, distance, zoom;
    float mix, step, opacity;
    const char *out;
} options;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* "N" or "AxBxC" into three ints. */
static int parse_triple(const char *s, int v[3])
{
    int n = sscanf(s, "%dx%dx%d", &v[0], &v[1], &v[2]);
    if (n == 1) { v[1] = v[2] = v[0]; return 0; }
    return n == 3 ? 0 : -1;
}

static int parse_options(int argc, char **argv, options *o)
{
    int i;
    o->width = o->height = 512;
    o->vol[0] = o->vol[1] = o->vol[2] = 256;
    o->blocks[0] = o->blocks[1] = o->blocks[2] = 4;
    o->assign = SCENE_ASSIGN_DIAGONAL;
    o->seed = 1;
    o->mix = 0.6f;
    o->azimuth = 30.0;
    o->elevation = 20.0;
    o->distance = 1.8;
    o->zoom = 1.2;
    o->perspective = 1;
    o->step = 0.5f;
    o->opacity = 0.3f;
    o->threads = 0;
    o->out = "scene_out";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "--ortho")) { o->perspective = 0; continue; }
        if (!v) return -1;
        if (!strcmp(a, "--image")) bad = sscanf(v, "%dx%d", &o->width, &o->height) != 2;
        else if (!strcmp(a, "--volume")) bad = parse_triple(v, o->vol);
        else if (!strcmp(a, "--blocks")) bad = parse_triple(v, o->blocks);
        else if (!strcmp(a, "--assign")) bad = scene_assign_parse(v, &o->assign);
        else if (!strcmp(a, "--seed")) o->seed = strtoull(v, NULL, 10);
        else if (!strcmp(a, "--mix")) o->mix = (float)atof(v);
        else if (!strcmp(a, "--azimuth")) o->azimuth = atof(v);
        else if (!strcmp(a, "--elevation")) o->elevation = atof(v);
        else if (!strcmp(a, "--distance")) o->distance = atof(v);
        else if (!strcmp(a, "--zoom")) o->zoom = atof(v);
        else if (!strcmp(a, "--step")) o->step = (float)atof(v);
        else if (!strcmp(a, "--opacity")) o->opacity = (float)atof(v);
        else if (!strcmp(a, "--threads")) o->threads = atoi(v);
        else if (!strcmp(a, "--out")) o->out = v;
        else bad = 1;
        if (bad) return -1;
        i++;
    }
    if (o->width < 1 || o->height < 1 || o->width > 16384 || o->height > 16384) return -1;
    return 0;
}

static char *path_in(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = (char *)malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, name);
    return p;
}

static void write_pair(const char *dir, const char *stem, int w, int h,
                       const float *rgba, const float bg[3])
{
    char name[256], *p;
    snprintf(name, sizeof(name), "%s.exr", stem);
    p = path_in(dir, name);
    if (p && scene_exr_write_rgba(p, w, h, rgba, NULL)) fprintf(stderr, "cannot write %s\n", p);
    free(p);
    snprintf(name, sizeof(name), "%s.png", stem);
    p = path_in(dir, name);
    if (p && scene_png_write(p, w, h, rgba, bg)) fprintf(stderr, "cannot write %s\n", p);
    free(p);
}

/* How the fragments of all ranks line up per pixel, merged by front:
 * consecutive pairs that meet exactly (back == next front), gaps, and
 * overlaps (next front < back, which exit depths must never give). */
typedef struct meet_counts {
    long long fragments, pixels, pairs, meet_cross, meet_same, gaps, overlaps, bad;
} meet_counts;

typedef struct frag_span {
    float front, back;
    int rank;
} frag_span;

static int by_front(const void *a, const void *b)
{
    const frag_span *x = (const frag_span *)a, *y = (const frag_span *)b;
    if (x->front != y->front) return x->front < y->front ? -1 : 1;
    if (x->back != y->back) return x->back < y->back ? -1 : 1;
    return 0;
}

static void count_meetings(const scene_layered *all, int size, size_t pixels, meet_counts *m)
{
    frag_span *list;
    size_t p;
    int r, cap = 0;
    memset(m, 0, sizeof(*m));
    for (r = 0; r < size; r++) cap += all[r].num_layers;
    list = (frag_span *)malloc(sizeof(frag_span) * (size_t)(cap > 0 ? cap : 1));
    if (!list) return;
    for (p = 0; p < pixels; p++) {
        int n = 0, i;
        for (r = 0; r < size; r++) {
            const int L = all[r].num_layers;
            int l;
            for (l = 0; l < L && all[r].color[(p * L + l) * 4 + 3] != 0.0f; l++) {
                frag_span *f = &list[n++];
                f->front = all[r].depth[p * L + l];
                f->back = all[r].back ? all[r].back[p * L + l] : f->front;
                f->rank = r;
                if (!(f->front >= 0.0f && f->front <= f->back && f->back <= 1.0f)) m->bad++;
            }
        }
        if (n == 0) continue;
        m->pixels++;
        m->fragments += n;
        qsort(list, (size_t)n, sizeof(frag_span), by_front);
        for (i = 0; i + 1 < n; i++) {
            m->pairs++;
            if (list[i].back == list[i + 1].front) {
                if (list[i].rank == list[i + 1].rank) m->meet_same++;
                else m->meet_cross++;
            } else if (list[i].back < list[i + 1].front) {
                m->gaps++;
            } else {
                m->overlaps++;
            }
        }
    }
    free(list);
}

int main(int argc, char **argv)
{
    static const float bg3[3] = {0.08f, 0.08f, 0.10f};
    options o;
    scene_volume_params vp;
    scene_decomp dec;
    scene_camera cam;
    scene_tf tf;
    scene_domain dom;
    scene_layered mine;
    scene_render_stats st;
    int rank, size, threads, L, r;
    size_t pixels;
    float *flat;
    double t_gen, t_render, t0;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (parse_options(argc, argv, &o)) {
        if (rank == 0) fprintf(stderr, "usage: see the comment at the top of scene_demo.c\n");
        MPI_Finalize();
        return 2;
    }
    scene_volume_params_default(&vp);
    memcpy(vp.dim, o.vol, sizeof(vp.dim));
    vp.seed = o.seed;
    vp.mix_width = o.mix;
    if (scene_volume_params_check(&vp)
        || scene_decomp_create(vp.dim, o.blocks, size, o.assign, o.seed, &dec)
        || scene_camera_orbit(&cam, vp.dim, o.width, o.height, o.azimuth,
                              o.elevation, o.distance, o.perspective)
        || scene_camera_zoom(&cam, o.zoom)
        || scene_tf_default(&tf, o.step, o.opacity)) {
        if (rank == 0) fprintf(stderr, "scene_demo: bad volume, blocks, camera or step\n");
        MPI_Finalize();
        return 2;
    }
    if (rank == 0 && mkdir(o.out, 0777) && errno != EEXIST)
        fprintf(stderr, "scene_demo: cannot create %s\n", o.out);
    MPI_Barrier(MPI_COMM_WORLD);
    /* Ranks share the cores; one thread each unless cores are left over. */
    threads = o.threads > 0 ? o.threads : (ncpu > size ? (int)(ncpu / size) : 1);
    pixels = (size_t)o.width * (size_t)o.height;

    t0 = now();
    if (scene_domain_for_rank(&vp, &dec, rank, &dom)) MPI_Abort(MPI_COMM_WORLD, 1);
    t_gen = now() - t0;
    if (scene_render_layered(&dom, &cam, &tf, threads, &mine, &st)) MPI_Abort(MPI_COMM_WORLD, 1);
    t_render = st.seconds;
    flat = (float *)calloc(pixels * 4, sizeof(float));
    if (!flat) MPI_Abort(MPI_COMM_WORLD, 1);
    if (mine.num_layers > 0) scene_layered_flatten(&mine, flat, NULL);
    {
        char name[64], *p;
        snprintf(name, sizeof(name), "rank%d_layers.exr", rank);
        p = path_in(o.out, name);
        if (p && scene_exr_write_deep_volume(p, &mine)) fprintf(stderr, "cannot write %s\n", p);
        free(p);
    }
    fprintf(stderr, "rank %d: %d blocks (%d empty), %d layers, %lld fragments, "
            "generate %.2f s, render %.2f s\n", rank, dom.num_pieces,
            st.pieces_empty, mine.num_layers, st.fragments, t_gen, t_render);
    scene_domain_free(&dom);
    L = mine.num_layers;
    if (pixels * (size_t)(L > 0 ? L : 1) * 4 > (size_t)INT_MAX) {
        fprintf(stderr, "scene_demo: image too large to gather in one message\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }

    if (rank != 0) {
        MPI_Gather(&L, 1, MPI_INT, NULL, 0, MPI_INT, 0, MPI_COMM_WORLD);
        if (L > 0) {
            MPI_Send(mine.color, (int)(pixels * L * 4), MPI_FLOAT, 0, 1, MPI_COMM_WORLD);
            MPI_Send(mine.depth, (int)(pixels * L), MPI_FLOAT, 0, 2, MPI_COMM_WORLD);
            MPI_Send(mine.back, (int)(pixels * L), MPI_FLOAT, 0, 3, MPI_COMM_WORLD);
        }
        MPI_Gather(flat, (int)(pixels * 4), MPI_FLOAT, NULL, 0, MPI_FLOAT, 0, MPI_COMM_WORLD);
    } else {
        scene_layered *all = (scene_layered *)calloc((size_t)size, sizeof(scene_layered));
        int *layers = (int *)malloc(sizeof(int) * (size_t)size);
        int *order = (int *)malloc(sizeof(int) * (size_t)size);
        float *flats = (float *)malloc(sizeof(float) * pixels * 4 * (size_t)size);
        const float **flat_ptr = (const float **)malloc(sizeof(float *) * (size_t)size);
        float *gt = (float *)malloc(sizeof(float) * pixels * 4);
        float *lay = (float *)malloc(sizeof(float) * pixels * 4);
        float *cls = (float *)malloc(sizeof(float) * pixels * 4);
        float *heat = (float *)malloc(sizeof(float) * pixels * 4);
        double lay_rmse, lay_max, cls_rmse, cls_max, t_gt, t_comp;
        scene_domain whole;
        scene_render_stats gst;
        if (!all || !layers || !order || !flats || !flat_ptr || !gt || !lay || !cls || !heat)
            MPI_Abort(MPI_COMM_WORLD, 1);
        MPI_Gather(&L, 1, MPI_INT, layers, 1, MPI_INT, 0, MPI_COMM_WORLD);
        all[0] = mine;
        for (r = 1; r < size; r++) {
            if (scene_layered_alloc(&all[r], o.width, o.height, layers[r], 1))
                MPI_Abort(MPI_COMM_WORLD, 1);
            if (layers[r] == 0) continue;
            MPI_Recv(all[r].color, (int)(pixels * layers[r] * 4), MPI_FLOAT, r, 1,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            MPI_Recv(all[r].depth, (int)(pixels * layers[r]), MPI_FLOAT, r, 2,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            MPI_Recv(all[r].back, (int)(pixels * layers[r]), MPI_FLOAT, r, 3,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        }
        MPI_Gather(flat, (int)(pixels * 4), MPI_FLOAT, flats, (int)(pixels * 4),
                   MPI_FLOAT, 0, MPI_COMM_WORLD);
        for (r = 0; r < size; r++) flat_ptr[r] = flats + pixels * 4 * (size_t)r;

        t0 = now();
        scene_reference_composite(all, size, o.width, o.height, NULL, lay);
        scene_rank_order(&dec, &cam, order);
        scene_classic_composite(flat_ptr, order, size, pixels, NULL, cls);
        t_comp = now() - t0;

        t0 = now();
        if (scene_domain_whole(&vp, &whole)
            || scene_render_flat(&whole, &cam, &tf, ncpu > 0 ? (int)ncpu : 1, gt, NULL, &gst))
            MPI_Abort(MPI_COMM_WORLD, 1);
        scene_domain_free(&whole);
        t_gt = now() - t0;

        scene_image_error(lay, gt, pixels, &lay_rmse, &lay_max);
        scene_image_error(cls, gt, pixels, &cls_rmse, &cls_max);
        write_pair(o.out, "ground_truth", o.width, o.height, gt, bg3);
        write_pair(o.out, "layered", o.width, o.height, lay, bg3);
        write_pair(o.out, "classic", o.width, o.height, cls, bg3);
        scene_error_heatmap(cls, gt, pixels, 0.1, heat);
        {
            const float *row[4];
            char *p = path_in(o.out, "side_by_side.png");
            row[0] = gt; row[1] = lay; row[2] = cls; row[3] = heat;
            if (p && scene_png_write_row(p, o.width, o.height, 4, row, bg3, 8))
                fprintf(stderr, "cannot write %s\n", p);
            free(p);
        }
        printf("scene: volume %dx%dx%d, blocks %dx%dx%d (%s), %d ranks, image %dx%d, %s\n",
               vp.dim[0], vp.dim[1], vp.dim[2], o.blocks[0], o.blocks[1], o.blocks[2],
               scene_assign_name(o.assign), size, o.width, o.height,
               o.perspective ? "perspective" : "orthographic");
        printf("layers per rank:");
        for (r = 0; r < size; r++) printf(" %d", layers[r]);
        printf("\nface contacts between a rank's blocks: %d\n",
               scene_decomp_face_contacts(&dec, -1));
        {
            meet_counts m;
            count_meetings(all, size, pixels, &m);
            printf("fragments %lld in %lld pixels; consecutive pairs (merged by front) %lld:"
                   " meet across ranks %lld, meet within a rank %lld, gaps %lld,"
                   " overlaps %lld, bad intervals %lld\n", m.fragments, m.pixels,
                   m.pairs, m.meet_cross, m.meet_same, m.gaps, m.overlaps, m.bad);
        }
        printf("%-10s %12s %12s\n", "composite", "RMSE", "max error");
        printf("%-10s %12.3g %12.3g\n", "layered", lay_rmse, lay_max);
        printf("%-10s %12.3g %12.3g\n", "classic", cls_rmse, cls_max);
        printf("times: rank 0 generate %.2f s, render %.2f s; reference composites %.2f s; "
               "ground truth %.2f s\n", t_gen, t_render, t_comp, t_gt);
        printf("images in %s/: ground_truth, layered, classic (.exr/.png), side_by_side.png, "
               "rank<N>_layers.exr (deep, Z and ZBack)\n", o.out);
        for (r = 1; r < size; r++) scene_layered_free(&all[r]);
        free(all); free(layers); free(order); free(flats); free(flat_ptr);
        free(gt); free(lay); free(cls); free(heat);
    }
    scene_layered_free(&mine);
    free(flat);
    scene_decomp_free(&dec);
    MPI_Finalize();
    return 0;
}
