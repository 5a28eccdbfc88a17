/* conformance.c - checks that the headers keep IceT 2.2's interface: constant
 * values, typedefs, struct layouts and prototypes (the generated
 * protos_*.c, one per header), plus the configured values of IceTConfig.h.
 *
 * The expected values are literals of IceT 2.2's interface; the build
 * passes the configured ones (CONF_EXPECT_*).  Type mismatches fail to
 * compile (this test is built with -Werror); value mismatches are printed
 * and make the test fail.
 */

#include "conformance.h"

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <limits.h>
#include <stdio.h>

#if !defined(CONF_EXPECT_MAGIC_K) || !defined(CONF_EXPECT_MAX_IMAGE_SPLIT) \
    || !defined(CONF_EXPECT_SHARED) || !defined(CONF_LAYER_COUNT_T)
#error "The build must pass the configured values (CONF_EXPECT_*)."
#endif

static int checks_run;
static int prototypes_checked;

int conf_check_uint(const char *what, unsigned long long actual,
                    unsigned long long expected)
{
    ++checks_run;
    if (actual == expected) return 0;
    printf("MISMATCH: %s = %llu (0x%llX), expected %llu (0x%llX)\n",
           what, actual, actual, expected, expected);
    return 1;
}

int conf_check_int(const char *what, long long actual, long long expected)
{
    ++checks_run;
    if (actual == expected) return 0;
    printf("MISMATCH: %s = %lld, expected %lld\n", what, actual, expected);
    return 1;
}

int conf_check_offset(const char *what, size_t actual, size_t expected)
{
    if (sizeof(void *) != 8 || sizeof(long) != 8) return 0;
    return conf_check_uint(what, actual, expected);
}

/* The prototypes were checked by the compiler; the table only makes the
 * linker resolve every function, and counts them for the summary. */
int conf_note_functions(const conf_function *table, size_t count)
{
    (void)table;
    prototypes_checked += (int)count;
    return 0;
}

static int check_string(const char *what, const char *actual,
                        const char *expected)
{
    ++checks_run;
    if (strcmp(actual, expected) == 0) return 0;
    printf("MISMATCH: %s = \"%s\", expected \"%s\"\n", what, actual, expected);
    return 1;
}

/* Compiles only if T1 and T2 are the same type (with -Werror). */
#define SAME_TYPE(T1, T2) \
    do { T1 **conf_a_ = NULL; T2 **conf_b_ = conf_a_; (void)conf_b_; } while (0)

#define CONF_STR_(x) #x
#define CONF_STR(x) CONF_STR_(x)

