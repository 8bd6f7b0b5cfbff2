/* Parameters of the Lamé set-up (docs/theory.md Sec. 1, paper Eq. 1): defaults,
 * validation, plausibility warnings and conversion from dimensional (SI)
 * input. */
#include <stdio.h>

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
    /* B/Y = t^2 / (12 (1 - nu^2)), so eps/stretch = that over R_in^2. */
    double t = sqrt(12.0 * (1.0 - p->nu * p->nu) * p->eps / p->stretch);
    if (!(t < 1.0))
        return wr_fail(WR_EDOMAIN,
                       "%s: eps = %g and Y/gamma_in = %g make the sheet %g "
                       "times as thick as its inner radius (t/R_in = sqrt(12 "
                       "(1 - nu^2) eps / stretch)): not a thin sheet",
                       f, p->eps, p->stretch, t);
    return WR_OK;
}

static void warn(wr_warnings *w, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void warn(wr_warnings *w, const char *fmt, ...)
{
    if (w->count >= WR_MAX_WARNINGS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->message[w->count++], sizeof w->message[0], fmt, ap);
    va_end(ap);
}

wr_status wr_params_warnings(const wr_params *p, wr_warnings *w)
{
    WR_TRY(wr_check_ptr(w, "wr_params_warnings", "w"));
    w->count = 0;
    WR_TRY(wr_params_validate(p));
    if (p->eps > 1e-2)
        warn(w, "eps = %g > 1e-2 (bendability 1/eps = %g; the paper has "
             "5e4 < 1/eps < 3e7): not far from threshold", p->eps,
             1.0 / p->eps);
    if (p->stretch < 10.0)
        warn(w, "Y/gamma_in = %g < 10 (the paper has gamma_in/Y < 0.01): "
             "the sheet is not nearly inextensible", p->stretch);
    double lb = 2.0 * M_PI * pow(p->eps / p->bo, 0.25);
    if (lb > 1.0)
        warn(w, "lambda_bar = %g R_in > R_in: the favoured wavelength 2 pi "
             "(eps/Bo)^(1/4) exceeds the inner radius", lb);
    if (p->bo < 1e-3 || p->bo > 1e5)
        warn(w, "Bo = %g is far outside the paper's 0.07 < Bo < 333", p->bo);
    if (p->tau > 100.0)
        warn(w, "tau = %g is far above the paper's tau <= 10", p->tau);
    return WR_OK;
}

/* One SI value against its plausible range. */
static void warn_range(wr_warnings *w, const char *what, double v, double lo,
                       double hi, const char *unit, const char *paper,
                       const char *hint)
{
    if (isfinite(v) && (v < lo || v > hi))
        warn(w, "%s = %g %s is outside [%g, %g] %s (%s)%s%s", what, v, unit,
             lo, hi, unit, paper, hint ? ": " : "", hint ? hint : "");
}

wr_status wr_dimensional_warnings(const wr_dimensional *d, wr_warnings *w)
{
    wr_params p;
    wr_warnings pw;
    WR_TRY(wr_check_ptr(w, "wr_dimensional_warnings", "w"));
    w->count = 0;
    WR_TRY(wr_params_from_dimensional(d, &p));
    warn_range(w, "thickness", d->thickness, 1e-9, 1e-3, "m",
               "the paper: 60-308 nm", d->thickness > 1e-3 ? "given in nm "
               "or um? SI input is in metres" : NULL);
    warn_range(w, "R_in", d->r_in, 1e-6, 1.0, "m", "the paper: 1.4-4.3 mm",
               d->r_in > 1.0 ? "given in mm? SI input is in metres" : NULL);
    warn_range(w, "R_out", d->r_out, 1e-6, 1.0, "m", "the paper: 6.9-44 mm",
               d->r_out > 1.0 ? "given in mm? SI input is in metres" : NULL);
    warn_range(w, "Young's modulus", d->young, 1e5, 1e12, "Pa",
               "polystyrene: 3.4e9 Pa", d->young < 1e5 ? "given in GPa or "
               "MPa? SI input is in Pa" : NULL);
    warn_range(w, "gamma_out", d->gamma_out, 1e-4, 1.0, "N/m",
               "water: 0.072 N/m", d->gamma_out > 1.0 ? "given in mN/m? SI "
               "input is in N/m" : NULL);
    if (d->gamma_in > 0)
        warn_range(w, "gamma_in", d->gamma_in, 1e-4, 1.0, "N/m",
                   "water: 0.072 N/m", d->gamma_in > 1.0 ? "given in mN/m? "
                   "SI input is in N/m" : NULL);
    warn_range(w, "rho_g", d->rho_g, 10.0, 1e6, "N/m^3", "water: 9.8e3 N/m^3",
               NULL);
    /* A liquid's density rho (water 1000 kg/m^3) given for rho g: K and Bo
     * come out g = 9.81 times too small. */
    if (d->rho_g >= 500.0 && d->rho_g <= 2000.0)
        warn(w, "rho_g = %g N/m^3 looks like a density rho in kg/m^3, not "
             "rho g (water: rho g = 9.8e3 N/m^3): if so, Bo = %g is 9.81 "
             "times too small", d->rho_g, p.bo);
    WR_TRY(wr_params_warnings(&p, &pw));
    for (size_t k = 0; k < pw.count; k++)
        warn(w, "%s", pw.message[k]);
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
    if (!(d->thickness < d->r_in))
        return wr_fail(WR_EDOMAIN, "%s: thickness = %g m >= R_in = %g m: not "
                       "a thin sheet (SI input is in metres: %g nm is %g m)",
                       f, d->thickness, d->r_in, d->thickness, 1e-9 * d->thickness);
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
