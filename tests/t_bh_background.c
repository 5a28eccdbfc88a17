/* ranks: 1 2 3 5 8 */
/* t_bh_background.c - one background rule for every strategy.
 *
 * Each rank draws a translucent band across a tall tile (and, with two
 * or more ranks, a second tile beside it).  Z_BUFFER: empty pixels get
 * the requested colour.  BLEND: the result is composited over
 * transparent black and, only if ICET_CORRECT_COLORED_BACKGROUND is on
 * and the colour is not transparent black, blended over the requested
 * colour at the end; ICET_NEED_BACKGROUND_CORRECTION says which.  The
 * same must hold for DIRECT, SEQUENTIAL, SPLIT, REDUCE and VTREE, in
 * RGBA_FLOAT and RGBA_UBYTE.
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>

#include <stdio.h>

static void run(IceTEnum mode, IceTEnum color_format, int correct,
                const double *bg)
{
    const int ranks = th_size();
    IceTContext context = icetCreateContext(th_comm());
    bh_scene scene;
    bh_expect e;
    int r, s;
    int height = 3*ranks + 4;
    char what[100];

    if (!bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        icetDestroyContext(context);
        return;
    }
    icetResetTiles();
    icetAddTile(0, 0, 9, height, 0);
    if (ranks > 1) icetAddTile(9, 0, 5, height, 1);
    bh_use_mode(mode);
    icetSetColorFormat(color_format);
    if (correct) icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    bh_pixel_projection(&scene);
    for (r = 0; r < ranks; r++) {
        bh_default_look(&scene, r, mode == ICET_COMPOSITE_MODE_BLEND);
        /* Bands 4 rows high, one row over the next rank's. */
        bh_set_rect(&scene, r, 1 + r % 2, 1 + 3*r, 13 - r % 3, 5 + 3*r, 0.0);
    }
    e.mode = mode;
    e.color_format = color_format;
    e.bg = bg;
    e.correct = correct && mode == ICET_COMPOSITE_MODE_BLEND
        && (bg[0] != 0.0 || bg[1] != 0.0 || bg[2] != 0.0 || bg[3] != 0.0);
    e.order = NULL;
    for (s = 0; s < 5; s++) {
        IceTEnum strategy = bh_strategies[s];
        IceTBoolean need = ICET_FALSE;
        if (!bh_strategy_available(strategy)) continue;
        icetStrategy(strategy);
        e.ordered = strategy != ICET_STRATEGY_SPLIT
                 && strategy != ICET_STRATEGY_VTREE;
        if (e.ordered && mode == ICET_COMPOSITE_MODE_BLEND) {
            icetEnable(ICET_ORDERED_COMPOSITE);
        } else {
            icetDisable(ICET_ORDERED_COMPOSITE);
        }
        snprintf(what, sizeof(what), "%s", bh_strategy_name(strategy));
        bh_frame(&scene, &e, what);
        icetGetBooleanv(ICET_NEED_BACKGROUND_CORRECTION, &need);
        TH_CHECK(!need == !e.correct, "%s: ICET_NEED_BACKGROUND_CORRECTION"
                 " %d", what, (int)need);
    }
    bh_scene_free(&scene);
    icetDestroyContext(context);
}

int t_bh_background(void)
{
    static const double colored[4] = { 0.0, 0.6, 0.2, 1.0 };
    static const double half[4] = { 0.2, 0.0, 0.4, 0.6 };
    static const double clear[4] = { 0.0, 0.0, 0.0, 0.0 };
    static const double *const bgs[3] = { colored, half, clear };
    static const char *const bg_names[3] = { "coloured", "translucent",
                                             "transparent" };
    int b, c, f;
    for (b = 0; b < 3; b++) {
        th_config("z-buffer, %s background", bg_names[b]);
        run(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE, 0,
            bgs[b]);
        th_config_end();
        for (f = 0; f < 2; f++) {
            IceTEnum format = f ? ICET_IMAGE_COLOR_RGBA_UBYTE
                                : ICET_IMAGE_COLOR_RGBA_FLOAT;
            for (c = 0; c < 2; c++) {
                th_config("blend %s, %s background, correction %s",
                          f ? "ubyte" : "float", bg_names[b],
                          c ? "on" : "off");
                run(ICET_COMPOSITE_MODE_BLEND, format, c, bgs[b]);
                th_config_end();
            }
        }
    }
    return th_failures() ? 1 : 0;
}
