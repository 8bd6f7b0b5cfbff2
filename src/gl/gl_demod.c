/* Demodulation of a real wrinkle field into the Ginzburg-Landau variables
 * of gl.h (docs/theory.md Secs. 4, 7 and 8.2; paper Eq. 12): the carrier m_a
 * and the complex amplitude Psi on a GL grid from zeta on another polar
 * grid (e.g. the FvK relaxer's), the background fields of a relaxed sheet
 * from its ring-averaged stresses, and the constant C_bar of the energy
 * test (docs/theory.md Sec. 8.2).
 *
 * Demodulation (the analytic signal restricted to a band about the carrier,
 * gl.h): per input ring F_k = sum_j zeta_j e^{-2 pi i jk/N}; with
 * zeta = Re[Psi e^{i m_a theta}] and Psi band-limited to |n| < m_a, the
 * positive-frequency part is exactly Psi e^{i m_a theta} / 2, so
 *     Psi(theta) = sum_{|n| <= band} c_n e^{i n theta},
 *     c_n = 2 F_{m_a + n} / N,
 * evaluated on the GL ring by one inverse FFT of the GL size (exact
 * resampling when band < ntheta_GL / 2).  Between input radii the c_n are
 * interpolated linearly in r (exact where the radii coincide).
 *
 * This is not wr_analysis_demodulate (analysis.h): that one keeps a band
 * about each ring's own centroid and zeroes flat rings, which is right for
 * measuring a pattern but not for an energy, where every ring must be
 * demodulated about the one carrier of the functional. */
#include <stdlib.h>
#include <string.h>

#include "gl_private.h"
#include "wrinkle/relax.h"

wr_status wr_gl_demod_options_default(wr_gl_demod_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_gl_demod_options_default", "o"));
    o->carrier = 0;
    o->band = 0;
    return WR_OK;
}

static wr_status check_radii(const char *fn, size_t n, const double *r)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(r[i]) || r[i] <= 0)
            return wr_fail(WR_EINVAL, "%s: r_in[%zu] = %g must be finite and "
                           "> 0", fn, i, r[i]);
        if (i > 0 && !(r[i] > r[i - 1]))
            return wr_fail(WR_EINVAL, "%s: r_in is not strictly increasing at "
                           "r_in[%zu] = %g <= r_in[%zu] = %g", fn, i, r[i],
                           i - 1, r[i - 1]);
    }
    return WR_OK;
}

/* Interval a with r_in[a] <= r <= r_in[a+1] and the weight t of a+1; the
 * ends are matched with a relative tolerance of 1e-12. */
static void bracket(size_t n, const double *rin, double r, size_t *a,
                    double *t)
{
    if (n == 1) {
        *a = 0;
        *t = 0.0;
        return;
    }
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (rin[mid] <= r)
            lo = mid;
        else
            hi = mid;
    }
    double tt = (r - rin[lo]) / (rin[lo + 1] - rin[lo]);
    *a = lo;
    *t = tt < 0 ? 0.0 : tt > 1 ? 1.0 : tt;
}

static double mag2(double complex z)
{
    return creal(z) * creal(z) + cimag(z) * cimag(z);
}

