/* IceTDevPorting.h - small platform helpers. */

#ifndef ICET_DEV_PORTING_H
#define ICET_DEV_PORTING_H

#include <IceT.h>

#ifdef _WIN32
#define fdopen _fdopen
#define strncpy(dest, src, size) strncpy_s(dest, size, src, _TRUNCATE)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Bytes of one element of an IceT data type: ICET_INT 4, ICET_VOID 1
 * (byte buffers), ICET_POINTER sizeof(void *), ICET_NULL 0; an unknown
 * type raises ICET_INVALID_ENUM and gives 0. */
ICET_EXPORT IceTInt icetTypeWidth(IceTEnum type);

/* Copies the environment variable into buffer (NUL-terminated, cut to
 * buffer_size); returns ICET_FALSE if it is not set. */
ICET_EXPORT IceTBoolean icetGetEnv(const char *variable_name,
                                   char *buffer,
                                   IceTSizeType buffer_size);
/* Sets (overwrites) an environment variable; a NULL value removes it. */
ICET_EXPORT void icetPutEnv(const char *name, const char *value);

/* snprintf that always terminates; returns what snprintf returns. */
ICET_EXPORT IceTSizeType icetSnprintf(char *buffer,
                                      IceTSizeType size,
                                      const char *format,
                                      ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_PORTING_H */
