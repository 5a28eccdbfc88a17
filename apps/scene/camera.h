/* camera.h - an orbiting camera around the volume, its rays, and the
 * window depth of a point.
 *
 * World coordinates are node coordinates of the volume (node (i,j,k) at
 * (i,j,k)); z is up (heavy fluid on top).  The camera looks at the volume
 * centre from azimuth/elevation at a distance of `distance` times the
 * radius R of the volume's bounding sphere, so it is always outside.
 *
 * Pixels: index p = y*width + x with y = 0 the BOTTOM row (IceT's and
 * OpenGL's order).  Pixel (x,y)'s ray passes through its centre, NDC
 * ((2x+1)/w - 1, (2y+1)/h - 1).  Perspective rays start at the eye,
 * orthographic rays on the plane through the eye facing the view; t is the
 * distance from that start along the unit direction.
 *
 * Depth mapping (window depth in [0,1], what glDepthRange(0,1) gives and
 * what IceT composites): with zd = dot(p - eye, forward) the distance of p
 * in front of the eye, near = dist - 1.01R, far = dist + 1.01R,
 *   perspective:   depth = far/(far-near) * (1 - near/zd)
 *   orthographic:  depth = (zd - near)/(far - near)
 * which equals projection * modelview applied to p, then (ndc_z + 1)/2.
 * Every point of the volume maps into (0, 1).
 */
#ifndef SCENE_CAMERA_H
#define SCENE_CAMERA_H

typedef struct scene_camera {
    int width, height;
    int perspective;              /* 1 perspective, 0 orthographic */
    double eye[3], forward[3], right[3], up[3];
    double half_w, half_h;        /* tan of half angles (perspective) or half extents (ortho) */
    double near_d, far_d;
    /* Column-major (OpenGL) matrices for icetComposite*Image. */
    double projection[16];
    double modelview[16];
} scene_camera;

/* Sets up the orbit camera.  Angles in degrees (elevation clamped to
 * +-89), distance > 1.05 (in bounding-sphere radii) for perspective and
 * > 1.0 for orthographic.  Returns 0, or -1 on bad arguments. */
int scene_camera_orbit(scene_camera *c, const int vol_dim[3], int width,
                       int height, double azimuth_deg, double elevation_deg,
                       double distance, int perspective);

/* Narrows (factor > 1) or widens the view around its centre; near/far and
 * so the depth mapping stay.  Returns -1 unless 0.1 <= factor <= 100. */
int scene_camera_zoom(scene_camera *c, double factor);

/* Origin and unit direction of pixel (x, y)'s ray. */
void scene_camera_ray(const scene_camera *c, int x, int y, float origin[3],
                      float dir[3]);

/* Window depth of a world point (the mapping above), clamped to [0, 1]. */
double scene_camera_depth(const scene_camera *c, const double p[3]);

/* Continuous pixel coordinates of a world point in front of the camera
 * (the ray of pixel (x, y) maps to exactly (x, y)).  Returns 0 if the
 * point is behind the near plane's half. */
int scene_camera_project(const scene_camera *c, const double p[3],
                         double *px, double *py);

#endif
