/* ranks: 1 2 3 4 */
/* t_frame_api.c - the frame API around compositing: tiles, strategy
 * names, composite order, bounds, argument errors of the frame calls,
 * the recursion guard, and culling by projected bounds (a rank whose
 * bounds miss the tile is not rendered and contributes nothing). */

#include "harness.h"

#include <IceT.h>
#include <IceTDevImage.h>
#include <IceTDevMatrix.h>
#include <IceTDevProjections.h>
#include <IceTDevState.h>
#include <IceTDevStrategySelect.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

static IceTInt get_int(IceTEnum pname)
{
    IceTInt value = -12345;
    icetGetIntegerv(pname, &value);
    return value;
}

/* ---- Tiles -------------------------------------------------------------- */

static void check_tiles(void)
{
    const int rank = th_rank(), n = th_size();
    IceTInt vp[8];
    IceTInt nodes[2];

    th_config("tiles");
    TH_CHECK_INT(get_int(ICET_NUM_TILES), 0);
    TH_CHECK_INT(get_int(ICET_TILE_DISPLAYED), -1);
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, vp);
    TH_CHECK(vp[0] == 0 && vp[1] == 0 && vp[2] == 0 && vp[3] == 0,
             "default global viewport");

    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK_INT(icetAddTile(0, 0, 0, 5, 0), -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetAddTile(0, 0, 5, -1, 0), -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetAddTile(0, 0, 5, 5, n), -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetAddTile(0, 0, 5, 5, -1), -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(get_int(ICET_NUM_TILES), 0);

    TH_CHECK_INT(icetAddTile(-5, 10, 20, 30, 0), 0);
    TH_CHECK_NO_ICET_ERROR();
    /* A rank displays one tile at most. */
    TH_CHECK_INT(icetAddTile(0, 0, 4, 4, 0), -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(get_int(ICET_NUM_TILES), 1);
    TH_CHECK_INT(get_int(ICET_TILE_DISPLAYED), rank == 0 ? 0 : -1);
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_WIDTH), 20);
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_HEIGHT), 30);
    if (n >= 2) {
        TH_CHECK_INT(icetAddTile(10, 0, 25, 12, 1), 1);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(get_int(ICET_NUM_TILES), 2);
        icetGetIntegerv(ICET_GLOBAL_VIEWPORT, vp);
        TH_CHECK(vp[0] == -5 && vp[1] == 0 && vp[2] == 40 && vp[3] == 40,
                 "global viewport %d %d %d %d", vp[0], vp[1], vp[2], vp[3]);
        icetGetIntegerv(ICET_TILE_VIEWPORTS, vp);
        TH_CHECK(vp[0] == -5 && vp[1] == 10 && vp[2] == 20 && vp[3] == 30
                 && vp[4] == 10 && vp[5] == 0 && vp[6] == 25 && vp[7] == 12,
                 "tile viewports");
        icetGetIntegerv(ICET_DISPLAY_NODES, nodes);
        TH_CHECK(nodes[0] == 0 && nodes[1] == 1, "display nodes");
        TH_CHECK_INT(get_int(ICET_TILE_MAX_WIDTH), 25);
        TH_CHECK_INT(get_int(ICET_TILE_MAX_HEIGHT), 30);
        TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_WIDTH), 25);
        TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_HEIGHT), 30);
        TH_CHECK_INT(get_int(ICET_TILE_DISPLAYED),
                     rank == 0 ? 0 : (rank == 1 ? 1 : -1));
    } else {
        icetGetIntegerv(ICET_GLOBAL_VIEWPORT, vp);
        TH_CHECK(vp[0] == -5 && vp[1] == 10 && vp[2] == 20 && vp[3] == 30,
                 "global viewport of one tile");
    }
    /* Smaller than a tile: a warning, stored anyway. */
    icetPhysicalRenderSize(8, 100);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_WIDTH), 8);
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_HEIGHT), 100);
    icetPhysicalRenderSize(64, 64);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_WIDTH), 64);

    icetResetTiles();
    TH_CHECK_INT(get_int(ICET_NUM_TILES), 0);
    TH_CHECK_INT(get_int(ICET_TILE_DISPLAYED), -1);
    TH_CHECK_INT(get_int(ICET_TILE_MAX_WIDTH), 0);
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_WIDTH), 0);
    TH_CHECK_INT(get_int(ICET_PHYSICAL_RENDER_HEIGHT), 0);
    icetGetIntegerv(ICET_GLOBAL_VIEWPORT, vp);
    TH_CHECK(vp[0] == 0 && vp[1] == 0 && vp[2] == 0 && vp[3] == 0,
             "reset global viewport");
    TH_CHECK_INT(icetAddTile(0, 0, 4, 4, 0), 0);   /* rank 0 free again */
    icetResetTiles();
    TH_CHECK_NO_ICET_ERROR();
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

/* ---- Projections ----------------------------------------------------- */

