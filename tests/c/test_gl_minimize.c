/* Tests of the L-BFGS minimiser of the Ginzburg-Landau energy (gl.h):
 * it lowers the energy and stops on its tolerances with an honest status,
 * limits and a monitor stop it with the matching status, Dirichlet rings
 * stay fixed, bad options are rejected with messages; and the `wrinkle gl`
 * tool prints the JSON keys of the issue with a gradient check <= 1e-6. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "testutil.h"

typedef struct fixture {
    wr_grid *g;
    wr_gl *gl;
    double complex *psi;
    size_t n;
} fixture;

static void make(fixture *F, int bc)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = 8;
    gp.ntheta = 64;
    gp.r_min = 2.35;
    gp.r_max = 2.45;
    assert_ok(wr_grid_create(&gp, &F->g));
    wr_params p;
    wr_params_default(&p);
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 125;
    o.bc_inner = o.bc_outer = bc;
    assert_ok(wr_gl_create_lame(F->g, &p, &o, &F->gl));
    F->n = gp.nr * gp.ntheta;
    F->psi = malloc(F->n * sizeof *F->psi);
    assert_ok(wr_gl_init_slaved(F->gl, F->psi));
    assert_ok(wr_gl_init_random(F->g, 0.2 * wr_gl_psi_scale(F->gl), 42, 1,
                                F->psi));
}

static void drop(fixture *F)
{
    free(F->psi);
    wr_gl_destroy(F->gl);
    wr_grid_destroy(F->g);
}

static void test_converges(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_NATURAL);
    wr_gl_energy e0;
    assert_ok(wr_gl_eval(F.gl, F.psi, &e0, NULL));
    wr_gl_min_options mo;
    assert_ok(wr_gl_min_options_default(&mo));
    mo.ftol_rel = 1e-9;
    mo.xtol_rel = 0;
    wr_gl_min_result res;
    wr_status s = wr_gl_minimize(F.gl, F.psi, &mo, &res);
    print_message("converge: status %d nlopt %d iters %ld evals %ld E %.6g -> "
                  "%.6g grad_inf %.3g\n", (int)s, res.nlopt_result,
                  res.iterations, res.evaluations, e0.total, res.energy.total,
                  res.grad_inf);
    assert_ok(s);
    assert_int_equal(res.status, WR_OK);
    assert_true(res.nlopt_result == 3 || res.nlopt_result == 1); /* FTOL / SUCCESS */
    assert_true(res.energy.total < 1e-2 * e0.total);
    assert_true(res.evaluations >= res.iterations && res.iterations > 10);
    assert_true(res.evaluations < mo.maxeval);
    /* the reported energy is the energy of the returned field */
    wr_gl_energy e1;
    assert_ok(wr_gl_eval(F.gl, F.psi, &e1, NULL));
    assert_close(e1.total, res.energy.total, 1e-15, 0);
    assert_close(e1.u_m + e1.u_psi + e1.u_nonlin, e1.total, 1e-14, 0);
    drop(&F);
}

static void test_limits(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_NATURAL);
    wr_gl_min_options mo;
    wr_gl_min_options_default(&mo);
    mo.maxeval = 5;
    wr_gl_min_result res;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EMAXITER);
    assert_int_equal(res.status, WR_EMAXITER);
    assert_int_equal(res.nlopt_result, 5);
    assert_true(res.evaluations <= 6);
    assert_true(isfinite(res.energy.total) && isfinite(res.grad_inf));
    wr_gl_min_options_default(&mo);
    mo.maxtime = 1e-9;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EMAXTIME);
    drop(&F);
}

static int stop_after_3(const wr_gl_iter_info *it, void *user)
{
    long *calls = user;
    ++*calls;
    assert_true(it->evaluations >= it->iteration);
    assert_true(isfinite(it->energy) && it->grad_inf >= 0 && it->seconds >= 0);
    return it->iteration >= 3;
}

static void test_monitor_stop(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_NATURAL);
    wr_gl_min_options mo;
    wr_gl_min_options_default(&mo);
    long calls = 0;
    mo.monitor = stop_after_3;
    mo.user = &calls;
    wr_gl_min_result res;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_ESTOPPED);
    assert_int_equal(res.iterations, 3);
    assert_int_equal(calls, 3);
    assert_int_equal(res.nlopt_result, -5); /* NLOPT_FORCED_STOP */
    drop(&F);
}

