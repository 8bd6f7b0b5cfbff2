/* Phase-diagram sweeps, part 1 (sweep.h; paper Fig. 2I): the (tau, Bo)
 * case grid with sqrt(Bo eps) or eps fixed, the results table (CSV, sorted
 * by case id, rewritten crash-safely after every case), and the resume
 * logic that skips finished cases.  The table declares no sizes: the row
 * count the reader reports is the number of lines it parsed (so a count
 * query never exceeds what the file holds), and integer fields beyond
 * their type are refused. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "internal.h"

static wr_status check_list(const double *v, size_t n, const char *name)
{
    const char *fn = "wr_sweep_grid";
    if (n == 0)
        return wr_fail(WR_EINVAL, "%s: %s is empty", fn, name);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i]) || v[i] <= 0)
            return wr_fail(WR_EINVAL, "%s: %s[%zu] = %g must be finite and > 0",
                           fn, name, i, v[i]);
        for (size_t k = 0; k < i; k++)
            if (v[k] == v[i])
                return wr_fail(WR_EINVAL, "%s: %s[%zu] = %g repeats %s[%zu]", fn,
                               name, i, v[i], name, k);
    }
    return WR_OK;
}

wr_status wr_sweep_grid(const double *taus, size_t ntau, const double *bos,
                        size_t nbo, double sqrt_bo_eps, double eps,
                        wr_sweep_case *out)
{
    const char *fn = "wr_sweep_grid";
    WR_TRY(wr_check_ptr(taus, fn, "taus"));
    WR_TRY(wr_check_ptr(bos, fn, "bos"));
    WR_TRY(wr_check_ptr(out, fn, "out"));
    if (nbo > 0 && ntau > SIZE_MAX / sizeof *out / nbo)
        return wr_fail(WR_EINVAL, "%s: %zu x %zu cases is too large", fn, ntau,
                       nbo);
    WR_TRY(check_list(taus, ntau, "taus"));
    WR_TRY(check_list(bos, nbo, "bos"));
    WR_TRY(wr_check_finite(sqrt_bo_eps, fn, "sqrt_bo_eps"));
    WR_TRY(wr_check_finite(eps, fn, "eps"));
    if (sqrt_bo_eps < 0 || eps < 0 || (sqrt_bo_eps > 0) == (eps > 0))
        return wr_fail(WR_EINVAL, "%s: give exactly one of sqrt_bo_eps > 0 "
                       "(got %g) and eps > 0 (got %g)", fn, sqrt_bo_eps, eps);
    for (size_t i = 0; i < ntau; i++)
        for (size_t k = 0; k < nbo; k++) {
            wr_sweep_case *c = &out[i * nbo + k];
            c->id = i * nbo + k;
            c->tau = taus[i];
            c->bo = bos[k];
            c->eps = sqrt_bo_eps > 0 ? sqrt_bo_eps * sqrt_bo_eps / bos[k] : eps;
            if (!(isfinite(c->eps) && c->eps > 0))
                return wr_fail(WR_EINVAL, "%s: eps = sqrt_bo_eps^2 / bos[%zu] "
                               "= %g is not finite and > 0", fn, k, c->eps);
        }
    return WR_OK;
}

/* Pattern class names of names.c; "none" for WR_SWEEP_NONE. */
static const char *class_name(int pattern)
{
    return pattern == WR_SWEEP_NONE ? "none"
                                    : wr_pattern_class_name((wr_pattern_class)pattern);
}

/* Relax stop names of names.c; "none" for WR_SWEEP_NONE (NULL: neither). */
static const char *stop_name(int stop)
{
    return stop == WR_SWEEP_NONE ? "none"
                                 : wr_relax_stop_name((wr_relax_stop)stop);
}

