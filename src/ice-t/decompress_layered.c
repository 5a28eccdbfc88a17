/* decompress_layered.c - the final blend of layered compositing: each
 * pixel's merged fragments, back to front, over the background.
 *
 * This is the only place layered colours are combined, and it is built
 * with -ffp-contract=off (CMakeLists.txt): one code path, no fused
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

static inline IceTUByte icetLayeredToUByte(IceTFloat v)
{
    const IceTFloat scaled = v*255.0f + 0.5f;
    if (!(scaled > 0.0f)) return 0;
    if (scaled >= 255.0f) return 255;
    return (IceTUByte)scaled;
}

/* Blends the record at rec (count n, n fragments front to back) over the
 * float background and writes the pixel's colour at co.  Per channel,
 * back to front: acc = c + (1 - a)*acc.  Channels live in scalars (no
 * round trip through memory); is_float is a constant at every call. */
ICET_ALWAYS_INLINE void icetBlendFragments(IceTByte *co,
                                           const IceTByte *rec,
                                           IceTSizeType n,
                                           const IceTFloat *background,
                                           const int is_float)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + 4;
    const IceTByte *f = rec + ICET_LAYER_COUNT_BYTES + n*frag;
    IceTFloat r = background[0], g = background[1];
    IceTFloat b = background[2], a = background[3];
    IceTSizeType i;
    for (i = 0; i < n; i++) {
        IceTFloat fr, fg, fb, fa, keep;
        f -= frag;
        if (is_float) {
            fr = icetLoadF32(f);
            fg = icetLoadF32(f + 4);
            fb = icetLoadF32(f + 8);
            fa = icetLoadF32(f + 12);
        } else {
            const IceTUByte *u = (const IceTUByte *)f;
            fr = (IceTFloat)u[0]/255.0f;
            fg = (IceTFloat)u[1]/255.0f;
            fb = (IceTFloat)u[2]/255.0f;
            fa = (IceTFloat)u[3]/255.0f;
        }
        keep = 1.0f - fa;
        r = fr + keep*r;
        g = fg + keep*g;
        b = fb + keep*b;
        a = fa + keep*a;
    }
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
                       ICETD_BG_(background), 0)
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
                       ICETD_BG_(background), 1)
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
                               const IceTByte *runs,
                               const IceTByte *runs_end,
                               IceTSizeType num_pixels,
                               IceTByte *color_out,
                               IceTByte *depth_out)
{
    IceTLayeredBackground bg;
    icetLayeredReadBackground(color_format, &bg);
    if (icetColorFormatBytes(color_format) == 4) {
        return icetDecodeLayeredUByte(runs, runs_end, num_pixels, color_out,
                                      depth_out, (const IceTByte *)&bg);
    }
    return icetDecodeLayeredFloat(runs, runs_end, num_pixels, color_out,
                                  depth_out, (const IceTByte *)&bg);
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

ICET_ALWAYS_INLINE IceTByte *icetBlendRuns(const IceTByte *pos,
                                           const IceTByte *end,
                                           IceTSizeType num_pixels,
                                           IceTByte *out,
                                           const IceTLayeredBackground *bg,
                                           const int is_float,
                                           const int with_depth,
                                           const int fill)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + 4;
    IceTSizeType done = 0;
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
        if (inactive > (IceTUInt)(num_pixels - done)
            || active > (IceTUInt)(num_pixels - done) - inactive
            || (active > 0
                && (IceTInt64)active*ICET_LAYER_COUNT_BYTES
                     + (IceTInt64)(IceTUInt)frags_left*frag
                   > (IceTInt64)(end - pos - ICET_LAYERED_RUN_HEADER_BYTES))) {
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
        i = 0;
        if (active > 0 && frags_left % (IceTSizeType)active == 0) {
            /* Every record may have the same count (1-layer images and
             * their merges): step by the size that gives, so the next
             * record's place does not wait for this one's count, and
             * leave at the first record that differs. */
            const IceTSizeType each = frags_left/(IceTSizeType)active;
            const IceTSizeType stride = ICET_LAYER_COUNT_BYTES + each*frag;
            for (; i < active; i++) {
                if (icetLoadLayerCount(pos) != each) break;
                icetBlendFragments(out, pos, each, bg->color, is_float);
                out += color_bytes;
                if (with_depth) {
                    memcpy(out, pos + ICET_LAYER_COUNT_BYTES + color_bytes,
                           4);
                    out += 4;
                }
                pos += stride;
            }
            frags_left -= (IceTSizeType)i*each;
        }
        for (; i < active; i++) {
            /* Clamped to the run's total: a corrupt count cannot lead
             * past the section checked above. */
            IceTSizeType n = icetLoadLayerCount(pos);
            if (n > frags_left) n = frags_left;
            frags_left -= n;
            icetBlendFragments(out, pos, n, bg->color, is_float);
            out += color_bytes;
            if (with_depth) {
                if (n > 0) {
                    memcpy(out, pos + ICET_LAYER_COUNT_BYTES + color_bytes,
                           4);
                } else {
                    memcpy(out, &icet_far_depth, 4);
                }
                out += 4;
            }
            pos += ICET_LAYER_COUNT_BYTES + n*frag;
        }
        done += (IceTSizeType)(inactive + active);
    }
    return out;
}

