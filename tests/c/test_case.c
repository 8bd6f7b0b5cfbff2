/* Tests of the case layer (include/wrinkle/case.h): wr_case_run's result
 * equals `wrinkle relax --json` on a small case (every printed number and
 * the relaxed field bit for bit) and the composition it replaces (create,
 * run, wr_analysis_extent, wr_analysis_summarize over r <= L_measured);
 * a flat sheet has L_measured NaN and class flat (where the raw
 * wr_relax_measure says 1); bad input is rejected with messages; the
 * protocol, the coarse-to-fine levels and the stopping rule are honoured
 * (each against the direct calls). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

static char dir[] = "build/tests/case-XXXXXX";

/* tau 4, Bo 1, sqrt(Bo eps) 0.01 on R_out 8, Y 1e3: wrinkled, small. */
static void small_case(wr_case *c)
{
    assert_ok(wr_case_default(c));
    c->params.tau = 4.0;
    c->params.bo = 1.0;
    c->params.eps = 1e-4;
    c->params.r_out = 8.0;
    c->params.stretch = 1e3;
    c->relax.nr = 24;
    c->relax.ntheta = 64;
    c->run.max_steps = 20000;
}

/* The number after "key": in a JSON text (NaN for null or absent). */
static double json_num(const char *js, const char *key)
{
    char k[64];
    snprintf(k, sizeof k, "\"%s\": ", key);
    const char *p = strstr(js, k);
    if (!p || !strncmp(p + strlen(k), "null", 4))
        return NAN;
    return strtod(p + strlen(k), NULL);
}

static void assert_same_double(double a, double b)
{
    if (isnan(a) || isnan(b))
        assert_true(isnan(a) && isnan(b));
    else
        assert_true(a == b);
}

