/* L-BFGS minimisation of the Ginzburg-Landau energy (gl.h) with NLopt
 * NLOPT_LD_LBFGS over the real and imaginary parts of Psi on the free
 * rings, or (precond = WR_GL_PRECOND_LINEAR) over the preconditioned
 * variables y of gl_precond.c, Psi = T y, gradient T^T dE/dPsi; monitor
 * callback, result struct, NLopt results mapped to wr_status
 * (docs/theory.md Sec. 5: the discrete energy and its exact gradient are
 * the pair L-BFGS sees). */
#include <stdlib.h>
#include <string.h>

#include <nlopt.h>

#include "gl_private.h"

wr_status wr_gl_min_options_default(wr_gl_min_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_gl_min_options_default", "o"));
    memset(o, 0, sizeof *o);
    o->ftol_rel = 1e-12;
    o->xtol_rel = 1e-10;
    o->maxeval = 20000;
    o->maxtime = 0.0;
    o->memory = 10;
    o->precond = WR_GL_PRECOND_LINEAR;
    o->precond_every = 0;
    o->starts = 1;
    o->start_noise = 0.1;
    o->start_seed = 1;
    return WR_OK;
}

static wr_status validate(const wr_gl_min_options *o)
{
    static const char *f = "wr_gl_minimize";
    WR_TRY(wr_check_ptr(o, f, "options"));
    if (!isfinite(o->ftol_rel) || o->ftol_rel < 0)
        return wr_fail(WR_EINVAL, "%s: ftol_rel = %g must be finite and >= 0",
                       f, o->ftol_rel);
    if (!isfinite(o->xtol_rel) || o->xtol_rel < 0)
        return wr_fail(WR_EINVAL, "%s: xtol_rel = %g must be finite and >= 0",
                       f, o->xtol_rel);
    if (o->maxeval < 0 || o->maxeval > 2000000000L)
        return wr_fail(WR_EINVAL, "%s: maxeval = %ld must be in [0, 2e9]", f,
                       o->maxeval);
    if (!isfinite(o->maxtime) || o->maxtime < 0)
        return wr_fail(WR_EINVAL, "%s: maxtime = %g must be finite and >= 0",
                       f, o->maxtime);
    if (o->memory < 0 || o->memory > 1000)
        return wr_fail(WR_EINVAL, "%s: memory = %d must be in [0, 1000]", f,
                       o->memory);
    if (o->precond != WR_GL_PRECOND_NONE && o->precond != WR_GL_PRECOND_LINEAR)
        return wr_fail(WR_EINVAL, "%s: precond = %d is not a wr_gl_precond", f,
                       o->precond);
    if (o->precond_every < 0)
        return wr_fail(WR_EINVAL, "%s: precond_every = %ld must be >= 0", f,
                       o->precond_every);
    if (o->starts < 1 || o->starts > 1000000)
        return wr_fail(WR_EINVAL, "%s: starts = %d must be in [1, 1e6]", f,
                       o->starts);
    if (!isfinite(o->start_noise) || o->start_noise < 0)
        return wr_fail(WR_EINVAL, "%s: start_noise = %g must be finite and "
                       ">= 0", f, o->start_noise);
    if (o->ftol_rel == 0 && o->xtol_rel == 0 && o->maxeval == 0 &&
        o->maxtime == 0)
        return wr_fail(WR_EINVAL, "%s: no stopping criterion (ftol_rel, "
                       "xtol_rel, maxeval and maxtime are all 0)", f);
    return WR_OK;
}

typedef struct run {
    wr_gl *gl;
    const wr_gl_min_options *o;
    nlopt_opt opt;
    double complex *work, *grad; /* full fields                     */
    size_t off, nfree;           /* free complex values: [off, off+nfree) */
    double xs, es;               /* variable and energy scales       */
    wr_gl_pc *pc;                /* preconditioner, or NULL           */
    double *ybuf;                /* its scratch (nvars)               */
    long evals, iters;
    double best, best_ginf, t0;
    int stop_reason;             /* 0 none, 1 monitor, 2 non-finite   */
    wr_status fail;
} run;

/* Remove the Nyquist mode (-1)^j of each ring (even ntheta): the discrete
 * d_theta does not see it (grid.h), so it would be a zero-cost direction of
 * U_psi and the covariant U_m.  Orthogonal projection, O(ntheta) per ring. */
