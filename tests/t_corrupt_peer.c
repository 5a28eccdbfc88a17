/* ranks: 2 3 4 */
/* t_corrupt_peer.c - a peer that sends damaged images, or declares fewer
 * layers than it sends, over every strategy and single-image strategy,
 * classic (UBYTE colour with depth, FLOAT colour blended) and layered:
 *   - no crash, no read or write out of bounds (the sanitized build);
 *   - where a damaged message was sent, some rank reports an error (a
 *     lie about the layer count: where a merge had to cut a list);
 *   - the display rank's image, if it gets one, has every pixel written:
 *     the frame before fills the library's buffers with a sentinel colour
 *     that the damaged frame's inputs, their blends and the background
 *     cannot make, and none may be left;
 *   - the next clean frame on the same context composites exactly as the
 *     clean frame before the damage did (no message left queued).
 * The damage is done by a wrapper communicator (corrupt_comm.c) on the
 * last rank.  To look at one mode: TH_CORRUPT_ONLY=<th_corruption value>,
 * and TH_CORRUPT_DIAG=1 prints the library's errors (mpiexec -x both). */

#include "corrupt_comm.h"
#include "harness.h"

#include <IceT.h>
#include <IceTMPI.h>

#include <math.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#define W 40
#define H 24
#define LAYERS 3
/* The lying peer: it passes LIE_VICTIM layers, the others LIE_OTHERS, so
 * merged lists overflow an 8-bit count although the counts it declares
 * (1) say nothing can. */
#define LIE_W 12
#define LIE_H 8
#define LIE_VICTIM 200
#define LIE_OTHERS 60

typedef enum { KIND_Z_UBYTE, KIND_BLEND_FLOAT, KIND_LAYERED, NUM_KINDS } kind;

static const char *kind_name(kind k)
{
    return k == KIND_Z_UBYTE ? "classic z-buffer ubyte"
         : k == KIND_BLEND_FLOAT ? "classic blend float" : "layered float";
}

/* The sentinel: no input of the damaged frame has these colours, their
 * over-blends of dyadic values are dyadic, the background is 0. */
static const IceTFloat sentinel_f[4] = { 0.123f, 0.321f, 0.231f, 0.987f };
static const IceTUByte sentinel_b[4] = { 3, 5, 7, 11 };

/* One frame's inputs for this rank. */
typedef struct {
    int width, height, layers;
    IceTUByte *ubyte;
    IceTFloat *color;   /* float colour (classic: 4 a pixel, layered 4 L) */
    IceTFloat *depth;
} inputs;

static void free_inputs(inputs *in)
{
    free(in->ubyte);
    free(in->color);
    free(in->depth);
    memset(in, 0, sizeof(*in));
}

/* Rank r's data: a pixel is active on about half the ranks; colours are
 * multiples of 1/8 scaled by alpha 1/2 or 1/4 (premultiplied, dyadic);
 * layered depths interleave across ranks.  With `sentinel`, every pixel of
 * every rank is the sentinel colour instead. */
static void make_inputs(inputs *in, kind k, int width, int height,
                        int layers, int sentinel)
{
    const int rank = th_rank(), size = th_size();
    const int n = width*height;
    int p, l;
    memset(in, 0, sizeof(*in));
    in->width = width;
    in->height = height;
    in->layers = k == KIND_LAYERED ? layers : 1;
    if (k == KIND_Z_UBYTE) {
        in->ubyte = malloc(4*(size_t)n);
        in->depth = malloc(sizeof(IceTFloat)*(size_t)n);
    } else {
        in->color = malloc(sizeof(IceTFloat)*4*(size_t)n*(size_t)in->layers);
        in->depth = malloc(sizeof(IceTFloat)*(size_t)n*(size_t)in->layers);
    }
    for (p = 0; p < n; p++) {
        /* The lying peer's frames: every pixel on every rank, so that
         * lists that meet overflow. */
        const int active = sentinel || layers > LAYERS
                           || ((p/3 + rank) % 2 == 0);
        const IceTFloat a = (p + rank) % 2 ? 0.5f : 0.25f;
        if (k == KIND_Z_UBYTE) {
            IceTUByte *c = in->ubyte + 4*p;
            if (sentinel) {
                memcpy(c, sentinel_b, 4);
            } else {
                c[0] = (IceTUByte)(rank % 2 ? 200 : 0);
                c[1] = (IceTUByte)(rank % 2 ? 0 : 200);
                c[2] = (IceTUByte)(40*(rank % 4));
                c[3] = 255;
            }
            in->depth[p] = active ? 0.125f + 0.0625f*(IceTFloat)((p + 3*rank) % 8)
                                  : 1.0f;
            continue;
        }
        for (l = 0; l < in->layers; l++) {
            IceTFloat *c = in->color + 4*((size_t)p*(size_t)in->layers + (size_t)l);
            IceTFloat *z = in->depth + (size_t)p*(size_t)in->layers + (size_t)l;
            const int used = k == KIND_BLEND_FLOAT ? active
                           : sentinel ? l == 0
                           : active && l < in->layers - (p + rank) % 3;
            if (!used) {
                c[0] = c[1] = c[2] = c[3] = 0.0f;
                *z = 1.0f;
            } else if (sentinel) {
                memcpy(c, sentinel_f, sizeof(sentinel_f));
                *z = 0.5f;
            } else {
                c[0] = a*(IceTFloat)((rank + l) % 8)/8.0f;
                c[1] = a*(IceTFloat)((p + l) % 8)/8.0f;
                c[2] = a*0.5f;
                c[3] = a;
                /* Fragments of all ranks interleave; each list is sorted. */
                *z = ((IceTFloat)(l*size + rank) + 0.5f)
                     / (IceTFloat)(in->layers*size + 1);
            }
        }
    }
}

