/* refcheck.h - glue between the reference (reference.h) and library images
 * for the cross-check tests t_ref_*.c: format/mode combinations, library
 * images filled from reference images and read back, sparse bytes, and
 * tolerant colour comparisons. */

#ifndef ICET_TEST_REFCHECK_H
#define ICET_TEST_REFCHECK_H

#include <IceT.h>
#include <IceTDevImage.h>

#include "harness.h"
#include "reference.h"

/* One format x mode combination the library supports. */
typedef struct {
    IceTEnum mode, color_format, depth_format;
    const char *name;
} rc_format;
extern const rc_format rc_formats[];
extern const int rc_num_formats;

/* Makes f current (icetSetColorFormat, icetSetDepthFormat,
 * icetCompositeMode) in the current context. */
void rc_use_format(const rc_format *f);
/* Sets ICET_BACKGROUND_COLOR and its word, or (true_background) the
 * ICET_TRUE_BACKGROUND_COLOR pair.  Use values k/255 so float and byte
 * forms agree exactly. */
void rc_set_background(const double bg[4], int true_background);

/* A library image with its own buffer, in the current formats. */
typedef struct {
    IceTImage image;
    void *buffer;
} rc_image;
int rc_image_new(rc_image *img, int width, int height);
void rc_image_free(rc_image *img);
void rc_image_fill(rc_image *img, const ref_image *src);
void rc_image_read(const rc_image *img, ref_image *dst);

typedef struct {
    IceTSparseImage image;
    void *buffer;
    IceTSizeType buffer_size;
} rc_sparse;
int rc_sparse_new(rc_sparse *s, int width, int height);
void rc_sparse_free(rc_sparse *s);
/* The bytes the library would send (header included). */
const unsigned char *rc_sparse_bytes(const rc_sparse *s, IceTSizeType *size);

/* What decompressing gives for src: inactive pixels (by mode) get bg and
 * depth 1. */
void rc_expect_decompressed(ref_image *img, IceTEnum mode, const double bg[4]);
/* Is pixel p active in this mode? */
int rc_active(const ref_image *img, int p, IceTEnum mode);

/* Colour comparison: UBYTE within `steps`/255 (one per blend step), float
 * within 1e-6 per step (absolute; values lie in [0, 1]); steps 0 = exact.
 * RGB_FLOAT ignores alpha; colour NONE compares nothing.  Reports the worst
 * pixel. */
#define RC_CHECK_COLORS(actual, expected, cf, steps)                        \
    rc_check_colors((actual), (expected), (cf), (steps), #actual,          \
                    __FILE__, __LINE__)
int rc_check_colors(const ref_image *actual, const ref_image *expected,
                    IceTEnum color_format, int steps, const char *what,
                    const char *file, int line);
#define RC_CHECK_DEPTHS(actual, expected)                                   \
    rc_check_depths((actual), (expected), #actual, __FILE__, __LINE__)
int rc_check_depths(const ref_image *actual, const ref_image *expected,
                    const char *what, const char *file, int line);

#endif /* ICET_TEST_REFCHECK_H */
