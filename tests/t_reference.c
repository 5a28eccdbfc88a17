/* ranks: 1 */
/* t_reference.c - the reference compositor and encoders (reference.h)
 * against values computed by hand, so the cross-check tests stand on
 * something independently verified.  The encoders: t_reference_sparse.c. */

#include "harness.h"
#include "reference.h"

#include <math.h>
#include <string.h>

#define NEAR(a, b) (fabs((a) - (b)) <= 1e-12)

static int near4(const double *x, double r, double g, double b, double a)
{
    return NEAR(x[0], r) && NEAR(x[1], g) && NEAR(x[2], b) && NEAR(x[3], a);
}

static void check_blending(void)
{
    double f[4] = {0.5, 0.0, 0.0, 0.5}, b[4] = {0.0, 0.5, 0.0, 0.5}, o[4];
    double bg[4] = {0.0, 0.0, 1.0, 1.0};
    ref_image imgs[3], out;
    int order[3] = {2, 0, 1}, i;

    th_config("reference: over, ordered blend, background correction");
    ref_over(f, b, o);
    TH_CHECK(near4(o, 0.5, 0.25, 0.0, 0.75), "over: %g %g %g %g",
             o[0], o[1], o[2], o[3]);
    ref_over(f, f, f); /* aliasing */
    TH_CHECK(near4(f, 0.75, 0.0, 0.0, 0.75), "over in place: %g %g %g %g",
             f[0], f[1], f[2], f[3]);

    /* A hand-worked blend (acc = c + (1 - a)*acc, back to front) as three
     * images: red (a .5) in front of two greens (a .5) gives
     * (0.5, 0.375, 0, 0.875). */
    for (i = 0; i < 3; i++) {
        ref_image_init(&imgs[i], 1, 1);
    }
    ref_image_init(&out, 1, 1);
    imgs[2].color[0] = 0.5; imgs[2].color[3] = 0.5;   /* front: red */
    imgs[0].color[1] = 0.5; imgs[0].color[3] = 0.5;
    imgs[1].color[1] = 0.5; imgs[1].color[3] = 0.5;
    ref_blend_ordered(imgs, order, 3, &out);
    TH_CHECK(near4(out.color, 0.5, 0.375, 0.0, 0.875),
             "ordered blend: %g %g %g %g", out.color[0], out.color[1],
             out.color[2], out.color[3]);
    ref_blend_composite(&imgs[2], &imgs[0], &out);
    TH_CHECK(near4(out.color, 0.5, 0.25, 0.0, 0.75), "blend composite");

    /* (0.2,0,0,0.4) over opaque blue = (0.2, 0, 0.6, 1) */
    out.color[0] = 0.2; out.color[1] = 0.0; out.color[2] = 0.0;
    out.color[3] = 0.4;
    ref_correct_background(&out, bg);
    TH_CHECK(near4(out.color, 0.2, 0.0, 0.6, 1.0), "correction: %g %g %g %g",
             out.color[0], out.color[1], out.color[2], out.color[3]);
    for (i = 0; i < 3; i++) {
        ref_image_free(&imgs[i]);
    }
    ref_image_free(&out);
    th_config_end();
}

static void check_z(void)
{
    ref_image a, b, out, three[3];
    double bg[4] = {0.25, 0.5, 0.75, 1.0};
    int order[3] = {1, 2, 0}, i;

    th_config("reference: z composite, ties keep the first argument");
    ref_image_init(&a, 3, 1);
    ref_image_init(&b, 3, 1);
    ref_image_init(&out, 3, 1);
    for (i = 0; i < 3; i++) {
        a.color[4 * i] = 1.0;   /* a is red, b green */
        b.color[4 * i + 1] = 1.0;
    }
    a.depth[0] = 0.5; b.depth[0] = 0.5;   /* tie: a */
    a.depth[1] = 0.5; b.depth[1] = 0.25;  /* b nearer */
    a.depth[2] = 1.0; b.depth[2] = 1.0;   /* both empty */
    ref_z_composite(&a, &b, &out);
    TH_CHECK(out.color[0] == 1.0 && out.depth[0] == 0.5, "tie kept a");
    TH_CHECK(out.color[5] == 1.0 && out.depth[1] == 0.25, "b nearer won");
    ref_fill_empty(&out, bg);
    TH_CHECK(near4(out.color + 8, 0.25, 0.5, 0.75, 1.0) && out.depth[2] == 1.0,
             "empty pixel got the background");
    TH_CHECK(out.color[0] == 1.0, "fill_empty touched an active pixel");

    /* three images, order {1,2,0}: equal depths go to image 1 first */
    for (i = 0; i < 3; i++) {
        ref_image_init(&three[i], 1, 1);
        three[i].color[i] = 1.0;
        three[i].depth[0] = 0.5;
    }
    ref_image_free(&out);
    ref_image_init(&out, 1, 1);
    ref_z_ordered(three, order, 3, &out);
    TH_CHECK(out.color[1] == 1.0, "ordered tie went to the first in order");
    three[0].depth[0] = 0.125;
    ref_z_ordered(three, order, 3, &out);
    TH_CHECK(out.color[0] == 1.0 && out.depth[0] == 0.125, "nearest won");
    for (i = 0; i < 3; i++) {
        ref_image_free(&three[i]);
    }
    ref_image_free(&a);
    ref_image_free(&b);
    ref_image_free(&out);
    th_config_end();
}

