/* ranks: 1 2 */
/* t_state.c - the state array: defaults of a new context (IceT 2.2's, as
 * src/ice-t/state_defaults.c sets them), icetGet* conversions and their
 * errors, enable flags, format setters, icetCopyState's exclusions, the
 * environment-driven defaults and the behaviour of state buffers as they
 * grow. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevContext.h>
#include <IceTDevPorting.h>
#include <IceTDevState.h>

#include <limits.h>
#include <string.h>

/* Slots no default touches, used as scratch by these tests. */
#define SCRATCH_A ((IceTEnum)0x01A3)
#define SCRATCH_B ((IceTEnum)0x01A4)
#define SCRATCH_C ((IceTEnum)0x01A5)

static int check_int_slot(IceTEnum pname, IceTSizeType count,
                          const IceTInt *expected)
{
    IceTInt values[64];
    IceTSizeType i;
    int ok = 1;
    ok &= TH_CHECK(icetStateGetType(pname) == ICET_INT,
                   "state 0x%X type 0x%X, expected ICET_INT",
                   (unsigned)pname, (unsigned)icetStateGetType(pname));
    ok &= TH_CHECK(icetStateGetNumEntries(pname) == count,
                   "state 0x%X has %d entries, expected %d", (unsigned)pname,
                   (int)icetStateGetNumEntries(pname), (int)count);
    if (!ok || count > 64) return 0;
    icetGetIntegerv(pname, values);
    for (i = 0; i < count; i++) {
        ok &= TH_CHECK(values[i] == expected[i],
                       "state 0x%X[%d] = %d, expected %d", (unsigned)pname,
                       (int)i, (int)values[i], (int)expected[i]);
    }
    return ok;
}

static int check_int1(IceTEnum pname, IceTInt expected)
{
    return check_int_slot(pname, 1, &expected);
}

static int check_type(IceTEnum pname, IceTEnum type, IceTSizeType count)
{
    return TH_CHECK(icetStateGetType(pname) == type
                    && icetStateGetNumEntries(pname) == count,
                    "state 0x%X: type 0x%X[%d], expected 0x%X[%d]",
                    (unsigned)pname, (unsigned)icetStateGetType(pname),
                    (int)icetStateGetNumEntries(pname), (unsigned)type,
                    (int)count);
}

static int check_boolean1(IceTEnum pname, IceTBoolean expected)
{
    IceTBoolean value = 77;
    if (!check_type(pname, ICET_BOOLEAN, 1)) return 0;
    icetGetBooleanv(pname, &value);
    return TH_CHECK(value == expected, "state 0x%X = %d, expected %d",
                    (unsigned)pname, (int)value, (int)expected);
}

static int check_double1(IceTEnum pname, IceTDouble expected)
{
    IceTDouble value = -123.0;
    if (!check_type(pname, ICET_DOUBLE, 1)) return 0;
    icetGetDoublev(pname, &value);
    return TH_CHECK(value == expected, "state 0x%X = %g, expected %g",
                    (unsigned)pname, value, expected);
}

