/* Derived scales and predictions (docs/theory.md Sec. 3; paper Eqs. 3, 9, 11,
 * 14, 17, 18; SI Sec. 1B, S9, pure states after S24).  See scales.h. */
#include "internal.h"

wr_status wr_lambda_bar(const wr_params *p, double *lambda)
{
    WR_TRY(wr_check_ptr(lambda, "wr_lambda_bar", "lambda"));
    WR_TRY(wr_params_validate(p));
    double l = 2.0 * M_PI * pow(p->eps / p->bo, 0.25);
    WR_TRY(wr_check_result(&l, 1, "wr_lambda_bar", "lambda_bar"));
    *lambda = l;
    return WR_OK;
}

static wr_status check_r(const wr_params *p, double r, const char *f)
{
    WR_TRY(wr_check_finite(r, f, "r"));
    if (r < 1.0 || r > p->r_out)
        return wr_fail(WR_EDOMAIN, "%s: radius r = %g outside the sheet "
                       "[1, %g]", f, r, p->r_out);
    return WR_OK;
}

wr_status wr_m_bar(const wr_params *p, double r, double *m)
{
    WR_TRY(wr_check_ptr(m, "wr_m_bar", "m"));
    WR_TRY(wr_params_validate(p));
    WR_TRY(check_r(p, r, "wr_m_bar"));
    double v = r * pow(p->bo / p->eps, 0.25);
    WR_TRY(wr_check_result(&v, 1, "wr_m_bar", "m_bar"));
    *m = v;
    return WR_OK;
}

wr_status wr_residual_hoop(const wr_params *p, double r, double m,
                           double *sigma_tt)
{
    static const char *f = "wr_residual_hoop";
    WR_TRY(wr_check_ptr(sigma_tt, f, "sigma_tt"));
    WR_TRY(wr_params_validate(p));
    WR_TRY(check_r(p, r, f));
    WR_TRY(wr_check_positive(m, f, "wrinkle number m"));
    double k = m / r;
    double s = -(p->eps * k * k + p->bo / (k * k));
    WR_TRY(wr_check_result(&s, 1, f, "sigma_tt"));
    *sigma_tt = s;
    return WR_OK;
}

wr_status wr_bond_local(const wr_params *p, double r_a, double *bo_a)
{
    wr_tft_point t;
    WR_TRY(wr_check_ptr(bo_a, "wr_bond_local", "bo_a"));
    WR_TRY(wr_tft_eval(p, r_a, &t));
    double b = p->bo * r_a * r_a / t.sigma_rr;
    WR_TRY(wr_check_result(&b, 1, "wr_bond_local", "Bo_a"));
    *bo_a = b;
    return WR_OK;
}

wr_status wr_ell_bc(const wr_params *p, double r_a, double *ell)
{
    wr_tft_point t;
    WR_TRY(wr_check_ptr(ell, "wr_ell_bc", "ell"));
    WR_TRY(wr_tft_eval(p, r_a, &t));
    double e = sqrt(p->eps / t.sigma_rr);
    WR_TRY(wr_check_result(&e, 1, "wr_ell_bc", "ell_BC"));
    *ell = e;
    return WR_OK;
}

/* Phi'/Phi in the wrinkled zone; L computed by the caller. */
static wr_status dlogphi(const wr_params *p, double r, const char *f,
                         double *out)
{
    double L;
    WR_TRY(wr_params_validate(p));
    WR_TRY(check_r(p, r, f));
    if (wr_tft_extent(p, &L) != WR_OK)
        return wr_fail(WR_EDOMAIN, "%s: tau = %g: no wrinkled zone", f, p->tau);
    if (!(r < L))
        return wr_fail(WR_EDOMAIN, "%s: r = %g is not inside the wrinkled "
                       "zone [1, L = %g)", f, r, L);
    double g = -(1.0 + 1.0 / log(L / r)) / (2.0 * r);
    WR_TRY(wr_check_result(&g, 1, f, "Phi'/Phi"));
    *out = g;
    return WR_OK;
}

