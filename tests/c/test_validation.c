/* Input-validation audit of the public API (issue "robustness"): one table
 * row per function and bad argument -- NULL, NaN/Inf, zero, negative, out of
 * range, sizes whose product overflows, unknown enum values.  Each row
 * asserts the status AND that wr_last_error() is non-empty and contains a
 * specific word (the argument's name or the reason), so that a rejection
 * always tells the caller what was wrong.  A second table checks that
 * extreme but valid inputs never give a silent NaN/Inf: either the call
 * fails with a status or every output is finite. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- fixtures -------------------------------------------------------------- */

/* Wrinkled, finite annulus: tau = 6, R_out = 50, L ~ 3.0. */
static wr_params good(void)
{
    wr_params p;
    wr_params_default(&p);
    p.r_out = 50.0;
    return p;
}

static wr_dimensional good_dim(void)
{
    wr_dimensional d = {0};
    d.thickness = 100e-9;
    d.young = 3.4e9;
    d.poisson = 0.34;
    d.gamma_out = 0.072;
    d.rho_g = 1000 * 9.81;
    d.r_in = 1e-3;
    d.r_out = INFINITY;
    d.tau = 6;
    d.gamma_in = 0;
    return d;
}

static char tmpdir[64];

static const char *tmp_path(const char *name)
{
    static char buf[128];
    snprintf(buf, sizeof buf, "%s/%s", tmpdir, name);
    return buf;
}

/* Write raw bytes to a file in tmpdir; returns its path. */
static const char *raw_file(const char *name, const void *bytes, size_t n)
{
    const char *path = tmp_path(name);
    FILE *f = fopen(path, "wb");
    if (f) {
        fwrite(bytes, 1, n, f);
        fclose(f);
    }
    return path;
}

/* A version-1.0 .npy file with header dictionary `dict` (padded to a
 * multiple of 64 bytes as numpy does) followed by ntail bytes of tail. */
static const char *npy_file(const char *name, const char *dict,
                            const void *tail, size_t ntail)
{
    unsigned char buf[512];
    size_t n = strlen(dict), hlen = n + 1;
    hlen += (64 - (10 + hlen) % 64) % 64;
    if (10 + hlen + ntail > sizeof buf)
        return "/nonexistent/too-long.npy";
    memcpy(buf, "\x93NUMPY\x01\x00", 8);
    buf[8] = (unsigned char)(hlen & 0xff);
    buf[9] = (unsigned char)(hlen >> 8);
    memcpy(buf + 10, dict, n);
    memset(buf + 10 + n, ' ', hlen - n - 1);
    buf[10 + hlen - 1] = '\n';
    if (ntail)
        memcpy(buf + 10 + hlen, tail, ntail);
    return raw_file(name, buf, 10 + hlen + ntail);
}

static const char *good_npy(void)
{
    static const double v[6] = {1, 2, 3, 4, 5, 6};
    const size_t shape[2] = {2, 3};
    const char *path = tmp_path("good.npy");
    if (wr_npy_write(path, WR_DTYPE_FLOAT64, 2, shape, v) != WR_OK)
        return "/nonexistent/good.npy";
    return path;
}

/* A small grid [1, 2] x 16 angles and a GL object on it (tau = 6 Lame
 * background, carrier 40), created once; fields sized for them. */
#define GNR 8
#define GNT 16
static wr_grid *grid_obj;
static wr_gl *gl_obj;
static wr_analysis *an_obj;
static double complex psi_buf[GNR * GNT], grad_buf[GNR * GNT];
static double real_buf[GNR * GNT], an_field[GNR * GNT];

static wr_grid_params good_grid_params(void)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = GNR;
    gp.ntheta = GNT;
    gp.r_min = 1.0;
    gp.r_max = 2.0;
    return gp;
}

static wr_grid *grid(void)
{
    if (!grid_obj) {
        wr_grid_params gp = good_grid_params();
        wr_grid_create(&gp, &grid_obj);
    }
    return grid_obj;
}

