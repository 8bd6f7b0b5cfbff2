/* Tests of image.h: strict PGM parsing (every malformed header rejected
 * with WR_EFORMAT and a specific message), 8/16-bit P5 and P2 round trips,
 * Gaussian background subtraction (constant and linear images are removed
 * exactly away from the edges), polar resampling (bilinear is exact on
 * linear images), and the image round trip of the issue: a synthetic
 * dislocation pattern with a lighting gradient rendered to a Cartesian PGM,
 * read back, background-subtracted, resampled about its centre and
 * analysed, recovers m(r) within +-1.  Also: a header that declares more
 * pixel data than the file holds is refused with both byte counts, even
 * when only the header is asked for (run from the repository root: the
 * regression input is tests/fuzz/corpus/pgm/declared_too_large.pgm). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void expect_bad(const char *buf, size_t len, const char *needle)
{
    wr_pgm_info in;
    double d[64];
    wr_status s = wr_pgm_decode(buf, len, &in, d, 64);
    if (s != WR_EFORMAT || !strstr(wr_last_error(), needle)) {
        print_error("input '%.*s': status %d, message '%s', expected '%s'\n",
                    (int)len, buf, (int)s, wr_last_error(), needle);
        fail();
    }
}
#define BAD(lit, needle) expect_bad(lit, sizeof(lit) - 1, needle)

static void test_malformed(void **st)
{
    (void)st;
    BAD("", "too short");
    BAD("P", "too short");
    BAD("P6\n1 1\n255\n\x01\x02\x03", "PPM (colour)");
    BAD("P4\n8 1\n\x01", "PBM (bitmap)");
    BAD("P1\n1 1\n1", "plain PBM");
    BAD("P3\n1 1\n255\n1 2 3", "plain PPM");
    BAD("P7\nWIDTH 1", "PAM");
    BAD("GIF89a", "not a PGM file");
    BAD("P5", "header truncated: width missing");
    BAD("P51 1 255\n\x01", "missing whitespace before width");
    BAD("P5\n", "header truncated: width missing");
    BAD("P5\n2", "header truncated: height missing");
    BAD("P5\n2 2", "header truncated: maxval missing");
    BAD("P5\n-2 2 255\n", "has a sign");
    BAD("P5\n+2 2 255\n", "has a sign");
    BAD("P5\nx 2 255\n", "width at byte 3 is not a decimal number");
    BAD("P5\n2 y 255\n", "height at byte 5 is not a decimal number");
    BAD("P5\n2 2 2.5\n", "maxval at byte 7 is followed by byte 0x2e");
    BAD("P5\n2x2 255\n", "width at byte 3 is followed by byte 0x78");
    BAD("P5\n99999999999999999999 2 255\n", "width at byte 3 exceeds");
    BAD("P5\n0 2 255\nab", "is empty");
    BAD("P5\n2 0 255\nab", "is empty");
    BAD("P5\n70000 70000 255\n", "exceeds 2^28 pixels");
    BAD("P5\n1 1 0\n\x01", "maxval is 0");
    BAD("P5\n1 1 65536\n\x01\x01", "maxval at byte 7 exceeds 65535");
    BAD("P5\n1 1 255", "no pixel data");
    BAD("P5\n1 1 255#c\n\x01", "followed by one whitespace byte");
    BAD("P5\n2 2 255\n\x01\x02\x03", "truncated: expected 4 bytes, found 3");
    BAD("P5\n2 1 255\n\x01\x02\x03", "1 bytes after the pixel data");
    BAD("P5\n1 1 300\n\x01", "truncated: expected 2 bytes, found 1");
    BAD("P5\n1 1 300\n\x01\x2d", "sample 301 at (x = 0, y = 0) exceeds maxval 300");
    BAD("P5\n2 1 100\n\x05\x65", "sample 101 at (x = 1, y = 0)");
    BAD("P2\n2 2 999\n1 2 333", "truncated: 3 of 4 samples");
    BAD("P2\n2 2 255\n1 2 3", "4 plain samples need at least 8 bytes, found 6");
    BAD("P2\n2 1 255\n1 x", "sample at byte 13 is not a decimal number");
    BAD("P2\n2 1 9\n1 10", "sample 10 at (x = 1, y = 0) exceeds maxval 9");
    BAD("P2\n2 1 9\n1 2 3", "after the pixel data");
    BAD("P2\n1 1 9\n-1", "has a sign");
    /* argument errors */
    wr_pgm_info in;
    double d[4];
    assert_status(wr_pgm_decode(NULL, 3, &in, d, 4), WR_EINVAL);
    assert_status(wr_pgm_decode("P5\n", 3, NULL, d, 4), WR_EINVAL);
    assert_status(wr_pgm_decode("P5\n2 2 255\nabcd", 15, &in, d, 3), WR_EINVAL);
    assert_status(wr_pgm_decode("P5\n2 2 255\nabcd", 15, &in, NULL, 3), WR_EINVAL);
}

