/* composite.c - merging two images pixel by pixel: full into full, sparse
 * into full (at an offset) and sparse with sparse into sparse.
 *
 * Z_BUFFER: the strictly nearer depth wins, so ties keep the destination
 * (full targets) or the FRONT argument (sparse with sparse, which has no
 * destination; the order-independent result is the same either way).
 * BLEND: premultiplied "front over back" with the macros of IceTDevImage.h
 * (bytes round to nearest and clamp).  The formats of both sides must
 * match (ICET_INVALID_VALUE); Z_BUFFER needs depth (ICET_INVALID_OPERATION).
 */

#include "sparse_records.h"
#include "layered_private.h"
#include "frame_state.h"

#include <IceTDevImage.h>
#include <IceTDevTiming.h>

/* Cursors and writer for the sparse-with-sparse body. */
#define ICETS_NAME(x) x##Classic
#include "sparse_walk_body.h"

/* ---- Merges of one record into a full-image pixel ----------------------- */

#define ICET_Z_INTO(rec, co, dp, color_bytes)                                \
    do {                                                                     \
        const IceTFloat icet_z_ = icetLoadF32((rec) + (color_bytes));        \
        if (icet_z_ < icetLoadF32(dp)) {                                     \
            memcpy((co), (rec), (color_bytes));                              \
            icetStoreF32((dp), icet_z_);                                     \
        }                                                                    \
    } while (0)
/* Float colours go through locals: records need not be float aligned. */
#define ICET_FLOAT_INTO(rec, co, src_on_top)                                 \
    do {                                                                     \
        IceTFloat icet_s_[4], icet_d_[4];                                    \
        memcpy(icet_s_, (rec), 16);                                          \
        memcpy(icet_d_, (co), 16);                                           \
        if (src_on_top) { ICET_OVER_FLOAT(icet_s_, icet_d_); }               \
        else            { ICET_UNDER_FLOAT(icet_s_, icet_d_); }              \
        memcpy((co), icet_d_, 16);                                           \
    } while (0)

#define ICETP_FUNCTION       icetCompositeIntoZUByte
#define ICETP_COLOR_BYTES    4
#define ICETP_DEPTH_BYTES    4
#define ICETP_MERGE(rec, co, dp) ICET_Z_INTO(rec, co, dp, 4)
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoZFloat
#define ICETP_COLOR_BYTES    16
#define ICETP_DEPTH_BYTES    4
#define ICETP_MERGE(rec, co, dp) ICET_Z_INTO(rec, co, dp, 16)
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoZRGBFloat
#define ICETP_COLOR_BYTES    12
#define ICETP_DEPTH_BYTES    4
#define ICETP_MERGE(rec, co, dp) ICET_Z_INTO(rec, co, dp, 12)
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoZDepthOnly
#define ICETP_COLOR_BYTES    0
#define ICETP_DEPTH_BYTES    4
#define ICETP_MERGE(rec, co, dp) ICET_Z_INTO(rec, co, dp, 0)
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoOverUByte
#define ICETP_COLOR_BYTES    4
#define ICETP_DEPTH_BYTES    0
#define ICETP_MERGE(rec, co, dp) \
    ICET_OVER_UBYTE((const IceTUByte *)(rec), (IceTUByte *)(co))
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoUnderUByte
#define ICETP_COLOR_BYTES    4
#define ICETP_DEPTH_BYTES    0
#define ICETP_MERGE(rec, co, dp) \
    ICET_UNDER_UBYTE((const IceTUByte *)(rec), (IceTUByte *)(co))
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoOverFloat
#define ICETP_COLOR_BYTES    16
#define ICETP_DEPTH_BYTES    0
#define ICETP_MERGE(rec, co, dp) ICET_FLOAT_INTO(rec, co, 1)
#include "composite_body.h"

#define ICETP_FUNCTION       icetCompositeIntoUnderFloat
#define ICETP_COLOR_BYTES    16
#define ICETP_DEPTH_BYTES    0
#define ICETP_MERGE(rec, co, dp) ICET_FLOAT_INTO(rec, co, 0)
#include "composite_body.h"

/* ---- Merges of two records into a sparse output ------------------------- */

/* Front wins unless back is strictly nearer. */
#define ICET_Z_PAIR(f, b, w, color_bytes)                                    \
    do {                                                                     \
        const IceTSizeType icet_rec_ = (color_bytes) + 4;                    \
        const IceTByte *icet_win_ =                                          \
            icetLoadF32((b)->pos + (color_bytes))                            \
                < icetLoadF32((f)->pos + (color_bytes))                      \
            ? (b)->pos : (f)->pos;                                           \
        memcpy((w)->out, icet_win_, (size_t)icet_rec_);                      \
        (w)->out += icet_rec_;                                               \
        (f)->pos += icet_rec_;                                               \
        (b)->pos += icet_rec_;                                               \
    } while (0)
#define ICET_UBYTE_PAIR(f, b, w)                                             \
    do {                                                                     \
        ICET_BLEND_UBYTE((const IceTUByte *)(f)->pos,                        \
                         (const IceTUByte *)(b)->pos, (IceTUByte *)(w)->out);\
        (w)->out += 4;                                                       \
        (f)->pos += 4;                                                       \
        (b)->pos += 4;                                                       \
    } while (0)
#define ICET_FLOAT_PAIR(f, b, w)                                             \
    do {                                                                     \
        IceTFloat icet_f_[4], icet_b_[4];                                    \
        memcpy(icet_f_, (f)->pos, 16);                                       \
        memcpy(icet_b_, (b)->pos, 16);                                       \
        ICET_BLEND_FLOAT(icet_f_, icet_b_, icet_f_);                         \
        memcpy((w)->out, icet_f_, 16);                                       \
        (w)->out += 16;                                                      \
        (f)->pos += 16;                                                      \
        (b)->pos += 16;                                                      \
    } while (0)

/* A stretch of k pairs with the cursors in locals (the stores write
 * bytes, which the compiler must assume could alias the structs): one
 * loop of loads, arithmetic and stores.  pair is one of the macros above
 * and works on anything with pos / out members. */