wr_status wr_dlogphi(const wr_params *p, double r_a, double *out)
{
    WR_TRY(wr_check_ptr(out, "wr_dlogphi", "dlogphi"));
    return dlogphi(p, r_a, "wr_dlogphi", out);
}

wr_status wr_ell_bend(const wr_params *p, double r_a, double *ell)
{
    double g;
    WR_TRY(wr_check_ptr(ell, "wr_ell_bend", "ell"));
    WR_TRY(dlogphi(p, r_a, "wr_ell_bend", &g));
    double e = 1.0 / (1.0 / r_a + fabs(g));
    WR_TRY(wr_check_result(&e, 1, "wr_ell_bend", "ell_bend"));
    *ell = e;
    return WR_OK;
}

wr_status wr_ell_par(const wr_params *p, double r_a, double *ell_par)
{
    double lb, bc, bend;
    WR_TRY(wr_check_ptr(ell_par, "wr_ell_par", "ell_par"));
    WR_TRY(wr_ell_bend(p, r_a, &bend));
    WR_TRY(wr_ell_bc(p, r_a, &bc));
    WR_TRY(wr_lambda_bar(p, &lb));
    double e = 4.0 * M_PI * M_PI * bc * bend / lb;
    WR_TRY(wr_check_result(&e, 1, "wr_ell_par", "ell_par"));
    *ell_par = e;
    return WR_OK;
}

wr_status wr_ell_par_over_lambda(const wr_params *p, double r_a, double *ratio)
{
    double e, lb;
    WR_TRY(wr_check_ptr(ratio, "wr_ell_par_over_lambda", "ratio"));
    WR_TRY(wr_ell_par(p, r_a, &e));
    WR_TRY(wr_lambda_bar(p, &lb));
    double q = e / lb;
    WR_TRY(wr_check_result(&q, 1, "wr_ell_par_over_lambda", "ell_par/lambda"));
    *ratio = q;
    return WR_OK;
}

wr_status wr_ell_par_covariant(double B, double K, double sigma,
                               double curvature, double dlogphi_perp,
                               double *ell_par)
{
    static const char *f = "wr_ell_par_covariant";
    WR_TRY(wr_check_ptr(ell_par, f, "ell_par"));
    WR_TRY(wr_check_positive(B, f, "B"));
    WR_TRY(wr_check_positive(K, f, "K"));
    WR_TRY(wr_check_positive(sigma, f, "sigma"));
    WR_TRY(wr_check_finite(curvature, f, "curvature"));
    WR_TRY(wr_check_finite(dlogphi_perp, f, "dlogphi_perp"));
    if (curvature < 0)
        return wr_fail(WR_EINVAL, "%s: curvature |curl n| = %g must be >= 0",
                       f, curvature);
    double inv_bend = curvature + fabs(dlogphi_perp);
    if (!(inv_bend > 0))
        return wr_fail(WR_EDOMAIN, "%s: curvature + |dlogphi| = 0: ell_bend "
                       "is infinite", f);
    double lb = 2.0 * M_PI * pow(B / K, 0.25);
    double e = 4.0 * M_PI * M_PI * sqrt(B / sigma) / inv_bend / lb;
    WR_TRY(wr_check_result(&e, 1, f, "ell_par"));
    *ell_par = e;
    return WR_OK;
}

