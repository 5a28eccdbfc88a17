/* reference_random.c - deterministic random test images whose values are
 * exact in the library's formats, so export -> library -> import loses
 * nothing and every difference is the library's. */

#include "reference.h"

#include <math.h>
#include <string.h>

/* A float in [0, 1) with 24 random bits: exact as float and as double. */
static double unit24(th_rng *rng)
{
    return (double)(th_rng_u32(rng) >> 8) * (1.0 / 16777216.0);
}

/* Premultiplied random colour exact in the format; with `blend` the
 * alpha is never 0, so the pixel is active in BLEND mode. */
static void random_color(th_rng *rng, IceTEnum cf, int blend, double c[4])
{
    int i;
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        int a = th_rng_range(rng, blend ? 1 : 0, 255);
        for (i = 0; i < 3; i++) c[i] = th_rng_range(rng, 0, a) / 255.0;
        c[3] = a / 255.0;
    } else if (cf == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        double a = blend ? 1.0 - unit24(rng) : unit24(rng); /* (0,1] or [0,1) */
        for (i = 0; i < 3; i++) c[i] = (double)(float)(a * unit24(rng));
        c[3] = a;
    } else if (cf == ICET_IMAGE_COLOR_RGB_FLOAT) {
        for (i = 0; i < 3; i++) c[i] = unit24(rng);
        c[3] = 1.0;
    } else {
        for (i = 0; i < 4; i++) c[i] = 0.0;
    }
}

static double random_depth(th_rng *rng, int levels)
{
    if (levels > 0) {
        /* j/levels rounded to float: equal j give equal depths (ties) */
        return (double)(float)(th_rng_range(rng, 0, levels - 1) /
                               (double)levels);
    }
    return unit24(rng);
}

void ref_random_image(th_rng *rng, const ref_random_spec *spec,
                      ref_image *img)
{
    int blend = spec->mode == ICET_COMPOSITE_MODE_BLEND;
    int has_depth = spec->depth_format == ICET_IMAGE_DEPTH_FLOAT;
    double d = spec->density, leave, enter;
    int p, n = ref_num_pixels(img), active;

    /* Two-state chain: mean active run = run_length, stationary density d. */
    leave = 1.0 / (spec->run_length > 1 ? spec->run_length : 1);
    enter = d >= 1.0 ? 1.0 : d <= 0.0 ? 0.0 : leave * d / (1.0 - d);
    if (enter > 1.0) enter = 1.0;
    if (d >= 1.0) leave = 0.0;
    active = th_rng_unit(rng) < d;

    for (p = 0; p < n; p++) {
        double *c = img->color + 4 * p;
        if (p > 0) {
            double u = th_rng_unit(rng);
            active = active ? !(u < leave) : u < enter;
        }
        if (active) {
            random_color(rng, spec->color_format, blend, c);
            img->depth[p] = has_depth ? random_depth(rng, spec->depth_levels)
                                      : 1.0;
        } else if (blend) {
            memset(c, 0, 4 * sizeof(double));
            img->depth[p] = 1.0;
        } else {
            if (spec->garbage) {
                random_color(rng, spec->color_format, 0, c);
            } else {
                memset(c, 0, 4 * sizeof(double));
            }
            img->depth[p] = 1.0;
        }
    }
}

void ref_random_layers(th_rng *rng, IceTEnum color_format, int width,
                       int height, int num_layers, double density,
                       void *color, float *depth)
{
    size_t cb = ref_color_bytes(color_format);
    int p, l, n = width * height;

    for (p = 0; p < n; p++) {
        size_t first = (size_t)p * (size_t)num_layers;
        int count = 0;
        if (num_layers > 0 && th_rng_unit(rng) < density) {
            count = th_rng_range(rng, 1, num_layers);
        }
        for (l = 0; l < num_layers; l++) {
            unsigned char *dst = (unsigned char *)color + (first + l) * cb;
            if (l < count) {
                ref_image one;
                double c[4], z = 1.0;
                float fz;
                int k;
                random_color(rng, color_format, 1, c);
                one.width = one.height = 1;
                one.color = c;
                one.depth = &z;
                ref_image_export(&one, color_format, ICET_IMAGE_DEPTH_NONE,
                                 dst, NULL);
                /* keep the depths sorted front to back (colours are
                 * independent of depth, so moving only depths is fine) */
                fz = (float)unit24(rng);
                for (k = l; k > 0 && depth[first + k - 1] > fz; k--) {
                    depth[first + k] = depth[first + k - 1];
                }
                depth[first + k] = fz;
            } else {
                memset(dst, 0, cb);
                depth[first + l] = 1.0f;
            }
        }
    }
}

/* ---- intervals ---- */

/* A rank with room for one more fragment (count[r] < max_layers[r]),
 * other than `avoid` when another has room; -1 if none has. */
