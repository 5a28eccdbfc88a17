/* decompress.c - sparse image to full image, optionally blending the true
 * background colour under the result (BLEND with a coloured background).
 *
 * Inactive pixels get ICET_BACKGROUND_COLOR (ICET_BACKGROUND_COLOR_WORD for
 * bytes) and depth 1; the correcting variants use
 * ICET_TRUE_BACKGROUND_COLOR(_WORD) for them and blend it under active
 * pixels.  RGB_FLOAT has no alpha, so its active pixels are kept as they are.
 */

#include "sparse_records.h"
#include "layered_private.h"

#include <IceTDevImage.h>
#include <IceTDevTiming.h>

/* ---- Instantiations ---------------------------------------------------- */

#define ICETD_FUNCTION      icetDecompressZUByte
#define ICETD_COLOR_BYTES   4
#define ICETD_DEPTH_BYTES   4
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressZFloat
#define ICETD_COLOR_BYTES   16
#define ICETD_DEPTH_BYTES   4
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressZRGBFloat
#define ICETD_COLOR_BYTES   12
#define ICETD_DEPTH_BYTES   4
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressZDepthOnly
#define ICETD_COLOR_BYTES   0
#define ICETD_DEPTH_BYTES   4
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressUByte
#define ICETD_COLOR_BYTES   4
#define ICETD_DEPTH_BYTES   0
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressFloat
#define ICETD_COLOR_BYTES   16
#define ICETD_DEPTH_BYTES   0
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressRGBFloat
#define ICETD_COLOR_BYTES   12
#define ICETD_DEPTH_BYTES   0
#include "decompress_body.h"

/* Colour over the background (which is what `background` holds here). */
#define ICETD_OVER_BACKGROUND_UBYTE(co, rec)                                 \
    ICET_BLEND_UBYTE((const IceTUByte *)(rec),                               \
                     (const IceTUByte *)background, (IceTUByte *)(co))
#define ICETD_OVER_BACKGROUND_FLOAT(co, rec)                                 \
    do {                                                                     \
        IceTFloat icet_f_[4], icet_b_[4];                                    \
        memcpy(icet_f_, (rec), 16);                                          \
        memcpy(icet_b_, background, 16);                                     \
        ICET_BLEND_FLOAT(icet_f_, icet_b_, icet_f_);                         \
        memcpy((co), icet_f_, 16);                                           \
    } while (0)

#define ICETD_FUNCTION      icetDecompressZUByteCorrect
#define ICETD_COLOR_BYTES   4
#define ICETD_DEPTH_BYTES   4
#define ICETD_PUT_COLOR(co, rec) ICETD_OVER_BACKGROUND_UBYTE(co, rec)
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressZFloatCorrect
#define ICETD_COLOR_BYTES   16
#define ICETD_DEPTH_BYTES   4
#define ICETD_PUT_COLOR(co, rec) ICETD_OVER_BACKGROUND_FLOAT(co, rec)
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressUByteCorrect
#define ICETD_COLOR_BYTES   4
#define ICETD_DEPTH_BYTES   0
#define ICETD_PUT_COLOR(co, rec) ICETD_OVER_BACKGROUND_UBYTE(co, rec)
#include "decompress_body.h"
#define ICETD_FUNCTION      icetDecompressFloatCorrect
#define ICETD_COLOR_BYTES   16
#define ICETD_DEPTH_BYTES   0
#define ICETD_PUT_COLOR(co, rec) ICETD_OVER_BACKGROUND_FLOAT(co, rec)
#include "decompress_body.h"

#undef ICETD_OVER_BACKGROUND_UBYTE
#undef ICETD_OVER_BACKGROUND_FLOAT

/* ---- Dispatch ----------------------------------------------------------- */

typedef IceTSizeType (*IceTDecodeFunction)(const IceTByte *, const IceTByte *,
                                           IceTSizeType, IceTByte *,
                                           IceTByte *, const IceTByte *);

/* The decoder for these formats (chosen once per call, not per pixel). */
static IceTDecodeFunction icetDecoder(IceTEnum sparse_color,
                                      IceTBoolean record_depth,
                                      IceTBoolean correct)
{
    switch (sparse_color) {
      case ICET_IMAGE_COLOR_RGBA_UBYTE:
        if (correct) {
            return record_depth ? icetDecompressZUByteCorrect
                                : icetDecompressUByteCorrect;
        }
        return record_depth ? icetDecompressZUByte : icetDecompressUByte;
      case ICET_IMAGE_COLOR_RGBA_FLOAT:
        if (correct) {
            return record_depth ? icetDecompressZFloatCorrect
                                : icetDecompressFloatCorrect;
        }
        return record_depth ? icetDecompressZFloat : icetDecompressFloat;
      case ICET_IMAGE_COLOR_RGB_FLOAT:
        return record_depth ? icetDecompressZRGBFloat : icetDecompressRGBFloat;
      default:
        return record_depth ? icetDecompressZDepthOnly : NULL;
    }
}

/* The background colour as the image stores it (the word's bytes for
 * RGBA_UBYTE, floats otherwise).  A variable that is not set yet (the true
 * background before the first frame) reads as transparent black rather
 * than raising. */
