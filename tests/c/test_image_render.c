/* Tests of the synthetic photographs of image.h (src/image_render.c) and
 * of the readers added with them (src/image.c):
 * - wr_image_render of zeta = r^2 cos 2 theta = x^2 - y^2 (grad zeta =
 *   (2x, -2y)) on 101 rings over [1, 2]: every pixel of the annulus equals
 *   b (1 + c S / max|S|) with S by hand: hoop -2 r sin 2 theta (max 4),
 *   lamp at angle a 2 (x cos a - y sin a) (max 4), tilt -4 r^2 (max 16),
 *   height r^2 cos 2 theta (max 4); the drop r < 1 is `dark`, r > 2 the
 *   background; the lighting gradient g = 1 + G (u - u_mid) / (N - 1) at
 *   the corners; blur = wr_image_blur of the sharp image; the noise has
 *   the asked rms (65536 pixels: within 2%), zero mean, no correlation
 *   between neighbours, is reproduced by its seed and changed by another;
 *   clipping to [0, 1]; every invalid parameter refused by name;
 * - wr_polar_integrate_theta returns zeta minus its ring mean from
 *   (1/r) d zeta/d theta (spectral: 1e-12), zeroes the mean and the
 *   Nyquist mode;
 * - wr_image_to_polar_mean is the mean of wr_image_to_polar at the shifted
 *   radii, exact on a linear image, and refuses rings reaching r < 0 or
 *   the image's edge;
 * - the round trip of the slope weighting: two families cos 30 theta and
 *   cos 40 theta crossing over on [1, 2] drawn with hoop light: read
 *   straight, the image's carrier is pulled toward 40 by up to 4.6% (the
 *   slope weighs mode k by k; more than 2% asked); integrated, every
 *   ring's carrier is within 1% (0.5% seen, with the default noise and
 *   blur) of the analysis of zeta itself. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NR 101
#define NT 64
#define W 101

static double rad[NR], quad[NR * NT];

static void quad_field(void)
{
    for (size_t i = 0; i < NR; i++) {
        rad[i] = 1 + (double)i / (NR - 1);
        for (size_t j = 0; j < NT; j++)
            quad[i * NT + j] = rad[i] * rad[i] * cos(2 * 2 * M_PI * (double)j / NT);
    }
}

static wr_render_params sharp(void)
{
    wr_render_params p;
    wr_render_params_default(&p);
    p.width = p.height = W;
    p.cx = 50.3;
    p.cy = 49.7;
    p.scale = 20;
    p.gradient = 0;
    p.blur_px = 0;
    p.noise = 0;
    return p;
}

/* Expected S / max|S| at pixel (x, y) of zeta = x^2 - y^2 (units of r). */
static double shade(const wr_render_params *p, double X, double Y)
{
    double rho = hypot(X, Y), th = atan2(Y, X);
    switch (p->light) {
    case WR_LIGHT_HOOP:
        return -2 * rho * sin(2 * th) / 4;
    case WR_LIGHT_LAMP:
        return 2 * (X * cos(p->light_angle) - Y * sin(p->light_angle)) / 4;
    case WR_LIGHT_TILT:
        return -4 * rho * rho / 16;
    default:
        return rho * rho * cos(2 * th) / 4;
    }
}

