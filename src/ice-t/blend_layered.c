/* blend_layered.c - the final blend of layered compositing: each
 * pixel's merged fragments over the background.
 *
 * A pixel is blended front to back: C = 0, T = 1, and for each fragment
 * C += T*c, T *= 1 - a; then C += T*background.  That is the over of the
 * fragments back to front, evaluated so that each step waits only for
 * one multiply of T (back to front, acc = c + (1 - a)*acc waits for a
 * multiply and an add: measured 7-9% of a whole layered frame).
 *
 * This is the only place layered colours are combined, and the core is
 * built with -ffp-contract=off (CMakeLists.txt): one code path, no fused
 * multiply-add on some machines and not on others, so every strategy and
 * rank count gives the same bits.  Arithmetic is float; UBYTE fragments
 * are widened (v/255) and the result rounded to nearest once, so the
 * error stays within one step of the exact value however many fragments
 * a pixel has.  The blend either writes a full image (icetDecodeLayered)
 * or a classic sparse image (icetSparseLayeredBlend, so that the ranks
 * owning the pixels blend them before they are collected); both go
 * through icetBlendFragments.
 */

#include "layered_private.h"

#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

/* `background` points to this: the image's own background value first
 * (what empty pixels get), then the float colour blended under. */
typedef struct {
    IceTByte native[16];
    IceTFloat color[4];
} IceTLayeredBackground;

/* A pixel's blend: ICET_BLEND_BEGIN, then ICET_BLEND_FRAGMENT for each
 * fragment front to back, then ICET_BLEND_FINISH with the background.
 * r, g, b, a gather the colour, t is what the fragments so far let
 * through.  Every layered blend goes through these, so each pixel's result
 * is the same float operations in the same order whichever pass makes it.
 * is_float is a constant at every call. */
#define ICET_BLEND_BEGIN(r, g, b, a, t)                                      \
    do {                                                                     \
        (r) = 0.0f;                                                          \
        (g) = 0.0f;                                                          \
        (b) = 0.0f;                                                          \
        (a) = 0.0f;                                                          \
        (t) = 1.0f;                                                          \
    } while (0)
#define ICET_BLEND_FRAGMENT(f, is_float, r, g, b, a, t)                      \
    do {                                                                     \
        IceTFloat icet_fr_, icet_fg_, icet_fb_, icet_fa_;                    \
        if (is_float) {                                                      \
            icet_fr_ = icetLoadF32(f);                                       \
            icet_fg_ = icetLoadF32((f) + 4);                                 \
            icet_fb_ = icetLoadF32((f) + 8);                                 \
            icet_fa_ = icetLoadF32((f) + 12);                                \
        } else {                                                             \
            const IceTUByte *icet_u_ = (const IceTUByte *)(f);               \
            icet_fr_ = (IceTFloat)icet_u_[0]/255.0f;                         \
            icet_fg_ = (IceTFloat)icet_u_[1]/255.0f;                         \
            icet_fb_ = (IceTFloat)icet_u_[2]/255.0f;                         \
            icet_fa_ = (IceTFloat)icet_u_[3]/255.0f;                         \
        }                                                                    \
        (r) += (t)*icet_fr_;                                                 \
        (g) += (t)*icet_fg_;                                                 \
        (b) += (t)*icet_fb_;                                                 \
        (a) += (t)*icet_fa_;                                                 \
        (t) *= 1.0f - icet_fa_;                                              \
    } while (0)
#define ICET_BLEND_FINISH(bg, r, g, b, a, t)                                 \
    do {                                                                     \
        (r) += (t)*(bg)[0];                                                  \
        (g) += (t)*(bg)[1];                                                  \
        (b) += (t)*(bg)[2];                                                  \
        (a) += (t)*(bg)[3];                                                  \
    } while (0)

ICET_ALWAYS_INLINE void icetStoreBlended(IceTByte *co,
                                         IceTFloat r, IceTFloat g,
                                         IceTFloat b, IceTFloat a,
                                         const int is_float)
{
    if (is_float) {
        icetStoreF32(co, r);
        icetStoreF32(co + 4, g);
        icetStoreF32(co + 8, b);
        icetStoreF32(co + 12, a);
    } else {
        co[0] = icetLayeredToUByte(r);
        co[1] = icetLayeredToUByte(g);
        co[2] = icetLayeredToUByte(b);
        co[3] = icetLayeredToUByte(a);
    }
}

/* Blends the record at rec (count n, n fragments front to back) over the
 * float background and writes the pixel's colour at co.  Channels live in
 * scalars (no round trip through memory). */
ICET_ALWAYS_INLINE void icetBlendFragments(IceTByte *co,
                                           const IceTByte *rec,
                                           IceTSizeType n,
                                           const IceTFloat *background,
                                           const int is_float,
                                           const IceTSizeType depth_bytes)
{
    const IceTSizeType frag = (is_float ? 16 : 4) + depth_bytes;
    const IceTByte *f = rec + ICET_LAYER_COUNT_BYTES;
    IceTFloat r, g, b, a, t;
    IceTSizeType i;
    ICET_BLEND_BEGIN(r, g, b, a, t);
    if (n == 1) {
        /* Most pixels (a predictable branch): straight-line code. */
        ICET_BLEND_FRAGMENT(f, is_float, r, g, b, a, t);
    } else {
        for (i = 0; i < n; i++, f += frag) {
            ICET_BLEND_FRAGMENT(f, is_float, r, g, b, a, t);
        }
    }
    ICET_BLEND_FINISH(background, r, g, b, a, t);
    icetStoreBlended(co, r, g, b, a, is_float);
}

#define ICETD_BG_(background) \
    (((const IceTLayeredBackground *)(const void *)(background))->color)
#define ICETD_LAYERED_SECTION_(header, active, frag)                         \
    ((active) == 0 ? (IceTInt64)0                                            \
     : (IceTInt64)(active)*ICET_LAYER_COUNT_BYTES                            \
       + (IceTInt64)icetLoadU32((header) + 8)*(frag))

/* Size of every record of a run whose fragments divide evenly over its
 * active pixels, if they all have that count. */
