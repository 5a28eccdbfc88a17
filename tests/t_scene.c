/* ranks: 1 */
/* t_scene.c - the main job's scene (apps/scene): volume determinism,
 * non-convex decompositions, camera mapping, layered image invariants, and
 * the central property: every rank's fragments merged by depth equal the
 * single-rank ground truth to float rounding, while per-rank pre-blended
 * images in centroid order do not (on a non-convex decomposition). */
#include "harness.h"

#include "scene/compare.h"
#include "scene/raycast.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Layered composite vs ground truth: fragments are accumulated in double
 * and rounded to float once, so a few float ulps of 1 are expected; the
 * bound leaves ample room. */
#define LAYERED_BOUND 1e-5
/* What the classic path must at least get wrong somewhere on the
 * non-convex scenes below (observed 0.2-0.5). */
#define CLASSIC_MIN_ERROR 0.05

static void small_params(scene_volume_params *p, int n)
{
    scene_volume_params_default(p);
    p->dim[0] = p->dim[1] = p->dim[2] = n;
    p->seed = 7;
}

static void volume_tests(void)
{
    scene_volume_params p;
    scene_brick a, b, c, sub;
    int lo0[3] = {0, 0, 0}, all[3] = {33, 33, 33};
    int slo[3] = {5, 9, 12}, sdim[3] = {11, 7, 13}, bad[3] = {30, 0, 0}, zero[3] = {1, 0, 1};
    size_t i, n = 33u * 33u * 33u, mixed = 0;
    int x, y, z, in_range = 1, top = 1, bottom = 1, same = 1;

    th_config("scene: volume is deterministic and region-independent");
    small_params(&p, 33);
    TH_CHECK(scene_volume_generate(&p, lo0, all, &a) == 0, "generate");
    TH_CHECK(scene_volume_generate(&p, lo0, all, &b) == 0, "generate again");
    TH_CHECK(scene_brick_checksum(&a) == scene_brick_checksum(&b), "same seed, other checksum");
    TH_CHECK(a.data && b.data && !memcmp(a.data, b.data, n * sizeof(float)), "same seed, other data");
    p.seed = 8;
    TH_CHECK(scene_volume_generate(&p, lo0, all, &c) == 0, "generate seed 8");
    TH_CHECK(scene_brick_checksum(&a) != scene_brick_checksum(&c), "seed does not matter");
    scene_brick_free(&c);
    p.seed = 7;
    TH_CHECK(scene_volume_generate(&p, slo, sdim, &sub) == 0, "generate region");
    for (z = 0; z < sdim[2] && sub.data && a.data; z++)
        for (y = 0; y < sdim[1]; y++)
            for (x = 0; x < sdim[0]; x++) {
                float v = sub.data[((size_t)z * sdim[1] + y) * sdim[0] + x];
                float w = a.data[((size_t)(z + slo[2]) * 33 + y + slo[1]) * 33 + x + slo[0]];
                if (memcmp(&v, &w, sizeof(float))) same = 0;
            }
    TH_CHECK(same, "a region differs from the same nodes of the whole volume");
    /* Threads generate z slabs (3 of 33 nodes: 11 each, a partial split
     * for 4): bitwise the whole volume, with its range. */
    for (x = 3; x <= 4; x++) {
        TH_CHECK(scene_volume_generate_threads(&p, lo0, all, x, &c) == 0, "threads %d", x);
        TH_CHECK(c.data && a.data && !memcmp(c.data, a.data, n * sizeof(float))
                 && c.min == a.min && c.max == a.max && c.dim[2] == 33,
                 "%d threads give another volume", x);
        scene_brick_free(&c);
    }
    TH_CHECK(scene_volume_generate_threads(&p, bad, sdim, 2, &c) == -1 && c.data == NULL,
             "threads: a region past the volume was accepted");
    for (i = 0; i < n && a.data; i++) {
        if (!(a.data[i] >= 0.0f && a.data[i] <= 1.0f)) in_range = 0;
        if (a.data[i] > 0.0f && a.data[i] < 1.0f) mixed++;
    }
    for (i = 0; i < 33u * 33u && a.data; i++) {
        if (a.data[i] != 0.0f) bottom = 0;                 /* light fluid below */
        if (a.data[n - 1 - i] != 1.0f) top = 0;            /* heavy fluid on top */
    }
    TH_CHECK(in_range, "density outside [0, 1]");
    TH_CHECK(bottom && top, "pure fluids are not exactly 0 below / 1 above");
    TH_CHECK(mixed > n / 20 && mixed < n * 3 / 4, "mixing layer holds %zu of %zu nodes", mixed, n);
    TH_CHECK(a.min == 0.0f && a.max == 1.0f, "range %g..%g", (double)a.min, (double)a.max);
    TH_CHECK(scene_volume_generate(&p, bad, zero, &c) == -1 && c.data == NULL,
             "a region of zero width was accepted");
    bad[0] = 25;
    bad[1] = 0;    /* 25 + 11 > 33 */
    TH_CHECK(scene_volume_generate(&p, bad, sdim, &c) == -1 && c.data == NULL,
             "a region past the volume was accepted");
    p.mix_width = 0.0f;
    TH_CHECK(scene_volume_params_check(&p) == -1, "mixing width 0 accepted");
    scene_brick_free(&a); scene_brick_free(&b); scene_brick_free(&sub);
    th_config_end();
}

