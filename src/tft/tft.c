/* Tension-field-theory fields of the Lamé set-up and the exact axisymmetric
 * Lamé state of a finite annulus (docs/theory.md Sec. 2; paper Eqs. 4-6,
 * SI Eqs. S1-S5, S8, SI Sec. 7C).  Formulas are listed in tft.h. */
#include <gsl/gsl_integration.h>

#include "internal.h"

/* Onset of the wrinkled zone, L = 1. */
static double tau_onset(double r_out)
{
    if (isinf(r_out) || r_out > 1e154) /* R^-2 below DBL_EPSILON^2: exact */
        return 2.0;
    return 2.0 * r_out * r_out / (r_out * r_out + 1.0);
}

/* L for valid p; returns 0 (and *L = 1) if there is no wrinkled zone. */
static int extent(const wr_params *p, double *L)
{
    double tau = p->tau, R = p->r_out;
    if (tau <= tau_onset(R)) {
        *L = 1.0;
        return 0;
    }
    if (isinf(R)) {
        *L = tau / 2.0;
    } else if (R > 1e150) { /* same formula scaled by R: R^2 would overflow */
        double q = tau / R;
        *L = tau / (1.0 + sqrt((1.0 - q) * (1.0 + q)));
    } else {
        /* L = (R/tau)(R - sqrt(R^2 - tau^2)) = R tau / (R + sqrt(R^2-tau^2)),
         * the second form free of cancellation for R >> tau. */
        *L = R * tau / (R + sqrt((R - tau) * (R + tau)));
    }
    return 1;
}

wr_status wr_tft_tau_onset(double r_out, double *tau)
{
    WR_TRY(wr_check_ptr(tau, "wr_tft_tau_onset", "tau"));
    if (isnan(r_out) || !(r_out > 1.0))
        return wr_fail(WR_EINVAL, "wr_tft_tau_onset: R_out/R_in = %g must be "
                       "> 1 (or +inf)", r_out);
    *tau = tau_onset(r_out);
    return WR_OK;
}

wr_status wr_tft_extent(const wr_params *p, double *L)
{
    WR_TRY(wr_check_ptr(L, "wr_tft_extent", "L"));
    WR_TRY(wr_params_validate(p));
    if (!extent(p, L))
        return wr_fail(WR_EDOMAIN, "wr_tft_extent: tau = %g <= %g: the TFT "
                       "state has no wrinkled zone", p->tau,
                       tau_onset(p->r_out));
    return WR_OK;
}

wr_status wr_tft_extent_residual(const wr_params *p, double s, double *L)
{
    static const char *f = "wr_tft_extent_residual";
    WR_TRY(wr_check_ptr(L, f, "L"));
    WR_TRY(wr_params_validate(p));
    if (!isfinite(s))
        return wr_fail(WR_EINVAL, "%s: s = %g must be finite (negative: "
                       "2 sqrt(Bo eps))", f, s);
    if (s < 0)
        s = 2.0 * sqrt(p->bo * p->eps);
    const double R = p->r_out, q = 2.0 * (1.0 / p->tau + s) / (1.0 + s);
    double l;
    if (isinf(R) || R > 1e150) {
        l = 1.0 / q;
    } else {
        double x = 2.0 / (q * R);
        if (x > 1.0)
            return wr_fail(WR_EDOMAIN, "%s: tau = %g, s = %g, R_out = %g: no "
                           "planar equilibrium (q R_out = %g < 2)", f, p->tau,
                           s, R, q * R);
        l = 2.0 / (q * (1.0 + sqrt((1.0 - x) * (1.0 + x))));
    }
    if (!(l > 1.0))
        return wr_fail(WR_EDOMAIN, "%s: tau = %g, s = %g: no wrinkled zone "
                       "(L = %.17g <= 1)", f, p->tau, s, l);
    if (!(1.0 - s * (l - 1.0) > 0.0))
        return wr_fail(WR_EDOMAIN, "%s: s = %g too large: sigma_rr(L = %g) "
                       "<= 0", f, s, l);
    *L = l;
    return WR_OK;
}

