/* raycast.h - CPU ray casting of a rank's blocks into a layered image.
 *
 * Emission-absorption, no shading: each sample looks up premultiplied
 * colour and opacity in a transfer function (already corrected for the
 * step), samples are accumulated front to back (in double) into one
 * fragment per block crossed.
 *
 * One global sample grid per ray: sample k sits at t_k = k*step from the
 * ray's start (t_0 = 0 for every ray and every rank), at the float
 * position origin + t_k*dir.  A sample belongs to the block whose half-open
 * box [lo, hi) contains that position, so every sample inside the volume
 * is taken by exactly one block, the same one whichever rank renders, and
 * the ground truth (the whole volume [0, n-1) as one piece) takes exactly
 * the union.  Merging all ranks' fragments by depth and blending them
 * therefore equals the ground truth up to rounding.  A ray stops inside a
 * piece once 1 - alpha < 2^-24 (what remains is below float resolution).
 *
 * Fragment depth: the window depth (camera.h) of the piece's FIRST sample
 * on the ray, which lies within one step behind the geometric entry
 * point.  Samples of different pieces are disjoint, so the fragments of
 * one ray have strictly increasing depths, whichever ranks they come from.
 *
 * Exit depth (`back`): the window depth, computed by the same float
 * operations, of the first sample index past the piece - the first sample
 * of the ray that the piece's half-open box no longer holds - whether or
 * not the march got there (a saturated ray stops early, inactive slabs are
 * skipped).  So a fragment's back is bitwise the front of the fragment of
 * the piece that takes that sample, whichever rank renders it: the two
 * meet exactly (IceT's ICET_IMAGE_DEPTH_FLOAT_INTERVAL blends them at
 * once).  front <= back, both in [0, 1] (clamped as camera.h says); a
 * fragment followed by a piece that gave the ray no opacity, or by no
 * piece, leaves a gap (back < the next front).
 *
 * Layered image (IceT's layered buffers): num_layers = the largest number
 * of the rank's non-empty pieces that any ray crosses (taking at least one
 * sample); colour RGBA float premultiplied at element p*num_layers + l,
 * depth float at p*num_layers + l, exit depth `back` at the same index,
 * pixels p = y*width + x bottom-up.
 * Active fragments first, front to back; empty slots have colour and alpha
 * exactly 0 and depth and back 1.  A fragment whose alpha is 0 is not
 * emitted.
 * A rank with nothing to show gets num_layers = 0 and NULL buffers.
 *
 * Cost: pieces empty under the transfer function are dropped before
 * rendering; every piece has a screen rectangle and rows/pixels outside all
 * rectangles are not traced; inside a piece only the samples within its
 * active box (the cell slabs not empty under the transfer function) are
 * taken - the others have opacity exactly 0, so no bit changes; rows are
 * spread over pthreads.
 */
#ifndef SCENE_RAYCAST_H
#define SCENE_RAYCAST_H

#include "camera.h"
#include "decomposition.h"
#include "volume.h"

#define SCENE_TF_SIZE 256

typedef struct scene_tf {
    float step;                        /* sample spacing it is corrected for */
    float rgba[SCENE_TF_SIZE][4];      /* per sample: premultiplied RGB, alpha */
} scene_tf;

/* Cool-warm colours over density, opacity a hat that is exactly 0 below
 * 0.04 and above 0.96 (both pure fluids invisible); `opacity` is the
 * peak opacity per unit length (voxel), e.g. 0.3.  Returns -1 if step or
 * opacity are out of (0, 16] / (0, 1]. */
int scene_tf_default(scene_tf *tf, float step, float opacity);
/* 1 if every density in [lo, hi] gives alpha 0. */
int scene_tf_range_empty(const scene_tf *tf, float lo, float hi);

/* A convex piece of a rank's domain: owns [lo, hi) per axis, brick holds
 * nodes lo..hi. */
typedef struct scene_piece {
    int block;                         /* block id, -1 for the whole volume */
    int lo[3], hi[3];
    scene_brick brick;
} scene_piece;

typedef struct scene_domain {
    int num_pieces;
    scene_piece *pieces;
} scene_domain;

/* Generates the bricks of rank's blocks (only those).  0, or -1. */
int scene_domain_for_rank(const scene_volume_params *p, const scene_decomp *d,
                          int rank, scene_domain *out);
/* The whole volume as one piece (the ground truth's domain). */
int scene_domain_whole(const scene_volume_params *p, scene_domain *out);
/* The same, generated on `threads` threads (<= 1: one). */
int scene_domain_whole_threads(const scene_volume_params *p, int threads, scene_domain *out);
void scene_domain_free(scene_domain *dom);

/* `back` is NULL or points INTO depth's allocation (depth + slots, the
 * block holding 2*slots floats), so scene_layered_free() never frees it
 * apart: an image built by hand may leave it unset as long as it only
 * reaches functions that ignore it (everything but the ones saying they
 * need it).  scene_layered_alloc() makes the block; images from
 * scene_render_layered, scene_store_read and scene_exr_read_deep have back
 * whenever their source had exit depths. */
typedef struct scene_layered {
    int width, height, num_layers;
    float *color;                      /* width*height*num_layers*4 */
    float *depth;                      /* width*height*num_layers (front) */
    float *back;                       /* width*height*num_layers (exit), or NULL */
} scene_layered;

typedef struct scene_render_stats {
    double seconds;                    /* wall time of the render */
    long long samples;                 /* samples taken */
    long long fragments;               /* fragments emitted */
    int pieces_drawn, pieces_empty;
} scene_render_stats;

/* Renders the domain's pieces as a layered image.  threads <= 0: one per
 * online CPU.  stats may be NULL.  Returns 0, or -1 on bad arguments or no
 * memory (then *out is zeroed). */
int scene_render_layered(const scene_domain *dom, const scene_camera *cam,
                         const scene_tf *tf, int threads, scene_layered *out,
                         scene_render_stats *stats);
void scene_layered_free(scene_layered *img);
/* A zeroed image (colour 0, depths 1) of that size; with_back: with exit
 * depths in depth's block.  num_layers 0 gives NULL buffers.  0, or -1 on
 * bad sizes or no memory (then *img is zeroed). */
int scene_layered_alloc(scene_layered *img, int width, int height, int num_layers,
                        int with_back);
/* Interleaves {front, back} per element into out (float[2*W*H*L], element
 * p*num_layers + l at out[2*(p*num_layers + l)]) - the depth buffer of
 * IceT's ICET_IMAGE_DEPTH_FLOAT_INTERVAL.  -1 if the image has no back. */
int scene_layered_intervals(const scene_layered *img, float *out);

/* Blends each pixel's fragments front to back into one premultiplied RGBA
 * float image (what an application hands to classic compositing); depth
 * (may be NULL) gets the front fragment's depth, 1 where empty. */
void scene_layered_flatten(const scene_layered *img, float *rgba, float *depth);

/* Ground truth: the whole-volume domain rendered and flattened into rgba
 * (width*height*4, premultiplied, no background). */
int scene_render_flat(const scene_domain *dom, const scene_camera *cam,
                      const scene_tf *tf, int threads, float *rgba,
                      float *depth, scene_render_stats *stats);

#endif
