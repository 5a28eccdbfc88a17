/* compress_body.h - template body: active-pixel encoding of a pixel range.
 *
 * Defines   static IceTByte *ICETC_FUNCTION(const IceTCompressWalk *walk,
 *                                           IceTByte *out);
 * which encodes target pixels [walk->first, walk->first + walk->count) of a
 * walk->width wide image whose rectangle walk->region shows source pixels
 * (walk->source_x, walk->source_y) onwards; every other pixel is inactive.
 * It writes runs from `out` on and returns the end of what it wrote.  Runs
 * are canonical: each holds a maximal inactive stretch then a maximal active
 * stretch, the first may start with 0 inactive pixels, trailing background
 * gives a final (n, 0) run and 0 pixels give no run at all.
 *
 * Macros expected (all are #undef'd at the end of this file):
 *   ICETC_FUNCTION        name of the function to define.
 *   ICETC_COLOR_BYTES     bytes of one colour value, in the source and in a
 *                         record (0: no colour).
 *   ICETC_DEPTH_BYTES     bytes of depth stored in a record (4, or 0 when
 *                         records hold colour only, as in BLEND mode); the
 *                         source depth array is read only when it is 4.
 *   ICETC_ACTIVE(cp, dp)  nonzero when the pixel whose colour starts at byte
 *                         pointer cp and depth at dp is active.
 * Layered hooks (leave them undefined for classic images; the defaults
 * compile to nothing):
 *   ICETC_PIXEL_ELEMENTS  source colour/depth elements per pixel
 *                         (default 1; layered: the layer count).
 *   ICETC_RUN_HEADER_BYTES bytes of a run header (default 8: the two u32
 *                         counts; layered: 12, a u32 fragment total after
 *                         them).
 *   ICETC_WRITE_RUN_EXTRA(p, fragments)  writes the header bytes after the
 *                         two counts at p (default none).
 *   ICETC_COUNT_FRAGMENTS(cp, dp, n)  sets IceTSizeType n to the number of
 *                         fragments of an active pixel (default: none, n
 *                         stays 1).
 *   ICETC_WRITE_FRAGMENT_COUNT(out, n)  writes the record's count and
 *                         advances out (default none).
 *   ICETC_PUT_RECORD(out, cp, dp, n)  writes a whole record at out, sets n
 *                         to its fragment count and advances out past it;
 *                         the copy loop and ICETC_WRITE_FRAGMENT_COUNT are
 *                         then not used (ICETC_COUNT_FRAGMENTS still marks
 *                         the body layered).  It may write up to a pixel's
 *                         worth of fragments, the record's share of the
 *                         bound, past its end.
 *   ICETC_PREFETCH(cp, dp, ahead)  hints that the source pixel `ahead`
 *                         pixels after the one at cp, dp will be read
 *                         (default none; see compress.c for why layered
 *                         sources want it).
 * Hooks may read the body's parameter `walk` (a layered source keeps its
 * layer count and a pointer to its findings there).
 * A record is, for each of its n fragments, colour bytes then depth bytes.
 * Classic records made of one array only (colour-only or depth-only) are
 * copied a whole active stretch per memcpy.
 */

#ifndef ICET_COMPRESS_WALK_DEFINED
#define ICET_COMPRESS_WALK_DEFINED
typedef struct {
    const IceTByte *color;      /* colour of source pixel 0; never NULL */
    const IceTByte *depth;      /* depth of source pixel 0; never NULL */
    IceTSizeType source_width;  /* pixels in one source row */
    IceTSizeType width;         /* pixels in one target row */
    IceTSizeType region[4];     /* x, y, w, h: target pixels from source */
    IceTSizeType source_x;      /* source pixel shown at region x, y */
    IceTSizeType source_y;
    IceTSizeType first;         /* target pixels encoded: [first, */
    IceTSizeType count;         /*                     first + count) */
    IceTSizeType layers;        /* layered source: fragments a pixel */
    unsigned *findings;         /* layered source: what its hooks noted */
} IceTCompressWalk;
#endif