#define ICETD_LAYERED_UNIFORM_(header, active, frag)                         \
    ((active) > 0 && icetLoadU32((header) + 8) % (IceTUInt)(active) == 0    \
     ? (IceTInt64)ICET_LAYER_COUNT_BYTES                                     \
       + (IceTInt64)(icetLoadU32((header) + 8)/(IceTUInt)(active))*(frag)   \
     : (IceTInt64)0)

#define ICETD_FUNCTION        icetDecodeLayeredUByte
#define ICETD_COLOR_BYTES     4
#define ICETD_DEPTH_BYTES     0
#define ICETD_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETD_SECTION_BYTES(header, active) \
    ICETD_LAYERED_SECTION_(header, active, 8)
#define ICETD_RECORD_BYTES(rec) \
    (ICET_LAYER_COUNT_BYTES + icetLoadLayerCount(rec)*8)
#define ICETD_UNIFORM_RECORD_BYTES(header, active) \
    ICETD_LAYERED_UNIFORM_(header, active, 8)
#define ICETD_PUT_COLOR(co, rec) \
    icetBlendFragments((co), (rec), icetLoadLayerCount(rec), \
                       ICETD_BG_(background), 0, 4)
#define ICETD_PUT_DEPTH(dp, rec) \
    memcpy((dp), (rec) + ICET_LAYER_COUNT_BYTES + 4, 4)
#include "decompress_body.h"

#define ICETD_FUNCTION        icetDecodeLayeredFloat
#define ICETD_COLOR_BYTES     16
#define ICETD_DEPTH_BYTES     0
#define ICETD_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETD_SECTION_BYTES(header, active) \
    ICETD_LAYERED_SECTION_(header, active, 20)
#define ICETD_RECORD_BYTES(rec) \
    (ICET_LAYER_COUNT_BYTES + icetLoadLayerCount(rec)*20)
#define ICETD_UNIFORM_RECORD_BYTES(header, active) \
    ICETD_LAYERED_UNIFORM_(header, active, 20)
#define ICETD_PUT_COLOR(co, rec) \
    icetBlendFragments((co), (rec), icetLoadLayerCount(rec), \
                       ICETD_BG_(background), 1, 4)
#define ICETD_PUT_DEPTH(dp, rec) \
    memcpy((dp), (rec) + ICET_LAYER_COUNT_BYTES + 16, 4)
#include "decompress_body.h"

/* Intervals: fragments of two depths; the front one is the pixel's. */
#define ICETD_FUNCTION        icetDecodeIntervalUByte
#define ICETD_COLOR_BYTES     4
#define ICETD_DEPTH_BYTES     0
#define ICETD_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETD_SECTION_BYTES(header, active) \
    ICETD_LAYERED_SECTION_(header, active, 12)
#define ICETD_RECORD_BYTES(rec) \
    (ICET_LAYER_COUNT_BYTES + icetLoadLayerCount(rec)*12)
#define ICETD_UNIFORM_RECORD_BYTES(header, active) \
    ICETD_LAYERED_UNIFORM_(header, active, 12)
#define ICETD_PUT_COLOR(co, rec) \
    icetBlendFragments((co), (rec), icetLoadLayerCount(rec), \
                       ICETD_BG_(background), 0, 8)
#define ICETD_PUT_DEPTH(dp, rec) \
    memcpy((dp), (rec) + ICET_LAYER_COUNT_BYTES + 4, 4)
#include "decompress_body.h"

#define ICETD_FUNCTION        icetDecodeIntervalFloat
#define ICETD_COLOR_BYTES     16
#define ICETD_DEPTH_BYTES     0
#define ICETD_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETD_SECTION_BYTES(header, active) \
    ICETD_LAYERED_SECTION_(header, active, 24)
#define ICETD_RECORD_BYTES(rec) \
    (ICET_LAYER_COUNT_BYTES + icetLoadLayerCount(rec)*24)
#define ICETD_UNIFORM_RECORD_BYTES(header, active) \
    ICETD_LAYERED_UNIFORM_(header, active, 24)
#define ICETD_PUT_COLOR(co, rec) \
    icetBlendFragments((co), (rec), icetLoadLayerCount(rec), \
                       ICETD_BG_(background), 1, 8)
#define ICETD_PUT_DEPTH(dp, rec) \
    memcpy((dp), (rec) + ICET_LAYER_COUNT_BYTES + 16, 4)
#include "decompress_body.h"

#undef ICETD_LAYERED_SECTION_
#undef ICETD_LAYERED_UNIFORM_
#undef ICETD_BG_

/* The true background (before the first frame: none) in both forms. */
static void icetLayeredReadBackground(IceTEnum color_format,
                                      IceTLayeredBackground *bg)
{
    int c;
    memset(bg, 0, sizeof(*bg));
    if (icetStateGetType(ICET_TRUE_BACKGROUND_COLOR) == ICET_FLOAT
        && icetStateGetNumEntries(ICET_TRUE_BACKGROUND_COLOR) >= 4) {
        memcpy(bg->color, icetUnsafeStateGetFloat(ICET_TRUE_BACKGROUND_COLOR),
               sizeof(bg->color));
    }
    if (icetColorFormatBytes(color_format) == 4) {
        for (c = 0; c < 4; c++) {
            bg->native[c] = icetLayeredToUByte(bg->color[c]);
        }
    } else {
        memcpy(bg->native, bg->color, sizeof(bg->color));
    }
}

IceTSizeType icetDecodeLayered(IceTEnum color_format,
                               IceTEnum depth_format,
                               const IceTByte *runs,
                               const IceTByte *runs_end,
                               IceTSizeType num_pixels,
                               IceTByte *color_out,
                               IceTByte *depth_out)
{
    IceTLayeredBackground bg;
    const IceTByte *b = (const IceTByte *)&bg;
    const int ubyte = icetColorFormatBytes(color_format) == 4;
    icetLayeredReadBackground(color_format, &bg);
    if (depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL) {
        return ubyte
            ? icetDecodeIntervalUByte(runs, runs_end, num_pixels, color_out,
                                      depth_out, b)
            : icetDecodeIntervalFloat(runs, runs_end, num_pixels, color_out,
                                      depth_out, b);
    }
    return ubyte
        ? icetDecodeLayeredUByte(runs, runs_end, num_pixels, color_out,
                                 depth_out, b)
        : icetDecodeLayeredFloat(runs, runs_end, num_pixels, color_out,
                                 depth_out, b);
}

