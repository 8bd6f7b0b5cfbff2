/* Options described once (include/wrinkle/options.h): the table-driven
 * defaults, bounds checks and set/get by name of the options structs, and
 * the name distance of the "did you mean" suggestions.  A field's value is
 * carried as a double or as a signed magnitude (integers, exact over the
 * whole range of uint64_t); bounds are compared in double, which is exact
 * for the tables' bounds. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "option_table.h"

/* ---- values ------------------------------------------------------------ */

typedef struct num {
    int is_int, neg;        /* an integer (sign and magnitude), else d */
    unsigned long long mag;
    double d;
} num;

static int is_integer_type(wr_option_type ty)
{
    return ty != WR_OPTION_DOUBLE;
}

static num from_signed(long long s)
{
    num v = {1, s < 0, 0, 0.0};
    v.mag = s < 0 ? 0ull - (unsigned long long)s : (unsigned long long)s;
    return v;
}

static num from_unsigned(unsigned long long u)
{
    num v = {1, 0, u, 0.0};
    return v;
}

static double as_double(num v)
{
    if (!v.is_int)
        return v.d;
    return v.neg ? -(double)v.mag : (double)v.mag;
}

/* The magnitudes of the most negative and the largest value of a type. */
static void type_range(wr_option_type ty, unsigned long long *negmax,
                       unsigned long long *posmax)
{
    switch (ty) {
    case WR_OPTION_LONG:
        *negmax = (unsigned long long)LONG_MAX + 1u;
        *posmax = LONG_MAX;
        return;
    case WR_OPTION_ULONG:
        *negmax = 0;
        *posmax = ULONG_MAX;
        return;
    case WR_OPTION_SIZE:
        *negmax = 0;
        *posmax = SIZE_MAX;
        return;
    case WR_OPTION_UINT64:
        *negmax = 0;
        *posmax = UINT64_MAX;
        return;
    default: /* int and int-sized enums */
        *negmax = (unsigned long long)INT_MAX + 1u;
        *posmax = INT_MAX;
    }
}

static int in_type(wr_option_type ty, num v)
{
    unsigned long long negmax, posmax;
    if (!is_integer_type(ty))
        return 1;
    type_range(ty, &negmax, &posmax);
    return v.neg ? v.mag <= negmax : v.mag <= posmax;
}

static num load(const wr_option_info *e, const void *opts, size_t k)
{
    const char *p = (const char *)opts + e->offset;
    num v = {0, 0, 0, 0.0};
    switch (e->type) {
    case WR_OPTION_DOUBLE:
        v.d = ((const double *)p)[k];
        return v;
    case WR_OPTION_LONG:
        return from_signed(((const long *)p)[k]);
    case WR_OPTION_ULONG:
        return from_unsigned(((const unsigned long *)p)[k]);
    case WR_OPTION_SIZE:
        return from_unsigned(((const size_t *)p)[k]);
    case WR_OPTION_UINT64:
        return from_unsigned(((const uint64_t *)p)[k]);
    default: /* int, enum */
        return from_signed(((const int *)p)[k]);
    }
}

/* v must be within the field's type (in_type). */
static void store(const wr_option_info *e, void *opts, size_t k, num v)
{
    char *p = (char *)opts + e->offset;
    long long s = v.neg ? -(long long)(v.mag - 1u) - 1 : (long long)v.mag;
    switch (e->type) {
    case WR_OPTION_DOUBLE:
        ((double *)p)[k] = v.d;
        return;
    case WR_OPTION_LONG:
        ((long *)p)[k] = (long)s;
        return;
    case WR_OPTION_ULONG:
        ((unsigned long *)p)[k] = (unsigned long)v.mag;
        return;
    case WR_OPTION_SIZE:
        ((size_t *)p)[k] = (size_t)v.mag;
        return;
    case WR_OPTION_UINT64:
        ((uint64_t *)p)[k] = (uint64_t)v.mag;
        return;
    default:
        ((int *)p)[k] = (int)s;
    }
}

