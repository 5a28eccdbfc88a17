/* ranks: 1 2 3 4 5 8 */
/* t_single_image.c - every single-image strategy against a serial
 * composite.  Each rank compresses a random image made from a seed; the
 * strategy runs over a compose order; the pieces must tile the image, and
 * collected on the destination they must equal the composite of all
 * ranks' images (regenerated there from the seeds) in that order:
 * Z_BUFFER exactly (depth ties keep the front-most rank), BLEND within
 * 1 LSB per blend step (UBYTE) or relative 1e-5 (FLOAT). */

#include "harness.h"
#include "reference.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Exported by the strategies (src/strategies/common.h), not installed. */
void icetSingleImageCollect(const IceTInt *compose_group,
                            IceTInt group_size,
                            IceTInt image_dest,
                            const IceTSparseImage piece,
                            IceTSizeType piece_offset,
                            IceTImage result_image);

typedef struct {
    IceTEnum strategy;
    IceTEnum mode;
    IceTEnum color_format;
    IceTEnum depth_format;
    int width, height;
    unsigned long long seed;
    int max_pieces;     /* ranks that may hold pixels (0: no limit) */
} si_case;

/* Rank r's input of a case: the same on every rank that makes it.
 * Z_BUFFER uses few depth levels, so ties are common, and garbage colours
 * in empty pixels, which must not leak. */
static int make_input(const si_case *c, int rank, ref_image *img)
{
    th_rng rng;
    ref_random_spec spec;
    if (!ref_image_init(img, c->width, c->height)) return 0;
    th_rng_seed(&rng, c->seed*1000003ull + (unsigned long long)rank*7919ull
                      + 17ull);
    spec.mode = c->mode;
    spec.color_format = c->color_format;
    spec.depth_format = c->depth_format;
    spec.density = 0.25 + 0.15*(rank % 5);
    spec.run_length = 1 + rank % 4;
    spec.depth_levels = c->mode == ICET_COMPOSITE_MODE_Z_BUFFER ? 3 : 0;
    spec.garbage = c->mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_random_image(&rng, &spec, img);
    return 1;
}

/* An IceTImage of the current formats over malloc'ed memory. */
static IceTImage new_image(int width, int height, void **mem)
{
    *mem = malloc((size_t)icetImageBufferSize(width, height));
    if (*mem == NULL) return icetImageNull();
    return icetImageAssignBuffer(*mem, width, height);
}

static double *expected_background(double bg[4])
{
    IceTFloat color[4] = { 0, 0, 0, 0 };
    int i;
    icetGetFloatv(ICET_BACKGROUND_COLOR, color);
    for (i = 0; i < 4; i++) bg[i] = color[i];
    return bg;
}

/* The pieces (offset, pixels) of all ranks tile [0, total) exactly.
 * Returns the number of ranks with pixels, or -1 after a failure. */
static int check_tiling(IceTSizeType offset, IceTSizeType pixels,
                        IceTSizeType total, int n)
{
    IceTInt mine[2], *all;
    IceTSizeType covered = 0;
    int holders = 0, i, ok = 1;

    all = malloc(2*(size_t)n*sizeof(IceTInt));
    if (!TH_CHECK(all != NULL, "out of memory")) return -1;
    mine[0] = offset;
    mine[1] = pixels;
    icetCommAllgather(mine, 2, ICET_INT, all);
    /* Walk the pieces in offset order: each must start where the last
     * one ended.  n is small, so a scan per step is fine. */
    while (ok && covered < total) {
        int found = -1;
        for (i = 0; i < n; i++) {
            if (all[2*i + 1] > 0 && all[2*i] == covered) found = i;
        }
        ok = TH_CHECK(found >= 0, "no piece starts at pixel %d of %d",
                      (int)covered, (int)total);
        if (ok) {
            covered += all[2*found + 1];
            all[2*found + 1] = -all[2*found + 1];  /* used */
        }
    }
    for (i = 0; ok && i < n; i++) {
        if (all[2*i + 1] < 0) holders++;
        ok = TH_CHECK(all[2*i + 1] <= 0, "rank %d's piece at %d (%d pixels)"
                      " overlaps or passes the end", i, (int)all[2*i],
                      (int)all[2*i + 1]);
    }
    ok = ok && TH_CHECK(covered == total, "pieces cover %d of %d pixels",
                        (int)covered, (int)total);
    free(all);
    return ok ? holders : -1;
}

