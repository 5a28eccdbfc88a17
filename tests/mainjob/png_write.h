/* png_write.h - writes 8-bit RGBA pictures as PNG files. */

#ifndef ICET_MAINJOB_PNG_WRITE_H
#define ICET_MAINJOB_PNG_WRITE_H

/* rgba: width*height pixels of straight (not premultiplied) RGBA, rows top
 * first.  Returns 0 on success, -1 (after printing why) on failure. */
int png_write_rgba(const char *path, const unsigned char *rgba,
                   int width, int height);

#endif
