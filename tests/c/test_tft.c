/* Tests of tft.c against independent values: limits, identities of the
 * elasticity equations checked by finite differences, hand formulas for the
 * finite-annulus energies, and the paper's closed forms. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static wr_params base(double tau, double r_out, double nu)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = tau;
    p.r_out = r_out;
    p.nu = nu;
    p.stretch = 1e3;
    return p;
}

static void test_extent_limits(void **state)
{
    (void)state;
    double L, Linf, tau;
    wr_params p = base(6, INFINITY, 0.3);
    assert_ok(wr_tft_extent(&p, &Linf));
    assert_close(Linf, 3.0, 1e-15, 0); /* L = tau/2, Eq. 4 */
    /* Finite R_out tends to the unbounded value as O(R_out^-2):
     * L = (tau/2)(1 + tau^2/(4 R^2) + ...). */
    for (double R = 10; R <= 1e4; R *= 10) {
        p.r_out = R;
        assert_ok(wr_tft_extent(&p, &L));
        assert_close(L, 3.0 * (1 + 36.0 / (4 * R * R)), 0, 3.0 * 2.5 * pow(6 / R, 4));
    }
    /* SI 7C form (R/tau)(R - sqrt(R^2 - tau^2)) evaluated by hand. */
    p.r_out = 12;
    assert_ok(wr_tft_extent(&p, &L));
    assert_close(L, (12.0 / 6) * (12 - sqrt(144.0 - 36.0)), 1e-13, 0);
    /* tau = R_out: wrinkles reach the edge. */
    p.tau = 12;
    assert_ok(wr_tft_extent(&p, &L));
    assert_close(L, 12.0, 1e-14, 0);
    /* No wrinkled zone below onset; tau > R_out rejected. */
    p = base(1.9, INFINITY, 0.3);
    assert_status(wr_tft_extent(&p, &L), WR_EDOMAIN);
    p = base(13, 12, 0.3);
    assert_status(wr_tft_extent(&p, &L), WR_EDOMAIN);
    assert_status(wr_tft_extent(&p, NULL), WR_EINVAL);
    assert_ok(wr_tft_tau_onset(10, &tau));
    assert_close(tau, 200.0 / 101.0, 1e-15, 0);
    assert_ok(wr_tft_tau_onset(INFINITY, &tau));
    assert_close(tau, 2.0, 0, 0);
    assert_status(wr_tft_tau_onset(0.5, &tau), WR_EINVAL);
    assert_status(wr_tft_tau_onset(NAN, &tau), WR_EINVAL);
    assert_status(wr_tft_tau_onset(5, NULL), WR_EINVAL);
}

static void test_tau_round_trip(void **state)
{
    (void)state;
    const double R[] = {8, 12, 100, INFINITY};
    for (int i = 0; i < 4; i++)
        for (double tau = 2.5; tau <= 7.5; tau += 0.5) {
            wr_params p = base(tau, R[i], 0.3);
            double L, t2;
            assert_ok(wr_tft_extent(&p, &L));
            assert_ok(wr_tft_tau_from_extent(L, R[i], &t2));
            assert_close(t2, tau, 1e-13, 0);
        }
    double t;
    assert_status(wr_tft_tau_from_extent(0.9, 10, &t), WR_EDOMAIN);
    assert_status(wr_tft_tau_from_extent(11, 10, &t), WR_EDOMAIN);
    assert_status(wr_tft_tau_from_extent(NAN, 10, &t), WR_EINVAL);
    assert_status(wr_tft_tau_from_extent(2, NAN, &t), WR_EINVAL);
    assert_status(wr_tft_tau_from_extent(2, 0.5, &t), WR_EINVAL);
    assert_status(wr_tft_tau_from_extent(2, 10, NULL), WR_EINVAL);
}

static void test_threshold(void **state)
{
    (void)state;
    wr_params p = base(6, INFINITY, 0.3);
    p.bo = 30;
    p.eps = 0.03 * 0.03 / 30;
    double tw;
    assert_ok(wr_tft_threshold(&p, &tw));
    assert_close(tw, 2.12, 1e-14, 0); /* 2 + 4 * 0.03 */
    p.eps = -1;
    assert_status(wr_tft_threshold(&p, &tw), WR_EINVAL);
    assert_status(wr_tft_threshold(NULL, &tw), WR_EINVAL);
}

/* Central difference of a field component. */
static double fd(const wr_params *p, double r, int which, double h)
{
    wr_tft_point a, b;
    wr_tft_eval(p, r + h, &a);
    wr_tft_eval(p, r - h, &b);
    double va[] = {a.sigma_rr * (r + h), a.u_r, a.phi2};
    double vb[] = {b.sigma_rr * (r - h), b.u_r, b.phi2};
    return (va[which] - vb[which]) / (2 * h);
}

