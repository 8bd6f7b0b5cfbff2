/* Pattern analysis, the analysed field (analysis.h "An analysed field";
 * docs/theory.md Sec. 7; SI Sec. 7B, 7D): one field analysed once with a
 * plan's grid, parameters and FFTW plans, as FFTW executes a plan made
 * once.  At creation, per ring: the spectrum and high-passed power, the
 * rms, the flat tests (relative to the largest ring rms, absolute
 * amp_floor, spectral peak), k_dom, the two peaks, the band carrier k_c,
 * the paper's m_acf and the noise level (analysis_ring.c); on the first
 * measure that needs them, and then kept: the band-limited analytic signal
 * of every ring and its smoothed envelope, and the automatic carrier (the
 * dominant mode of the ring-summed power); Psi = z exp(-i m_a theta) from
 * them (Eq. 12).  The measures that read only the rings are here: m(r), the
 * ring amplitudes, the two-peak estimate; each also as the field-taking
 * wr_analysis_* function of analysis.h, which analyses the field into a
 * temporary object (wr_an_prepare). */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

void wr_field_analysis_destroy(wr_field_analysis *F)
{
    if (!F)
        return;
    fftw_free(F->rbuf);
    fftw_free(F->kbuf);
    fftw_free(F->cbuf);
    free(F->tmp);
    free(F->spec);
    free(F->pw);
    free(F->rms);
    free(F->tp);
    free(F->flat);
    free(F->z);
    free(F->env);
    free(F->emax);
    free(F->defects.d);
    free(F);
}

const char *wr_field_analysis_errmsg(const wr_field_analysis *F)
{
    return F ? F->msg : "";
}

/* The object with its per-ring arrays (NULL if out of memory). */
static wr_field_analysis *field_alloc(const wr_analysis *a)
{
    wr_field_analysis *F = calloc(1, sizeof *F);
    if (!F)
        return NULL;
    F->a = a;
    F->nr = a->nr;
    F->nt = a->nt;
    F->nk = a->nk;
    const size_t nr = F->nr, nt = F->nt, nk = F->nk;
    F->rbuf = fftw_malloc(nt * sizeof *F->rbuf);
    F->kbuf = fftw_malloc(nk * sizeof *F->kbuf);
    F->cbuf = fftw_malloc(nt * sizeof *F->cbuf);
    F->tmp = malloc(nt * sizeof *F->tmp);
    F->spec = malloc(nr * nk * sizeof *F->spec);
    F->pw = malloc(nr * nk * sizeof *F->pw);
    F->rms = malloc(8 * nr * sizeof *F->rms);
    F->tp = malloc(nr * sizeof *F->tp);
    F->flat = malloc(nr);
    if (!F->rbuf || !F->kbuf || !F->cbuf || !F->tmp || !F->spec || !F->pw ||
        !F->rms || !F->tp || !F->flat) {
        wr_field_analysis_destroy(F);
        return NULL;
    }
    F->kdom = F->rms + nr;
    F->kc = F->rms + 2 * nr;
    F->macf = F->rms + 3 * nr;
    F->noise = F->rms + 4 * nr;
    F->sigpsi = F->rms + 5 * nr;
    F->bw = F->rms + 6 * nr;
    F->swin = F->rms + 7 * nr;
    return F;
}

/* Validate f and analyse every ring: rms, flat, kdom, kc, macf, noise,
 * sigpsi, two peaks.  Failures named after fn. */
static wr_status field_new(const wr_analysis *a, const double *f,
                           const char *fn, wr_field_analysis **out)
{
    size_t n = a->nr * a->nt;
    for (size_t q = 0; q < n; q++)
        if (!isfinite(f[q]))
            return wr_fail(WR_EINVAL, "%s: field[%zu][%zu] = %g is not finite",
                           fn, q / a->nt, q % a->nt, f[q]);
    wr_field_analysis *F = field_alloc(a);
    if (!F)
        return wr_fail(WR_ENOMEM, "%s: out of memory for %zu rings of %zu "
                       "angles", fn, a->nr, a->nt);
    double rmax = 0;
    for (size_t i = 0; i < F->nr; i++) {
        F->rms[i] = wr_an_ring_spectrum(F, f + i * F->nt, i);
        if (F->rms[i] > rmax)
            rmax = F->rms[i];
    }
    const wr_fourier_peaks none = {NAN, NAN, NAN};
    for (size_t i = 0; i < F->nr; i++) {
        F->kdom[i] = F->kc[i] = F->macf[i] = NAN;
        F->noise[i] = F->sigpsi[i] = F->bw[i] = F->swin[i] = NAN;
        F->tp[i] = none;
        F->flat[i] = !(F->rms[i] > a->p.ring_amp_frac * rmax) ||
                     !(F->rms[i] > a->p.amp_floor);
        if (!F->flat[i])
            wr_an_ring_carrier(F, i);
    }
    *out = F;
    return WR_OK;
}

