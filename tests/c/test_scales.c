/* Tests of scales.c: the paper's predictions against closed forms, limits and
 * the documented inconsistencies (sqrt(2) ratio of pi/d to Eq. 17). */
#include <math.h>
#include <string.h>

#include "testutil.h"

static wr_params paper(void)
{
    wr_params p; /* tau = 6, Bo = 27, sqrt(Bo eps) = 0.01 */
    wr_params_default(&p);
    p.r_out = 12;
    return p;
}

static void test_wavelength_and_m_bar(void **state)
{
    (void)state;
    wr_params p = paper();
    double lb, m;
    assert_ok(wr_lambda_bar(&p, &lb));
    assert_close(lb, 2 * M_PI * pow(p.eps / 27.0, 0.25), 1e-15, 0);
    for (double r = 1; r <= 12; r += 1.3) {
        assert_ok(wr_m_bar(&p, r, &m));
        assert_close(m * lb, 2 * M_PI * r, 1e-14, 0); /* m_bar = 2 pi r / lambda */
    }
    /* By hand: (K/B)^(1/4) = (27^2 / 1e-4)^(1/4) = sqrt(2700). */
    assert_ok(wr_m_bar(&p, 2.0, &m));
    assert_close(m, 2 * sqrt(2700.0), 1e-14, 0);
    assert_status(wr_m_bar(&p, 0.5, &m), WR_EDOMAIN);
    assert_status(wr_m_bar(&p, 13, &m), WR_EDOMAIN);
    assert_status(wr_m_bar(&p, NAN, &m), WR_EINVAL);
    assert_status(wr_m_bar(&p, 2, NULL), WR_EINVAL);
    assert_status(wr_lambda_bar(NULL, &lb), WR_EINVAL);
    assert_status(wr_lambda_bar(&p, NULL), WR_EINVAL);
}

static void test_residual_hoop(void **state)
{
    (void)state;
    wr_params p = paper();
    double r = 2.0, mb, s, s2;
    wr_m_bar(&p, r, &mb);
    assert_ok(wr_residual_hoop(&p, r, mb, &s));
    assert_close(s, -2 * sqrt(p.eps * p.bo), 1e-14, 0); /* Eq. 9 */
    /* m_bar minimises the compression |sigma_tt| over m. */
    assert_ok(wr_residual_hoop(&p, r, mb * 1.01, &s2));
    assert_true(s2 < s);
    assert_ok(wr_residual_hoop(&p, r, mb * 0.99, &s2));
    assert_true(s2 < s);
    assert_status(wr_residual_hoop(&p, r, 0, &s), WR_EINVAL);
    assert_status(wr_residual_hoop(&p, r, -3, &s), WR_EINVAL);
    assert_status(wr_residual_hoop(&p, 0.2, 3, &s), WR_EDOMAIN);
    assert_status(wr_residual_hoop(&p, r, 3, NULL), WR_EINVAL);
}

static void test_local_lengths(void **state)
{
    (void)state;
    wr_params p = paper();
    double L, boa, bc, g, bend;
    wr_tft_extent(&p, &L);
    for (double r = 1.0; r < L; r += 0.29) {
        assert_ok(wr_bond_local(&p, r, &boa));
        assert_close(boa, 27 * r * r * r, 1e-14, 0); /* S9 */
        assert_ok(wr_ell_bc(&p, r, &bc));
        assert_close(bc, sqrt(p.eps * r), 1e-14, 0); /* Eq. 14 */
        /* Phi'/Phi against a finite difference of ln Phi. */
        assert_ok(wr_dlogphi(&p, r, &g));
        double h = 1e-6;
        wr_tft_point a, b;
        wr_tft_eval(&p, r + h, &a);
        wr_tft_eval(&p, r > 1 + h ? r - h : r, &b);
        double dl = (0.5 * log(a.phi2) - 0.5 * log(b.phi2)) /
                    (r > 1 + h ? 2 * h : h);
        assert_close(g, dl, 1e-5, 0);
        assert_ok(wr_ell_bend(&p, r, &bend));
        assert_close(bend, 1 / (1 / r + fabs(g)), 1e-14, 0);
    }
    /* Flat zone: Bo_a uses the Lamé sigma_rr; ell_bend undefined there. */
    wr_tft_point t;
    wr_tft_eval(&p, 5.0, &t);
    assert_ok(wr_bond_local(&p, 5.0, &boa));
    assert_close(boa, 27 * 25 / t.sigma_rr, 1e-14, 0);
    assert_status(wr_ell_bend(&p, 5.0, &bend), WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "wrinkled zone"));
    assert_status(wr_dlogphi(&p, L, &g), WR_EDOMAIN);
    wr_params q = p;
    q.tau = 1.5;
    assert_status(wr_ell_bend(&q, 1.2, &bend), WR_EDOMAIN);
    assert_status(wr_bond_local(&p, 2, NULL), WR_EINVAL);
    assert_status(wr_ell_bc(&p, 2, NULL), WR_EINVAL);
    assert_status(wr_ell_bc(&p, 0, &bc), WR_EDOMAIN);
    assert_status(wr_dlogphi(&p, 2, NULL), WR_EINVAL);
}

