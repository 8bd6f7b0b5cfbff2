/* Tests of residual.c: s = 0 is the TFT state of tft.c (fields and
 * U_dom_exact); closed forms of the zone at constant s (m = m_bar) and at
 * constant m; finite-difference equilibrium and compatibility of the
 * returned fields, continuity at L, boundary values; the energy against a
 * composite Simpson rule on a fine grid (not the library's Gauss-Legendre
 * rule) and against the Clapeyron identity E_res = -U_stretch; the values
 * of physics.md Secs. 8.1 and 9.2; callbacks, tables and rejections. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static wr_params base(double tau, double r_out, double bo, double sbe)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = tau;
    p.r_out = r_out;
    p.nu = 0.3;
    p.stretch = 1e3;
    p.bo = bo;
    p.eps = sbe * sbe / bo;
    return p;
}

#define NR 41
static void radii(double L, double R, double *r)
{
    for (int i = 0; i < NR; i++) /* 21 in [1, L], 20 in (L, R] */
        r[i] = i <= 20 ? 1.0 + (L - 1.0) * i / 20.0
                       : L + (R - L) * (i - 20) / 20.0;
}

/* s = 0: the TFT state of tft.h and its U_dom_exact. */
static void test_s0_is_tft(void **state)
{
    (void)state;
    const double taus[] = {3.0, 6.0, 11.0};
    for (int k = 0; k < 3; k++) {
        wr_params p = base(taus[k], 12, 30, 0.01);
        wr_residual_m m = {.kind = WR_RESIDUAL_S_CONST, .s = 0.0};
        wr_residual_state st;
        wr_tft_energies e;
        double Lt, r[NR], srr[NR], stt[NR], ur[NR], ph[NR], s[NR];
        double tsrr[NR], tstt[NR], tur[NR], tph[NR];
        int z[NR], tz[NR];
        assert_ok(wr_tft_extent(&p, &Lt));
        radii(Lt, p.r_out, r);
        assert_ok(wr_residual_eval_array(&p, &m, NR, r, &st, z, srr, stt, ur,
                                         ph, s));
        assert_ok(wr_tft_eval_array(&p, NR, r, tz, tsrr, tstt, tur, tph,
                                    NULL));
        assert_close(st.L, Lt, 1e-14, 0);
        for (int i = 0; i < NR; i++) {
            assert_int_equal(z[i], tz[i]);
            assert_close(srr[i], tsrr[i], 1e-13, 0);
            assert_close(stt[i], tstt[i], 0, 1e-13);
            assert_close(ur[i], tur[i], 1e-12, 1e-17);
            assert_close(ph[i], tph[i], 1e-10, 1e-17);
        }
        assert_ok(wr_tft_energies_eval(&p, &e));
        assert_close(st.energy, e.u_dom_exact, 1e-12, 0);
        assert_close(st.u_stretch + st.e_boundary, e.u_dom_exact, 1e-12, 0);
        assert_true(st.e_slaved == 0.0);
        assert_close(st.s_in, 0.0, 0, 0);
    }
}

/* Constant s = 2 sqrt(Bo eps) (m = m_bar): sigma_rr = (1 - s (r - 1))/r,
 * u_r = u_r(L) - [(1 + s) ln(L/r) - s (1 - nu) (L - r)] / Y in the zone;
 * L of wr_tft_extent_residual and physics.md 8.1's values. */
static void test_constant_s_closed_form(void **state)
{
    (void)state;
    const struct {
        double tau, R, sbe, L;
    } c[] = {{6, 12, 0.01, 2.8907}, {6, 12, 0.03, 2.4345},
             {5, 10, 0.04, 2.0062}};
    for (int k = 0; k < 3; k++) {
        wr_params p = base(c[k].tau, c[k].R, 30, c[k].sbe);
        wr_residual_state st;
        double Lc, r[NR], srr[NR], stt[NR], ur[NR], ph[NR], s[NR];
        int z[NR];
        assert_ok(wr_residual_eval(&p, NULL, &st)); /* NULL: m_bar */
        assert_ok(wr_tft_extent_residual(&p, -1.0, &Lc));
        assert_close(st.L, Lc, 1e-15, 0);
        assert_close(st.L, c[k].L, 0, 5e-5);
        radii(st.L, p.r_out, r);
        assert_ok(wr_residual_eval_array(&p, NULL, NR, r, NULL, z, srr, stt,
                                         ur, ph, s));
        const double sv = 2.0 * c[k].sbe, L = st.L, nu = p.nu, Y = p.stretch;
        const double uL = L * (-sv - nu * (1 - sv * (L - 1)) / L) / Y;
        for (int i = 0; i <= 20; i++) {
            double x = r[i];
            assert_int_equal(z[i], WR_ZONE_WRINKLED);
            assert_close(srr[i], (1 - sv * (x - 1)) / x, 1e-14, 0);
            assert_close(stt[i], -sv, 1e-14, 0);
            assert_close(s[i], sv, 1e-14, 0);
            double u = uL - ((1 + sv) * log(L / x) - sv * (1 - nu) * (L - x)) /
                                Y;
            assert_close(ur[i], u, 1e-12, 0);
            double phi = (-sv - nu * srr[i]) / Y - u / x;
            assert_close(ph[i], phi, 1e-9, 1e-18);
            assert_true(ph[i] >= -1e-12 * st.phi2_max); /* rounding at L */
        }
        for (int i = 21; i < NR; i++) {
            assert_int_equal(z[i], WR_ZONE_FLAT);
            assert_true(isnan(s[i]) && ph[i] == 0.0);
        }
        /* Clapeyron: E_res = -U_stretch */
        assert_close(st.energy, -st.u_stretch, 1e-12, 0);
    }
}

