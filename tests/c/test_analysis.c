/* Tests of the pattern analysis (analysis.h; docs/theory.md Sec. 7, SI 7B/7D)
 * on synthetic fields with known answers:
 *  - a dislocation field zeta = A cos(m1 theta + s arg(z - z0)),
 *    z = r e^{i theta}: m = m1 inside r0, m1 + s outside, one defect of sign
 *    s at z0 (the winding of arg(z - z0) around a ring is 1 iff r > r0);
 *  - cos(m theta) cos(n theta): ell_par / lambda = m / (2n) exactly, by the
 *    two-peak estimate (peaks m -+ n) and by the envelope (2n sectors);
 *  - the paper's example k1 = 55, k2 = 92: 147/74 = 1.986 (printed "2.0");
 *  - the same with white Gaussian noise at signal-to-noise power ratio 10
 *    (noise sigma = signal rms / sqrt(10)), from a fixed seed;
 *  - classification thresholds, and every argument rejection;
 *  - issue 12's fields: amplitude lobes and sectors of duty 0.4, 0.5, 0.6, 0.9
 *    on m = 72 (no defects, defect-free, zone widths), a ring of four
 *    dislocations in an amplitude-suppressed buffer (count, sign, radius),
 *    flat sheets (noise only), NaN for every missing value, and the extent
 *    L_measured / L_fit on the slaved amplitude profile. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NT 512
#define NR 41

/* Deterministic Gaussian noise (xorshift64* + Box-Muller). */
static unsigned long long rng_state = 88172645463325252ULL;
static double urand(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return ((rng_state * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}
static double grand(void)
{
    double u = urand(), v = urand();
    if (u < 1e-300)
        u = 1e-300;
    return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

/* Add noise at power SNR `snr` relative to the field's rms. */
static void add_noise(double *f, size_t n, double snr, unsigned long long seed)
{
    rng_state = seed;
    double s = 0;
    for (size_t q = 0; q < n; q++)
        s += f[q] * f[q];
    double sigma = sqrt(s / (double)n / snr);
    for (size_t q = 0; q < n; q++)
        f[q] += sigma * grand();
}

static void radii(double *r, size_t nr, double r0, double r1)
{
    for (size_t i = 0; i < nr; i++)
        r[i] = r0 + (r1 - r0) * (double)i / (double)(nr - 1);
}

/* Dislocation of sign s at (rd, thd) on carrier m1, core size `core`. */
static void dislocation(double *f, const double *r, size_t nr, int m1, int s,
                        double rd, double thd, double core)
{
    double complex z0 = rd * cexp(I * thd);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT;
            double complex z = r[i] * cexp(I * th);
            double d = cabs(z - z0);
            f[i * NT + j] = tanh(d / core) * cos(m1 * th + s * carg(z - z0));
        }
}

static void modulated(double *f, size_t nr, int m, int n)
{
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT;
            f[i * NT + j] = cos(m * th) * cos(n * th);
        }
}

static void check_dislocation(int s, double snr)
{
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    double macf[NR], mdom[NR], mc[NR];
    radii(r, NR, 1.0, 2.0);
    const int m1 = 30;
    const double rd = 1.512, thd = 1.0;
    dislocation(f, r, NR, m1, s, rd, thd, 0.05);
    if (snr > 0)
        add_noise(f, NR * NT, snr, 12345);
    wr_analysis *a;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    assert_ok(wr_analysis_wrinkle_number(a, f, macf, mdom, mc));
    for (size_t i = 0; i < NR; i++) {
        if (fabs(r[i] - rd) < 0.15)
            continue;
        double want = r[i] < rd ? m1 : m1 + s;
        assert_close(mdom[i], want, 0, 0);
        assert_close(round(macf[i]), want, 0, 0);
        assert_close(macf[i], want, 0, 0.25);
    }
    wr_defect d[8];
    size_t nd = 0;
    assert_ok(wr_analysis_defects(a, f, d, 8, &nd));
    assert_int_equal(nd, 1);
    assert_int_equal(d[0].sign, s);
    /* a core sits in a small unresolved region: its node of least |Psi| */
    assert_close(d[0].r, rd, 0, r[1] - r[0]);
    assert_close(d[0].theta, thd, 0, 3 * 2 * M_PI / NT);
    wr_analysis_summary sm;
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.n_defects, 1);
    assert_int_equal(sm.net_charge, s);
    assert_close(sm.m_inner, m1, 0, 0.05); /* band carriers */
    assert_close(sm.m_outer, m1 + s, 0, 0.05);
    assert_int_equal(sm.dm, s);
    wr_analysis_destroy(a);
    free(f);
}