#ifndef ICETC_FUNCTION
#error "compress_body.h needs ICETC_FUNCTION"
#endif
#ifndef ICETC_COLOR_BYTES
#error "compress_body.h needs ICETC_COLOR_BYTES"
#endif
#ifndef ICETC_DEPTH_BYTES
#error "compress_body.h needs ICETC_DEPTH_BYTES"
#endif
#ifndef ICETC_ACTIVE
#error "compress_body.h needs ICETC_ACTIVE"
#endif

#ifdef ICETC_COUNT_FRAGMENTS
#define ICETC_LAYERED_ 1
#else
#define ICETC_LAYERED_ 0
#define ICETC_COUNT_FRAGMENTS(cp, dp, n)
#endif
#ifndef ICETC_PIXEL_ELEMENTS
#define ICETC_PIXEL_ELEMENTS 1
#endif
#ifndef ICETC_RUN_HEADER_BYTES
#define ICETC_RUN_HEADER_BYTES 8
#endif
#ifndef ICETC_WRITE_RUN_EXTRA
#define ICETC_WRITE_RUN_EXTRA(p, fragments)
#endif
#ifndef ICETC_WRITE_FRAGMENT_COUNT
#define ICETC_WRITE_FRAGMENT_COUNT(out, n)
#endif
#ifndef ICETC_PREFETCH
#define ICETC_PREFETCH(cp, dp, ahead)
#endif

#define ICETC_CONTIGUOUS_ (!ICETC_LAYERED_ \
    && ((ICETC_COLOR_BYTES) == 0 || (ICETC_DEPTH_BYTES) == 0))