static void test_ell_par(void **state)
{
    (void)state;
    const double R[] = {12, INFINITY};
    for (int k = 0; k < 2; k++) {
        wr_params p = paper();
        p.r_out = R[k];
        double L, e, ratio, lb, boa;
        wr_tft_extent(&p, &L);
        wr_lambda_bar(&p, &lb);
        for (double r = 1.0; r < L; r += 0.23) {
            assert_ok(wr_ell_par(&p, r, &e));
            assert_ok(wr_ell_par_over_lambda(&p, r, &ratio));
            wr_bond_local(&p, r, &boa);
            /* Closed form, independent of eps (docs/theory.md Sec. 3). */
            double closed = 2 * sqrt(boa) / (3 + 1 / log(L / r));
            assert_close(ratio, closed, 1e-13, 0);
            assert_close(e, closed * lb, 1e-13, 0);
            /* Covariant Eq. 18 with the Lamé director (curvature 1/r). */
            double g, ec;
            wr_dlogphi(&p, r, &g);
            assert_ok(wr_ell_par_covariant(p.eps, p.bo, 1 / r, 1 / r, g, &ec));
            assert_close(ec, e, 1e-13, 0);
        }
        /* eps-independence of ell_par/lambda_bar at fixed Bo. */
        wr_params q = p;
        q.eps *= 17;
        double r1, r2;
        wr_ell_par_over_lambda(&p, 2.0, &r1);
        wr_ell_par_over_lambda(&q, 2.0, &r2);
        assert_close(r1, r2, 1e-14, 0);
    }
    double e;
    assert_status(wr_ell_par_covariant(0, 1, 1, 1, 1, &e), WR_EINVAL);
    assert_status(wr_ell_par_covariant(1, -1, 1, 1, 1, &e), WR_EINVAL);
    assert_status(wr_ell_par_covariant(1, 1, NAN, 1, 1, &e), WR_EINVAL);
    assert_status(wr_ell_par_covariant(1, 1, 1, -1, 1, &e), WR_EINVAL);
    assert_status(wr_ell_par_covariant(1, 1, 1, 0, 0, &e), WR_EDOMAIN);
    assert_status(wr_ell_par_covariant(1, 1, 1, 1, INFINITY, &e), WR_EINVAL);
    assert_status(wr_ell_par_covariant(1, 1, 1, 1, 1, NULL), WR_EINVAL);
    wr_params p = paper();
    assert_status(wr_ell_par(&p, 2, NULL), WR_EINVAL);
    assert_status(wr_ell_par_over_lambda(&p, 4, &e), WR_EDOMAIN);
}

static void test_pure_state(void **state)
{
    (void)state;
    wr_params p = paper();
    double ra = 2.4, mb, e17, g, L;
    wr_m_bar(&p, ra, &mb);
    wr_tft_extent(&p, &L);
    double ma = round(mb);
    wr_pure_state s;
    assert_ok(wr_pure_state_params(&p, ra, ma, &s));
    /* Inconsistency 1 (docs/theory.md Sec. 3): pi/d = sqrt(2) x Eq. 17. */
    assert_ok(wr_ell_par(&p, ra, &e17));
    assert_close(s.half_period / e17, sqrt(2.0), 1e-13, 0);
    /* Amplitude c = sqrt(8) (r_a/m_a) Phi(r_a), by hand. */
    wr_dlogphi(&p, ra, &g);
    assert_close(s.c, sqrt(8.0) * ra / ma * sqrt(log(L / ra) / (p.stretch * ra)),
                 1e-14, 0);
    assert_close(s.d, 0.5 * (1 / ra + fabs(g)) * sqrt((1 / ra) / s.sigma_tt_abs),
                 1e-14, 0);
    /* Eq. 13 with coefficients frozen at r_a, by finite differences. */
    for (int sign = -1; sign <= 1; sign += 2)
        for (double th = 0.05; th < 0.5; th += 0.11) {
            double h = 1e-4, k = 1e-4, c0, rp, rm, tp, tm;
            wr_pure_state_value(&s, ra, sign, ra, th, &c0);
            wr_pure_state_value(&s, ra, sign, ra + h, th, &rp);
            wr_pure_state_value(&s, ra, sign, ra - h, th, &rm);
            wr_pure_state_value(&s, ra, sign, ra, th + k, &tp);
            wr_pure_state_value(&s, ra, sign, ra, th - k, &tm);
            double d2r = (rp - 2 * c0 + rm) / (h * h);
            double d2t = (tp - 2 * c0 + tm) / (k * k);
            double t1 = s.sigma_rr * d2r, t2 = 4 * s.sigma_tt_abs / (ra * ra) * d2t;
            assert_close(t1 + t2, 0, 0, 1e-5 * (fabs(t1) + fabs(t2)) + 1e-12);
        }
    double v;
    assert_status(wr_pure_state_value(&s, ra, 0, ra, 0, &v), WR_EINVAL);
    assert_status(wr_pure_state_value(NULL, ra, 1, ra, 0, &v), WR_EINVAL);
    assert_status(wr_pure_state_value(&s, ra, 1, ra, NAN, &v), WR_EINVAL);
    assert_status(wr_pure_state_params(&p, ra, 0, &s), WR_EINVAL);
    assert_status(wr_pure_state_params(&p, 5.0, ma, &s), WR_EDOMAIN);
    assert_status(wr_pure_state_params(&p, ra, ma, NULL), WR_EINVAL);
}

