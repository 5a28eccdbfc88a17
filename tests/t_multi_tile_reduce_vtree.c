/* ranks: 1 2 3 4 5 7 8 */
/* t_multi_tile_reduce_vtree.c - the REDUCE and VTREE strategies on tiled
 * displays, against the serial reference.
 *
 * Every configuration is made from a seed that every rank can replay:
 * a grid of tiles of odd sizes (1-pixel-wide columns and rows among
 * them, gaps between columns, the display moved off the origin),
 * distinct random display ranks, and for each rank a rectangle of
 * random pixels with its bounding box.  Pixels outside the rectangle
 * are dense garbage that must never show: the box (slightly inside the
 * rectangle, projected through an orthographic projection and a
 * translating modelview) is all the library may read.  Some ranks have
 * nothing in view (box off the display, or beyond the far plane); some
 * configurations leave a tile that nobody draws into; the layout with
 * a tile per rank has more tiles than ranks with geometry.
 *
 * Each displayed tile must equal the reference composite of every
 * rank's rectangle in visibility order, cut to the tile, with the
 * background rule (Z_BUFFER: empty pixels get the requested colour;
 * BLEND: transparent black unless ICET_CORRECT_COLORED_BACKGROUND, which
 * blends the result over the colour).  Z_BUFFER is exact; where two
 * ranks tie at the front in unordered runs either may win, so those
 * pixels are not compared.  BLEND (REDUCE only, ordered) is within one
 * rounding per blend.  Without ICET_COLLECT_IMAGES, REDUCE leaves slices
 * that must be right and together cover every tile exactly once.
 */

#include "harness.h"
#include "refcheck.h"
#include "reference.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevMatrix.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TILES 8

typedef enum { MODE_Z, MODE_Z_ORDERED_TIES, MODE_BLEND } mode_case;
static const char *const mode_names[] = {
    "z-buffer", "z-buffer ordered ties", "ordered blend"
};

/* Layout shapes; the last gives every rank a tile. */
enum { SHAPE_1X1, SHAPE_2X1, SHAPE_2X2, SHAPE_3X1, SHAPE_THIN,
       SHAPE_PER_RANK, NUM_SHAPES };
static const char *const shape_names[] = {
    "1x1", "2x1", "2x2", "3x1", "thin", "tile per rank"
};

typedef enum { BG_ZERO, BG_COLORED, BG_CORRECTED } bg_case;
static const float bg_color[4] = { 51/255.0f, 102/255.0f, 0.0f, 1.0f };

typedef struct {
    IceTEnum strategy;
    mode_case mode;
    IceTEnum color_format;
    int shape;
    bg_case bg;
    int collect;        /* ICET_COLLECT_IMAGES */
    int one_buffer;     /* ICET_COMPOSITE_ONE_BUFFER */
    int callback;       /* icetDrawFrame instead of icetCompositeImage */
    int floating;       /* ICET_FLOATING_VIEWPORT (callback only) */
    int render_empty;   /* ICET_RENDER_EMPTY_IMAGES (callback only) */
    unsigned long long seed;
} mt_case;

typedef struct {
    int num_tiles;
    int tiles[MAX_TILES][4];
    int display[MAX_TILES];
    int global[4];      /* bounding box of the tiles */
    int hole;           /* a tile nobody draws into, or -1 */
} layout;

/* One rank's frame: its rectangle (empty if nothing in view), what
 * counts of its pixels, the buffer it passes, and its bounds. */
typedef struct {
    int rect[4];        /* global coordinates */
    int nothing;        /* 1 off the display, 2 beyond the far plane */
    ref_image valid;    /* global viewport; empty outside rect */
    ref_image buffer;   /* valid inside rect, garbage outside */
    double box[6];      /* x0 x1 y0 y1 z0 z1, object coordinates */
    double shift[2];    /* modelview translation */
} rank_input;

