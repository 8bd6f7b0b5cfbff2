/* Tests of the sweep machinery (sweep.h): case grid, CSV table (exact round
 * trip of 17-digit numbers, sorted by id, strict reading), resume (pending
 * cases, a table of another sweep rejected), the phase boundary from
 * bracketing cases (geometric mean; misclassification split by hand), and
 * the power-law fit against closed-form least squares on synthetic tables:
 * Bo_c = A (tau - 2)^b exactly gives b to 1e-12; perturbed points give the
 * slope and standard error of the textbook formulas
 * b = Sxy / Sxx, se(b) = sqrt(SSR / (n - 2) / Sxx). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

static char dir[] = "/tmp/wr_sweep_XXXXXX";
static char path[256];

static int setup(void **st)
{
    (void)st;
    if (!mkdtemp(dir))
        return -1;
    snprintf(path, sizeof path, "%s/results.csv", dir);
    return 0;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_grid(void **st)
{
    (void)st;
    double taus[2] = {3, 5}, bos[3] = {1, 4, 100};
    wr_sweep_case c[6];
    assert_ok(wr_sweep_grid(taus, 2, bos, 3, 0.01, 0, c));
    assert_int_equal(c[4].id, 4);
    assert_close(c[4].tau, 5, 0, 0);
    assert_close(c[4].bo, 4, 0, 0);
    assert_close(c[4].eps, 0.25e-4, 1e-15, 0);
    assert_close(sqrt(c[5].bo * c[5].eps), 0.01, 1e-15, 0);
    assert_ok(wr_sweep_grid(taus, 2, bos, 3, 0, 1e-5, c));
    assert_close(c[2].eps, 1e-5, 0, 0);
    assert_status(wr_sweep_grid(taus, 2, bos, 3, 0.01, 1e-5, c), WR_EINVAL);
    assert_status(wr_sweep_grid(taus, 2, bos, 3, 0, 0, c), WR_EINVAL);
    assert_status(wr_sweep_grid(taus, 2, bos, 3, -1, 0, c), WR_EINVAL);
    assert_status(wr_sweep_grid(taus, 0, bos, 3, 0.01, 0, c), WR_EINVAL);
    double dup[2] = {3, 3};
    assert_status(wr_sweep_grid(dup, 2, bos, 3, 0.01, 0, c), WR_EINVAL);
    assert_true(strstr(wr_last_error(), "repeats") != NULL);
    bos[1] = -4;
    assert_status(wr_sweep_grid(taus, 2, bos, 3, 0.01, 0, c), WR_EINVAL);
    assert_status(wr_sweep_grid(NULL, 2, bos, 3, 0.01, 0, c), WR_EINVAL);
    assert_status(wr_sweep_grid(taus, 2, bos, 3, NAN, 0, c), WR_EINVAL);
}

static wr_sweep_row row(size_t id, double tau, double bo, int pattern)
{
    wr_sweep_row w;
    memset(&w, 0, sizeof w);
    w.id = id;
    w.tau = tau;
    w.bo = bo;
    w.eps = 1e-4 / bo;
    w.pattern = pattern;
    w.steps = 12345678901ULL;
    w.n_defects = 3;
    w.net_charge = -2;
    w.defects_per_wrinkle = 1.0 / 3.0;
    w.m_inner = 31;
    w.m_outer = 29;
    w.m_mean = 30.123456789012345;
    w.dm = -2;
    w.L_measured = 2.4999999999999996;
    w.L_fit = 2.5123;
    w.energy = -1.2345678901234567e-300;
    w.force_inf = 9.87e-5;
    return w;
}

static void test_table(void **st)
{
    (void)st;
    size_t n = 99;
    assert_ok(wr_sweep_table_read(path, NULL, 0, &n)); /* missing: empty */
    assert_int_equal(n, 0);
    wr_sweep_row w[3] = {row(7, 3, 0.1, WR_PATTERN_DEFECT_RICH),
                         row(2, 4, 1.0 / 7, WR_PATTERN_DEFECT_FREE),
                         row(5, 5, 10, WR_SWEEP_NONE)};
    w[2].status = WR_EMAXITER;
    w[2].energy = NAN;
    w[2].force_inf = INFINITY;
    w[0].stop = WR_RELAX_STOP_BOTH;
    w[1].stop = WR_SWEEP_NONE;
    w[2].stop = WR_RELAX_STOP_STEPS;
    for (int k = 0; k < 3; k++)
        assert_ok(wr_sweep_table_add(path, &w[k]));
    assert_status(wr_sweep_table_add(path, &w[1]), WR_EINVAL);
    wr_sweep_row back[4];
    assert_ok(wr_sweep_table_read(path, back, 4, &n));
    assert_int_equal(n, 3);
    assert_int_equal(back[0].id, 2); /* sorted by id */
    assert_int_equal(back[1].id, 5);
    assert_int_equal(back[2].id, 7);
    assert_true(back[0].bo == 1.0 / 7); /* exact round trip */
    assert_true(back[0].eps == w[1].eps);
    assert_true(back[2].energy == w[0].energy);
    assert_true(back[2].m_mean == w[0].m_mean);
    assert_true(back[2].steps == 12345678901ULL);
    assert_int_equal(back[2].net_charge, -2);
    assert_int_equal(back[2].pattern, WR_PATTERN_DEFECT_RICH);
    assert_int_equal(back[1].pattern, WR_SWEEP_NONE);
    assert_int_equal(back[1].status, WR_EMAXITER);
    assert_true(isnan(back[1].energy) && isinf(back[1].force_inf));
    assert_int_equal(back[2].dm, -2);
    assert_true(back[2].L_fit == 2.5123);
    assert_int_equal(back[2].stop, WR_RELAX_STOP_BOTH);
    assert_int_equal(back[0].stop, WR_SWEEP_NONE);
    assert_int_equal(back[1].stop, WR_RELAX_STOP_STEPS);
    /* status names, not numbers; NaN written as nan */
    {
        FILE *tf = fopen(path, "r");
        char text[4096];
        size_t len = fread(text, 1, sizeof text - 1, tf);
        text[len] = '\0';
        fclose(tf);
        assert_non_null(strstr(text, "\n5,5,10,1.0000000000000001e-05,max_steps,no,"
                                     "12345678901,none,"));
        assert_non_null(strstr(text, ",nan,inf,steps,seed\n"));
        assert_non_null(strstr(text, ",force_and_energy,seed\n"));
        assert_non_null(strstr(text, ",none,seed\n"));
        assert_non_null(strstr(text, "\n7,3,0.10000000000000001,0.001,converged,yes,"));
    }
    assert_string_equal(wr_sweep_status_name(WR_OK), "converged");
    assert_string_equal(wr_sweep_status_name(WR_EMAXITER), "max_steps");
    assert_string_equal(wr_sweep_status_name(WR_EMAXTIME), "max_seconds");
    assert_string_equal(wr_sweep_status_name(WR_ENUMERIC), "numeric");
    assert_string_equal(wr_sweep_status_name(99), "unknown");
    wr_sweep_row bad = w[0];
    bad.status = 99;
    char lb[512];
    assert_status(wr_sweep_row_format(&bad, lb, sizeof lb), WR_EINVAL);
    /* count query with a small buffer: the count is the rows the file
     * holds, and nothing is written past the buffer */
    memset(&back[1], 0x5a, sizeof back[1]);
    wr_sweep_row guard = back[1];
    assert_ok(wr_sweep_table_read(path, back, 1, &n));
    assert_int_equal(n, 3);
    assert_memory_equal(&back[1], &guard, sizeof guard);
    /* resume: cases of a grid not yet in the table */
    wr_sweep_case c[8];
    for (size_t i = 0; i < 8; i++) {
        c[i].id = i;
        c[i].tau = 3;
        c[i].bo = 0.1;
        c[i].eps = 1e-4 / 0.1;
    }
    c[2].tau = 4, c[2].bo = 1.0 / 7, c[2].eps = 1e-4 / (1.0 / 7);
    c[5].tau = 5, c[5].bo = 10, c[5].eps = 1e-5;
    size_t pend[8], np;
    assert_ok(wr_sweep_table_read(path, back, 4, &n));
    assert_ok(wr_sweep_pending(c, 8, back, n, pend, &np));
    assert_int_equal(np, 5);
    assert_int_equal(pend[0], 0);
    assert_int_equal(pend[2], 3);
    assert_int_equal(pend[4], 6);
    c[5].bo = 11;
    assert_status(wr_sweep_pending(c, 8, back, n, pend, &np), WR_EDOMAIN);
    assert_true(strstr(wr_last_error(), "another sweep") != NULL);
    assert_status(wr_sweep_pending(c, 8, back, n, NULL, &np), WR_EINVAL);
    char buf[8];
    assert_status(wr_sweep_row_format(&w[0], buf, sizeof buf), WR_EINVAL);
    unlink(path);
}