/* The count of fragments blended: only the run headers are read, a run's
 * records take its active count bytes and its total of fragments. */
void icetLayeredAddBlended(IceTInt64 n)
{
    IceTInt64 total = n;
    if (icetStateGetType(ICET_LAYER_FRAGMENTS_BLENDED) == ICET_INT
        && icetStateGetNumEntries(ICET_LAYER_FRAGMENTS_BLENDED) >= 1) {
        total += *icetUnsafeStateGetInteger(ICET_LAYER_FRAGMENTS_BLENDED);
    }
    if (total > 0x7FFFFFFF) total = 0x7FFFFFFF;
    icetStateSetInteger(ICET_LAYER_FRAGMENTS_BLENDED, (IceTInt)total);
}

void icetLayeredCountBlended(const IceTByte *runs, const IceTByte *end,
                             IceTSizeType frag)
{
    IceTInt64 total = 0;
    while (end - runs >= ICET_LAYERED_RUN_HEADER_BYTES) {
        const IceTInt64 active = icetLoadU32(runs + 4);
        const IceTInt64 frags = icetLoadU32(runs + 8);
        const IceTInt64 section = active == 0 ? 0
            : active*ICET_LAYER_COUNT_BYTES + frags*frag;
        runs += ICET_LAYERED_RUN_HEADER_BYTES;
        if (section > end - runs) break;       /* corrupt: stop counting */
        if (active > 0) total += frags;
        runs += section;
    }
    icetLayeredAddBlended(total);
}

/* ---- Blending into a classic sparse image --------------------------------
 *
 * The output's records are what icetDecodeLayered would write for a
 * pixel: the blended colour, then (with_depth) the front-most depth.
 * Inactive pixels stay inactive when decoding a classic image gives them
 * the same bytes as the layered decode (a transparent background, the
 * usual case); otherwise (fill) they become active records holding the
 * background and depth 1, in one run of all the pixels. */

static const IceTFloat icet_far_depth = 1.0f;

/* Writes the front-most depth of a blended pixel (1 with no fragment). */
#define ICET_PUT_FRONT_DEPTH(out, front, color_bytes)                        \
    do {                                                                     \
        if ((front) != NULL) memcpy((out), (front) + (color_bytes), 4);      \
        else memcpy((out), &icet_far_depth, 4);                              \
    } while (0)

/* Writes the classic record of a blended pixel at out: its colour, then
 * (with_depth) the depth of front, its front-most fragment (NULL: none).
 * Returns the end of the record. */
ICET_ALWAYS_INLINE IceTByte *icetPutBlendedRecord(IceTByte *out,
                                                  IceTFloat r, IceTFloat g,
                                                  IceTFloat b, IceTFloat a,
                                                  const IceTByte *front,
                                                  const int is_float,
                                                  const int with_depth)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    icetStoreBlended(out, r, g, b, a, is_float);
    out += color_bytes;
    if (with_depth) {
        ICET_PUT_FRONT_DEPTH(out, front, color_bytes);
        out += 4;
    }
    return out;
}

/* Blends the next k (<= c->active_left) records at cursor c into classic
 * records from out on: the colour, then (with_depth) the front-most depth.
 * Moves c->pos, c->frags_left and c->active_left past them and returns the
 * end of what it wrote.  Counts are clamped to the run's total, so a
 * corrupt one cannot lead past the section its run header promised. */
ICET_ALWAYS_INLINE IceTByte *icetBlendRecords(IceTSparseCursor *c,
                                              IceTSizeType k,
                                              IceTByte *out,
                                              const IceTFloat *background,
                                              const int is_float,
                                              const IceTSizeType depth_bytes,
                                              const int with_depth)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + depth_bytes;
    const IceTByte *p = c->pos;
    IceTSizeType left = c->frags_left, i = 0;
    if (c->active_left > 0 && left % c->active_left == 0) {
        /* Every record may have the same count (1-layer images and their
         * merges): step by the size that gives, so the next record's place
         * does not wait for this one's count, and leave at the first
         * record that differs.  With one fragment a pixel every count is
         * 1 (an active pixel has one at least), so none is read. */
        const IceTSizeType each = left/c->active_left;
        const IceTSizeType stride = ICET_LAYER_COUNT_BYTES + each*frag;
        for (; i < k && (each == 1 || icetLoadLayerCount(p) == each); i++) {
            icetBlendFragments(out, p, each, background, is_float,
                               depth_bytes);
            out += color_bytes;
            if (with_depth) {
                ICET_PUT_FRONT_DEPTH(out, each > 0 ? p + ICET_LAYER_COUNT_BYTES
                                                   : NULL, color_bytes);
                out += 4;
            }
            p += stride;
        }
        left -= i*each;
    }
    for (; i < k; i++) {
        IceTSizeType n = icetLoadLayerCount(p);
        if (n > left) n = left;
        left -= n;
        icetBlendFragments(out, p, n, background, is_float, depth_bytes);
        out += color_bytes;
        if (with_depth) {
            ICET_PUT_FRONT_DEPTH(out, n > 0 ? p + ICET_LAYER_COUNT_BYTES
                                            : NULL, color_bytes);
            out += 4;
        }
        p += ICET_LAYER_COUNT_BYTES + n*frag;
    }
    c->pos = p;
    c->frags_left = left;
    c->active_left -= k;
    return out;
}

