/* ranks: 1 2 3 4 5 7 8 */
/* t_bh_split_counts.c - image partition limits and odd group sizes.
 *
 * Max image split: ICET_MAX_IMAGE_SPLIT set in the environment
 * (icetPutEnv) is read when a context is created; with limits 1, 2, 4,
 * ... below twice the rank count, SEQUENTIAL and REDUCE with every
 * single-image strategy must still give every rank's own square in the
 * right place.  Without the variable the default (500000) comes back.
 *
 * Odd process counts: REDUCE gives each of 1..3 tiles its own group of
 * ranks, so the single-image strategies composite groups of uneven sizes
 * (beyond the rank counts the test runs at); ordered BLEND in RGBA_UBYTE,
 * radix-k and radix-kr with magic k 2, 3, 4, 8 and max split 0, k, 2k.
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>
#include <IceTDevPorting.h>
#include <IceTDevState.h>

#include <stdio.h>
#include <stdlib.h>

static void squares(bh_scene *scene, int blend)
{
    int r;
    bh_pixel_projection(scene);
    for (r = 0; r < scene->nranks; r++) {
        /* Disjoint 6x5 squares on a 4-wide grid, overlapping neighbours
         * by one pixel so compositing matters. */
        double x = 1 + 5*(r % 4), y = 1 + 4*(r / 4);
        bh_default_look(scene, r, blend);
        bh_set_rect(scene, r, x, y, x + 6, y + 5, 0.0);
    }
}

static void check_max_split(void)
{
    static const double bg[4] = { 0.0, 0.0, 0.0, 1.0 };
    const int ranks = th_size();
    int split, s, si;
    char value[32], what[120];

    for (split = 1; split < 2*ranks || split == 1; split *= 2) {
        IceTContext context;
        bh_scene scene;
        bh_expect e;
        IceTInt got = -1;
        th_config("max image split %d", split);
        snprintf(value, sizeof(value), "%d", split);
        icetPutEnv("ICET_MAX_IMAGE_SPLIT", value);
        context = icetCreateContext(th_comm());
        icetGetIntegerv(ICET_MAX_IMAGE_SPLIT, &got);
        TH_CHECK_INT(got, split);
        if (!bh_scene_init(&scene, ranks)) {
            TH_CHECK(0, "out of memory");
            icetDestroyContext(context);
            th_config_end();
            continue;
        }
        icetResetTiles();
        icetAddTile(0, 0, 22, 4*((ranks + 3)/4) + 3, 0);
        if (ranks > 1) icetAddTile(22, 0, 9, 7, ranks - 1);
        bh_use_mode(ICET_COMPOSITE_MODE_Z_BUFFER);
        squares(&scene, 0);
        e.mode = ICET_COMPOSITE_MODE_Z_BUFFER;
        e.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
        e.bg = bg;
        e.correct = 0;
        e.order = NULL;
        e.ordered = 1;
        for (s = 0; s < 5; s++) {
            IceTEnum strategy = bh_strategies[s];
            if (strategy != ICET_STRATEGY_SEQUENTIAL
                && strategy != ICET_STRATEGY_REDUCE) {
                continue;
            }
            if (!bh_strategy_available(strategy)) continue;
            icetStrategy(strategy);
            for (si = 0; si < 6; si++) {
                icetSingleImageStrategy(th_si_strategies[si]);
                snprintf(what, sizeof(what), "%s/%s",
                         bh_strategy_name(strategy),
                         icetGetSingleImageStrategyName());
                bh_frame(&scene, &e, what);
            }
        }
        bh_scene_free(&scene);
        icetDestroyContext(context);
        th_config_end();
    }
    th_config("max image split default");
    icetPutEnv("ICET_MAX_IMAGE_SPLIT", NULL);
    {
        IceTContext context = icetCreateContext(th_comm());
        IceTInt got = -1;
        icetGetIntegerv(ICET_MAX_IMAGE_SPLIT, &got);
        TH_CHECK_INT(got, 500000);
        icetDestroyContext(context);
    }
    th_config_end();
}

static void check_odd_groups(void)
{
    static const double bg[4] = { 0.0, 0.0, 0.0, 0.0 };
    static const int ks[] = { 2, 3, 4, 8 };
    const int ranks = th_size();
    int ntiles, t, r, si, ki, m;
    char what[120];

    if (!bh_strategy_available(ICET_STRATEGY_REDUCE)) return;
    for (ntiles = 1; ntiles <= 3 && ntiles <= ranks; ntiles++) {
        IceTContext context = icetCreateContext(th_comm());
        bh_scene scene;
        bh_expect e;
        int *order = malloc(sizeof(int)*(size_t)ranks);
        th_config("reduce, %d tiles on %d ranks", ntiles, ranks);
        if (order == NULL || !bh_scene_init(&scene, ranks)) {
            TH_CHECK(0, "out of memory");
            free(order);
            icetDestroyContext(context);
            th_config_end();
            continue;
        }
        icetResetTiles();
        for (t = 0; t < ntiles; t++) {
            icetAddTile(13*t, 0, 13, 11, (t*(ranks/ntiles) + 1) % ranks);
        }
        bh_use_mode(ICET_COMPOSITE_MODE_BLEND);
        TH_COLOR(RGBA_UBYTE);
        bh_pixel_projection(&scene);
        for (r = 0; r < ranks; r++) {
            /* Every rank reaches into every tile. */
            bh_default_look(&scene, r, 1);
            bh_set_rect(&scene, r, r % 3, (r*2) % 5, 13*ntiles - r % 4,
                        11 - r % 3, 0.0);
            order[r] = ranks - 1 - r;
        }
        icetCompositeOrder(order);
        icetEnable(ICET_ORDERED_COMPOSITE);
        icetStrategy(ICET_STRATEGY_REDUCE);
        e.mode = ICET_COMPOSITE_MODE_BLEND;
        e.color_format = ICET_IMAGE_COLOR_RGBA_UBYTE;
        e.bg = bg;
        e.correct = 0;
        e.order = order;
        e.ordered = 1;
        for (si = 0; si < 6; si++) {
            IceTEnum strategy = th_si_strategies[si];
            int radix = strategy == ICET_SINGLE_IMAGE_STRATEGY_RADIXK
                     || strategy == ICET_SINGLE_IMAGE_STRATEGY_RADIXKR;
            icetSingleImageStrategy(strategy);
            for (ki = 0; ki < (radix ? 4 : 1); ki++) {
                for (m = 0; m < (radix ? 3 : 1); m++) {
                    if (radix) {
                        icetStateSetInteger(ICET_MAGIC_K, ks[ki]);
                        icetStateSetInteger(ICET_MAX_IMAGE_SPLIT, m*ks[ki]);
                    }
                    snprintf(what, sizeof(what), "%s k %d split %d",
                             icetGetSingleImageStrategyName(),
                             radix ? ks[ki] : 0, radix ? m*ks[ki] : 0);
                    bh_frame(&scene, &e, what);
                }
            }
        }
        bh_scene_free(&scene);
        free(order);
        icetDestroyContext(context);
        th_config_end();
    }
}

int t_bh_split_counts(void)
{
    check_max_split();
    check_odd_groups();
    return th_failures() ? 1 : 0;
}
