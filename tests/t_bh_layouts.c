/* ranks: 1 2 3 4 5 7 8 */
/* t_bh_layouts.c - random tiled displays drawn with every strategy.
 *
 * Each configuration (the same random choices on every rank) has 1..4
 * tiles of odd sizes (1x1, 97x1, 1x29, 61x53, random) at random places
 * with random display ranks, and per rank a rectangle that may span
 * tiles, miss the display, have no bounds, or reach beyond its bounds
 * (then only the part inside the projected bounds may show: tiles the
 * bounds do not touch get nothing from it).  Random modelview transforms
 * (rotation about the view axis and tilt), data replication groups,
 * floating viewport on/off, a larger physical render size, render-empty,
 * interlacing and image collection vary too.  Z_BUFFER (UBYTE) must match the reference
 * exactly; ordered BLEND (FLOAT) within rounding, pixels several ranks
 * cover only for strategies that honour the order.
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>
#include <IceTDevMatrix.h>

#include <stdio.h>
#include <stdlib.h>

#define MAX_TILES 4

typedef struct {
    int ntiles;
    int tile[MAX_TILES][4];
    int display[MAX_TILES];
    IceTEnum mode;
    double bg[4];
    int correct, floating, bigger_render, render_empty, interlace, collect;
    int group_size;        /* data replication: ranks per group, 1 none */
    int transform;
    int *order;
} layout;

static const int sizes[][2] = {
    { 1, 1 }, { 97, 1 }, { 1, 29 }, { 61, 53 }, { 0, 0 }
};

