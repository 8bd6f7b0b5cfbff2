/* Tests of the relaxer's Kirchhoff bending energy (src/relax/relax_fvk.c,
 * include/wrinkle/relax.h): the density (B/2) [(lap zeta)^2 - 2 (1 - nu)
 * det(grad grad zeta)] on the annulus 1 < r < R against closed forms:
 *   zeta = c r^2          4 pi B c^2 (1 + nu) (R^2 - 1)   (exact: the
 *                         stencils are exact on quadratics, the trapezoid
 *                         on r dr)
 *   zeta = c ln r         pi B (1 - nu) c^2 (1 - R^-2)     (lap = 0: the det
 *                         term alone, an edge term)
 *   zeta = r^n cos n th   pi B (1 - nu) n^2 (n - 1) (R^(2n-2) - 1)
 *                         (harmonic: the twist term H_rt)
 * the last two with their observed order of convergence printed (second
 * order asserted); on a field that vanishes near both edges the Kirchhoff
 * and Laplacian forms differ by O(h^2) (the det term is written pointwise,
 * not in its divergence form: a non-negative density per node); the exact
 * gradient of the Kirchhoff form against central differences; and the
 * preconditioner's zeta block against the Hessian (P v = H v). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "relax_state.h"
#include "testutil.h"

static const double B = 2e-3, NU = 0.3, R = 2.5;

/* A sheet on 1 < r < R (uniform grid of nr nodes if uniform, else the
 * default stretched one), bending form bf. */
static wr_relax *sheet(size_t nr, size_t nt, int uniform, wr_relax_bending bf)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 2.0;
    p.bo = 5.0;
    p.eps = B;
    p.stretch = 100.0;
    p.r_out = R;
    p.nu = NU;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    if (uniform) {
        o.r_fine = R;
        o.fine_fraction = 1.0;
    } else {
        o.r_fine = 1.6;
        o.fine_fraction = 0.5;
    }
    o.bending = bf;
    o.zeta_noise = 0.0;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    return rx;
}

typedef double (*field_fn)(double r, double th);

static double bend_of(wr_relax *rx, field_fn f)
{
    const size_t n = rx->n, nt = rx->nt;
    double *x = calloc(3 * n, sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < rx->nr; i++)
        for (size_t j = 0; j < nt; j++)
            x[2 * n + i * nt + j] = f(rx->r[i], 2.0 * M_PI * (double)j / (double)nt);
    wr_relax_energy e;
    assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, NULL, NULL, NULL));
    free(x);
    return e.bend;
}

static double f_r2(double r, double th) { (void)th; return 0.3 * r * r; }
static double f_ln(double r, double th) { (void)th; return 0.3 * log(r); }
static double f_n3(double r, double th) { return r * r * r * cos(3.0 * th); }

static void test_quadratic_exact(void **state)
{
    (void)state;
    const double c = 0.3, exact = 4.0 * M_PI * B * c * c * (1.0 + NU) * (R * R - 1.0);
    const int uni[2] = {1, 0};
    for (int k = 0; k < 2; k++) {
        wr_relax *rx = sheet(17, 8, uni[k], WR_RELAX_BENDING_KIRCHHOFF);
        double e = bend_of(rx, f_r2);
        printf("zeta = c r^2 (%s grid): E_bend %.15g, closed form %.15g, "
               "relative error %.2e\n", uni[k] ? "uniform" : "stretched", e,
               exact, fabs(e - exact) / exact);
        /* uniform: exact; stretched: the central zeta_r is first order where
         * the spacing changes, so only close */
        assert_close(e, exact, uni[k] ? 1e-12 : 1e-2, 0.0);
        wr_relax_destroy(rx);
    }
}

/* Observed order of the error against a closed form on uniform grids. */
static void converge(const char *name, field_fn f, double exact, size_t nt)
{
    const size_t nrs[4] = {41, 81, 161, 321};
    double err[4];
    for (int k = 0; k < 4; k++) {
        wr_relax *rx = sheet(nrs[k], nt, 1, WR_RELAX_BENDING_KIRCHHOFF);
        double e = bend_of(rx, f);
        err[k] = fabs(e - exact) / exact;
        printf("%s, nr %zu: E_bend %.12g (closed form %.12g), relative error "
               "%.3e", name, nrs[k], e, exact, err[k]);
        if (k)
            printf(", observed order %.3f", log2(err[k - 1] / err[k]));
        printf("\n");
        wr_relax_destroy(rx);
    }
    for (int k = 1; k < 4; k++)
        assert_true(log2(err[k - 1] / err[k]) > 1.8);
    assert_true(err[3] < 1e-3);
}

