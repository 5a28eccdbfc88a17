/* layered_private.h - byte layout of the layered image formats and the
 * small helpers the encoders share.  Private to the core.
 *
 * Layered pointer image (magic 0x004D5101, in-memory only): the 28-byte
 * header (field 6 = -1), the IceTLayerCount at byte 28, padding up to the
 * pointer alignment, then the colour and the depth pointer (52 bytes on
 * LP64 with 8-bit counts).  Element p*L + l of either buffer is layer l of
 * pixel p.
 *
 * Sparse layered image (magic 0x004D6001), runs after the header:
 *   run      := u32 inactive, u32 active, u32 active_fragments,
 *               active * (IceTLayerCount n, n * fragment)
 *   fragment := colour bytes, 4-byte float depth     (nothing aligned)
 * The header's depth format is always DEPTH_FLOAT: every fragment has one.
 */

#ifndef ICET_LAYERED_PRIVATE_H
#define ICET_LAYERED_PRIVATE_H

#include "sparse_records.h"

#include <math.h>
#include <stddef.h>

#define ICET_LAYERED_IMAGE_POINTERS_MAGIC_NUM \
    (ICET_IMAGE_POINTERS_MAGIC_NUM | ICET_IMAGE_FLAG_LAYERED)
#define ICET_SPARSE_LAYERED_IMAGE_MAGIC_NUM \
    (ICET_SPARSE_IMAGE_MAGIC_NUM | ICET_IMAGE_FLAG_LAYERED)

#define ICET_LAYER_COUNT_BYTES ((IceTSizeType)sizeof(IceTLayerCount))
#define ICET_LAYERED_RUN_HEADER_BYTES ((IceTSizeType)12)
#define ICET_SPARSE_LAYERED_CLEARED_BYTES \
    (ICET_IMAGE_HEADER_BYTES + ICET_LAYERED_RUN_HEADER_BYTES)

/* ICET_LAYER_COUNT_MAX comes from IceTConfig.h. */

/* The pointers follow the count, aligned as the fork's struct places them. */
#define ICET_LAYERED_POINTER_ALIGN ((IceTSizeType)sizeof(const IceTVoid *))
#define ICET_LAYERED_POINTER_COLOR_OFFSET                                    \
    (ICET_IMAGE_HEADER_BYTES                                                 \
     + ((ICET_LAYER_COUNT_BYTES + ICET_LAYERED_POINTER_ALIGN - 1)            \
        /ICET_LAYERED_POINTER_ALIGN)*ICET_LAYERED_POINTER_ALIGN)
#define ICET_LAYERED_POINTER_DEPTH_OFFSET \
    (ICET_LAYERED_POINTER_COLOR_OFFSET + ICET_LAYERED_POINTER_ALIGN)

static inline IceTSizeType icetLoadLayerCount(const IceTByte *p)
{
    IceTLayerCount n;
    memcpy(&n, p, sizeof(n));
    return (IceTSizeType)n;
}
static inline void icetStoreLayerCount(IceTByte *p, IceTSizeType n)
{
    IceTLayerCount v = (IceTLayerCount)n;
    memcpy(p, &v, sizeof(v));
}

/* Bytes and fragments of the next k records of a layered run (split and
 * composite).  A whole rest of run comes from the run's fragment total; a
 * part walks the counts, clamped to that total, so corrupt counts cannot
 * lead past the run the cursor validated. */
static inline void icetLayeredSkipRecords(const IceTSparseCursor *c,
                                          IceTSizeType k,
                                          IceTSizeType *bytes,
                                          IceTSizeType *frags)
{
    IceTSizeType i, f = 0, b = 0;
    if (k == c->active_left) {
        *bytes = k*ICET_LAYER_COUNT_BYTES + c->frags_left*c->unit;
        *frags = c->frags_left;
        return;
    }
    if (c->frags_left == c->active_left) {
        /* Every active pixel has a fragment, so here each has exactly
         * one (1-layer images): records of one size. */
        *bytes = k*(ICET_LAYER_COUNT_BYTES + c->unit);
        *frags = k;
        return;
    }
    i = 0;
    if (c->frags_left % c->active_left == 0) {
        /* Records that all have the run's mean count (uniform layer
         * counts): step by their size, so a record's place does not wait
         * for the previous count; leave at the first that differs. */
        const IceTSizeType each = c->frags_left/c->active_left;
        const IceTSizeType stride = ICET_LAYER_COUNT_BYTES + each*c->unit;
        while (i < k && icetLoadLayerCount(c->pos + b) == each) {
            b += stride;
            i++;
        }
        f = i*each;
    }
    for (; i < k; i++) {
        IceTSizeType n = icetLoadLayerCount(c->pos + b);
        if (n > c->frags_left - f) n = c->frags_left - f;
        f += n;
        b += ICET_LAYER_COUNT_BYTES + n*c->unit;
    }
    *bytes = b;
    *frags = f;
}

/* Bytes of one fragment of a sparse layered image of this colour format. */
static inline IceTSizeType icetLayeredFragmentBytes(IceTEnum color_format)
{
    return icetColorFormatBytes(color_format) + 4;
}

static inline IceTBoolean icetSparseImageHeaderIsLayered(const IceTInt *h)
{
    return h != NULL
        && h[ICET_IMAGE_MAGIC_NUM_INDEX] == ICET_SPARSE_LAYERED_IMAGE_MAGIC_NUM;
}

/* Number of layers of a layered pointer image (0 for any other image). */
IceTSizeType icetLayeredImageGetNumLayers(const IceTImage image);

