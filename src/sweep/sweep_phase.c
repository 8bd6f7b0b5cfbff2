/* Phase-diagram sweeps, part 2 (sweep.h; paper Eq. 3 and Fig. 2I;
 * docs/theory.md Sec. 3 "Phase boundary"): Bo_c(tau) from the bracketing
 * defect-free / defect-rich cases (geometric mean; converged cases only
 * unless asked), the least-squares fit
 * log Bo_c = log A + b log(tau - 2) (GSL), the adaptive refinement of a
 * sweep (bisection of each bracket in log Bo), and phase.json. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>

#include "fileio.h"
#include "internal.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct bo_class {
    double bo;
    int rich;
} bo_class;

static int cmp_bo(const void *a, const void *b)
{
    const bo_class *x = a, *y = b;
    return (x->bo > y->bo) - (x->bo < y->bo);
}

/* The boundary at one tau from its classified cases c[m] (sorted by Bo). */
static wr_phase_point boundary_at(double tau, const bo_class *c, size_t m)
{
    wr_phase_point p = {tau, NAN, NAN, NAN, m, 0, 0, 0};
    size_t nrich = 0;
    for (size_t i = 0; i < m; i++)
        nrich += (size_t)c[i].rich;
    if (nrich == 0) { /* all defect-free: Bo_c above the largest Bo */
        p.bo_lo = m ? c[m - 1].bo : NAN;
        return p;
    }
    if (nrich == m) { /* all defect-rich: Bo_c below the smallest Bo */
        p.bo_hi = c[0].bo;
        return p;
    }
    size_t best = 1, best_mis = (size_t)-1;
    for (size_t s = 1; s < m; s++) {
        size_t mis = 0;
        for (size_t i = 0; i < m; i++)
            mis += (size_t)(i < s ? c[i].rich : !c[i].rich);
        if (mis < best_mis) {
            best_mis = mis;
            best = s;
        }
    }
    p.bracketed = 1;
    p.n_misclassified = best_mis;
    p.bo_lo = c[best - 1].bo;
    p.bo_hi = c[best].bo;
    p.bo_c = sqrt(p.bo_lo * p.bo_hi);
    return p;
}

/* A row takes part in the boundary: classified, and converged unless
 * unconverged rows are asked for. */
static int classified(const wr_sweep_row *w)
{
    return w->pattern == WR_PATTERN_DEFECT_FREE ||
           w->pattern == WR_PATTERN_DEFECT_RICH;
}

wr_status wr_phase_boundary(const wr_sweep_row *rows, size_t n, unsigned flags,
                            wr_phase_point *out, size_t cap, size_t *npts)
{
    const char *fn = "wr_phase_boundary";
    if (flags & ~WR_PHASE_INCLUDE_UNCONVERGED)
        return wr_fail(WR_EINVAL, "%s: unknown flags 0x%x", fn, flags);
    const int all = (flags & WR_PHASE_INCLUDE_UNCONVERGED) != 0;
    WR_TRY(wr_check_ptr(npts, fn, "npts"));
    if (n > 0)
        WR_TRY(wr_check_ptr(rows, fn, "rows"));
    if (cap > 0)
        WR_TRY(wr_check_ptr(out, fn, "out"));
    *npts = 0;
    for (size_t i = 0; i < n; i++)
        if (!(isfinite(rows[i].tau) && isfinite(rows[i].bo) && rows[i].bo > 0))
            return wr_fail(WR_EINVAL, "%s: row %zu has tau = %g, Bo = %g (need "
                           "finite values, Bo > 0)", fn, i, rows[i].tau, rows[i].bo);
    double *taus = malloc((n ? n : 1) * sizeof *taus);
    bo_class *c = malloc((n ? n : 1) * sizeof *c);
    if (!taus || !c) {
        free(taus);
        free(c);
        return wr_fail(WR_ENOMEM, "%s: out of memory for %zu rows", fn, n);
    }
    size_t nt = 0;
    for (size_t i = 0; i < n; i++)
        if (classified(&rows[i]))
            taus[nt++] = rows[i].tau;
    qsort(taus, nt, sizeof *taus, cmp_double);
    size_t np = 0;
    for (size_t i = 0; i < nt; i++) {
        if (i > 0 && taus[i] == taus[i - 1])
            continue;
        size_t m = 0, nun = 0;
        for (size_t k = 0; k < n; k++) {
            if (!classified(&rows[k]) || rows[k].tau != taus[i])
                continue;
            if (!all && rows[k].status != WR_OK) {
                nun++;
                continue;
            }
            c[m].bo = rows[k].bo;
            c[m].rich = rows[k].pattern == WR_PATTERN_DEFECT_RICH;
            m++;
        }
        qsort(c, m, sizeof *c, cmp_bo);
        if (np < cap) {
            out[np] = boundary_at(taus[i], c, m);
            out[np].n_unconverged = nun;
        }
        np++;
    }
    free(taus);
    free(c);
    *npts = np;
    return WR_OK;
}

