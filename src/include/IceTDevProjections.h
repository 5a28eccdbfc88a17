/* IceTDevProjections.h - matrices that map the global display onto a tile
 * or any window of it, and viewport arithmetic.
 *
 * Viewports are x, y, width, height in pixels of the global logical
 * display (y up).  "Global NDC" is the normalized device space of the
 * whole global viewport (ICET_GLOBAL_VIEWPORT): -1..1 across it.
 */

#ifndef ICET_DEV_PROJECTIONS_H
#define ICET_DEV_PROJECTIONS_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The matrix to left-multiply a projection with so that tile `tile` is
 * rendered into the lower left of an image of the physical render size
 * (ICET_PHYSICAL_RENDER_WIDTH/HEIGHT).  A bad tile index raises
 * ICET_INVALID_VALUE and gives the identity. */
ICET_EXPORT void icetProjectTile(IceTInt tile, IceTDouble *mat_out);

/* The matrix mapping global NDC onto the NDC of the window (x, y, width,
 * height) of the global display: x' = x*gw/w + (gw + 2gx - 2x - w)/w, the
 * same for y with heights, z and w unchanged.  A width or height below 1
 * raises ICET_INVALID_VALUE and gives the identity. */
ICET_EXPORT void icetGetViewportProject(IceTInt x, IceTInt y,
                                        IceTSizeType width,
                                        IceTSizeType height,
                                        IceTDouble *mat_out);

/* dest = the intersection of two viewports; width and height 0 (at the
 * larger corner) when they do not overlap.  dest may alias either. */
ICET_EXPORT void icetIntersectViewports(const IceTInt *src_viewport1,
                                        const IceTInt *src_viewport2,
                                        IceTInt *dest_viewport);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_PROJECTIONS_H */