wr_status wr_gl_demodulate(const wr_grid *g, size_t nr_in, size_t nt_in,
                           const double *r_in, const double *zeta,
                           const wr_gl_demod_options *o,
                           double complex *psi, wr_gl_demod_info *info)
{
    static const char *fn = "wr_gl_demodulate";
    WR_TRY(wr_check_ptr(g, fn, "grid"));
    WR_TRY(wr_check_ptr(r_in, fn, "r_in"));
    WR_TRY(wr_check_ptr(zeta, fn, "zeta"));
    WR_TRY(wr_check_ptr(psi, fn, "psi"));
    wr_gl_demod_options dflt;
    wr_gl_demod_options_default(&dflt);
    if (!o)
        o = &dflt;
    if (g->sector != 1)
        return wr_fail(WR_EINVAL, "%s: the GL grid is a %u-fold sector; a "
                       "demodulated pattern needs the full circle", fn,
                       g->sector);
    if (nr_in < 1 || nt_in < 8)
        return wr_fail(WR_EINVAL, "%s: input shape %zu x %zu: need nr_in >= 1 "
                       "and nt_in >= 8", fn, nr_in, nt_in);
    WR_TRY(check_radii(fn, nr_in, r_in));
    if (o->carrier < 0 || o->band < 0)
        return wr_fail(WR_EINVAL, "%s: carrier = %d and band = %d must be >= 0 "
                       "(0: automatic)", fn, o->carrier, o->band);
    const size_t nr = g->nr, M = g->ntheta;
    const double tol = 1e-12 * r_in[nr_in - 1];
    if (g->r[0] < r_in[0] - tol || g->r[nr - 1] > r_in[nr_in - 1] + tol)
        return wr_fail(WR_EDOMAIN, "%s: GL radii [%g, %g] are not inside the "
                       "input radii [%g, %g]", fn, g->r[0], g->r[nr - 1],
                       r_in[0], r_in[nr_in - 1]);
    for (size_t k = 0; k < nr_in * nt_in; k++)
        if (!isfinite(zeta[k]))
            return wr_fail(WR_EINVAL, "%s: zeta[%zu][%zu] = %g is not finite",
                           fn, k / nt_in, k % nt_in, zeta[k]);
    /* input rings that the GL radii need */
    size_t a0, a1;
    double t0, t1;
    bracket(nr_in, r_in, g->r[0], &a0, &t0);
    bracket(nr_in, r_in, g->r[nr - 1], &a1, &t1);
    size_t used_hi = (a1 + 1 < nr_in && t1 > 0) ? a1 + 1 : a1;
    size_t nu = used_hi - a0 + 1, nk = nt_in / 2 + 1;
    const long kmax = (long)(nt_in - 1) / 2; /* highest non-Nyquist mode */
    size_t need = wr_bytes_add(wr_bytes(wr_bytes(nu, nk), sizeof(fftw_complex)),
                               wr_bytes(nt_in + nk + M, sizeof(fftw_complex)));
    WR_TRY(wr_check_memory(fn, "the demodulation spectra", need));
    fftw_complex *spec = fftw_malloc(nu * nk * sizeof *spec);
    double *rin = fftw_malloc(nt_in * sizeof *rin);
    fftw_complex *rout = fftw_malloc(nk * sizeof *rout);
    fftw_complex *gbuf = fftw_malloc(M * sizeof *gbuf);
    fftw_plan fw = NULL, bw = NULL;
    wr_status s = WR_OK;
    if (!spec || !rin || !rout || !gbuf) {
        s = wr_fail(WR_ENOMEM, "%s: out of memory", fn);
        goto done;
    }
    fw = fftw_plan_dft_r2c_1d((int)nt_in, rin, rout, FFTW_ESTIMATE);
    bw = fftw_plan_dft_1d((int)M, gbuf, gbuf, FFTW_BACKWARD, FFTW_ESTIMATE);
    if (!fw || !bw) {
        s = wr_fail(WR_EFAILED, "%s: FFTW planning failed", fn);
        goto done;
    }
    for (size_t u = 0; u < nu; u++) {
        memcpy(rin, zeta + (a0 + u) * nt_in, nt_in * sizeof *rin);
        fftw_execute(fw);
        memcpy(spec + u * nk, rout, nk * sizeof *rout);
    }
    /* carrier: dominant mode k >= 3 of the ring-summed power */
    long ma = o->carrier;
    if (ma >= 1 && ma > kmax - 1) {
        s = wr_fail(WR_EINVAL, "%s: carrier = %ld must be below %ld (the "
                    "input's highest mode, nt_in = %zu)", fn, ma, kmax, nt_in);
        goto done;
    }
    if (ma == 0) {
        double best = -1.0;
        for (long k = 3; k <= kmax; k++) {
            double pw = 0.0;
            for (size_t u = 0; u < nu; u++)
                pw += mag2(spec[u * nk + (size_t)k]);
            if (pw > best) {
                best = pw;
                ma = k;
            }
        }
        if (!(best > 0)) {
            s = wr_fail(WR_EDOMAIN, "%s: zeta has no power at modes k >= 3 on "
                        "the rings of the GL grid: no carrier", fn);
            goto done;
        }
    }
    long bmax = ma - 1;
    if (kmax - ma < bmax)
        bmax = kmax - ma;
    if ((long)(M - 1) / 2 < bmax)
        bmax = (long)(M - 1) / 2;
    long band = o->band;
    if (band == 0)
        band = ma / 2 < bmax ? ma / 2 : bmax;
    if (band < 1 || band > bmax) {
        s = wr_fail(WR_EDOMAIN, "%s: band = %ld about carrier %ld: need 1 <= "
                    "band <= %ld (band < carrier, carrier + band below the "
                    "input Nyquist %zu, 2 band < GL ntheta %zu)", fn, band, ma,
                    bmax, nt_in / 2, M);
        goto done;
    }
    double pin = 0.0, pall = 0.0;
    for (size_t u = 0; u < nu; u++)
        for (long k = 1; k <= kmax; k++) {
            double pw = mag2(spec[u * nk + (size_t)k]);
            pall += pw;
            if (labs(k - ma) <= band)
                pin += pw;
        }
    const double sc = 2.0 / (double)nt_in;
    for (size_t i = 0; i < nr; i++) {
        size_t a;
        double t;
        bracket(nr_in, r_in, g->r[i], &a, &t);
        size_t ua = a - a0, ub = (t > 0 && a + 1 < nr_in) ? ua + 1 : ua;
        memset(gbuf, 0, M * sizeof *gbuf);
        for (long n = -band; n <= band; n++) {
            double complex fa = spec[ua * nk + (size_t)(ma + n)];
            double complex fb = spec[ub * nk + (size_t)(ma + n)];
            size_t bin = (size_t)(n < 0 ? n + (long)M : n);
            gbuf[bin] = CMPLX(sc * ((1.0 - t) * creal(fa) + t * creal(fb)),
                              sc * ((1.0 - t) * cimag(fa) + t * cimag(fb)));
        }
        fftw_execute(bw);
        for (size_t j = 0; j < M; j++)
            psi[i * M + j] = gbuf[j];
    }
    if (info) {
        info->carrier = (int)ma;
        info->band = (int)band;
        info->captured = pall > 0 ? pin / pall : NAN;
    }
done:
    if (fw)
        fftw_destroy_plan(fw);
    if (bw)
        fftw_destroy_plan(bw);
    fftw_free(spec);
    fftw_free(rin);
    fftw_free(rout);
    fftw_free(gbuf);
    return s;
}