wr_status wr_phase_fit_power_law(const wr_phase_point *pts, size_t n,
                                 wr_phase_fit *fit)
{
    const char *fn = "wr_phase_fit_power_law";
    WR_TRY(wr_check_ptr(fit, fn, "fit"));
    if (n > 0)
        WR_TRY(wr_check_ptr(pts, fn, "pts"));
    memset(fit, 0, sizeof *fit);
    double *x = malloc((n ? n : 1) * sizeof *x), *y = malloc((n ? n : 1) * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const wr_phase_point *p = &pts[i];
        if (!p->bracketed || !(p->tau > 2) || !(p->bo_c > 0) ||
            !isfinite(p->tau) || !isfinite(p->bo_c))
            continue;
        x[m] = log(p->tau - 2);
        y[m] = log(p->bo_c);
        m++;
    }
    int distinct = 0;
    for (size_t i = 1; i < m && !distinct; i++)
        distinct = x[i] != x[0];
    if (m < 2 || !distinct) {
        free(x);
        free(y);
        return wr_fail(WR_EDOMAIN, "%s: %zu usable points (bracketed, tau > 2, "
                       "distinct tau); at least 2 are needed", fn, m);
    }
    double c0, c1, cov00, cov01, cov11, sumsq;
    int st = gsl_fit_linear(x, 1, y, 1, m, &c0, &c1, &cov00, &cov01, &cov11,
                            &sumsq);
    free(x);
    free(y);
    if (st != 0)
        return wr_fail(WR_EFAILED, "%s: gsl_fit_linear failed (%d)", fn, st);
    fit->exponent = c1;
    fit->log_prefactor = c0;
    fit->sumsq = sumsq;
    fit->npoints = m;
    if (m == 2) {
        fit->exponent_stderr = fit->log_prefactor_stderr = INFINITY;
        fit->cov = INFINITY;
    } else {
        fit->exponent_stderr = sqrt(cov11);
        fit->log_prefactor_stderr = sqrt(cov00);
        fit->cov = cov01;
    }
    return WR_OK;
}

static int has_case(const wr_sweep_row *rows, size_t n, double tau, double bo)
{
    for (size_t i = 0; i < n; i++)
        if (rows[i].tau == tau && fabs(rows[i].bo - bo) <= 1e-12 * bo)
            return 1;
    return 0;
}