static int check_config_h(void)
{
    int failures = 0;
    failures += conf_check_int("ICET_MAJOR_VERSION", ICET_MAJOR_VERSION, 2);
    failures += conf_check_int("ICET_MINOR_VERSION", ICET_MINOR_VERSION, 2);
    failures += conf_check_int("ICET_PATCH_VERSION", ICET_PATCH_VERSION, 0);
    failures += check_string("ICET_VERSION", ICET_VERSION, "2.2.0");
    failures += conf_check_int("ICET_MAGIC_K_DEFAULT", ICET_MAGIC_K_DEFAULT,
                               CONF_EXPECT_MAGIC_K);
    failures += conf_check_int("ICET_MAX_IMAGE_SPLIT_DEFAULT",
                               ICET_MAX_IMAGE_SPLIT_DEFAULT,
                               CONF_EXPECT_MAX_IMAGE_SPLIT);

    failures += conf_check_int("ICET_SIZEOF_CHAR", ICET_SIZEOF_CHAR, sizeof(char));
    failures += conf_check_int("ICET_SIZEOF_SHORT", ICET_SIZEOF_SHORT, sizeof(short));
    failures += conf_check_int("ICET_SIZEOF_INT", ICET_SIZEOF_INT, sizeof(int));
    failures += conf_check_int("ICET_SIZEOF_LONG", ICET_SIZEOF_LONG, sizeof(long));
    failures += conf_check_int("ICET_SIZEOF_LONG_LONG", ICET_SIZEOF_LONG_LONG,
                               sizeof(long long));
    failures += conf_check_int("ICET_SIZEOF_FLOAT", ICET_SIZEOF_FLOAT, sizeof(float));
    failures += conf_check_int("ICET_SIZEOF_DOUBLE", ICET_SIZEOF_DOUBLE, sizeof(double));
    failures += conf_check_int("ICET_SIZEOF_VOID_P", ICET_SIZEOF_VOID_P, sizeof(void *));
#if defined(ICET_SIZEOF___INT64) && !defined(_WIN32)
    printf("MISMATCH: ICET_SIZEOF___INT64 is defined where __int64 does not exist\n");
    ++failures;
#endif

#ifdef ICET_BUILD_SHARED_LIBS
    failures += conf_check_int("ICET_BUILD_SHARED_LIBS defined", 1, CONF_EXPECT_SHARED);
#else
    failures += conf_check_int("ICET_BUILD_SHARED_LIBS defined", 0, CONF_EXPECT_SHARED);
#endif
#if defined(ICET_USE_MPE) || defined(ICET_USE_PARICOMPRESS)
    printf("MISMATCH: ICET_USE_MPE / ICET_USE_PARICOMPRESS defined but not built\n");
    ++failures;
#endif
#ifndef _WIN32
    /* Export decorations are empty outside Windows DLLs. */
    failures += check_string("ICET_EXPORT", CONF_STR(ICET_EXPORT), "");
    failures += check_string("ICET_STRATEGY_EXPORT", CONF_STR(ICET_STRATEGY_EXPORT), "");
    failures += check_string("ICET_GL_EXPORT", CONF_STR(ICET_GL_EXPORT), "");
    failures += check_string("ICET_GL3_EXPORT", CONF_STR(ICET_GL3_EXPORT), "");
    failures += check_string("ICET_MPI_EXPORT", CONF_STR(ICET_MPI_EXPORT), "");
#endif
    /* An addition (not IceT 2.2's): the layered extension's version, a
     * number the preprocessor can compare, made of its two parts. */
#if !defined(ICET_LAYERED_VERSION) || ICET_LAYERED_VERSION < 100
    printf("MISMATCH: ICET_LAYERED_VERSION missing or below 100\n");
    ++failures;
#else
    failures += conf_check_int("ICET_LAYERED_VERSION", ICET_LAYERED_VERSION,
                               ICET_LAYERED_VERSION_MAJOR * 100
                               + ICET_LAYERED_VERSION_MINOR);
#endif
    return failures;
}

static int check_types(void)
{
    int failures = 0;
    /* Fixed widths (IceTConfig.h), as chosen on LP64 Linux. */
    SAME_TYPE(IceTInt8, char);
    SAME_TYPE(IceTUnsignedInt8, unsigned char);
    SAME_TYPE(IceTInt16, short);
    SAME_TYPE(IceTUnsignedInt16, unsigned short);
#if UINT_MAX == 0xFFFFFFFFu
    SAME_TYPE(IceTInt32, int);
    SAME_TYPE(IceTUnsignedInt32, unsigned int);
#endif
#if ULONG_MAX == 0xFFFFFFFFFFFFFFFFu
    SAME_TYPE(IceTInt64, long);
    SAME_TYPE(IceTUnsignedInt64, unsigned long);
    SAME_TYPE(IceTPointerArithmetic, IceTInt64);
#endif
    SAME_TYPE(IceTFloat32, float);
    SAME_TYPE(IceTFloat64, double);
    SAME_TYPE(IceTLayerCount, CONF_LAYER_COUNT_T);
    failures += conf_check_int("sizeof(IceTInt8)", sizeof(IceTInt8), 1);
    failures += conf_check_int("sizeof(IceTInt16)", sizeof(IceTInt16), 2);
    failures += conf_check_int("sizeof(IceTInt32)", sizeof(IceTInt32), 4);
    failures += conf_check_int("sizeof(IceTInt64)", sizeof(IceTInt64), 8);
    failures += conf_check_int("sizeof(IceTFloat32)", sizeof(IceTFloat32), 4);
    failures += conf_check_int("sizeof(IceTFloat64)", sizeof(IceTFloat64), 8);
    failures += conf_check_int("sizeof(IceTPointerArithmetic)",
                               sizeof(IceTPointerArithmetic), sizeof(void *));

    /* IceT.h names. */
    SAME_TYPE(IceTEnum, IceTUnsignedInt32);
    SAME_TYPE(IceTBitField, IceTUnsignedInt32);
    SAME_TYPE(IceTDouble, IceTFloat64);
    SAME_TYPE(IceTFloat, IceTFloat32);
    SAME_TYPE(IceTInt, IceTInt32);
    SAME_TYPE(IceTUInt, IceTUnsignedInt32);
    SAME_TYPE(IceTShort, IceTInt16);
    SAME_TYPE(IceTUShort, IceTUnsignedInt16);
    SAME_TYPE(IceTByte, IceTInt8);
    SAME_TYPE(IceTUByte, IceTUnsignedInt8);
    SAME_TYPE(IceTBoolean, IceTUnsignedInt8);
    SAME_TYPE(IceTVoid, void);
    SAME_TYPE(IceTSizeType, IceTInt32);
    SAME_TYPE(IceTContext, struct IceTContextStruct *);
    SAME_TYPE(IceTCommRequest, struct IceTCommRequestStruct *);
    SAME_TYPE(IceTCommunicator, struct IceTCommunicatorStruct *);
    failures += conf_check_int("IceTSizeType is signed", (IceTSizeType)-1 < 0, 1);

    /* Dev headers. */
    SAME_TYPE(IceTTimeStamp, IceTUnsignedInt64);
    SAME_TYPE(IceTState, struct IceTStateValue *);
    return failures;
}