/* Compares the collected image with the serial composite. */
static void check_result(const si_case *c, const IceTInt *order, int n,
                         IceTImage result)
{
    ref_image *inputs = calloc((size_t)n, sizeof(ref_image));
    int *ord = malloc((size_t)n*sizeof(int));
    ref_image expect, got;
    double bg[4], tol;
    IceTSizeType pixel_size;
    int i, p, ch, pixels = c->width*c->height, bad = 0;

    if (!TH_CHECK(inputs != NULL && ord != NULL, "out of memory")) {
        free(inputs);
        free(ord);
        return;
    }
    for (i = 0; i < n; i++) {
        make_input(c, i, &inputs[i]);
        ord[i] = order[i];
    }
    ref_image_init(&expect, c->width, c->height);
    ref_image_init(&got, c->width, c->height);
    expected_background(bg);
    if (c->mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        ref_z_ordered(inputs, ord, n, &expect);
        ref_fill_empty(&expect, bg);
        tol = 0.0;
    } else {
        ref_blend_ordered(inputs, ord, n, &expect);
        for (p = 0; p < pixels; p++) {
            if (expect.color[4*p + 3] == 0.0) {
                memcpy(&expect.color[4*p], bg, sizeof(bg));
            }
        }
        tol = c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
            ? ((n - 1) + 1e-6)/255.0 : 1e-5;
    }
    ref_image_import(&got, c->color_format, c->depth_format,
                     icetImageGetColorConstVoid(result, &pixel_size),
                     c->depth_format == ICET_IMAGE_DEPTH_FLOAT
                         ? icetImageGetDepthcf(result) : NULL);
    for (p = 0; p < pixels && bad < 3; p++) {
        for (ch = 0; ch < 4; ch++) {
            double e = expect.color[4*p + ch], g = got.color[4*p + ch];
            double limit = c->color_format == ICET_IMAGE_COLOR_RGBA_FLOAT
                         ? tol*(1.0 + fabs(e)) : tol;
            if (!TH_CHECK(fabs(e - g) <= limit, "pixel %d channel %d: got"
                          " %.7g, expected %.7g", p, ch, g, e)) {
                bad++;
                break;
            }
        }
        if (c->depth_format == ICET_IMAGE_DEPTH_FLOAT
            && !TH_CHECK(got.depth[p] == expect.depth[p],
                         "pixel %d depth: got %.9g, expected %.9g", p,
                         got.depth[p], expect.depth[p])) {
            bad++;
        }
    }
    for (i = 0; i < n; i++) ref_image_free(&inputs[i]);
    ref_image_free(&expect);
    ref_image_free(&got);
    free(inputs);
    free(ord);
}

/* One composite of case c over order, collected on order[dest]. */
static void run_case(const si_case *c, const IceTInt *order, int dest)
{
    int n = th_size(), me = th_rank(), holders;
    ref_image input;
    void *image_mem = NULL, *sparse_mem = NULL, *result_mem = NULL;
    IceTImage image, result = icetImageNull();
    IceTSparseImage sparse, piece = icetSparseImageNull();
    IceTSizeType offset = -1, total = c->width*c->height, pixel_size;

    icetCompositeMode(c->mode);
    icetSetColorFormat(c->color_format);
    icetSetDepthFormat(c->depth_format);
    if (!TH_CHECK(make_input(c, me, &input), "out of memory")) return;
    image = new_image(c->width, c->height, &image_mem);
    sparse_mem = malloc((size_t)icetSparseImageBufferSize(c->width,
                                                          c->height));
    if (!TH_CHECK(image_mem != NULL && sparse_mem != NULL, "no memory")) {
        ref_image_free(&input);
        free(image_mem);
        free(sparse_mem);
        return;
    }
    ref_image_export(&input, c->color_format, c->depth_format,
                     icetImageGetColorVoid(image, &pixel_size),
                     c->depth_format == ICET_IMAGE_DEPTH_FLOAT
                         ? icetImageGetDepthf(image) : NULL);
    sparse = icetSparseImageAssignBuffer(sparse_mem, c->width, c->height);
    icetCompressImage(image, sparse);
    TH_CHECK_NO_ICET_ERROR();

    icetInvokeSingleImageStrategy(c->strategy, order, n, dest, sparse,
                                  &piece, &offset);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(!icetSparseImageIsNull(piece), "null piece");
    holders = check_tiling(offset, icetSparseImageGetNumPixels(piece),
                           total, n);
    if (holders >= 0 && c->max_pieces > 0) {
        TH_CHECK(holders <= c->max_pieces, "%d ranks hold pixels, at most"
                 " %d allowed", holders, c->max_pieces);
    }
    if (c->strategy == ICET_SINGLE_IMAGE_STRATEGY_TREE && me == order[dest]) {
        TH_CHECK(icetSparseImageGetNumPixels(piece) == total && offset == 0,
                 "tree leaves %d pixels at %d on the destination",
                 (int)icetSparseImageGetNumPixels(piece), (int)offset);
    }

    if (me == order[dest]) {
        result = new_image(c->width, c->height, &result_mem);
        TH_CHECK(result_mem != NULL, "out of memory");
    }
    icetSingleImageCollect(order, n, dest, piece, offset, result);
    TH_CHECK_NO_ICET_ERROR();
    if (me == order[dest] && result_mem != NULL) {
        check_result(c, order, n, result);
    }

    ref_image_free(&input);
    free(image_mem);
    free(sparse_mem);
    free(result_mem);
}

