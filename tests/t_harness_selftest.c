/* ranks: 1 2 3 8 */
/* t_harness_selftest.c - the harness's own checks: the random stream is
 * deterministic and pinned (reference images depend on it), and failed
 * checks are counted without reporting while self-testing. */

#include "harness.h"

#include <IceTDevImage.h>
#include <mpi.h>
#include <string.h>

static void rng_determinism(void)
{
    th_rng a, b, c;
    int i, same = 1, differ = 0;

    th_config("rng: same seed, same stream; other seed, other stream");
    th_rng_seed(&a, 12345);
    th_rng_seed(&b, 12345);
    th_rng_seed(&c, 12346);
    for (i = 0; i < 1000; i++) {
        unsigned int x = th_rng_u32(&a), y = th_rng_u32(&b);
        same &= x == y;
        differ += x != th_rng_u32(&c);
    }
    TH_CHECK(same, "two generators with seed 12345 diverged");
    TH_CHECK(differ > 990, "seeds 12345 and 12346 agree on %d of 1000 draws",
             1000 - differ);
    th_config_end();

    /* Pinned values (splitmix64 seeding + xorshift64*, high 32 bits,
     * computed independently): the generator must not change silently,
     * since every random-image test's coverage is tied to it. */
    th_config("rng: pinned first values of seed 0 and seed 1");
    th_rng_seed(&a, 0);
    TH_CHECK_INT(th_rng_u32(&a), 0x7bbcb40du);
    TH_CHECK_INT(th_rng_u32(&a), 0xde7fe413u);
    th_rng_seed(&a, 1);
    TH_CHECK_INT(th_rng_u32(&a), 0x4b46a55du);
    th_config_end();
}

static void rng_ranges(void)
{
    th_rng r;
    int i, lo_seen = 0, hi_seen = 0, in_range = 1, unit_ok = 1;
    int hist[7] = {0};

    th_config("rng: range bounds inclusive, unit interval half-open");
    th_rng_seed(&r, 99);
    for (i = 0; i < 7000; i++) {
        int v = th_rng_range(&r, -3, 3);
        double u = th_rng_unit(&r);
        in_range &= v >= -3 && v <= 3;
        if (v >= -3 && v <= 3) {
            hist[v + 3]++;
        }
        lo_seen |= v == -3;
        hi_seen |= v == 3;
        unit_ok &= u >= 0.0 && u < 1.0;
    }
    TH_CHECK(in_range, "th_rng_range(-3, 3) left [-3, 3]");
    TH_CHECK(lo_seen && hi_seen, "th_rng_range never reached a bound");
    for (i = 0; i < 7; i++) {
        /* 1000 expected; 6 sigma is about 190 */
        TH_CHECK(hist[i] > 800 && hist[i] < 1200,
                 "value %d drawn %d times of 7000", i - 3, hist[i]);
    }
    TH_CHECK(unit_ok, "th_rng_unit left [0, 1)");
    TH_CHECK_INT(th_rng_range(&r, 5, 5), 5);
    TH_CHECK_INT(th_rng_range(&r, 5, 4), 5);
    for (i = 0; i < 100; i++) {
        int v = th_rng_range(&r, -2147483647 - 1, 2147483647);
        (void)v; /* full range: must not overflow (UBSan watches) */
    }
    th_config_end();
}

static void counting(void)
{
    static const unsigned char x[4] = {1, 2, 3, 4};
    static const unsigned char y[4] = {1, 2, 9, 4};
    int before = th_failures(), n;

    th_config("harness: checks count while expecting failures");
    n = TH_CHECK(1 + 1 == 2, "true check");
    TH_CHECK_INT(n, 1);
    TH_CHECK_INT(TH_CHECK_BYTES(x, x, sizeof(x)), 1);
    th_expect_failures_begin();
    TH_CHECK(0, "expected failure %d", 1);
    TH_CHECK_INT(3, 4);
    TH_CHECK_BYTES(x, y, sizeof(x));
    TH_CHECK_BYTES(x, NULL, sizeof(x));
    n = th_expect_failures_end();
    TH_CHECK_INT(n, 4);
    TH_CHECK_INT(th_failures(), before);
    /* A failure on one rank only must still be counted on that rank. */
    th_expect_failures_begin();
    TH_CHECK(th_rank() != th_size() - 1, "last rank fails");
    n = th_expect_failures_end();
    TH_CHECK_INT(n, th_rank() == th_size() - 1 ? 1 : 0);
    th_config_end();

    th_config("harness: th_config_end reports a pass");
    TH_CHECK_INT(th_failures(), before);
    TH_CHECK_INT(th_config_end(), 1);
}

static void world(void)
{
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    th_config("harness: rank %d of %d", 0, size);
    TH_CHECK_INT(th_rank(), rank);
    TH_CHECK_INT(th_size(), size);
    TH_CHECK(th_comm() != NULL, "th_comm() is NULL");
    th_config_end();
}

static void icet_errors(void)
{
    IceTContext ctx = icetCreateContext(th_comm());
    int n;

    th_config("harness: TH_CHECK_ICET_ERROR reads and clears the error");
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK_NO_ICET_ERROR();
    icetImageAssignBuffer(NULL, 1, 1);   /* documented: INVALID_VALUE */
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_NO_ICET_ERROR();
    icetImageAssignBuffer(NULL, 1, 1);
    th_expect_failures_begin();
    TH_CHECK_NO_ICET_ERROR();
    n = th_expect_failures_end();
    TH_CHECK_INT(n, 1);
    TH_CHECK_NO_ICET_ERROR();            /* the failed check cleared it */
    th_config_end();
    icetDestroyContext(ctx);
    TH_CHECK(icetGetContext() == NULL, "context still current");
}

int t_harness_selftest(void)
{
    rng_determinism();
    rng_ranges();
    counting();
    world();
    icet_errors();
    return 0;
}
