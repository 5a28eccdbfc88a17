/* ranks: 1 2 4 */
/* t_timing.c - icetWallTime, the phase timers adding to their *_TIME
 * variables, the frame timer, icetStateResetTiming, and the errors of
 * overlapping or mismatched timers; a layered frame's merges counted in
 * ICET_BLEND_TIME and in ICET_LAYER_MERGE_TIME. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include <mpi.h>

/* Waits until the wall clock has advanced by at least `seconds`. */
static void spin(double seconds)
{
    double start = icetWallTime();
    while (icetWallTime() - start < seconds) {
    }
}

static double get_double(IceTEnum pname)
{
    IceTDouble value = -1.0;
    icetGetDoublev(pname, &value);
    return value;
}

static int get_int(IceTEnum pname)
{
    IceTInt value = -1;
    icetGetIntegerv(pname, &value);
    return (int)value;
}

typedef void (*timer_fn)(void);

static void phase_timers(void)
{
    static const struct {
        const char *name;
        timer_fn begin, end;
        IceTEnum pname;
    } timers[] = {
        { "render", icetTimingRenderBegin, icetTimingRenderEnd, 0x00C1 },
        { "buffer read", icetTimingBufferReadBegin, icetTimingBufferReadEnd,
          0x00C2 },
        { "buffer write", icetTimingBufferWriteBegin,
          icetTimingBufferWriteEnd, 0x00C3 },
        { "compress", icetTimingCompressBegin, icetTimingCompressEnd,
          0x00C4 },
        { "interlace", icetTimingInterlaceBegin, icetTimingInterlaceEnd,
          0x00C5 },
        { "blend", icetTimingBlendBegin, icetTimingBlendEnd,
          0x00C6 /* ICET_BLEND_TIME == ICET_COMPARE_TIME */ },
        { "collect", icetTimingCollectBegin, icetTimingCollectEnd, 0x00C8 },
    };
    int n = (int)(sizeof(timers) / sizeof(timers[0]));
    int i, j;

    for (i = 0; i < n; i++) {
        double first;
        th_config("timing: %s timer adds to its own variable only",
                  timers[i].name);
        icetStateResetTiming();
        timers[i].begin();
        TH_CHECK_INT(get_int(ICET_SUBFUNC_TIME_ID), timers[i].pname);
        spin(0.001);
        timers[i].end();
        TH_CHECK_INT(get_int(ICET_SUBFUNC_TIME_ID), 0);
        first = get_double(timers[i].pname);
        TH_CHECK(first >= 0.001 && first < 10.0, "%s time %g after 1 ms",
                 timers[i].name, first);
        timers[i].begin();
        spin(0.001);
        timers[i].end();
        TH_CHECK(get_double(timers[i].pname) >= first + 0.001,
                 "%s time did not accumulate: %g then %g", timers[i].name,
                 first, get_double(timers[i].pname));
        for (j = 0x00C1; j <= 0x00C9; j++) {
            if ((IceTEnum)j == timers[i].pname) continue;
            TH_CHECK(get_double((IceTEnum)j) == 0.0,
                     "%s timer changed 0x%X", timers[i].name, j);
        }
        TH_CHECK_NO_ICET_ERROR();
        th_config_end();
    }
}

/* The merge timer adds what it measures to ICET_LAYER_MERGE_TIME and to
 * ICET_BLEND_TIME, and to nothing else. */
