/* harness.h - the test harness shared by every test program.
 *
 * One driver executable (icetTests) holds every test.  A test is a file
 * tests/t_<name>.c that defines
 *
 *     int t_<name>(void);
 *
 * and whose first line is a comment listing the rank counts it runs at:
 *
 *     / * ranks: 1 2 3 4 8 * /      (without the spaces inside the markers)
 *
 * CMake registers one CTest test per (file, rank count), named
 * t_<name>.np<N>, which runs `mpiexec -n N icetTests t_<name>`; inside that
 * one launch the test runs as many configurations as it likes.  A test runs
 * on every rank of MPI_COMM_WORLD and makes its own IceT contexts from
 * th_comm().
 *
 * Checks are local (any rank may fail one); th_config_end() is collective
 * and reports a configuration as passed only if every rank passed it.  The
 * driver prints a closing line "N passed, N failed" and exits non-zero if
 * anything failed.
 */

#ifndef ICET_TEST_HARNESS_H
#define ICET_TEST_HARNESS_H

#include <IceT.h>
#include <stddef.h>

/* This process in MPI_COMM_WORLD. */
int th_rank(void);
int th_size(void);
/* An IceT communicator over MPI_COMM_WORLD, owned by the harness; pass it to
 * icetCreateContext (which duplicates it). */
IceTCommunicator th_comm(void);

/* Begins a named configuration ("bswap 4 ranks 7x3 ubyte").  Collective. */
void th_config(const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* Ends it: every rank's failures are combined; rank 0 prints one line
 * "ok: <name>" or "FAILED: <name>".  Returns 1 if all ranks passed.
 * Collective. */
int th_config_end(void);

/* Records a failure of the current configuration on this rank and prints
 * it with rank, file and line.  Returns 0 so checks can be chained. */
int th_fail(const char *file, int line, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* th_pass_() rather than 1, so a constant condition used as a statement
 * does not warn "statement with no effect". */
static inline int th_pass_(void) { return 1; }
#define TH_CHECK(cond, ...) \
    ((cond) ? th_pass_() : th_fail(__FILE__, __LINE__, __VA_ARGS__))
/* Evaluates each argument once. */
#define TH_CHECK_INT(actual, expected)                                       \
    th_check_int((long long)(actual), (long long)(expected), #actual,        \
                 __FILE__, __LINE__)
int th_check_int(long long actual, long long expected, const char *what,
                 const char *file, int line);
/* Calls icetGetError() (which clears it) and compares. */
#define TH_CHECK_ICET_ERROR(expected)                                        \
    th_check_icet_error((expected), __FILE__, __LINE__)
#define TH_CHECK_NO_ICET_ERROR() TH_CHECK_ICET_ERROR(ICET_NO_ERROR)
int th_check_icet_error(IceTEnum expected, const char *file, int line);

/* Byte comparison that reports the first difference. */
#define TH_CHECK_BYTES(actual, expected, n) \
    th_check_bytes((actual), (expected), (n), #actual, __FILE__, __LINE__)
int th_check_bytes(const void *actual, const void *expected, size_t n,
                   const char *what, const char *file, int line);

/* Failures of this rank over the whole test so far. */
int th_failures(void);

/* Harness self-tests: failures recorded between these two calls are
 * counted instead of reported (they do not fail the configuration);
 * th_expect_failures_end() returns how many there were.  Local. */
void th_expect_failures_begin(void);
int th_expect_failures_end(void);

/* Deterministic random numbers (xorshift), independent of libc. */
typedef struct { unsigned long long s; } th_rng;
void th_rng_seed(th_rng *rng, unsigned long long seed);
unsigned int th_rng_u32(th_rng *rng);
/* Uniform in [0, 1). */
double th_rng_unit(th_rng *rng);
/* Uniform integer in [lo, hi]. */
int th_rng_range(th_rng *rng, int lo, int hi);

/* Shorthands for the settings tests change most:
 * TH_COLOR(RGBA_UBYTE), TH_DEPTH(NONE), TH_MODE(BLEND). */
#define TH_COLOR(f) icetSetColorFormat(ICET_IMAGE_COLOR_##f)
#define TH_DEPTH(f) icetSetDepthFormat(ICET_IMAGE_DEPTH_##f)
#define TH_MODE(m)  icetCompositeMode(ICET_COMPOSITE_MODE_##m)
#define TH_SINGLE_IMAGE(s) \
    icetSingleImageStrategy(ICET_SINGLE_IMAGE_STRATEGY_##s)

/* Every single-image strategy, the default (automatic) first. */
#define TH_NUM_SI 6
extern const IceTEnum th_si_strategies[TH_NUM_SI];

#endif /* ICET_TEST_HARNESS_H */