static void test_tft_equilibrium_and_compatibility(void **state)
{
    (void)state;
    const double R[] = {12, INFINITY};
    for (int k = 0; k < 2; k++) {
        wr_params p = base(6, R[k], 0.3);
        double L, Y = p.stretch, nu = p.nu;
        wr_tft_extent(&p, &L);
        double rmax = isinf(R[k]) ? 3 * L : R[k];
        for (int i = 0; i <= 40; i++) {
            double r = 1.01 + (rmax - 1.02) * i / 40.0, h = 1e-5;
            if (fabs(r - L) < 2e-4)
                continue;
            wr_tft_point t;
            assert_ok(wr_tft_eval(&p, r, &t));
            /* Radial equilibrium d(r sigma_rr)/dr = sigma_tt. */
            assert_close(fd(&p, r, 0, h), t.sigma_tt, 0, 1e-8);
            /* Hooke along r: du_r/dr = (sigma_rr - nu sigma_tt)/Y. */
            assert_close(fd(&p, r, 1, h), (t.sigma_rr - nu * t.sigma_tt) / Y,
                         1e-7, 1e-12);
            /* Hoop: elastic strain minus geometric strain = wasted length. */
            assert_close((t.sigma_tt - nu * t.sigma_rr) / Y - t.u_r / r,
                         t.phi2, 1e-10, 1e-16);
            assert_close(fd(&p, r, 2, h), t.dphi2_dr, 1e-6, 1e-14);
            assert_true(t.sigma_tt >= -1e-15); /* TFT: no compression */
            assert_int_equal(t.zone, r <= L ? WR_ZONE_WRINKLED : WR_ZONE_FLAT);
        }
        /* Boundary tractions and continuity at L. */
        wr_tft_point a, b, e;
        wr_tft_eval(&p, 1.0, &a);
        assert_close(a.sigma_rr, 1.0, 1e-15, 0);
        if (!isinf(R[k])) {
            wr_tft_eval(&p, R[k], &e);
            assert_close(e.sigma_rr, 1.0 / 6.0, 1e-13, 0);
        }
        wr_tft_eval(&p, L * (1 - 1e-12), &a);
        wr_tft_eval(&p, L * (1 + 1e-12), &b);
        assert_close(a.sigma_rr, b.sigma_rr, 1e-10, 0);
        assert_close(a.u_r, b.u_r, 1e-9, 0);
        assert_close(b.sigma_tt, 0, 0, 1e-10);
        assert_close(a.u_r, -nu / Y, 1e-9, 0);
    }
}

static void test_tft_finite_to_infinite(void **state)
{
    (void)state;
    wr_params pi = base(5, INFINITY, 0.25), pf = base(5, 1e4, 0.25);
    for (double r = 1; r <= 4; r += 0.37) {
        wr_tft_point a, b;
        assert_ok(wr_tft_eval(&pi, r, &a));
        assert_ok(wr_tft_eval(&pf, r, &b));
        assert_close(b.sigma_rr, a.sigma_rr, 1e-6, 0);
        assert_close(b.phi2, a.phi2, 1e-5, 1e-12);
        assert_close(b.u_r, a.u_r, 1e-5, 1e-7 / pi.stretch);
    }
}

static void test_tft_below_onset_is_lame(void **state)
{
    (void)state;
    wr_params p = base(1.5, 10, 0.3);
    for (double r = 1; r <= 10; r += 0.9) {
        wr_tft_point t;
        wr_lame_point l;
        assert_ok(wr_tft_eval(&p, r, &t));
        assert_ok(wr_lame_eval(&p, r, &l));
        assert_int_equal(t.zone, WR_ZONE_FLAT);
        assert_close(t.sigma_rr, l.sigma_rr, 1e-15, 0);
        assert_close(t.sigma_tt, l.sigma_tt, 1e-15, 0);
        assert_close(t.phi2, 0, 0, 0);
    }
}

