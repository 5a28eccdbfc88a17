/* state.c - the slots of a context's state array.
 *
 * Each slot owns one heap block with GUARD_BYTES of a known pattern on
 * both sides of its data, so icetStateCheckMemory can catch writes past
 * either end.  A slot keeps its block while the data fits, which lets
 * per-frame scratch buffers settle at their largest size.
 */

#include <IceT.h>
#include <IceTDevContext.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevPorting.h>
#include <IceTDevState.h>

#include "context_private.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 16 keeps the data as aligned as malloc's own result. */
#define GUARD_BYTES 16
#define GUARD_VALUE 0xDC

struct IceTStateValue {
    IceTEnum type;
    IceTSizeType num_entries;
    size_t buffer_size;       /* usable bytes at data */
    IceTUByte *block;         /* malloc'ed: guard, data, guard */
    IceTTimeStamp mod_time;
};

static IceTTimeStamp global_time = 0;

IceTTimeStamp
icetGetTimeStamp(void)
{
    return ++global_time;
}

static IceTUByte *
slot_data(const struct IceTStateValue *slot)
{
    return slot->block ? slot->block + GUARD_BYTES : NULL;
}

IceTState
icetStateCurrentOrError(const char *caller)
{
    IceTState state = icetStateCurrentQuiet();
    if (state == NULL) {
        icetRaiseError(ICET_INVALID_OPERATION,
                       "%s called without a current IceT context", caller);
    }
    return state;
}

/* The slot of pname in the current context, or NULL after an error. */
static struct IceTStateValue *
current_slot(IceTEnum pname, const char *caller)
{
    IceTState state = icetStateCurrentOrError(caller);
    if (state == NULL) return NULL;
    if (pname >= ICET_STATE_SIZE) {
        icetRaiseError(ICET_INVALID_ENUM,
                       "%s: state name 0x%X out of range",
                       caller, (unsigned)pname);
        return NULL;
    }
    return &state[pname];
}

IceTState
icetStateCreate(void)
{
    /* calloc leaves every slot ICET_NULL (== 0) with no block. */
    IceTState state = calloc(ICET_STATE_SIZE, sizeof(struct IceTStateValue));
    if (state == NULL) {
        icetRaiseError(ICET_OUT_OF_MEMORY, "Could not allocate IceT state");
    }
    return state;
}

static void
slot_clear(struct IceTStateValue *slot)
{
    free(slot->block);
    slot->block = NULL;
    slot->buffer_size = 0;
    slot->type = ICET_NULL;
    slot->num_entries = 0;
    slot->mod_time = icetGetTimeStamp();
}

void
icetStateClearAll(IceTState state)
{
    IceTEnum pname;
    if (state == NULL) return;
    for (pname = 0; pname < ICET_STATE_SIZE; pname++) {
        if (state[pname].type != ICET_NULL || state[pname].block != NULL) {
            slot_clear(&state[pname]);
        }
    }
}

void
icetStateDestroy(IceTState state)
{
    IceTEnum pname;
    if (state == NULL) return;
    for (pname = 0; pname < ICET_STATE_SIZE; pname++) {
        free(state[pname].block);
    }
    free(state);
}

/* Makes slot hold num_entries of type and returns its data.  If copy_from
 * is given its bytes are copied in before the old block is released, so a
 * caller may pass the slot's own data.  On failure the slot is unchanged. */
static void *
slot_resize(struct IceTStateValue *slot,
            IceTEnum type,
            IceTSizeType num_entries,
            const void *copy_from)
{
    IceTInt width = icetTypeWidth(type);
    size_t bytes;

    if (num_entries < 0) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "Negative number of state entries (%d)",
                       (int)num_entries);
        return NULL;
    }
    if (width <= 0 && type != ICET_NULL) return NULL; /* enum error raised */
    if (width > 0 &&
        (size_t)num_entries > (SIZE_MAX - 2*GUARD_BYTES) / (size_t)width) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "State entries %d of width %d overflow",
                       (int)num_entries, (int)width);
        return NULL;
    }
    bytes = (size_t)num_entries * (size_t)(width > 0 ? width : 0);

    if (slot->block == NULL || bytes > slot->buffer_size) {
        IceTUByte *block = malloc(bytes + 2*GUARD_BYTES);
        if (block == NULL) {
            icetRaiseError(ICET_OUT_OF_MEMORY,
                           "Could not allocate %lu bytes of state",
                           (unsigned long)bytes);
            return NULL;
        }
        memset(block, GUARD_VALUE, GUARD_BYTES);
        memset(block + GUARD_BYTES + bytes, GUARD_VALUE, GUARD_BYTES);
        if (copy_from != NULL && bytes > 0) {
            memcpy(block + GUARD_BYTES, copy_from, bytes);
        }
        free(slot->block);
        slot->block = block;
        slot->buffer_size = bytes;
    } else if (copy_from != NULL && bytes > 0) {
        memmove(slot_data(slot), copy_from, bytes);
    }

    slot->type = type;
    slot->num_entries = num_entries;
    slot->mod_time = icetGetTimeStamp();
    return slot_data(slot);
}