static void test_shading_by_hand(void **st)
{
    (void)st;
    quad_field();
    double *img = malloc(W * W * sizeof *img);
    assert_non_null(img);
    for (int light = 0; light < 4; light++) {
        wr_render_params p = sharp();
        p.light = (wr_light)light;
        p.light_angle = 0.7;
        assert_ok(wr_image_render(quad, NR, NT, rad, &p, img));
        double worst = 0;
        size_t n_sheet = 0;
        for (size_t y = 0; y < W; y++)
            for (size_t x = 0; x < W; x++) {
                double X = ((double)x - p.cx) / p.scale;
                double Y = ((double)y - p.cy) / p.scale, rho = hypot(X, Y);
                double v = img[y * W + x], want;
                if (rho < 1) {
                    want = p.dark;
                } else if (rho > 2) {
                    want = p.background;
                } else {
                    want = p.background * (1 + p.contrast * shade(&p, X, Y));
                    n_sheet++;
                }
                if (fabs(v - want) > worst)
                    worst = fabs(v - want);
            }
        /* Interpolation error (b c = 0.2 times that of S / max|S|): linear
         * in theta on M = 512 angles (the power of two >= 4 pi 40 px)
         * errs by (2 pi / M)^2 / 8 |S_thth| / max|S|: 1.9e-5 x 4 for hoop
         * and height (mode 2), x 1 for lamp (mode 1), 0 for tilt; linear
         * in r between rings 0.01 apart by 0.01^2 / 8 |S_rr| / max|S|:
         * 0 for hoop and lamp (S ~ r), 6.3e-6 for tilt, 6.3e-6 / 2 for
         * height.  Tolerance: 1.2 times the sum. */
        const double at = pow(2 * M_PI / 512, 2) / 8, ar = 1e-4 / 8;
        const double err[4] = {4 * at, at, 8.0 / 16 * ar, 4 * at + 0.5 * ar};
        double tol = 1.2 * 0.2 * err[light];
        if (worst > tol) {
            print_error("light %s: largest deviation %g > %g\n",
                        wr_light_name(p.light), worst, tol);
            fail();
        }
        assert_true(n_sheet > 2000);
    }
    free(img);
}

static void test_gradient_dark_blur_clip(void **st)
{
    (void)st;
    quad_field();
    double *img = malloc(W * W * sizeof *img), *ref = malloc(W * W * sizeof *ref);
    assert_non_null(img);
    assert_non_null(ref);
    double zero[NR * NT];
    memset(zero, 0, sizeof zero);
    wr_render_params p = sharp();
    p.gradient = 0.6;
    p.gradient_angle = 0.4;
    assert_ok(wr_image_render(zero, NR, NT, rad, &p, img));
    /* flat sheet: b g, drop: dark g; g = 1 + G (u - u_mid) / (W - 1) */
    const double corner[4][2] = {{0, 0}, {W - 1, 0}, {0, W - 1}, {W - 1, W - 1}};
    for (int k = 0; k < 4; k++) {
        double x = corner[k][0], y = corner[k][1];
        double g = 1 + 0.6 * ((x - 50) * cos(0.4) + (y - 50) * sin(0.4)) / (W - 1);
        assert_close(img[(size_t)y * W + (size_t)x], p.background * g, 1e-14, 0);
    }
    double gc = 1 + 0.6 * ((50 - 50) * cos(0.4) + (50 - 50) * sin(0.4)) / (W - 1);
    assert_close(img[50 * W + 50], p.dark * gc, 1e-14, 0);
    /* blur: the sharp image through wr_image_blur */
    p = sharp();
    assert_ok(wr_image_render(quad, NR, NT, rad, &p, ref));
    assert_ok(wr_image_blur(ref, W, W, 1.5, ref));
    p.blur_px = 1.5;
    assert_ok(wr_image_render(quad, NR, NT, rad, &p, img));
    for (size_t q = 0; q < W * W; q++)
        assert_close(img[q], ref[q], 0, 1e-15);
    /* clipping: contrast 1 on background 1 exceeds 1 where S > 0 */
    p = sharp();
    p.contrast = 1;
    p.background = 1;
    assert_ok(wr_image_render(quad, NR, NT, rad, &p, img));
    double mx = 0, mn = 1;
    for (size_t q = 0; q < W * W; q++) {
        mx = fmax(mx, img[q]);
        mn = fmin(mn, img[q]);
    }
    assert_true(mx == 1.0);
    assert_true(mn >= 0);
    free(img);
    free(ref);
}