static void test_lame_exact(void **state)
{
    (void)state;
    const double R[] = {3, 12, INFINITY};
    const double nus[] = {0, 0.3, 0.5};
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 3; j++) {
            wr_params p = base(2.5, R[k], nus[j]);
            double rmax = isinf(R[k]) ? 20 : R[k];
            wr_lame_point l;
            assert_ok(wr_lame_eval(&p, 1.0, &l));
            assert_close(l.sigma_rr, 1.0, 1e-14, 0);
            assert_ok(wr_lame_eval(&p, rmax, &l));
            if (!isinf(R[k]))
                assert_close(l.sigma_rr, 1 / 2.5, 1e-14, 0);
            for (double r = 1.05; r < rmax - 0.05; r += (rmax - 1) / 17) {
                double h = 1e-5;
                wr_lame_point a, b;
                assert_ok(wr_lame_eval(&p, r, &l));
                wr_lame_eval(&p, r + h, &a);
                wr_lame_eval(&p, r - h, &b);
                double deq = ((r + h) * a.sigma_rr - (r - h) * b.sigma_rr) / (2 * h);
                assert_close(deq, l.sigma_tt, 0, 1e-8);
                double dur = (a.u_r - b.u_r) / (2 * h);
                assert_close(dur, (l.sigma_rr - nus[j] * l.sigma_tt) / p.stretch,
                             1e-7, 1e-13);
            }
        }
    /* S1 (R_out -> inf, nu = 0) by hand at r = 2, tau = 2.5. */
    wr_params p = base(2.5, INFINITY, 0);
    wr_lame_point l;
    assert_ok(wr_lame_eval(&p, 2.0, &l));
    assert_close(l.sigma_rr, 0.25 * (1 - 0.4) + 0.4, 1e-15, 0);
    assert_close(l.sigma_tt, 0.25 * (-1 + 0.4) + 0.4, 1e-15, 0);
    assert_close(l.u_r, (0.5 * (-1 + 0.4) + 2 * 0.4) / p.stretch, 1e-14, 0);
    /* Hoop compression at r < sqrt(tau - 1) for tau > 2 (S1). */
    p.tau = 5;
    wr_lame_eval(&p, 2.0 * (1 - 1e-9), &l);
    assert_true(l.sigma_tt < 0);
    wr_lame_eval(&p, 2.0 * (1 + 1e-9), &l);
    assert_true(l.sigma_tt > 0);
    /* Arrays and errors. */
    double r[3] = {1, 2, 3}, srr[3];
    assert_ok(wr_lame_eval_array(&p, 3, r, srr, NULL, NULL));
    assert_close(srr[1], 0.25 * 0.8 + 0.2, 1e-15, 0);
    r[2] = 0.5;
    assert_status(wr_lame_eval_array(&p, 3, r, srr, NULL, NULL), WR_EDOMAIN);
    assert_status(wr_lame_eval_array(&p, 3, NULL, srr, NULL, NULL), WR_EINVAL);
    assert_status(wr_lame_eval(&p, NAN, &l), WR_EINVAL);
    assert_status(wr_lame_eval(&p, 0.5, &l), WR_EDOMAIN);
    assert_status(wr_lame_eval(&p, 2, NULL), WR_EINVAL);
}

/* Exact finite-annulus energies written independently: E = -U_strain (the
 * Clapeyron theorem for the linear Lamé state) with the strain energy in
 * closed form (pi/Y)[A^2 (1-nu)(b^2 - a^2) + C^2 (1+nu)(a^-2 - b^-2)] of a
 * Lamé annulus [a, b]; the TFT wrinkled zone adds (pi/Y) ln L. */
static double annulus_energy(double A, double C, double a, double b, double nu,
                             double Y)
{
    return M_PI / Y * (A * A * (1 - nu) * (b * b - a * a) +
                       C * C * (1 + nu) * (1 / (a * a) - 1 / (b * b)));
}

