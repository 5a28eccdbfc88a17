/* diagnostics.c - errors, warnings and debug messages.
 *
 * The recorded code is process-global (as upstream), not per context:
 * icetGetError must work even when the diagnostic came from code running
 * without a context, so nothing here may depend on one existing.
 */

#include <IceT.h>
#include <IceTDevDiagnostics.h>

#include "context_private.h"

#include <stdarg.h>
#include <stdio.h>

/* Level mask used while no context is current (the context default). */
#define NO_CONTEXT_DEFAULT_LEVEL (ICET_DIAG_ALL_NODES | ICET_DIAG_WARNINGS)

static IceTEnum stored_code = ICET_NO_ERROR;
static IceTBitField stored_level = 0;
static IceTBitField no_context_level = NO_CONTEXT_DEFAULT_LEVEL;

static const char *
level_name(IceTBitField level)
{
    switch (level) {
    case ICET_DIAG_ERRORS:   return "ERROR";
    case ICET_DIAG_WARNINGS: return "WARNING";
    case ICET_DIAG_DEBUG:    return "DEBUG";
    default:                 return "DIAGNOSTIC";
    }
}

static void
record(IceTEnum type, IceTBitField level)
{
    if (type == ICET_NO_ERROR) return;
    /* Lower level numbers are more severe and win. */
    if (stored_code == ICET_NO_ERROR || level < stored_level) {
        stored_code = type;
        stored_level = level;
    }
}

void
icetRaiseDiagnostic(IceTEnum type,
                    IceTBitField level,
                    const char *file,
                    int line,
                    const char *format,
                    ...)
{
    IceTBitField severity = level & 0xFF;
    IceTInt mask_value;
    IceTBitField mask;
    IceTInt rank = -1;
    IceTBoolean have_rank;
    char message[1024];
    char where[320];
    va_list args;

    record(type, severity);
    if (severity == ICET_DIAG_ERRORS) icetDebugBreak();

    if (icetStatePeekInteger(ICET_DIAGNOSTIC_LEVEL, &mask_value)) {
        mask = (IceTBitField)mask_value;
    } else {
        mask = no_context_level;
    }
    if (severity == 0 || (mask & severity) != severity) return;

    have_rank = icetStatePeekInteger(ICET_RANK, &rank);
    if (!(mask & ICET_DIAG_ALL_NODES) && have_rank && rank != 0) return;

    message[0] = '\0';
    if (format != NULL) {
        va_start(args, format);
        vsnprintf(message, sizeof(message), format, args);
        va_end(args);
    }

#ifdef DEBUG
    snprintf(where, sizeof(where), "%s:%d:", file ? file : "?", line);
#else
    (void)file;
    (void)line;
    where[0] = '\0';
#endif

    if (mask & ICET_DIAG_ALL_NODES) {
        if (have_rank) {
            printf("ICET,%d:%s: %s%s\n",
                   (int)rank, level_name(severity), where, message);
        } else {
            printf("ICET,?:%s: %s%s\n", level_name(severity), where, message);
        }
    } else {
        printf("ICET:%s: %s%s\n", level_name(severity), where, message);
    }
    fflush(stdout);
}

void
icetDebugBreak(void)
{
    /* Deliberately empty: a place for a debugger breakpoint. */
}

void
icetDiagnostics(IceTBitField mask)
{
    if (icetStateCurrentQuiet() == NULL) {
        /* Lets code without a context (and tests of that case) silence
         * the messages too. */
        no_context_level = mask;
        return;
    }
    icetStateSetInteger(ICET_DIAGNOSTIC_LEVEL, (IceTInt)mask);
}

IceTEnum
icetGetError(void)
{
    IceTEnum code = stored_code;
    stored_code = ICET_NO_ERROR;
    stored_level = 0;
    return code;
}