static void check_projections(void)
{
    IceTInt a[4] = { 0, 0, 10, 10 }, b[4] = { 5, -3, 10, 5 }, d[4];
    IceTDouble m[16], v[4] = { -1.0, 1.0, 0.5, 1.0 }, out[4];

    th_config("projections");
    icetIntersectViewports(a, b, d);
    TH_CHECK(d[0] == 5 && d[1] == 0 && d[2] == 5 && d[3] == 2,
             "intersection %d %d %d %d", d[0], d[1], d[2], d[3]);
    b[0] = 20;
    icetIntersectViewports(a, b, a);   /* aliasing allowed */
    TH_CHECK(a[2] == 0 && a[3] == 2, "disjoint gives width 0");

    icetAddTile(0, 0, 100, 50, 0);
    /* Window (50, 0, 50, 50): global NDC x = 0 is the window's left edge
     * and the top right corner stays. */
    icetGetViewportProject(50, 0, 50, 50, m);
    icetMatrixVectorMultiply(out, m, v);
    TH_CHECK(fabs(out[0] + 3.0) < 1e-12 && fabs(out[1] - 1.0) < 1e-12
             && out[2] == 0.5 && out[3] == 1.0,
             "viewport project (%g %g %g %g)", out[0], out[1], out[2],
             out[3]);
    icetProjectTile(0, m);
    TH_CHECK(m[0] == 1.0 && m[5] == 1.0 && m[12] == 0.0 && m[13] == 0.0,
             "tile equal to the display projects as identity");
    icetDiagnostics(ICET_DIAG_OFF);
    icetProjectTile(1, m);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    icetResetTiles();
    th_config_end();
}

/* ---- Strategies and order --------------------------------------------- */

static int same_string(const char *a, const char *b)
{
    return a != NULL && b != NULL && strcmp(a, b) == 0;
}