/* Linear interpolation of v at the n midpoints rm (clamped at the ends). */
static double interp(size_t n, const double *rm, const double *v, double r)
{
    if (r <= rm[0])
        return v[0];
    if (r >= rm[n - 1])
        return v[n - 1];
    size_t a;
    double t;
    bracket(n, rm, r, &a, &t);
    return (1.0 - t) * v[a] + t * v[a + 1];
}

wr_status wr_gl_background_relax(wr_relax *rx, const wr_grid *g,
                                 double *sigma_rr, double *phi2,
                                 double *sigma_tt_abs, double *m_bar)
{
    static const char *fn = "wr_gl_background_relax";
    WR_TRY(wr_check_ptr(rx, fn, "rx"));
    WR_TRY(wr_check_ptr(g, fn, "grid"));
    WR_TRY(wr_check_ptr(sigma_rr, fn, "sigma_rr"));
    WR_TRY(wr_check_ptr(phi2, fn, "phi2"));
    WR_TRY(wr_check_ptr(sigma_tt_abs, fn, "sigma_tt_abs"));
    WR_TRY(wr_check_ptr(m_bar, fn, "m_bar"));
    size_t nr, nt;
    wr_params p;
    WR_TRY(wr_relax_shape(rx, &nr, &nt));
    WR_TRY(wr_relax_params(rx, &p, NULL));
    WR_TRY(wr_check_memory(fn, "the relaxed state", wr_bytes_add(
        wr_bytes(nr, nt * sizeof(double)), wr_bytes(5 * nr, sizeof(double)))));
    double *ur = malloc(nr * nt * sizeof *ur), *buf = malloc(5 * nr * sizeof *buf);
    wr_status s = WR_OK;
    if (!ur || !buf) {
        s = wr_fail(WR_ENOMEM, "%s: out of memory", fn);
        goto done;
    }
    double *r = buf, *rm = buf + nr, *srr = buf + 2 * nr, *stt = buf + 3 * nr,
           *ph = buf + 4 * nr;
    if ((s = wr_relax_radii(rx, r)) != WR_OK ||
        (s = wr_relax_get_state(rx, ur, NULL, NULL)) != WR_OK ||
        (s = wr_relax_stresses(rx, rm, srr, stt)) != WR_OK)
        goto done;
    if (g->r[0] < r[0] * (1 - 1e-12) || g->r[g->nr - 1] > r[nr - 1] * (1 + 1e-12)) {
        s = wr_fail(WR_EDOMAIN, "%s: GL radii [%g, %g] are not inside the "
                    "sheet's [%g, %g]", fn, g->r[0], g->r[g->nr - 1], r[0],
                    r[nr - 1]);
        goto done;
    }
    /* Wasted hoop length at the midpoints: the ring-averaged hoop strain
     * minus what u_r imposes, e_tt - <u_r>/r, with e_tt = (sigma_tt -
     * nu sigma_rr)/Y from the stresses; for the discrete strains of
     * relax.h this is exactly <(d_theta zeta)^2>/(2 r^2) at the midpoint. */
    for (size_t i = 0; i + 1 < nr; i++) {
        double u = 0.0;
        for (size_t j = 0; j < nt; j++)
            u += ur[i * nt + j] + ur[(i + 1) * nt + j];
        u /= 2.0 * (double)nt;
        ph[i] = (stt[i] - p.nu * srr[i]) / p.stretch - u / rm[i];
    }
    double mfac = pow(p.bo / p.eps, 0.25);
    for (size_t i = 0; i < g->nr; i++) {
        double ri = g->r[i];
        sigma_rr[i] = interp(nr - 1, rm, srr, ri);
        double st = interp(nr - 1, rm, stt, ri);
        sigma_tt_abs[i] = st < 0 ? -st : 0.0;
        double f = interp(nr - 1, rm, ph, ri);
        phi2[i] = f > 0 ? f : 0.0;
        m_bar[i] = ri * mfac;
        if (!(sigma_rr[i] > 0) || !isfinite(sigma_rr[i])) {
            s = wr_fail(WR_EDOMAIN, "%s: the relaxed sheet's ring-averaged "
                        "sigma_rr = %g at r = %g is not positive: no GL "
                        "background there", fn, sigma_rr[i], ri);
            goto done;
        }
    }
    s = wr_check_result(phi2, g->nr, fn, "phi2");
done:
    free(ur);
    free(buf);
    return s;
}

wr_status wr_gl_c_bar(const wr_gl *gl, double *c_bar)
{
    WR_TRY(wr_check_ptr(gl, "wr_gl_c_bar", "gl"));
    WR_TRY(wr_check_ptr(c_bar, "wr_gl_c_bar", "c_bar"));
    const wr_grid *g = gl->g;
    double s = 0.0, c = 2.0 * sqrt(gl->B * gl->K);
    for (size_t i = 0; i < g->nr; i++)
        s += g->w[i] * g->r[i] * gl->phi2[i];
    *c_bar = 2.0 * M_PI * c * s;
    return WR_OK;
}