typedef struct { const IceTByte *pos; } IceTClassicIn;
typedef struct { IceTByte *out; } IceTClassicOut;
#define ICET_CLASSIC_STRETCH(f, b, w, k, pair)                               \
    do {                                                                     \
        IceTClassicIn icet_f_in_, icet_b_in_;                                \
        IceTClassicOut icet_w_out_;                                          \
        IceTSizeType icet_i_;                                                \
        icet_f_in_.pos = (f)->pos;                                           \
        icet_b_in_.pos = (b)->pos;                                           \
        icet_w_out_.out = (w)->out;                                          \
        for (icet_i_ = 0; icet_i_ < (k); icet_i_++) {                        \
            pair(&icet_f_in_, &icet_b_in_, &icet_w_out_);                    \
        }                                                                    \
        (f)->pos = icet_f_in_.pos;                                           \
        (b)->pos = icet_b_in_.pos;                                           \
        (w)->out = icet_w_out_.out;                                          \
    } while (0)
#define ICET_Z_PAIR_4(f, b, w)  ICET_Z_PAIR(f, b, w, 4)
#define ICET_Z_PAIR_16(f, b, w) ICET_Z_PAIR(f, b, w, 16)
#define ICET_Z_PAIR_12(f, b, w) ICET_Z_PAIR(f, b, w, 12)
#define ICET_Z_PAIR_0(f, b, w)  ICET_Z_PAIR(f, b, w, 0)

#define ICETCC_FUNCTION      icetCompositeSparseZUByte
#define ICETCC_SPLIT_NAME(x) x##Classic
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    ICET_CLASSIC_STRETCH(f, b, w, k, ICET_Z_PAIR_4)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseZFloat
#define ICETCC_SPLIT_NAME(x) x##Classic
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    ICET_CLASSIC_STRETCH(f, b, w, k, ICET_Z_PAIR_16)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseZRGBFloat
#define ICETCC_SPLIT_NAME(x) x##Classic
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    ICET_CLASSIC_STRETCH(f, b, w, k, ICET_Z_PAIR_12)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseZDepthOnly
#define ICETCC_SPLIT_NAME(x) x##Classic
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    ICET_CLASSIC_STRETCH(f, b, w, k, ICET_Z_PAIR_0)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseBlendUByte
#define ICETCC_SPLIT_NAME(x) x##Classic
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    ICET_CLASSIC_STRETCH(f, b, w, k, ICET_UBYTE_PAIR)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseBlendFloat
#define ICETCC_SPLIT_NAME(x) x##Classic
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    ICET_CLASSIC_STRETCH(f, b, w, k, ICET_FLOAT_PAIR)
#include "cc_composite_body.h"

/* ---- Layered: fragment lists merged by depth ----------------------------
 *
 * No blending here: a pixel's fragments from different ranks interleave in
 * depth, so they are kept until the last stage (blend_layered.c).
 * The order is icetFragmentBefore's, so the merged bytes do not depend on
 * which image is the front argument.  A pixel whose merged count would not
 * fit IceTLayerCount keeps its front-most fragments and is noted. */

#define ICETS_NAME(x) x##Layered
/* The composite takes whole stretches only: k = the rest of a run, or it
 * walks (a stretch shorter than the run's rest). */
#include "sparse_walk_layered.h"
#include "sparse_walk_body.h"

/* The overflow facts live in the frame state (frame_state.h). */
void icetLayeredResetOverflow(void)
{
    IceTFrameState *frame = icetFrameState();
    if (frame != NULL) {
        frame->overflowed = ICET_FALSE;
        frame->overlapped = ICET_FALSE;
    }
}

IceTBoolean icetLayeredOverflowed(void)
{
    const IceTFrameState *frame = icetFrameState();
    return frame != NULL && frame->overflowed;
}

IceTBoolean icetLayeredOverlapped(void)
{
    const IceTFrameState *frame = icetFrameState();
    return frame != NULL && frame->overlapped;
}

void icetLayeredNoteOverlap(void)
{
    IceTFrameState *frame = icetFrameState();
    if (frame != NULL) frame->overlapped = ICET_TRUE;
}

void icetLayeredSetOverflowCheck(IceTBoolean check)
{
    IceTFrameState *frame = icetFrameState();
    if (frame != NULL) frame->overflow_check = check ? ICET_TRUE : ICET_FALSE;
}

/* Whether merges must expect lists longer than IceTLayerCount holds (no
 * context: they must). */
static IceTBoolean icetLayeredCheckOverflow(void)
{
    const IceTFrameState *frame = icetFrameState();
    return frame == NULL || frame->overflow_check;
}

/* Puts fragment src after the last one written of the pixel whose list
 * starts at first (out is the end of what is written).  With intervals
 * (depth_bytes 8) a fragment that meets the last one is blended into it
 * instead (early blending), and one that starts before the last one ends
 * is noted in *overlap: fragments of a decomposition never overlap. */
ICET_ALWAYS_INLINE IceTByte *icetEmitFragment(IceTByte *out,
                                              const IceTByte *first,
                                              const IceTByte *src,
                                              const IceTSizeType color_bytes,
                                              const IceTSizeType depth_bytes,
                                              unsigned *overlap)
{
    const IceTSizeType frag = color_bytes + depth_bytes;
    if (depth_bytes == 8 && out != first) {
        IceTByte *last = out - frag;
        const IceTFloat back = icetLoadF32(last + color_bytes + 4);
        const IceTFloat front = icetLoadF32(src + color_bytes);
        if (front == back) {
            icetFragmentAbsorb(last, src, color_bytes);
            return out;
        }
        *overlap |= (unsigned)(front < back);
    }
    memcpy(out, src, (size_t)frag);
    return out + frag;
}

/* The merged list of two single fragments x and y, from first on: the
 * nearer, then the other (with intervals blended into it if they meet).
 * Returns the fragments written, 1 or 2; two never overflow
 * (IceTLayerCount holds at least 127). */