static void grid_shape(int shape, int np, int *cols, int *rows)
{
    static const int per_rank[9][2] = {
        { 1, 1 }, { 1, 1 }, { 2, 1 }, { 3, 1 }, { 2, 2 },
        { 5, 1 }, { 3, 2 }, { 7, 1 }, { 4, 2 }
    };
    switch (shape) {
    case SHAPE_2X1: *cols = 2; *rows = 1; break;
    case SHAPE_2X2: *cols = 2; *rows = 2; break;
    case SHAPE_3X1: *cols = 3; *rows = 1; break;
    case SHAPE_THIN: *cols = 3; *rows = 2; break;
    case SHAPE_PER_RANK:
        *cols = per_rank[np > 8 ? 8 : np][0];
        *rows = per_rank[np > 8 ? 8 : np][1];
        break;
    default: *cols = 1; *rows = 1; break;
    }
    /* A rank displays at most one tile. */
    while (*cols * *rows > np) {
        if (*rows > 1) (*rows)--;
        else (*cols)--;
    }
}

static void make_layout(const mt_case *c, layout *l)
{
    const int np = th_size();
    int widths[8], heights[8], perm[64];
    int cols, rows, i, j, x, y;
    th_rng rng;

    th_rng_seed(&rng, c->seed*7919ull + 17ull);
    grid_shape(c->shape, np, &cols, &rows);
    for (i = 0; i < cols; i++) {
        widths[i] = th_rng_range(&rng, 1, 9);
        if (c->shape == SHAPE_THIN && i == 1) widths[i] = 1;
    }
    for (j = 0; j < rows; j++) {
        heights[j] = th_rng_range(&rng, 1, 7);
        if (c->shape == SHAPE_THIN && j == 0) heights[j] = 1;
    }
    if (c->shape == SHAPE_1X1) {
        widths[0] = th_rng_range(&rng, 1, 23);
        heights[0] = th_rng_range(&rng, 1, 13);
    }
    for (i = 0; i < np; i++) perm[i] = i;
    for (i = np - 1; i > 0; i--) {
        int k = th_rng_range(&rng, 0, i), t = perm[i];
        perm[i] = perm[k];
        perm[k] = t;
    }
    l->global[0] = th_rng_range(&rng, 0, 3);
    l->global[1] = th_rng_range(&rng, 0, 2);
    l->num_tiles = cols*rows;
    y = l->global[1];
    for (j = 0; j < rows; j++) {
        x = l->global[0];
        for (i = 0; i < cols; i++) {
            int *t = l->tiles[j*cols + i];
            t[0] = x;
            t[1] = y;
            t[2] = widths[i];
            t[3] = heights[j];
            l->display[j*cols + i] = perm[j*cols + i];
            x += widths[i] + th_rng_range(&rng, 0, 1);   /* gaps */
        }
        y += heights[j];
    }
    l->global[2] = 0;
    l->global[3] = y - l->global[1];
    for (i = 0; i < l->num_tiles; i++) {
        int right = l->tiles[i][0] + l->tiles[i][2] - l->global[0];
        if (right > l->global[2]) l->global[2] = right;
    }
    l->hole = (l->num_tiles > 1 && th_rng_range(&rng, 0, 1))
              ? th_rng_range(&rng, 0, l->num_tiles - 1) : -1;
}

static int inside(const int *r, int x, int y)
{
    return x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3];
}

static void random_rect_in(th_rng *rng, const int *area, int *rect)
{
    rect[0] = area[0] + th_rng_range(rng, 0, area[2] - 1);
    rect[1] = area[1] + th_rng_range(rng, 0, area[3] - 1);
    rect[2] = th_rng_range(rng, 1, area[0] + area[2] - rect[0]);
    rect[3] = th_rng_range(rng, 1, area[1] + area[3] - rect[1]);
}

static void free_input(rank_input *in)
{
    ref_image_free(&in->valid);
    ref_image_free(&in->buffer);
}

