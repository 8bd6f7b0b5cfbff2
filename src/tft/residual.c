/* The residual tension-field state: wrinkled zone with hoop stress
 * -s(r) = -(eps m^2/r^2 + Bo r^2/m^2) (paper Eq. 9), Lamé outside, its
 * extent, fields and energy E_res = U_stretch + E_bdry + int s Phi^2 dA
 * (docs/theory.md Sec. 8.1; formulas and derivation in residual.h).
 *
 * Numerics: the zone's integrals of s, I(r) = int_1^r s and K(r) =
 * int_1^r s ln x, are accumulated at knots (64 equal intervals plus a
 * table's radii) with a 32-point Gauss-Legendre rule (GSL glfixed), and
 * from the nearest knot at any other radius; the extent of a varying s is
 * bracketed by a scan of the matching function over the knots and refined
 * with GSL's Brent solver; the energy integrals use the same rule on the
 * knot intervals.  No GSL routine used here can reach GSL's error handler:
 * the fixed rules never fail and the solver is only given a valid bracket
 * and finite values. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include "internal.h"

#define NGL 32    /* Gauss-Legendre points per interval */
#define NKNOT 64  /* equal intervals of the zone        */

struct prof {
    const wr_params *p;
    wr_residual_m m;
    int constant;        /* s independent of r (m_bar, given s)  */
    double s0;           /*   that s                             */
    double gx[NGL], gw[NGL]; /* rule on [0, 1]                   */
    size_t nk;           /* knots x[0] = 1 < ... < x[nk-1]       */
    double *x, *ci, *ck;
    wr_status err;       /* first failure inside a GSL callback  */
};

static const char *const fname = "wr_residual_eval";

/* ---- s(r) -------------------------------------------------------------- */

static double table_m(const wr_residual_m *m, double r)
{
    const double *x = m->r, *y = m->m_of_r;
    size_t n = m->n;
    if (n == 1 || r <= x[0])
        return y[0];
    if (r >= x[n - 1])
        return y[n - 1];
    size_t lo = 0, hi = n - 1; /* x[lo] <= r < x[hi] */
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (x[mid] <= r)
            lo = mid;
        else
            hi = mid;
    }
    double t = (r - x[lo]) / (x[hi] - x[lo]);
    return y[lo] + t * (y[hi] - y[lo]);
}

static wr_status s_at(const struct prof *pr, double r, double *s)
{
    if (pr->constant) {
        *s = pr->s0;
        return WR_OK;
    }
    double m;
    switch (pr->m.kind) {
    case WR_RESIDUAL_M_CONST:
        m = pr->m.m;
        break;
    case WR_RESIDUAL_M_TABLE:
        m = table_m(&pr->m, r);
        break;
    default: /* WR_RESIDUAL_M_FUNC */
        m = NAN;
        if (pr->m.fn(r, &m, pr->m.user) != 0)
            return wr_fail(WR_ESTOPPED, "%s: the m(r) callback asked to stop "
                           "at r = %g", fname, r);
        if (!isfinite(m) || !(m > 0))
            return wr_fail(WR_EINVAL, "%s: the m(r) callback gave m = %g at "
                           "r = %g; it must be finite and > 0", fname, m, r);
    }
    double q = m / r, v = pr->p->eps * q * q + pr->p->bo / (q * q);
    if (!isfinite(v))
        return wr_fail(WR_ENUMERIC, "%s: s = eps m^2/r^2 + Bo r^2/m^2 "
                       "overflows at r = %g, m = %g", fname, r, m);
    *s = v;
    return WR_OK;
}

/* int_a^b s dx and int_a^b s ln x dx with one Gauss-Legendre rule. */
static wr_status seg_int(const struct prof *pr, double a, double b,
                         double *dI, double *dK)
{
    double h = b - a, si = 0.0, sk = 0.0;
    if (pr->constant) { /* exact: int ln x = [x ln x - x] */
        *dI = pr->s0 * h;
        double sum = 0.0;
        for (int i = 0; i < NGL; i++)
            sum += pr->gw[i] * log(a + h * pr->gx[i]);
        *dK = pr->s0 * h * sum;
        return WR_OK;
    }
    for (int i = 0; i < NGL; i++) {
        double x = a + h * pr->gx[i], s;
        WR_TRY(s_at(pr, x, &s));
        si += pr->gw[i] * s;
        sk += pr->gw[i] * s * log(x);
    }
    *dI = h * si;
    *dK = h * sk;
    return WR_OK;
}

