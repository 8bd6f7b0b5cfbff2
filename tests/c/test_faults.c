/* Numerical faults (issue "robustness"): the GL energy and minimiser detect
 * NaN/Inf, stop with a status and keep the last good state.
 *  - wr_gl_eval on a field with a NaN, or whose energy overflows, is
 *    WR_ENUMERIC with a message, and the energy struct is not a silent NaN;
 *  - wr_gl_minimize from a finite field whose energy overflows stops with
 *    WR_ENUMERIC and returns the field it was given (finite, unchanged up to
 *    the projection the minimiser applies and the rounding of the variable
 *    scaling);
 *  - a run stopped by its evaluation limit (WR_EMAXITER) or by the monitor
 *    (WR_ESTOPPED) returns the best field found: finite, and with an energy
 *    no higher than the start.
 *  - the relaxer with an unstable FIRE step (dt far above the stability
 *    limit) stops with WR_ENUMERIC when the energy runs away or turns
 *    non-finite and keeps the state of the last good step: finite, its
 *    energy recomputed from it equals the reported one, a checkpoint of it
 *    loads; the damped integrator rejects such steps itself. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

#define NR 16
#define NT 32

static wr_grid *g;
static wr_gl *gl;

static int setup(void **state)
{
    (void)state;
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = NR;
    gp.ntheta = NT;
    gp.r_min = 1.0;
    gp.r_max = 2.5;
    if (wr_grid_create(&gp, &g) != WR_OK)
        return -1;
    wr_params p;
    wr_params_default(&p);
    p.r_out = 50.0;
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 40;
    return wr_gl_create_lame(g, &p, &o, &gl) == WR_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
    return 0;
}

static void noise(double complex *psi, double amp)
{
    assert_ok(wr_gl_init_random(g, amp * wr_gl_psi_scale(gl), 7, 0, psi));
}

static void assert_all_finite(const double complex *psi)
{
    for (size_t k = 0; k < NR * NT; k++) {
        assert_true(isfinite(creal(psi[k])));
        assert_true(isfinite(cimag(psi[k])));
    }
}

static void test_eval_nan_and_overflow(void **state)
{
    (void)state;
    double complex psi[NR * NT], grad[NR * NT];
    wr_gl_energy e;
    noise(psi, 1.0);
    psi[NT + 3] = NAN;
    assert_status(wr_gl_eval(gl, psi, &e, grad), WR_ENUMERIC);
    assert_non_null(strstr(wr_last_error(), "not finite"));
    noise(psi, 1.0);
    for (size_t k = 0; k < NR * NT; k++)
        psi[k] *= 1e100; /* finite field, energy ~ |psi|^4 overflows */
    assert_status(wr_gl_eval(gl, psi, &e, NULL), WR_ENUMERIC);
    double v;
    assert_status(wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, psi, &v, NULL),
                  WR_ENUMERIC);
}

static void test_minimize_overflowing_start(void **state)
{
    (void)state;
    double complex psi[NR * NT], psi0[NR * NT];
    noise(psi, 1.0);
    for (size_t k = 0; k < NR * NT; k++)
        psi[k] *= 1e100;
    memcpy(psi0, psi, sizeof psi);
    wr_gl_min_options mo;
    wr_gl_min_result r;
    assert_ok(wr_gl_min_options_default(&mo));
    assert_status(wr_gl_minimize(gl, psi, &mo, &r), WR_ENUMERIC);
    assert_int_equal(r.status, WR_ENUMERIC);
    assert_true(r.evaluations >= 1);
    assert_all_finite(psi);
    /* The minimiser works without the Nyquist mode of each ring (invisible
     * to the spectral d_theta): the field it keeps is the given one with
     * that mode projected out, up to the rounding of the variable scaling. */
    double big = 0.0;
    for (size_t i = 0; i < NR; i++) {
        double complex *row = psi0 + i * NT, c = 0;
        for (size_t j = 0; j < NT; j += 2)
            c += row[j] - row[j + 1];
        c /= NT;
        for (size_t j = 0; j < NT; j += 2) {
            row[j] -= c;
            row[j + 1] += c;
        }
    }
    for (size_t k = 0; k < NR * NT; k++)
        big = fmax(big, cabs(psi0[k]));
    for (size_t k = 0; k < NR * NT; k++)
        assert_true(cabs(psi[k] - psi0[k]) <= 1e-15 * big);
}

/* Energy finite, but the minimiser's scaled objective E / E_0 overflows
 * (absurd weight): a numerical fault, not an opaque NLopt failure. */