void wr_gl_priv_drop_nyquist(size_t nt, size_t nrings, double complex *a)
{
    if (nt % 2 != 0)
        return;
    for (size_t i = 0; i < nrings; i++) {
        double complex *row = a + i * nt, c = 0;
        for (size_t j = 0; j < nt; j += 2)
            c += row[j] - row[j + 1];
        c /= (double)nt;
        for (size_t j = 0; j < nt; j += 2) {
            row[j] -= c;
            row[j + 1] += c;
        }
    }
}

static double ginf_free(const run *R)
{
    double m = 0.0;
    const double *g = (const double *)(R->grad + R->off);
    for (size_t k = 0; k < 2 * R->nfree; k++)
        m = fmax(m, fabs(g[k]));
    return m;
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    run *R = data;
    if (R->pc) {
        memcpy(R->ybuf, x, n * sizeof *x);
        wr_gl_pc_solve_lt(R->pc, R->ybuf);
        wr_gl_pc_from_modes(R->pc, R->ybuf, R->work + R->off);
    } else {
        double *w = (double *)(R->work + R->off);
        for (unsigned k = 0; k < n; k++)
            w[k] = x[k] * R->xs;
    }
    wr_gl_energy e;
    wr_status s = wr_gl_eval(R->gl, R->work, &e, R->grad);
    R->evals++;
    if (s != WR_OK) {
        R->stop_reason = 2;
        R->fail = s;
        nlopt_force_stop(R->opt);
        return HUGE_VAL;
    }
    if (!isfinite(e.total / R->es)) { /* finite E, but E / E_0 overflows */
        R->stop_reason = 2;
        nlopt_force_stop(R->opt);
        return HUGE_VAL;
    }
    wr_gl_priv_drop_nyquist(R->gl->g->ntheta, R->nfree / R->gl->g->ntheta,
                 R->grad + R->off);
    if (grad && R->pc) {
        wr_gl_pc_to_modes(R->pc, R->grad + R->off, grad);
        wr_gl_pc_solve_l(R->pc, grad);
        const double c = 1.0 / R->es;
        for (unsigned k = 0; k < n; k++)
            grad[k] *= c;
    } else if (grad) {
        const double *g = (const double *)(R->grad + R->off);
        double c = R->xs / R->es;
        for (unsigned k = 0; k < n; k++)
            grad[k] = g[k] * c;
    }
    if (e.total < R->best) {
        R->best = e.total;
        R->best_ginf = ginf_free(R);
        R->iters++;
        if (R->o->monitor) {
            wr_gl_iter_info info = {R->iters, R->evals, e.total, R->best_ginf,
                                    wr_seconds() - R->t0};
            if (R->o->monitor(&info, R->o->user) != 0) {
                R->stop_reason = 1;
                nlopt_force_stop(R->opt);
            }
        }
    }
    return e.total / R->es;
}

static wr_status map_result(const run *R, nlopt_result r)
{
    static const char *f = "wr_gl_minimize";
    switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_STOPVAL_REACHED:
        return WR_OK;
    case NLOPT_MAXEVAL_REACHED:
        return wr_fail(WR_EMAXITER, "%s: maxeval = %ld evaluations reached "
                       "before convergence", f, R->o->maxeval);
    case NLOPT_MAXTIME_REACHED:
        return wr_fail(WR_EMAXTIME, "%s: maxtime = %g s reached before "
                       "convergence", f, R->o->maxtime);
    case NLOPT_FORCED_STOP:
        if (R->stop_reason == 1)
            return wr_fail(WR_ESTOPPED, "%s: stopped by the monitor after %ld "
                           "iterations", f, R->iters);
        if (R->stop_reason == 2)
            return wr_fail(WR_ENUMERIC, "%s: non-finite energy or gradient "
                           "after %ld evaluations", f, R->evals);
        return wr_fail(WR_EFAILED, "%s: NLopt forced stop", f);
    case NLOPT_ROUNDOFF_LIMITED:
        return wr_fail(WR_EROUNDOFF, "%s: NLopt stopped by round-off "
                       "(ROUNDOFF_LIMITED) before its tolerances were met", f);
    case NLOPT_OUT_OF_MEMORY:
        return wr_fail(WR_ENOMEM, "%s: NLopt ran out of memory", f);
    case NLOPT_INVALID_ARGS:
        return wr_fail(WR_EFAILED, "%s: NLopt rejected its arguments", f);
    default:
        return wr_fail(WR_EFAILED, "%s: NLopt L-BFGS failed (result %d; "
                       "usually a line-search breakdown near round-off)", f,
                       (int)r);
    }
}