/* ---- bounds ------------------------------------------------------------- */

static int in_bounds(const wr_option_info *e, num v)
{
    double x = as_double(v);
    if (!in_type(e->type, v) || (!v.is_int && !isfinite(x)))
        return 0;
    if (e->type == WR_OPTION_ENUM)
        return e->value_name && e->value_name((int)as_double(v)) != NULL;
    if ((e->flags & WR_OPTION_ZERO) && x == 0)
        return 1;
    if (e->min > -HUGE_VAL &&
        ((e->flags & WR_OPTION_MIN_OPEN) ? !(x > e->min) : !(x >= e->min)))
        return 0;
    if (e->max < HUGE_VAL &&
        ((e->flags & WR_OPTION_MAX_OPEN) ? !(x < e->max) : !(x <= e->max)))
        return 0;
    return 1;
}

/* Append to buf (of size n, used u). */
static void add(char *buf, size_t n, size_t *u, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void add(char *buf, size_t n, size_t *u, const char *fmt, ...)
{
    va_list ap;
    if (*u >= n)
        return;
    va_start(ap, fmt);
    int w = vsnprintf(buf + *u, n - *u, fmt, ap);
    va_end(ap);
    *u += w > 0 ? (size_t)w : 0;
}

static void enum_names(const wr_option_info *e, const char *sep, char *buf,
                       size_t n, size_t *u)
{
    for (int k = 0; e->value_name && e->value_name(k); k++)
        add(buf, n, u, "%s%s", k ? sep : "", e->value_name(k));
}

/* "finite and >= 0", "in [8, 1000000]", "0 or finite and > 1", "one of
 * none, linear". */
static void bounds_text(const wr_option_info *e, char *buf, size_t n)
{
    size_t u = 0;
    int lo = e->min > -HUGE_VAL, hi = e->max < HUGE_VAL;
    buf[0] = '\0';
    if (e->type == WR_OPTION_ENUM) {
        add(buf, n, &u, "one of ");
        enum_names(e, ", ", buf, n, &u);
        return;
    }
    if (e->flags & WR_OPTION_ZERO)
        add(buf, n, &u, "0 or ");
    if (e->type == WR_OPTION_DOUBLE)
        add(buf, n, &u, lo || hi ? "finite and " : "finite");
    if (lo && hi)
        add(buf, n, &u, "in %c%.15g, %.15g%c",
            (e->flags & WR_OPTION_MIN_OPEN) ? '(' : '[', e->min, e->max,
            (e->flags & WR_OPTION_MAX_OPEN) ? ')' : ']');
    else if (lo)
        add(buf, n, &u, "%s %.15g", (e->flags & WR_OPTION_MIN_OPEN) ? ">" : ">=",
            e->min);
    else if (hi)
        add(buf, n, &u, "%s %.15g", (e->flags & WR_OPTION_MAX_OPEN) ? "<" : "<=",
            e->max);
    else if (e->type != WR_OPTION_DOUBLE) {
        unsigned long long negmax, posmax;
        type_range(e->type, &negmax, &posmax);
        add(buf, n, &u, "an integer in [%s%llu, %llu]", negmax ? "-" : "",
            negmax, posmax);
    }
}

static void value_text(const wr_option_info *e, num v, int exact, char *buf,
                       size_t n)
{
    size_t u = 0;
    buf[0] = '\0';
    if (!v.is_int)
        add(buf, n, &u, exact ? "%.17g" : "%g", v.d);
    else if (e->type == WR_OPTION_ENUM && in_bounds(e, v))
        add(buf, n, &u, "%s", e->value_name((int)as_double(v)));
    else
        add(buf, n, &u, "%s%llu", v.neg && v.mag ? "-" : "", v.mag);
}

/* "func: name = value must be <bounds>" (label: "name" or "name[k]"). */
static wr_status out_of_bounds(const char *func, const char *label,
                               const wr_option_info *e, num v)
{
    char b[256], val[64];
    bounds_text(e, b, sizeof b);
    value_text(e, v, 0, val, sizeof val);
    return wr_fail(WR_EINVAL, "%s: %s = %s must be %s", func, label, val, b);
}

static void label_of(const wr_option_info *e, size_t k, char *buf, size_t n)
{
    if (e->count > 1)
        snprintf(buf, n, "%s[%zu]", e->name, k);
    else
        snprintf(buf, n, "%s", e->name);
}

/* ---- look-up ------------------------------------------------------------ */

size_t wr_name_distance(const char *a, const char *b)
{
    if (!a || !b)
        return 99;
    size_t la = strlen(a), lb = strlen(b);
    if (la > 64 || lb > 64)
        return 99;
    size_t d[65][65];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            size_t x = d[i - 1][j] + 1, y = d[i][j - 1] + 1,
                   z = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            x = x < y ? x : y;
            x = x < z ? x : z;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < x)
                x = d[i - 2][j - 2] + 1;
            d[i][j] = x;
        }
    return d[la][lb];
}

