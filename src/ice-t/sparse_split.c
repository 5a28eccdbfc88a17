/* sparse_split.c - copying pixel ranges of sparse images, splitting them
 * into parts for the strategies, and interlacing (reordering blocks so that
 * every later part holds a fair share of the active pixels).
 *
 * All of it works on the runs directly (sparse_walk_body.h): no decoding, whole
 * runs skipped by arithmetic, record stretches moved by memmove.
 */

#include "sparse_records.h"
#include "layered_private.h"

#include <IceTDevImage.h>
#include <IceTDevTiming.h>

#define ICETS_NAME(x) x##Classic
#include "sparse_walk_body.h"

#define ICETS_NAME(x) x##Layered
#include "sparse_walk_layered.h"
#include "sparse_walk_body.h"

/* ---- Helpers ------------------------------------------------------------ */

typedef struct {
    const IceTByte *runs;
    const IceTByte *end;
    IceTSizeType num_pixels;
    IceTSizeType record_bytes;
    IceTEnum color_format;
    IceTEnum depth_format;
    IceTSizeType width, height;
    IceTSizeType used_bytes;
    IceTBoolean layered;
} IceTSparseInput;

/* Captures what the walk needs before an in-place output rewrites the
 * header. */
static void icetSparseInputInit(IceTSparseInput *in, const IceTSparseImage image)
{
    const IceTInt *header = icetSparseImageHeaderConst(image);
    in->runs = icetSparseImageRunsConst(image);
    in->used_bytes = header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
    in->end = (const IceTByte *)header + in->used_bytes;
    in->width = header[ICET_IMAGE_WIDTH_INDEX];
    in->height = header[ICET_IMAGE_HEIGHT_INDEX];
    in->num_pixels = in->width*in->height;
    in->color_format = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    in->depth_format = (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    in->layered = icetSparseImageHeaderIsLayered(header);
    in->record_bytes = in->layered
        ? icetLayeredFragmentBytes(in->color_format, in->depth_format)
        : icetSparseRecordBytes(in->color_format, in->depth_format);
}

/* The classic or layered walk, chosen once per call. */
static void icetInputCursor(const IceTSparseInput *in, IceTSparseCursor *c)
{
    if (in->layered) {
        CursorInitLayered(c, in->runs, in->end, in->num_pixels,
                          in->record_bytes);
    } else {
        CursorInitClassic(c, in->runs, in->end, in->num_pixels,
                          in->record_bytes);
    }
}
static IceTBoolean icetCursorSkip(IceTBoolean layered, IceTSparseCursor *c,
                                  IceTSizeType n)
{
    return layered ? SkipLayered(c, n) : SkipClassic(c, n);
}
static IceTBoolean icetCursorCopy(IceTBoolean layered, IceTSparseCursor *c,
                                  IceTSizeType n, IceTSparseWriter *w)
{
    return layered ? CopyLayered(c, n, w) : CopyClassic(c, n, w);
}

static IceTBoolean icetInputUsable(const IceTSparseImage image,
                                   const char *who)
{
    if (icetSparseImageIsLayered(image)) {
        return icetSparseLayeredImageUsable(image, who);
    }
    return icetSparseImageUsable(image, who);
}

/* Output of the input's kind (layered or not), width x height. */
static IceTBoolean icetPrepareLike(const IceTSparseInput *in,
                                   IceTSparseImage out,
                                   IceTSizeType width,
                                   IceTSizeType height,
                                   const char *who)
{
    if (in->layered != icetSparseImageIsLayered(out)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: layered and classic sparse"
                       " images mixed.", who);
        return ICET_FALSE;
    }
    if (in->layered) {
        return icetSparseLayeredPrepareOutput(out, in->color_format,
                                              in->depth_format, width,
                                              height, who);
    }
    return icetSparseImagePrepareOutput(out, in->color_format,
                                        in->depth_format, width, height,
                                        who);
}

static void icetSparseCorrupt(const char *who)
{
    icetRaiseError(ICET_INVALID_VALUE, "%s: corrupt sparse image runs.", who);
}