static void test_equals_cli(void **st)
{
    (void)st;
    const char *t = getenv("WRINKLE_TOOL");
    char cmd[1024], js[1 << 15];
    snprintf(cmd, sizeof cmd, "%s relax --tau 4 --bond 1 --eps 1e-4 --rout 8 "
             "--stretch 1e3 --nr 24 --ntheta 64 --max-steps 20000 --json "
             "--out %s/cli 2>/dev/null", t ? t : "bin/wrinkle", dir);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(js, 1, sizeof js - 1, p);
    js[n] = '\0';
    assert_int_equal(WEXITSTATUS(pclose(p)), 0);

    wr_case c;
    small_case(&c);
    wr_case_result r;
    wr_relax *rx = NULL;
    assert_ok(wr_case_run(&c, &r, &rx));
    assert_non_null(rx);
    assert_int_equal(r.status, WR_OK);
    assert_true(r.relaxed && r.measured);
    assert_non_null(strstr(js, "\"status\": \"converged\""));
    assert_true(json_num(js, "steps") == (double)r.relax.steps);
    assert_same_double(json_num(js, "total"), r.relax.energy.total);
    assert_same_double(json_num(js, "stretch"), r.relax.energy.stretch);
    assert_same_double(json_num(js, "force_inf"), r.relax.force_inf);
    assert_same_double(json_num(js, "L_measured"), r.L_measured);
    assert_same_double(json_num(js, "L_fit"), r.L_fit);
    assert_same_double(json_num(js, "L_tft"), r.L_tft);
    assert_same_double(json_num(js, "L_residual"), r.L_residual);
    assert_same_double(json_num(js, "zeta_max"), r.zeta_max);
    assert_true(isfinite(r.L_measured) && r.L_measured > 1.0);
    char cls[64];
    snprintf(cls, sizeof cls, "\"class\": \"%s\"",
             wr_pattern_class_name(r.pattern));
    assert_non_null(strstr(js, cls));
    /* m_of_r: one pair per wrinkled ring r <= L_measured */
    size_t pairs = 0, inside = 0;
    const char *q = strstr(js, "\"m_of_r\": [");
    assert_non_null(q);
    const char *end = strstr(q, "], \"zeta_max\"");
    assert_non_null(end);
    for (q += 11; q < end; q++)
        pairs += *q == '[';
    for (size_t i = 0; i < r.nr; i++)
        inside += r.wrinkled[i] && r.r[i] <= r.L_measured;
    assert_true(inside > 2);
    assert_int_equal(pairs, inside);

    /* the CLI's zeta.npy is the case's relaxed field, bit for bit */
    char path[256];
    snprintf(path, sizeof path, "%s/cli/zeta.npy", dir);
    int ndim;
    size_t shape[2];
    double *zc = malloc(r.nr * r.ntheta * sizeof *zc);
    double *zl = malloc(r.nr * r.ntheta * sizeof *zl);
    assert_ok(wr_npy_read(path, WR_DTYPE_FLOAT64, &ndim, shape, zc,
                          r.nr * r.ntheta));
    assert_int_equal(shape[0], r.nr);
    assert_ok(wr_relax_get_state(rx, NULL, NULL, zl));
    assert_memory_equal(zc, zl, r.nr * r.ntheta * sizeof *zc);

    /* the composition the case replaces: the extent over all rings, the
     * summary over the rings r <= L_measured (at least 2) */
    wr_analysis_params ap;
    wr_analysis *a;
    wr_wrinkle_extent e;
    assert_ok(wr_analysis_params_for_sheet(&c.params, &ap));
    assert_ok(wr_analysis_create(r.nr, r.ntheta, r.r, &ap, &a));
    assert_ok(wr_analysis_extent(a, zl, &e));
    wr_analysis_destroy(a);
    assert_true(e.L_measured == r.L_measured && e.L_fit == r.L_fit);
    size_t k = 0;
    while (k < r.nr && r.r[k] <= e.L_measured)
        k++;
    assert_int_equal(r.n_summary, k < 2 ? 2 : k);
    wr_analysis_summary sm;
    assert_ok(wr_analysis_create(r.n_summary, r.ntheta, r.r, &ap, &a));
    assert_ok(wr_analysis_summarize(a, zl, &sm));
    wr_analysis_destroy(a);
    assert_int_equal(sm.n_defects, r.summary.n_defects);
    assert_int_equal(sm.pattern, r.pattern);
    assert_same_double(sm.m_mean, r.summary.m_mean);
    double L;
    assert_ok(wr_tft_extent(&c.params, &L));
    assert_true(L == r.L_tft);
    /* one stage, the seeded run */
    assert_int_equal(r.n_stages, 1);
    assert_string_equal(r.stages[0].name, "seed 1");
    assert_string_equal(r.protocol, "seed");
    assert_true(r.stages[0].energy == r.relax.energy.total);
    free(zc);
    free(zl);
    wr_relax_destroy(rx);
    wr_case_result_free(&r);
}

/* Below the wrinkling threshold tau_w = 2 + 4 sqrt(Bo eps) = 2.12 the
 * seeded noise relaxes away: no wrinkled ring.  With no noise zeta stays
 * exactly 0, where the raw wr_relax_measure reports L = 1. */
static void test_flat(void **st)
{
    (void)st;
    for (int noise = 0; noise < 2; noise++) {
        wr_case c;
        small_case(&c);
        c.params.tau = 2.05;
        c.params.bo = 27.0;
        c.params.eps = 0.03 * 0.03 / 27.0;
        c.relax.zeta_noise = noise ? 1e-4 : 0.0;
        wr_case_result r;
        wr_relax *rx = NULL;
        wr_status s = wr_case_run(&c, &r, &rx);
        assert_true(s == WR_OK || s == WR_EMAXITER);
        assert_true(r.measured);
        assert_true(isnan(r.L_measured));
        assert_true(isnan(r.L_fit));
        assert_int_equal(r.pattern, WR_PATTERN_FLAT);
        assert_int_equal(r.n_summary, 0);
        assert_int_equal(r.summary.n_defects, 0);
        assert_true(isnan(r.summary.m_mean));
        if (!noise) {
            double Lraw;
            assert_true(r.zeta_max == 0.0);
            assert_ok(wr_relax_measure(rx, 0.0, &Lraw, NULL, NULL, NULL));
            assert_true(Lraw == 1.0);
        }
        wr_relax_destroy(rx);
        wr_case_result_free(&r);
    }
}

