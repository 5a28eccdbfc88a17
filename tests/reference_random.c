/* reference_random.c - deterministic random test images whose values are
 * exact in the library's formats, so export -> library -> import loses
 * nothing and every difference is the library's. */

#include "reference.h"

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