static void
state_set(IceTEnum pname,
          IceTEnum type,
          IceTSizeType num_entries,
          const void *data,
          const char *caller)
{
    struct IceTStateValue *slot = current_slot(pname, caller);
    if (slot == NULL) return;
    if (num_entries > 0 && data == NULL) {
        icetRaiseError(ICET_INVALID_VALUE,
                       "%s: NULL data for %d entries", caller,
                       (int)num_entries);
        return;
    }
    slot_resize(slot, type, num_entries, data);
}

void
icetStateSetDoublev(IceTEnum pname, IceTSizeType num_entries,
                    const IceTDouble *data)
{
    state_set(pname, ICET_DOUBLE, num_entries, data, "icetStateSetDoublev");
}

void
icetStateSetFloatv(IceTEnum pname, IceTSizeType num_entries,
                   const IceTFloat *data)
{
    state_set(pname, ICET_FLOAT, num_entries, data, "icetStateSetFloatv");
}

void
icetStateSetIntegerv(IceTEnum pname, IceTSizeType num_entries,
                     const IceTInt *data)
{
    state_set(pname, ICET_INT, num_entries, data, "icetStateSetIntegerv");
}

void
icetStateSetBooleanv(IceTEnum pname, IceTSizeType num_entries,
                     const IceTBoolean *data)
{
    state_set(pname, ICET_BOOLEAN, num_entries, data, "icetStateSetBooleanv");
}

void
icetStateSetPointerv(IceTEnum pname, IceTSizeType num_entries,
                     const IceTVoid **data)
{
    state_set(pname, ICET_POINTER, num_entries, data, "icetStateSetPointerv");
}

void
icetStateSetDouble(IceTEnum pname, IceTDouble value)
{
    icetStateSetDoublev(pname, 1, &value);
}

void
icetStateSetFloat(IceTEnum pname, IceTFloat value)
{
    icetStateSetFloatv(pname, 1, &value);
}

void
icetStateSetInteger(IceTEnum pname, IceTInt value)
{
    icetStateSetIntegerv(pname, 1, &value);
}

void
icetStateSetBoolean(IceTEnum pname, IceTBoolean value)
{
    icetStateSetBooleanv(pname, 1, &value);
}

void
icetStateSetPointer(IceTEnum pname, const IceTVoid *value)
{
    icetStateSetPointerv(pname, 1, &value);
}

IceTEnum
icetStateGetType(IceTEnum pname)
{
    struct IceTStateValue *slot = current_slot(pname, "icetStateGetType");
    return slot ? slot->type : ICET_NULL;
}

IceTSizeType
icetStateGetNumEntries(IceTEnum pname)
{
    struct IceTStateValue *slot =
        current_slot(pname, "icetStateGetNumEntries");
    return slot ? slot->num_entries : 0;
}

IceTTimeStamp
icetStateGetTime(IceTEnum pname)
{
    struct IceTStateValue *slot = current_slot(pname, "icetStateGetTime");
    return slot ? slot->mod_time : 0;
}

static void *
unsafe_get(IceTEnum pname, IceTEnum type, const char *caller)
{
    struct IceTStateValue *slot = current_slot(pname, caller);
    if (slot == NULL) return NULL;
    if (slot->type != type) {
        icetRaiseError(ICET_BAD_CAST,
                       "%s: state 0x%X has type 0x%X, not 0x%X", caller,
                       (unsigned)pname, (unsigned)slot->type, (unsigned)type);
        return NULL;
    }
    return slot_data(slot);
}

const IceTDouble *
icetUnsafeStateGetDouble(IceTEnum pname)
{
    return unsafe_get(pname, ICET_DOUBLE, "icetUnsafeStateGetDouble");
}