/* NLopt over n variables with the run's tolerances and this run's own
 * evaluation and time budget. */
static wr_status setup(run *R, size_t n, long maxeval, double maxtime)
{
    const wr_gl_min_options *o = R->o;
    R->opt = nlopt_create(NLOPT_LD_LBFGS, (unsigned)n);
    if (!R->opt)
        return wr_fail(WR_ENOMEM, "wr_gl_minimize: nlopt_create failed");
    if (nlopt_set_min_objective(R->opt, objective, R) < 0 ||
        nlopt_set_ftol_rel(R->opt, o->ftol_rel) < 0 ||
        nlopt_set_xtol_rel(R->opt, o->xtol_rel) < 0 ||
        nlopt_set_maxeval(R->opt, (int)maxeval) < 0 ||
        nlopt_set_maxtime(R->opt, maxtime) < 0 ||
        nlopt_set_vector_storage(R->opt, (unsigned)o->memory) < 0)
        return wr_fail(WR_EFAILED, "wr_gl_minimize: NLopt rejected an option");
    return WR_OK;
}

/* Energy scale: U_nonlin of Psi = 0 (work is zeroed temporarily). */
static double energy_scale(wr_gl *gl, double complex *work, size_t n)
{
    memset(work, 0, n * sizeof *work);
    double v = 0.0;
    if (wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, work, &v, NULL) != WR_OK ||
        !(v > 0) || !isfinite(v))
        v = 1.0;
    return v;
}

/* Allocation of a run over n real variables on a field of ntot values:
 * x, work and grad here, NLopt's copies (about 4 n doubles) and its L-BFGS
 * workspace 4 n + 2 max(n, n m) + 2 max(n, m) doubles plus n ints, with
 * NLopt's default m = max(1310720 / n, 10) when memory = 0
 * (luksan_plis in NLopt's plis.c). */
static size_t run_bytes(size_t n, size_t ntot, int memory, int pcon,
                        size_t nf, size_t nt)
{
    size_t m = memory > 0 ? (size_t)memory : 1310720 / (n ? n : 1);
    if (m < 10)
        m = 10;
    size_t nm = wr_bytes(n, m) > n ? wr_bytes(n, m) : n;
    size_t d = wr_bytes_add(wr_bytes(9, n), wr_bytes(2, nm));
    d = wr_bytes_add(d, 2 * (m > n ? m : n));
    if (pcon) /* y scratch, factors (8 nf per mode), spectra and modes */
        d = wr_bytes_add(d, wr_bytes_add(n, wr_bytes(16 * nf, nt / 2 + 1)));
    size_t b = wr_bytes_add(wr_bytes(d, sizeof(double)), wr_bytes(n, sizeof(int)));
    return wr_bytes_add(b, wr_bytes(ntot, 2 * sizeof(double complex)));
}

static size_t free_values(const wr_gl *gl)
{
    size_t i0 = gl->o.bc_inner == WR_GL_BC_DIRICHLET ? 1 : 0;
    size_t i1 = gl->g->nr - (gl->o.bc_outer == WR_GL_BC_DIRICHLET ? 1 : 0);
    return i1 > i0 ? (i1 - i0) * gl->g->ntheta : 0;
}

/* NLopt's variables: 2 per free value, or the preconditioned y. */
static size_t nvars_of(const wr_gl *gl, int pcon)
{
    size_t nf = free_values(gl) / gl->g->ntheta;
    return pcon ? 4 * nf * (gl->g->ntheta / 2 + 1) : 2 * nf * gl->g->ntheta;
}

wr_status wr_gl_minimize_memory_bytes(const wr_gl *gl,
                                      const wr_gl_min_options *o,
                                      size_t *bytes)
{
    WR_TRY(wr_check_ptr(gl, "wr_gl_minimize_memory_bytes", "gl"));
    WR_TRY(wr_check_ptr(bytes, "wr_gl_minimize_memory_bytes", "bytes"));
    WR_TRY(validate(o));
    const int pcon = o->precond == WR_GL_PRECOND_LINEAR;
    *bytes = run_bytes(nvars_of(gl, pcon), gl->g->nr * gl->g->ntheta,
                       o->memory, pcon, free_values(gl) / gl->g->ntheta,
                       gl->g->ntheta);
    return WR_OK;
}