/* Constant m: I(r) = eps m^2 (1 - 1/r) + Bo (r^3 - 1)/(3 m^2),
 * K(r) = eps m^2 (1 - (ln r + 1)/r) + Bo/m^2 (r^3 ln r/3 - r^3/9 + 1/9). */
struct cm {
    double eps, bo, m;
};
static double cm_I(const struct cm *c, double r)
{
    double m2 = c->m * c->m;
    return c->eps * m2 * (1 - 1 / r) + c->bo * (r * r * r - 1) / (3 * m2);
}
static double cm_K(const struct cm *c, double r)
{
    double m2 = c->m * c->m, r3 = r * r * r;
    return c->eps * m2 * (1 - (log(r) + 1) / r) +
           c->bo / m2 * (r3 * log(r) / 3 - r3 / 9 + 1.0 / 9);
}
static double cm_s(const struct cm *c, double r)
{
    double q = c->m / r;
    return c->eps * q * q + c->bo / (q * q);
}
static double cm_match(const struct cm *c, double L, double tau, double R)
{
    double srr = (1 - cm_I(c, L)) / L, s = cm_s(c, L);
    return 0.5 * (srr - s) + 0.5 * L * L * (srr + s) / (R * R) - 1 / tau;
}

static void test_constant_m_closed_form(void **state)
{
    (void)state;
    const double ms[] = {20, 27, 34};
    wr_params p = base(5, 12, 12, 0.03);
    struct cm c = {p.eps, p.bo, 0};
    for (int k = 0; k < 3; k++) {
        c.m = ms[k];
        wr_residual_m m = {.kind = WR_RESIDUAL_M_CONST, .m = ms[k]};
        wr_residual_state st;
        assert_ok(wr_residual_eval(&p, &m, &st));
        /* independent bisection on the closed-form matching function */
        double lo = 1.0, hi = 3.2;
        assert_true(cm_match(&c, lo, p.tau, p.r_out) > 0);
        for (int it = 0; it < 200; it++) {
            double mid = 0.5 * (lo + hi);
            if (cm_match(&c, mid, p.tau, p.r_out) > 0)
                lo = mid;
            else
                hi = mid;
        }
        assert_close(st.L, 0.5 * (lo + hi), 1e-13, 0);
        double r[NR], srr[NR], stt[NR], ur[NR];
        radii(st.L, p.r_out, r);
        assert_ok(wr_residual_eval_array(&p, &m, NR, r, NULL, NULL, srr, stt,
                                         ur, NULL, NULL));
        const double L = st.L, nu = p.nu, Y = p.stretch;
        const double IL = cm_I(&c, L), KL = cm_K(&c, L);
        const double uL = L * (-cm_s(&c, L) - nu * (1 - IL) / L) / Y;
        for (int i = 0; i <= 20; i++) {
            double x = r[i], Ix = cm_I(&c, x), Kx = cm_K(&c, x);
            assert_close(srr[i], (1 - Ix) / x, 1e-13, 0);
            assert_close(stt[i], -cm_s(&c, x), 1e-13, 0);
            double u = uL - ((1 - IL) * log(L) - (1 - Ix) * log(x) + KL - Kx +
                             nu * (IL - Ix)) / Y;
            assert_close(ur[i], u, 1e-12, 0);
        }
        assert_close(st.energy, -st.u_stretch, 1e-12, 0);
    }
}

