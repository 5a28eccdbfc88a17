/* composite_body.h - template body: compositing a sparse image into a full
 * image (the pixels of the sparse image land on consecutive pixels of the
 * full one).  Inactive runs are skipped; each active record is merged into
 * its destination pixel.
 *
 * Defines   static IceTSizeType ICETP_FUNCTION(const IceTByte *runs,
 *                   const IceTByte *runs_end, IceTSizeType num_pixels,
 *                   IceTByte *color, IceTByte *depth);
 * color and depth point at the destination pixel the sparse image's first
 * pixel lands on (either may be a dummy when the format has none).  Returns
 * the pixels processed: num_pixels, or fewer when the runs are corrupt
 * (nothing is touched out of bounds).  Zero-length runs are accepted.
 *
 * Macros expected (all are #undef'd at the end of this file):
 *   ICETP_FUNCTION        name of the function to define.
 *   ICETP_COLOR_BYTES     bytes of one colour value (record and image).
 *   ICETP_DEPTH_BYTES     bytes of depth in a record (4 or 0); the image
 *                         depth is stepped by the same amount.
 *   ICETP_MERGE(rec, co, dp)  merges the record at rec into the pixel with
 *                         colour at co and depth at dp (byte pointers).
 * Layered hooks (leave them undefined for classic images):
 *   ICETP_RUN_HEADER_BYTES, ICETP_SECTION_BYTES(header, active),
 *   ICETP_RECORD_BYTES(rec): as in decompress_body.h.
 */

#ifndef ICETP_FUNCTION
#error "composite_body.h needs ICETP_FUNCTION"
#endif
#ifndef ICETP_COLOR_BYTES
#error "composite_body.h needs ICETP_COLOR_BYTES"
#endif
#ifndef ICETP_DEPTH_BYTES
#error "composite_body.h needs ICETP_DEPTH_BYTES"
#endif
#ifndef ICETP_MERGE
#error "composite_body.h needs ICETP_MERGE"
#endif

#ifndef ICETP_RUN_HEADER_BYTES
#define ICETP_RUN_HEADER_BYTES 8
#endif
#define ICETP_CLASSIC_RECORD_ ((ICETP_COLOR_BYTES) + (ICETP_DEPTH_BYTES))
#ifndef ICETP_RECORD_BYTES
#define ICETP_RECORD_BYTES(rec) ICETP_CLASSIC_RECORD_
#endif
#ifndef ICETP_SECTION_BYTES
#define ICETP_SECTION_BYTES(header, active) \
    ((IceTInt64)(active)*ICETP_CLASSIC_RECORD_)
#endif

static IceTSizeType ICETP_FUNCTION(const IceTByte *runs,
                                   const IceTByte *runs_end,
                                   IceTSizeType num_pixels,
                                   IceTByte *color,
                                   IceTByte *depth)
{
    const IceTByte *pos = runs;
    IceTSizeType done = 0;
    (void)depth;                /* merges of colour-only records ignore it */

    while (done < num_pixels) {
        IceTUInt inactive, active, i;
        if (runs_end - pos < ICETP_RUN_HEADER_BYTES) break;
        inactive = icetLoadU32(pos);
        active = icetLoadU32(pos + 4);
        if (!icetRunFits(inactive, active, num_pixels - done,
                         ICETP_SECTION_BYTES(pos, active),
                         (IceTInt64)(runs_end - pos
                                     - ICETP_RUN_HEADER_BYTES))) {
            break;
        }
        pos += ICETP_RUN_HEADER_BYTES;
        color += (size_t)inactive*(ICETP_COLOR_BYTES);
        depth += (size_t)inactive*(ICETP_DEPTH_BYTES);
        for (i = 0; i < active; i++) {
            ICETP_MERGE(pos, color, depth);
            color += (ICETP_COLOR_BYTES);
            depth += (ICETP_DEPTH_BYTES);
            pos += ICETP_RECORD_BYTES(pos);
        }
        done += (IceTSizeType)(inactive + active);
    }
    return done;
}

#undef ICETP_FUNCTION
#undef ICETP_COLOR_BYTES
#undef ICETP_DEPTH_BYTES
#undef ICETP_MERGE
#undef ICETP_RUN_HEADER_BYTES
#undef ICETP_RECORD_BYTES
#undef ICETP_SECTION_BYTES
#undef ICETP_CLASSIC_RECORD_
