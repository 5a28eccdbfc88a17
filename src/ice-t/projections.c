/* projections.c - mapping the global display onto tiles and windows, and
 * projecting the geometry bounds to find what a rank's geometry covers.
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevMatrix.h>
#include <IceTDevProjections.h>
#include <IceTDevState.h>

#include "frame_private.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

void icetGetViewportProject(IceTInt x, IceTInt y,
                            IceTSizeType width, IceTSizeType height,
                            IceTDouble *mat_out)
{
    IceTInt global[4] = { 0, 0, 0, 0 };

    if (mat_out == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "No matrix to write to.");
        return;
    }
    icetMatrixIdentity(mat_out);
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, global);
    if (width < 1 || height < 1 || global[2] < 1 || global[3] < 1) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Cannot project a %dx%d window of a %dx%d display.",
                       (int)width, (int)height, (int)global[2],
                       (int)global[3]);
        return;
    }
    /* Scale global NDC by gw/w, then move the window's corner to -1. */
    ICET_MATRIX(mat_out, 0, 0) = (IceTDouble)global[2]/width;
    ICET_MATRIX(mat_out, 0, 3) =
        ((IceTDouble)global[2] + 2.0*global[0] - 2.0*x - width)/width;
    ICET_MATRIX(mat_out, 1, 1) = (IceTDouble)global[3]/height;
    ICET_MATRIX(mat_out, 1, 3) =
        ((IceTDouble)global[3] + 2.0*global[1] - 2.0*y - height)/height;
}

void icetFrameRenderSize(IceTInt *width, IceTInt *height)
{
    IceTInt render_width = 0, render_height = 0;
    IceTInt widest = 0, tallest = 0;
    icetGetIntegerv(ICET_PHYSICAL_RENDER_WIDTH, &render_width);
    icetGetIntegerv(ICET_PHYSICAL_RENDER_HEIGHT, &render_height);
    icetGetIntegerv(ICET_TILE_MAX_WIDTH, &widest);
    icetGetIntegerv(ICET_TILE_MAX_HEIGHT, &tallest);
    /* A render size below the largest tile (which only warned) could not
     * hold the tile: render at least at tile size. */
    *width = render_width < widest ? widest : render_width;
    *height = render_height < tallest ? tallest : render_height;
}

void
icetProjectTile(IceTInt tile, IceTDouble *mat_out)
{
    IceTInt tile_count = 0;
    IceTInt render_width, render_height;
    const IceTInt *tile_viewport;

    if (mat_out == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "No matrix to write to.");
        return;
    }
    icetMatrixIdentity(mat_out);
    icetGetIntegerv(ICET_NUM_TILES, &tile_count);
    if (tile < 0 || tile >= tile_count) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Tile %d does not exist (%d tiles).",
                       (int)tile, (int)tile_count);
        return;
    }
    tile_viewport = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS)
                    + 4*(size_t)tile;
    icetFrameRenderSize(&render_width, &render_height);
    /* The tile in the lower left of a render-size window. */
    icetGetViewportProject(tile_viewport[0], tile_viewport[1],
                           render_width, render_height, mat_out);
}

void
icetIntersectViewports(const IceTInt *src_viewport1,
                       const IceTInt *src_viewport2,
                       IceTInt *dest_viewport)
{
    IceTInt64 x0, y0, x1, y1, right2, top2;

    if (src_viewport1 == NULL || src_viewport2 == NULL
        || dest_viewport == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "NULL viewport.");
        return;
    }
    x0 = src_viewport1[0] > src_viewport2[0] ? src_viewport1[0]
                                             : src_viewport2[0];
    y0 = src_viewport1[1] > src_viewport2[1] ? src_viewport1[1]
                                             : src_viewport2[1];
    x1 = (IceTInt64)src_viewport1[0] + src_viewport1[2];
    right2 = (IceTInt64)src_viewport2[0] + src_viewport2[2];
    if (right2 < x1) x1 = right2;
    y1 = (IceTInt64)src_viewport1[1] + src_viewport1[3];
    top2 = (IceTInt64)src_viewport2[1] + src_viewport2[3];
    if (top2 < y1) y1 = top2;
    dest_viewport[0] = (IceTInt)x0;
    dest_viewport[1] = (IceTInt)y0;
    dest_viewport[2] = (IceTInt)(x1 > x0 ? x1 - x0 : 0);
    dest_viewport[3] = (IceTInt)(y1 > y0 ? y1 - y0 : 0);
}

