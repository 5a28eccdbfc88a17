/* sparse_records.h - small helpers shared by the sparse image bodies
 * (compress, decompress, split, composite).  Private to the core.
 *
 * Sparse data is a byte stream: run headers and pixel records follow each
 * other without padding (layered records are not multiples of 4 bytes), so
 * every multi-byte value goes through memcpy.  For classic images the
 * compiler turns each of these into one aligned load or store.
 */

#ifndef ICET_SPARSE_RECORDS_H
#define ICET_SPARSE_RECORDS_H

#include "image_layout.h"

#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include <string.h>

/* Per-pixel helpers whose format arguments are constants at each call:
 * they must be inlined for those constants to fold (fixed-size copies
 * instead of library calls). */
#if defined(__GNUC__)
#define ICET_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define ICET_ALWAYS_INLINE static inline
#endif

/* Bytes of the two counts every run header starts with. */
#define ICET_RUN_COUNTS_BYTES ((IceTSizeType)(2*sizeof(IceTRunLengthType)))

/* A reader of the runs of a sparse image and a writer of canonical runs,
 * used by sparse_walk_body.h and cc_composite_body.h (and their hooks).
 *
 * inactive_left and active_left are not neighbours on purpose: the walks
 * test "both zero" right after storing one of them, and compilers turn
 * that test of two adjacent 4-byte fields into one 8-byte load, which
 * cannot be forwarded from the 4-byte store and stalls until the store
 * retires (measured: more than half of a classic composite's time). */
typedef struct {
    const IceTByte *pos;        /* next record, or next run header */
    IceTSizeType inactive_left; /* of the current run */
    IceTSizeType frags_left;    /* layered: fragments of active_left */
    IceTSizeType active_left;
    IceTSizeType pixels_left;   /* not yet covered by a loaded run */
    const IceTByte *end;        /* end of the input's used bytes */
    IceTSizeType unit;
    const IceTFloat *blend_bg;  /* a merge that blends: the background it
                                   puts under (on its front cursor) */
    IceTInt64 frags_loaded;     /* layered: fragments of the runs loaded */
    int check_runs;             /* layered: check each run's counts as it
                                   is loaded (a received image nothing
                                   walked before) */
} IceTSparseCursor;

/* inactive and active are apart for the same reason as the cursor's. */
typedef struct {
    IceTByte *run;              /* header of the open run */
    IceTUInt inactive;
    IceTByte *out;              /* next byte to write */
    IceTUInt active;
    IceTSizeType frags;         /* layered: fragments of the open run */
} IceTSparseWriter;

static inline IceTUInt icetLoadU32(const IceTByte *p)
{
    IceTRunLengthType v;
    memcpy(&v, p, sizeof(v));
    return v;
}
static inline void icetStoreU32(IceTByte *p, IceTUInt v)
{
    IceTRunLengthType w = (IceTRunLengthType)v;
    memcpy(p, &w, sizeof(w));
}
/* The check every walk makes of a run header before it trusts it: the
 * run's inactive then active pixels fit the pixels_left of the image, and
 * its records (section bytes) fit the room left after the header. */
static inline IceTBoolean icetRunFits(IceTUInt inactive,
                                      IceTUInt active,
                                      IceTSizeType pixels_left,
                                      IceTInt64 section,
                                      IceTInt64 room)
{
    return inactive <= (IceTUInt)pixels_left
        && active <= (IceTUInt)pixels_left - inactive
        && section <= room;
}

static inline IceTFloat icetLoadF32(const IceTByte *p)
{
    IceTFloat v;
    memcpy(&v, p, sizeof(v));
    return v;
}
static inline void icetStoreF32(IceTByte *p, IceTFloat v)
{
    memcpy(p, &v, sizeof(v));
}

/* First byte of the runs of a sparse image. */
static inline IceTByte *icetSparseImageRuns(IceTSparseImage image)
{
    return (IceTByte *)image.opaque_internals + ICET_IMAGE_HEADER_BYTES;
}
static inline const IceTByte *icetSparseImageRunsConst(
                                                const IceTSparseImage image)
{
    return (const IceTByte *)image.opaque_internals + ICET_IMAGE_HEADER_BYTES;
}

static inline IceTEnum icetCurrentCompositeMode(void)
{
    IceTEnum mode;
    icetGetEnumv(ICET_COMPOSITE_MODE, &mode);
    return mode;
}

/* Bytes of one classic record: colour, then depth in Z_BUFFER mode.  The
 * sparse image's own depth format already says whether depth is stored. */
static inline IceTSizeType icetSparseRecordBytes(IceTEnum color_format,
                                                 IceTEnum depth_format)
{
    return icetColorFormatBytes(color_format)
         + icetDepthFormatBytes(depth_format);
}

/* A sparse image made by IceT (magic number, not layered).  Raises
 * ICET_INVALID_VALUE naming `who` otherwise. */