wr_status wr_sweep_row_format(const wr_sweep_row *w, char *buf, size_t cap)
{
    const char *fn = "wr_sweep_row_format";
    WR_TRY(wr_check_ptr(w, fn, "row"));
    WR_TRY(wr_check_ptr(buf, fn, "buf"));
    if (w->status < 0 || w->status > WR_EINTERRUPT) /* not a wr_status */
        return wr_fail(WR_EINVAL, "%s: status %d is not a wr_status", fn,
                       w->status);
    if (!stop_name(w->stop))
        return wr_fail(WR_EINVAL, "%s: stop %d is not a wr_relax_stop or "
                       "WR_SWEEP_NONE", fn, w->stop);
    char proto[sizeof w->protocol];
    size_t np = strnlen(w->protocol, sizeof w->protocol);
    if (np == sizeof w->protocol)
        return wr_fail(WR_EINVAL, "%s: protocol is not terminated", fn);
    snprintf(proto, sizeof proto, "%s", np ? w->protocol : "seed");
    for (char *c = proto; *c; c++) /* one CSV field: ',' -> ';' */
        if (*c == ',')
            *c = ';';
        else if (*c == '\n' || *c == '\r')
            return wr_fail(WR_EINVAL, "%s: protocol has a line break", fn);
    int n = snprintf(buf, cap,
                     "%zu,%.17g,%.17g,%.17g,%s,%s,%" PRIu64 ",%s,%zu,%ld,%ld,"
                     "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%s",
                     w->id, w->tau, w->bo, w->eps,
                     wr_sweep_status_name(w->status),
                     w->status == WR_OK ? "yes" : "no", w->steps,
                     class_name(w->pattern), w->n_defects, w->net_charge,
                     w->dm, w->defects_per_wrinkle, w->m_inner, w->m_outer,
                     w->m_mean, w->L_measured, w->L_fit, w->energy,
                     w->force_inf, stop_name(w->stop), proto);
    if (n < 0 || (size_t)n >= cap)
        return wr_fail(WR_EINVAL, "%s: buffer of %zu bytes is too small", fn, cap);
    return WR_OK;
}

/* Strict field parsers: the whole field must be consumed. */
static int p_double(const char *s, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    return e != s && *e == '\0';
}

static int p_ull(const char *s, unsigned long long *v)
{
    char *e;
    if (*s < '0' || *s > '9')
        return 0;
    errno = 0;
    *v = strtoull(s, &e, 10);
    return *e == '\0' && errno == 0;
}

static int p_long(const char *s, long *v)
{
    char *e;
    errno = 0;
    *v = strtol(s, &e, 10);
    return e != s && *e == '\0' && errno == 0;
}

#define NFIELDS 21

/* A line of nfields (NFIELDS, or NFIELDS - 1 in a table of
 * WR_SWEEP_CSV_HEADER_V2, NFIELDS - 2 with WR_SWEEP_CSV_HEADER_V1). */
