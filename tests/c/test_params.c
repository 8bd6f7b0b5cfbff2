/* Tests of params.c: defaults, validation messages, dimensional conversion
 * (hand-computed values). */
#include <math.h>
#include <string.h>

#include "testutil.h"

static void test_defaults_valid(void **state)
{
    (void)state;
    wr_params p;
    assert_ok(wr_params_default(&p));
    assert_ok(wr_params_validate(&p));
    assert_close(sqrt(p.bo * p.eps), 0.01, 1e-15, 0);
    assert_status(wr_params_default(NULL), WR_EINVAL);
}

static void test_validation_rejects(void **state)
{
    (void)state;
    struct {
        const char *field;
        double value;
        wr_status want;
        const char *needle;
    } cases[] = {
        {"tau", NAN, WR_EINVAL, "tau"},        {"tau", 0, WR_EINVAL, "tau"},
        {"tau", -1, WR_EINVAL, "tau"},         {"tau", INFINITY, WR_EINVAL, "tau"},
        {"bo", 0, WR_EINVAL, "Bo"},            {"bo", -2, WR_EINVAL, "Bo"},
        {"eps", NAN, WR_EINVAL, "eps"},        {"eps", 0, WR_EINVAL, "eps"},
        {"stretch", -1, WR_EINVAL, "stretch"}, {"stretch", INFINITY, WR_EINVAL, "stretch"},
        {"nu", 0.6, WR_EINVAL, "Poisson"},     {"nu", -1, WR_EINVAL, "Poisson"},
        {"nu", NAN, WR_EINVAL, "nu"},          {"r_out", 1.0, WR_EINVAL, "R_out"},
        {"r_out", NAN, WR_EINVAL, "R_out"},    {"r_out", -INFINITY, WR_EINVAL, "R_out"},
        {"r_out", 5.0, WR_EDOMAIN, "no planar equilibrium"}, /* tau = 6 > 5 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        wr_params p;
        wr_params_default(&p);
        double *f = !strcmp(cases[i].field, "tau")       ? &p.tau
                    : !strcmp(cases[i].field, "bo")      ? &p.bo
                    : !strcmp(cases[i].field, "eps")     ? &p.eps
                    : !strcmp(cases[i].field, "stretch") ? &p.stretch
                    : !strcmp(cases[i].field, "nu")      ? &p.nu
                                                         : &p.r_out;
        *f = cases[i].value;
        wr_clear_error();
        assert_status(wr_params_validate(&p), cases[i].want);
        if (!strstr(wr_last_error(), cases[i].needle)) {
            print_error("case %zu: message '%s' lacks '%s'\n", i,
                        wr_last_error(), cases[i].needle);
            fail();
        }
    }
    assert_status(wr_params_validate(NULL), WR_EINVAL);
}

static wr_dimensional sample(void)
{
    wr_dimensional d = {.thickness = 100e-9, .young = 3.4e9, .poisson = 0.34,
                        .gamma_out = 0.07, .rho_g = 9810, .r_in = 2e-3,
                        .r_out = 20e-3, .tau = 5, .gamma_in = 0};
    return d;
}

static void test_dimensional(void **state)
{
    (void)state;
    wr_dimensional d = sample();
    wr_params p;
    assert_ok(wr_params_from_dimensional(&d, &p));
    /* Hand values: Y = E t = 340 N/m, gamma_in = 0.35 N/m,
     * B = E t^3/(12 (1 - 0.34^2)) = 3.2037e-13 J. */
    assert_close(p.tau, 5.0, 1e-15, 0);
    assert_close(p.stretch, 971.4285714285713, 1e-13, 0);
    assert_close(p.eps, 2.2883418405806461e-07, 1e-13, 0);
    assert_close(p.bo, 0.11211428571428572, 1e-13, 0);
    assert_close(p.r_out, 10.0, 1e-15, 0);
    assert_close(p.nu, 0.34, 0, 0);
    /* Same state from gamma_in instead of tau. */
    d.tau = 0;
    d.gamma_in = 0.35;
    wr_params q;
    assert_ok(wr_params_from_dimensional(&d, &q));
    assert_close(q.tau, 5.0, 1e-14, 0);
    assert_close(q.eps, p.eps, 1e-14, 0);
    wr_units u;
    assert_ok(wr_units_from_dimensional(&d, &u));
    assert_close(u.length, 2e-3, 0, 0);
    assert_close(u.tension, 0.35, 1e-15, 0);
    assert_close(u.energy, 0.35 * 4e-6, 1e-15, 0);
    assert_close(u.stretching, 340.0, 1e-13, 0);
}

static void test_dimensional_rejects(void **state)
{
    (void)state;
    wr_params p;
    wr_dimensional d;
    d = sample(); d.thickness = 0;
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    d = sample(); d.young = NAN;
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    d = sample(); d.r_out = 1e-3; /* smaller than R_in */
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    d = sample(); d.gamma_in = 0.3; /* both tau and gamma_in */
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "exactly one"));
    d = sample(); d.tau = 0; /* neither */
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    d = sample(); d.rho_g = -1;
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    d = sample(); d.poisson = 1.0;
    assert_status(wr_params_from_dimensional(&d, &p), WR_EINVAL);
    d = sample(); d.tau = 50; /* tau > R_out/R_in = 10 */
    assert_status(wr_params_from_dimensional(&d, &p), WR_EDOMAIN);
    d = sample();
    assert_status(wr_params_from_dimensional(NULL, &p), WR_EINVAL);
    assert_status(wr_params_from_dimensional(&d, NULL), WR_EINVAL);
    assert_status(wr_units_from_dimensional(&d, NULL), WR_EINVAL);
}