/* Appends the n pixels at the cursor to an output that was prepared for
 * them; on corrupt input the output is left empty. */
static IceTBoolean icetSparseCopyRange(IceTBoolean layered,
                                       IceTSparseCursor *cursor,
                                       IceTSizeType n,
                                       IceTSparseImage out,
                                       const char *who)
{
    IceTSparseWriter writer;
    IceTByte *end;
    if (layered) {
        WriterBeginLayered(&writer, icetSparseImageRuns(out));
    } else {
        WriterBeginClassic(&writer, icetSparseImageRuns(out));
    }
    if (!icetCursorCopy(layered, cursor, n, &writer)) {
        icetSparseCorrupt(who);
        icetSparseImageMakeEmpty(out);
        return ICET_FALSE;
    }
    end = layered ? WriterEndLayered(&writer) : WriterEndClassic(&writer);
    icetSparseImageSetUsedBytes(out, end);
    return ICET_TRUE;
}

/* ---- Copy pixels -------------------------------------------------------- */

void
icetSparseImageCopyPixels(const IceTSparseImage in_image,
                          IceTSizeType in_offset,
                          IceTSizeType num_pixels,
                          IceTSparseImage out_image)
{
    static const char who[] = "icetSparseImageCopyPixels";
    IceTSparseInput in;
    IceTSparseCursor cursor;

    if (!icetInputUsable(in_image, who)
        || !icetInputUsable(out_image, who)) {
        return;
    }
    icetSparseInputInit(&in, in_image);
    if (in_offset < 0 || num_pixels < 0 || in_offset > in.num_pixels
        || num_pixels > in.num_pixels - in_offset) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: pixels [%d, %d+%d) are not in an image of %d.",
                       who, (int)in_offset, (int)in_offset, (int)num_pixels,
                       (int)in.num_pixels);
        icetSparseImageMakeEmpty(out_image);
        return;
    }

    if (in_offset == 0 && num_pixels == in.num_pixels && !in.layered) {
        /* The whole image: its bytes are already the answer.  (Not for a
         * layered one: its used bytes have no bound by pixel count, and
         * zero-length runs, which validation accepts, could make them
         * more than an output sized by icetSparseLayeredImageBufferSize
         * holds; the walk below writes canonical runs, which fit.) */
        if (icetSparseImageEqual(in_image, out_image)) return;
        if ((IceTInt64)in.used_bytes
                > icetSparseImageBound64(in.num_pixels, in.record_bytes)) {
            icetSparseCorrupt(who);
            icetSparseImageMakeEmpty(out_image);
            return;
        }
        if (!icetPrepareLike(&in, out_image, in.width, in.height, who)) {
            icetSparseImageMakeEmpty(out_image);
            return;
        }
        memcpy(icetSparseImageRuns(out_image), in.runs,
               (size_t)(in.used_bytes - ICET_IMAGE_HEADER_BYTES));
        icetSparseImageSetUsedBytes(out_image,
            icetSparseImageRuns(out_image)
            + (in.used_bytes - ICET_IMAGE_HEADER_BYTES));
        return;
    }

    if (in_offset == 0 && num_pixels == in.num_pixels) {
        /* A whole layered image keeps its shape (and is its own copy). */
        if (icetSparseImageEqual(in_image, out_image)) return;
        if (!icetPrepareLike(&in, out_image, in.width, in.height, who)) {
            icetSparseImageMakeEmpty(out_image);
            return;
        }
    } else if (!icetPrepareLike(&in, out_image, num_pixels, 1, who)) {
        icetSparseImageMakeEmpty(out_image);
        return;
    }
    icetInputCursor(&in, &cursor);
    if (!icetCursorSkip(in.layered, &cursor, in_offset)) {
        icetSparseCorrupt(who);
        icetSparseImageMakeEmpty(out_image);
        return;
    }
    icetSparseCopyRange(in.layered, &cursor, num_pixels, out_image, who);
}

/* ---- Split -------------------------------------------------------------- */

