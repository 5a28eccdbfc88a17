/* decomposition.h - the volume cut into Bx x By x Bz cuboid blocks dealt
 * to ranks.
 *
 * The cells (n-1 per axis between n nodes) are split as evenly as
 * possible; block b = ix + Bx*(iy + By*iz) owns the continuous coordinates
 * [lo, hi) on every axis (half-open, so every point of the volume has one
 * owner) and needs the nodes lo..hi inclusive for trilinear sampling.
 *
 * Assignments:
 *  DIAGONAL     owner = (ix + iy + iz) mod P.  Face neighbours always differ
 *               (for P >= 2), so a rank's blocks touch at edges at most and
 *               its domain is non-convex whenever it has two blocks.
 *  RANDOM       seeded: blocks in shuffled order, each to the least loaded
 *               rank that owns the fewest of its face neighbours, then
 *               owner swaps while they remove face contacts (loads differ
 *               by at most one; contacts are rare, not impossible).
 *  ROUND_ROBIN  owner = b mod P: blocks face to face along y/z (for
 *               comparison; what to avoid).
 *  SLABS        owner = ix*P/Bx: one box per rank when Bx >= P (convex,
 *               where classic ordered compositing is exact).
 */
#ifndef SCENE_DECOMPOSITION_H
#define SCENE_DECOMPOSITION_H

#include <stdint.h>

typedef enum scene_assign {
    SCENE_ASSIGN_DIAGONAL = 0,
    SCENE_ASSIGN_RANDOM,
    SCENE_ASSIGN_ROUND_ROBIN,
    SCENE_ASSIGN_SLABS
} scene_assign;

typedef struct scene_decomp {
    int vol_dim[3];      /* nodes per axis */
    int nblocks[3];      /* Bx, By, Bz */
    int num_blocks;
    int num_ranks;
    int *cut[3];         /* cut[a][0..nblocks[a]]: node index of block faces */
    int *owner;          /* owner[b], b = ix + Bx*(iy + By*iz) */
} scene_decomp;

/* 0 on success; -1 on bad arguments (every block needs >= 1 cell per
 * axis, num_ranks >= 1) or no memory, then *d is zeroed. */
int scene_decomp_create(const int vol_dim[3], const int nblocks[3],
                        int num_ranks, scene_assign assign, uint64_t seed,
                        scene_decomp *d);
void scene_decomp_free(scene_decomp *d);

/* Parses "diagonal", "random", "roundrobin" (or "round_robin"), "slabs";
 * returns -1 if unknown. */
int scene_assign_parse(const char *name, scene_assign *out);
const char *scene_assign_name(scene_assign a);

/* Block b's node box: owns [lo, hi) per axis, needs nodes lo..hi. */
void scene_decomp_block_box(const scene_decomp *d, int b, int lo[3], int hi[3]);
/* Writes the ids of rank's blocks (ascending) to blocks (room for
 * num_blocks, may be NULL); returns their count. */
int scene_decomp_rank_blocks(const scene_decomp *d, int rank, int *blocks);
/* Volume-weighted centroid of rank's blocks in node coordinates; the
 * volume centre if it has none. */
void scene_decomp_rank_centroid(const scene_decomp *d, int rank, double c[3]);
/* Bounding box (node coordinates) of rank's blocks, for icetBoundingBoxd;
 * returns 0 if the rank has no blocks (lo/hi untouched). */
int scene_decomp_rank_bounds(const scene_decomp *d, int rank, double lo[3], double hi[3]);
/* Face-adjacent block pairs with the same owner (rank < 0: any owner, else
 * only that rank's). */
int scene_decomp_face_contacts(const scene_decomp *d, int rank);

#endif
