/* ranks: 1 2 3 4 5 7 8 */
/* t_multi_tile_direct_split.c - the DIRECT and SPLIT strategies on tiled
 * displays, against the serial reference.
 *
 * Every case is made from a seed, so each rank remakes every rank's
 * input: a tile layout (1x1, 2x1, 2x2, 3x1 with odd sizes and 1-pixel
 * columns, display ranks drawn at random; a rank displays one tile, so a
 * layout never has more tiles than ranks) and, per rank, a rectangle of
 * random pixels with a bounding box around it.  Outside the box (and a
 * one-pixel rim) the rank's buffer holds dense garbage, so reading a pixel
 * the bounds exclude, or taking an image from a rank whose bounds miss a
 * tile, shows in the result.  Some ranks see nothing (their box lies off
 * the display, their buffer is all garbage), some cases keep one tile
 * free of geometry, some give the display rank of tile 0 nothing.
 *
 * Expected: all ranks' rectangles composited (Z_BUFFER: nearest wins,
 * empty pixels get the background; BLEND: in the composite order, over
 * transparent black, corrected over the background only with
 * ICET_CORRECT_COLORED_BACKGROUND).  SPLIT does not order, so its BLEND
 * cases give each pixel at most one active rank.  Without
 * ICET_COLLECT_IMAGES the valid slices of all ranks must tile every tile
 * exactly once and match the expected pixels.
 */

#include "harness.h"
#include "refcheck.h"
#include "reference.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>

#include <stdlib.h>
#include <string.h>

#define MAX_TILES 4

typedef enum { BG_ZERO, BG_COLORED, BG_CORRECTED } bg_case;
static const float bg_color[4] = { 51/255.0f, 102/255.0f, 0.0f, 1.0f };

typedef struct {
    IceTEnum strategy;
    IceTEnum mode;            /* Z_BUFFER or BLEND */
    int ordered;              /* BLEND: random composite order */
    int disjoint;             /* at most one active rank per pixel */
    IceTEnum color_format;
    bg_case bg;
    int collect;
    int draw;                 /* icetDrawFrame instead of icetCompositeImage */
    int render_empty;         /* ICET_RENDER_EMPTY_IMAGES (draw only) */
    int floating;             /* ICET_FLOATING_VIEWPORT (draw only) */
    unsigned long long seed;
    /* Made from the seed by make_layout. */
    int gx, gy, gw, gh;       /* global viewport */
    int num_tiles;
    int tiles[MAX_TILES][4];  /* x, y, w, h on the display */
    int display[MAX_TILES];
    int empty_tile;           /* tile no geometry touches, or -1 */
    int blind_display;        /* display rank of tile 0 sees nothing */
} mt_case;

/* One rank's geometry: rect (buffer coordinates x, y, w, h), or none. */
typedef struct {
    int visible;
    int rect[4];
} rank_geom;

static void make_layout(mt_case *c, th_rng *rng)
{
    static const int shapes[][2] = { { 1, 1 }, { 2, 1 }, { 2, 2 }, { 3, 1 } };
    int n = th_size(), cols, rows, shape, i, j;
    int widths[3], heights[2];
    int *ranks = malloc(sizeof(int)*(size_t)n);

    do {
        shape = th_rng_range(rng, 0, 3);
        cols = shapes[shape][0];
        rows = shapes[shape][1];
    } while (cols*rows > n);
    for (i = 0; i < cols; i++) widths[i] = 2*th_rng_range(rng, 0, 9) + 1;
    if (cols > 1 && th_rng_range(rng, 0, 2) == 0) {
        widths[th_rng_range(rng, 0, cols - 1)] = 1;
    }
    for (j = 0; j < rows; j++) heights[j] = th_rng_range(rng, 1, 13);
    c->gx = th_rng_range(rng, 0, 4);
    c->gy = th_rng_range(rng, 0, 4);
    c->num_tiles = cols*rows;
    c->gw = 0;
    for (i = 0; i < cols; i++) c->gw += widths[i];
    c->gh = 0;
    for (j = 0; j < rows; j++) c->gh += heights[j];
    for (i = 0; i < n; i++) ranks[i] = i;
    for (i = n - 1; i > 0; i--) {
        int k = th_rng_range(rng, 0, i), t = ranks[i];
        ranks[i] = ranks[k];
        ranks[k] = t;
    }
    for (j = 0; j < rows; j++) {
        for (i = 0; i < cols; i++) {
            int t = j*cols + i, x = c->gx, y = c->gy, k;
            for (k = 0; k < i; k++) x += widths[k];
            for (k = 0; k < j; k++) y += heights[k];
            c->tiles[t][0] = x;
            c->tiles[t][1] = y;
            c->tiles[t][2] = widths[i];
            c->tiles[t][3] = heights[j];
            c->display[t] = ranks[t];
        }
    }
    c->empty_tile = c->num_tiles > 1 && th_rng_range(rng, 0, 2) == 0
                  ? th_rng_range(rng, 0, c->num_tiles - 1) : -1;
    c->blind_display = th_rng_range(rng, 0, 3) == 0;
    free(ranks);
}

