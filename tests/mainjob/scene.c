/* scene.c - builds the main job's scene and ray-casts it (see scene.h). */

#include "scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FLOOR_Z   (-0.04)
#define CEILING_Z 0.70
#define TARGET_Z  0.20

/* Camera placement: azimuth and elevation in degrees, distance from the
 * target, vertical field of view. */
#define CAM_AZIMUTH   (-58.0)
#define CAM_ELEVATION 36.0
#define CAM_DISTANCE  3.6
#define CAM_FOV_Y     40.0

static const double light_dir[3] = { -0.371, -0.557, 0.743 };  /* unit */

/* ---- small vector helpers ---------------------------------------------- */

static double dot3(const double *a, const double *b)
{
    return a[0]*b[0] + a[1]*b[1] + a[2]*b[2];
}

static void normalize3(double *v)
{
    double n = sqrt(dot3(v, v));
    v[0] /= n; v[1] /= n; v[2] /= n;
}

static void cross3(const double *a, const double *b, double *out)
{
    out[0] = a[1]*b[2] - a[2]*b[1];
    out[1] = a[2]*b[0] - a[0]*b[2];
    out[2] = a[0]*b[1] - a[1]*b[0];
}

/* ---- scene generation ------------------------------------------------ */

/* 64-bit LCG, top 53 bits as a double in [0, 1). */
static double next_uniform(unsigned long long *state)
{
    *state = *state*6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11)/9007199254740992.0;
}

static double uniform_in(unsigned long long *state, double lo, double hi)
{
    return lo + (hi - lo)*next_uniform(state);
}

static void pick_colour(unsigned long long *state, double *albedo)
{
    static const double palette[8][3] = {
        {0.92, 0.30, 0.22}, {0.22, 0.55, 0.92}, {0.30, 0.78, 0.38},
        {0.96, 0.76, 0.20}, {0.66, 0.38, 0.88}, {0.15, 0.75, 0.78},
        {0.95, 0.52, 0.72}, {0.90, 0.55, 0.18}};
    int k = (int)(8.0*next_uniform(state));
    int c;
    for (c = 0; c < 3; ++c) {
        double v = palette[k & 7][c] + uniform_in(state, -0.06, 0.06);
        albedo[c] = v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
    }
}

static void set_sphere(scene_object *o, const double *centre, double radius)
{
    int c;
    o->kind = SCENE_SPHERE;
    o->radius = radius;
    for (c = 0; c < 3; ++c) {
        o->centre[c] = centre[c];
        o->lo[c] = centre[c] - radius;
        o->hi[c] = centre[c] + radius;
    }
}

/* Cell of piece p: [x0, x1] x [y0, y1]. */
static void cell_of(const scene *s, int piece, double *x0, double *x1,
                    double *y0, double *y1)
{
    int ix = piece % s->grid[0], iy = piece / s->grid[0];
    *x0 = -1.0 + 2.0*ix/s->grid[0];
    *x1 = -1.0 + 2.0*(ix + 1)/s->grid[0];
    *y0 = -1.0 + 2.0*iy/s->grid[1];
    *y1 = -1.0 + 2.0*(iy + 1)/s->grid[1];
}

