/* bh_scene.c - the scene of the frame behaviour tests (see bh_scene.h). */

#include "bh_scene.h"

#include "harness.h"
#include "refcheck.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevMatrix.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bh_scene *current = NULL;

const IceTEnum bh_strategies[5] = {
    ICET_STRATEGY_DIRECT, ICET_STRATEGY_SEQUENTIAL, ICET_STRATEGY_SPLIT,
    ICET_STRATEGY_REDUCE, ICET_STRATEGY_VTREE
};
const char *bh_strategy_name(IceTEnum strategy)
{
    switch (strategy) {
    case ICET_STRATEGY_DIRECT:     return "direct";
    case ICET_STRATEGY_SEQUENTIAL: return "sequential";
    case ICET_STRATEGY_SPLIT:      return "split";
    case ICET_STRATEGY_REDUCE:     return "reduce";
    case ICET_STRATEGY_VTREE:      return "vtree";
    default:                       return "?";
    }
}

int bh_strategy_available(IceTEnum strategy)
{
    static unsigned noted = 0;
    unsigned bit = 1u << (strategy & 7u);
    if (icetStrategyValid(strategy)) return 1;
    if (th_rank() == 0 && !(noted & bit)) {
        printf("note: strategy %s not available; skipped\n",
               bh_strategy_name(strategy));
        fflush(stdout);
    }
    noted |= bit;
    return 0;
}

int bh_my_tile(int *viewport)
{
    IceTInt tile = -1;
    icetGetIntegerv(ICET_TILE_DISPLAYED, &tile);
    if (tile >= 0 && viewport != NULL) {
        const IceTInt *v = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS);
        int i;
        for (i = 0; i < 4; i++) viewport[i] = v[4*tile + i];
    }
    return tile;
}

int bh_scene_init(bh_scene *s, int nranks)
{
    int r;
    memset(s, 0, sizeof(*s));
    s->nranks = nranks;
    s->geom = calloc((size_t)nranks, sizeof(*s->geom));
    s->poly = calloc((size_t)nranks, sizeof(*s->poly));
    if (s->geom == NULL || s->poly == NULL) {
        bh_scene_free(s);
        return 0;
    }
    for (r = 0; r < nranks; r++) s->geom[r].leader = r;
    icetMatrixIdentity(s->projection);
    icetMatrixIdentity(s->modelview);
    s->garbage = 1;
    return 1;
}

void bh_scene_free(bh_scene *s)
{
    if (current == s) current = NULL;
    free(s->geom);
    free(s->poly);
    s->geom = NULL;
    s->poly = NULL;
}

void bh_pixel_projection(bh_scene *s)
{
    IceTInt g[4] = { 0, 0, 0, 0 };
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, g);
    icetMatrixOrtho(g[0], (double)g[0] + g[2], g[1], (double)g[1] + g[3],
                    -1000.0, 1000.0, s->projection);
    icetMatrixIdentity(s->modelview);
}

void bh_set_rect(bh_scene *s, int r, double x0, double y0, double x1,
                 double y1, double z)
{
    bh_geometry *g = &s->geom[r];
    g->num_quads = 1;
    g->quad[0][0][0] = x0; g->quad[0][0][1] = y0;
    g->quad[0][1][0] = x1; g->quad[0][1][1] = y0;
    g->quad[0][2][0] = x1; g->quad[0][2][1] = y1;
    g->quad[0][3][0] = x0; g->quad[0][3][1] = y1;
    g->quad[0][0][2] = g->quad[0][1][2] = g->quad[0][2][2]
                     = g->quad[0][3][2] = z;
    g->has_bounds = 1;
    g->box[0] = x0; g->box[1] = x1;
    g->box[2] = y0; g->box[3] = y1;
    g->box[4] = z;  g->box[5] = z;
}