ICET_ALWAYS_INLINE IceTByte *icetBlendRuns(const IceTByte *pos,
                                           const IceTByte *end,
                                           IceTSizeType num_pixels,
                                           IceTByte *out,
                                           const IceTLayeredBackground *bg,
                                           const int is_float,
                                           const IceTSizeType depth_bytes,
                                           const int with_depth,
                                           const int fill,
                                           IceTInt64 *blended)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + depth_bytes;
    IceTSizeType done = 0;
    IceTInt64 count = 0;
    if (fill) {
        icetStoreU32(out, 0);
        icetStoreU32(out + 4, (IceTUInt)num_pixels);
        out += ICET_SPARSE_RUN_HEADER_BYTES;
    }
    while (done < num_pixels) {
        IceTUInt inactive, active, i;
        IceTSizeType frags_left;
        if (end - pos < ICET_LAYERED_RUN_HEADER_BYTES) return NULL;
        inactive = icetLoadU32(pos);
        active = icetLoadU32(pos + 4);
        frags_left = (IceTSizeType)icetLoadU32(pos + 8);
        if (active > 0) count += (IceTUInt)frags_left;
        if (!icetRunFits(inactive, active, num_pixels - done,
                         active == 0 ? 0
                         : (IceTInt64)active*ICET_LAYER_COUNT_BYTES
                           + (IceTInt64)(IceTUInt)frags_left*frag,
                         (IceTInt64)(end - pos
                                     - ICET_LAYERED_RUN_HEADER_BYTES))) {
            return NULL;
        }
        pos += ICET_LAYERED_RUN_HEADER_BYTES;
        if (fill) {
            for (i = 0; i < inactive; i++) {
                memcpy(out, bg->native, (size_t)color_bytes);
                out += color_bytes;
                if (with_depth) {
                    memcpy(out, &icet_far_depth, 4);
                    out += 4;
                }
            }
        } else {
            icetStoreU32(out, inactive);
            icetStoreU32(out + 4, active);
            out += ICET_SPARSE_RUN_HEADER_BYTES;
        }
        {
            IceTSparseCursor run;
            run.pos = pos;
            run.active_left = (IceTSizeType)active;
            run.frags_left = frags_left;
            out = icetBlendRecords(&run, (IceTSizeType)active, out,
                                   bg->color, is_float, depth_bytes,
                                   with_depth);
            pos = run.pos;
        }
        done += (IceTSizeType)(inactive + active);
    }
    *blended = count;
    return out;
}

/* One instantiation per format and output kind: chosen once per image. */
#define ICET_BLEND_RUNS_CASES_(db)                                           \
    switch ((is_float ? 4 : 0) | (with_depth ? 2 : 0) | (fill ? 1 : 0)) {   \
      case 0: return icetBlendRuns(runs, end, n, out, bg, 0, db, 0, 0, c);  \
      case 1: return icetBlendRuns(runs, end, n, out, bg, 0, db, 0, 1, c);  \
      case 2: return icetBlendRuns(runs, end, n, out, bg, 0, db, 1, 0, c);  \
      case 3: return icetBlendRuns(runs, end, n, out, bg, 0, db, 1, 1, c);  \
      case 4: return icetBlendRuns(runs, end, n, out, bg, 1, db, 0, 0, c);  \
      case 5: return icetBlendRuns(runs, end, n, out, bg, 1, db, 0, 1, c);  \
      case 6: return icetBlendRuns(runs, end, n, out, bg, 1, db, 1, 0, c);  \
      default: return icetBlendRuns(runs, end, n, out, bg, 1, db, 1, 1, c); \
    }
static IceTByte *icetBlendRunsAny(const IceTByte *runs,
                                  const IceTByte *end,
                                  IceTSizeType n,
                                  IceTByte *out,
                                  const IceTLayeredBackground *bg,
                                  int is_float, int interval, int with_depth,
                                  int fill, IceTInt64 *c)
{
    if (interval) {
        ICET_BLEND_RUNS_CASES_(8)
    }
    ICET_BLEND_RUNS_CASES_(4)
}
#undef ICET_BLEND_RUNS_CASES_

/* A classic sparse image of width x height in state buffer buffer_pname
 * for blended records of color_format (plus depth unless
 * ICET_COMPOSITE_ONE_BUFFER), holding every pixel active or at least
 * min_bytes.  Null image after an error (raised). */
IceTInt64 icetBlendedImageBound64(IceTInt64 num_pixels, IceTEnum color_format)
{
    return icetSparseImageBound64(num_pixels,
        icetColorFormatBytes(color_format)
        + (icetIsEnabled(ICET_COMPOSITE_ONE_BUFFER) ? 0 : 4));
}

static IceTSparseImage icetBlendedImageInBuffer(IceTEnum buffer_pname,
                                                IceTEnum color_format,
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTInt64 min_bytes,
                                                const char *who)
{
    const IceTSizeType num_pixels = width*height;
    /* The result keeps depth only where the output image will. */
    const IceTEnum depth_format = icetIsEnabled(ICET_COMPOSITE_ONE_BUFFER)
                                ? ICET_IMAGE_DEPTH_NONE
                                : ICET_IMAGE_DEPTH_FLOAT;
    IceTInt64 bytes = icetBlendedImageBound64(num_pixels, color_format);
    IceTSparseImage out;
    IceTInt *header;
    if (bytes < min_bytes) bytes = min_bytes;
    if (bytes > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%s: image too large.", who);
        return icetSparseImageNull();
    }
    out = icetSparseImageAssignBuffer(
        icetGetStateBuffer(buffer_pname, (IceTSizeType)bytes), width, height);
    header = icetSparseImageHeader(out);
    if (header == NULL) return out;
    /* The buffer was sized for these formats and pixels. */
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = num_pixels;
    return out;
}

/* Whether empty pixels need records holding the background (see above). */
static int icetBlendFills(IceTEnum color_format,
                          const IceTLayeredBackground *bg)
{
    IceTByte classic_bg[16];
    icetReadBackground(color_format, ICET_FALSE, classic_bg);
    return memcmp(bg->native, classic_bg,
                  (size_t)icetColorFormatBytes(color_format)) != 0;
}