static int pick_rank(th_rng *rng, const ref_interval_spec *spec,
                     const int *count, int avoid)
{
    int r, choices = 0, others = 0, k;
    for (r = 0; r < spec->num_ranks; r++) {
        if (count[r] < spec->max_layers[r]) {
            choices++;
            if (r != avoid) others++;
        }
    }
    if (choices == 0) {
        return -1;
    }
    if (avoid < 0 || others == 0) {
        avoid = -1;
        others = choices;
    }
    k = th_rng_range(rng, 0, others - 1);
    for (r = 0; r < spec->num_ranks; r++) {
        if (count[r] < spec->max_layers[r] && r != avoid) {
            if (k == 0) return r;
            k--;
        }
    }
    return -1;
}

int ref_random_intervals(th_rng *rng, const ref_interval_spec *spec,
                         ref_interval *out)
{
    int count[256];
    int want, i, prev_rank = -1, n = 0;
    float z;

    if (spec->num_ranks < 1 || spec->num_ranks > 256) {
        return 0;
    }
    memset(count, 0, sizeof(count));
    if (!(th_rng_unit(rng) < spec->density) || spec->max_intervals < 1) {
        return 0;
    }
    want = th_rng_range(rng, 1, spec->max_intervals);
    /* where the range starts: now and then exactly 0 or -0 */
    switch (th_rng_range(rng, 0, 5)) {
      case 0: z = 0.0f; break;
      case 1: z = -0.0f; break;
      default: z = (float)(0.4 * unit24(rng)); break;
    }
    for (i = 0; i < want; i++) {
        ref_interval *f = &out[n];
        double c[4];
        ref_image one;
        double room = 1.0 - (double)z, len;
        int r = pick_rank(rng, spec, count, spec->alternate ? prev_rank
                                                            : -1);
        int force_gap = 0;
        if (r < 0) {
            break;
        }
        if (spec->alternate && r == prev_rank) {
            /* only the last rank has room: it does not meet itself */
            force_gap = 1;
        }
        if (n > 0 && (force_gap || th_rng_unit(rng) < spec->gap)) {
            /* a gap: the next front lies strictly behind the last back */
            float next = (float)((double)z + room * 0.25 * unit24(rng));
            if (next > z) {
                z = next;
            } else if (z < 1.0f) {
                z = nextafterf(z, 2.0f);
            }
            room = 1.0 - (double)z;
            if (!(z > out[n - 1].back)) {
                /* no room for a gap: stop */
                break;
            }
        }
        if (!(z < 1.0f)) {
            /* no room left for an interval of nonzero length: stop */
            break;
        }
        len = room * 2.0 * unit24(rng) / (double)(want - i + 1);
        f->front = z;
        f->back = (float)((double)z + len);
        if (f->back > 1.0f) f->back = 1.0f;
        if (!(f->back > f->front)) {
            /* never zero length (invalid input): at least one float step,
             * which z < 1 leaves room for */
            f->back = nextafterf(f->front, 2.0f);
        }
        f->rank = r;
        random_color(rng, spec->color_format, 1, c);
        memset(f->color, 0, sizeof(f->color));
        one.width = one.height = 1;
        one.color = c;
        one.depth = NULL;
        ref_image_export(&one, spec->color_format, ICET_IMAGE_DEPTH_NONE,
                         f->color, NULL);
        /* the next one starts exactly here */
        z = f->back;
        count[r]++;
        prev_rank = r;
        n++;
    }
    return n;
}

int ref_export_intervals(IceTEnum color_format, const ref_interval *f,
                         int n, int rank, int num_layers, int garbage,
                         void *color, float *depth)
{
    size_t cb = ref_color_bytes(color_format);
    unsigned char *cp = (unsigned char *)color;
    int i, l = 0;
    for (i = 0; i < n; i++) {
        l += f[i].rank == rank;
    }
    if (l > num_layers) {
        return -1;
    }
    l = 0;
    for (i = 0; i < n; i++) {
        if (f[i].rank != rank) continue;
        memcpy(cp + cb * (size_t)l, f[i].color, cb);
        depth[2 * l] = f[i].front;
        depth[2 * l + 1] = f[i].back;
        l++;
    }
    for (i = l; i < num_layers; i++) {
        unsigned char *e = cp + cb * (size_t)i;
        memset(e, garbage ? 0x5A : 0, cb);
        /* alpha 0 makes the slot empty */
        if (color_format == ICET_IMAGE_COLOR_RGBA_UBYTE) {   /* a byte alpha */
            e[3] = 0;
        } else {
            float zero = 0.0f;
            memcpy(e + 12, &zero, 4);
        }
        depth[2 * i] = garbage ? NAN : 1.0f;
        depth[2 * i + 1] = garbage ? NAN : 1.0f;
    }
    return l;
}
