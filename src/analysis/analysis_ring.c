/* Pattern analysis, one ring of a field (analysis.h; docs/theory.md Sec. 7;
 * SI Sec. 7B, 7D; paper Eq. 12): the spectrum F_k and the high-passed power
 * P_k (modes k < highpass_kmin removed), the ring's rms (Parseval), the
 * spectral-peak test and the noise power per mode (median of the
 * out-of-band modes over ln 2), the dominant mode, the two-peak estimate
 * ell_par / lambda = (k1 + k2) / (2 (k2 - k1)), the band carrier k_c, the
 * paper's autocorrelation wrinkle number m = 2 pi / period, the
 * band-limited analytic signal z = (1/N) sum_k 2 F_k exp(2 pi i j k / N)
 * and its envelope |z| smoothed over one local wavelength.  Used by
 * analysis_field.c, which keeps the results per ring. */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

#ifndef M_LN2
#define M_LN2 0.69314718055994530942
#endif

double wr_an_ring_spectrum(wr_field_analysis *F, const double *ring, size_t i)
{
    const wr_analysis *a = F->a;
    fftw_complex *spec = F->spec + i * F->nk;
    double *pw = F->pw + i * F->nk;
    memcpy(F->rbuf, ring, F->nt * sizeof *F->rbuf);
    fftw_execute_dft_r2c(a->r2c, F->rbuf, F->kbuf);
    memcpy(spec, F->kbuf, F->nk * sizeof *spec);
    for (size_t k = 0; k < F->nk; k++) {
        double re = spec[k][0], im = spec[k][1];
        pw[k] = k < a->p.highpass_kmin ? 0.0 : re * re + im * im;
    }
    /* rms of the high-passed ring (Parseval on the half spectrum) */
    double s = 0;
    for (size_t k = 1; k < F->nk; k++) {
        int self = (2 * k == F->nt); /* Nyquist counts once */
        s += (self ? 1.0 : 2.0) * pw[k];
    }
    return sqrt(s) / (double)F->nt;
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
static double band_carrier(const wr_analysis *a, const double *pw, double c,
                           double bmin)
{
    for (int it = 0; it < 2; it++) {
        double b = band_half_width(a, c, bmin), sw = 0, skw = 0;
        for (size_t k = a->p.highpass_kmin; k < a->nk; k++) {
            double w = fmin(1.0, b + 0.5 - fabs((double)k - c));
            if (w <= 0)
                continue;
            sw += w * pw[k];
            skw += w * pw[k] * (double)k;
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

/* The paper's autocorrelation estimate from the power pw (0 if no peak;
 * uses F->kbuf and F->rbuf). */
static double acf_wrinkle_number(wr_field_analysis *F, const double *pw)
{
    for (size_t k = 0; k < F->nk; k++) {
        F->kbuf[k][0] = pw[k];
        F->kbuf[k][1] = 0.0;
    }
    fftw_execute_dft_c2r(F->a->c2r, F->kbuf, F->rbuf);
    const double *c = F->rbuf;
    size_t half = F->nt / 2, t = 1;
    while (t <= half && c[t] >= 0)
        t++;
    for (; t <= half; t++) {
        if (c[t] > 0 && c[t] >= c[t - 1] && c[t] > c[t + 1]) {
            double lag = (double)t + peak_offset(c[t - 1], c[t], c[t + 1]);
            return (double)F->nt / lag;
        }
    }
    return 0.0;
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* Noise power per mode of the ring of power pw (band c +- b): the median
 * of the out-of-band modes over ln 2, or ntheta noise_rms^2 if given;
 * number of in-band modes in *nband (uses F->tmp). */
static double ring_noise(wr_field_analysis *F, const double *pw, double c,
                         double b, size_t *nband)
{
    const wr_analysis *a = F->a;
    double *v = F->tmp;
    size_t n = 0, nb = 0;
    for (size_t k = a->p.highpass_kmin; k < a->nk; k++) {
        if (fabs((double)k - c) <= b)
            nb++;
        else
            v[n++] = pw[k];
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

/* Two peaks of pw: with fourier_split > 0 the paper's rule (maxima below
 * and above the split); otherwise the dominant mode kd and the largest mode
 * outside kd's lobe (the run of strictly decreasing power on either side,
 * at least kd +- 1). */
static void peak_pair(const wr_analysis *a, const double *pw, size_t kd,
                      size_t *k1, size_t *k2)
{
    size_t lo = a->p.highpass_kmin, hi = a->nk - 1;
    *k1 = *k2 = 0;
    if (a->p.fourier_split > 0) {
        double split = a->p.fourier_split;
        size_t top1 = (size_t)ceil(split) - 1, bot2 = (size_t)floor(split) + 1;
        if (split <= (double)lo || bot2 > hi)
            return;
        *k1 = argmax_range(pw, lo, top1);
        *k2 = argmax_range(pw, bot2, hi);
        return;
    }
    size_t l = kd, u = kd;
    while (l > lo && (l == kd || pw[l - 1] < pw[l]))
        l--;
    while (u < hi && (u == kd || pw[u + 1] < pw[u]))
        u++;
    if (l == kd || u == kd) /* at an end of the range: no room for a lobe */
        return;
    size_t best = 0;
    int have = 0;
    for (size_t k = lo; k <= hi; k++) {
        if (k >= l && k <= u)
            continue;
        if (!have || pw[k] > pw[best]) {
            best = k;
            have = 1;
        }
    }
    if (!have)
        return;
    *k1 = best < kd ? best : kd;
    *k2 = best < kd ? kd : best;
}

/* Two-peak estimate of the ring of power pw. */
static wr_fourier_peaks two_peaks(const wr_analysis *a, const double *pw,
                                  size_t kd)
{
    wr_fourier_peaks z = {NAN, NAN, NAN};
    size_t k1, k2;
    peak_pair(a, pw, kd, &k1, &k2);
    if (k2 <= k1)
        return z;
    double p1 = pw[k1], p2 = pw[k2];
    double weak = p1 < p2 ? p1 : p2, strong = p1 < p2 ? p2 : p1;
    if (!(weak > 0) || weak < a->p.two_peak_min_ratio * strong)
        return z;
    z.k1 = (double)k1;
    z.k2 = (double)k2;
    z.ell_par_over_lambda = (z.k1 + z.k2) / (2 * (z.k2 - z.k1));
    return z;
}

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

void wr_an_ring_carrier(wr_field_analysis *F, size_t i)
{
    const wr_analysis *a = F->a;
    const double *pw = F->pw + i * F->nk;
    size_t kd = argmax_range(pw, a->p.highpass_kmin, a->nk - 1);
    size_t nb;
    double pn = ring_noise(F, pw, (double)kd, a->p.band_frac * (double)kd, &nb);
    if (!(pw[kd] >= a->p.peak_snr * pn) || !(pw[kd] > 0)) {
        F->flat[i] = 1; /* no spectral peak: noise, not wrinkles */
        return;
    }
    F->kdom[i] = (double)kd;
    double start, bmin;
    wr_fourier_peaks tp = two_peaks(a, pw, kd);
    F->tp[i] = tp;
    carrier_start(a, kd, &tp, &start, &bmin);
    F->kc[i] = band_carrier(a, pw, start, bmin);
    F->bw[i] = band_half_width(a, F->kc[i], bmin);
    /* envelope smoothing: one local wavelength, at most a quarter of
     * the two-peak node spacing (which is in wavelengths) */
    F->swin[i] = (double)a->nt / F->kc[i] *
                 (isfinite(tp.ell_par_over_lambda)
                      ? fmin(1.0, 0.25 * tp.ell_par_over_lambda) : 1.0);
    double m = acf_wrinkle_number(F, pw);
    F->macf[i] = m > 0 ? m : NAN;
    F->noise[i] = ring_noise(F, pw, F->kc[i], F->bw[i], &nb);
    F->sigpsi[i] = sqrt(4.0 * (double)nb * F->noise[i]) / (double)a->nt;
}

void wr_an_ring_analytic(wr_field_analysis *F, size_t i)
{
    const wr_analysis *a = F->a;
    /* read only (a const pointer to arrays is not ISO C11) */
    fftw_complex *spec = F->spec + i * F->nk;
    double complex *z = (double complex *)F->cbuf;
    double kc = F->kc[i], b = F->bw[i];
    for (size_t k = 0; k < a->nt; k++)
        z[k] = 0;
    for (size_t k = a->p.highpass_kmin; k < a->nk; k++) {
        if (fabs((double)k - kc) > b)
            continue;
        double w = (2 * k == a->nt) ? 1.0 : 2.0;
        z[k] = w * (spec[k][0] + I * spec[k][1]) / (double)a->nt;
    }
    fftw_execute_dft(a->c2b, F->cbuf, F->cbuf);
}

/* Circular moving average of x[n] over w samples (odd) into y. */
static void smooth_circular(const double *x, double *y, size_t n, size_t w)
{
    size_t h = w / 2;
    if (2 * h + 1 > n)
        h = (n - 1) / 2;
    double s = 0;
    for (size_t k = 0; k < 2 * h + 1; k++)
        s += x[(n - h + k) % n];
    for (size_t j = 0; j < n; j++) {
        y[j] = s / (double)(2 * h + 1);
        s += x[(j + h + 1) % n] - x[(j + n - h) % n];
    }
}

double wr_an_ring_envelope(wr_field_analysis *F, size_t i, double *y)
{
    const double complex *z = (const double complex *)F->cbuf;
    for (size_t j = 0; j < F->nt; j++)
        F->tmp[j] = cabs(z[j]);
    /* one local wavelength, at most a quarter of the two-peak spacing: a
     * spacing of two wavelengths (the paper's 55 / 92) keeps its nodes
     * (one wavelength filled them to 0.41 of the maximum) */
    size_t w = (size_t)lround(F->swin[i]) | 1u;
    smooth_circular(F->tmp, y, F->nt, w);
    double m = 0;
    for (size_t j = 0; j < F->nt; j++)
        m = fmax(m, y[j]);
    return m;
}