/* "; did you mean a or b?": the names within 1 + len/4 edits of name. */
static void suggest(const wr_option_table *t, const char *name, char *buf,
                    size_t n)
{
    size_t best = 1 + strlen(name) / 4, u = 0;
    buf[0] = '\0';
    for (int pass = 0; pass < 2; pass++)
        for (size_t k = 0; k < 2 * t->count; k++) {
            const wr_option_info *e = &t->entry[k / 2].info;
            const char *c = k % 2 ? e->alias : e->name;
            size_t d = c ? wr_name_distance(name, c) : 99;
            if (pass == 0 && d < best)
                best = d;
            else if (pass == 1 && d == best)
                add(buf, n, &u, "%s%s", u ? " or " : "; did you mean ", c);
        }
    if (u)
        add(buf, n, &u, "?");
}

/* The entry of name, "name[i]" (*index = i) or the whole field (*index =
 * SIZE_MAX). */
static wr_status find(const wr_option_table *t, const char *name,
                      const wr_opt_entry **out, size_t *index,
                      const char *func)
{
    char base[64];
    size_t len = strcspn(name, "[");
    *index = SIZE_MAX;
    if (len >= sizeof base)
        len = sizeof base - 1;
    memcpy(base, name, len);
    base[len] = '\0';
    for (size_t k = 0; k < t->count; k++) {
        const wr_option_info *e = &t->entry[k].info;
        if (strcmp(base, e->name) != 0 && !(e->alias && !strcmp(base, e->alias)))
            continue;
        if (name[len] == '[') {
            char *end;
            const char *p = name + len + 1;
            unsigned long long i = ULLONG_MAX;
            end = (char *)p;
            if (isdigit((unsigned char)*p))
                i = strtoull(p, &end, 10);
            if (e->count == 1)
                return wr_fail(WR_EINVAL, "%s: '%s': %s is not an array",
                               func, name, e->name);
            if (i >= e->count || strcmp(end, "]") != 0)
                return wr_fail(WR_EINVAL, "%s: '%s': the elements of %s are "
                               "%s[0] .. %s[%zu]", func, name, e->name,
                               e->name, e->name, e->count - 1);
            *index = (size_t)i;
        }
        *out = &t->entry[k];
        return WR_OK;
    }
    char hint[256];
    suggest(t, base, hint, sizeof hint);
    return wr_fail(WR_EINVAL, "%s: unknown option '%s' of %s%s", func, name,
                   t->name, hint);
}

/* t, opts and name given, and the entry of name (find). */
static wr_status lookup(const wr_option_table *t, const void *opts,
                        const char *name, const wr_opt_entry **en,
                        size_t *index, const char *func)
{
    WR_TRY(wr_check_ptr(t, func, "t"));
    WR_TRY(wr_check_ptr(opts, func, "o"));
    WR_TRY(wr_check_ptr(name, func, "name"));
    return find(t, name, en, index, func);
}

