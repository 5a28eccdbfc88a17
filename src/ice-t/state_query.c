/* state_query.c - the public face of the state: icetGet*v with their type
 * conversions, enable flags, and the format / composite mode setters.
 *
 * Conversions are C casts, except that floating values headed for an
 * integer are clamped first: an out-of-range cast would be undefined
 * behaviour, and a clamp agrees with the cast wherever the cast is defined.
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevState.h>

#include "context_private.h"

#include <limits.h>
#include <string.h>

/* How a getter treats slots it cannot convert cleanly. */
enum cast_rule {
    CAST_NUMERIC,   /* numbers convert; pointers/buffers are a bad cast */
    CAST_INTEGRAL   /* as NUMERIC, and floating slots also raise a bad cast */
};

/* Output kind of icetGetEnumv / icetGetBitFieldv (both 32-bit unsigned);
 * ICET_VOID is free because no getter writes raw bytes. */
#define OUT_UNSIGNED ICET_VOID

/* A slot element in both forms a destination might want. */
struct element {
    IceTDouble real;
    long long integer;
};

static long long
clamp_to_integer(IceTDouble value)
{
    if (!(value == value)) return 0; /* NaN */
    if (value >= (IceTDouble)LLONG_MAX) return LLONG_MAX;
    if (value <= (IceTDouble)LLONG_MIN) return LLONG_MIN;
    return (long long)value;
}

static struct element
read_element(const void *data, IceTEnum type,
             IceTSizeType i)
{
    struct element e = { 0.0, 0 };
    switch (type) {
    case ICET_DOUBLE:
        memcpy(&e.real, (const IceTDouble *)data + i, sizeof(IceTDouble));
        e.integer = clamp_to_integer(e.real);
        break;
    case ICET_FLOAT: {
        IceTFloat f;
        memcpy(&f, (const IceTFloat *)data + i, sizeof(f));
        e.real = f;
        e.integer = clamp_to_integer(e.real);
        break; }
    case ICET_INT: {
        IceTInt v;
        memcpy(&v, (const IceTInt *)data + i, sizeof(v));
        e.integer = v;
        e.real = (IceTDouble)v;
        break; }
    case ICET_BOOLEAN:
        e.integer = ((const IceTBoolean *)data)[i];
        e.real = (IceTDouble)e.integer;
        break;
    default:
        break;
    }
    return e;
}