IceTSizeType
icetSparseImageSplitPartitionNumPixels(
                                       IceTSizeType input_num_pixels,
                                       IceTInt num_partitions,
                                       IceTInt eventual_num_partitions)
{
    if (num_partitions <= 0) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Bad number of partitions %d.", (int)num_partitions);
        return 0;
    }
    return input_num_pixels/num_partitions
         + eventual_num_partitions/num_partitions;
}

static IceTSizeType icetInterlaceIndex(IceTSizeType o, IceTSizeType e);
static IceTSizeType icetInterlaceBlockSize(IceTSizeType o, IceTSizeType e,
                                           IceTSizeType n);

static IceTSparseImage icetSparseLike(const IceTSparseInput *in,
                                      IceTVoid *buffer,
                                      IceTSizeType width,
                                      IceTSizeType height);

/* The parts of a split in the image's order: block i of the image is part
 * t (interlaced, icetInterlaceIndex(i); else i) of `size` pixels.  Each
 * part is sub_parts eventual parts; the remainder pixels go one per
 * eventual part, front to back. */
typedef struct {
    IceTSizeType num_pixels, sub_parts, per_sub_part, remainder;
    IceTInt num_partitions;
    IceTBoolean interlace;
} IceTPartOrder;

static void icetPartOrderInit(IceTPartOrder *order,
                              IceTSizeType num_pixels,
                              IceTInt num_partitions,
                              IceTInt eventual_num_partitions,
                              IceTBoolean interlace)
{
    order->num_pixels = num_pixels;
    order->num_partitions = num_partitions;
    order->interlace = interlace;
    order->sub_parts = eventual_num_partitions/num_partitions;
    order->per_sub_part = num_pixels/eventual_num_partitions;
    order->remainder = num_pixels%eventual_num_partitions;
}

/* Block i (called for i = 0, 1, ... in turn): its part and size. */
static IceTSizeType icetPartOrderNext(IceTPartOrder *order, IceTSizeType i,
                                      IceTSizeType *part)
{
    IceTSizeType extra;
    if (order->interlace) {
        *part = icetInterlaceIndex(i, order->num_partitions);
        return icetInterlaceBlockSize(i, order->num_partitions,
                                      order->num_pixels);
    }
    *part = i;
    extra = order->remainder < order->sub_parts ? order->remainder
                                                : order->sub_parts;
    order->remainder -= extra;
    return order->per_sub_part*order->sub_parts + extra;
}

void icetSplitPartRanges(IceTSizeType num_pixels,
                         IceTInt num_partitions,
                         IceTInt eventual_num_partitions,
                         IceTBoolean interlace,
                         IceTSizeType *offsets,
                         IceTSizeType *sizes)
{
    IceTPartOrder order;
    IceTSizeType start = 0, i, t;
    icetPartOrderInit(&order, num_pixels, num_partitions,
                      interlace ? num_partitions : eventual_num_partitions,
                      interlace);
    for (i = 0; i < num_partitions; i++) {
        IceTSizeType size = icetPartOrderNext(&order, i, &t);
        offsets[t] = start;
        sizes[t] = size;
        start += size;
    }
}

/* The split of icetSparseImageSplit, or with interlace (one part per
 * eventual part) the interlaced one of icetSparseImageSplitParts.
 * With pack != NULL the outputs are made here, one after the other in
 * pack's pack_bytes (icetSparseImageSplitPartsAlloc sizes it); out_images
 * need no images then, and none is the input. */