static void test_dislocation_plus(void **st) { (void)st; check_dislocation(+1, 0); }
static void test_dislocation_minus(void **st) { (void)st; check_dislocation(-1, 0); }
static void test_dislocation_noise(void **st)
{
    (void)st;
    check_dislocation(+1, 10.0);
    check_dislocation(-1, 10.0);
}

static void check_modulated(int m, int n, double snr)
{
    const size_t nr = 5;
    double r[5], *f = malloc(nr * NT * sizeof *f), ell[5];
    size_t ns[5];
    wr_ring_zones z[5];
    wr_fourier_peaks fp[5];
    radii(r, nr, 1.0, 1.5);
    modulated(f, nr, m, n);
    if (snr > 0)
        add_noise(f, nr * NT, snr, 777);
    wr_analysis *a;
    assert_ok(wr_analysis_create(nr, NT, r, NULL, &a));
    assert_ok(wr_analysis_fourier_peaks(a, f, fp));
    assert_ok(wr_analysis_ell_par(a, f, ell, ns));
    assert_ok(wr_analysis_zones(a, f, z));
    double want = (double)m / (2.0 * n);
    for (size_t i = 0; i < nr; i++) {
        assert_close(fp[i].k1, m - n, 0, 0);
        assert_close(fp[i].k2, m + n, 0, 0);
        assert_close(fp[i].ell_par_over_lambda, want, 1e-14, 0);
        assert_int_equal(ns[i], 2 * n);
        assert_int_equal(z[i].n_buffers, 2 * n);
        assert_int_equal(z[i].spacing_ok, 1);
        /* ell_par = node spacing m/(2n) = the two-peak value; the zone
         * width (|cos| >= 1/2, every lobe has the ring's peak) and the
         * half-height width are 2/3 of it (the envelope smoothing and
         * sampling cost < 1%) */
        assert_close(ell[i], want, snr > 0 ? 0.02 : 1e-12, 0);
        assert_true(z[i].ell_par_over_lambda == ell[i]);
        assert_close(z[i].halfheight_width_over_lambda, 2.0 / 3.0 * want,
                     snr > 0 ? 0.05 : 0.01, 0);
        assert_close(z[i].zone_width_over_lambda, 2.0 / 3.0 * want,
                     snr > 0 ? 0.05 : 0.01, 0);
    }
    wr_analysis_summary sm;
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_close(sm.m_mean, m, snr > 0 ? 0.02 : 1e-12, 0);
    wr_analysis_destroy(a);
    free(f);
}

static void test_modulated(void **st)
{
    (void)st;
    check_modulated(60, 10, 0);
    check_modulated(48, 4, 0);
    check_modulated(100, 5, 0);
}

static void test_modulated_noise(void **st)
{
    (void)st;
    check_modulated(60, 10, 10.0);
    check_modulated(48, 4, 10.0);
}

static void test_paper_example(void **st)
{
    (void)st;
    double v;
    assert_ok(wr_fourier_ell_par_over_lambda(55, 92, &v));
    assert_close(v, 147.0 / 74.0, 1e-15, 0);
    assert_close(round(v * 100) / 100, 1.99, 0, 1e-12);
    /* the same from a spectrum, with the paper's split at 70 and auto */
    const size_t nr = 3;
    double r[3], f[3 * NT];
    radii(r, nr, 1.0, 1.2);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT;
            f[i * NT + j] = 0.5 * cos(55 * th) + 0.45 * cos(92 * th + 0.3);
        }
    add_noise(f, nr * NT, 10.0, 99);
    for (int mode = 0; mode < 2; mode++) {
        wr_analysis_params p;
        wr_analysis_params_default(&p);
        p.fourier_split = mode ? 70.0 : 0.0;
        wr_analysis *a;
        wr_fourier_peaks fp[3];
        assert_ok(wr_analysis_create(nr, NT, r, &p, &a));
        assert_ok(wr_analysis_fourier_peaks(a, f, fp));
        for (size_t i = 0; i < nr; i++) {
            assert_close(fp[i].k1, 55, 0, 0);
            assert_close(fp[i].k2, 92, 0, 0);
            assert_close(fp[i].ell_par_over_lambda, 147.0 / 74.0, 1e-15, 0);
        }
        wr_analysis_destroy(a);
    }
}