/* Compose order o of n ranks: identity, reversed, or shuffled. */
static void make_order(int o, int n, unsigned long long seed, IceTInt *order)
{
    th_rng rng;
    int i;
    th_rng_seed(&rng, seed + 99ull);
    for (i = 0; i < n; i++) order[i] = o == 1 ? n - 1 - i : i;
    if (o >= 2) {
        for (i = n - 1; i > 0; i--) {
            int j = th_rng_range(&rng, 0, i);
            IceTInt t = order[i];
            order[i] = order[j];
            order[j] = t;
        }
    }
}

static void strategies_against_reference(void)
{
    static const int sizes[][2] = { {1, 1}, {3, 1}, {7, 5}, {64, 33},
                                    {0, 3} };
    static const struct { IceTEnum mode, color, depth; const char *name; }
        formats[] = {
        { ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
          ICET_IMAGE_DEPTH_FLOAT, "z ubyte" },
        { ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_FLOAT,
          ICET_IMAGE_DEPTH_FLOAT, "z float" },
        { ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
          ICET_IMAGE_DEPTH_NONE, "blend ubyte" },
        { ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
          ICET_IMAGE_DEPTH_NONE, "blend float" },
    };
    int n = th_size();
    IceTInt *order = malloc((size_t)n*sizeof(IceTInt));
    unsigned long long seed = 1;
    int s, f, z, o;

    if (!TH_CHECK(order != NULL, "out of memory")) return;
    for (s = 0; s < TH_NUM_SI; s++) {
        for (f = 0; f < (int)(sizeof(formats)/sizeof(formats[0])); f++) {
            for (z = 0; z < (int)(sizeof(sizes)/sizeof(sizes[0])); z++) {
                si_case c;
                c.strategy = th_si_strategies[s];
                c.mode = formats[f].mode;
                c.color_format = formats[f].color;
                c.depth_format = formats[f].depth;
                c.width = sizes[z][0];
                c.height = sizes[z][1];
                c.max_pieces = 0;
                th_config("%s, %s, %dx%d, %d ranks",
                          icetSingleImageStrategyNameFromEnum(c.strategy),
                          formats[f].name, c.width, c.height, n);
                for (o = 0; o < 3; o++) {
                    c.seed = seed++;
                    make_order(o, n, c.seed, order);
                    if (o == 1) {
                        icetDisable(ICET_INTERLACE_IMAGES);
                    } else {
                        icetEnable(ICET_INTERLACE_IMAGES);
                    }
                    /* Destinations: first, last and middle position. */
                    run_case(&c, order, o == 0 ? 0 : o == 1 ? n - 1 : n/2);
                }
                th_config_end();
            }
        }
    }
    icetEnable(ICET_INTERLACE_IMAGES);
    free(order);
}

/* Radix-k and radix-kr with every k and split limits 0, 1, 2 and k. */
static void radixk_parameters(void)
{
    static const IceTEnum radix[] = { ICET_SINGLE_IMAGE_STRATEGY_RADIXK,
                                      ICET_SINGLE_IMAGE_STRATEGY_RADIXKR };
    int n = th_size();
    IceTInt *order = malloc((size_t)n*sizeof(IceTInt));
    unsigned long long seed = 5000;
    int k, sp, r;

    if (!TH_CHECK(order != NULL, "out of memory")) return;
    for (k = 2; k <= 8; k++) {
        const int splits[4] = { 0, 1, 2, k };
        for (sp = 0; sp < 4; sp++) {
            th_config("radix-k/kr, magic k %d, max split %d, %d ranks", k,
                      splits[sp], n);
            icetStateSetInteger(ICET_MAGIC_K, k);
            icetStateSetInteger(ICET_MAX_IMAGE_SPLIT, splits[sp]);
            for (r = 0; r < 2; r++) {
                si_case c;
                c.strategy = radix[r];
                c.max_pieces = splits[sp] < 1 ? 1 : splits[sp];
                c.seed = seed++;
                c.mode = r == 0 ? ICET_COMPOSITE_MODE_Z_BUFFER
                                : ICET_COMPOSITE_MODE_BLEND;
                c.color_format = r == 0 ? ICET_IMAGE_COLOR_RGBA_UBYTE
                                        : ICET_IMAGE_COLOR_RGBA_FLOAT;
                c.depth_format = r == 0 ? ICET_IMAGE_DEPTH_FLOAT
                                        : ICET_IMAGE_DEPTH_NONE;
                c.width = 13;
                c.height = 3;
                make_order(2, n, c.seed, order);
                run_case(&c, order, n - 1);
                c.mode = ICET_COMPOSITE_MODE_BLEND;
                c.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
                c.depth_format = ICET_IMAGE_DEPTH_NONE;
                c.width = 2;
                c.height = 1;
                c.seed = seed++;
                make_order(1, n, c.seed, order);
                run_case(&c, order, 0);
            }
            th_config_end();
        }
    }
    free(order);
}

int t_single_image(void)
{
    IceTContext context = icetCreateContext(th_comm());
    strategies_against_reference();
    radixk_parameters();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
