/* IceTDevDiagnostics.h - raising errors, warnings and debug messages.
 *
 * A diagnostic records its code for icetGetError (an error replaces a
 * stored warning, never the reverse; otherwise the first code stays until
 * icetGetError reads it) and is printed when the context's
 * ICET_DIAGNOSTIC_LEVEL asks for its level.
 */

#ifndef ICET_DEV_DIAGNOSTICS_H
#define ICET_DEV_DIAGNOSTICS_H

#include <IceT.h>

#ifdef __cplusplus
extern "C" {
#endif

ICET_EXPORT void icetRaiseDiagnostic(IceTEnum type,
                                     IceTBitField level,
                                     const char *file,
                                     int line,
                                     const char *format,
                                     ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Called on every error, in every build type; it does nothing and is
 * there to hold a debugger breakpoint. */
ICET_EXPORT void icetDebugBreak(void);

#define icetRaiseError(type, ...) \
    icetRaiseDiagnostic(type, ICET_DIAG_ERRORS, __FILE__, __LINE__, __VA_ARGS__)
#define icetRaiseWarning(type, ...) \
    icetRaiseDiagnostic(type, ICET_DIAG_WARNINGS, __FILE__, __LINE__, __VA_ARGS__)
#ifdef DEBUG
#define icetRaiseDebug(...) \
    icetRaiseDiagnostic(ICET_NO_ERROR, ICET_DIAG_DEBUG, __FILE__, __LINE__, __VA_ARGS__)
#else
#define icetRaiseDebug(...)
#endif

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_DIAGNOSTICS_H */
