/* png_io.c - PNG writing through libpng's simplified-free core API. */
#include "png_io.h"

#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>

static unsigned char to_byte(double v)
{
    if (!(v > 0.0)) return 0;
    if (v >= 1.0) return 255;
    return (unsigned char)(v * 255.0 + 0.5);
}

/* Writes rows (top first) of an RGB8 buffer.  `volatile` keeps the file
 * pointer valid across libpng's longjmp. */
static int write_rgb8(const char *path, int width, int height,
                      unsigned char *rgb)
{
    FILE *volatile fp;
    png_structp png;
    png_infop info;
    int y;
    fp = fopen(path, "wb");
    if (!fp) return -1;
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        fclose(fp);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(fp);
        return -1;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; y++)
        png_write_row(png, rgb + (size_t)y * (size_t)width * 3);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return fclose(fp) == 0 ? 0 : -1;
}

int scene_png_write_row(const char *path, int width, int height, int num,
                        const float *const *images, const float bg[3], int gap)
{
    static const float black[3] = {0.0f, 0.0f, 0.0f};
    unsigned char *rgb;
    int total_w, i, x, y, rc;
    if (!path || !images || width < 1 || height < 1 || num < 1 || gap < 0
        || height > 32768 || width > 32768 / num)
        return -1;
    if (!bg) bg = black;
    total_w = num * width + (num - 1) * gap;
    rgb = (unsigned char *)malloc((size_t)total_w * (size_t)height * 3);
    if (!rgb) return -1;
    for (y = 0; y < height; y++) {
        unsigned char *row = rgb + (size_t)y * (size_t)total_w * 3;
        for (x = 0; x < total_w; x++) {
            row[x * 3 + 0] = to_byte(bg[0]);
            row[x * 3 + 1] = to_byte(bg[1]);
            row[x * 3 + 2] = to_byte(bg[2]);
        }
        for (i = 0; i < num; i++) {
            /* PNG rows go top-down, ours bottom-up. */
            const float *src = images[i] + (size_t)(height - 1 - y) * (size_t)width * 4;
            unsigned char *dst = row + (size_t)i * (size_t)(width + gap) * 3;
            if (!images[i]) continue;
            for (x = 0; x < width; x++) {
                double tr = 1.0 - (double)src[x * 4 + 3];
                int c;
                for (c = 0; c < 3; c++)
                    dst[x * 3 + c] = to_byte((double)src[x * 4 + c] + tr * bg[c]);
            }
        }
    }
    rc = write_rgb8(path, total_w, height, rgb);
    free(rgb);
    return rc;
}

int scene_png_write(const char *path, int width, int height,
                    const float *rgba, const float bg[3])
{
    const float *one[1];
    one[0] = rgba;
    return scene_png_write_row(path, width, height, 1, one, bg, 0);
}
