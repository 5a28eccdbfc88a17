/* harness.c - bookkeeping behind the checks of harness.h.
 *
 * Checks count failures per rank; th_config_end() reduces them over
 * MPI_COMM_WORLD so a configuration passes only when every rank passed.
 * The driver (driver.c) brackets each test with th__begin_test() and
 * th__end_test() from harness_internal.h.
 */

#include "harness.h"
#include "harness_internal.h"

#include <mpi.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define TH_NAME_MAX 256

static int g_rank = 0;
static int g_size = 1;
static IceTCommunicator g_comm = NULL;
static int g_quiet = 0;

static char g_config[TH_NAME_MAX];
static int g_in_config = 0;
static int g_config_failures = 0;   /* this rank, current configuration */
static int g_stray_failures = 0;    /* this rank, outside any configuration */
static int g_test_failures = 0;     /* this rank, whole test */
static int g_configs_passed = 0;    /* reduced results, whole test */
static int g_configs_failed = 0;

static int g_expect_depth = 0;      /* >0 inside th_expect_failures_begin */
static int g_expected = 0;

void th__init(IceTCommunicator comm, int quiet)
{
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    g_comm = comm;
    g_quiet = quiet;
}

int th_rank(void) { return g_rank; }
int th_size(void) { return g_size; }
IceTCommunicator th_comm(void) { return g_comm; }

static void vformat_name(const char *format, va_list ap)
{
    int n = vsnprintf(g_config, sizeof(g_config), format, ap);
    if (n < 0) {
        strcpy(g_config, "(bad configuration name)");
    }
}

/* A cheap hash of the configuration name, so ranks that drifted apart
 * (different configuration sequences) are noticed instead of silently
 * combining unrelated results. */
static unsigned int name_hash(const char *s)
{
    unsigned int h = 2166136261u;
    for (; *s; s++) {
        h = (h ^ (unsigned char)*s) * 16777619u;
    }
    return h;
}

/* Collective close of the current configuration; `extra` is a local
 * failure reason added by the harness itself (or NULL). */
