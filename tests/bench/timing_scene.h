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
 * ones empty (colour 0, depth 1).  0, or -1 (no memory, bad count). */
int ts_pad_layers(const scene_layered *in, int num_layers, scene_layered *out);

/* Converts a float layered image to RGBA bytes (rounded to nearest) with
 * num_layers >= in->num_layers slots per pixel, dropping fragments whose
 * alpha rounds to 0 and moving the later ones of that pixel forward (IceT
 * stops reading a pixel at its first empty fragment).  color gets
 * w*h*num_layers*4 bytes, depth w*h*num_layers floats (caller frees both;
 * NULL when num_layers is 0); returns 0, or -1 (no memory, bad count). */
int ts_layered_to_ubyte(const scene_layered *in, int num_layers,
                        unsigned char **color, float **depth);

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