const IceTFloat *
icetUnsafeStateGetFloat(IceTEnum pname)
{
    return unsafe_get(pname, ICET_FLOAT, "icetUnsafeStateGetFloat");
}

const IceTInt *
icetUnsafeStateGetInteger(IceTEnum pname)
{
    return unsafe_get(pname, ICET_INT, "icetUnsafeStateGetInteger");
}

const IceTBoolean *
icetUnsafeStateGetBoolean(IceTEnum pname)
{
    return unsafe_get(pname, ICET_BOOLEAN, "icetUnsafeStateGetBoolean");
}

const IceTVoid **
icetUnsafeStateGetPointer(IceTEnum pname)
{
    return unsafe_get(pname, ICET_POINTER, "icetUnsafeStateGetPointer");
}

const IceTVoid *
icetUnsafeStateGetBuffer(IceTEnum pname)
{
    return unsafe_get(pname, ICET_VOID, "icetUnsafeStateGetBuffer");
}

static void *
state_allocate(IceTEnum pname, IceTEnum type,
               IceTSizeType num_entries, const char *caller)
{
    struct IceTStateValue *slot = current_slot(pname, caller);
    return slot ? slot_resize(slot, type, num_entries, NULL) : NULL;
}

IceTDouble *
icetStateAllocateDouble(IceTEnum pname, IceTSizeType num_entries)
{
    return state_allocate(pname, ICET_DOUBLE, num_entries,
                          "icetStateAllocateDouble");
}

IceTFloat *
icetStateAllocateFloat(IceTEnum pname, IceTSizeType num_entries)
{
    return state_allocate(pname, ICET_FLOAT, num_entries,
                          "icetStateAllocateFloat");
}

IceTInt *
icetStateAllocateInteger(IceTEnum pname, IceTSizeType num_entries)
{
    return state_allocate(pname, ICET_INT, num_entries,
                          "icetStateAllocateInteger");
}

IceTBoolean *
icetStateAllocateBoolean(IceTEnum pname,
                         IceTSizeType num_entries)
{
    return state_allocate(pname, ICET_BOOLEAN, num_entries,
                          "icetStateAllocateBoolean");
}

IceTVoid **
icetStateAllocatePointer(IceTEnum pname, IceTSizeType num_entries)
{
    return state_allocate(pname, ICET_POINTER, num_entries,
                          "icetStateAllocatePointer");
}

IceTVoid *
icetGetStateBuffer(IceTEnum pname, IceTSizeType num_bytes)
{
    struct IceTStateValue *slot = current_slot(pname, "icetGetStateBuffer");
    if (slot == NULL) return NULL;
    /* An unchanged buffer keeps its time stamp: callers use it to tell
     * whether the contents are still theirs. */
    if (slot->type == ICET_VOID && num_bytes >= 0
        && slot->num_entries >= num_bytes) {
        return slot_data(slot);
    }
    return slot_resize(slot, ICET_VOID, num_bytes, NULL);
}

static IceTBoolean
is_copy_excluded(IceTEnum pname)
{
    switch (pname) {
    case ICET_RANK:
    case ICET_NUM_PROCESSES:
    case ICET_DATA_REPLICATION_GROUP:
    case ICET_DATA_REPLICATION_GROUP_SIZE:
    case ICET_COMPOSITE_ORDER:
    case ICET_PROCESS_ORDERS:
        return ICET_TRUE;
    default:
        return ICET_FALSE;
    }
}

void
icetStateCopy(IceTState dest, const IceTState src)
{
    IceTEnum pname;
    if (dest == NULL || src == NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "icetStateCopy of a NULL state");
        return;
    }
    if (dest == src) return;
    for (pname = 0; pname < ICET_STATE_SIZE; pname++) {
        const struct IceTStateValue *from = &src[pname];
        struct IceTStateValue *to = &dest[pname];
        if (is_copy_excluded(pname)) continue;
        if (from->type == ICET_NULL) {
            if (to->type != ICET_NULL || to->block != NULL) slot_clear(to);
            continue;
        }
        slot_resize(to, from->type, from->num_entries, slot_data(from));
    }
}

/* Returns ICET_FALSE if a guard byte around the slot's data changed. */
static IceTBoolean
slot_guards_intact(const struct IceTStateValue *slot)
{
    const IceTUByte *front = slot->block;
    const IceTUByte *back;
    size_t i;
    if (front == NULL) return ICET_TRUE;
    back = front + GUARD_BYTES + slot->buffer_size;
    for (i = 0; i < GUARD_BYTES; i++) {
        if (front[i] != GUARD_VALUE || back[i] != GUARD_VALUE) {
            return ICET_FALSE;
        }
    }
    return ICET_TRUE;
}

