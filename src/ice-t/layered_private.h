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
 * The header's depth format is DEPTH_FLOAT (every fragment has a depth)
 * or DEPTH_FLOAT_INTERVAL, whose fragments carry two floats, the front
 * (entry) depth and then the back (exit) depth:
 *   fragment := colour bytes, float front, float back
 * Everything that orders fragments reads the float right after the
 * colour, which is the front depth in both.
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

/* The records of one layered run whose section (active count bytes and
 * frags fragments of unit bytes from rec on) is known to lie in the
 * buffer: every count is 1 .. ICET_LAYER_COUNT_MAX and they sum to frags,
 * so the records fill the section exactly.  No read leaves the section:
 * a count is read only while the fragments before it leave room for it.
 * Records that all have the run's mean count (1-layer images and their
 * merges) are checked at a fixed stride, without following the counts. */
static inline IceTBoolean icetLayeredRunCountsValid(const IceTByte *rec,
                                                    IceTInt64 active,
                                                    IceTInt64 frags,
                                                    IceTSizeType unit)
{
    IceTInt64 i, sum = 0, each = 0;
    if (active == 0) return ICET_TRUE;
    /* One fragment each (1-layer images) needs no division. */
    if (frags == active) each = 1;
    else if (frags % active == 0) each = frags/active;
    if (each > 0) {
        const IceTInt64 stride = ICET_LAYER_COUNT_BYTES + each*unit;
        int differ = 0;
        if (each > ICET_LAYER_COUNT_MAX) return ICET_FALSE;
        for (i = 0; i < active; i++) {
            differ |= icetLoadLayerCount(rec + i*stride) != each;
        }
        if (!differ) return ICET_TRUE;
    }
    for (i = 0; i < active; i++) {
        const IceTInt64 n = icetLoadLayerCount(rec);
        if (n < 1 || n > frags - sum) return ICET_FALSE;
        sum += n;
        rec += ICET_LAYER_COUNT_BYTES + n*unit;
    }
    return sum == frags;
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

/* Depth bytes of a layered fragment: 4 (DEPTH_FLOAT), 8 (front and back,
 * DEPTH_FLOAT_INTERVAL), 0 for any other format. */
static inline IceTSizeType icetLayeredDepthBytes(IceTEnum depth_format)
{
    switch (depth_format) {
      case ICET_IMAGE_DEPTH_FLOAT:          return 4;
      case ICET_IMAGE_DEPTH_FLOAT_INTERVAL: return 8;
      default:                              return 0;
    }
}
static inline IceTBoolean icetLayeredDepthFormatValid(IceTEnum depth_format)
{
    return icetLayeredDepthBytes(depth_format) > 0
        || depth_format == ICET_IMAGE_DEPTH_NONE;
}

/* Bytes of one fragment of a sparse layered image of these formats. */
static inline IceTSizeType icetLayeredFragmentBytes(IceTEnum color_format,
                                                    IceTEnum depth_format)
{
    return icetColorFormatBytes(color_format)
         + icetLayeredDepthBytes(depth_format);
}

/* The depth format of the sparse layered images a frame in these state
 * formats makes: the input's own when it has two depths, else one. */
static inline IceTEnum icetLayeredSparseDepthFormat(IceTEnum depth_format)
{
    return depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL
         ? ICET_IMAGE_DEPTH_FLOAT_INTERVAL : ICET_IMAGE_DEPTH_FLOAT;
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
                                           IceTEnum depth_format,
                                           IceTSizeType width,
                                           IceTSizeType height,
                                           const char *who);


/* Checks the runs of a received layered image (counts included). */
IceTBoolean icetSparseLayeredRunsValid(const IceTByte *runs,
                                       IceTInt64 bytes,
                                       IceTInt64 num_pixels,
                                       IceTSizeType fragment_bytes);

/* Layered decoding (blend_layered.c, compiled without FP
 * contraction): blends each pixel's fragments over the true background into color_out; depth_out (may be NULL) gets the front-most
 * depth, 1 for empty pixels.  Returns the pixels decoded. */
IceTSizeType icetDecodeLayered(IceTEnum color_format,
                               IceTEnum depth_format,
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
 * (blend_layered.c): the m (2 .. ICET_MERGE_MANY_MAX) inputs' cursors
 * c[0 .. m-1] (fresh, over width x height pixels of layered color_format;
 * more than two only with depths of one float) merged and blended into the
 * classic sparse image icetSparseLayeredBlend would make of their merge,
 * in state buffer buffer_pname.  The caller rules out overflowing counts.
 * Returns the null image, reading nothing and raising nothing, when the
 * frame's background needs records for empty pixels; after a corrupt
 * input, a cleared image (raised). */
#define ICET_MERGE_MANY_MAX 4
IceTSparseImage icetSparseLayeredMergeBlend(IceTSparseCursor *c,
                                            IceTInt m,
                                            IceTEnum color_format,
                                            IceTEnum depth_format,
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
                                                 IceTEnum buffer_pname,
                                                 IceTBoolean check_front,
                                                 IceTBoolean check_back);
/* icetCompressedCompressedCompositeAlloc (composite.c), whose layered
 * inputs' runs are checked as the merge loads them only where the flags
 * say (an image unpackaged for a merge: icetSparseImageUnpackageForMerge;
 * classic inputs ignore them); the public call checks both.  The same
 * flags above. */
IceTSparseImage icetSparseLayeredMergeAlloc(const IceTSparseImage front,
                                            const IceTSparseImage back,
                                            IceTEnum buffer_pname,
                                            IceTBoolean check_front,
                                            IceTBoolean check_back);
/* Whether icetSparseLayeredMergeBlendManyAlloc can be taken for images
 * like image (what the frame knows before anything is received). */
IceTBoolean icetLayeredMergeBlendManyFits(const IceTSparseImage image);
/* Whether blending this frame's layered images in color_format gives
 * records for empty pixels (a background that is not the sparse images'
 * inactive colour): then no merge blends (blend_layered.c). */
IceTBoolean icetLayeredBackgroundFills(IceTEnum color_format);
/* icetSparseLayeredMergeBlendAlloc for count (2 .. ICET_MERGE_MANY_MAX)
 * images of a piece at once: what merging them two at a time in any order
 * and blending gives.  Also the null image, raising nothing, for depth
 * intervals (their merges blend early).  Every image but the first is
 * checked run by run as it is loaded; the first as check_first says. */
IceTSparseImage icetSparseLayeredMergeBlendManyAlloc(
                                            const IceTSparseImage *images,
                                            IceTInt count,
                                            IceTEnum buffer_pname,
                                            IceTBoolean check_first);

/* Layer-count overflow during merging (composite.c): cleared at the start
 * of a layered frame, read at its end. */
void icetLayeredResetOverflow(void);
IceTBoolean icetLayeredOverflowed(void);
/* Whether merges test each pixel's count against IceTLayerCount (on by
 * default).  A frame whose allgathered layer counts cannot add up past it
 * turns the test off for its duration, so no per-pixel check is paid. */
void icetLayeredSetOverflowCheck(IceTBoolean check);

/* The order of fragments in a merged list: nearer (front) depth first
 * (-0 == +0); with two depths a frame (depth_bytes 8), equal fronts by the
 * nearer back; then by their colour bytes (memcmp, smaller first), then
 * -0 before +0.  Fragments it does not order are identical byte for byte,
 * so a merge by this rule gives the same bytes whatever the order of its
 * inputs.  a and b point to fragments (colour, then depth or depths). */
ICET_ALWAYS_INLINE int icetFragmentBefore(const IceTByte *a,
                                          const IceTByte *b,
                                          IceTSizeType color_bytes,
                                          const IceTSizeType depth_bytes)
{
    const IceTFloat da = icetLoadF32(a + color_bytes);
    const IceTFloat db = icetLoadF32(b + color_bytes);
    int c;
    if (da != db) return da < db;
    if (depth_bytes == 8) {
        const IceTFloat ba = icetLoadF32(a + color_bytes + 4);
        const IceTFloat bb = icetLoadF32(b + color_bytes + 4);
        if (ba != bb) return ba < bb;
    }
    c = color_bytes > 0 ? memcmp(a, b, (size_t)color_bytes) : 0;
    if (c != 0) return c < 0;
    return signbit(da) && !signbit(db);
}

/* A float in [0, 1] as a byte, rounded to nearest (NaN and below 0 give
 * 0, above 1 gives 255). */
static inline IceTUByte icetLayeredToUByte(IceTFloat v)
{
    const IceTFloat scaled = v*255.0f + 0.5f;
    if (!(scaled > 0.0f)) return 0;
    if (scaled >= 255.0f) return 255;
    return (IceTUByte)scaled;
}

/* Early blending (doc/layered.md): fragment b follows fragment a in a
 * pixel's list and starts exactly where a ends.  b is blended behind a,
 * into a: a's colour becomes a over b (c = ca + (1 - aa)*cb per channel,
 * in float; bytes are widened as v/255 and rounded to nearest once), its
 * back depth b's back; its front stays. */
ICET_ALWAYS_INLINE void icetFragmentAbsorb(IceTByte *a,
                                           const IceTByte *b,
                                           const IceTSizeType color_bytes)
{
    IceTFloat x[4], y[4], keep;
    int i;
    if (color_bytes == 16) {
        memcpy(x, a, 16);
        memcpy(y, b, 16);
    } else {
        /* Bytes are unsigned channel values (IceTByte is signed). */
        const IceTUByte *ua = (const IceTUByte *)a;
        const IceTUByte *ub = (const IceTUByte *)b;
        for (i = 0; i < 4; i++) {
            x[i] = (IceTFloat)ua[i]/255.0f;
            y[i] = (IceTFloat)ub[i]/255.0f;
        }
    }
    keep = 1.0f - x[3];
    for (i = 0; i < 4; i++) x[i] = x[i] + keep*y[i];
    if (color_bytes == 16) {
        memcpy(a, x, 16);
    } else {
        IceTUByte *ua = (IceTUByte *)a;
        for (i = 0; i < 4; i++) ua[i] = icetLayeredToUByte(x[i]);
    }
    memcpy(a + color_bytes + 4, b + color_bytes + 4, 4);
}

/* Whether fragment b, next after a in a list of intervals, meets a (its
 * front is a's back; -0 == +0, NaN meets nothing). */
ICET_ALWAYS_INLINE int icetFragmentsMeet(const IceTByte *a,
                                         const IceTByte *b,
                                         IceTSizeType color_bytes)
{
    return icetLoadF32(a + color_bytes + 4) == icetLoadF32(b + color_bytes);
}

/* Puts the fragments of every pixel of the runs in the order above (the
 * encoder calls it when a pixel had equal depths; inputs are already
 * sorted by depth, so only ties move). */
void icetLayeredCanonicalize(IceTByte *runs, const IceTByte *end,
                             IceTSizeType color_bytes);

/* Overlapping intervals met in a merge (composite.c, blend_layered.c):
 * noted in the frame state, cleared at the start of a layered frame and
 * read at its end. */
IceTBoolean icetLayeredOverlapped(void);
void icetLayeredNoteOverlap(void);

/* Adds n fragments to the frame's ICET_LAYER_FRAGMENTS_BLENDED
 * (blend_layered.c; every final blend calls it with what it blended). */
void icetLayeredAddBlended(IceTInt64 n);
/* The same for the fragments of the runs [runs, end), records of
 * frag-byte fragments, counted from their run headers (for a blend that
 * does not read them itself). */
void icetLayeredCountBlended(const IceTByte *runs, const IceTByte *end,
                             IceTSizeType frag);

#endif /* ICET_LAYERED_PRIVATE_H */