static void test_log_edge_term(void **state)
{
    (void)state;
    const double c = 0.3;
    converge("zeta = c ln r", f_ln, M_PI * B * (1.0 - NU) * c * c * (1.0 - 1.0 / (R * R)),
             8);
}

static void test_harmonic_twist(void **state)
{
    (void)state;
    const double n = 3.0;
    converge("zeta = r^3 cos 3 theta", f_n3,
             M_PI * B * (1.0 - NU) * n * n * (n - 1.0) * (pow(R, 2.0 * n - 2.0) - 1.0),
             16);
}

/* A bump that vanishes (with its derivatives, to round-off) near both
 * edges: the det term integrates to zero, so the forms agree to O(h^2). */
static double f_bump(double r, double th)
{
    double s = (r - 1.0) / (R - 1.0);
    if (s <= 0.15 || s >= 0.85)
        return 0.0;
    double t = (s - 0.15) / 0.7, w = sin(M_PI * t);
    return 1e-2 * pow(w, 6) * (1.0 + 0.5 * cos(5.0 * th));
}

static void test_interior_agree(void **state)
{
    (void)state;
    const size_t nrs[3] = {41, 81, 161};
    double d[3];
    for (int k = 0; k < 3; k++) {
        wr_relax *a = sheet(nrs[k], 32, 1, WR_RELAX_BENDING_KIRCHHOFF);
        wr_relax *b = sheet(nrs[k], 32, 1, WR_RELAX_BENDING_LAPLACIAN);
        double ea = bend_of(a, f_bump), eb = bend_of(b, f_bump);
        d[k] = fabs(ea - eb) / eb;
        printf("interior bump, nr %zu: Kirchhoff %.12g, Laplacian %.12g, "
               "relative difference %.3e", nrs[k], ea, eb, d[k]);
        if (k)
            printf(", observed order %.3f", log2(d[k - 1] / d[k]));
        printf("\n");
        wr_relax_destroy(a);
        wr_relax_destroy(b);
    }
    assert_true(d[2] < 1e-3);
    assert_true(log2(d[1] / d[2]) > 1.8);
}

struct efn {
    wr_relax *rx;
    size_t n;
};

static double energy_of(const double *x, void *user)
{
    struct efn *e = user;
    wr_relax_energy en;
    wr_relax_energy_eval(e->rx, x, x + e->n, x + 2 * e->n, &en, NULL, NULL, NULL);
    return en.total;
}

/* The exact gradient of the Kirchhoff form (stretched grid, every field
 * random) against central differences, 1e-6 relative. */
static void test_gradient(void **state)
{
    (void)state;
    uint64_t rng = 24681357;
    wr_relax *rx = sheet(12, 16, 0, WR_RELAX_BENDING_KIRCHHOFF);
    const size_t n = rx->n;
    double *x = malloc(3 * n * sizeof *x), *g = malloc(3 * n * sizeof *g);
    assert_non_null(x && g);
    for (size_t k = 0; k < n; k++) {
        x[k] = 0.02 * wr_test_urand(&rng);
        x[n + k] = 0.02 * wr_test_urand(&rng);
        x[2 * n + k] = 0.05 * wr_test_urand(&rng);
    }
    wr_relax_energy e;
    assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, g, g + n, g + 2 * n));
    struct efn ef = {rx, n};
    double err = wr_test_gradcheck(energy_of, &ef, x, 3 * n, g, NULL, 0, 1e-6, 1e-3);
    printf("Kirchhoff gradient check: max relative error %.3g\n", err);
    assert_true(err <= 1e-6);
    free(x);
    free(g);
    wr_relax_destroy(rx);
}

