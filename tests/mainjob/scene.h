/* scene.h - the main job's procedural scene and its tiny CPU ray caster.
 *
 * The scene stands on a floor [-1,1] x [-1,1] (z up) cut into a gx x gy
 * grid of equal cells, one cell (a "piece") per rank.  Each piece holds a
 * floor tile, a few opaque spheres and boxes, and a few translucent
 * spheres, all strictly inside its cell with a margin, so pieces never
 * touch.  Equal grid cells are the Voronoi cells of their centres, so
 * sorting pieces by the distance from the eye to the cell centre is a
 * correct visibility order: a ray that meets cell A before cell B started
 * on A's side of their bisector.  Everything is deterministic from the
 * seed and the number of pieces.
 *
 * Pixels: p = y*width + x, y = 0 the BOTTOM row (IceT's order); the ray of
 * pixel (x, y) passes through its centre.  Window depth in [0, 1] is what
 * the projection matrix of scene_matrices() gives (1 = nothing hit).
 */
#ifndef MAINJOB_SCENE_H
#define MAINJOB_SCENE_H

enum { SCENE_SPHERE, SCENE_BOX };

typedef struct scene_object {
    int kind;               /* SCENE_SPHERE or SCENE_BOX */
    int translucent;        /* spheres only */
    double centre[3];       /* sphere */
    double radius;
    double lo[3], hi[3];    /* box; for spheres the bounding box */
    double albedo[3];
    double density;         /* translucent: alpha = 1 - exp(-density*chord) */
} scene_object;

typedef struct scene {
    int num_pieces, grid[2];
    int num_objects;
    scene_object *objects;  /* grouped by piece, piece 0 first */
    int *first;             /* objects of piece p: first[p] .. first[p+1]-1 */
} scene;

typedef struct scene_camera {
    int width, height;
    double eye[3], forward[3], right[3], up[3];
    double tan_x, tan_y;    /* half extents of the view at distance 1 */
    double near_dist, far_dist;
} scene_camera;

/* Which surfaces a render produces. */
enum {
    SCENE_PASS_OPAQUE,      /* opaque objects only, colour + depth */
    SCENE_PASS_BLEND        /* everything, premultiplied, no depth */
};

/* Returns 0, or -1 (after printing why) when out of memory. */
int scene_build(scene *s, int num_pieces, unsigned seed);
void scene_free(scene *s);

void scene_camera_init(scene_camera *cam, int width, int height);
/* Column-major 4x4 matrices matching the camera's rays and depths. */
void scene_matrices(const scene_camera *cam, double projection[16],
                    double modelview[16]);

/* Bounding box (x_min, x_max, y_min, y_max, z_min, z_max) of what piece p
 * draws in `pass`. */
void scene_piece_bounds(const scene *s, int piece, int pass, double box[6]);
/* Distance from the eye to the centre of piece p's cell. */
double scene_piece_distance(const scene *s, const scene_camera *cam,
                            int piece);
/* Pieces front-most first (what icetCompositeOrder takes). */
void scene_visibility_order(const scene *s, const scene_camera *cam,
                            int *order);

/* Renders piece `piece` (or the whole scene for -1) into full-size
 * buffers.  float_colour selects RGBA float (else RGBA bytes, rounded to
 * nearest); depth may be NULL and is ignored by the blend pass.  Misses
 * get colour 0 and depth 1.  Returns 0, or -1 when out of memory. */
int scene_render(const scene *s, const scene_camera *cam, int piece,
                 int pass, int float_colour, void *colour, float *depth);

#endif