/* Variables of the start psi (free rings, Nyquist already dropped). */
static void start_vars(run *R, const double complex *psi, double *x, size_t n)
{
    if (R->pc) {
        wr_gl_pc_to_modes(R->pc, psi + R->off, x);
        wr_gl_pc_mul_lt(R->pc, x);
        return;
    }
    const double *p0 = (const double *)(psi + R->off);
    for (size_t k = 0; k < n; k++)
        x[k] = p0[k] / R->xs;
}

/* psi (free rings) from the variables x. */
static void vars_to_psi(run *R, const double *x, size_t n, double complex *psi)
{
    if (R->pc) {
        memcpy(R->ybuf, x, n * sizeof *x);
        wr_gl_pc_solve_lt(R->pc, R->ybuf);
        wr_gl_pc_from_modes(R->pc, R->ybuf, psi + R->off);
        return;
    }
    double *pw = (double *)(psi + R->off);
    for (size_t k = 0; k < n; k++)
        pw[k] = x[k] * R->xs;
}

/* One NLopt run from psi (updated to the best point); maxeval as given. */
static nlopt_result one_run(run *R, double complex *psi, size_t n, double *x,
                            long maxeval, double maxtime, wr_status *s)
{
    if (R->pc && (*s = wr_gl_pc_build(R->pc, R->gl, psi, R->es)) != WR_OK)
        return NLOPT_FAILURE;
    start_vars(R, psi, x, n);
    if (R->opt)
        nlopt_destroy(R->opt);
    R->opt = NULL;
    if ((*s = setup(R, n, maxeval, maxtime)) != WR_OK)
        return NLOPT_FAILURE;
    double minf;
    nlopt_result nr = nlopt_optimize(R->opt, x, &minf);
    vars_to_psi(R, x, n, psi); /* NLopt returns the best point in x */
    return nr;
}

static wr_status minimize_one(wr_gl *gl, double complex *psi,
                              const wr_gl_min_options *o,
                              wr_gl_min_result *res)
{
    static const char *f = "wr_gl_minimize";
    memset(res, 0, sizeof *res);
    const wr_grid *g = gl->g;
    size_t nt = g->ntheta, ntot = g->nr * nt;
    size_t i0 = gl->o.bc_inner == WR_GL_BC_DIRICHLET ? 1 : 0;
    size_t i1 = g->nr - (gl->o.bc_outer == WR_GL_BC_DIRICHLET ? 1 : 0);
    if (i1 <= i0)
        return wr_fail(WR_EINVAL, "%s: no free ring (nr = %zu with two "
                       "Dirichlet ends)", f, g->nr);
    for (size_t k = 0; k < ntot; k++)
        if (!isfinite(creal(psi[k])) || !isfinite(cimag(psi[k])))
            return wr_fail(WR_EINVAL, "%s: psi[%zu] is not finite", f, k);
    const int pcon = o->precond == WR_GL_PRECOND_LINEAR;
    WR_TRY(wr_check_memory(f, "the minimisation",
                           run_bytes(nvars_of(gl, pcon), ntot, o->memory, pcon,
                                     i1 - i0, nt)));
    run R = {gl, o, NULL, NULL, NULL, i0 * nt, (i1 - i0) * nt, gl->psi_scale,
             1.0, NULL, NULL, 0, 0, HUGE_VAL, NAN, wr_seconds(), 0, WR_OK};
    size_t n = 2 * R.nfree;
    wr_status s = WR_OK;
    if (pcon) {
        if ((s = wr_gl_pc_create(gl, i0, i1 - i0, &R.pc)) != WR_OK)
            return s;
        n = wr_gl_pc_nvars(R.pc);
        R.ybuf = malloc(n * sizeof *R.ybuf);
    }
    double *x = malloc(n * sizeof *x);
    R.work = malloc(ntot * sizeof *R.work);
    R.grad = malloc(ntot * sizeof *R.grad);
    if (!x || !R.work || !R.grad || (pcon && !R.ybuf)) {
        s = wr_fail(WR_ENOMEM, "%s: out of memory", f);
        goto done;
    }
    R.es = energy_scale(gl, R.work, ntot);
    wr_gl_priv_drop_nyquist(nt, i1 - i0, psi + R.off);
    memcpy(R.work, psi, ntot * sizeof *psi);
    /* Runs of at most precond_every evaluations, each with P rebuilt at its
     * start, until one ends for another reason than its budget. */
    nlopt_result nr = NLOPT_FAILURE;
    for (;;) {
        long left = o->maxeval > 0 ? o->maxeval - R.evals : 0;
        long budget = left;
        if (pcon && o->precond_every > 0 &&
            (budget == 0 || budget > o->precond_every))
            budget = o->precond_every;
        double tleft = 0.0; /* maxtime counts the whole minimisation */
        if (o->maxtime > 0) {
            tleft = o->maxtime - (wr_seconds() - R.t0);
            if (tleft <= 0) {
                nr = NLOPT_MAXTIME_REACHED;
                break;
            }
        }
        nr = one_run(&R, psi, n, x, budget, tleft, &s);
        if (s != WR_OK)
            break; /* a rebuild or set-up failure: report it with the field */
        if (nr != NLOPT_MAXEVAL_REACHED || budget == left)
            break;
    }
    res->nlopt_result = (int)nr;
    if (s == WR_OK)
        s = map_result(&R, nr);
    memcpy(R.work, psi, ntot * sizeof *psi);
    wr_status se = wr_gl_eval(gl, psi, &res->energy, R.grad);
    if (se != WR_OK && s == WR_OK)
        s = se;
    wr_gl_priv_drop_nyquist(nt, i1 - i0, R.grad + R.off);
    res->grad_inf = se == WR_OK ? ginf_free(&R) : NAN;
    res->iterations = R.iters;
    res->evaluations = R.evals;
    res->seconds = wr_seconds() - R.t0;
done:
    if (R.opt)
        nlopt_destroy(R.opt);
    wr_gl_pc_destroy(R.pc);
    free(R.ybuf);
    free(x);
    free(R.work);
    free(R.grad);
    res->status = s;
    return s;
}

