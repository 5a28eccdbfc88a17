/* conformance.h - checks shared by the conformance test's translation units.
 *
 * Deliberately includes no IceT header: every generated protos_<header>.c
 * includes just its own header after this one, which also proves that the
 * header compiles on its own.
 */

#ifndef ICET_CONFORMANCE_H
#define ICET_CONFORMANCE_H

#include <stddef.h>
#include <string.h>

typedef void (*conf_any_fn)(void);
typedef struct { const char *name; conf_any_fn fn; } conf_function;

/* Counts a header's functions (their prototypes are compile-time checks). */
int conf_note_functions(const conf_function *table, size_t count);
/* Each returns the number of failed checks (0 or 1) and prints a failure. */
int conf_check_uint(const char *what, unsigned long long actual,
                    unsigned long long expected);
int conf_check_int(const char *what, long long actual, long long expected);
/* Offsets are upstream's LP64 values; skipped on other data models. */
int conf_check_offset(const char *what, size_t actual, size_t expected);

/* A constant written as a cast to IceTEnum: its value, and that its type is
 * an unsigned 32-bit integer. */
#define CONF_ENUM(name, expected)                                            \
    do {                                                                     \
        failures += conf_check_uint(#name, (unsigned long long)(name),       \
                                    (expected));                             \
        failures += conf_check_uint("sizeof(" #name ")", sizeof(name), 4);   \
        failures += conf_check_uint(#name " is unsigned",                    \
            (unsigned long long)((name)*0 - 1) == 0xFFFFFFFFull, 1);         \
    } while (0)

#define CONF_INT(name, expected) \
    (failures += conf_check_int(#name, (long long)(name), (expected)))

/* A member of struct IceTCommunicatorStruct: its type (initialising a
 * conf_member_<m> from it fails to compile on a mismatch) and offset. */
#define CONF_MEMBER(m, offset)                                               \
    do {                                                                     \
        struct IceTCommunicatorStruct conf_c_;                               \
        conf_member_##m conf_v_;                                             \
        memset(&conf_c_, 0, sizeof(conf_c_));                                \
        conf_v_ = conf_c_.m;                                                 \
        (void)conf_v_;                                                       \
        failures += conf_check_offset("offsetof(IceTCommunicatorStruct, " #m ")", \
            offsetof(struct IceTCommunicatorStruct, m), (offset));           \
    } while (0)

#endif /* ICET_CONFORMANCE_H */