/* ---- knots and cumulative integrals ------------------------------------- */

static void prof_free(struct prof *pr)
{
    free(pr->x);
    free(pr->ci);
    free(pr->ck);
    pr->x = pr->ci = pr->ck = NULL;
    pr->nk = 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Knots on [1, end]: NKNOT equal intervals and a table's interior radii. */
static wr_status build_knots(struct prof *pr, double end)
{
    size_t extra = pr->m.kind == WR_RESIDUAL_M_TABLE ? pr->m.n : 0;
    size_t cap = NKNOT + 1 + extra;
    prof_free(pr);
    pr->x = malloc(cap * sizeof *pr->x);
    pr->ci = malloc(cap * sizeof *pr->ci);
    pr->ck = malloc(cap * sizeof *pr->ck);
    if (!pr->x || !pr->ci || !pr->ck) {
        prof_free(pr);
        return wr_fail(WR_ENOMEM, "%s: out of memory for %zu knots", fname,
                       cap);
    }
    size_t n = 0;
    for (int k = 0; k <= NKNOT; k++)
        pr->x[n++] = k == NKNOT ? end : 1.0 + (end - 1.0) * k / NKNOT;
    for (size_t k = 0; k < extra; k++)
        if (pr->m.r[k] > 1.0 && pr->m.r[k] < end)
            pr->x[n++] = pr->m.r[k];
    qsort(pr->x, n, sizeof *pr->x, cmp_double);
    size_t u = 1; /* drop duplicates */
    for (size_t k = 1; k < n; k++)
        if (pr->x[k] > pr->x[u - 1])
            pr->x[u++] = pr->x[k];
    pr->nk = u;
    pr->ci[0] = pr->ck[0] = 0.0;
    for (size_t k = 1; k < u; k++) {
        double dI, dK;
        WR_TRY(seg_int(pr, pr->x[k - 1], pr->x[k], &dI, &dK));
        pr->ci[k] = pr->ci[k - 1] + dI;
        pr->ck[k] = pr->ck[k - 1] + dK;
    }
    return WR_OK;
}

/* I(r), K(r) for 1 <= r (from the last knot at or below r). */
static wr_status cum(const struct prof *pr, double r, double *Iv, double *Kv)
{
    size_t lo = 0, hi = pr->nk;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (pr->x[mid] <= r)
            lo = mid;
        else
            hi = mid;
    }
    double dI = 0.0, dK = 0.0;
    if (r > pr->x[lo])
        WR_TRY(seg_int(pr, pr->x[lo], r, &dI, &dK));
    *Iv = pr->ci[lo] + dI;
    *Kv = pr->ck[lo] + dK;
    return WR_OK;
}

/* ---- the extent ------------------------------------------------------- */

/* Matching function F(L) = A + C/R^2 - 1/tau (A - 1/tau for R = inf). */
static wr_status match(const struct prof *pr, double L, double *F)
{
    double Iv, Kv, s;
    WR_TRY(cum(pr, L, &Iv, &Kv));
    WR_TRY(s_at(pr, L, &s));
    double srr = (1.0 - Iv) / L, R = pr->p->r_out;
    double A = 0.5 * (srr - s), C = 0.5 * L * L * (srr + s);
    *F = (isinf(R) ? A : A + C / (R * R)) - 1.0 / pr->p->tau;
    return WR_OK;
}

static double match_gsl(double L, void *vp)
{
    struct prof *pr = vp;
    double F;
    if (pr->err != WR_OK)
        return 0.0;
    wr_status st = match(pr, L, &F);
    if (st != WR_OK) {
        pr->err = st;
        return 0.0; /* finite: the solver stops on pr->err */
    }
    return F;
}

static wr_status brent(struct prof *pr, double lo, double hi, double *L)
{
    gsl_function fn = {match_gsl, pr};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s)
        return wr_fail(WR_ENOMEM, "%s: root solver allocation failed", fname);
    int rc = gsl_root_fsolver_set(s, &fn, lo, hi), it = 0;
    while (rc == GSL_SUCCESS && pr->err == WR_OK && it++ < 200) {
        rc = gsl_root_fsolver_iterate(s);
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        if (rc == GSL_SUCCESS &&
            gsl_root_test_interval(lo, hi, 0.0, 4 * DBL_EPSILON) ==
                GSL_SUCCESS) {
            *L = gsl_root_fsolver_root(s);
            gsl_root_fsolver_free(s);
            return pr->err;
        }
    }
    gsl_root_fsolver_free(s);
    if (pr->err != WR_OK)
        return pr->err;
    return wr_fail(WR_EFAILED, "%s: Brent's method did not converge on the "
                   "extent in [%.17g, %.17g] (GSL status %d)", fname, lo, hi,
                   rc);
}