static void test_noise(void **st)
{
    (void)st;
    const size_t n = 256;
    double r2[2] = {1, 2}, z[2 * NT];
    memset(z, 0, sizeof z);
    wr_render_params p;
    wr_render_params_default(&p);
    p.width = p.height = n;
    p.cx = p.cy = -1e4; /* the whole image beyond the field: background */
    p.scale = 1;
    p.gradient = 0;
    p.blur_px = 0;
    p.noise = 0.01;
    double *a = malloc(n * n * sizeof *a), *b = malloc(n * n * sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    assert_ok(wr_image_render(z, 2, NT, r2, &p, a));
    double s1 = 0, s2 = 0, c1 = 0;
    for (size_t q = 0; q < n * n; q++) {
        double e = a[q] - p.background;
        s1 += e;
        s2 += e * e;
        if (q % n + 1 < n)
            c1 += e * (a[q + 1] - p.background);
    }
    double N = (double)(n * n), rms = sqrt(s2 / N);
    assert_close(rms, 0.01, 0.02, 0);            /* sigma/sqrt(2N) = 0.28% */
    assert_true(fabs(s1 / N) < 4 * 0.01 / sqrt(N));
    assert_true(fabs(c1 / s2) < 0.02);           /* 1/sqrt(N) = 0.004 */
    assert_ok(wr_image_render(z, 2, NT, r2, &p, b));
    assert_memory_equal(a, b, n * n * sizeof *a);
    p.seed = 2;
    assert_ok(wr_image_render(z, 2, NT, r2, &p, b));
    size_t same = 0;
    for (size_t q = 0; q < n * n; q++)
        same += a[q] == b[q];
    assert_true(same < n * n / 100);
    free(a);
    free(b);
}

static void expect_einval(const double *z, size_t nr, size_t nt,
                          const double *r, const wr_render_params *p,
                          double *img, const char *needle)
{
    wr_status s = wr_image_render(z, nr, nt, r, p, img);
    if (s != WR_EINVAL || !strstr(wr_last_error(), needle)) {
        print_error("status %d, message '%s', expected '%s'\n", (int)s,
                    wr_last_error(), needle);
        fail();
    }
}

static void test_validation(void **st)
{
    (void)st;
    quad_field();
    double *img = malloc(W * W * sizeof *img);
    assert_non_null(img);
    wr_render_params p = sharp(), q;
    assert_status(wr_image_render(NULL, NR, NT, rad, &p, img), WR_EINVAL);
    assert_status(wr_image_render(quad, NR, NT, NULL, &p, img), WR_EINVAL);
    assert_status(wr_image_render(quad, NR, NT, rad, NULL, img), WR_EINVAL);
    assert_status(wr_image_render(quad, NR, NT, rad, &p, NULL), WR_EINVAL);
#define BADP(field, val, needle)                               \
    do {                                                       \
        q = p;                                                 \
        q.field = val;                                         \
        expect_einval(quad, NR, NT, rad, &q, img, needle);     \
    } while (0)
    BADP(width, 1, "image size 1 x 101");
    BADP(height, (size_t)1 << 29, "2^28 pixels");
    BADP(cx, NAN, "cx");
    BADP(cy, INFINITY, "cy");
    BADP(scale, 0, "scale = 0");
    BADP(scale, 2e6, "scale = 2e+06");
    BADP(light, (wr_light)4, "light = 4");
    BADP(light_angle, NAN, "light_angle");
    BADP(gradient_angle, NAN, "gradient_angle");
    BADP(contrast, 1.5, "contrast = 1.5");
    BADP(contrast, -0.1, "contrast = -0.1");
    BADP(background, 0, "background = 0");
    BADP(dark, 2, "dark = 2");
    BADP(gradient, 1.2, "gradient = 1.2");
    BADP(blur_px, -1, "blur_px = -1");
    BADP(noise, NAN, "noise = nan");
#undef BADP
    expect_einval(quad, 1, NT, rad, &p, img, "need nr >= 2");
    expect_einval(quad, NR, 3, rad, &p, img, "4 <= ntheta");
    double r2[NR];
    memcpy(r2, rad, sizeof r2);
    r2[7] = r2[6];
    expect_einval(quad, NR, NT, r2, &p, img, "r[7]");
    r2[7] = rad[7];
    r2[0] = 0;
    expect_einval(quad, NR, NT, r2, &p, img, "r[0] = 0");
    double save = quad[5 * NT + 9];
    quad[5 * NT + 9] = NAN;
    expect_einval(quad, NR, NT, rad, &p, img, "zeta[5][9]");
    quad[5 * NT + 9] = save;
    /* the memory budget is checked before the rings are resampled */
    wr_set_memory_limit(1000);
    assert_status(wr_image_render(quad, NR, NT, rad, &p, img), WR_ENOMEM);
    wr_set_memory_limit(0);
    free(img);
}

static void test_integrate(void **st)
{
    (void)st;
    enum { nr = 5, nt = 96 };
    double r[nr], z[nr * nt], s[nr * nt], out[nr * nt];
    for (size_t i = 0; i < nr; i++) {
        r[i] = 0.5 + 0.7 * (double)i;
        for (size_t j = 0; j < nt; j++) {
            double th = 2 * M_PI * (double)j / nt;
            /* zeta = 3 + a cos(7 th + i) + b sin(30 th); slope (1/r) dzeta/dth */
            double a = 1 + (double)i, b = 0.3;
            z[i * nt + j] = 3 + a * cos(7 * th + (double)i) + b * sin(30 * th);
            s[i * nt + j] = (-7 * a * sin(7 * th + (double)i) +
                             30 * b * cos(30 * th)) / r[i];
        }
    }
    assert_ok(wr_polar_integrate_theta(s, nr, nt, r, out));
    for (size_t q = 0; q < nr * nt; q++)
        assert_close(out[q], z[q] - 3, 0, 1e-12);
    /* in place; a constant and the Nyquist mode (-1)^j give 0 */
    for (size_t j = 0; j < nt; j++)
        s[j] = 2 + (j % 2 ? -1.0 : 1.0);
    assert_ok(wr_polar_integrate_theta(s, 1, nt, r, s));
    for (size_t j = 0; j < nt; j++)
        assert_close(s[j], 0, 0, 1e-13);
    assert_status(wr_polar_integrate_theta(NULL, nr, nt, r, out), WR_EINVAL);
    assert_status(wr_polar_integrate_theta(z, 0, nt, r, out), WR_EINVAL);
    assert_status(wr_polar_integrate_theta(z, nr, 2, r, out), WR_EINVAL);
    r[2] = -1;
    assert_status(wr_polar_integrate_theta(z, nr, nt, r, out), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "r[2] = -1"));
}