static void expect_bad(const wr_case *c, wr_status want, const char *word)
{
    wr_case_result r;
    wr_relax *rx = (wr_relax *)&r; /* must be reset to NULL */
    assert_status(wr_case_run(c, &r, &rx), want);
    assert_null(rx);
    assert_false(r.relaxed);
    assert_int_equal(r.status, want);
    if (word && !strstr(wr_last_error(), word))
        fail_msg("message '%s' does not name '%s'", wr_last_error(), word);
    wr_case_result_free(&r);
}

static void test_bad_input(void **st)
{
    (void)st;
    wr_case c;
    wr_case_result r;
    assert_status(wr_case_default(NULL), WR_EINVAL);
    expect_bad(NULL, WR_EINVAL, "c");
    small_case(&c);
    assert_status(wr_case_run(&c, NULL, NULL), WR_EINVAL);
    c.params.r_out = INFINITY;
    expect_bad(&c, WR_EDOMAIN, "finite");
    small_case(&c);
    c.params.tau = -1.0;
    expect_bad(&c, WR_EINVAL, "tau");
    small_case(&c);
    c.levels = 7;
    expect_bad(&c, WR_EINVAL, "levels");
    small_case(&c);
    c.protocol = "bogus";
    expect_bad(&c, WR_EINVAL, "bogus");
    c.protocol = "ramp:steps=0";
    expect_bad(&c, WR_EINVAL, "steps");
    c.protocol = "ramp";
    c.levels = 2;
    expect_bad(&c, WR_EINVAL, "levels");
    small_case(&c);
    c.relax.nr = 3; /* below the relaxer's 8 */
    expect_bad(&c, WR_EINVAL, "nr");
    /* a bad stopping rule fails in the run, with the relaxer's message */
    small_case(&c);
    c.run.ftol = -1.0;
    assert_status(wr_case_run(&c, &r, NULL), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "ftol"));
    wr_case_result_free(&r);
    /* continue: exactly one handle */
    small_case(&c);
    assert_status(wr_case_continue(&c, NULL, NULL, &r, NULL), WR_EINVAL);
    wr_case_result_free(&r);
    assert_status(wr_case_measure(NULL, NULL, WR_OK, &r.relax, &r),
                  WR_EINVAL);
    wr_case_result_free(NULL);
    assert_int_equal(wr_struct_size("wr_case"), sizeof(wr_case));
    assert_int_equal(wr_struct_size("wr_case_result"),
                     sizeof(wr_case_result));
}

/* The protocol's energy and stages are those of wr_protocol_run. */
static void test_protocol(void **st)
{
    (void)st;
    wr_case c;
    small_case(&c);
    c.protocol = "ramp:2";
    wr_case_result r;
    assert_ok(wr_case_run(&c, &r, NULL));
    assert_string_equal(r.protocol, "ramp:steps=2,start=0.25");
    assert_int_equal(r.n_stages, 2);

    wr_protocol_options po;
    wr_protocol *pr;
    wr_relax_result rr;
    assert_ok(wr_protocol_parse("ramp:2", &po));
    assert_ok(wr_protocol_create(&c.params, &c.relax, &po, &pr));
    assert_ok(wr_protocol_run(pr, &c.run, &rr));
    assert_true(rr.energy.total == r.relax.energy.total);
    assert_true(rr.steps == r.relax.steps);
    wr_protocol_stage s0;
    assert_ok(wr_protocol_stage_info(pr, 0, &s0));
    assert_string_equal(s0.name, r.stages[0].name);
    assert_true(s0.tau < c.params.tau && r.stages[1].tau == c.params.tau);
    wr_protocol_destroy(pr);
    wr_case_result_free(&r);
}

