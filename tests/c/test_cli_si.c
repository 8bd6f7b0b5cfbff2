/* Tests of the SI options of the command-line tool (cli/si_options.c, built
 * into this test with the argument helpers of cli/cli_util.c) and of the
 * SI conversion they use (params.h: wr_params_from_dimensional,
 * wr_units_from_dimensional, wr_dimensional_warnings).  Reference values
 * are computed by hand for the polystyrene film of the paper's experiments
 * (t = 100 nm, E = 3.4 GPa, nu = 0.33, gamma_out = 0.072 N/m, rho g = 9800
 * N/m^3, R_in = 2 mm, R_out = 20 mm, tau = 6):
 *   gamma_in = 6 x 0.072 = 0.432 N/m, Y = E t = 340 N/m,
 *   B = E t^3 / (12 (1 - 0.33^2)) = 3.4e-12 / 10.6932 = 3.179591e-13 J,
 *   eps = B / (gamma_in R_in^2) = 1.840041e-7, Bo = 9800 x 4e-6 / 0.432
 *   = 0.0907407, Y/gamma_in = 787.037, R_out/R_in = 10;
 *   energy unit gamma_in R_in^2 = 1.728e-6 J, lambda = 2 pi (B/K)^(1/4)
 *   = 4.74205e-4 m;
 * and the Lamé energy of the annulus in SI by its closed form (stretching
 * energy of sigma_rr = A + C/r^2, sigma_tt = A - C/r^2 minus the work of
 * the edge tensions, which is twice it), against the library's
 * dimensionless U_lame_exact times the energy unit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

#include "../../cli/cli_util.c"
#include "../../cli/si_options.c"

/* Parse "--name value" pairs into s (each must be an SI option or a
 * dimensionless one the command would parse itself). */
static void feed(cli_si *s, const char *const *kv, size_t n)
{
    for (size_t k = 0; k + 1 < n; k += 2) {
        int rc = cli_si_value(s, kv[k], kv[k + 1]);
        assert_true(rc == 0 || rc == 1);
    }
}

static const char *const film[] = {
    "--thickness", "100e-9", "--young", "3.4e9", "--gamma-out", "0.072",
    "--rho-g", "9800", "--rin", "2e-3", "--rout-m", "20e-3"};
#define NFILM (sizeof film / sizeof *film)

/* s, p: the polystyrene film with tau 6, nu 0.33, R_out = 10 R_in default. */
static void polystyrene(cli_si *s, wr_params *p)
{
    int ex;
    cli_si_init(s);
    feed(s, film, NFILM);
    assert_int_equal(cli_si_resolve("t", s, 6.0, 1, 0.33, 10.0, 0, p, &ex), 1);
}

static void test_polystyrene(void **state)
{
    (void)state;
    cli_si s;
    wr_params p;
    int ex;
    polystyrene(&s, &p);
    assert_close(p.tau, 6.0, 1e-15, 0);
    assert_close(p.eps, 1.840041e-7, 1e-6, 0);
    assert_close(p.bo, 0.0907407, 1e-6, 0);
    assert_close(p.stretch, 787.037, 1e-6, 0);
    assert_close(p.r_out, 10.0, 1e-15, 0);
    assert_close(p.nu, 0.33, 0, 0);
    assert_close(s.u.length, 2e-3, 0, 0);
    assert_close(s.u.tension, 0.432, 1e-15, 0);
    assert_close(s.u.energy, 1.728e-6, 1e-15, 0);
    /* lambda_bar R_in = 2 pi (B/K)^(1/4) */
    double lb;
    assert_ok(wr_lambda_bar(&p, &lb));
    assert_close(lb * s.u.length, 4.74205e-4, 1e-5, 0);
    /* text: mm beside a length in units of R_in, J beside an energy */
    char b[40];
    assert_string_equal(cli_si_mm(&s, 10.0 / 3.0, b), " (6.667 mm)");
    assert_string_equal(cli_si_joule(&s, -0.01, b), " (-1.728e-08 J)");
    assert_string_equal(cli_si_mm(&s, NAN, b), "");
    /* the same sheet from --gamma-in, and R_out = 10 R_in by default */
    cli_si_init(&s);
    feed(&s, film, NFILM - 2);
    assert_int_equal(cli_si_value(&s, "--gamma-in", "0.432"), 0);
    wr_params q;
    assert_int_equal(cli_si_resolve("t", &s, 0, 0, 0.33, 10.0, 0, &q, &ex), 1);
    assert_close(q.tau, 6.0, 1e-14, 0);
    assert_close(q.eps, p.eps, 1e-14, 0);
    assert_close(s.d.r_out, 0.02, 1e-15, 0);
    /* no SI option: nothing done */
    cli_si_init(&s);
    assert_int_equal(cli_si_value(&s, "--tau", "6"), 1);
    assert_int_equal(cli_si_resolve("t", &s, 6.0, 1, 0.3, 10.0, 0, &q, &ex), 0);
    assert_false(s.given);
}