void bh_default_look(bh_scene *s, int r, int blend)
{
    bh_geometry *g = &s->geom[r];
    double a = blend ? 0.5 : 1.0;
    /* Channels k/255 times alpha; exact in float for alpha 0.5. */
    g->color[0] = a*(double)((40*r + 60) % 256)/255.0;
    g->color[1] = a*(double)((90*r + 200) % 256)/255.0;
    g->color[2] = a*(double)((170*r + 30) % 256)/255.0;
    g->color[3] = a;
    g->depth = 0.95 - 0.9*(r + 0.5)/s->nranks;
}

void bh_scene_project(bh_scene *s)
{
    IceTInt g[4] = { 0, 0, 0, 0 };
    IceTDouble transform[16];
    int r, q, k;
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, g);
    for (k = 0; k < 4; k++) s->global[k] = g[k];
    icetMatrixMultiply(transform, s->projection, s->modelview);
    if (!icetMatrixInverse(s->projection, s->inverse_projection)) {
        icetMatrixIdentity(s->inverse_projection);
    }
    for (r = 0; r < s->nranks; r++) {
        const bh_geometry *geom = &s->geom[r];
        for (q = 0; q < geom->num_quads; q++) {
            for (k = 0; k < 4; k++) {
                IceTDouble v[4], c[4];
                v[0] = geom->quad[q][k][0];
                v[1] = geom->quad[q][k][1];
                v[2] = geom->quad[q][k][2];
                v[3] = 1.0;
                icetMatrixVectorMultiply(c, transform, v);
                /* Tests keep quads in front of the viewer (w > 0). */
                s->poly[r][q][k][0] = (c[0]/c[3] + 1.0)*0.5*g[2] + g[0];
                s->poly[r][q][k][1] = (c[1]/c[3] + 1.0)*0.5*g[3] + g[1];
            }
        }
    }
}

void bh_scene_use(bh_scene *s)
{
    const bh_geometry *g = &s->geom[th_rank()];
    current = s;
    if (g->has_bounds) {
        icetBoundingBoxd(g->box[0], g->box[1], g->box[2], g->box[3],
                         g->box[4], g->box[5]);
    } else {
        icetBoundingVertices(3, ICET_DOUBLE, 0, 0, NULL);
    }
}

void bh_scene_reset_calls(bh_scene *s)
{
    s->calls = 0;
    s->bad_calls = 0;
    s->empty_readbacks = 0;
    s->readback_pixels = 0;
}

static int inside_quad(const double (*p)[2], double x, double y)
{
    int k, pos = 0, neg = 0;
    for (k = 0; k < 4; k++) {
        const double *a = p[k], *b = p[(k + 1) % 4];
        double cross = (b[0] - a[0])*(y - a[1]) - (b[1] - a[1])*(x - a[0]);
        if (cross > 0.0) pos++;
        if (cross < 0.0) neg++;
    }
    /* Centres on an edge count as inside; degenerate quads cover none. */
    return (pos == 0 || neg == 0) && (pos + neg) > 0;
}

int bh_covered(const bh_scene *s, int r, int x, int y)
{
    const bh_geometry *g = &s->geom[r];
    if (g->clipped && (x < g->clip[0] || x >= g->clip[0] + g->clip[2]
                       || y < g->clip[1] || y >= g->clip[1] + g->clip[3])) {
        return 0;
    }
    return bh_drawn(s, r, x, y);
}

int bh_drawn(const bh_scene *s, int r, int x, int y)
{
    const bh_geometry *g = &s->geom[r];
    int q;
    for (q = 0; q < g->num_quads; q++) {
        if (inside_quad((const double (*)[2])s->poly[r][q], x + 0.5,
                        y + 0.5)) {
            return 1;
        }
    }
    return 0;
}