/* Pure cosine: no two-peak estimate, one sector, m exact, sub-sample ACF. */
static void test_pure_cosine(void **st)
{
    (void)st;
    const size_t nr = 4;
    double r[4], f[4 * NT], macf[4], mdom[4], ell[4];
    wr_fourier_peaks fp[4];
    radii(r, nr, 1.0, 2.0);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++)
            f[i * NT + j] = 0.3 + cos((37 + 10 * (int)i) * 2 * M_PI * j / NT + 0.4);
    wr_analysis *a;
    assert_ok(wr_analysis_create(nr, NT, r, NULL, &a));
    assert_ok(wr_analysis_wrinkle_number(a, f, macf, mdom, NULL));
    assert_ok(wr_analysis_fourier_peaks(a, f, fp));
    assert_ok(wr_analysis_ell_par(a, f, ell, NULL));
    for (size_t i = 0; i < nr; i++) {
        double m = 37 + 10 * (double)i;
        assert_close(mdom[i], m, 0, 0);
        assert_close(macf[i], m, 1e-9, 0); /* cosine fit is exact here */
        assert_true(isnan(fp[i].k1) && isnan(fp[i].k2));
        assert_true(isnan(fp[i].ell_par_over_lambda));
        assert_true(isnan(ell[i])); /* no buffer: no zone, never m */
    }
    wr_analysis_destroy(a);
}

/* Flat rings (outside the wrinkled zone) give NaN and no defects. */
static void test_flat_rings(void **st)
{
    (void)st;
    const size_t nr = 10;
    double r[10], f[10 * NT], macf[10];
    radii(r, nr, 1.0, 3.0);
    rng_state = 5;
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++)
            f[i * NT + j] = i < 5 ? cos(20 * 2 * M_PI * j / NT)
                                  : 1e-4 * grand();
    wr_analysis *a;
    assert_ok(wr_analysis_create(nr, NT, r, NULL, &a));
    assert_ok(wr_analysis_wrinkle_number(a, f, macf, NULL, NULL));
    for (size_t i = 0; i < nr; i++) {
        if (i < 5)
            assert_close(macf[i], 20, 1e-9, 0);
        else
            assert_true(isnan(macf[i]));
    }
    size_t nd;
    assert_ok(wr_analysis_defects(a, f, NULL, 0, &nd));
    assert_int_equal(nd, 0);
    /* an all-zero field: every ring flat */
    memset(f, 0, sizeof f);
    wr_analysis_summary sm;
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.n_wrinkled, 0);
    assert_int_equal(sm.pattern, WR_PATTERN_FLAT);
    assert_string_equal(wr_pattern_class_name(sm.pattern), "flat");
    wr_analysis_destroy(a);
}

/* Classification: a defect-free pattern (constant m) and a defect-rich
 * one whose m grows from 30 to 36 through six dislocations. */
static void test_classification(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    radii(r, NR, 1.0, 2.0);
    modulated(f, NR, 40, 0);
    wr_analysis *a;
    wr_analysis_summary sm;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.n_defects, 0);
    assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_FREE);
    assert_string_equal(wr_pattern_class_name(sm.pattern), "defect-free");
    /* six +1 dislocations at distinct radii and angles */
    for (size_t i = 0; i < NR; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT, ph = 30 * th, amp = 1;
            double complex z = r[i] * cexp(I * th);
            for (int k = 0; k < 6; k++) {
                double complex zk = (1.11 + 0.15 * k) * cexp(I * (0.5 + k));
                ph += carg(z - zk);
                amp *= tanh(cabs(z - zk) / 0.05);
            }
            f[i * NT + j] = amp * cos(ph);
        }
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.n_defects, 6);
    assert_int_equal(sm.net_charge, 6);
    assert_close(sm.m_inner, 30, 0, 0.05);
    assert_close(sm.m_outer, 36, 0, 0.05);
    assert_int_equal(sm.dm, 6);
    assert_true(sm.defects_per_wrinkle > 0.15);
    assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_RICH);
    assert_string_equal(wr_pattern_class_name(sm.pattern), "defect-rich");
    assert_string_equal(wr_pattern_class_name((wr_pattern_class)7), "unknown");
    wr_analysis_destroy(a);
    /* the threshold decides: one defect over m ~ 30 (0.033 per wrinkle) */
    dislocation(f, r, NR, 30, 1, 1.512, 1.0, 0.05);
    wr_analysis_params p;
    wr_analysis_params_default(&p);
    assert_ok(wr_analysis_create(NR, NT, r, &p, &a));
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_FREE);
    wr_analysis_destroy(a);
    p.defect_rich_threshold = 0.03;
    assert_ok(wr_analysis_create(NR, NT, r, &p, &a));
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_RICH);
    wr_analysis_destroy(a);
    free(f);
}