static void assert_message_has(const char *want)
{
    if (!strstr(wr_last_error(), want))
        fail_msg("message '%s' lacks '%s'", wr_last_error(), want);
}

/* Header only (data NULL), as callers do before allocating width x height
 * doubles: 1000 x 1000 pixels declared, 10 bytes present. */
static void test_declared_larger_than_file(void **st)
{
    (void)st;
    wr_pgm_info in;
    const char *reg = "tests/fuzz/corpus/pgm/declared_too_large.pgm";
    assert_status(wr_pgm_read(reg, &in, NULL, 0), WR_EFORMAT);
    assert_message_has(reg);
    assert_message_has("the header declares 1000017 bytes");
    assert_message_has("the file has 27 bytes");
    /* 16-bit samples: 3 pixels are 6 bytes. */
    const char p16[] = "P5\n3 1 65535\n\x01\x02\x03\x04\x05";
    assert_status(wr_pgm_decode(p16, sizeof p16 - 1, &in, NULL, 0), WR_EFORMAT);
    assert_message_has("declares 19 bytes");
    assert_message_has("the file has 18 bytes");
    /* Plain: at least a separator and a digit per sample. */
    const char p2[] = "P2\n100 100 9\n1 2 3";
    assert_status(wr_pgm_decode(p2, sizeof p2 - 1, &in, NULL, 0), WR_EFORMAT);
    assert_message_has("declares at least 20012 bytes");
    assert_message_has("the file has 18 bytes");
    /* Exactly enough is accepted. */
    const char ok16[] = "P5\n3 1 65535\n\x01\x02\x03\x04\x05\x06";
    assert_ok(wr_pgm_decode(ok16, sizeof ok16 - 1, &in, NULL, 0));
    assert_int_equal(in.width, 3);
}

/* Dimensions whose product (pixels, then bytes) would wrap a 32- or 64-bit
 * size_t: each field is capped at 2^28 as it is parsed and the product is
 * compared by division, so these are refused rather than wrapped. */
static void test_size_overflow(void **st)
{
    (void)st;
    BAD("P5\n18446744073709551617 1 255\n", "width at byte 3 exceeds 268435456");
    BAD("P5\n4294967296 4294967296 255\n", "width at byte 3 exceeds");
    BAD("P5\n268435456 268435456 255\n", "exceeds 2^28 pixels");
    BAD("P5\n65536 65536 65535\n", "exceeds 2^28 pixels");
}

static void test_good(void **st)
{
    (void)st;
    wr_pgm_info in;
    double d[6];
    const char p5[] = "P5 # comment\n# another\n3\t2\r\n255\n\x00\x01\x7f\x80\xfe\xff";
    assert_ok(wr_pgm_decode(p5, sizeof p5 - 1, &in, NULL, 0));
    assert_int_equal(in.width, 3);
    assert_int_equal(in.height, 2);
    assert_int_equal(in.maxval, 255);
    assert_int_equal(in.plain, 0);
    assert_ok(wr_pgm_decode(p5, sizeof p5 - 1, &in, d, 6));
    assert_close(d[0], 0, 0, 0);
    assert_close(d[2], 127.0 / 255, 1e-15, 0);
    assert_close(d[5], 1, 0, 0);
    /* whitespace byte after maxval may be a byte value like '\n' in data */
    const char p16[] = "P5\n2 1\n1000\n\x03\xe8\x00\x0a";
    assert_ok(wr_pgm_decode(p16, sizeof p16 - 1, &in, d, 2));
    assert_close(d[0], 1, 0, 0);
    assert_close(d[1], 0.01, 1e-15, 0);
    const char p2[] = "P2\n# plain\n2 2\n15\n0 15\n# mid\n 3 7\n";
    assert_ok(wr_pgm_decode(p2, sizeof p2 - 1, &in, d, 4));
    assert_int_equal(in.plain, 1);
    assert_close(d[1], 1, 0, 0);
    assert_close(d[3], 7.0 / 15, 1e-15, 0);
}