void icetReadBackground(IceTEnum sparse_color,
                        IceTBoolean correct,
                        IceTByte background[16])
{
    const IceTEnum color_pname = correct ? ICET_TRUE_BACKGROUND_COLOR
                                         : ICET_BACKGROUND_COLOR;
    const IceTEnum word_pname = correct ? ICET_TRUE_BACKGROUND_COLOR_WORD
                                        : ICET_BACKGROUND_COLOR_WORD;
    memset(background, 0, 16);
    if (sparse_color == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        if (icetStateGetType(word_pname) == ICET_INT
            && icetStateGetNumEntries(word_pname) >= 1) {
            memcpy(background, icetUnsafeStateGetInteger(word_pname), 4);
        }
    } else if (sparse_color != ICET_IMAGE_COLOR_NONE) {
        if (icetStateGetType(color_pname) == ICET_FLOAT
            && icetStateGetNumEntries(color_pname) >= 4) {
            memcpy(background, icetUnsafeStateGetFloat(color_pname), 16);
        }
    }
}

/* Layered: every pixel's fragments blended over the true background (so there is nothing to correct afterwards); the image's
 * depth, if it has one, gets the front-most fragment's. */
static void icetDecompressLayered(const IceTSparseImage compressed_image,
                                  IceTSizeType offset,
                                  IceTImage image,
                                  const char *who)
{
    const IceTInt *header;
    IceTEnum color_format;
    IceTSizeType num_pixels, image_pixels, pixel_size, done;
    IceTByte *color_out, *depth_out = NULL;

    if (!icetSparseLayeredImageUsable(compressed_image, who)) return;
    if (image.opaque_internals == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null image.", who);
        return;
    }
    header = icetSparseImageHeaderConst(compressed_image);
    color_format = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    num_pixels = header[ICET_IMAGE_WIDTH_INDEX]*header[ICET_IMAGE_HEIGHT_INDEX];
    image_pixels = icetImageGetNumPixels(image);
    if (color_format != icetImageGetColorFormat(image)
        || (color_format != ICET_IMAGE_COLOR_RGBA_UBYTE
            && color_format != ICET_IMAGE_COLOR_RGBA_FLOAT)) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: a layered image of colour"
                       " 0x%X cannot be blended into an image of 0x%X.", who,
                       (unsigned)color_format,
                       (unsigned)icetImageGetColorFormat(image));
        return;
    }
    if (offset < 0 || offset > image_pixels
        || num_pixels > image_pixels - offset) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: %d pixels at offset %d do not fit in %d.", who,
                       (int)num_pixels, (int)offset, (int)image_pixels);
        return;
    }
    color_out = (IceTByte *)icetImageGetColorVoid(image, &pixel_size);
    if (color_out == NULL) return;              /* read-only image */
    color_out += (size_t)offset*pixel_size;
    if (icetDepthFormatBytes(icetImageGetDepthFormat(image)) == 4) {
        depth_out = (IceTByte *)icetImageGetDepthVoid(image, &pixel_size);
        if (depth_out == NULL) return;
        depth_out += (size_t)offset*pixel_size;
    }
    icetLayeredCountBlended(icetSparseImageRunsConst(compressed_image),
                            (const IceTByte *)header
                                + header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                            icetLayeredFragmentBytes(
                                color_format,
                                (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX]));
    icetTimingBlendBegin();
    done = icetDecodeLayered(color_format,
                             (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX],
                             icetSparseImageRunsConst(compressed_image),
                             (const IceTByte *)header
                                 + header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                             num_pixels, color_out, depth_out);
    if (done < num_pixels) {
        IceTByte fill[12];
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: corrupt sparse image (runs end after %d of %d"
                       " pixels).", who, (int)done, (int)num_pixels);
        icetStoreU32(fill, (IceTUInt)(num_pixels - done));
        icetStoreU32(fill + 4, 0);
        icetStoreU32(fill + 8, 0);
        icetDecodeLayered(color_format, ICET_IMAGE_DEPTH_FLOAT, fill,
                          fill + 12, num_pixels - done,
                          color_out + (size_t)done
                                      *icetColorFormatBytes(color_format),
                          depth_out ? depth_out + (size_t)done*4 : NULL);
    }
    icetTimingBlendEnd();
}