static void test_k_eff_and_bo_c(void **state)
{
    (void)state;
    wr_params p = paper();
    double k, lam, g, bc;
    assert_ok(wr_k_eff(&p, 2.0, &k, &lam));
    wr_dlogphi(&p, 2.0, &g);
    assert_close(k, 27 + 0.5 * g * g, 1e-14, 0);
    assert_close(lam, 2 * M_PI * pow(p.eps / k, 0.25), 1e-14, 0);
    assert_true(k > p.bo);
    assert_ok(wr_k_eff(&p, 2.0, NULL, NULL));
    assert_status(wr_k_eff(&p, 4.0, &k, &lam), WR_EDOMAIN);
    assert_ok(wr_bo_critical(4.0, 3.0, -3.4, &bc));
    assert_close(bc, 3.0 * pow(2.0, -3.4), 1e-15, 0);
    assert_ok(wr_bo_critical(2.5, 1.0, -4, &bc));
    assert_close(bc, 16.0, 1e-14, 0);
    assert_status(wr_bo_critical(2.0, 1, -4, &bc), WR_EDOMAIN);
    assert_status(wr_bo_critical(3.0, 0, -4, &bc), WR_EINVAL);
    assert_status(wr_bo_critical(3.0, 1, NAN, &bc), WR_EINVAL);
    assert_status(wr_bo_critical(NAN, 1, -4, &bc), WR_EINVAL);
    assert_status(wr_bo_critical(3.0, 1, -4, NULL), WR_EINVAL);
}

static void test_arrays(void **state)
{
    (void)state;
    wr_params p = paper();
    double r[3] = {1.2, 1.9, 2.6}, m[3], e[3], q[3], b[3];
    assert_ok(wr_m_bar_array(&p, 3, r, m));
    assert_ok(wr_ell_par_array(&p, 3, r, e));
    assert_ok(wr_ell_par_over_lambda_array(&p, 3, r, q));
    assert_ok(wr_bond_local_array(&p, 3, r, b));
    for (int i = 0; i < 3; i++) {
        double v;
        wr_m_bar(&p, r[i], &v);
        assert_close(m[i], v, 0, 0);
        wr_ell_par(&p, r[i], &v);
        assert_close(e[i], v, 0, 0);
        wr_ell_par_over_lambda(&p, r[i], &v);
        assert_close(q[i], v, 0, 0);
        assert_close(b[i], 27 * pow(r[i], 3), 1e-14, 0);
    }
    assert_ok(wr_m_bar_array(&p, 0, NULL, NULL));
    assert_status(wr_m_bar_array(&p, 3, NULL, m), WR_EINVAL);
    assert_status(wr_ell_par_array(&p, 3, r, NULL), WR_EINVAL);
    r[2] = 7.0; /* in the flat zone */
    assert_status(wr_ell_par_array(&p, 3, r, e), WR_EDOMAIN);
}

/* The coarse levels of --multilevel: every d-th radius, ntheta / d rounded
 * up to 2^a 3^b (values by hand: 105 / 2 + 1 = 53; 96 / 2 = 48 = 2^4 3;
 * 250 / 2 = 125 -> 128; 100 -> 108 = 2^2 3^3). */
static void test_resolution_level(void **state)
{
    (void)state;
    static const struct {
        size_t nr, nt;
        unsigned level;
        size_t nr_l, nt_l;
    } c[] = {{106, 96, 1, 53, 48}, {106, 96, 3, 14, 12},
             {81, 250, 1, 41, 128}, {40, 100, 0, 40, 108}};
    size_t nr = 0, nt = 0;
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        assert_ok(wr_relax_resolution_level(c[k].nr, c[k].nt, c[k].level, &nr,
                                            &nt));
        assert_int_equal(nr, c[k].nr_l);
        assert_int_equal(nt, c[k].nt_l);
    }
    nr = nt = 7; /* 105 / 16 + 1 = 7 radii: too few; outputs untouched */
    assert_status(wr_relax_resolution_level(106, 96, 4, &nr, &nt), WR_EDOMAIN);
    assert_int_equal(nr, 7);
    assert_status(wr_relax_resolution_level(106, 96, 21, &nr, &nt), WR_EINVAL);
    assert_status(wr_relax_resolution_level(7, 96, 0, &nr, &nt), WR_EINVAL);
    assert_status(wr_relax_resolution_level(106, 96, 1, NULL, &nt), WR_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wavelength_and_m_bar),
        cmocka_unit_test(test_residual_hoop),
        cmocka_unit_test(test_local_lengths),
        cmocka_unit_test(test_ell_par),
        cmocka_unit_test(test_pure_state),
        cmocka_unit_test(test_k_eff_and_bo_c),
        cmocka_unit_test(test_arrays),
        cmocka_unit_test(test_resolution_level),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
