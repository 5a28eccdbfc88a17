/* ranks: 1 2 3 4 */
/* t_contexts.c - several contexts in one process (one per render window,
 * as IceT allows), on the same and on different communicators, with
 * classic and layered frames interleaved frame by frame.
 *
 * Four contexts:  A and C on th_comm() (the same communicator), B on a
 * reversed-rank communicator (MPI_Comm_split; IceT rank r is world rank
 * n-1-r, so display ranks and composite orders land on other processes),
 * D on a duplicate of MPI_COMM_WORLD wrapped as a communicator of
 * upstream's layout (no probe: the size-first sized messages).  Each has
 * its own settings: composite mode, colour and depth format, strategy and
 * single-image strategy, tiles and display ranks, ordered compositing and
 * its order, ICET_COMPOSITE_ONE_BUFFER, ICET_INTERLACE_IMAGES,
 * ICET_CORRECT_COLORED_BACKGROUND and which draw callback is set.
 *
 * A list of frames (classic icetCompositeImage and icetDrawFrame, layered
 * icetCompositeLayeredImage and layered icetDrawFrame, in BLEND and
 * Z_BUFFER mode; layer counts 1 to 6, some differing per rank, a rank with
 * none from 3 ranks; UBYTE and FLOAT) is run three times:
 *   1. fresh: each frame alone in a context created for it on the same
 *      communicator and destroyed after it, before any other context
 *      exists, the frames of one context in a row (so each frame follows
 *      another frame than in 2 and 3); every result is checked against
 *      the serial reference (reference.h) and must show something other
 *      than the background on at least a quarter of its pixels;
 *   2. interleaved: the four contexts live together and the frames run in
 *      list order, consecutive frames in different contexts (a layered
 *      frame in one is followed by a classic one in another and the other
 *      way round, draw frames too);
 *   3. the same, in reverse order.
 * In 2 and 3 a context gets only the settings its frame changes relative
 * to what this context had (never the whole set again), so a setting or
 * a frame mode that leaks from another context shows: every result must
 * equal its fresh result bit for bit (formats, size, colour and depth
 * bytes), non-display ranks get the null image, and on every switch the
 * context's state (queried) is exactly what was set in it, before and
 * after its frame.  Finally the contexts are destroyed in another order,
 * each remaining one keeping its state. */

#include "harness.h"
#include "reference.h"
#include "upstream_comm.h"

#include <IceT.h>
#include <IceTDevImage.h>
#include <IceTMPI.h>

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 64
#define H 48
#define MAX_RANKS 16
#define MAX_FRAGS 64

/* Communicators. */
enum { COMM_WORLD, COMM_REVERSED, COMM_UPSTREAM, NUM_COMMS };
static const char *const comm_names[NUM_COMMS] = {
    "world", "reversed", "upstream dup"
};

/* Contexts and the communicator each is made on. */
enum { CTX_A, CTX_B, CTX_C, CTX_D, NUM_CTX };
static const int ctx_comm[NUM_CTX] = {
    COMM_WORLD, COMM_REVERSED, COMM_WORLD, COMM_UPSTREAM
};
static const char ctx_letter[NUM_CTX] = { 'A', 'B', 'C', 'D' };

/* Frame calls. */
enum { K_COMPOSITE, K_DRAW, K_LAYERED, K_LAYERED_DRAW };
static const char *const kind_names[] = {
    "icetCompositeImage", "icetDrawFrame", "icetCompositeLayeredImage",
    "layered icetDrawFrame"
};

/* Display ranks (IceT ranks of the context's communicator). */
enum { D_FIRST, D_SECOND, D_LAST, D_PENULT };
/* Composite orders (IceT ranks, front first). */
enum { ORDER_OFF, ORDER_REVERSED, ORDER_ROTATED };
/* Which draw callback a context has. */
enum { CB_NONE, CB_CLASSIC, CB_LAYERED };
/* Backgrounds: values k/255, premultiplied. */
enum { BG_GREY, BG_TEAL, BG_ZERO };
static const IceTFloat backgrounds[3][4] = {
    { 51/255.0f, 102/255.0f, 153/255.0f, 1.0f },
    { 0.0f, 85/255.0f, 34/255.0f, 170/255.0f },
    { 0.0f, 0.0f, 0.0f, 0.0f },
};

typedef struct {
    IceTEnum mode, color, depth;
    IceTEnum strategy, si;
    int tiles;               /* 1, or 2 columns (1 at one rank) */
    int display[2];          /* D_* */
    int order;               /* ORDER_*: ORDER_OFF disables ordering */
    int one_buffer, interlace, correct_bg;
    int callback;            /* CB_* */
} settings;

typedef struct {
    char name[4];
    int ctx;
    int kind;
    settings s;
    int layers;              /* layered: layer count */
    int vary;                /* layered: rank r has layers + (r+1)%3 - 1 */
    int bg;
    unsigned long long seed;
} frame_spec;

/* What a display rank got. */
typedef struct {
    int tile;                /* displayed tile, -1: none */
    IceTSizeType width, height;
    IceTEnum cf, df;
    size_t color_bytes, depth_bytes;
    unsigned char *color, *depth;
} frame_result;

/* ---- ranks, tiles, orders ------------------------------------------------ */

static int icet_rank_of(int comm, int world)
{
    return comm == COMM_REVERSED ? th_size() - 1 - world : world;
}

static int world_of(int comm, int icet)
{
    return comm == COMM_REVERSED ? th_size() - 1 - icet : icet;
}

static int display_rank(int code)
{
    const int n = th_size();
    switch (code) {
      case D_SECOND: return 1 % n;
      case D_LAST: return n - 1;
      case D_PENULT: return n >= 2 ? n - 2 : 0;
      default: return 0;
    }
}

static int num_tiles(const settings *s)
{
    return s->tiles == 2 && th_size() >= 2 ? 2 : 1;
}