static IceTByte *ICETC_FUNCTION(const IceTCompressWalk *walk, IceTByte *out)
{
    const IceTSizeType color_step = (ICETC_COLOR_BYTES)*(ICETC_PIXEL_ELEMENTS);
    const IceTSizeType depth_step = (ICETC_DEPTH_BYTES)*(ICETC_PIXEL_ELEMENTS);
    const IceTSizeType width = walk->width;
    const IceTSizeType rx = walk->region[0], ry = walk->region[1];
    const IceTSizeType rw = walk->region[2], rh = walk->region[3];
    /* Whole rows whose source rows follow each other: one stretch. */
    const int rows_contiguous = (rx == 0 && rw == width && walk->source_x == 0
                                 && walk->source_width == width);
    const IceTSizeType end = walk->first + walk->count;
    IceTSizeType p = walk->first;
    IceTByte *run = out;            /* header of the open run */
    IceTUInt inactive = 0, active = 0;
    IceTSizeType fragments = 0;

#define ICETC_CLOSE_RUN_()                                                   \
    do {                                                                     \
        icetStoreU32(run, inactive);                                         \
        icetStoreU32(run + 4, active);                                       \
        ICETC_WRITE_RUN_EXTRA(run + 8, fragments);                           \
    } while (0)
#define ICETC_ADD_INACTIVE_(n)                                               \
    do {                                                                     \
        if (active > 0) {                                                    \
            ICETC_CLOSE_RUN_();                                              \
            run = out;                                                       \
            out += ICETC_RUN_HEADER_BYTES;                                  \
            inactive = 0; active = 0; fragments = 0;                         \
        }                                                                    \
        inactive += (IceTUInt)(n);                                           \
    } while (0)

    out += ICETC_RUN_HEADER_BYTES;

    while (p < end) {
        const IceTSizeType row = p/width;
        const IceTSizeType col = p - row*width;
        IceTSizeType row_end = p + (width - col);
        IceTSizeType left, right;
        if (row_end > end) row_end = end;

        if (rw <= 0 || row < ry || row >= ry + rh) {
            /* Rows outside the region: skip up to the region or the end. */
            IceTSizeType stop = (row < ry && rw > 0) ? ry*width : end;
            if (stop > end) stop = end;
            ICETC_ADD_INACTIVE_(stop - p);
            p = stop;
            continue;
        }
        left = row*width + rx;
        right = left + rw;
        if (p < left) {
            IceTSizeType stop = left < row_end ? left : row_end;
            ICETC_ADD_INACTIVE_(stop - p);
            p = stop;
        }
        if (p < right && p < row_end) {
            IceTSizeType n = (right < row_end ? right : row_end) - p;
            const IceTSizeType src =
                (walk->source_y + row - ry)*walk->source_width
                + walk->source_x + (p - left);
            const IceTByte *cp = walk->color + (IceTPointerArithmetic)src*color_step;
            const IceTByte *dp = walk->depth + (IceTPointerArithmetic)src*depth_step;
            if (rows_contiguous) {
                IceTSizeType region_end = (ry + rh)*width;
                n = (region_end < end ? region_end : end) - p;
            }
            p += n;
            while (n > 0) {
                IceTSizeType k = 0;
                if (!(ICETC_ACTIVE(cp, dp))) {
                    do {
                        ICETC_PREFETCH(cp, dp, n - k);
                        k++;
                        cp += color_step;
                        dp += depth_step;
                    } while (k < n && !(ICETC_ACTIVE(cp, dp)));
                    ICETC_ADD_INACTIVE_(k);
                } else if (ICETC_CONTIGUOUS_) {
                    const IceTByte *start =
                        (ICETC_COLOR_BYTES) != 0 ? cp : dp;
                    IceTSizeType record = (ICETC_COLOR_BYTES)+(ICETC_DEPTH_BYTES);
                    do {
                        k++;
                        cp += color_step;
                        dp += depth_step;
                    } while (k < n && (ICETC_ACTIVE(cp, dp)));
                    memcpy(out, start, (size_t)(k*record));
                    out += k*record;
                    active += (IceTUInt)k;
                } else {
                    do {
                        IceTSizeType num_fragments = 1;
#ifdef ICETC_PUT_RECORD
                        ICETC_PUT_RECORD(out, cp, dp, num_fragments);
#else
                        IceTSizeType f;
                        ICETC_COUNT_FRAGMENTS(cp, dp, num_fragments);
                        ICETC_WRITE_FRAGMENT_COUNT(out, num_fragments);
                        for (f = 0; f < num_fragments; f++) {
                            memcpy(out, cp + f*(ICETC_COLOR_BYTES),
                                   (ICETC_COLOR_BYTES));
                            out += (ICETC_COLOR_BYTES);
                            memcpy(out, dp + f*(ICETC_DEPTH_BYTES),
                                   (ICETC_DEPTH_BYTES));
                            out += (ICETC_DEPTH_BYTES);
                        }
#endif
                        ICETC_PREFETCH(cp, dp, n - k);
                        fragments += num_fragments;
                        k++;
                        cp += color_step;
                        dp += depth_step;
                    } while (k < n && (ICETC_ACTIVE(cp, dp)));
                    active += (IceTUInt)k;
                }
                n -= k;
            }
        }
        if (p < row_end) {
            ICETC_ADD_INACTIVE_(row_end - p);
            p = row_end;
        }
    }

    if (inactive > 0 || active > 0) {
        ICETC_CLOSE_RUN_();
    } else {
        out = run;              /* no pixels: drop the reserved header */
    }
    (void)fragments;
    return out;

#undef ICETC_CLOSE_RUN_
#undef ICETC_ADD_INACTIVE_
}

#undef ICETC_FUNCTION
#undef ICETC_COLOR_BYTES
#undef ICETC_DEPTH_BYTES
#undef ICETC_ACTIVE
#undef ICETC_PIXEL_ELEMENTS
#undef ICETC_RUN_HEADER_BYTES
#undef ICETC_WRITE_RUN_EXTRA
#undef ICETC_COUNT_FRAGMENTS
#undef ICETC_WRITE_FRAGMENT_COUNT
#undef ICETC_PUT_RECORD
#undef ICETC_PREFETCH
#undef ICETC_LAYERED_
#undef ICETC_CONTIGUOUS_