/* ---- parsing text ------------------------------------------------------- */

static wr_status parse_int(const wr_option_info *e, const char *s, num *v,
                           const char *func)
{
    const char *p = s + (*s == '-' || *s == '+');
    char *end;
    if (!isdigit((unsigned char)*p))
        return wr_fail(WR_EINVAL, "%s: %s: '%s' is not an integer", func,
                       e->name, s);
    errno = 0;
    unsigned long long m = strtoull(p, &end, 10);
    if (*end != '\0')
        return wr_fail(WR_EINVAL, "%s: %s: '%s' is not an integer", func,
                       e->name, s);
    *v = from_unsigned(m);
    v->neg = *s == '-' && m != 0;
    if (errno == ERANGE || !in_type(e->type, *v)) {
        wr_option_info bare = *e;
        bare.min = -HUGE_VAL;
        bare.max = HUGE_VAL;
        bare.flags = 0;
        char b[128];
        bounds_text(&bare, b, sizeof b);
        return wr_fail(WR_EINVAL, "%s: %s = %s must be %s", func, e->name, s,
                       b);
    }
    return WR_OK;
}

static wr_status parse_enum(const wr_option_info *e, const char *s, num *v,
                            const char *func)
{
    for (int k = 0; e->value_name && e->value_name(k); k++)
        if (!strcasecmp(s, e->value_name(k))) {
            *v = from_signed(k);
            return WR_OK;
        }
    if (isdigit((unsigned char)s[0]) && parse_int(e, s, v, func) == WR_OK)
        return WR_OK;
    char list[256];
    size_t u = 0;
    list[0] = '\0';
    enum_names(e, ", ", list, sizeof list, &u);
    return wr_fail(WR_EINVAL, "%s: %s must be one of %s, not '%s'", func,
                   e->name, list, s);
}

static wr_status parse_double(const wr_option_info *e, const char *s, num *v,
                              const char *func)
{
    char *end;
    errno = 0;
    double x = isspace((unsigned char)*s) ? 0.0 : strtod(s, &end);
    if (!*s || isspace((unsigned char)*s) || *end != '\0')
        return wr_fail(WR_EINVAL, "%s: %s: '%s' is not a number", func,
                       e->name, s);
    if (errno == ERANGE && x != 0 && isfinite(x))
        return wr_fail(WR_EINVAL, "%s: %s: '%s' is out of range", func,
                       e->name, s);
    v->is_int = 0;
    v->d = x;
    return WR_OK;
}

static wr_status parse_value(const wr_option_info *e, const char *s, num *v,
                             const char *func)
{
    if (e->type == WR_OPTION_DOUBLE)
        return parse_double(e, s, v, func);
    if (e->type == WR_OPTION_ENUM)
        return parse_enum(e, s, v, func);
    return parse_int(e, s, v, func);
}

/* A double as the value of an integer field: integral and within the type. */
static wr_status integral(const wr_option_info *e, double x, num *v,
                          const char *func)
{
    if (!(isfinite(x) && x == floor(x) && fabs(x) < 18446744073709551616.0))
        return wr_fail(WR_EINVAL, "%s: %s = %g is not an integer of its "
                       "type", func, e->name, x);
    *v = from_unsigned((unsigned long long)fabs(x));
    v->neg = x < 0;
    if (!in_type(e->type, *v))
        return wr_fail(WR_EINVAL, "%s: %s = %g is outside its type", func,
                       e->name, x);
    return WR_OK;
}

/* ---- the table's functions ---------------------------------------------- */

wr_status wr_opt_defaults(const wr_option_table *t, void *opts,
                          const char *func)
{
    WR_TRY(wr_check_ptr(opts, func, "o"));
    memset(opts, 0, t->size);
    for (size_t k = 0; k < t->count; k++) {
        const wr_option_info *e = &t->entry[k].info;
        num v = {0, 0, 0, e->def};
        if (is_integer_type(e->type))
            integral(e, e->def, &v, func);
        for (size_t j = 0; j < e->count; j++)
            store(e, opts, j, v);
    }
    return WR_OK;
}

