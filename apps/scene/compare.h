/* compare.h - serial references and error measures for the scene.
 *
 * Independent of IceT: the layered reference merges every image's
 * fragments per pixel by depth and blends them back to front in double;
 * the classic reference blends whole per-rank images in a given order.
 * Images are premultiplied RGBA float, pixels bottom-up as in raycast.h.
 */
#ifndef SCENE_COMPARE_H
#define SCENE_COMPARE_H

#include <stddef.h>

#include "camera.h"
#include "decomposition.h"
#include "raycast.h"

/* out = background, then every fragment of every image over it from the
 * back-most to the front-most (ties in depth: lower image index, then
 * lower layer, in front).  Images with num_layers 0 contribute nothing;
 * all others must share width/height (out has width*height*4 floats).
 * bg NULL means transparent black.  Returns 0, or -1 on mismatch. */
int scene_reference_composite(const scene_layered *images, int num_images,
                              int width, int height, const float bg[4],
                              float *out);

/* Classic ordered blending: images[order[0]] in front, then the rest, all
 * over bg (NULL: transparent black). */
void scene_classic_composite(const float *const *images, const int *order,
                             int num_images, size_t pixels, const float bg[4],
                             float *out);

/* Ranks sorted front to back by the distance from the camera to the
 * centroid of their blocks (view depth for orthographic cameras) - the
 * order applications use for classic compositing. */
void scene_rank_order(const scene_decomp *d, const scene_camera *cam, int *order);

/* RMSE and largest absolute difference over all four channels. */
void scene_image_error(const float *a, const float *b, size_t pixels,
                       double *rmse, double *max_abs);

/* out = rgba over bg (NULL: black), premultiplied result. */
void scene_over_background(const float *rgba, size_t pixels, const float bg[4],
                           float *out);

/* Opaque heat map of max |a - b| per pixel: 0 black, scale and above
 * white, through red and yellow. */
void scene_error_heatmap(const float *a, const float *b, size_t pixels,
                         double scale, float *out);

#endif