static void test_dirichlet_fixed(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_DIRICHLET);
    size_t nt = wr_grid_ntheta(F.g), nr = wr_grid_nr(F.g);
    double complex *keep = malloc(F.n * sizeof *keep);
    memcpy(keep, F.psi, F.n * sizeof *keep);
    wr_gl_min_options mo;
    wr_gl_min_options_default(&mo);
    mo.maxeval = 200;
    wr_gl_min_result res;
    wr_status s = wr_gl_minimize(F.gl, F.psi, &mo, &res);
    assert_true(s == WR_OK || s == WR_EMAXITER);
    for (size_t j = 0; j < nt; j++) {
        assert_true(F.psi[j] == keep[j]);
        assert_true(F.psi[(nr - 1) * nt + j] == keep[(nr - 1) * nt + j]);
    }
    int moved = 0;
    for (size_t k = nt; k < (nr - 1) * nt; k++)
        moved |= F.psi[k] != keep[k];
    assert_true(moved);
    free(keep);
    drop(&F);
}

/* The Nyquist ring mode (-1)^j is invisible to d_theta; the minimiser
 * removes it (gl.h) and never brings it back. */
static void test_nyquist_removed(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_NATURAL);
    size_t nt = wr_grid_ntheta(F.g), nr = wr_grid_nr(F.g);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++)
            F.psi[i * nt + j] += (j % 2 ? -0.3 : 0.3) * wr_gl_psi_scale(F.gl);
    wr_gl_min_options mo;
    wr_gl_min_options_default(&mo);
    mo.maxeval = 100;
    wr_gl_min_result res;
    wr_status s = wr_gl_minimize(F.gl, F.psi, &mo, &res);
    assert_true(s == WR_OK || s == WR_EMAXITER);
    for (size_t i = 0; i < nr; i++) {
        double complex c = 0;
        for (size_t j = 0; j < nt; j++)
            c += (j % 2 ? -1.0 : 1.0) * F.psi[i * nt + j];
        assert_true(cabs(c) / (double)nt < 1e-12 * wr_gl_psi_scale(F.gl));
    }
    drop(&F);
}

static void test_bad_options(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_NATURAL);
    wr_gl_min_options mo;
    wr_gl_min_result res;
    assert_status(wr_gl_min_options_default(NULL), WR_EINVAL);
    wr_gl_min_options_default(&mo);
    assert_status(wr_gl_minimize(NULL, F.psi, &mo, &res), WR_EINVAL);
    assert_status(wr_gl_minimize(F.gl, NULL, &mo, &res), WR_EINVAL);
    assert_status(wr_gl_minimize(F.gl, F.psi, NULL, &res), WR_EINVAL);
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, NULL), WR_EINVAL);
    mo.ftol_rel = -1;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "ftol_rel"));
    wr_gl_min_options_default(&mo);
    mo.xtol_rel = NAN;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    wr_gl_min_options_default(&mo);
    mo.maxeval = -1;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    wr_gl_min_options_default(&mo);
    mo.maxtime = -1;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    wr_gl_min_options_default(&mo);
    mo.memory = 1001;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "memory"));
    wr_gl_min_options_default(&mo);
    mo.ftol_rel = mo.xtol_rel = 0;
    mo.maxeval = 0;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "stopping criterion"));
    wr_gl_min_options_default(&mo);
    F.psi[3] = NAN;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &res), WR_EINVAL);
    drop(&F);
}

/* `wrinkle gl --gradcheck --json`: every key of the issue, err <= 1e-6. */

/* The preconditioned and the plain L-BFGS reach the same minimum of the
 * small fixture (an energy landscape with one basin from this start), the
 * preconditioned one in fewer evaluations; rebuilding every 15 evaluations
 * (precond_every) reaches it too; a multistart of 3 returns a state no
 * higher than its first run's, with the evaluations of all runs. */