wr_status wr_opt_check(const wr_option_table *t, const void *opts,
                       const char *func)
{
    WR_TRY(wr_check_ptr(opts, func, "options"));
    for (size_t k = 0; k < t->count; k++) {
        const wr_option_info *e = &t->entry[k].info;
        for (size_t j = 0; j < e->count; j++) {
            num v = load(e, opts, j);
            if (!in_bounds(e, v)) {
                char label[80];
                label_of(e, j, label, sizeof label);
                return out_of_bounds(func, label, e, v);
            }
        }
    }
    return WR_OK;
}

/* The values of e in s: one, or e->count separated by commas. */
static wr_status parse_list(const wr_option_info *e, const char *s,
                            size_t want, num *v, const char *func)
{
    size_t n = 0;
    const char *p = s;
    for (;;) {
        char one[96];
        size_t len = strcspn(p, ",");
        if (n == want || len >= sizeof one)
            return wr_fail(WR_EINVAL, "%s: %s: '%s' is not %s", func, e->name,
                           s, want > 1 ? "a list of values" : "one value");
        memcpy(one, p, len);
        one[len] = '\0';
        WR_TRY(parse_value(e, one, &v[n++], func));
        if (p[len] == '\0')
            break;
        p += len + 1;
    }
    if (n != 1 && n != want)
        return wr_fail(WR_EINVAL, "%s: %s takes %zu values (or one for all), "
                       "not %zu", func, e->name, want, n);
    for (size_t j = n; j < want; j++)
        v[j] = v[0];
    return WR_OK;
}

/* The elements index names (all: SIZE_MAX): first and how many, at most
 * WR_OPT_MAX_COUNT. */
#define WR_OPT_MAX_COUNT 16
static wr_status elements(const wr_option_info *e, size_t index,
                          size_t *first, size_t *n, const char *func)
{
    *first = index == SIZE_MAX ? 0 : index;
    *n = index == SIZE_MAX ? e->count : 1;
    if (*n > WR_OPT_MAX_COUNT)
        return wr_fail(WR_EINVAL, "%s: %s has too many elements", func,
                       e->name);
    return WR_OK;
}

/* Check v[0 .. n) against e's bounds and store them from element first. */
static wr_status put_values(const wr_option_info *e, void *opts, size_t first,
                            const num *v, size_t n, const char *func)
{
    for (size_t j = 0; j < n; j++)
        if (!in_bounds(e, v[j])) {
            char label[80];
            label_of(e, first + j, label, sizeof label);
            return out_of_bounds(func, label, e, v[j]);
        }
    for (size_t j = 0; j < n; j++)
        store(e, opts, first + j, v[j]);
    return WR_OK;
}

wr_status wr_opt_set(const wr_option_table *t, void *opts, const char *name,
                     const char *value, const char *func)
{
    const wr_opt_entry *en = NULL;
    size_t idx, first, n;
    num v[WR_OPT_MAX_COUNT];
    WR_TRY(lookup(t, opts, name, &en, &idx, func));
    WR_TRY(wr_check_ptr(value, func, "value"));
    WR_TRY(elements(&en->info, idx, &first, &n, func));
    WR_TRY(parse_list(&en->info, value, n, v, func));
    return put_values(&en->info, opts, first, v, n, func);
}

