/* IceTDevImage.h - images, sparse (active-pixel encoded) images, and the
 * operations strategies build on: compress, decompress, split, interlace,
 * composite.
 *
 * Byte formats.  Every image buffer starts with seven 32-bit IceTInt
 * header fields (28 bytes): magic, colour format, depth format, width,
 * height, the pixel count the buffer was made for, and the bytes used
 * (header included; -1 for images of pointers).
 *   - Image (magic 0x004D5000): width*height colour values, then
 *     width*height depth values.  RGBA_UBYTE 4 bytes a pixel, RGBA_FLOAT 16,
 *     RGB_FLOAT 12, DEPTH_FLOAT 4.  Rows bottom first, left to right.
 *   - Sparse image (magic 0x004D6000): runs of
 *       u32 inactive_count, u32 active_count, active_count pixel records
 *     covering exactly width*height pixels.  A record is the colour bytes
 *     then the depth bytes; BLEND mode stores colour only.  Example
 *     (Z_BUFFER, RGBA_UBYTE + DEPTH_FLOAT, depths 1, .5, .25, 1, .75):
 *       (1,2)[2 records] (1,1)[1 record] = 28 + 8+16 + 8+8 = 68 bytes.
 * A pixel is active when its depth < 1 (Z_BUFFER) or its alpha != 0
 * (BLEND).
 *
 * Blending.  Colours are premultiplied by alpha.  "front over back" is, per
 * channel, front + back*(1 - front.alpha).  For RGBA_UBYTE the product
 * back*(255 - front.alpha)/255 is rounded to nearest and the sum clamped to
 * 255, so it never wraps (upstream truncates and wraps): results may differ
 * from upstream's by 1 in the last bit per blend and are closer to exact.
 */

#ifndef ICET_DEV_IMAGE_H
#define ICET_DEV_IMAGE_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { IceTVoid *opaque_internals; } IceTSparseImage;

/* Callbacks of render layers that keep their own buffers. */
typedef void (*IceTGetRenderedBufferImage)(IceTImage target_image,
                                           IceTInt *rendered_viewport,
                                           IceTInt *target_viewport);
typedef IceTSparseImage (*IceTGetCompressedRenderedBufferImage)(
                                           IceTInt *rendered_viewport,
                                           IceTInt *target_viewport,
                                           IceTSizeType tile_width,
                                           IceTSizeType tile_height);

/* Which image of a composite is in front. */
#define ICET_SRC_ON_TOP  1
#define ICET_DEST_ON_TOP 0

/* One channel of "front over back" for bytes: round to nearest, clamp. */
static inline IceTUByte icetOverChannelUByte(IceTUInt front,
                                             IceTUInt back,
                                             IceTUInt front_alpha)
{
    IceTUInt v = front + (back*(255u - front_alpha) + 127u)/255u;
    return (IceTUByte)(v > 255u ? 255u : v);
}

/* dest = front over back, on RGBA arrays.  dest may alias either input. */
#define ICET_BLEND_UBYTE(front, back, dest)                                  \
    do {                                                                     \
        const IceTUInt icet_fa_ = (IceTUInt)(front)[3];                      \
        (dest)[0] = icetOverChannelUByte((front)[0], (back)[0], icet_fa_);   \
        (dest)[1] = icetOverChannelUByte((front)[1], (back)[1], icet_fa_);   \
        (dest)[2] = icetOverChannelUByte((front)[2], (back)[2], icet_fa_);   \
        (dest)[3] = icetOverChannelUByte(icet_fa_, (back)[3], icet_fa_);     \
    } while (0)
#define ICET_BLEND_FLOAT(front, back, dest)                                  \
    do {                                                                     \
        const IceTFloat icet_ia_ = 1.0f - (IceTFloat)(front)[3];             \
        (dest)[0] = (front)[0] + (back)[0]*icet_ia_;                         \
        (dest)[1] = (front)[1] + (back)[1]*icet_ia_;                         \
        (dest)[2] = (front)[2] + (back)[2]*icet_ia_;                         \
        (dest)[3] = (front)[3] + (back)[3]*icet_ia_;                         \
    } while (0)