static void defaults(void)
{
    IceTContext context = icetCreateContext(th_comm());
    IceTInt identity[64];
    IceTInt rank = th_rank(), size = th_size(), i;
    IceTFloat color[4] = { -1, -1, -1, -1 };
    IceTVoid *pointer = &color;
    static const IceTInt zeros[4] = { 0, 0, 0, 0 };
    static const IceTEnum not_set[] = {
        0x002B, /* STRATEGY_SUPPORTS_ORDERING */
        0x0063, 0x0064, 0x0081, 0x0082, 0x0083, 0x0084, 0x0085, 0x0086,
        0x0087, 0x0088, 0x0089, 0x008A, 0x008B, 0x008C, 0x008D, 0x008E,
        0x00A0, 0x00A1, 0x00A2, 0x00A3, 0x00A4,
        0x00D0, /* DRAW_START_TIME */
        0x00D2, /* SUBFUNC_START_TIME */
        0x00FF, /* RENDER_LAYER_ID */
        0x0004, 0x0180, 0x0188, 0x01A0, 0x01B0, 0x01C0, 0x01FF
    };

    for (i = 0; i < size && i < 64; i++) identity[i] = i;

    th_config("state: engine defaults of a new context");
    check_int1(0x0001, 0x0103);         /* DIAGNOSTIC_LEVEL */
    check_int1(0x0002, rank);           /* RANK */
    check_int1(0x0003, size);           /* NUM_PROCESSES */
    if (check_type(0x0005, ICET_FLOAT, 4)) {
        icetGetFloatv(0x0005, color);
        TH_CHECK(color[0] == 0 && color[1] == 0 && color[2] == 0
                 && color[3] == 0, "background not 0,0,0,0");
    }
    check_int1(0x0006, 0);              /* BACKGROUND_COLOR_WORD */
    check_int1(0x0007, 0);
    check_int1(0x0008, 0);
    check_int1(0x0009, (IceTInt)0xC001);
    check_int1(0x000A, (IceTInt)0xD001);
    check_int1(0x0010, 0);              /* NUM_TILES */
    check_int_slot(0x0011, 0, NULL);    /* TILE_VIEWPORTS, empty */
    check_int_slot(0x0012, 4, zeros);   /* GLOBAL_VIEWPORT */
    check_int1(0x0013, 0);
    check_int1(0x0014, 0);
    check_int_slot(0x001A, 0, NULL);    /* DISPLAY_NODES */
    check_int1(0x001B, -1);             /* TILE_DISPLAYED */
    check_type(0x0022, ICET_DOUBLE, 0); /* GEOMETRY_BOUNDS */
    check_int1(0x0023, 0);
    check_int1(0x0024, -1);             /* STRATEGY undefined */
    check_int1(0x0025, 0x7001);
    check_int1(0x0028, 0x0301);
    check_int_slot(0x0029, size, identity);
    check_int_slot(0x002A, size, identity);
    check_int_slot(0x002C, 1, &rank);
    check_int1(0x002D, 1);
    check_int1(0x002E, 0);
    check_int1(0x0040, ICET_MAGIC_K_DEFAULT);
    check_int1(0x0041, ICET_MAX_IMAGE_SPLIT_DEFAULT);
    check_type(0x0060, ICET_POINTER, 1);
    icetGetPointerv(0x0060, &pointer);
    TH_CHECK(pointer == NULL, "DRAW_FUNCTION not NULL");
    pointer = &color;
    check_type(0x0061, ICET_POINTER, 1);
    icetGetPointerv(0x0061, &pointer);
    TH_CHECK(pointer == NULL, "RENDER_LAYER_DESTRUCTOR not NULL");
    check_boolean1(0x0062, 0);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: frame, timing and enable defaults");
    check_boolean1(0x0080, 0);          /* IS_DRAWING_FRAME */
    check_int1(0x0098, -1);             /* VALID_PIXELS_TILE */
    check_int1(0x0099, 0);
    check_int1(0x009A, 0);
    for (i = 0x00C1; i <= 0x00C9; i++) check_double1((IceTEnum)i, 0.0);
    check_int1(0x00CA, 0);              /* BYTES_SENT */
    check_int1(0x00D1, 0);              /* DRAW_TIME_ID */
    check_int1(0x00D3, 0);              /* SUBFUNC_TIME_ID */
    check_boolean1(0x0141, 1);          /* FLOATING_VIEWPORT */
    check_boolean1(0x0142, 0);
    check_boolean1(0x0143, 0);
    check_boolean1(0x0144, 1);
    check_boolean1(0x0145, 1);
    check_boolean1(0x0146, 1);
    check_boolean1(0x0147, 0);
    TH_CHECK(icetIsEnabled(0x0141) && !icetIsEnabled(0x0142)
             && !icetIsEnabled(0x0143) && icetIsEnabled(0x0144)
             && icetIsEnabled(0x0145) && icetIsEnabled(0x0146)
             && !icetIsEnabled(0x0147), "icetIsEnabled disagrees");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: NOT SET rows are unset and read as ICET_INVALID_ENUM");
    icetDiagnostics(ICET_DIAG_OFF);
    for (i = 0; i < (IceTInt)(sizeof(not_set) / sizeof(not_set[0])); i++) {
        IceTInt value = 4242;
        TH_CHECK(icetStateGetType(not_set[i]) == ICET_NULL,
                 "state 0x%X is set", (unsigned)not_set[i]);
        icetGetIntegerv(not_set[i], &value);
        TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
        TH_CHECK(value == 4242, "output of unset 0x%X written",
                 (unsigned)not_set[i]);
    }
    th_config_end();

    icetDestroyContext(context);
}