wr_status wr_pure_state_params(const wr_params *p, double r_a, double m_a,
                               wr_pure_state *out)
{
    static const char *f = "wr_pure_state_params";
    double g, L;
    WR_TRY(wr_check_ptr(out, f, "out"));
    WR_TRY(wr_check_positive(m_a, f, "carrier m_a"));
    WR_TRY(dlogphi(p, r_a, f, &g));
    WR_TRY(wr_tft_extent(p, &L));
    double srr = 1.0 / r_a;
    double stt = 2.0 * sqrt(p->eps * p->bo);
    double phi = sqrt(log(L / r_a) / (p->stretch * r_a));
    wr_pure_state s;
    s.sigma_rr = srr;
    s.sigma_tt_abs = stt;
    s.c = sqrt(8.0) * (r_a / m_a) * phi;
    s.d = 0.5 * (1.0 / r_a + fabs(g)) * sqrt(srr / stt);
    s.kappa = sqrt(4.0 * stt / srr) * s.d;
    s.half_period = M_PI / s.d;
    double v[6] = {s.c, s.d, s.kappa, s.half_period, s.sigma_rr,
                   s.sigma_tt_abs};
    WR_TRY(wr_check_result(v, 6, f, "pure-state coefficient"));
    *out = s;
    return WR_OK;
}