ICET_ALWAYS_INLINE IceTSizeType icetMergeTwoFragments(
                                            IceTByte *first,
                                            const IceTByte *x,
                                            const IceTByte *y,
                                            const IceTSizeType color_bytes,
                                            const IceTSizeType depth_bytes,
                                            unsigned *overlap)
{
    const IceTSizeType frag = color_bytes + depth_bytes;
    const int y_first = icetFragmentBefore(y, x, color_bytes, depth_bytes);
    memcpy(first, y_first ? y : x, (size_t)frag);
    if (depth_bytes == 8) {
        return icetEmitFragment(first + frag, first, y_first ? x : y,
                                color_bytes, depth_bytes, overlap)
               == first + frag ? 1 : 2;
    }
    memcpy(first + frag, y_first ? x : y, (size_t)frag);
    return 2;
}

/* Merges the next k records of f and b (both active) into w.  color_bytes
 * and depth_bytes (4, or 8 for intervals) are constants at every call, so
 * each instantiation has its own loop.  With intervals, fragments that
 * meet are blended as they are merged (icetEmitFragment), so a merged
 * list may be shorter than its inputs together.  A merged list longer
 * than IceTLayerCount holds keeps its front-most fragments and the cut is
 * noted.  The test stays even where the allgathered layer counts rule it
 * out (a predictable branch): a peer may send more fragments than it
 * declared, and a count that wrapped would no longer describe its record
 * (the decoder would read past it); the caller reports such a cut as the
 * lie it is.
 * Cursors live in locals: the copies write bytes, which the compiler must
 * assume could alias the structs. */
ICET_ALWAYS_INLINE void icetMergeFragmentStretch(IceTSparseCursor *f,
                                                IceTSparseCursor *b,
                                                IceTSparseWriter *w,
                                                IceTSizeType k,
                                                const IceTSizeType color_bytes,
                                                const IceTSizeType depth_bytes)
{
    const IceTSizeType frag = color_bytes + depth_bytes;
    const int early = depth_bytes == 8;
    const IceTByte *pf = f->pos, *pb = b->pos;
    IceTSizeType left_f = f->frags_left, left_b = b->frags_left;
    IceTSizeType frags = 0, i;
    IceTByte *out = w->out;
    IceTBoolean overflow = ICET_FALSE;
    unsigned overlap = 0;

    if (left_f == f->active_left && left_b == b->active_left) {
        /* The rest of both runs has one fragment a pixel (1-layer
         * images): records of one size, two of them make each output
         * record, and no count needs reading (whatever a corrupt one
         * says, this stays inside the sections the cursors checked). */
        const IceTSizeType rec = ICET_LAYER_COUNT_BYTES + frag;
        for (i = 0; i < k; i++) {
            IceTByte *first = out + ICET_LAYER_COUNT_BYTES;
            const IceTSizeType n = icetMergeTwoFragments(
                first, pf + ICET_LAYER_COUNT_BYTES,
                pb + ICET_LAYER_COUNT_BYTES, color_bytes, depth_bytes,
                &overlap);
            icetStoreLayerCount(out, n);
            out = first + n*frag;
            frags += n;
            pf += rec;
            pb += rec;
        }
        f->pos = pf;
        b->pos = pb;
        f->frags_left = left_f - k;
        b->frags_left = left_b - k;
        w->out = out;
        w->frags += frags;
        if (overlap) icetLayeredNoteOverlap();
        return;
    }

    for (i = 0; i < k; i++) {
        IceTSizeType nf = icetLoadLayerCount(pf);
        IceTSizeType nb = icetLoadLayerCount(pb);
        IceTSizeType total;
        const IceTByte *ef, *eb;
        IceTByte *count_at = out, *first;
        /* Counts beyond the runs' totals are corrupt: clamp, never
         * overrun. */
        if (nf > left_f) nf = left_f;
        if (nb > left_b) nb = left_b;
        left_f -= nf;
        left_b -= nb;
        pf += ICET_LAYER_COUNT_BYTES;
        pb += ICET_LAYER_COUNT_BYTES;
        out += ICET_LAYER_COUNT_BYTES;
        first = out;
        if (nf == 1 && nb == 1) {
            /* The common case. */
            const IceTSizeType n = icetMergeTwoFragments(
                first, pf, pb, color_bytes, depth_bytes, &overlap);
            out = first + n*frag;
            pf += frag;
            pb += frag;
            icetStoreLayerCount(count_at, n);
            frags += n;
            continue;
        }
        ef = pf + nf*frag;
        eb = pb + nb*frag;
        total = nf + nb;
        if ((IceTInt64)total > ICET_LAYER_COUNT_MAX) {
            /* Keeps the front-most fragments that fit (early blends still
             * join the last one kept). */
            const IceTByte *full = first + ICET_LAYER_COUNT_MAX*frag;
            while (pf < ef || pb < eb) {
                const IceTByte *src;
                if (pb < eb && (pf >= ef
                                || icetFragmentBefore(pb, pf, color_bytes,
                                                      depth_bytes))) {
                    src = pb;
                    pb += frag;
                } else {
                    src = pf;
                    pf += frag;
                }
                if (out == full
                    && !(early && icetFragmentsMeet(out - frag, src,
                                                    color_bytes))) {
                    overflow = ICET_TRUE;
                    break;
                }
                out = icetEmitFragment(out, first, src, color_bytes,
                                       depth_bytes, &overlap);
            }
        } else {
            while (pf < ef && pb < eb) {
                if (icetFragmentBefore(pb, pf, color_bytes, depth_bytes)) {
                    out = icetEmitFragment(out, first, pb, color_bytes,
                                           depth_bytes, &overlap);
                    pb += frag;
                } else {
                    out = icetEmitFragment(out, first, pf, color_bytes,
                                           depth_bytes, &overlap);
                    pf += frag;
                }
            }
            /* The rest of one list, in one piece (after its first
             * fragment, which may meet the last one written). */
            if (early && pf < ef) {
                out = icetEmitFragment(out, first, pf, color_bytes,
                                       depth_bytes, &overlap);
                pf += frag;
            }
            if (early && pb < eb) {
                out = icetEmitFragment(out, first, pb, color_bytes,
                                       depth_bytes, &overlap);
                pb += frag;
            }
            if (pf < ef) {
                memcpy(out, pf, (size_t)(ef - pf));
                out += ef - pf;
            }
            if (pb < eb) {
                memcpy(out, pb, (size_t)(eb - pb));
                out += eb - pb;
            }
        }
        total = (IceTSizeType)((out - first)/frag);
        icetStoreLayerCount(count_at, total);
        frags += total;
        pf = ef;
        pb = eb;
    }
    f->pos = pf;
    b->pos = pb;
    f->frags_left = left_f;
    b->frags_left = left_b;
    w->out = out;
    w->frags += frags;
    if (overflow) {
        IceTFrameState *frame = icetFrameState();
        if (frame != NULL) frame->overflowed = ICET_TRUE;
    }
    if (overlap) icetLayeredNoteOverlap();
}