/* Equilibrium d(r sigma_rr)/dr = sigma_tt and compatibility du_r/dr =
 * eps_rr by central differences (h = 1e-4: truncation ~1e-9, rounding of
 * u_r/h ~1e-15/1e-4), continuity at L, boundary values, Phi^2 >= 0. */
static void test_equilibrium_fd(void **state)
{
    (void)state;
    wr_params p = base(4.5, 12, 6, 0.02);
    wr_residual_m ms[] = {{.kind = WR_RESIDUAL_M_CONST, .m = 24},
                          {.kind = WR_RESIDUAL_M_BAR}};
    for (int k = 0; k < 2; k++) {
        wr_residual_state st;
        assert_ok(wr_residual_eval(&p, &ms[k], &st));
        const double L = st.L, h = 1e-4, nu = p.nu, Y = p.stretch;
        double worst_eq = 0, worst_cp = 0;
        for (int i = 1; i < 40; i++) {
            double x = i < 20 ? 1 + (L - 1) * i / 20.0
                              : L + (p.r_out - L) * (i - 19.5) / 20.5;
            if (fabs(x - L) < 2 * h)
                continue;
            double r[3] = {x - h, x, x + h}, srr[3], stt[3], ur[3];
            assert_ok(wr_residual_eval_array(&p, &ms[k], 3, r, NULL, NULL,
                                             srr, stt, ur, NULL, NULL));
            double d = (r[2] * srr[2] - r[0] * srr[0]) / (2 * h);
            worst_eq = fmax(worst_eq, fabs(d - stt[1]) /
                                          (fabs(srr[1]) + fabs(stt[1])));
            double err = (srr[1] - nu * stt[1]) / Y;
            double du = (ur[2] - ur[0]) / (2 * h);
            worst_cp = fmax(worst_cp, fabs(du - err) / fabs(err));
        }
        assert_true(worst_eq < 1e-8);
        assert_true(worst_cp < 1e-7);
        /* continuity at L, boundary values */
        double r[4] = {1.0, L, L * (1 + 1e-13), p.r_out}, srr[4], stt[4],
               ur[4], ph[4];
        int z[4];
        assert_ok(wr_residual_eval_array(&p, &ms[k], 4, r, NULL, z, srr, stt,
                                         ur, ph, NULL));
        assert_close(srr[0], 1.0, 1e-14, 0);
        assert_close(srr[3], 1.0 / p.tau, 1e-13, 0);
        assert_true(z[1] == WR_ZONE_WRINKLED && z[2] == WR_ZONE_FLAT);
        assert_close(srr[1], srr[2], 1e-11, 0);
        assert_close(stt[1], stt[2], 1e-11, 0);
        assert_close(stt[1], -st.s_L, 1e-14, 0);
        assert_close(ur[1], ur[2], 1e-11, 0);
        assert_close(ph[1], 0.0, 0, 1e-15);
        assert_true(st.phi2_max > 0);
    }
}

/* Simpson's rule on n (even) intervals of f over [a, b]. */
struct sctx {
    const wr_params *p;
    const wr_residual_m *m;
    int slaved; /* 0: 2 pi r e; 1: 2 pi r s Phi^2 */
};
static double simpson(const struct sctx *c, double a, double b, int n)
{
    double r[4097], srr[4097], stt[4097], ph[4097], s[4097];
    assert_true(n <= 4096 && n % 2 == 0);
    for (int i = 0; i <= n; i++)
        r[i] = a + (b - a) * i / n;
    r[n] = b;
    assert_ok(wr_residual_eval_array(c->p, c->m, (size_t)n + 1, r, NULL,
                                     NULL, srr, stt, NULL, ph, s));
    double sum = 0, nu = c->p->nu, Y = c->p->stretch;
    for (int i = 0; i <= n; i++) {
        double f = c->slaved ? s[i] * ph[i]
                             : (srr[i] * srr[i] + stt[i] * stt[i] -
                                2 * nu * srr[i] * stt[i]) / (2 * Y);
        double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * 2 * M_PI * r[i] * f;
    }
    return sum * (b - a) / (3.0 * n);
}