static void test_energies(void **state)
{
    (void)state;
    const double nus[] = {0, 0.3};
    for (int j = 0; j < 2; j++)
        for (double R = 10; R <= 1000; R *= 10)
            for (double tau = 2.5; tau <= 8; tau += 1.5) {
                wr_params p = base(tau, R, nus[j]);
                double Y = p.stretch, nu = nus[j], L;
                wr_tft_energies e;
                assert_ok(wr_tft_energies_eval(&p, &e));
                double C = (1 - 1 / tau) / (1 - 1 / (R * R)), A = 1 - C;
                double Ulame = annulus_energy(A, C, 1, R, nu, Y);
                assert_close(e.u_lame_exact, -Ulame, 1e-11, 0);
                wr_tft_extent(&p, &L);
                double Udom = M_PI / Y * log(L) +
                              annulus_energy(1 / (2 * L), L / 2, L, R, nu, Y);
                assert_close(e.u_dom_exact, -Udom, 1e-11, 0);
                /* Closed forms agree to O((R_in/R_out)^2) relative: the
                 * bound 2 tau^2/R^2 covers both (0.18% and 0.32% at
                 * tau = 4, R = 10 by the physics spec's example). */
                double tol = 2 * tau * tau / (R * R);
                assert_close(e.u_lame, e.u_lame_exact, tol, 0);
                assert_close(e.u_dom, e.u_dom_exact, tol, 0);
                /* Wrinkling lowers the energy above threshold. */
                assert_true(e.u_dom < e.u_lame);
                assert_true(e.u_dom_exact < e.u_lame_exact);
            }
    /* tau = 4, R = 10, nu = 0: the quoted 0.18% / 0.32% differences. */
    wr_params p = base(4, 10, 0);
    wr_tft_energies e;
    assert_ok(wr_tft_energies_eval(&p, &e));
    assert_close(e.u_lame / e.u_lame_exact - 1, -0.00178, 0, 5e-5);
    assert_close(e.u_dom / e.u_dom_exact - 1, -0.00323, 0, 5e-5);
    /* Published nu = 0 closed forms, S2 and S5 with gamma_out = 1/tau. */
    double tau = 4, R = 10, Y = p.stretch;
    assert_close(e.u_lame,
                 -M_PI / Y * (-1 + 2 * pow(1 / tau - 1, 2) + R * R / (tau * tau)),
                 1e-14, 0);
    assert_close(e.u_dom, -M_PI / (Y * tau * tau) * tau * tau *
                              (log(tau / 2) - 0.5 + R * R / (tau * tau)),
                 1e-14, 0);
    /* U_dom = U_Lame at tau = 2 (closed forms, any nu). */
    for (int j = 0; j < 2; j++) {
        wr_params q = base(2 + 1e-12, 50, nus[j]);
        assert_ok(wr_tft_energies_eval(&q, &e));
        assert_close(e.u_dom, e.u_lame, 1e-10, 0);
    }
    /* Eq. 6 and the infinite sheet. */
    p = base(6, INFINITY, 0.3);
    assert_status(wr_tft_energies_eval(&p, &e), WR_EDOMAIN);
    double u6;
    assert_ok(wr_tft_energy_eq6(&p, &u6));
    assert_close(u6, -M_PI / p.stretch * (log(3.0) + 0.3 - 0.5), 1e-15, 0);
    p.tau = 1.5;
    assert_status(wr_tft_energy_eq6(&p, &u6), WR_EDOMAIN);
    assert_status(wr_tft_energy_eq6(&p, NULL), WR_EINVAL);
    assert_status(wr_tft_energies_eval(&p, NULL), WR_EINVAL);
    /* Below onset: TFT state is the Lamé state. */
    p = base(1.5, 10, 0.3);
    assert_ok(wr_tft_energies_eval(&p, &e));
    assert_close(e.u_dom_exact, e.u_lame_exact, 1e-15, 0);
}