/* Demodulation: Psi of cos(m theta + phi0) with carrier m is exp(i phi0). */
static void test_demodulate(void **st)
{
    (void)st;
    const size_t nr = 3;
    double r[3], f[3 * NT], psi[2 * 3 * NT];
    radii(r, nr, 1.0, 2.0);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++)
            f[i * NT + j] = 2.0 * cos(25 * 2 * M_PI * j / NT + 0.7 * (double)i);
    wr_analysis *a;
    long mu = -1;
    assert_ok(wr_analysis_create(nr, NT, r, NULL, &a));
    assert_ok(wr_analysis_demodulate(a, f, 0, psi, &mu));
    assert_int_equal(mu, 25);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j += 37) {
            assert_close(psi[2 * (i * NT + j)], 2 * cos(0.7 * i), 0, 1e-12);
            assert_close(psi[2 * (i * NT + j) + 1], 2 * sin(0.7 * i), 0, 1e-12);
        }
    /* carrier 24: Psi = 2 exp(i (theta + phi0)) */
    assert_ok(wr_analysis_demodulate(a, f, 24, psi, NULL));
    double th = 2 * M_PI * 100 / NT;
    assert_close(psi[2 * (NT + 100)], 2 * cos(th + 0.7), 0, 1e-12);
    assert_close(psi[2 * (NT + 100) + 1], 2 * sin(th + 0.7), 0, 1e-12);
    assert_status(wr_analysis_demodulate(a, f, -1, psi, NULL), WR_EINVAL);
    assert_status(wr_analysis_demodulate(a, f, NT / 2, psi, NULL), WR_EINVAL);
    assert_status(wr_analysis_demodulate(a, f, 0, NULL, NULL), WR_EINVAL);
    assert_true(strstr(wr_analysis_errmsg(a), "psi") != NULL);
    wr_analysis_destroy(a);
}

static void test_rejections(void **st)
{
    (void)st;
    double r[4] = {1, 2, 3, 4}, f[4 * 64];
    wr_analysis *a = (wr_analysis *)1;
    wr_analysis_params p, d;
    wr_analysis_params_default(&d);
    assert_status(wr_analysis_create(4, 64, r, NULL, NULL), WR_EINVAL);
    assert_status(wr_analysis_create(4, 64, NULL, NULL, &a), WR_EINVAL);
    assert_null(a);
    assert_status(wr_analysis_create(0, 64, r, NULL, &a), WR_EINVAL);
    assert_status(wr_analysis_create(4, 15, r, NULL, &a), WR_EINVAL);
    double bad[4] = {1, 2, 2, 4};
    assert_status(wr_analysis_create(4, 64, bad, NULL, &a), WR_EINVAL);
    bad[2] = NAN;
    assert_status(wr_analysis_create(4, 64, bad, NULL, &a), WR_EINVAL);
    bad[0] = 0;
    assert_status(wr_analysis_create(4, 64, bad, NULL, &a), WR_EINVAL);
    p = d; p.highpass_kmin = 0;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.highpass_kmin = 16;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.ring_amp_frac = 1;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.band_frac = 0;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.envelope_lo = 0.7;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.two_peak_min_ratio = NAN;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.fourier_split = 32;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.defect_rich_threshold = 0;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.amp_floor = -1;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.peak_snr = NAN;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.noise_rms = INFINITY;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.resolve_frac = 1;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    p = d; p.resolve_snr = -0.5;
    assert_status(wr_analysis_create(4, 64, r, &p, &a), WR_EINVAL);
    assert_true(strstr(wr_last_error(), "resolve_snr") != NULL);
    assert_ok(wr_analysis_create(4, 64, r, NULL, &a));
    assert_string_equal(wr_analysis_errmsg(a), "");
    for (size_t q = 0; q < 4 * 64; q++)
        f[q] = cos(0.5 * (double)q);
    double m[4];
    wr_fourier_peaks fp[4];
    wr_analysis_summary sm;
    size_t nd;
    assert_status(wr_analysis_wrinkle_number(NULL, f, m, NULL, NULL), WR_EINVAL);
    assert_status(wr_analysis_wrinkle_number(a, NULL, m, NULL, NULL), WR_EINVAL);
    f[70] = INFINITY;
    assert_status(wr_analysis_wrinkle_number(a, f, m, NULL, NULL), WR_EINVAL);
    assert_true(strstr(wr_analysis_errmsg(a), "field[1][6]") != NULL);
    f[70] = 0;
    assert_ok(wr_analysis_wrinkle_number(a, f, NULL, NULL, NULL));
    assert_status(wr_analysis_fourier_peaks(a, f, NULL), WR_EINVAL);
    assert_status(wr_analysis_fourier_peaks(a, NULL, fp), WR_EINVAL);
    assert_status(wr_analysis_defects(a, f, NULL, 0, NULL), WR_EINVAL);
    assert_status(wr_analysis_defects(a, f, NULL, 3, &nd), WR_EINVAL);
    assert_status(wr_analysis_ell_par(a, f, NULL, NULL), WR_EINVAL);
    assert_status(wr_analysis_zones(a, f, NULL), WR_EINVAL);
    assert_status(wr_analysis_zones(NULL, f, (wr_ring_zones *)f), WR_EINVAL);
    assert_status(wr_analysis_zones(a, NULL, (wr_ring_zones *)f), WR_EINVAL);
    assert_status(wr_analysis_summarize(a, f, NULL), WR_EINVAL);
    assert_status(wr_analysis_summarize(a, NULL, &sm), WR_EINVAL);
    double v;
    assert_status(wr_fourier_ell_par_over_lambda(55, 55, &v), WR_EINVAL);
    assert_status(wr_fourier_ell_par_over_lambda(0, 55, &v), WR_EINVAL);
    assert_status(wr_fourier_ell_par_over_lambda(NAN, 55, &v), WR_EINVAL);
    assert_status(wr_fourier_ell_par_over_lambda(5, 55, NULL), WR_EINVAL);
    wr_analysis_destroy(a);
    wr_analysis_destroy(NULL);
    assert_string_equal(wr_analysis_errmsg(NULL), "");
    wr_analysis_params_default(NULL);
}