wr_status wr_phase_refine(const wr_sweep_row *rows, size_t n, unsigned flags,
                          const double *taus, size_t ntau, double factor,
                          double extend, double sqrt_bo_eps, double eps,
                          size_t first_id, wr_sweep_case *out, size_t cap,
                          size_t *nout)
{
    const char *fn = "wr_phase_refine";
    WR_TRY(wr_check_ptr(nout, fn, "nout"));
    *nout = 0;
    if (n > 0)
        WR_TRY(wr_check_ptr(rows, fn, "rows"));
    if (ntau > 0)
        WR_TRY(wr_check_ptr(taus, fn, "taus"));
    if (cap > 0)
        WR_TRY(wr_check_ptr(out, fn, "out"));
    if (!(isfinite(factor) && factor > 1))
        return wr_fail(WR_EINVAL, "%s: factor = %g must be finite and > 1", fn,
                       factor);
    if (!(isfinite(extend) && extend > 1))
        return wr_fail(WR_EINVAL, "%s: extend = %g must be finite and > 1", fn,
                       extend);
    WR_TRY(wr_check_finite(sqrt_bo_eps, fn, "sqrt_bo_eps"));
    WR_TRY(wr_check_finite(eps, fn, "eps"));
    if (sqrt_bo_eps < 0 || eps < 0 || (sqrt_bo_eps > 0) == (eps > 0))
        return wr_fail(WR_EINVAL, "%s: give exactly one of sqrt_bo_eps > 0 "
                       "(got %g) and eps > 0 (got %g)", fn, sqrt_bo_eps, eps);
    /* the boundary of every tau of the table, once */
    size_t np = 0;
    wr_phase_point *pts = malloc((n ? n : 1) * sizeof *pts);
    if (!pts)
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    wr_status st = wr_phase_boundary(rows, n, flags, pts, n, &np);
    if (st) {
        free(pts);
        return st;
    }
    size_t k = 0;
    for (size_t i = 0; i < ntau; i++) {
        const wr_phase_point *q = NULL;
        for (size_t t = 0; t < np && !q; t++)
            if (pts[t].tau == taus[i])
                q = &pts[t];
        if (!q || q->n_cases == 0)
            continue;
        const wr_phase_point pt = *q;
        double bo;
        if (pt.bracketed) {
            if (!(pt.bo_hi / pt.bo_lo > factor))
                continue;
            bo = sqrt(pt.bo_lo * pt.bo_hi);
        } else if (isfinite(pt.bo_hi)) {
            bo = pt.bo_hi / extend; /* all defect-rich */
        } else {
            bo = pt.bo_lo * extend; /* all defect-free */
        }
        /* a bisection point the table holds (an unconverged or failed
         * case, left out of the boundary): bisect the half below it, then
         * the half above, before giving the tau up */
        if (pt.bracketed && has_case(rows, n, taus[i], bo)) {
            const double mid = bo, lo = sqrt(pt.bo_lo * mid),
                         hi = sqrt(mid * pt.bo_hi);
            bo = !has_case(rows, n, taus[i], lo)   ? lo
                 : !has_case(rows, n, taus[i], hi) ? hi
                                                   : mid;
        }
        double e = sqrt_bo_eps > 0 ? sqrt_bo_eps * sqrt_bo_eps / bo : eps;
        if (!(isfinite(bo) && bo > 0 && isfinite(e) && e > 0) ||
            has_case(rows, n, taus[i], bo))
            continue;
        size_t j = 0; /* refinement cases of this tau so far */
        for (size_t r = 0; r < n; r++)
            j += rows[r].id >= first_id && rows[r].tau == taus[i];
        if (k < cap)
            out[k] = (wr_sweep_case){first_id + j * ntau + i, taus[i], bo, e};
        k++;
    }
    free(pts);
    *nout = k;
    return WR_OK;
}

static void jnum(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.17g", x);
    else
        fputs("null", f);
}

wr_status wr_phase_write_json(const char *path, const wr_phase_point *pts,
                              size_t n, const wr_phase_fit *fit)
{
    const char *fn = "wr_phase_write_json";
    WR_TRY(wr_check_ptr(path, fn, "path"));
    if (n > 0)
        WR_TRY(wr_check_ptr(pts, fn, "pts"));
    wr_atomic_file af;
    WR_TRY(wr_atomic_open(&af, path));
    FILE *f = af.fp;
    fputs("{\"points\": [", f);
    for (size_t i = 0; i < n; i++) {
        const wr_phase_point *p = &pts[i];
        fputs(i ? ", {\"tau\": " : "{\"tau\": ", f);
        jnum(f, p->tau);
        fputs(", \"bo_c\": ", f);
        jnum(f, p->bracketed ? p->bo_c : NAN);
        fputs(", \"bo_lo\": ", f);
        jnum(f, p->bo_lo > 0 ? p->bo_lo : NAN);
        fputs(", \"bo_hi\": ", f);
        jnum(f, p->bo_hi > 0 ? p->bo_hi : NAN);
        fprintf(f, ", \"n_cases\": %zu, \"n_misclassified\": %zu, "
                "\"bracketed\": %s, \"n_unconverged\": %zu}", p->n_cases,
                p->n_misclassified, p->bracketed ? "true" : "false",
                p->n_unconverged);
    }
    fputs("], \"fit\": ", f);
    if (fit) {
        fputs("{\"exponent\": ", f);
        jnum(f, fit->exponent);
        fputs(", \"exponent_stderr\": ", f);
        jnum(f, fit->exponent_stderr);
        fputs(", \"log_prefactor\": ", f);
        jnum(f, fit->log_prefactor);
        fputs(", \"log_prefactor_stderr\": ", f);
        jnum(f, fit->log_prefactor_stderr);
        fprintf(f, ", \"npoints\": %zu}", fit->npoints);
    } else {
        fputs("null", f);
    }
    fprintf(f, ", \"paper_exponent\": %.1f, \"paper_exponent_err\": %.1f, "
            "\"theory_exponent\": %.1f}\n", WR_PHASE_EXPONENT_PAPER,
            WR_PHASE_EXPONENT_PAPER_ERR, WR_PHASE_EXPONENT_THEORY);
    return wr_atomic_commit(&af);
}