/* Fills piece p's objects from objects[0]; returns how many. */
static int build_piece(const scene *s, int piece, unsigned seed,
                       scene_object *objects)
{
    unsigned long long state = 0x2545F4914F6CDD1DULL*(seed + 1ULL)
                             + 0x9E3779B97F4A7C15ULL*(unsigned)(piece + 1);
    double x0, x1, y0, y1, cs, m;
    int n = 0, count, i, c;

    cell_of(s, piece, &x0, &x1, &y0, &y1);
    cs = fmin(fmin(x1 - x0, y1 - y0), 1.0);
    m = 0.05*cs;                 /* gap to the cell wall */
    for (i = 0; i < 4; ++i) next_uniform(&state);

    /* Floor tile, checkered by cell. */
    {
        scene_object *o = &objects[n++];
        int dark = (piece % s->grid[0] + piece / s->grid[0]) % 2;
        memset(o, 0, sizeof(*o));
        o->kind = SCENE_BOX;
        o->lo[0] = x0 + m; o->hi[0] = x1 - m;
        o->lo[1] = y0 + m; o->hi[1] = y1 - m;
        o->lo[2] = FLOOR_Z; o->hi[2] = 0.0;
        for (c = 0; c < 3; ++c) o->albedo[c] = dark ? 0.45 : 0.72;
        o->albedo[2] += 0.06;
    }

    count = 3 + (int)(3.0*next_uniform(&state));
    for (i = 0; i < count; ++i) {
        scene_object *o = &objects[n++];
        double size = cs*uniform_in(&state, 0.10, 0.20);
        memset(o, 0, sizeof(*o));
        if (next_uniform(&state) < 0.5) {
            double centre[3];
            centre[0] = uniform_in(&state, x0 + m + size, x1 - m - size);
            centre[1] = uniform_in(&state, y0 + m + size, y1 - m - size);
            centre[2] = size + uniform_in(&state, 0.0, 0.12);
            set_sphere(o, centre, size);
        } else {
            double hx = size*uniform_in(&state, 0.6, 1.2);
            double hy = size*uniform_in(&state, 0.6, 1.2);
            double hz = size*uniform_in(&state, 0.8, 1.8);
            double cx = uniform_in(&state, x0 + m + hx, x1 - m - hx);
            double cy = uniform_in(&state, y0 + m + hy, y1 - m - hy);
            o->kind = SCENE_BOX;
            o->lo[0] = cx - hx; o->hi[0] = cx + hx;
            o->lo[1] = cy - hy; o->hi[1] = cy + hy;
            o->lo[2] = 0.0;     o->hi[2] = fmin(2.0*hz, CEILING_Z);
        }
        pick_colour(&state, o->albedo);
    }

    count = 2 + (int)(2.0*next_uniform(&state));
    for (i = 0; i < count; ++i) {
        scene_object *o = &objects[n++];
        double r = cs*uniform_in(&state, 0.14, 0.24), centre[3];
        memset(o, 0, sizeof(*o));
        centre[0] = uniform_in(&state, x0 + m + r, x1 - m - r);
        centre[1] = uniform_in(&state, y0 + m + r, y1 - m - r);
        centre[2] = uniform_in(&state, r + 0.02, CEILING_Z - r);
        set_sphere(o, centre, r);
        o->translucent = 1;
        /* Alpha through the centre between about 0.55 and 0.8. */
        o->density = uniform_in(&state, 0.8, 1.7)/(2.0*r);
        pick_colour(&state, o->albedo);
    }
    return n;
}

/* Most objects a piece can have: tile + 5 opaque + 3 translucent. */
#define MAX_PIECE_OBJECTS 9

int scene_build(scene *s, int num_pieces, unsigned seed)
{
    int d, p, n = 0;

    memset(s, 0, sizeof(*s));
    s->num_pieces = num_pieces;
    /* The most square gx x gy grid with gx >= gy. */
    for (d = 1; d*d <= num_pieces; ++d) {
        if (num_pieces % d == 0) s->grid[1] = d;
    }
    s->grid[0] = num_pieces/s->grid[1];
    s->objects = malloc((size_t)num_pieces*MAX_PIECE_OBJECTS*sizeof(scene_object));
    s->first = malloc(((size_t)num_pieces + 1)*sizeof(int));
    if (s->objects == NULL || s->first == NULL) {
        fprintf(stderr, "scene: out of memory\n");
        scene_free(s);
        return -1;
    }
    for (p = 0; p < num_pieces; ++p) {
        s->first[p] = n;
        n += build_piece(s, p, seed, s->objects + n);
    }
    s->first[num_pieces] = n;
    s->num_objects = n;
    return 0;
}

void scene_free(scene *s)
{
    free(s->objects);
    free(s->first);
    s->objects = NULL;
    s->first = NULL;
}

/* ---- camera ------------------------------------------------------------ */

void scene_camera_init(scene_camera *cam, int width, int height)
{
    const double deg = 3.14159265358979323846/180.0;
    const double target[3] = { 0.0, 0.0, TARGET_Z };
    const double world_up[3] = { 0.0, 0.0, 1.0 };
    /* Farthest corner of the scene from the target. */
    const double reach = sqrt(2.0 + (CEILING_Z - TARGET_Z)*(CEILING_Z - TARGET_Z));
    double az = CAM_AZIMUTH*deg, el = CAM_ELEVATION*deg;
    int c;

    cam->width = width;
    cam->height = height;
    cam->eye[0] = target[0] + CAM_DISTANCE*cos(el)*cos(az);
    cam->eye[1] = target[1] + CAM_DISTANCE*cos(el)*sin(az);
    cam->eye[2] = target[2] + CAM_DISTANCE*sin(el);
    for (c = 0; c < 3; ++c) cam->forward[c] = target[c] - cam->eye[c];
    normalize3(cam->forward);
    cross3(cam->forward, world_up, cam->right);
    normalize3(cam->right);
    cross3(cam->right, cam->forward, cam->up);
    cam->tan_y = tan(0.5*CAM_FOV_Y*deg);
    cam->tan_x = cam->tan_y*width/height;
    cam->near_dist = CAM_DISTANCE - 1.05*reach;
    cam->far_dist = CAM_DISTANCE + 1.05*reach;
}

