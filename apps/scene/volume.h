/* volume.h - a procedural Rayleigh-Taylor-like density volume.
 *
 * Heavy fluid (density 1) sits over light fluid (density 0) along +z.  The
 * interface between them is displaced by a random multi-mode spectrum of
 * horizontal waves, shaped so that falling spikes are narrow and deep and
 * rising bubbles broad; a second, finer 3D spectrum stirs a mixing layer
 * around it.  Everything outside the mixing layer is exactly 0 or exactly
 * 1, so blocks there are empty under a transfer function that hides both
 * pure fluids.
 *
 * Grid: nx*ny*nz nodes, node (i,j,k) at continuous coordinate (i,j,k);
 * data x fastest.  A value depends only on the seed, the volume size and
 * the node's global index, never on the region asked for, so bricks cut
 * from it agree bitwise on shared faces whoever generates them.
 */
#ifndef SCENE_VOLUME_H
#define SCENE_VOLUME_H

#include <stddef.h>
#include <stdint.h>

typedef struct scene_volume_params {
    int dim[3];        /* nodes per axis, each >= 2 */
    uint64_t seed;
    float mix_width;   /* mixing layer thickness as a fraction of the height, in (0, 1] */
    int modes_2d;      /* waves of the interface spectrum, 1..256 */
    int modes_3d;      /* waves of the mixing spectrum, 0..256 */
} scene_volume_params;

/* 256^3 nodes, seed 1, mixing layer 0.6 of the height, 32 + 48 modes. */
void scene_volume_params_default(scene_volume_params *p);

/* A box of nodes with its samples. */
typedef struct scene_brick {
    int lo[3];         /* global index of the first node */
    int dim[3];        /* nodes per axis */
    float *data;       /* dim[0]*dim[1]*dim[2] values, x fastest */
    float min, max;    /* range of data */
} scene_brick;

/* Generates nodes lo .. lo+dim-1 (inclusive box) of the volume into *out
 * (which owns the data afterwards).  Returns 0, or -1 on bad arguments or
 * when memory runs out (then *out is zeroed). */
int scene_volume_generate(const scene_volume_params *p, const int lo[3],
                          const int dim[3], scene_brick *out);
/* The same box generated as `threads` z slabs at once (bitwise the same
 * result; needs twice the memory while it joins them). */
int scene_volume_generate_threads(const scene_volume_params *p, const int lo[3],
                                  const int dim[3], int threads, scene_brick *out);
void scene_brick_free(scene_brick *b);

/* FNV-1a 64 over the data bytes and the box: equal bricks, equal sums. */
uint64_t scene_brick_checksum(const scene_brick *b);

/* Checks params; returns 0 if usable. */
int scene_volume_params_check(const scene_volume_params *p);

#endif
