/* Pattern analysis, the plan (analysis.h; docs/theory.md Sec. 7; SI Sec.
 * 7D): the parameters and their checks, the analysis object of a grid
 * (radii, angles, parameters, FFTW plans made once here) and the two-peak
 * formula ell_par / lambda = (k1 + k2) / (2 (k2 - k1)).  The rings of a
 * field are analysed in analysis_ring.c and analysis_field.c. */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

void wr_analysis_params_default(wr_analysis_params *p)
{
    if (!p)
        return;
    p->highpass_kmin = 3;
    p->ring_amp_frac = 0.05;
    p->band_frac = 0.5;
    p->envelope_hi = 0.7;
    p->envelope_lo = 0.4;
    p->two_peak_min_ratio = 0.05;
    p->fourier_split = 0.0;
    p->defect_rich_threshold = 0.05;
    p->amp_floor = 0.0;
    p->peak_snr = 25.0;
    p->noise_rms = 0.0;
    p->resolve_frac = 0.2;
    p->resolve_snr = 4.0;
}

static void record(char *msg, size_t size)
{
    strncpy(msg, wr_last_error(), size - 1);
    msg[size - 1] = '\0';
}

wr_status wr_an_fail(wr_analysis *a, wr_status s)
{
    if (a)
        record(a->msg, sizeof a->msg);
    return s;
}

wr_status wr_an_field_fail(wr_field_analysis *F, wr_status s)
{
    if (F)
        record(F->msg, sizeof F->msg);
    return s;
}

const char *wr_analysis_errmsg(const wr_analysis *a)
{
    return a ? a->msg : "";
}

static wr_status check_params(const wr_analysis_params *p, size_t nt)
{
    const char *fn = "wr_analysis_create";
    if (p->highpass_kmin < 1 || p->highpass_kmin >= nt / 4)
        return wr_fail(WR_EINVAL, "%s: highpass_kmin = %zu must be in [1, %zu)",
                       fn, p->highpass_kmin, nt / 4);
    if (!(p->ring_amp_frac > 0 && p->ring_amp_frac < 1))
        return wr_fail(WR_EINVAL, "%s: ring_amp_frac = %g must be in (0, 1)",
                       fn, p->ring_amp_frac);
    if (!(p->band_frac > 0 && p->band_frac <= 1))
        return wr_fail(WR_EINVAL, "%s: band_frac = %g must be in (0, 1]", fn,
                       p->band_frac);
    if (!(p->envelope_lo > 0 && p->envelope_lo < p->envelope_hi &&
          p->envelope_hi < 1))
        return wr_fail(WR_EINVAL,
                       "%s: need 0 < envelope_lo (%g) < envelope_hi (%g) < 1",
                       fn, p->envelope_lo, p->envelope_hi);
    if (!(p->two_peak_min_ratio >= 0 && p->two_peak_min_ratio <= 1))
        return wr_fail(WR_EINVAL, "%s: two_peak_min_ratio = %g must be in [0, 1]",
                       fn, p->two_peak_min_ratio);
    if (!(p->fourier_split >= 0 && p->fourier_split < (double)(nt / 2)))
        return wr_fail(WR_EINVAL, "%s: fourier_split = %g must be in [0, %zu)",
                       fn, p->fourier_split, nt / 2);
    if (!(p->defect_rich_threshold > 0 && isfinite(p->defect_rich_threshold)))
        return wr_fail(WR_EINVAL,
                       "%s: defect_rich_threshold = %g must be finite and > 0",
                       fn, p->defect_rich_threshold);
    const struct {
        const char *name;
        double v;
    } nonneg[] = {{"amp_floor", p->amp_floor}, {"peak_snr", p->peak_snr},
                  {"noise_rms", p->noise_rms}, {"resolve_snr", p->resolve_snr}};
    for (size_t k = 0; k < sizeof nonneg / sizeof nonneg[0]; k++)
        if (!(nonneg[k].v >= 0 && isfinite(nonneg[k].v)))
            return wr_fail(WR_EINVAL, "%s: %s = %g must be finite and >= 0",
                           fn, nonneg[k].name, nonneg[k].v);
    if (!(p->resolve_frac >= 0 && p->resolve_frac < 1))
        return wr_fail(WR_EINVAL, "%s: resolve_frac = %g must be in [0, 1)",
                       fn, p->resolve_frac);
    return WR_OK;
}