static inline IceTBoolean icetSparseImageUsable(const IceTSparseImage image,
                                                const char *who)
{
    const IceTInt *header = icetSparseImageHeaderConst(image);
    if (header == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null sparse image.", who);
        return ICET_FALSE;
    }
    if (header[ICET_IMAGE_MAGIC_NUM_INDEX] != ICET_SPARSE_IMAGE_MAGIC_NUM) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: not a (classic) sparse image, magic 0x%X.", who,
                       (unsigned)header[ICET_IMAGE_MAGIC_NUM_INDEX]);
        return ICET_FALSE;
    }
    if (header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] < ICET_IMAGE_HEADER_BYTES
        || !icetColorFormatValid((IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX])
        || !icetDepthFormatValid((IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX])
        || header[ICET_IMAGE_WIDTH_INDEX] < 0
        || header[ICET_IMAGE_HEIGHT_INDEX] < 0
        || (IceTInt64)header[ICET_IMAGE_WIDTH_INDEX]
               *header[ICET_IMAGE_HEIGHT_INDEX] > 0x7FFFFFFF) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: corrupt sparse image header.",
                       who);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* Makes out ready to receive width x height pixels of the given formats:
 * checks that they fit in its buffer and writes the header (used size
 * left for the writer).  The buffer's capacity is known only through its
 * creation pixel count in the formats it currently carries; when the new
 * formats need more bytes a pixel, that count is lowered to what still
 * fits, so that a later call can never be fooled into overrunning it. */
static inline IceTBoolean icetSparseImagePrepareOutput(IceTSparseImage out,
                                                       IceTEnum color_format,
                                                       IceTEnum depth_format,
                                                       IceTSizeType width,
                                                       IceTSizeType height,
                                                       const char *who)
{
    IceTInt *header;
    IceTInt64 num_pixels = (IceTInt64)width*height;
    IceTInt max_pixels;
    if (!icetSparseImageUsable(out, who)) return ICET_FALSE;
    header = icetSparseImageHeader(out);
    max_pixels = header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX];
    if (width < 0 || height < 0 || num_pixels > max_pixels) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: %dx%d pixels do not fit a sparse image made for"
                       " %d.", who, (int)width, (int)height, (int)max_pixels);
        return ICET_FALSE;
    }
    if ((IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX] != color_format
        || (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX] != depth_format) {
        IceTSizeType old_rec = icetSparseRecordBytes(
            (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX],
            (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX]);
        IceTSizeType new_rec = icetSparseRecordBytes(color_format,
                                                     depth_format);
        IceTInt64 capacity = icetSparseImageBound64(max_pixels, old_rec);
        if (icetSparseImageBound64(max_pixels, new_rec) > capacity) {
            /* Per pixel the bound grows by at most max(rec, 8) bytes. */
            IceTInt64 per_pixel = new_rec > ICET_RUN_COUNTS_BYTES
                                ? new_rec : ICET_RUN_COUNTS_BYTES;
            IceTInt64 fit = (capacity - ICET_IMAGE_HEADER_BYTES
                             - 2*ICET_RUN_COUNTS_BYTES)/per_pixel;
            if (fit < 0) fit = 0;
            while (fit > 0 && icetSparseImageBound64(fit, new_rec) > capacity) {
                fit--;
            }
            if (num_pixels > fit) {
                icetRaiseError(ICET_INVALID_VALUE,
                               "%s: sparse image buffer too small for %d"
                               " pixels of these formats.", who,
                               (int)num_pixels);
                return ICET_FALSE;
            }
            header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = (IceTInt)fit;
        }
        header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
        header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    }
    header[ICET_IMAGE_WIDTH_INDEX] = width;
    header[ICET_IMAGE_HEIGHT_INDEX] = height;
    return ICET_TRUE;
}

static inline void icetSparseImageSetUsedBytes(IceTSparseImage image,
                                               const IceTByte *end)
{
    IceTInt *header = icetSparseImageHeader(image);
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] =
        (IceTInt)(end - (const IceTByte *)header);
}

/* The colour decoding gives inactive pixels (decompress.c), in the
 * image's bytes: ICET_BACKGROUND_COLOR(_WORD), or with correct the true
 * background; unset state reads as transparent black. */
void icetReadBackground(IceTEnum sparse_color,
                        IceTBoolean correct,
                        IceTByte background[16]);

/* Leaves image as a valid sparse image of 0 x 0 pixels (no runs) after an
 * error, so that nothing downstream reads stale runs. */
static inline void icetSparseImageMakeEmpty(IceTSparseImage image)
{
    IceTInt *header = icetSparseImageHeader(image);
    if (header == NULL
        || (header[ICET_IMAGE_MAGIC_NUM_INDEX] & ~ICET_IMAGE_FLAG_LAYERED)
               != ICET_SPARSE_IMAGE_MAGIC_NUM) {
        return;
    }
    header[ICET_IMAGE_WIDTH_INDEX] = 0;
    header[ICET_IMAGE_HEIGHT_INDEX] = 0;
    header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX] = ICET_IMAGE_HEADER_BYTES;
}

