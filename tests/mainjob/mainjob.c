/* mainjob.c - the main job, classic half: every rank ray-casts its piece
 * of a procedural scene (scene.h) and IceT composites the frame twice
 * through icetCompositeImage on one tile shown by rank 0:
 *
 *   Z_BUFFER  the opaque objects, colour + depth;
 *   BLEND     everything (translucent spheres over opaque objects),
 *             premultiplied colour, ranks in visibility order
 *             (icetCompositeOrder, nearest cell first).
 *
 * Rank 0 then renders the same scene alone and compares: the Z-buffer
 * composite must equal the single-process render exactly; the blend
 * composite must equal the pieces blended front to back in one process
 * within 1 LSB per blend (UBYTE; the two round at different places) or
 * 2^-20 per blend (float).  It writes four pictures into the output folder
 * and prints "mainjob: ok", or "mainjob: FAILED" and exits non-zero.
 *
 *   mpiexec -n 4 mainjob [-s WxH] [-t STRATEGY] [-i SINGLE] [-f ubyte|float]
 *                        [-r SEED] [-o OUTDIR]
 */

#define _POSIX_C_SOURCE 200809L

#include <IceT.h>
#include <IceTMPI.h>

#include "png_write.h"
#include "scene.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_SIDE 4096

typedef struct options {
    int width, height;
    IceTEnum strategy, single_image;
    int float_colour;
    unsigned seed;
    const char *out_dir;
} options;

typedef struct named_enum { const char *name; IceTEnum value; } named_enum;

static const named_enum strategies[] = {
    { "sequential", ICET_STRATEGY_SEQUENTIAL }, { "direct", ICET_STRATEGY_DIRECT },
    { "split", ICET_STRATEGY_SPLIT }, { "reduce", ICET_STRATEGY_REDUCE },
    { "vtree", ICET_STRATEGY_VTREE }, { NULL, 0 } };
static const named_enum single_images[] = {
    { "automatic", ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC },
    { "bswap", ICET_SINGLE_IMAGE_STRATEGY_BSWAP },
    { "bswap-folding", ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING },
    { "tree", ICET_SINGLE_IMAGE_STRATEGY_TREE },
    { "radixk", ICET_SINGLE_IMAGE_STRATEGY_RADIXK },
    { "radixkr", ICET_SINGLE_IMAGE_STRATEGY_RADIXKR }, { NULL, 0 } };

/* Background of the Z-buffer picture; (k + 0.5)/255, so IceT's truncating
 * byte conversion gives k without doubt. */
static const IceTFloat background[4] = {
    30.5f/255.0f, 34.5f/255.0f, 44.5f/255.0f, 1.0f };

static int lookup(const named_enum *table, const char *name, IceTEnum *value)
{
    for (; table->name != NULL; ++table) {
        if (strcmp(table->name, name) == 0) {
            *value = table->value;
            return 0;
        }
    }
    return -1;
}

static void usage(const char *program)
{
    fprintf(stderr,
        "usage: %s [-s WxH|-s N] [-t STRATEGY] [-i SINGLE_IMAGE_STRATEGY]\n"
        "          [-f ubyte|float] [-r SEED] [-o OUTDIR]\n"
        "  -s  image size (default 640x480)\n"
        "  -t  sequential (default), direct, split, reduce, vtree\n"
        "  -i  automatic (default), bswap, bswap-folding, tree, radixk, radixkr\n"
        "  -f  colour format (default ubyte)\n"
        "  -r  scene seed (default 1)\n"
        "  -o  output folder (default ./out)\n", program);
}

