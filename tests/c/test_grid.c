/* Tests of the polar grid (grid.h): argument checks, geometry, the
 * quadrature rule (exact for integrands linear in r on any radii), the
 * spectral d_theta (exact on Fourier modes, Nyquist zeroed, skew-symmetric)
 * and sectors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static wr_grid *make(size_t nr, size_t nt, const double *radii, unsigned k)
{
    wr_grid_params p;
    assert_ok(wr_grid_params_default(&p));
    p.nr = nr;
    p.ntheta = nt;
    p.radii = radii;
    p.sector = k;
    p.r_min = 1.0;
    p.r_max = 3.0;
    wr_grid *g = NULL;
    assert_ok(wr_grid_create(&p, &g));
    return g;
}

static void test_rejections(void **state)
{
    (void)state;
    wr_grid_params p;
    wr_grid *g = (wr_grid *)0x1;
    assert_status(wr_grid_params_default(NULL), WR_EINVAL);
    assert_status(wr_grid_create(NULL, &g), WR_EINVAL);
    assert_null(g);
    wr_grid_params_default(&p);
    assert_status(wr_grid_create(&p, NULL), WR_EINVAL);
    p.nr = 1;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_params_default(&p);
    p.ntheta = 3;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_params_default(&p);
    p.r_min = 0.0;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_params_default(&p);
    p.r_max = p.r_min;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_params_default(&p);
    p.r_max = NAN;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_params_default(&p);
    p.plan_measure = 2;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_params_default(&p);
    p.sector = 5000;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    double bad1[3] = {1.0, 1.0, 2.0}, bad2[3] = {-1.0, 1.0, 2.0},
           bad3[3] = {1.0, NAN, 2.0};
    wr_grid_params_default(&p);
    p.nr = 3;
    p.radii = bad1;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    p.radii = bad2;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    p.radii = bad3;
    assert_status(wr_grid_create(&p, &g), WR_EINVAL);
    wr_grid_destroy(NULL);
    assert_int_equal(wr_grid_nr(NULL), 0);
    assert_null(wr_grid_radii(NULL));
    double v;
    assert_status(wr_grid_integrate(NULL, &v, &v), WR_EINVAL);
}

static void test_geometry_and_quadrature(void **state)
{
    (void)state;
    double radii[7] = {1.0, 1.1, 1.35, 1.5, 2.0, 2.2, 3.0};
    wr_grid *g = make(7, 16, radii, 1);
    const double *w = wr_grid_weights(g);
    double sw = 0.0;
    for (size_t i = 0; i < 7; i++)
        sw += w[i];
    assert_close(sw, 2.0, 1e-15, 0);                /* sum w = r_max - r_min */
    assert_close(w[0], 0.05, 1e-15, 0);
    assert_close(w[3], 0.5 * (0.15 + 0.5), 1e-15, 0);
    assert_close(wr_grid_qtheta(g), 2 * M_PI / 16, 1e-15, 0);
    /* int dtheta int dr r (a + b cos 2theta) = 2 pi a (9 - 1)/2 exactly. */
    double f[7 * 16];
    for (size_t i = 0; i < 7; i++)
        for (size_t j = 0; j < 16; j++)
            f[i * 16 + j] = radii[i] * (0.7 + 0.3 * cos(2 * wr_grid_theta(g, j)));
    double v;
    assert_ok(wr_grid_integrate(g, f, &v));
    assert_close(v, 2 * M_PI * 0.7 * 4.0, 1e-14, 0);
    wr_grid_destroy(g);
    /* uniform radii include both ends exactly */
    g = make(5, 8, NULL, 1);
    assert_close(wr_grid_radii(g)[0], 1.0, 0, 0);
    assert_close(wr_grid_radii(g)[4], 3.0, 0, 0);
    assert_close(wr_grid_radii(g)[2], 2.0, 1e-15, 0);
    wr_grid_destroy(g);
}

static void test_dtheta_modes(void **state)
{
    (void)state;
    const size_t nt = 16;
    for (unsigned k = 1; k <= 3; k += 2) {
        wr_grid *g = make(3, nt, NULL, k);
        double complex a[3 * 16], d[3 * 16];
        int n[3] = {3, -5, 8}; /* 8 = Nyquist */
        for (size_t i = 0; i < 3; i++)
            for (size_t j = 0; j < nt; j++)
                a[i * nt + j] = cexp(I * (double)((int)k * n[i]) * wr_grid_theta(g, j));
        assert_ok(wr_grid_dtheta(g, a, d));
        for (size_t i = 0; i < 3; i++)
            for (size_t j = 0; j < nt; j++) {
                double complex want = i == 2 ? 0.0 : I * (double)((int)k * n[i]) * a[i * nt + j];
                assert_close(creal(d[i * nt + j]), creal(want), 0, 1e-12 * k);
                assert_close(cimag(d[i * nt + j]), cimag(want), 0, 1e-12 * k);
            }
        assert_close(wr_grid_wavenumber(g, 3), 3.0 * k, 0, 0);
        assert_close(wr_grid_wavenumber(g, 13), -3.0 * k, 0, 0);
        assert_close(wr_grid_wavenumber(g, 8), 0.0, 0, 0);
        assert_close(wr_grid_theta(g, 4), 2 * M_PI / k * 4 / 16, 1e-15, 0);
        assert_int_equal(wr_grid_sector(g), k);
        wr_grid_destroy(g);
    }
}

/* <u, D v> = -<D u, v> for random real u, v (D^T = -D). */
static void test_dtheta_skew(void **state)
{
    (void)state;
    const size_t nr = 2, nt = 10, n = nr * nt;
    wr_grid *g = make(nr, nt, NULL, 1);
    double complex u[20], v[20], du[20], dv[20];
    srand(3);
    for (size_t k = 0; k < n; k++) {
        u[k] = rand() / (double)RAND_MAX - 0.5;
        v[k] = rand() / (double)RAND_MAX - 0.5;
    }
    assert_ok(wr_grid_dtheta(g, u, du));
    assert_ok(wr_grid_dtheta(g, v, dv));
    double a = 0, b = 0;
    for (size_t k = 0; k < n; k++) {
        a += creal(u[k]) * creal(dv[k]);
        b += creal(du[k]) * creal(v[k]);
        assert_close(cimag(du[k]), 0.0, 0, 1e-14); /* real in, real out */
    }
    assert_close(a, -b, 1e-13, 1e-15);
    assert_status(wr_grid_dtheta(g, NULL, du), WR_EINVAL);
    wr_grid_destroy(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_geometry_and_quadrature),
        cmocka_unit_test(test_dtheta_modes),
        cmocka_unit_test(test_dtheta_skew),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