IceTSparseImage icetSparseLayeredBlend(const IceTSparseImage layered,
                                       IceTEnum buffer_pname)
{
    static const char who[] = "icetSparseLayeredBlend";
    const IceTInt *header;
    IceTEnum color_format;
    IceTSizeType width, height, num_pixels;
    IceTLayeredBackground bg;
    IceTSparseImage out;
    IceTByte *end;
    IceTInt64 blended = 0;

    if (!icetSparseLayeredImageUsable(layered, who)) {
        return icetSparseImageNull();
    }
    header = icetSparseImageHeaderConst(layered);
    color_format = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    if (color_format != ICET_IMAGE_COLOR_RGBA_UBYTE
        && color_format != ICET_IMAGE_COLOR_RGBA_FLOAT) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: a layered image of colour"
                       " 0x%X cannot be blended.", who,
                       (unsigned)color_format);
        return icetSparseImageNull();
    }
    width = header[ICET_IMAGE_WIDTH_INDEX];
    height = header[ICET_IMAGE_HEIGHT_INDEX];
    num_pixels = width*height;
    /* All pixels active (fill), or the input's runs one for one: a run
     * header and every record shrink, so the input's size bounds it. */
    out = icetBlendedImageInBuffer(buffer_pname, color_format, width, height,
                                   header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                                   who);
    if (icetSparseImageHeader(out) == NULL) return out;

    icetLayeredReadBackground(color_format, &bg);
    icetTimingBlendBegin();
    end = icetBlendRunsAny(icetSparseImageRunsConst(layered),
                           (const IceTByte *)header
                               + header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                           num_pixels, icetSparseImageRuns(out), &bg,
                           icetColorFormatBytes(color_format) == 16,
                           header[ICET_IMAGE_DEPTH_FORMAT_INDEX]
                               == (IceTInt)ICET_IMAGE_DEPTH_FLOAT_INTERVAL,
                           icetSparseImageGetDepthFormat(out)
                               == ICET_IMAGE_DEPTH_FLOAT,
                           icetBlendFills(color_format, &bg), &blended);
    icetTimingBlendEnd();
    icetLayeredAddBlended(blended);
    if (end == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: corrupt sparse layered"
                       " image.", who);
        icetClearSparseImage(out);
        return out;
    }
    if (num_pixels == 0) end = icetSparseImageRuns(out);
    icetSparseImageSetUsedBytes(out, end);
    return out;
}

/* ---- Merging and blending in one pass ------------------------------------
 *
 * The last merge of a piece (its strategy says which one that is) can
 * blend as it merges and never write the merged lists: the output is the
 * bytes that merging and then icetSparseLayeredBlend give.  A pixel's two
 * lists are walked as the merge walks them (icetFragmentBefore is a total
 * order on distinct fragments), so every pixel is blended with the same
 * operations in the same order.  Its depth is the merge's first
 * fragment's.  Only when no merged count can pass
 * IceTLayerCount (nothing to cut) and empty pixels stay inactive. */

#define ICETS_NAME(x) x##MergeIn
#include "sparse_walk_layered.h"
#include "sparse_walk_body.h"
#define ICETS_NAME(x) x##BlendOut
#include "sparse_walk_body.h"

/* The next k records of c, where the other input has no pixel. */
ICET_ALWAYS_INLINE void icetBlendCopyStretch(IceTSparseCursor *c,
                                             IceTSparseWriter *w,
                                             IceTSizeType k,
                                             const int is_float,
                                             const IceTSizeType depth_bytes,
                                             const int with_depth)
{
    w->out = icetBlendRecords(c, k, w->out, c->blend_bg, is_float,
                              depth_bytes, with_depth);
    w->active += (IceTUInt)k;
}

/* The next k records of f and b (both active) merged and blended. */
ICET_ALWAYS_INLINE void icetMergeBlendStretch(IceTSparseCursor *f,
                                              IceTSparseCursor *b,
                                              IceTSparseWriter *w,
                                              IceTSizeType k,
                                              const int is_float,
                                              const IceTSizeType depth_bytes,
                                              const int with_depth)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + depth_bytes;
    const IceTFloat *const bg = f->blend_bg;
    const IceTByte *pf = f->pos, *pb = b->pos;
    IceTSizeType left_f = f->frags_left, left_b = b->frags_left, i;
    IceTByte *out = w->out;
    unsigned overlap = 0;

    if (left_f == f->active_left && left_b == b->active_left) {
        /* One fragment a pixel on both sides (see the merge's fast path
         * in composite.c): no count is read. */
        const IceTSizeType rec = ICET_LAYER_COUNT_BYTES + frag;
        for (i = 0; i < k; i++) {
            const IceTByte *x = pf + ICET_LAYER_COUNT_BYTES;
            const IceTByte *y = pb + ICET_LAYER_COUNT_BYTES;
            const int back_first = icetFragmentBefore(y, x, color_bytes,
                                                      depth_bytes);
            const IceTByte *near = back_first ? y : x;
            const IceTByte *far = back_first ? x : y;
            IceTFloat r, g, bl, a, t;
            if (depth_bytes == 8) {
                overlap |= (unsigned)(icetLoadF32(far + color_bytes)
                                      < icetLoadF32(near + color_bytes + 4));
            }
            ICET_BLEND_BEGIN(r, g, bl, a, t);
            ICET_BLEND_FRAGMENT(near, is_float, r, g, bl, a, t);
            ICET_BLEND_FRAGMENT(far, is_float, r, g, bl, a, t);
            ICET_BLEND_FINISH(bg, r, g, bl, a, t);
            out = icetPutBlendedRecord(out, r, g, bl, a, near, is_float,
                                       with_depth);
            pf += rec;
            pb += rec;
        }
        left_f -= k;
        left_b -= k;
    } else {
        for (i = 0; i < k; i++) {
            IceTSizeType nf = icetLoadLayerCount(pf);
            IceTSizeType nb = icetLoadLayerCount(pb);
            const IceTByte *sf, *sb, *ef, *eb, *near = NULL;
            IceTFloat r, g, bl, a, t;
            IceTFloat before_back = -1.0f;  /* in front of every depth */
            if (nf > left_f) nf = left_f;   /* corrupt: clamp */
            if (nb > left_b) nb = left_b;
            left_f -= nf;
            left_b -= nb;
            sf = pf + ICET_LAYER_COUNT_BYTES;
            sb = pb + ICET_LAYER_COUNT_BYTES;
            ef = sf + nf*frag;
            eb = sb + nb*frag;
            if (nb > 0 && (nf == 0 || icetFragmentBefore(sb, sf,
                                                         color_bytes,
                                                         depth_bytes))) {
                near = sb;
            } else if (nf > 0) {
                near = sf;
            }
            ICET_BLEND_BEGIN(r, g, bl, a, t);
            while (sf < ef && sb < eb) {
                const IceTByte *take;
                if (icetFragmentBefore(sb, sf, color_bytes, depth_bytes)) {
                    take = sb;
                    sb += frag;
                } else {
                    take = sf;
                    sf += frag;
                }
                if (depth_bytes == 8) {
                    /* Intervals of the two lists, in blend order: the one
                     * blended before ends at or in front of this front. */
                    overlap |= (unsigned)(icetLoadF32(take + color_bytes)
                                          < before_back);
                    before_back = icetLoadF32(take + color_bytes + 4);
                }
                ICET_BLEND_FRAGMENT(take, is_float, r, g, bl, a, t);
            }
            if (depth_bytes == 8) {
                /* The other list's rest starts at or behind the back of
                 * the last one blended. */
                const IceTByte *rest = sf < ef ? sf : sb < eb ? sb : NULL;
                if (rest != NULL) {
                    overlap |= (unsigned)(icetLoadF32(rest + color_bytes)
                                          < before_back);
                }
            }
            for (; sf < ef; sf += frag) {
                ICET_BLEND_FRAGMENT(sf, is_float, r, g, bl, a, t);
            }
            for (; sb < eb; sb += frag) {
                ICET_BLEND_FRAGMENT(sb, is_float, r, g, bl, a, t);
            }
            ICET_BLEND_FINISH(bg, r, g, bl, a, t);
            out = icetPutBlendedRecord(out, r, g, bl, a, near, is_float,
                                       with_depth);
            pf = ef;
            pb = eb;
        }
    }
    f->pos = pf;
    b->pos = pb;
    f->frags_left = left_f;
    b->frags_left = left_b;
    w->out = out;
    if (overlap) icetLayeredNoteOverlap();
}