static void layer_merge_timer(void)
{
    int j;
    th_config("timing: the layer merge timer adds to merge and blend time");
    icetStateResetTiming();
    icetTimingLayerMergeBegin();
    spin(0.001);
    icetTimingLayerMergeEnd();
    TH_CHECK_INT(get_int(ICET_SUBFUNC_TIME_ID), 0);
    TH_CHECK(get_double(ICET_LAYER_MERGE_TIME) >= 0.001,
             "merge time %g after 1 ms", get_double(ICET_LAYER_MERGE_TIME));
    TH_CHECK(get_double(ICET_BLEND_TIME) == get_double(ICET_LAYER_MERGE_TIME),
             "blend time %g, merge time %g", get_double(ICET_BLEND_TIME),
             get_double(ICET_LAYER_MERGE_TIME));
    icetTimingBlendBegin();
    spin(0.001);
    icetTimingBlendEnd();
    TH_CHECK(get_double(ICET_BLEND_TIME)
             >= get_double(ICET_LAYER_MERGE_TIME) + 0.001,
             "a blend after the merge: blend %g, merge %g",
             get_double(ICET_BLEND_TIME), get_double(ICET_LAYER_MERGE_TIME));
    for (j = 0x00C1; j <= 0x00C9; j++) {
        if (j == 0x00C6) continue;
        TH_CHECK(get_double((IceTEnum)j) == 0.0,
                 "merge timer changed 0x%X", j);
    }
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

/* A real layered frame: programs written for the fork read ICET_BLEND_TIME
 * as the layered compositing time, so it is not 0 where ranks merge, and
 * it holds the merges (ICET_LAYER_MERGE_TIME) and the final blend. */
static void layered_frame_times(void)
{
    enum { W = 192, H = 128, L = 2 };
    static IceTFloat color[4*L*W*H], depth[L*W*H];
    const IceTFloat bg[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    int rank = th_rank(), size = th_size();
    IceTImage image;
    double blend, merge, any_merge = 0.0;
    int p, l;

    th_config("timing: a layered frame's blend time holds its merges");
    for (p = 0; p < W*H; p++) {
        for (l = 0; l < L; l++) {
            IceTFloat a = 0.25f + 0.125f*(IceTFloat)((p + rank + l) % 4);
            color[4*(L*p + l) + 0] = 0.5f*a;
            color[4*(L*p + l) + 1] = 0.25f*a;
            color[4*(L*p + l) + 2] = 0.125f*a;
            color[4*(L*p + l) + 3] = a;
            /* Fragments of all ranks interleave in depth. */
            depth[L*p + l] = ((IceTFloat)(l*size + rank) + 0.5f)
                             / (IceTFloat)(L*size);
        }
    }
    icetResetTiles();
    icetAddTile(0, 0, W, H, 0);
    TH_COLOR(RGBA_FLOAT);
    TH_DEPTH(FLOAT);
    TH_MODE(BLEND);
    icetStrategy(ICET_STRATEGY_SEQUENTIAL);
    icetSingleImageStrategy(ICET_SINGLE_IMAGE_STRATEGY_RADIXK);
    image = icetCompositeLayeredImage(color, depth, L, NULL, NULL, NULL, bg);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(rank != 0 || !icetImageIsNull(image), "no image on rank 0");
    blend = get_double(ICET_BLEND_TIME);
    merge = get_double(ICET_LAYER_MERGE_TIME);
    TH_CHECK(blend >= merge && merge >= 0.0, "blend %g < merge %g", blend,
             merge);
    TH_CHECK(rank != 0 || blend > 0.0, "display rank: blend time %g", blend);
    MPI_Allreduce(&merge, &any_merge, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    TH_CHECK(size == 1 || any_merge > 0.0, "%d ranks merged in no time",
             size);
    th_config_end();
}

static void frame_timer(void)
{
    double render, total;

    th_config("timing: the frame timer encloses phase timers");
    icetStateResetTiming();
    icetTimingDrawFrameBegin();
    TH_CHECK_INT(get_int(ICET_DRAW_TIME_ID), ICET_TOTAL_DRAW_TIME);
    icetTimingRenderBegin();
    spin(0.002);
    icetTimingRenderEnd();
    icetTimingCompressBegin();
    spin(0.001);
    icetTimingCompressEnd();
    icetTimingDrawFrameEnd();
    TH_CHECK_INT(get_int(ICET_DRAW_TIME_ID), 0);
    render = get_double(ICET_RENDER_TIME);
    total = get_double(ICET_TOTAL_DRAW_TIME);
    TH_CHECK(render >= 0.002, "render time %g", render);
    TH_CHECK(total >= render + get_double(ICET_COMPRESS_TIME),
             "total %g below its parts", total);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("timing: icetStateResetTiming zeroes times and bytes sent");
    icetStateSetInteger(ICET_BYTES_SENT, 123);
    icetStateSetDouble(ICET_COMPOSITE_TIME, 4.5);
    icetStateResetTiming();
    TH_CHECK(get_double(ICET_RENDER_TIME) == 0.0
             && get_double(ICET_COMPRESS_TIME) == 0.0
             && get_double(ICET_COMPOSITE_TIME) == 0.0
             && get_double(ICET_TOTAL_DRAW_TIME) == 0.0, "times not zeroed");
    TH_CHECK_INT(get_int(ICET_BYTES_SENT), 0);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void misuse(void)
{
    th_config("timing: a second phase timer while one runs is an error");
    icetStateResetTiming();
    icetTimingRenderBegin();
    icetTimingCompressBegin();
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK_INT(get_int(ICET_SUBFUNC_TIME_ID), ICET_RENDER_TIME);
    icetTimingCompressEnd();
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetTimingRenderEnd();
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(get_double(ICET_COMPRESS_TIME) == 0.0, "compress time counted");
    TH_CHECK(get_double(ICET_RENDER_TIME) >= 0.0, "render time negative");
    th_config_end();

    th_config("timing: ending a timer that never began is an error");
    icetTimingCollectEnd();
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetTimingDrawFrameEnd();
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK(get_double(ICET_COLLECT_TIME) == 0.0
             && get_double(ICET_TOTAL_DRAW_TIME) == 0.0, "time counted");
    th_config_end();

    th_config("timing: a frame timer inside a frame timer is an error");
    icetTimingDrawFrameBegin();
    icetTimingDrawFrameBegin();
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetTimingDrawFrameEnd();
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(get_int(ICET_DRAW_TIME_ID), 0);
    th_config_end();
}

int t_timing(void)
{
    IceTContext context = icetCreateContext(th_comm());
    double a, b;

    th_config("timing: icetWallTime never goes backwards");
    a = icetWallTime();
    spin(0.0005);
    b = icetWallTime();
    TH_CHECK(a > 0.0 && b >= a + 0.0005, "wall time %g then %g", a, b);
    th_config_end();

    phase_timers();
    layer_merge_timer();
    layered_frame_times();
    frame_timer();
    icetDiagnostics(ICET_DIAG_OFF);
    misuse();
    icetDestroyContext(context);
    return 0;
}