wr_status wr_tft_tau_from_extent(double L, double r_out, double *tau)
{
    static const char *f = "wr_tft_tau_from_extent";
    WR_TRY(wr_check_ptr(tau, f, "tau"));
    WR_TRY(wr_check_finite(L, f, "L"));
    if (isnan(r_out) || !(r_out > 1.0))
        return wr_fail(WR_EINVAL, "%s: R_out/R_in = %g must be > 1 (or +inf)",
                       f, r_out);
    if (!(L > 1.0))
        return wr_fail(WR_EDOMAIN, "%s: wrinkle extent L = %g must exceed "
                       "R_in = 1", f, L);
    if (L > r_out)
        return wr_fail(WR_EDOMAIN, "%s: wrinkle extent L = %g exceeds "
                       "R_out/R_in = %g", f, L, r_out);
    double t;
    if (isinf(r_out))
        t = 2.0 * L;
    else if (r_out > 1e150) /* scaled by R^2, which would overflow */
        t = 2.0 * L / ((L / r_out) * (L / r_out) + 1.0);
    else
        t = 2.0 * L * r_out * r_out / (L * L + r_out * r_out);
    WR_TRY(wr_check_result(&t, 1, f, "tau"));
    *tau = t;
    return WR_OK;
}

wr_status wr_tft_threshold(const wr_params *p, double *tau_w)
{
    WR_TRY(wr_check_ptr(tau_w, "wr_tft_threshold", "tau_w"));
    WR_TRY(wr_params_validate(p));
    double t = 2.0 + 4.0 * sqrt(p->bo * p->eps);
    WR_TRY(wr_check_result(&t, 1, "wr_tft_threshold", "tau_w"));
    *tau_w = t;
    return WR_OK;
}

/* Every field finite (extreme parameters can overflow u_r or Phi^2). */
static wr_status check_point(const wr_tft_point *o, const char *f, double r)
{
    double v[5] = {o->sigma_rr, o->sigma_tt, o->u_r, o->phi2, o->dphi2_dr};
    for (int i = 0; i < 5; i++)
        if (!isfinite(v[i]))
            return wr_fail(WR_ENUMERIC, "%s: a TFT field at r = %g is not "
                           "finite: the parameters are outside the "
                           "floating-point range of the formulas", f, r);
    return WR_OK;
}

static wr_status check_radius(const wr_params *p, double r, const char *f)
{
    WR_TRY(wr_check_finite(r, f, "r"));
    if (r < 1.0 || r > p->r_out)
        return wr_fail(WR_EDOMAIN, "%s: radius r = %g outside the sheet "
                       "[1, %g]", f, r, p->r_out);
    return WR_OK;
}

/* Lamé constants A, C of the exact finite annulus. */
static void lame_constants(const wr_params *p, double *A, double *C)
{
    double R = p->r_out;
    double c = 1.0 - 1.0 / p->tau;
    *C = isinf(R) ? c : c / (1.0 - 1.0 / (R * R));
    *A = 1.0 - *C;
}

static void lame_point(const wr_params *p, double r, wr_lame_point *o)
{
    double A, C;
    lame_constants(p, &A, &C);
    o->sigma_rr = A + C / (r * r);
    o->sigma_tt = A - C / (r * r);
    o->u_r = r * (o->sigma_tt - p->nu * o->sigma_rr) / p->stretch;
}

static void tft_point(const wr_params *p, double L, int wrinkled, double r,
                      wr_tft_point *o)
{
    double Y = p->stretch;
    if (wrinkled && r <= L) {
        double lg = log(L / r);
        o->zone = WR_ZONE_WRINKLED;
        o->sigma_rr = 1.0 / r;
        o->sigma_tt = 0.0;
        o->u_r = (-lg - p->nu) / Y;
        o->phi2 = lg / (Y * r);
        o->dphi2_dr = -(lg + 1.0) / (Y * r * r);
        return;
    }
    o->zone = WR_ZONE_FLAT;
    o->phi2 = 0.0;
    o->dphi2_dr = 0.0;
    if (wrinkled) {
        double A = 1.0 / (2.0 * L), C = L / 2.0;
        o->sigma_rr = A + C / (r * r);
        o->sigma_tt = A - C / (r * r);
        o->u_r = r * (o->sigma_tt - p->nu * o->sigma_rr) / Y;
    } else {
        wr_lame_point lp;
        lame_point(p, r, &lp);
        o->sigma_rr = lp.sigma_rr;
        o->sigma_tt = lp.sigma_tt;
        o->u_r = lp.u_r;
    }
}

wr_status wr_tft_eval(const wr_params *p, double r, wr_tft_point *out)
{
    static const char *f = "wr_tft_eval";
    double L;
    WR_TRY(wr_check_ptr(out, f, "out"));
    WR_TRY(wr_params_validate(p));
    WR_TRY(check_radius(p, r, f));
    int w = extent(p, &L);
    wr_tft_point o;
    tft_point(p, L, w, r, &o);
    WR_TRY(check_point(&o, f, r));
    *out = o;
    return WR_OK;
}

