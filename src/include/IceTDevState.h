/* IceTDevState.h - the state array behind icetGet*.
 *
 * Every context owns ICET_STATE_SIZE slots.  A slot has a type (ICET_INT,
 * ICET_FLOAT, ICET_DOUBLE, ICET_BOOLEAN, ICET_POINTER, ICET_VOID for byte
 * buffers, ICET_NULL when unset), a number of entries and the time stamp of
 * its last change.  The functions here act on the current context.
 */

#ifndef ICET_DEV_STATE_H
#define ICET_DEV_STATE_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A global counter that increases with every state change (not wall time). */
typedef IceTUnsignedInt64 IceTTimeStamp;

struct IceTStateValue;
typedef struct IceTStateValue *IceTState;

IceTState icetStateCreate(void);
void icetStateDestroy(IceTState state);
void icetStateCopy(IceTState dest, const IceTState src);
void icetStateSetDefaults(void);
/* Checks the guard bytes around every state buffer (debug aid). */
ICET_EXPORT void icetStateCheckMemory(void);

ICET_EXPORT void icetStateSetDoublev(IceTEnum pname,
                                     IceTSizeType num_entries,
                                     const IceTDouble *data);
ICET_EXPORT void icetStateSetFloatv(IceTEnum pname,
                                    IceTSizeType num_entries,
                                    const IceTFloat *data);
ICET_EXPORT void icetStateSetIntegerv(IceTEnum pname,
                                      IceTSizeType num_entries,
                                      const IceTInt *data);
ICET_EXPORT void icetStateSetBooleanv(IceTEnum pname,
                                      IceTSizeType num_entries,
                                      const IceTBoolean *data);
ICET_EXPORT void icetStateSetPointerv(IceTEnum pname,
                                      IceTSizeType num_entries,
                                      const IceTVoid **data);

ICET_EXPORT void icetStateSetDouble(IceTEnum pname, IceTDouble value);
ICET_EXPORT void icetStateSetFloat(IceTEnum pname, IceTFloat value);
ICET_EXPORT void icetStateSetInteger(IceTEnum pname, IceTInt value);
ICET_EXPORT void icetStateSetBoolean(IceTEnum pname, IceTBoolean value);
ICET_EXPORT void icetStateSetPointer(IceTEnum pname, const IceTVoid *value);

ICET_EXPORT IceTEnum icetStateGetType(IceTEnum pname);
ICET_EXPORT IceTSizeType icetStateGetNumEntries(IceTEnum pname);
ICET_EXPORT IceTTimeStamp icetStateGetTime(IceTEnum pname);

/* Direct read access to a slot's data; the type must match (else
 * ICET_BAD_CAST and NULL). */
ICET_EXPORT const IceTDouble *icetUnsafeStateGetDouble(IceTEnum pname);
ICET_EXPORT const IceTFloat *icetUnsafeStateGetFloat(IceTEnum pname);
ICET_EXPORT const IceTInt *icetUnsafeStateGetInteger(IceTEnum pname);
ICET_EXPORT const IceTBoolean *icetUnsafeStateGetBoolean(IceTEnum pname);
ICET_EXPORT const IceTVoid **icetUnsafeStateGetPointer(IceTEnum pname);
ICET_EXPORT const IceTVoid *icetUnsafeStateGetBuffer(IceTEnum pname);

/* Resize a slot to num_entries of a type and return its storage. */
ICET_EXPORT IceTDouble *icetStateAllocateDouble(IceTEnum pname,
                                                IceTSizeType num_entries);
ICET_EXPORT IceTFloat *icetStateAllocateFloat(IceTEnum pname,
                                              IceTSizeType num_entries);
ICET_EXPORT IceTInt *icetStateAllocateInteger(IceTEnum pname,
                                              IceTSizeType num_entries);
ICET_EXPORT IceTBoolean *icetStateAllocateBoolean(IceTEnum pname,
                                                  IceTSizeType num_entries);
ICET_EXPORT IceTVoid **icetStateAllocatePointer(IceTEnum pname,
                                                IceTSizeType num_entries);

/* A scratch byte buffer of at least num_bytes kept in slot pname; its
 * contents survive only while nobody else resizes the slot.  A request the
 * buffer already covers returns it unchanged (same time stamp); the result
 * is non-NULL even for 0 bytes, NULL only after an error. */
ICET_EXPORT IceTVoid *icetGetStateBuffer(IceTEnum pname,
                                         IceTSizeType num_bytes);

ICET_EXPORT IceTTimeStamp icetGetTimeStamp(void);

/* Prints every set slot (debug aid). */
void icetStateDump(void);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_STATE_H */