/* count slots of slot_bytes each, rounded up to 8 (every slot's header
 * aligned), in state buffer pname: the parts of a split, a round's
 * receives.  *slot_out gets the rounded size.  NULL after raising
 * ICET_OUT_OF_MEMORY (who names the caller) when they do not fit an
 * IceTSizeType or slot_bytes is not positive, or when the buffer cannot be
 * had (raised there). */
static inline IceTByte *icetStateBufferSlots(IceTEnum pname,
                                             IceTInt64 slot_bytes,
                                             IceTInt count,
                                             IceTSizeType *slot_out,
                                             const char *who)
{
    const IceTInt64 slot = (slot_bytes + 7) & ~(IceTInt64)7;
    if (count < 1 || slot <= 0 || slot > 0x7FFFFFFF/count) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%s: %d slots of %lld bytes do"
                       " not fit a buffer.", who, (int)count,
                       (long long)slot);
        return NULL;
    }
    *slot_out = (IceTSizeType)slot;
    return (IceTByte *)icetGetStateBuffer(pname,
                                          (IceTSizeType)(slot*count));
}

/* ---- Receiving (sparse_image.c) ----------------------------------------- */

/* icetSparseImageUnpackageFromReceive for a message of num_bytes bytes,
 * without its walk over a classic image's runs: the header is checked (its
 * used bytes within num_bytes), the runs are left to the consumers, whose
 * walks are bounded by the used bytes and the pixel count and raise
 * ICET_INVALID_VALUE on corrupt runs (composite, decompress, split, copy,
 * interlace).  Layered images are walked as before: their decoders rely on
 * it.  One read pass less over every received image. */
IceTSparseImage icetSparseImageUnpackageReceived(IceTVoid *buffer,
                                                 IceTSizeType num_bytes);
/* The same without the walk of a layered image's counts either, for an
 * image that only a merge reads (icetCompressedCompressedComposite, the
 * last merge that blends): its cursors check each run's counts as they
 * load the run and fail the merge on corrupt ones (ICET_INVALID_VALUE).
 * Split, blend, decode, copy or send such an image and nothing has
 * checked it. */
IceTSparseImage icetSparseImageUnpackageForMerge(IceTVoid *buffer,
                                                 IceTSizeType num_bytes);

/* ---- Encoding straight into parts (compress.c) --------------------------- */

/* icetCompressImageRegion, the target pixels [offsets[t], offsets[t] +
 * sizes[t]) into parts[t] (a sizes[t] x 1 sparse image) for each t: the
 * parts a split of the whole encoding would give, without the whole. */
void icetCompressImageRegionParts(const IceTImage source_image,
                                  const IceTInt *source_viewport,
                                  const IceTInt *target_viewport,
                                  IceTSizeType width,
                                  IceTSizeType height,
                                  IceTInt num_parts,
                                  const IceTSizeType *offsets,
                                  const IceTSizeType *sizes,
                                  IceTSparseImage *parts);

/* ---- Splitting (sparse_split.c) ---------------------------------------- */

/* The cut of a single-image strategy's round: icetSparseImageSplit, or
 * with interlace (one part per eventual part) the parts that
 * icetSparseImageInterlace and then icetSparseImageSplit into as many
 * parts would give, in one pass and without the interlaced copy: part t is
 * the original block whose pixels start at offsets[t] (in_image_offset +
 * icetGetInterlaceOffset(t, ...)).  out_images[0] may be in_image (part 0
 * is then written over it, as icetSparseImageSplit allows): block 0 is
 * part 0 either way.  A single round of radix-k cuts its image so. */
void icetSparseImageSplitParts(const IceTSparseImage in_image,
                               IceTSizeType in_image_offset,
                               IceTInt num_partitions,
                               IceTInt eventual_num_partitions,
                               IceTBoolean interlace,
                               IceTSparseImage *out_images,
                               IceTSizeType *offsets);
/* Where the parts of that cut lie in an image of num_pixels (offsets from
 * its first pixel) and their sizes, part by part: what the frame needs to
 * encode a tile straight into the parts. */
void icetSplitPartRanges(IceTSizeType num_pixels,
                         IceTInt num_partitions,
                         IceTInt eventual_num_partitions,
                         IceTBoolean interlace,
                         IceTSizeType *offsets,
                         IceTSizeType *sizes);
/* The same into state buffer out_buffer_pname (icetSparseImageSplitAlloc).
 * Layered parts are packed one after the other: the buffer is the input's
 * size plus a few headers a part, not a whole image a part. */
void icetSparseImageSplitPartsAlloc(const IceTSparseImage in_image,
                                    IceTSizeType in_image_offset,
                                    IceTInt num_partitions,
                                    IceTInt eventual_num_partitions,
                                    IceTBoolean interlace,
                                    IceTEnum out_buffer_pname,
                                    IceTSparseImage *out_images,
                                    IceTSizeType *offsets);

#endif /* ICET_SPARSE_RECORDS_H */