static void icetDecompressCommon(const IceTSparseImage compressed_image,
                                 IceTSizeType offset,
                                 IceTImage image,
                                 IceTBoolean correct,
                                 const char *who)
{
    const IceTInt *header;
    IceTEnum sparse_color, sparse_depth;
    IceTSizeType num_pixels, image_pixels, pixel_size, done;
    IceTByte no_color[4];         /* where no colour is written */
    IceTByte *color_out = no_color;
    IceTByte *depth_out = NULL;
    IceTEnum image_depth;
    IceTByte background[16];
    IceTDecodeFunction decode;
    const IceTByte *runs;

    if (icetSparseImageIsLayered(compressed_image)) {
        icetDecompressLayered(compressed_image, offset, image, who);
        return;
    }
    if (!icetSparseImageUsable(compressed_image, who)) return;
    if (image.opaque_internals == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: null image.", who);
        return;
    }
    header = icetSparseImageHeaderConst(compressed_image);
    sparse_color = (IceTEnum)header[ICET_IMAGE_COLOR_FORMAT_INDEX];
    sparse_depth = (IceTEnum)header[ICET_IMAGE_DEPTH_FORMAT_INDEX];
    num_pixels = header[ICET_IMAGE_WIDTH_INDEX]*header[ICET_IMAGE_HEIGHT_INDEX];
    image_pixels = icetImageGetNumPixels(image);
    if (sparse_color != icetImageGetColorFormat(image)
        || (sparse_depth == ICET_IMAGE_DEPTH_FLOAT
            && icetImageGetDepthFormat(image) != ICET_IMAGE_DEPTH_FLOAT)) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: sparse image formats 0x%X/0x%X do not fit an"
                       " image of 0x%X/0x%X.", who, (unsigned)sparse_color,
                       (unsigned)sparse_depth,
                       (unsigned)icetImageGetColorFormat(image),
                       (unsigned)icetImageGetDepthFormat(image));
        return;
    }
    if (offset < 0 || offset > image_pixels
        || num_pixels > image_pixels - offset) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: %d pixels at offset %d do not fit in %d.", who,
                       (int)num_pixels, (int)offset, (int)image_pixels);
        return;
    }
    decode = icetDecoder(sparse_color, sparse_depth == ICET_IMAGE_DEPTH_FLOAT,
                         correct);

    if (sparse_color != ICET_IMAGE_COLOR_NONE) {
        color_out = (IceTByte *)icetImageGetColorVoid(image, &pixel_size);
        if (color_out == NULL) return;          /* read-only image */
        color_out += (size_t)offset*pixel_size;
    }
    image_depth = icetImageGetDepthFormat(image);
    if (image_depth == ICET_IMAGE_DEPTH_FLOAT) {
        depth_out = (IceTByte *)icetImageGetDepthVoid(image, &pixel_size);
        if (depth_out == NULL) return;
        depth_out += (size_t)offset*pixel_size;
    }
    if (decode == NULL) {
        /* Neither colour nor depth: nothing to write. */
        return;
    }

    icetReadBackground(sparse_color, correct, background);

    icetTimingCompressBegin();
    runs = icetSparseImageRunsConst(compressed_image);
    done = decode(runs,
                  (const IceTByte *)header
                      + header[ICET_IMAGE_ACTUAL_BUFFER_SIZE_INDEX],
                  num_pixels, color_out, depth_out, background);
    if (done < num_pixels) {
        /* Leave the rest as background so the image is fully defined; the
         * empty run list below decodes to exactly that. */
        const IceTSizeType colour_bytes = icetColorFormatBytes(sparse_color);
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: corrupt sparse image (runs end after %d of %d"
                       " pixels).", who, (int)done, (int)num_pixels);
        {
            IceTByte fill[8];
            icetStoreU32(fill, (IceTUInt)(num_pixels - done));
            icetStoreU32(fill + 4, 0);
            decode(fill, fill + 8, num_pixels - done,
                   color_out + (size_t)done*colour_bytes,
                   depth_out ? depth_out + (size_t)done*4 : NULL,
                   background);
        }
    }
    icetTimingCompressEnd();
}

/* Whole-image variants: the image takes the sparse image's dimensions
 * first (icetImageSetDimensions checks they fit its buffer). */
static void icetDecompressWhole(const IceTSparseImage compressed_image,
                                IceTImage image,
                                IceTBoolean correct,
                                const char *who)
{
    if (image.opaque_internals != NULL
        && !icetSparseImageIsNull(compressed_image)) {
        const IceTInt *h = icetSparseImageHeaderConst(compressed_image);
        icetImageSetDimensions(image, h[ICET_IMAGE_WIDTH_INDEX],
                               h[ICET_IMAGE_HEIGHT_INDEX]);
    }
    icetDecompressCommon(compressed_image, 0, image, correct, who);
}

/* ---- Public ------------------------------------------------------------- */

void
icetDecompressImage(const IceTSparseImage compressed_image,
                    IceTImage image)
{
    icetDecompressWhole(compressed_image, image, ICET_FALSE,
                        "icetDecompressImage");
}

void
icetDecompressSubImage(const IceTSparseImage compressed_image,
                       IceTSizeType offset,
                       IceTImage image)
{
    icetDecompressCommon(compressed_image, offset, image, ICET_FALSE,
                         "icetDecompressSubImage");
}

void icetDecompressImageCorrectBackground(
                                const IceTSparseImage compressed_image,
                                IceTImage image)
{
    icetDecompressWhole(compressed_image, image, ICET_TRUE,
                        "icetDecompressImageCorrectBackground");
}

void
icetDecompressSubImageCorrectBackground(
                                        const IceTSparseImage compressed_image,
                                        IceTSizeType offset,
                                        IceTImage image)
{
    icetDecompressCommon(compressed_image, offset, image, ICET_TRUE,
                         "icetDecompressSubImageCorrectBackground");
}
