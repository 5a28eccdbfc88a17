/* png_write.c - the one libpng call sequence the main job needs. */

#include "png_write.h"

#include <png.h>
#include <stdio.h>

int png_write_rgba(const char *path, const unsigned char *rgba,
                   int width, int height)
{
    FILE *file = fopen(path, "wb");
    png_structp png;
    png_infop info;
    int y;

    if (file == NULL) {
        perror(path);
        return -1;
    }
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png ? png_create_info_struct(png) : NULL;
    if (info == NULL) {
        png_destroy_write_struct(&png, NULL);
        fclose(file);
        fprintf(stderr, "%s: libpng could not start\n", path);
        return -1;
    }
    /* libpng reports errors by longjmp; nothing below allocates by hand. */
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(file);
        fprintf(stderr, "%s: libpng failed to write\n", path);
        return -1;
    }
    png_init_io(png, file);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; ++y) {
        png_write_row(png, rgba + (size_t)y*(size_t)width*4);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    if (fclose(file) != 0) {
        perror(path);
        return -1;
    }
    return 0;
}
