/* Tests of `wrinkle sweep` (cli/sweep_main.c) and of the MPI driver
 * bin/wrinkle-sweep-mpi when Open MPI is present: with --synthetic A,B
 * (defect-rich iff Bo > A (tau-2)^B) the phase boundary is known exactly
 * (geometric means of the grid neighbours of A (tau-2)^B); an interrupted
 * sweep (--max-cases) resumes to the identical table; `mpirun -n 2` gives
 * byte-identical results.csv and phase.json to the serial run, also when
 * an MPI run is interrupted and resumed serially; --refine bisects each
 * bracket to the asked ratio (and resumes, and agrees under MPI);
 * --bonds-follow scales the grid per tau; a table of another sweep and bad
 * usage are rejected. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

static char dir[] = "/tmp/wr_cli_sweep_XXXXXX";
static char out[1 << 16];
static char tool[512], mpitool[600];

#define GRID "--taus 3,4,5,6 --bonds 0.1,0.3,1,3,10,30 --sqrt-bo-eps 0.01 " \
             "--synthetic 20,-3.4"

static int run(const char *prog, const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s %s 2>&1", prog, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int sweep(const char *sub, const char *extra)
{
    char a[1024];
    snprintf(a, sizeof a, "sweep " GRID " --out %s/%s %s", dir, sub, extra);
    return run(tool, a);
}

static char *slurp(const char *sub, const char *name)
{
    static char buf[2][1 << 15];
    static int k;
    char p[512];
    snprintf(p, sizeof p, "%s/%s/%s", dir, sub, name);
    FILE *f = fopen(p, "r");
    if (!f)
        return NULL;
    char *b = buf[k++ & 1];
    size_t n = fread(b, 1, sizeof buf[0] - 1, f);
    b[n] = '\0';
    fclose(f);
    return b;
}

static void assert_same(const char *a, const char *b)
{
    const char *names[2] = {"results.csv", "phase.json"};
    for (int i = 0; i < 2; i++) {
        char *x = slurp(a, names[i]);
        assert_non_null(x);
        char *y = slurp(b, names[i]);
        assert_non_null(y);
        assert_string_equal(x, y);
    }
}

static int setup(void **st)
{
    (void)st;
    if (!mkdtemp(dir))
        return -1;
    const char *t = getenv("WRINKLE_TOOL");
    snprintf(tool, sizeof tool, "%s", t ? t : "bin/wrinkle");
    snprintf(mpitool, sizeof mpitool, "%s-sweep-mpi", tool);
    return 0;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_serial(void **st)
{
    (void)st;
    assert_int_equal(sweep("a", ""), 0);
    assert_non_null(strstr(out, "cases: 24 finished of 24"));
    /* 20 (tau-2)^-3.4 = 20, 1.89, 0.48, 0.18: brackets (10,30), (1,3),
     * (0.3,1), (0.1,0.3) */
    assert_non_null(strstr(out, "3      17.3205           10           30"));
    assert_non_null(strstr(out, "6     0.173205          0.1          0.3"));
    assert_non_null(strstr(out, "b = -3.2671 +- 0.1083 (4 points)"));
    char *csv = slurp("a", "results.csv");
    assert_non_null(csv);
    assert_non_null(strstr(csv, "\n23,6,30,3.3333333333333333e-06,converged,yes,0,defect-rich,"));
    char *js = slurp("a", "phase.json");
    assert_non_null(strstr(js, "\"bo_c\": 17.320508075688775"));
    assert_non_null(strstr(js, "\"paper_exponent\": -3.4"));
    /* rerun: nothing to do, same files */
    assert_int_equal(sweep("a", "--json"), 0);
    assert_non_null(strstr(out, "{\"cases\": 24, \"finished\": 24, \"exponent\": -3.267"));
}

static void test_resume(void **st)
{
    (void)st;
    assert_int_equal(sweep("b", "--max-cases 5"), 0);
    assert_non_null(strstr(out, "cases: 5 finished of 24"));
    assert_int_equal(sweep("b", "--max-cases 7"), 0);
    assert_non_null(strstr(out, "cases: 12 finished of 24"));
    assert_int_equal(sweep("b", ""), 0);
    assert_same("a", "b");
    /* the same directory with another grid is refused */
    char a[1024];
    snprintf(a, sizeof a, "sweep --taus 3,4 --bonds 1,2 --sqrt-bo-eps 0.01 "
             "--synthetic 20,-3.4 --out %s/b", dir);
    assert_int_equal(run(tool, a), 1);
    assert_non_null(strstr(out, "another sweep"));
}

