/* sparse_util.h - helpers of the sparse-encoding tests (t_sparse_bytes,
 * t_split_interlace, t_composite_small, t_body_layered): images made on
 * the heap and freed together, expected byte streams written by hand, and
 * state shortcuts.  Expected values never come from the library. */

#ifndef ICET_TEST_SPARSE_UTIL_H
#define ICET_TEST_SPARSE_UTIL_H

#include <IceT.h>
#include <IceTDevImage.h>

#include <stddef.h>

/* A hand-written byte stream: header fields, run counts, records. */
typedef struct {
    unsigned char b[8192];
    size_t n;
} su_bytes;

void su_reset(su_bytes *s);
void su_u32(su_bytes *s, unsigned int v);
void su_f32(su_bytes *s, float v);
void su_u8(su_bytes *s, unsigned int v);
void su_raw(su_bytes *s, const void *p, size_t n);
/* The 28-byte sparse header (magic 0x004D6000 | layered); field 6 is
 * patched by su_finish to the final length. */
void su_header(su_bytes *s, IceTInt magic, IceTInt color, IceTInt depth,
               IceTInt w, IceTInt h, IceTInt max_pixels);
void su_finish(su_bytes *s);

/* Context with the given mode and formats (made by su_begin, destroyed
 * with every allocation by su_end). */
void su_begin(IceTEnum mode, IceTEnum color, IceTEnum depth);
void su_formats(IceTEnum mode, IceTEnum color, IceTEnum depth);
void su_end(void);
/* Heap buffers freed by su_end. */
void *su_alloc(size_t n);
IceTImage su_image(IceTSizeType w, IceTSizeType h);
IceTSparseImage su_sparse(IceTSizeType w, IceTSizeType h);

/* Background state: bytes for RGBA_UBYTE (the word), floats otherwise. */
void su_background(const IceTUByte ub[4], const IceTFloat f[4]);
void su_true_background(const IceTUByte ub[4], const IceTFloat f[4]);

/* Checks that a sparse image holds exactly the expected bytes (field 6 =
 * length, then every byte).  Returns 1 on success. */
#define SU_CHECK_SPARSE(image, expected) \
    su_check_sparse((image), (expected), __FILE__, __LINE__)
int su_check_sparse(IceTSparseImage image, const su_bytes *expected,
                    const char *file, int line);
/* The used bytes of a sparse image. */
const unsigned char *su_sparse_bytes(IceTSparseImage image, size_t *n);

#endif