void scene_matrices(const scene_camera *cam, double projection[16],
                    double modelview[16])
{
    const double n = cam->near_dist, f = cam->far_dist;
    int c;

    memset(projection, 0, 16*sizeof(double));
    projection[0] = 1.0/cam->tan_x;
    projection[5] = 1.0/cam->tan_y;
    projection[10] = -(f + n)/(f - n);
    projection[11] = -1.0;
    projection[14] = -2.0*f*n/(f - n);

    /* Rows right, up, -forward; the translation puts the eye at 0. */
    memset(modelview, 0, 16*sizeof(double));
    for (c = 0; c < 3; ++c) {
        modelview[4*c + 0] = cam->right[c];
        modelview[4*c + 1] = cam->up[c];
        modelview[4*c + 2] = -cam->forward[c];
    }
    modelview[12] = -dot3(cam->right, cam->eye);
    modelview[13] = -dot3(cam->up, cam->eye);
    modelview[14] = dot3(cam->forward, cam->eye);
    modelview[15] = 1.0;
}

/* ---- pieces -------------------------------------------------------------- */

void scene_piece_bounds(const scene *s, int piece, int pass, double box[6])
{
    int i, c;
    for (c = 0; c < 3; ++c) {
        box[2*c] = HUGE_VAL;
        box[2*c + 1] = -HUGE_VAL;
    }
    for (i = s->first[piece]; i < s->first[piece + 1]; ++i) {
        const scene_object *o = &s->objects[i];
        if (pass == SCENE_PASS_OPAQUE && o->translucent) continue;
        for (c = 0; c < 3; ++c) {
            box[2*c] = fmin(box[2*c], o->lo[c]);
            box[2*c + 1] = fmax(box[2*c + 1], o->hi[c]);
        }
    }
}

double scene_piece_distance(const scene *s, const scene_camera *cam,
                            int piece)
{
    double x0, x1, y0, y1, d[3];
    cell_of(s, piece, &x0, &x1, &y0, &y1);
    d[0] = 0.5*(x0 + x1) - cam->eye[0];
    d[1] = 0.5*(y0 + y1) - cam->eye[1];
    d[2] = 0.5*(FLOOR_Z + CEILING_Z) - cam->eye[2];
    return sqrt(dot3(d, d));
}

void scene_visibility_order(const scene *s, const scene_camera *cam,
                            int *order)
{
    int i, j;
    /* Insertion sort: stable, so equal distances keep piece order. */
    for (i = 0; i < s->num_pieces; ++i) {
        double di = scene_piece_distance(s, cam, i);
        for (j = i; j > 0 && scene_piece_distance(s, cam, order[j - 1]) > di; --j) {
            order[j] = order[j - 1];
        }
        order[j] = i;
    }
}

/* ---- ray casting ------------------------------------------------------- */

/* Ray o + t*d hits object `ob` over [t_in, t_out] (t_in clamped to 0);
 * returns 0 on a miss.  normal is the outward normal at t_in. */
