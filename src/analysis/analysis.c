/* Pattern analysis, part 1 (analysis.h; docs/theory.md Sec. 7; SI Sec. 7B, 7D):
 * the analysis object (FFTW plans made once here), per-ring spectra with
 * the high-pass, the dominant mode, the band carrier, the paper's
 * autocorrelation wrinkle number m = 2 pi / period, the flat-ring tests
 * (relative, absolute, spectral peak) and noise level, and the two-peak
 * Fourier estimate ell_par / lambda = (k1 + k2) / (2 (k2 - k1)). */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#ifndef M_LN2
#define M_LN2 0.69314718055994530942
#endif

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

wr_status wr_an_fail(wr_analysis *a, wr_status s)
{
    if (a) {
        strncpy(a->msg, wr_last_error(), sizeof a->msg - 1);
        a->msg[sizeof a->msg - 1] = '\0';
    }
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
    a->rms = malloc(8 * nr * sizeof(double));
    a->flat = malloc(nr);
    a->pw = malloc(a->nk * sizeof *a->pw);
    a->env = malloc(ntheta * sizeof *a->env);
    a->rbuf = fftw_malloc(ntheta * sizeof *a->rbuf);
    a->kbuf = fftw_malloc(a->nk * sizeof *a->kbuf);
    a->cbuf = fftw_malloc(ntheta * sizeof *a->cbuf);
    a->psi2 = fftw_malloc(2 * ntheta * sizeof *a->psi2);
    if (!a->r || !a->rms || !a->flat || !a->pw || !a->env || !a->rbuf ||
        !a->kbuf || !a->cbuf || !a->psi2) {
        wr_analysis_destroy(a);
        return wr_fail(WR_ENOMEM, "wr_analysis_create: out of memory for "
                       "%zu rings of %zu angles", nr, ntheta);
    }
    memcpy(a->r, r, nr * sizeof *r);
    a->kdom = a->rms + nr;
    a->kc = a->rms + 2 * nr;
    a->macf = a->rms + 3 * nr;
    a->noise = a->rms + 4 * nr;
    a->sigpsi = a->rms + 5 * nr;
    a->bw = a->rms + 6 * nr;
    a->swin = a->rms + 7 * nr;
    int n = (int)ntheta;
    a->r2c = fftw_plan_dft_r2c_1d(n, a->rbuf, a->kbuf, FFTW_ESTIMATE);
    a->c2r = fftw_plan_dft_c2r_1d(n, a->kbuf, a->rbuf, FFTW_ESTIMATE);
    a->c2b = fftw_plan_dft_1d(n, a->cbuf, a->cbuf, FFTW_BACKWARD, FFTW_ESTIMATE);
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
    fftw_free(a->rbuf);
    fftw_free(a->kbuf);
    fftw_free(a->cbuf);
    fftw_free(a->psi2);
    free(a->r);
    free(a->rms);
    free(a->flat);
    free(a->pw);
    free(a->env);
    free(a);
}

void wr_an_ring_spectrum(wr_analysis *a, const double *f, size_t i)
{
    memcpy(a->rbuf, f + i * a->nt, a->nt * sizeof *a->rbuf);
    fftw_execute_dft_r2c(a->r2c, a->rbuf, a->kbuf);
    for (size_t k = 0; k < a->nk; k++) {
        double re = a->kbuf[k][0], im = a->kbuf[k][1];
        a->pw[k] = k < a->p.highpass_kmin ? 0.0 : re * re + im * im;
    }
}

/* rms of the high-passed ring (Parseval on the half spectrum). */
static double ring_rms(const wr_analysis *a)
{
    double s = 0;
    for (size_t k = 1; k < a->nk; k++) {
        int self = (2 * k == a->nt); /* Nyquist counts once */
        s += (self ? 1.0 : 2.0) * a->pw[k];
    }
    return sqrt(s) / (double)a->nt;
}

static size_t argmax_range(const double *pw, size_t lo, size_t hi)
{
    size_t best = lo;
    for (size_t k = lo; k <= hi; k++)
        if (pw[k] > pw[best])
            best = k;
    return best;
}

