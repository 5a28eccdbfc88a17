/* ranks: 1 2 3 4 */
/* t_frame_agree.c - a frame call that one rank refuses is refused by every
 * rank, and none waits: the refusing rank raises the documented code, the
 * others ICET_INVALID_OPERATION (classic and draw calls) or
 * ICET_INVALID_VALUE (icetCompositeLayeredImage, "another rank passed bad
 * layers"), every rank returns the null image, and the next frame on the
 * same context composites correctly (no message of the refused frame is
 * left behind).  A hang fails the test by its CTest timeout. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevImage.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define W 6
#define H 4

/* The rank that refuses: the last one. */
static int bad_rank(void)
{
    return th_size() - 1;
}

/* The error this rank must see: its own code if it refused, else the one
 * the others raise. */
static IceTEnum expected_error(IceTEnum own, IceTEnum others)
{
    return th_rank() == bad_rank() ? own : others;
}

static void frame_setup(void)
{
    icetResetTiles();
    icetAddTile(0, 0, W, H, 0);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetSingleImageStrategy(ICET_SINGLE_IMAGE_STRATEGY_RADIXK);
    TH_MODE(BLEND);
    TH_COLOR(RGBA_FLOAT);
    TH_DEPTH(NONE);
    icetEnable(ICET_ORDERED_COMPOSITE);
    {
        IceTInt order[64];
        int i;
        for (i = 0; i < th_size() && i < 64; i++) order[i] = i;
        icetCompositeOrder(order);
    }
}

/* A good classic frame after a refused one: every pixel is the ranks'
 * colours blended front (rank 0) to back, computed here in double. */
