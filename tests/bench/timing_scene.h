/* timing_scene.h - what layered_timing needs from the scene beyond
 * apps/scene: a block grid per (ranks, blocks per rank), layered images
 * padded with empty layers or converted to bytes, a narrowed transfer
 * function, fragment counts.  No IceT here. */
#ifndef TIMING_SCENE_H
#define TIMING_SCENE_H

#include <stddef.h>

#include "raycast.h"

/* Block counts Bx x By x Bz with Bx*By*Bz = ranks*blocks_per_rank such
 * that the diagonal assignment gives every rank exactly blocks_per_rank
 * blocks, each block at least 2 cells thick; the most cubic such grid,
 * then the one with the fewest cuts along z (the mixing layer lies across
 * z, so z cuts make empty blocks).  Returns 0, or -1 if none exists. */
int ts_choose_grid(int ranks, int blocks_per_rank, const int vol_dim[3],
                   int grid[3]);

/* out = in with num_layers >= in->num_layers slots per pixel, the extra
 * ones empty (colour 0, depth 1).  When in has exit depths (in->back) out
 * has them too (scene_layered_alloc's block; empty slots 1).  0, or -1
 * (no memory, bad count). */
int ts_pad_layers(const scene_layered *in, int num_layers, scene_layered *out);

/* Converts a float layered image to RGBA bytes (rounded to nearest) with
 * num_layers >= in->num_layers slots per pixel, dropping fragments whose
 * alpha rounds to 0 and moving the later ones of that pixel forward (IceT
 * stops reading a pixel at its first empty fragment).  color gets
 * w*h*num_layers*4 bytes; depth (when not NULL) w*h*num_layers floats, the
 * front depths; intervals (when not NULL) 2*w*h*num_layers floats, the
 * {front, back} pairs of ICET_IMAGE_DEPTH_FLOAT_INTERVAL (needs in->back).
 * Empty slots: colour 0, depths 1.  A dropped fragment takes its interval
 * with it, so its neighbours no longer meet there (a gap).  Caller frees
 * all three; NULL when num_layers is 0.  Returns 0, or -1 (no memory, bad
 * count, intervals asked of an image without back). */
int ts_layered_to_ubyte(const scene_layered *in, int num_layers,
                        unsigned char **color, float **depth, float **intervals);

/* The exact composite of all ranks' fragments, per pixel, for the accuracy
 * bound (doc/layered.md, "Early blending"): every fragment of the pixel
 * over all ranks sorted by front depth (stable) and blended front to back
 * in double over a transparent background.  `offset` (pixels + 1 entries)
 * and `frag` (5 floats a fragment: r g b a front, premultiplied, pixel p's
 * at offset[p]..offset[p+1]) hold them all; frag is sorted in place.
 * ubyte != 0: each fragment is first converted as ts_layered_to_ubyte does
 * (bytes rounded to nearest, dropped when alpha rounds to 0) and widened
 * as v/255.  rgba gets 4 doubles a pixel, count the fragments blended. */
void ts_exact_composite(const size_t *offset, float *frag, size_t pixels,
                        int ubyte, double *rgba, int *count);

/* RGBA float to RGBA bytes, rounded to nearest and clamped. */
void ts_rgba_to_ubyte(const float *rgba, size_t pixels, unsigned char *out);

/* Active fragments (alpha != 0, up to a pixel's first empty slot) and
 * pixels with at least one. */
void ts_count_fragments(const scene_layered *img, long long *fragments,
                        long long *pixels);

/* Zeroes the transfer function outside densities [lo, hi] (fewer visible
 * samples, so fewer fragments and more empty blocks). */
void ts_tf_band(scene_tf *tf, float lo, float hi);

#endif