/* The root of F in (1, L_tft]: the first sign change on the knots. */
static wr_status extent_varying(struct prof *pr, double Ltft, double *L)
{
    double F0, Fk = 0.0, prev = 1.0;
    WR_TRY(build_knots(pr, Ltft));
    WR_TRY(match(pr, 1.0, &F0));
    if (!(F0 > 0.0))
        return wr_fail(WR_EDOMAIN, "%s: no wrinkled zone: at L = 1 the "
                       "matching function A + C/R_out^2 - 1/tau = %g <= 0 "
                       "(the Lame hoop stress at r = 1 is not below -s(1))",
                       fname, F0);
    for (size_t k = 1; k < pr->nk; k++) {
        WR_TRY(match(pr, pr->x[k], &Fk));
        if (Fk == 0.0) {
            *L = pr->x[k];
            return WR_OK;
        }
        if (Fk < 0.0)
            return brent(pr, prev, pr->x[k], L);
        prev = pr->x[k];
    }
    return wr_fail(WR_EDOMAIN, "%s: no root of the matching function in "
                   "(1, %g] (the TFT extent): F(L_tft) = %g", fname, Ltft,
                   Fk);
}

/* ---- input checks ------------------------------------------------------ */

static wr_status check_spec(const wr_residual_m *m)
{
    switch (m->kind) {
    case WR_RESIDUAL_M_BAR:
        return WR_OK;
    case WR_RESIDUAL_M_CONST:
        if (!isfinite(m->m) || !(m->m > 0))
            return wr_fail(WR_EINVAL, "%s: wrinkle number m = %g must be "
                           "finite and > 0", fname, m->m);
        return WR_OK;
    case WR_RESIDUAL_S_CONST:
        if (!isfinite(m->s) || !(m->s >= 0))
            return wr_fail(WR_EINVAL, "%s: hoop compression s = %g must be "
                           "finite and >= 0", fname, m->s);
        return WR_OK;
    case WR_RESIDUAL_M_FUNC:
        if (!m->fn)
            return wr_fail(WR_EINVAL, "%s: kind 'function' needs a callback "
                           "(m.fn is NULL)", fname);
        return WR_OK;
    case WR_RESIDUAL_M_TABLE:
        if (m->n == 0)
            return wr_fail(WR_EINVAL, "%s: the m(r) table is empty", fname);
        WR_TRY(wr_check_ptr(m->r, fname, "m.r"));
        WR_TRY(wr_check_ptr(m->m_of_r, fname, "m.m_of_r"));
        for (size_t k = 0; k < m->n; k++) {
            if (!isfinite(m->r[k]) || (k > 0 && !(m->r[k] > m->r[k - 1])))
                return wr_fail(WR_EINVAL, "%s: table radius r[%zu] = %g is "
                               "not finite or not above r[%zu]", fname, k,
                               m->r[k], k ? k - 1 : 0);
            if (!isfinite(m->m_of_r[k]) || !(m->m_of_r[k] > 0))
                return wr_fail(WR_EINVAL, "%s: table m[%zu] = %g must be "
                               "finite and > 0", fname, k, m->m_of_r[k]);
        }
        return WR_OK;
    }
    return wr_fail(WR_EINVAL, "%s: unknown wrinkle-number kind %d", fname,
                   (int)m->kind);
}

/* ---- fields ------------------------------------------------------------ */

struct point {
    int zone;
    double srr, stt, u_r, phi2, s;
};

