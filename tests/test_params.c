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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_validation_rejects),
        cmocka_unit_test(test_dimensional),
        cmocka_unit_test(test_dimensional_rejects),
        cmocka_unit_test(test_status_strings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