static void icetSplitParts(const IceTSparseImage in_image,
                           IceTSizeType in_image_offset,
                           IceTInt num_partitions,
                           IceTInt eventual_num_partitions,
                           IceTBoolean interlace,
                           IceTSparseImage *out_images,
                           IceTSizeType *offsets,
                           IceTByte *pack,
                           IceTSizeType pack_bytes,
                           const char *who)
{
    IceTSparseInput in;
    IceTSparseCursor cursor;
    IceTPartOrder order;
    IceTSizeType start, i;
    IceTSizeType first_size = 0, packed = 0;
    IceTBoolean in_place;

    if (num_partitions < 2 || eventual_num_partitions < num_partitions
        || eventual_num_partitions % num_partitions != 0) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: cannot split in %d parts for %d eventual parts"
                       " (need 2 or more parts dividing the eventual"
                       " count).", who, (int)num_partitions,
                       (int)eventual_num_partitions);
        return;
    }
    if (out_images == NULL || offsets == NULL
        || !icetInputUsable(in_image, who)) {
        if (out_images == NULL || offsets == NULL) {
            icetRaiseError(ICET_INVALID_VALUE, "%s: no output arrays.", who);
        }
        return;
    }
    for (i = 0; pack == NULL && i < num_partitions; i++) {
        if (!icetInputUsable(out_images[i], who)) return;
        if (i > 0 && icetSparseImageEqual(out_images[i], in_image)) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "%s: only the first output may be the input.",
                           who);
            return;
        }
    }
    icetSparseInputInit(&in, in_image);
    in_place = pack == NULL && icetSparseImageEqual(out_images[0], in_image);

    /* The parts in the input's order, so one pass cuts them all (block 0
     * is part 0 either way). */
    icetPartOrderInit(&order, in.num_pixels, num_partitions,
                      eventual_num_partitions, interlace);
    icetInputCursor(&in, &cursor);
    start = 0;
    for (i = 0; i < num_partitions; i++) {
        IceTSizeType t;
        IceTSizeType size = icetPartOrderNext(&order, i, &t);
        offsets[t] = in_image_offset + start;
        if (t == 0) {
            first_size = size;
        }
        if (t == 0 && in_place) {
            /* Written last, over its own input: skip it for now. */
            if (!icetCursorSkip(in.layered, &cursor, size)) {
                icetSparseCorrupt(who);
                return;
            }
        } else {
            if (pack != NULL) {
                /* The bound covers every part's headers: the records
                 * are the input's, each once. */
                if (pack_bytes - packed < ICET_IMAGE_HEADER_BYTES) {
                    icetRaiseError(ICET_SANITY_CHECK_FAIL,
                                   "%s: packed parts overran.", who);
                    return;
                }
                out_images[t] = icetSparseLike(&in, pack + packed, size, 1);
            }
            if (!icetPrepareLike(&in, out_images[t], size, 1, who)) {
                icetSparseImageMakeEmpty(out_images[t]);
                return;
            }
            if (!icetSparseCopyRange(in.layered, &cursor, size,
                                     out_images[t], who)) {
                return;
            }
            if (pack != NULL) {
                packed += (icetSparseImageGetCompressedBufferSize(
                               out_images[t]) + 7) & ~7;
            }
        }
        start += size;
    }

    if (in_place) {
        icetInputCursor(&in, &cursor);
        if (icetPrepareLike(&in, out_images[0], first_size, 1, who)) {
            icetSparseCopyRange(in.layered, &cursor, first_size,
                                out_images[0], who);
        }
    }
}

void
icetSparseImageSplit(const IceTSparseImage in_image,
                     IceTSizeType in_image_offset,
                     IceTInt num_partitions,
                     IceTInt eventual_num_partitions,
                     IceTSparseImage *out_images,
                     IceTSizeType *offsets)
{
    icetSplitParts(in_image, in_image_offset, num_partitions,
                   eventual_num_partitions, ICET_FALSE, out_images, offsets,
                   NULL, 0, "icetSparseImageSplit");
}

void
icetSparseImageSplitParts(const IceTSparseImage in_image,
                          IceTSizeType in_image_offset,
                          IceTInt num_partitions,
                          IceTInt eventual_num_partitions,
                          IceTBoolean interlace,
                          IceTSparseImage *out_images,
                          IceTSizeType *offsets)
{
    icetSplitParts(in_image, in_image_offset, num_partitions,
                   interlace ? num_partitions : eventual_num_partitions,
                   interlace, out_images, offsets, NULL, 0,
                   "icetSparseImageSplitParts");
}

/* ---- Interlace ---------------------------------------------------------- */