static void test_file_round_trip(void **st)
{
    (void)st;
    char path[] = "/tmp/wr_test_image_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    double img[12], back[12];
    for (int q = 0; q < 12; q++)
        img[q] = q / 11.0;
    unsigned mv[2] = {255, 65535};
    for (int k = 0; k < 2; k++) {
        wr_pgm_info in;
        assert_ok(wr_pgm_write(path, 4, 3, mv[k], img));
        assert_ok(wr_pgm_read(path, &in, back, 12));
        assert_int_equal(in.width, 4);
        assert_int_equal(in.maxval, mv[k]);
        for (int q = 0; q < 12; q++)
            assert_close(back[q], img[q], 0, 0.5 / mv[k] + 1e-15);
    }
    wr_pgm_info in;
    assert_status(wr_pgm_read("/nonexistent/x.pgm", &in, back, 12), WR_EIO);
    FILE *fp = fopen(path, "wb");
    fputs("P5\n4 3\n255\nab", fp);
    fclose(fp);
    assert_status(wr_pgm_read(path, &in, back, 12), WR_EFORMAT);
    assert_true(strstr(wr_last_error(), path) != NULL);
    assert_true(strstr(wr_last_error(), "truncated") != NULL);
    unlink(path);
    img[3] = NAN;
    assert_status(wr_pgm_write(path, 4, 3, 255, img), WR_EINVAL);
    assert_status(wr_pgm_write(path, 4, 3, 0, back), WR_EINVAL);
    assert_status(wr_pgm_write(path, 4, 3, 65536, back), WR_EINVAL);
    assert_status(wr_pgm_write(path, 0, 3, 255, back), WR_EINVAL);
    assert_status(wr_pgm_write(NULL, 4, 3, 255, back), WR_EINVAL);
    assert_status(wr_pgm_write(path, 4, 3, 255, NULL), WR_EINVAL);
    assert_status(wr_pgm_read(NULL, &in, back, 12), WR_EINVAL);
}

static void test_background(void **st)
{
    (void)st;
    enum { W = 40, H = 30 };
    double img[W * H], out[W * H];
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            img[y * W + x] = 0.3 + 0.01 * x - 0.02 * y;
    assert_ok(wr_image_subtract_background(img, W, H, 2.0, out));
    /* linear images are reproduced by a symmetric kernel away from edges */
    for (int y = 9; y < H - 9; y++)
        for (int x = 9; x < W - 9; x++)
            assert_close(out[y * W + x], 0, 0, 1e-12);
    /* constant: exact everywhere (mirror boundaries) */
    for (int q = 0; q < W * H; q++)
        img[q] = 0.7;
    assert_ok(wr_image_subtract_background(img, W, H, 30.0, img));
    for (int q = 0; q < W * H; q++)
        assert_close(img[q], 0, 0, 1e-12);
    /* the finest cosine (wavelength 2 px) passes unchanged (sigma 2): the
     * continuous filter passes exp(-sigma^2 pi^2 / 2) ~ 3e-9 at k = pi; the
     * truncation at 4 sigma leaves ~1.5e-5 */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            img[y * W + x] = cos(M_PI * x);
    assert_ok(wr_image_subtract_background(img, W, H, 2.0, out));
    for (int y = 0; y < H; y++)
        for (int x = 9; x < W - 9; x++)
            assert_close(out[y * W + x], img[y * W + x], 0, 3e-5);
    assert_status(wr_image_subtract_background(img, W, H, 0, out), WR_EINVAL);
    assert_status(wr_image_subtract_background(img, W, H, NAN, out), WR_EINVAL);
    assert_status(wr_image_subtract_background(NULL, W, H, 1, out), WR_EINVAL);
    assert_status(wr_image_subtract_background(img, W, H, 1, NULL), WR_EINVAL);
    assert_status(wr_image_subtract_background(img, 0, H, 1, out), WR_EINVAL);
    img[5] = INFINITY;
    assert_status(wr_image_subtract_background(img, W, H, 1, out), WR_EINVAL);
}