/* Half-width of the carrier band about c: band_frac c, and at least bmin
 * (which holds both families of a two-peak ring). */
static double band_half_width(const wr_analysis *a, double c, double bmin)
{
    return fmax(a->p.band_frac * c, bmin);
}

/* Power-weighted mean k over the band |k - c| <= b = band_half_width(c,
 * bmin), two fixed-point steps from c.  The weight falls linearly from 1
 * to 0 over |k - c| in [b - 1/2, b + 1/2], so that the mean is continuous
 * in c: with a hard edge a strong sideband on it (72 -+ 36 for six sharp
 * sectors on m = 72) is in on one side and out on the other as soon as c
 * moves off m, which biased the carrier by 0.2%. */
static double band_carrier(const wr_analysis *a, double c, double bmin)
{
    for (int it = 0; it < 2; it++) {
        double b = band_half_width(a, c, bmin), sw = 0, skw = 0;
        for (size_t k = a->p.highpass_kmin; k < a->nk; k++) {
            double w = fmin(1.0, b + 0.5 - fabs((double)k - c));
            if (w <= 0)
                continue;
            sw += w * a->pw[k];
            skw += w * a->pw[k] * (double)k;
        }
        if (sw > 0)
            c = skw / sw;
    }
    return c;
}

/* Sub-sample offset of the maximum at y0 (neighbours ym, yp): fit of
 * A cos(w (t - d)) through the three samples, parabola as fallback. */
static double peak_offset(double ym, double y0, double yp)
{
    if (y0 > 0) {
        double c = (ym + yp) / (2 * y0);
        if (c > -1 && c < 1) {
            double w = acos(c);
            return atan((yp - ym) / (2 * y0 * sin(w))) / w;
        }
    }
    double den = ym - 2 * y0 + yp;
    return den < 0 ? 0.5 * (ym - yp) / den : 0.0;
}

/* The paper's autocorrelation estimate from a->pw (0 if no peak; uses
 * a->kbuf and a->rbuf). */