/* The density is non-negative node by node, so the discrete Kirchhoff
 * energy of any field is >= 0: random fields, grid-scale included. */
static void test_nonnegative(void **state)
{
    (void)state;
    uint64_t rng = 13572468;
    wr_relax *rx = sheet(12, 16, 0, WR_RELAX_BENDING_KIRCHHOFF);
    const size_t n = rx->n;
    double *x = calloc(3 * n, sizeof *x);
    assert_non_null(x);
    for (int t = 0; t < 50; t++) {
        for (size_t k = 0; k < n; k++)
            x[2 * n + k] = wr_test_urand(&rng) * (t % 2 ? 1.0 : (double)(k % 7));
        wr_relax_energy e;
        assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, NULL, NULL, NULL));
        assert_true(e.bend >= 0.0);
    }
    free(x);
    wr_relax_destroy(rx);
}

/* P v = H v in the zeta block at a tensile axisymmetric reference (tau 1.5:
 * no clipping), Kirchhoff bending. */
static void test_precond_hessian(void **state)
{
    (void)state;
    uint64_t rng = 97531;
    wr_params p;
    wr_params_default(&p);
    p.tau = 1.5;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    p.nu = NU;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 24;
    o.ntheta = 32;
    o.zeta_noise = 0.0;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    assert_int_equal(o.bending, WR_RELAX_BENDING_KIRCHHOFF);
    const size_t n = rx->n, m = 3 * n;
    assert_ok(wr_relax_pc_refresh(rx));
    double *v = calloc(m, sizeof *v), *pv = malloc(m * sizeof *pv);
    double *xp = malloc(m * sizeof *xp), *xm = malloc(m * sizeof *xm);
    double *gp = malloc(m * sizeof *gp), *gm = malloc(m * sizeof *gm);
    assert_non_null(v && pv && xp && xm && gp && gm);
    for (size_t k = 2 * n; k < m; k++)
        v[k] = 1e-2 * wr_test_urand(&rng);
    assert_ok(wr_relax_pc_apply(rx, v, pv));
    const double t = 1e-4;
    for (size_t k = 0; k < m; k++) {
        xp[k] = rx->x[k] + t * v[k];
        xm[k] = rx->x[k] - t * v[k];
    }
    wr_relax_energy e;
    wr_fvk_energy(rx, xp, &e, gp);
    wr_fvk_energy(rx, xm, &e, gm);
    double num = 0.0, den = 0.0;
    for (size_t k = 2 * n; k < m; k++) {
        double hv = (gp[k] - gm[k]) / (2.0 * t);
        num = fmax(num, fabs(pv[k] - hv));
        den = fmax(den, fabs(hv));
    }
    printf("Kirchhoff P v against H v (zeta block): %.3g\n", num / den);
    assert_true(num / den <= 1e-6);
    free(v);
    free(pv);
    free(xp);
    free(xm);
    free(gp);
    free(gm);
    wr_relax_destroy(rx);
}

static void test_bad_form(void **state)
{
    (void)state;
    wr_params p;
    wr_params_default(&p);
    p.tau = 2.0;
    p.r_out = 3.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 12;
    o.ntheta = 8;
    o.bending = (wr_relax_bending)5;
    wr_relax *rx = (wr_relax *)&rx;
    assert_status(wr_relax_create(&p, &o, &rx), WR_EINVAL);
    assert_null(rx);
    assert_non_null(strstr(wr_last_error(), "bending"));
    wr_relax_bending b;
    assert_ok(wr_relax_bending_from_name("laplacian", &b));
    assert_int_equal(b, WR_RELAX_BENDING_LAPLACIAN);
    assert_status(wr_relax_bending_from_name("plate", &b), WR_EINVAL);
    assert_string_equal(wr_relax_bending_name(WR_RELAX_BENDING_KIRCHHOFF),
                        "kirchhoff");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quadratic_exact),
        cmocka_unit_test(test_log_edge_term),
        cmocka_unit_test(test_harmonic_twist),
        cmocka_unit_test(test_interior_agree),
        cmocka_unit_test(test_gradient),
        cmocka_unit_test(test_nonnegative),
        cmocka_unit_test(test_precond_hessian),
        cmocka_unit_test(test_bad_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
