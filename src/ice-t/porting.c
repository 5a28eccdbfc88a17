/* porting.c - type widths and thin wrappers over the C library. */

/* setenv/unsetenv are POSIX, hidden by a strict C99 compile. */
#if !defined(_WIN32) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 200112L
#endif

#include <IceT.h>
#include <IceTDevDiagnostics.h>
#include <IceTDevPorting.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

IceTInt
icetTypeWidth(IceTEnum type)
{
    switch (type) {
    case ICET_BOOLEAN: return (IceTInt)sizeof(IceTBoolean);
    case ICET_BYTE:    return (IceTInt)sizeof(IceTByte);
    case ICET_SHORT:   return (IceTInt)sizeof(IceTShort);
    case ICET_INT:     return (IceTInt)sizeof(IceTInt);
    case ICET_FLOAT:   return (IceTInt)sizeof(IceTFloat);
    case ICET_DOUBLE:  return (IceTInt)sizeof(IceTDouble);
    case ICET_POINTER: return (IceTInt)sizeof(IceTVoid *);
    case ICET_VOID:    return 1;
    case ICET_NULL:    return 0;
    default:
        icetRaiseError(ICET_INVALID_ENUM, "Bad type identifier 0x%X",
                       (unsigned)type);
        return 0;
    }
}

IceTBoolean
icetGetEnv(const char *variable_name,
           char *buffer,
           IceTSizeType buffer_size)
{
    const char *value;
    size_t length;
    if (variable_name == NULL) return ICET_FALSE;
    value = getenv(variable_name);
    if (value == NULL) return ICET_FALSE;
    if (buffer != NULL && buffer_size > 0) {
        length = strlen(value);
        if (length > (size_t)buffer_size - 1) length = (size_t)buffer_size - 1;
        memcpy(buffer, value, length);
        buffer[length] = '\0';
    }
    return ICET_TRUE;
}

void
icetPutEnv(const char *name, const char *value)
{
    int failed;
    if (name == NULL || name[0] == '\0' || strchr(name, '=') != NULL) {
        icetRaiseError(ICET_INVALID_VALUE, "Bad environment variable name");
        return;
    }
#ifdef _WIN32
    failed = _putenv_s(name, value ? value : "");
#else
    failed = value ? setenv(name, value, 1) : unsetenv(name);
#endif
    if (failed) {
        icetRaiseError(ICET_OUT_OF_MEMORY,
                       "Could not set environment variable %s", name);
    }
}

IceTSizeType
icetSnprintf(char *buffer,
             IceTSizeType size,
             const char *format,
             ...)
{
    va_list args;
    int written;
    va_start(args, format);
    if (buffer == NULL || size <= 0) {
        written = vsnprintf(NULL, 0, format, args);
    } else {
        written = vsnprintf(buffer, (size_t)size, format, args);
        /* C99 terminates on truncation; an encoding error may not. */
        if (written < 0) buffer[0] = '\0';
    }
    va_end(args);
    return (IceTSizeType)written;
}
