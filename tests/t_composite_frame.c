/* ranks: 1 2 3 4 5 8 */
/* t_composite_frame.c - icetCompositeImage with the SEQUENTIAL strategy
 * and every single-image strategy against the serial reference.
 *
 * Each rank makes a random image of the global viewport from a seed (so
 * every rank can remake everyone's), with garbage outside its valid-pixel
 * viewport that must never reach the result.  The display rank's image
 * must equal the reference composite of all ranks' valid pixels in the
 * compose order, with the background rule: Z_BUFFER fills empty pixels
 * with the requested colour; BLEND leaves them transparent black unless
 * ICET_CORRECT_COLORED_BACKGROUND is on, which blends the result over the
 * colour.  Z_BUFFER exactly (depth ties go to the front-most rank when
 * ordered), BLEND within 1/255 per blend step (UBYTE) or 1e-6 (FLOAT). */

#include "harness.h"
#include "refcheck.h"
#include "reference.h"

#include <IceT.h>
#include <IceTDevCommunication.h>

#include <stdlib.h>
#include <string.h>

typedef enum { MODE_Z, MODE_Z_ORDERED_TIES, MODE_BLEND } mode_case;
static const char *const mode_names[] = {
    "z-buffer", "z-buffer ordered ties", "ordered blend"
};

/* Backgrounds: none, coloured, coloured with correction (BLEND only). */
typedef enum { BG_ZERO, BG_COLORED, BG_CORRECTED } bg_case;
/* k/255 values, so float and byte forms agree exactly. */
static const float bg_color[4] = { 51/255.0f, 102/255.0f, 0.0f, 1.0f };

typedef struct {
    mode_case mode;
    IceTEnum color_format;
    int width, height;       /* global viewport = the one tile */
    int tile_x, tile_y;      /* its position on the display */
    int use_viewports;       /* random valid-pixel viewports, else NULL */
    bg_case bg;
    int display;             /* display rank (of tile 0) */
    int two_tiles;           /* split into left and right tiles */
    int collect;             /* ICET_COLLECT_IMAGES */
    unsigned long long seed;
} frame_case;

/* Rank r's inputs: its image (what lies inside its viewport counts), the
 * garbage outside, and the viewport. */
typedef struct {
    ref_image valid;
    ref_image garbage;
    int viewport[4];
} rank_input;

static int make_input(const frame_case *c, int rank, rank_input *in)
{
    th_rng rng;
    ref_random_spec spec;
    IceTEnum mode = c->mode == MODE_BLEND ? ICET_COMPOSITE_MODE_BLEND
                                          : ICET_COMPOSITE_MODE_Z_BUFFER;
    if (!ref_image_init(&in->valid, c->width, c->height)) return 0;
    if (!ref_image_init(&in->garbage, c->width, c->height)) {
        ref_image_free(&in->valid);
        return 0;
    }
    th_rng_seed(&rng, c->seed*1000033ull + (unsigned long long)rank*104729ull
                      + 5ull);
    spec.mode = mode;
    spec.color_format = c->color_format;
    spec.depth_format = mode == ICET_COMPOSITE_MODE_BLEND
                        ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT;
    spec.density = 0.3 + 0.1*(rank % 6);
    spec.run_length = 1 + rank % 5;
    spec.depth_levels = c->mode == MODE_Z_ORDERED_TIES ? 3 : 0;
    spec.garbage = mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_random_image(&rng, &spec, &in->valid);
    /* Garbage that would show if read: dense and active. */
    spec.density = 1.0;
    spec.depth_levels = 0;
    ref_random_image(&rng, &spec, &in->garbage);
    if (c->use_viewports) {
        in->viewport[0] = th_rng_range(&rng, 0, c->width - 1);
        in->viewport[1] = th_rng_range(&rng, 0, c->height - 1);
        in->viewport[2] = th_rng_range(&rng, 0, c->width - in->viewport[0]);
        in->viewport[3] = th_rng_range(&rng, 0, c->height - in->viewport[1]);
    } else {
        in->viewport[0] = 0;
        in->viewport[1] = 0;
        in->viewport[2] = c->width;
        in->viewport[3] = c->height;
    }
    return 1;
}