static void test_usage(void **st)
{
    (void)st;
    assert_int_equal(run(tool, "sweep --taus 3 --bonds 1 --out x"), 2);
    assert_non_null(strstr(out, "exactly one of"));
    assert_int_equal(run(tool, "sweep --taus 3 --bonds 1 --eps 1e-4 "
                               "--sqrt-bo-eps 0.01 --out x"), 2);
    assert_int_equal(run(tool, "sweep --bonds 1 --eps 1e-4 --out x"), 2);
    assert_int_equal(run(tool, "sweep --taus 3,3 --bonds 1 --eps 1e-4 --out x"), 2);
    assert_non_null(strstr(out, "repeats"));
    assert_int_equal(run(tool, "sweep --taus 3 --bonds 1 --eps 1e-4 --out x "
                               "--synthetic 1"), 2);
    assert_int_equal(run(tool, "sweep --taus 3 --bonds 1 --eps 1e-4 --out x "
                               "--max-cases 0"), 2);
    assert_int_equal(run(tool, "sweep --taus 3 --bogus 1"), 2);
    assert_int_equal(run(tool, "sweep --taus"), 2);
    assert_int_equal(run(tool, "sweep --help"), 0);
    assert_non_null(strstr(out, "usage: wrinkle sweep"));
    char a[1024];
    /* --out is checked before any case runs: usage error */
    snprintf(a, sizeof a, "sweep " GRID " --out %s/nodir/sub", dir);
    assert_int_equal(run(tool, a), 2);
    assert_non_null(strstr(out, "cannot write in directory"));
}

static int have_mpi(void)
{
    return access(mpitool, X_OK) == 0 && system("command -v mpirun >/dev/null") == 0;
}

static int mpirun2(const char *sub, const char *extra)
{
    char mp[1200], a[1024];
    snprintf(mp, sizeof mp, "OMPI_ALLOW_RUN_AS_ROOT=1 "
             "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 "
             "mpirun -n 2 --oversubscribe %s", mpitool);
    snprintf(a, sizeof a, GRID " --out %s/%s %s", dir, sub, extra);
    return run(mp, a);
}

static void test_mpi(void **st)
{
    (void)st;
    if (!have_mpi()) {
        print_message("test_mpi: %s or mpirun missing: skipped\n", mpitool);
        skip();
    }
    assert_int_equal(mpirun2("m", ""), 0);
    assert_non_null(strstr(out, "cases: 24 finished of 24"));
    assert_same("a", "m");
    /* interrupted under MPI, resumed serially */
    assert_int_equal(mpirun2("n", "--max-cases 9"), 0);
    assert_non_null(strstr(out, "cases: 9 finished of 24"));
    assert_int_equal(sweep("n", ""), 0);
    assert_same("a", "n");
}

/* Real relax cases (tiny grids, few steps): serial and mpirun -n 2 give
 * identical tables.  Skipped in a build without the relaxer. */
static void test_mpi_relax(void **st)
{
    (void)st;
    assert_int_equal(run(tool, "sweep --help"), 0);
    if (!strstr(out, "relax options (as for wrinkle relax)")) {
        print_message("test_mpi_relax: no relaxer in this build: skipped\n");
        skip();
    }
    if (!have_mpi()) {
        print_message("test_mpi_relax: %s or mpirun missing: skipped\n", mpitool);
        skip();
    }
    const char *g = "--taus 3,4,5 --bonds 0.3,1,3,10 --sqrt-bo-eps 0.03 "
                    "--nr 16 --ntheta 64 --max-steps 300 --rout 6";
    char a[1024], mp[1200];
    snprintf(a, sizeof a, "sweep %s --out %s/rs", g, dir);
    assert_int_equal(run(tool, a), 0);
    assert_non_null(strstr(out, "cases: 12 finished of 12"));
    snprintf(mp, sizeof mp, "OMPI_ALLOW_RUN_AS_ROOT=1 "
             "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 "
             "mpirun -n 2 --oversubscribe %s", mpitool);
    snprintf(a, sizeof a, "%s --out %s/rm", g, dir);
    assert_int_equal(run(mp, a), 0);
    assert_same("rs", "rm");
    char *csv = slurp("rs", "results.csv");
    assert_non_null(strstr(csv, "\n11,5,10,"));
    /* per-case stop: 300 steps are below the default energy window, so no
     * case converges (--converge both); each row ends with its stop and
     * its protocol (seed: no --protocol) */
    assert_non_null(strstr(csv, ",force_inf,stop,protocol\n"));
    assert_null(strstr(csv, ",converged,yes,"));
    assert_non_null(strstr(csv, ",steps,seed\n11,5,10,"));
}


