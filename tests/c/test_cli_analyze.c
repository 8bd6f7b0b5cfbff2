/* Tests of `wrinkle analyze` and `wrinkle analyze-image` (cli/cmd_analyze*.c)
 * run as a subprocess ($WRINKLE_TOOL, set by make check): JSON keys and
 * values on a synthetic dislocation field (one +1 defect at r = 1.512,
 * theta = 1; m 30 -> 31), a relax-style output directory, radii from a
 * file, the image path on a rendered PGM, and the exit codes of bad usage
 * (2) and bad input (1). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NR 41
#define NT 512

static char dir[] = "/tmp/wr_cli_an_XXXXXX";
static char out[1 << 16];

static int run(const char *args)
{
    const char *tool = getenv("WRINKLE_TOOL");
    if (!tool)
        tool = "bin/wrinkle";
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s %s 2>&1", tool, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int setup(void **st)
{
    (void)st;
    if (!mkdtemp(dir))
        return -1;
    double *f = malloc(NR * NT * sizeof *f), r[NR];
    double complex z0 = 1.512 * cexp(I * 1.0);
    for (int i = 0; i < NR; i++) {
        r[i] = 1.0 + i / 40.0;
        for (int j = 0; j < NT; j++) {
            double th = 2 * M_PI * j / NT;
            double complex z = r[i] * cexp(I * th);
            f[i * NT + j] = tanh(cabs(z - z0) / 0.05) * cos(30 * th + carg(z - z0));
        }
    }
    char p[256];
    size_t sh[2] = {NR, NT}, sr[2] = {NR, 1};
    snprintf(p, sizeof p, "%s/zeta.npy", dir);
    if (wr_npy_write(p, WR_DTYPE_FLOAT64, 2, sh, f))
        return -1;
    snprintf(p, sizeof p, "%s/radii.npy", dir);
    if (wr_npy_write(p, WR_DTYPE_FLOAT64, 1, sr, r))
        return -1;
    free(f);
    return 0;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_analyze_dir(void **st)
{
    (void)st;
    char a[512];
    snprintf(a, sizeof a, "analyze %s --json", dir);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "{\"class\": \"defect-free\", \"wrinkled_rings\": 41, "
                                "\"m_of_r\": [[1, 30.0"));
    /* the core: node of least |Psi| of its unresolved region */
    assert_non_null(strstr(out, "\"defects\": 1, \"net_charge\": 1, \"open_regions\": 0, "
                                "\"buffer_defects\": 0, "
                                "\"defect_positions\": [[1.5249999999999999, 1.006"));
    assert_non_null(strstr(out, "\"dm\": 1, "));
    /* unmodulated rings have no buffer: null, never m; 0 buffers */
    assert_non_null(strstr(out, "\"ell_par_over_lambda\": [[1, null], "));
    assert_non_null(strstr(out, "\"zone_width_over_lambda\": [[1, null], "));
    assert_non_null(strstr(out, "\"halfheight_width_over_lambda\": [[1, null], "));
    assert_non_null(strstr(out, "\"n_buffers\": [[1, 0], "));
    assert_non_null(strstr(out, "\"L_measured\": 2, \"L_fit\": null"));
    assert_non_null(strstr(out, "\"fourier\": [{\"r\": 1, \"k1\": null, "
                                "\"k2\": null, \"ell_par_over_lambda\": null}"));
    /* a lower threshold makes the same field defect-rich */
    snprintf(a, sizeof a, "analyze %s --json --threshold 0.03", dir);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "\"class\": \"defect-rich\""));
    /* window of a directory */
    snprintf(a, sizeof a, "analyze %s --rmin 1.7 --rmax 2", dir);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "resolved defects: 0"));
    assert_non_null(strstr(out, "m inner 30.99 -> outer 31.00 (dm = 0)"));
    snprintf(a, sizeof a, "analyze %s --rmin 3 --rmax 4", dir);
    assert_int_equal(run(a), 1);
    assert_non_null(strstr(out, "no ring"));
}

static void test_analyze_npy(void **st)
{
    (void)st;
    char a[512];
    snprintf(a, sizeof a, "analyze %s/zeta.npy --rmin 1 --rmax 2", dir);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "resolved defects: 1 (net charge 1)"));
    assert_non_null(strstr(out, "r = 1.525  theta = 1.006291  sign = +1"));
    assert_non_null(strstr(out, "class: defect-free"));
    snprintf(a, sizeof a, "analyze %s/zeta.npy --radii %s/radii.npy --json", dir, dir);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "\"defects\": 1"));
    snprintf(a, sizeof a, "analyze %s/zeta.npy", dir);
    assert_int_equal(run(a), 2);
    assert_non_null(strstr(out, "radii are needed"));
    snprintf(a, sizeof a, "analyze %s/zeta.npy --rmin 1", dir);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze %s/zeta.npy --rmin 2 --rmax 1", dir);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze %s/zeta.npy --rmin 1 --rmax 2 --radii x.npy", dir);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze %s/zeta.npy --radii %s/zeta.npy", dir, dir);
    assert_int_equal(run(a), 1);
    assert_non_null(strstr(out, "must be 1-D"));
    snprintf(a, sizeof a, "analyze %s/radii.npy --rmin 1 --rmax 2", dir);
    assert_int_equal(run(a), 1);
    assert_non_null(strstr(out, "must be 2-D"));
    assert_int_equal(run("analyze /nonexistent.npy --rmin 1 --rmax 2"), 1);
    assert_int_equal(run("analyze"), 2);
    assert_int_equal(run("analyze a b"), 2);
    assert_int_equal(run("analyze a --bogus 1"), 2);
    assert_int_equal(run("analyze a --kmin 0"), 2);
    assert_int_equal(run("analyze --help"), 0);
    assert_non_null(strstr(out, "usage: wrinkle analyze PATH"));
}