static int intersect(const scene_object *ob, const double *o, const double *d,
                     double *t_in, double *t_out, double *normal)
{
    int c;
    if (ob->kind == SCENE_SPHERE) {
        double oc[3], a, b, k, disc, root, t0, t1;
        for (c = 0; c < 3; ++c) oc[c] = o[c] - ob->centre[c];
        a = dot3(d, d);
        b = dot3(oc, d);
        k = dot3(oc, oc) - ob->radius*ob->radius;
        disc = b*b - a*k;
        if (disc < 0.0) return 0;
        root = sqrt(disc);
        t0 = (-b - root)/a;
        t1 = (-b + root)/a;
        if (t1 <= 0.0) return 0;
        *t_in = t0 > 0.0 ? t0 : 0.0;
        *t_out = t1;
        for (c = 0; c < 3; ++c) {
            normal[c] = (o[c] + *t_in*d[c] - ob->centre[c])/ob->radius;
        }
        return 1;
    } else {
        double near_t = 0.0, far_t = HUGE_VAL;
        int axis = -1;
        for (c = 0; c < 3; ++c) {
            double ta, tb;
            if (fabs(d[c]) < 1e-300) {
                if (o[c] < ob->lo[c] || o[c] > ob->hi[c]) return 0;
                continue;
            }
            ta = (ob->lo[c] - o[c])/d[c];
            tb = (ob->hi[c] - o[c])/d[c];
            if (ta > tb) { double tmp = ta; ta = tb; tb = tmp; }
            if (ta > near_t) { near_t = ta; axis = c; }
            if (tb < far_t) far_t = tb;
            if (near_t > far_t) return 0;
        }
        *t_in = near_t;
        *t_out = far_t;
        normal[0] = normal[1] = normal[2] = 0.0;
        if (axis >= 0) normal[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
        return 1;
    }
}

static double diffuse(const double *normal)
{
    double l = dot3(normal, light_dir);
    return l > 0.0 ? l : 0.0;
}

typedef struct fragment { double t, rgba[4]; } fragment;

/* Front to back "over" of premultiplied colours. */
static void accumulate(double *acc, const double *rgba)
{
    double keep = 1.0 - acc[3];
    int c;
    for (c = 0; c < 4; ++c) acc[c] += keep*rgba[c];
}

static void store_pixel(const double *rgba, int float_colour, void *colour,
                        size_t p)
{
    int c;
    for (c = 0; c < 4; ++c) {
        double v = rgba[c] < 0.0 ? 0.0 : (rgba[c] > 1.0 ? 1.0 : rgba[c]);
        if (float_colour) {
            ((float *)colour)[4*p + c] = (float)v;
        } else {
            ((unsigned char *)colour)[4*p + c] = (unsigned char)lround(255.0*v);
        }
    }
}

int scene_render(const scene *s, const scene_camera *cam, int piece,
                 int pass, int float_colour, void *colour, float *depth)
{
    const int begin = piece < 0 ? 0 : s->first[piece];
    const int end = piece < 0 ? s->num_objects : s->first[piece + 1];
    const double n = cam->near_dist, f = cam->far_dist;
    fragment *frags = malloc(((size_t)(end - begin) + 1)*sizeof(fragment));
    int x, y;

    if (frags == NULL) {
        fprintf(stderr, "scene: out of memory\n");
        return -1;
    }
    for (y = 0; y < cam->height; ++y) {
        const double ny = (2.0*y + 1.0)/cam->height - 1.0;
        for (x = 0; x < cam->width; ++x) {
            const double nx = (2.0*x + 1.0)/cam->width - 1.0;
            const size_t p = (size_t)y*(size_t)cam->width + (size_t)x;
            double dir[3], best_t = HUGE_VAL, best_rgb[3] = { 0.0, 0.0, 0.0 };
            double acc[4] = { 0.0, 0.0, 0.0, 0.0 };
            int i, c, num_frags = 0;

            /* dot(dir, forward) = 1, so t is the distance along the view. */
            for (c = 0; c < 3; ++c) {
                dir[c] = cam->forward[c] + nx*cam->tan_x*cam->right[c]
                       + ny*cam->tan_y*cam->up[c];
            }
            for (i = begin; i < end; ++i) {
                const scene_object *ob = &s->objects[i];
                double t0, t1, normal[3];
                if (ob->translucent) continue;
                if (!intersect(ob, cam->eye, dir, &t0, &t1, normal)) continue;
                if (t0 < best_t) {
                    double shade = 0.25 + 0.75*diffuse(normal);
                    best_t = t0;
                    for (c = 0; c < 3; ++c) best_rgb[c] = ob->albedo[c]*shade;
                }
            }

            if (pass == SCENE_PASS_OPAQUE) {
                if (best_t < HUGE_VAL) {
                    for (c = 0; c < 3; ++c) acc[c] = best_rgb[c];
                    acc[3] = 1.0;
                }
                store_pixel(acc, float_colour, colour, p);
                if (depth != NULL) {
                    depth[p] = best_t < HUGE_VAL
                             ? (float)(f/(f - n)*(1.0 - n/best_t)) : 1.0f;
                }
                continue;
            }

            /* Translucent shells in front of the opaque hit, nearest first. */
            for (i = begin; i < end; ++i) {
                const scene_object *ob = &s->objects[i];
                double t0, t1, normal[3], alpha, light;
                fragment fr;
                int j;
                if (!ob->translucent) continue;
                if (!intersect(ob, cam->eye, dir, &t0, &t1, normal)) continue;
                if (t0 >= best_t) continue;
                alpha = 1.0 - exp(-ob->density*(fmin(t1, best_t) - t0));
                light = 0.35 + 0.65*diffuse(normal);
                fr.t = t0;
                for (c = 0; c < 3; ++c) {
                    fr.rgba[c] = alpha*fmin(1.0, ob->albedo[c]*light);
                }
                fr.rgba[3] = alpha;
                for (j = num_frags; j > 0 && frags[j - 1].t > t0; --j) {
                    frags[j] = frags[j - 1];
                }
                frags[j] = fr;
                ++num_frags;
            }
            for (i = 0; i < num_frags; ++i) accumulate(acc, frags[i].rgba);
            if (best_t < HUGE_VAL) {
                const double solid[4] = { best_rgb[0], best_rgb[1], best_rgb[2], 1.0 };
                accumulate(acc, solid);
            }
            store_pixel(acc, float_colour, colour, p);
        }
    }
    free(frags);
    return 0;
}
