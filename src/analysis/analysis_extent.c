/* Extent of the wrinkled zone from a ring amplitude profile and the sheet's
 * own amplitude scale (analysis.h; docs/theory.md Secs. 2-3, 8.1; paper Eq. 5):
 * L_measured (threshold against the largest ring amplitude and an absolute
 * floor), L_fit (least-squares fit of the slaved shape
 * amp^2 m^2 / r = (2/Y) ln(L/r) near the end of the zone), and
 * sqrt(2) (B/K)^(1/4) sqrt(gamma_in R_in / Y), the rms of slaved wrinkles
 * at m_bar with Phi^2 = gamma_in R_in / (Y r) without its logarithm. */
#include <stdlib.h>

#include "analysis_internal.h"

wr_status wr_sheet_amplitude_scale(const wr_params *p, double *scale)
{
    WR_TRY(wr_check_ptr(scale, "wr_sheet_amplitude_scale", "scale"));
    WR_TRY(wr_params_validate(p));
    *scale = sqrt(2.0) * pow(p->eps / p->bo, 0.25) / sqrt(p->stretch);
    return WR_OK;
}

wr_status wr_analysis_params_for_sheet(const wr_params *p,
                                       wr_analysis_params *out)
{
    WR_TRY(wr_check_ptr(out, "wr_analysis_params_for_sheet", "out"));
    double s;
    WR_TRY(wr_sheet_amplitude_scale(p, &s));
    wr_analysis_params_default(out);
    out->amp_floor = WR_SHEET_FLAT_FRAC * s;
    return WR_OK;
}

wr_status wr_wrinkle_extent_measure(size_t nr, const double *r,
                                    const double *amp, const double *m,
                                    const unsigned char *wrinkled,
                                    const wr_analysis_params *p,
                                    wr_wrinkle_extent *out)
{
    static const char *fn = "wr_wrinkle_extent_measure";
    WR_TRY(wr_check_ptr(out, fn, "out"));
    WR_TRY(wr_check_ptr(r, fn, "r"));
    WR_TRY(wr_check_ptr(amp, fn, "amp"));
    if (nr < 1)
        return wr_fail(WR_EINVAL, "%s: nr = 0", fn);
    wr_analysis_params def;
    wr_analysis_params_default(&def);
    if (!p)
        p = &def;
    if (!(p->ring_amp_frac > 0 && p->ring_amp_frac < 1) ||
        !(p->amp_floor >= 0 && isfinite(p->amp_floor)))
        return wr_fail(WR_EINVAL, "%s: need 0 < ring_amp_frac (%g) < 1 and "
                       "finite amp_floor (%g) >= 0", fn, p->ring_amp_frac,
                       p->amp_floor);
    double amax = 0;
    size_t imax = 0;
    for (size_t i = 0; i < nr; i++) {
        if (!isfinite(r[i]) || (i > 0 && !(r[i] > r[i - 1])))
            return wr_fail(WR_EINVAL, "%s: radii must be finite and strictly "
                           "increasing (r[%zu] = %g)", fn, i, r[i]);
        if (!(amp[i] >= 0 && isfinite(amp[i])))
            return wr_fail(WR_EINVAL, "%s: amp[%zu] = %g must be finite and "
                           ">= 0", fn, i, amp[i]);
        if ((!wrinkled || wrinkled[i]) && amp[i] > amax) {
            amax = amp[i];
            imax = i;
        }
    }
    out->L_measured = out->L_fit = out->fit_slope = NAN;
    out->fit_rings = 0;
    out->amp_max = amax;
    double thr = fmax(p->ring_amp_frac * amax, p->amp_floor);
    out->threshold = thr;
    if (!(amax > 0) || amax < thr)
        return WR_OK; /* flat: no wrinkles */
    size_t last = 0;
#define AMP(i) ((!wrinkled || wrinkled[i]) ? amp[i] : 0.0)
    for (size_t i = 0; i < nr; i++)
        if (AMP(i) >= thr)
            last = i;
    double L = r[last];
    if (last + 1 < nr && AMP(last) > AMP(last + 1))
        L += (AMP(last) - thr) / (AMP(last) - AMP(last + 1)) *
             (r[last + 1] - r[last]);
    out->L_measured = L;
    /* Threshold-free: y = amp^2 m^2 / r linear in ln r on the outer flank. */
    double lo = fmax(0.1, thr / amax), hi = 0.7;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t n = 0;
    for (size_t i = imax; i <= last && i < nr; i++) {
        double q = AMP(i) / amax, mi = m ? m[i] : 1.0;
        if (q < lo || q > hi || !isfinite(mi) || !(mi > 0) || !(r[i] > 0))
            continue;
        double x = log(r[i]), y = amp[i] * amp[i] * mi * mi / r[i];
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        n++;
    }
    out->fit_rings = n;
    if (n >= 3) {
        double dn = (double)n, den = dn * sxx - sx * sx;
        if (den > 0) {
            double slope = (dn * sxy - sx * sy) / den; /* y = c + slope x */
            double c = (sy - slope * sx) / dn;
            double b = -slope;
            if (b > 0) {
                out->fit_slope = b;
                out->L_fit = exp(c / b);
            }
        }
    }
    return WR_OK;
#undef AMP
}

/* The extent of the analysed field (out checked). */
static wr_status extent(wr_field_analysis *F, void *out, const char *fn)
{
    unsigned char *w = malloc(F->nr);
    if (!w)
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    for (size_t i = 0; i < F->nr; i++)
        w[i] = !F->flat[i];
    const wr_analysis *a = F->a;
    wr_status s = wr_wrinkle_extent_measure(F->nr, a->r, F->rms, F->kc, w,
                                            &a->p, out);
    free(w);
    return s;
}

wr_status wr_field_analysis_extent(wr_field_analysis *F,
                                   wr_wrinkle_extent *out)
{
    return wr_an_measure_field(F, extent, out, "out",
                               "wr_field_analysis_extent");
}

wr_status wr_analysis_extent(wr_analysis *a, const double *f,
                             wr_wrinkle_extent *out)
{
    return wr_an_measure_plain(a, f, extent, out, "out", "wr_analysis_extent");
}