wr_status wr_gl_minimize(wr_gl *gl, double complex *psi,
                         const wr_gl_min_options *o, wr_gl_min_result *res)
{
    static const char *f = "wr_gl_minimize";
    WR_TRY(wr_check_ptr(gl, f, "gl"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    WR_TRY(wr_check_ptr(res, f, "result"));
    WR_TRY(validate(o));
    if (o->starts == 1)
        return minimize_one(gl, psi, o, res);
    /* Multistart: every run gets the full budget; the lowest final state
     * (of the runs that did not fail) is returned, with the counts of all
     * runs and the time of the whole. */
    const size_t n = gl->g->nr * gl->g->ntheta;
    double complex *start = malloc(n * sizeof *start);
    double complex *best = malloc(n * sizeof *best);
    if (!start || !best) {
        free(start);
        free(best);
        return wr_fail(WR_ENOMEM, "%s: out of memory (multistart)", f);
    }
    memcpy(start, psi, n * sizeof *psi);
    const double t0 = wr_seconds();
    long iters = 0, evals = 0;
    int have = 0;
    wr_gl_min_result r, keep;
    memset(&keep, 0, sizeof keep);
    wr_status s = WR_OK, ks = WR_OK;
    for (int k = 0; k < o->starts; k++) {
        memcpy(psi, start, n * sizeof *psi);
        if (k > 0 && o->start_noise > 0) {
            if ((s = wr_gl_init_random(gl->g, o->start_noise * gl->psi_scale,
                                       o->start_seed + (unsigned long)k, 1,
                                       psi)))
                break;
            /* Dirichlet rings keep their values */
            const size_t nt = gl->g->ntheta;
            if (gl->o.bc_inner == WR_GL_BC_DIRICHLET)
                memcpy(psi, start, nt * sizeof *psi);
            if (gl->o.bc_outer == WR_GL_BC_DIRICHLET)
                memcpy(psi + n - nt, start + n - nt, nt * sizeof *psi);
        }
        s = minimize_one(gl, psi, o, &r);
        iters += r.iterations;
        evals += r.evaluations;
        if (s == WR_EINVAL || s == WR_ENOMEM || s == WR_ESTOPPED)
            break;
        if (s == WR_ENUMERIC || s == WR_EFAILED)
            continue;
        if (!have || r.energy.total < keep.energy.total) {
            keep = r;
            ks = s;
            memcpy(best, psi, n * sizeof *psi);
            have = 1;
        }
    }
    if (have && s != WR_EINVAL && s != WR_ENOMEM && s != WR_ESTOPPED) {
        memcpy(psi, best, n * sizeof *psi);
        *res = keep;
        s = ks;
    } else {
        *res = r;
    }
    res->iterations = iters;
    res->evaluations = evals;
    res->seconds = wr_seconds() - t0;
    res->status = s;
    free(start);
    free(best);
    return s;
}