#define ICETCC_FUNCTION      icetCompositeSparseLayeredUByte
#define ICETCC_SPLIT_NAME(x) x##Layered
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeFragmentStretch((f), (b), (w), (k), 4, 4)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseLayeredFloat
#define ICETCC_SPLIT_NAME(x) x##Layered
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeFragmentStretch((f), (b), (w), (k), 16, 4)
#include "cc_composite_body.h"

/* Intervals: the same merge with early blending. */
#define ICETCC_FUNCTION      icetCompositeSparseIntervalUByte
#define ICETCC_SPLIT_NAME(x) x##Layered
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeFragmentStretch((f), (b), (w), (k), 4, 8)
#include "cc_composite_body.h"

#define ICETCC_FUNCTION      icetCompositeSparseIntervalFloat
#define ICETCC_SPLIT_NAME(x) x##Layered
#define ICETCC_MERGE_STRETCH(f, b, w, k) \
    icetMergeFragmentStretch((f), (b), (w), (k), 16, 8)
#include "cc_composite_body.h"

#undef ICET_Z_INTO
#undef ICET_Z_PAIR
#undef ICET_UBYTE_PAIR
#undef ICET_FLOAT_PAIR

/* ---- Checks ------------------------------------------------------------- */

/* The sparse format a composite in this mode needs for a colour format:
 * ICET_TRUE when blending can handle it. */
static IceTBoolean icetBlendableColor(IceTEnum color_format)
{
    return color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
        || color_format == ICET_IMAGE_COLOR_RGBA_FLOAT;
}

/* Checks a sparse image against the mode and a colour format it must
 * have; raises and returns ICET_FALSE when they do not fit. */
static IceTBoolean icetSparseFitsMode(const IceTSparseImage sparse,
                                      IceTEnum mode,
                                      IceTEnum color_format,
                                      const char *who)
{
    const IceTInt *header = icetSparseImageHeaderConst(sparse);
    const IceTEnum sc = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    const IceTEnum sd = (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        if (sd != ICET_IMAGE_DEPTH_FLOAT) {
            icetRaiseError(ICET_INVALID_OPERATION,
                           "%s: Z_BUFFER compositing needs depth.", who);
            return ICET_FALSE;
        }
    } else if (mode == ICET_COMPOSITE_MODE_BLEND) {
        if (sd != ICET_IMAGE_DEPTH_NONE || !icetBlendableColor(sc)) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "%s: cannot blend sparse images of formats"
                           " 0x%X/0x%X.", who, (unsigned)sc, (unsigned)sd);
            return ICET_FALSE;
        }
    } else {
        icetRaiseError(ICET_INVALID_ENUM, "%s: bad composite mode 0x%X.",
                       who, (unsigned)mode);
        return ICET_FALSE;
    }
    if (sc != color_format) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: colour formats 0x%X and 0x%X differ.", who,
                       (unsigned)sc, (unsigned)color_format);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

/* ---- Full into full ----------------------------------------------------- */

/* One loop per format and mode: callers pass constants. */
static inline void icetCompositeFull(IceTByte *dc, IceTByte *dd,
                                     const IceTByte *sc, const IceTByte *sd,
                                     IceTSizeType n, IceTSizeType color_bytes,
                                     IceTBoolean z_mode, IceTBoolean is_float,
                                     IceTBoolean src_on_top)
{
    IceTSizeType i;
    if (z_mode) {
        for (i = 0; i < n; i++) {
            const IceTFloat z = icetLoadF32(sd + 4*i);
            if (z < icetLoadF32(dd + 4*i)) {
                memcpy(dc + i*color_bytes, sc + i*color_bytes,
                       (size_t)color_bytes);
                icetStoreF32(dd + 4*i, z);
            }
        }
    } else if (!is_float) {
        for (i = 0; i < n; i++) {
            const IceTUByte *s = (const IceTUByte *)sc + 4*i;
            IceTUByte *d = (IceTUByte *)dc + 4*i;
            if (src_on_top) { ICET_OVER_UBYTE(s, d); }
            else            { ICET_UNDER_UBYTE(s, d); }
        }
    } else {
        for (i = 0; i < n; i++) {
            ICET_FLOAT_INTO(sc + 16*i, dc + 16*i, src_on_top);
        }
    }
}

