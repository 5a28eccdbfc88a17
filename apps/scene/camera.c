/* camera.c - orbit camera, rays, matrices and window depth. */
#include "camera.h"

#include <math.h>
#include <string.h>

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    v[0] /= n; v[1] /= n; v[2] /= n;
}

static void set_projection(scene_camera *c);

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

int scene_camera_orbit(scene_camera *c, const int vol_dim[3], int width,
                       int height, double azimuth_deg, double elevation_deg,
                       double distance, int perspective)
{
    const double deg = 3.14159265358979323846 / 180.0;
    double centre[3], radius, dist, az, el, fit_w, fit_h, aspect;
    double world_up[3] = {0.0, 0.0, 1.0};
    double *m;
    int a, corner;

    if (!c || !vol_dim || width < 1 || height < 1) return -1;
    if (!(distance > (perspective ? 1.05 : 1.0)) || !(distance < 1e6)) return -1;
    memset(c, 0, sizeof(*c));
    radius = 0.0;
    for (a = 0; a < 3; a++) {
        if (vol_dim[a] < 2) return -1;
        centre[a] = 0.5 * (vol_dim[a] - 1);
        radius += centre[a] * centre[a];
    }
    radius = sqrt(radius);
    if (elevation_deg > 89.0) elevation_deg = 89.0;
    if (elevation_deg < -89.0) elevation_deg = -89.0;
    az = azimuth_deg * deg;
    el = elevation_deg * deg;
    dist = distance * radius;

    c->width = width;
    c->height = height;
    c->perspective = perspective ? 1 : 0;
    c->eye[0] = centre[0] + dist * cos(el) * cos(az);
    c->eye[1] = centre[1] + dist * cos(el) * sin(az);
    c->eye[2] = centre[2] + dist * sin(el);
    for (a = 0; a < 3; a++) c->forward[a] = centre[a] - c->eye[a];
    normalize3(c->forward);
    cross3(c->forward, world_up, c->right);
    normalize3(c->right);
    cross3(c->right, c->forward, c->up);

    /* Fit the box's eight corners, with a small margin, into the view. */
    aspect = (double)width / (double)height;
    fit_w = fit_h = 0.0;
    for (corner = 0; corner < 8; corner++) {
        double v[3], zd;
        for (a = 0; a < 3; a++)
            v[a] = ((corner >> a) & 1 ? 2.0 * centre[a] : 0.0) - c->eye[a];
        zd = perspective ? dot3(v, c->forward) : 1.0;
        if (fabs(dot3(v, c->right)) / zd > fit_w) fit_w = fabs(dot3(v, c->right)) / zd;
        if (fabs(dot3(v, c->up)) / zd > fit_h) fit_h = fabs(dot3(v, c->up)) / zd;
    }
    fit_w *= 1.03;
    fit_h *= 1.03;
    if (fit_w < fit_h * aspect) fit_w = fit_h * aspect;
    else fit_h = fit_w / aspect;
    c->half_w = fit_w;
    c->half_h = fit_h;
    c->near_d = dist - 1.01 * radius;
    c->far_d = dist + 1.01 * radius;

    m = c->modelview;
    for (a = 0; a < 3; a++) {
        m[a * 4 + 0] = c->right[a];
        m[a * 4 + 1] = c->up[a];
        m[a * 4 + 2] = -c->forward[a];
    }
    m[12] = -dot3(c->right, c->eye);
    m[13] = -dot3(c->up, c->eye);
    m[14] = dot3(c->forward, c->eye);
    m[15] = 1.0;

    set_projection(c);
    return 0;
}

int scene_camera_zoom(scene_camera *c, double factor)
{
    if (!c || !(factor >= 0.1 && factor <= 100.0)) return -1;
    c->half_w /= factor;
    c->half_h /= factor;
    set_projection(c);
    return 0;
}

static void set_projection(scene_camera *c)
{
    double *m = c->projection;
    memset(m, 0, 16 * sizeof(double));
    if (c->perspective) {
        m[0] = 1.0 / c->half_w;
        m[5] = 1.0 / c->half_h;
        m[10] = (c->far_d + c->near_d) / (c->near_d - c->far_d);
        m[11] = -1.0;
        m[14] = 2.0 * c->far_d * c->near_d / (c->near_d - c->far_d);
    } else {
        m[0] = 1.0 / c->half_w;
        m[5] = 1.0 / c->half_h;
        m[10] = -2.0 / (c->far_d - c->near_d);
        m[14] = -(c->far_d + c->near_d) / (c->far_d - c->near_d);
        m[15] = 1.0;
    }
}

void scene_camera_ray(const scene_camera *c, int x, int y, float origin[3],
                      float dir[3])
{
    double nx = (2.0 * x + 1.0) / c->width - 1.0;
    double ny = (2.0 * y + 1.0) / c->height - 1.0;
    double d[3], o[3];
    int a;
    if (c->perspective) {
        for (a = 0; a < 3; a++) {
            o[a] = c->eye[a];
            d[a] = c->forward[a] + nx * c->half_w * c->right[a]
                 + ny * c->half_h * c->up[a];
        }
        normalize3(d);
    } else {
        for (a = 0; a < 3; a++) {
            o[a] = c->eye[a] + nx * c->half_w * c->right[a]
                 + ny * c->half_h * c->up[a];
            d[a] = c->forward[a];
        }
    }
    for (a = 0; a < 3; a++) {
        origin[a] = (float)o[a];
        dir[a] = (float)d[a];
    }
}

double scene_camera_depth(const scene_camera *c, const double p[3])
{
    double v[3], zd, depth;
    int a;
    for (a = 0; a < 3; a++) v[a] = p[a] - c->eye[a];
    zd = dot3(v, c->forward);
    if (c->perspective)
        depth = zd > 0.0 ? c->far_d / (c->far_d - c->near_d) * (1.0 - c->near_d / zd)
                         : 0.0;
    else
        depth = (zd - c->near_d) / (c->far_d - c->near_d);
    if (depth < 0.0) depth = 0.0;
    if (depth > 1.0) depth = 1.0;
    return depth;
}

int scene_camera_project(const scene_camera *c, const double p[3],
                         double *px, double *py)
{
    double v[3], zd, nx, ny;
    int a;
    for (a = 0; a < 3; a++) v[a] = p[a] - c->eye[a];
    zd = dot3(v, c->forward);
    if (c->perspective) {
        if (zd < 0.5 * c->near_d) return 0;
        nx = dot3(v, c->right) / (zd * c->half_w);
        ny = dot3(v, c->up) / (zd * c->half_h);
    } else {
        nx = dot3(v, c->right) / c->half_w;
        ny = dot3(v, c->up) / c->half_h;
    }
    *px = 0.5 * (nx + 1.0) * c->width - 0.5;
    *py = 0.5 * (ny + 1.0) * c->height - 0.5;
    return 1;
}