static wr_gl_options good_gl_options(void)
{
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 40;
    return o;
}

static wr_gl *gl(void)
{
    if (!gl_obj) {
        wr_params p = good();
        wr_gl_options o = good_gl_options();
        wr_gl_create_lame(grid(), &p, &o, &gl_obj);
        if (gl_obj)
            wr_gl_init_slaved(gl_obj, psi_buf);
    }
    return gl_obj;
}

static double an_radii[GNR] = {1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7};

static wr_analysis *an(void)
{
    if (!an_obj) {
        wr_analysis_create(GNR, GNT, an_radii, NULL, &an_obj);
        for (size_t i = 0; i < GNR * GNT; i++)
            an_field[i] = cos(4.0 * 2.0 * M_PI * (double)(i % GNT) / GNT);
    }
    return an_obj;
}

/* Background arrays for wr_gl_create (nr = GNR), one entry can be spoilt. */
static double bg_srr[GNR], bg_phi2[GNR], bg_stt[GNR], bg_mbar[GNR];

static wr_gl_background good_bg(void)
{
    for (int i = 0; i < GNR; i++) {
        bg_srr[i] = 1.0 / (1.0 + i / 7.0);
        bg_phi2[i] = 1e-4;
        bg_stt[i] = 0.02;
        bg_mbar[i] = 40.0 * (1.0 + i / 7.0);
    }
    wr_gl_background bg = {1e-4, 1.0, 1e4, bg_srr, bg_phi2, bg_stt, bg_mbar,
                           NULL, 0.3, INFINITY};
    return bg;
}

/* A small relaxer (8 x 8, Lame state), created once. */
static wr_relax *rx_obj;
static double rx_buf[3 * 8 * 8];

static wr_params relax_params(void)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    return p;
}

static wr_relax_options relax_options(void)
{
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 8;
    o.ntheta = 8;
    return o;
}

static wr_relax *rx(void)
{
    if (!rx_obj) {
        wr_params p = relax_params();
        wr_relax_options o = relax_options();
        wr_relax_create(&p, &o, &rx_obj);
    }
    return rx_obj;
}

static wr_relax_run_options run_opts(void)
{
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = 1;
    return ro;
}

static wr_sweep_row good_row(void)
{
    wr_sweep_row r;
    memset(&r, 0, sizeof r);
    r.id = 1;
    r.tau = 4;
    r.bo = 10;
    r.eps = 1e-5;
    r.pattern = 0;
    return r;
}

/* ---- rejection table ------------------------------------------------------ */

/* V(id, expected status, word the message must contain, body returning a
 * wr_status).  Every row becomes one cmocka test named after id. */
#define V(id, want, needle, ...) \
    static wr_status id(void) { __VA_ARGS__ }
#include "validation_cases.inc"
#undef V

typedef struct vcase {
    const char *name;
    wr_status (*call)(void);
    wr_status want;
    const char *needle;
} vcase;

#define V(id, want, needle, ...) {#id, id, want, needle},
static const vcase cases[] = {
#include "validation_cases.inc"
};
#undef V

static void run_case(void **state)
{
    const vcase *c = *state;
    wr_clear_error();
    wr_status s = c->call();
    const char *msg = wr_last_error();
    if (s != c->want) {
        print_error("%s: status %d (%s: %s), expected %d (%s)\n", c->name,
                    (int)s, wr_strerror(s), msg, (int)c->want,
                    wr_strerror(c->want));
        fail();
    }
    if (!msg[0]) {
        print_error("%s: rejected without a detail message\n", c->name);
        fail();
    }
    if (!strstr(msg, c->needle)) {
        print_error("%s: message \"%s\" does not mention \"%s\"\n", c->name,
                    msg, c->needle);
        fail();
    }
}

/* ---- no silent NaN/Inf on extreme valid input ------------------------------ */

/* Parameters at the edges of floating-point range.  Every call must either
 * fail with a status (and a message) or return finite numbers. */
static int extreme_failures;