wr_status wr_opt_get(const wr_option_table *t, const void *opts,
                     const char *name, char *buf, size_t size,
                     const char *func)
{
    const wr_opt_entry *en = NULL;
    size_t idx, first, n, u = 0;
    char one[64];
    WR_TRY(lookup(t, opts, name, &en, &idx, func));
    WR_TRY(wr_check_ptr(buf, func, "buf"));
    WR_TRY(elements(&en->info, idx, &first, &n, func));
    if (size == 0)
        return wr_fail(WR_EINVAL, "%s: buffer of 0 bytes", func);
    buf[0] = '\0';
    for (size_t j = first; j < first + n; j++) {
        value_text(&en->info, load(&en->info, opts, j), 1, one, sizeof one);
        add(buf, size, &u, "%s%s", u ? "," : "", one);
    }
    if (u >= size) {
        buf[0] = '\0';
        return wr_fail(WR_EINVAL, "%s: %s needs a buffer of %zu bytes, not "
                       "%zu", func, name, u + 1, size);
    }
    return WR_OK;
}

/* ---- public ------------------------------------------------------------- */

static wr_status check_table(const wr_option_table *t, const char *func)
{
    return wr_check_ptr(t, func, "t");
}

const char *wr_option_table_name(const wr_option_table *t)
{
    return t ? t->name : NULL;
}

size_t wr_option_table_size(const wr_option_table *t)
{
    return t ? t->size : 0;
}

size_t wr_option_count(const wr_option_table *t)
{
    return t ? t->count : 0;
}

const wr_option_info *wr_option_at(const wr_option_table *t, size_t k)
{
    return t && k < t->count ? &t->entry[k].info : NULL;
}

wr_status wr_option_find(const wr_option_table *t, const char *name,
                         const wr_option_info **out)
{
    static const char *f = "wr_option_find";
    const wr_opt_entry *en = NULL;
    size_t idx;
    WR_TRY(check_table(t, f));
    WR_TRY(wr_check_ptr(name, f, "name"));
    WR_TRY(wr_check_ptr(out, f, "out"));
    WR_TRY(find(t, name, &en, &idx, f));
    *out = &en->info;
    return WR_OK;
}

wr_status wr_option_defaults(const wr_option_table *t, void *opts)
{
    WR_TRY(check_table(t, "wr_option_defaults"));
    return wr_opt_defaults(t, opts, "wr_option_defaults");
}

wr_status wr_option_check(const wr_option_table *t, const void *opts)
{
    WR_TRY(check_table(t, "wr_option_check"));
    return wr_opt_check(t, opts, "wr_option_check");
}

wr_status wr_option_set(const wr_option_table *t, void *opts, const char *name,
                        const char *value)
{
    return wr_opt_set(t, opts, name, value, "wr_option_set");
}

wr_status wr_option_set_number(const wr_option_table *t, void *opts,
                               const char *name, double value)
{
    static const char *f = "wr_option_set_number";
    const wr_opt_entry *en = NULL;
    size_t idx, first, n;
    num v = {0, 0, 0, value}, all[WR_OPT_MAX_COUNT];
    WR_TRY(lookup(t, opts, name, &en, &idx, f));
    WR_TRY(elements(&en->info, idx, &first, &n, f));
    if (is_integer_type(en->info.type))
        WR_TRY(integral(&en->info, value, &v, f));
    for (size_t j = 0; j < n; j++)
        all[j] = v;
    return put_values(&en->info, opts, first, all, n, f);
}

wr_status wr_option_get(const wr_option_table *t, const void *opts,
                        const char *name, char *buf, size_t size)
{
    return wr_opt_get(t, opts, name, buf, size, "wr_option_get");
}

wr_status wr_option_get_number(const wr_option_table *t,
                               const void *opts, const char *name,
                               double *value)
{
    static const char *f = "wr_option_get_number";
    const wr_opt_entry *en = NULL;
    size_t idx;
    WR_TRY(lookup(t, opts, name, &en, &idx, f));
    WR_TRY(wr_check_ptr(value, f, "value"));
    if (idx == SIZE_MAX && en->info.count > 1)
        return wr_fail(WR_EINVAL, "%s: %s has %zu elements: give %s[i]", f,
                       name, en->info.count, en->info.name);
    *value = as_double(load(&en->info, opts, idx == SIZE_MAX ? 0 : idx));
    return WR_OK;
}