/* Returns 0, or -1 on a bad command line. */
static int parse_options(int argc, char **argv, options *opt)
{
    int i;
    opt->width = 640;
    opt->height = 480;
    opt->strategy = ICET_STRATEGY_SEQUENTIAL;
    opt->single_image = ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC;
    opt->float_colour = 0;
    opt->seed = 1;
    opt->out_dir = "out";
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i], *value = i + 1 < argc ? argv[i + 1] : NULL;
        if (value == NULL || arg[0] != '-' || arg[1] == '\0' || arg[2] != '\0') {
            return -1;
        }
        ++i;
        switch (arg[1]) {
        case 's': {
            char tail = 0;
            int n = sscanf(value, "%dx%d%c", &opt->width, &opt->height, &tail);
            if (n == 1) opt->height = opt->width;
            if (n < 1 || n > 2) return -1;
            if (opt->width < 1 || opt->width > MAX_SIDE
                || opt->height < 1 || opt->height > MAX_SIDE) {
                fprintf(stderr, "mainjob: each side must be in 1..%d\n", MAX_SIDE);
                return -1;
            }
            break;
        }
        case 't':
            if (lookup(strategies, value, &opt->strategy)) return -1;
            break;
        case 'i':
            if (lookup(single_images, value, &opt->single_image)) return -1;
            break;
        case 'f':
            if (strcmp(value, "ubyte") == 0) opt->float_colour = 0;
            else if (strcmp(value, "float") == 0) opt->float_colour = 1;
            else return -1;
            break;
        case 'r':
            opt->seed = (unsigned)strtoul(value, NULL, 10);
            break;
        case 'o':
            opt->out_dir = value;
            break;
        default:
            return -1;
        }
    }
    return 0;
}

/* mkdir -p */
static int make_directory(const char *path)
{
    char partial[4096];
    size_t i, n = strlen(path);
    if (n == 0 || n >= sizeof(partial)) {
        fprintf(stderr, "mainjob: bad output directory \"%s\"\n", path);
        return -1;
    }
    for (i = 1; i <= n; ++i) {
        if (path[i] != '/' && path[i] != '\0') continue;
        memcpy(partial, path, i);
        partial[i] = '\0';
        if (mkdir(partial, 0777) != 0 && errno != EEXIST) {
            perror(partial);
            return -1;
        }
    }
    return 0;
}

/* ---- pixels ---------------------------------------------------------- */

static size_t colour_bytes(const options *opt)
{
    return (size_t)opt->width*(size_t)opt->height*(opt->float_colour ? 16u : 4u);
}

static double channel(const void *colour, int float_colour, size_t i)
{
    return float_colour ? (double)((const float *)colour)[i]
                        : ((const unsigned char *)colour)[i]/255.0;
}

/* Largest channel difference, in LSB for bytes; *num_pixels counts the
 * pixels that differ at all. */
static double max_difference(const void *a, const void *b, int float_colour,
                             size_t num, long *num_pixels)
{
    double worst = 0.0, scale = float_colour ? 1.0 : 255.0;
    size_t p;
    int c;
    *num_pixels = 0;
    for (p = 0; p < num; ++p) {
        int differs = 0;
        for (c = 0; c < 4; ++c) {
            double d = fabs(channel(a, float_colour, 4*p + c)
                            - channel(b, float_colour, 4*p + c))*scale;
            if (d > 0.0) differs = 1;
            if (d > worst) worst = d;
        }
        *num_pixels += differs;
    }
    return worst;
}

/* One byte channel of premultiplied front over back, rounded to nearest. */
static unsigned char over_byte(unsigned front, unsigned back, unsigned front_alpha)
{
    unsigned v = front + (back*(255u - front_alpha) + 127u)/255u;
    return (unsigned char)(v > 255u ? 255u : v);
}

/* back := front over back, for every pixel. */
static void blend_under(const void *front, void *back, int float_colour,
                        size_t num)
{
    size_t p;
    int c;
    for (p = 0; p < num; ++p) {
        if (float_colour) {
            const float *f = (const float *)front + 4*p;
            float *b = (float *)back + 4*p;
            const float keep = 1.0f - f[3];
            for (c = 0; c < 4; ++c) b[c] = f[c] + b[c]*keep;
        } else {
            const unsigned char *f = (const unsigned char *)front + 4*p;
            unsigned char *b = (unsigned char *)back + 4*p;
            for (c = 0; c < 4; ++c) b[c] = over_byte(f[c], b[c], f[3]);
        }
    }
}

