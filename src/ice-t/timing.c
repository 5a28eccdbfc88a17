/* timing.c - wall clock and the *_TIME state variables.
 *
 * Phase timers share one "running sub-timer" pair of state variables, so
 * at most one runs at a time; the frame timer has its own pair and
 * encloses them.  Mismatched calls are reported and ignored.
 */

#if !defined(_WIN32) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>
#include <IceTDevTiming.h>

#include "context_private.h"

#ifdef _WIN32
#include <windows.h>
#else
#include <time.h>
#endif

IceTDouble
icetWallTime(void)
{
#ifdef _WIN32
    static LARGE_INTEGER frequency;
    LARGE_INTEGER now;
    if (frequency.QuadPart == 0) QueryPerformanceFrequency(&frequency);
    QueryPerformanceCounter(&now);
    return (IceTDouble)now.QuadPart / (IceTDouble)frequency.QuadPart;
#else
    struct timespec now;
    if (clock_gettime(CLOCK_MONOTONIC, &now) != 0) return 0.0;
    return (IceTDouble)now.tv_sec + 1.0e-9 * (IceTDouble)now.tv_nsec;
#endif
}

/* Every accumulated time; ICET_BLEND_TIME is ICET_COMPARE_TIME. */
static const IceTEnum accumulated_times[] = {
    ICET_RENDER_TIME, ICET_BUFFER_READ_TIME, ICET_BUFFER_WRITE_TIME,
    ICET_COMPRESS_TIME, ICET_INTERLACE_TIME, ICET_BLEND_TIME,
    ICET_COMPOSITE_TIME, ICET_COLLECT_TIME, ICET_TOTAL_DRAW_TIME,
    ICET_LAYER_MERGE_TIME
};

void
icetStateResetTiming(void)
{
    static const IceTInt no_bytes = 0;
    size_t i;
    if (icetStateCurrentOrError("icetStateResetTiming") == NULL) return;
    for (i = 0; i < sizeof(accumulated_times) / sizeof(IceTEnum); i++) {
        icetStateSetDouble(accumulated_times[i], 0.0);
    }
    icetStateSetIntegerv(ICET_BYTES_SENT, 1, &no_bytes);
    icetStateSetIntegerv(ICET_LAYER_FRAGMENTS_BLENDED, 1, &no_bytes);
}

static void
timer_begin(IceTEnum start_pname, IceTEnum id_pname,
            IceTEnum timer, const char *caller)
{
    IceTInt running = 0;
    IceTDouble now;
    if (icetStateCurrentOrError(caller) == NULL) return;
    if (icetStatePeekInteger(id_pname, &running) && running != 0) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "%s: timer 0x%X started while timer 0x%X runs",
                       caller, (unsigned)timer, (unsigned)running);
        return;
    }
    icetStateSetInteger(id_pname, (IceTInt)timer);
    /* Read the clock last, so the timer leaves out its own bookkeeping. */
    now = icetWallTime();
    icetStateSetDoublev(start_pname, 1, &now);
}

/* Returns the time added to `timer` (0 on a bookkeeping error). */
static IceTDouble
timer_end(IceTEnum start_pname, IceTEnum id_pname,
          IceTEnum timer, const char *caller)
{
    IceTInt running = 0;
    IceTDouble start = 0.0, total = 0.0, elapsed;
    if (icetStateCurrentOrError(caller) == NULL) return 0.0;
    if (!icetStatePeekInteger(id_pname, &running)
        || running != (IceTInt)timer
        || !icetStatePeekDouble(start_pname, &start)) {
        icetRaiseError(ICET_SANITY_CHECK_FAIL,
                       "%s: timer 0x%X ended but timer 0x%X was running",
                       caller, (unsigned)timer, (unsigned)running);
        return 0.0;
    }
    elapsed = icetWallTime() - start;
    if (elapsed < 0.0) elapsed = 0.0;
    icetStatePeekDouble(timer, &total);
    icetStateSetDouble(timer, total + elapsed);
    icetStateSetInteger(id_pname, 0);
    return elapsed;
}

#define SUBTIMER(name, timer)                                               \
    void icetTiming##name##Begin(void)                                      \
    {                                                                       \
        timer_begin(ICET_SUBFUNC_START_TIME, ICET_SUBFUNC_TIME_ID, timer,   \
                    "icetTiming" #name "Begin");                            \
    }                                                                       \
    void icetTiming##name##End(void)                                        \
    {                                                                       \
        timer_end(ICET_SUBFUNC_START_TIME, ICET_SUBFUNC_TIME_ID, timer,     \
                  "icetTiming" #name "End");                                \
    }

SUBTIMER(Render, ICET_RENDER_TIME)
SUBTIMER(BufferRead, ICET_BUFFER_READ_TIME)
SUBTIMER(BufferWrite, ICET_BUFFER_WRITE_TIME)
SUBTIMER(Compress, ICET_COMPRESS_TIME)
SUBTIMER(Interlace, ICET_INTERLACE_TIME)
SUBTIMER(Blend, ICET_BLEND_TIME)
SUBTIMER(Collect, ICET_COLLECT_TIME)

/* Merging fragment lists is a layered frame's compositing: programs written
 * for the fork read ICET_BLEND_TIME as that time, so the merge counts there
 * too and ICET_LAYER_MERGE_TIME is its share. */
void icetTimingLayerMergeBegin(void)
{
    timer_begin(ICET_SUBFUNC_START_TIME, ICET_SUBFUNC_TIME_ID,
                ICET_LAYER_MERGE_TIME, "icetTimingLayerMergeBegin");
}
void icetTimingLayerMergeEnd(void)
{
    IceTDouble elapsed = timer_end(ICET_SUBFUNC_START_TIME,
                                   ICET_SUBFUNC_TIME_ID,
                                   ICET_LAYER_MERGE_TIME,
                                   "icetTimingLayerMergeEnd");
    IceTDouble blend = 0.0;
    if (elapsed > 0.0 && icetStatePeekDouble(ICET_BLEND_TIME, &blend)) {
        icetStateSetDouble(ICET_BLEND_TIME, blend + elapsed);
    }
}

void
icetTimingDrawFrameBegin(void)
{
    timer_begin(ICET_DRAW_START_TIME, ICET_DRAW_TIME_ID,
                ICET_TOTAL_DRAW_TIME, "icetTimingDrawFrameBegin");
}

void
icetTimingDrawFrameEnd(void)
{
    timer_end(ICET_DRAW_START_TIME, ICET_DRAW_TIME_ID,
              ICET_TOTAL_DRAW_TIME, "icetTimingDrawFrameEnd");
}
