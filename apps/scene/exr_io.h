/* exr_io.h - OpenEXR files of the scene's images (OpenEXR C API).
 *
 * Images here are bottom-up (raycast.h); EXR rows are top-down, so rows
 * are flipped on the way in and out and a round trip is the identity.
 * Colour is premultiplied, as EXR expects.
 *
 * Flat: scanline file, ZIP compression, FLOAT channels A B G R (and Z when
 * a depth buffer is given).
 * Deep: deep scanline file, no compression, one sample per active
 * fragment, FLOAT channels A B G R Z, samples front to back (increasing
 * Z, the window depth) - what compositing tools expect of deep images.
 * A file of volumes adds ZBack, each sample's exit depth (OpenEXR's
 * channel for volumetric deep samples: the sample spans [Z, ZBack]).
 */
#ifndef SCENE_EXR_IO_H
#define SCENE_EXR_IO_H

#include "raycast.h"

/* 0 on success, -1 on any failure (message on stderr). depth may be NULL. */
int scene_exr_write_rgba(const char *path, int width, int height,
                         const float *rgba, const float *depth);
/* Reads a flat RGBA (optionally Z) float/half scanline file: *rgba gets
 * width*height*4 floats (missing channels: colour 0, alpha 1), *depth
 * width*height floats or NULL if there is no Z (pass depth NULL to skip).
 * Free with free(). */
int scene_exr_read_rgba(const char *path, int *width, int *height,
                        float **rgba, float **depth);

/* Writes the active fragments of a layered image as a deep scanline file
 * (A B G R Z; img->back is not read). */
int scene_exr_write_deep(const char *path, const scene_layered *img);
/* The same with ZBack from img->back (-1 if it has layers but no back). */
int scene_exr_write_deep_volume(const char *path, const scene_layered *img);
/* Reads a deep scanline file written by either into a layered image whose
 * num_layers is the largest sample count of any pixel (empty slots colour
 * 0, depths 1); out->back is set (raycast.h) when the file has ZBack and
 * samples, NULL otherwise.  Free with scene_layered_free(). */
int scene_exr_read_deep(const char *path, scene_layered *out);

#endif