static wr_status check_radii(size_t nr, const double *r)
{
    for (size_t i = 0; i < nr; i++) {
        if (!isfinite(r[i]) || r[i] <= 0)
            return wr_fail(WR_EINVAL,
                           "wr_analysis_create: r[%zu] = %g must be finite and > 0",
                           i, r[i]);
        if (i > 0 && !(r[i] > r[i - 1]))
            return wr_fail(WR_EINVAL,
                           "wr_analysis_create: radii not strictly increasing at "
                           "r[%zu] = %g <= r[%zu] = %g", i, r[i], i - 1, r[i - 1]);
    }
    return WR_OK;
}

wr_status wr_analysis_create(size_t nr, size_t ntheta, const double *r,
                             const wr_analysis_params *p, wr_analysis **out)
{
    WR_TRY(wr_check_ptr(out, "wr_analysis_create", "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(r, "wr_analysis_create", "r"));
    if (nr < 1)
        return wr_fail(WR_EINVAL, "wr_analysis_create: nr = 0");
    if (ntheta < 16 || ntheta > (1u << 24))
        return wr_fail(WR_EINVAL,
                       "wr_analysis_create: ntheta = %zu must be in [16, 2^24]",
                       ntheta);
    if (nr > ((size_t)1 << 40) / ntheta)
        return wr_fail(WR_EINVAL, "wr_analysis_create: nr x ntheta = %zu x %zu "
                       "is too large", nr, ntheta);
    wr_analysis_params def;
    wr_analysis_params_default(&def);
    if (!p)
        p = &def;
    WR_TRY(check_params(p, ntheta));
    WR_TRY(check_radii(nr, r));

    wr_analysis *a = calloc(1, sizeof *a);
    if (!a)
        return wr_fail(WR_ENOMEM, "wr_analysis_create: out of memory");
    a->nr = nr;
    a->nt = ntheta;
    a->nk = ntheta / 2 + 1;
    a->p = *p;
    a->r = malloc(nr * sizeof *a->r);
    /* plans on fftw_malloc'ed arrays of the field's sizes (FFTW_ESTIMATE
     * does not touch them): every analysed field runs them on its own
     * buffers, of the same alignment */
    double *rb = fftw_malloc(ntheta * sizeof *rb);
    fftw_complex *kb = fftw_malloc(a->nk * sizeof *kb);
    fftw_complex *cb = fftw_malloc(ntheta * sizeof *cb);
    int n = (int)ntheta;
    if (a->r && rb && kb && cb) {
        memcpy(a->r, r, nr * sizeof *r);
        a->r2c = fftw_plan_dft_r2c_1d(n, rb, kb, FFTW_ESTIMATE);
        a->c2r = fftw_plan_dft_c2r_1d(n, kb, rb, FFTW_ESTIMATE);
        a->c2b = fftw_plan_dft_1d(n, cb, cb, FFTW_BACKWARD, FFTW_ESTIMATE);
    }
    fftw_free(rb);
    fftw_free(kb);
    fftw_free(cb);
    if (!a->r || !rb || !kb || !cb) {
        wr_analysis_destroy(a);
        return wr_fail(WR_ENOMEM, "wr_analysis_create: out of memory for "
                       "%zu rings of %zu angles", nr, ntheta);
    }
    if (!a->r2c || !a->c2r || !a->c2b) {
        wr_analysis_destroy(a);
        return wr_fail(WR_EFAILED, "wr_analysis_create: FFTW planning failed "
                       "for ntheta = %zu", ntheta);
    }
    *out = a;
    return WR_OK;
}

void wr_analysis_destroy(wr_analysis *a)
{
    if (!a)
        return;
    if (a->r2c)
        fftw_destroy_plan(a->r2c);
    if (a->c2r)
        fftw_destroy_plan(a->c2r);
    if (a->c2b)
        fftw_destroy_plan(a->c2b);
    free(a->r);
    free(a);
}

wr_status wr_fourier_ell_par_over_lambda(double k1, double k2, double *out)
{
    const char *fn = "wr_fourier_ell_par_over_lambda";
    WR_TRY(wr_check_ptr(out, fn, "out"));
    WR_TRY(wr_check_finite(k1, fn, "k1"));
    WR_TRY(wr_check_finite(k2, fn, "k2"));
    if (!(k1 > 0 && k2 > k1))
        return wr_fail(WR_EINVAL, "%s: need 0 < k1 < k2, got k1 = %g, k2 = %g",
                       fn, k1, k2);
    *out = (k1 + k2) / (2 * (k2 - k1));
    return WR_OK;
}

