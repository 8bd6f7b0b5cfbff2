/* The tables of the options structs (include/wrinkle/options.h): the
 * private layout of wr_option_table, the entry of one field, and the
 * table-driven defaults, validation and set/get by name that the structs'
 * own functions are made of.  Not installed. */
#ifndef WRINKLE_OPTION_TABLE_H
#define WRINKLE_OPTION_TABLE_H

#include <math.h>
#include <stddef.h>

#include "internal.h"
#include "wrinkle/options.h"

/* One field: its public description and, for a struct stored in a file
 * (the relaxer's checkpoint), the file format version that first stores it
 * (0: not in the file's options block) and the value it has in files of
 * older versions. */
typedef struct wr_opt_entry {
    wr_option_info info;
    unsigned since;
    double before;
} wr_opt_entry;

struct wr_option_table {
    const char *name; /* "wr_relax_options" */
    size_t size;      /* sizeof the struct  */
    size_t count;
    const wr_opt_entry *entry;
};

/* The common part of an entry's initializer: the field's name, type,
 * place and element count (designated initializers, so that the rest is
 * named where it is given). */
#define WR_OPT_FIELD(S, field, ty, n)                                        \
    .name = #field, .type = (ty), .offset = offsetof(S, field), .count = (n)

/* A table of the entries of struct S. */
#define WR_OPT_TABLE(S, entries)                                             \
    {#S, sizeof(S), sizeof(entries) / sizeof((entries)[0]), (entries)}

/* The functions of options struct S with table T (options.h; e.g.
 * wr_relax_options_table, _default and _set of wr_relax_options). */
#define WR_OPT_FUNCTIONS(S, T)                                               \
    const wr_option_table *S##_table(void) { return &(T); }                 \
    wr_status S##_default(S *o)                                              \
    {                                                                        \
        return wr_opt_defaults(&(T), o, #S "_default");                      \
    }                                                                        \
    wr_status S##_set(S *o, const char *name, const char *value)             \
    {                                                                        \
        return wr_opt_set(&(T), o, name, value, #S "_set");                  \
    }

/* What the public functions of options.h do, with func naming the caller
 * in messages. */
wr_status wr_opt_defaults(const wr_option_table *t, void *opts,
                          const char *func);
wr_status wr_opt_check(const wr_option_table *t, const void *opts,
                       const char *func);
wr_status wr_opt_set(const wr_option_table *t, void *opts, const char *name,
                     const char *value, const char *func);
wr_status wr_opt_get(const wr_option_table *t, const void *opts,
                     const char *name, char *buf, size_t size,
                     const char *func);

#endif