/* ---- Bounds projection -------------------------------------------------- */

/* Extent of the projected bounds in global NDC. */
typedef struct {
    IceTBoolean any;          /* some point is in front of the near plane */
    IceTBoolean everything;   /* cannot tell: assume the whole display */
    IceTDouble min[3], max[3];
} ndc_extent;

static void extent_add(ndc_extent *e, const IceTDouble *clip)
{
    IceTDouble ndc[3];
    int i;
    /* In front of the near plane w > 0 for any sane projection; if not,
     * culling on this point could drop visible geometry. */
    if (!(clip[3] > 0.0)) {
        e->everything = ICET_TRUE;
        return;
    }
    for (i = 0; i < 3; i++) {
        ndc[i] = clip[i]/clip[3];
        if (isnan(ndc[i])) {
            e->everything = ICET_TRUE;
            return;
        }
    }
    for (i = 0; i < 3; i++) {
        if (!e->any || ndc[i] < e->min[i]) e->min[i] = ndc[i];
        if (!e->any || ndc[i] > e->max[i]) e->max[i] = ndc[i];
    }
    e->any = ICET_TRUE;
}

/* Signed distance to the near plane (z = -w in clip space); >= 0 in
 * front. */
static IceTDouble near_distance(const IceTDouble *clip)
{
    return clip[2] + clip[3];
}

/* Clips the convex hull of the points against the near plane: the hull's
 * part in front is the hull of the points in front and of the crossings
 * of every segment from a point behind to a point in front. */
static void project_points(const IceTDouble *clip, IceTInt count,
                           ndc_extent *e)
{
    IceTInt i, j;
    e->any = ICET_FALSE;
    e->everything = ICET_FALSE;
    for (i = 0; i < count && !e->everything; i++) {
        const IceTDouble *p = clip + 4*i;
        IceTDouble dp = near_distance(p);
        if (dp >= 0.0) {
            extent_add(e, p);
            continue;
        }
        for (j = 0; j < count && !e->everything; j++) {
            const IceTDouble *q = clip + 4*j;
            IceTDouble dq = near_distance(q);
            IceTDouble t, crossing[4];
            int k;
            if (!(dq >= 0.0)) continue;
            t = dp/(dp - dq);
            for (k = 0; k < 4; k++) crossing[k] = p[k] + t*(q[k] - p[k]);
            extent_add(e, crossing);
        }
    }
}

/* NDC coordinate to global pixels, clamped to the display so huge
 * values stay integers (a box beyond an edge collapses onto it). */
static IceTDouble ndc_to_pixel(IceTDouble ndc, IceTInt origin,
                               IceTInt size)
{
    IceTDouble pixel = (ndc + 1.0)*0.5*size + origin;
    IceTDouble lo = (IceTDouble)origin;
    IceTDouble hi = (IceTDouble)origin + size;
    return pixel < lo ? lo : (pixel > hi ? hi : pixel);
}

static IceTInt get_int(IceTEnum pname)
{
    IceTInt value = 0;
    icetGetIntegerv(pname, &value);
    return value;
}

/* Sets the contained tiles (count, list, mask) for a contained viewport
 * and depth range.  Returns 0 if out of memory. */