static void set_formats(kind k)
{
    if (k == KIND_Z_UBYTE) {
        TH_COLOR(RGBA_UBYTE);
        TH_DEPTH(FLOAT);
        TH_MODE(Z_BUFFER);
        icetDisable(ICET_ORDERED_COMPOSITE);
    } else if (k == KIND_BLEND_FLOAT) {
        TH_COLOR(RGBA_FLOAT);
        TH_DEPTH(NONE);
        TH_MODE(BLEND);
        icetEnable(ICET_ORDERED_COMPOSITE);
    } else {
        TH_COLOR(RGBA_FLOAT);
        TH_DEPTH(FLOAT);
        TH_MODE(BLEND);
        icetDisable(ICET_ORDERED_COMPOSITE);
    }
}

static IceTImage run_frame(kind k, const inputs *in)
{
    static const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    icetResetTiles();
    icetAddTile(0, 0, in->width, in->height, 0);
    if (k == KIND_LAYERED) {
        return icetCompositeLayeredImage(in->color, in->depth,
                                         (IceTLayerCount)in->layers, NULL,
                                         NULL, NULL, bg);
    }
    if (k == KIND_Z_UBYTE) {
        return icetCompositeImage(in->ubyte, in->depth, NULL, NULL, NULL, bg);
    }
    return icetCompositeImage(in->color, NULL, NULL, NULL, NULL, bg);
}

/* The display rank's colours as floats (NULL if no image). */
static float *image_colors(IceTImage image, int n)
{
    float *out;
    IceTBoolean bytes;
    if (icetImageIsNull(image) || icetImageGetNumPixels(image) != n) {
        return NULL;
    }
    out = malloc(sizeof(float)*4*(size_t)n);
    bytes = icetImageGetColorFormat(image) == ICET_IMAGE_COLOR_RGBA_UBYTE;
    if (bytes) {
        const IceTUByte *c = icetImageGetColorcub(image);
        int i;
        for (i = 0; i < 4*n; i++) out[i] = (float)c[i];
    } else {
        memcpy(out, icetImageGetColorcf(image), sizeof(float)*4*(size_t)n);
    }
    return out;
}

/* A pixel of the sentinel colour, or not a number, is one nobody wrote. */
static int unwritten_pixels(const float *c, int n, kind k)
{
    int p, bad = 0;
    for (p = 0; p < n; p++) {
        const float *q = c + 4*p;
        int is_sentinel = 1, nan = 0, i;
        for (i = 0; i < 4; i++) {
            const float s = k == KIND_Z_UBYTE ? (float)sentinel_b[i]
                                               : sentinel_f[i];
            if (q[i] != s) is_sentinel = 0;
            if (!isfinite(q[i])) nan = 1;
        }
        bad += is_sentinel || nan;
    }
    return bad;
}