static void store_pixel(IceTImage image, IceTSizeType p, const double *c,
                        double depth)
{
    IceTEnum cf = icetImageGetColorFormat(image);
    IceTEnum df = icetImageGetDepthFormat(image);
    int k;
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        IceTUByte *px = icetImageGetColorub(image) + 4*p;
        for (k = 0; k < 4; k++) px[k] = ref_to_ubyte(c[k]);
    } else if (cf == ICET_IMAGE_COLOR_RGBA_FLOAT) {
        IceTFloat *px = icetImageGetColorf(image) + 4*p;
        for (k = 0; k < 4; k++) px[k] = (IceTFloat)c[k];
    } else if (cf == ICET_IMAGE_COLOR_RGB_FLOAT) {
        IceTFloat *px = icetImageGetColorf(image) + 3*p;
        for (k = 0; k < 3; k++) px[k] = (IceTFloat)c[k];
    }
    if (df == ICET_IMAGE_DEPTH_FLOAT) {
        icetImageGetDepthf(image)[p] = (IceTFloat)depth;
    }
}

void bh_draw(const IceTDouble *projection, const IceTDouble *modelview,
             const IceTFloat *background, const IceTInt *readback,
             IceTImage result)
{
    static const double garbage[4] = { 1.0, 0.0, 1.0, 1.0 };
    bh_scene *s = current;
    int rank = th_rank();
    IceTSizeType w = icetImageGetWidth(result);
    IceTSizeType h = icetImageGetHeight(result);
    IceTDouble window[16];
    double bg[4];
    int x, y, k;

    if (s == NULL) return;
    s->calls++;
    if (memcmp(modelview, s->modelview, sizeof(s->modelview)) != 0
        || readback[0] < 0 || readback[1] < 0 || readback[2] < 0
        || readback[3] < 0 || readback[0] + readback[2] > w
        || readback[1] + readback[3] > h) {
        s->bad_calls++;
        return;
    }
    if (readback[2] == 0 || readback[3] == 0) s->empty_readbacks++;
    s->readback_pixels += (long long)readback[2]*readback[3];
    for (k = 0; k < 4; k++) bg[k] = background[k];
    /* What IceT put in front of the projection: global NDC to this
     * window's NDC, a scale and shift in x and y. */
    icetMatrixMultiply(window, projection, s->inverse_projection);

    for (y = 0; y < h; y++) {
        double wy = 2.0*(y + 0.5)/h - 1.0;
        double gy = (wy - ICET_MATRIX(window, 1, 3))/ICET_MATRIX(window, 1, 1);
        int py = (int)lround((gy + 1.0)*0.5*s->global[3] + s->global[1]
                             - 0.5);
        for (x = 0; x < w; x++) {
            IceTSizeType p = (IceTSizeType)y*w + x;
            double wx, gx;
            int px;
            if (x < readback[0] || x >= readback[0] + readback[2]
                || y < readback[1] || y >= readback[1] + readback[3]) {
                if (s->garbage) store_pixel(result, p, garbage, 0.0);
                continue;
            }
            wx = 2.0*(x + 0.5)/w - 1.0;
            gx = (wx - ICET_MATRIX(window, 0, 3))/ICET_MATRIX(window, 0, 0);
            px = (int)lround((gx + 1.0)*0.5*s->global[2] + s->global[0]
                             - 0.5);
            if (bh_drawn(s, rank, px, py)) {
                store_pixel(result, p, s->geom[rank].color,
                            s->geom[rank].depth);
            } else {
                store_pixel(result, p, bg, 1.0);
            }
        }
    }
}