static void tile_rect(const settings *s, int k, IceTInt rect[4])
{
    rect[1] = 0;
    rect[3] = H;
    if (num_tiles(s) == 1) {
        rect[0] = 0;
        rect[2] = W;
    } else {
        rect[0] = k == 0 ? 0 : W/2;
        rect[2] = k == 0 ? W/2 : W - W/2;
    }
}

/* The tile this process displays in a context on `comm`, or -1. */
static int my_tile(const settings *s, int comm)
{
    const int me = icet_rank_of(comm, th_rank());
    int k;
    for (k = 0; k < num_tiles(s); k++) {
        if (display_rank(s->display[k]) == me) return k;
    }
    return -1;
}

static void order_of(int order, IceTInt *out)
{
    const int n = th_size();
    int k;
    for (k = 0; k < n; k++) {
        out[k] = order == ORDER_REVERSED ? n - 1 - k
               : order == ORDER_ROTATED ? (k + 1) % n : k;
    }
}

/* ---- draw callbacks ---------------------------------------------------- */

/* This rank's buffers of the frame being drawn. */
typedef struct {
    IceTEnum cf, df;
    int layers;
    unsigned char *color;
    float *depth;
} rank_data;

static const rank_data *draw_data = NULL;
static int draw_calls = 0;
static int draw_bad = 0;     /* what the callback saw wrong, 0: nothing */

static void draw_classic(const IceTDouble *projection,
                         const IceTDouble *modelview,
                         const IceTFloat *background,
                         const IceTInt *readback, IceTImage result)
{
    const rank_data *d = draw_data;
    size_t cb;
    IceTSizeType x, y;
    unsigned char *color;
    float *depth = NULL;
    (void)projection;
    (void)modelview;
    (void)background;
    draw_calls++;
    if (d == NULL || d->layers >= 0) { draw_bad = 1; return; }
    if (icetImageGetWidth(result) != W || icetImageGetHeight(result) != H) {
        draw_bad = 2;
        return;
    }
    if (icetImageGetColorFormat(result) != d->cf
        || icetImageGetDepthFormat(result) != d->df) {
        draw_bad = 3;
        return;
    }
    if (readback[0] != 0 || readback[1] != 0 || readback[2] != W
        || readback[3] != H) {
        draw_bad = 4;
        return;
    }
    cb = ref_color_bytes(d->cf);
    color = icetImageGetColorVoid(result, NULL);
    if (d->df == ICET_IMAGE_DEPTH_FLOAT) depth = icetImageGetDepthf(result);
    for (y = readback[1]; y < readback[1] + readback[3]; y++) {
        for (x = readback[0]; x < readback[0] + readback[2]; x++) {
            const size_t p = (size_t)(y*W + x);
            memcpy(color + cb*p, d->color + cb*p, cb);
            if (depth != NULL) depth[p] = d->depth[p];
        }
    }
}

static IceTInt draw_layered(const IceTDouble *projection,
                            const IceTDouble *modelview,
                            const IceTInt *readback,
                            const IceTVoid **color, const IceTVoid **depth)
{
    const rank_data *d = draw_data;
    (void)projection;
    (void)modelview;
    draw_calls++;
    if (d == NULL || d->layers < 0) {
        draw_bad = 1;
        *color = NULL;
        *depth = NULL;
        return 0;
    }
    if (readback[0] != 0 || readback[1] != 0 || readback[2] != W
        || readback[3] != H) {
        draw_bad = 4;
    }
    *color = d->layers > 0 ? d->color : NULL;
    *depth = d->layers > 0 ? d->depth : NULL;
    return d->layers;
}

static IceTVoid *callback_pointer(int callback, int layered)
{
    if (callback == CB_CLASSIC && !layered) return (IceTVoid *)draw_classic;
    if (callback == CB_LAYERED && layered) return (IceTVoid *)draw_layered;
    return NULL;
}

/* ---- settings: set, set what changed, check --------------------------- */

static void set_tiles(const settings *s)
{
    int k;
    icetResetTiles();
    for (k = 0; k < num_tiles(s); k++) {
        IceTInt r[4];
        tile_rect(s, k, r);
        icetAddTile(r[0], r[1], r[2], r[3], display_rank(s->display[k]));
    }
}

static void set_order(int order)
{
    if (order == ORDER_OFF) {
        icetDisable(ICET_ORDERED_COMPOSITE);
    } else {
        IceTInt o[MAX_RANKS];
        order_of(order, o);
        icetCompositeOrder(o);
        icetEnable(ICET_ORDERED_COMPOSITE);
    }
}

static void set_flag(IceTEnum pname, int on)
{
    if (on) icetEnable(pname);
    else icetDisable(pname);
}

static void set_callback(int callback)
{
    icetDrawCallback(callback == CB_CLASSIC ? draw_classic : NULL);
    icetLayeredDrawCallback(callback == CB_LAYERED ? draw_layered : NULL);
}

static void apply_all(const settings *s)
{
    icetCompositeMode(s->mode);
    icetSetColorFormat(s->color);
    icetSetDepthFormat(s->depth);
    icetStrategy(s->strategy);
    icetSingleImageStrategy(s->si);
    set_tiles(s);
    set_order(s->order);
    set_flag(ICET_COMPOSITE_ONE_BUFFER, s->one_buffer);
    set_flag(ICET_INTERLACE_IMAGES, s->interlace);
    set_flag(ICET_CORRECT_COLORED_BACKGROUND, s->correct_bg);
    set_callback(s->callback);
}