#define ICETCC_FUNCTION        icetMergeBlendUByte
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 0, 4, 0)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 0, 4, 0)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION        icetMergeBlendUByteDepth
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 0, 4, 1)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 0, 4, 1)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION        icetMergeBlendFloat
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 1, 4, 0)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 1, 4, 0)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION        icetMergeBlendFloatDepth
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 1, 4, 1)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 1, 4, 1)
#include "cc_composite_body.h"

/* Intervals: the last merge blends every fragment, so it is the same
 * walk over records of two depths. */
#define ICETCC_FUNCTION        icetMergeBlendIntervalUByte
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 0, 8, 0)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 0, 8, 0)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION        icetMergeBlendIntervalUByteDepth
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 0, 8, 1)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 0, 8, 1)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION        icetMergeBlendIntervalFloat
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 1, 8, 0)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 1, 8, 0)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION        icetMergeBlendIntervalFloatDepth
#define ICETCC_SPLIT_NAME(x)   x##MergeIn
#define ICETCC_WRITER_NAME(x)  x##BlendOut
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeBlendStretch((f), (b), (w), (k), 1, 8, 1)
#define ICETCC_COPY(c, w, k)   icetBlendCopyStretch((c), (w), (k), 1, 8, 1)
#include "cc_composite_body.h"

/* ---- Merging many and blending in one pass --------------------------------
 *
 * A round that ends a piece's compositing with m > 2 parts (radix-k with
 * k > 2) would merge two at a time, writing lists the next merge reads
 * again, and blend in the last merge.  Walking all m cursors at once, a
 * stretch where every input is in the same state at a time, blends the
 * front-most of the m first fragments first: for lists sorted by
 * icetFragmentBefore that is the order the pairwise merges give, so every
 * pixel is blended with the same operations in the same order as there,
 * and the output is the same bytes.  Depths of one float
 * (intervals blend early in the merges before the last, which this walk
 * has none of). */

/* Of lists x and y (fragments [start, end)), the one whose first
 * fragment lies in front of the other's, or the one that has fragments
 * left (x when neither has). */
ICET_ALWAYS_INLINE IceTInt icetManyFront(const IceTByte *const *start,
                                         const IceTByte *const *end,
                                         IceTInt x,
                                         IceTInt y,
                                         const IceTSizeType color_bytes)
{
    if (end[y] == start[y]) return x;
    if (end[x] == start[x]) return y;
    return icetFragmentBefore(start[y], start[x], color_bytes, 4) ? y : x;
}

/* Lists x and y (fragments [start, end), each front to back) merged as
 * pointers into ptr, front to back; returns their number. */
#define ICET_MANY_SHORT 64
ICET_ALWAYS_INLINE IceTSizeType icetManyMergePointers(const IceTByte *xs,
                                                      const IceTByte *xe,
                                                      const IceTByte *ys,
                                                      const IceTByte *ye,
                                                      const IceTByte **ptr,
                                                      const IceTSizeType frag,
                                                      const IceTSizeType color_bytes)
{
    IceTSizeType n = 0;
    while (xs < xe && ys < ye) {
        if (icetFragmentBefore(ys, xs, color_bytes, 4)) {
            ptr[n++] = ys;
            ys += frag;
        } else {
            ptr[n++] = xs;
            xs += frag;
        }
    }
    for (; xs < xe; xs += frag) ptr[n++] = xs;
    for (; ys < ye; ys += frag) ptr[n++] = ys;
    return n;
}

/* Puts q[i] and q[j] (i < j) in order: the one in front at i. */
#define ICET_MANY_ORDER_(q, i, j, color_bytes)                               \
    do {                                                                     \
        const IceTByte *icet_x_ = (q)[i], *icet_y_ = (q)[j];                 \
        const int icet_swap_ =                                               \
            icetFragmentBefore(icet_y_, icet_x_, (color_bytes), 4);          \
        (q)[i] = icet_swap_ ? icet_y_ : icet_x_;                             \
        (q)[j] = icet_swap_ ? icet_x_ : icet_y_;                             \
    } while (0)

/* The next k pixels of the m (3 or 4) cursors in `on` (all active
 * there). */