int bh_expected(const bh_scene *s, const bh_expect *e, const int *tile,
                ref_image *out, unsigned char *ambiguous)
{
    int x, y, k, r;
    int *order = malloc(sizeof(int)*(size_t)s->nranks);
    if (order == NULL || !ref_image_init(out, tile[2], tile[3])) {
        free(order);
        return 0;
    }
    for (k = 0; k < s->nranks; k++) order[k] = e->order ? e->order[k] : k;
    for (y = 0; y < tile[3]; y++) {
        for (x = 0; x < tile[2]; x++) {
            int p = y*tile[2] + x;
            double acc[4] = { 0.0, 0.0, 0.0, 0.0 };
            double depth = 1.0;
            int covers = 0;
            for (k = 0; k < s->nranks; k++) {
                r = order[k];
                /* A replication group draws its geometry once. */
                if (s->geom[r].leader != r) continue;
                if (!bh_covered(s, r, tile[0] + x, tile[1] + y)) continue;
                covers++;
                if (e->mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
                    if (s->geom[r].depth < depth) {
                        depth = s->geom[r].depth;
                        memcpy(acc, s->geom[r].color, sizeof(acc));
                    }
                } else {
                    ref_over(acc, s->geom[r].color, acc);
                }
            }
            if (e->mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
                if (covers == 0) memcpy(acc, e->bg, sizeof(acc));
            } else if (e->correct) {
                ref_over(acc, e->bg, acc);
            }
            memcpy(out->color + 4*p, acc, sizeof(acc));
            out->depth[p] = depth;
            if (ambiguous != NULL) {
                ambiguous[p] = e->mode == ICET_COMPOSITE_MODE_BLEND
                               && !e->ordered && covers > 1;
            }
        }
    }
    free(order);
    return 1;
}

int bh_check_image(const bh_scene *s, const bh_expect *e, const int *tile,
                   IceTImage image, const char *what)
{
    return bh_check_slice(s, e, tile, image, 0, tile[2]*tile[3], what);
}

int bh_check_slice(const bh_scene *s, const bh_expect *e, const int *tile,
                   IceTImage image, int offset, int num, const char *what)
{
    ref_image want, got;
    unsigned char *ambiguous;
    int p, ok;

    if (!TH_CHECK(!icetImageIsNull(image), "%s: null image", what)) {
        return 0;
    }
    if (!TH_CHECK(icetImageGetWidth(image) == tile[2]
                  && icetImageGetHeight(image) == tile[3],
                  "%s: image %dx%d for a %dx%d tile", what,
                  (int)icetImageGetWidth(image),
                  (int)icetImageGetHeight(image), tile[2], tile[3])) {
        return 0;
    }
    if (!TH_CHECK(icetImageGetColorFormat(image) == e->color_format,
                  "%s: colour format 0x%X", what,
                  (unsigned)icetImageGetColorFormat(image))) {
        return 0;
    }
    ambiguous = malloc((size_t)tile[2]*(size_t)tile[3] + 1);
    if (ambiguous == NULL || !bh_expected(s, e, tile, &want, ambiguous)) {
        free(ambiguous);
        return TH_CHECK(0, "%s: out of memory", what);
    }
    if (!ref_image_init(&got, tile[2], tile[3])) {
        ref_image_free(&want);
        free(ambiguous);
        return TH_CHECK(0, "%s: out of memory", what);
    }
    ref_image_import(&got, e->color_format, ICET_IMAGE_DEPTH_NONE,
                     icetImageGetColorConstVoid(image, NULL), NULL);
    for (p = 0; p < tile[2]*tile[3]; p++) {
        if (ambiguous[p] || p < offset || p >= offset + num) {
            /* Not compared (pixels outside a slice may be anything). */
            memset(want.color + 4*p, 0, 4*sizeof(double));
            memset(got.color + 4*p, 0, 4*sizeof(double));
        }
    }
    ok = rc_check_colors(&got, &want, e->color_format,
                         e->mode == ICET_COMPOSITE_MODE_BLEND
                             ? s->nranks + 2 : 0,
                         what, __FILE__, __LINE__);
    ref_image_free(&want);
    ref_image_free(&got);
    free(ambiguous);
    return ok;
}

void bh_use_mode(IceTEnum mode)
{
    icetCompositeMode(mode);
    if (mode == ICET_COMPOSITE_MODE_BLEND) {
        TH_COLOR(RGBA_FLOAT);
        TH_DEPTH(NONE);
    } else {
        TH_COLOR(RGBA_UBYTE);
        TH_DEPTH(FLOAT);
    }
}

/* Without collection a rank holds a slice of some tile (or nothing):
 * each slice must be right, and no two slices of a tile overlap. */