static void free_input(rank_input *in)
{
    ref_image_free(&in->valid);
    ref_image_free(&in->garbage);
}

static int inside(const int *vp, int x, int y)
{
    return x >= vp[0] && x < vp[0] + vp[2] && y >= vp[1] && y < vp[1] + vp[3];
}

/* The buffer the rank hands to icetCompositeImage: valid pixels inside
 * the viewport, garbage outside.  (in->valid becomes what counts: empty
 * outside the viewport.) */
static void make_buffer(const frame_case *c, rank_input *in, ref_image *buf)
{
    int x, y;
    for (y = 0; y < c->height; y++) {
        for (x = 0; x < c->width; x++) {
            int p = y*c->width + x;
            const ref_image *src = inside(in->viewport, x, y) ? &in->valid
                                                              : &in->garbage;
            memcpy(buf->color + 4*p, src->color + 4*p, 4*sizeof(double));
            buf->depth[p] = src->depth[p];
            if (!inside(in->viewport, x, y)) {
                memset(in->valid.color + 4*p, 0, 4*sizeof(double));
                in->valid.depth[p] = 1.0;
            }
        }
    }
}

static void random_order(th_rng *rng, int n, int *order)
{
    int i;
    for (i = 0; i < n; i++) order[i] = i;
    for (i = n - 1; i > 0; i--) {
        int j = th_rng_range(rng, 0, i);
        int t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
}

/* The expected tile: every rank's valid pixels composited in order. */
static int expected_image(const frame_case *c, const int *order,
                          ref_image *expected)
{
    int n = th_size(), r, ok = 1;
    rank_input *inputs = calloc((size_t)n, sizeof(*inputs));
    ref_image *images = calloc((size_t)n, sizeof(*images));
    ref_image scratch;
    double bg[4];

    if (inputs == NULL || images == NULL
        || !ref_image_init(&scratch, c->width, c->height)) {
        free(inputs);
        free(images);
        return 0;
    }
    for (r = 0; r < n && ok; r++) {
        ok = make_input(c, r, &inputs[r]);
        if (ok) {
            make_buffer(c, &inputs[r], &scratch);
            images[r] = inputs[r].valid;
        }
    }
    if (ok) {
        if (c->mode == MODE_BLEND) {
            ref_blend_ordered(images, order, n, expected);
        } else {
            ref_z_ordered(images, order, n, expected);
        }
        /* Bytes store the colour as k/255 exactly. */
        for (r = 0; r < 4; r++) {
            bg[r] = c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
                    ? ref_to_ubyte(bg_color[r])/255.0 : (double)bg_color[r];
        }
        if (c->mode != MODE_BLEND) {
            if (c->bg == BG_ZERO) bg[0] = bg[1] = bg[2] = bg[3] = 0.0;
            ref_fill_empty(expected, bg);
        } else if (c->bg == BG_CORRECTED) {
            ref_correct_background(expected, bg);
        }
    }
    for (r = 0; r < n; r++) {
        if (images[r].color != NULL) free_input(&inputs[r]);
    }
    ref_image_free(&scratch);
    free(inputs);
    free(images);
    return ok;
}

/* One frame: composite, then check the displayed (or sliced) image. */
static void run_case(const frame_case *c)
{
    const int rank = th_rank(), n = th_size();
    IceTEnum dformat = c->mode == MODE_BLEND ? ICET_IMAGE_DEPTH_NONE
                                                  : ICET_IMAGE_DEPTH_FLOAT;
    size_t cbytes = ref_color_bytes(c->color_format);
    rank_input mine;
    ref_image buf, expected, got, tile_expected;
    void *color = NULL;
    float *depth = NULL;
    int *order = malloc(sizeof(int)*(size_t)n);
    th_rng rng;
    IceTImage image;
    float bg[4];
    int i, steps;
    IceTInt my_tile = -1;
    int tile_x0 = 0, tile_w = c->width;   /* this rank's tile's columns */

    th_rng_seed(&rng, c->seed + 99ull);
    if (order == NULL) {
        TH_CHECK(0, "out of memory");
        return;
    }
    if (c->mode == MODE_Z) {
        for (i = 0; i < n; i++) order[i] = i;
        icetDisable(ICET_ORDERED_COMPOSITE);
    } else {
        random_order(&rng, n, order);
        icetCompositeOrder(order);
        icetEnable(ICET_ORDERED_COMPOSITE);
    }
    icetCompositeMode(c->mode == MODE_BLEND ? ICET_COMPOSITE_MODE_BLEND
                                            : ICET_COMPOSITE_MODE_Z_BUFFER);
    icetSetColorFormat(c->color_format);
    icetSetDepthFormat(dformat);
    if (c->bg == BG_CORRECTED) icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    else icetDisable(ICET_CORRECT_COLORED_BACKGROUND); /* result only */
    if (c->collect) icetEnable(ICET_COLLECT_IMAGES);
    else icetDisable(ICET_COLLECT_IMAGES);
    icetResetTiles();
    if (c->two_tiles) {
        /* The next rank shows the right half. */
        int w0 = c->width/2;
        icetAddTile(c->tile_x, c->tile_y, w0, c->height, c->display);
        icetAddTile(c->tile_x + w0, c->tile_y, c->width - w0, c->height,
                    (c->display + 1) % n);
    } else {
        icetAddTile(c->tile_x, c->tile_y, c->width, c->height, c->display);
    }
    icetGetIntegerv(ICET_TILE_DISPLAYED, &my_tile);
    if (c->two_tiles && my_tile >= 0) {
        tile_x0 = my_tile == 0 ? 0 : c->width/2;
        tile_w = my_tile == 0 ? c->width/2 : c->width - c->width/2;
    }
    for (i = 0; i < 4; i++) bg[i] = c->bg == BG_ZERO ? 0.0f : bg_color[i];
    TH_CHECK_NO_ICET_ERROR();

    if (!make_input(c, rank, &mine)) {
        TH_CHECK(0, "out of memory");
        free(order);
        return;
    }
    ref_image_init(&buf, c->width, c->height);
    ref_image_init(&expected, c->width, c->height);
    ref_image_init(&got, tile_w, c->height);
    ref_image_init(&tile_expected, tile_w, c->height);
    make_buffer(c, &mine, &buf);
    color = malloc(cbytes*(size_t)(c->width*c->height));
    if (dformat == ICET_IMAGE_DEPTH_FLOAT) {
        depth = malloc(sizeof(float)*(size_t)(c->width*c->height));
    }
    ref_image_export(&buf, c->color_format, dformat, color, depth);

    image = icetCompositeImage(color, depth,
                               c->use_viewports ? mine.viewport : NULL,
                               NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(expected_image(c, order, &expected), "reference failed");
    for (i = 0; i < c->height; i++) {
        memcpy(tile_expected.color + 4*i*tile_w,
               expected.color + 4*(i*c->width + tile_x0),
               4*sizeof(double)*(size_t)tile_w);
    }

    steps = c->mode == MODE_BLEND ? n + (c->bg == BG_CORRECTED) : 0;
    if (c->collect && my_tile < 0) {
        TH_CHECK(icetImageIsNull(image), "rank %d displays nothing but got"
                 " an image", rank);
    } else if (TH_CHECK(!icetImageIsNull(image), "no image")) {
        IceTInt offset = -1, num = -1, tile = -2;
        TH_CHECK_INT(icetImageGetWidth(image), tile_w);
        TH_CHECK_INT(icetImageGetHeight(image), c->height);
        TH_CHECK_INT(icetImageGetColorFormat(image), c->color_format);
        /* ICET_COMPOSITE_ONE_BUFFER (default) drops depth. */
        TH_CHECK_INT(icetImageGetDepthFormat(image), ICET_IMAGE_DEPTH_NONE);
        icetGetIntegerv(ICET_VALID_PIXELS_OFFSET, &offset);
        icetGetIntegerv(ICET_VALID_PIXELS_NUM, &num);
        icetGetIntegerv(ICET_VALID_PIXELS_TILE, &tile);
        if (c->collect) {
            TH_CHECK_INT(tile, my_tile);
            TH_CHECK_INT(offset, 0);
            TH_CHECK_INT(num, tile_w*c->height);
        } else {
            TH_CHECK(num == 0 || tile == 0, "slice of tile %d", (int)tile);
        }
        if (icetImageGetWidth(image) == tile_w
            && icetImageGetHeight(image) == c->height
            && offset >= 0 && num >= 0 && offset + num <= tile_w*c->height) {
            ref_image_import(&got, c->color_format, ICET_IMAGE_DEPTH_NONE,
                             icetImageGetColorConstVoid(image, NULL), NULL);
            /* Compare only the valid slice. */
            for (i = 0; i < tile_w*c->height; i++) {
                if (i < offset || i >= offset + num) {
                    memcpy(got.color + 4*i, tile_expected.color + 4*i,
                           4*sizeof(double));
                }
            }
            RC_CHECK_COLORS(&got, &tile_expected, c->color_format, steps);
        }
        if (!c->collect) {
            /* The slices of all ranks tile the image. */
            IceTInt mine_slice[2], *all = malloc(sizeof(IceTInt)*2*(size_t)n);
            mine_slice[0] = offset;
            mine_slice[1] = num;
            if (all != NULL) {
                long long covered = 0;
                int j;
                icetCommAllgather(mine_slice, 2, ICET_INT, all);
                for (j = 0; j < n; j++) covered += all[2*j + 1];
                TH_CHECK_INT(covered, c->width*c->height);
                for (j = 0; j < n; j++) {
                    int k;
                    for (k = j + 1; k < n; k++) {
                        TH_CHECK(all[2*j + 1] == 0 || all[2*k + 1] == 0
                                 || all[2*j] + all[2*j + 1] <= all[2*k]
                                 || all[2*k] + all[2*k + 1] <= all[2*j],
                                 "slices of ranks %d and %d overlap", j, k);
                    }
                }
                free(all);
            }
        }
    }
    free(color);
    free(depth);
    free(order);
    free_input(&mine);
    ref_image_free(&buf);
    ref_image_free(&expected);
    ref_image_free(&got);
    ref_image_free(&tile_expected);
}

static const int sizes[][2] = { { 1, 1 }, { 5, 3 }, { 64, 33 } };

int t_composite_frame(void)
{
    IceTContext context = icetCreateContext(th_comm());
    int s, m, f, z, v;
    unsigned long long seed = 1;

    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    for (s = 0; s < TH_NUM_SI; s++) {
        icetSingleImageStrategy(th_si_strategies[s]);
        for (m = 0; m <= MODE_BLEND; m++) {
            /* Every size and format with and without viewports; the
             * backgrounds take turns, so each meets every strategy. */
            int num_bg = m == MODE_BLEND ? 3 : 2;
            th_config("sequential %s %s", icetGetSingleImageStrategyName(),
                      mode_names[m]);
            for (f = 0; f < 2; f++) {
                for (z = 0; z < 3; z++) {
                    for (v = 0; v < 2; v++) {
                        frame_case c;
                        c.mode = (mode_case)m;
                        c.color_format = f == 0 ? ICET_IMAGE_COLOR_RGBA_UBYTE
                                                : ICET_IMAGE_COLOR_RGBA_FLOAT;
                        c.width = sizes[z][0];
                        c.height = sizes[z][1];
                        c.tile_x = (int)(seed % 3);
                        c.tile_y = (int)(seed % 2);
                        c.use_viewports = v;
                        c.bg = (bg_case)((seed + (unsigned)s) % (unsigned)num_bg);
                        c.display = (int)(seed % (unsigned)th_size());
                        /* Slices: the largest Z image with viewports. */
                        c.collect = !(m == MODE_Z && z == 2 && v == 1);
                        /* Two tiles (the sequential strategy's loop):
                         * the wider images without viewports. */
                        c.two_tiles = th_size() >= 2 && z > 0 && v == 0;
                        c.seed = seed++;
                        run_case(&c);
                    }
                }
            }
            th_config_end();
        }
    }
    icetDestroyContext(context);
    return th_failures() ? 1 : 0;
}