/* levels 2 = a run on the grid coarser by 2, carried to the grid, run. */
static void test_levels(void **st)
{
    (void)st;
    wr_case c;
    small_case(&c);
    c.relax.nr = 33;
    c.relax.ntheta = 64;
    c.levels = 2;
    wr_case_result r;
    assert_ok(wr_case_run(&c, &r, NULL));
    assert_int_equal(r.nr, 33);

    wr_relax_options lo = c.relax;
    assert_ok(wr_relax_resolution_level(33, 64, 1, &lo.nr, &lo.ntheta));
    assert_int_equal(lo.nr, 17);
    wr_relax *coarse, *fine;
    wr_relax_result a, b;
    assert_ok(wr_relax_create(&c.params, &lo, &coarse));
    assert_ok(wr_relax_run(coarse, &c.run, &a));
    wr_relax_options fo;
    wr_relax *full;
    assert_ok(wr_relax_create(&c.params, &c.relax, &full));
    assert_ok(wr_relax_params(full, NULL, &fo));
    wr_relax_destroy(full);
    assert_ok(wr_relax_create_from(coarse, &fo, &fine));
    assert_ok(wr_relax_run(fine, &c.run, &b));
    assert_true(b.energy.total == r.relax.energy.total);
    assert_true(a.steps + b.steps == r.relax.steps);
    wr_relax_destroy(coarse);
    wr_relax_destroy(fine);
    wr_case_result_free(&r);
}

static int stop_after_20(const wr_relax_info *in, void *user)
{
    (void)in;
    return ++*(unsigned long *)user >= 20;
}

/* WR_CASE_LEVELS_AUTO: a start on the automatic grid when the grid is at
 * least twice it in each direction, (nr - 1) >= 2 (nr0 - 1) and ntheta >=
 * 2 nt0; the paper's case's automatic grid is 251 x 729. */