static int check_slices(const bh_scene *s, const bh_expect *e,
                        IceTImage image, const char *what)
{
    IceTInt mine[3] = { -1, 0, 0 };
    IceTInt *all = malloc(sizeof(IceTInt)*3*(size_t)s->nranks);
    IceTInt tile_count = 0;
    int ok = 1, j, k;

    icetGetIntegerv(ICET_NUM_TILES, &tile_count);
    icetGetIntegerv(ICET_VALID_PIXELS_TILE, &mine[0]);
    icetGetIntegerv(ICET_VALID_PIXELS_OFFSET, &mine[1]);
    icetGetIntegerv(ICET_VALID_PIXELS_NUM, &mine[2]);
    if (mine[0] >= 0 && mine[0] < tile_count && mine[2] > 0) {
        const IceTInt *v = icetUnsafeStateGetInteger(ICET_TILE_VIEWPORTS)
                           + 4*mine[0];
        int viewport[4];
        for (k = 0; k < 4; k++) viewport[k] = v[k];
        ok &= TH_CHECK(mine[1] >= 0 && mine[1] + mine[2]
                           <= viewport[2]*viewport[3],
                       "%s: slice %d+%d of a %dx%d tile", what,
                       (int)mine[1], (int)mine[2], viewport[2], viewport[3]);
        if (ok) {
            ok &= bh_check_slice(s, e, viewport, image, mine[1], mine[2],
                                 what);
        }
    } else {
        ok &= TH_CHECK(mine[2] == 0 || mine[0] == -1, "%s: slice of tile"
                       " %d", what, (int)mine[0]);
        mine[2] = 0;
    }
    if (all == NULL) return TH_CHECK(0, "out of memory");
    icetCommAllgather(mine, 3, ICET_INT, all);
    for (j = 0; j < s->nranks; j++) {
        for (k = j + 1; k < s->nranks; k++) {
            const IceTInt *a = all + 3*j, *b = all + 3*k;
            if (a[2] == 0 || b[2] == 0 || a[0] != b[0]) continue;
            ok &= TH_CHECK(a[1] + a[2] <= b[1] || b[1] + b[2] <= a[1],
                           "%s: slices of ranks %d and %d overlap", what,
                           j, k);
        }
    }
    free(all);
    return ok;
}

int bh_frame(bh_scene *s, const bh_expect *e, const char *what)
{
    float bg[4];
    IceTImage image;
    int viewport[4];
    int k, ok;

    for (k = 0; k < 4; k++) bg[k] = (float)e->bg[k];
    bh_scene_project(s);
    bh_scene_use(s);
    icetDrawCallback(bh_draw);
    image = icetDrawFrame(s->projection, s->modelview, bg);
    {
        /* SEQUENTIAL collects several tiles anyway, with a warning. */
        IceTEnum strategy = 0;
        IceTInt tile_count = 0;
        icetGetEnumv(ICET_STRATEGY, &strategy);
        icetGetIntegerv(ICET_NUM_TILES, &tile_count);
        if (strategy == ICET_STRATEGY_SEQUENTIAL && tile_count > 1
            && !icetIsEnabled(ICET_COLLECT_IMAGES)) {
            IceTEnum error = icetGetError();
            ok = TH_CHECK(error == ICET_NO_ERROR
                          || error == ICET_INVALID_OPERATION,
                          "%s: error 0x%X", what, (unsigned)error);
        } else {
            ok = TH_CHECK_NO_ICET_ERROR();
        }
    }
    ok &= TH_CHECK(s->bad_calls == 0, "%s: %d callbacks with a wrong"
                   " modelview or readback viewport", what, s->bad_calls);
    if (icetIsEnabled(ICET_COLLECT_IMAGES)) { /* whole tiles */
        if (bh_my_tile(viewport) >= 0) {
            ok &= bh_check_image(s, e, viewport, image, what);
        }
    } else {
        ok &= check_slices(s, e, image, what);
    }
    return ok;
}