static void expect_bad_table(const char *text, const char *needle)
{
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    size_t n;
    wr_sweep_row r[4];
    wr_status s = wr_sweep_table_read(path, r, 4, &n);
    if (s != WR_EFORMAT || !strstr(wr_last_error(), needle)) {
        print_error("table '%s': status %d '%s', expected '%s'\n", text, (int)s,
                    wr_last_error(), needle);
        fail();
    }
    assert_status(wr_sweep_table_add(path, r), WR_EFORMAT);
    unlink(path);
}

/* field tests on tables of the 20-column header (read as protocol seed) */
#define H WR_SWEEP_CSV_HEADER_V2 "\n"
#define GOOD "3,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n"

/* A table written before the stop column reads with stop none, and the
 * next wr_sweep_table_add rewrites it with the column. */
static void test_table_v1(void **st)
{
    (void)st;
    FILE *f = fopen(path, "w");
    fputs(WR_SWEEP_CSV_HEADER_V1 "\n"
          "3,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,"
          "1,1e-5\n", f);
    fclose(f);
    wr_sweep_row r[3];
    size_t n = 0;
    assert_ok(wr_sweep_table_read(path, r, 3, &n));
    assert_int_equal(n, 1);
    assert_int_equal(r[0].status, WR_OK);
    assert_int_equal(r[0].stop, WR_SWEEP_NONE);
    wr_sweep_row w = row(4, 3, 0.2, WR_PATTERN_DEFECT_RICH);
    w.stop = WR_RELAX_STOP_BOTH;
    assert_ok(wr_sweep_table_add(path, &w));
    assert_ok(wr_sweep_table_read(path, r, 3, &n));
    assert_int_equal(n, 2);
    assert_int_equal(r[0].stop, WR_SWEEP_NONE);
    assert_int_equal(r[1].stop, WR_RELAX_STOP_BOTH);
    f = fopen(path, "r");
    char text[2048];
    size_t len = fread(text, 1, sizeof text - 1, f);
    text[len] = '\0';
    fclose(f);
    assert_true(strncmp(text, WR_SWEEP_CSV_HEADER "\n",
                        strlen(WR_SWEEP_CSV_HEADER) + 1) == 0);
    assert_non_null(strstr(text, ",none,seed\n4,"));
    unlink(path);
    /* the protocol column: commas as ';' in the file, back on reading */
    w = row(5, 3, 0.2, WR_PATTERN_DEFECT_RICH);
    snprintf(w.protocol, sizeof w.protocol, "lowest:starts=3,kicks=2");
    assert_ok(wr_sweep_table_add(path, &w));
    assert_ok(wr_sweep_table_read(path, r, 3, &n));
    assert_int_equal(n, 1);
    assert_string_equal(r[0].protocol, "lowest:starts=3,kicks=2");
    f = fopen(path, "r");
    len = fread(text, 1, sizeof text - 1, f);
    text[len] = '\0';
    fclose(f);
    assert_non_null(strstr(text, ",lowest:starts=3;kicks=2\n"));
    unlink(path);
}

