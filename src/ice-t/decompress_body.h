/* decompress_body.h - template body: decoding the runs of a sparse image
 * into the colour (and depth) arrays of a full image.
 *
 * Defines   static IceTSizeType ICETD_FUNCTION(const IceTByte *runs,
 *                   const IceTByte *runs_end, IceTSizeType num_pixels,
 *                   IceTByte *color_out, IceTByte *depth_out,
 *                   const IceTByte *background);
 * color_out receives num_pixels colour values (never NULL; unused when
 * there is no colour).  depth_out receives num_pixels depths or is NULL when
 * the image has none.  Inactive pixels get the ICETD_COLOR_BYTES bytes at
 * background and depth 1; active ones their record (depth 1 when records
 * hold no depth).  Returns the pixels decoded: num_pixels, or fewer when a
 * run would overrun the pixel count or runs_end (the caller reports the
 * corruption); nothing is ever read or written out of bounds.  Zero-length
 * runs are accepted anywhere.
 *
 * Macros expected (all are #undef'd at the end of this file):
 *   ICETD_FUNCTION        name of the function to define.
 *   ICETD_COLOR_BYTES     bytes of one colour value (record and image).
 *   ICETD_DEPTH_BYTES     bytes of depth in a record: 4, or 0.
 * Optional:
 *   ICETD_PUT_COLOR(co, rec)  writes the colour of the active record rec at
 *                         co.  Default: copy it (whole stretches per
 *                         memcpy).  Background correction blends it over
 *                         `background` here.
 * Layered hooks (leave them undefined for classic images):
 *   ICETD_RUN_HEADER_BYTES bytes of a run header (default 8; layered 12).
 *   ICETD_SECTION_BYTES(header, active)  bytes of a run's records, from its
 *                         header (default active * record bytes), as a
 *                         64-bit value.
 *   ICETD_RECORD_BYTES(rec)  bytes of the record at rec (default constant).
 *   ICETD_PUT_DEPTH(dp, rec)  writes the depth of the active record rec
 *                         at dp when the image has depth (default: depth
 *                         1 when records hold none).
 *   ICETD_UNIFORM_RECORD_BYTES(header, active)  the size every record of
 *                         the run would have if all were alike (layered:
 *                         from the fragment total when it divides evenly),
 *                         or 0.  The body then steps by that size while
 *                         ICETD_RECORD_BYTES agrees, so a record's place
 *                         does not wait for the previous record's count.
 * A layered decoder (fragments blended into a flat image)
 * sets ICETD_DEPTH_BYTES 0, defines ICETD_RECORD_BYTES (count + n *
 * fragment bytes), a ICETD_PUT_COLOR that blends the record's fragments
 * over `background` and a ICETD_PUT_DEPTH giving the front-most depth.
 */

#ifndef ICETD_FUNCTION
#error "decompress_body.h needs ICETD_FUNCTION"
#endif
#ifndef ICETD_COLOR_BYTES
#error "decompress_body.h needs ICETD_COLOR_BYTES"
#endif
#ifndef ICETD_DEPTH_BYTES
#error "decompress_body.h needs ICETD_DEPTH_BYTES"
#endif

#ifdef ICETD_PUT_COLOR
#define ICETD_COPY_STRETCHES_ 0
#else
#define ICETD_COPY_STRETCHES_ 1
#define ICETD_PUT_COLOR(co, rec) memcpy((co), (rec), (ICETD_COLOR_BYTES))
#endif
#ifndef ICETD_RUN_HEADER_BYTES
#define ICETD_RUN_HEADER_BYTES 8
#endif
#define ICETD_CLASSIC_RECORD_ ((ICETD_COLOR_BYTES) + (ICETD_DEPTH_BYTES))
#ifdef ICETD_RECORD_BYTES
#undef ICETD_COPY_STRETCHES_
#define ICETD_COPY_STRETCHES_ 0
#else
#define ICETD_RECORD_BYTES(rec) ICETD_CLASSIC_RECORD_
#endif
#ifdef ICETD_PUT_DEPTH
#define ICETD_HAS_PUT_DEPTH_ 1
#else
#define ICETD_HAS_PUT_DEPTH_ 0
#define ICETD_PUT_DEPTH(dp, rec)
#endif
#ifndef ICETD_SECTION_BYTES
#define ICETD_SECTION_BYTES(header, active) \
    ((IceTInt64)(active)*ICETD_CLASSIC_RECORD_)