static int end_config(const char *extra)
{
    int local[2], sum[2];
    unsigned int h[2], hmin[2];
    int passed, depth;

    /* the harness's own findings are never swallowed by expect mode */
    depth = g_expect_depth;
    g_expect_depth = 0;
    if (extra) {
        th_fail("harness", 0, "%s", extra);
    }

    /* min of hash and of its complement gives min and max in one reduce */
    h[0] = name_hash(g_config);
    h[1] = ~h[0];
    MPI_Allreduce(h, hmin, 2, MPI_UNSIGNED, MPI_MIN, MPI_COMM_WORLD);
    if (hmin[0] != ~hmin[1]) {
        th_fail("harness", 0, "ranks disagree on the configuration name "
                "(this rank: \"%s\")", g_config);
    }
    g_expect_depth = depth;

    local[0] = g_config_failures > 0;
    local[1] = g_config_failures;
    MPI_Allreduce(local, sum, 2, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    passed = sum[0] == 0;
    if (passed) {
        g_configs_passed++;
        if (g_rank == 0 && !g_quiet) {
            printf("ok: %s\n", g_config);
        }
    } else {
        g_configs_failed++;
        if (g_rank == 0) {
            printf("FAILED: %s (%d check(s) on %d rank(s))\n",
                   g_config, sum[1], sum[0]);
        }
    }
    if (g_rank == 0) {
        fflush(stdout);
    }
    g_in_config = 0;
    g_config_failures = 0;
    return passed;
}

void th_config(const char *format, ...)
{
    va_list ap;
    if (g_in_config) {
        end_config("th_config() called before th_config_end() of the "
                   "previous configuration");
    }
    va_start(ap, format);
    vformat_name(format, ap);
    va_end(ap);
    g_in_config = 1;
    g_config_failures = 0;
}

int th_config_end(void)
{
    if (!g_in_config) {
        strcpy(g_config, "(th_config_end without th_config)");
        g_in_config = 1;
        g_config_failures = 0;
        return end_config("th_config_end() called without th_config()");
    }
    return end_config(NULL);
}

int th_fail(const char *file, int line, const char *format, ...)
{
    va_list ap;
    if (g_expect_depth > 0) {
        /* Harness self-test: count, stay silent, do not fail. */
        g_expected++;
        return 0;
    }
    if (g_in_config) {
        g_config_failures++;
    } else {
        g_stray_failures++;
    }
    g_test_failures++;
    fprintf(stdout, "rank %d: %s:%d: check FAILED in \"%s\": ", g_rank,
            file, line, g_in_config ? g_config : "(no configuration)");
    va_start(ap, format);
    vfprintf(stdout, format, ap);
    va_end(ap);
    fputc('\n', stdout);
    fflush(stdout);
    return 0;
}

int th_check_int(long long actual, long long expected, const char *what,
                 const char *file, int line)
{
    if (actual == expected) {
        return 1;
    }
    return th_fail(file, line, "%s = %lld, expected %lld", what, actual,
                   expected);
}

static const char *error_name(IceTEnum e)
{
    switch (e) {
    case ICET_NO_ERROR: return "ICET_NO_ERROR";
    case ICET_SANITY_CHECK_FAIL: return "ICET_SANITY_CHECK_FAIL";
    case ICET_INVALID_ENUM: return "ICET_INVALID_ENUM";
    case ICET_BAD_CAST: return "ICET_BAD_CAST";
    case ICET_OUT_OF_MEMORY: return "ICET_OUT_OF_MEMORY";
    case ICET_INVALID_OPERATION: return "ICET_INVALID_OPERATION";
    case ICET_INVALID_VALUE: return "ICET_INVALID_VALUE";
    default: return "unknown error";
    }
}

int th_check_icet_error(IceTEnum expected, const char *file, int line)
{
    IceTEnum actual = icetGetError();
    if (actual == expected) {
        return 1;
    }
    return th_fail(file, line, "icetGetError() = 0x%08x (%s), expected "
                   "0x%08x (%s)", (unsigned)actual, error_name(actual),
                   (unsigned)expected, error_name(expected));
}

int th_check_bytes(const void *actual, const void *expected, size_t n,
                   const char *what, const char *file, int line)
{
    const unsigned char *a = (const unsigned char *)actual;
    const unsigned char *e = (const unsigned char *)expected;
    size_t i, first = 0, ndiff = 0;

    if (n == 0) {
        return 1;
    }
    if (a == NULL || e == NULL) {
        return th_fail(file, line, "%s: NULL buffer in a %lu-byte comparison",
                       what, (unsigned long)n);
    }
    for (i = 0; i < n; i++) {
        if (a[i] != e[i]) {
            if (ndiff == 0) {
                first = i;
            }
            ndiff++;
        }
    }
    if (ndiff == 0) {
        return 1;
    }
    return th_fail(file, line, "%s: %lu of %lu bytes differ; first at offset "
                   "%lu: 0x%02x, expected 0x%02x", what, (unsigned long)ndiff,
                   (unsigned long)n, (unsigned long)first, a[first],
                   e[first]);
}

int th_failures(void) { return g_test_failures; }

void th_expect_failures_begin(void)
{
    if (g_expect_depth++ == 0) {
        g_expected = 0;
    }
}

int th_expect_failures_end(void)
{
    if (g_expect_depth > 0) {
        g_expect_depth--;
    }
    return g_expected;
}

/* ---- random numbers ---- */

/* splitmix64 turns any seed (0 included) into a well-mixed nonzero state;
 * xorshift64* then produces the stream. */
void th_rng_seed(th_rng *rng, unsigned long long seed)
{
    unsigned long long z = seed + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    rng->s = z ? z : 0x2545F4914F6CDD1Dull;
}

static unsigned long long rng_next64(th_rng *rng)
{
    unsigned long long x = rng->s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    rng->s = x;
    return x * 0x2545F4914F6CDD1Dull;
}

unsigned int th_rng_u32(th_rng *rng)
{
    return (unsigned int)(rng_next64(rng) >> 32);
}

double th_rng_unit(th_rng *rng)
{
    /* 53 random bits: every value is exact and < 1. */
    return (double)(rng_next64(rng) >> 11) * (1.0 / 9007199254740992.0);
}

int th_rng_range(th_rng *rng, int lo, int hi)
{
    unsigned long long span;
    if (hi <= lo) {
        return lo;
    }
    span = (unsigned long long)((long long)hi - (long long)lo) + 1u;
    /* span <= 2^32, so the product fits in 64 bits */
    return (int)((long long)lo +
                 (long long)((th_rng_u32(rng) * span) >> 32));
}

/* ---- driver hooks ---- */

void th__begin_test(void)
{
    g_in_config = 0;
    g_config_failures = 0;
    g_stray_failures = 0;
    g_test_failures = 0;
    g_configs_passed = 0;
    g_configs_failed = 0;
    g_expect_depth = 0;
    g_expected = 0;
}

void th__end_test(const char *name, int returned, int leaked_context,
                  int *passed, int *failed)
{
    int local[3], sum[3];

    if (g_in_config) {
        end_config("test returned inside a configuration (missing "
                   "th_config_end)");
    }
    g_expect_depth = 0;

    local[0] = returned != 0;
    local[1] = leaked_context != 0;
    local[2] = g_stray_failures;
    MPI_Allreduce(local, sum, 3, MPI_INT, MPI_SUM, MPI_COMM_WORLD);

    /* A test that fails outside its configurations counts as one extra
     * failed configuration; a test with no configuration at all that
     * passed counts as one passed configuration. */
    if (sum[0] || sum[1] || sum[2]) {
        g_configs_failed++;
        if (g_rank == 0) {
            printf("FAILED: %s (nonzero return on %d rank(s), IceT context "
                   "left current on %d, %d check(s) outside "
                   "configurations)\n", name, sum[0], sum[1], sum[2]);
        }
    } else if (g_configs_passed + g_configs_failed == 0) {
        g_configs_passed++;
        if (g_rank == 0 && !g_quiet) {
            printf("ok: %s\n", name);
        }
    }
    *passed = g_configs_passed;
    *failed = g_configs_failed;
}

const IceTEnum th_si_strategies[TH_NUM_SI] = {
    ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC, ICET_SINGLE_IMAGE_STRATEGY_BSWAP,
    ICET_SINGLE_IMAGE_STRATEGY_TREE, ICET_SINGLE_IMAGE_STRATEGY_RADIXK,
    ICET_SINGLE_IMAGE_STRATEGY_RADIXKR, ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING
};