/* Only what differs from *had (what this context was given last). */
static void apply_changes(settings *had, const settings *s)
{
    if (had->mode != s->mode) icetCompositeMode(s->mode);
    if (had->color != s->color) icetSetColorFormat(s->color);
    if (had->depth != s->depth) icetSetDepthFormat(s->depth);
    if (had->strategy != s->strategy) icetStrategy(s->strategy);
    if (had->si != s->si) icetSingleImageStrategy(s->si);
    if (had->tiles != s->tiles || had->display[0] != s->display[0]
        || had->display[1] != s->display[1]) {
        set_tiles(s);
    }
    if (had->order != s->order) set_order(s->order);
    if (had->one_buffer != s->one_buffer) {
        set_flag(ICET_COMPOSITE_ONE_BUFFER, s->one_buffer);
    }
    if (had->interlace != s->interlace) {
        set_flag(ICET_INTERLACE_IMAGES, s->interlace);
    }
    if (had->correct_bg != s->correct_bg) {
        set_flag(ICET_CORRECT_COLORED_BACKGROUND, s->correct_bg);
    }
    if (had->callback != s->callback) set_callback(s->callback);
    *had = *s;
}

static int flag_is(IceTEnum pname, int want)
{
    return (icetIsEnabled(pname) ? 1 : 0) == (want ? 1 : 0);
}

/* The current context's state is exactly s, on communicator comm. */
static void check_state(const settings *s, int comm, const char *when)
{
    const int n = th_size(), tiles = num_tiles(s);
    IceTEnum e = 0;
    IceTInt i = -1, v[4*2], want[4*2], order[MAX_RANKS], want_order[MAX_RANKS];
    IceTVoid *p = NULL;
    int k;

    icetGetEnumv(ICET_COMPOSITE_MODE, &e);
    TH_CHECK(e == s->mode, "%s: composite mode 0x%X, set 0x%X", when,
             (unsigned)e, (unsigned)s->mode);
    icetGetEnumv(ICET_COLOR_FORMAT, &e);
    TH_CHECK(e == s->color, "%s: colour format 0x%X, set 0x%X", when,
             (unsigned)e, (unsigned)s->color);
    icetGetEnumv(ICET_DEPTH_FORMAT, &e);
    TH_CHECK(e == s->depth, "%s: depth format 0x%X, set 0x%X", when,
             (unsigned)e, (unsigned)s->depth);
    icetGetEnumv(ICET_STRATEGY, &e);
    TH_CHECK(e == s->strategy, "%s: strategy 0x%X, set 0x%X", when,
             (unsigned)e, (unsigned)s->strategy);
    icetGetEnumv(ICET_SINGLE_IMAGE_STRATEGY, &e);
    TH_CHECK(e == s->si, "%s: single-image strategy 0x%X, set 0x%X", when,
             (unsigned)e, (unsigned)s->si);

    icetGetIntegerv(ICET_NUM_TILES, &i);
    if (TH_CHECK(i == tiles, "%s: %d tiles, set %d", when, (int)i, tiles)) {
        for (k = 0; k < tiles; k++) tile_rect(s, k, want + 4*k);
        icetGetIntegerv(ICET_TILE_VIEWPORTS, v);
        TH_CHECK(memcmp(v, want, sizeof(IceTInt)*4*(size_t)tiles) == 0,
                 "%s: tile viewports differ from those set", when);
        for (k = 0; k < tiles; k++) want[k] = display_rank(s->display[k]);
        icetGetIntegerv(ICET_DISPLAY_NODES, v);
        TH_CHECK(memcmp(v, want, sizeof(IceTInt)*(size_t)tiles) == 0,
                 "%s: display ranks differ from those set", when);
    }
    icetGetIntegerv(ICET_TILE_DISPLAYED, &i);
    TH_CHECK(i == my_tile(s, comm), "%s: displays tile %d, want %d", when,
             (int)i, my_tile(s, comm));
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, v);
    TH_CHECK(v[0] == 0 && v[1] == 0 && v[2] == W && v[3] == H,
             "%s: global viewport %d %d %d %d", when, (int)v[0], (int)v[1],
             (int)v[2], (int)v[3]);

    TH_CHECK(flag_is(ICET_ORDERED_COMPOSITE, s->order != ORDER_OFF),
             "%s: ICET_ORDERED_COMPOSITE is %s", when,
             icetIsEnabled(ICET_ORDERED_COMPOSITE) ? "on" : "off");
    if (s->order != ORDER_OFF) {
        order_of(s->order, want_order);
        icetGetIntegerv(ICET_COMPOSITE_ORDER, order);
        TH_CHECK(memcmp(order, want_order, sizeof(IceTInt)*(size_t)n) == 0,
                 "%s: composite order differs from the one set", when);
    }
    TH_CHECK(flag_is(ICET_COMPOSITE_ONE_BUFFER, s->one_buffer),
             "%s: ICET_COMPOSITE_ONE_BUFFER not as set", when);
    TH_CHECK(flag_is(ICET_INTERLACE_IMAGES, s->interlace),
             "%s: ICET_INTERLACE_IMAGES not as set", when);
    TH_CHECK(flag_is(ICET_CORRECT_COLORED_BACKGROUND, s->correct_bg),
             "%s: ICET_CORRECT_COLORED_BACKGROUND not as set", when);
    icetGetPointerv(ICET_DRAW_FUNCTION, &p);
    TH_CHECK(p == callback_pointer(s->callback, 0),
             "%s: draw callback not the one set", when);
    p = NULL;
    icetGetPointerv(ICET_LAYERED_DRAW_FUNCTION, &p);
    TH_CHECK(p == callback_pointer(s->callback, 1),
             "%s: layered draw callback not the one set", when);

    icetGetIntegerv(ICET_RANK, &i);
    TH_CHECK(i == icet_rank_of(comm, th_rank()), "%s: ICET_RANK %d, want %d"
             " (%s communicator)", when, (int)i,
             icet_rank_of(comm, th_rank()), comm_names[comm]);
    icetGetIntegerv(ICET_NUM_PROCESSES, &i);
    TH_CHECK(i == n, "%s: ICET_NUM_PROCESSES %d", when, (int)i);
    TH_CHECK_NO_ICET_ERROR();
}