static void test_table_malformed(void **st)
{
    (void)st;
    expect_bad_table("", "is empty");
    expect_bad_table("id,tau\n", "has header");
    expect_bad_table(H "3,3,0.1\n", "line 2: 3 fields, expected 20");
    expect_bad_table(H GOOD "4,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force,7\n",
                     "line 3: more than 20 fields");
    expect_bad_table(H "x,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "line 2: a field is not a valid number");
    expect_bad_table(H "3,3,0.1x,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "not a valid number");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,-1,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "not a valid number");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,10,smectic,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "class 'smectic'");
    expect_bad_table(H "3,3,0.1,0.001,0,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "status '0' is not a status name");
    expect_bad_table(H "3,3,0.1,0.001,max_steps,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "contradicts status");
    expect_bad_table(H GOOD GOOD, "line 3: id 3 after 3");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,converged_force\n",
                     "stop 'converged_force' is not a relax stop name");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,Force\n",
                     "stop 'Force'");
    /* a table of the old header (no stop column) is one row short of it */
    expect_bad_table(WR_SWEEP_CSV_HEADER_V1 "\n" GOOD, "line 2: more than 19 fields");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force",
                     "not terminated");
    /* Integer fields past 2^64 - 1 (id, steps, defect count) are refused,
     * not wrapped. */
    expect_bad_table(H "18446744073709551616,3,0.1,0.001,converged,yes,10,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "line 2: a field is not a valid number");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,18446744073709551616,defect-free,0,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "line 2: a field is not a valid number");
    expect_bad_table(H "3,3,0.1,0.001,converged,yes,10,defect-free,99999999999999999999,0,0,0,30,30,30,2,nan,1,1e-5,force\n",
                     "line 2: a field is not a valid number");
    size_t n;
    assert_status(wr_sweep_table_read(NULL, NULL, 0, &n), WR_EINVAL);
    assert_status(wr_sweep_table_read(path, NULL, 0, NULL), WR_EINVAL);
    assert_status(wr_sweep_table_read(path, NULL, 2, &n), WR_EINVAL);
    assert_status(wr_sweep_table_read(dir, NULL, 0, &n), WR_EIO);
}

/* Rows bracketing bc(tau) = A (tau - 2)^b at bc/1.5 and bc*1.5 (and
 * farther at /4, *4), so the geometric mean is bc. */
static size_t synthetic(wr_sweep_row *rows, const double *taus, size_t nt,
                        double A, double b, const double *dlog)
{
    size_t n = 0;
    const double f[4] = {0.25, 1 / 1.5, 1.5, 4};
    for (size_t i = 0; i < nt; i++) {
        double bc = A * pow(taus[i] - 2, b) * exp(dlog ? dlog[i] : 0);
        for (int k = 0; k < 4; k++) {
            rows[n] = row(n, taus[i], bc * f[k],
                          k < 2 ? WR_PATTERN_DEFECT_FREE : WR_PATTERN_DEFECT_RICH);
            n++;
        }
    }
    return n;
}

static void test_phase_exact(void **st)
{
    (void)st;
    const double taus[5] = {3, 4, 5.5, 7, 8.7};
    wr_sweep_row rows[24];
    size_t n = synthetic(rows, taus, 5, 20, -3.4, NULL);
    /* an unclassified case and a tau <= 2 point do not disturb the fit */
    rows[n++] = row(100, 6, 1e6, WR_SWEEP_NONE);
    wr_phase_point p[8];
    size_t np;
    assert_ok(wr_phase_boundary(rows, n, 0, p, 8, &np));
    assert_int_equal(np, 5);
    for (size_t i = 0; i < 5; i++) {
        assert_close(p[i].tau, taus[i], 0, 0);
        assert_int_equal(p[i].bracketed, 1);
        assert_int_equal(p[i].n_cases, 4);
        assert_int_equal(p[i].n_misclassified, 0);
        assert_close(p[i].bo_c, 20 * pow(taus[i] - 2, -3.4), 1e-14, 0);
        assert_close(p[i].bo_hi / p[i].bo_lo, 2.25, 1e-14, 0);
    }
    wr_phase_fit fit;
    assert_ok(wr_phase_fit_power_law(p, np, &fit));
    assert_int_equal(fit.npoints, 5);
    assert_close(fit.exponent, -3.4, 1e-12, 0);
    assert_close(fit.log_prefactor, log(20), 1e-12, 0);
    assert_close(fit.exponent_stderr, 0, 0, 1e-10);
    char jp[300];
    snprintf(jp, sizeof jp, "%s/phase.json", dir);
    assert_ok(wr_phase_write_json(jp, p, np, &fit));
    FILE *f = fopen(jp, "r");
    char text[4096];
    size_t len = fread(text, 1, sizeof text - 1, f);
    text[len] = '\0';
    fclose(f);
    assert_non_null(strstr(text, "{\"points\": [{\"tau\": 3, \"bo_c\": 20"));
    assert_non_null(strstr(text, "\"n_cases\": 4, \"n_misclassified\": 0, "
                                 "\"bracketed\": true, \"n_unconverged\": 0}"));
    assert_non_null(strstr(text, "\"fit\": {\"exponent\": -3.4"));
    assert_non_null(strstr(text, "\"npoints\": 5}, \"paper_exponent\": -3.4, "
                                 "\"paper_exponent_err\": 0.3, "
                                 "\"theory_exponent\": -4.0}"));
    assert_ok(wr_phase_write_json(jp, p, np, NULL));
    assert_status(wr_phase_write_json(NULL, p, np, NULL), WR_EINVAL);
}

static void test_phase_noisy(void **st)
{
    (void)st;
    const double taus[5] = {3, 4, 5, 6.5, 8};
    const double d[5] = {0.1, -0.2, 0.05, 0.15, -0.1};
    wr_sweep_row rows[20];
    size_t n = synthetic(rows, taus, 5, 5, -4, d);
    wr_phase_point p[5];
    size_t np;
    assert_ok(wr_phase_boundary(rows, n, 0, p, 5, &np));
    wr_phase_fit fit;
    assert_ok(wr_phase_fit_power_law(p, np, &fit));
    /* closed-form ordinary least squares */
    double x[5], y[5], mx = 0, my = 0, sxx = 0, sxy = 0, ssr = 0;
    for (int i = 0; i < 5; i++) {
        x[i] = log(taus[i] - 2);
        y[i] = log(5) - 4 * x[i] + d[i];
        mx += x[i] / 5;
        my += y[i] / 5;
    }
    for (int i = 0; i < 5; i++) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
    }
    double b = sxy / sxx, a = my - b * mx;
    for (int i = 0; i < 5; i++)
        ssr += pow(y[i] - a - b * x[i], 2);
    assert_close(fit.exponent, b, 1e-12, 0);
    assert_close(fit.log_prefactor, a, 1e-12, 1e-12);
    assert_close(fit.exponent_stderr, sqrt(ssr / 3 / sxx), 1e-10, 0);
    assert_close(fit.sumsq, ssr, 1e-10, 0);
    /* two points: exact line, undetermined error */
    assert_ok(wr_phase_fit_power_law(p, 2, &fit));
    assert_int_equal(fit.npoints, 2);
    assert_true(isinf(fit.exponent_stderr));
    assert_status(wr_phase_fit_power_law(p, 1, &fit), WR_EDOMAIN);
    p[1].tau = p[0].tau;
    assert_status(wr_phase_fit_power_law(p, 2, &fit), WR_EDOMAIN);
    p[0].tau = 2;
    p[1].tau = 1.5;
    assert_status(wr_phase_fit_power_law(p, 2, &fit), WR_EDOMAIN);
    assert_status(wr_phase_fit_power_law(p, 2, NULL), WR_EINVAL);
    assert_status(wr_phase_fit_power_law(NULL, 2, &fit), WR_EINVAL);
}

static void test_phase_brackets(void **st)
{
    (void)st;
    /* tau 3: free, rich, free, rich, rich at Bo 1..5 -> split after Bo 1
     * (misclassified 1; the split after Bo 3 ties and the lower wins);
     * tau 4: all free; tau 5: all rich */
    int cls[5] = {0, 1, 0, 1, 1};
    wr_sweep_row rows[11];
    size_t n = 0;
    for (int k = 0; k < 5; k++)
        {
        rows[n] = row(n, 3, 5 - k, cls[4 - k]); /* unsorted input */
        n++;
    }
    rows[n] = row(n, 4, 1, WR_PATTERN_DEFECT_FREE);
    n++;
    rows[n] = row(n, 4, 2, WR_PATTERN_DEFECT_FREE);
    n++;
    rows[n] = row(n, 5, 2, WR_PATTERN_DEFECT_RICH);
    n++;
    rows[n] = row(n, 5, 3, WR_PATTERN_DEFECT_RICH);
    n++;
    rows[n] = row(n, 5, 30, WR_SWEEP_NONE);
    n++;
    rows[n] = row(n, 9, 30, WR_SWEEP_NONE);
    n++; /* no classified case: no point */
    wr_phase_point p[4];
    size_t np;
    assert_ok(wr_phase_boundary(rows, n, 0, p, 4, &np));
    assert_int_equal(np, 3);
    assert_int_equal(p[0].bracketed, 1);
    assert_int_equal(p[0].n_misclassified, 1);
    assert_close(p[0].bo_lo, 1, 0, 0);
    assert_close(p[0].bo_hi, 2, 0, 0);
    assert_close(p[0].bo_c, sqrt(2), 1e-15, 0);
    assert_int_equal(p[1].bracketed, 0);
    assert_close(p[1].bo_lo, 2, 0, 0);
    assert_true(isnan(p[1].bo_hi) && isnan(p[1].bo_c)); /* no value: NaN */
    assert_int_equal(p[2].bracketed, 0);
    assert_int_equal(p[2].n_cases, 2);
    assert_close(p[2].bo_hi, 2, 0, 0);
    wr_phase_fit fit;
    assert_status(wr_phase_fit_power_law(p, np, &fit), WR_EDOMAIN);
    assert_ok(wr_phase_boundary(rows, n, 0, NULL, 0, &np));
    assert_int_equal(np, 3);
    assert_ok(wr_phase_boundary(NULL, 0, 0, NULL, 0, &np));
    assert_int_equal(np, 0);
    assert_status(wr_phase_boundary(rows, n, 0, NULL, 2, &np), WR_EINVAL);
    assert_status(wr_phase_boundary(rows, n, 0, p, 4, NULL), WR_EINVAL);
    assert_status(wr_phase_boundary(rows, n, 4u, p, 4, &np), WR_EINVAL);
    rows[0].bo = 0;
    assert_status(wr_phase_boundary(rows, n, 0, p, 4, &np), WR_EINVAL);
}

/* Unconverged cases are flagged and left out of the boundary unless
 * asked: at tau 3 the converged cases split between Bo 1 and 2; an
 * unconverged defect-rich case at Bo 0.5 and a flat case change nothing by
 * default, and with WR_PHASE_INCLUDE_UNCONVERGED the unconverged one
 * moves the split below 0.5. */
static void test_phase_unconverged(void **st)
{
    (void)st;
    wr_sweep_row rows[5] = {row(0, 3, 1, WR_PATTERN_DEFECT_FREE),
                            row(1, 3, 2, WR_PATTERN_DEFECT_RICH),
                            row(2, 3, 0.5, WR_PATTERN_DEFECT_RICH),
                            row(3, 3, 0.25, WR_PATTERN_DEFECT_FREE),
                            row(4, 3, 8, WR_PATTERN_FLAT)};
    rows[2].status = WR_EMAXITER;
    rows[3].status = WR_EMAXTIME;
    wr_phase_point p[2];
    size_t np;
    assert_ok(wr_phase_boundary(rows, 5, 0, p, 2, &np));
    assert_int_equal(np, 1);
    assert_int_equal(p[0].n_cases, 2);
    assert_int_equal(p[0].n_unconverged, 2);
    assert_close(p[0].bo_c, sqrt(2), 1e-15, 0);
    assert_ok(wr_phase_boundary(rows, 5, WR_PHASE_INCLUDE_UNCONVERGED, p, 2, &np));
    assert_int_equal(p[0].n_cases, 4);
    assert_int_equal(p[0].n_unconverged, 0);
    assert_int_equal(p[0].n_misclassified, 1);
    assert_close(p[0].bo_c, sqrt(0.125), 1e-15, 0);
}


/* Refinement proposals: tau 3 bracketed (1, 4) -> Bo 2, then at ratio 2 <=
 * factor 2 nothing; tau 4 all defect-free up to 2 -> extension 6; tau 5 all
 * rich from 2 -> 2/3; tau 6 only unconverged (left out) -> none; tau 7's
 * bisection (1, 9) -> 3 is already in the table, unconverged -> the
 * lower half's sqrt(3); tau 8 unclassified -> none.
 * Ids first_id + j ntau + i (j: earlier rows of tau i from first_id on);
 * eps = S^2 / Bo. */
static void test_phase_refine(void **st)
{
    (void)st;
    wr_sweep_row rows[9] = {row(0, 3, 1, WR_PATTERN_DEFECT_FREE),
                            row(1, 3, 4, WR_PATTERN_DEFECT_RICH),
                            row(2, 4, 2, WR_PATTERN_DEFECT_FREE),
                            row(3, 5, 2, WR_PATTERN_DEFECT_RICH),
                            row(4, 6, 2, WR_PATTERN_DEFECT_RICH),
                            row(5, 7, 1, WR_PATTERN_DEFECT_FREE),
                            row(6, 7, 9, WR_PATTERN_DEFECT_RICH),
                            row(7, 7, 3, WR_PATTERN_DEFECT_RICH),
                            row(8, 8, 1, WR_SWEEP_NONE)};
    rows[4].status = WR_EMAXITER;
    rows[7].status = WR_EMAXITER;
    const double taus[6] = {3, 4, 5, 6, 7, 8};
    wr_sweep_case c[6];
    size_t nc = 99;
    assert_ok(wr_phase_refine(rows, 9, 0, taus, 6, 1.3, 3, 0.03, 0, 100, c, 6,
                              &nc));
    assert_int_equal(nc, 4);
    assert_int_equal(c[3].id, 104);
    assert_close(c[3].tau, 7, 0, 0);
    assert_close(c[3].bo, sqrt(3), 1e-15, 0);
    assert_int_equal(c[0].id, 100); /* j = 0 for every tau */
    assert_close(c[0].tau, 3, 0, 0);
    assert_close(c[0].bo, 2, 1e-15, 0);
    assert_close(c[0].eps, 9e-4 / 2, 1e-15, 0);
    assert_int_equal(c[1].id, 101);
    assert_close(c[1].tau, 4, 0, 0);
    assert_close(c[1].bo, 6, 1e-15, 0);
    assert_int_equal(c[2].id, 102);
    assert_close(c[2].tau, 5, 0, 0);
    assert_close(c[2].bo, 2.0 / 3, 1e-15, 0);
    /* with unconverged cases: tau 6 extends below 2; tau 7 splits (1, 3)
     * -> sqrt(3) */
    assert_ok(wr_phase_refine(rows, 9, WR_PHASE_INCLUDE_UNCONVERGED, taus, 6,
                              1.3, 3, 0, 1e-5, 7, c, 6, &nc));
    assert_int_equal(nc, 5);
    assert_close(c[3].tau, 6, 0, 0);
    assert_close(c[3].bo, 2.0 / 3, 1e-15, 0);
    assert_close(c[4].bo, sqrt(3), 1e-15, 0);
    assert_close(c[4].eps, 1e-5, 0, 0);
    /* first_id 7: rows 7 (tau 7) and 8 (tau 8) count, so j = 1 at tau 7:
     * id 7 + 1 * 6 + 4 = 17; tau 6 (i = 3, j = 0): 10 */
    assert_int_equal(c[4].id, 17);
    assert_int_equal(c[3].id, 10);
    /* factor 4 >= tau 3's ratio: not refined; count-only query */
    assert_ok(wr_phase_refine(rows, 9, 0, taus, 6, 4, 3, 0.03, 0, 0, NULL, 0,
                              &nc));
    assert_int_equal(nc, 3);
    /* both halves of tau 7 held too: stuck */
    wr_sweep_row more[11];
    memcpy(more, rows, sizeof rows);
    more[9] = row(9, 7, sqrt(3), WR_PATTERN_DEFECT_RICH);
    more[10] = row(10, 7, sqrt(27), WR_PATTERN_DEFECT_RICH);
    more[9].status = more[10].status = WR_EMAXITER;
    assert_ok(wr_phase_refine(more, 11, 0, taus, 6, 1.3, 3, 0.03, 0, 100, c, 6,
                              &nc));
    assert_int_equal(nc, 3);
    /* bad arguments */
    assert_status(wr_phase_refine(rows, 9, 0, taus, 6, 1, 3, 0.03, 0, 0, c, 6,
                                  &nc), WR_EINVAL);
    assert_status(wr_phase_refine(rows, 9, 0, taus, 6, 1.3, NAN, 0.03, 0, 0, c,
                                  6, &nc), WR_EINVAL);
    assert_status(wr_phase_refine(rows, 9, 0, taus, 6, 1.3, 3, 0.03, 1e-4, 0,
                                  c, 6, &nc), WR_EINVAL);
    assert_status(wr_phase_refine(rows, 9, 0, taus, 6, 1.3, 3, 0.03, 0, 0, NULL,
                                  6, &nc), WR_EINVAL);
    assert_status(wr_phase_refine(rows, 9, 8u, taus, 6, 1.3, 3, 0.03, 0, 0, c,
                                  6, &nc), WR_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_table_v1),
        cmocka_unit_test(test_table_malformed),
        cmocka_unit_test(test_phase_exact),
        cmocka_unit_test(test_phase_noisy),
        cmocka_unit_test(test_phase_brackets),
        cmocka_unit_test(test_phase_unconverged),
        cmocka_unit_test(test_phase_refine),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