/* The Lamé state of the annulus, in SI: the library's energy times
 * gamma_in R_in^2 against the closed form. */
static void test_energy_unit(void **state)
{
    (void)state;
    cli_si s;
    wr_params p;
    polystyrene(&s, &p);
    wr_tft_energies e;
    assert_ok(wr_tft_energies_eval(&p, &e));
    const double E = 3.4e9, t = 100e-9, nu = 0.33, gin = 0.432, gout = 0.072;
    const double Ri = 2e-3, Ro = 20e-3, Y = E * t;
    double C = (gin - gout) / (1 / (Ri * Ri) - 1 / (Ro * Ro));
    double A = gin - C / (Ri * Ri);
    /* int 2 pi r [(1 - nu) A^2 + (1 + nu) C^2 / r^4] / Y dr */
    double U_stretch = M_PI / Y * ((1 - nu) * A * A * (Ro * Ro - Ri * Ri) +
                                   (1 + nu) * C * C * (1 / (Ri * Ri) - 1 / (Ro * Ro)));
    /* the edge work, 2 pi (R_out gamma_out u(R_out) - R_in gamma_in u(R_in))
     * with u = r (sigma_tt - nu sigma_rr) / Y */
    double u_o = Ro * ((A - C / (Ro * Ro)) - nu * gout) / Y;
    double u_i = Ri * ((A - C / (Ri * Ri)) - nu * gin) / Y;
    double W = 2 * M_PI * (Ro * gout * u_o - Ri * gin * u_i);
    assert_close(W, 2 * U_stretch, 1e-12, 0); /* linear elasticity */
    assert_close(e.u_lame_exact * s.u.energy, U_stretch - W, 1e-9, 0);
    assert_close(U_stretch - W, -1.78926e-8, 1e-5, 0);
    /* JSON: the "si" keys scale the dimensionless values */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    cli_si_json_begin(f, &s);
    cli_si_json_length(f, &s, "L", 10.0 / 3.0);
    cli_si_json_energy(f, &s, "U_lame_exact", e.u_lame_exact);
    const char *k[] = {"a", "b"};
    const double v[] = {1.0, -2.0};
    cli_si_json_energies(f, &s, "energy", k, v, 2);
    cli_si_json_length(f, &s, "none", NAN);
    cli_si_json_end(f, &s);
    fclose(f);
    assert_non_null(strstr(buf, ", \"si\": {\"input\": {\"thickness\": 9.9999999999999995e-08"));
    assert_non_null(strstr(buf, "\"units\": {\"length\": 0.002, \"tension\": "));
    assert_non_null(strstr(buf, "\"L\": 0.006666666666666667"));
    assert_non_null(strstr(buf, "\"energy\": {\"a\": 1.7279999999999998e-06, \"b\": -3.4559999999999996e-06}"));
    assert_non_null(strstr(buf, "\"none\": null}"));
    double x = strtod(strstr(buf, "\"U_lame_exact\": ") + 16, NULL);
    assert_close(x, U_stretch - W, 1e-9, 0);
    free(buf);
}

/* Mixed and incomplete input is refused, with a usage exit status. */
static void test_refusals(void **state)
{
    (void)state;
    cli_si s;
    wr_params p;
    int ex;
    const char *const mixed[] = {"--bond", "--eps", "--sqrt-bo-eps",
                                 "--stretch", "--rout", "--bonds"};
    for (size_t k = 0; k < sizeof mixed / sizeof *mixed; k++) {
        cli_si_init(&s);
        feed(&s, film, NFILM);
        assert_int_equal(cli_si_value(&s, mixed[k], "3"), 1);
        assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.3, 10, 0, &p, &ex), -1);
        assert_int_equal(ex, CLI_EXIT_USAGE);
    }
    /* dimensionless options without SI ones are the command's business */
    cli_si_init(&s);
    assert_int_equal(cli_si_value(&s, "--bond", "3"), 1);
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.3, 10, 0, &p, &ex), 0);
    /* incomplete: no --rin; neither --tau nor --gamma-in; both */
    cli_si_init(&s);
    feed(&s, film, 8);
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.3, 10, 0, &p, &ex), -1);
    cli_si_init(&s);
    feed(&s, film, NFILM);
    assert_int_equal(cli_si_resolve("t", &s, 0, 0, 0.3, 10, 0, &p, &ex), -1);
    assert_int_equal(cli_si_value(&s, "--gamma-in", "0.4"), 0);
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.3, 10, 0, &p, &ex), -1);
    /* a bad number, and the library's refusals with their exit status */
    cli_si_init(&s);
    assert_int_equal(cli_si_value(&s, "--young", "3.4GPa"), -1);
    cli_si_init(&s);
    feed(&s, film, NFILM);
    assert_int_equal(cli_si_value(&s, "--thickness", "100"), 0); /* nm for m */
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.3, 10, 0, &p, &ex), -1);
    assert_int_equal(ex, CLI_EXIT_FAIL);
    assert_non_null(strstr(wr_last_error(), "thickness = 100 m >= R_in"));
    cli_si_init(&s);
    feed(&s, film, NFILM);
    assert_int_equal(cli_si_value(&s, "--young", "-1"), 0);
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.3, 10, 0, &p, &ex), -1);
    assert_int_equal(ex, CLI_EXIT_USAGE);
    /* sweep's list of R_in */
    cli_si_init(&s);
    s.list_rin = 1;
    assert_int_equal(cli_si_value(&s, "--rin", "1e-3,2e-3,4e-3"), 0);
    assert_int_equal(s.nrin, 3);
    assert_close(s.rin[2], 4e-3, 0, 0);
    assert_close(s.d.r_in, 1e-3, 0, 0);
    assert_int_equal(cli_si_value(&s, "--rin", "1e-3,,2"), -1);
    cli_si_free(&s);
}