/* ---- inputs ------------------------------------------------------------- */

static int rank_layers(const frame_spec *f, int world)
{
    int l = f->layers + (f->vary ? (world + 1) % 3 - 1 : 0);
    return l < 0 ? 0 : l;
}

static int is_layered(const frame_spec *f)
{
    return f->kind == K_LAYERED || f->kind == K_LAYERED_DRAW;
}

/* World rank `world`'s buffers of frame f (every rank can make every
 * rank's).  Classic: img gets the image as the reference sees it.
 * Returns 0 if out of memory. */
static int make_data(const frame_spec *f, int world, rank_data *d,
                     ref_image *img)
{
    const size_t cb = ref_color_bytes(f->s.color);
    const size_t pixels = (size_t)W*H;
    th_rng rng;
    memset(d, 0, sizeof(*d));
    d->cf = f->s.color;
    d->df = f->s.depth;
    th_rng_seed(&rng, f->seed*1000003ull + (unsigned long long)world*7919ull
                      + 3ull);
    if (is_layered(f)) {
        d->layers = rank_layers(f, world);
        if (d->layers == 0) return 1;
        d->color = malloc(cb*pixels*(size_t)d->layers);
        d->depth = malloc(sizeof(float)*pixels*(size_t)d->layers);
        if (d->color == NULL || d->depth == NULL) return 0;
        ref_random_layers(&rng, f->s.color, W, H, d->layers, 0.75,
                          d->color, d->depth);
        return 1;
    } else {
        ref_random_spec spec;
        const int n = th_size();
        int p;
        d->layers = -1;
        if (!ref_image_init(img, W, H)) return 0;
        spec.mode = f->s.mode;
        spec.color_format = f->s.color;
        spec.depth_format = f->s.depth;
        spec.density = 0.55 + 0.1*(world % 4);
        spec.run_length = 1 + world % 5;
        spec.depth_levels = 0;
        spec.garbage = f->s.mode == ICET_COMPOSITE_MODE_Z_BUFFER;
        ref_random_image(&rng, &spec, img);
        if (f->s.mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
            /* No depth ties between ranks: at each pixel the ranks get
             * distinct slots of [0, 1). */
            for (p = 0; p < W*H; p++) {
                const int slot = (world + p*7 + (int)(f->seed % 5)) % n;
                if (img->depth[p] >= 1.0) continue;
                img->depth[p] = (double)(float)((slot + 0.05
                                                 + 0.9*img->depth[p])/n);
            }
        }
        d->color = malloc(cb*pixels);
        if (f->s.depth == ICET_IMAGE_DEPTH_FLOAT) {
            d->depth = malloc(sizeof(float)*pixels);
            if (d->depth == NULL) return 0;
        }
        if (d->color == NULL) return 0;
        ref_image_export(img, f->s.color, f->s.depth, d->color, d->depth);
        return 1;
    }
}

static void free_data(rank_data *d)
{
    free(d->color);
    free(d->depth);
    d->color = NULL;
    d->depth = NULL;
}

/* The background as the result's format holds it. */
static void background_of(const frame_spec *f, double bg[4])
{
    int c;
    for (c = 0; c < 4; c++) {
        const IceTFloat v = backgrounds[f->bg][c];
        bg[c] = f->s.color == ICET_IMAGE_COLOR_RGBA_UBYTE
              ? ref_to_ubyte(v)/255.0 : (double)v;
    }
}

static int frag_active(IceTEnum cf, const unsigned char *c)
{
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) return c[3] != 0;
    {
        float a;
        memcpy(&a, c + 12, 4);
        return a != 0.0f;
    }
}

/* The reference of the whole global viewport (colour and depth; depth 1
 * where nothing is).  Returns 0 if out of memory. */
static int expected_frame(const frame_spec *f, ref_image *out)
{
    const int n = th_size(), comm = ctx_comm[f->ctx];
    const size_t cb = ref_color_bytes(f->s.color);
    rank_data d[MAX_RANKS];
    ref_image img[MAX_RANKS];
    double bg[4];
    int r, p, ok = 1;

    memset(d, 0, sizeof(d));
    memset(img, 0, sizeof(img));
    background_of(f, bg);
    if (!ref_image_init(out, W, H)) return 0;
    for (r = 0; r < n && ok; r++) ok = make_data(f, r, &d[r], &img[r]);
    if (ok && is_layered(f) && f->s.mode == ICET_COMPOSITE_MODE_BLEND) {
        unsigned char cols[MAX_FRAGS*16];
        float deps[MAX_FRAGS];
        for (p = 0; p < W*H; p++) {
            int k = 0, l;
            double front = 1.0;
            for (r = 0; r < n; r++) {
                for (l = 0; l < d[r].layers && k < MAX_FRAGS; l++) {
                    const size_t e = (size_t)p*(size_t)d[r].layers
                                     + (size_t)l;
                    if (!frag_active(f->s.color, d[r].color + cb*e)) break;
                    memcpy(cols + cb*(size_t)k, d[r].color + cb*e, cb);
                    deps[k] = d[r].depth[e];
                    if (deps[k] < front) front = deps[k];
                    k++;
                }
            }
            ref_blend_fragments(f->s.color, cols, deps, k, bg,
                                out->color + 4*p);
            out->depth[p] = front;
        }
    } else if (ok) {
        int order[MAX_RANKS];
        IceTInt icet_order[MAX_RANKS];
        if (is_layered(f)) {
            /* Z_BUFFER: each rank's first slot, active if its alpha is
             * not 0, in an ordinary depth composite. */
            for (r = 0; r < n && ok; r++) {
                ok = ref_image_init(&img[r], W, H);
                for (p = 0; ok && p < W*H; p++) {
                    const size_t e = (size_t)p*(size_t)d[r].layers;
                    if (d[r].layers == 0
                        || !frag_active(f->s.color, d[r].color + cb*e)) {
                        continue;
                    }
                    {
                        /* One pixel of img[r], read from the slot. */
                        ref_image one;
                        double z = 1.0;
                        one.width = one.height = 1;
                        one.color = img[r].color + 4*p;
                        one.depth = &z;
                        ref_image_import(&one, f->s.color,
                                         ICET_IMAGE_DEPTH_NONE,
                                         d[r].color + cb*e, NULL);
                    }
                    img[r].depth[p] = d[r].depth[e];
                }
            }
        }
        order_of(f->s.order, icet_order);
        for (r = 0; r < n; r++) order[r] = world_of(comm, icet_order[r]);
        if (ok && f->s.mode == ICET_COMPOSITE_MODE_BLEND) {
            ref_blend_ordered(img, order, n, out);
            if (f->s.correct_bg) ref_correct_background(out, bg);
        } else if (ok) {
            ref_z_ordered(img, order, n, out);
            ref_fill_empty(out, bg);
        }
    }
    for (r = 0; r < n; r++) {
        free_data(&d[r]);
        if (img[r].color != NULL) ref_image_free(&img[r]);
    }
    if (!ok) ref_image_free(out);
    return ok;
}