static void check_conversion(void)
{
    ref_image img;
    unsigned char ub[8];
    float fl[8], z[2] = {0.0f, 0.0f};

    th_config("reference: conversion rounds to nearest and clamps");
    TH_CHECK_INT(ref_to_ubyte(0.5), 128);
    TH_CHECK_INT(ref_to_ubyte(127.4 / 255.0), 127);
    TH_CHECK_INT(ref_to_ubyte(127.6 / 255.0), 128);
    TH_CHECK_INT(ref_to_ubyte(0.001), 0);
    TH_CHECK_INT(ref_to_ubyte(0.002), 1);
    TH_CHECK_INT(ref_to_ubyte(-0.1), 0);
    TH_CHECK_INT(ref_to_ubyte(1.2), 255);
    TH_CHECK_INT(ref_to_ubyte(1.0), 255);
    TH_CHECK_INT(ref_to_ubyte(NAN), 0);

    ref_image_init(&img, 2, 1);
    img.color[0] = 1.0; img.color[1] = 0.5; img.color[2] = 0.0;
    img.color[3] = 0.25; img.color[7] = 1.0; img.depth[0] = 0.75;
    ref_image_export(&img, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                     ub, z);
    TH_CHECK(ub[0] == 255 && ub[1] == 128 && ub[2] == 0 && ub[3] == 64 &&
             ub[4] == 0 && ub[7] == 255, "ubyte export %u %u %u %u", ub[0],
             ub[1], ub[2], ub[3]);
    TH_CHECK(z[0] == 0.75f && z[1] == 1.0f, "depth export %g %g", z[0], z[1]);
    ref_image_export(&img, ICET_IMAGE_COLOR_RGB_FLOAT, ICET_IMAGE_DEPTH_NONE,
                     fl, NULL);
    TH_CHECK(fl[0] == 1.0f && fl[1] == 0.5f && fl[2] == 0.0f && fl[3] == 0.0f
             && fl[5] == 0.0f, "rgb float export drops alpha");
    fl[0] = 0.125f; fl[1] = 0.25f; fl[2] = 0.5f;
    ref_image_import(&img, ICET_IMAGE_COLOR_RGB_FLOAT, ICET_IMAGE_DEPTH_NONE,
                     fl, z);
    TH_CHECK(near4(img.color, 0.125, 0.25, 0.5, 1.0) && img.depth[0] == 1.0,
             "rgb float import: alpha 1, depth NONE gives 1");
    ub[0] = 51; ub[1] = 102; ub[2] = 0; ub[3] = 255;
    ref_image_import(&img, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                     ub, NULL);
    TH_CHECK(near4(img.color, 0.2, 0.4, 0.0, 1.0), "ubyte import /255");
    ref_image_free(&img);
    th_config_end();
}

static void check_fragments(void)
{
    /* the red-over-two-greens case above as one pixel's fragments, given
     * out of order */
    float col[3][4] = {{0, .5f, 0, .5f}, {.5f, 0, 0, .5f}, {0, .5f, 0, .5f}};
    float dep[3] = {0.4f, 0.1f, 0.2f};
    unsigned char u[2][4] = {{200, 0, 0, 255}, {10, 0, 0, 128}};
    unsigned char v[2][4] = {{10, 0, 0, 128}, {200, 0, 0, 255}};
    float tie[2] = {0.0f, -0.0f}, tie2[2] = {-0.0f, 0.0f};
    double zero[4] = {0, 0, 0, 0}, bg[4] = {0, 0, 1, 1}, o[4], o2[4];

    th_config("reference: fragment lists sort by depth then colour bytes");
    ref_blend_fragments(ICET_IMAGE_COLOR_RGBA_FLOAT, col, dep, 3, zero, o);
    TH_CHECK(near4(o, 0.5, 0.375, 0.0, 0.875), "3 fragments: %g %g %g %g",
             o[0], o[1], o[2], o[3]);
    ref_blend_fragments(ICET_IMAGE_COLOR_RGBA_FLOAT, col, dep, 0, bg, o);
    TH_CHECK(near4(o, 0, 0, 1, 1), "no fragment gives the background");
    /* Equal depth (+0 and -0): bytes {10,...} sort first, so it is in
     * front: r = 10/255 + 200/255*(127/255) = 27950/65025. */
    ref_blend_fragments(ICET_IMAGE_COLOR_RGBA_UBYTE, u, tie, 2, zero, o);
    ref_blend_fragments(ICET_IMAGE_COLOR_RGBA_UBYTE, v, tie2, 2, zero, o2);
    TH_CHECK(NEAR(o[0], 27950.0 / 65025.0), "tie: r = %.12f", o[0]);
    TH_CHECK(NEAR(o[3], (128.0 * 255 + 255 * 127.0) / 65025.0),
             "tie: a = %.12f", o[3]);
    TH_CHECK(near4(o2, o[0], o[1], o[2], o[3]),
             "tie result depends on input order");
    /* over an opaque background: alpha must become 1 */
    ref_blend_fragments(ICET_IMAGE_COLOR_RGBA_UBYTE, u, tie, 2, bg, o);
    TH_CHECK(NEAR(o[3], 1.0), "fragments over opaque bg: a = %g", o[3]);
    th_config_end();
}

int t_reference(void)
{
    check_blending();
    check_z();
    check_conversion();
    check_fragments();
    return 0;
}