/* Noise at 5% of the pattern's largest amplitude (sigma = 0.05 A_max). */
static void add_noise_abs(double *f, size_t n, double sigma,
                          unsigned long long seed)
{
    rng_state = seed;
    for (size_t q = 0; q < n; q++)
        f[q] += sigma * grand();
}

/* issue 12's patterns on m = 72, 41 rings on [1, 2], 512 angles:
 * kind 0: amplitude lobes cos(72 t) cos(3 t + 0.2 (r - 1));
 * kind 1: six sectors of duty d, A = (1 + tanh((d pi/6 - |t - t_k|) /
 *         (lambda/4)))/2 about the centres t_k = k pi/3, times cos(72 t). */
static void lobes_or_sectors(double *f, const double *r, int kind, double d)
{
    const double lam = 2 * M_PI / 72;
    for (size_t i = 0; i < NR; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT, A;
            if (kind == 0) {
                A = cos(3 * th + 0.2 * (r[i] - 1));
            } else {
                double dt = carg(cexp(I * 6 * th)) / 6; /* to nearest centre */
                A = 0.5 * (1 + tanh((d * M_PI / 6 - fabs(dt)) / (lam / 4)));
            }
            f[i * NT + j] = A * cos(72 * th);
        }
}

/* Zero defects, defect-free, six buffers, ell_par (the buffer spacing)
 * 12 = 72 / 6 to 2% (1e-9 without noise), zone and half-height widths
 * within 10% (4% without noise) of the known answers: sectors 12 d wide
 * (A crosses 1/2 at the duty's edges; duty 0.5: 6), lobes (2/3) 12 = 8
 * (|cos| >= 1/2 over 2/3 of a lobe; the spacing 12 is the two-peak
 * estimate 144 / 12).  With and without 5% noise. */