static int allreduce_sum(int value)
{
    int sum = 0;
    MPI_Allreduce(&value, &sum, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    return sum;
}

static void one_case(kind k, IceTEnum strategy, const char *strategy_name,
                     IceTEnum si, const char *si_name, th_corruption mode)
{
    const int victim = th_size() - 1;
    const int lie = mode == TH_CORRUPT_LIE_LAYERS;
    const int width = lie ? LIE_W : W, height = lie ? LIE_H : H;
    const int n = width*height;
    const int layers = lie ? (th_rank() == victim ? LIE_VICTIM : LIE_OTHERS)
                           : LAYERS;
    inputs clean, poison;
    IceTImage image;
    float *before = NULL, *got;
    int errors, damaged;

    th_config("corrupt peer: %s, %s/%s, %s", kind_name(k), strategy_name,
              si_name, th_corruption_name(mode));
    icetStrategy(strategy);
    icetSingleImageStrategy(si);
    set_formats(k);
    make_inputs(&clean, k, width, height, layers, 0);
    make_inputs(&poison, k, width, height, layers, 1);

    /* A clean frame: what the frame after the damage must give again.
     * The lying peer's frame overflows honestly here (an error is
     * expected: counts that overflow are reported). */
    th_corrupt_set(TH_CORRUPT_NONE, -1);
    image = run_frame(k, &clean);
    if (!lie) TH_CHECK_NO_ICET_ERROR();
    (void)icetGetError();
    if (th_rank() == 0) before = image_colors(image, n);

    /* The sentinel frame, then the damaged one. */
    image = run_frame(k, &poison);
    TH_CHECK_NO_ICET_ERROR();
    th_corrupt_set(mode, victim);
    image = run_frame(k, &clean);
    errors = allreduce_sum(icetGetError() != ICET_NO_ERROR);
    damaged = allreduce_sum(th_corrupt_count());
    th_corrupt_set(TH_CORRUPT_NONE, -1);
    /* A lie is found where a merge must cut a list that the declared
     * counts said would fit (an error); a merge that blends at once has
     * nothing to cut and composites every fragment. */
    TH_CHECK(damaged == 0 || errors > 0 || lie,
             "%d damaged messages, no rank raised an error", damaged);
    if (th_rank() == 0 && (got = image_colors(image, n)) != NULL) {
        const int bad = unwritten_pixels(got, n, k);
        TH_CHECK(bad == 0, "%d of %d pixels were never written", bad, n);
        free(got);
    }

    /* Recovery: the same clean frame, the same pixels. */
    image = run_frame(k, &clean);
    if (!lie) TH_CHECK_NO_ICET_ERROR();
    (void)icetGetError();
    if (th_rank() == 0) {
        got = image_colors(image, n);
        TH_CHECK(got != NULL && before != NULL, "no image after the damage");
        if (got != NULL && before != NULL) {
            TH_CHECK(memcmp(got, before, sizeof(float)*4*(size_t)n) == 0,
                     "the frame after the damage differs from before it");
        }
        free(got);
    }
    free(before);
    free_inputs(&clean);
    free_inputs(&poison);
    th_config_end();
}

int t_corrupt_peer(void)
{
    static const struct { IceTEnum s; const char *name; } strategies[] = {
        { ICET_STRATEGY_DIRECT, "direct" },
        { ICET_STRATEGY_SPLIT, "split" },
        { ICET_STRATEGY_REDUCE, "reduce" },
        { ICET_STRATEGY_VTREE, "vtree" },
    };
    static const char *si_names[TH_NUM_SI] = {
        "automatic", "bswap", "tree", "radixk", "radixkr", "bswap-folding" };
    IceTCommunicator comm = th_corrupt_comm(
        icetCreateMPICommunicator(MPI_COMM_WORLD));
    IceTContext context = icetCreateContext(comm);
    const char *only = getenv("TH_CORRUPT_ONLY");
    int k, m, i;

    icetDiagnostics(getenv("TH_CORRUPT_DIAG") ? ICET_DIAG_FULL
                                              : ICET_DIAG_OFF);
    for (k = 0; k < NUM_KINDS; k++) {
        for (m = TH_CORRUPT_USED_MORE; m < TH_CORRUPT_NUM_MODES; m++) {
            if (only != NULL && atoi(only) != m) continue;
            if (k != KIND_LAYERED && (m == TH_CORRUPT_PIXEL_COUNT
                                      || m == TH_CORRUPT_LIE_LAYERS)) {
                continue;
            }
            for (i = 0; i < TH_NUM_SI; i++) {
                one_case((kind)k, ICET_STRATEGY_SEQUENTIAL, "sequential",
                         th_si_strategies[i], si_names[i], (th_corruption)m);
            }
            for (i = 0; i < (int)(sizeof(strategies)/sizeof(strategies[0]));
                 i++) {
                one_case((kind)k, strategies[i].s, strategies[i].name,
                         ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC, "automatic",
                         (th_corruption)m);
            }
        }
    }
    icetDestroyContext(context);
    comm->Destroy(comm);
    return 0;
}