wr_status wr_tft_eval_array(const wr_params *p, size_t n, const double *r,
                            int *zone, double *sigma_rr, double *sigma_tt,
                            double *u_r, double *phi2, double *dphi2_dr)
{
    static const char *f = "wr_tft_eval_array";
    double L;
    WR_TRY(wr_params_validate(p));
    if (n > 0)
        WR_TRY(wr_check_ptr(r, f, "r"));
    for (size_t i = 0; i < n; i++)
        WR_TRY(check_radius(p, r[i], f));
    int w = extent(p, &L);
    for (size_t i = 0; i < n; i++) {
        wr_tft_point o;
        tft_point(p, L, w, r[i], &o);
        WR_TRY(check_point(&o, f, r[i]));
    }
    for (size_t i = 0; i < n; i++) {
        wr_tft_point o;
        tft_point(p, L, w, r[i], &o);
        if (zone) zone[i] = (int)o.zone;
        if (sigma_rr) sigma_rr[i] = o.sigma_rr;
        if (sigma_tt) sigma_tt[i] = o.sigma_tt;
        if (u_r) u_r[i] = o.u_r;
        if (phi2) phi2[i] = o.phi2;
        if (dphi2_dr) dphi2_dr[i] = o.dphi2_dr;
    }
    return WR_OK;
}

wr_status wr_lame_eval(const wr_params *p, double r, wr_lame_point *out)
{
    WR_TRY(wr_check_ptr(out, "wr_lame_eval", "out"));
    WR_TRY(wr_params_validate(p));
    WR_TRY(check_radius(p, r, "wr_lame_eval"));
    wr_lame_point o;
    lame_point(p, r, &o);
    double v[3] = {o.sigma_rr, o.sigma_tt, o.u_r};
    WR_TRY(wr_check_result(v, 3, "wr_lame_eval", "a Lame field"));
    *out = o;
    return WR_OK;
}

wr_status wr_lame_eval_array(const wr_params *p, size_t n, const double *r,
                             double *sigma_rr, double *sigma_tt, double *u_r)
{
    static const char *f = "wr_lame_eval_array";
    WR_TRY(wr_params_validate(p));
    if (n > 0)
        WR_TRY(wr_check_ptr(r, f, "r"));
    for (size_t i = 0; i < n; i++) {
        wr_lame_point o;
        WR_TRY(check_radius(p, r[i], f));
        lame_point(p, r[i], &o);
        double v[3] = {o.sigma_rr, o.sigma_tt, o.u_r};
        WR_TRY(wr_check_result(v, 3, f, "a Lame field"));
    }
    for (size_t i = 0; i < n; i++) {
        wr_lame_point o;
        lame_point(p, r[i], &o);
        if (sigma_rr) sigma_rr[i] = o.sigma_rr;
        if (sigma_tt) sigma_tt[i] = o.sigma_tt;
        if (u_r) u_r[i] = o.u_r;
    }
    return WR_OK;
}

/* ---- energies ------------------------------------------------------------ */

/* Plane-stress strain energy density from stresses, times 2 pi r. */
struct dens_ctx {
    const wr_params *p;
    double L;
    int wrinkled;
    int lame; /* 1: Lamé state; 0: TFT state */
};

static double ring_density(double r, void *vp)
{
    const struct dens_ctx *c = vp;
    double srr, stt;
    if (c->lame) {
        wr_lame_point o;
        lame_point(c->p, r, &o);
        srr = o.sigma_rr;
        stt = o.sigma_tt;
    } else {
        wr_tft_point o;
        tft_point(c->p, c->L, c->wrinkled, r, &o);
        srr = o.sigma_rr;
        stt = o.sigma_tt;
    }
    double nu = c->p->nu;
    return 2.0 * M_PI * r * (srr * srr + stt * stt - 2.0 * nu * srr * stt) /
           (2.0 * c->p->stretch);
}

/* Integral of ring_density over [a, b] in the variable s = ln r with
 * Gauss-Legendre panels, doubled until two successive estimates agree to
 * 1e-14 relative.  The integrands are smooth (rational in r), so this
 * converges quickly; fixed rules never invoke GSL's error handler. */