static void test_lobes_and_sectors(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    wr_ring_zones z[NR];
    radii(r, NR, 1.0, 2.0);
    const double duty[] = {0, 0.4, 0.5, 0.6, 0.9};
    for (int c = 0; c < 5; c++)
        for (int noisy = 0; noisy < 2; noisy++) {
            lobes_or_sectors(f, r, c == 0 ? 0 : 1, duty[c]);
            if (noisy)
                add_noise_abs(f, NR * NT, 0.05, 1000 + (unsigned)c);
            wr_analysis *a;
            assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
            size_t nd = 99;
            assert_ok(wr_analysis_defects(a, f, NULL, 0, &nd));
            assert_int_equal(nd, 0);
            wr_analysis_summary sm;
            assert_ok(wr_analysis_summarize(a, f, &sm));
            assert_int_equal(sm.n_defects, 0);
            assert_int_equal(sm.net_charge, 0);
            assert_int_equal(sm.dm, 0);
            assert_int_equal(sm.n_wrinkled, NR);
            assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_FREE);
            assert_ok(wr_analysis_zones(a, f, z));
            double want_w = c == 0 ? 8.0 : 12.0 * duty[c];
            for (size_t i = 0; i < NR; i++) {
                assert_int_equal(z[i].n_buffers, 6);
                assert_int_equal(z[i].spacing_ok, 1);
                /* ell_par = buffer spacing 72 / 6 = 12 (k_c / N; the
                 * carrier, a band centroid, is off by < 0.1% from the
                 * aliased images of the sharp sector edges) */
                assert_close(z[i].ell_par_over_lambda, 12.0, noisy ? 0.02 : 0.002, 0);
                assert_close(z[i].zone_width_over_lambda, want_w, 0.10, 0);
                assert_close(z[i].halfheight_width_over_lambda, want_w, 0.10, 0);
                if (!noisy) { /* tighter without noise */
                    assert_close(z[i].zone_width_over_lambda, want_w, 0.04, 0);
                    assert_close(z[i].halfheight_width_over_lambda, want_w, 0.04, 0);
                }
            }
            wr_analysis_destroy(a);
        }
    free(f);
}

/* A ring of four +1 dislocations at r0 = 1.5 (cores tanh(d / 0.03),
 * theta_k = 0.3 + k pi/2) inside an amplitude-suppressed buffer
 * (1 - 0.6 exp(-((r - r0)/0.08)^2)): m = 60 inside, 64 outside.  Reversed
 * (64 -> 60: conj of the phase) gives four -1.  Found with the right count,
 * signs, radius (within one ring spacing) and angles (within 3 samples),
 * with and without 5% noise; dm = +-4 and the class is defect-rich. */
static void test_dislocation_ring(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    radii(r, NR, 1.0, 2.0);
    const double r0 = 1.5;
    for (int sgn = -1; sgn <= 1; sgn += 2)
        for (int noisy = 0; noisy < 2; noisy++) {
            for (size_t i = 0; i < NR; i++)
                for (size_t j = 0; j < NT; j++) {
                    double th = 2 * M_PI * (double)j / NT;
                    double complex z = r[i] * cexp(I * th);
                    double ph = 0, A = 1 - 0.6 * exp(-pow((r[i] - r0) / 0.08, 2));
                    for (int k = 0; k < 4; k++) {
                        double complex zk = r0 * cexp(I * (0.3 + k * M_PI / 2));
                        ph += carg(z - zk);
                        A *= tanh(cabs(z - zk) / 0.03);
                    }
                    /* +1: 60 th + ph (60 -> 64); -1: 64 th - ph (64 -> 60) */
                    double phase = sgn > 0 ? 60 * th + ph : 64 * th - ph;
                    f[i * NT + j] = A * cos(phase);
                }
            if (noisy)
                add_noise_abs(f, NR * NT, 0.05, 4242 + (unsigned)(sgn + 1));
            wr_analysis *a;
            assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
            wr_defect d[16];
            size_t nd;
            assert_ok(wr_analysis_defects(a, f, d, 16, &nd));
            assert_int_equal(nd, 4);
            for (size_t k = 0; k < 4; k++) {
                assert_int_equal(d[k].sign, sgn);
                assert_close(d[k].r, r0, 0, r[1] - r[0]);
                double dth = carg(cexp(I * (d[k].theta - (0.3 + k * M_PI / 2))));
                assert_close(dth, 0, 0, 3 * 2 * M_PI / NT);
            }
            wr_analysis_summary sm;
            assert_ok(wr_analysis_summarize(a, f, &sm));
            assert_int_equal(sm.n_defects, 4);
            assert_int_equal(sm.net_charge, 4 * sgn);
            assert_int_equal(sm.dm, 4 * sgn);
            assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_RICH);
            wr_analysis_destroy(a);
        }
    free(f);
}

/* Flat sheets: white noise of rms 1e-4 (the relaxer's seeded noise) and
 * below, with the default parameters; a smooth residual 1e-6 cos(3 t)/r^2
 * (what a relaxed sheet below onset keeps) is flat once the sheet's
 * amplitude floor is set (wr_analysis_params_for_sheet), and wrinkled
 * without it (a clean spectral peak).  Every value is NaN. */