static void test_polar_mean(void **st)
{
    (void)st;
    enum { w = 60, h = 50, nt = 32 };
    double img[w * h], rr[3] = {6, 10.5, 14};
    for (size_t y = 0; y < h; y++)
        for (size_t x = 0; x < w; x++)
            img[y * w + x] = 0.2 + 0.01 * (double)x - 0.007 * (double)y +
                             0.1 * sin(0.9 * (double)x * (double)y);
    double a[3 * nt], b[3 * nt], acc[3 * nt];
    assert_ok(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, rr, 3, nt, 3.7, a));
    memset(acc, 0, sizeof acc);
    for (int t = -3; t <= 3; t++) {
        double rs[3] = {rr[0] + t, rr[1] + t, rr[2] + t};
        assert_ok(wr_image_to_polar(img, w, h, 30.2, 24.9, rs, 3, nt, b));
        for (size_t q = 0; q < 3 * nt; q++)
            acc[q] += b[q] / 7;
    }
    for (size_t q = 0; q < 3 * nt; q++)
        assert_close(a[q], acc[q], 1e-13, 1e-15);
    /* half_px 0 is wr_image_to_polar; a linear image's mean is its centre */
    assert_ok(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, rr, 3, nt, 0, a));
    assert_ok(wr_image_to_polar(img, w, h, 30.2, 24.9, rr, 3, nt, b));
    assert_memory_equal(a, b, sizeof a);
    for (size_t q = 0; q < w * h; q++)
        img[q] = 0.2 + 0.01 * (double)(q % w) - 0.007 * (double)(q / w);
    assert_ok(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, rr, 3, nt, 5, a));
    assert_ok(wr_image_to_polar(img, w, h, 30.2, 24.9, rr, 3, nt, b));
    for (size_t q = 0; q < 3 * nt; q++)
        assert_close(a[q], b[q], 0, 1e-14);
    assert_status(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, rr, 3, nt, 7, a),
                  WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "reaches below r = 0"));
    double far[3] = {6.5, 10.5, 20};
    assert_status(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, far, 3, nt, 6, a),
                  WR_EDOMAIN);
    assert_non_null(strstr(wr_last_error(), "ring r_px[2] = 20 averaged out to 25 px"));
    assert_status(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, rr, 3, nt, -1, a),
                  WR_EINVAL);
    assert_status(wr_image_to_polar_mean(img, w, h, 30.2, 24.9, rr, 3, nt, NAN, a),
                  WR_EINVAL);
}