/* ---- running a frame ----------------------------------------------------- */

static void free_result(frame_result *res)
{
    free(res->color);
    free(res->depth);
    memset(res, 0, sizeof(*res));
    res->tile = -1;
}

static IceTEnum expected_depth_format(const frame_spec *f)
{
    if (f->s.one_buffer || f->s.depth == ICET_IMAGE_DEPTH_NONE) {
        return ICET_IMAGE_DEPTH_NONE;
    }
    if (!is_layered(f) && f->s.mode == ICET_COMPOSITE_MODE_BLEND) {
        return ICET_IMAGE_DEPTH_NONE;
    }
    return ICET_IMAGE_DEPTH_FLOAT;
}

/* Runs f in the current context (whose settings are f->s) and keeps what
 * this rank displays in *res. */
static void run_frame(const frame_spec *f, frame_result *res)
{
    const int tile = my_tile(&f->s, ctx_comm[f->ctx]);
    const IceTFloat *bg = backgrounds[f->bg];
    rank_data d;
    ref_image unused;
    IceTImage image = icetImageNull();

    memset(res, 0, sizeof(*res));
    res->tile = -1;
    memset(&unused, 0, sizeof(unused));
    if (!TH_CHECK(make_data(f, th_rank(), &d, &unused), "out of memory")) {
        free_data(&d);
        if (unused.color != NULL) ref_image_free(&unused);
        return;
    }
    if (unused.color != NULL) ref_image_free(&unused);
    draw_data = &d;
    draw_calls = 0;
    draw_bad = 0;
    switch (f->kind) {
      case K_COMPOSITE:
        image = icetCompositeImage(d.color, d.depth, NULL, NULL, NULL, bg);
        break;
      case K_LAYERED:
        image = icetCompositeLayeredImage(d.color, d.depth, d.layers, NULL,
                                          NULL, NULL, bg);
        break;
      default:
        image = icetDrawFrame(NULL, NULL, bg);
        break;
    }
    TH_CHECK_NO_ICET_ERROR();
    if (f->kind == K_DRAW || f->kind == K_LAYERED_DRAW) {
        TH_CHECK(draw_calls == 1, "draw callback called %d times",
                 draw_calls);
    } else {
        TH_CHECK(draw_calls == 0, "a draw callback ran %d times in a"
                 " composite call", draw_calls);
    }
    TH_CHECK(draw_bad == 0, "the draw callback saw a wrong frame (case %d:"
             " 1 wrong callback, 2 size, 3 formats, 4 readback)", draw_bad);
    draw_data = NULL;

    if (tile < 0) {
        TH_CHECK(icetImageIsNull(image), "a rank displaying nothing got an"
                 " image");
    } else if (TH_CHECK(!icetImageIsNull(image), "no image on the display"
                        " rank of tile %d", tile)) {
        IceTInt rect[4];
        IceTSizeType cps = 0, dps = 0;
        const IceTVoid *c, *z;
        tile_rect(&f->s, tile, rect);
        res->tile = tile;
        res->width = icetImageGetWidth(image);
        res->height = icetImageGetHeight(image);
        res->cf = icetImageGetColorFormat(image);
        res->df = icetImageGetDepthFormat(image);
        TH_CHECK_INT(res->width, rect[2]);
        TH_CHECK_INT(res->height, rect[3]);
        TH_CHECK_INT(res->cf, f->s.color);
        TH_CHECK_INT(res->df, expected_depth_format(f));
        c = icetImageGetColorConstVoid(image, &cps);
        z = icetImageGetDepthConstVoid(image, &dps);
        res->color_bytes = (size_t)cps*(size_t)(res->width*res->height);
        res->depth_bytes = (size_t)dps*(size_t)(res->width*res->height);
        if (res->color_bytes > 0 && c != NULL) {
            res->color = malloc(res->color_bytes);
            if (res->color != NULL) memcpy(res->color, c, res->color_bytes);
        }
        if (res->depth_bytes > 0 && z != NULL) {
            res->depth = malloc(res->depth_bytes);
            if (res->depth != NULL) memcpy(res->depth, z, res->depth_bytes);
        }
        TH_CHECK((res->color_bytes == 0 || res->color != NULL)
                 && (res->depth_bytes == 0 || res->depth != NULL),
                 "image without its buffers, or out of memory");
    }
    free_data(&d);
}