wr_status wr_field_analysis_create(const wr_analysis *a, const double *f,
                                   wr_field_analysis **out)
{
    const char *fn = "wr_field_analysis_create";
    WR_TRY(wr_check_ptr(out, fn, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(a, fn, "a"));
    WR_TRY(wr_check_ptr(f, fn, "f"));
    return field_new(a, f, fn, out);
}

wr_status wr_an_prepare(wr_analysis *a, const double *f, const void *out,
                        const char *outname, const char *fn,
                        wr_field_analysis **F)
{
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(f, fn, "f") ||
        (outname && wr_check_ptr(out, fn, outname)))
        return wr_an_fail(a, WR_EINVAL);
    wr_status s = field_new(a, f, fn, F);
    return s ? wr_an_fail(a, s) : WR_OK;
}

wr_status wr_an_field_check(wr_field_analysis *F, const void *out,
                            const char *outname, const char *fn)
{
    WR_TRY(wr_check_ptr(F, fn, "fa"));
    if (outname && wr_check_ptr(out, fn, outname))
        return wr_an_field_fail(F, WR_EINVAL);
    return WR_OK;
}

wr_status wr_an_measure_field(wr_field_analysis *F, wr_an_measure m,
                              void *out, const char *outname, const char *fn)
{
    WR_TRY(wr_an_field_check(F, out, outname, fn));
    wr_status s = m(F, out, fn);
    return s ? wr_an_field_fail(F, s) : WR_OK;
}

wr_status wr_an_measure_plain(wr_analysis *a, const double *f,
                              wr_an_measure m, void *out,
                              const char *outname, const char *fn)
{
    wr_field_analysis *F;
    WR_TRY(wr_an_prepare(a, f, out, outname, fn, &F));
    wr_status s = m(F, out, fn);
    wr_field_analysis_destroy(F);
    return s ? wr_an_fail(a, s) : WR_OK;
}

wr_status wr_an_field_analytic(wr_field_analysis *F, const char *fn)
{
    if (F->have_analytic)
        return WR_OK;
    const size_t nr = F->nr, nt = F->nt;
    F->z = malloc(nr * nt * sizeof *F->z);
    F->env = malloc(nr * nt * sizeof *F->env);
    F->emax = malloc(nr * sizeof *F->emax);
    if (!F->z || !F->env || !F->emax) {
        free(F->z);
        free(F->env);
        free(F->emax);
        F->z = NULL;
        F->env = F->emax = NULL;
        return wr_fail(WR_ENOMEM, "%s: out of memory for %zu x %zu nodes", fn,
                       nr, nt);
    }
    for (size_t i = 0; i < nr; i++) {
        double complex *z = F->z + i * nt;
        double *env = F->env + i * nt;
        if (F->flat[i]) {
            for (size_t j = 0; j < nt; j++) {
                z[j] = 0;
                env[j] = 0;
            }
            F->emax[i] = NAN;
            continue;
        }
        wr_an_ring_analytic(F, i);
        memcpy(z, F->cbuf, nt * sizeof *z);
        F->emax[i] = wr_an_ring_envelope(F, i, env);
    }
    F->have_analytic = 1;
    return WR_OK;
}