/* dest = src over dest */
#define ICET_OVER_UBYTE(src, dest)  ICET_BLEND_UBYTE(src, dest, dest)
#define ICET_OVER_FLOAT(src, dest)  ICET_BLEND_FLOAT(src, dest, dest)
/* dest = dest over src */
#define ICET_UNDER_UBYTE(src, dest) ICET_BLEND_UBYTE(dest, src, dest)
#define ICET_UNDER_FLOAT(src, dest) ICET_BLEND_FLOAT(dest, src, dest)

/* ---- Images ---------------------------------------------------------- */

/* An image of width x height in the current formats, kept in state buffer
 * pname. */
ICET_EXPORT IceTImage icetGetStateBufferImage(IceTEnum pname,
                                              IceTSizeType width,
                                              IceTSizeType height);
/* The image last made in state buffer pname. */
ICET_EXPORT IceTImage icetRetrieveStateImage(IceTEnum pname);
ICET_EXPORT IceTSizeType icetImageBufferSize(IceTSizeType width,
                                             IceTSizeType height);
ICET_EXPORT IceTSizeType icetImageBufferSizeType(IceTEnum color_format,
                                                 IceTEnum depth_format,
                                                 IceTSizeType width,
                                                 IceTSizeType height);
ICET_EXPORT IceTImage icetImageAssignBuffer(IceTVoid *buffer,
                                            IceTSizeType width,
                                            IceTSizeType height);

/* Read-only images over caller buffers (icetCompositeImage). */
ICET_EXPORT IceTImage icetGetStatePointerImage(IceTEnum pname,
                                               IceTSizeType width,
                                               IceTSizeType height,
                                               const IceTVoid *color_buffer,
                                               const IceTVoid *depth_buffer);
ICET_EXPORT IceTSizeType icetImagePointerBufferSize(void);
ICET_EXPORT IceTImage icetImagePointerAssignBuffer(IceTVoid *buffer,
                                                   IceTSizeType width,
                                                   IceTSizeType height,
                                                   const IceTVoid *color_buf,
                                                   const IceTVoid *depth_buf);

/* Prepare an image to be returned to the user / taken as input. */
ICET_EXPORT void icetImageAdjustForOutput(IceTImage image);
ICET_EXPORT void icetImageAdjustForInput(IceTImage image);
/* Shrinks (or regrows up to the creation size) an image. */
ICET_EXPORT void icetImageSetDimensions(IceTImage image,
                                        IceTSizeType width,
                                        IceTSizeType height);
ICET_EXPORT IceTVoid *icetImageGetColorVoid(IceTImage image,
                                            IceTSizeType *pixel_size);
ICET_EXPORT const IceTVoid *icetImageGetColorConstVoid(
                                            const IceTImage image,
                                            IceTSizeType *pixel_size);
ICET_EXPORT IceTVoid *icetImageGetDepthVoid(IceTImage image,
                                            IceTSizeType *pixel_size);
ICET_EXPORT const IceTVoid *icetImageGetDepthConstVoid(
                                            const IceTImage image,
                                            IceTSizeType *pixel_size);
/* Same buffer (not same contents). */
ICET_EXPORT IceTBoolean icetImageEqual(const IceTImage image1,
                                       const IceTImage image2);
ICET_EXPORT void icetImageCopyPixels(const IceTImage in_image,
                                     IceTSizeType in_offset,
                                     IceTImage out_image,
                                     IceTSizeType out_offset,
                                     IceTSizeType num_pixels);
ICET_EXPORT void icetImageCopyRegion(const IceTImage in_image,
                                     const IceTInt *in_viewport,
                                     IceTImage out_image,
                                     const IceTInt *out_viewport);
ICET_EXPORT void icetImageClearAroundRegion(IceTImage image,
                                            const IceTInt *region);
ICET_EXPORT void icetImagePackageForSend(IceTImage image,
                                         IceTVoid **buffer,
                                         IceTSizeType *size);
ICET_EXPORT IceTImage icetImageUnpackageFromReceive(IceTVoid *buffer);

/* ---- Sparse images --------------------------------------------------- */

/* Upper bound of a sparse image's bytes. */
ICET_EXPORT IceTSizeType icetSparseImageBufferSize(IceTSizeType width,
                                                   IceTSizeType height);