static int make_input(const mt_case *c, const layout *l, int rank,
                      rank_input *in)
{
    const int gw = l->global[2], gh = l->global[3];
    IceTEnum mode = c->mode == MODE_BLEND ? ICET_COMPOSITE_MODE_BLEND
                                          : ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_random_spec spec;
    ref_image garbage;
    th_rng rng;
    int x, y;

    memset(in, 0, sizeof(*in));
    if (!ref_image_init(&in->valid, gw, gh)
        || !ref_image_init(&in->buffer, gw, gh)
        || !ref_image_init(&garbage, gw, gh)) {
        free_input(in);
        return 0;
    }
    th_rng_seed(&rng, c->seed*1000003ull + (unsigned long long)rank*7333ull
                      + 11ull);
    in->nothing = th_rng_range(&rng, 0, 4) == 0 ? th_rng_range(&rng, 1, 2)
                                                : 0;
    if (!in->nothing) {
        if (l->hole < 0 && th_rng_range(&rng, 0, 1)) {
            random_rect_in(&rng, l->global, in->rect);
        } else {
            int anchor = th_rng_range(&rng, 0, l->num_tiles - 1);
            if (anchor == l->hole) anchor = (anchor + 1) % l->num_tiles;
            random_rect_in(&rng, l->tiles[anchor], in->rect);
        }
    }
    spec.mode = mode;
    spec.color_format = c->color_format;
    spec.depth_format = mode == ICET_COMPOSITE_MODE_BLEND
                        ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT;
    spec.density = 0.4 + 0.1*(rank % 6);
    spec.run_length = 1 + rank % 4;
    spec.depth_levels = c->mode == MODE_Z_ORDERED_TIES ? 3 : 0;
    spec.garbage = mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_random_image(&rng, &spec, &in->valid);
    spec.density = 1.0;
    spec.depth_levels = 0;
    ref_random_image(&rng, &spec, &garbage);
    for (y = 0; y < gh; y++) {
        for (x = 0; x < gw; x++) {
            int p = y*gw + x;
            if (!in->nothing && inside(in->rect, x + l->global[0],
                                       y + l->global[1])) {
                memcpy(in->buffer.color + 4*p, in->valid.color + 4*p,
                       4*sizeof(double));
                in->buffer.depth[p] = in->valid.depth[p];
            } else {
                memcpy(in->buffer.color + 4*p, garbage.color + 4*p,
                       4*sizeof(double));
                in->buffer.depth[p] = garbage.depth[p];
                memset(in->valid.color + 4*p, 0, 4*sizeof(double));
                in->valid.depth[p] = 1.0;
            }
        }
    }
    ref_image_free(&garbage);

    /* The box lies a quarter pixel inside the rectangle, so rounding of
     * the projection cannot widen what the library reads. */
    in->shift[0] = th_rng_range(&rng, -20, 20) + 0.5;
    in->shift[1] = th_rng_range(&rng, -20, 20) - 0.25;
    if (in->nothing == 1) {
        in->rect[0] = l->global[0] + gw + 3;
        in->rect[1] = l->global[1];
        in->rect[2] = 4;
        in->rect[3] = gh;
    }
    in->box[0] = in->rect[0] + 0.25 - in->shift[0];
    in->box[1] = in->rect[0] + in->rect[2] - 0.25 - in->shift[0];
    in->box[2] = in->rect[1] + 0.25 - in->shift[1];
    in->box[3] = in->rect[1] + in->rect[3] - 0.25 - in->shift[1];
    /* The projection maps eye z to -z: [-3,-2] is beyond the far plane. */
    in->box[4] = in->nothing == 2 ? -3.0 : -0.5;
    in->box[5] = in->nothing == 2 ? -2.0 : 0.5;
    if (in->nothing == 2) {
        in->box[0] = l->global[0] + 0.25 - in->shift[0];
        in->box[1] = l->global[0] + gw - 0.25 - in->shift[0];
        in->box[2] = l->global[1] + 0.25 - in->shift[1];
        in->box[3] = l->global[1] + gh - 0.25 - in->shift[1];
    }
    return 1;
}

