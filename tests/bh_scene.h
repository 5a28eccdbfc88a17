/* bh_scene.h - a small scene for the frame-level behaviour tests
 * (t_bh_*.c): every rank owns a few flat quads of one colour and depth,
 * drawn by a draw callback that works out, from the projection IceT
 * hands it, which global display pixel each pixel of its render image is,
 * and colours it if the pixel centre lies inside one of the rank's
 * projected quads.  The serial reference evaluates the same coverage
 * test on global pixels, so library and reference agree pixel for pixel
 * exactly when IceT places every tile and window correctly.
 *
 * Outside the readback viewport the callback paints garbage (nearest
 * depth, opaque magenta): pixels IceT did not ask for must never reach a
 * result.
 */

#ifndef ICET_TEST_BH_SCENE_H
#define ICET_TEST_BH_SCENE_H

#include <IceT.h>

#include "reference.h"

#define BH_MAX_QUADS 3

typedef struct {
    int num_quads;
    double quad[BH_MAX_QUADS][4][3];   /* object space, convex, in order */
    double color[4];                   /* premultiplied */
    double depth;                      /* written depth, in (0, 1) */
    int has_bounds;                    /* else no bounds: whole display */
    double box[6];                     /* x0 x1 y0 y1 z0 z1, object space */
    int leader;                        /* replication group's first rank */
    /* Drawn geometry reaching beyond the bounds: only the pixels inside
     * clip (x, y, w, h; what the bounds project to) may show. */
    int clipped;
    int clip[4];
} bh_geometry;

typedef struct {
    int nranks;
    bh_geometry *geom;                 /* nranks entries */
    IceTDouble projection[16], modelview[16];
    int global[4];                     /* global viewport, from IceT */
    int garbage;                       /* paint outside the readback */
    /* Filled by bh_scene_project: quads in global pixel coordinates. */
    double (*poly)[BH_MAX_QUADS][4][2];
    IceTDouble inverse_projection[16];
    /* What this rank's callback saw since bh_scene_reset_calls. */
    int calls;
    int bad_calls;                     /* wrong modelview or viewport */
    int empty_readbacks;               /* readback of width or height 0 */
    long long readback_pixels;
} bh_scene;

/* Every rank: an empty scene with identity matrices and no quads. */
int bh_scene_init(bh_scene *s, int nranks);
void bh_scene_free(bh_scene *s);

/* Orthographic projection with identity modelview mapping global pixel
 * coordinates (z in -1000..1000) onto global NDC. */
void bh_pixel_projection(bh_scene *s);
/* Rank r gets an axis-aligned rectangle in pixel coordinates (as object
 * coordinates), with bounds equal to it; colour and depth from r. */
void bh_set_rect(bh_scene *s, int r, double x0, double y0, double x1,
                 double y1, double z);
/* A colour and depth for rank r: distinct depths, k/255 colours;
 * translucent (alpha 0.5) for blending. */
void bh_default_look(bh_scene *s, int r, int blend);

/* Reads the global viewport and projects every quad.  Call after the
 * tiles and matrices are final. */
void bh_scene_project(bh_scene *s);
/* Gives this rank's bounds to IceT and makes s the scene the callback
 * draws. */
void bh_scene_use(bh_scene *s);
void bh_scene_reset_calls(bh_scene *s);

/* Does global pixel (x, y) show rank r's geometry?  bh_drawn: does the
 * callback paint it (ignores the clip)? */
int bh_covered(const bh_scene *s, int r, int x, int y);
int bh_drawn(const bh_scene *s, int r, int x, int y);

/* The draw callback (set with icetDrawCallback). */
void bh_draw(const IceTDouble *projection, const IceTDouble *modelview,
             const IceTFloat *background, const IceTInt *readback,
             IceTImage result);

typedef struct {
    IceTEnum mode;                 /* composite mode */
    IceTEnum color_format;
    const double *bg;              /* requested background */
    int correct;                   /* ICET_CORRECT_COLORED_BACKGROUND */
    const int *order;              /* front first; NULL: rank order */
    int ordered;                   /* blend order is known (else pixels
                                      covered by several ranks are not
                                      compared) */
} bh_expect;

/* Reference image of a tile (x, y, w, h of the global display). */
int bh_expected(const bh_scene *s, const bh_expect *e, const int *tile,
                ref_image *out, unsigned char *ambiguous);
/* Compares the image a display rank got with the reference; records a
 * failure (with `what`) if it differs.  Returns 1 if equal. */
int bh_check_image(const bh_scene *s, const bh_expect *e, const int *tile,
                   IceTImage image, const char *what);
/* The same for pixels offset .. offset+num-1 of the tile only. */
int bh_check_slice(const bh_scene *s, const bh_expect *e, const int *tile,
                   IceTImage image, int offset, int num, const char *what);

/* Formats for a mode: Z_BUFFER with RGBA_UBYTE and DEPTH_FLOAT, BLEND
 * with RGBA_FLOAT and no depth. */
void bh_use_mode(IceTEnum mode);
/* Projects the scene, gives IceT the bounds and callback, draws a frame
 * with the scene's matrices and e->bg, and checks the error state and
 * (display ranks) the image; without ICET_COLLECT_IMAGES every rank's
 * valid slice.  Returns 1 if all is well on this rank.  Collective. */
int bh_frame(bh_scene *s, const bh_expect *e, const char *what);

/* The multi-tile strategies, whether or not implemented yet. */
extern const IceTEnum bh_strategies[5];
/* icetStrategyValid(s), printing a note on rank 0 the first time a
 * strategy is missing. */
int bh_strategy_available(IceTEnum strategy);
const char *bh_strategy_name(IceTEnum strategy);

/* The tile this rank displays (-1 if none) and its viewport. */
int bh_my_tile(int *viewport);

#endif /* ICET_TEST_BH_SCENE_H */