ICET_EXPORT IceTSizeType icetSparseImageBufferSizeType(IceTEnum color_format,
                                                       IceTEnum depth_format,
                                                       IceTSizeType width,
                                                       IceTSizeType height);
ICET_EXPORT IceTSparseImage icetGetStateBufferSparseImage(IceTEnum pname,
                                                          IceTSizeType width,
                                                          IceTSizeType height);
/* A cleared sparse image (one inactive run) in buffer. */
ICET_EXPORT IceTSparseImage icetSparseImageAssignBuffer(IceTVoid *buffer,
                                                        IceTSizeType width,
                                                        IceTSizeType height);
ICET_EXPORT IceTSparseImage icetSparseImageNull(void);
ICET_EXPORT IceTBoolean icetSparseImageIsNull(const IceTSparseImage image);
ICET_EXPORT IceTEnum icetSparseImageGetColorFormat(const IceTSparseImage image);
ICET_EXPORT IceTEnum icetSparseImageGetDepthFormat(const IceTSparseImage image);
ICET_EXPORT IceTSizeType icetSparseImageGetWidth(const IceTSparseImage image);
ICET_EXPORT IceTSizeType icetSparseImageGetHeight(const IceTSparseImage image);
ICET_EXPORT IceTSizeType icetSparseImageGetNumPixels(
                                                const IceTSparseImage image);
/* Also clears the image. */
ICET_EXPORT void icetSparseImageSetDimensions(IceTSparseImage image,
                                              IceTSizeType width,
                                              IceTSizeType height);
/* Bytes used, header included. */
ICET_EXPORT IceTSizeType icetSparseImageGetCompressedBufferSize(
                                                const IceTSparseImage image);
ICET_EXPORT void icetSparseImagePackageForSend(IceTSparseImage image,
                                               IceTVoid **buffer,
                                               IceTSizeType *size);
/* Validates a received buffer; the null image if it is not a sparse image
 * (ICET_INVALID_VALUE). */
ICET_EXPORT IceTSparseImage icetSparseImageUnpackageFromReceive(
                                                IceTVoid *buffer);
ICET_EXPORT IceTBoolean icetSparseImageEqual(const IceTSparseImage image1,
                                             const IceTSparseImage image2);
/* out_image = pixels [in_offset, in_offset + num_pixels) of in_image. */
ICET_EXPORT void icetSparseImageCopyPixels(const IceTSparseImage in_image,
                                           IceTSizeType in_offset,
                                           IceTSizeType num_pixels,
                                           IceTSparseImage out_image);
/* Cuts in_image into num_partitions pieces, sized so that each can later be
 * cut into eventual_num_partitions/num_partitions equal parts. */
ICET_EXPORT void icetSparseImageSplit(const IceTSparseImage in_image,
                                      IceTSizeType in_image_offset,
                                      IceTInt num_partitions,
                                      IceTInt eventual_num_partitions,
                                      IceTSparseImage *out_images,
                                      IceTSizeType *offsets);
ICET_EXPORT IceTSizeType icetSparseImageSplitPartitionNumPixels(
                                      IceTSizeType input_num_pixels,
                                      IceTInt num_partitions,
                                      IceTInt eventual_num_partitions);
/* Reorders blocks of pixels so that later splits balance the work. */
ICET_EXPORT void icetSparseImageInterlace(const IceTSparseImage in_image,
                                          IceTInt eventual_num_partitions,
                                          IceTEnum scratch_state_buffer,
                                          IceTSparseImage out_image);
ICET_EXPORT IceTSizeType icetGetInterlaceOffset(
                                      IceTInt partition_index,
                                      IceTInt eventual_num_partitions,
                                      IceTSizeType original_image_size);

/* ---- Tile images (during a frame) -------------------------------------- */

/* The part of this rank's image that falls in tile `tile`: rendered with
 * the draw callback (ICET_PRE_RENDERED false) or read from the caller's
 * buffers of icetCompositeImage.  Only the contained viewport is read;
 * everything else is background.  icetGetTileImage writes a full image of
 * the tile's size; icetGetCompressedTileImage returns a sparse image in
 * ICET_SPARSE_TILE_BUFFER, valid until the next call.  Allowed while a
 * frame is being drawn, and after one drawn by icetDrawFrame (the callback
 * renders again); after icetCompositeImage, before any frame, or from
 * inside the draw callback it raises ICET_INVALID_OPERATION. */