static wr_status integrate(struct dens_ctx *c, double a, double b, double *out)
{
    double sa = log(a), sb = log(b), prev = NAN;
    if (b <= a) {
        *out = 0.0;
        return WR_OK;
    }
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(32);
    if (!t)
        return wr_fail(WR_ENOMEM, "energy quadrature: table allocation failed");
    for (int panels = 1; panels <= 4096; panels *= 2) {
        double sum = 0.0, h = (sb - sa) / panels;
        for (int k = 0; k < panels; k++) {
            double s0 = sa + k * h;
            for (size_t i = 0; i < 32; i++) {
                double x, w;
                gsl_integration_glfixed_point(s0, s0 + h, i, &x, &w, t);
                double r = exp(x);
                sum += w * r * ring_density(r, c);
            }
        }
        if (panels > 1 && fabs(sum - prev) <= 1e-14 * fabs(sum)) {
            gsl_integration_glfixed_table_free(t);
            *out = sum;
            return WR_OK;
        }
        prev = sum;
    }
    gsl_integration_glfixed_table_free(t);
    *out = prev;
    return WR_OK;
}

wr_status wr_tft_energy_eq6(const wr_params *p, double *u)
{
    WR_TRY(wr_check_ptr(u, "wr_tft_energy_eq6", "u"));
    WR_TRY(wr_params_validate(p));
    if (!(p->tau >= 2.0))
        return wr_fail(WR_EDOMAIN, "wr_tft_energy_eq6: tau = %g < 2: Eq. 6 "
                       "describes a wrinkled state", p->tau);
    double v = -M_PI / p->stretch * (log(p->tau / 2.0) + p->nu - 0.5);
    WR_TRY(wr_check_result(&v, 1, "wr_tft_energy_eq6", "U_dom (Eq. 6)"));
    *u = v;
    return WR_OK;
}

static wr_status energies(const wr_params *p, wr_tft_energies *out);

wr_status wr_tft_energies_eval(const wr_params *p, wr_tft_energies *out)
{
    static const char *f = "wr_tft_energies_eval";
    wr_tft_energies e;
    WR_TRY(wr_check_ptr(out, f, "out"));
    WR_TRY(wr_params_validate(p));
    if (isinf(p->r_out))
        return wr_fail(WR_EDOMAIN, "%s: energies relative to the stress-free "
                       "state diverge for R_out = inf; use wr_tft_energy_eq6",
                       f);
    WR_TRY(energies(p, &e));
    double v[5] = {e.u_lame, e.u_dom, e.u_lame_exact, e.u_dom_exact,
                   e.u_dom_eq6};
    WR_TRY(wr_check_result(v, 5, f, "an energy"));
    *out = e;
    return WR_OK;
}

/* The energies of valid p with finite R_out (formulas in tft.h). */
static wr_status energies(const wr_params *p, wr_tft_energies *out)
{
    double tau = p->tau, nu = p->nu, R = p->r_out, Y = p->stretch, L;
    double R2t2 = R * R / (tau * tau);
    int w = extent(p, &L);

    out->u_lame = -M_PI / Y * ((1.0 + nu) - 4.0 / tau + 2.0 / (tau * tau) +
                               (1.0 - nu) * R2t2);
    /* Lamé state: strain energy minus work of the dead loads. */
    struct dens_ctx c = {p, L, w, 1};
    double U;
    WR_TRY(integrate(&c, 1.0, R, &U));
    wr_lame_point in, outer;
    lame_point(p, 1.0, &in);
    lame_point(p, R, &outer);
    out->u_lame_exact = U - 2.0 * M_PI * (-in.u_r + R * outer.u_r / tau);

    if (!w) {
        out->u_dom = out->u_lame;
        out->u_dom_exact = out->u_lame_exact;
        out->u_dom_eq6 = tau >= 2.0 ? -M_PI / Y * (log(tau / 2.0) + nu - 0.5)
                                    : out->u_lame;
        return WR_OK;
    }
    out->u_dom = -M_PI / Y * (log(tau / 2.0) + nu - 0.5 + (1.0 - nu) * R2t2);
    out->u_dom_eq6 = -M_PI / Y * (log(tau / 2.0) + nu - 0.5);
    c.lame = 0;
    double U1, U2;
    WR_TRY(integrate(&c, 1.0, L, &U1));
    WR_TRY(integrate(&c, L, R, &U2));
    wr_tft_point t_in, t_out;
    tft_point(p, L, w, 1.0, &t_in);
    tft_point(p, L, w, R, &t_out);
    out->u_dom_exact =
        U1 + U2 - 2.0 * M_PI * (-t_in.u_r + R * t_out.u_r / tau);
    return WR_OK;
}