static void check_strategies(void)
{
    static const struct { IceTEnum e; const char *name; } si[] = {
        { ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC, "Automatic" },
        { ICET_SINGLE_IMAGE_STRATEGY_BSWAP, "Binary Swap" },
        { ICET_SINGLE_IMAGE_STRATEGY_TREE, "Binary Tree" },
        { ICET_SINGLE_IMAGE_STRATEGY_RADIXK, "Radix-k" },
        { ICET_SINGLE_IMAGE_STRATEGY_RADIXKR, "Radix-kr" },
        { ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING, "Folded Binary Swap" },
    };
    IceTBoolean flag = 7;
    IceTEnum e = 0;
    int i;

    th_config("strategy names");
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetGetStrategyName() == NULL, "no strategy has no name");
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &flag);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    TH_CHECK_INT(flag, 7);

    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(same_string(icetGetStrategyName(), "Sequential"), "Sequential");
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &flag);
    TH_CHECK_INT(flag, ICET_TRUE);
    icetStrategy((IceTEnum)0x6099);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    /* Every multi-tile strategy with its name and ordering support; one
     * this build lacks is refused (not pretended) and changes nothing. */
    {
        static const struct { IceTEnum e; const char *name; IceTBoolean ord; }
        tile_strategies[] = {
            { ICET_STRATEGY_DIRECT, "Direct", ICET_TRUE },
            { ICET_STRATEGY_SPLIT, "Split", ICET_FALSE },
            { ICET_STRATEGY_REDUCE, "Reduce", ICET_TRUE },
            { ICET_STRATEGY_VTREE, "Virtual Tree", ICET_FALSE },
            { ICET_STRATEGY_SEQUENTIAL, "Sequential", ICET_TRUE },
        };
        int k;
        for (k = 0; k < 5; k++) {
            IceTEnum before;
            icetGetEnumv(ICET_STRATEGY, &before);
            icetStrategy(tile_strategies[k].e);
            if (icetStrategyValid(tile_strategies[k].e)) {
                TH_CHECK_NO_ICET_ERROR();
                TH_CHECK(same_string(icetGetStrategyName(),
                                     tile_strategies[k].name),
                         "name of %s", tile_strategies[k].name);
                icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &flag);
                TH_CHECK_INT(flag, tile_strategies[k].ord);
            } else {
                TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
                icetGetEnumv(ICET_STRATEGY, &e);
                TH_CHECK_INT(e, before);
            }
        }
    }
    icetGetEnumv(ICET_STRATEGY, &e);
    TH_CHECK_INT(e, ICET_STRATEGY_SEQUENTIAL);
    icetGetBooleanv(ICET_STRATEGY_SUPPORTS_ORDERING, &flag);
    TH_CHECK_INT(flag, ICET_TRUE);

    TH_CHECK(same_string(icetGetSingleImageStrategyName(), "Automatic"),
             "default single-image strategy");
    for (i = 0; i < (int)(sizeof(si)/sizeof(si[0])); i++) {
        icetSingleImageStrategy(si[i].e);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK(same_string(icetGetSingleImageStrategyName(), si[i].name),
                 "name of 0x%X", (unsigned)si[i].e);
    }
    icetSingleImageStrategy((IceTEnum)0x7000);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetSingleImageStrategy(ICET_STRATEGY_SEQUENTIAL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetGetEnumv(ICET_SINGLE_IMAGE_STRATEGY, &e);
    TH_CHECK_INT(e, ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING);
    TH_SINGLE_IMAGE(AUTOMATIC);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

static void check_order_unchanged(const IceTInt *want, int n)
{
    IceTInt *order = malloc(sizeof(IceTInt)*2*(size_t)n);
    int i;
    if (order == NULL) return;
    icetGetIntegerv(ICET_COMPOSITE_ORDER, order);
    icetGetIntegerv(ICET_PROCESS_ORDERS, order + n);
    for (i = 0; i < n; i++) {
        TH_CHECK(order[i] == want[i], "order[%d] = %d, want %d", i,
                 order[i], want[i]);
        TH_CHECK(order[n + want[i]] == i, "inverse of rank %d", want[i]);
    }
    free(order);
}

static void check_composite_order(void)
{
    const int n = th_size();
    IceTInt *order = malloc(sizeof(IceTInt)*(size_t)n);
    IceTInt *bad = malloc(sizeof(IceTInt)*(size_t)n);
    int i;

    th_config("composite order");
    if (order == NULL || bad == NULL) {
        TH_CHECK(0, "out of memory");
    } else {
        for (i = 0; i < n; i++) order[i] = n - 1 - i;
        icetCompositeOrder(order);
        TH_CHECK_NO_ICET_ERROR();
        check_order_unchanged(order, n);

        icetDiagnostics(ICET_DIAG_OFF);
        /* Out of range, then (with 2+ ranks) a duplicate: refused before
         * anything is written. */
        for (i = 0; i < n; i++) bad[i] = i;
        bad[n - 1] = n;
        icetCompositeOrder(bad);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        check_order_unchanged(order, n);
        bad[n - 1] = -1;
        icetCompositeOrder(bad);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        check_order_unchanged(order, n);
        if (n >= 2) {
            bad[n - 1] = 0;
            icetCompositeOrder(bad);
            TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
            check_order_unchanged(order, n);
        }
        icetCompositeOrder(NULL);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        check_order_unchanged(order, n);
        icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    }
    free(order);
    free(bad);
    th_config_end();
}

/* ---- Bounds ------------------------------------------------------------- */

static void check_bounds(void)
{
    IceTDouble b[24];
    const float pts[8] = { 1, 2, 3, 99, 4, 5, 6, 99 };  /* stride 16 */
    const short pts2[4] = { 7, 8, 9, 10 };
    const double pts4[8] = { 2, 4, 6, 2, 1, 1, 1, 0.5 };
    int i, corners = 0;

    th_config("bounds");
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 0);
    icetBoundingBoxd(-1.0, 2.0, -3.0, 4.0, -5.0, 6.0);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 8);
    icetGetDoublev(ICET_GEOMETRY_BOUNDS, b);
    for (i = 0; i < 8; i++) {
        int bits = (b[3*i] == 2.0) | ((b[3*i + 1] == 4.0) << 1)
                 | ((b[3*i + 2] == 6.0) << 2);
        TH_CHECK((b[3*i] == -1.0 || b[3*i] == 2.0)
                 && (b[3*i + 1] == -3.0 || b[3*i + 1] == 4.0)
                 && (b[3*i + 2] == -5.0 || b[3*i + 2] == 6.0),
                 "corner %d", i);
        corners |= 1 << bits;
    }
    TH_CHECK_INT(corners, 0xFF);   /* all eight corners */

    icetBoundingBoxf(0.5f, 1.5f, 0.0f, 1.0f, 0.0f, 1.0f);
    icetGetDoublev(ICET_GEOMETRY_BOUNDS, b);
    TH_CHECK(b[0] == 0.5 || b[0] == 1.5, "float box");

    icetBoundingVertices(3, ICET_FLOAT, 16, 2, pts);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 2);
    icetGetDoublev(ICET_GEOMETRY_BOUNDS, b);
    TH_CHECK(b[0] == 1 && b[1] == 2 && b[2] == 3 && b[3] == 4 && b[4] == 5
             && b[5] == 6, "strided floats");
    icetBoundingVertices(2, ICET_SHORT, 0, 2, pts2);
    icetGetDoublev(ICET_GEOMETRY_BOUNDS, b);
    TH_CHECK(b[0] == 7 && b[1] == 8 && b[2] == 0 && b[3] == 9 && b[4] == 10
             && b[5] == 0, "2D shorts get z = 0");
    icetBoundingVertices(4, ICET_DOUBLE, 0, 2, pts4);
    icetGetDoublev(ICET_GEOMETRY_BOUNDS, b);
    TH_CHECK(b[0] == 1 && b[1] == 2 && b[2] == 3 && b[3] == 2 && b[4] == 2
             && b[5] == 2, "homogeneous points divided by w");
    TH_CHECK_NO_ICET_ERROR();

    /* Bad arguments change nothing. */
    icetDiagnostics(ICET_DIAG_OFF);
    icetBoundingVertices(3, ICET_BYTE, 0, 1, pts);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetBoundingVertices(0, ICET_FLOAT, 0, 1, pts);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetBoundingVertices(5, ICET_FLOAT, 0, 1, pts);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetBoundingVertices(3, ICET_FLOAT, -4, 1, pts);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetBoundingVertices(3, ICET_FLOAT, 0, 1, NULL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 2);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);

    /* A count below 1 clears the bounds whatever the other arguments are,
     * as in IceT 2.2: (0, ICET_VOID, 0, 0, NULL) is the usual spelling. */
    icetBoundingVertices(3, ICET_DOUBLE, 0, 0, NULL);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 0);
    icetBoundingVertices(3, ICET_FLOAT, 16, 2, pts);
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 2);
    icetBoundingVertices(0, ICET_VOID, 0, 0, (const IceTVoid *)NULL);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 0);
    icetBoundingVertices(3, ICET_FLOAT, 16, 2, pts);
    icetBoundingVertices(3, ICET_FLOAT, 0, -1, pts);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 0);
    th_config_end();
}

