/* ranks: 1 2 */
/* t_timing.c - icetWallTime, the phase timers adding to their *_TIME
 * variables, the frame timer, icetStateResetTiming, and the errors of
 * overlapping or mismatched timers. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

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
    frame_timer();
    icetDiagnostics(ICET_DIAG_OFF);
    misuse();
    icetDestroyContext(context);
    return 0;
}
