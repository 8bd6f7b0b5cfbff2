/* Parameters of the Lamé set-up (physics.md Sec. 1, paper Eq. 1): defaults,
 * validation and conversion from dimensional (SI) input. */
#include "internal.h"

wr_status wr_params_default(wr_params *p)
{
    WR_TRY(wr_check_ptr(p, "wr_params_default", "p"));
    p->tau = 6.0;
    p->bo = 27.0;
    p->eps = 1e-4 / 27.0;
    p->stretch = 1e4;
    p->r_out = INFINITY;
    p->nu = 0.3;
    return WR_OK;
}

wr_status wr_params_validate(const wr_params *p)
{
    static const char *f = "wr_params_validate";
    WR_TRY(wr_check_ptr(p, f, "params"));
    WR_TRY(wr_check_positive(p->tau, f, "tau"));
    WR_TRY(wr_check_positive(p->bo, f, "Bo"));
    WR_TRY(wr_check_positive(p->eps, f, "eps"));
    WR_TRY(wr_check_positive(p->stretch, f, "Y/gamma_in (stretch)"));
    WR_TRY(wr_check_finite(p->nu, f, "nu"));
    if (!(p->nu > -1.0 && p->nu <= 0.5))
        return wr_fail(WR_EINVAL, "%s: Poisson ratio nu = %g outside (-1, 0.5]",
                       f, p->nu);
    if (isnan(p->r_out) || p->r_out == -INFINITY)
        return wr_fail(WR_EINVAL, "%s: R_out/R_in = %g is not a number or +inf",
                       f, p->r_out);
    if (!(p->r_out > 1.0))
        return wr_fail(WR_EINVAL, "%s: R_out/R_in = %g must be > 1", f,
                       p->r_out);
    if (p->tau > p->r_out)
        return wr_fail(WR_EDOMAIN,
                       "%s: tau = %g > R_out/R_in = %g: no planar equilibrium",
                       f, p->tau, p->r_out);
    return WR_OK;
}

wr_status wr_params_from_dimensional(const wr_dimensional *d, wr_params *out)
{
    static const char *f = "wr_params_from_dimensional";
    WR_TRY(wr_check_ptr(d, f, "d"));
    WR_TRY(wr_check_ptr(out, f, "out"));
    WR_TRY(wr_check_positive(d->thickness, f, "thickness"));
    WR_TRY(wr_check_positive(d->young, f, "Young's modulus"));
    WR_TRY(wr_check_positive(d->gamma_out, f, "gamma_out"));
    WR_TRY(wr_check_positive(d->rho_g, f, "rho_g"));
    WR_TRY(wr_check_positive(d->r_in, f, "R_in"));
    WR_TRY(wr_check_finite(d->poisson, f, "Poisson ratio"));
    if (!(d->poisson > -1.0 && d->poisson < 1.0))
        return wr_fail(WR_EINVAL, "%s: Poisson ratio %g outside (-1, 1)", f,
                       d->poisson);
    if (isnan(d->r_out) || !(d->r_out > d->r_in))
        return wr_fail(WR_EINVAL, "%s: R_out = %g must exceed R_in = %g", f,
                       d->r_out, d->r_in);
    if (isnan(d->tau) || isnan(d->gamma_in) || isinf(d->tau) ||
        isinf(d->gamma_in) || d->tau < 0 || d->gamma_in < 0)
        return wr_fail(WR_EINVAL, "%s: tau = %g and gamma_in = %g must be "
                       "finite and >= 0", f, d->tau, d->gamma_in);
    if ((d->tau > 0) == (d->gamma_in > 0))
        return wr_fail(WR_EINVAL, "%s: give exactly one of tau (%g) and "
                       "gamma_in (%g); set the other to 0", f, d->tau,
                       d->gamma_in);
    double gin = d->tau > 0 ? d->tau * d->gamma_out : d->gamma_in;
    double nu = d->poisson;
    double Y = d->young * d->thickness;
    double B = d->young * pow(d->thickness, 3) / (12.0 * (1.0 - nu * nu));
    out->tau = gin / d->gamma_out;
    out->eps = B / (gin * d->r_in * d->r_in);
    out->bo = d->rho_g * d->r_in * d->r_in / gin;
    out->stretch = Y / gin;
    out->r_out = d->r_out / d->r_in;
    out->nu = nu;
    return wr_params_validate(out);
}

wr_status wr_units_from_dimensional(const wr_dimensional *d, wr_units *out)
{
    wr_params p;
    WR_TRY(wr_check_ptr(out, "wr_units_from_dimensional", "out"));
    WR_TRY(wr_params_from_dimensional(d, &p));
    double gin = d->tau > 0 ? d->tau * d->gamma_out : d->gamma_in;
    out->length = d->r_in;
    out->tension = gin;
    out->energy = gin * d->r_in * d->r_in;
    out->bending = p.eps * out->energy;
    out->stretching = p.stretch * gin;
    return WR_OK;
}
