/* decompress_layered.c - the final blend of layered compositing: each
 * pixel's merged fragments, back to front, over the background.
 *
 * This is the only place layered colours are combined, and it is built
 * with -ffp-contract=off (CMakeLists.txt): one code path, no fused
 * multiply-add on some machines and not on others, so every strategy and
 * rank count gives the same bits.  Arithmetic is float; UBYTE fragments
 * are widened (v/255) and the result rounded to nearest once, so the
 * error stays within one step of the exact value however many fragments
 * a pixel has.
 */

#include "layered_private.h"

#include <IceTDevState.h>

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

static inline void icetBlendFragments(IceTByte *co, const IceTByte *rec,
                                      const IceTByte *background,
                                      int is_float)
{
    const IceTSizeType color_bytes = is_float ? 16 : 4;
    const IceTSizeType frag = color_bytes + 4;
    const IceTSizeType n = icetLoadLayerCount(rec);
    const IceTByte *f = rec + ICET_LAYER_COUNT_BYTES;
    IceTFloat acc[4];
    IceTSizeType i;
    int c;
    memcpy(acc, ((const IceTLayeredBackground *)(const void *)background)
                    ->color, sizeof(acc));
    if (n > 0) f += (n - 1)*frag;
    for (i = 0; i < n; i++, f -= (i < n ? frag : 0)) {
        IceTFloat rgba[4], keep;
        if (is_float) {
            memcpy(rgba, f, 16);
        } else {
            for (c = 0; c < 4; c++) {
                rgba[c] = (IceTFloat)((const IceTUByte *)f)[c]/255.0f;
            }
        }
        keep = 1.0f - rgba[3];
        for (c = 0; c < 4; c++) acc[c] = rgba[c] + keep*acc[c];
    }
    if (is_float) {
        memcpy(co, acc, 16);
    } else {
        for (c = 0; c < 4; c++) {
            ((IceTUByte *)co)[c] = icetLayeredToUByte(acc[c]);
        }
    }
}

#define ICETD_LAYERED_SECTION_(header, active, frag)                         \
    ((active) == 0 ? (IceTInt64)0                                            \
     : (IceTInt64)(active)*ICET_LAYER_COUNT_BYTES                            \
       + (IceTInt64)icetLoadU32((header) + 8)*(frag))

#define ICETD_FUNCTION        icetDecodeLayeredUByte
#define ICETD_COLOR_BYTES     4
#define ICETD_DEPTH_BYTES     0
#define ICETD_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETD_SECTION_BYTES(header, active) \
    ICETD_LAYERED_SECTION_(header, active, 8)
#define ICETD_RECORD_BYTES(rec) \
    (ICET_LAYER_COUNT_BYTES + icetLoadLayerCount(rec)*8)
#define ICETD_PUT_COLOR(co, rec) icetBlendFragments((co), (rec), background, 0)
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
#define ICETD_PUT_COLOR(co, rec) icetBlendFragments((co), (rec), background, 1)
#define ICETD_PUT_DEPTH(dp, rec) \
    memcpy((dp), (rec) + ICET_LAYER_COUNT_BYTES + 16, 4)
#include "decompress_body.h"

#undef ICETD_LAYERED_SECTION_

IceTSizeType icetDecodeLayered(IceTEnum color_format,
                               const IceTByte *runs,
                               const IceTByte *runs_end,
                               IceTSizeType num_pixels,
                               IceTByte *color_out,
                               IceTByte *depth_out)
{
    IceTLayeredBackground bg;
    int c;
    memset(&bg, 0, sizeof(bg));
    /* The colour the caller asked for (before the first frame: none). */
    if (icetStateGetType(ICET_TRUE_BACKGROUND_COLOR) == ICET_FLOAT
        && icetStateGetNumEntries(ICET_TRUE_BACKGROUND_COLOR) >= 4) {
        memcpy(bg.color, icetUnsafeStateGetFloat(ICET_TRUE_BACKGROUND_COLOR),
               sizeof(bg.color));
    }
    if (icetColorFormatBytes(color_format) == 4) {
        for (c = 0; c < 4; c++) bg.native[c] = icetLayeredToUByte(bg.color[c]);
        return icetDecodeLayeredUByte(runs, runs_end, num_pixels, color_out,
                                      depth_out, (const IceTByte *)&bg);
    }
    memcpy(bg.native, bg.color, sizeof(bg.color));
    return icetDecodeLayeredFloat(runs, runs_end, num_pixels, color_out,
                                  depth_out, (const IceTByte *)&bg);
}