/* The displayed tile against the reference, and not mostly background. */
static void check_reference(const frame_spec *f, const frame_result *res)
{
    const int n = th_size();
    const int blend = f->s.mode == ICET_COMPOSITE_MODE_BLEND;
    const int ubyte = f->s.color == ICET_IMAGE_COLOR_RGBA_UBYTE;
    double tol, bg[4];
    ref_image want, got;
    IceTInt rect[4];
    int x, y, ch, bad = -1, bad_depth = -1, shown = 0;
    double worst = 0.0;

    if (res->tile < 0 || res->color == NULL) return;
    if (blend && is_layered(f)) {
        tol = ubyte ? 1.0/255.0 + 1e-9 : 1e-5;
    } else if (blend) {
        tol = ubyte ? (n + f->s.correct_bg)/255.0 + 1e-9 : 1e-5;
    } else {
        tol = 0.0;      /* Z: colours are copied */
    }
    background_of(f, bg);
    tile_rect(&f->s, res->tile, rect);
    if (!TH_CHECK(expected_frame(f, &want), "out of memory")) return;
    if (!TH_CHECK(ref_image_init(&got, rect[2], rect[3]), "out of memory")) {
        ref_image_free(&want);
        return;
    }
    ref_image_import(&got, res->cf, res->df, res->color,
                     (const float *)res->depth);
    for (y = 0; y < rect[3]; y++) {
        for (x = 0; x < rect[2]; x++) {
            const int g = (rect[1] + y)*W + rect[0] + x;
            const int t = y*rect[2] + x;
            int differs = 0;
            for (ch = 0; ch < 4; ch++) {
                const double e = got.color[4*t + ch] - want.color[4*g + ch];
                const double a = e < 0 ? -e : e;
                if (a > worst) worst = a;
                if (a > tol) bad = t;
                /* Shown: the reference differs from what an empty pixel
                 * gets (the background, or transparent black for a
                 * classic blend without correction). */
                if (blend && !is_layered(f) && !f->s.correct_bg) {
                    differs |= want.color[4*g + ch] != 0.0;
                } else {
                    differs |= want.color[4*g + ch] != bg[ch];
                }
            }
            shown += differs;
            if (res->df == ICET_IMAGE_DEPTH_FLOAT
                && got.depth[t] != want.depth[g]) {
                bad_depth = t;
            }
        }
    }
    TH_CHECK(bad < 0, "pixel %d of tile %d off the reference by %g (allowed"
             " %g)", bad, res->tile, worst, tol);
    TH_CHECK(bad_depth < 0, "pixel %d of tile %d: depth %g, reference %g",
             bad_depth, res->tile, bad_depth >= 0 ? got.depth[bad_depth] : 0.0,
             bad_depth >= 0 ? want.depth[(rect[1] + bad_depth/rect[2])*W
                                         + rect[0] + bad_depth % rect[2]]
                            : 0.0);
    TH_CHECK(4*shown >= rect[2]*rect[3], "only %d of %d pixels show"
             " anything: the frame would check little", shown,
             rect[2]*rect[3]);
    ref_image_free(&got);
    ref_image_free(&want);
}

/* Bit for bit the fresh result. */
static void check_same(const frame_result *fresh, const frame_result *now)
{
    if (!TH_CHECK(fresh->tile == now->tile, "displays tile %d, fresh run"
                  " tile %d", now->tile, fresh->tile)) {
        return;
    }
    if (now->tile < 0) return;
    TH_CHECK_INT(now->width, fresh->width);
    TH_CHECK_INT(now->height, fresh->height);
    TH_CHECK_INT(now->cf, fresh->cf);
    TH_CHECK_INT(now->df, fresh->df);
    if (TH_CHECK(now->color_bytes == fresh->color_bytes
                 && now->depth_bytes == fresh->depth_bytes,
                 "%zu + %zu bytes, fresh run %zu + %zu", now->color_bytes,
                 now->depth_bytes, fresh->color_bytes, fresh->depth_bytes)) {
        if (now->color_bytes > 0 && now->color != NULL
            && fresh->color != NULL) {
            TH_CHECK_BYTES(now->color, fresh->color, now->color_bytes);
        }
        if (now->depth_bytes > 0 && now->depth != NULL
            && fresh->depth != NULL) {
            TH_CHECK_BYTES(now->depth, fresh->depth, now->depth_bytes);
        }
    }
}

/* ---- the frames ------------------------------------------------------- */

/* Each context's own settings. */
static const settings profile[NUM_CTX] = {
    /* A: blend, float, sequential/radix-k, one tile, reversed order,
     * background correction, the layered callback. */
    { ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
      ICET_IMAGE_DEPTH_FLOAT, ICET_STRATEGY_SEQUENTIAL,
      ICET_SINGLE_IMAGE_STRATEGY_RADIXK, 1, { D_FIRST, D_FIRST },
      ORDER_REVERSED, 1, 0, 1, CB_LAYERED },
    /* B: z-buffer, ubyte, reduce/bswap, two tiles on the last and first
     * ranks, depth kept, interlaced, the classic callback. */
    { ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
      ICET_IMAGE_DEPTH_FLOAT, ICET_STRATEGY_REDUCE,
      ICET_SINGLE_IMAGE_STRATEGY_BSWAP, 2, { D_LAST, D_FIRST },
      ORDER_OFF, 0, 1, 0, CB_CLASSIC },
    /* C: blend, ubyte, no depth, sequential/tree, two tiles on ranks 0
     * and 1, rotated order, no callback. */
    { ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
      ICET_IMAGE_DEPTH_NONE, ICET_STRATEGY_SEQUENTIAL,
      ICET_SINGLE_IMAGE_STRATEGY_TREE, 2, { D_FIRST, D_SECOND },
      ORDER_ROTATED, 1, 0, 0, CB_NONE },
    /* D: blend, float, virtual tree, two tiles on the last two ranks,
     * depth kept, interlaced, background correction. */
    { ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
      ICET_IMAGE_DEPTH_FLOAT, ICET_STRATEGY_VTREE,
      ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC, 2, { D_PENULT, D_LAST },
      ORDER_OFF, 0, 1, 1, CB_NONE },
};