static void rank_rng(const mt_case *c, int rank, th_rng *rng)
{
    th_rng_seed(rng, c->seed*7919ull + (unsigned long long)rank*104729ull
                     + 11ull);
}

static void make_geom(const mt_case *c, int rank, th_rng *rng,
                      rank_geom *g)
{
    g->visible = !(c->blind_display && rank == c->display[0])
              && th_rng_range(rng, 0, 5) != 0;
    if (!g->visible) return;
    if (c->empty_tile >= 0) {
        /* Inside one of the other tiles. */
        int t;
        do {
            t = th_rng_range(rng, 0, c->num_tiles - 1);
        } while (t == c->empty_tile);
        g->rect[0] = c->tiles[t][0] - c->gx;
        g->rect[1] = c->tiles[t][1] - c->gy;
        g->rect[2] = c->tiles[t][2];
        g->rect[3] = c->tiles[t][3];
    } else {
        g->rect[0] = 0;
        g->rect[1] = 0;
        g->rect[2] = c->gw;
        g->rect[3] = c->gh;
    }
    {
        int x0 = th_rng_range(rng, 0, g->rect[2] - 1);
        int y0 = th_rng_range(rng, 0, g->rect[3] - 1);
        int w = th_rng_range(rng, 1, g->rect[2] - x0);
        int h = th_rng_range(rng, 1, g->rect[3] - y0);
        g->rect[0] += x0;
        g->rect[1] += y0;
        g->rect[2] = w;
        g->rect[3] = h;
    }
}

static int in_rect(const int *r, int x, int y, int grow)
{
    return x >= r[0] - grow && x < r[0] + r[2] + grow
        && y >= r[1] - grow && y < r[1] + r[3] + grow;
}

/* Rank r's image (what counts) and, if buffer is not NULL, the buffer it
 * hands to icetCompositeImage (garbage where the bounds say "nothing"). */
static int make_input(const mt_case *c, int rank, rank_geom *g,
                      ref_image *valid, ref_image *buffer)
{
    th_rng rng;
    ref_random_spec spec;
    ref_image noise, garbage;
    int x, y, n = th_size();

    rank_rng(c, rank, &rng);
    make_geom(c, rank, &rng, g);
    if (!ref_image_init(valid, c->gw, c->gh)) return 0;
    if (!ref_image_init(&noise, c->gw, c->gh)) return 0;
    if (!ref_image_init(&garbage, c->gw, c->gh)) {
        ref_image_free(&noise);
        return 0;
    }
    spec.mode = c->mode;
    spec.color_format = c->color_format;
    spec.depth_format = c->mode == ICET_COMPOSITE_MODE_BLEND
                        ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT;
    spec.density = 0.4 + 0.1*(rank % 5);
    spec.run_length = 1 + rank % 4;
    spec.depth_levels = 0;
    spec.garbage = c->mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_random_image(&rng, &spec, &noise);
    spec.density = 1.0;
    ref_random_image(&rng, &spec, &garbage);
    for (y = 0; y < c->gh; y++) {
        for (x = 0; x < c->gw; x++) {
            int p = y*c->gw + x;
            int inside = g->visible && in_rect(g->rect, x, y, 0)
                      && (!c->disjoint || (x + y) % n == rank);
            int rim = g->visible && in_rect(g->rect, x, y, 1);
            if (inside) {
                memcpy(valid->color + 4*p, noise.color + 4*p,
                       4*sizeof(double));
                valid->depth[p] = noise.depth[p];
            }
            if (buffer != NULL) {
                const ref_image *src = inside ? valid
                                     : (rim ? valid : &garbage);
                memcpy(buffer->color + 4*p, src->color + 4*p,
                       4*sizeof(double));
                buffer->depth[p] = src->depth[p];
            }
        }
    }
    ref_image_free(&noise);
    ref_image_free(&garbage);
    return 1;
}

