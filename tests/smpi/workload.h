/* workload.h - a decomposed volume for compositing at scale, without
 * the volume's data.
 *
 * The volume (vol^3 nodes, geometry only) is cut into P*B blocks on the
 * most cubic grid, dealt to P ranks by the scene library's RANDOM
 * assignment (apps/scene/decomposition.h: balanced, B blocks a rank, face
 * contacts avoided), so a rank's domain is B scattered boxes.  The camera
 * is the scene's orbit camera (apps/scene/camera.h).  Every block is a
 * homogeneous absorbing box: the ray of pixel (x, y) that crosses block b
 * over a chord of length s gives one fragment of alpha 1 - exp(-sigma_b s)
 * and premultiplied colour alpha * rgb_b (sigma_b and rgb_b hashed from b),
 * at the window depth of its entry point.  So, as with the ray caster,
 * every block a ray crosses adds one fragment, fragments of one ray have
 * strictly increasing depths, and with more ranks every block and so every
 * rank's footprint shrinks while the pixel's fragment count grows with
 * the grid.  (The ray caster's transfer function leaves some blocks
 * empty; here none is, so this is the fuller case.)
 *
 * A rank's image: IceT's layered buffers over the whole image (colour
 * RGBA float at p*L + l, depth float), plus the classic pre-blended RGBA
 * float image; they read as zero-initialised whole-image buffers, but only
 * the pages holding pixels the rank's blocks cover are the rank's own
 * memory (copy-on-write mappings of one shared file of zeros; unwritten
 * pages read as zero = empty fragments), and the
 * rank passes the bounding rectangle of its blocks as IceT's valid-pixels
 * viewport, so IceT reads nothing else.  Memory a rank holds is therefore
 * what it covers.
 */
#ifndef SMPI_WORKLOAD_H
#define SMPI_WORKLOAD_H

#include <stddef.h>
#include <stdint.h>

#include "camera.h"
#include "decomposition.h"

typedef struct wl_params {
    int width, height;          /* image */
    int vol;                    /* nodes per axis */
    int blocks_per_rank;        /* B */
    double azimuth, elevation, distance, zoom;
    uint64_t seed;
    int deal;                   /* scene_assign: RANDOM (default) or another */
} wl_params;

typedef struct wl_scene {
    wl_params p;
    int ranks;
    int grid[3];
    scene_decomp decomp;
    scene_camera cam;
    int *rects;                 /* every block's rectangle, built by the
                                   first reference call (rank 0 only) */
} wl_scene;

/* owner == NULL: deals the blocks (RANDOM; the costly part at thousands of
 * blocks, so one rank does it and hands decomp.owner to the others, who
 * pass it here).  0, or -1 (no grid with >= 2 cells a block per axis, bad
 * arguments, no memory). */
int wl_scene_create(const wl_params *p, int ranks, const int *owner, wl_scene *s);
void wl_scene_free(wl_scene *s);

/* Pixel rectangle [x0, x1) x [y0, y1) holding every pixel whose ray may
 * cross block b (clipped to the image; empty if x1 <= x0). */
void wl_block_rect(const wl_scene *s, int b, int rect[4]);

/* The fragment of block b at pixel (x, y): 1 and its colour and depth, or
 * 0 if the ray misses the block (or crosses it over no length at float
 * depth resolution).  back (may be NULL) gets the depth where
 * the ray leaves the block: computed as the neighbour behind computes its
 * entry (the same face, the same operations), so the two are equal bit
 * for bit and early blending joins them. */
int wl_block_fragment(const wl_scene *s, int b, int x, int y, float rgba[4],
                      float *depth, float *back);

/* Distance from the eye to the centroid of rank's blocks (classic
 * compositing orders ranks by it, nearest first). */
double wl_rank_distance(const wl_scene *s, int rank);

typedef struct wl_image {
    int viewport[4];            /* x, y, w, h: the blocks' bounding rectangle */
    int layers;                 /* L, 0 if nothing visible */
    float *color, *depth;       /* layered (whole image; NULL if L = 0) */
    float *interval;            /* the same fragments' {front, back}
                                   (DEPTH_FLOAT_INTERVAL; NULL if L = 0) */
    float *flat;                /* classic pre-blended RGBA (whole image) */
    size_t color_bytes, depth_bytes, flat_bytes;   /* mapped sizes */
    size_t interval_bytes;
    long long fragments, active_pixels;
} wl_image;

/* Renders rank's blocks.  0, or -1 (no memory). */
/* The buffers are private mappings of a file of zeros shared by the
 * process's ranks (workload.c says why); once every rank has rendered, the
 * file's name is removed (the mappings stay; removing it twice is harmless). */
void wl_zero_file_release(void);
int wl_render_rank(const wl_scene *s, int rank, wl_image *img);
void wl_image_free(wl_image *img);

/* Serial references at one pixel, in double, from every block:
 * layered: all fragments sorted by depth (ties by colour bytes, as the
 * library), blended back to front over bg; n gets the fragment count.
 * classic: every rank's pre-blend (rounded to float, as a rank hands it
 * over) blended front to back in `order` (ranks, nearest first), over bg. */
void wl_reference_layered(const wl_scene *s, int x, int y, const float bg[4],
                          double out[4], int *n);
void wl_reference_classic(const wl_scene *s, const int *order, int x, int y,
                          const float bg[4], double out[4]);

#endif