/* Interlaced index of the block at original position o: the bit reversal of
 * o over ceil(log2 e) bits when that is a block, else o.  It is its own
 * inverse. */
static IceTSizeType icetInterlaceIndex(IceTSizeType o, IceTSizeType e)
{
    IceTUInt bits = 0, reversed = 0, b;
    while (((IceTInt64)1 << bits) < e) bits++;
    for (b = 0; b < bits; b++) {
        if ((IceTUInt)o & (1u << b)) reversed |= 1u << (bits - 1 - b);
    }
    return (IceTSizeType)reversed < e ? (IceTSizeType)reversed : o;
}

static IceTSizeType icetInterlaceBlockSize(IceTSizeType o, IceTSizeType e,
                                           IceTSizeType n)
{
    return n/e + (icetInterlaceIndex(o, e) < n%e ? 1 : 0);
}

IceTSizeType
icetGetInterlaceOffset(IceTInt partition_index,
                       IceTInt eventual_num_partitions,
                       IceTSizeType original_image_size)
{
    IceTSizeType original, o, offset = 0;
    if (eventual_num_partitions < 1 || partition_index < 0
        || partition_index >= eventual_num_partitions
        || original_image_size < 0) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetGetInterlaceOffset: part %d of %d is not valid.",
                       (int)partition_index, (int)eventual_num_partitions);
        return 0;
    }
    if (eventual_num_partitions < 2) return 0;
    original = icetInterlaceIndex(partition_index, eventual_num_partitions);
    for (o = 0; o < original; o++) {
        offset += icetInterlaceBlockSize(o, eventual_num_partitions,
                                         original_image_size);
    }
    return offset;
}

/* Where a block starts in the input: enough to resume a cursor there. */
typedef struct {
    const IceTByte *pos;
    IceTSizeType inactive_left;
    IceTSizeType active_left;
    IceTSizeType frags_left;    /* layered only */
} IceTInterlaceMark;
/* The documented scratch size is sizeof(void *) + 2*sizeof(IceTSizeType) a
 * block; a layered mark also keeps the fragments left, so the scratch is
 * the larger of the two. */
#define ICET_INTERLACE_MARK_BYTES                                            \
    (sizeof(IceTInterlaceMark) > sizeof(void *) + 2*sizeof(IceTSizeType)     \
     ? sizeof(IceTInterlaceMark) : sizeof(void *) + 2*sizeof(IceTSizeType))