static wr_status field(const struct prof *pr, const wr_residual_state *st,
                       double uL, double IL, double KL, double r,
                       struct point *o)
{
    const double nu = pr->p->nu, Y = pr->p->stretch, L = st->L;
    if (r > L) {
        o->zone = WR_ZONE_FLAT;
        o->srr = st->A + st->C / (r * r);
        o->stt = st->A - st->C / (r * r);
        o->u_r = r * (o->stt - nu * o->srr) / Y;
        o->phi2 = 0.0;
        o->s = NAN;
        return WR_OK;
    }
    double Iv, Kv, s;
    WR_TRY(cum(pr, r, &Iv, &Kv));
    WR_TRY(s_at(pr, r, &s));
    o->zone = WR_ZONE_WRINKLED;
    o->srr = (1.0 - Iv) / r;
    o->stt = -s;
    o->s = s;
    double lr = log(r);
    o->u_r = uL - ((1.0 - IL) * log(L) - (1.0 - Iv) * lr + KL - Kv +
                   nu * (IL - Iv)) / Y;
    o->phi2 = (-s - nu * o->srr) / Y - o->u_r / r;
    return WR_OK;
}

static double density(const struct point *o, double nu, double Y)
{
    return (o->srr * o->srr + o->stt * o->stt - 2.0 * nu * o->srr * o->stt) /
           (2.0 * Y);
}

/* Zone integrals of 2 pi r e and 2 pi r s Phi^2; Phi^2 >= 0 check. */
static wr_status zone_energy(const struct prof *pr, wr_residual_state *st,
                             double uL, double IL, double KL)
{
    const double nu = pr->p->nu, Y = pr->p->stretch;
    double U = 0.0, S = 0.0, pmax = 0.0;
    for (size_t k = 1; k < pr->nk; k++) {
        double a = pr->x[k - 1], h = pr->x[k] - a, u = 0.0, w = 0.0;
        for (int i = 0; i < NGL; i++) {
            double r = a + h * pr->gx[i];
            struct point o;
            WR_TRY(field(pr, st, uL, IL, KL, r, &o));
            double tol = 64 * DBL_EPSILON * (fabs(o.u_r / r) +
                                             (o.s + fabs(nu * o.srr)) / Y);
            if (o.phi2 < -tol)
                return wr_fail(WR_EDOMAIN, "%s: Phi^2 = %g < 0 at r = %g "
                               "(L = %g): the hoop stress -s is not that of "
                               "a tension-field state (the zone would be "
                               "stretched)", fname, o.phi2, r, st->L);
            pmax = fmax(pmax, o.phi2);
            u += pr->gw[i] * r * density(&o, nu, Y);
            w += pr->gw[i] * r * o.s * o.phi2;
        }
        U += h * u;
        S += h * w;
    }
    st->u_stretch_zone = 2.0 * M_PI * U;
    st->e_slaved = 2.0 * M_PI * S;
    st->phi2_max = pmax;
    return WR_OK;
}

static void all_nan(wr_residual_state *st)
{
    double *v = (double *)st;
    for (size_t k = 0; k < sizeof *st / sizeof(double); k++)
        v[k] = NAN;
}

/* The state of valid input (pr set up, knots freed by the caller). */
static wr_status solve(struct prof *pr, wr_residual_state *st, double *uL,
                       double *IL, double *KL)
{
    const wr_params *p = pr->p;
    double Ltft, L;
    if (wr_tft_extent(p, &Ltft) != WR_OK)
        return wr_fail(WR_EDOMAIN, "%s: tau = %g: not even the TFT state "
                       "(s = 0) has a wrinkled zone", fname, p->tau);
    if (pr->constant) {
        wr_status s = wr_tft_extent_residual(p, pr->s0, &L);
        if (s != WR_OK)
            return wr_fail(s, "%s: %s", fname, wr_last_error());
    } else {
        WR_TRY(extent_varying(pr, Ltft, &L));
    }
    WR_TRY(build_knots(pr, L));
    double sL;
    WR_TRY(cum(pr, L, IL, KL));
    WR_TRY(s_at(pr, L, &sL));
    WR_TRY(s_at(pr, 1.0, &st->s_in));
    st->L = L;
    st->s_L = sL;
    st->sigma_rr_L = (1.0 - *IL) / L;
    if (!(st->sigma_rr_L > 0.0))
        return wr_fail(WR_EDOMAIN, "%s: s too large: sigma_rr(L = %g) = %g "
                       "<= 0", fname, L, st->sigma_rr_L);
    st->A = 0.5 * (st->sigma_rr_L - sL);
    st->C = 0.5 * L * L * (st->sigma_rr_L + sL);
    *uL = L * (-sL - p->nu * st->sigma_rr_L) / p->stretch;
    WR_TRY(zone_energy(pr, st, *uL, *IL, *KL));
    const double R = p->r_out, nu = p->nu, Y = p->stretch;
    if (isinf(R)) {
        st->u_stretch = st->e_boundary = st->energy = NAN;
        st->u_stretch_zone = st->e_slaved = NAN;
        return WR_OK;
    }
    double A = st->A, C = st->C;
    st->u_stretch = st->u_stretch_zone +
                    M_PI / Y * (A * A * (1.0 - nu) * (R - L) * (R + L) +
                                C * C * (1.0 + nu) * (1.0 / (L * L) -
                                                      1.0 / (R * R)));
    struct point in, out;
    WR_TRY(field(pr, st, *uL, *IL, *KL, 1.0, &in));
    WR_TRY(field(pr, st, *uL, *IL, *KL, R, &out));
    st->e_boundary = 2.0 * M_PI * (in.u_r - R / p->tau * out.u_r);
    st->energy = st->u_stretch + st->e_boundary + st->e_slaved;
    return WR_OK;
}