static void test_precond_and_multistart(void **state)
{
    (void)state;
    fixture F;
    make(&F, WR_GL_BC_NATURAL);
    double complex *p0 = malloc(F.n * sizeof *p0);
    memcpy(p0, F.psi, F.n * sizeof *p0);
    wr_gl_min_options mo;
    assert_ok(wr_gl_min_options_default(&mo));
    assert_int_equal(mo.precond, WR_GL_PRECOND_LINEAR);
    mo.ftol_rel = 1e-13;
    mo.xtol_rel = 0;
    wr_gl_min_result rn, rl, re, rm;
    mo.precond = WR_GL_PRECOND_NONE;
    assert_ok(wr_gl_minimize(F.gl, F.psi, &mo, &rn));
    memcpy(F.psi, p0, F.n * sizeof *p0);
    mo.precond = WR_GL_PRECOND_LINEAR;
    assert_ok(wr_gl_minimize(F.gl, F.psi, &mo, &rl));
    memcpy(F.psi, p0, F.n * sizeof *p0);
    mo.precond_every = 15;
    wr_status se = wr_gl_minimize(F.gl, F.psi, &mo, &re);
    print_message("none: %ld evals E %.15g; linear: %ld evals E %.15g; "
                  "rebuilt every 15: %ld evals E %.15g (%d)\n", rn.evaluations,
                  rn.energy.total, rl.evaluations, rl.energy.total,
                  re.evaluations, re.energy.total, (int)se);
    /* the plain run creeps to the minimum (about 1.6e-7 above it at its
     * ftol stop): the same minimum to 1e-6, the preconditioned not higher */
    assert_close(rl.energy.total, rn.energy.total, 1e-6, 0);
    assert_close(re.energy.total, rn.energy.total, 1e-6, 0);
    assert_true(rl.energy.total <= rn.energy.total);
    assert_true(rl.evaluations < rn.evaluations);
    mo.precond_every = 0;
    mo.starts = 3;
    mo.start_noise = 0.3;
    memcpy(F.psi, p0, F.n * sizeof *p0);
    assert_ok(wr_gl_minimize(F.gl, F.psi, &mo, &rm));
    assert_true(rm.energy.total <= rl.energy.total * (1 + 1e-12));
    assert_true(rm.evaluations > rl.evaluations);
    wr_gl_energy e;
    assert_ok(wr_gl_eval(F.gl, F.psi, &e, NULL));
    assert_close(e.total, rm.energy.total, 1e-15, 0); /* the kept field */
    /* bad values */
    mo.starts = 0;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &rm), WR_EINVAL);
    mo.starts = 2;
    mo.start_noise = NAN;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &rm), WR_EINVAL);
    mo.start_noise = 0.1;
    mo.precond = 7;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &rm), WR_EINVAL);
    mo.precond = WR_GL_PRECOND_LINEAR;
    mo.precond_every = -1;
    assert_status(wr_gl_minimize(F.gl, F.psi, &mo, &rm), WR_EINVAL);
    free(p0);
    drop(&F);
}

static void test_cli(void **state)
{
    (void)state;
    const char *tool = getenv("WRINKLE_TOOL");
    if (!tool) {
        print_message("WRINKLE_TOOL not set: CLI test skipped\n");
        return;
    }
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s gl --tau 6 --bond 27 --eps 3.7037037e-6 "
             "--rmin 2.3 --rmax 2.5 --nr 16 --ntheta 256 --noise 0.05 "
             "--seed 3 --max-evals 200 --gradcheck --json", tool);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    static char out[1 << 20];
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    int rc = pclose(p);
    assert_int_equal(rc, 0);
    const char *keys[] = {"\"initial_energy\": {\"U_m\": ", "\"energy\": {\"U_m\": ",
                          "\"U_psi\"", "\"U_nonlin\"", "\"total\"",
                          "\"iterations\"", "\"evaluations\"", "\"status\"",
                          "\"grad_inf\"", "\"seconds\"", "\"defects\"",
                          "\"ell_par_measured\": [", "\"ell_par_eq17\": [[",
                          "\"gradcheck_max_rel_err\": "};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        if (!strstr(out, keys[k]))
            print_error("missing key %s in: %.300s\n", keys[k], out);
        assert_non_null(strstr(out, keys[k]));
    }
    /* 200 evaluations from 5% noise leave a ripple (contrast ~0.003 < 0.1):
     * no zone length is reported for it (issue 12) */
    assert_non_null(strstr(out, "\"ell_par_measured\": [], \"modulation_contrast\": [[2.29"));
    double err = strtod(strstr(out, "\"gradcheck_max_rel_err\": ") + 25, NULL);
    print_message("wrinkle gl --gradcheck: max rel err %.3e\n", err);
    assert_true(err >= 0 && err <= 1e-6);
    snprintf(cmd, sizeof cmd, "%s gl --tau 6 --bond 27 --eps 1e-6 --rmin 2 "
             "--rmax 2.5 --nr 8 --ntheta 64 --hoop sideways 2>/dev/null", tool);
    rc = system(cmd);
    assert_int_equal(WEXITSTATUS(rc), 2);
    snprintf(cmd, sizeof cmd, "%s gl --tau 6 --bond 27 --eps 1e-6 --rmin 0.5 "
             "--rmax 2.5 --nr 8 --ntheta 64 2>/dev/null", tool);
    rc = system(cmd);
    assert_int_equal(WEXITSTATUS(rc), 1); /* radii outside the sheet */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_converges),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_monitor_stop),
        cmocka_unit_test(test_dirichlet_fixed),
        cmocka_unit_test(test_nyquist_removed),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_precond_and_multistart),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