void
icetStateCheckMemory(void)
{
    IceTState state = icetStateCurrentOrError("icetStateCheckMemory");
    IceTEnum pname;
    if (state == NULL) return;
    for (pname = 0; pname < ICET_STATE_SIZE; pname++) {
        if (!slot_guards_intact(&state[pname])) {
            icetRaiseError(ICET_SANITY_CHECK_FAIL,
                           "Memory around state variable 0x%X was overwritten",
                           (unsigned)pname);
        }
    }
}

IceTBoolean
icetStatePeekInteger(IceTEnum pname, IceTInt *value)
{
    IceTState state = icetStateCurrentQuiet();
    const struct IceTStateValue *slot;
    if (state == NULL || pname >= ICET_STATE_SIZE) return ICET_FALSE;
    slot = &state[pname];
    if (slot->num_entries < 1) return ICET_FALSE;
    if (slot->type == ICET_INT) {
        memcpy(value, slot_data(slot), sizeof(IceTInt));
        return ICET_TRUE;
    }
    if (slot->type == ICET_BOOLEAN) {
        *value = *slot_data(slot);
        return ICET_TRUE;
    }
    return ICET_FALSE;
}

IceTBoolean
icetStatePeekDouble(IceTEnum pname, IceTDouble *value)
{
    IceTState state = icetStateCurrentQuiet();
    const struct IceTStateValue *slot;
    IceTInt integer;
    if (state == NULL || pname >= ICET_STATE_SIZE) return ICET_FALSE;
    slot = &state[pname];
    if (slot->num_entries < 1) return ICET_FALSE;
    if (slot->type == ICET_DOUBLE) {
        memcpy(value, slot_data(slot), sizeof(IceTDouble));
        return ICET_TRUE;
    }
    if (slot->type == ICET_FLOAT) {
        IceTFloat f;
        memcpy(&f, slot_data(slot), sizeof(f));
        *value = f;
        return ICET_TRUE;
    }
    if (icetStatePeekInteger(pname, &integer)) {
        *value = integer;
        return ICET_TRUE;
    }
    return ICET_FALSE;
}

static const char *
type_name(IceTEnum type)
{
    switch (type) {
    case ICET_DOUBLE:  return "double";
    case ICET_FLOAT:   return "float";
    case ICET_INT:     return "int";
    case ICET_BOOLEAN: return "boolean";
    case ICET_POINTER: return "pointer";
    case ICET_VOID:    return "buffer";
    default:           return "?";
    }
}

static void
dump_first_value(const struct IceTStateValue *slot)
{
    const IceTUByte *data = slot_data(slot);
    if (slot->num_entries < 1 || data == NULL) return;
    switch (slot->type) {
    case ICET_DOUBLE: {
        IceTDouble v; memcpy(&v, data, sizeof(v)); printf(" [0]=%g", v);
        break; }
    case ICET_FLOAT: {
        IceTFloat v; memcpy(&v, data, sizeof(v)); printf(" [0]=%g", v);
        break; }
    case ICET_INT: {
        IceTInt v; memcpy(&v, data, sizeof(v)); printf(" [0]=%d", (int)v);
        break; }
    case ICET_BOOLEAN:
        printf(" [0]=%d", (int)data[0]);
        break;
    case ICET_POINTER: {
        const IceTVoid *v; memcpy(&v, data, sizeof(v));
        printf(" [0]=%p", v);
        break; }
    default:
        break;
    }
}

void
icetStateDump(void)
{
    IceTState state = icetStateCurrentOrError("icetStateDump");
    IceTEnum pname;
    if (state == NULL) return;
    printf("IceT state:\n");
    for (pname = 0; pname < ICET_STATE_SIZE; pname++) {
        const struct IceTStateValue *slot = &state[pname];
        if (slot->type == ICET_NULL) continue;
        printf("  0x%03X %-7s entries %d, %lu bytes held, time %llu",
               (unsigned)pname, type_name(slot->type), (int)slot->num_entries,
               (unsigned long)slot->buffer_size,
               (unsigned long long)slot->mod_time);
        dump_first_value(slot);
        printf("%s\n", slot_guards_intact(slot) ? "" : " GUARD BYTES BROKEN");
    }
    fflush(stdout);
}