static void test_eval_array_and_errors(void **state)
{
    (void)state;
    wr_params p = base(6, 12, 0.3);
    double r[4] = {1, 2, 3.5, 12}, srr[4], phi2[4];
    int zone[4];
    assert_ok(wr_tft_eval_array(&p, 4, r, zone, srr, NULL, NULL, phi2, NULL));
    for (int i = 0; i < 4; i++) {
        wr_tft_point t;
        wr_tft_eval(&p, r[i], &t);
        assert_close(srr[i], t.sigma_rr, 0, 0);
        assert_close(phi2[i], t.phi2, 0, 0);
        assert_int_equal(zone[i], (int)t.zone);
    }
    assert_int_equal(zone[0], WR_ZONE_WRINKLED);
    assert_int_equal(zone[3], WR_ZONE_FLAT);
    assert_ok(wr_tft_eval_array(&p, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
    r[1] = 12.5;
    assert_status(wr_tft_eval_array(&p, 4, r, zone, srr, NULL, NULL, phi2, NULL),
                  WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "outside the sheet"));
    r[1] = INFINITY;
    assert_status(wr_tft_eval_array(&p, 4, r, zone, srr, NULL, NULL, phi2, NULL),
                  WR_EINVAL);
    assert_status(wr_tft_eval_array(&p, 2, NULL, zone, srr, NULL, NULL, NULL, NULL),
                  WR_EINVAL);
    wr_tft_point t;
    assert_status(wr_tft_eval(&p, 0.99, &t), WR_EDOMAIN);
    assert_status(wr_tft_eval(&p, NAN, &t), WR_EINVAL);
    assert_status(wr_tft_eval(&p, 2, NULL), WR_EINVAL);
    assert_status(wr_tft_eval(NULL, 2, &t), WR_EINVAL);
    p.stretch = 0;
    assert_status(wr_tft_eval(&p, 2, &t), WR_EINVAL);
}

/* Residual-corrected extent (docs/theory.md Sec. 8.1) against an independent
 * construction: bisection on the matching conditions written out directly
 * (zone sigma_rr = (1 - s (r - 1))/r, Lamé A, C from sigma_rr and
 * sigma_tt = -s at L, residual sigma_rr(R_out) - 1/tau), not the closed
 * form of src/tft/tft.c.  Pinned values from docs/theory.md Sec. 8.1, also
 * reproduced with scipy.optimize.brentq on the same residual (3.215390,
 * 2.890684, 2.434471, 2.006193). */
static double match_residual(double L, double tau, double R, double s)
{
    double srr = (1.0 - s * (L - 1.0)) / L;
    double A = 0.5 * (srr - s), C = 0.5 * L * L * (srr + s);
    return A + C / (R * R) - 1.0 / tau;
}

static double bisect_extent(double tau, double R, double s)
{
    double lo = 1.0 + 1e-12, hi = R * (1.0 - 1e-12);
    double flo = match_residual(lo, tau, R, s);
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi), fm = match_residual(mid, tau, R, s);
        if ((fm > 0) == (flo > 0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static void test_extent_residual(void **state)
{
    (void)state;
    const struct {
        double tau, R, sbe, pinned;
    } c[] = {{6, 12, 0.0, 3.2154}, {6, 12, 0.01, 2.8907},
             {6, 12, 0.03, 2.4345}, {5, 10, 0.04, 2.0062},
             {5, 10, 0.0, 2.6795}};
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        wr_params p = base(c[k].tau, c[k].R, 0.3);
        p.bo = 30;
        p.eps = c[k].sbe > 0 ? c[k].sbe * c[k].sbe / p.bo : 1e-6;
        double s = c[k].sbe > 0 ? -1.0 : 0.0, L, Lt;
        assert_ok(wr_tft_extent_residual(&p, s, &L));
        double Lb = bisect_extent(c[k].tau, c[k].R, 2.0 * c[k].sbe);
        assert_true(fabs(L - Lb) < 1e-12 * Lb);
        assert_true(fabs(L - c[k].pinned) < 5e-5);
        /* explicit s equals the s < 0 shortcut */
        double L2;
        if (c[k].sbe > 0) {
            assert_ok(wr_tft_extent_residual(&p, 2.0 * c[k].sbe, &L2));
            assert_true(fabs(L2 - L) < 1e-14 * L);
        }
        /* s = 0 is the TFT extent */
        assert_ok(wr_tft_extent_residual(&p, 0.0, &L2));
        assert_ok(wr_tft_extent(&p, &Lt));
        assert_true(fabs(L2 - Lt) < 1e-14 * Lt);
    }
    /* unbounded sheet: L = (1 + s) / (2 / tau + 2 s) */
    wr_params p = base(6, INFINITY, 0.3);
    double L;
    assert_ok(wr_tft_extent_residual(&p, 0.02, &L));
    assert_true(fabs(L - 1.02 / (2.0 / 6 + 0.04)) < 1e-14);
    /* onset: for R_out = inf the zone appears at tau = 2 / (1 - s) */
    p.tau = 2.0 / 0.98 * (1 - 1e-9);
    assert_status(wr_tft_extent_residual(&p, 0.02, &L), WR_EDOMAIN);
    p.tau = 2.0 / 0.98 * (1 + 1e-9);
    assert_ok(wr_tft_extent_residual(&p, 0.02, &L));
    assert_true(L > 1.0 && L < 1.0 + 1e-8);
    /* rejections */
    p = base(6, 12, 0.3);
    assert_status(wr_tft_extent_residual(&p, NAN, &L), WR_EINVAL);
    assert_status(wr_tft_extent_residual(&p, INFINITY, &L), WR_EINVAL);
    assert_status(wr_tft_extent_residual(&p, 0.0, NULL), WR_EINVAL);
    assert_status(wr_tft_extent_residual(NULL, 0.0, &L), WR_EINVAL);
    assert_status(wr_tft_extent_residual(&p, 0.9, &L), WR_EDOMAIN);
    p.tau = 1.5;
    assert_status(wr_tft_extent_residual(&p, 0.0, &L), WR_EDOMAIN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_extent_limits),
        cmocka_unit_test(test_extent_residual),
        cmocka_unit_test(test_tau_round_trip),
        cmocka_unit_test(test_threshold),
        cmocka_unit_test(test_tft_equilibrium_and_compatibility),
        cmocka_unit_test(test_tft_finite_to_infinite),
        cmocka_unit_test(test_tft_below_onset_is_lame),
        cmocka_unit_test(test_lame_exact),
        cmocka_unit_test(test_energies),
        cmocka_unit_test(test_eval_array_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