#endif

/* Colour (and depth) of the active record at pos. */
#define ICETD_PUT_RECORD_()                                                  \
    do {                                                                     \
        ICETD_PUT_COLOR(color_out, pos);                                     \
        color_out += (ICETD_COLOR_BYTES);                                    \
        if ((ICETD_DEPTH_BYTES) != 0) {                                      \
            /* A record with depth implies an image with depth. */          \
            memcpy(depth_out, pos + (ICETD_COLOR_BYTES), 4);                 \
            depth_out += 4;                                                  \
        } else if (ICETD_HAS_PUT_DEPTH_ && depth_out != NULL) {              \
            ICETD_PUT_DEPTH(depth_out, pos);                                 \
            depth_out += 4;                                                  \
        }                                                                    \
    } while (0)

static IceTSizeType ICETD_FUNCTION(const IceTByte *runs,
                                   const IceTByte *runs_end,
                                   IceTSizeType num_pixels,
                                   IceTByte *color_out,
                                   IceTByte *depth_out,
                                   const IceTByte *background)
{
    const IceTFloat far_depth = 1.0f;
    const IceTByte *pos = runs;
    IceTSizeType done = 0;
    (void)background;

    while (done < num_pixels) {
        IceTUInt inactive, active, i;
        if (runs_end - pos < ICETD_RUN_HEADER_BYTES) break;
        inactive = icetLoadU32(pos);
        active = icetLoadU32(pos + 4);
        if (!icetRunFits(inactive, active, num_pixels - done,
                         ICETD_SECTION_BYTES(pos, active),
                         (IceTInt64)(runs_end - pos
                                     - ICETD_RUN_HEADER_BYTES))) {
            break;
        }
        pos += ICETD_RUN_HEADER_BYTES;

        for (i = 0; i < inactive; i++) {
            memcpy(color_out, background, (ICETD_COLOR_BYTES));
            color_out += (ICETD_COLOR_BYTES);
        }
        if (depth_out != NULL) {
            for (i = 0; i < inactive; i++) {
                memcpy(depth_out, &far_depth, 4);
                depth_out += 4;
            }
        }

        if (ICETD_COPY_STRETCHES_ && (ICETD_DEPTH_BYTES) == 0) {
            /* Colour-only records are the colour array itself. */
            memcpy(color_out, pos, (size_t)active*(ICETD_COLOR_BYTES));
            color_out += (size_t)active*(ICETD_COLOR_BYTES);
            pos += (size_t)active*(ICETD_COLOR_BYTES);
        } else {
            i = 0;
#ifdef ICETD_UNIFORM_RECORD_BYTES
            {
                const IceTInt64 same =
                    ICETD_UNIFORM_RECORD_BYTES(pos - ICETD_RUN_HEADER_BYTES,
                                               active);
                if (same > 0) {
                    for (; i < active; i++) {
                        if ((IceTInt64)ICETD_RECORD_BYTES(pos) != same) break;
                        ICETD_PUT_RECORD_();
                        pos += same;
                    }
                }
            }
#endif
            for (; i < active; i++) {
                ICETD_PUT_RECORD_();
                pos += ICETD_RECORD_BYTES(pos);
            }
        }
        if ((ICETD_DEPTH_BYTES) == 0 && !ICETD_HAS_PUT_DEPTH_
            && depth_out != NULL) {
            for (i = 0; i < active; i++) {
                memcpy(depth_out, &far_depth, 4);
                depth_out += 4;
            }
        }
        done += (IceTSizeType)(inactive + active);
    }
    return done;
}

#undef ICETD_FUNCTION
#undef ICETD_COLOR_BYTES
#undef ICETD_DEPTH_BYTES
#undef ICETD_PUT_COLOR
#undef ICETD_RUN_HEADER_BYTES
#undef ICETD_SECTION_BYTES
#undef ICETD_RECORD_BYTES
#undef ICETD_PUT_DEPTH
#undef ICETD_HAS_PUT_DEPTH_
#undef ICETD_COPY_STRETCHES_
#undef ICETD_CLASSIC_RECORD_
#undef ICETD_PUT_RECORD_
#undef ICETD_UNIFORM_RECORD_BYTES