static void test_auto_start(void **st)
{
    (void)st;
    wr_case c;
    assert_ok(wr_case_default(&c));
    assert_int_equal(c.levels, WR_CASE_LEVELS_AUTO);
    c.params.tau = 6.0;
    c.params.bo = 27.0;
    c.params.eps = 1e-4 / 27.0;
    c.params.stretch = 1e3;
    c.params.r_out = 12.0;
    size_t ar, at;
    assert_ok(wr_relax_resolution(&c.params, c.relax.r_fine,
                                  c.relax.fine_fraction, &ar, &at));
    assert_int_equal(ar, 251);
    assert_int_equal(at, 729);
    const size_t g[][3] = {{251, 729, 0},   {501, 1458, 1}, {500, 1458, 0},
                           {501, 1457, 0},  {1004, 2916, 1}, {2007, 1458, 1},
                           {40, 128, 0},    {1004, 729, 0}};
    for (size_t k = 0; k < sizeof g / sizeof g[0]; k++) {
        size_t n0 = 99, t0 = 99;
        assert_ok(wr_case_auto_start(&c.params, &c.relax, g[k][0], g[k][1],
                                     &n0, &t0));
        assert_int_equal(n0, g[k][2] ? 251 : 0);
        assert_int_equal(t0, g[k][2] ? 729 : 0);
    }
    size_t n0, t0;
    assert_status(wr_case_auto_start(NULL, &c.relax, 8, 8, &n0, &t0),
                  WR_EINVAL);
    assert_status(wr_case_auto_start(&c.params, &c.relax, 8, 8, NULL, &t0),
                  WR_EINVAL);

    /* a run on twice the small case's automatic grid starts on the
     * automatic grid and carries its state over: capped at 30 steps a grid
     * (max_steps is each grid's), the result and the state are those of a
     * hand-made start carried over and run, bit for bit */
    wr_case_result a;
    wr_relax *h = NULL;
    small_case(&c);
    assert_ok(wr_relax_resolution(&c.params, c.relax.r_fine,
                                  c.relax.fine_fraction, &ar, &at));
    c.relax.nr = 2 * (ar - 1) + 1;
    c.relax.ntheta = 2 * at;
    c.run.max_steps = 30;
    c.levels = WR_CASE_LEVELS_AUTO;
    assert_status(wr_case_run(&c, &a, &h), WR_EMAXITER);
    assert_int_equal(a.levels, 2);
    assert_int_equal(a.nr, c.relax.nr);
    assert_true(a.relaxed && a.measured && a.relax.steps == 60);
    wr_relax_options lo = c.relax, fo;
    lo.nr = ar;
    lo.ntheta = at;
    wr_relax *coarse, *fine, *full;
    wr_relax_result ra;
    assert_ok(wr_relax_create(&c.params, &lo, &coarse));
    assert_status(wr_relax_run(coarse, &c.run, &ra), WR_EMAXITER);
    assert_ok(wr_relax_create(&c.params, &c.relax, &full));
    assert_ok(wr_relax_params(full, NULL, &fo));
    wr_relax_destroy(full);
    assert_ok(wr_relax_create_from(coarse, &fo, &fine));
    wr_relax_result rb;
    assert_status(wr_relax_run(fine, &c.run, &rb), WR_EMAXITER);
    assert_true(rb.energy.total == a.relax.energy.total);
    assert_true(ra.steps + rb.steps == a.relax.steps);
    const size_t n = c.relax.nr * c.relax.ntheta;
    double *x = malloc(6 * n * sizeof *x);
    assert_non_null(x);
    assert_ok(wr_relax_get_state(h, x, x + n, x + 2 * n));
    assert_ok(wr_relax_get_state(fine, x + 3 * n, x + 4 * n, x + 5 * n));
    assert_memory_equal(x, x + 3 * n, 3 * n * sizeof *x);
    wr_relax_destroy(coarse);
    wr_relax_destroy(fine);
    wr_relax_destroy(h);
    wr_case_result_free(&a);

    /* stopped by the monitor during the start: a result on the grid,
     * measured and checkpointed there; no periodic checkpoint of the start
     * grid on the way */
    const char *ck = "build/tests/case_auto.wrc";
    const char *pk = "build/tests/case_auto_periodic.wrc";
    unlink(ck);
    unlink(pk);
    unsigned long calls = 0;
    c.run.max_steps = 20000;
    c.run.monitor = stop_after_20;
    c.run.user = &calls;
    c.run.checkpoint_every = 5;
    c.run.checkpoint_path = pk;
    c.checkpoint = ck;
    assert_status(wr_case_run(&c, &a, NULL), WR_ESTOPPED);
    assert_true(a.relaxed && a.measured && a.levels == 2);
    assert_int_equal(a.nr, c.relax.nr);
    assert_int_equal(a.relax.steps, 20);
    assert_int_not_equal(access(pk, F_OK), 0);
    wr_relax *rk;
    assert_ok(wr_relax_checkpoint_read(ck, &rk));
    size_t kr, kt;
    assert_ok(wr_relax_shape(rk, &kr, &kt));
    assert_int_equal(kr, c.relax.nr);
    assert_int_equal(kt, c.relax.ntheta);
    assert_ok(wr_relax_get_state(rk, x, x + n, x + 2 * n));
    wr_relax_destroy(rk);
    wr_case_result_free(&a);
    free(x);
    unlink(ck);
    c.checkpoint = NULL;
    c.run.monitor = NULL;
    c.run.checkpoint_every = 0;
    c.run.checkpoint_path = NULL;
    c.run.max_steps = 30;
    c.relax.nr = c.relax.ntheta = 0; /* the automatic grid */
    assert_status(wr_case_run(&c, &a, NULL), WR_EMAXITER);
    assert_int_equal(a.levels, 1);
    assert_true(a.relax.steps == 30 && a.nr == ar && a.ntheta == at);
    wr_case_result_free(&a);
    /* levels 1 on the big grid: no start, the grid alone */
    c.relax.nr = 2 * (ar - 1) + 1;
    c.relax.ntheta = 2 * at;
    c.levels = 1;
    assert_status(wr_case_run(&c, &a, NULL), WR_EMAXITER);
    assert_int_equal(a.levels, 1);
    assert_true(a.relax.steps == 30);
    wr_case_result_free(&a);
}