static wr_status parse_line(char *line, size_t lineno, const char *path,
                            size_t nfields, wr_sweep_row *w)
{
    char *f[NFIELDS];
    size_t k = 0;
    for (char *p = line;; p++) {
        if (k == nfields)
            return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: more "
                           "than %zu fields", path, lineno, nfields);
        f[k++] = p;
        p = strchr(p, ',');
        if (!p)
            break;
        *p = '\0';
    }
    if (k != nfields)
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: %zu "
                       "fields, expected %zu", path, lineno, k, nfields);
    w->stop = WR_SWEEP_NONE;
    memset(w->protocol, 0, sizeof w->protocol);
    snprintf(w->protocol, sizeof w->protocol, "seed");
    if (nfields == NFIELDS) {
        if (strlen(f[20]) >= sizeof w->protocol || !*f[20])
            return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: "
                           "protocol '%.40s' is empty or too long", path,
                           lineno, f[20]);
        snprintf(w->protocol, sizeof w->protocol, "%s", f[20]);
        for (char *c = w->protocol; *c; c++)
            if (*c == ';')
                *c = ',';
    }
    if (nfields >= NFIELDS - 1 && strcmp(f[19], "none")) {
        wr_relax_stop rs;
        if (wr_relax_stop_from_name(f[19], &rs) != WR_OK ||
            strcmp(f[19], wr_relax_stop_name(rs))) /* the exact spelling */
            return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: "
                           "stop '%s' is not a relax stop name or none", path,
                           lineno, f[19]);
        w->stop = (int)rs;
    }
    unsigned long long id, steps, nd;
    int ok = p_ull(f[0], &id) && p_double(f[1], &w->tau) &&
             p_double(f[2], &w->bo) && p_double(f[3], &w->eps) &&
             p_ull(f[6], &steps) &&
             p_ull(f[8], &nd) && p_long(f[9], &w->net_charge) &&
             p_long(f[10], &w->dm) &&
             p_double(f[11], &w->defects_per_wrinkle) &&
             p_double(f[12], &w->m_inner) && p_double(f[13], &w->m_outer) &&
             p_double(f[14], &w->m_mean) && p_double(f[15], &w->L_measured) &&
             p_double(f[16], &w->L_fit) &&
             p_double(f[17], &w->energy) && p_double(f[18], &w->force_inf);
    if (!ok)
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: a field "
                       "is not a valid number", path, lineno);
    if ((unsigned long long)(size_t)id != id ||
        (unsigned long long)(size_t)nd != nd) /* 32-bit size_t */
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: id %llu "
                       "or defect count %llu does not fit in size_t", path,
                       lineno, id, nd);
    wr_status st;
    if (wr_sweep_status_from_name(f[4], &st) != WR_OK ||
        strcmp(f[4], wr_sweep_status_name((int)st))) /* the exact spelling */
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: status "
                       "'%s' is not a status name", path, lineno, f[4]);
    int status = (int)st;
    if (strcmp(f[5], status == WR_OK ? "yes" : "no"))
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: "
                       "converged '%s' contradicts status '%s'", path, lineno,
                       f[5], f[4]);
    wr_pattern_class pc;
    if (wr_pattern_class_from_name(f[7], &pc) == WR_OK &&
        !strcmp(f[7], wr_pattern_class_name(pc))) /* the exact spelling */
        w->pattern = (int)pc;
    else if (!strcmp(f[7], "none"))
        w->pattern = WR_SWEEP_NONE;
    else
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: class "
                       "'%s' is not defect-free, defect-rich, flat or none", path,
                       lineno, f[7]);
    w->id = (size_t)id;
    w->status = status;
    w->steps = (uint64_t)steps;
    w->n_defects = (size_t)nd;
    return WR_OK;
}

static wr_status read_rows(FILE *fp, const char *path, wr_sweep_row *rows,
                           size_t cap, size_t *n)
{
    char line[1024];
    size_t lineno = 0, count = 0, last_id = 0, nfields = NFIELDS;
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n')
            return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu is "
                           "too long", path, lineno);
        if (len == 0 || line[len - 1] != '\n')
            return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu is "
                           "not terminated (truncated file)", path, lineno);
        line[len - 1] = '\0';
        if (lineno == 1) {
            if (!strcmp(line, WR_SWEEP_CSV_HEADER_V1))
                nfields = NFIELDS - 2;
            else if (!strcmp(line, WR_SWEEP_CSV_HEADER_V2))
                nfields = NFIELDS - 1;
            else if (strcmp(line, WR_SWEEP_CSV_HEADER))
                return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' has header "
                               "'%.60s', expected '" WR_SWEEP_CSV_HEADER "'",
                               path, line);
            continue;
        }
        wr_sweep_row w;
        WR_TRY(parse_line(line, lineno, path, nfields, &w));
        if (count > 0 && w.id <= last_id)
            return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' line %zu: id "
                           "%zu after %zu (ids must increase)", path, lineno,
                           w.id, last_id);
        last_id = w.id;
        if (count < cap)
            rows[count] = w;
        count++;
    }
    if (ferror(fp))
        return wr_fail(WR_EIO, "wr_sweep_table_read: read error on '%s'", path);
    if (lineno == 0)
        return wr_fail(WR_EFORMAT, "wr_sweep_table_read: '%s' is empty (no "
                       "header)", path);
    *n = count;
    return WR_OK;
}