wr_status wr_pure_state_value(const wr_pure_state *s, double r_a, int sign,
                              double r, double theta, double *psi)
{
    static const char *f = "wr_pure_state_value";
    WR_TRY(wr_check_ptr(s, f, "state"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    WR_TRY(wr_check_positive(r_a, f, "r_a"));
    WR_TRY(wr_check_positive(r, f, "r"));
    WR_TRY(wr_check_finite(theta, f, "theta"));
    if (sign != 1 && sign != -1)
        return wr_fail(WR_EINVAL, "%s: sign = %d must be +1 or -1", f, sign);
    if (!isfinite(s->c) || !isfinite(s->d) || !isfinite(s->kappa))
        return wr_fail(WR_EINVAL, "%s: state has non-finite coefficients", f);
    double v = s->c * exp(sign * s->kappa * (r - r_a)) * cos(s->d * r_a * theta);
    WR_TRY(wr_check_result(&v, 1, f, "psi"));
    *psi = v;
    return WR_OK;
}

wr_status wr_k_eff(const wr_params *p, double r, double *k_eff,
                   double *lambda_eff)
{
    double g;
    WR_TRY(dlogphi(p, r, "wr_k_eff", &g));
    double k = p->bo + (1.0 / r) * g * g;
    double l = 2.0 * M_PI * pow(p->eps / k, 0.25);
    WR_TRY(wr_check_result(&k, 1, "wr_k_eff", "K_eff"));
    WR_TRY(wr_check_result(&l, 1, "wr_k_eff", "lambda_eff"));
    if (k_eff) *k_eff = k;
    if (lambda_eff) *lambda_eff = l;
    return WR_OK;
}

wr_status wr_bo_critical(double tau, double prefactor, double exponent,
                         double *bo_c)
{
    static const char *f = "wr_bo_critical";
    WR_TRY(wr_check_ptr(bo_c, f, "bo_c"));
    WR_TRY(wr_check_finite(tau, f, "tau"));
    WR_TRY(wr_check_positive(prefactor, f, "prefactor"));
    WR_TRY(wr_check_finite(exponent, f, "exponent"));
    if (!(tau > 2.0))
        return wr_fail(WR_EDOMAIN, "%s: tau = %g must exceed 2", f, tau);
    double b = prefactor * pow(tau - 2.0, exponent);
    WR_TRY(wr_check_result(&b, 1, f, "Bo_c"));
    *bo_c = b;
    return WR_OK;
}

#define WR_ARRAY_WRAPPER(name, scalar)                                     \
    wr_status name(const wr_params *p, size_t n, const double *r,          \
                   double *out)                                            \
    {                                                                      \
        if (n > 0) {                                                       \
            WR_TRY(wr_check_ptr(r, #name, "r"));                           \
            WR_TRY(wr_check_ptr(out, #name, "out"));                       \
        }                                                                  \
        for (size_t i = 0; i < n; i++)                                     \
            WR_TRY(scalar(p, r[i], &out[i]));                              \
        return WR_OK;                                                      \
    }

WR_ARRAY_WRAPPER(wr_m_bar_array, wr_m_bar)
WR_ARRAY_WRAPPER(wr_ell_par_array, wr_ell_par)
WR_ARRAY_WRAPPER(wr_ell_par_over_lambda_array, wr_ell_par_over_lambda)
WR_ARRAY_WRAPPER(wr_bond_local_array, wr_bond_local)

/* Smallest 2^a 3^b >= n. */
static size_t fft_size(size_t n)
{
    size_t best = (size_t)-1;
    for (size_t p2 = 1; p2 < 4 * n + 8; p2 *= 2)
        for (size_t q = p2; q < 4 * n + 8; q *= 3)
            if (q >= n && q < best)
                best = q;
    return best;
}

wr_status wr_relax_resolution(const wr_params *p, double r_fine,
                              double fine_fraction, size_t *nr,
                              size_t *ntheta)
{
    static const char *f = "wr_relax_resolution";
    double L, lb, mb;
    WR_TRY(wr_check_ptr(nr, f, "nr"));
    WR_TRY(wr_check_ptr(ntheta, f, "ntheta"));
    WR_TRY(wr_params_validate(p));
    if (!isfinite(p->r_out))
        return wr_fail(WR_EINVAL, "%s: the relaxer needs a finite R_out", f);
    WR_TRY(wr_check_finite(r_fine, f, "r_fine"));
    if (!(fine_fraction > 0.0 && fine_fraction <= 1.0))
        return wr_fail(WR_EINVAL, "%s: fine_fraction = %g outside (0, 1]", f,
                       fine_fraction);
    int wrinkled = wr_tft_extent(p, &L) == WR_OK;
    double rf = r_fine > 0.0 ? r_fine
                             : (wrinkled ? fmin(p->r_out, 1.25 * L) : p->r_out);
    if (!(rf > 1.0 && rf <= p->r_out))
        return wr_fail(WR_EINVAL, "%s: r_fine = %g outside (1, R_out = %g]", f,
                       rf, p->r_out);
    WR_TRY(wr_lambda_bar(p, &lb));
    WR_TRY(wr_m_bar(p, wrinkled ? L : 1.0, &mb));
    double cells = ceil((rf - 1.0) / fmin(lb / 8.0, 0.02));
    if (rf < p->r_out)
        cells = ceil(cells / fine_fraction);
    double want_nt = fmax(64.0, ceil(4.0 * mb));
    if (!(cells < 1e9 && want_nt < 1e9))
        return wr_fail(WR_EDOMAIN, "%s: the automatic grid (%g radii, %g "
                       "angles) is too large; give nr and ntheta", f,
                       cells + 1.0, want_nt);
    *nr = (size_t)fmax(16.0, cells + 1.0);
    *ntheta = fft_size((size_t)want_nt);
    return WR_OK;
}

wr_status wr_relax_resolution_level(size_t nr, size_t ntheta, unsigned level,
                                    size_t *nr_level, size_t *ntheta_level)
{
    static const char *f = "wr_relax_resolution_level";
    WR_TRY(wr_check_ptr(nr_level, f, "nr_level"));
    WR_TRY(wr_check_ptr(ntheta_level, f, "ntheta_level"));
    if (nr < 8 || ntheta < 4 || level > 20)
        return wr_fail(WR_EINVAL, "%s: grid %zu x %zu, level %u (need nr >= 8, "
                       "ntheta >= 4, level <= 20)", f, nr, ntheta, level);
    const size_t d = (size_t)1 << level;
    const size_t n = (nr - 1) / d + 1, t = fft_size(ntheta / d);
    if (n < 8 || t < 4)
        return wr_fail(WR_EDOMAIN, "%s: level %u of %zu x %zu is %zu x %zu, "
                       "below the relaxer's 8 x 4", f, level, nr, ntheta, n, t);
    *nr_level = n;
    *ntheta_level = t;
    return WR_OK;
}