/* The stopping rule: both criteria (the default) need the 1000-step
 * window; either stops on the force first; max_steps ends the run
 * measured; each as wr_relax_run gives it. */
static void test_stopping_rule(void **st)
{
    (void)st;
    wr_case c;
    wr_case_result r;
    for (int either = 0; either < 2; either++) {
        small_case(&c);
        c.run.require_both = !either;
        assert_ok(wr_case_run(&c, &r, NULL));
        wr_relax *rx;
        wr_relax_result d;
        wr_relax_options o = c.relax;
        assert_ok(wr_relax_create(&c.params, &o, &rx));
        assert_ok(wr_relax_run(rx, &c.run, &d));
        wr_relax_destroy(rx);
        assert_true(d.steps == r.relax.steps);
        assert_int_equal(d.stop, r.relax.stop);
        assert_true(d.energy.total == r.relax.energy.total);
        if (either) {
            assert_int_equal(r.relax.stop, WR_RELAX_STOP_FORCE);
            assert_true(r.relax.steps < 1000);
        } else {
            assert_int_equal(r.relax.stop, WR_RELAX_STOP_BOTH);
            assert_true(r.relax.steps >= 1000);
            assert_true(r.relax.energy_change <= c.run.etol);
        }
        assert_true(r.relax.force_inf <= c.run.ftol);
        wr_case_result_free(&r);
    }
    small_case(&c);
    c.run.max_steps = 50;
    assert_status(wr_case_run(&c, &r, NULL), WR_EMAXITER);
    assert_int_equal(r.status, WR_EMAXITER);
    assert_true(r.relax.steps == 50 && r.measured);
    assert_false(r.stages[0].converged);
    wr_case_result_free(&r);
}

/* The final checkpoint resumes; a plain run removes stale side files. */
static void test_checkpoint(void **st)
{
    (void)st;
    char ck[256], side[300];
    snprintf(ck, sizeof ck, "%s/ck.wrc", dir);
    snprintf(side, sizeof side, "%s.protocol", ck);
    FILE *f = fopen(side, "w");
    assert_non_null(f);
    fclose(f);
    wr_case c;
    small_case(&c);
    c.run.max_steps = 300;
    c.checkpoint = ck;
    wr_case_result r;
    assert_status(wr_case_run(&c, &r, NULL), WR_EMAXITER);
    assert_int_equal(access(side, F_OK), -1);
    wr_relax *rx;
    assert_ok(wr_relax_checkpoint_read(ck, &rx));
    c.run.max_steps = 20000;
    c.checkpoint = NULL;
    wr_case_result q;
    assert_ok(wr_case_continue(&c, rx, NULL, &q, NULL));
    assert_true(q.relax.steps > 300);
    wr_case_result_free(&r);
    wr_case_result_free(&q);
}

static int setup(void **st)
{
    (void)st;
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_equals_cli),
        cmocka_unit_test(test_flat),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_protocol),
        cmocka_unit_test(test_levels),
        cmocka_unit_test(test_auto_start),
        cmocka_unit_test(test_stopping_rule),
        cmocka_unit_test(test_checkpoint),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
