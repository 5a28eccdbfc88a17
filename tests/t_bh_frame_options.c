/* ranks: 1 2 3 5 8 */
/* t_bh_frame_options.c - frame options whose effect shows in the draw
 * callback, for every strategy:
 *  - render empty: with bounds off the display the callback never runs,
 *    unless ICET_RENDER_EMPTY_IMAGES is on; then it runs (SEQUENTIAL
 *    asks every rank for every tile) with a readback viewport of size 0,
 *    a transparent black background in BLEND mode and the identity
 *    matrices it was given; the image is the corrected background;
 *  - floating viewport: geometry straddling two tiles but fitting the
 *    render size is drawn by ONE callback for both tiles; with the
 *    option off, or geometry wider than the render size, once per tile;
 *  - after a frame, with ICET_CONTAINED_VIEWPORT set by hand (as
 *    upstream-style tests do), icetGetCompressedTileImage renders just
 *    that part of the tile;
 *  - bounds behind the viewer: in a perspective view, bounds that
 *    straddle the eye still let the rank contribute (near-plane
 *    clipping), bounds wholly behind it are culled.
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>
#include <IceTDevImage.h>
#include <IceTDevMatrix.h>
#include <IceTDevState.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- render empty -------------------------------------------------------- */

static int empty_calls, empty_bad;

static void draw_empty(const IceTDouble *projection,
                       const IceTDouble *modelview,
                       const IceTFloat *background, const IceTInt *readback,
                       IceTImage result)
{
    IceTDouble identity[16];
    int k;
    (void)result;
    icetMatrixIdentity(identity);
    empty_calls++;
    for (k = 0; k < 16; k++) {
        if (projection[k] != identity[k] || modelview[k] != identity[k]) {
            empty_bad++;
        }
    }
    for (k = 0; k < 4; k++) {
        if (background[k] != 0.0f) empty_bad++;
    }
    if (readback[2] != 0 && readback[3] != 0) empty_bad++;
}

static void check_render_empty(void)
{
    static const double bg[4] = { 0.5, 0.5, 0.5, 1.0 };
    static const float bgf[4] = { 0.5f, 0.5f, 0.5f, 1.0f };
    IceTContext context = icetCreateContext(th_comm());
    IceTDouble identity[16];
    bh_scene scene;
    bh_expect e;
    int s, on;
    char what[100];

    th_config("render empty");
    if (!bh_scene_init(&scene, th_size())) {
        TH_CHECK(0, "out of memory");
        icetDestroyContext(context);
        th_config_end();
        return;
    }
    icetResetTiles();
    icetAddTile(0, 0, 31, 17, 0);
    bh_use_mode(ICET_COMPOSITE_MODE_BLEND);
    icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    /* Identity matrices: object space is global NDC; x 5..6 is far
     * right of the display. */
    icetBoundingBoxd(5.0, 6.0, -0.5, 0.5, -0.5, 0.5);
    icetDrawCallback(draw_empty);
    icetMatrixIdentity(identity);
    e.mode = ICET_COMPOSITE_MODE_BLEND;
    e.color_format = ICET_IMAGE_COLOR_RGBA_FLOAT;
    e.bg = bg;
    e.correct = 1;
    e.order = NULL;
    e.ordered = 1;
    bh_scene_project(&scene);   /* no quads: the reference is background */
    for (s = 0; s < 5; s++) {
        if (!bh_strategy_available(bh_strategies[s])) continue;
        icetStrategy(bh_strategies[s]);
        for (on = 0; on < 2; on++) {
            IceTImage image;
            int tile[4];
            if (on) icetEnable(ICET_RENDER_EMPTY_IMAGES);
            else icetDisable(ICET_RENDER_EMPTY_IMAGES);
            snprintf(what, sizeof(what), "%s, render empty %s",
                     bh_strategy_name(bh_strategies[s]), on ? "on" : "off");
            empty_calls = 0;
            empty_bad = 0;
            image = icetDrawFrame(identity, identity, bgf);
            TH_CHECK_NO_ICET_ERROR();
            TH_CHECK(empty_bad == 0, "%s: %d wrong callback arguments",
                     what, empty_bad);
            if (!on) {
                TH_CHECK(empty_calls == 0, "%s: callback ran %d times",
                         what, empty_calls);
            } else if (bh_strategies[s] == ICET_STRATEGY_SEQUENTIAL) {
                TH_CHECK(empty_calls >= 1, "%s: callback never ran", what);
            }
            if (bh_my_tile(tile) >= 0) {
                bh_check_image(&scene, &e, tile, image, what);
            }
        }
    }
    bh_scene_free(&scene);
    icetDestroyContext(context);
    th_config_end();
}