static int check_layouts(void)
{
    int failures = 0;
    struct IceTCommRequestStruct request;
    IceTImage image;
    IceTSparseImage sparse;
    IceTEnum *magic = &request.magic_number;
    IceTVoid **internals = &request.internals;
    IceTVoid **image_internals = &image.opaque_internals;
    IceTVoid **sparse_internals = &sparse.opaque_internals;
    (void)magic; (void)internals; (void)image_internals; (void)sparse_internals;

    failures += conf_check_offset("offsetof(IceTCommRequestStruct, magic_number)",
        offsetof(struct IceTCommRequestStruct, magic_number), 0);
    failures += conf_check_offset("offsetof(IceTCommRequestStruct, internals)",
        offsetof(struct IceTCommRequestStruct, internals), 8);
    failures += conf_check_offset("sizeof(struct IceTCommRequestStruct)",
        sizeof(struct IceTCommRequestStruct), 16);
    /* 17 function pointers and data, in upstream's order (offsets of each
     * member are checked in protos_IceT.c). */
    failures += conf_check_offset("sizeof(struct IceTCommunicatorStruct)",
        sizeof(struct IceTCommunicatorStruct), 144);
    failures += conf_check_int("sizeof(IceTImage)", sizeof(IceTImage), sizeof(void *));
    failures += conf_check_int("sizeof(IceTSparseImage)", sizeof(IceTSparseImage),
                               sizeof(void *));
    return failures;
}

static int check_pointer_constants(void)
{
    int failures = 0;
    IceTCommunicator comm = ICET_COMM_NULL;
    IceTCommRequest request = ICET_COMM_REQUEST_NULL;
    ++checks_run;
    if (comm != NULL || request != NULL
        || sizeof(ICET_COMM_NULL) != sizeof(IceTCommunicator)
        || sizeof(ICET_COMM_REQUEST_NULL) != sizeof(IceTCommRequest)) {
        printf("MISMATCH: ICET_COMM_NULL / ICET_COMM_REQUEST_NULL are not null handles\n");
        ++failures;
    }
    ++checks_run;
    if (ICET_IN_PLACE_COLLECT != (void *)(-1)) {
        printf("MISMATCH: ICET_IN_PLACE_COLLECT is not (void *)-1\n");
        ++failures;
    }
    return failures;
}

/* The generated per-header checks. */
#define CONF_HEADER(ident) int conf_header_##ident(void);
#include "generated/headers.h"
#undef CONF_HEADER

int main(void)
{
    int failures = 0;
    failures += check_config_h();
    failures += check_types();
    failures += check_layouts();
    failures += check_pointer_constants();
#define CONF_HEADER(ident) failures += conf_header_##ident();
#include "generated/headers.h"
#undef CONF_HEADER
    printf("conformance: %d prototypes compiled, %d checks, %d failed\n",
           prototypes_checked, checks_run, failures);
    return failures == 0 ? 0 : 1;
}
