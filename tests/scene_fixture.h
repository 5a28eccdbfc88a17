/* scene_fixture.h - the rendered layered image the scene file tests
 * (t_scene_store.c, t_scene_exr.c) write and read back: rank 1 of a
 * 31^3 volume in 3x3x3 blocks dealt diagonally over 3 ranks, 64x40, at
 * most 2 layers rendered.  Include after harness.h. */
#ifndef ICET_TEST_SCENE_FIXTURE_H
#define ICET_TEST_SCENE_FIXTURE_H

#include "scene/raycast.h"

/* Renders it into img (checked: a multi-layer image comes out). */
static void scene_fixture_render(scene_layered *img)
{
    scene_volume_params vp;
    scene_decomp d;
    scene_camera cam;
    scene_tf tf;
    scene_domain dom;
    int nb[3] = {3, 3, 3};

    scene_volume_params_default(&vp);
    vp.dim[0] = vp.dim[1] = vp.dim[2] = 31;
    scene_decomp_create(vp.dim, nb, 3, SCENE_ASSIGN_DIAGONAL, 0, &d);
    scene_camera_orbit(&cam, vp.dim, 64, 40, 60, 15, 1.7, 1);
    scene_tf_default(&tf, 0.5f, 0.4f);
    TH_CHECK(scene_domain_for_rank(&vp, &d, 1, &dom) == 0, "domain");
    TH_CHECK(scene_render_layered(&dom, &cam, &tf, 2, img, NULL) == 0,
             "render");
    TH_CHECK(img->num_layers >= 2, "want a multi-layer image, got %d",
             img->num_layers);
    scene_domain_free(&dom);
    scene_decomp_free(&d);
}

#endif /* ICET_TEST_SCENE_FIXTURE_H */