#define NUM_FRAMES 16

static frame_spec *add_frame(frame_spec *frames, int *count,
                             const char *name, int ctx, int kind, int layers,
                             int vary, int bg, unsigned long long seed)
{
    frame_spec *f = &frames[(*count)++];
    memset(f, 0, sizeof(*f));
    strncpy(f->name, name, sizeof(f->name) - 1);
    f->ctx = ctx;
    f->kind = kind;
    f->s = profile[ctx];
    f->layers = layers;
    f->vary = vary;
    f->bg = bg;
    f->seed = seed;
    return f;
}

/* In list order consecutive frames are in different contexts; some
 * change their context's settings (draw frames need one tile, layered
 * frames depth FLOAT), which later frames of that context change back. */
static int make_frames(frame_spec *fr)
{
    int k = 0;
    frame_spec *f;
    add_frame(fr, &k, "A1", CTX_A, K_LAYERED, 4, 0, BG_GREY, 101);
    add_frame(fr, &k, "B1", CTX_B, K_COMPOSITE, 0, 0, BG_TEAL, 102);
    add_frame(fr, &k, "C1", CTX_C, K_COMPOSITE, 0, 0, BG_GREY, 103);
    add_frame(fr, &k, "A2", CTX_A, K_COMPOSITE, 0, 0, BG_TEAL, 104);
    add_frame(fr, &k, "D1", CTX_D, K_LAYERED, 5, 1, BG_GREY, 105);
    add_frame(fr, &k, "B2", CTX_B, K_LAYERED, 3, 0, BG_GREY, 106);
    /* A's radix-k: a layered icetDrawFrame through radix-k's first cut
     * once overran its parts (sized before the callback had drawn). */
    add_frame(fr, &k, "A3", CTX_A, K_LAYERED_DRAW, 2, 1, BG_TEAL, 107);
    f = add_frame(fr, &k, "B3", CTX_B, K_DRAW, 0, 0, BG_GREY, 108);
    f->s.tiles = 1;
    f->s.display[0] = D_LAST;
    f = add_frame(fr, &k, "C2", CTX_C, K_LAYERED, 2, 0, BG_TEAL, 109);
    f->s.depth = ICET_IMAGE_DEPTH_FLOAT;
    f->s.strategy = ICET_STRATEGY_DIRECT;
    f = add_frame(fr, &k, "A4", CTX_A, K_LAYERED, 1, 1, BG_ZERO, 110);
    f->s.si = ICET_SINGLE_IMAGE_STRATEGY_RADIXKR;
    f = add_frame(fr, &k, "D2", CTX_D, K_COMPOSITE, 0, 0, BG_TEAL, 111);
    f->s.mode = ICET_COMPOSITE_MODE_Z_BUFFER;
    add_frame(fr, &k, "C3", CTX_C, K_COMPOSITE, 0, 0, BG_TEAL, 112);
    f = add_frame(fr, &k, "B4", CTX_B, K_COMPOSITE, 0, 0, BG_ZERO, 113);
    f->s.strategy = ICET_STRATEGY_SEQUENTIAL;
    f->s.si = ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING;
    f = add_frame(fr, &k, "D3", CTX_D, K_LAYERED, 3, 0, BG_TEAL, 114);
    f->s.strategy = ICET_STRATEGY_SPLIT;
    f->s.si = ICET_SINGLE_IMAGE_STRATEGY_RADIXKR;
    f = add_frame(fr, &k, "A5", CTX_A, K_DRAW, 0, 0, BG_GREY, 115);
    f->s.callback = CB_CLASSIC;
    f = add_frame(fr, &k, "C4", CTX_C, K_LAYERED_DRAW, 3, 1, BG_GREY, 116);
    f->s.depth = ICET_IMAGE_DEPTH_FLOAT;
    f->s.tiles = 1;
    f->s.display[0] = D_SECOND;
    f->s.callback = CB_LAYERED;
    return k;
}

static const char *short_name(IceTEnum e)
{
    switch (e) {
      case ICET_COMPOSITE_MODE_BLEND: return "blend";
      case ICET_COMPOSITE_MODE_Z_BUFFER: return "z-buffer";
      case ICET_IMAGE_COLOR_RGBA_UBYTE: return "ubyte";
      case ICET_IMAGE_COLOR_RGBA_FLOAT: return "float";
      case ICET_STRATEGY_SEQUENTIAL: return "sequential";
      case ICET_STRATEGY_DIRECT: return "direct";
      case ICET_STRATEGY_SPLIT: return "split";
      case ICET_STRATEGY_REDUCE: return "reduce";
      case ICET_STRATEGY_VTREE: return "vtree";
      case ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC: return "automatic";
      case ICET_SINGLE_IMAGE_STRATEGY_BSWAP: return "bswap";
      case ICET_SINGLE_IMAGE_STRATEGY_TREE: return "tree";
      case ICET_SINGLE_IMAGE_STRATEGY_RADIXK: return "radix-k";
      case ICET_SINGLE_IMAGE_STRATEGY_RADIXKR: return "radix-kr";
      case ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING: return "folded bswap";
      default: return "?";
    }
}