static void conversions(void)
{
    IceTContext context = icetCreateContext(th_comm());
    static const IceTDouble doubles[4] = { 1.5, -2.7, 0.0, 3.0e10 };
    static const IceTInt ints[4] = { 0, 1, 2, 256 };
    static const IceTBoolean booleans[2] = { 1, 0 };
    IceTInt iv[5];
    IceTFloat fv[5];
    IceTDouble dv[5];
    IceTBoolean bv[5];
    IceTEnum ev[5];
    IceTVoid *pv[2];
    int x = 0;
    const IceTVoid *address = &x;

    icetDiagnostics(ICET_DIAG_OFF);

    th_config("state: double slot read as int/float/boolean/enum");
    icetStateSetDoublev(SCRATCH_A, 4, doubles);
    iv[4] = 99;
    icetGetIntegerv(SCRATCH_A, iv);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(iv[0] == 1 && iv[1] == -2 && iv[2] == 0 && iv[3] == INT_MAX
             && iv[4] == 99, "ints %d %d %d %d %d", (int)iv[0], (int)iv[1],
             (int)iv[2], (int)iv[3], (int)iv[4]);
    fv[4] = 99.0f;
    icetGetFloatv(SCRATCH_A, fv);
    TH_CHECK(fv[0] == 1.5f && fv[1] == -2.7f && fv[2] == 0.0f
             && fv[3] == 3.0e10f && fv[4] == 99.0f, "floats wrong");
    icetGetBooleanv(SCRATCH_A, bv);
    TH_CHECK(bv[0] == 1 && bv[2] == 0, "booleans %d %d", bv[0], bv[2]);
    TH_CHECK_NO_ICET_ERROR();
    /* Enum/bit-field reads of floating slots: error, yet copied. */
    ev[0] = 0;
    icetGetEnumv(SCRATCH_A, ev);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK_INT(ev[0], 1);
    ev[0] = 0;
    icetGetBitFieldv(SCRATCH_A, ev);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK_INT(ev[0], 1);
    th_config_end();

    th_config("state: int slot read as float/double/boolean/enum");
    icetStateSetIntegerv(SCRATCH_A, 4, ints);
    dv[4] = 99.0;
    icetGetDoublev(SCRATCH_A, dv);
    TH_CHECK(dv[0] == 0.0 && dv[1] == 1.0 && dv[2] == 2.0 && dv[3] == 256.0
             && dv[4] == 99.0, "doubles wrong");
    icetGetFloatv(SCRATCH_A, fv);
    TH_CHECK(fv[3] == 256.0f, "float %g", (double)fv[3]);
    /* C cast to an unsigned char: 256 wraps to 0. */
    bv[4] = 99;
    icetGetBooleanv(SCRATCH_A, bv);
    TH_CHECK(bv[0] == 0 && bv[1] == 1 && bv[2] == 2 && bv[3] == 0
             && bv[4] == 99, "booleans %d %d %d %d %d", bv[0], bv[1], bv[2],
             bv[3], bv[4]);
    icetStateSetInteger(SCRATCH_A, -1);
    icetGetEnumv(SCRATCH_A, ev);
    TH_CHECK_INT(ev[0], 0xFFFFFFFFu);
    icetGetEnumv(ICET_STRATEGY, ev);
    TH_CHECK_INT(ev[0], 0xFFFFFFFFu);
    icetGetBitFieldv(ICET_DIAGNOSTIC_LEVEL, ev);
    TH_CHECK_INT(ev[0], 0);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: boolean slot read as double/int/enum");
    icetStateSetBooleanv(SCRATCH_A, 2, booleans);
    icetGetDoublev(SCRATCH_A, dv);
    TH_CHECK(dv[0] == 1.0 && dv[1] == 0.0, "doubles %g %g", dv[0], dv[1]);
    icetGetIntegerv(SCRATCH_A, iv);
    TH_CHECK(iv[0] == 1 && iv[1] == 0, "ints %d %d", (int)iv[0], (int)iv[1]);
    icetGetEnumv(SCRATCH_A, ev);
    TH_CHECK(ev[0] == 1 && ev[1] == 0, "enums %u %u", ev[0], ev[1]);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: pointer and buffer slots are bad casts for numbers");
    icetStateSetPointer(SCRATCH_B, address);
    iv[0] = 4242;
    icetGetIntegerv(SCRATCH_B, iv);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK_INT(iv[0], 4242);
    dv[0] = 42.0;
    icetGetDoublev(SCRATCH_B, dv);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK(dv[0] == 42.0, "double written");
    ev[0] = 42;
    icetGetEnumv(SCRATCH_B, ev);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK_INT(ev[0], 42);
    TH_CHECK(icetGetStateBuffer(SCRATCH_C, 8) != NULL, "no buffer");
    fv[0] = 42.0f;
    icetGetFloatv(SCRATCH_C, fv);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK(fv[0] == 42.0f, "float written");
    bv[0] = 42;
    icetGetBooleanv(SCRATCH_C, bv);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK_INT(bv[0], 42);
    th_config_end();

    th_config("state: icetGetPointerv");
    pv[0] = NULL;
    icetGetPointerv(SCRATCH_B, pv);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(pv[0] == address, "pointer %p, expected %p", pv[0], address);
    /* A non-pointer slot: ICET_BAD_CAST, but the value is copied anyway. */
    icetStateSetInteger(SCRATCH_A, 0);
    pv[0] = &x;
    icetGetPointerv(SCRATCH_A, pv);
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK(pv[0] == NULL, "int 0 not copied as a NULL pointer");
    th_config_end();

    th_config("state: unset or out-of-range names are ICET_INVALID_ENUM");
    iv[0] = 4242;
    icetGetIntegerv(0x01C7, iv); /* unset */
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetGetIntegerv(0x0200, iv);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetGetDoublev(0xFFFFFFFFu, dv);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    pv[0] = &x;
    icetGetPointerv(0x0300, pv);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    TH_CHECK(iv[0] == 4242 && pv[0] == &x, "output written");
    TH_CHECK_INT(icetStateGetType(0x0200), ICET_NULL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    th_config_end();

    th_config("state: icetUnsafeStateGet* demand the stored type");
    icetStateSetInteger(SCRATCH_A, 17);
    TH_CHECK(icetUnsafeStateGetInteger(SCRATCH_A) != NULL
             && icetUnsafeStateGetInteger(SCRATCH_A)[0] == 17, "int read");
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(icetUnsafeStateGetDouble(SCRATCH_A) == NULL, "double of int");
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK(icetUnsafeStateGetBuffer(SCRATCH_A) == NULL, "buffer of int");
    TH_CHECK_ICET_ERROR(ICET_BAD_CAST);
    TH_CHECK(icetUnsafeStateGetPointer(SCRATCH_B) != NULL
             && icetUnsafeStateGetPointer(SCRATCH_B)[0] == address,
             "pointer read");
    TH_CHECK(icetUnsafeStateGetBuffer(SCRATCH_C) != NULL, "buffer read");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: icetTypeWidth");
    TH_CHECK_INT(icetTypeWidth(ICET_BOOLEAN), 1);
    TH_CHECK_INT(icetTypeWidth(ICET_BYTE), 1);
    TH_CHECK_INT(icetTypeWidth(ICET_SHORT), 2);
    TH_CHECK_INT(icetTypeWidth(ICET_INT), 4);
    TH_CHECK_INT(icetTypeWidth(ICET_FLOAT), 4);
    TH_CHECK_INT(icetTypeWidth(ICET_DOUBLE), 8);
    TH_CHECK_INT(icetTypeWidth(ICET_POINTER), sizeof(void *));
    TH_CHECK_INT(icetTypeWidth(ICET_VOID), 1);
    TH_CHECK_INT(icetTypeWidth(ICET_NULL), 0);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(icetTypeWidth(0x8006), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    th_config_end();

    icetDestroyContext(context);
}

static void enables_and_formats(void)
{
    IceTContext context = icetCreateContext(th_comm());
    IceTInt value = 0;
    icetDiagnostics(ICET_DIAG_OFF);

    th_config("state: icetEnable/icetDisable over [0x140, 0x180)");
    icetEnable(ICET_ORDERED_COMPOSITE);
    TH_CHECK(icetIsEnabled(ICET_ORDERED_COMPOSITE), "not enabled");
    icetDisable(ICET_ORDERED_COMPOSITE);
    TH_CHECK(!icetIsEnabled(ICET_ORDERED_COMPOSITE), "not disabled");
    TH_CHECK(!icetIsEnabled(0x0140), "unset 0x140 enabled");
    TH_CHECK(!icetIsEnabled(0x017F), "unset 0x17F enabled");
    icetEnable(0x0140);
    icetEnable(0x017F);
    TH_CHECK(icetIsEnabled(0x0140) && icetIsEnabled(0x017F),
             "range ends not enabled");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: enable names outside the range are ICET_INVALID_VALUE");
    icetEnable(0x013F);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDisable(0x0180);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetEnable(ICET_COLOR_FORMAT);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    check_int1(ICET_COLOR_FORMAT, (IceTInt)0xC001);
    TH_CHECK(!icetIsEnabled(0x0180), "0x180 reads enabled");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetStateGetType(0x013F) == ICET_NULL
             && icetStateGetType(0x0180) == ICET_NULL, "slot written");
    th_config_end();

    th_config("state: colour/depth formats and composite mode");
    icetSetColorFormat(0xC002);
    check_int1(ICET_COLOR_FORMAT, (IceTInt)0xC002);
    icetSetColorFormat(0xC003);
    check_int1(ICET_COLOR_FORMAT, (IceTInt)0xC003);
    icetSetColorFormat(0xC000);
    check_int1(ICET_COLOR_FORMAT, (IceTInt)0xC000);
    icetSetDepthFormat(0xD000);
    check_int1(ICET_DEPTH_FORMAT, (IceTInt)0xD000);
    icetCompositeMode(0x0302);
    check_int1(ICET_COMPOSITE_MODE, 0x0302);
    TH_CHECK_NO_ICET_ERROR();
    icetSetColorFormat(0xC004);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetSetColorFormat(0xD001);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetSetDepthFormat(0xD002);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetCompositeMode(0x0303);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    check_int1(ICET_COLOR_FORMAT, (IceTInt)0xC000);
    check_int1(ICET_DEPTH_FORMAT, (IceTInt)0xD000);
    check_int1(ICET_COMPOSITE_MODE, 0x0302);
    th_config_end();

    th_config("state: formats and mode are refused while drawing");
    icetStateSetBoolean(ICET_IS_DRAWING_FRAME, ICET_TRUE);
    icetSetColorFormat(0xC001);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetSetDepthFormat(0xD001);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetCompositeMode(0x0301);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetGetIntegerv(ICET_COLOR_FORMAT, &value);
    TH_CHECK_INT(value, 0xC000);
    icetGetIntegerv(ICET_DEPTH_FORMAT, &value);
    TH_CHECK_INT(value, 0xD000);
    icetGetIntegerv(ICET_COMPOSITE_MODE, &value);
    TH_CHECK_INT(value, 0x0302);
    icetStateSetBoolean(0x0080, 0); /* not drawing */
    icetSetColorFormat(0xC001);
    TH_CHECK_NO_ICET_ERROR();
    check_int1(ICET_COLOR_FORMAT, (IceTInt)0xC001);
    th_config_end();

    icetDestroyContext(context);
}

static void copy_state(void)
{
    IceTContext src = icetCreateContext(th_comm());
    IceTContext dest;
    static const IceTInt order[3] = { 7, 8, 9 };
    static const IceTFloat color[4] = { 0.25f, 0.5f, 0.75f, 1.0f };
    IceTInt rank = th_rank(), size = th_size(), i;
    IceTInt identity[64];
    IceTFloat got[4];
    unsigned char *bytes;
    const unsigned char *copied;

    for (i = 0; i < size && i < 64; i++) identity[i] = i;
    icetDiagnostics(ICET_DIAG_OFF);
    dest = icetCreateContext(th_comm());
    icetDiagnostics(ICET_DIAG_OFF);
    icetStateSetInteger(SCRATCH_B, 555); /* set only in dest */

    icetSetContext(src);
    icetStateSetInteger(ICET_RANK, 99);
    icetStateSetInteger(ICET_NUM_PROCESSES, 77);
    icetStateSetIntegerv(ICET_COMPOSITE_ORDER, 3, order);
    icetStateSetIntegerv(ICET_PROCESS_ORDERS, 3, order);
    icetStateSetIntegerv(ICET_DATA_REPLICATION_GROUP, 3, order);
    icetStateSetInteger(ICET_DATA_REPLICATION_GROUP_SIZE, 3);
    icetStateSetInteger(ICET_MAGIC_K, 5);
    icetStateSetFloatv(ICET_BACKGROUND_COLOR, 4, color);
    icetSetColorFormat(0xC002); /* RGBA_FLOAT */
    icetEnable(ICET_ORDERED_COMPOSITE);
    bytes = icetGetStateBuffer(SCRATCH_A, 5);
    memcpy(bytes, "abcde", 5);

    th_config("state: icetCopyState copies everything but the excluded");
    icetCopyState(dest, src);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(icetGetContext() == src, "current context changed");
    icetSetContext(dest);
    check_int1(ICET_RANK, rank);
    check_int1(ICET_NUM_PROCESSES, size);
    check_int_slot(ICET_COMPOSITE_ORDER, size, identity);
    check_int_slot(ICET_PROCESS_ORDERS, size, identity);
    check_int_slot(ICET_DATA_REPLICATION_GROUP, 1, &rank);
    check_int1(ICET_DATA_REPLICATION_GROUP_SIZE, 1);
    check_int1(ICET_MAGIC_K, 5);
    check_int1(ICET_COLOR_FORMAT, (IceTInt)ICET_IMAGE_COLOR_RGBA_FLOAT);
    TH_CHECK(icetIsEnabled(ICET_ORDERED_COMPOSITE), "enable not copied");
    icetGetFloatv(ICET_BACKGROUND_COLOR, got);
    TH_CHECK(memcmp(got, color, sizeof(color)) == 0, "colour not copied");
    copied = icetUnsafeStateGetBuffer(SCRATCH_A);
    TH_CHECK(copied != NULL && copied != bytes
             && icetStateGetNumEntries(SCRATCH_A) == 5
             && memcmp(copied, "abcde", 5) == 0, "buffer not copied");
    /* Unset in the source frees the slot in the destination. */
    TH_CHECK_INT(icetStateGetType(SCRATCH_B), ICET_NULL);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: icetCopyState leaves the source alone");
    icetSetContext(src);
    check_int1(ICET_RANK, 99);
    check_int1(ICET_MAGIC_K, 5);
    TH_CHECK(icetUnsafeStateGetBuffer(SCRATCH_A) == bytes, "source moved");
    th_config_end();

    icetDestroyContext(dest);
    icetDestroyContext(src);
}

static void environment(void)
{
    IceTContext context;
    struct { const char *name, *text; IceTInt expected; IceTEnum error; }
    cases[] = {
        { "ICET_MAGIC_K", "5", 5, ICET_NO_ERROR },
        { "ICET_MAGIC_K", "2", 2, ICET_NO_ERROR },
        { "ICET_MAGIC_K", "1", ICET_MAGIC_K_DEFAULT, ICET_INVALID_VALUE },
        { "ICET_MAGIC_K", "-3", ICET_MAGIC_K_DEFAULT, ICET_INVALID_VALUE },
        { "ICET_MAGIC_K", "four", ICET_MAGIC_K_DEFAULT, ICET_INVALID_VALUE },
        { "ICET_MAX_IMAGE_SPLIT", "3", 3, ICET_NO_ERROR },
        { "ICET_MAX_IMAGE_SPLIT", "1", 1, ICET_NO_ERROR },
        { "ICET_MAX_IMAGE_SPLIT", "0", ICET_MAX_IMAGE_SPLIT_DEFAULT,
          ICET_INVALID_VALUE },
        { "ICET_MAX_IMAGE_SPLIT", "12x", ICET_MAX_IMAGE_SPLIT_DEFAULT,
          ICET_INVALID_VALUE },
    };
    int i;

    icetPutEnv("ICET_MAGIC_K", NULL);
    icetPutEnv("ICET_MAX_IMAGE_SPLIT", NULL);
    icetGetError();
    for (i = 0; i < (int)(sizeof(cases) / sizeof(cases[0])); i++) {
        IceTEnum pname = strcmp(cases[i].name, "ICET_MAGIC_K") == 0
            ? ICET_MAGIC_K : ICET_MAX_IMAGE_SPLIT;
        th_config("state: env %s=%s at context creation", cases[i].name,
                  cases[i].text);
        icetPutEnv(cases[i].name, cases[i].text);
        /* Invalid values print an error line while the context is made:
         * that is the documented behaviour. */
        context = icetCreateContext(th_comm());
        TH_CHECK_ICET_ERROR(cases[i].error);
        check_int1(pname, cases[i].expected);
        icetPutEnv(cases[i].name, NULL);
        icetDestroyContext(context);
        th_config_end();
    }

    th_config("state: icetGetEnv copies and truncates");
    {
        char text[4] = "zzz";
        icetPutEnv("ICET_T_STATE_VAR", "hello");
        TH_CHECK(icetGetEnv("ICET_T_STATE_VAR", text, 4), "not found");
        TH_CHECK(strcmp(text, "hel") == 0, "got \"%s\"", text);
        icetPutEnv("ICET_T_STATE_VAR", NULL);
        TH_CHECK(!icetGetEnv("ICET_T_STATE_VAR", text, 4), "still set");
    }
    th_config_end();
}

static void buffers(void)
{
    IceTContext context = icetCreateContext(th_comm());
    IceTUByte *first, *again, *grown;
    IceTInt values[1000];
    const IceTInt *stored;
    IceTTimeStamp stamp;
    int i, ok = 1;

    icetDiagnostics(ICET_DIAG_OFF);
    for (i = 0; i < 1000; i++) values[i] = 3 * i - 7;

    th_config("state: state buffers are reused while big enough");
    first = icetGetStateBuffer(SCRATCH_A, 16);
    TH_CHECK(first != NULL, "no buffer");
    if (first == NULL) return;
    memset(first, 0x5A, 16);
    TH_CHECK_INT(icetStateGetType(SCRATCH_A), ICET_VOID);
    TH_CHECK_INT(icetStateGetNumEntries(SCRATCH_A), 16);
    stamp = icetStateGetTime(SCRATCH_A);
    again = icetGetStateBuffer(SCRATCH_A, 8);
    TH_CHECK(again == first, "smaller request moved the buffer");
    TH_CHECK(icetStateGetTime(SCRATCH_A) == stamp, "time stamp changed");
    for (i = 0; i < 16; i++) ok &= first[i] == 0x5A;
    TH_CHECK(ok, "contents changed");
    grown = icetGetStateBuffer(SCRATCH_A, 100000);
    TH_CHECK(grown != NULL, "no grown buffer");
    if (grown) memset(grown, 1, 100000);
    TH_CHECK_INT(icetStateGetNumEntries(SCRATCH_A), 100000);
    TH_CHECK(icetStateGetTime(SCRATCH_A) > stamp, "time stamp not advanced");
    TH_CHECK(icetGetStateBuffer(SCRATCH_A, 0) == grown, "0 bytes moved it");
    icetStateCheckMemory();
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: slots grow and shrink without losing values");
    icetStateSetIntegerv(SCRATCH_B, 2, values);
    icetStateSetIntegerv(SCRATCH_B, 1000, values);
    stored = icetUnsafeStateGetInteger(SCRATCH_B);
    TH_CHECK(stored && memcmp(stored, values, sizeof(values)) == 0,
             "1000 values differ");
    icetStateSetIntegerv(SCRATCH_B, 3, values + 10);
    TH_CHECK_INT(icetStateGetNumEntries(SCRATCH_B), 3);
    stored = icetUnsafeStateGetInteger(SCRATCH_B);
    TH_CHECK(stored && stored[0] == 23 && stored[2] == 29, "3 values differ");
    /* Setting a slot from its own storage (shrinking and growing). */
    icetStateSetIntegerv(SCRATCH_B, 2, stored + 1);
    stored = icetUnsafeStateGetInteger(SCRATCH_B);
    TH_CHECK(stored && stored[0] == 26 && stored[1] == 29, "self copy");
    icetStateSetDoublev(SCRATCH_B, 0, NULL);
    TH_CHECK(icetStateGetType(SCRATCH_B) == ICET_DOUBLE
             && icetStateGetNumEntries(SCRATCH_B) == 0, "empty double");
    TH_CHECK(icetStateAllocateFloat(SCRATCH_B, 10) != NULL, "allocate");
    TH_CHECK(icetStateGetType(SCRATCH_B) == ICET_FLOAT
             && icetStateGetNumEntries(SCRATCH_B) == 10, "allocated float");
    TH_CHECK(icetStateAllocatePointer(SCRATCH_B, 3) != NULL, "allocate ptr");
    TH_CHECK_INT(icetStateGetType(SCRATCH_B), ICET_POINTER);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("state: bad sizes are errors and leave the slot alone");
    icetStateSetIntegerv(SCRATCH_C, 2, values);
    icetStateSetIntegerv(SCRATCH_C, -1, values);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetStateSetIntegerv(SCRATCH_C, 3, NULL);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetGetStateBuffer(SCRATCH_C, -5) == NULL, "negative buffer");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetStateAllocateDouble(SCRATCH_C, -2) == NULL, "negative");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(icetStateGetType(SCRATCH_C) == ICET_INT
             && icetStateGetNumEntries(SCRATCH_C) == 2, "slot changed");
    icetStateSetInteger(0x0200, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    th_config_end();

    th_config("state: time stamps increase with every change");
    stamp = icetGetTimeStamp();
    icetStateSetInteger(SCRATCH_C, 1);
    TH_CHECK(icetStateGetTime(SCRATCH_C) > stamp, "stamp not newer");
    TH_CHECK(icetGetTimeStamp() > icetStateGetTime(SCRATCH_C),
             "global stamp not increasing");
    th_config_end();

    th_config("state: icetStateCheckMemory notices a write past a buffer");
    /* A fresh 10-byte buffer is held exactly; byte 10 is a guard byte. */
    first = icetGetStateBuffer(0x01A6, 10);
    TH_CHECK(first != NULL, "no buffer");
    if (first != NULL) {
        icetStateCheckMemory();
        TH_CHECK_NO_ICET_ERROR();
        first[10] ^= 0xFF;
        icetStateCheckMemory();
        TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
        first[10] ^= 0xFF;
        icetStateCheckMemory();
        TH_CHECK_NO_ICET_ERROR();
    }
    th_config_end();

    icetDestroyContext(context);
}

int t_state(void)
{
    defaults();
    conversions();
    enables_and_formats();
    copy_state();
    environment();
    buffers();
    return 0;
}