void
icetSparseImageInterlace(const IceTSparseImage in_image,
                         IceTInt eventual_num_partitions,
                         IceTEnum scratch_state_buffer,
                         IceTSparseImage out_image)
{
    static const char who[] = "icetSparseImageInterlace";
    const IceTSizeType e = eventual_num_partitions;
    IceTSparseInput in;
    IceTSparseCursor cursor;
    IceTSparseWriter writer;
    IceTInterlaceMark *marks;
    IceTSizeType o, k;

    if (eventual_num_partitions < 2) {
        icetSparseImageCopyPixels(in_image, 0,
                                  icetSparseImageGetNumPixels(in_image),
                                  out_image);
        return;
    }
    if (!icetInputUsable(in_image, who)
        || !icetInputUsable(out_image, who)) {
        return;
    }
    if (icetSparseImageEqual(out_image, in_image)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: input and output must differ.", who);
        return;
    }
    if ((IceTInt64)e*(IceTInt64)ICET_INTERLACE_MARK_BYTES > 0x7FFFFFFF) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %d parts are too many.", who,
                       (int)e);
        return;
    }
    icetSparseInputInit(&in, in_image);
    if (!icetPrepareLike(&in, out_image, in.width, in.height, who)) {
        icetSparseImageMakeEmpty(out_image);
        return;
    }
    /* The scratch holds one mark per block; the state buffer is sized as
     * documented (pointer + 2 sizes each) and marks are no larger. */
    marks = (IceTInterlaceMark *)icetGetStateBuffer(
        scratch_state_buffer, e*(IceTSizeType)ICET_INTERLACE_MARK_BYTES);
    if (marks == NULL) {
        icetSparseImageMakeEmpty(out_image);
        return;
    }

    icetTimingInterlaceBegin();
    /* Pass 1: find where every original block starts. */
    icetInputCursor(&in, &cursor);
    for (o = 0; o < e; o++) {
        marks[o].pos = cursor.pos;
        marks[o].inactive_left = cursor.inactive_left;
        marks[o].active_left = cursor.active_left;
        marks[o].frags_left = cursor.frags_left;
        if (!icetCursorSkip(in.layered, &cursor,
                            icetInterlaceBlockSize(o, e, in.num_pixels))) {
            icetSparseCorrupt(who);
            icetSparseImageMakeEmpty(out_image);
            icetTimingInterlaceEnd();
            return;
        }
    }
    /* Pass 2: append the blocks in interlaced order.  Pass 1 validated
     * every run these copies will read. */
    if (in.layered) {
        WriterBeginLayered(&writer, icetSparseImageRuns(out_image));
    } else {
        WriterBeginClassic(&writer, icetSparseImageRuns(out_image));
    }
    for (k = 0; k < e; k++) {
        o = icetInterlaceIndex(k, e);
        icetInputCursor(&in, &cursor);
        cursor.pos = marks[o].pos;
        cursor.inactive_left = marks[o].inactive_left;
        cursor.active_left = marks[o].active_left;
        cursor.frags_left = marks[o].frags_left;
        if (!icetCursorCopy(in.layered, &cursor,
                            icetInterlaceBlockSize(o, e, in.num_pixels),
                            &writer)) {
            icetSparseCorrupt(who);
            icetSparseImageMakeEmpty(out_image);
            icetTimingInterlaceEnd();
            return;
        }
    }
    icetSparseImageSetUsedBytes(out_image, in.layered
                                ? WriterEndLayered(&writer)
                                : WriterEndClassic(&writer));
    icetTimingInterlaceEnd();
}

/* ---- Self-sizing variants ------------------------------------------------
 *
 * A layered image has no size bound by pixel count, so these size their
 * outputs from the input's used bytes: a range of pixels needs at most the
 * input's runs plus the headers of the runs cut at its two ends, and an
 * interlaced image at most one header more per block. */

/* A sparse image of the input's kind and formats, width x height, in
 * bytes bytes at buffer (which the caller sized). */
static IceTSparseImage icetSparseLike(const IceTSparseInput *in,
                                      IceTVoid *buffer,
                                      IceTSizeType width,
                                      IceTSizeType height)
{
    IceTSparseImage image;
    if (in->layered) {
        image = icetSparseLayeredImageAssignBuffer(buffer, width, height);
    } else {
        image = icetSparseImageAssignBuffer(buffer, width, height);
    }
    if (!icetSparseImageIsNull(image)) {
        IceTInt *header = icetSparseImageHeader(image);
        header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)in->color_format;
        header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)in->depth_format;
    }
    return image;
}

/* Bytes for a copy of part of the input with `extra_runs` more headers,
 * never less than a classic buffer for `pixels` would get. */
static IceTSizeType icetAllocBytes(const IceTSparseInput *in,
                                   IceTSizeType pixels,
                                   IceTInt64 extra_runs)
{
    IceTInt64 bytes = (IceTInt64)in->used_bytes
        + extra_runs*ICET_LAYERED_RUN_HEADER_BYTES;
    if (!in->layered) {
        IceTInt64 classic = icetSparseImageBound64(pixels, in->record_bytes);
        if (classic > bytes) bytes = classic;
    }
    bytes = (bytes + 7) & ~(IceTInt64)7;
    return bytes > 0x7FFFFFFF ? -1 : (IceTSizeType)bytes;
}

void
icetSparseImageSplitAlloc(const IceTSparseImage in_image,
                          IceTSizeType in_image_offset,
                          IceTInt num_partitions,
                          IceTInt eventual_num_partitions,
                          IceTEnum out_buffer_pname,
                          IceTSparseImage *out_images,
                          IceTSizeType *offsets)
{
    icetSparseImageSplitPartsAlloc(in_image, in_image_offset, num_partitions,
                                   eventual_num_partitions, ICET_FALSE,
                                   out_buffer_pname, out_images, offsets);
}