/* ---- floating viewport -------------------------------------------------- */

static void check_floating(void)
{
    static const double bg[4] = { 0.0, 0.0, 0.0, 1.0 };
    const int ranks = th_size();
    int s, floating, wide, r;
    char what[120];

    if (ranks < 2) {
        if (th_rank() == 0) {
            printf("note: floating viewport needs two display ranks;"
                   " skipped at 1 rank\n");
        }
        return;
    }
    for (floating = 0; floating < 2; floating++) {
        for (wide = 0; wide < 2; wide++) {
            IceTContext context = icetCreateContext(th_comm());
            bh_scene scene;
            bh_expect e;
            th_config("floating viewport %s, %s geometry",
                      floating ? "on" : "off", wide ? "wide" : "narrow");
            if (!bh_scene_init(&scene, ranks)) {
                TH_CHECK(0, "out of memory");
                icetDestroyContext(context);
                th_config_end();
                continue;
            }
            icetResetTiles();
            icetAddTile(0, 0, 40, 30, 0);
            icetAddTile(40, 0, 40, 30, 1);
            if (!floating) icetDisable(ICET_FLOATING_VIEWPORT);
            bh_use_mode(ICET_COMPOSITE_MODE_Z_BUFFER);
            bh_pixel_projection(&scene);
            for (r = 0; r < ranks; r++) {
                bh_default_look(&scene, r, 0);
                if (r == 0) {
                    /* Across the seam; wider than 40 pixels if wide. */
                    bh_set_rect(&scene, 0, wide ? 10 : 25, 4,
                                wide ? 70 : 55, 26, 0.0);
                } else {
                    /* Inside one tile. */
                    double x = (r % 2) ? 43.0 : 2.0;
                    bh_set_rect(&scene, r, x + r, 1 + r, x + 30, 20 + r,
                                0.0);
                }
            }
            e.mode = ICET_COMPOSITE_MODE_Z_BUFFER;
            e.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
            e.bg = bg;
            e.correct = 0;
            e.order = NULL;
            e.ordered = 1;
            for (s = 0; s < 5; s++) {
                int expected;
                if (!bh_strategy_available(bh_strategies[s])) continue;
                icetStrategy(bh_strategies[s]);
                snprintf(what, sizeof(what), "%s",
                         bh_strategy_name(bh_strategies[s]));
                bh_scene_reset_calls(&scene);
                bh_frame(&scene, &e, what);
                expected = th_rank() == 0 ? (floating && !wide ? 1 : 2) : 1;
                TH_CHECK(scene.calls == expected, "%s: %d callbacks,"
                         " expected %d", what, scene.calls, expected);
            }
            bh_scene_free(&scene);
            icetDestroyContext(context);
            th_config_end();
        }
    }
}

/* ---- bounds behind the viewer -------------------------------------------- */

static void check_behind(void)
{
    static const double bg[4] = { 0.2, 0.2, 0.2, 1.0 };
    const int ranks = th_size();
    IceTContext context = icetCreateContext(th_comm());
    bh_scene scene;
    bh_expect e;
    int s, r, q;
    char what[100];

    th_config("bounds behind the viewer");
    if (!bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        icetDestroyContext(context);
        th_config_end();
        return;
    }
    icetResetTiles();
    icetAddTile(0, 0, 45, 37, 0);
    if (ranks > 1) icetAddTile(45, 0, 45, 37, ranks - 1);
    bh_use_mode(ICET_COMPOSITE_MODE_Z_BUFFER);
    /* Eye at the origin looking down -z; near plane at 1. */
    icetMatrixFrustum(-1.0, 1.0, -1.0, 1.0, 1.0, 50.0, scene.projection);
    icetMatrixIdentity(scene.modelview);
    for (r = 0; r < ranks; r++) {
        bh_geometry *g = &scene.geom[r];
        double z = -2.0 - 0.5*r;
        double x0 = -0.9*(-z) + 0.2*r, x1 = x0 + 0.6*(-z);
        bh_default_look(&scene, r, 0);
        g->num_quads = 1;
        for (q = 0; q < 4; q++) {
            g->quad[0][q][0] = (q == 1 || q == 2) ? x1 : x0;
            g->quad[0][q][1] = (q >= 2) ? 0.5*(-z) : -0.4*(-z);
            g->quad[0][q][2] = z;
        }
        g->has_bounds = 1;
        g->box[0] = x0;
        g->box[1] = x1;
        g->box[2] = -0.4*(-z);
        g->box[3] = 0.5*(-z);
        if (r % 3 == 2) {
            /* Wholly behind the eye: must be culled, and draws nothing
             * (a camera would not see it). */
            g->num_quads = 0;
            g->box[4] = 1.0;
            g->box[5] = 4.0;
        } else {
            /* From in front of the near plane to behind the eye. */
            g->box[4] = z - 1.0;
            g->box[5] = 3.0 + r;
        }
    }
    e.mode = ICET_COMPOSITE_MODE_Z_BUFFER;
    e.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
    e.bg = bg;
    e.correct = 0;
    e.order = NULL;
    e.ordered = 1;
    for (s = 0; s < 5; s++) {
        if (!bh_strategy_available(bh_strategies[s])) continue;
        icetStrategy(bh_strategies[s]);
        snprintf(what, sizeof(what), "%s", bh_strategy_name(bh_strategies[s]));
        bh_scene_reset_calls(&scene);
        bh_frame(&scene, &e, what);
        if (th_rank() % 3 == 2) {
            TH_CHECK(scene.calls == 0, "%s: bounds behind the eye drawn %d"
                     " times", what, scene.calls);
        } else {
            TH_CHECK(scene.calls >= 1, "%s: bounds across the eye culled",
                     what);
        }
    }
    bh_scene_free(&scene);
    icetDestroyContext(context);
    th_config_end();
}

