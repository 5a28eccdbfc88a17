/* composite.c - the main job's composites through IceT: layered images
 * (icetCompositeLayeredImage, late blending with depth FLOAT or early
 * blending with DEPTH_FLOAT_INTERVAL) and the classic pre-blended images
 * in centroid order (icetCompositeImage, ordered BLEND), with their
 * timings, bytes and fragment counts. */
#include "mainjob.h"

#include <mpi.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const IceTFloat transparent[4] = {0.0f, 0.0f, 0.0f, 0.0f};

void mj_icet_setup(const mj_options *o)
{
    icetResetTiles();
    icetAddTile(0, 0, o->width, o->height, 0);
    icetStrategy(o->strategy);
    icetSingleImageStrategy(o->single_image);
    icetSetColorFormat(o->float_colour ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                       : ICET_IMAGE_COLOR_RGBA_UBYTE);
    icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);     /* both composites blend */
}

static void set_bounds(const scene_decomp *d, int rank)
{
    double lo[3], hi[3];
    if (scene_decomp_rank_bounds(d, rank, lo, hi))
        icetBoundingBoxd(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
}

static unsigned char to_byte(float v)
{
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return (unsigned char)lrintf(v * 255.0f);
}

/* Layered RGBA bytes + depths: one float per slot (front) or, with
 * intervals, two ({front, back}, DEPTH_FLOAT_INTERVAL's layout).  A
 * fragment whose alpha rounds to 0 byte is empty to IceT and hides the
 * slots after it, so later fragments move up over it (with intervals its
 * neighbours then no longer meet: a gap, blended late). */
static void layered_to_bytes(const scene_layered *img, int intervals, unsigned char *color,
                             float *depth)
{
    const size_t pixels = (size_t)img->width * (size_t)img->height;
    const int L = img->num_layers, nd = intervals ? 2 : 1;
    size_t p;
    for (p = 0; p < pixels; p++) {
        const float *src = img->color + p * (size_t)L * 4;
        unsigned char *dst = color + p * (size_t)L * 4;
        float *z = depth + p * (size_t)L * (size_t)nd;
        int l, k = 0;
        for (l = 0; l < L && src[4 * l + 3] != 0.0f; l++) {
            const size_t at = p * (size_t)L + (size_t)l;
            unsigned char a = to_byte(src[4 * l + 3]);
            int c;
            if (a == 0) continue;
            for (c = 0; c < 3; c++) dst[4 * k + c] = to_byte(src[4 * l + c]);
            dst[4 * k + 3] = a;
            z[nd * k] = img->depth[at];
            if (intervals) z[nd * k + 1] = img->back[at];
            k++;
        }
        memset(dst + 4 * k, 0, 4 * (size_t)(L - k));
        for (l = nd * k; l < nd * L; l++) z[l] = 1.0f;
    }
}

/* Rank 0 copies the display image; then every rank's timings are reduced. */
static void finish(const mj_options *o, IceTImage image, float *result, mj_composite *st)
{
    static const IceTEnum pnames[MJ_NUM_TIMES] = {
        ICET_COMPRESS_TIME, ICET_COMPOSITE_TIME, ICET_LAYER_MERGE_TIME,
        ICET_BLEND_TIME, ICET_COLLECT_TIME, ICET_TOTAL_DRAW_TIME};
    double mine[MJ_NUM_TIMES], counts[2], sums[2];
    IceTInt sent = 0, blended = 0;
    int rank, err, i;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    err = icetGetError() != ICET_NO_ERROR;
    if (rank == 0) {
        if (icetImageIsNull(image) || icetImageGetWidth(image) != o->width
            || icetImageGetHeight(image) != o->height) {
            memset(result, 0, sizeof(float) * 4 * (size_t)o->width * (size_t)o->height);
            err = 1;
        } else {
            icetImageCopyColorf(image, result, ICET_IMAGE_COLOR_RGBA_FLOAT);
        }
    }
    for (i = 0; i < MJ_NUM_TIMES; i++) {
        IceTDouble t = 0.0;
        icetGetDoublev(pnames[i], &t);
        mine[i] = t;
    }
    icetGetIntegerv(ICET_BYTES_SENT, &sent);
    icetGetIntegerv(ICET_LAYER_FRAGMENTS_BLENDED, &blended);
    counts[0] = (double)(unsigned)sent;
    counts[1] = (double)blended;
    MPI_Reduce(mine, st->seconds, MJ_NUM_TIMES, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(counts, sums, 2, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    st->bytes_sent = sums[0];
    st->fragments_blended = sums[1];
    MPI_Reduce(&err, &st->icet_error, 1, MPI_INT, MPI_MAX, 0, MPI_COMM_WORLD);
}

void mj_composite_layered(const mj_options *o, const scene_decomp *d,
                          const scene_camera *cam, const scene_layered *mine,
                          int early, float *result, mj_composite *stats)
{
    const int L = mine->num_layers;
    const size_t slots = (size_t)mine->width * (size_t)mine->height * (size_t)L;
    unsigned char *bytes = NULL;
    float *depth = NULL;
    const IceTVoid *color = mine->color;
    const IceTFloat *z = mine->depth;
    IceTImage image;
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (early && L > 0 && !mine->back) {
        fprintf(stderr, "mainjob: rank %d: early blending needs exit depths, and this"
                " render has none (saved by an older main job?)\n", rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (L > 0 && (!o->float_colour || early)) {
        if (!o->float_colour) bytes = (unsigned char *)malloc(slots * 4);
        depth = (float *)malloc(slots * sizeof(float) * (early ? 2 : 1));
        if ((!o->float_colour && !bytes) || !depth) {
            fprintf(stderr, "mainjob: rank %d: out of memory\n", rank);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        if (bytes) {
            layered_to_bytes(mine, early, bytes, depth);
            color = bytes;
        } else {
            scene_layered_intervals(mine, depth);
        }
        z = depth;
    }
    /* Late: one depth per fragment.  Early: {front, back} per fragment. */
    icetSetDepthFormat(early ? ICET_IMAGE_DEPTH_FLOAT_INTERVAL : ICET_IMAGE_DEPTH_FLOAT);
    icetDisable(ICET_ORDERED_COMPOSITE);   /* merging by depth needs no order */
    set_bounds(d, rank);
    image = icetCompositeLayeredImage(color, z, L, NULL, cam->projection,
                                      cam->modelview, transparent);
    finish(o, image, result, stats);
    free(bytes);
    free(depth);
}

void mj_composite_classic(const mj_options *o, const scene_decomp *d,
                          const scene_camera *cam, const float *flat,
                          const int *order, float *result, mj_composite *stats)
{
    const size_t n = (size_t)o->width * (size_t)o->height * 4;
    unsigned char *bytes = NULL;
    const IceTVoid *color = flat;
    IceTInt *ranks;
    IceTImage image;
    int rank, size, i;
    size_t k;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    ranks = (IceTInt *)malloc(sizeof(IceTInt) * (size_t)size);
    if (!o->float_colour) bytes = (unsigned char *)malloc(n);
    if (!ranks || (!o->float_colour && !bytes)) {
        fprintf(stderr, "mainjob: rank %d: out of memory\n", rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (bytes) {
        for (k = 0; k < n; k++) bytes[k] = to_byte(flat[k]);
        color = bytes;
    }
    for (i = 0; i < size; i++) ranks[i] = order[i];
    icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE);        /* order replaces depth */
    icetEnable(ICET_ORDERED_COMPOSITE);
    icetCompositeOrder(ranks);
    set_bounds(d, rank);
    image = icetCompositeImage(color, NULL, NULL, cam->projection, cam->modelview,
                               transparent);
    finish(o, image, result, stats);
    free(ranks);
    free(bytes);
}