/* Writes premultiplied colour flattened over the background, top row
 * first.  Returns 0 or -1. */
static int write_picture(const options *opt, const char *name, const void *colour)
{
    const int w = opt->width, h = opt->height;
    unsigned char *rgba = malloc((size_t)w*(size_t)h*4);
    char path[4200];
    int x, y, c, rc;

    if (rgba == NULL) {
        fprintf(stderr, "mainjob: out of memory\n");
        return -1;
    }
    for (y = 0; y < h; ++y) {
        for (x = 0; x < w; ++x) {
            const size_t src = 4*((size_t)y*(size_t)w + (size_t)x);
            unsigned char *dst = rgba + 4*((size_t)(h - 1 - y)*(size_t)w + (size_t)x);
            const double alpha = channel(colour, opt->float_colour, src + 3);
            for (c = 0; c < 3; ++c) {
                double v = channel(colour, opt->float_colour, src + c)
                         + background[c]*(1.0 - alpha);
                v = v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
                dst[c] = (unsigned char)lround(255.0*v);
            }
            dst[3] = 255;
        }
    }
    snprintf(path, sizeof(path), "%s/%s", opt->out_dir, name);
    rc = png_write_rgba(path, rgba, w, h);
    if (rc == 0) printf("mainjob: wrote %s (%d x %d)\n", path, w, h);
    free(rgba);
    return rc;
}

/* ---- one composite ------------------------------------------------------ */

typedef struct pass_result {
    double render_time, composite_time;  /* slowest rank */
    int failures;
} pass_result;

/* Renders this rank's piece for `pass` and composites it; rank 0 copies the
 * final colour into `result`. */
