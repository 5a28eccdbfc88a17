/* strategy_names.h - the command-line names of IceT's strategies and
 * single-image strategies, shared by the main job (apps/mainjob) and the
 * benchmark programs (tests/bench). */
#ifndef ICET_APPS_STRATEGY_NAMES_H
#define ICET_APPS_STRATEGY_NAMES_H

#include <IceT.h>

#include <string.h>

typedef struct named_enum { const char *name; IceTEnum value; } named_enum;

/* The tables end with a NULL name.  They are returned by functions so a
 * program that uses one of them does not hold an unused other. */
static inline const named_enum *icet_strategy_names(void)
{
    static const named_enum table[] = {
        { "sequential", ICET_STRATEGY_SEQUENTIAL },
        { "direct", ICET_STRATEGY_DIRECT },
        { "split", ICET_STRATEGY_SPLIT },
        { "reduce", ICET_STRATEGY_REDUCE },
        { "vtree", ICET_STRATEGY_VTREE },
        { NULL, 0 } };
    return table;
}

static inline const named_enum *icet_single_image_names(void)
{
    static const named_enum table[] = {
        { "automatic", ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC },
        { "bswap", ICET_SINGLE_IMAGE_STRATEGY_BSWAP },
        { "bswap-folding", ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING },
        { "tree", ICET_SINGLE_IMAGE_STRATEGY_TREE },
        { "radixk", ICET_SINGLE_IMAGE_STRATEGY_RADIXK },
        { "radixkr", ICET_SINGLE_IMAGE_STRATEGY_RADIXKR },
        { NULL, 0 } };
    return table;
}

/* 0, and the value in *value unless value is NULL, when table names name;
 * -1 otherwise. */
static inline int named_enum_lookup(const named_enum *table,
                                    const char *name, IceTEnum *value)
{
    for (; table->name != NULL; table++) {
        if (strcmp(table->name, name) == 0) {
            if (value != NULL) *value = table->value;
            return 0;
        }
    }
    return -1;
}

/* The name of value in table, or "?". */
static inline const char *named_enum_name(const named_enum *table,
                                          IceTEnum value)
{
    for (; table->name != NULL; table++) {
        if (table->value == value) return table->name;
    }
    return "?";
}

#endif /* ICET_APPS_STRATEGY_NAMES_H */