static void decomposition_tests(void)
{
    int vol[3] = {49, 49, 49}, nb[3] = {4, 4, 4}, r, P;
    scene_decomp d;

    th_config("scene: decompositions keep a rank's blocks apart");
    for (P = 2; P <= 6; P++) {
        int total = 0, minb = 1 << 30, maxb = 0;
        TH_CHECK(scene_decomp_create(vol, nb, P, SCENE_ASSIGN_DIAGONAL, 1, &d) == 0, "create");
        TH_CHECK_INT(scene_decomp_face_contacts(&d, -1), 0);
        for (r = 0; r < P; r++) {
            int n = scene_decomp_rank_blocks(&d, r, NULL);
            total += n;
            if (n < minb) minb = n;
            if (n > maxb) maxb = n;
        }
        TH_CHECK_INT(total, 64);
        TH_CHECK(minb >= 2, "P=%d: a rank has %d blocks (domain would be convex)", P, minb);
        scene_decomp_free(&d);

        TH_CHECK(scene_decomp_create(vol, nb, P, SCENE_ASSIGN_RANDOM, 99, &d) == 0, "random");
        minb = 1 << 30; maxb = 0;
        for (r = 0; r < P; r++) {
            int n = scene_decomp_rank_blocks(&d, r, NULL);
            if (n < minb) minb = n;
            if (n > maxb) maxb = n;
        }
        TH_CHECK(maxb - minb <= 1, "random loads %d..%d", minb, maxb);
        TH_CHECK(scene_decomp_face_contacts(&d, -1) <= 2, "random: %d contacts",
                 scene_decomp_face_contacts(&d, -1));
        if (P >= 3) {
            scene_decomp e;
            TH_CHECK(scene_decomp_create(vol, nb, P, SCENE_ASSIGN_RANDOM, 100, &e) == 0, "seed 100");
            TH_CHECK(e.owner && d.owner && memcmp(e.owner, d.owner, 64 * sizeof(int)) != 0,
                     "P=%d: the seed does not change the random assignment", P);
            scene_decomp_free(&e);
        }
        scene_decomp_free(&d);
    }
    /* Round robin on 4x4x4 with 4 ranks: owner = ix, so every 4x4 yz plane
     * is one rank's: 2*4*3 contacts per plane. */
    TH_CHECK(scene_decomp_create(vol, nb, 4, SCENE_ASSIGN_ROUND_ROBIN, 0, &d) == 0, "rr");
    TH_CHECK_INT(scene_decomp_face_contacts(&d, -1), 96);
    TH_CHECK_INT(scene_decomp_face_contacts(&d, 2), 24);
    scene_decomp_free(&d);
    /* Slabs, 2 ranks: two planes each plus 16 x-contacts between them. */
    TH_CHECK(scene_decomp_create(vol, nb, 2, SCENE_ASSIGN_SLABS, 0, &d) == 0, "slabs");
    TH_CHECK_INT(scene_decomp_face_contacts(&d, -1), 128);
    scene_decomp_free(&d);
    {
        int v9[3] = {9, 9, 9}, b2[3] = {2, 1, 1}, lo[3], hi[3];
        double c[3];
        TH_CHECK(scene_decomp_create(v9, b2, 3, SCENE_ASSIGN_DIAGONAL, 0, &d) == 0, "2x1x1");
        scene_decomp_block_box(&d, 1, lo, hi);
        TH_CHECK(lo[0] == 4 && hi[0] == 8 && lo[1] == 0 && hi[1] == 8, "block 1 box");
        scene_decomp_rank_centroid(&d, 0, c);
        TH_CHECK(c[0] == 2.0 && c[1] == 4.0 && c[2] == 4.0, "centroid %g %g %g", c[0], c[1], c[2]);
        TH_CHECK_INT(scene_decomp_rank_blocks(&d, 2, NULL), 0);
        {
            double blo[3], bhi[3];
            TH_CHECK(scene_decomp_rank_bounds(&d, 1, blo, bhi) == 1 && blo[0] == 4.0
                     && bhi[0] == 8.0 && blo[2] == 0.0 && bhi[2] == 8.0, "rank 1 bounds");
            TH_CHECK(scene_decomp_rank_bounds(&d, 2, blo, bhi) == 0, "rank 2 has bounds");
        }
        scene_decomp_free(&d);
        b2[0] = 9;    /* 9 blocks over 8 cells */
        TH_CHECK(scene_decomp_create(v9, b2, 2, SCENE_ASSIGN_DIAGONAL, 0, &d) == -1,
                 "more blocks than cells accepted");
    }
    th_config_end();
}