void icetComposite(IceTImage destBuffer,
                   const IceTImage srcBuffer,
                   int srcOnTop)
{
    static const char who[] = "icetComposite";
    const IceTEnum mode = icetCurrentCompositeMode();
    IceTEnum dest_color, dest_depth;
    IceTSizeType n, color_bytes, depth_bytes;
    IceTByte *dc, *dd;
    const IceTByte *sc, *sd;

    if (icetImageIsNull(destBuffer) || icetImageIsNull(srcBuffer)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null image.", who);
        return;
    }
    dest_color = icetImageGetColorFormat(destBuffer);
    dest_depth = icetImageGetDepthFormat(destBuffer);
    n = icetImageGetNumPixels(destBuffer);
    if (dest_color != icetImageGetColorFormat(srcBuffer)
        || dest_depth != icetImageGetDepthFormat(srcBuffer)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: images of different formats.", who);
        return;
    }
    if (n != icetImageGetNumPixels(srcBuffer)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: images of %d and %d pixels.", who, (int)n,
                       (int)icetImageGetNumPixels(srcBuffer));
        return;
    }
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER
        && dest_depth != ICET_IMAGE_DEPTH_FLOAT) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: Z_BUFFER compositing needs a depth buffer.", who);
        return;
    }
    if (mode != ICET_COMPOSITE_MODE_Z_BUFFER
        && mode != ICET_COMPOSITE_MODE_BLEND) {
        icetRaiseError(ICET_INVALID_ENUM, "%s: bad composite mode 0x%X.",
                       who, (unsigned)mode);
        return;
    }

    dc = (IceTByte *)icetImageGetColorVoid(destBuffer, &color_bytes);
    dd = (IceTByte *)icetImageGetDepthVoid(destBuffer, &depth_bytes);
    sc = (const IceTByte *)icetImageGetColorConstVoid(srcBuffer, NULL);
    sd = (const IceTByte *)icetImageGetDepthConstVoid(srcBuffer, NULL);
    if (dc == NULL || dd == NULL) return;     /* read-only: already raised */
    if ((color_bytes > 0 && sc == NULL) || (depth_bytes > 0 && sd == NULL)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: source without pixels.",
                       who);
        return;
    }

    icetTimingBlendBegin();
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        switch (dest_color) {
          case ICET_IMAGE_COLOR_RGBA_UBYTE:
            icetCompositeFull(dc, dd, sc, sd, n, 4, 1, 0, 0); break;
          case ICET_IMAGE_COLOR_RGBA_FLOAT:
            icetCompositeFull(dc, dd, sc, sd, n, 16, 1, 0, 0); break;
          case ICET_IMAGE_COLOR_RGB_FLOAT:
            icetCompositeFull(dc, dd, sc, sd, n, 12, 1, 0, 0); break;
          default:
            icetCompositeFull(dc, dd, sc, sd, n, 0, 1, 0, 0); break;
        }
    } else if (dest_color == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        if (srcOnTop) icetCompositeFull(dc, dd, sc, sd, n, 4, 0, 0, 1);
        else          icetCompositeFull(dc, dd, sc, sd, n, 4, 0, 0, 0);
    } else if (dest_color == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        if (srcOnTop) icetCompositeFull(dc, dd, sc, sd, n, 16, 0, 1, 1);
        else          icetCompositeFull(dc, dd, sc, sd, n, 16, 0, 1, 0);
    } else {
        /* No alpha to blend with: the image on top is the answer. */
        icetRaiseWarning(ICET_INVALID_VALUE,
                         "%s: colour format 0x%X cannot be blended; keeping"
                         " the image on top.", who, (unsigned)dest_color);
        if (srcOnTop && color_bytes > 0) {
            memmove(dc, sc, (size_t)n*(size_t)color_bytes);
        }
    }
    icetTimingBlendEnd();
}

#undef ICET_FLOAT_INTO

/* ---- Sparse into full --------------------------------------------------- */

void
icetCompressedSubComposite(IceTImage destBuffer,
                           IceTSizeType offset,
                           const IceTSparseImage srcBuffer,
                           int srcOnTop)
{
    static const char who[] = "icetCompressedSubComposite";
    const IceTEnum mode = icetCurrentCompositeMode();
    const IceTInt *header;
    IceTEnum dest_color;
    IceTSizeType n, image_pixels, color_bytes, depth_bytes, done = 0;
    IceTByte *color, *depth;
    IceTByte dummy[4];
    const IceTByte *runs, *runs_end;

    if (!icetSparseImageUsable(srcBuffer, who)) return;
    if (icetImageIsNull(destBuffer)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null image.", who);
        return;
    }
    dest_color = icetImageGetColorFormat(destBuffer);
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER
        && icetImageGetDepthFormat(destBuffer) != ICET_IMAGE_DEPTH_FLOAT) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s: Z_BUFFER compositing needs a depth buffer.", who);
        return;
    }
    if (!icetSparseFitsMode(srcBuffer, mode, dest_color, who)) return;
    header = icetSparseImageHeaderConst(srcBuffer);
    n = header[ICET_IMAGE_WIDTH_INDEX]*header[ICET_IMAGE_HEIGHT_INDEX];
    image_pixels = icetImageGetNumPixels(destBuffer);
    if (offset < 0 || offset > image_pixels || n > image_pixels - offset) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: %d pixels at offset %d do not fit in %d.", who,
                       (int)n, (int)offset, (int)image_pixels);
        return;
    }

    color = dummy;
    depth = dummy;
    if (dest_color != ICET_IMAGE_COLOR_NONE) {
        color = (IceTByte *)icetImageGetColorVoid(destBuffer, &color_bytes);
        if (color == NULL) return;              /* read-only image */
        color += (size_t)offset*(size_t)color_bytes;
    }
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        depth = (IceTByte *)icetImageGetDepthVoid(destBuffer, &depth_bytes);
        if (depth == NULL) return;
        depth += (size_t)offset*(size_t)depth_bytes;
    }
    runs = icetSparseImageRunsConst(srcBuffer);
    runs_end = (const IceTByte *)header
             + header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];

    icetTimingBlendBegin();
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        switch (dest_color) {
          case ICET_IMAGE_COLOR_RGBA_UBYTE:
            done = icetCompositeIntoZUByte(runs, runs_end, n, color, depth);
            break;
          case ICET_IMAGE_COLOR_RGBA_FLOAT:
            done = icetCompositeIntoZFloat(runs, runs_end, n, color, depth);
            break;
          case ICET_IMAGE_COLOR_RGB_FLOAT:
            done = icetCompositeIntoZRGBFloat(runs, runs_end, n, color,
                                              depth);
            break;
          default:
            done = icetCompositeIntoZDepthOnly(runs, runs_end, n, color,
                                               depth);
            break;
        }
    } else if (dest_color == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        done = srcOnTop
             ? icetCompositeIntoOverUByte(runs, runs_end, n, color, depth)
             : icetCompositeIntoUnderUByte(runs, runs_end, n, color, depth);
    } else {
        done = srcOnTop
             ? icetCompositeIntoOverFloat(runs, runs_end, n, color, depth)
             : icetCompositeIntoUnderFloat(runs, runs_end, n, color, depth);
    }
    icetTimingBlendEnd();
    if (done < n) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: corrupt sparse image (runs end after %d of %d"
                       " pixels).", who, (int)done, (int)n);
    }
}

