/* Tests of the buffer measures of the pattern analysis (analysis.h:
 * "Buffers, ell_par and zones" and the defects inside buffers;
 * src/analysis/analysis_zones.c, src/analysis/analysis_buffers.c; docs/analysis.md), on
 * synthetic fields with answers computed independently:
 *  - beats zeta = cos k1 theta + cos k2 theta (two families) with 3% noise
 *    on a polar grid over [1, 2]: ell_par / lambda = (k1 + k2) / (2 (k2 -
 *    k1)) (the envelope |2 cos((k2 - k1) theta / 2)| has k2 - k1 nodes, the
 *    carrier is (k1 + k2) / 2) for five pairs including the paper's 55 / 92;
 *  - rings with fewer than WR_MIN_BUFFERS buffers: no spacing (NaN, flag 0)
 *    but their count and widths;
 *  - six dislocations, one inside each of six radial buffers of 10%
 *    amplitude that cross the whole zone, with 2% noise: six defects of
 *    sign +1 (m 60 -> 66) within one ring spacing of their radius and half
 *    a buffer of their angle, net charge = dm = 6; reversed (66 -> 60): six
 *    -1.  Without the slip tracking these gave 0 defects, 6 open regions. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define NT 512
#define NR 49  /* spacing 0.025 on [0.9, 2.1] (buffers), 1/48 on [1, 2] */

static double gauss(uint64_t *st)
{
    double u = 0.5 * (wr_test_urand(st) + 1.0), v = 0.5 * (wr_test_urand(st) + 1.0);
    if (u < 1e-300)
        u = 1e-300;
    return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

static void radii(double *r, size_t nr, double r0, double r1)
{
    for (size_t i = 0; i < nr; i++)
        r[i] = r0 + (r1 - r0) * (double)i / (double)(nr - 1);
}

/* Beats of two families with noise of rms 0.03 (each family amplitude 1):
 * ell_par within 6% of (k1 + k2) / (2 (k2 - k1)) on every ring, N = k2 - k1
 * buffers, the carrier (k1 + k2) / 2 to 1%, the two-peak value exact. */
static void test_beats(void **st)
{
    (void)st;
    const int pairs[5][2] = {{55, 92}, {40, 50}, {60, 72}, {35, 60}, {100, 130}};
    double r[NR], *f = malloc(NR * NT * sizeof *f), ell[NR], mc[NR];
    size_t nb[NR];
    wr_fourier_peaks fp[NR];
    radii(r, NR, 1.0, 2.0);
    for (int c = 0; c < 5; c++) {
        const int k1 = pairs[c][0], k2 = pairs[c][1];
        uint64_t seed = 1000 + (uint64_t)c;
        for (size_t i = 0; i < NR; i++)
            for (size_t j = 0; j < NT; j++) {
                double th = 2 * M_PI * (double)j / NT;
                f[i * NT + j] = cos(k1 * th) + cos(k2 * th + 0.1 * (double)i) +
                                0.03 * gauss(&seed);
            }
        double want = (k1 + k2) / (2.0 * (k2 - k1)), v;
        assert_ok(wr_fourier_ell_par_over_lambda(k1, k2, &v));
        assert_close(v, want, 1e-15, 0);
        wr_analysis *a;
        assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
        assert_ok(wr_analysis_ell_par(a, f, ell, nb));
        assert_ok(wr_analysis_wrinkle_number(a, f, NULL, NULL, mc));
        assert_ok(wr_analysis_fourier_peaks(a, f, fp));
        for (size_t i = 0; i < NR; i++) {
            assert_int_equal(nb[i], (size_t)(k2 - k1));
            assert_close(ell[i], want, 0.06, 0);
            assert_close(mc[i], 0.5 * (k1 + k2), 0.01, 0);
            assert_close(fp[i].ell_par_over_lambda, want, 1e-15, 0);
        }
        wr_analysis_destroy(a);
    }
    free(f);
}

/* cos(72 theta) cos(n theta) with n = 1, 2 (2 and 4 buffers): fewer than
 * WR_MIN_BUFFERS, so no spacing (NaN, spacing_ok 0, never k_c / N), while
 * n_buffers and the widths are reported; n = 3 (6 buffers) has it. */
static void test_few_buffers(void **st)
{
    (void)st;
    const size_t nr = 4;
    double r[4], f[4 * NT];
    wr_ring_zones z[4];
    radii(r, nr, 1.0, 1.5);
    for (int n = 1; n <= 3; n++) {
        for (size_t i = 0; i < nr; i++)
            for (size_t j = 0; j < NT; j++) {
                double th = 2 * M_PI * (double)j / NT;
                f[i * NT + j] = cos(72 * th) * cos(n * th);
            }
        wr_analysis *a;
        assert_ok(wr_analysis_create(nr, NT, r, NULL, &a));
        assert_ok(wr_analysis_zones(a, f, z));
        for (size_t i = 0; i < nr; i++) {
            assert_int_equal(z[i].n_buffers, (size_t)(2 * n));
            assert_close(z[i].halfheight_width_over_lambda, 2.0 / 3.0 * 36.0 / n,
                         0.01, 0);
            if (2 * n < WR_MIN_BUFFERS) {
                assert_int_equal(z[i].spacing_ok, 0);
                assert_true(isnan(z[i].ell_par_over_lambda));
            } else {
                assert_int_equal(z[i].spacing_ok, 1);
                assert_close(z[i].ell_par_over_lambda, 12.0, 1e-12, 0);
            }
        }
        wr_analysis_destroy(a);
    }
}

/* Six radial buffers of amplitude 0.1 (half-width 0.1 rad, tanh edges
 * lambda / 4) centred on theta_k = 0.3 + k pi / 3, crossing [1, 2]; one
 * dislocation (core tanh(d / 0.03)) at r0 = 1.5 in each.  s = +1: phase
 * 60 theta + sum arg(z - z_k) (60 inside, 66 outside); s = -1: 66 theta -
 * the sum (66 -> 60).  Noise rms 0.02. */
static void buffer_field(double *f, const double *r, int s, uint64_t seed)
{
    const double r0 = 1.5, lam = 2 * M_PI / 60, wb = 0.1;
    for (size_t i = 0; i < NR; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT, ph = 0, A = 1, core = 1;
            double complex z = r[i] * cexp(I * th);
            for (int k = 0; k < 6; k++) {
                double tk = 0.3 + k * M_PI / 3;
                double complex zk = r0 * cexp(I * tk);
                double d = fabs(carg(cexp(I * (th - tk))));
                A -= 0.9 * 0.5 * (1 + tanh((wb - d) / (lam / 4)));
                ph += carg(z - zk);
                core *= tanh(cabs(z - zk) / 0.03);
            }
            A *= core;
            double phase = s > 0 ? 60 * th + ph : 66 * th - ph;
            f[i * NT + j] = A * cos(phase) + 0.02 * gauss(&seed);
        }
}

static void check_buffer_defects(int s)
{
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    radii(r, NR, 0.9, 2.1);
    buffer_field(f, r, s, s > 0 ? 31 : 32);
    wr_analysis *a;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    wr_defect d[32];
    size_t nd = 0;
    assert_ok(wr_analysis_defects(a, f, d, 32, &nd));
    assert_int_equal(nd, 6);
    int seen[6] = {0};
    for (size_t q = 0; q < nd; q++) {
        assert_int_equal(d[q].sign, s);
        assert_close(d[q].r, 1.5, 0, r[1] - r[0]);
        /* which buffer: within its half-width 0.1 of the centre */
        int k = (int)lround((d[q].theta - 0.3) / (M_PI / 3) + 6) % 6;
        double dth = carg(cexp(I * (d[q].theta - (0.3 + k * M_PI / 3))));
        assert_close(dth, 0, 0, 0.1);
        seen[k]++;
    }
    for (int k = 0; k < 6; k++)
        assert_int_equal(seen[k], 1);
    wr_analysis_summary sm;
    assert_ok(wr_analysis_summarize(a, f, &sm));
    assert_int_equal(sm.n_defects, 6);
    assert_int_equal(sm.n_buffer_defects, 6);
    assert_int_equal(sm.n_open_regions, 6);
    assert_int_equal(sm.net_charge, 6 * s);
    /* the end rings (r / r0 = 0.6, 1.4) still carry the cores' sidebands */
    assert_close(sm.m_inner, s > 0 ? 60 : 66, 0, 0.3);
    assert_close(sm.m_outer, s > 0 ? 66 : 60, 0, 0.3);
    assert_int_equal(sm.dm, sm.net_charge);
    assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_RICH);
    wr_analysis_destroy(a);
    free(f);
}

