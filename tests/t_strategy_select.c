/* ranks: 1 2 3 */
/* t_strategy_select.c - single-image strategy names and validity, the
 * argument errors of icetInvokeSingleImageStrategy, the trivial groups
 * (one member, none), ranks passing images of different sizes, and the
 * strategies' own bookkeeping self-checks. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevStrategySelect.h>

#include <stdlib.h>
#include <string.h>

/* Defined in the strategies, declared by no header (as upstream). */
IceTBoolean icetRadixkPartitionLookupUnitTest(void);
IceTBoolean icetRadixkTelescopeSendReceiveTest(void);
IceTBoolean icetRadixkrPartitionLookupUnitTest(void);

static void names(void)
{
    static const struct { IceTEnum strategy; const char *name; } expect[] = {
        { 0x7001, "Automatic" }, { 0x7002, "Binary Swap" },
        { 0x7003, "Binary Tree" }, { 0x7004, "Radix-k" },
        { 0x7005, "Radix-kr" }, { 0x7006, "Folded Binary Swap" },
    };
    IceTInt diag_level = 0;
    size_t i;
    th_config("single-image strategy names");
    for (i = 0; i < sizeof(expect)/sizeof(expect[0]); i++) {
        const char *name = icetSingleImageStrategyNameFromEnum(
                                                        expect[i].strategy);
        TH_CHECK(icetSingleImageStrategyValid(expect[i].strategy),
                 "0x%X not valid", (unsigned)expect[i].strategy);
        TH_CHECK(name != NULL && strcmp(name, expect[i].name) == 0,
                 "0x%X is named %s", (unsigned)expect[i].strategy,
                 name ? name : "(null)");
        TH_CHECK_NO_ICET_ERROR();
    }
    /* Neighbours of the range and a multi-tile strategy are not valid. */
    TH_CHECK(!icetSingleImageStrategyValid(0x7000), "0x7000 valid");
    TH_CHECK(!icetSingleImageStrategyValid(0x7007), "0x7007 valid");
    TH_CHECK(!icetSingleImageStrategyValid(ICET_STRATEGY_SEQUENTIAL),
             "sequential valid as single-image strategy");
    TH_CHECK_NO_ICET_ERROR();
    icetGetIntegerv(ICET_DIAGNOSTIC_LEVEL, &diag_level);
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetSingleImageStrategyNameFromEnum(0x7007) != NULL,
             "no name for a bad enum");
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetDiagnostics((IceTBitField)diag_level);
    th_config_end();
}

/* A 4x2 image with pixel 1 drawn (colour word 0x11223344, depth 0.5). */
static IceTSparseImage small_input(void **image_mem, void **sparse_mem)
{
    IceTImage image;
    IceTSparseImage sparse;
    IceTUInt *color;
    IceTFloat *depth;
    int i;
    *image_mem = malloc((size_t)icetImageBufferSize(4, 2));
    *sparse_mem = malloc((size_t)icetSparseImageBufferSize(4, 2));
    if (*image_mem == NULL || *sparse_mem == NULL) {
        return icetSparseImageNull();
    }
    image = icetImageAssignBuffer(*image_mem, 4, 2);
    color = icetImageGetColorui(image);
    depth = icetImageGetDepthf(image);
    for (i = 0; i < 8; i++) {
        color[i] = 0;
        depth[i] = 1.0f;
    }
    color[1] = 0x11223344u;
    depth[1] = 0.5f;
    sparse = icetSparseImageAssignBuffer(*sparse_mem, 4, 2);
    icetCompressImage(image, sparse);
    return sparse;
}