/* Display pixels = world units; an orthographic map onto the display. */
static void set_bounds(const mt_case *c, const rank_geom *g,
                       IceTDouble *projection)
{
    int i;
    for (i = 0; i < 16; i++) projection[i] = 0.0;
    projection[0] = 2.0/c->gw;
    projection[12] = -2.0*c->gx/c->gw - 1.0;
    projection[5] = 2.0/c->gh;
    projection[13] = -2.0*c->gy/c->gh - 1.0;
    projection[10] = 1.0;
    projection[15] = 1.0;
    if (g->visible) {
        /* A quarter pixel inside, so rounding outward lands on the rect. */
        double x0 = c->gx + g->rect[0] + 0.25;
        double y0 = c->gy + g->rect[1] + 0.25;
        icetBoundingBoxd(x0, x0 + g->rect[2] - 0.5, y0, y0 + g->rect[3] - 0.5,
                         -0.5, 0.5);
    } else {
        /* Right of the display: nothing in view. */
        double x0 = c->gx + c->gw + 3.0;
        icetBoundingBoxd(x0, x0 + 2.0, c->gy, c->gy + 1.0, -0.5, 0.5);
    }
}

/* The draw callback renders this rank's valid pixels (draw_* below) into
 * the window the projection describes; everything outside the readback
 * viewport is garbage that must never be read. */
static const mt_case *draw_case;
static const void *draw_color;
static const float *draw_depth;
static int draw_calls;

static void draw_callback(const IceTDouble *projection,
                          const IceTDouble *modelview,
                          const IceTFloat *background,
                          const IceTInt *readback,
                          IceTImage result)
{
    const mt_case *c = draw_case;
    size_t cbytes = ref_color_bytes(c->color_format);
    int rw = (int)icetImageGetWidth(result), rh = (int)icetImageGetHeight(result);
    unsigned char *color = icetImageGetColorVoid(result, NULL);
    float *depth = icetImageGetDepthFormat(result) == ICET_IMAGE_DEPTH_FLOAT
                 ? icetImageGetDepthf(result) : NULL;
    int px, py, p;

    (void)modelview;
    (void)background;
    draw_calls++;
    for (p = 0; p < rw*rh; p++) {
        memset(color + cbytes*(size_t)p, 0x5a, cbytes);
        if (depth != NULL) depth[p] = 0.125f;
    }
    for (py = readback[1]; py < readback[1] + readback[3]; py++) {
        for (px = readback[0]; px < readback[0] + readback[2]; px++) {
            /* Window pixel centre -> display pixel. */
            double x = ((2.0*(px + 0.5)/rw - 1.0) - projection[12])
                       / projection[0];
            double y = ((2.0*(py + 0.5)/rh - 1.0) - projection[13])
                       / projection[5];
            int bx = (int)(x + 1000.0) - 1000 - c->gx;
            int by = (int)(y + 1000.0) - 1000 - c->gy;
            p = py*rw + px;
            if (bx >= 0 && bx < c->gw && by >= 0 && by < c->gh) {
                int q = by*c->gw + bx;
                memcpy(color + cbytes*(size_t)p,
                       (const unsigned char *)draw_color + cbytes*(size_t)q,
                       cbytes);
                if (depth != NULL) depth[p] = draw_depth[q];
            } else {
                memset(color + cbytes*(size_t)p, 0, cbytes);
                if (depth != NULL) depth[p] = 1.0f;
            }
        }
    }
}

static int expected_image(const mt_case *c, const int *order,
                          ref_image *expected)
{
    int n = th_size(), r, ok = 1;
    ref_image *images = calloc((size_t)n, sizeof(*images));
    double bg[4];

    if (images == NULL) return 0;
    for (r = 0; r < n && ok; r++) {
        rank_geom g;
        ok = make_input(c, r, &g, &images[r], NULL);
    }
    if (ok) {
        if (c->mode == ICET_COMPOSITE_MODE_BLEND) {
            ref_blend_ordered(images, order, n, expected);
        } else {
            ref_z_ordered(images, order, n, expected);
        }
        for (r = 0; r < 4; r++) {
            bg[r] = c->color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
                    ? ref_to_ubyte(bg_color[r])/255.0 : (double)bg_color[r];
            if (c->bg == BG_ZERO) bg[r] = 0.0;
        }
        if (c->mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
            ref_fill_empty(expected, bg);
        } else if (c->bg == BG_CORRECTED) {
            ref_correct_background(expected, bg);
        }
    }
    for (r = 0; r < n; r++) ref_image_free(&images[r]);
    free(images);
    return ok;
}