/* ---- Frame call errors -------------------------------------------------- */

static void check_composite_errors(void)
{
    IceTUByte color[4*6];
    IceTFloat depth[6];
    const IceTInt negative[4] = { 0, 0, -1, 2 };
    const IceTFloat bg[4] = { 0.2f, 0.4f, 0.0f, 1.0f };
    IceTImage image;
    IceTInt word = 0;
    IceTUByte bytes[4];
    IceTFloat f[4];
    IceTBoolean flag = 7;
    int i;

    th_config("frame call errors");
    memset(color, 0, sizeof(color));
    for (i = 0; i < 6; i++) depth[i] = 1.0f;
    icetDiagnostics(ICET_DIAG_OFF);
    icetAddTile(0, 0, 3, 2, 0);
    /* Strategy not defined yet (a fresh context's state). */
    image = icetCompositeImage(color, depth, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    TH_CHECK(icetImageIsNull(image), "no strategy, no image");
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetResetTiles();
    image = icetCompositeImage(color, depth, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);   /* no tiles */
    icetAddTile(0, 0, 3, 2, 0);

    image = icetCompositeImage(NULL, depth, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetImageIsNull(image), "NULL colour buffer");
    image = icetCompositeImage(color, NULL, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    image = icetCompositeImage(color, depth, negative, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetImageIsNull(image), "negative viewport");
    TH_DEPTH(NONE);
    image = icetCompositeImage(color, NULL, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);   /* Z_BUFFER w/o depth */
    TH_DEPTH(FLOAT);
    image = icetDrawFrame(NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);   /* no callback */
    TH_CHECK(icetImageIsNull(image), "no callback, no image");
    TH_CHECK_INT(get_int(ICET_FRAME_COUNT), 0);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);

    /* A frame that works: colour NONE needs no colour buffer. */
    TH_COLOR(NONE);
    image = icetCompositeImage(NULL, depth, NULL, NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_FRAME_COUNT), 1);
    TH_CHECK_INT(icetStateGetNumEntries(ICET_RENDERED_VIEWPORT), 0);
    TH_COLOR(RGBA_UBYTE);
    image = icetCompositeImage(color, depth, NULL, NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_FRAME_COUNT), 2);
    TH_CHECK(th_rank() == 0 ? !icetImageIsNull(image)
                            : icetImageIsNull(image), "display rank image");
    /* The word: bytes (ubyte)(255*c). */
    icetGetIntegerv(ICET_TRUE_BACKGROUND_COLOR_WORD, &word);
    memcpy(bytes, &word, 4);
    TH_CHECK(bytes[0] == 51 && bytes[1] == 102 && bytes[2] == 0
             && bytes[3] == 255, "background word %d %d %d %d", bytes[0],
             bytes[1], bytes[2], bytes[3]);
    icetGetFloatv(ICET_BACKGROUND_COLOR, f);
    TH_CHECK(f[0] == bg[0] && f[3] == bg[3], "Z_BUFFER keeps the colour");
    icetGetBooleanv(ICET_NEED_BACKGROUND_CORRECTION, &flag);
    TH_CHECK_INT(flag, ICET_FALSE);
    if (th_rank() == 0 && !icetImageIsNull(image)) {
        /* Nothing drawn: every pixel is the background. */
        const IceTUByte *c = icetImageGetColorcub(image);
        for (i = 0; i < 6; i++) {
            TH_CHECK(memcmp(c + 4*i, bytes, 4) == 0, "pixel %d", i);
        }
    }
    {
        IceTDouble render = -1, total = -1, composite = -1;
        icetGetDoublev(ICET_RENDER_TIME, &render);
        icetGetDoublev(ICET_TOTAL_DRAW_TIME, &total);
        icetGetDoublev(ICET_COMPOSITE_TIME, &composite);
        TH_CHECK(render == 0.0 && total > 0.0 && composite >= 0.0
                 && composite <= total, "times %g %g %g", render, total,
                 composite);
    }

    /* Without ICET_COMPOSITE_ONE_BUFFER the depth comes back too. */
    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    image = icetCompositeImage(color, depth, NULL, NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    if (th_rank() == 0 && TH_CHECK(!icetImageIsNull(image), "image")) {
        TH_CHECK_INT(icetImageGetDepthFormat(image), ICET_IMAGE_DEPTH_FLOAT);
        TH_CHECK(icetImageGetDepthcf(image) != NULL
                 && icetImageGetDepthcf(image)[5] == 1.0f, "far depth");
    }
    icetEnable(ICET_COMPOSITE_ONE_BUFFER);

    /* BLEND: composite over transparent black; correction only when
     * enabled. */
    TH_MODE(BLEND);
    TH_DEPTH(NONE);
    image = icetCompositeImage(color, NULL, NULL, NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    icetGetFloatv(ICET_BACKGROUND_COLOR, f);
    TH_CHECK(f[0] == 0.0f && f[1] == 0.0f && f[2] == 0.0f && f[3] == 0.0f,
             "BLEND renders over transparent black");
    TH_CHECK_INT(get_int(ICET_BACKGROUND_COLOR_WORD), 0);
    icetGetBooleanv(ICET_NEED_BACKGROUND_CORRECTION, &flag);
    TH_CHECK_INT(flag, ICET_FALSE);
    icetEnable(ICET_CORRECT_COLORED_BACKGROUND); /* blend under bg */
    image = icetCompositeImage(color, NULL, NULL, NULL, NULL, bg);
    icetGetBooleanv(ICET_NEED_BACKGROUND_CORRECTION, &flag);
    TH_CHECK_INT(flag, ICET_TRUE);
    if (th_rank() == 0 && !icetImageIsNull(image)) {
        const IceTUByte *c = icetImageGetColorcub(image);
        TH_CHECK(memcmp(c, bytes, 4) == 0, "corrected background");
    }
    (void)image;
    icetDisable(ICET_CORRECT_COLORED_BACKGROUND); /* result only */
    TH_MODE(Z_BUFFER);
    TH_DEPTH(FLOAT);

    /* Tile images exist only while a frame is drawn. */
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetSparseImageIsNull(icetGetCompressedTileImage(0)),
             "no tile image outside a frame");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);

    /* Bounds cannot be projected without matrices: cleared, warned. */
    icetBoundingBoxd(0, 1, 0, 1, 0, 1);
    icetDiagnostics(ICET_DIAG_OFF);
    image = icetCompositeImage(color, depth, NULL, NULL, NULL, bg);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(get_int(ICET_NUM_BOUNDING_VERTS), 0);
    {
        /* Only one matrix: the other is the identity (warning). */
        IceTDouble m[16], got[16];
        icetMatrixScale(2.0, 2.0, 2.0, m);
        image = icetCompositeImage(color, depth, NULL, NULL, m, bg);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        TH_CHECK(th_rank() != 0 || !icetImageIsNull(image), "image");
        icetGetDoublev(ICET_PROJECTION_MATRIX, got);
        TH_CHECK(got[0] == 1.0 && got[5] == 1.0 && got[15] == 1.0,
                 "NULL projection is the identity");
        icetGetDoublev(ICET_MODELVIEW_MATRIX, got);
        TH_CHECK(got[0] == 2.0, "modelview kept");
    }
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