static void test_polar(void **st)
{
    (void)st;
    enum { W = 21, H = 17 };
    double img[W * H], r[3] = {0, 2.5, 6}, out[3 * 8];
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            img[y * W + x] = 1 + 2 * x + 3 * y;
    double cx = 10.3, cy = 8.1;
    assert_ok(wr_image_to_polar(img, W, H, cx, cy, r, 3, 8, out));
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 8; j++) {
            double th = 2 * M_PI * j / 8;
            double x = cx + r[i] * cos(th), y = cy + r[i] * sin(th);
            assert_close(out[i * 8 + j], 1 + 2 * x + 3 * y, 1e-13, 0);
        }
    double rbig[1] = {9};
    assert_status(wr_image_to_polar(img, W, H, cx, cy, rbig, 1, 8, out), WR_EDOMAIN);
    assert_true(strstr(wr_last_error(), "leaves the 21 x 17 image") != NULL);
    double rbad[2] = {2, 2};
    assert_status(wr_image_to_polar(img, W, H, cx, cy, rbad, 2, 8, out), WR_EINVAL);
    assert_status(wr_image_to_polar(img, W, H, NAN, cy, r, 3, 8, out), WR_EINVAL);
    assert_status(wr_image_to_polar(img, W, H, cx, cy, r, 0, 8, out), WR_EINVAL);
    assert_status(wr_image_to_polar(img, W, H, cx, cy, r, 3, 0, out), WR_EINVAL);
    assert_status(wr_image_to_polar(NULL, W, H, cx, cy, r, 3, 8, out), WR_EINVAL);
}

/* The round trip: render, write (8 and 16 bit), read, analyse. */
static void test_image_round_trip(void **st)
{
    (void)st;
    enum { W = 600, H = 560, NR = 60, NT = 1024 };
    const double cx = 301.4, cy = 276.8, m1 = 48, rd = 160, thd = 2.0;
    double *img = malloc(W * H * sizeof *img);
    double complex z0 = rd * cexp(I * thd);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double complex z = (x - cx) + I * (y - cy);
            double th = carg(z), d = cabs(z - z0);
            double pat = tanh(d / 8.0) * cos(m1 * th + carg(z - z0));
            double light = 0.25 + 0.2 * x / W + 0.1 * y / H;
            img[y * W + x] = light + 0.3 * pat;
        }
    char path[] = "/tmp/wr_test_rt_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    double r[NR];
    for (int i = 0; i < NR; i++)
        r[i] = 80 + (250.0 - 80) * i / (NR - 1);
    double *polar = malloc(NR * NT * sizeof *polar), macf[NR];
    unsigned mv[2] = {255, 65535};
    for (int k = 0; k < 2; k++) {
        wr_pgm_info in;
        assert_ok(wr_pgm_write(path, W, H, mv[k], img));
        double *back = malloc(W * H * sizeof *back);
        assert_ok(wr_pgm_read(path, &in, back, W * H));
        assert_ok(wr_image_subtract_background(back, W, H, 20.0, back));
        assert_ok(wr_image_to_polar(back, W, H, cx, cy, r, NR, NT, polar));
        wr_analysis *a;
        assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
        assert_ok(wr_analysis_wrinkle_number(a, polar, macf, NULL, NULL));
        for (int i = 0; i < NR; i++) {
            double want = r[i] < rd ? m1 : m1 + 1;
            assert_close(macf[i], want, 0, 1.0);
        }
        wr_defect d[4];
        size_t nd;
        assert_ok(wr_analysis_defects(a, polar, d, 4, &nd));
        assert_int_equal(nd, 1);
        assert_int_equal(d[0].sign, 1);
        assert_close(d[0].r, rd, 0, 5.0);
        assert_close(d[0].theta, thd, 0, 0.05);
        wr_analysis_destroy(a);
        free(back);
    }
    unlink(path);
    free(polar);
    free(img);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_good),
        cmocka_unit_test(test_declared_larger_than_file),
        cmocka_unit_test(test_size_overflow),
        cmocka_unit_test(test_file_round_trip),
        cmocka_unit_test(test_background),
        cmocka_unit_test(test_polar),
        cmocka_unit_test(test_image_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