/* --refine 1.3: each bracket bisected in log Bo down to a ratio <= 1.3, and
 * the all-one-class tau 3 (Bo_c = 20 above the grid's 10) extended by 3 until
 * bracketed; the brackets contain the exact 20 (tau-2)^-3.4.  Interrupted
 * (--max-cases) and resumed, and under mpirun -n 2, the tables are
 * identical. */
static void test_refine(void **st)
{
    (void)st;
    const char *g = "sweep --taus 3,4,6 --bonds 0.1,1,10 --sqrt-bo-eps 0.03 "
                    "--synthetic 20,-3.4 --refine 1.3";
    char a[1024];
    snprintf(a, sizeof a, "%s --out %s/ra", g, dir);
    assert_int_equal(run(tool, a), 0);
    assert_non_null(strstr(out, "on the grid"));
    char *js = slurp("ra", "phase.json");
    assert_non_null(js);
    const double taus[3] = {3, 4, 6};
    const char *p = js;
    for (int i = 0; i < 3; i++) {
        p = strstr(p, "\"bo_lo\": ");
        assert_non_null(p);
        double lo = atof(p + 9);
        p = strstr(p, "\"bo_hi\": ");
        assert_non_null(p);
        double hi = atof(p + 9);
        double bc = 20 * pow(taus[i] - 2, -3.4);
        assert_true(lo < bc && bc < hi);
        assert_true(hi / lo <= 1.3);
    }
    for (int k = 0; k < 6; k++) {
        snprintf(a, sizeof a, "%s --out %s/rb --max-cases 4", g, dir);
        assert_int_equal(run(tool, a), 0);
    }
    char *x = slurp("ra", "results.csv"), *y = slurp("rb", "results.csv");
    assert_non_null(x);
    assert_non_null(y);
    assert_string_equal(x, y);
    if (!have_mpi())
        return;
    char mp[1400];
    snprintf(mp, sizeof mp, "OMPI_ALLOW_RUN_AS_ROOT=1 "
             "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 "
             "mpirun -n 2 --oversubscribe %s %s --out %s/rr", mpitool, g + 6, dir);
    int rc = run(mp, "");
    if (rc)
        print_message("%s\n", out);
    assert_int_equal(rc, 0);
    assert_same("ra", "rr");
    /* --bonds-follow 20,-3.4: the grid is 0.5, 2 times the boundary, so each
     * tau is bracketed by the grid: Bo of case 1 (tau 3) is 2 * 20 = 40 */
    snprintf(a, sizeof a, "sweep --taus 3,4 --bonds 0.5,2 --bonds-follow 20,-3.4 "
             "--sqrt-bo-eps 0.03 --synthetic 20,-3.4 --out %s/rf", dir);
    assert_int_equal(run(tool, a), 0);
    assert_non_null(strstr(out, "3           20           10           40"));
    char *f = slurp("rf", "results.csv");
    assert_non_null(strstr(f, "\n1,3,40,2.2499999999999998e-05,converged"));
    assert_int_equal(run(tool, "sweep --taus 2,3 --bonds 1 --bonds-follow 1,1 "
                               "--eps 1e-3 --out x"), 2);
    assert_non_null(strstr(out, "needs every tau > 2"));
    assert_int_equal(run(tool, "sweep --taus 3 --bonds 1 --bonds-follow 0,1 "
                               "--eps 1e-3 --out x"), 2);
    assert_int_equal(run(tool, "sweep --taus 3 --bonds 1 --eps 1e-4 --out x "
                               "--refine 1"), 2);
    assert_non_null(strstr(out, "--refine must be"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_serial),
        cmocka_unit_test(test_resume),
        cmocka_unit_test(test_usage),
        cmocka_unit_test(test_mpi),
        cmocka_unit_test(test_mpi_relax),
        cmocka_unit_test(test_refine),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