/* ---- Draw callback: recursion, culling, near plane --------------------- */

static struct {
    int calls;
    IceTInt readback[4];
    IceTDouble projection[16];
    IceTFloat background[4];
    int recursion_error;      /* what a nested frame call got */
    int recurse;              /* try a nested frame call */
} cb;

/* Fills the readback viewport with colour rank+1 at depth (rank+1)/16
 * and everything else with near garbage, which must never be read. */
static void draw(const IceTDouble *projection, const IceTDouble *modelview,
                 const IceTFloat *background, const IceTInt *readback,
                 IceTImage result)
{
    IceTUInt *color = icetImageGetColorui(result);
    IceTFloat *depth = icetImageGetDepthf(result);
    IceTSizeType w = icetImageGetWidth(result), h = icetImageGetHeight(result);
    IceTSizeType x, y;
    IceTUInt word = 0;
    IceTUByte bytes[4];

    (void)modelview;
    cb.calls++;
    memcpy(cb.readback, readback, sizeof(cb.readback));
    memcpy(cb.projection, projection, sizeof(cb.projection));
    memcpy(cb.background, background, sizeof(cb.background));
    bytes[0] = (IceTUByte)(th_rank() + 1);
    bytes[1] = 0;
    bytes[2] = 0;
    bytes[3] = 255;
    memcpy(&word, bytes, 4);
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            int in = x >= readback[0] && x < readback[0] + readback[2]
                  && y >= readback[1] && y < readback[1] + readback[3];
            color[y*w + x] = in ? word : 0xDEADBEEFu;
            depth[y*w + x] = in ? (IceTFloat)(th_rank() + 1)/16.0f : 0.0f;
        }
    }
    if (cb.recurse) {
        IceTUByte c[4] = { 0, 0, 0, 0 };
        IceTFloat d[1] = { 1.0f };
        IceTImage nested;
        icetDiagnostics(ICET_DIAG_OFF);
        nested = icetDrawFrame(NULL, NULL, background);
        cb.recursion_error = icetGetError() == ICET_INVALID_OPERATION
                             && icetImageIsNull(nested);
        nested = icetCompositeImage(c, d, NULL, NULL, NULL, background);
        cb.recursion_error &= icetGetError() == ICET_INVALID_OPERATION
                              && icetImageIsNull(nested);
        /* Asking for a tile image would render again: refused. */
        cb.recursion_error &= icetSparseImageIsNull(
                                  icetGetCompressedTileImage(0))
                              && icetGetError() == ICET_INVALID_OPERATION;
        icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    }
}