static double acf_wrinkle_number(wr_analysis *a)
{
    for (size_t k = 0; k < a->nk; k++) {
        a->kbuf[k][0] = a->pw[k];
        a->kbuf[k][1] = 0.0;
    }
    fftw_execute_dft_c2r(a->c2r, a->kbuf, a->rbuf);
    const double *c = a->rbuf;
    size_t half = a->nt / 2, t = 1;
    while (t <= half && c[t] >= 0)
        t++;
    for (; t <= half; t++) {
        if (c[t] > 0 && c[t] >= c[t - 1] && c[t] > c[t + 1]) {
            double lag = (double)t + peak_offset(c[t - 1], c[t], c[t + 1]);
            return (double)a->nt / lag;
        }
    }
    return 0.0;
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* Noise power per mode of the ring in a->pw (band c +- b): the median of
 * the out-of-band modes over ln 2, or ntheta noise_rms^2 if given; number
 * of in-band modes in *nband. */
static double ring_noise(wr_analysis *a, double c, double b, size_t *nband)
{
    double *v = a->env;
    size_t n = 0, nb = 0;
    for (size_t k = a->p.highpass_kmin; k < a->nk; k++) {
        if (fabs((double)k - c) <= b)
            nb++;
        else
            v[n++] = a->pw[k];
    }
    *nband = nb;
    if (a->p.noise_rms > 0)
        return (double)a->nt * a->p.noise_rms * a->p.noise_rms;
    if (n == 0)
        return 0.0;
    qsort(v, n, sizeof *v, cmp_double);
    double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return med / M_LN2;
}

static wr_fourier_peaks two_peaks(const wr_analysis *a, size_t kd);

/* Where the carrier iteration starts and the least band half-width.  A
 * ring with two dominant peaks k1 < k2 < 2 k1 (two wrinkle families, whose
 * beats are the modulation envelope; SI Sec. 7D) of which the band about
 * k_dom, |k - k_dom| <= band_frac k_dom, misses one, starts from their
 * mean (k1 + k2) / 2, the paper's m, with a band of half-width at least
 * 0.75 (k2 - k1), which holds both; every other ring from k_dom with no
 * floor (a sideband inside the band is the centroid's business).  Starting
 * from k_dom = 55 locked the paper's 55 / 92 on one family: no envelope. */
static void carrier_start(const wr_analysis *a, size_t kd,
                          const wr_fourier_peaks *tpp, double *start,
                          double *bmin)
{
    wr_fourier_peaks tp = *tpp;
    *start = (double)kd;
    *bmin = 0.0;
    if (!isfinite(tp.ell_par_over_lambda) || !(tp.k2 < 2 * tp.k1))
        return;
    double other = tp.k1 == (double)kd ? tp.k2 : tp.k1;
    if (fabs(other - (double)kd) + 0.5 > a->p.band_frac * (double)kd) {
        *start = 0.5 * (tp.k1 + tp.k2);
        *bmin = 0.75 * (tp.k2 - tp.k1);
    }
}

wr_status wr_an_rings(wr_analysis *a, const double *f, const char *func)
{
    size_t n = a->nr * a->nt;
    for (size_t q = 0; q < n; q++)
        if (!isfinite(f[q]))
            return wr_fail(WR_EINVAL, "%s: field[%zu][%zu] = %g is not finite",
                           func, q / a->nt, q % a->nt, f[q]);
    double rmax = 0;
    for (size_t i = 0; i < a->nr; i++) {
        wr_an_ring_spectrum(a, f, i);
        a->rms[i] = ring_rms(a);
        if (a->rms[i] > rmax)
            rmax = a->rms[i];
    }
    for (size_t i = 0; i < a->nr; i++) {
        a->kdom[i] = a->kc[i] = a->macf[i] = NAN;
        a->noise[i] = a->sigpsi[i] = a->bw[i] = a->swin[i] = NAN;
        a->flat[i] = !(a->rms[i] > a->p.ring_amp_frac * rmax) ||
                     !(a->rms[i] > a->p.amp_floor);
        if (a->flat[i])
            continue;
        wr_an_ring_spectrum(a, f, i);
        size_t kd = argmax_range(a->pw, a->p.highpass_kmin, a->nk - 1);
        size_t nb;
        double pn = ring_noise(a, (double)kd, a->p.band_frac * (double)kd, &nb);
        if (!(a->pw[kd] >= a->p.peak_snr * pn) || !(a->pw[kd] > 0)) {
            a->flat[i] = 1; /* no spectral peak: noise, not wrinkles */
            continue;
        }
        a->kdom[i] = (double)kd;
        double start, bmin;
        wr_fourier_peaks tp = two_peaks(a, kd);
        carrier_start(a, kd, &tp, &start, &bmin);
        a->kc[i] = band_carrier(a, start, bmin);
        a->bw[i] = band_half_width(a, a->kc[i], bmin);
        /* envelope smoothing: one local wavelength, at most a quarter of
         * the two-peak node spacing (which is in wavelengths) */
        a->swin[i] = (double)a->nt / a->kc[i] *
                     (isfinite(tp.ell_par_over_lambda)
                          ? fmin(1.0, 0.25 * tp.ell_par_over_lambda) : 1.0);
        double m = acf_wrinkle_number(a);
        a->macf[i] = m > 0 ? m : NAN;
        wr_an_ring_spectrum(a, f, i); /* acf overwrote kbuf */
        a->noise[i] = ring_noise(a, a->kc[i], a->bw[i], &nb);
        a->sigpsi[i] = sqrt(4.0 * (double)nb * a->noise[i]) / (double)a->nt;
    }
    return WR_OK;
}

wr_status wr_an_prepare(wr_analysis *a, const double *f, const void *out,
                        const char *outname, const char *fn)
{
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(f, fn, "f") ||
        (outname && wr_check_ptr(out, fn, outname)))
        return wr_an_fail(a, WR_EINVAL);
    wr_status s = wr_an_rings(a, f, fn);
    return s ? wr_an_fail(a, s) : WR_OK;
}