/* A sparse layered image made by IceT; raises ICET_INVALID_VALUE naming
 * `who` otherwise. */
IceTBoolean icetSparseLayeredImageUsable(const IceTSparseImage image,
                                         const char *who);

/* Gives out (a layered sparse image whose buffer holds at least
 * capacity bytes, or -1 when the caller vouches for it) the formats and
 * size of the result to be written.  ICET_FALSE after raising. */
IceTBoolean icetSparseLayeredPrepareOutput(IceTSparseImage out,
                                           IceTEnum color_format,
                                           IceTSizeType width,
                                           IceTSizeType height,
                                           const char *who);

/* A layered sparse image of width x height in state buffer pname holding
 * at least bytes bytes (cleared).  Null image after an error. */
IceTSparseImage icetSparseLayeredImageInBuffer(IceTEnum pname,
                                               IceTEnum color_format,
                                               IceTSizeType width,
                                               IceTSizeType height,
                                               IceTSizeType bytes);

/* Checks the runs of a received layered image (counts included). */
IceTBoolean icetSparseLayeredRunsValid(const IceTByte *runs,
                                       IceTInt64 bytes,
                                       IceTInt64 num_pixels,
                                       IceTSizeType fragment_bytes);

/* Layered decoding (blend_layered.c, compiled without FP
 * contraction): blends each pixel's fragments back to front over the true
 * background into color_out; depth_out (may be NULL) gets the front-most
 * depth, 1 for empty pixels.  Returns the pixels decoded. */
IceTSizeType icetDecodeLayered(IceTEnum color_format,
                               const IceTByte *runs,
                               const IceTByte *runs_end,
                               IceTSizeType num_pixels,
                               IceTByte *color_out,
                               IceTByte *depth_out);

/* The owner-side final blend (blend_layered.c): every pixel of the
 * sparse layered image blended as icetDecodeLayered does, into a classic
 * sparse image in state buffer buffer_pname whose decompression (without
 * background correction) gives the same bits as decompressing the layered
 * image: colour records, plus the front-most depth unless
 * ICET_COMPOSITE_ONE_BUFFER is on.  Null image after an error (raised). */
IceTSparseImage icetSparseLayeredBlend(const IceTSparseImage layered,
                                       IceTEnum buffer_pname);
/* Bytes of the largest such blended image of num_pixels pixels of
 * color_format (what a receiver of blended pieces bounds them by). */
IceTInt64 icetBlendedImageBound64(IceTInt64 num_pixels,
                                  IceTEnum color_format);

/* The last merge of a piece, blended in the same pass
 * (blend_layered.c): the inputs' cursors (fresh, over width x height
 * pixels of layered color_format) merged and blended into the classic
 * sparse image icetSparseLayeredBlend would make of their merge, in state
 * buffer buffer_pname.  The caller rules out overflowing counts.  Returns
 * the null image, reading nothing and raising nothing, when the frame's
 * background needs records for empty pixels; after a corrupt input, a
 * cleared image (raised). */
IceTSparseImage icetSparseLayeredMergeBlend(IceTSparseCursor *front,
                                            IceTSparseCursor *back,
                                            IceTEnum color_format,
                                            IceTSizeType width,
                                            IceTSizeType height,
                                            IceTEnum buffer_pname,
                                            const char *who);

/* Merges two sparse layered images and blends the result in one pass
 * (composite.c): what icetSparseLayeredBlend gives for their merge, in
 * buffer_pname.  The null image, raising nothing, when this frame cannot
 * take that path (its merged counts could overflow IceTLayerCount, or its
 * background fills empty pixels): the caller then merges as usual. */
IceTSparseImage icetSparseLayeredMergeBlendAlloc(const IceTSparseImage front,
                                                 const IceTSparseImage back,
                                                 IceTEnum buffer_pname);

/* Layer-count overflow during merging (composite.c): cleared at the start
 * of a layered frame, read at its end. */
void icetLayeredResetOverflow(void);
IceTBoolean icetLayeredOverflowed(void);
/* Whether merges test each pixel's count against IceTLayerCount (on by
 * default).  A frame whose allgathered layer counts cannot add up past it
 * turns the test off for its duration, so no per-pixel check is paid. */
void icetLayeredSetOverflowCheck(IceTBoolean check);

/* The order of fragments in a merged list: nearer depth first (-0 == +0);
 * equal depths by their colour bytes (memcmp, smaller first), then -0
 * before +0.  Fragments it does not order are identical byte for byte, so
 * a merge by this rule gives the same bytes whatever the order of its
 * inputs.  a and b point to fragments (colour, then depth). */
ICET_ALWAYS_INLINE int icetFragmentBefore(const IceTByte *a,
                                          const IceTByte *b,
                                          IceTSizeType color_bytes)
{
    const IceTFloat da = icetLoadF32(a + color_bytes);
    const IceTFloat db = icetLoadF32(b + color_bytes);
    int c;
    if (da != db) return da < db;
    c = color_bytes > 0 ? memcmp(a, b, (size_t)color_bytes) : 0;
    if (c != 0) return c < 0;
    return signbit(da) && !signbit(db);
}

/* Puts the fragments of every pixel of the runs in the order above (the
 * encoder calls it when a pixel had equal depths; inputs are already
 * sorted by depth, so only ties move). */
void icetLayeredCanonicalize(IceTByte *runs, const IceTByte *end,
                             IceTSizeType color_bytes);

#endif /* ICET_LAYERED_PRIVATE_H */