static long long
clamp_range(long long v, long long lo, long long hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static void
write_element(void *out, IceTEnum out_type, IceTSizeType i,
              struct element e)
{
    switch (out_type) {
    case ICET_DOUBLE:
        ((IceTDouble *)out)[i] = e.real;
        break;
    case ICET_FLOAT:
        ((IceTFloat *)out)[i] = (IceTFloat)e.real;
        break;
    case ICET_INT:
        ((IceTInt *)out)[i] =
            (IceTInt)clamp_range(e.integer, INT_MIN, INT_MAX);
        break;
    case ICET_BOOLEAN:
        /* Unsigned narrowing is defined modulo 256, as a C cast. */
        ((IceTBoolean *)out)[i] = (IceTBoolean)(unsigned long long)e.integer;
        break;
    case OUT_UNSIGNED:
        ((IceTUInt *)out)[i] = (IceTUInt)(unsigned long long)
            clamp_range(e.integer, INT_MIN, (long long)UINT_MAX);
        break;
    default:
        break;
    }
}

/* The bytes of the slot, NULL after the documented error. */
static const void *
slot_for_get(IceTEnum pname, IceTEnum *type,
             IceTSizeType *count, const char *caller)
{
    if (icetStateCurrentOrError(caller) == NULL) return NULL;
    if (pname >= ICET_STATE_SIZE) {
        icetRaiseError(ICET_INVALID_ENUM, "%s: bad state name 0x%X",
                       caller, (unsigned)pname);
        return NULL;
    }
    *type = icetStateGetType(pname);
    *count = icetStateGetNumEntries(pname);
    if (*type == ICET_NULL) {
        icetRaiseError(ICET_INVALID_ENUM, "%s: state 0x%X is not set",
                       caller, (unsigned)pname);
        return NULL;
    }
    switch (*type) {
    case ICET_DOUBLE:  return icetUnsafeStateGetDouble(pname);
    case ICET_FLOAT:   return icetUnsafeStateGetFloat(pname);
    case ICET_INT:     return icetUnsafeStateGetInteger(pname);
    case ICET_BOOLEAN: return icetUnsafeStateGetBoolean(pname);
    case ICET_POINTER: return icetUnsafeStateGetPointer(pname);
    default:           return icetUnsafeStateGetBuffer(pname);
    }
}

static void
get_numbers(IceTEnum pname, IceTEnum out_type, void *out,
            enum cast_rule rule, const char *caller)
{
    IceTEnum type = ICET_NULL;
    IceTSizeType count = 0, i;
    const void *data = slot_for_get(pname, &type, &count, caller);
    if (data == NULL) return;
    if (type == ICET_POINTER || type == ICET_VOID) {
        icetRaiseError(ICET_BAD_CAST,
                       "%s: state 0x%X holds pointers or bytes",
                       caller, (unsigned)pname);
        return;
    }
    if (rule == CAST_INTEGRAL && (type == ICET_DOUBLE || type == ICET_FLOAT)) {
        /* Documented: the error is raised but the values still copied. */
        icetRaiseError(ICET_BAD_CAST,
                       "%s: state 0x%X is floating point, not an enum",
                       caller, (unsigned)pname);
    }
    if (out == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "%s: NULL output", caller);
        return;
    }
    for (i = 0; i < count; i++) {
        write_element(out, out_type, i, read_element(data, type, i));
    }
}

void
icetGetDoublev(IceTEnum pname, IceTDouble *params)
{
    get_numbers(pname, ICET_DOUBLE, params, CAST_NUMERIC, "icetGetDoublev");
}

void
icetGetFloatv(IceTEnum pname, IceTFloat *params)
{
    get_numbers(pname, ICET_FLOAT, params, CAST_NUMERIC, "icetGetFloatv");
}

void
icetGetIntegerv(IceTEnum pname, IceTInt *params)
{
    get_numbers(pname, ICET_INT, params, CAST_NUMERIC, "icetGetIntegerv");
}

void
icetGetBooleanv(IceTEnum pname, IceTBoolean *params)
{
    get_numbers(pname, ICET_BOOLEAN, params, CAST_NUMERIC,
                "icetGetBooleanv");
}

void
icetGetEnumv(IceTEnum pname, IceTEnum *params)
{
    get_numbers(pname, OUT_UNSIGNED, params, CAST_INTEGRAL, "icetGetEnumv");
}

void
icetGetBitFieldv(IceTEnum pname, IceTBitField *bitfield)
{
    get_numbers(pname, OUT_UNSIGNED, bitfield, CAST_INTEGRAL,
                "icetGetBitFieldv");
}

void
icetGetPointerv(IceTEnum pname, IceTVoid **params)
{
    IceTEnum type = ICET_NULL;
    IceTSizeType count = 0, i;
    const void *data = slot_for_get(pname, &type, &count, "icetGetPointerv");
    if (data == NULL) return;
    if (type != ICET_POINTER) {
        icetRaiseError(ICET_BAD_CAST, "icetGetPointerv: state 0x%X is not "
                       "a pointer", (unsigned)pname);
        if (type == ICET_VOID) return; /* bytes have no pointer reading */
    }
    if (params == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "icetGetPointerv: NULL output");
        return;
    }
    for (i = 0; i < count; i++) {
        if (type == ICET_POINTER) {
            const IceTVoid *p;
            memcpy(&p, (const IceTVoid *const *)data + i, sizeof(p));
            params[i] = (IceTVoid *)(IceTPointerArithmetic)p;
        } else {
            /* Copy anyway, as documented: the number as an address. */
            params[i] = (IceTVoid *)(IceTPointerArithmetic)
                read_element(data, type, i).integer;
        }
    }
}

