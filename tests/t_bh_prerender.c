/* ranks: 1 2 3 4 5 7 8 */
/* t_bh_prerender.c - icetCompositeImage on tiled displays.
 *
 * Every rank hands over buffers of the global viewport holding its own
 * colour and depth inside a random valid-pixels viewport and garbage
 * (nearest depth) outside it; 1..3 x 1..3 tiles (no more than ranks),
 * display origin not at 0,0, every strategy.  Each display rank must get
 * for every pixel the nearest rank whose viewport holds it, else the
 * background.  With bounds and matrices given too, only pixels inside
 * both the viewport and the projected bounds may count.
 */

#include "bh_scene.h"
#include "harness.h"

#include <IceT.h>

#include <stdio.h>
#include <stdlib.h>

static void fill_buffers(const bh_scene *s, const int *vp, unsigned char *color,
                         float *depth)
{
    const bh_geometry *g = &s->geom[th_rank()];
    int w = s->global[2], h = s->global[3];
    int x, y, k;
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            size_t p = (size_t)y*(size_t)w + (size_t)x;
            int in = x >= vp[0] && x < vp[0] + vp[2]
                  && y >= vp[1] && y < vp[1] + vp[3];
            for (k = 0; k < 4; k++) {
                color[4*p + k] = in ? ref_to_ubyte(g->color[k])
                                    : (k == 1 ? 0 : 255);
            }
            depth[p] = in ? (float)g->depth : 0.0f;
        }
    }
}

static void run(th_rng *rng, int nx, int ny, int with_bounds)
{
    static const double bg[4] = { 1.0, 1.0, 1.0, 1.0 };
    static const float bgf[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    const int ranks = th_size(), rank = th_rank();
    IceTContext context = icetCreateContext(th_comm());
    bh_scene scene;
    bh_expect e;
    unsigned char *color = NULL;
    float *depth = NULL;
    int i, j, r, s, frame;
    char what[120];

    if (!bh_scene_init(&scene, ranks)) {
        TH_CHECK(0, "out of memory");
        icetDestroyContext(context);
        return;
    }
    icetResetTiles();
    {
        int tw = th_rng_range(rng, 1, 37), th = th_rng_range(rng, 1, 23);
        for (j = 0; j < ny; j++) {
            for (i = 0; i < nx; i++) {
                icetAddTile(5 + i*tw, 3 + j*th, tw, th, (j*nx + i) % ranks);
            }
        }
    }
    bh_use_mode(ICET_COMPOSITE_MODE_Z_BUFFER);
    bh_pixel_projection(&scene);
    bh_scene_project(&scene);
    color = malloc(4*(size_t)scene.global[2]*(size_t)scene.global[3]);
    depth = malloc(sizeof(float)*(size_t)scene.global[2]
                   *(size_t)scene.global[3]);
    if (color == NULL || depth == NULL) {
        TH_CHECK(0, "out of memory");
        goto done;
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
        icetSingleImageStrategy(th_si_strategies[th_rng_range(rng, 0, 5)]);
        for (frame = 0; frame < 2; frame++) {
            int vp[4], tile[4];
            IceTImage image;
            /* The same draws on every rank keep the random streams in
             * step; each rank keeps its own row. */
            for (r = 0; r < ranks; r++) {
                bh_geometry *g = &scene.geom[r];
                int v[4], b[4];
                v[0] = th_rng_range(rng, 0, scene.global[2] - 1);
                v[1] = th_rng_range(rng, 0, scene.global[3] - 1);
                v[2] = th_rng_range(rng, 0, scene.global[2] - v[0]);
                v[3] = th_rng_range(rng, 0, scene.global[3] - v[1]);
                b[0] = th_rng_range(rng, 0, scene.global[2] - 1);
                b[1] = th_rng_range(rng, 0, scene.global[3] - 1);
                b[2] = th_rng_range(rng, 1, scene.global[2] - b[0]);
                b[3] = th_rng_range(rng, 1, scene.global[3] - b[1]);
                bh_default_look(&scene, r, 0);
                bh_set_rect(&scene, r, scene.global[0] + v[0],
                            scene.global[1] + v[1],
                            scene.global[0] + v[0] + v[2],
                            scene.global[1] + v[1] + v[3], 0.0);
                g->has_bounds = with_bounds;
                g->clipped = with_bounds;
                g->clip[0] = scene.global[0] + b[0];
                g->clip[1] = scene.global[1] + b[1];
                g->clip[2] = b[2];
                g->clip[3] = b[3];
                /* Bounds a quarter pixel inside the clip rectangle. */
                g->box[0] = g->clip[0] + 0.25;
                g->box[1] = g->clip[0] + g->clip[2] - 0.25;
                g->box[2] = g->clip[1] + 0.25;
                g->box[3] = g->clip[1] + g->clip[3] - 0.25;
                if (r == rank) {
                    for (i = 0; i < 4; i++) vp[i] = v[i];
                }
            }
            bh_scene_project(&scene);
            bh_scene_use(&scene);
            fill_buffers(&scene, vp, color, depth);
            snprintf(what, sizeof(what), "%s frame %d",
                     bh_strategy_name(bh_strategies[s]), frame);
            image = icetCompositeImage(color, depth, vp,
                                       with_bounds ? scene.projection : NULL,
                                       with_bounds ? scene.modelview : NULL,
                                       bgf);
            TH_CHECK_NO_ICET_ERROR();
            if (bh_my_tile(tile) >= 0) {
                bh_check_image(&scene, &e, tile, image, what);
            }
        }
    }
done:
    free(color);
    free(depth);
    bh_scene_free(&scene);
    icetDestroyContext(context);
}

int t_bh_prerender(void)
{
    const int ranks = th_size();
    th_rng rng;
    int nx, ny, b;
    th_rng_seed(&rng, 4242ull + (unsigned long long)ranks);
    for (ny = 1; ny <= 3; ny++) {
        for (nx = 1; nx <= 3; nx++) {
            if (nx*ny > ranks) continue;
            for (b = 0; b < 2; b++) {
                th_config("pre-rendered %dx%d tiles%s", nx, ny,
                          b ? ", bounds" : "");
                run(&rng, nx, ny, b);
                th_config_end();
            }
        }
    }
    return th_failures() ? 1 : 0;
}