wr_status wr_sweep_table_read(const char *path, wr_sweep_row *rows, size_t cap,
                              size_t *n)
{
    const char *fn = "wr_sweep_table_read";
    WR_TRY(wr_check_ptr(path, fn, "path"));
    WR_TRY(wr_check_ptr(n, fn, "n"));
    if (cap > 0)
        WR_TRY(wr_check_ptr(rows, fn, "rows"));
    *n = 0;
    FILE *fp = fopen(path, "r");
    if (!fp) {
        if (errno == ENOENT)
            return WR_OK;
        return wr_fail(WR_EIO, "%s: cannot open '%s': %s", fn, path,
                       strerror(errno));
    }
    wr_status s = read_rows(fp, path, rows, cap, n);
    fclose(fp);
    return s;
}

static wr_status write_rows(const char *path, const wr_sweep_row *rows,
                            size_t n)
{
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    char line[512];
    fputs(WR_SWEEP_CSV_HEADER "\n", af.fp);
    for (size_t i = 0; i < n; i++) {
        wr_status s = wr_sweep_row_format(&rows[i], line, sizeof line);
        if (s) {
            wr_atomic_abort(&af);
            return s;
        }
        fputs(line, af.fp);
        fputc('\n', af.fp);
    }
    return wr_atomic_commit(&af);
}

wr_status wr_sweep_table_add(const char *path, const wr_sweep_row *row)
{
    const char *fn = "wr_sweep_table_add";
    WR_TRY(wr_check_ptr(path, fn, "path"));
    WR_TRY(wr_check_ptr(row, fn, "row"));
    size_t n = 0;
    WR_TRY(wr_sweep_table_read(path, NULL, 0, &n));
    wr_sweep_row *rows = malloc((n + 1) * sizeof *rows);
    if (!rows)
        return wr_fail(WR_ENOMEM, "%s: out of memory for %zu rows", fn, n + 1);
    size_t got = 0;
    wr_status s = wr_sweep_table_read(path, rows, n, &got);
    if (s == WR_OK && got != n)
        s = wr_fail(WR_EIO, "%s: '%s' changed while it was read", fn, path);
    size_t at = 0;
    while (s == WR_OK && at < n && rows[at].id < row->id)
        at++;
    if (s == WR_OK && at < n && rows[at].id == row->id)
        s = wr_fail(WR_EINVAL, "%s: case %zu is already in '%s'", fn, row->id,
                    path);
    if (s == WR_OK) {
        memmove(rows + at + 1, rows + at, (n - at) * sizeof *rows);
        rows[at] = *row;
        s = write_rows(path, rows, n + 1);
    }
    free(rows);
    return s;
}

wr_status wr_sweep_pending(const wr_sweep_case *cases, size_t n,
                           const wr_sweep_row *done, size_t ndone,
                           size_t *pending, size_t *npending)
{
    const char *fn = "wr_sweep_pending";
    WR_TRY(wr_check_ptr(npending, fn, "npending"));
    if (n > 0) {
        WR_TRY(wr_check_ptr(cases, fn, "cases"));
        WR_TRY(wr_check_ptr(pending, fn, "pending"));
    }
    if (ndone > 0)
        WR_TRY(wr_check_ptr(done, fn, "done"));
    size_t np = 0;
    for (size_t i = 0; i < n; i++) {
        const wr_sweep_case *c = &cases[i];
        int found = 0;
        for (size_t k = 0; k < ndone && !found; k++) {
            const wr_sweep_row *w = &done[k];
            if (w->id != c->id)
                continue;
            if (w->tau != c->tau || w->bo != c->bo || w->eps != c->eps)
                return wr_fail(WR_EDOMAIN, "%s: case %zu is (tau %.17g, Bo %.17g, "
                               "eps %.17g) but the table has (%.17g, %.17g, %.17g):"
                               " the table belongs to another sweep", fn, c->id,
                               c->tau, c->bo, c->eps, w->tau, w->bo, w->eps);
            found = 1;
        }
        if (!found)
            pending[np++] = i;
    }
    *npending = np;
    return WR_OK;
}