static void test_status_strings(void **state)
{
    (void)state;
    for (int s = 0; s <= WR_EINTERRUPT + 3; s++) {
        const char *m = wr_strerror((wr_status)s);
        assert_non_null(m);
        assert_true(m[0] != '\0');
    }
    assert_string_equal(wr_strerror((wr_status)999), "unknown status");
    assert_string_equal(wr_version(), WR_VERSION_STRING);
    assert_int_equal(wr_version_number(), WR_VERSION_NUMBER);
    wr_clear_error();
    assert_string_equal(wr_last_error(), "");
}

/* 1 if one of the warnings contains needle. */
static int warned(const wr_warnings *w, const char *needle)
{
    for (size_t k = 0; k < w->count; k++)
        if (strstr(w->message[k], needle))
            return 1;
    return 0;
}

/* Each wrong-unit case of SI input is refused or warned about, with a
 * message that names the value. */
static void test_wrong_units(void **state)
{
    (void)state;
    wr_params p;
    wr_warnings w;
    wr_dimensional d = sample();
    assert_ok(wr_dimensional_warnings(&d, &w)); /* the paper's experiment */
    assert_int_equal(w.count, 0);
    /* thickness in nm (100 for 100e-9) and radii in mm: impossible */
    d.thickness = 100;
    d.r_in = 2;
    d.r_out = 20;
    assert_status(wr_params_from_dimensional(&d, &p), WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "thickness = 100 m >= R_in = 2 m"));
    assert_status(wr_dimensional_warnings(&d, &w), WR_EDOMAIN);
    /* thickness in nm alone: thicker than the drop */
    d = sample();
    d.thickness = 100;
    assert_status(wr_params_from_dimensional(&d, &p), WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "thickness = 100 m"));
    /* thickness in um (0.1 for 100 nm): thinner than R_in, but warned */
    d.thickness = 0.1;
    d.r_in = 2;
    d.r_out = 20;
    assert_ok(wr_dimensional_warnings(&d, &w));
    assert_true(warned(&w, "thickness = 0.1 m is outside [1e-09, 0.001] m"));
    /* radii in mm (2 and 20 for 2e-3 and 20e-3) */
    d = sample();
    d.r_in = 2;
    d.r_out = 20;
    assert_ok(wr_dimensional_warnings(&d, &w));
    assert_true(warned(&w, "R_in = 2 m is outside [1e-06, 1] m"));
    assert_true(warned(&w, "R_out = 20 m"));
    /* Bo = K R_in^2 / gamma_in = 9810 * 4 / 0.35 = 112114 */
    assert_true(warned(&w, "Bo = 112114 is far outside"));
    /* Young's modulus in GPa (3.4 for 3.4e9): Y/gamma_in = 3.4e-7/0.35 */
    d = sample();
    d.young = 3.4;
    assert_ok(wr_dimensional_warnings(&d, &w));
    assert_true(warned(&w, "Young's modulus = 3.4 Pa is outside [100000, 1e+12] Pa"));
    assert_true(warned(&w, "Y/gamma_in = 9.71429e-07 < 10"));
    /* surface tension in mN/m (70 for 0.07) */
    d = sample();
    d.gamma_out = 70;
    assert_ok(wr_dimensional_warnings(&d, &w));
    assert_true(warned(&w, "gamma_out = 70 N/m is outside [0.0001, 1] N/m"));
}

/* Dimensionless values far outside the paper's regimes. */
static void test_dimensionless_warnings(void **state)
{
    (void)state;
    wr_params p;
    wr_warnings w;
    wr_params_default(&p);
    assert_ok(wr_params_warnings(&p, &w));
    assert_int_equal(w.count, 0);
    p.tau = 4;
    p.bo = 10;
    p.eps = 0.05;
    p.stretch = 5;
    p.r_out = 10;
    assert_ok(wr_params_warnings(&p, &w));
    assert_int_equal(w.count, 3);
    assert_true(warned(&w, "eps = 0.05 > 1e-2"));
    assert_true(warned(&w, "Y/gamma_in = 5 < 10"));
    /* 2 pi (0.05/10)^(1/4) = 1.670790 */
    assert_true(warned(&w, "lambda_bar = 1.67079 R_in > R_in"));
    /* impossible: t/R_in = sqrt(12 (1 - 0.09) 0.1 / 1) = 1.0450 */
    p.eps = 0.1;
    p.stretch = 1;
    assert_status(wr_params_validate(&p), WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "1.04499 times as thick"));
    assert_status(wr_params_warnings(&p, &w), WR_EDOMAIN);
    assert_status(wr_params_warnings(&p, NULL), WR_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_validation_rejects),
        cmocka_unit_test(test_dimensional),
        cmocka_unit_test(test_dimensional_rejects),
        cmocka_unit_test(test_status_strings),
        cmocka_unit_test(test_wrong_units),
        cmocka_unit_test(test_dimensionless_warnings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