static void random_order(th_rng *rng, int n, int *order)
{
    int i;
    for (i = 0; i < n; i++) order[i] = i;
    for (i = n - 1; i > 0; i--) {
        int j = th_rng_range(rng, 0, i), t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
}

/* The reference over the global viewport, and where unordered Z_BUFFER
 * may pick either of two front-most pixels. */
static int reference(const mt_case *c, const layout *l, const int *order,
                     ref_image *expected, unsigned char *ambiguous)
{
    const int n = th_size();
    const int num = l->global[2]*l->global[3];
    rank_input *inputs = calloc((size_t)n, sizeof(*inputs));
    ref_image *images = calloc((size_t)n, sizeof(*images));
    int r, p, made = 0, ok = 1;

    if (inputs == NULL || images == NULL) ok = 0;
    for (r = 0; ok && r < n; r++) {
        ok = make_input(c, l, r, &inputs[r]);
        if (ok) {
            images[r] = inputs[r].valid;
            made++;
        }
    }
    if (ok) {
        if (c->mode == MODE_BLEND) {
            ref_blend_ordered(images, order, n, expected);
        } else {
            ref_z_ordered(images, order, n, expected);
        }
        memset(ambiguous, 0, (size_t)num);
        for (p = 0; c->mode == MODE_Z && p < num; p++) {
            for (r = 0; r < n; r++) {
                const ref_image *im = &images[r];
                if (im->depth[p] < 1.0 && im->depth[p] == expected->depth[p]
                    && memcmp(im->color + 4*p, expected->color + 4*p,
                              4*sizeof(double)) != 0) {
                    ambiguous[p] = 1;
                }
            }
        }
    }
    for (r = 0; r < made; r++) free_input(&inputs[r]);
    free(inputs);
    free(images);
    return ok;
}

/* The expected image of a tile: the reference cut out, with the
 * background rule applied. */
static void expected_tile(const mt_case *c, const layout *l,
                          const ref_image *global, int tile, ref_image *out)
{
    const int *t = l->tiles[tile];
    double bg[4];
    int y, i;
    for (y = 0; y < t[3]; y++) {
        int src = (t[1] - l->global[1] + y)*l->global[2]
                + (t[0] - l->global[0]);
        memcpy(out->color + 4*y*t[2], global->color + 4*src,
               4*sizeof(double)*(size_t)t[2]);
        memcpy(out->depth + y*t[2], global->depth + src,
               sizeof(double)*(size_t)t[2]);
    }
    for (i = 0; i < 4; i++) {
        bg[i] = c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
                ? ref_to_ubyte(bg_color[i])/255.0 : (double)bg_color[i];
    }
    if (c->mode != MODE_BLEND) {
        if (c->bg == BG_ZERO) bg[0] = bg[1] = bg[2] = bg[3] = 0.0;
        ref_fill_empty(out, bg);
    } else if (c->bg == BG_CORRECTED) {
        ref_correct_background(out, bg);
    }
}

/* Pixels [offset, offset + num) of the returned image of `tile`. */
static void check_image(const mt_case *c, const layout *l,
                        const ref_image *global,
                        const unsigned char *ambiguous, IceTImage image,
                        int tile, int offset, int num)
{
    const int *t = l->tiles[tile];
    const int pixels = t[2]*t[3];
    IceTEnum dformat = icetImageGetDepthFormat(image);
    ref_image want, got;
    int p, steps;

    if (!TH_CHECK_INT(icetImageGetWidth(image), t[2])
        || !TH_CHECK_INT(icetImageGetHeight(image), t[3])
        || !TH_CHECK(offset >= 0 && num >= 0 && offset + num <= pixels,
                     "slice %d+%d of %d pixels", offset, num, pixels)) {
        return;
    }
    TH_CHECK_INT(icetImageGetColorFormat(image), c->color_format);
    TH_CHECK_INT(dformat, c->one_buffer || c->mode == MODE_BLEND
                               ? ICET_IMAGE_DEPTH_NONE
                               : ICET_IMAGE_DEPTH_FLOAT);
    if (!ref_image_init(&want, t[2], t[3])
        || !ref_image_init(&got, t[2], t[3])) {
        TH_CHECK(0, "out of memory");
        return;
    }
    expected_tile(c, l, global, tile, &want);
    ref_image_import(&got, c->color_format,
                     dformat == ICET_IMAGE_DEPTH_FLOAT
                     ? ICET_IMAGE_DEPTH_FLOAT : ICET_IMAGE_DEPTH_NONE,
                     icetImageGetColorConstVoid(image, NULL),
                     dformat == ICET_IMAGE_DEPTH_FLOAT
                     ? icetImageGetDepthConstVoid(image, NULL) : NULL);
    for (p = 0; p < pixels; p++) {
        int x = p % t[2], y = p / t[2];
        int gp = (t[1] - l->global[1] + y)*l->global[2]
               + (t[0] - l->global[0] + x);
        if (p < offset || p >= offset + num || ambiguous[gp]) {
            memcpy(got.color + 4*p, want.color + 4*p, 4*sizeof(double));
            got.depth[p] = want.depth[p];
        }
    }
    steps = c->mode == MODE_BLEND ? th_size() + (c->bg == BG_CORRECTED) : 0;
    if (!RC_CHECK_COLORS(&got, &want, c->color_format, steps)) {
        th_fail(__FILE__, __LINE__, "%s layout, tile %d (%dx%d at %d,%d),"
                " seed %llu", shape_names[c->shape], tile, t[2], t[3], t[0],
                t[1], c->seed);
    }
    if (dformat == ICET_IMAGE_DEPTH_FLOAT) {
        RC_CHECK_DEPTHS(&got, &want);
    }
    ref_image_free(&want);
    ref_image_free(&got);
}

/* Without collecting, the slices of every tile cover it exactly once. */
static void check_coverage(const layout *l, int tile, int offset, int num)
{
    const int n = th_size();
    IceTInt mine[3], *all = malloc(sizeof(IceTInt)*3*(size_t)n);
    int t, r, s;
    if (all == NULL) {
        TH_CHECK(0, "out of memory");
        return;
    }
    mine[0] = tile;
    mine[1] = offset;
    mine[2] = num;
    icetCommAllgather(mine, 3, ICET_INT, all);
    for (t = 0; t < l->num_tiles; t++) {
        long long covered = 0;
        for (r = 0; r < n; r++) {
            if (all[3*r] != t || all[3*r + 2] == 0) continue;
            covered += all[3*r + 2];
            for (s = r + 1; s < n; s++) {
                if (all[3*s] != t || all[3*s + 2] == 0) continue;
                TH_CHECK(all[3*r + 1] + all[3*r + 2] <= all[3*s + 1]
                         || all[3*s + 1] + all[3*s + 2] <= all[3*r + 1],
                         "tile %d: slices of ranks %d and %d overlap", t, r,
                         s);
            }
        }
        TH_CHECK(covered == (long long)l->tiles[t][2]*l->tiles[t][3],
                 "tile %d: slices cover %lld of %d pixels", t, covered,
                 l->tiles[t][2]*l->tiles[t][3]);
    }
    free(all);
}

/* What the draw callback renders: this rank's buffer (garbage outside
 * its rectangle) in the library's formats, over the global viewport. */
static struct {
    const layout *l;
    const void *color;
    const float *depth;
    size_t cbytes;
    int calls;
} scene;

/* Fills the whole render image: each pixel centre is taken back through
 * the projection IceT passes (tile or floating window times ours) to a
 * display pixel, whose buffer value it gets; off the display, garbage. */
static void draw(const IceTDouble *projection, const IceTDouble *modelview,
                 const IceTFloat *background, const IceTInt *readback,
                 IceTImage result)
{
    const int *g = scene.l->global;
    const int w = (int)icetImageGetWidth(result);
    const int h = (int)icetImageGetHeight(result);
    unsigned char *color = icetImageGetColorVoid(result, NULL);
    float *depth = icetImageGetDepthFormat(result) == ICET_IMAGE_DEPTH_FLOAT
                   ? icetImageGetDepthVoid(result, NULL) : NULL;
    IceTDouble inverse[16];
    int i, j;

    (void)modelview;
    (void)background;
    (void)readback;
    scene.calls++;
    if (!icetMatrixInverse(projection, inverse)) {
        TH_CHECK(0, "draw callback got a singular projection");
        return;
    }
    for (j = 0; j < h; j++) {
        for (i = 0; i < w; i++) {
            IceTDouble ndc[4], eye[4];
            int x, y, p = j*w + i;
            ndc[0] = 2.0*(i + 0.5)/w - 1.0;
            ndc[1] = 2.0*(j + 0.5)/h - 1.0;
            ndc[2] = 0.0;
            ndc[3] = 1.0;
            icetMatrixVectorMultiply(eye, inverse, ndc);
            x = (int)floor(eye[0]/eye[3]) - g[0];
            y = (int)floor(eye[1]/eye[3]) - g[1];
            if (x >= 0 && x < g[2] && y >= 0 && y < g[3]) {
                int q = y*g[2] + x;
                memcpy(color + scene.cbytes*(size_t)p,
                       (const unsigned char *)scene.color
                       + scene.cbytes*(size_t)q, scene.cbytes);
                if (depth != NULL) depth[p] = scene.depth[q];
            } else {
                memset(color + scene.cbytes*(size_t)p, 0x5A, scene.cbytes);
                if (depth != NULL) depth[p] = 0.0f;
            }
        }
    }
}

static void set_state(const mt_case *c, const layout *l, const int *order)
{
    int t;
    icetStrategy(c->strategy);
    if (c->mode == MODE_Z) {
        icetDisable(ICET_ORDERED_COMPOSITE);
    } else {
        icetCompositeOrder(order);
        icetEnable(ICET_ORDERED_COMPOSITE);
    }
    icetCompositeMode(c->mode == MODE_BLEND ? ICET_COMPOSITE_MODE_BLEND
                                            : ICET_COMPOSITE_MODE_Z_BUFFER);
    icetSetColorFormat(c->color_format);
    icetSetDepthFormat(c->mode == MODE_BLEND ? ICET_IMAGE_DEPTH_NONE
                                             : ICET_IMAGE_DEPTH_FLOAT);
    if (c->bg == BG_CORRECTED) icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    else icetDisable(ICET_CORRECT_COLORED_BACKGROUND); /* result only */
    if (c->collect) icetEnable(ICET_COLLECT_IMAGES);
    else icetDisable(ICET_COLLECT_IMAGES);
    if (c->one_buffer) icetEnable(ICET_COMPOSITE_ONE_BUFFER);
    else icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    if (c->floating) icetEnable(ICET_FLOATING_VIEWPORT);
    else icetDisable(ICET_FLOATING_VIEWPORT);
    if (c->render_empty) icetEnable(ICET_RENDER_EMPTY_IMAGES);
    else icetDisable(ICET_RENDER_EMPTY_IMAGES);
    icetResetTiles();
    for (t = 0; t < l->num_tiles; t++) {
        icetAddTile(l->tiles[t][0], l->tiles[t][1], l->tiles[t][2],
                    l->tiles[t][3], l->display[t]);
    }
}

static void run_case(const mt_case *c)
{
    const int rank = th_rank(), n = th_size();
    const size_t cbytes = ref_color_bytes(c->color_format);
    IceTEnum dformat = c->mode == MODE_BLEND ? ICET_IMAGE_DEPTH_NONE
                                                  : ICET_IMAGE_DEPTH_FLOAT;
    layout l;
    rank_input mine;
    ref_image global;
    unsigned char *ambiguous = NULL;
    int *order = malloc(sizeof(int)*(size_t)n);
    void *color = NULL;
    float *depth = NULL;
    IceTDouble projection[16], modelview[16];
    IceTInt displayed = -1, tile = -2, offset = -1, num = -1;
    float bg[4];
    th_rng rng;
    IceTImage image;
    int i, num_pixels;

    make_layout(c, &l);
    num_pixels = l.global[2]*l.global[3];
    th_rng_seed(&rng, c->seed + 4242ull);
    if (order == NULL || !make_input(c, &l, rank, &mine)) {
        TH_CHECK(0, "out of memory");
        free(order);
        return;
    }
    if (c->mode == MODE_Z) {
        for (i = 0; i < n; i++) order[i] = i;
    } else {
        random_order(&rng, n, order);
    }
    set_state(c, &l, order);
    icetGetIntegerv(ICET_TILE_DISPLAYED, &displayed);
    TH_CHECK_NO_ICET_ERROR();

    color = malloc(cbytes*(size_t)num_pixels);
    if (dformat == ICET_IMAGE_DEPTH_FLOAT) {
        depth = malloc(sizeof(float)*(size_t)num_pixels);
    }
    ambiguous = malloc((size_t)num_pixels);
    ref_image_init(&global, l.global[2], l.global[3]);
    ref_image_export(&mine.buffer, c->color_format, dformat, color,
                     depth);
    icetBoundingBoxd(mine.box[0], mine.box[1], mine.box[2], mine.box[3],
                     mine.box[4], mine.box[5]);
    icetMatrixOrtho(l.global[0], l.global[0] + l.global[2], l.global[1],
                    l.global[1] + l.global[3], -1.0, 1.0, projection);
    icetMatrixTranslate(mine.shift[0], mine.shift[1], 0.0, modelview);
    for (i = 0; i < 4; i++) bg[i] = c->bg == BG_ZERO ? 0.0f : bg_color[i];

    if (c->callback) {
        IceTInt contained = -1;
        scene.l = &l;
        scene.color = color;
        scene.depth = depth;
        scene.cbytes = cbytes;
        scene.calls = 0;
        icetDrawCallback(draw);
        image = icetDrawFrame(projection, modelview, bg);
        icetGetIntegerv(ICET_NUM_CONTAINED_TILES, &contained);
        /* Empty tiles are rendered only on request, and then all of
         * them; otherwise at most once per contained tile. */
        if (mine.nothing) {
            TH_CHECK_INT(contained, 0);
            TH_CHECK_INT(scene.calls, c->render_empty ? l.num_tiles : 0);
        } else if (!c->render_empty) {
            TH_CHECK(scene.calls >= (contained > 0)
                     && scene.calls <= contained,
                     "%d draw calls for %d contained tiles", scene.calls,
                     (int)contained);
        }
    } else {
        image = icetCompositeImage(color, depth, NULL, projection, modelview,
                                   bg);
    }
    TH_CHECK_NO_ICET_ERROR();
    if (!TH_CHECK(reference(c, &l, order, &global, ambiguous),
                  "reference failed")) {
        goto done;
    }
    icetGetIntegerv(ICET_VALID_PIXELS_TILE, &tile);
    icetGetIntegerv(ICET_VALID_PIXELS_OFFSET, &offset);
    icetGetIntegerv(ICET_VALID_PIXELS_NUM, &num);
    if (c->collect) {
        if (displayed < 0) {
            TH_CHECK(icetImageIsNull(image), "rank %d displays nothing but"
                     " got an image", rank);
        } else if (TH_CHECK(!icetImageIsNull(image), "no image on display"
                            " rank %d", rank)) {
            TH_CHECK_INT(tile, displayed);
            TH_CHECK_INT(offset, 0);
            TH_CHECK_INT(num, l.tiles[displayed][2]*l.tiles[displayed][3]);
            check_image(c, &l, &global, ambiguous, image, displayed, 0,
                        l.tiles[displayed][2]*l.tiles[displayed][3]);
        }
    } else {
        if (tile >= 0 && num > 0) {
            if (TH_CHECK(!icetImageIsNull(image) && tile < l.num_tiles,
                         "slice of tile %d without an image", (int)tile)) {
                check_image(c, &l, &global, ambiguous, image, tile, offset,
                            num);
            }
        } else {
            tile = -1;
            num = 0;
        }
        check_coverage(&l, tile, offset, num);
    }
done:
    free(color);
    free(depth);
    free(ambiguous);
    free(order);
    free_input(&mine);
    ref_image_free(&global);
}

int t_multi_tile_reduce_vtree(void)
{
    IceTContext context = icetCreateContext(th_comm());
    unsigned long long seed = 1;
    int s, m, f, shape;

    for (s = 0; s < TH_NUM_SI; s++) {
        icetSingleImageStrategy(th_si_strategies[s]);
        for (m = 0; m <= MODE_BLEND; m++) {
            th_config("reduce %s %s", icetGetSingleImageStrategyName(),
                      mode_names[m]);
            for (f = 0; f < 2; f++) {
                for (shape = 0; shape < NUM_SHAPES; shape++) {
                    mt_case c;
                    c.strategy = ICET_STRATEGY_REDUCE;
                    c.mode = (mode_case)m;
                    c.color_format = f ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                       : ICET_IMAGE_COLOR_RGBA_UBYTE;
                    c.shape = shape;
                    c.bg = (bg_case)(seed % (m == MODE_BLEND ? 3u : 2u));
                    c.collect = (seed % 5) != 2;
                    c.one_buffer = (seed % 7) != 3;
                    c.callback = 0;
                    c.floating = 1;
                    c.render_empty = 0;
                    c.seed = seed++;
                    run_case(&c);
                }
            }
            th_config_end();
        }
    }
    /* VTREE does not order: Z_BUFFER only, every single-image strategy
     * setting is irrelevant to it. */
    for (f = 0; f < 2; f++) {
        th_config("vtree z-buffer %s", f ? "float" : "ubyte");
        for (shape = 0; shape < NUM_SHAPES; shape++) {
            int rep;
            for (rep = 0; rep < 3; rep++) {
                mt_case c;
                c.strategy = ICET_STRATEGY_VTREE;
                c.mode = MODE_Z;
                c.color_format = f ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                   : ICET_IMAGE_COLOR_RGBA_UBYTE;
                c.shape = shape;
                c.bg = (bg_case)(seed % 2u);
                c.collect = rep != 1;
                c.one_buffer = rep != 2;
                c.callback = 0;
                c.floating = 1;
                c.render_empty = 0;
                c.seed = seed++;
                run_case(&c);
            }
        }
        th_config_end();
    }
    /* Rendering through the callback: tile and floating windows, empty
     * tiles rendered or not. */
    TH_SINGLE_IMAGE(RADIXK);
    for (f = 0; f < 2; f++) {
        th_config("%s draw callback", f ? "vtree" : "reduce");
        for (shape = 0; shape < NUM_SHAPES; shape++) {
            int rep;
            for (rep = 0; rep < 4; rep++) {
                mt_case c;
                c.strategy = f ? ICET_STRATEGY_VTREE : ICET_STRATEGY_REDUCE;
                c.mode = f ? MODE_Z : MODE_BLEND;
                c.color_format = rep % 2 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
                c.shape = shape;
                c.bg = (bg_case)(seed % 3u);
                if (c.mode != MODE_BLEND && c.bg == BG_CORRECTED) {
                    c.bg = BG_COLORED;
                }
                c.collect = 1;
                c.one_buffer = 1;
                c.callback = 1;
                c.floating = rep < 2;
                c.render_empty = rep == 1 || rep == 2;
                c.seed = seed++;
                run_case(&c);
            }
        }
        th_config_end();
    }
    icetDestroyContext(context);
    return th_failures() ? 1 : 0;
}