/* BLEND images have no depth: records the call, draws nothing. */
static void draw_blend(const IceTDouble *projection,
                       const IceTDouble *modelview,
                       const IceTFloat *background, const IceTInt *readback,
                       IceTImage result)
{
    IceTUByte *color = icetImageGetColorub(result);
    IceTSizeType n = icetImageGetNumPixels(result);
    (void)projection;
    (void)modelview;
    cb.calls++;
    memcpy(cb.readback, readback, sizeof(cb.readback));
    memcpy(cb.background, background, sizeof(cb.background));
    if (color != NULL) memset(color, 0, 4*(size_t)n);
}

/* The colour byte (rank + 1, or 0 for background) of each pixel of the
 * displayed image, gathered to every rank for checking. */
static IceTUByte pixel_owner(IceTImage image, int x, int y, int width)
{
    return icetImageGetColorcub(image)[4*(y*width + x)];
}

static void check_draw_frame(void)
{
    const int rank = th_rank(), n = th_size();
    const IceTFloat black[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTDouble identity[16], frustum[16];
    IceTImage image;
    IceTInt vp[4];
    IceTDouble near_depth = 0, far_depth = 0;
    enum { W = 20, H = 20 };
    int x, y;

    th_config("draw frame, culling");
    icetMatrixIdentity(identity);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetAddTile(0, 0, W, H, 0);
    icetDrawCallback(draw);

    /* Recursion guard, and a frame without bounds: every rank renders
     * the whole tile once; rank 0 is nearest everywhere. */
    memset(&cb, 0, sizeof(cb));
    cb.recurse = 1;
    image = icetDrawFrame(identity, identity, black);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(cb.calls, 1);
    TH_CHECK(cb.recursion_error, "nested frame calls are refused");
    TH_CHECK(cb.readback[0] == 0 && cb.readback[1] == 0
             && cb.readback[2] == W && cb.readback[3] == H,
             "readback of the whole tile");
    TH_CHECK(cb.projection[0] == 1.0 && cb.projection[12] == 0.0,
             "tile projection of the whole display");
    if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "image")) {
        TH_CHECK_INT(pixel_owner(image, 7, 11, W), 1);
    }
    cb.recurse = 0;

    /* A render size above the tile's: the tile sits in the lower left of
     * the callback's image. */
    icetPhysicalRenderSize(32, 24);
    memset(&cb, 0, sizeof(cb));
    image = icetDrawFrame(identity, identity, black);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(cb.calls, 1);
    TH_CHECK(cb.readback[0] == 0 && cb.readback[1] == 0
             && cb.readback[2] == W && cb.readback[3] == H,
             "readback in a larger render image");
    {
        /* Global NDC (1, 1), the display's top right, lands at render
         * pixel (20, 20) of 32x24. */
        IceTDouble top_right[4] = { 1.0, 1.0, 0.0, 1.0 }, out[4];
        icetMatrixVectorMultiply(out, cb.projection, top_right);
        TH_CHECK(fabs(out[0] - (2.0*W/32 - 1)) < 1e-12
                 && fabs(out[1] - (2.0*H/24 - 1)) < 1e-12,
                 "render-size projection (%g, %g)", out[0], out[1]);
    }
    if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "image")) {
        TH_CHECK_INT(icetImageGetWidth(image), W);
        TH_CHECK_INT(pixel_owner(image, W - 1, H - 1, W), 1);
    }
    icetPhysicalRenderSize(W, H);

    /* BLEND: the callback renders over transparent black whatever the
     * requested background. */
    {
        const IceTFloat grey[4] = { 0.5f, 0.5f, 0.5f, 1.0f };
        TH_MODE(BLEND);
        TH_DEPTH(NONE);
        memset(&cb, 0, sizeof(cb));
        cb.background[0] = -1.0f;
        icetDrawCallback(draw_blend);
        image = icetDrawFrame(identity, identity, grey);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(cb.calls, 1);
        TH_CHECK(cb.background[0] == 0.0f && cb.background[3] == 0.0f,
                 "callback background (%g %g %g %g)", cb.background[0],
                 cb.background[1], cb.background[2], cb.background[3]);
        icetDrawCallback(draw);
        TH_MODE(Z_BUFFER);
        TH_DEPTH(FLOAT);
    }

    /* Ortho bounds: rank r covers columns [2r+1, 2r+3) (object x maps to
     * NDC x directly); the last rank's bounds lie off the right edge. */
    {
        /* Inside pixels 2r+1 and 2r+2, clear of their edges. */
        double x0 = -1.0 + 2.0*(2*rank + 1.25)/W;
        double x1 = -1.0 + 2.0*(2*rank + 2.75)/W;
        int culled = rank == n - 1;
        if (culled) {
            x0 = 1.5;
            x1 = 2.5;
        }
        icetBoundingBoxd(x0, x1, -0.5, 0.5, -0.25, 0.25);
        memset(&cb, 0, sizeof(cb));
        image = icetDrawFrame(identity, identity, black);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(cb.calls, culled ? 0 : 1);
        TH_CHECK_INT(get_int(ICET_NUM_CONTAINED_TILES), culled ? 0 : 1);
        if (!culled) {
            /* floor/ceil of (x+1)*W/2: columns 2r+1 .. 2r+3 (exclusive),
             * rows 5 .. 15. */
            TH_CHECK(cb.readback[0] == 2*rank + 1 && cb.readback[2] == 2
                     && cb.readback[1] == 5 && cb.readback[3] == 10,
                     "readback %d %d %d %d", cb.readback[0], cb.readback[1],
                     cb.readback[2], cb.readback[3]);
            icetGetIntegerv(ICET_CONTAINED_VIEWPORT, vp);
            TH_CHECK(memcmp(vp, cb.readback, sizeof(vp)) == 0,
                     "contained viewport");
            icetGetDoublev(ICET_NEAR_DEPTH, &near_depth);
            icetGetDoublev(ICET_FAR_DEPTH, &far_depth);
            /* Ortho identity: NDC z = object z. */
            TH_CHECK(near_depth == -0.25 && far_depth == 0.25,
                     "depth range %g %g", near_depth, far_depth);
        }
        if (rank == 0 && TH_CHECK(!icetImageIsNull(image), "image")) {
            for (y = 0; y < H; y++) {
                for (x = 0; x < W; x++) {
                    int owner = 0;
                    if (y >= 5 && y < 15 && x >= 1 && x < 2*(n - 1) + 1) {
                        owner = (x - 1)/2 + 1;
                    }
                    if (pixel_owner(image, x, y, W) != owner) {
                        TH_CHECK(0, "pixel %d,%d from %d, expected %d", x, y,
                                 pixel_owner(image, x, y, W), owner);
                        y = H;
                        break;
                    }
                }
            }
        }

        /* ICET_RENDER_EMPTY_IMAGES: the culled rank renders nothing. */
        icetEnable(ICET_RENDER_EMPTY_IMAGES);
        memset(&cb, 0, sizeof(cb));
        cb.readback[2] = -1;
        image = icetDrawFrame(identity, identity, black);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(cb.calls, 1);
        if (culled) {
            TH_CHECK(cb.readback[2] == 0 || cb.readback[3] == 0,
                     "empty readback %d x %d", cb.readback[2],
                     cb.readback[3]);
        }
        icetDisable(ICET_RENDER_EMPTY_IMAGES);
        (void)image;
    }

    /* Perspective with the bounds crossing behind the viewer: the part
     * in front of the near plane spans NDC x, y in [0, 0.5] (at z = -1),
     * pixels 10..15; projecting the points behind as they are would
     * reach further left. */
    icetMatrixFrustum(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0, frustum);
    icetBoundingBoxd(0.0, 0.5, 0.0, 0.5, -5.0, 5.0);
    memset(&cb, 0, sizeof(cb));
    image = icetDrawFrame(frustum, identity, black);
    TH_CHECK_NO_ICET_ERROR();
    icetGetIntegerv(ICET_CONTAINED_VIEWPORT, vp);
    TH_CHECK(vp[0] == 10 && vp[1] == 10 && vp[2] == 5 && vp[3] == 5,
             "near-clipped viewport %d %d %d %d", vp[0], vp[1], vp[2],
             vp[3]);
    icetGetDoublev(ICET_NEAR_DEPTH, &near_depth);
    icetGetDoublev(ICET_FAR_DEPTH, &far_depth);
    TH_CHECK(fabs(near_depth + 1.0) < 1e-12
             && fabs(far_depth - 7.0/9.0) < 1e-12,
             "near-clipped depths %g %g", near_depth, far_depth);
    TH_CHECK_INT(cb.calls, 1);
    /* Entirely behind the viewer: culled. */
    icetBoundingBoxd(0.0, 0.5, 0.0, 0.5, 2.0, 5.0);
    memset(&cb, 0, sizeof(cb));
    image = icetDrawFrame(frustum, identity, black);
    TH_CHECK_INT(cb.calls, 0);
    TH_CHECK_INT(get_int(ICET_NUM_CONTAINED_TILES), 0);
    (void)image;

    icetBoundingVertices(3, ICET_DOUBLE, 0, 0, NULL);
    icetResetTiles();
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

