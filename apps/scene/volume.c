/* volume.c - the procedural Rayleigh-Taylor-like density volume.
 *
 * Both spectra are sums of plane waves a*cos(2*pi*k.x + phase).  A wave
 * factors into per-axis complex exponentials, so a region is generated
 * from small per-axis tables: a few multiplies per wave and node, and the
 * 3D spectrum is evaluated only inside the mixing layer. */
#include "volume.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586

/* Interface displacement, 3D stirring and transition share the half-width
 * of the mixing layer; their sum is 1 so nothing leaks beyond it. */
#define SHARE_WAVES 0.65
#define SHARE_STIR  0.20
#define SHARE_EDGE  0.15
/* Spike sharpness: larger makes falling spikes narrower than bubbles. */
#define SPIKE_BETA 1.2

void scene_volume_params_default(scene_volume_params *p)
{
    p->dim[0] = p->dim[1] = p->dim[2] = 256;
    p->seed = 1;
    p->mix_width = 0.6f;
    p->modes_2d = 32;
    p->modes_3d = 48;
}

int scene_volume_params_check(const scene_volume_params *p)
{
    int a;
    if (!p) return -1;
    for (a = 0; a < 3; a++)
        if (p->dim[a] < 2 || p->dim[a] > (1 << 16)) return -1;
    if (!(p->mix_width > 0.0f && p->mix_width <= 1.0f)) return -1;
    if (p->modes_2d < 1 || p->modes_2d > 256) return -1;
    if (p->modes_3d < 0 || p->modes_3d > 256) return -1;
    return 0;
}

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static double uniform(uint64_t *state)
{
    return (double)(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct wave {
    double k[3];     /* cycles per unit length */
    double amp, phase;
} wave;

/* The interface waves have integer horizontal wave numbers (periodic over
 * the unit square), spectrum |k|^-1.5; the stirring waves point anywhere,
 * finer, spectrum |k|^-1.  Streams differ so one count never shifts the
 * other spectrum. */
static void make_waves(const scene_volume_params *p, wave *w2, wave *w3)
{
    uint64_t s2 = p->seed * 0x2545F4914F6CDD1Dull + 1;
    uint64_t s3 = p->seed * 0x2545F4914F6CDD1Dull + 2;
    int m;
    for (m = 0; m < p->modes_2d; m++) {
        double kx, ky, r;
        do {
            kx = floor(uniform(&s2) * 29.0) - 14.0;
            ky = floor(uniform(&s2) * 29.0) - 14.0;
            r = sqrt(kx * kx + ky * ky);
        } while (r < 2.0 || r > 14.0);
        w2[m].k[0] = kx; w2[m].k[1] = ky; w2[m].k[2] = 0.0;
        w2[m].amp = pow(r, -1.5);
        w2[m].phase = TWO_PI * uniform(&s2);
    }
    for (m = 0; m < p->modes_3d; m++) {
        double z = 2.0 * uniform(&s3) - 1.0, phi = TWO_PI * uniform(&s3);
        double r = 6.0 + 18.0 * uniform(&s3), q = sqrt(1.0 - z * z);
        w3[m].k[0] = r * q * cos(phi);
        w3[m].k[1] = r * q * sin(phi);
        w3[m].k[2] = r * z;
        w3[m].amp = 1.0 / r;
        w3[m].phase = TWO_PI * uniform(&s3);
    }
}

/* table[(n)*M + m] = amp*exp(i*(2*pi*k[axis]*x_n + phase)) for the nodes
 * lo..lo+count-1; amplitude and phase only on axis 0. */
static void axis_table(const wave *w, int num, int axis, int lo, int count,
                       double scale, float *re, float *im)
{
    int n, m;
    for (n = 0; n < count; n++) {
        double x = (double)(lo + n) * scale;
        for (m = 0; m < num; m++) {
            double arg = TWO_PI * w[m].k[axis] * x;
            double amp = 1.0;
            if (axis == 0) { arg += w[m].phase; amp = w[m].amp; }
            re[(size_t)n * num + m] = (float)(amp * cos(arg));
            im[(size_t)n * num + m] = (float)(amp * sin(arg));
        }
    }
}

static double rms_of(const wave *w, int num)
{
    double s = 0.0;
    int m;
    for (m = 0; m < num; m++) s += w[m].amp * w[m].amp;
    return sqrt(0.5 * s);
}

static float smooth01(float s)
{
    float t = 0.5f * (s + 1.0f);
    if (t <= 0.0f) return 0.0f;
    if (t >= 1.0f) return 1.0f;
    return t * t * (3.0f - 2.0f * t);
}

typedef struct tables {
    float *x2r, *x2i, *y2r, *y2i;          /* interface, per axis */
    float *x3r, *x3i, *y3r, *y3i, *z3r, *z3i, *yzr, *yzi;
    float *surface;                        /* interface height per column */
} tables;

static void free_tables(tables *t)
{
    free(t->x2r); free(t->x2i); free(t->y2r); free(t->y2i);
    free(t->x3r); free(t->x3i); free(t->y3r); free(t->y3i);
    free(t->z3r); free(t->z3i); free(t->yzr); free(t->yzi);
    free(t->surface);
}

static float *falloc(size_t n) { return (float *)malloc((n ? n : 1) * sizeof(float)); }

int scene_volume_generate(const scene_volume_params *p, const int lo[3],
                          const int dim[3], scene_brick *out)
{
    wave w2[256], w3[256];
    tables t;
    int a, i, j, k, m2, m3, nmax;
    size_t count, idx;
    double scale, height, zc, half, rms2, rms3, glo, ghi;
    float a_wave, a_stir, edge, zmid, lo_v = 1.0f, hi_v = 0.0f;
    float *data;

    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (scene_volume_params_check(p) || !lo || !dim) return -1;
    count = 1;
    for (a = 0; a < 3; a++) {
        if (lo[a] < 0 || dim[a] < 1 || dim[a] > p->dim[a] - lo[a]) return -1;
        count *= (size_t)dim[a];
    }
    m2 = p->modes_2d;
    m3 = p->modes_3d;
    nmax = p->dim[0];
    if (p->dim[1] > nmax) nmax = p->dim[1];
    if (p->dim[2] > nmax) nmax = p->dim[2];
    scale = 1.0 / (double)(nmax - 1);
    make_waves(p, w2, w3);

    memset(&t, 0, sizeof(t));
    data = falloc(count);
    t.x2r = falloc((size_t)dim[0] * m2); t.x2i = falloc((size_t)dim[0] * m2);
    t.y2r = falloc((size_t)dim[1] * m2); t.y2i = falloc((size_t)dim[1] * m2);
    t.x3r = falloc((size_t)dim[0] * m3); t.x3i = falloc((size_t)dim[0] * m3);
    t.y3r = falloc((size_t)dim[1] * m3); t.y3i = falloc((size_t)dim[1] * m3);
    t.z3r = falloc((size_t)dim[2] * m3); t.z3i = falloc((size_t)dim[2] * m3);
    t.yzr = falloc((size_t)m3); t.yzi = falloc((size_t)m3);
    t.surface = falloc((size_t)dim[0] * dim[1]);
    if (!data || !t.x2r || !t.x2i || !t.y2r || !t.y2i || !t.x3r || !t.x3i
        || !t.y3r || !t.y3i || !t.z3r || !t.z3i || !t.yzr || !t.yzi
        || !t.surface) {
        free(data);
        free_tables(&t);
        return -1;
    }
    axis_table(w2, m2, 0, lo[0], dim[0], scale, t.x2r, t.x2i);
    axis_table(w2, m2, 1, lo[1], dim[1], scale, t.y2r, t.y2i);
    axis_table(w3, m3, 0, lo[0], dim[0], scale, t.x3r, t.x3i);
    axis_table(w3, m3, 1, lo[1], dim[1], scale, t.y3r, t.y3i);
    axis_table(w3, m3, 2, lo[2], dim[2], scale, t.z3r, t.z3i);

    height = (double)(p->dim[2] - 1) * scale;
    zc = 0.5 * height;
    half = 0.5 * (double)p->mix_width * height;
    a_wave = (float)(SHARE_WAVES * half);
    a_stir = (float)(SHARE_STIR * half);
    edge = (float)(SHARE_EDGE * half);
    zmid = (float)zc;
    rms2 = rms_of(w2, m2);
    rms3 = m3 > 0 ? rms_of(w3, m3) : 1.0;
    glo = (1.0 - exp(SPIKE_BETA)) / SPIKE_BETA;
    ghi = (1.0 - exp(-SPIKE_BETA)) / SPIKE_BETA;

    /* Interface height per column: the spectrum, clamped to +-2.5 sigma,
     * bent so that downward excursions are steep, mapped to +-1. */
    for (j = 0; j < dim[1]; j++) {
        for (i = 0; i < dim[0]; i++) {
            const float *xr = t.x2r + (size_t)i * m2, *xi = t.x2i + (size_t)i * m2;
            const float *yr = t.y2r + (size_t)j * m2, *yi = t.y2i + (size_t)j * m2;
            float s = 0.0f;
            double xn, g;
            int m;
            for (m = 0; m < m2; m++) s += xr[m] * yr[m] - xi[m] * yi[m];
            xn = (double)s / (2.5 * rms2);
            if (xn > 1.0) xn = 1.0;
            if (xn < -1.0) xn = -1.0;
            g = (1.0 - exp(-SPIKE_BETA * xn)) / SPIKE_BETA;
            g = 2.0 * (g - glo) / (ghi - glo) - 1.0;
            t.surface[(size_t)j * dim[0] + i] = zmid + a_wave * (float)g;
        }
    }

    idx = 0;
    for (k = 0; k < dim[2]; k++) {
        float z = (float)((double)(lo[2] + k) * scale);
        const float *zr = t.z3r + (size_t)k * m3, *zi = t.z3i + (size_t)k * m3;
        if (z >= zmid + (float)half || z <= zmid - (float)half) {
            float v = z > zmid ? 1.0f : 0.0f;
            for (j = 0; j < dim[1] * dim[0]; j++) data[idx++] = v;
            continue;
        }
        for (j = 0; j < dim[1]; j++) {
            const float *yr = t.y3r + (size_t)j * m3, *yi = t.y3i + (size_t)j * m3;
            const float *surf = t.surface + (size_t)j * dim[0];
            int m;
            for (m = 0; m < m3; m++) {
                t.yzr[m] = yr[m] * zr[m] - yi[m] * zi[m];
                t.yzi[m] = yr[m] * zi[m] + yi[m] * zr[m];
            }
            for (i = 0; i < dim[0]; i++) {
                float d = z - surf[i], stir = 0.0f;
                if (d < a_stir + edge && d > -(a_stir + edge) && m3 > 0) {
                    const float *xr = t.x3r + (size_t)i * m3;
                    const float *xi = t.x3i + (size_t)i * m3;
                    float s = 0.0f;
                    for (m = 0; m < m3; m++) s += xr[m] * t.yzr[m] - xi[m] * t.yzi[m];
                    stir = (float)((double)s / (2.5 * rms3));
                    if (stir > 1.0f) stir = 1.0f;
                    if (stir < -1.0f) stir = -1.0f;
                }
                data[idx++] = smooth01((d - a_stir * stir) / edge);
            }
        }
    }
    for (idx = 0; idx < count; idx++) {
        if (data[idx] < lo_v) lo_v = data[idx];
        if (data[idx] > hi_v) hi_v = data[idx];
    }
    free_tables(&t);
    for (a = 0; a < 3; a++) { out->lo[a] = lo[a]; out->dim[a] = dim[a]; }
    out->data = data;
    out->min = lo_v;
    out->max = hi_v;
    return 0;
}

/* ---- the same, z slabs on several threads --------------------------------- */

typedef struct slab_task {
    const scene_volume_params *p;
    int lo[3], dim[3], rc;
    scene_brick brick;
} slab_task;

static void *slab_run(void *arg)
{
    slab_task *t = (slab_task *)arg;
    t->rc = scene_volume_generate(t->p, t->lo, t->dim, &t->brick);
    return NULL;
}

int scene_volume_generate_threads(const scene_volume_params *p, const int lo[3],
                                  const int dim[3], int threads, scene_brick *out)
{
    slab_task tasks[64];
    pthread_t tids[64];
    int started[64], n, t, a, rc = 0;
    size_t count = 1, at = 0, slab;
    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (!p || !lo || !dim) return -1;
    n = threads > 64 ? 64 : threads;
    if (n > dim[2] / 2) n = dim[2] / 2;
    if (n <= 1) return scene_volume_generate(p, lo, dim, out);
    for (a = 0; a < 3; a++) {
        if (dim[a] < 1) return -1;
        count *= (size_t)dim[a];
    }
    /* Values depend on the global index only, so slabs join seamlessly. */
    for (t = 0; t < n; t++) {
        int z0 = (int)((long long)dim[2] * t / n), z1 = (int)((long long)dim[2] * (t + 1) / n);
        memset(&tasks[t], 0, sizeof(tasks[t]));
        tasks[t].p = p;
        memcpy(tasks[t].lo, lo, sizeof(tasks[t].lo));
        memcpy(tasks[t].dim, dim, sizeof(tasks[t].dim));
        tasks[t].lo[2] = lo[2] + z0;
        tasks[t].dim[2] = z1 - z0;
    }
    for (t = 1; t < n; t++) started[t] = pthread_create(&tids[t], NULL, slab_run, &tasks[t]) == 0;
    slab_run(&tasks[0]);
    for (t = 1; t < n; t++) {
        if (started[t]) pthread_join(tids[t], NULL);
        else slab_run(&tasks[t]);
    }
    for (t = 0; t < n; t++) rc |= tasks[t].rc;
    out->data = rc ? NULL : (float *)malloc(count * sizeof(float));
    if (out->data) {
        out->min = tasks[0].brick.min;
        out->max = tasks[0].brick.max;
        for (t = 0; t < n; t++) {
            const scene_brick *b = &tasks[t].brick;
            slab = (size_t)b->dim[0] * b->dim[1] * b->dim[2];
            memcpy(out->data + at, b->data, slab * sizeof(float));
            at += slab;
            if (b->min < out->min) out->min = b->min;
            if (b->max > out->max) out->max = b->max;
        }
        memcpy(out->lo, lo, sizeof(out->lo));
        memcpy(out->dim, dim, sizeof(out->dim));
    }
    for (t = 0; t < n; t++) scene_brick_free(&tasks[t].brick);
    if (!out->data) {
        memset(out, 0, sizeof(*out));
        return -1;
    }
    return 0;
}

void scene_brick_free(scene_brick *b)
{
    if (!b) return;
    free(b->data);
    memset(b, 0, sizeof(*b));
}

uint64_t scene_brick_checksum(const scene_brick *b)
{
    uint64_t h = 0xCBF29CE484222325ull;
    const unsigned char *bytes;
    size_t n, i;
    int a;
    if (!b || !b->data) return 0;
    for (a = 0; a < 3; a++) {
        h = (h ^ (uint64_t)(uint32_t)b->lo[a]) * 0x100000001B3ull;
        h = (h ^ (uint64_t)(uint32_t)b->dim[a]) * 0x100000001B3ull;
    }
    n = (size_t)b->dim[0] * b->dim[1] * b->dim[2] * sizeof(float);
    bytes = (const unsigned char *)b->data;
    for (i = 0; i < n; i++) h = (h ^ bytes[i]) * 0x100000001B3ull;
    return h;
}
