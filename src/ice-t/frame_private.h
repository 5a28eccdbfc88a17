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

#endif /* ICET_FRAME_PRIVATE_H */