static IceTBoolean
enable_name_valid(IceTEnum pname, const char *caller)
{
    if (pname < ICET_STATE_ENABLE_START || pname >= ICET_STATE_ENABLE_END) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: 0x%X is not an enable flag", caller,
                       (unsigned)pname);
        return ICET_FALSE;
    }
    return ICET_TRUE;
}

void
icetEnable(IceTEnum pname)
{
    if (icetStateCurrentOrError("icetEnable") == NULL) return;
    if (!enable_name_valid(pname, "icetEnable")) return;
    icetStateSetBoolean(pname, ICET_TRUE);
}

void
icetDisable(IceTEnum pname)
{
    if (icetStateCurrentOrError("icetDisable") == NULL) return;
    if (!enable_name_valid(pname, "icetDisable")) return;
    icetStateSetBoolean(pname, ICET_FALSE);
}

IceTBoolean
icetIsEnabled(IceTEnum pname)
{
    IceTInt value;
    if (icetStateCurrentOrError("icetIsEnabled") == NULL) return ICET_FALSE;
    if (!enable_name_valid(pname, "icetIsEnabled")) return ICET_FALSE;
    /* A flag nobody ever set reads as disabled. */
    if (!icetStatePeekInteger(pname, &value)) return ICET_FALSE;
    return value ? ICET_TRUE : ICET_FALSE;
}

/* Formats and modes must not change under a running strategy. */
static IceTBoolean
refuse_while_drawing(const char *caller)
{
    IceTInt drawing = 0;
    if (icetStateCurrentOrError(caller) == NULL) return ICET_TRUE;
    if (icetStatePeekInteger(ICET_IS_DRAWING_FRAME, &drawing) && drawing) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s called while drawing a frame", caller);
        return ICET_TRUE;
    }
    return ICET_FALSE;
}

void
icetSetColorFormat(IceTEnum color_format)
{
    if (refuse_while_drawing("icetSetColorFormat")) return;
    switch (color_format) {
    case ICET_IMAGE_COLOR_RGBA_UBYTE:
    case ICET_IMAGE_COLOR_RGBA_FLOAT:
    case ICET_IMAGE_COLOR_RGB_FLOAT:
    case ICET_IMAGE_COLOR_NONE:
        icetStateSetInteger(ICET_COLOR_FORMAT, (IceTInt)color_format);
        break;
    default:
        icetRaiseError(ICET_INVALID_ENUM, "Invalid color format 0x%X",
                       (unsigned)color_format);
        break;
    }
}

void
icetSetDepthFormat(IceTEnum depth_format)
{
    if (refuse_while_drawing("icetSetDepthFormat")) return;
    switch (depth_format) {
    case ICET_IMAGE_DEPTH_FLOAT:
    case ICET_IMAGE_DEPTH_FLOAT_INTERVAL:   /* layered frames only */
    case ICET_IMAGE_DEPTH_NONE:
        icetStateSetInteger(ICET_DEPTH_FORMAT, (IceTInt)depth_format);
        break;
    default:
        icetRaiseError(ICET_INVALID_ENUM, "Invalid depth format 0x%X",
                       (unsigned)depth_format);
        break;
    }
}

void
icetCompositeMode(IceTEnum mode)
{
    if (refuse_while_drawing("icetCompositeMode")) return;
    if (mode != ICET_COMPOSITE_MODE_Z_BUFFER
        && mode != ICET_COMPOSITE_MODE_BLEND) {
        icetRaiseError(ICET_INVALID_ENUM, "Invalid composite mode 0x%X",
                       (unsigned)mode);
        return;
    }
    icetStateSetInteger(ICET_COMPOSITE_MODE, (IceTInt)mode);
}