static void camera_tests(void)
{
    int vol[3] = {40, 30, 20}, persp;
    th_config("scene: window depth and pixels follow the matrices");
    for (persp = 0; persp <= 1; persp++) {
        scene_camera cam;
        double pts[3][3] = {{0, 0, 0}, {39, 29, 19}, {12.5, 20.25, 3}};
        int i, k;
        TH_CHECK(scene_camera_orbit(&cam, vol, 70, 50, 40, 25, 2.0, persp) == 0, "orbit");
        if (persp) TH_CHECK(scene_camera_zoom(&cam, 1.5) == 0, "zoom");
        for (i = 0; i < 3; i++) {
            double e[4], clip[4], px, py, depth = scene_camera_depth(&cam, pts[i]);
            for (k = 0; k < 4; k++)
                e[k] = cam.modelview[k] * pts[i][0] + cam.modelview[4 + k] * pts[i][1]
                     + cam.modelview[8 + k] * pts[i][2] + cam.modelview[12 + k];
            for (k = 0; k < 4; k++)
                clip[k] = cam.projection[k] * e[0] + cam.projection[4 + k] * e[1]
                        + cam.projection[8 + k] * e[2] + cam.projection[12 + k] * e[3];
            TH_CHECK(fabs(depth - 0.5 * (clip[2] / clip[3] + 1.0)) < 1e-12,
                     "depth %.17g vs matrices %.17g", depth, 0.5 * (clip[2] / clip[3] + 1.0));
            TH_CHECK(depth > 0.0 && depth < 1.0, "volume point at depth %g", depth);
            TH_CHECK(scene_camera_project(&cam, pts[i], &px, &py), "project");
            TH_CHECK(fabs(px - (0.5 * (clip[0] / clip[3] + 1.0) * 70 - 0.5)) < 1e-9
                     && fabs(py - (0.5 * (clip[1] / clip[3] + 1.0) * 50 - 0.5)) < 1e-9,
                     "pixel coordinates disagree with the matrices");
        }
        {
            /* A point on pixel (17, 33)'s ray projects onto that pixel. */
            float o[3], d[3];
            double q[3], px, py;
            scene_camera_ray(&cam, 17, 33, o, d);
            for (k = 0; k < 3; k++) q[k] = (double)o[k] + 60.0 * d[k];
            TH_CHECK(scene_camera_project(&cam, q, &px, &py), "project");
            TH_CHECK(fabs(px - 17) < 1e-3 && fabs(py - 33) < 1e-3, "ray hits %g %g", px, py);
        }
    }
    {
        scene_camera cam;
        TH_CHECK(scene_camera_orbit(&cam, vol, 70, 50, 0, 0, 1.0, 1) == -1, "camera inside accepted");
    }
    th_config_end();
}

/* Checks the layered-buffer contract; returns the number of bad pixels. */
static int layered_invariants(const scene_layered *img)
{
    size_t p, pixels = (size_t)img->width * img->height;
    int bad = 0, L = img->num_layers;
    for (p = 0; p < pixels; p++) {
        int l, empty = 0, ok = 1;
        float prev = -1.0f;
        for (l = 0; l < L; l++) {
            const float *c = img->color + (p * L + l) * 4;
            float z = img->depth[p * L + l];
            if (c[3] == 0.0f) empty = 1;
            if (empty) {
                if (c[0] != 0.0f || c[1] != 0.0f || c[2] != 0.0f || c[3] != 0.0f || z != 1.0f) ok = 0;
            } else {
                if (!(c[3] > 0.0f && c[3] <= 1.0f) || !(z > prev) || !(z > 0.0f && z < 1.0f)) ok = 0;
                if (c[0] < 0.0f || c[0] > c[3] * 1.0001f + 1e-7f) ok = 0;   /* premultiplied */
                prev = z;
            }
        }
        bad += !ok;
    }
    return bad;
}