static void good_classic_frame(const char *after)
{
    static const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTFloat color[4*W*H];
    IceTImage image;
    int p, r, c;
    const IceTFloat alpha = 0.25f;
    for (p = 0; p < W*H; p++) {
        const IceTFloat v = alpha*(IceTFloat)(th_rank() + 1)/8.0f;
        color[4*p + 0] = v;
        color[4*p + 1] = alpha*0.5f;
        color[4*p + 2] = 0.0f;
        color[4*p + 3] = alpha;
    }
    TH_DEPTH(NONE);
    image = icetCompositeImage(color, NULL, NULL, NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    if (th_rank() == 0) {
        double want[4] = { 0, 0, 0, 0 };
        const IceTFloat *got;
        double worst = 0.0;
        TH_CHECK(!icetImageIsNull(image), "no image after %s", after);
        if (icetImageIsNull(image)) return;
        for (r = 0; r < th_size(); r++) {
            const double t = 1.0 - want[3];
            want[0] += t*alpha*(r + 1)/8.0;
            want[1] += t*alpha*0.5;
            want[3] += t*alpha;
        }
        got = icetImageGetColorcf(image);
        for (p = 0; p < W*H; p++) {
            for (c = 0; c < 4; c++) {
                const double e = fabs(got[4*p + c] - want[c]);
                if (e > worst) worst = e;
            }
        }
        TH_CHECK(worst < 1e-6, "frame after %s off by %g", after, worst);
    }
}

/* What every refused frame must show: the error (own on the refusing
 * rank, any error there if own is ICET_NO_ERROR; others elsewhere), the
 * null image, and a correct frame next (after `after`). */
static void check_refused(IceTImage image, IceTEnum own, IceTEnum others,
                          const char *after)
{
    if (th_rank() == bad_rank() && own == ICET_NO_ERROR) {
        TH_CHECK(icetGetError() != ICET_NO_ERROR, "%s: no error", after);
    } else {
        TH_CHECK_ICET_ERROR(expected_error(own, others));
    }
    TH_CHECK(icetImageIsNull(image), "an image from a refused frame");
    icetDiagnostics(ICET_DIAG_ERRORS | ICET_DIAG_ALL_NODES);
    icetDrawCallback(NULL);
    frame_setup();
    good_classic_frame(after);
}

static void classic_bad_viewport(void)
{
    static const IceTInt negative[4] = { 5, 5, -3, 4 };
    static const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTFloat color[4*W*H];
    IceTImage image;

    th_config("classic: one rank's negative valid-pixels viewport");
    memset(color, 0, sizeof(color));
    frame_setup();
    icetDiagnostics(ICET_DIAG_OFF);
    image = icetCompositeImage(color, NULL,
                               th_rank() == bad_rank() ? negative : NULL,
                               NULL, NULL, bg);
    check_refused(image, ICET_INVALID_VALUE, ICET_INVALID_OPERATION,
                  "a refused viewport");
    th_config_end();
}

static void classic_bad_buffer(void)
{
    static const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTFloat color[4*W*H];
    IceTImage image;

    th_config("classic: one rank without a colour buffer");
    memset(color, 0, sizeof(color));
    frame_setup();
    icetDiagnostics(ICET_DIAG_OFF);
    image = icetCompositeImage(th_rank() == bad_rank() ? NULL : color, NULL,
                               NULL, NULL, NULL, bg);
    check_refused(image, ICET_INVALID_VALUE, ICET_INVALID_OPERATION,
                  "a missing buffer");
    th_config_end();
}

static IceTImage layered_frame(IceTInt layers, const IceTInt *viewport)
{
    static const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    /* Never read when the frame is refused (the sanitized build would see
     * a read past them for the large layer count). */
    static IceTFloat color[4*W*H];
    static IceTFloat depth[W*H];
    int p;
    for (p = 0; p < W*H; p++) {
        color[4*p + 0] = 0.1f;
        color[4*p + 3] = 0.2f;
        depth[p] = 0.5f;
    }
    return icetCompositeLayeredImage(color, depth, layers, viewport, NULL,
                                     NULL, bg);
}

static void layered_bad_viewport(void)
{
    static const IceTInt negative[4] = { 5, 5, -3, 4 };
    IceTImage image;
    th_config("layered: one rank's negative valid-pixels viewport");
    frame_setup();
    TH_DEPTH(FLOAT);
    icetDiagnostics(ICET_DIAG_OFF);
    image = layered_frame(1, th_rank() == bad_rank() ? negative : NULL);
    check_refused(image, ICET_INVALID_VALUE, ICET_INVALID_OPERATION,
                  "a refused layered viewport");
    th_config_end();
}

/* A layer count IceTLayerCount holds, for an image no buffer can address:
 * refused when the frame wraps the buffers, after the counts went round. */
static void layered_too_large(void)
{
    IceTImage image;
    th_config("layered: one rank's image too large to address");
    frame_setup();
    icetResetTiles();
    icetAddTile(0, 0, 4096, 2100, 0);
    TH_DEPTH(FLOAT);
    icetDiagnostics(ICET_DIAG_OFF);
    image = layered_frame(th_rank() == bad_rank()
                              ? (IceTInt)ICET_LAYER_COUNT_MAX : 1, NULL);
    check_refused(image, ICET_NO_ERROR, ICET_INVALID_OPERATION,
                  "an image too large");
    th_config_end();
}

static void layered_other_format(IceTEnum color_format, IceTEnum depth_format,
                                 const char *what)
{
    IceTImage image;
    th_config("layered: one rank with %s", what);
    frame_setup();
    TH_DEPTH(FLOAT);
    if (th_rank() == bad_rank()) {
        icetSetColorFormat(color_format);
        icetSetDepthFormat(depth_format);
    }
    icetDiagnostics(ICET_DIAG_OFF);
    image = layered_frame(1, NULL);
    check_refused(image, ICET_INVALID_OPERATION, ICET_INVALID_VALUE, what);
    th_config_end();
}

static void draw_callback(const IceTDouble *projection,
                          const IceTDouble *modelview,
                          const IceTFloat *background,
                          const IceTInt *readback_viewport,
                          IceTImage result)
{
    (void)projection; (void)modelview; (void)background;
    (void)readback_viewport;
    icetClearImage(result);
}

static void draw_without_callback(void)
{
    static const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    IceTImage image;
    th_config("draw: one rank without a draw callback");
    frame_setup();
    icetDrawCallback(th_rank() == bad_rank() ? NULL : draw_callback);
    icetDiagnostics(ICET_DIAG_OFF);
    image = icetDrawFrame(NULL, NULL, bg);
    check_refused(image, ICET_INVALID_OPERATION, ICET_INVALID_OPERATION,
                  "a missing callback");
    th_config_end();
}

int t_frame_agree(void)
{
    IceTContext context = icetCreateContext(th_comm());
    classic_bad_viewport();
    classic_bad_buffer();
    layered_bad_viewport();
    layered_too_large();
    layered_other_format(ICET_IMAGE_COLOR_RGB_FLOAT, ICET_IMAGE_DEPTH_FLOAT,
                         "RGB_FLOAT colour");
    layered_other_format(ICET_IMAGE_COLOR_RGBA_FLOAT, ICET_IMAGE_DEPTH_NONE,
                         "no depth");
    draw_without_callback();
    icetDestroyContext(context);
    return th_failures() ? 1 : 0;
}
