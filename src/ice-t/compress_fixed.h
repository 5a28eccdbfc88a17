/* compress_fixed.h - one layered encoder of a constant layer count
 * (compress.c, icetCompressLayeredFixed): the hooks of compress_body.h
 * for it, then the body.
 *
 * Macros expected (all are #undef'd at the end of this file):
 *   ICETF_FUNCTION   name of the function to define.
 *   ICETF_LAYERS     2, 4 or 8.
 *   ICETF_FLOAT      1 for RGBA_FLOAT colour, 0 for RGBA_UBYTE.
 * Optional:
 *   ICETF_PREFETCH   1 to ask for the pixel ICET_LAYERED_PREFETCH_AHEAD
 *                    ahead (compress.c says where that pays).
 * compress.c defines the record functions, the prefetch and the run
 * hooks this uses.
 */

#define ICETC_FUNCTION        ICETF_FUNCTION
#define ICETC_COLOR_BYTES     (ICETF_FLOAT ? 16 : 4)
#define ICETC_DEPTH_BYTES     4
#define ICETC_PIXEL_ELEMENTS  ICETF_LAYERS
#define ICETC_ACTIVE(cp, dp)                                                 \
    (ICETF_FLOAT ? icetLoadF32((cp) + 12) != 0.0f : (cp)[3] != 0)
#define ICETC_RUN_HEADER_BYTES ICET_LAYERED_RUN_HEADER_BYTES
#define ICETC_WRITE_RUN_EXTRA ICET_LAYERED_RUN_EXTRA_
#define ICETC_COUNT_FRAGMENTS(cp, dp, n) ((void)(n))
#define ICETC_PUT_RECORD(out, cp, dp, n)                                     \
    ((out) = ICETF_LAYERS == 2                                               \
        ? icetLayeredPutRecordSse2((out), (cp), (dp), &(n),                  \
                                   walk->findings, ICETF_FLOAT)              \
        : icetLayeredPutRecordSse((out), (cp), (dp), &(n), walk->findings,   \
                                  ICETF_LAYERS/4, ICETF_FLOAT))
#if defined(ICETF_PREFETCH) && ICETF_PREFETCH
#define ICETC_PREFETCH(cp, dp, ahead)                                        \
    icetLayeredPrefetch((cp), (dp), (ahead), ICETC_COLOR_BYTES*ICETF_LAYERS, \
                        4*ICETF_LAYERS)
#endif
#include "compress_body.h"

#undef ICETF_FUNCTION
#undef ICETF_LAYERS
#undef ICETF_FLOAT
#undef ICETF_PREFETCH