static void test_buffer_defects_plus(void **st) { (void)st; check_buffer_defects(+1); }
static void test_buffer_defects_minus(void **st) { (void)st; check_buffer_defects(-1); }

/* The same buffers without dislocations (m = 60 throughout) and the
 * sign-changing lobes cos(72 t) cos(3 t) with 5% noise (slip pi across
 * each node): no defect from the slip tracking. */
static void test_buffers_without_defects(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    radii(r, NR, 1.0, 2.0);
    uint64_t seed = 77;
    const double lam = 2 * M_PI / 60;
    for (int c = 0; c < 2; c++) {
        for (size_t i = 0; i < NR; i++)
            for (size_t j = 0; j < NT; j++) {
                double th = 2 * M_PI * (double)j / NT, A = 1;
                for (int k = 0; k < 6 && c == 0; k++) {
                    double dk = fabs(carg(cexp(I * (th - 0.3 - k * M_PI / 3))));
                    A -= 0.9 * 0.5 * (1 + tanh((0.1 - dk) / (lam / 4)));
                }
                f[i * NT + j] = c == 0 ? A * cos(60 * th) + 0.02 * gauss(&seed)
                                       : cos(72 * th) * cos(3 * th) +
                                             0.05 * gauss(&seed);
            }
        wr_analysis *a;
        wr_analysis_summary sm;
        assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
        assert_ok(wr_analysis_summarize(a, f, &sm));
        assert_int_equal(sm.n_defects, 0);
        assert_int_equal(sm.n_buffer_defects, 0);
        assert_int_equal(sm.n_open_regions, 6);
        assert_int_equal(sm.dm, 0);
        assert_int_equal(sm.pattern, WR_PATTERN_DEFECT_FREE);
        wr_analysis_destroy(a);
    }
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_beats),
        cmocka_unit_test(test_few_buffers),
        cmocka_unit_test(test_buffer_defects_plus),
        cmocka_unit_test(test_buffer_defects_minus),
        cmocka_unit_test(test_buffers_without_defects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