ICET_EXPORT void icetGetTileImage(IceTInt tile, IceTImage image);
ICET_EXPORT IceTSparseImage icetGetCompressedTileImage(IceTInt tile);

/* ---- Clear, compress, decompress, composite --------------------------- */

/* Background colour (ICET_BACKGROUND_COLOR), depth 1. */
ICET_EXPORT void icetClearImage(IceTImage image);
ICET_EXPORT void icetClearSparseImage(IceTSparseImage image);

ICET_EXPORT void icetCompressImage(const IceTImage image,
                                   IceTSparseImage compressed_image);
ICET_EXPORT void icetCompressSubImage(const IceTImage image,
                                      IceTSizeType offset,
                                      IceTSizeType pixels,
                                      IceTSparseImage compressed_image);
/* Compresses source_viewport of source_image placed at target_viewport of
 * a width x height image; everything else is inactive. */
ICET_EXPORT void icetCompressImageRegion(const IceTImage source_image,
                                         IceTInt *source_viewport,
                                         IceTInt *target_viewport,
                                         IceTSizeType width,
                                         IceTSizeType height,
                                         IceTSparseImage compressed_image);
ICET_EXPORT void icetDecompressImage(const IceTSparseImage compressed_image,
                                     IceTImage image);
ICET_EXPORT void icetDecompressSubImage(const IceTSparseImage compressed_image,
                                        IceTSizeType offset,
                                        IceTImage image);
/* Decompress and blend the true background under the result. */
ICET_EXPORT void icetDecompressImageCorrectBackground(
                                        const IceTSparseImage compressed_image,
                                        IceTImage image);
ICET_EXPORT void icetDecompressSubImageCorrectBackground(
                                        const IceTSparseImage compressed_image,
                                        IceTSizeType offset,
                                        IceTImage image);

/* Z_BUFFER: a pixel wins only when strictly nearer, so ties keep the
 * destination here and the FRONT argument in the sparse-with-sparse
 * composite.  BLEND: front over back (srcOnTop says which is in front).
 * Formats must match (ICET_INVALID_VALUE). */
ICET_EXPORT void icetComposite(IceTImage destBuffer,
                               const IceTImage srcBuffer,
                               int srcOnTop);
ICET_EXPORT void icetCompressedComposite(IceTImage destBuffer,
                                         const IceTSparseImage srcBuffer,
                                         int srcOnTop);
ICET_EXPORT void icetCompressedSubComposite(IceTImage destBuffer,
                                            IceTSizeType offset,
                                            const IceTSparseImage srcBuffer,
                                            int srcOnTop);
ICET_EXPORT void icetCompressedCompressedComposite(
                                        const IceTSparseImage front_buffer,
                                        const IceTSparseImage back_buffer,
                                        IceTSparseImage dest_buffer);

/* Blends ICET_TRUE_BACKGROUND_COLOR under every pixel. */
ICET_EXPORT void icetImageCorrectBackground(IceTImage image);
/* Clears to ICET_TRUE_BACKGROUND_COLOR. */
ICET_EXPORT void icetClearImageTrueBackground(IceTImage image);