static wr_status setup(struct prof *pr, const wr_params *p,
                       const wr_residual_m *m)
{
    memset(pr, 0, sizeof *pr);
    pr->p = p;
    if (m)
        pr->m = *m;
    WR_TRY(check_spec(&pr->m));
    pr->constant = pr->m.kind == WR_RESIDUAL_M_BAR ||
                   pr->m.kind == WR_RESIDUAL_S_CONST;
    pr->s0 = pr->m.kind == WR_RESIDUAL_M_BAR ? 2.0 * sqrt(p->bo * p->eps)
                                             : pr->m.s;
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(NGL);
    if (!t)
        return wr_fail(WR_ENOMEM, "%s: quadrature table allocation failed",
                       fname);
    for (size_t i = 0; i < NGL; i++)
        gsl_integration_glfixed_point(0.0, 1.0, i, &pr->gx[i], &pr->gw[i], t);
    gsl_integration_glfixed_table_free(t);
    return WR_OK;
}

wr_status wr_residual_eval_array(const wr_params *p, const wr_residual_m *m,
                                 size_t n, const double *r,
                                 wr_residual_state *state, int *zone,
                                 double *sigma_rr, double *sigma_tt,
                                 double *u_r, double *phi2, double *s)
{
    wr_residual_state st;
    struct prof pr;
    double uL = NAN, IL = NAN, KL = NAN;
    all_nan(&st);
    if (state)
        *state = st;
    WR_TRY(wr_params_validate(p));
    if (n > 0)
        WR_TRY(wr_check_ptr(r, fname, "r"));
    for (size_t i = 0; i < n; i++) {
        WR_TRY(wr_check_finite(r[i], fname, "r"));
        if (r[i] < 1.0 || r[i] > p->r_out)
            return wr_fail(WR_EDOMAIN, "%s: radius r = %g outside the sheet "
                           "[1, %g]", fname, r[i], p->r_out);
    }
    wr_status rc = setup(&pr, p, m);
    if (rc == WR_OK)
        rc = solve(&pr, &st, &uL, &IL, &KL);
    for (size_t i = 0; rc == WR_OK && i < n; i++) {
        struct point o;
        rc = field(&pr, &st, uL, IL, KL, r[i], &o);
        if (rc != WR_OK)
            break;
        if (zone) zone[i] = o.zone;
        if (sigma_rr) sigma_rr[i] = o.srr;
        if (sigma_tt) sigma_tt[i] = o.stt;
        if (u_r) u_r[i] = o.u_r;
        if (phi2) phi2[i] = o.phi2;
        if (s) s[i] = o.s;
    }
    prof_free(&pr);
    if (rc != WR_OK) {
        all_nan(&st);
        for (size_t i = 0; i < n; i++) {
            if (sigma_rr) sigma_rr[i] = NAN;
            if (sigma_tt) sigma_tt[i] = NAN;
            if (u_r) u_r[i] = NAN;
            if (phi2) phi2[i] = NAN;
            if (s) s[i] = NAN;
        }
    }
    if (state)
        *state = st;
    return rc;
}

wr_status wr_residual_eval(const wr_params *p, const wr_residual_m *m,
                           wr_residual_state *out)
{
    WR_TRY(wr_check_ptr(out, fname, "out"));
    return wr_residual_eval_array(p, m, 0, NULL, out, NULL, NULL, NULL, NULL,
                                  NULL, NULL);
}