static void random_order(th_rng *rng, int n, int *order, int shuffle)
{
    int i;
    for (i = 0; i < n; i++) order[i] = i;
    for (i = n - 1; shuffle && i > 0; i--) {
        int j = th_rng_range(rng, 0, i), t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
}

/* Pixels [offset, offset + num) of image against tile t of expected. */
static void check_slice(const mt_case *c, IceTImage image, int t,
                        int offset, int num, const ref_image *expected)
{
    int tw = c->tiles[t][2], th = c->tiles[t][3], y, i;
    int steps = c->mode == ICET_COMPOSITE_MODE_BLEND ? th_size() + 1 : 0;
    ref_image got, want;

    if (!TH_CHECK(icetImageGetWidth(image) == tw
                  && icetImageGetHeight(image) == th,
                  "tile %d image is %dx%d, not %dx%d", t,
                  (int)icetImageGetWidth(image),
                  (int)icetImageGetHeight(image), tw, th)
        || !TH_CHECK(offset >= 0 && num >= 0 && offset + num <= tw*th,
                     "slice %d+%d of a %d-pixel tile", offset, num, tw*th)) {
        return;
    }
    TH_CHECK_INT(icetImageGetColorFormat(image), c->color_format);
    TH_CHECK_INT(icetImageGetDepthFormat(image), ICET_IMAGE_DEPTH_NONE);
    if (!ref_image_init(&got, tw, th) || !ref_image_init(&want, tw, th)) {
        TH_CHECK(0, "out of memory");
        return;
    }
    for (y = 0; y < th; y++) {
        int gy = c->tiles[t][1] - c->gy + y, gx = c->tiles[t][0] - c->gx;
        memcpy(want.color + 4*y*tw, expected->color + 4*(gy*c->gw + gx),
               4*sizeof(double)*(size_t)tw);
    }
    ref_image_import(&got, c->color_format, ICET_IMAGE_DEPTH_NONE,
                     icetImageGetColorConstVoid(image, NULL), NULL);
    for (i = 0; i < tw*th; i++) {
        if (i < offset || i >= offset + num) {
            memcpy(got.color + 4*i, want.color + 4*i, 4*sizeof(double));
        }
    }
    RC_CHECK_COLORS(&got, &want, c->color_format, steps);
    ref_image_free(&got);
    ref_image_free(&want);
}

/* Without collecting: the slices of all ranks cover every tile once. */
static void check_coverage(const mt_case *c, int tile, int offset, int num)
{
    int n = th_size(), t, a, b;
    IceTInt mine[3], *all = malloc(sizeof(IceTInt)*3*(size_t)n);
    if (!TH_CHECK(all != NULL, "out of memory")) return;
    mine[0] = tile;
    mine[1] = offset;
    mine[2] = num;
    icetCommAllgather(mine, 3, ICET_INT, all);
    for (t = 0; t < c->num_tiles; t++) {
        long long covered = 0;
        for (a = 0; a < n; a++) {
            if (all[3*a] != t) continue;
            covered += all[3*a + 2];
            for (b = a + 1; b < n; b++) {
                if (all[3*b] != t) continue;
                TH_CHECK(all[3*a + 2] == 0 || all[3*b + 2] == 0
                         || all[3*a + 1] + all[3*a + 2] <= all[3*b + 1]
                         || all[3*b + 1] + all[3*b + 2] <= all[3*a + 1],
                         "slices of ranks %d and %d of tile %d overlap",
                         a, b, t);
            }
        }
        TH_CHECK(covered == (long long)c->tiles[t][2]*c->tiles[t][3],
                 "tile %d: slices cover %lld of %d pixels", t, covered,
                 c->tiles[t][2]*c->tiles[t][3]);
    }
    free(all);
}

static void run_case(mt_case *c)
{
    const int rank = th_rank(), n = th_size();
    IceTEnum dformat = c->mode == ICET_COMPOSITE_MODE_BLEND
                            ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT;
    int *order = malloc(sizeof(int)*(size_t)n);
    ref_image valid, buffer, expected;
    rank_geom g;
    void *color = NULL;
    float *depth = NULL;
    IceTDouble projection[16];
    IceTDouble modelview[16] = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1 };
    float bg[4];
    th_rng rng;
    IceTImage image;
    IceTInt my_tile = -1, tile = -2, offset = -1, num = -1;
    int i;

    th_rng_seed(&rng, c->seed);
    make_layout(c, &rng);
    if (!TH_CHECK(order != NULL, "out of memory")) return;
    random_order(&rng, n, order, 1);
    icetStrategy(c->strategy);
    icetCompositeMode(c->mode);
    icetSetColorFormat(c->color_format);
    icetSetDepthFormat(dformat);
    icetCompositeOrder(order);
    /* SPLIT must ignore the order: enable it there too. */
    if (c->ordered || c->strategy == ICET_STRATEGY_SPLIT) {
        icetEnable(ICET_ORDERED_COMPOSITE);
    } else {
        icetDisable(ICET_ORDERED_COMPOSITE);
    }
    if (c->strategy == ICET_STRATEGY_SPLIT || !c->ordered) {
        random_order(&rng, n, order, 0);
    }
    if (c->bg == BG_CORRECTED) icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    else icetDisable(ICET_CORRECT_COLORED_BACKGROUND); /* result only */
    if (c->collect) icetEnable(ICET_COLLECT_IMAGES);
    else icetDisable(ICET_COLLECT_IMAGES);
    icetResetTiles();
    for (i = 0; i < c->num_tiles; i++) {
        icetAddTile(c->tiles[i][0], c->tiles[i][1], c->tiles[i][2],
                    c->tiles[i][3], c->display[i]);
    }
    icetGetIntegerv(ICET_TILE_DISPLAYED, &my_tile);
    for (i = 0; i < 4; i++) bg[i] = c->bg == BG_ZERO ? 0.0f : bg_color[i];
    TH_CHECK_NO_ICET_ERROR();

    if (!TH_CHECK(make_input(c, rank, &g, &valid, NULL)
                  && ref_image_init(&buffer, c->gw, c->gh)
                  && ref_image_init(&expected, c->gw, c->gh),
                  "out of memory")) {
        free(order);
        return;
    }
    ref_image_free(&valid);
    make_input(c, rank, &g, &valid, &buffer);
    color = malloc(ref_color_bytes(c->color_format)*(size_t)(c->gw*c->gh));
    if (dformat != ICET_IMAGE_DEPTH_NONE) {
        depth = malloc(sizeof(float)*(size_t)(c->gw*c->gh));
    }
    ref_image_export(&buffer, c->color_format, dformat, color, depth);
    set_bounds(c, &g, projection);

    if (c->draw) {
        /* The callback renders the valid pixels only. */
        ref_image_export(&valid, c->color_format, dformat, color, depth);
        draw_case = c;
        draw_color = color;
        draw_depth = depth;
        icetDrawCallback(draw_callback);
        if (c->render_empty) icetEnable(ICET_RENDER_EMPTY_IMAGES);
        else icetDisable(ICET_RENDER_EMPTY_IMAGES);
        if (c->floating) icetEnable(ICET_FLOATING_VIEWPORT);
        else icetDisable(ICET_FLOATING_VIEWPORT);
        draw_calls = 0;
        image = icetDrawFrame(projection, modelview, bg);
        if (!c->floating) {
            /* One render per tile the bounds touch, or per tile. */
            int touched = 0;
            for (i = 0; i < c->num_tiles && g.visible; i++) {
                int x = c->tiles[i][0] - c->gx, y = c->tiles[i][1] - c->gy;
                touched += x < g.rect[0] + g.rect[2]
                        && g.rect[0] < x + c->tiles[i][2]
                        && y < g.rect[1] + g.rect[3]
                        && g.rect[1] < y + c->tiles[i][3];
            }
            TH_CHECK_INT(draw_calls, c->render_empty ? c->num_tiles
                                                     : touched);
        }
        icetDisable(ICET_RENDER_EMPTY_IMAGES);
        icetEnable(ICET_FLOATING_VIEWPORT);
    } else {
        image = icetCompositeImage(color, depth, NULL, projection, modelview,
                                   bg);
    }
    TH_CHECK_NO_ICET_ERROR();
    icetGetIntegerv(ICET_VALID_PIXELS_TILE, &tile);
    icetGetIntegerv(ICET_VALID_PIXELS_OFFSET, &offset);
    icetGetIntegerv(ICET_VALID_PIXELS_NUM, &num);
    TH_CHECK(expected_image(c, order, &expected), "reference failed");

    if (c->collect) {
        if (my_tile < 0) {
            TH_CHECK(icetImageIsNull(image), "rank %d displays nothing but"
                     " got an image", rank);
            TH_CHECK_INT(tile, -1);
        } else if (TH_CHECK(!icetImageIsNull(image), "no image on display"
                            " rank %d", rank)) {
            TH_CHECK_INT(tile, my_tile);
            TH_CHECK_INT(offset, 0);
            TH_CHECK_INT(num, c->tiles[my_tile][2]*c->tiles[my_tile][3]);
            check_slice(c, image, my_tile, 0,
                        c->tiles[my_tile][2]*c->tiles[my_tile][3], &expected);
        }
    } else {
        if (icetImageIsNull(image) || tile < 0) {
            TH_CHECK(tile < 0 && num == 0, "rank %d: slice %d of tile %d"
                     " without an image", rank, (int)num, (int)tile);
            tile = -1;
            num = 0;
        } else if (TH_CHECK(tile < c->num_tiles, "tile %d", (int)tile)) {
            check_slice(c, image, tile, offset, num, &expected);
        }
        check_coverage(c, tile, offset, num);
    }
    free(color);
    free(depth);
    free(order);
    ref_image_free(&valid);
    ref_image_free(&buffer);
    ref_image_free(&expected);
}