long wr_an_field_auto_carrier(wr_field_analysis *F)
{
    if (F->have_ma)
        return F->ma;
    double *acc = F->tmp; /* nk <= nt entries of scratch */
    memset(acc, 0, F->nk * sizeof *acc);
    for (size_t i = 0; i < F->nr; i++) {
        if (F->flat[i])
            continue;
        const double *pw = F->pw + i * F->nk;
        for (size_t k = 0; k < F->nk; k++)
            acc[k] += pw[k];
    }
    size_t best = F->a->p.highpass_kmin;
    for (size_t k = best; k < F->nk; k++)
        if (acc[k] > acc[best])
            best = k;
    F->ma = acc[best] > 0 ? (long)best : 0;
    F->have_ma = 1;
    return F->ma;
}

void wr_an_field_ring_psi(const wr_field_analysis *F, size_t i, long ma,
                          double complex *dst)
{
    if (F->flat[i]) {
        for (size_t j = 0; j < F->nt; j++)
            dst[j] = 0;
        return;
    }
    const double complex *z = F->z + i * F->nt;
    for (size_t j = 0; j < F->nt; j++) {
        double th = 2 * M_PI * (double)j / (double)F->nt;
        dst[j] = z[j] * cexp(-I * (double)ma * th);
    }
}

/* --- measures of the rings --- */

static void ring_amplitude(const wr_field_analysis *F, double *amp,
                           unsigned char *wrinkled)
{
    for (size_t i = 0; i < F->nr; i++) {
        amp[i] = F->rms[i];
        if (wrinkled)
            wrinkled[i] = !F->flat[i];
    }
}

wr_status wr_field_analysis_ring_amplitude(wr_field_analysis *F, double *amp,
                                           unsigned char *wrinkled)
{
    WR_TRY(wr_an_field_check(F, amp, "amp",
                             "wr_field_analysis_ring_amplitude"));
    ring_amplitude(F, amp, wrinkled);
    return WR_OK;
}

wr_status wr_analysis_ring_amplitude(wr_analysis *a, const double *f,
                                     double *amp, unsigned char *wrinkled)
{
    wr_field_analysis *F;
    WR_TRY(wr_an_prepare(a, f, amp, "amp", "wr_analysis_ring_amplitude", &F));
    ring_amplitude(F, amp, wrinkled);
    wr_field_analysis_destroy(F);
    return WR_OK;
}

static void wrinkle_number(const wr_field_analysis *F, double *m_acf,
                           double *m_dom, double *m_carrier)
{
    for (size_t i = 0; i < F->nr; i++) {
        if (m_acf)
            m_acf[i] = F->macf[i];
        if (m_dom)
            m_dom[i] = F->kdom[i];
        if (m_carrier)
            m_carrier[i] = F->kc[i];
    }
}

wr_status wr_field_analysis_wrinkle_number(wr_field_analysis *F,
                                           double *m_acf, double *m_dom,
                                           double *m_carrier)
{
    WR_TRY(wr_an_field_check(F, NULL, NULL,
                             "wr_field_analysis_wrinkle_number"));
    wrinkle_number(F, m_acf, m_dom, m_carrier);
    return WR_OK;
}

wr_status wr_analysis_wrinkle_number(wr_analysis *a, const double *f,
                                     double *m_acf, double *m_dom,
                                     double *m_carrier)
{
    wr_field_analysis *F;
    WR_TRY(wr_an_prepare(a, f, NULL, NULL, "wr_analysis_wrinkle_number", &F));
    wrinkle_number(F, m_acf, m_dom, m_carrier);
    wr_field_analysis_destroy(F);
    return WR_OK;
}

static wr_status fourier_peaks(wr_field_analysis *F, void *out,
                               const char *fn)
{
    (void)fn;
    wr_fourier_peaks *o = out;
    for (size_t i = 0; i < F->nr; i++)
        o[i] = F->tp[i]; /* NaN on flat rings */
    return WR_OK;
}

wr_status wr_field_analysis_fourier_peaks(wr_field_analysis *F,
                                          wr_fourier_peaks *out)
{
    return wr_an_measure_field(F, fourier_peaks, out, "out",
                               "wr_field_analysis_fourier_peaks");
}

wr_status wr_analysis_fourier_peaks(wr_analysis *a, const double *f,
                                    wr_fourier_peaks *out)
{
    return wr_an_measure_plain(a, f, fourier_peaks, out, "out",
                               "wr_analysis_fourier_peaks");
}