ICET_ALWAYS_INLINE void icetMergeBlendManyStretch(IceTSparseCursor *const *on,
                                                  IceTInt m,
                                                  IceTSparseWriter *w,
                                                  IceTSizeType k,
                                                  const IceTFloat *bg,
                                                  const int is_float,
                                                  const int with_depth)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + 4;
    const IceTByte *pos[ICET_MERGE_MANY_MAX], *start[ICET_MERGE_MANY_MAX];
    const IceTByte *end[ICET_MERGE_MANY_MAX];
    IceTSizeType left[ICET_MERGE_MANY_MAX];
    IceTByte *out = w->out;
    IceTSizeType p;
    IceTInt j;

    int single = 1;

    for (j = 0; j < m; j++) {
        pos[j] = on[j]->pos;
        left[j] = on[j]->frags_left;
        single &= left[j] == on[j]->active_left;
    }
    if (single) {
        /* One fragment a pixel in every input (1-layer images): no count
         * is read, and the m fragments are put in order by a sorting
         * network of selects (no branch on the data), the order the
         * merges give. */
        const IceTSizeType rec = ICET_LAYER_COUNT_BYTES + frag;
        for (p = 0; p < k; p++) {
            const IceTByte *q[ICET_MERGE_MANY_MAX];
            IceTFloat r, g, bl, a, t;
            for (j = 0; j < m; j++) {
                q[j] = pos[j] + ICET_LAYER_COUNT_BYTES;
                pos[j] += rec;
            }
            if (m == 4) {
                ICET_MANY_ORDER_(q, 0, 1, color_bytes);
                ICET_MANY_ORDER_(q, 2, 3, color_bytes);
                ICET_MANY_ORDER_(q, 0, 2, color_bytes);
                ICET_MANY_ORDER_(q, 1, 3, color_bytes);
                ICET_MANY_ORDER_(q, 1, 2, color_bytes);
            } else {
                ICET_MANY_ORDER_(q, 0, 1, color_bytes);
                ICET_MANY_ORDER_(q, 1, 2, color_bytes);
                ICET_MANY_ORDER_(q, 0, 1, color_bytes);
            }
            ICET_BLEND_BEGIN(r, g, bl, a, t);
            for (j = 0; j < m; j++) {
                ICET_BLEND_FRAGMENT(q[j], is_float, r, g, bl, a, t);
            }
            ICET_BLEND_FINISH(bg, r, g, bl, a, t);
            out = icetPutBlendedRecord(out, r, g, bl, a, q[0], is_float,
                                       with_depth);
        }
        for (j = 0; j < m; j++) {
            on[j]->pos = pos[j];
            on[j]->frags_left -= k;
            on[j]->active_left -= k;
        }
        w->out = out;
        w->active += (IceTUInt)k;
        return;
    }
    for (p = 0; p < k; p++) {
        const IceTByte *near = NULL;
        IceTFloat r, g, bl, a, t;
        ICET_BLEND_BEGIN(r, g, bl, a, t);
        for (j = 0; j < m; j++) {
            IceTSizeType n = icetLoadLayerCount(pos[j]);
            if (n > left[j]) n = left[j];   /* corrupt: clamp */
            left[j] -= n;
            start[j] = pos[j] + ICET_LAYER_COUNT_BYTES;
            end[j] = start[j] + n*frag;
            pos[j] = end[j];
            if (n > 0 && (near == NULL
                          || icetFragmentBefore(start[j], near,
                                                color_bytes, 4))) {
                near = start[j];
            }
        }
        for (; j < ICET_MERGE_MANY_MAX; j++) start[j] = end[j] = NULL;
        if ((end[0] - start[0]) + (end[1] - start[1]) <= ICET_MANY_SHORT*frag
            && (end[2] - start[2]) + (end[3] - start[3])
                   <= ICET_MANY_SHORT*frag) {
            /* Short lists (nearly all): each pair merged into a list of
             * pointers on the stack, then the two merged as they are
             * blended: two comparisons a fragment, as in the chain of
             * merges, but nothing written to memory. */
            const IceTByte *p01[ICET_MANY_SHORT], *p23[ICET_MANY_SHORT];
            IceTSizeType i01 = icetManyMergePointers(start[0], end[0],
                                                     start[1], end[1], p01,
                                                     frag, color_bytes);
            IceTSizeType i23 = icetManyMergePointers(start[2], end[2],
                                                     start[3], end[3], p23,
                                                     frag, color_bytes);
            IceTSizeType x = 0, y = 0;
            while (x < i01 && y < i23) {
                const IceTByte *take;
                if (icetFragmentBefore(p23[y], p01[x], color_bytes, 4)) {
                    take = p23[y++];
                } else {
                    take = p01[x++];
                }
                ICET_BLEND_FRAGMENT(take, is_float, r, g, bl, a, t);
            }
            for (; x < i01; x++) {
                ICET_BLEND_FRAGMENT(p01[x], is_float, r, g, bl, a, t);
            }
            for (; y < i23; y++) {
                ICET_BLEND_FRAGMENT(p23[y], is_float, r, g, bl, a, t);
            }
        } else {
            /* A tournament of the two pairs, fragment by fragment: the
             * front-most remaining fragment of each pair, then of the
             * two; taking one replays only its pair. */
            IceTInt w01 = icetManyFront(start, end, 0, 1, color_bytes);
            IceTInt w23 = icetManyFront(start, end, 2, 3, color_bytes);
            for (;;) {
                const IceTInt from =
                    icetManyFront(start, end, w01, w23, color_bytes);
                const IceTByte *take = start[from];
                if (take == end[from]) break;   /* all blended */
                start[from] = take + frag;
                ICET_BLEND_FRAGMENT(take, is_float, r, g, bl, a, t);
                if (from < 2) {
                    w01 = icetManyFront(start, end, 0, 1, color_bytes);
                } else {
                    w23 = icetManyFront(start, end, 2, 3, color_bytes);
                }
            }
        }
        ICET_BLEND_FINISH(bg, r, g, bl, a, t);
        out = icetPutBlendedRecord(out, r, g, bl, a, near, is_float,
                                   with_depth);
    }
    for (j = 0; j < m; j++) {
        on[j]->pos = pos[j];
        on[j]->frags_left = left[j];
        on[j]->active_left -= k;
    }
    w->out = out;
    w->active += (IceTUInt)k;
}

/* The m cursors' pixels merged and blended into runs from out on; the end
 * of the output, or NULL when an input's runs are corrupt. */