static void run_family(IceTEnum strategy, IceTEnum mode, int ordered,
                       int disjoint, int num_cases, unsigned long long *seed)
{
    int k;
    for (k = 0; k < num_cases; k++) {
        mt_case c;
        memset(&c, 0, sizeof(c));
        c.strategy = strategy;
        c.mode = mode;
        c.ordered = ordered;
        c.disjoint = disjoint;
        c.color_format = k % 2 ? ICET_IMAGE_COLOR_RGBA_FLOAT
                               : ICET_IMAGE_COLOR_RGBA_UBYTE;
        c.bg = mode == ICET_COMPOSITE_MODE_BLEND ? (bg_case)(k % 3)
                                                 : (bg_case)(k % 2);
        c.collect = k % 4 != 3;
        c.draw = k % 3 == 2;
        c.render_empty = k % 6 == 5;
        c.floating = !(k % 4 == 1 || k % 7 == 0);
        c.seed = (*seed)++;
        run_case(&c);
    }
}

int t_multi_tile_direct_split(void)
{
    IceTContext context = icetCreateContext(th_comm());
    unsigned long long seed = 1;
    IceTBoolean ordering = ICET_FALSE;

    th_config("names and ordering support");
    icetStrategy(ICET_STRATEGY_DIRECT);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(strcmp(icetGetStrategyName(), "Direct") == 0, "Direct name");
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &ordering);
    TH_CHECK_INT(ordering, ICET_TRUE);
    icetStrategy(ICET_STRATEGY_SPLIT);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(strcmp(icetGetStrategyName(), "Split") == 0, "Split name");
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &ordering);
    TH_CHECK_INT(ordering, ICET_FALSE);
    th_config_end();

    th_config("direct z-buffer");
    run_family(ICET_STRATEGY_DIRECT, ICET_COMPOSITE_MODE_Z_BUFFER, 0, 0, 24,
               &seed);
    th_config_end();
    th_config("direct ordered blend");
    run_family(ICET_STRATEGY_DIRECT, ICET_COMPOSITE_MODE_BLEND, 1, 0, 24,
               &seed);
    th_config_end();
    th_config("split z-buffer");
    run_family(ICET_STRATEGY_SPLIT, ICET_COMPOSITE_MODE_Z_BUFFER, 0, 0, 24,
               &seed);
    th_config_end();
    th_config("split blend, one rank per pixel");
    run_family(ICET_STRATEGY_SPLIT, ICET_COMPOSITE_MODE_BLEND, 0, 1, 24,
               &seed);
    th_config_end();

    icetDestroyContext(context);
    return th_failures() ? 1 : 0;
}
