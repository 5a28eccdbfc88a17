/* ranks: 1 2 3 4 5 7 8 */
/* t_bh_blank_tiles.c - tiles nobody draws into.
 *
 * n x n tiles (n*n <= ranks, one display rank each), tile (i, j) shrunk
 * to (W - i) x (H - j) so a strategy that mixes up tile sizes shows.
 * Only rank 0 has geometry, a rectangle inside tile 0; the other ranks
 * either have bounds far off the display (nothing in view) or no bounds
 * at all (they may cover everything but draw nothing).  Every display
 * rank must get exactly its tile's size and, except tile 0, nothing but
 * background; tile 0 must show rank 0's rectangle.  Every strategy, every
 * single-image strategy under SEQUENTIAL and REDUCE, Z_BUFFER (UBYTE) and
 * BLEND (FLOAT, corrected coloured background).
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>

#include <stdio.h>

#define TILE_W 23
#define TILE_H 17

static void run(int n, IceTEnum mode, int no_bounds)
{
    static const double bg_z[4] = { 0.2, 0.4, 0.6, 1.0 };
    static const double bg_blend[4] = { 0.25, 0.25, 0.25, 0.25 };
    const int ranks = th_size();
    bh_scene scene;
    bh_expect e;
    int i, j, r, s, si;
    char what[160];

    if (!bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        return;
    }
    icetResetTiles();
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++) {
            icetAddTile(i*TILE_W, j*TILE_H, TILE_W - i, TILE_H - j,
                        j*n + i);
        }
    }
    bh_use_mode(mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    }
    bh_pixel_projection(&scene);
    for (r = 0; r < ranks; r++) {
        bh_default_look(&scene, r, mode == ICET_COMPOSITE_MODE_BLEND);
        if (r == 0) {
            bh_set_rect(&scene, 0, 3, 2, TILE_W - 5, TILE_H - 4, 0.0);
        } else if (no_bounds) {
            scene.geom[r].num_quads = 0;
            scene.geom[r].has_bounds = 0;
        } else {
            /* Far to the left of the display: culled everywhere. */
            bh_set_rect(&scene, r, -500, 0, -400, 10, 0.0);
        }
    }
    e.mode = mode;
    e.color_format = mode == ICET_COMPOSITE_MODE_BLEND
                         ? ICET_IMAGE_COLOR_RGBA_FLOAT
                         : ICET_IMAGE_COLOR_RGBA_UBYTE;
    e.bg = mode == ICET_COMPOSITE_MODE_BLEND ? bg_blend : bg_z;
    e.correct = mode == ICET_COMPOSITE_MODE_BLEND;
    e.order = NULL;
    e.ordered = 1;   /* one rank draws: no order to get wrong */

    for (s = 0; s < 5; s++) {
        int uses_si = bh_strategies[s] == ICET_STRATEGY_SEQUENTIAL
                   || bh_strategies[s] == ICET_STRATEGY_REDUCE;
        if (!bh_strategy_available(bh_strategies[s])) continue;
        icetStrategy(bh_strategies[s]);
        for (si = 0; si < (uses_si ? 6 : 1); si++) {
            icetSingleImageStrategy(th_si_strategies[si]);
            snprintf(what, sizeof(what), "%s/%d", bh_strategy_name(
                     bh_strategies[s]), si);
            bh_scene_reset_calls(&scene);
            bh_frame(&scene, &e, what);
            if (th_rank() > 0 && !no_bounds) {
                TH_CHECK(scene.calls == 0, "%s: rank with nothing in view"
                         " drew %d times", what, scene.calls);
            }
        }
    }
    bh_scene_free(&scene);
}

int t_bh_blank_tiles(void)
{
    int ranks = th_size();
    int n, m, b;
    for (n = 1; n*n <= ranks; n++) {
        for (m = 0; m < 2; m++) {
            IceTEnum mode = m ? ICET_COMPOSITE_MODE_BLEND
                              : ICET_COMPOSITE_MODE_Z_BUFFER;
            for (b = 0; b < 2; b++) {
                IceTContext context = icetCreateContext(th_comm());
                th_config("blank tiles %dx%d %s %s", n, n,
                          m ? "blend" : "z-buffer",
                          b ? "no bounds" : "culled");
                run(n, mode, b);
                icetDestroyContext(context);
                th_config_end();
            }
        }
    }
    return th_failures() > 0;
}