/* One instantiation per format and output kind: chosen once per image. */
static IceTByte *icetBlendRunsAny(const IceTByte *runs,
                                  const IceTByte *end,
                                  IceTSizeType num_pixels,
                                  IceTByte *out,
                                  const IceTLayeredBackground *bg,
                                  int is_float, int with_depth, int fill)
{
    switch ((is_float ? 4 : 0) | (with_depth ? 2 : 0) | (fill ? 1 : 0)) {
      case 0: return icetBlendRuns(runs, end, num_pixels, out, bg, 0, 0, 0);
      case 1: return icetBlendRuns(runs, end, num_pixels, out, bg, 0, 0, 1);
      case 2: return icetBlendRuns(runs, end, num_pixels, out, bg, 0, 1, 0);
      case 3: return icetBlendRuns(runs, end, num_pixels, out, bg, 0, 1, 1);
      case 4: return icetBlendRuns(runs, end, num_pixels, out, bg, 1, 0, 0);
      case 5: return icetBlendRuns(runs, end, num_pixels, out, bg, 1, 0, 1);
      case 6: return icetBlendRuns(runs, end, num_pixels, out, bg, 1, 1, 0);
      default: return icetBlendRuns(runs, end, num_pixels, out, bg, 1, 1, 1);
    }
}

IceTSparseImage icetSparseLayeredBlend(const IceTSparseImage layered,
                                       IceTEnum buffer_pname)
{
    static const char who[] = "icetSparseLayeredBlend";
    const IceTInt *header;
    IceTEnum color_format, depth_format;
    IceTSizeType width, height, num_pixels, color_bytes, record;
    IceTInt64 bytes;
    IceTLayeredBackground bg;
    IceTByte classic_bg[16];
    IceTSparseImage out;
    IceTInt *out_header;
    IceTByte *end;
    int fill;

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
    /* The result keeps depth only where the output image will. */
    depth_format = icetIsEnabled(ICET_COMPOSITE_ONE_BUFFER)
                 ? ICET_IMAGE_DEPTH_NONE : ICET_IMAGE_DEPTH_FLOAT;
    color_bytes = icetColorFormatBytes(color_format);
    record = color_bytes + icetDepthFormatBytes(depth_format);
    /* All pixels active (fill), or the input's runs one for one: a run
     * header and every record shrink, so the input's size bounds it. */
    bytes = icetSparseImageBound64(num_pixels, record);
    if (bytes < header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX]) {
        bytes = header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
    }
    if (bytes > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%s: image too large.", who);
        return icetSparseImageNull();
    }
    out = icetSparseImageAssignBuffer(
        icetGetStateBuffer(buffer_pname, (IceTSizeType)bytes), width, height);
    out_header = icetSparseImageHeader(out);
    if (out_header == NULL) return out;
    /* The buffer was sized for these formats and pixels. */
    out_header[ICET_IMAGE_COLOR_FORMAT_INDEX] = (IceTInt)color_format;
    out_header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = (IceTInt)depth_format;
    out_header[ICET_IMAGE_MAX_NUM_PIXELS_INDEX] = num_pixels;

    icetLayeredReadBackground(color_format, &bg);
    icetReadBackground(color_format, ICET_FALSE, classic_bg);
    fill = memcmp(bg.native, classic_bg, (size_t)color_bytes) != 0;

    icetTimingBlendBegin();
    end = icetBlendRunsAny(icetSparseImageRunsConst(layered),
                           (const IceTByte *)header
                               + header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                           num_pixels, icetSparseImageRuns(out), &bg,
                           color_bytes == 16,
                           depth_format == ICET_IMAGE_DEPTH_FLOAT, fill);
    icetTimingBlendEnd();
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