wr_status wr_analysis_ring_amplitude(wr_analysis *a, const double *f,
                                     double *amp, unsigned char *wrinkled)
{
    WR_TRY(wr_an_prepare(a, f, amp, "amp", "wr_analysis_ring_amplitude"));
    for (size_t i = 0; i < a->nr; i++) {
        amp[i] = a->rms[i];
        if (wrinkled)
            wrinkled[i] = !a->flat[i];
    }
    return WR_OK;
}

wr_status wr_analysis_wrinkle_number(wr_analysis *a, const double *f,
                                     double *m_acf, double *m_dom,
                                     double *m_carrier)
{
    WR_TRY(wr_an_prepare(a, f, NULL, NULL, "wr_analysis_wrinkle_number"));
    for (size_t i = 0; i < a->nr; i++) {
        if (m_acf)
            m_acf[i] = a->macf[i];
        if (m_dom)
            m_dom[i] = a->kdom[i];
        if (m_carrier)
            m_carrier[i] = a->kc[i];
    }
    return WR_OK;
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

/* Two peaks of a->pw: with fourier_split > 0 the paper's rule (maxima below
 * and above the split); otherwise the dominant mode kd and the largest mode
 * outside kd's lobe (the run of strictly decreasing power on either side,
 * at least kd +- 1). */
static void peak_pair(const wr_analysis *a, size_t kd, size_t *k1, size_t *k2)
{
    size_t lo = a->p.highpass_kmin, hi = a->nk - 1;
    *k1 = *k2 = 0;
    if (a->p.fourier_split > 0) {
        double split = a->p.fourier_split;
        size_t top1 = (size_t)ceil(split) - 1, bot2 = (size_t)floor(split) + 1;
        if (split <= (double)lo || bot2 > hi)
            return;
        *k1 = argmax_range(a->pw, lo, top1);
        *k2 = argmax_range(a->pw, bot2, hi);
        return;
    }
    size_t l = kd, u = kd;
    while (l > lo && (l == kd || a->pw[l - 1] < a->pw[l]))
        l--;
    while (u < hi && (u == kd || a->pw[u + 1] < a->pw[u]))
        u++;
    if (l == kd || u == kd) /* at an end of the range: no room for a lobe */
        return;
    size_t best = 0;
    int have = 0;
    for (size_t k = lo; k <= hi; k++) {
        if (k >= l && k <= u)
            continue;
        if (!have || a->pw[k] > a->pw[best]) {
            best = k;
            have = 1;
        }
    }
    if (!have)
        return;
    *k1 = best < kd ? best : kd;
    *k2 = best < kd ? kd : best;
}

/* Two-peak estimate of the ring whose power is in a->pw. */
static wr_fourier_peaks two_peaks(const wr_analysis *a, size_t kd)
{
    wr_fourier_peaks z = {NAN, NAN, NAN};
    size_t k1, k2;
    peak_pair(a, kd, &k1, &k2);
    if (k2 <= k1)
        return z;
    double p1 = a->pw[k1], p2 = a->pw[k2];
    double weak = p1 < p2 ? p1 : p2, strong = p1 < p2 ? p2 : p1;
    if (!(weak > 0) || weak < a->p.two_peak_min_ratio * strong)
        return z;
    z.k1 = (double)k1;
    z.k2 = (double)k2;
    z.ell_par_over_lambda = (z.k1 + z.k2) / (2 * (z.k2 - z.k1));
    return z;
}

wr_status wr_analysis_fourier_peaks(wr_analysis *a, const double *f,
                                    wr_fourier_peaks *out)
{
    WR_TRY(wr_an_prepare(a, f, out, "out", "wr_analysis_fourier_peaks"));
    for (size_t i = 0; i < a->nr; i++) {
        wr_fourier_peaks z = {NAN, NAN, NAN};
        if (!a->flat[i]) {
            wr_an_ring_spectrum(a, f, i);
            z = two_peaks(a, (size_t)a->kdom[i]);
        }
        out[i] = z;
    }
    return WR_OK;
}