/* "No value": JSON null and CSV nan, on a flat field (noise 1e-4 only)
 * and on the unmodulated dislocation field. */
static void test_no_value_formats(void **st)
{
    (void)st;
    double *f = malloc(NR * NT * sizeof *f);
    unsigned long long x = 12345;
    for (int q = 0; q < NR * NT; q++) {
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        f[q] = 1e-4 * ((double)(x % 2000001) / 1e6 - 1.0);
    }
    char p[256], a[600];
    size_t sh[2] = {NR, NT};
    snprintf(p, sizeof p, "%s/flat.npy", dir);
    assert_ok(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, sh, f));
    free(f);
    snprintf(a, sizeof a, "analyze %s --rmin 1 --rmax 2 --json", p);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "{\"class\": \"flat\", \"wrinkled_rings\": 0, "
                                "\"m_of_r\": [], "));
    assert_non_null(strstr(out, "\"m_inner\": null, \"m_outer\": null, \"dm\": null, "
                                "\"defects_per_wrinkle\": null, \"ell_par_over_lambda\": [], "
                                "\"zone_width_over_lambda\": [], "
                                "\"halfheight_width_over_lambda\": [], \"n_buffers\": [], "
                                "\"L_measured\": null, "
                                "\"L_fit\": null, \"fourier\": []}"));
    snprintf(a, sizeof a, "analyze %s --rmin 1 --rmax 2", p);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "class: flat"));
    assert_non_null(strstr(out, "L_measured  -, L_fit -"));
    snprintf(a, sizeof a, "analyze %s --rmin 1 --rmax 2 --csv", p);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "r,wrinkled,amplitude,m_acf,m_dom,m_carrier,k1,k2,"
                                "ell_fft,ell_par_over_lambda,zone_width_over_lambda,"
                                "halfheight_width_over_lambda,n_buffers\n1,0,"));
    assert_non_null(strstr(out, ",nan,nan,nan,nan,nan,nan,nan,nan,nan,0\n"));
    assert_null(strstr(out, ",0,0,"));
    snprintf(a, sizeof a, "analyze %s --csv", dir);
    assert_int_equal(run(a), 0);
    /* wrinkled ring, no second peak, no zone: m given, the rest nan */
    assert_non_null(strstr(out, "\n1,1,"));
    assert_non_null(strstr(out, ",30,30.0000"));
    assert_non_null(strstr(out, ",nan,nan,nan,nan,nan,nan,0\n"));
    snprintf(a, sizeof a, "analyze %s --csv --json", dir);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze %s --sheet 30,3e-5,1000 --json", p);
    assert_int_equal(run(a), 2); /* .npy without radii */
    snprintf(a, sizeof a, "analyze %s --rmin 1 --rmax 2 --sheet 30,3e-5 --json", p);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze %s --rmin 1 --rmax 2 --sheet 30,3e-5,1000 --json", p);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "\"class\": \"flat\""));
}

static void test_analyze_image(void **st)
{
    (void)st;
    enum { W = 300, H = 280 };
    double *img = malloc(W * H * sizeof *img);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double th = atan2(y - 140.0, x - 150.0);
            img[y * W + x] = 0.3 + 0.2 * x / W + 0.3 * cos(40 * th);
        }
    char p[256], a[768];
    snprintf(p, sizeof p, "%s/img.pgm", dir);
    assert_ok(wr_pgm_write(p, W, H, 255, img));
    free(img);
    snprintf(a, sizeof a, "analyze-image %s --center 150,140 --rin 40 --rout 120 --json", p);
    assert_int_equal(run(a), 0);
    assert_non_null(strstr(out, "\"m_of_r\": [[40, 40.0"));
    assert_non_null(strstr(out, "\"defects\": 0"));
    assert_non_null(strstr(out, "\"class\": \"defect-free\""));
    snprintf(a, sizeof a, "analyze-image %s --center 150,140 --rin 40 --rout 200", p);
    assert_int_equal(run(a), 1);
    assert_non_null(strstr(out, "leaves the 300 x 280 image"));
    snprintf(a, sizeof a, "analyze-image %s --center 150 --rin 40 --rout 100", p);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze-image %s --rin 40 --rout 100", p);
    assert_int_equal(run(a), 2);
    snprintf(a, sizeof a, "analyze-image %s --center 150,140 --rin 40 --rout 40", p);
    assert_int_equal(run(a), 2);
    FILE *fp = fopen(p, "wb");
    fputs("P5\n3 3\n255\nab", fp);
    fclose(fp);
    snprintf(a, sizeof a, "analyze-image %s --center 1,1 --rin 0 --rout 2", p);
    assert_int_equal(run(a), 1);
    assert_non_null(strstr(out, "truncated"));
    assert_int_equal(run("analyze-image --help"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_analyze_dir),
        cmocka_unit_test(test_analyze_npy),
        cmocka_unit_test(test_analyze_image),
        cmocka_unit_test(test_no_value_formats),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