void
icetCompressedComposite(IceTImage destBuffer,
                        const IceTSparseImage srcBuffer,
                        int srcOnTop)
{
    if (!icetSparseImageIsNull(srcBuffer) && !icetImageIsNull(destBuffer)
        && icetSparseImageGetNumPixels(srcBuffer)
               != icetImageGetNumPixels(destBuffer)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "icetCompressedComposite: images of %d and %d"
                       " pixels.", (int)icetImageGetNumPixels(destBuffer),
                       (int)icetSparseImageGetNumPixels(srcBuffer));
        return;
    }
    /* Same pixel count: the sub-composite at pixel 0 is the whole. */
    icetCompressedSubComposite(destBuffer, 0,
                               srcBuffer, srcOnTop);
}

/* ---- Sparse with sparse ------------------------------------------------- */

static void
icetCompressedCompressedCompositeClassic(const IceTSparseImage front_buffer,
                                         const IceTSparseImage back_buffer,
                                         IceTSparseImage dest_buffer,
                                         const char *who);

/* Checks two layered inputs of a merge and sets cursors over them.
 * ICET_FALSE after raising. */
static IceTBoolean icetLayeredMergeInputs(const IceTSparseImage front_buffer,
                                          const IceTSparseImage back_buffer,
                                          const char *who,
                                          IceTBoolean check_front,
                                          IceTBoolean check_back,
                                          IceTSparseCursor *front,
                                          IceTSparseCursor *back,
                                          IceTEnum *color_format_out,
                                          IceTEnum *depth_format_out,
                                          IceTSizeType *width_out,
                                          IceTSizeType *height_out)
{
    const IceTInt *fh, *bh;
    IceTEnum color_format, depth_format;
    IceTSizeType width, height, n, frag;

    if (!icetSparseLayeredImageUsable(front_buffer, who)
        || !icetSparseLayeredImageUsable(back_buffer, who)) {
        return ICET_FALSE;
    }
    fh = icetSparseImageHeaderConst(front_buffer);
    bh = icetSparseImageHeaderConst(back_buffer);
    color_format = (IceTEnum)fh[ICET_IMAGE_COLOR_FORMAT_INDEX];
    width = fh[ICET_IMAGE_WIDTH_INDEX];
    height = fh[ICET_IMAGE_HEIGHT_INDEX];
    n = width*height;
    if (color_format != (IceTEnum)bh[ICET_IMAGE_COLOR_FORMAT_INDEX]
        || (color_format != ICET_IMAGE_COLOR_RGBA_UBYTE
            && color_format != ICET_IMAGE_COLOR_RGBA_FLOAT)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: layered colour formats 0x%X"
                       " and 0x%X cannot be merged.", who,
                       (unsigned)color_format,
                       (unsigned)bh[ICET_IMAGE_COLOR_FORMAT_INDEX]);
        return ICET_FALSE;
    }
    if (n != bh[ICET_IMAGE_WIDTH_INDEX]*bh[ICET_IMAGE_HEIGHT_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: images of %d and %d pixels.",
                       who, (int)n,
                       (int)(bh[ICET_IMAGE_WIDTH_INDEX]
                             *bh[ICET_IMAGE_HEIGHT_INDEX]));
        return ICET_FALSE;
    }
    depth_format = (IceTEnum)fh[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    if (depth_format != (IceTEnum)bh[ICET_IMAGE_DEPTH_FORMAT_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: layered depth formats 0x%X"
                       " and 0x%X cannot be merged.", who,
                       (unsigned)depth_format,
                       (unsigned)bh[ICET_IMAGE_DEPTH_FORMAT_INDEX]);
        return ICET_FALSE;
    }
    frag = icetLayeredFragmentBytes(color_format, depth_format);
    CursorInitLayered(front, icetSparseImageRunsConst(front_buffer),
                      (const IceTByte *)fh
                          + fh[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX], n, frag);
    CursorInitLayered(back, icetSparseImageRunsConst(back_buffer),
                      (const IceTByte *)bh
                          + bh[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX], n, frag);
    /* An input that came straight from another rank
     * (icetSparseImageUnpackageForMerge) has each run's counts checked as
     * the merge loads it: the check of a run just before it is merged
     * reads bytes that stay in cache for the merge, where a walk of the
     * whole image first would read it all twice.  What this rank wrote is
     * not checked again. */
    front->check_runs = check_front ? 1 : 0;
    back->check_runs = check_back ? 1 : 0;
    *color_format_out = color_format;
    *depth_format_out = depth_format;
    *width_out = width;
    *height_out = height;
    return ICET_TRUE;
}

