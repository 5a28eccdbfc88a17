/* png_io.h - 8-bit PNG output of premultiplied float images (libpng).
 *
 * Input images are RGBA float, premultiplied, pixels bottom-up (raycast.h);
 * the PNG is top-down, opaque RGB: each pixel is composited over the
 * background colour, clamped to [0,1] and rounded to 8 bits (no gamma). */
#ifndef SCENE_PNG_IO_H
#define SCENE_PNG_IO_H

/* Returns 0, or -1 (bad arguments, file or libpng error). bg NULL = black. */
int scene_png_write(const char *path, int width, int height,
                    const float *rgba, const float bg[3]);

/* num images of equal size in a row, `gap` background pixels apart. */
int scene_png_write_row(const char *path, int width, int height, int num,
                        const float *const *images, const float bg[3], int gap);

#endif