static void test_energy_independent(void **state)
{
    (void)state;
    wr_params p = base(5, 12, 12, 0.03);
    wr_residual_m ms[] = {{.kind = WR_RESIDUAL_M_CONST, .m = 27},
                          {.kind = WR_RESIDUAL_M_BAR}};
    for (int k = 0; k < 2; k++) {
        wr_residual_state st;
        assert_ok(wr_residual_eval(&p, &ms[k], &st));
        struct sctx c = {&p, &ms[k], 0};
        /* the zone's closed end point L belongs to the zone */
        double Uz = simpson(&c, 1.0, st.L, 4096);
        double Uf = simpson(&c, st.L * (1 + 1e-15), p.r_out, 4096);
        c.slaved = 1;
        double S = simpson(&c, 1.0, st.L, 4096);
        double r[2] = {1.0, p.r_out}, ur[2];
        assert_ok(wr_residual_eval_array(&p, &ms[k], 2, r, NULL, NULL, NULL,
                                         NULL, ur, NULL, NULL));
        double W = 2 * M_PI * (ur[0] - p.r_out / p.tau * ur[1]);
        double E = Uz + Uf + W + S;
        assert_close(st.u_stretch_zone, Uz, 1e-9, 0);
        assert_close(st.u_stretch, Uz + Uf, 1e-9, 0);
        assert_close(st.e_slaved, S, 1e-9, 0);
        assert_close(st.e_boundary, W, 1e-13, 0);
        assert_close(st.energy, E, 1e-9, 0);
        assert_close(st.energy, -st.u_stretch, 1e-12, 0);
    }
}

/* physics.md 9.2: E_res - U_dom of set A (tau 5, Bo 12, sqrt(Bo eps) 0.03,
 * m 27) and of tau 4.5, Bo 6, 0.02, m 24 (R_out 12, Y 1e3, nu 0.3). */
static void test_physics_values(void **state)
{
    (void)state;
    const struct {
        double tau, bo, sbe, m, d;
    } c[] = {{5, 12, 0.03, 27, 1.985e-4}, {4.5, 6, 0.02, 24, 1.084e-4}};
    for (int k = 0; k < 2; k++) {
        wr_params p = base(c[k].tau, 12, c[k].bo, c[k].sbe);
        wr_residual_m m = {.kind = WR_RESIDUAL_M_CONST, .m = c[k].m};
        wr_residual_state st;
        wr_tft_energies e;
        assert_ok(wr_residual_eval(&p, &m, &st));
        assert_ok(wr_tft_energies_eval(&p, &e));
        assert_close(st.energy - e.u_dom_exact, c[k].d, 0, 5e-8);
    }
}

/* Callbacks and tables. */
static int mbar_fn(double r, double *m, void *user)
{
    const wr_params *p = user;
    *m = r * pow(p->bo / p->eps, 0.25);
    return 0;
}
static int linear_fn(double r, double *m, void *user)
{
    (void)user;
    *m = 20.0 + 5.0 * r;
    return 0;
}
static int stop_fn(double r, double *m, void *user)
{
    (void)user;
    *m = 30;
    return r > 1.5;
}
static int bad_fn(double r, double *m, void *user)
{
    (void)user;
    *m = r > 1.5 ? -1.0 : 30.0;
    return 0;
}

static void test_callbacks_tables(void **state)
{
    (void)state;
    wr_params p = base(6, 12, 30, 0.03);
    wr_residual_state a, b;
    /* the root finder on constant s (a callback giving m_bar) against the
     * closed form */
    wr_residual_m f = {.kind = WR_RESIDUAL_M_FUNC, .fn = mbar_fn, .user = &p};
    assert_ok(wr_residual_eval(&p, &f, &b));
    assert_ok(wr_residual_eval(&p, NULL, &a));
    assert_close(b.L, a.L, 1e-13, 0);
    assert_close(b.energy, a.energy, 1e-12, 0);
    /* a one-point table is a constant m; a table of a linear m is the
     * linear callback (nodes as breakpoints) */
    double tr[3] = {0.5, 2.0, 4.0}, tm[3] = {27, 27, 27};
    wr_residual_m t = {.kind = WR_RESIDUAL_M_TABLE, .n = 1, .r = tr,
                       .m_of_r = tm};
    wr_residual_m c = {.kind = WR_RESIDUAL_M_CONST, .m = 27};
    assert_ok(wr_residual_eval(&p, &t, &a));
    assert_ok(wr_residual_eval(&p, &c, &b));
    assert_close(a.L, b.L, 1e-14, 0);
    assert_close(a.energy, b.energy, 1e-13, 0);
    for (int i = 0; i < 3; i++)
        tm[i] = 20.0 + 5.0 * tr[i];
    t.n = 3;
    f.fn = linear_fn;
    assert_ok(wr_residual_eval(&p, &t, &a));
    assert_ok(wr_residual_eval(&p, &f, &b));
    assert_close(a.L, b.L, 1e-13, 0);
    assert_close(a.energy, b.energy, 1e-12, 0);
    assert_close(a.energy, -a.u_stretch, 1e-12, 0);
    /* a callback that stops, one that returns m <= 0 */
    f.fn = stop_fn;
    assert_status(wr_residual_eval(&p, &f, &a), WR_ESTOPPED);
    assert_true(isnan(a.L) && isnan(a.energy));
    f.fn = bad_fn;
    assert_status(wr_residual_eval(&p, &f, &a), WR_EINVAL);
    /* bad tables */
    tr[1] = 0.4;
    assert_status(wr_residual_eval(&p, &t, &a), WR_EINVAL);
    tr[1] = 2.0;
    tm[2] = 0.0;
    assert_status(wr_residual_eval(&p, &t, &a), WR_EINVAL);
    t.n = 0;
    assert_status(wr_residual_eval(&p, &t, &a), WR_EINVAL);
}