static wr_status check_finite_or_status(const char *what, const char *call,
                                        wr_status s, const double *v, size_t n)
{
    if (s != WR_OK) {
        if (!wr_last_error()[0]) {
            print_error("%s at %s: status %d without a message\n", call,
                        what, (int)s);
            extreme_failures++;
        }
        return s;
    }
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i])) {
            if (extreme_failures < 100000)
                print_error("%s at %s: WR_OK with non-finite output[%zu] = "
                            "%g\n", call, what, i, v[i]);
            extreme_failures++;
            return WR_ENUMERIC;
        }
    return s;
}

#define CF(call, v, n)                                                    \
    check_finite_or_status(what, #call, (call), (v), (n))

static void test_extreme_parameters(void **state)
{
    (void)state;
    const double ext[] = {DBL_MIN, 1e-300, 1e-30, 1.0, 1e30, 1e300, DBL_MAX};
    const size_t ne = sizeof ext / sizeof ext[0];
    const double taus[] = {1.5, 2.0 + 1e-15, 6.0, 1e30, DBL_MAX};
    const double routs[] = {1.0 + 1e-15, 3.0, 1e300, INFINITY};
    const double radii[] = {1.0, 1.0 + 1e-9, 2.0};
    char what[256];
    extreme_failures = 0;
    for (size_t it = 0; it < sizeof taus / sizeof taus[0]; it++)
        for (size_t ir = 0; ir < sizeof routs / sizeof routs[0]; ir++)
            for (size_t k = 0; k < ne * ne * ne * 3; k++) {
                wr_params p = {taus[it], ext[k % ne], ext[(k / ne) % ne],
                               ext[(k / ne / ne) % ne], routs[ir], 0.3};
                double r = radii[k / ne / ne / ne], v[8];
                if (wr_params_validate(&p) != WR_OK)
                    continue;
                wr_tft_point t;
                wr_lame_point lp;
                wr_tft_energies e;
                wr_pure_state ps;
                snprintf(what, sizeof what, "tau %g Bo %g eps %g Y %g R %g r %.10g",
                         p.tau, p.bo, p.eps, p.stretch, p.r_out, r);
                CF(wr_lambda_bar(&p, v), v, 1);
                CF(wr_m_bar(&p, r, v), v, 1);
                CF(wr_residual_hoop(&p, r, 1e-300, v), v, 1);
                CF(wr_residual_hoop(&p, r, 1e300, v), v, 1);
                CF(wr_bond_local(&p, r, v), v, 1);
                CF(wr_ell_bc(&p, r, v), v, 1);
                CF(wr_dlogphi(&p, r, v), v, 1);
                CF(wr_ell_bend(&p, r, v), v, 1);
                CF(wr_ell_par(&p, r, v), v, 1);
                CF(wr_ell_par_over_lambda(&p, r, v), v, 1);
                CF(wr_k_eff(&p, r, v, v + 1), v, 2);
                CF(wr_tft_threshold(&p, v), v, 1);
                CF(wr_tft_extent(&p, v), v, 1);
                CF(wr_tft_energy_eq6(&p, v), v, 1);
                memset(&t, 0, sizeof t);
                if (CF(wr_tft_eval(&p, r, &t), &t.sigma_rr, 0) == WR_OK) {
                    double tv[5] = {t.sigma_rr, t.sigma_tt, t.u_r, t.phi2,
                                    t.dphi2_dr};
                    CF(WR_OK, tv, 5);
                }
                if (CF(wr_lame_eval(&p, r, &lp), v, 0) == WR_OK) {
                    double lv[3] = {lp.sigma_rr, lp.sigma_tt, lp.u_r};
                    CF(WR_OK, lv, 3);
                }
                if (CF(wr_pure_state_params(&p, r, 10.0, &ps), v, 0) == WR_OK) {
                    double pv[6] = {ps.c, ps.d, ps.kappa, ps.half_period,
                                    ps.sigma_rr, ps.sigma_tt_abs};
                    if (CF(WR_OK, pv, 6) == WR_OK)
                        CF(wr_pure_state_value(&ps, r, 1, r + 1e-3, 0.1, v), v,
                           1);
                }
                /* energies depend on tau, R_out, Y only */
                if (isfinite(p.r_out) && p.bo == 1.0 && p.eps == 1.0 && r == 1.0 &&
                    CF(wr_tft_energies_eval(&p, &e), v, 0) == WR_OK) {
                    double ev[5] = {e.u_lame, e.u_dom, e.u_lame_exact,
                                    e.u_dom_exact, e.u_dom_eq6};
                    CF(WR_OK, ev, 5);
                }
            }
    double v[1];
    snprintf(what, sizeof what, "edge");
    CF(wr_bo_critical(2 + 1e-300, 1, -4, v), v, 1);
    CF(wr_bo_critical(DBL_MAX, DBL_MAX, 4, v), v, 1);
    CF(wr_ell_par_covariant(DBL_MAX, DBL_MIN, DBL_MIN, DBL_MIN, 0, v), v, 1);
    CF(wr_ell_par_covariant(DBL_MIN, DBL_MAX, DBL_MAX, DBL_MAX, DBL_MAX, v), v,
       1);
    CF(wr_tft_tau_from_extent(DBL_MAX, INFINITY, v), v, 1);
    CF(wr_tft_tau_from_extent(1e300, DBL_MAX, v), v, 1);
    CF(wr_tft_tau_onset(DBL_MAX, v), v, 1);
    wr_pure_state big = {DBL_MAX, 1, DBL_MAX, 1, 1, 1};
    CF(wr_pure_state_value(&big, 1, 1, 2, 0, v), v, 1);
    assert_int_equal(extreme_failures, 0);
}

/* wr_strerror never returns NULL, also for codes outside the enum. */
static void test_strerror_total(void **state)
{
    (void)state;
    for (int c = -3; c < 40; c++) {
        const char *m = wr_strerror((wr_status)c);
        assert_non_null(m);
        assert_true(m[0] != '\0');
    }
    assert_string_equal(wr_strerror((wr_status)99), "unknown status");
}

/* A successful call after a failure does not invent a message, and
 * wr_clear_error() empties it. */
static void test_error_lifecycle(void **state)
{
    (void)state;
    wr_params p = good();
    p.tau = NAN;
    assert_int_equal(wr_params_validate(&p), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "tau"));
    wr_clear_error();
    assert_string_equal(wr_last_error(), "");
    /* Long inputs never overflow the message buffer. */
    char longpath[2048];
    memset(longpath, 'x', sizeof longpath - 1);
    longpath[sizeof longpath - 1] = '\0';
    wr_dtype t;
    int nd;
    size_t sh[2];
    assert_int_equal(wr_npy_info(longpath, &t, &nd, sh), WR_EIO);
    assert_true(strlen(wr_last_error()) < 512);
}

static int setup_dir(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/wr_validation_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown_dir(void **state)
{
    (void)state;
    wr_relax_destroy(rx_obj);
    wr_analysis_destroy(an_obj);
    wr_gl_destroy(gl_obj);
    wr_grid_destroy(grid_obj);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const size_t n = sizeof cases / sizeof cases[0];
    struct CMUnitTest *t = calloc(n + 3, sizeof *t);
    if (!t)
        return 1;
    for (size_t i = 0; i < n; i++) {
        t[i].name = cases[i].name;
        t[i].test_func = run_case;
        t[i].initial_state = (void *)&cases[i];
    }
    t[n].name = "extreme_parameters";
    t[n].test_func = test_extreme_parameters;
    t[n + 1].name = "strerror_total";
    t[n + 1].test_func = test_strerror_total;
    t[n + 2].name = "error_lifecycle";
    t[n + 2].test_func = test_error_lifecycle;
    int rc = _cmocka_run_group_tests("validation", t, n + 3, setup_dir,
                                     teardown_dir);
    free(t);
    return rc;
}