void
icetSparseImageSplitPartsAlloc(const IceTSparseImage in_image,
                               IceTSizeType in_image_offset,
                               IceTInt num_partitions,
                               IceTInt eventual_num_partitions,
                               IceTBoolean interlace,
                               IceTEnum out_buffer_pname,
                               IceTSparseImage *out_images,
                               IceTSizeType *offsets)
{
    static const char who[] = "icetSparseImageSplitAlloc";
    IceTSparseInput in;
    IceTSizeType part_pixels, slot;
    IceTInt64 pack;
    IceTByte *slots;
    IceTInt i;
    if (interlace) eventual_num_partitions = num_partitions;
    if (out_images == NULL || offsets == NULL || num_partitions < 2) {
        /* The checks and their errors are the plain split's. */
        icetSplitParts(in_image, in_image_offset, num_partitions,
                       eventual_num_partitions, interlace, out_images,
                       offsets, NULL, 0, who);
        return;
    }
    if (!icetInputUsable(in_image, who)) return;
    icetSparseInputInit(&in, in_image);
    if (in.layered) {
        /* The parts one after the other: together they hold the input's
         * records once, and per part at most an image header, the two
         * run headers of its cut ends and the alignment. */
        pack = (IceTInt64)in.used_bytes + (IceTInt64)num_partitions
            *(ICET_IMAGE_HEADER_BYTES + 2*ICET_LAYERED_RUN_HEADER_BYTES + 8);
        if (pack > 0x7FFFFFFF) {
            icetRaiseError(ICET_OUT_OF_MEMORY, "%s: %d parts of a %d-byte"
                           " image do not fit a buffer.", who,
                           (int)num_partitions, (int)in.used_bytes);
            return;
        }
        slots = (IceTByte *)icetGetStateBuffer(out_buffer_pname,
                                               (IceTSizeType)pack);
        if (slots == NULL) return;
        icetSplitParts(in_image, in_image_offset, num_partitions,
                       eventual_num_partitions, interlace, out_images,
                       offsets, slots, (IceTSizeType)pack, who);
        return;
    }
    part_pixels = icetSparseImageSplitPartitionNumPixels(
        in.num_pixels, num_partitions, eventual_num_partitions);
    slots = icetStateBufferSlots(out_buffer_pname,
                                 icetAllocBytes(&in, part_pixels, 2),
                                 num_partitions, &slot, who);
    if (slots == NULL) return;
    for (i = 0; i < num_partitions; i++) {
        out_images[i] = icetSparseLike(&in, slots + (size_t)i*slot,
                                       part_pixels, 1);
    }
    icetSplitParts(in_image, in_image_offset, num_partitions,
                   eventual_num_partitions, interlace, out_images, offsets,
                   NULL, 0, who);
}

IceTSparseImage
icetSparseImageInterlaceAlloc(const IceTSparseImage in_image,
                              IceTInt eventual_num_partitions,
                              IceTEnum scratch_state_buffer,
                              IceTEnum out_buffer_pname)
{
    static const char who[] = "icetSparseImageInterlaceAlloc";
    IceTSparseInput in;
    IceTSizeType bytes;
    IceTSparseImage out;
    if (!icetInputUsable(in_image, who)) return icetSparseImageNull();
    icetSparseInputInit(&in, in_image);
    bytes = icetAllocBytes(&in, in.num_pixels,
                           (IceTInt64)(eventual_num_partitions > 1
                                       ? eventual_num_partitions : 1) + 1);
    if (bytes < 0) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%s: image too large.", who);
        return icetSparseImageNull();
    }
    out = icetSparseLike(&in, icetGetStateBuffer(out_buffer_pname, bytes),
                         in.width, in.height);
    if (icetSparseImageIsNull(out)) return out;
    icetSparseImageInterlace(in_image, eventual_num_partitions,
                             scratch_state_buffer, out);
    return out;
}