static pass_result composite_pass(const options *opt, const scene *s,
                                  const scene_camera *cam, int pass,
                                  const int *order, void *result)
{
    const size_t num = (size_t)opt->width*(size_t)opt->height;
    int rank;
    const int blend = pass == SCENE_PASS_BLEND;
    const IceTEnum format = opt->float_colour ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                              : ICET_IMAGE_COLOR_RGBA_UBYTE;
    static const IceTFloat transparent[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    pass_result out = { 0.0, 0.0, 0 };
    double projection[16], modelview[16], box[6], times[2], t0;
    void *colour = malloc(colour_bytes(opt));
    float *depth = blend ? NULL : malloc(num*sizeof(float));
    IceTImage image;

    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (colour == NULL || (!blend && depth == NULL)) {
        fprintf(stderr, "mainjob: rank %d: out of memory\n", rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    scene_matrices(cam, projection, modelview);
    t0 = icetWallTime();
    if (scene_render(s, cam, rank, pass, opt->float_colour, colour, depth)) {
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    times[0] = icetWallTime() - t0;

    icetSetColorFormat(format);
    icetSetDepthFormat(blend ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT);
    if (blend) {
        IceTInt ranks[64];
        int i;
        for (i = 0; i < s->num_pieces; ++i) ranks[i] = order[i];
        icetCompositeMode(ICET_COMPOSITE_MODE_BLEND); /* translucent */
        icetCompositeOrder(ranks);
        icetEnable(ICET_ORDERED_COMPOSITE);
    } else {
        icetCompositeMode(ICET_COMPOSITE_MODE_Z_BUFFER); /* opaque */
        icetDisable(ICET_ORDERED_COMPOSITE);
    }
    scene_piece_bounds(s, rank, pass, box);
    icetBoundingBoxd(box[0], box[1], box[2], box[3], box[4], box[5]);

    t0 = icetWallTime();
    image = icetCompositeImage(colour, depth, NULL, projection, modelview,
                               blend ? transparent : background);
    times[1] = icetWallTime() - t0;
    if (icetGetError() != ICET_NO_ERROR) {
        fprintf(stderr, "mainjob: rank %d: IceT reported a problem in the %s pass\n",
                rank, blend ? "blend" : "z-buffer");
        ++out.failures;
    }
    if (rank == 0) {
        if (icetImageIsNull(image) || icetImageGetWidth(image) != opt->width
            || icetImageGetHeight(image) != opt->height) {
            fprintf(stderr, "mainjob: the composite is not a %d x %d image\n",
                    opt->width, opt->height);
            memset(result, 0, colour_bytes(opt));
            ++out.failures;
        } else if (opt->float_colour) {
            icetImageCopyColorf(image, result, format);
        } else {
            icetImageCopyColorub(image, result, format);
        }
    }
    {
        double slowest[2];
        MPI_Reduce(times, slowest, 2, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        out.render_time = slowest[0];
        out.composite_time = slowest[1];
    }
    free(depth);
    free(colour);
    return out;
}

/* ---- rank 0's serial renders and checks ------------------------------------ */

/* The whole scene alone; misses get the background IceT writes. */
static int serial_zbuffer(const options *opt, const scene *s,
                          const scene_camera *cam, void *colour)
{
    const size_t num = (size_t)opt->width*(size_t)opt->height;
    float *depth = malloc(num*sizeof(float));
    size_t p;
    int c;
    if (depth == NULL || scene_render(s, cam, -1, SCENE_PASS_OPAQUE,
                                      opt->float_colour, colour, depth)) {
        free(depth);
        return -1;
    }
    for (p = 0; p < num; ++p) {
        if (depth[p] < 1.0f) continue;
        for (c = 0; c < 4; ++c) {
            if (opt->float_colour) {
                ((float *)colour)[4*p + c] = background[c];
            } else {
                ((unsigned char *)colour)[4*p + c] =
                    (unsigned char)(255.0f*background[c]);
            }
        }
    }
    free(depth);
    return 0;
}

/* Every piece rendered in turn and blended front to back. */
static int serial_blend(const options *opt, const scene *s,
                        const scene_camera *cam, const int *order, void *colour)
{
    const size_t num = (size_t)opt->width*(size_t)opt->height;
    void *piece = malloc(colour_bytes(opt));
    int k;
    if (piece == NULL) return -1;
    memset(colour, 0, colour_bytes(opt));
    for (k = s->num_pieces - 1; k >= 0; --k) {
        if (scene_render(s, cam, order[k], SCENE_PASS_BLEND,
                         opt->float_colour, piece, NULL)) {
            free(piece);
            return -1;
        }
        blend_under(piece, colour, opt->float_colour, num);
    }
    free(piece);
    return 0;
}

static int check_and_write(const options *opt, const scene *s,
                           const scene_camera *cam, const int *order,
                           const void *zbuffer, const void *blended)
{
    const size_t num = (size_t)opt->width*(size_t)opt->height;
    const int blends = s->num_pieces - 1;
    const double allowed = blends*(opt->float_colour ? ldexp(1.0, -20) : 1.0);
    const char *unit = opt->float_colour ? "" : " LSB";
    void *serial = malloc(colour_bytes(opt));
    void *whole = malloc(colour_bytes(opt));
    double diff;
    long pixels;
    int failures = 0;

    if (serial == NULL || whole == NULL || make_directory(opt->out_dir)) {
        free(serial); free(whole);
        return 1;
    }
    if (serial_zbuffer(opt, s, cam, serial)) {
        ++failures;
        goto done;
    }
    diff = max_difference(zbuffer, serial, opt->float_colour, num, &pixels);
    printf("mainjob: z-buffer composite vs serial render: max difference %g%s"
           " (%ld pixels differ), required 0\n", diff, unit, pixels);
    if (diff != 0.0) ++failures;
    failures += write_picture(opt, "classic_zbuffer.png", zbuffer) != 0;
    failures += write_picture(opt, "serial_zbuffer.png", serial) != 0;

    if (serial_blend(opt, s, cam, order, serial)) {
        ++failures;
        goto done;
    }
    diff = max_difference(blended, serial, opt->float_colour, num, &pixels);
    printf("mainjob: blend composite vs serial blend of the pieces: max difference"
           " %g%s (%ld pixels differ), allowed %g (%d blends)\n",
           diff, unit, pixels, allowed, blends);
    if (diff > allowed) ++failures;
    if (scene_render(s, cam, -1, SCENE_PASS_BLEND, opt->float_colour, whole, NULL) == 0) {
        diff = max_difference(blended, whole, opt->float_colour, num, &pixels);
        printf("mainjob: blend composite vs whole scene cast at once: max difference"
               " %g%s (%ld pixels; not checked: each piece rounds on its own)\n",
               diff, unit, pixels);
    }
    failures += write_picture(opt, "classic_blend.png", blended) != 0;
    failures += write_picture(opt, "serial_blend.png", serial) != 0;
done:
    free(serial);
    free(whole);
    return failures;
}

int main(int argc, char **argv)
{
    options opt;
    scene s;
    scene_camera cam;
    int rank, num_ranks, failures = 0, total_failures = 0, i;
    int *order;
    void *zbuffer = NULL, *blended = NULL;
    pass_result z, b;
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
    if (num_ranks > 64) {
        if (rank == 0) fprintf(stderr, "mainjob: at most 64 ranks\n");
        MPI_Finalize();
        return 2;
    }
    order = malloc((size_t)num_ranks*sizeof(int));
    if (order == NULL || scene_build(&s, num_ranks, opt.seed)) {
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    scene_camera_init(&cam, opt.width, opt.height);
    scene_visibility_order(&s, &cam, order);
    if (rank == 0) {
        zbuffer = malloc(colour_bytes(&opt));
        blended = malloc(colour_bytes(&opt));
        if (zbuffer == NULL || blended == NULL) MPI_Abort(MPI_COMM_WORLD, 1);
    }

    world = icetCreateMPICommunicator(MPI_COMM_WORLD);
    context = icetCreateContext(world);
    icetDestroyMPICommunicator(world);
    icetResetTiles();
    icetAddTile(0, 0, opt.width, opt.height, 0);
    icetStrategy(opt.strategy);
    icetSingleImageStrategy(opt.single_image);
    if (icetGetError() != ICET_NO_ERROR) ++failures;

    if (rank == 0) {
        printf("mainjob: %d ranks, %d x %d %s, strategy %s, single-image strategy %s\n",
               num_ranks, opt.width, opt.height,
               opt.float_colour ? "RGBA_FLOAT" : "RGBA_UBYTE",
               icetGetStrategyName(), icetGetSingleImageStrategyName());
        printf("mainjob: scene seed %u: %d x %d pieces, %d objects; visibility order",
               opt.seed, s.grid[0], s.grid[1], s.num_objects);
        for (i = 0; i < num_ranks; ++i) printf(" %d", order[i]);
        printf(" (front first)\n");
    }
    z = composite_pass(&opt, &s, &cam, SCENE_PASS_OPAQUE, order, zbuffer);
    b = composite_pass(&opt, &s, &cam, SCENE_PASS_BLEND, order, blended);
    failures += z.failures + b.failures;
    if (rank == 0) {
        printf("mainjob: z-buffer pass: render %.3f s, icetCompositeImage %.3f s"
               " (slowest rank)\n", z.render_time, z.composite_time);
        printf("mainjob: blend pass:    render %.3f s, icetCompositeImage %.3f s"
               " (slowest rank)\n", b.render_time, b.composite_time);
        failures += check_and_write(&opt, &s, &cam, order, zbuffer, blended);
    }
    icetDestroyContext(context);
    MPI_Reduce(&failures, &total_failures, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        if (total_failures) {
            printf("mainjob: FAILED (%d problems)\n", total_failures);
        } else {
            printf("mainjob: ok; pictures in %s\n", opt.out_dir);
        }
    }
    free(zbuffer);
    free(blended);
    free(order);
    scene_free(&s);
    MPI_Finalize();
    return total_failures ? 1 : 0;
}