static void test_rejections(void **state)
{
    (void)state;
    wr_params p = base(6, 12, 30, 0.03);
    wr_residual_state st;
    double r = 2.0, srr = 0;
    wr_residual_m m = {.kind = WR_RESIDUAL_M_CONST, .m = NAN};
    assert_status(wr_residual_eval(&p, &m, &st), WR_EINVAL);
    m.m = 0;
    assert_status(wr_residual_eval(&p, &m, &st), WR_EINVAL);
    m.m = 1e300; /* s overflows: a status, not GSL's error handler */
    assert_status(wr_residual_eval(&p, &m, &st), WR_ENUMERIC);
    m.kind = WR_RESIDUAL_S_CONST;
    m.s = -1e-3;
    assert_status(wr_residual_eval(&p, &m, &st), WR_EINVAL);
    m.kind = WR_RESIDUAL_M_FUNC;
    assert_status(wr_residual_eval(&p, &m, &st), WR_EINVAL); /* NULL fn */
    m.kind = (wr_residual_m_kind)9;
    assert_status(wr_residual_eval(&p, &m, &st), WR_EINVAL);
    assert_status(wr_residual_eval(NULL, NULL, &st), WR_EINVAL);
    assert_status(wr_residual_eval(&p, NULL, NULL), WR_EINVAL);
    /* no wrinkled zone: NaN everywhere, never 0 */
    p.tau = 1.5;
    assert_status(wr_residual_eval_array(&p, NULL, 1, &r, &st, NULL, &srr,
                                         NULL, NULL, NULL, NULL),
                  WR_EDOMAIN);
    assert_true(isnan(st.L) && isnan(st.energy) && isnan(srr));
    /* above TFT onset but s too large for a zone; constant m likewise */
    p.tau = 2.2;
    m.kind = WR_RESIDUAL_S_CONST;
    m.s = 0.2;
    assert_status(wr_residual_eval(&p, &m, &st), WR_EDOMAIN);
    m.kind = WR_RESIDUAL_M_CONST;
    m.m = 3;
    assert_status(wr_residual_eval(&p, &m, &st), WR_EDOMAIN);
    /* radius outside the sheet */
    p.tau = 6;
    r = 12.5;
    assert_status(wr_residual_eval_array(&p, NULL, 1, &r, &st, NULL, &srr,
                                         NULL, NULL, NULL, NULL),
                  WR_EDOMAIN);
    /* R_out = inf: fields and L, energies NaN; L = (1 + s)/(2/tau + 2 s) */
    p.r_out = INFINITY;
    r = 5.0;
    assert_ok(wr_residual_eval_array(&p, NULL, 1, &r, &st, NULL, &srr, NULL,
                                     NULL, NULL, NULL));
    assert_close(st.L, 1.06 / (2.0 / 6 + 0.12), 1e-14, 0);
    assert_close(srr, st.A + st.C / 25, 1e-14, 0);
    assert_close(st.A, 1.0 / 6, 1e-14, 0);
    assert_true(isnan(st.energy) && isnan(st.u_stretch));
    /* names */
    wr_residual_m_kind kind;
    assert_string_equal(wr_residual_m_kind_name(WR_RESIDUAL_M_TABLE), "table");
    assert_ok(wr_residual_m_kind_from_name("Hoop", &kind));
    assert_int_equal(kind, WR_RESIDUAL_S_CONST);
    assert_null(wr_residual_m_kind_name((wr_residual_m_kind)5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_s0_is_tft),
        cmocka_unit_test(test_constant_s_closed_form),
        cmocka_unit_test(test_constant_m_closed_form),
        cmocka_unit_test(test_equilibrium_fd),
        cmocka_unit_test(test_energy_independent),
        cmocka_unit_test(test_physics_values),
        cmocka_unit_test(test_callbacks_tables),
        cmocka_unit_test(test_rejections),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