/* rho (kg/m^3) given where rho g (N/m^3) is meant. */
static void test_rho_warning(void **state)
{
    (void)state;
    wr_dimensional d = {.thickness = 100e-9, .young = 3.4e9, .poisson = 0.33,
                        .gamma_out = 0.072, .rho_g = 9800, .r_in = 2e-3,
                        .r_out = 20e-3, .tau = 6, .gamma_in = 0};
    wr_warnings w;
    assert_ok(wr_dimensional_warnings(&d, &w));
    assert_int_equal(w.count, 0);
    const double rho[] = {500, 1000, 1260, 2000};
    for (int k = 0; k < 4; k++) {
        d.rho_g = rho[k];
        assert_ok(wr_dimensional_warnings(&d, &w));
        int found = 0;
        for (size_t j = 0; j < w.count; j++)
            found |= strstr(w.message[j], "looks like a density") != NULL;
        assert_true(found);
    }
    d.rho_g = 1000;
    assert_ok(wr_dimensional_warnings(&d, &w));
    /* Bo = 1000 x 4e-6 / 0.432 = 0.00925926 */
    assert_non_null(strstr(w.message[0], "rho_g = 1000 N/m^3"));
    assert_non_null(strstr(w.message[0], "Bo = 0.00925926 is 9.81 times too small"));
    d.rho_g = 2500; /* outside [500, 2000]: not a liquid's density */
    assert_ok(wr_dimensional_warnings(&d, &w));
    assert_int_equal(w.count, 0);
    /* the CLI's choice: the SI warnings with SI input, else the parameters' */
    cli_si s;
    wr_params p;
    int ex;
    cli_si_init(&s);
    feed(&s, film, NFILM);
    assert_int_equal(cli_si_value(&s, "--rho-g", "1000"), 0);
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.33, 10, 0, &p, &ex), 1);
    assert_ok(cli_si_warnings(&s, &p, &w));
    assert_int_equal(w.count, 1);
    cli_si_init(&s);
    assert_ok(cli_si_warnings(&s, &p, &w));
    assert_int_equal(w.count, 0);
}

/* sheet.json keeps the SI input; it is read back for the same sheet only. */
static void test_sheet_json(void **state)
{
    (void)state;
    char dir[] = "/tmp/wr_cli_si_XXXXXX";
    assert_non_null(mkdtemp(dir));
    cli_si s, r;
    wr_params p, q;
    int ex;
    cli_si_init(&s);
    feed(&s, film, NFILM);
    assert_int_equal(cli_si_resolve("t", &s, 6, 1, 0.33, 10, 0, &p, &ex), 1);
    assert_int_equal(cli_si_write_sheet(dir, &p, &s), 0);
    assert_int_equal(cli_read_sheet_json(dir, &q), 1); /* the six keys */
    assert_close(q.eps, p.eps, 0, 0);
    assert_close(q.bo, p.bo, 0, 0);
    cli_si_init(&r);
    assert_int_equal(cli_si_read_sheet(dir, &p, &r), 1);
    assert_true(r.given);
    assert_close(r.d.thickness, 100e-9, 0, 0);
    assert_close(r.d.r_out, 20e-3, 0, 0);
    assert_close(r.u.energy, s.u.energy, 0, 0);
    q = p;
    q.tau = 5; /* another sheet: not its SI input */
    cli_si_init(&r);
    assert_int_equal(cli_si_read_sheet(dir, &q, &r), 0);
    assert_false(r.given);
    /* no SI input: the plain six keys, nothing to read back */
    cli_si_init(&s);
    assert_int_equal(cli_si_write_sheet(dir, &p, &s), 0);
    assert_int_equal(cli_si_read_sheet(dir, &p, &r), 0);
    char path[64];
    snprintf(path, sizeof path, "%s/sheet.json", dir);
    FILE *f = fopen(path, "r");
    char buf[512];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    assert_null(strstr(buf, "si"));
    /* a malformed "si" object */
    f = fopen(path, "w");
    fputs("{\"tau\": 6, \"si\": {\"thickness\": x}}\n", f);
    fclose(f);
    assert_int_equal(cli_si_read_sheet(dir, &p, &r), -1);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_polystyrene),
        cmocka_unit_test(test_energy_unit),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_rho_warning),
        cmocka_unit_test(test_sheet_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
