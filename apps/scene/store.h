/* store.h - rendered layered images kept on disk, so that compositing
 * runs (benchmarks, the main job's -load-render) reuse one render.
 *
 * A file holds one scene_layered exactly as rendered plus a text key that
 * names what was rendered (volume, blocks, camera, rank, ...).  A reader
 * passes the key it expects and gets an error naming both if they differ,
 * so a stale file is never composited as another configuration.
 *
 * Layout, host byte order (the marker tells a foreign-endian file):
 *   8 bytes "SCNLAYR1", u32 0x01020304, u32 key length n (< 4096),
 *   n key bytes, i32 width, height, num_layers,
 *   width*height*num_layers*4 float colour, then as many /4 float depths.
 * "SCNLAYR2" is the same followed by as many float exit depths (back).
 */
#ifndef SCENE_STORE_H
#define SCENE_STORE_H

#include "raycast.h"

#define SCENE_STORE_KEY_MAX 4096

/* 0, or -1 (message on stderr).  Colour and front depths only
 * ("SCNLAYR1"); img->back is not read. */
int scene_store_write(const char *path, const char *key, const scene_layered *img);
/* The same with the exit depths ("SCNLAYR2"); -1 if img has layers but no
 * back. */
int scene_store_write_back(const char *path, const char *key, const scene_layered *img);

/* 0; -1 if the file is missing, short or corrupt; -2 if its key differs
 * from `key` (key NULL accepts any).  Messages on stderr.  Reads both
 * formats: out->back is set (in depth's block, raycast.h) for a
 * "SCNLAYR2" file with layers, NULL otherwise.  On failure *out is zeroed;
 * free with scene_layered_free(). */
int scene_store_read(const char *path, const char *key, scene_layered *out);

#endif