/* ---- Layered images (doc/layered.md) ----------------------------------
 * A layered image holds num_layers fragments per pixel (premultiplied
 * colour and depth); its sparse form stores per pixel the count of active
 * fragments.  Byte formats (bit 0 of the magic number marks them):
 *   - Layered image of pointers (magic 0x004D5101): the 28-byte header
 *     (bytes used -1), the IceTLayerCount at byte 28 padded to a
 *     multiple of the pointer size, then the colour and the depth pointer
 *     (on LP64 at bytes 36 and 44; 52 bytes in all).
 *   - Sparse layered image (magic 0x004D6001, depth format DEPTH_FLOAT,
 *     or DEPTH_FLOAT_INTERVAL whose fragments carry a float front and a
 *     float back depth after the colour): runs of
 *       u32 inactive_count, u32 active_count, u32 active_fragments,
 *     then per active pixel its IceTLayerCount n and n fragments (colour
 *     bytes, then the float depth), nothing padded.  Fragments are in the
 *     merge order: nearer depth first, equal depths by memcmp of their
 *     colour bytes, then -0 before +0.  A cleared image is the one run
 *     (width*height, 0, 0): 40 bytes.  Example (RGBA_UBYTE, 8-bit counts;
 *     pixels with 0, 2 and 1 fragments): (1,2,3) [1 + 2*8] [1 + 8]
 *     = 28 + 12 + 17 + 9 = 66 bytes; with intervals, fragments of 12
 *     bytes: 28 + 12 + 25 + 13 = 78.
 * The non-Alloc operations on sparse layered images write into buffers
 * the caller sized with icetSparseLayeredImageBufferSize* for at least the
 * input's layer count; the *Alloc ones size state buffers themselves. */
ICET_EXPORT IceTSizeType icetLayeredImageBufferSize(
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers);
ICET_EXPORT IceTSizeType icetLayeredImageBufferSizeType(
                                                IceTEnum color_format,
                                                IceTEnum depth_format,
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers);
ICET_EXPORT IceTImage icetGetStatePointerLayeredImage(
                                                IceTEnum pname,
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers,
                                                const IceTVoid *color_buffer,
                                                const IceTVoid *depth_buffer);
ICET_EXPORT IceTSizeType icetLayeredImagePointerBufferSize(void);
ICET_EXPORT IceTImage icetLayeredImagePointerAssignBuffer(
                                                IceTVoid *buffer,
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers,
                                                const IceTVoid *color_buffer,
                                                const IceTVoid *depth_buffer);
ICET_EXPORT IceTBoolean icetImageIsLayered(const IceTImage image);
ICET_EXPORT void icetImageSwap(IceTImage *image1, IceTImage *image2);

ICET_EXPORT IceTSizeType icetSparseLayeredImageBufferSize(
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers);
ICET_EXPORT IceTSizeType icetSparseLayeredImageBufferSizeType(
                                                IceTEnum color_format,
                                                IceTEnum depth_format,
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers);
ICET_EXPORT IceTSparseImage icetGetStateBufferSparseLayeredImage(
                                                IceTEnum pname,
                                                IceTSizeType width,
                                                IceTSizeType height,
                                                IceTLayerCount num_layers);
ICET_EXPORT IceTSparseImage icetSparseLayeredImageAssignBuffer(
                                                IceTVoid *buffer,
                                                IceTSizeType width,
                                                IceTSizeType height);
ICET_EXPORT IceTBoolean icetSparseImageIsLayered(
                                                const IceTSparseImage image);
ICET_EXPORT void icetSparseImageSwap(IceTSparseImage *image1,
                                     IceTSparseImage *image2);
/* As icetSparseImageSplit / Interlace / icetCompressedCompressedComposite,
 * classic or layered, with outputs in state buffers sized from the
 * inputs' used bytes.  Each result is made for its own pixel count (it
 * may be shrunk, and regrown up to that count).  A layered result's buffer
 * is sized from the inputs' bytes, not with
 * icetSparseLayeredImageBufferSize*, so it is no output buffer for the
 * non-Alloc operations. */
ICET_EXPORT void icetSparseImageSplitAlloc(
                                        const IceTSparseImage in_image,
                                        IceTSizeType in_image_offset,
                                        IceTInt num_partitions,
                                        IceTInt eventual_num_partitions,
                                        IceTEnum out_buffer_pname,
                                        IceTSparseImage *out_images,
                                        IceTSizeType *offsets);
ICET_EXPORT IceTSparseImage icetSparseImageInterlaceAlloc(
                                        const IceTSparseImage in_image,
                                        IceTInt eventual_num_partitions,
                                        IceTEnum scratch_state_buffer,
                                        IceTEnum out_buffer_pname);
ICET_EXPORT IceTSparseImage icetCompressedCompressedCompositeAlloc(
                                        const IceTSparseImage front_image,
                                        const IceTSparseImage back_image,
                                        IceTEnum dest_buffer_pname);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_IMAGE_H */