static int find_contained_tiles(const IceTInt *contained,
                                IceTDouble near_depth, IceTDouble far_depth)
{
    IceTInt num_tiles = get_int(ICET_NUM_TILES);
    IceTInt hits = 0;
    const IceTInt *tiles = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    IceTInt *list;
    IceTBoolean *mask;
    IceTInt i;

    list = icetGetStateBuffer(ICET_CONTAINED_LIST_BUF,
                    (IceTSizeType)(sizeof(IceTInt)*((size_t)num_tiles + 1)));
    mask = icetGetStateBuffer(ICET_CONTAINED_MASK_BUF,
                    (IceTSizeType)(sizeof(IceTBoolean)*((size_t)num_tiles + 1)));
    if (list == NULL || mask == NULL) return 0;
    for (i = 0; i < num_tiles; i++) {
        const IceTInt *t = tiles + 4*i;
        IceTBoolean hit = contained[2] > 0 && contained[3] > 0
            && near_depth <= 1.0 && far_depth >= -1.0
            && (IceTInt64)contained[0] < (IceTInt64)t[0] + t[2]
            && (IceTInt64)t[0] < (IceTInt64)contained[0] + contained[2]
            && (IceTInt64)contained[1] < (IceTInt64)t[1] + t[3]
            && (IceTInt64)t[1] < (IceTInt64)contained[1] + contained[3];
        mask[i] = hit;
        if (hit) list[hits++] = i;
    }
    icetStateSetInteger(ICET_NUM_CONTAINED_TILES, hits);
    icetStateSetIntegerv(ICET_CONTAINED_TILES_LIST, hits, list);
    icetStateSetBooleanv(ICET_CONTAINED_TILES_MASK, num_tiles, mask);
    return 1;
}

/* The ranks of a data replication group hold the same geometry, so each
 * renders only its share: with at least as many contained tiles as
 * members, a run of whole tiles each; otherwise a strip of the region
 * (contained viewport within the contained tiles), cut across its longer
 * side.  A member left without pixels contains nothing. */
static void share_with_replicas(IceTInt *contained, IceTDouble near_depth,
                                IceTDouble far_depth)
{
    const IceTInt *group = icetUnsafeStateGetInteger(
                                                ICET_DATA_REPLICATION_GROUP);
    const IceTInt *tiles = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
    IceTInt group_size = get_int(ICET_DATA_REPLICATION_GROUP_SIZE);
    IceTInt num_contained = get_int(ICET_NUM_CONTAINED_TILES);
    IceTInt num_tiles = get_int(ICET_NUM_TILES);
    IceTInt rank = get_int(ICET_RANK);
    IceTInt member = -1;
    IceTInt i;

    for (i = 0; i < group_size; i++) {
        if (group[i] == rank) member = i;
    }
    if (member < 0 || num_contained < 1) return;

    if (num_contained >= group_size) {
        const IceTInt *list = icetUnsafeStateGetInteger(
                                                ICET_CONTAINED_TILES_LIST);
        IceTInt first = (IceTInt)((IceTInt64)member*num_contained/group_size);
        IceTInt end = (IceTInt)((IceTInt64)(member + 1)*num_contained
                                /group_size);
        IceTInt *mine = icetGetStateBuffer(ICET_DATA_REP_GROUP_BUF,
                    (IceTSizeType)(sizeof(IceTInt)*((size_t)num_tiles + 1)));
        IceTBoolean *mask = icetGetStateBuffer(ICET_CONTAINED_MASK_BUF,
                    (IceTSizeType)(sizeof(IceTBoolean)*((size_t)num_tiles + 1)));
        if (mine == NULL || mask == NULL) return;
        for (i = 0; i < num_tiles; i++) mask[i] = ICET_FALSE;
        for (i = first; i < end; i++) {
            mine[i - first] = list[i];
            mask[list[i]] = ICET_TRUE;
        }
        icetStateSetInteger(ICET_NUM_CONTAINED_TILES, end - first);
        icetStateSetIntegerv(ICET_CONTAINED_TILES_LIST, end - first, mine);
        icetStateSetBooleanv(ICET_CONTAINED_TILES_MASK, num_tiles, mask);
    } else {
        const IceTInt *list = icetUnsafeStateGetInteger(
                                                ICET_CONTAINED_TILES_LIST);
        IceTInt64 x0 = INT64_MAX, y0 = INT64_MAX, x1 = INT64_MIN,
                  y1 = INT64_MIN;
        IceTInt box[4], region[4];
        for (i = 0; i < num_contained; i++) {
            const IceTInt *t = tiles + 4*list[i];
            if (t[0] < x0) x0 = t[0];
            if (t[1] < y0) y0 = t[1];
            if ((IceTInt64)t[0] + t[2] > x1) x1 = (IceTInt64)t[0] + t[2];
            if ((IceTInt64)t[1] + t[3] > y1) y1 = (IceTInt64)t[1] + t[3];
        }
        box[0] = (IceTInt)x0;
        box[1] = (IceTInt)y0;
        box[2] = (IceTInt)(x1 - x0);
        box[3] = (IceTInt)(y1 - y0);
        icetIntersectViewports(contained, box, region);
        if (region[2] >= region[3]) {
            IceTInt lo = (IceTInt)((IceTInt64)member*region[2]/group_size);
            IceTInt hi = (IceTInt)((IceTInt64)(member + 1)*region[2]
                                   /group_size);
            region[0] += lo;
            region[2] = hi - lo;
        } else {
            IceTInt lo = (IceTInt)((IceTInt64)member*region[3]/group_size);
            IceTInt hi = (IceTInt)((IceTInt64)(member + 1)*region[3]
                                   /group_size);
            region[1] += lo;
            region[3] = hi - lo;
        }
        for (i = 0; i < 4; i++) contained[i] = region[i];
        find_contained_tiles(contained, near_depth, far_depth);
    }
    if (get_int(ICET_NUM_CONTAINED_TILES) == 0) {
        contained[0] = -10000;
        contained[1] = -10000;
        contained[2] = 0;
        contained[3] = 0;
    }
}