static void test_minimize_scaled_objective_overflow(void **state)
{
    (void)state;
    wr_params p;
    wr_params_default(&p);
    p.r_out = 50.0;
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 40;
    o.weight_nonlin = 1e303;
    wr_gl *heavy;
    assert_ok(wr_gl_create_lame(g, &p, &o, &heavy));
    double complex psi[NR * NT];
    assert_ok(wr_gl_init_random(g, 100 * wr_gl_psi_scale(heavy), 7, 0, psi));
    wr_gl_energy e;
    assert_ok(wr_gl_eval(heavy, psi, &e, NULL));
    wr_gl_min_options mo;
    wr_gl_min_result r;
    assert_ok(wr_gl_min_options_default(&mo));
    assert_status(wr_gl_minimize(heavy, psi, &mo, &r), WR_ENUMERIC);
    assert_all_finite(psi);
    wr_gl_destroy(heavy);
}

static int stop_after(const wr_gl_iter_info *info, void *user)
{
    return info->iteration >= *(long *)user;
}

static void test_limits_keep_best_state(void **state)
{
    (void)state;
    double complex psi[NR * NT];
    wr_gl_energy e0, e1;
    wr_gl_min_options mo;
    wr_gl_min_result r;
    noise(psi, 3.0);
    assert_ok(wr_gl_eval(gl, psi, &e0, NULL));
    assert_ok(wr_gl_min_options_default(&mo));
    mo.maxeval = 25;
    assert_status(wr_gl_minimize(gl, psi, &mo, &r), WR_EMAXITER);
    assert_all_finite(psi);
    assert_ok(wr_gl_eval(gl, psi, &e1, NULL));
    assert_true(e1.total <= e0.total);
    assert_close(e1.total, r.energy.total, 1e-14, 0);
    /* monitor stop after 5 accepted steps */
    long five = 5;
    noise(psi, 3.0);
    mo.maxeval = 0;
    mo.monitor = stop_after;
    mo.user = &five;
    assert_status(wr_gl_minimize(gl, psi, &mo, &r), WR_ESTOPPED);
    assert_all_finite(psi);
    assert_ok(wr_gl_eval(gl, psi, &e1, NULL));
    assert_true(e1.total < e0.total);
    assert_int_equal(r.iterations, 5);
}

static wr_relax *unstable_relax(wr_relax_integrator integ, double dt)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    wr_relax_options o;
    assert_ok(wr_relax_options_default(&o));
    o.nr = 16;
    o.ntheta = 16;
    o.zeta_noise = 1e-3;
    o.integrator = integ;
    o.dt_init = o.dt_max = dt;
    wr_relax *rx;
    assert_ok(wr_relax_create(&p, &o, &rx));
    return rx;
}

static void test_relax_runaway_keeps_last_good_state(void **state)
{
    (void)state;
    const size_t n = 16 * 16;
    double dts[3] = {1.5, 2.0, 5.0};
    for (int k = 0; k < 3; k++) {
        wr_relax *rx = unstable_relax(WR_RELAX_FIRE, dts[k]);
        wr_relax_run_options ro;
        assert_ok(wr_relax_run_options_default(&ro));
        ro.ftol = 0.0;
        ro.etol = 0.0;
        ro.max_steps = 3000;
        wr_relax_result res;
        assert_status(wr_relax_run(rx, &ro, &res), WR_ENUMERIC);
        assert_non_null(strstr(wr_last_error(), "is kept"));
        assert_true(res.steps < 100);
        assert_true(isfinite(res.energy.total) && isfinite(res.force_inf));
        double *x = malloc(3 * n * sizeof *x);
        assert_non_null(x);
        assert_ok(wr_relax_get_state(rx, x, x + n, x + 2 * n));
        for (size_t i = 0; i < 3 * n; i++)
            assert_true(isfinite(x[i]));
        wr_relax_energy e;
        assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, NULL, NULL,
                                       NULL));
        assert_true(e.total == res.energy.total); /* the kept step, exactly */
        free(x);
        char path[64];
        snprintf(path, sizeof path, "/tmp/wr_faults_%d.wrc", (int)getpid());
        assert_ok(wr_relax_checkpoint_write(rx, path));
        wr_relax *back;
        assert_ok(wr_relax_checkpoint_read(path, &back));
        wr_relax_destroy(back);
        remove(path);
        wr_relax_destroy(rx);
    }
    /* the damped integrator halves dt on a rise: same dt, no fault */
    wr_relax *rx = unstable_relax(WR_RELAX_DAMPED, 5.0);
    wr_relax_run_options ro;
    assert_ok(wr_relax_run_options_default(&ro));
    ro.ftol = 0.0;
    ro.etol = 0.0;
    ro.max_steps = 200;
    wr_relax_result res;
    assert_status(wr_relax_run(rx, &ro, &res), WR_EMAXITER);
    assert_true(isfinite(res.energy.total));
    assert_true(res.dt < 5.0);
    wr_relax_destroy(rx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eval_nan_and_overflow),
        cmocka_unit_test(test_minimize_overflowing_start),
        cmocka_unit_test(test_minimize_scaled_objective_overflow),
        cmocka_unit_test(test_limits_keep_best_state),
        cmocka_unit_test(test_relax_runaway_keeps_last_good_state),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
