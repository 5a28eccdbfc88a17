/* frame_private.h - what the frame code (draw.c, frame.c, projections.c,
 * tile_image.c) and the multi-tile strategies share.  Not installed.
 */

#ifndef ICET_FRAME_PRIVATE_H
#define ICET_FRAME_PRIVATE_H

#include <IceT.h>
#include <IceTDevImage.h>

/* The size of the image the draw callback renders into: the physical
 * render size, raised to the largest tile if it was set smaller. */
void icetFrameRenderSize(IceTInt *width, IceTInt *height);

/* Projects ICET_GEOMETRY_BOUNDS with this frame's matrices and sets
 * ICET_CONTAINED_VIEWPORT, ICET_NEAR_DEPTH, ICET_FAR_DEPTH and the
 * contained tiles (count, list, mask).  valid_viewport (global display
 * coordinates, may be NULL) further limits the contained viewport.  In a
 * data replication group each member keeps only its share: a run of the
 * contained tiles, or a strip of the region. */
void icetFrameProjectBounds(const IceTInt *valid_viewport);

/* The caller's buffers of a frame: classic (layers -1) or layered, with
 * their layer count (0: this rank has no fragments; the buffers may then
 * be NULL). */
typedef struct {
    const IceTVoid *color;
    const IceTVoid *depth;
    IceTInt layers;
} IceTFrameBuffers;

/* The frame of icetCompositeImage and icetCompositeLayeredImage, after the
 * latter's own collective checks: checks the buffers and the valid-pixels
 * viewport (agreed by every rank), then composites.  who names the public
 * call in errors. */
IceTImage icetFrameComposite(const IceTFrameBuffers *buffers,
                             const IceTInt *valid_pixels_viewport,
                             const IceTDouble *projection_matrix,
                             const IceTDouble *modelview_matrix,
                             const IceTFloat *background_color,
                             const char *who);

/* ---- Tiles (tile_image.c) ---------------------------------------------- */

/* The layer count of the sparse images this frame's tiles give: the
 * caller's layered buffers, or what a layered draw callback drew (0 before
 * it drew); -1 when they are classic (also layered buffers in Z_BUFFER
 * mode, which composite as their front-most fragments). */
IceTSizeType icetTileSparseLayers(void);

/* The layered draw callback, or NULL when none is set. */
IceTLayeredDrawCallbackType icetTileLayeredCallback(void);
/* Whether icetDrawFrame may draw: with a layered callback, the formats
 * and strategy must take layered images (else ICET_INVALID_OPERATION). */
IceTBoolean icetFrameLayeredDrawAllowed(void);
/* Around a frame of icetDrawFrame: with a layered callback, overflow is
 * reset first and reported to every rank at the end (collective). */
void icetFrameLayeredDrawBegin(void);
void icetFrameLayeredDrawEnd(void);

/* icetGetCompressedTileImage encoded straight into the parts of the cut
 * icetSplitPartRanges describes (num_parts parts for eventual_parts, or
 * interlaced): parts[t] (sizes[t] x 1, in slots of state buffer
 * parts_pname) holds the tile's pixels from offsets[t] on, as a split of
 * the whole encoding would.  sizes is the caller's scratch of num_parts.
 * Returns a cleared sparse image of the tile (of the frame's kind) in
 * ICET_SPARSE_TILE_BUFFER, standing for the whole, or the null image
 * after an error (raised). */
IceTSparseImage icetGetCompressedTileImageParts(IceTInt tile,
                                                IceTInt num_parts,
                                                IceTInt eventual_parts,
                                                IceTBoolean interlace,
                                                IceTEnum parts_pname,
                                                IceTSparseImage *parts,
                                                IceTSizeType *offsets,
                                                IceTSizeType *sizes);

#endif /* ICET_FRAME_PRIVATE_H */