/* Layered sparse with sparse; dest was checked to differ from both. */
static void icetCompositeLayered(const IceTSparseImage front_buffer,
                                 const IceTSparseImage back_buffer,
                                 IceTSparseImage dest_buffer,
                                 const char *who,
                                 IceTBoolean check_front,
                                 IceTBoolean check_back)
{
    IceTEnum color_format, depth_format;
    IceTSizeType width, height, n;
    IceTSparseCursor front, back;
    IceTByte *out, *end;
    IceTBoolean cut_before;

    if (!icetSparseLayeredImageUsable(dest_buffer, who)
        || !icetLayeredMergeInputs(front_buffer, back_buffer, who,
                                   check_front, check_back, &front,
                                   &back, &color_format, &depth_format,
                                   &width, &height)) {
        return;
    }
    n = width*height;
    if (!icetSparseLayeredPrepareOutput(dest_buffer, color_format,
                                        depth_format, width, height, who)) {
        icetSparseImageMakeEmpty(dest_buffer);
        return;
    }
    out = icetSparseImageRuns(dest_buffer);
    icetTimingLayerMergeBegin();
    cut_before = icetLayeredOverflowed();
    if (depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL) {
        end = color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
            ? icetCompositeSparseIntervalUByte(&front, &back, n, out)
            : icetCompositeSparseIntervalFloat(&front, &back, n, out);
    } else {
        end = color_format == ICET_IMAGE_COLOR_RGBA_UBYTE
            ? icetCompositeSparseLayeredUByte(&front, &back, n, out)
            : icetCompositeSparseLayeredFloat(&front, &back, n, out);
    }
    if (end != NULL && (!AtEndLayered(&front) || !AtEndLayered(&back))) {
        end = NULL;     /* runs past the last pixel */
    }
    icetTimingLayerMergeEnd();
    if (!icetLayeredCheckOverflow() && icetLayeredOverflowed()
        && !cut_before) {
        /* The frame's layer counts ruled this out: a peer sent more
         * fragments than it declared.  The cut list is valid. */
        icetRaiseError(ICET_INVALID_VALUE, "%s: a pixel has more fragments"
                       " than the layer counts declared for this frame"
                       " allow; it keeps its front-most %d.", who,
                       (int)ICET_LAYER_COUNT_MAX);
    }
    if (end == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: corrupt sparse image runs.",
                       who);
        icetSparseImageMakeEmpty(dest_buffer);
        return;
    }
    icetSparseImageSetUsedBytes(dest_buffer, end);
}

IceTSparseImage icetSparseLayeredMergeBlendAlloc(const IceTSparseImage front,
                                                 const IceTSparseImage back,
                                                 IceTEnum buffer_pname,
                                                 IceTBoolean check_front,
                                                 IceTBoolean check_back)
{
    static const char who[] = "icetSparseLayeredMergeBlendAlloc";
    IceTEnum color_format, depth_format;
    IceTSizeType width, height;
    IceTSparseCursor c[2];
    /* A pixel that could overflow keeps its front-most fragments: that
     * cut needs the merged list. */
    if (icetLayeredCheckOverflow()) return icetSparseImageNull();
    if (!icetLayeredMergeInputs(front, back, who, check_front, check_back,
                                &c[0], &c[1], &color_format, &depth_format,
                                &width, &height)) {
        return icetSparseImageNull();
    }
    return icetSparseLayeredMergeBlend(c, 2, color_format, depth_format,
                                       width, height, buffer_pname, who);
}

IceTBoolean icetLayeredMergeBlendManyFits(const IceTSparseImage image)
{
    IceTEnum colors;
    if (!icetSparseImageIsLayered(image) || icetLayeredCheckOverflow()
        || icetSparseImageGetDepthFormat(image) != ICET_IMAGE_DEPTH_FLOAT) {
        return ICET_FALSE;
    }
    colors = icetSparseImageGetColorFormat(image);
    return (colors == ICET_IMAGE_COLOR_RGBA_UBYTE
            || colors == ICET_IMAGE_COLOR_RGBA_FLOAT)
        && !icetLayeredBackgroundFills(colors);
}

IceTSparseImage
icetSparseLayeredMergeBlendManyAlloc(const IceTSparseImage *images,
                                     IceTInt count,
                                     IceTEnum buffer_pname,
                                     IceTBoolean check_first)
{
    static const char who[] = "icetSparseLayeredMergeBlendManyAlloc";
    IceTEnum color_format, depth_format;
    IceTSizeType width, height;
    IceTSparseCursor c[ICET_MERGE_MANY_MAX];
    IceTInt i;
    if (count < 2 || count > ICET_MERGE_MANY_MAX) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: %d images.", who,
                       (int)count);
        return icetSparseImageNull();
    }
    if (icetLayeredCheckOverflow()) return icetSparseImageNull();
    for (i = 1; i < count; i++) {
        /* Each against the first (which is set up again each time). */
        if (!icetLayeredMergeInputs(images[0], images[i], who, check_first,
                                    ICET_TRUE, &c[0], &c[i], &color_format,
                                    &depth_format, &width, &height)) {
            return icetSparseImageNull();
        }
    }
    if (count > 2 && depth_format == ICET_IMAGE_DEPTH_FLOAT_INTERVAL) {
        return icetSparseImageNull();
    }
    return icetSparseLayeredMergeBlend(c, count, color_format, depth_format,
                                       width, height, buffer_pname, who);
}

IceTSparseImage icetSparseLayeredMergeAlloc(const IceTSparseImage front_image,
                                            const IceTSparseImage back_image,
                                            IceTEnum dest_buffer_pname,
                                            IceTBoolean check_front,
                                            IceTBoolean check_back)
{
    static const char who[] = "icetCompressedCompressedCompositeAlloc";
    IceTInt64 bytes;
    IceTSparseImage dest;
    IceTInt *header;
    const IceTInt *fh = icetSparseImageHeaderConst(front_image);
    const IceTInt *bh = icetSparseImageHeaderConst(back_image);
    if (fh == NULL || bh == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null sparse image.", who);
        return icetSparseImageNull();
    }
    /* The merge has no more runs than both inputs together, and at most
     * one record per pixel of each. */
    bytes = (IceTInt64)fh[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX]
          + bh[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX];
    if (!icetSparseImageHeaderIsLayered(fh)) {
        IceTInt64 classic = icetSparseImageBound64(
            (IceTInt64)fh[ICET_IMAGE_WIDTH_INDEX]*fh[ICET_IMAGE_HEIGHT_INDEX],
            icetSparseImageRecordBytes(fh));
        if (classic > bytes) bytes = classic;
    }
    bytes = (bytes + 7) & ~(IceTInt64)7;
    if (bytes < 0 || bytes > 0x7FFFFFFF) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "%s: images too large.", who);
        return icetSparseImageNull();
    }
    if (icetSparseImageHeaderIsLayered(fh)) {
        dest = icetSparseLayeredImageAssignBuffer(
            icetGetStateBuffer(dest_buffer_pname, (IceTSizeType)bytes),
            fh[ICET_IMAGE_WIDTH_INDEX], fh[ICET_IMAGE_HEIGHT_INDEX]);
    } else {
        dest = icetSparseImageAssignBuffer(
            icetGetStateBuffer(dest_buffer_pname, (IceTSizeType)bytes),
            fh[ICET_IMAGE_WIDTH_INDEX], fh[ICET_IMAGE_HEIGHT_INDEX]);
    }
    header = icetSparseImageHeader(dest);
    if (header == NULL) return dest;
    header[ICET_IMAGE_COLOR_FORMAT_INDEX] = fh[ICET_IMAGE_COLOR_FORMAT_INDEX];
    header[ICET_IMAGE_DEPTH_FORMAT_INDEX] = fh[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    if (icetSparseImageIsLayered(front_image)
        || icetSparseImageIsLayered(back_image)) {
        /* dest is a fresh buffer: it cannot be either input. */
        icetCompositeLayered(front_image, back_image, dest, who, check_front,
                             check_back);
    } else {
        icetCompressedCompressedComposite(front_image, back_image, dest);
    }
    return dest;
}