/* Renders the scene on P virtual ranks and compares both composites. */
static void composite_case(const char *label, int n, int blocks, int P, scene_assign assign,
                           double az, double el, int persp, int expect_artefacts,
                           const scene_camera *fixed)
{
    scene_volume_params vp;
    scene_decomp d;
    scene_camera cam;
    scene_tf tf;
    scene_domain whole, dom;
    scene_layered img[8];
    scene_render_stats st;
    const int W = fixed ? fixed->width : 64, H = fixed ? fixed->height : 48;
    const size_t pixels = (size_t)W * H;
    float *gt = (float *)malloc(pixels * 16), *lay = (float *)malloc(pixels * 16);
    float *cls = (float *)malloc(pixels * 16), *flat[8];
    int nb[3], order[8], r, empty = 0, drawn = 0;
    double lrmse, lmax, crmse, cmax;

    th_config("scene: %s", label);
    small_params(&vp, n);
    nb[0] = nb[1] = nb[2] = blocks;
    TH_CHECK(scene_decomp_create(vp.dim, nb, P, assign, 3, &d) == 0, "decomposition");
    if (fixed) cam = *fixed;
    else TH_CHECK(scene_camera_orbit(&cam, vp.dim, W, H, az, el, 1.8, persp) == 0, "camera");
    TH_CHECK(scene_tf_default(&tf, 0.5f, 0.4f) == 0, "transfer function");
    TH_CHECK(scene_domain_whole(&vp, &whole) == 0, "whole domain");
    TH_CHECK(gt && lay && cls && scene_render_flat(&whole, &cam, &tf, 2, gt, NULL, NULL) == 0,
             "ground truth");
    for (r = 0; r < P; r++) {
        int nblocks = scene_decomp_rank_blocks(&d, r, NULL);
        flat[r] = (float *)calloc(pixels * 4, sizeof(float));
        TH_CHECK(scene_domain_for_rank(&vp, &d, r, &dom) == 0, "rank %d domain", r);
        TH_CHECK(scene_render_layered(&dom, &cam, &tf, 1 + r % 2, &img[r], &st) == 0, "render %d", r);
        TH_CHECK(img[r].num_layers <= nblocks, "rank %d: %d layers from %d blocks", r,
                 img[r].num_layers, nblocks);
        TH_CHECK_INT(layered_invariants(&img[r]), 0);
        empty += st.pieces_empty;
        drawn += st.pieces_drawn;
        if (flat[r]) scene_layered_flatten(&img[r], flat[r], NULL);
        scene_domain_free(&dom);
    }
    TH_CHECK(empty > 0 && drawn > 0, "no empty blocks skipped (%d) or none drawn (%d)", empty, drawn);
    TH_CHECK(scene_reference_composite(img, P, W, H, NULL, lay) == 0, "reference composite");
    scene_rank_order(&d, &cam, order);
    scene_classic_composite((const float *const *)flat, order, P, pixels, NULL, cls);
    scene_image_error(lay, gt, pixels, &lrmse, &lmax);
    scene_image_error(cls, gt, pixels, &crmse, &cmax);
    printf("  %s: layered max %.3g rmse %.3g; classic max %.3g rmse %.3g\n", label,
           lmax, lrmse, cmax, crmse);
    TH_CHECK(lmax <= LAYERED_BOUND, "layered max error %g > %g", lmax, LAYERED_BOUND);
    {
        double alpha = 0.0;
        size_t p;
        for (p = 0; p < pixels; p++) alpha += gt[p * 4 + 3];
        TH_CHECK(alpha > 0.05 * pixels, "ground truth nearly empty (mean alpha %g)", alpha / pixels);
    }
    if (expect_artefacts)
        TH_CHECK(cmax > CLASSIC_MIN_ERROR && crmse > 100.0 * lrmse,
                 "classic error too small: max %g rmse %g (layered %g)", cmax, crmse, lrmse);
    else
        TH_CHECK(cmax <= LAYERED_BOUND, "convex slabs: classic error %g", cmax);
    for (r = 0; r < P; r++) { scene_layered_free(&img[r]); free(flat[r]); }
    scene_domain_free(&whole);
    scene_decomp_free(&d);
    free(gt); free(lay); free(cls);
    th_config_end();
}