static void shuffle(th_rng *rng, int *v, int n)
{
    int i;
    for (i = 0; i < n; i++) v[i] = i;
    for (i = n - 1; i > 0; i--) {
        int j = th_rng_range(rng, 0, i);
        int t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

static void make_layout(th_rng *rng, int ranks, layout *L, bh_scene *s)
{
    int *perm = malloc(sizeof(int)*(size_t)ranks);
    int i, r, cols, x = 0, y = 0, row_h = 0;
    IceTInt g[4];

    L->ntiles = th_rng_range(rng, 1, ranks < MAX_TILES ? ranks : MAX_TILES);
    cols = L->ntiles > 1 ? 2 : 1;
    if (perm == NULL) return;
    shuffle(rng, perm, ranks);
    icetResetTiles();
    for (i = 0; i < L->ntiles; i++) {
        int k = th_rng_range(rng, 0, 4);
        int w = sizes[k][0], h = sizes[k][1];
        if (w == 0) {
            w = th_rng_range(rng, 2, 40);
            h = th_rng_range(rng, 2, 30);
        }
        if (i % cols == 0 && i > 0) {
            x = 0;
            y += row_h + th_rng_range(rng, 0, 3);
            row_h = 0;
        }
        L->tile[i][0] = x;
        L->tile[i][1] = y;
        L->tile[i][2] = w;
        L->tile[i][3] = h;
        L->display[i] = perm[i];
        icetAddTile(x, y, w, h, perm[i]);
        x += w + th_rng_range(rng, 0, 3);
        if (h > row_h) row_h = h;
    }
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, g);

    L->mode = th_rng_range(rng, 0, 1) ? ICET_COMPOSITE_MODE_BLEND
                                      : ICET_COMPOSITE_MODE_Z_BUFFER;
    for (i = 0; i < 4; i++) L->bg[i] = 0.0;
    if (th_rng_range(rng, 0, 2) > 0) {
        L->bg[0] = 0.2;
        L->bg[1] = 0.6;
        L->bg[2] = 0.4;
        L->bg[3] = 1.0;
    }
    L->correct = th_rng_range(rng, 0, 1);
    L->floating = th_rng_range(rng, 0, 3) > 0;
    L->bigger_render = th_rng_range(rng, 0, 3) == 0;
    L->render_empty = th_rng_range(rng, 0, 4) == 0;
    L->interlace = th_rng_range(rng, 0, 1);
    L->collect = th_rng_range(rng, 0, 4) > 0;
    L->group_size = ranks > 1 && th_rng_range(rng, 0, 3) == 0
                        ? th_rng_range(rng, 2, ranks < 3 ? 2 : 3) : 1;
    L->transform = th_rng_range(rng, 0, 2) == 0;

    bh_pixel_projection(s);
    if (L->transform) {
        /* Turn about the display's centre and tilt a little. */
        IceTDouble cx = g[0] + 0.5*g[2], cy = g[1] + 0.5*g[3];
        IceTDouble m[16], t[16];
        icetMatrixTranslate(cx, cy, 0.0, s->modelview);
        icetMatrixRotate(th_rng_unit(rng)*360.0, 0.0, 0.0, 1.0, m);
        icetMatrixMultiply(t, s->modelview, m);
        icetMatrixRotate(th_rng_unit(rng)*50.0 - 25.0, 1.0, 0.0, 0.0, m);
        icetMatrixMultiply(s->modelview, t, m);
        icetMatrixTranslate(-cx, -cy, 0.0, m);
        icetMatrixMultiply(t, s->modelview, m);
        icetMatrixCopy(s->modelview, t);
    }
    for (r = 0; r < ranks; r++) {
        bh_geometry *geom = &s->geom[r];
        int kind = th_rng_range(rng, 0, 9);
        double x0 = g[0] + th_rng_range(rng, -10, g[2]);
        double y0 = g[1] + th_rng_range(rng, -10, g[3]);
        double x1 = x0 + th_rng_range(rng, 1, g[2] + 10);
        double y1 = y0 + th_rng_range(rng, 1, g[3] + 10);
        bh_default_look(s, r, L->mode == ICET_COMPOSITE_MODE_BLEND);
        bh_set_rect(s, r, x0, y0, x1, y1, 0.0);
        if (kind == 0) {
            /* Far off the display. */
            bh_set_rect(s, r, g[0] - 300.0, g[1], g[0] - 200.0,
                        g[1] + 5.0, 0.0);
        } else if (kind == 1) {
            geom->has_bounds = 0;
        } else if (kind == 2 && !L->transform) {
            /* Draws the whole display, but its bounds are a smaller box
             * a quarter pixel inside whole pixels: only those show. */
            geom->clipped = 1;
            geom->clip[0] = (int)x0;
            geom->clip[1] = (int)y0;
            geom->clip[2] = (int)(x1 - x0);
            geom->clip[3] = (int)(y1 - y0);
            bh_set_rect(s, r, g[0] - 50.0, g[1] - 50.0, g[0] + g[2] + 50.0,
                        g[1] + g[3] + 50.0, 0.0);
            geom->box[0] = x0 + 0.25;
            geom->box[1] = x1 - 0.25;
            geom->box[2] = y0 + 0.25;
            geom->box[3] = y1 - 0.25;
        }
    }
    /* Replication groups are runs of consecutive ranks with the first
     * one's geometry; the composite order keeps each group together. */
    {
        int ngroups = (ranks + L->group_size - 1)/L->group_size;
        int *gperm = malloc(sizeof(int)*(size_t)ngroups);
        int k = 0, gi;
        if (gperm == NULL) {
            free(perm);
            return;
        }
        shuffle(rng, gperm, ngroups);
        for (gi = 0; gi < ngroups; gi++) {
            int first = gperm[gi]*L->group_size;
            for (r = first; r < ranks && r < first + L->group_size; r++) {
                L->order[k++] = r;
                if (r != first) {
                    s->geom[r] = s->geom[first];
                    s->geom[r].leader = first;
                }
            }
        }
        free(gperm);
    }
    free(perm);
}

static void run_layout(unsigned long long seed)
{
    const int ranks = th_size();
    bh_scene scene;
    layout L;
    bh_expect e;
    th_rng rng;
    IceTContext context = icetCreateContext(th_comm());
    int s;
    char what[200];

    th_rng_seed(&rng, seed);
    L.order = malloc(sizeof(int)*(size_t)ranks);
    if (L.order == NULL || !bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        free(L.order);
        icetDestroyContext(context);
        return;
    }
    make_layout(&rng, ranks, &L, &scene);
    bh_use_mode(L.mode);
    if (L.correct) icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    if (!L.floating) icetDisable(ICET_FLOATING_VIEWPORT);
    if (L.render_empty) icetEnable(ICET_RENDER_EMPTY_IMAGES);
    if (!L.interlace) icetDisable(ICET_INTERLACE_IMAGES);
    if (!L.collect) icetDisable(ICET_COLLECT_IMAGES);
    if (L.bigger_render) {
        IceTInt w = 0, h = 0;
        icetGetIntegerv(ICET_TILE_MAX_WIDTH, &w);
        icetGetIntegerv(ICET_TILE_MAX_HEIGHT, &h);
        icetPhysicalRenderSize(w + 7, h + 3);
    }
    if (L.group_size > 1) {
        icetDataReplicationGroupColor(th_rank()/L.group_size);
    }
    icetCompositeOrder(L.order);
    if (L.mode == ICET_COMPOSITE_MODE_BLEND) {
        icetEnable(ICET_ORDERED_COMPOSITE);
    }
    TH_CHECK_NO_ICET_ERROR();

    e.mode = L.mode;
    e.color_format = L.mode == ICET_COMPOSITE_MODE_BLEND
                         ? ICET_IMAGE_COLOR_RGBA_FLOAT
                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    e.bg = L.bg;
    e.correct = L.correct;
    e.order = L.order;
    for (s = 0; s < 5; s++) {
        IceTEnum strategy = bh_strategies[s];
        if (!bh_strategy_available(strategy)) continue;
        icetStrategy(strategy);
        icetSingleImageStrategy(th_si_strategies[(seed + s) % TH_NUM_SI]);
        e.ordered = strategy == ICET_STRATEGY_DIRECT
                 || strategy == ICET_STRATEGY_SEQUENTIAL
                 || strategy == ICET_STRATEGY_REDUCE;
        snprintf(what, sizeof(what), "seed %llu %s, %d tiles, %s%s%s%s%s,"
                 " group %d", seed, bh_strategy_name(strategy), L.ntiles,
                 L.mode == ICET_COMPOSITE_MODE_BLEND ? "blend" : "z",
                 L.transform ? " transformed" : "",
                 L.floating ? "" : " fixed viewport",
                 L.bigger_render ? " big render" : "",
                 L.collect ? "" : " no collect", L.group_size);
        bh_scene_reset_calls(&scene);
        bh_frame(&scene, &e, what);
        if (!scene.geom[th_rank()].has_bounds || L.render_empty) continue;
        if (scene.geom[th_rank()].box[0] < scene.global[0] - 100.0) {
            TH_CHECK(scene.calls == 0, "%s: rank with nothing in view drew"
                     " %d times", what, scene.calls);
        }
    }
    bh_scene_free(&scene);
    free(L.order);
    icetDestroyContext(context);
}

int t_bh_layouts(void)
{
    int count = th_size() > 4 ? 14 : 24;
    int i;
    /* A longer soak by hand: ICET_TEST_LAYOUTS=500. */
    const char *more = getenv("ICET_TEST_LAYOUTS");
    if (more != NULL && atoi(more) > 0) count = atoi(more);
    for (i = 0; i < count; i++) {
        th_config("random layout %d", i);
        run_layout(1000ull + (unsigned long long)i*7919ull
                   + (unsigned long long)th_size());
        th_config_end();
    }
    return th_failures() ? 1 : 0;
}
