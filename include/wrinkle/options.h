/* Options described once.  Each public options struct of libwrinkle
 * (wr_gl_min_options, gl.h; wr_relax_options, relax.h) has a table of its
 * fields: name, type, place in the struct, default, bounds and a one-line
 * doc.  The struct's _default() and its validation are that table; the
 * command-line tool builds its option parsing, --help lines and JSON keys
 * from it, the relaxer's checkpoint its options block, and the Python
 * binding sets and reads options by name through it (in an opaque buffer of
 * wr_option_table_size() bytes) instead of mirroring the struct, in the
 * manner of zstd's ZSTD_CCtx_setParameter and ZSTD_cParam_getBounds.
 *
 *   wr_relax_options o;
 *   wr_relax_options_default(&o);
 *   wr_relax_options_set(&o, "damping", "0.5");
 *   wr_relax_options_set(&o, "integrator", "fire");
 *
 * Names: the field's name, or its alias (another spelling, the one of the
 * command line: alias "max_evals" is `--max-evals`); one element of an
 * array field is "name[i]" (mass_scale[2]).  A value is within bounds when
 * min <= v <= max (strict where the flags say so), or v == 0 with
 * WR_OPTION_ZERO; doubles must be finite, integers within their type.
 * Unknown names are refused (WR_EINVAL) with the nearest names as a
 * suggestion; out-of-range values with a message naming the option and
 * its bounds.  The tables are constant: every function here is
 * thread-safe on distinct structs. */
#ifndef WRINKLE_OPTIONS_H
#define WRINKLE_OPTIONS_H

#include <stddef.h>

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* C type of a field. */
typedef enum wr_option_type {
    WR_OPTION_DOUBLE = 0, /* double (finite)                              */
    WR_OPTION_INT = 1,    /* int                                          */
    WR_OPTION_LONG = 2,   /* long                                         */
    WR_OPTION_ULONG = 3,  /* unsigned long                                */
    WR_OPTION_SIZE = 4,   /* size_t                                       */
    WR_OPTION_UINT64 = 5, /* uint64_t                                     */
    WR_OPTION_ENUM = 6    /* an int-sized enum whose values are named by a
                             names.h table (value_name); set by name (any
                             case) or by value                            */
} wr_option_type;

/* wr_option_info.flags */
#define WR_OPTION_MIN_OPEN 1u /* v > min (else v >= min)                  */
#define WR_OPTION_MAX_OPEN 2u /* v < max (else v <= max)                  */
#define WR_OPTION_ZERO 4u     /* 0 is accepted too (automatic, or none)   */
#define WR_OPTION_REPORT 8u   /* reported with a run's results (the keys of
                                 the tool's JSON)                         */

/* One field of an options struct. */
typedef struct wr_option_info {
    const char *name;   /* the field's name, e.g. "fine_fraction"          */
    const char *alias;  /* another accepted name, the command line's
                           spelling, or NULL                               */
    const char *symbol; /* the value's symbol in doc and --help ("K");
                           NULL for an enum (value_name names its values) */
    const char *doc;    /* one line, in terms of symbol                    */
    wr_option_type type;
    size_t offset;      /* offsetof(struct, field)                         */
    size_t count;       /* elements: 1, or an array field's length         */
    double def;         /* the default (each element; an enum's value)     */
    double min, max;    /* bounds; -HUGE_VAL / HUGE_VAL: the type's own    */
    unsigned flags;     /* WR_OPTION_*                                     */
    const char *(*value_name)(int v); /* ENUM: the name of v, NULL for a
                                         value outside the enum; else NULL */
} wr_option_info;

/* The table of one options struct (opaque, static, never freed). */
typedef struct wr_option_table wr_option_table;

/* The struct's C name ("wr_relax_options"), sizeof, number of fields and
 * the k-th field (NULL if k >= count).  NULL t gives NULL / 0. */
WR_API const char *wr_option_table_name(const wr_option_table *t);
WR_API size_t wr_option_table_size(const wr_option_table *t);
WR_API size_t wr_option_count(const wr_option_table *t);
WR_API const wr_option_info *wr_option_at(const wr_option_table *t, size_t k);

/* The field named name (or alias, or "name[i]") in *out; WR_EINVAL,
 * message "unknown option 'x' of <struct>; did you mean y?", if none. */
WR_API wr_status wr_option_find(const wr_option_table *t, const char *name,
                                const wr_option_info **out);

/* opts (a struct of t's type): zeroed, then every field at its default. */
WR_API wr_status wr_option_defaults(const wr_option_table *t, void *opts);
/* Every field of opts within its bounds (the struct's own validation may
 * check more: fields against each other or against the parameters). */
WR_API wr_status wr_option_check(const wr_option_table *t, const void *opts);

/* Set one field from text: a number for numeric fields (integers in
 * decimal), a name or value for an enum, for an array count numbers
 * separated by commas or one for every element.  Nothing is changed on
 * failure. */
WR_API wr_status wr_option_set(const wr_option_table *t, void *opts,
                               const char *name, const char *value);
/* ... or from a number (an integer field takes integral values only; an
 * array field sets every element). */
WR_API wr_status wr_option_set_number(const wr_option_table *t, void *opts,
                                      const char *name, double value);
/* One field as text (doubles "%.17g", round-trip exact; enums their name;
 * arrays comma-separated) in buf of size bytes (WR_EINVAL if too small). */
WR_API wr_status wr_option_get(const wr_option_table *t, const void *opts,
                               const char *name, char *buf, size_t size);
/* ... or as a number (an array field: its "name[i]" elements only). */
WR_API wr_status wr_option_get_number(const wr_option_table *t,
                                      const void *opts, const char *name,
                                      double *value);

/* sizeof the public struct named name ("wr_params", "wr_relax_options",
 * ...; every struct of the public headers), 0 if there is none: bindings
 * check their mirrors of the structs against it. */
WR_API size_t wr_struct_size(const char *name);

/* Optimal string alignment distance of a and b (insertions, deletions,
 * substitutions, swaps of neighbours; 99 for strings over 64 bytes): the
 * measure of the library's and the tool's "did you mean" suggestions. */
WR_API size_t wr_name_distance(const char *a, const char *b);

#ifdef __cplusplus
}
#endif

#endif