IceTSparseImage
icetCompressedCompressedCompositeAlloc(const IceTSparseImage front_image,
                                       const IceTSparseImage back_image,
                                       IceTEnum dest_buffer_pname)
{
    return icetSparseLayeredMergeAlloc(front_image, back_image,
                                       dest_buffer_pname, ICET_TRUE,
                                       ICET_TRUE);
}

void
icetCompressedCompressedComposite(const IceTSparseImage front_buffer,
                                  const IceTSparseImage back_buffer,
                                  IceTSparseImage dest_buffer)
{
    static const char who[] = "icetCompressedCompressedComposite";
    if (icetSparseImageIsLayered(front_buffer)
        || icetSparseImageIsLayered(back_buffer)) {
        if (icetSparseImageEqual(dest_buffer, front_buffer)
            || icetSparseImageEqual(dest_buffer, back_buffer)) {
            icetRaiseError(ICET_INVALID_VALUE,
                           "%s: the output must differ from both inputs.",
                           who);
            return;
        }
        icetCompositeLayered(front_buffer, back_buffer, dest_buffer, who,
                             ICET_TRUE, ICET_TRUE);
        return;
    }
    icetCompressedCompressedCompositeClassic(front_buffer, back_buffer,
                                             dest_buffer, who);
}

static void
icetCompressedCompressedCompositeClassic(const IceTSparseImage front_buffer,
                                         const IceTSparseImage back_buffer,
                                         IceTSparseImage dest_buffer,
                                         const char *who)
{
    const IceTEnum mode = icetCurrentCompositeMode();
    const IceTInt *fh, *bh;
    IceTEnum color_format, depth_format;
    IceTSizeType width, height, n, rec;
    IceTSparseCursor front, back;
    IceTByte *out, *end = NULL;

    if (!icetSparseImageUsable(front_buffer, who)
        || !icetSparseImageUsable(back_buffer, who)
        || !icetSparseImageUsable(dest_buffer, who)) {
        return;
    }
    if (icetSparseImageEqual(dest_buffer, front_buffer)
        || icetSparseImageEqual(dest_buffer, back_buffer)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: the output must differ from both inputs.", who);
        return;
    }
    fh = icetSparseImageHeaderConst(front_buffer);
    bh = icetSparseImageHeaderConst(back_buffer);
    color_format = (IceTEnum)fh[ICET_IMAGE_COLOR_FORMAT_INDEX];
    depth_format = (IceTEnum)fh[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    width = fh[ICET_IMAGE_WIDTH_INDEX];
    height = fh[ICET_IMAGE_HEIGHT_INDEX];
    n = width*height;
    if (depth_format != (IceTEnum)bh[ICET_IMAGE_DEPTH_FORMAT_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: depth formats 0x%X and 0x%X differ.", who,
                       (unsigned)depth_format,
                       (unsigned)bh[ICET_IMAGE_DEPTH_FORMAT_INDEX]);
        return;
    }
    if (!icetSparseFitsMode(back_buffer, mode, color_format, who)) return;
    if (n != bh[ICET_IMAGE_WIDTH_INDEX]*bh[ICET_IMAGE_HEIGHT_INDEX]) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: images of %d and %d pixels.",
                       who, (int)n,
                       (int)(bh[ICET_IMAGE_WIDTH_INDEX]
                             *bh[ICET_IMAGE_HEIGHT_INDEX]));
        return;
    }
    rec = icetSparseRecordBytes(color_format, depth_format);
    CursorInitClassic(&front, icetSparseImageRunsConst(front_buffer),
                      (const IceTByte *)fh
                          + fh[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX], n, rec);
    CursorInitClassic(&back, icetSparseImageRunsConst(back_buffer),
                      (const IceTByte *)bh
                          + bh[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX], n, rec);
    if (!icetSparseImagePrepareOutput(dest_buffer, color_format,
                                      depth_format, width, height, who)) {
        icetSparseImageMakeEmpty(dest_buffer);
        return;
    }
    out = icetSparseImageRuns(dest_buffer);

    icetTimingBlendBegin();
    if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        switch (color_format) {
          case ICET_IMAGE_COLOR_RGBA_UBYTE:
            end = icetCompositeSparseZUByte(&front, &back, n, out); break;
          case ICET_IMAGE_COLOR_RGBA_FLOAT:
            end = icetCompositeSparseZFloat(&front, &back, n, out); break;
          case ICET_IMAGE_COLOR_RGB_FLOAT:
            end = icetCompositeSparseZRGBFloat(&front, &back, n, out); break;
          default:
            end = icetCompositeSparseZDepthOnly(&front, &back, n, out); break;
        }
    } else if (color_format == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        end = icetCompositeSparseBlendUByte(&front, &back, n, out);
    } else {
        end = icetCompositeSparseBlendFloat(&front, &back, n, out);
    }
    icetTimingBlendEnd();
    if (end == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: corrupt sparse image runs.",
                       who);
        icetSparseImageMakeEmpty(dest_buffer);
        return;
    }
    icetSparseImageSetUsedBytes(dest_buffer, end);
}