/* Two families: zeta = (1 - u) cos 30 th + u cos 40 th, u rising from 0 to
 * 1 over [1, 2]. */
static void test_slope_weighting_round_trip(void **st)
{
    (void)st;
    enum { nr = 41, nt = 512, npx = 420 };
    static double z[nr * nt], rr[nr];
    for (size_t i = 0; i < nr; i++) {
        rr[i] = 1 + (double)i / (nr - 1);
        double u = 0.5 * (1 + tanh(4 * (rr[i] - 1.5)));
        for (size_t j = 0; j < nt; j++) {
            double th = 2 * M_PI * (double)j / nt;
            z[i * nt + j] = (1 - u) * cos(30 * th) + u * cos(40 * th);
        }
    }
    wr_render_params p;
    wr_render_params_default(&p);
    p.width = p.height = npx;
    p.cx = p.cy = 209.5;
    p.scale = 100;
    double *img = malloc(npx * npx * sizeof *img);
    assert_non_null(img);
    assert_ok(wr_image_render(z, nr, nt, rr, &p, img));
    assert_ok(wr_image_subtract_background(img, npx, npx, 12, img));
    /* the run's rings, clear of the drop's edge and the image's */
    enum { ni = 31 };
    double rpx[ni], ru[ni];
    for (size_t i = 0; i < ni; i++) {
        ru[i] = 1.1 + 0.03 * (double)i;
        rpx[i] = 100 * ru[i];
    }
    static double pol[ni * 1024], zz[ni * 1024];
    assert_ok(wr_image_to_polar_mean(img, npx, npx, 209.5, 209.5, rpx, ni, 1024,
                                     2, pol));
    for (size_t i = 0; i < ni; i++) {
        double u = 0.5 * (1 + tanh(4 * (ru[i] - 1.5)));
        for (size_t j = 0; j < 1024; j++) {
            double th = 2 * M_PI * (double)j / 1024;
            zz[i * 1024 + j] = (1 - u) * cos(30 * th) + u * cos(40 * th);
        }
    }
    wr_analysis *a;
    assert_ok(wr_analysis_create(ni, 1024, ru, NULL, &a));
    double m_acf[ni], m_dom[ni], mz[ni], ms[ni], mi[ni];
    assert_ok(wr_analysis_wrinkle_number(a, zz, m_acf, m_dom, mz));
    assert_ok(wr_analysis_wrinkle_number(a, pol, m_acf, m_dom, ms));
    assert_ok(wr_polar_integrate_theta(pol, ni, 1024, rpx, pol));
    assert_ok(wr_analysis_wrinkle_number(a, pol, m_acf, m_dom, mi));
    wr_analysis_destroy(a);
    double worst_slope = 0, worst_int = 0;
    for (size_t i = 0; i < ni; i++) {
        assert_true(isfinite(mz[i]) && isfinite(mi[i]));
        assert_close(mi[i], mz[i], 0.01, 0); /* 0.5% seen: noise, blur */
        worst_slope = fmax(worst_slope, ms[i] / mz[i] - 1);
        worst_int = fmax(worst_int, fabs(mi[i] / mz[i] - 1));
    }
    print_message("two families read straight: carrier up to %.1f%% high; "
                  "integrated: within %.2f%%\n", 100 * worst_slope,
                  100 * worst_int);
    /* equal parts at r = 1.5: slope weights 30 : 40 pull the carrier up
     * (by 4.6% at r = 1.49) */
    assert_true(worst_slope > 0.02);
    free(img);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shading_by_hand),
        cmocka_unit_test(test_gradient_dark_blur_clip),
        cmocka_unit_test(test_noise),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_integrate),
        cmocka_unit_test(test_polar_mean),
        cmocka_unit_test(test_slope_weighting_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
