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

/* The image of the caller's buffers for icetCompositeImage; a layered
 * pointer image while icetCompositeLayeredImage runs (frame_layered.c). */
IceTImage icetFrameCallerBuffers(IceTSizeType width,
                                 IceTSizeType height,
                                 const IceTVoid *color_buffer,
                                 const IceTVoid *depth_buffer);
/* The layer count of this frame's layered buffers, or -1 when the frame
 * composites classic images (or layered ones in Z_BUFFER mode, which go
 * through the classic path as their front-most fragments). */
IceTSizeType icetFrameLayeredSparseLayers(void);

/* The layered draw callback, or NULL when none is set. */
IceTLayeredDrawCallbackType icetFrameLayeredCallback(void);
/* Whether icetDrawFrame may draw: with a layered callback, the formats
 * and strategy must take layered images (else ICET_INVALID_OPERATION). */
IceTBoolean icetFrameLayeredDrawAllowed(void);
/* Around a frame of icetDrawFrame: with a layered callback, overflow is
 * reset first and reported to every rank at the end (collective). */
void icetFrameLayeredDrawBegin(void);
void icetFrameLayeredDrawEnd(void);

#endif /* ICET_FRAME_PRIVATE_H */