static void test_flat_sheet(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    radii(r, NR, 1.0, 2.0);
    const double sig[] = {1e-4, 1e-7};
    for (int c = 0; c < 2; c++) {
        for (size_t q = 0; q < NR * NT; q++)
            f[q] = 0;
        add_noise_abs(f, NR * NT, sig[c], 77 + (unsigned)c);
        wr_analysis *a;
        assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
        wr_analysis_summary sm;
        assert_ok(wr_analysis_summarize(a, f, &sm));
        assert_int_equal(sm.n_wrinkled, 0);
        assert_int_equal(sm.pattern, WR_PATTERN_FLAT);
        assert_int_equal(sm.n_defects, 0);
        assert_true(isnan(sm.m_inner) && isnan(sm.m_outer) && isnan(sm.m_mean));
        assert_true(isnan(sm.defects_per_wrinkle));
        wr_wrinkle_extent e;
        assert_ok(wr_analysis_extent(a, f, &e));
        assert_true(isnan(e.L_measured) && isnan(e.L_fit));
        wr_analysis_destroy(a);
    }
    wr_params sp;
    wr_params_default(&sp);
    sp.bo = 30;
    sp.eps = 3e-5;
    sp.stretch = 1e3;
    double scale;
    assert_ok(wr_sheet_amplitude_scale(&sp, &scale));
    /* sqrt(2) (1e-6)^(1/4) / sqrt(1000), by hand */
    assert_close(scale, 1.4142135623730951 * 0.031622776601683794 /
                            31.622776601683793, 1e-14, 0);
    wr_analysis_params p;
    assert_ok(wr_analysis_params_for_sheet(&sp, &p));
    assert_close(p.amp_floor, WR_SHEET_FLAT_FRAC * scale, 1e-15, 0);
    for (size_t i = 0; i < NR; i++)
        for (size_t j = 0; j < NT; j++)
            f[i * NT + j] = 1e-6 * cos(3 * 2 * M_PI * (double)j / NT) /
                            (r[i] * r[i]);
    wr_analysis *a;
    wr_analysis_summary sm;
    assert_ok(wr_analysis_create(NR, NT, r, &p, &a));
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.pattern, WR_PATTERN_FLAT);
    wr_analysis_destroy(a);
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_FREE);
    wr_analysis_destroy(a);
    assert_status(wr_sheet_amplitude_scale(&sp, NULL), WR_EINVAL);
    sp.bo = -1;
    assert_status(wr_sheet_amplitude_scale(&sp, &scale), WR_EINVAL);
    assert_status(wr_analysis_params_for_sheet(&sp, &p), WR_EINVAL);
    free(f);
}

/* Every "no value" is NaN in the C API: a field with one wrinkled ring
 * and flat rings; the flat rings' m, peaks, zone widths and periods are
 * NaN; an unmodulated ring's zone width and period are NaN (never m); a
 * ring without a second peak has NaN peaks. */
static void test_no_value_is_nan(void **st)
{
    (void)st;
    const size_t nr = 6;
    double r[6], f[6 * NT], ma[6], md[6], mc[6], amp[6];
    unsigned char wr[6];
    wr_ring_zones z[6];
    wr_fourier_peaks fp[6];
    radii(r, nr, 1.0, 2.0);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < NT; j++)
            f[i * NT + j] = i < 3 ? cos(40 * 2 * M_PI * (double)j / NT) : 0.0;
    wr_analysis *a;
    assert_ok(wr_analysis_create(nr, NT, r, NULL, &a));
    assert_ok(wr_analysis_wrinkle_number(a, f, ma, md, mc));
    assert_ok(wr_analysis_fourier_peaks(a, f, fp));
    assert_ok(wr_analysis_zones(a, f, z));
    assert_ok(wr_analysis_ring_amplitude(a, f, amp, wr));
    for (size_t i = 0; i < nr; i++) {
        assert_true(isnan(z[i].ell_par_over_lambda) &&
                    isnan(z[i].zone_width_over_lambda) &&
                    isnan(z[i].halfheight_width_over_lambda) &&
                    z[i].n_buffers == 0 && z[i].spacing_ok == 0);
        assert_true(isnan(fp[i].k1) && isnan(fp[i].k2) &&
                    isnan(fp[i].ell_par_over_lambda));
        assert_int_equal(wr[i], i < 3);
        if (i < 3) {
            assert_close(md[i], 40, 0, 0);
            assert_close(amp[i], sqrt(0.5), 1e-12, 0);
        } else {
            assert_true(isnan(ma[i]) && isnan(md[i]) && isnan(mc[i]));
            assert_close(amp[i], 0, 0, 0);
        }
    }
    wr_wrinkle_extent e;
    assert_ok(wr_analysis_extent(a, f, &e));
    /* amplitude falls from sqrt(1/2) at r[2] to 0 at r[3]: 5% crossing */
    assert_close(e.L_measured, r[2] + 0.95 * (r[3] - r[2]), 1e-12, 0);
    assert_true(isnan(e.L_fit) && isnan(e.fit_slope));
    wr_analysis_destroy(a);
}