static void invoke_errors(void)
{
    const IceTEnum automatic = ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC;
    int n = th_size(), me = th_rank(), i;
    IceTInt *group = malloc((size_t)(n + 1)*sizeof(IceTInt));
    IceTInt self = me;
    void *image_mem, *sparse_mem;
    IceTSparseImage input, result;
    IceTSizeType offset;
    IceTInt diag_level = 0;

    th_config("icetInvokeSingleImageStrategy errors, %d ranks", n);
    input = small_input(&image_mem, &sparse_mem);
    if (!TH_CHECK(group != NULL && !icetSparseImageIsNull(input),
                  "setup failed")) {
        free(group);
        free(image_mem);
        free(sparse_mem);
        th_config_end();
        return;
    }
    for (i = 0; i < n; i++) group[i] = i;
    icetGetIntegerv(ICET_DIAGNOSTIC_LEVEL, &diag_level);
    icetDiagnostics(ICET_DIAG_OFF);

#define EXPECT_NULL_RESULT(err)                                             \
    do {                                                                    \
        TH_CHECK_ICET_ERROR(err);                                           \
        TH_CHECK(icetSparseImageIsNull(result) && offset == 0,             \
                 "a failed call must give the null image at 0");            \
        result = input;                                                     \
        offset = -1;                                                        \
    } while (0)

    result = input;
    offset = -1;
    icetInvokeSingleImageStrategy(0x7007, &self, 1, 0, input, &result,
                                  &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_ENUM);
    icetInvokeSingleImageStrategy(automatic, &self, 1, 0,
                                  icetSparseImageNull(), &result, &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    icetInvokeSingleImageStrategy(automatic, &self, -1, 0, input, &result,
                                  &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    icetInvokeSingleImageStrategy(automatic, NULL, 1, 0, input, &result,
                                  &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    icetInvokeSingleImageStrategy(automatic, &self, 1, 1, input, &result,
                                  &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    icetInvokeSingleImageStrategy(automatic, &self, 1, -1, input, &result,
                                  &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    /* A rank outside the communicator, a repeated rank, a group without
     * me: nobody may start communicating. */
    group[n] = n;
    icetInvokeSingleImageStrategy(automatic, group, n + 1, 0, input,
                                  &result, &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    group[n] = 0;
    icetInvokeSingleImageStrategy(automatic, group, n + 1, 0, input,
                                  &result, &offset);
    EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    if (n > 1) {
        IceTInt other = (me + 1) % n;
        icetInvokeSingleImageStrategy(automatic, &other, 1, 0, input,
                                      &result, &offset);
        EXPECT_NULL_RESULT(ICET_INVALID_VALUE);
    }
    /* No place for results: an error and nothing written. */
    icetInvokeSingleImageStrategy(automatic, &self, 1, 0, input, NULL,
                                  &offset);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(offset, -1);
    icetInvokeSingleImageStrategy(automatic, &self, 1, 0, input, &result,
                                  NULL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetSparseImageEqual(result, input), "result was written");
#undef EXPECT_NULL_RESULT

    icetDiagnostics((IceTBitField)diag_level);
    free(group);
    free(image_mem);
    free(sparse_mem);
    th_config_end();
}

/* One member: every strategy gives the input at offset 0.  No members:
 * a cleared image of the input's size. */
static void trivial_groups(void)
{
    static const IceTEnum strategies[] = { 0x7001, 0x7002, 0x7003, 0x7004,
                                           0x7005, 0x7006 };
    IceTInt self = th_rank();
    void *image_mem, *sparse_mem;
    IceTSparseImage input, result;
    IceTSizeType offset;
    size_t s;

    th_config("single-image strategies on groups of one and none");
    input = small_input(&image_mem, &sparse_mem);
    for (s = 0; s < sizeof(strategies)/sizeof(strategies[0]); s++) {
        IceTSizeType in_size = icetSparseImageGetCompressedBufferSize(input);
        result = icetSparseImageNull();
        offset = -1;
        icetInvokeSingleImageStrategy(strategies[s], &self, 1, 0, input,
                                      &result, &offset);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(offset, 0);
        TH_CHECK_INT(icetSparseImageGetNumPixels(result), 8);
        /* 28 header + run (1,1) with an 8-byte record + run (6,0). */
        TH_CHECK_INT(in_size, 28 + 8 + 8 + 8);
        TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(result),
                     in_size);
        if (strategies[s] == ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC) {
            TH_CHECK(icetSparseImageEqual(result, input),
                     "automatic must return a lone input as is");
        }

        result = icetSparseImageNull();
        offset = -1;
        icetInvokeSingleImageStrategy(strategies[s], NULL, 0, 0, input,
                                      &result, &offset);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(offset, 0);
        TH_CHECK_INT(icetSparseImageGetWidth(result), 4);
        TH_CHECK_INT(icetSparseImageGetHeight(result), 2);
        /* A cleared image: one run (8, 0). */
        TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(result), 36);
    }
    free(image_mem);
    free(sparse_mem);
    th_config_end();
}

/* Ranks that pass images of different sizes get ICET_INVALID_VALUE from
 * whoever receives a wrong-sized part, and nobody hangs or overruns. */
static void mismatched_sizes(void)
{
    static const IceTEnum strategies[] = { 0x7001, 0x7002, 0x7003, 0x7004,
                                           0x7005, 0x7006 };
    int n = th_size(), me = th_rank(), i;
    IceTInt *group = malloc((size_t)n*sizeof(IceTInt));
    IceTInt *errors = malloc((size_t)n*sizeof(IceTInt));
    IceTInt diag_level = 0;
    int width = me == n - 1 ? 9 : 4;
    void *image_mem = malloc((size_t)icetImageBufferSize(width, 3));
    void *sparse_mem = malloc((size_t)icetSparseImageBufferSize(width, 3));
    size_t s;

    th_config("single-image strategies with mismatched sizes, %d ranks", n);
    if (!TH_CHECK(group && errors && image_mem && sparse_mem, "no memory")) {
        free(group);
        free(errors);
        free(image_mem);
        free(sparse_mem);
        th_config_end();
        return;
    }
    for (i = 0; i < n; i++) group[i] = i;
    icetGetIntegerv(ICET_DIAGNOSTIC_LEVEL, &diag_level);
    icetDiagnostics(ICET_DIAG_OFF);
    for (s = 0; s < sizeof(strategies)/sizeof(strategies[0]); s++) {
        IceTImage image = icetImageAssignBuffer(image_mem, width, 3);
        IceTSparseImage input, result = icetSparseImageNull();
        IceTSizeType offset = -1;
        IceTInt mine;
        int saw_invalid = 0;
        icetClearImage(image);
        input = icetSparseImageAssignBuffer(sparse_mem, width, 3);
        icetCompressImage(image, input);
        TH_CHECK_NO_ICET_ERROR();
        icetInvokeSingleImageStrategy(strategies[s], group, n, 0, input,
                                      &result, &offset);
        mine = (IceTInt)icetGetError();
        icetCommAllgather(&mine, 1, ICET_INT, errors);
        for (i = 0; i < n; i++) {
            TH_CHECK(errors[i] == (IceTInt)ICET_NO_ERROR
                     || errors[i] == (IceTInt)ICET_INVALID_VALUE,
                     "%s: rank %d raised 0x%X",
                     icetSingleImageStrategyNameFromEnum(strategies[s]), i,
                     (unsigned)errors[i]);
            if (errors[i] == (IceTInt)ICET_INVALID_VALUE) saw_invalid = 1;
        }
        TH_CHECK(saw_invalid, "%s: nobody noticed the sizes differ",
                 icetSingleImageStrategyNameFromEnum(strategies[s]));
        TH_CHECK(offset >= 0, "offset %d", (int)offset);
    }
    icetDiagnostics((IceTBitField)diag_level);
    free(group);
    free(errors);
    free(image_mem);
    free(sparse_mem);
    th_config_end();
}

static void self_checks(void)
{
    th_config("radix-k and radix-kr partition bookkeeping");
    TH_CHECK(icetRadixkPartitionLookupUnitTest(), "radix-k self-check");
    TH_CHECK(icetRadixkTelescopeSendReceiveTest(), "telescope self-check");
    TH_CHECK(icetRadixkrPartitionLookupUnitTest(), "radix-kr self-check");
    th_config_end();
}

int t_strategy_select(void)
{
    IceTContext context = icetCreateContext(th_comm());
    names();
    invoke_errors();
    trivial_groups();
    if (th_size() > 1) mismatched_sizes();
    self_checks();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