void icetFrameProjectBounds(const IceTInt *valid_viewport)
{
    IceTInt global[4] = { 0, 0, 0, 0 };
    IceTInt num_verts = 0;
    IceTInt contained[4];
    IceTDouble near_depth = -1.0, far_depth = 1.0;
    IceTInt i;

    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, global);
    icetGetIntegerv(ICET_NUM_BOUNDING_VERTS, &num_verts);
    for (i = 0; i < 4; i++) contained[i] = global[i];

    if (num_verts > 0) {
        const IceTDouble *bounds = icetUnsafeStateGetDouble(
                                                    ICET_GEOMETRY_BOUNDS);
        IceTDouble *clip = icetGetStateBuffer(ICET_TRANSFORMED_BOUNDS,
                       (IceTSizeType)(4*sizeof(IceTDouble)*(size_t)num_verts));
        IceTDouble transform[16];
        ndc_extent extent;
        if (bounds == NULL || clip == NULL) return;
        icetMatrixMultiply(transform,
                           icetUnsafeStateGetDouble(ICET_PROJECTION_MATRIX),
                           icetUnsafeStateGetDouble(ICET_MODELVIEW_MATRIX));
        for (i = 0; i < num_verts; i++) {
            IceTDouble v[4];
            v[0] = bounds[3*i];
            v[1] = bounds[3*i + 1];
            v[2] = bounds[3*i + 2];
            v[3] = 1.0;
            icetMatrixVectorMultiply(clip + 4*i, transform, v);
        }
        project_points(clip, num_verts, &extent);
        if (extent.everything) {
            /* keep the whole display and depth range */
        } else if (!extent.any) {
            /* Everything is behind the viewer. */
            contained[2] = 0;
            contained[3] = 0;
            near_depth = 1.0;
            far_depth = 1.0;
        } else {
            IceTDouble x0 = floor(ndc_to_pixel(extent.min[0], global[0],
                                               global[2]));
            IceTDouble x1 = ceil(ndc_to_pixel(extent.max[0], global[0],
                                              global[2]));
            IceTDouble y0 = floor(ndc_to_pixel(extent.min[1], global[1],
                                               global[3]));
            IceTDouble y1 = ceil(ndc_to_pixel(extent.max[1], global[1],
                                              global[3]));
            IceTInt box[4];
            box[0] = (IceTInt)x0;
            box[1] = (IceTInt)y0;
            box[2] = (IceTInt)(x1 - x0);
            box[3] = (IceTInt)(y1 - y0);
            icetIntersectViewports(box, global, contained);
            near_depth = extent.min[2];
            far_depth = extent.max[2];
        }
    }
    if (valid_viewport != NULL) {
        icetIntersectViewports(contained, valid_viewport, contained);
    }

    icetStateSetDouble(ICET_NEAR_DEPTH, near_depth);
    icetStateSetDouble(ICET_FAR_DEPTH, far_depth);
    if (!find_contained_tiles(contained, near_depth, far_depth)) return;
    if (get_int(ICET_DATA_REPLICATION_GROUP_SIZE) > 1) {
        share_with_replicas(contained, near_depth, far_depth);
    }
    icetStateSetIntegerv(ICET_CONTAINED_VIEWPORT, 4, contained);
}