static void describe(const frame_spec *f, char *out, size_t size)
{
    char layers[40] = "";
    if (is_layered(f)) {
        snprintf(layers, sizeof(layers), " L=%d%s", f->layers,
                 f->vary ? " (+(r+1)%3-1 on rank r)" : "");
    }
    snprintf(out, size, "%s in %c (%s comm): %s%s, %s %s%s, %s/%s,"
             " %d tile%s", f->name, ctx_letter[f->ctx],
             comm_names[ctx_comm[f->ctx]], kind_names[f->kind], layers,
             short_name(f->s.mode), short_name(f->s.color),
             f->s.depth == ICET_IMAGE_DEPTH_FLOAT ? " + depth" : "",
             short_name(f->s.strategy), short_name(f->s.si), f->s.tiles,
             f->s.tiles == 1 ? "" : "s");
}

/* ---- the test ----------------------------------------------------------- */

static void interleaved_frame(const frame_spec *f, IceTContext ctx,
                              settings *had, const frame_result *fresh,
                              const char *pass)
{
    char what[200];
    frame_result res;
    describe(f, what, sizeof(what));
    th_config("%s %s", pass, what);
    icetSetContext(ctx);
    TH_CHECK(icetGetContext() == ctx, "icetSetContext did not switch");
    /* Nothing set in another context since this one's last frame. */
    check_state(had, ctx_comm[f->ctx], "on switching in");
    apply_changes(had, &f->s);
    check_state(had, ctx_comm[f->ctx], "before the frame");
    run_frame(f, &res);
    check_state(had, ctx_comm[f->ctx], "after the frame");
    check_same(fresh, &res);
    free_result(&res);
    th_config_end();
}

int t_contexts(void)
{
    const int n = th_size(), rank = th_rank();
    frame_spec frames[NUM_FRAMES];
    frame_result fresh[NUM_FRAMES];
    IceTCommunicator comms[NUM_COMMS];
    IceTContext ctx[NUM_CTX];
    settings had[NUM_CTX];
    MPI_Comm reversed, dup_comm;
    int fresh_order[NUM_FRAMES];
    int num, i, c, k;
    static const int destroy_order[NUM_CTX] = { CTX_C, CTX_A, CTX_D, CTX_B };

    th_config("contexts: %d ranks at most %d", n, MAX_RANKS);
    TH_CHECK(n <= MAX_RANKS, "too many ranks");
    th_config_end();
    if (n > MAX_RANKS) return 1;

    num = make_frames(frames);
    for (i = 0; i < num; i++) fresh[i].tile = -1;
    k = 0;
    for (c = 0; c < NUM_CTX; c++) {
        for (i = 0; i < num; i++) {
            if (frames[i].ctx == c) fresh_order[k++] = i;
        }
    }
    comms[COMM_WORLD] = th_comm();
    MPI_Comm_split(MPI_COMM_WORLD, 0, n - 1 - rank, &reversed);
    comms[COMM_REVERSED] = icetCreateMPICommunicator(reversed);
    MPI_Comm_free(&reversed);     /* the IceT communicator has its own */
    MPI_Comm_dup(MPI_COMM_WORLD, &dup_comm);
    comms[COMM_UPSTREAM] = th_upstream_comm(dup_comm);

    /* 1. Each frame alone in a context of its own, the frames of one
     * context in a row (as a program with one window would run them). */
    for (k = 0; k < num; k++) {
        char what[200];
        IceTContext one;
        i = fresh_order[k];
        describe(&frames[i], what, sizeof(what));
        th_config("fresh %s", what);
        TH_CHECK(icetGetContext() == NULL, "a context is current already");
        one = icetCreateContext(comms[ctx_comm[frames[i].ctx]]);
        apply_all(&frames[i].s);
        check_state(&frames[i].s, ctx_comm[frames[i].ctx], "fresh");
        run_frame(&frames[i], &fresh[i]);
        check_reference(&frames[i], &fresh[i]);
        icetDestroyContext(one);
        th_config_end();
    }

    /* 2. Four contexts at once, each with its own settings. */
    th_config("four contexts (A, C on one communicator, B reversed, D an"
              " upstream-layout duplicate) keep their own state");
    for (c = 0; c < NUM_CTX; c++) {
        ctx[c] = icetCreateContext(comms[ctx_comm[c]]);
        TH_CHECK(icetGetContext() == ctx[c], "a new context is current");
        had[c] = profile[c];
        apply_all(&had[c]);
    }
    for (c = 0; c < NUM_CTX; c++) {
        char when[40];
        snprintf(when, sizeof(when), "context %c", ctx_letter[c]);
        icetSetContext(ctx[c]);
        check_state(&had[c], ctx_comm[c], when);
    }
    th_config_end();

    for (i = 0; i < num; i++) {
        interleaved_frame(&frames[i], ctx[frames[i].ctx],
                          &had[frames[i].ctx], &fresh[i], "interleaved");
    }
    /* 3. Backwards: every switch the other way round. */
    for (i = num - 1; i >= 0; i--) {
        interleaved_frame(&frames[i], ctx[frames[i].ctx],
                          &had[frames[i].ctx], &fresh[i], "backwards");
    }

    th_config("contexts destroyed in another order keep the others' state");
    for (i = 0; i < NUM_CTX; i++) {
        const int gone = destroy_order[i];
        icetDestroyContext(ctx[gone]);
        for (c = 0; c < NUM_CTX; c++) {
            int j, alive = 1;
            char when[60];
            for (j = 0; j <= i; j++) alive &= destroy_order[j] != c;
            if (!alive) continue;
            snprintf(when, sizeof(when), "context %c after %c destroyed",
                     ctx_letter[c], ctx_letter[gone]);
            icetSetContext(ctx[c]);
            check_state(&had[c], ctx_comm[c], when);
        }
    }
    TH_CHECK(icetGetContext() == NULL, "a context is still current");
    th_config_end();

    for (i = 0; i < num; i++) free_result(&fresh[i]);
    icetDestroyMPICommunicator(comms[COMM_REVERSED]);
    comms[COMM_UPSTREAM]->Destroy(comms[COMM_UPSTREAM]);
    return th_failures() == 0 ? 0 : 1;
}