/* Two tiles side by side, shown by ranks 0 and 1; every rank's bounds
 * straddle both.  With the floating viewport each rank renders once (a
 * render-size window at the bounds' corner) and both tiles are cut from
 * that image; without it, once per tile. */
static void check_two_tiles(void)
{
    const int rank = th_rank();
    const IceTFloat black[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTDouble identity[16];
    IceTImage image;
    int floating;

    th_config("two tiles, floating viewport");
    icetMatrixIdentity(identity);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetAddTile(0, 0, 10, 10, 0);
    icetAddTile(10, 0, 10, 10, 1);
    icetDrawCallback(draw);
    /* Pixels x 7..12, y 2..7 of the 20x10 display, clear of edges. */
    icetBoundingBoxd(2.0*7.25/20 - 1, 2.0*12.75/20 - 1,
                     2.0*2.25/10 - 1, 2.0*7.75/10 - 1, 0.0, 0.0);
    for (floating = 1; floating >= 0; floating--) {
        if (floating) icetEnable(ICET_FLOATING_VIEWPORT);
        else icetDisable(ICET_FLOATING_VIEWPORT);
        memset(&cb, 0, sizeof(cb));
        image = icetDrawFrame(identity, identity, black);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(get_int(ICET_NUM_CONTAINED_TILES), 2);
        TH_CHECK_INT(cb.calls, floating ? 1 : 2);
        if (floating) {
            /* The window's lower left corner is global pixel (7, 2). */
            IceTDouble corner[4] = { 2.0*7/20 - 1, 2.0*2/10 - 1, 0.0, 1.0 };
            IceTDouble out[4];
            icetMatrixVectorMultiply(out, cb.projection, corner);
            TH_CHECK(fabs(out[0] + 1.0) < 1e-12 && fabs(out[1] + 1.0) < 1e-12,
                     "floating window corner at (%g, %g)", out[0], out[1]);
            TH_CHECK(cb.readback[0] == 0 && cb.readback[1] == 0
                     && cb.readback[2] == 6 && cb.readback[3] == 6,
                     "floating readback %d %d %d %d", cb.readback[0],
                     cb.readback[1], cb.readback[2], cb.readback[3]);
        } else {
            /* The last call rendered tile 1: its part is x 10..12. */
            TH_CHECK(cb.readback[0] == 0 && cb.readback[1] == 2
                     && cb.readback[2] == 3 && cb.readback[3] == 6,
                     "tile readback %d %d %d %d", cb.readback[0],
                     cb.readback[1], cb.readback[2], cb.readback[3]);
        }
        if (rank <= 1 && TH_CHECK(!icetImageIsNull(image), "tile image")) {
            int x, y, bad = 0;
            TH_CHECK_INT(icetImageGetWidth(image), 10);
            for (y = 0; y < 10; y++) {
                for (x = 0; x < 10; x++) {
                    int gx = x + 10*rank;
                    int want = (gx >= 7 && gx < 13 && y >= 2 && y < 8);
                    if (pixel_owner(image, x, y, 10) != want) bad++;
                }
            }
            TH_CHECK_INT(bad, 0);
        } else if (rank > 1) {
            TH_CHECK(icetImageIsNull(image), "no tile, no image");
        }
    }
    icetBoundingVertices(3, ICET_DOUBLE, 0, 0, NULL);
    icetResetTiles();
    th_config_end();
}

int t_frame_api(void)
{
    IceTContext context = icetCreateContext(th_comm());
    check_tiles();
    check_projections();
    check_strategies();
    check_composite_order();
    check_bounds();
    icetDestroyContext(context);

    /* Frame calls start from a fresh context (no strategy yet). */
    context = icetCreateContext(th_comm());
    check_composite_errors();
    icetResetTiles();
    check_draw_frame();
    if (th_size() >= 2) check_two_tiles();
    icetDestroyContext(context);
    return th_failures() ? 1 : 0;
}