static void render_details(void)
{
    scene_volume_params vp;
    scene_decomp d;
    scene_camera cam;
    scene_tf tf;
    scene_domain dom;
    scene_layered one, two, none;
    int nb[3] = {2, 1, 1};

    th_config("scene: threads agree bitwise, empty ranks give no layers, bad input");
    small_params(&vp, 33);
    scene_decomp_create(vp.dim, nb, 3, SCENE_ASSIGN_DIAGONAL, 0, &d);
    scene_camera_orbit(&cam, vp.dim, 37, 29, 200, -15, 2.5, 1);
    scene_tf_default(&tf, 0.7f, 0.3f);
    TH_CHECK(scene_domain_for_rank(&vp, &d, 0, &dom) == 0, "domain");
    TH_CHECK(scene_render_layered(&dom, &cam, &tf, 1, &one, NULL) == 0, "1 thread");
    TH_CHECK(scene_render_layered(&dom, &cam, &tf, 3, &two, NULL) == 0, "3 threads");
    TH_CHECK(one.num_layers == 1 && two.num_layers == 1, "layers %d %d", one.num_layers, two.num_layers);
    TH_CHECK(one.color && two.color && !memcmp(one.color, two.color, (size_t)37 * 29 * 4 * sizeof(float))
             && !memcmp(one.depth, two.depth, (size_t)37 * 29 * sizeof(float)), "threads differ");
    scene_domain_free(&dom);
    TH_CHECK(scene_domain_for_rank(&vp, &d, 2, &dom) == 0 && dom.num_pieces == 0, "rank 2 has nothing");
    TH_CHECK(scene_render_layered(&dom, &cam, &tf, 1, &none, NULL) == 0, "render nothing");
    TH_CHECK(none.num_layers == 0 && none.color == NULL && none.depth == NULL, "empty rank buffers");
    TH_CHECK(scene_render_layered(NULL, &cam, &tf, 1, &none, NULL) == -1, "NULL domain accepted");
    TH_CHECK(scene_tf_default(&tf, 0.0f, 0.3f) == -1, "step 0 accepted");
    scene_layered_free(&one); scene_layered_free(&two);
    scene_domain_free(&dom);
    scene_decomp_free(&d);
    th_config_end();
}

/* Orthographic rays along -x whose pixel centres lie exactly on the block
 * faces y = 10, 20, 30 and z = 10, 20, 30 of a 41^3 volume cut 4x4x4, with
 * samples landing exactly on the faces x = 10, 20, 30: every sample on a
 * face must be taken once, by the block whose half-open box holds it. */
static void on_faces_camera(scene_camera *cam)
{
    int vol[3] = {41, 41, 41};
    scene_camera_orbit(cam, vol, 41, 41, 0.0, 0.0, 2.0, 0);
    cam->eye[0] = 100.0; cam->eye[1] = 20.0; cam->eye[2] = 20.0;
    cam->forward[0] = -1.0; cam->forward[1] = 0.0; cam->forward[2] = 0.0;
    cam->right[0] = 0.0; cam->right[1] = 1.0; cam->right[2] = 0.0;
    cam->up[0] = 0.0; cam->up[1] = 0.0; cam->up[2] = 1.0;
    cam->half_w = cam->half_h = 20.5;     /* pixel (x, y) at y = x, z = y */
    cam->near_d = 50.0;
    cam->far_d = 110.0;
}

int t_scene(void)
{
    scene_camera faces;
    volume_tests();
    decomposition_tests();
    camera_tests();
    composite_case("4 ranks diagonal 4^3 blocks perspective: layered exact, classic off",
                   41, 4, 4, SCENE_ASSIGN_DIAGONAL, 30.0, 20.0, 1, 1, NULL);
    composite_case("3 ranks random 3^3 blocks orthographic from below",
                   36, 3, 3, SCENE_ASSIGN_RANDOM, 123.0, -35.0, 0, 1, NULL);
    composite_case("5 ranks diagonal 4x4x4 blocks, grazing view",
                   41, 4, 5, SCENE_ASSIGN_DIAGONAL, 0.0, 0.0, 1, 1, NULL);
    composite_case("2 ranks convex slabs: classic is exact too",
                   41, 4, 2, SCENE_ASSIGN_SLABS, 75.0, 30.0, 1, 0, NULL);
    on_faces_camera(&faces);
    composite_case("4 ranks, rays and samples exactly on block faces",
                   41, 4, 4, SCENE_ASSIGN_DIAGONAL, 0.0, 0.0, 0, 1, &faces);
    render_details();
    return 0;
}