/* ---- a tile image after the frame ---------------------------------------- */

/* Upstream-style tests set ICET_CONTAINED_VIEWPORT by hand after a frame
 * and ask for a compressed tile: the callback renders just that part. */
static void check_forced_viewport(void)
{
    static const double bg[4] = { 0.4, 0.2, 0.0, 1.0 };
    const int ranks = th_size(), rank = th_rank();
    IceTContext context = icetCreateContext(th_comm());
    static const IceTInt forced[4] = { 3, 2, 14, 9 };
    bh_scene scene;
    bh_expect e;
    IceTSparseImage sparse;
    int r, x, y, k;

    th_config("tile image after a frame");
    if (!bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        icetDestroyContext(context);
        th_config_end();
        return;
    }
    icetResetTiles();
    icetAddTile(0, 0, 25, 19, 0);
    bh_use_mode(ICET_COMPOSITE_MODE_Z_BUFFER);
    bh_pixel_projection(&scene);
    for (r = 0; r < ranks; r++) {
        bh_default_look(&scene, r, 0);
        bh_set_rect(&scene, r, 1 + r, 1, 24, 17 - r, 0.0);
    }
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    e.mode = ICET_COMPOSITE_MODE_Z_BUFFER;
    e.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
    e.bg = bg;
    e.correct = 0;
    e.order = NULL;
    e.ordered = 1;
    bh_frame(&scene, &e, "frame");

    icetStateSetIntegerv(ICET_CONTAINED_VIEWPORT, 4, forced);
    bh_scene_reset_calls(&scene);
    sparse = icetGetCompressedTileImage(0);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(scene.calls == 1 && scene.readback_pixels == 14*9,
             "%d callbacks reading %lld pixels", scene.calls,
             scene.readback_pixels);
    if (TH_CHECK(!icetSparseImageIsNull(sparse), "no tile image")
        && TH_CHECK_INT(icetSparseImageGetWidth(sparse), 25)
        && TH_CHECK_INT(icetSparseImageGetHeight(sparse), 19)) {
        void *buffer = malloc((size_t)icetImageBufferSize(25, 19));
        if (buffer != NULL) {
            IceTImage full = icetImageAssignBuffer(buffer, 25, 19);
            const IceTUByte *c;
            int wrong = 0;
            icetDecompressImage(sparse, full);
            c = icetImageGetColorcub(full);
            for (y = 0; y < 19; y++) {
                for (x = 0; x < 25; x++) {
                    int in = x >= forced[0] && x < forced[0] + forced[2]
                          && y >= forced[1] && y < forced[1] + forced[3]
                          && bh_covered(&scene, rank, x, y);
                    const double *want = in ? scene.geom[rank].color : bg;
                    for (k = 0; k < 4; k++) {
                        if (c[4*(y*25 + x) + k] != ref_to_ubyte(want[k])) {
                            wrong++;
                        }
                    }
                }
            }
            TH_CHECK(wrong == 0, "%d wrong channels in the tile image",
                     wrong);
            free(buffer);
        }
    }
    bh_scene_free(&scene);
    icetDestroyContext(context);
    th_config_end();
}

int t_bh_frame_options(void)
{
    check_render_empty();
    check_forced_viewport();
    check_floating();
    check_behind();
    return th_failures() ? 1 : 0;
}