ICET_ALWAYS_INLINE IceTByte *icetMergeBlendManyWalk(IceTSparseCursor *c,
                                                    IceTInt m,
                                                    IceTSizeType num_pixels,
                                                    IceTByte *out,
                                                    const int is_float,
                                                    const int with_depth)
{
    IceTSparseWriter writer;
    IceTSparseWriter *w = &writer;
    IceTSizeType left = num_pixels;
    IceTSparseCursor *on[ICET_MERGE_MANY_MAX];
    IceTInt i;

    WriterBeginBlendOut(w, out);
    while (left > 0) {
        IceTSizeType k = left;
        IceTInt num_on = 0;
        for (i = 0; i < m; i++) {
            IceTSparseCursor *ci = &c[i];
            while (ci->inactive_left == 0 && ci->active_left == 0) {
                if (!LoadRunMergeIn(ci)) return NULL;
            }
            if (ci->inactive_left > 0) {
                if (ci->inactive_left < k) k = ci->inactive_left;
            } else {
                if (ci->active_left < k) k = ci->active_left;
                on[num_on++] = ci;
            }
        }
        for (i = 0; i < m; i++) {
            if (c[i].inactive_left > 0) c[i].inactive_left -= k;
        }
        if (num_on == 0) {
            WriterAddInactiveBlendOut(w, k);
        } else if (num_on == 1) {
            icetBlendCopyStretch(on[0], w, k, is_float, 4, with_depth);
        } else if (num_on == 2) {
            icetMergeBlendStretch(on[0], on[1], w, k, is_float, 4,
                                  with_depth);
            on[0]->active_left -= k;
            on[1]->active_left -= k;
            w->active += (IceTUInt)k;
        } else {
            icetMergeBlendManyStretch(on, num_on, w, k, c[0].blend_bg,
                                      is_float, with_depth);
        }
        left -= k;
    }
    return WriterEndBlendOut(w);
}

/* The walk for each colour format, with and without the output depth. */
#define ICET_MERGE_BLEND_MANY_(name, is_float, with_depth)                   \
    static IceTByte *name(IceTSparseCursor *c, IceTInt m, IceTSizeType n,    \
                          IceTByte *out)                                     \
    {                                                                        \
        return icetMergeBlendManyWalk(c, m, n, out, (is_float),              \
                                      (with_depth));                         \
    }
ICET_MERGE_BLEND_MANY_(icetMergeBlendManyUByte, 0, 0)
ICET_MERGE_BLEND_MANY_(icetMergeBlendManyUByteDepth, 0, 1)
ICET_MERGE_BLEND_MANY_(icetMergeBlendManyFloat, 1, 0)
ICET_MERGE_BLEND_MANY_(icetMergeBlendManyFloatDepth, 1, 1)
#undef ICET_MERGE_BLEND_MANY_
#undef ICET_MANY_ORDER_

#undef ICET_PUT_FRONT_DEPTH

IceTBoolean icetLayeredBackgroundFills(IceTEnum color_format)
{
    IceTLayeredBackground bg;
    icetLayeredReadBackground(color_format, &bg);
    return icetBlendFills(color_format, &bg) ? ICET_TRUE : ICET_FALSE;
}

IceTSparseImage icetSparseLayeredMergeBlend(IceTSparseCursor *c,
                                            IceTInt m,
                                            IceTEnum color_format,
                                            IceTEnum depth_format,
                                            IceTSizeType width,
                                            IceTSizeType height,
                                            IceTEnum buffer_pname,
                                            const char *who)
{
    IceTLayeredBackground bg;
    IceTSparseImage out;
    IceTByte *runs, *end;
    IceTSizeType n;
    IceTInt64 loaded = 0;
    IceTInt i;
    int is_float, with_depth, ended = 1;

    if (m < 2 || m > ICET_MERGE_MANY_MAX
        || (m > 2 && depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL)) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL, "%s: cannot merge %d images"
                       " in one pass.", who, (int)m);
        return icetSparseImageNull();
    }
    icetLayeredReadBackground(color_format, &bg);
    if (icetBlendFills(color_format, &bg)) return icetSparseImageNull();
    out = icetBlendedImageInBuffer(buffer_pname, color_format, width, height,
                                   0, who);
    if (icetSparseImageHeader(out) == NULL) return out;
    /* bg outlives the merge below, which reads it through the cursors. */
    for (i = 0; i < m; i++) c[i].blend_bg = bg.color;
    is_float = icetColorFormatBytes(color_format) == 16;
    with_depth = icetSparseImageGetDepthFormat(out) == ICET_IMAGE_DEPTH_FLOAT;
    runs = icetSparseImageRuns(out);
    icetTimingLayerMergeBegin();
    n = width*height;
    if (m > 2) {
        switch ((is_float ? 2 : 0) | (with_depth ? 1 : 0)) {
          case 0: end = icetMergeBlendManyUByte(c, m, n, runs); break;
          case 1: end = icetMergeBlendManyUByteDepth(c, m, n, runs); break;
          case 2: end = icetMergeBlendManyFloat(c, m, n, runs); break;
          default: end = icetMergeBlendManyFloatDepth(c, m, n, runs); break;
        }
    } else {
        IceTSparseCursor *front = &c[0], *back = &c[1];
        switch ((depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL ? 4 : 0)
                | (is_float ? 2 : 0) | (with_depth ? 1 : 0)) {
          case 0: end = icetMergeBlendUByte(front, back, n, runs); break;
          case 1: end = icetMergeBlendUByteDepth(front, back, n, runs); break;
          case 2: end = icetMergeBlendFloat(front, back, n, runs); break;
          case 3: end = icetMergeBlendFloatDepth(front, back, n, runs); break;
          case 4: end = icetMergeBlendIntervalUByte(front, back, n, runs);
                  break;
          case 5: end = icetMergeBlendIntervalUByteDepth(front, back, n,
                                                         runs);
                  break;
          case 6: end = icetMergeBlendIntervalFloat(front, back, n, runs);
                  break;
          default: end = icetMergeBlendIntervalFloatDepth(front, back, n,
                                                          runs);
                   break;
        }
    }
    for (i = 0; i < m && end != NULL; i++) ended &= AtEndMergeIn(&c[i]);
    if (!ended) end = NULL;     /* runs past the last pixel */
    icetTimingLayerMergeEnd();
    /* The cursors counted the fragments of every run they loaded. */
    for (i = 0; i < m; i++) loaded += c[i].frags_loaded;
    icetLayeredAddBlended(loaded);
    if (end == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: corrupt sparse image runs.",
                       who);
        icetClearSparseImage(out);
        return out;
    }
    if (width*height == 0) end = runs;
    icetSparseImageSetUsedBytes(out, end);
    return out;
}
