/* ranks: 1 2 */
/* t_compat_ties.c - the worked example of doc/compatibility.md, "Equal
 * depths": two fragments of one pixel at the same depth, A = red
 * (0.5, 0, 0, 0.5) and B = green (0, 0.5, 0, 0.5), premultiplied.
 *
 * The tie rule orders them by their colour bytes (memcmp, smaller in
 * front), not by the caller's order or the ranks': B's bytes are the
 * smaller in both formats (float: the first byte that differs is the top
 * byte of red, 0x00 for B against 0x3F for A; UBYTE: red 0 against 128),
 * so every frame gives B over A:
 *   RGBA_FLOAT  (0.25, 0.5, 0, 0.75)
 *   RGBA_UBYTE  A = (128, 0, 0, 128), B = (0, 128, 0, 128):
 *               (64, 128, 0, 192)   (red 128*127/255 = 63.75 rounds up)
 * whether one rank passes [A, B] or [B, A], or two ranks hold one each
 * under either composite order.  A program that relied on the caller's
 * order would expect A over B, (0.5, 0.25, 0, 0.75) / (128, 64, 0, 192),
 * in half of these frames. */

#include "harness.h"

#include <IceT.h>

#include <string.h>

static const float a_f[4] = { 0.5f, 0.0f, 0.0f, 0.5f };
static const float b_f[4] = { 0.0f, 0.5f, 0.0f, 0.5f };
static const float want_f[4] = { 0.25f, 0.5f, 0.0f, 0.75f };
static const unsigned char a_u[4] = { 128, 0, 0, 128 };
static const unsigned char b_u[4] = { 0, 128, 0, 128 };
static const unsigned char want_u[4] = { 64, 128, 0, 192 };

/* Composites one pixel; this rank passes `count` fragments (front first
 * as listed: is_b[i] says B, else A), all at depth 0.5. */
static void frame(IceTEnum format, int count, const int *is_b,
                  const int *order, const char *what)
{
    const int ubyte = format == ICET_IMAGE_COLOR_RGBA_UBYTE;
    unsigned char color[2*16];
    float depth[2] = { 0.5f, 0.5f };
    IceTImage image;
    int i;

    th_config("ties: %s, %s", ubyte ? "ubyte" : "float", what);
    for (i = 0; i < count; i++) {
        if (ubyte) memcpy(color + 4*i, is_b[i] ? b_u : a_u, 4);
        else       memcpy(color + 16*i, is_b[i] ? b_f : a_f, 16);
    }
    icetSetColorFormat(format);
    TH_DEPTH(FLOAT);
    TH_MODE(BLEND);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetResetTiles();
    icetAddTile(0, 0, 1, 1, 0);
    if (order != NULL) {
        icetCompositeOrder(order);
        icetEnable(ICET_ORDERED_COMPOSITE);
    } else {
        icetDisable(ICET_ORDERED_COMPOSITE);
    }
    image = icetCompositeLayeredImage(count ? color : NULL,
                                      count ? depth : NULL, count, NULL,
                                      NULL, NULL, NULL);
    TH_CHECK_NO_ICET_ERROR();
    if (th_rank() == 0 && TH_CHECK(!icetImageIsNull(image), "no image")) {
        if (ubyte) {
            TH_CHECK_BYTES(icetImageGetColorcub(image), want_u, 4);
        } else {
            TH_CHECK_BYTES(icetImageGetColorcf(image), want_f, 16);
        }
    }
    icetDisable(ICET_ORDERED_COMPOSITE);
    th_config_end();
}

int t_compat_ties(void)
{
    static const IceTEnum formats[2] = {
        ICET_IMAGE_COLOR_RGBA_FLOAT, ICET_IMAGE_COLOR_RGBA_UBYTE
    };
    static const int ab[2] = { 0, 1 }, ba[2] = { 1, 0 };
    IceTContext context = icetCreateContext(th_comm());
    const int me = th_rank();
    int f;

    for (f = 0; f < 2; f++) {
        /* One rank holds both, in either order. */
        frame(formats[f], me == 0 ? 2 : 0, ab, NULL, "rank 0 passes [A, B]");
        frame(formats[f], me == 0 ? 2 : 0, ba, NULL, "rank 0 passes [B, A]");
        if (th_size() == 2) {
            /* Rank 0 holds A, rank 1 B, under both composite orders. */
            const int mine = me;       /* 0: A, 1: B */
            frame(formats[f], 1, &mine, ab, "A on rank 0 in front");
            frame(formats[f], 1, &mine, ba, "B on rank 1 in front");
        }
    }
    icetDestroyContext(context);
    return 0;
}