/* L_measured and the threshold-free L_fit on the slaved profile
 * amp = sqrt(2 r ln(L/r) / Y) / m (r < L), 0 beyond: y = amp^2 m^2 / r is
 * exactly (2/Y) ln(L/r), so the fit returns L and the slope 2/Y to
 * rounding; L_measured is where amp = 0.05 max, from a bisection here. */
static void test_extent_fit(void **st)
{
    (void)st;
    const size_t nr = 200;
    const double L = 2.7, Y = 1e3, m = 50;
    double r[200], amp[200], mm[200];
    radii(r, nr, 1.0, 4.0);
    double amax = 0;
    for (size_t i = 0; i < nr; i++) {
        amp[i] = r[i] < L ? sqrt(2 * r[i] * log(L / r[i]) / Y) / m : 0.0;
        mm[i] = m;
        amax = fmax(amax, amp[i]);
    }
    wr_wrinkle_extent e;
    assert_ok(wr_wrinkle_extent_measure(nr, r, amp, mm, NULL, NULL, &e));
    assert_close(e.L_fit, L, 1e-10, 0);
    assert_close(e.fit_slope, 2 / Y, 1e-9, 0);
    assert_true(e.fit_rings >= 3);
    /* the 5% crossing of the continuous profile, within one grid spacing */
    double lo = 2.0, hi = L;
    for (int it = 0; it < 100; it++) {
        double x = 0.5 * (lo + hi);
        double ax = sqrt(2 * x * log(L / x) / Y) / m;
        if (ax > 0.05 * amax)
            lo = x;
        else
            hi = x;
    }
    assert_close(e.L_measured, lo, 0, r[1] - r[0]);
    assert_close(e.amp_max, amax, 0, 0);
    /* m = NULL: constant m, the same L_fit */
    wr_wrinkle_extent e2;
    assert_ok(wr_wrinkle_extent_measure(nr, r, amp, NULL, NULL, NULL, &e2));
    assert_close(e2.L_fit, L, 1e-10, 0);
    /* an absolute floor above every ring: flat, NaN */
    wr_analysis_params p;
    wr_analysis_params_default(&p);
    p.amp_floor = 2 * amax;
    assert_ok(wr_wrinkle_extent_measure(nr, r, amp, mm, NULL, &p, &e2));
    assert_true(isnan(e2.L_measured) && isnan(e2.L_fit));
    /* rejections */
    amp[3] = -1;
    assert_status(wr_wrinkle_extent_measure(nr, r, amp, mm, NULL, NULL, &e2),
                  WR_EINVAL);
    amp[3] = NAN;
    assert_status(wr_wrinkle_extent_measure(nr, r, amp, mm, NULL, NULL, &e2),
                  WR_EINVAL);
    assert_status(wr_wrinkle_extent_measure(0, r, amp, mm, NULL, NULL, &e2),
                  WR_EINVAL);
    assert_status(wr_wrinkle_extent_measure(nr, r, amp, mm, NULL, NULL, NULL),
                  WR_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dislocation_plus),
        cmocka_unit_test(test_dislocation_minus),
        cmocka_unit_test(test_dislocation_noise),
        cmocka_unit_test(test_modulated),
        cmocka_unit_test(test_modulated_noise),
        cmocka_unit_test(test_paper_example),
        cmocka_unit_test(test_pure_cosine),
        cmocka_unit_test(test_flat_rings),
        cmocka_unit_test(test_classification),
        cmocka_unit_test(test_demodulate),
        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_lobes_and_sectors),
        cmocka_unit_test(test_dislocation_ring),
        cmocka_unit_test(test_flat_sheet),
        cmocka_unit_test(test_no_value_is_nan),
        cmocka_unit_test(test_extent_fit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
