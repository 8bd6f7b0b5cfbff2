/* Tests of npy.c: round trips, the exact header layout numpy writes, and
 * rejection of malformed, truncated and foreign files, of headers that
 * declare more data than the file holds and of shapes whose byte count
 * overflows size_t.  Run from the repository root (the fuzz regression
 * inputs are read from tests/fuzz/corpus/npy/). */
#include <complex.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/wr_test_npy_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static void path(char *out, const char *name)
{
    snprintf(out, 128, "%s/%s", dir, name);
}

static void write_raw(const char *p, const void *buf, size_t n)
{
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, n, f), n);
    fclose(f);
}

static void test_round_trip(void **state)
{
    (void)state;
    char p[128];
    path(p, "a.npy");
    size_t shape[2] = {3, 5};
    double a[15], b[15];
    for (int i = 0; i < 15; i++)
        a[i] = i * 0.5 - 3;
    assert_ok(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, shape, a));
    wr_dtype t;
    int nd;
    size_t sh[2];
    assert_ok(wr_npy_info(p, &t, &nd, sh));
    assert_int_equal(t, WR_DTYPE_FLOAT64);
    assert_int_equal(nd, 2);
    assert_int_equal(sh[0], 3);
    assert_int_equal(sh[1], 5);
    assert_ok(wr_npy_read(p, WR_DTYPE_FLOAT64, &nd, sh, b, 15));
    assert_memory_equal(a, b, sizeof a);
    /* Header: magic, version 1.0, total header a multiple of 64 bytes. */
    FILE *f = fopen(p, "rb");
    unsigned char h[10];
    assert_int_equal(fread(h, 1, 10, f), 10);
    fclose(f);
    assert_memory_equal(h, "\x93NUMPY\x01\x00", 8);
    assert_int_equal((10 + h[8] + 256 * h[9]) % 64, 0);
    /* Complex and 1-D. */
    double complex z[6], w[6];
    for (int i = 0; i < 6; i++)
        z[i] = i + I * (0.25 * i - 1);
    size_t s1[2] = {2, 3};
    assert_ok(wr_npy_write(p, WR_DTYPE_COMPLEX128, 2, s1, (double *)z));
    assert_ok(wr_npy_read(p, WR_DTYPE_COMPLEX128, &nd, sh, (double *)w, 12));
    assert_memory_equal(z, w, sizeof z);
    size_t s2[1] = {4};
    assert_ok(wr_npy_write(p, WR_DTYPE_FLOAT64, 1, s2, a));
    assert_ok(wr_npy_read(p, WR_DTYPE_FLOAT64, &nd, sh, b, 15));
    assert_int_equal(nd, 1);
    assert_int_equal(sh[0], 4);
    assert_int_equal(sh[1], 1);
    /* No temporary left behind. */
    char cmd[160];
    snprintf(cmd, sizeof cmd, "ls %s | grep -q tmp", dir);
    assert_int_not_equal(system(cmd), 0);
}

static void test_rejects(void **state)
{
    (void)state;
    char p[128];
    path(p, "bad.npy");
    double buf[64];
    size_t sh[2];
    int nd;
    wr_dtype t;
    /* Missing file. */
    assert_status(wr_npy_info("/nonexistent/x.npy", &t, &nd, sh), WR_EIO);
    /* Bad magic. */
    write_raw(p, "NOTNUMPYFILE", 12);
    assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    /* Truncated header. */
    write_raw(p, "\x93NUMPY\x01\x00\x40", 9);
    assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    /* Foreign dtype, big-endian, Fortran order, 3-D. */
    const char *hdrs[] = {
        "{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }",
        "{'descr': '>f8', 'fortran_order': False, 'shape': (2, 2), }",
        "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 2), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2, 2), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999, 2), }",
        "{'descr': '<f8', 'fortran_order': False}",
    };
    for (size_t i = 0; i < sizeof hdrs / sizeof hdrs[0]; i++) {
        unsigned char raw[256] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
        size_t n = strlen(hdrs[i]);
        raw[8] = (unsigned char)n;
        raw[9] = 0;
        memcpy(raw + 10, hdrs[i], n);
        write_raw(p, raw, 10 + n);
        assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    }
    /* Truncated data and wrong dtype/capacity. */
    size_t shape[2] = {4, 4};
    double a[16] = {0};
    assert_ok(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, shape, a));
    assert_status(wr_npy_read(p, WR_DTYPE_COMPLEX128, &nd, sh, buf, 64), WR_EINVAL);
    assert_status(wr_npy_read(p, WR_DTYPE_FLOAT64, &nd, sh, buf, 15), WR_EINVAL);
    assert_int_equal(truncate(p, 128 + 8 * 10), 0);
    assert_status(wr_npy_read(p, WR_DTYPE_FLOAT64, &nd, sh, buf, 64), WR_EFORMAT);
    /* Argument checks. */
    assert_status(wr_npy_write(NULL, WR_DTYPE_FLOAT64, 2, shape, a), WR_EINVAL);
    assert_status(wr_npy_write(p, WR_DTYPE_FLOAT64, 3, shape, a), WR_EINVAL);
    assert_status(wr_npy_write(p, (wr_dtype)7, 2, shape, a), WR_EINVAL);
    assert_status(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, NULL, a), WR_EINVAL);
    assert_status(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, shape, NULL), WR_EINVAL);
    size_t huge[2] = {(size_t)1 << 40, (size_t)1 << 40};
    assert_status(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, huge, a), WR_EINVAL);
    assert_status(wr_npy_write("/nonexistent/dir/x.npy", WR_DTYPE_FLOAT64, 2,
                               shape, a), WR_EIO);
    assert_status(wr_npy_info(p, NULL, &nd, sh), WR_EINVAL);
}

/* A version 1.0 file: header dictionary hdr, then data_bytes zero bytes.
 * Returns the file's size. */
static size_t npy_with_header(const char *p, const char *hdr, size_t data_bytes)
{
    size_t n = strlen(hdr), total = 10 + n + 1 + data_bytes;
    unsigned char *raw = calloc(total, 1);
    assert_non_null(raw);
    memcpy(raw, "\x93NUMPY\x01\x00", 8);
    raw[8] = (unsigned char)((n + 1) & 0xff);
    raw[9] = (unsigned char)((n + 1) >> 8);
    memcpy(raw + 10, hdr, n);
    raw[10 + n] = '\n';
    write_raw(p, raw, total);
    free(raw);
    return total;
}

static void assert_message_has(const char *want)
{
    if (!strstr(wr_last_error(), want))
        fail_msg("message '%s' lacks '%s'", wr_last_error(), want);
}

/* The fuzz finding: 200 bytes declaring shape (1, 111111111111111111), i.e.
 * 888888888888888888 bytes of data after a 128-byte header.  wr_npy_info
 * accepted it and the caller's allocation failed ("out of memory", or an
 * abort under ASan). */
static void test_declared_larger_than_file(void **state)
{
    (void)state;
    const char *reg = "tests/fuzz/corpus/npy/declared_too_large.npy";
    wr_dtype t;
    int nd;
    size_t sh[2];
    double buf[4];
    assert_status(wr_npy_info(reg, &t, &nd, sh), WR_EFORMAT);
    assert_message_has("declares 888888888888889016 bytes");
    assert_message_has("the file has 200 bytes");
    assert_status(wr_npy_read(reg, WR_DTYPE_FLOAT64, &nd, sh, buf, 4),
                  WR_EFORMAT);
    assert_message_has("the file has 200 bytes");
    /* One element short: 2 x 2 complex is 64 bytes, the file has 48. */
    char p[128];
    path(p, "short.npy");
    const char *hdr = "{'descr': '<c16', 'fortran_order': False, "
                      "'shape': (2, 2), }";
    size_t size = npy_with_header(p, hdr, 48);
    char want[96];
    snprintf(want, sizeof want, "declares %zu bytes", size + 16);
    assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    assert_message_has(want);
    snprintf(want, sizeof want, "the file has %zu bytes", size);
    assert_message_has(want);
    /* Exactly enough is accepted. */
    npy_with_header(p, hdr, 64);
    assert_ok(wr_npy_info(p, &t, &nd, sh));
    assert_int_equal(sh[0], 2);
    assert_int_equal(sh[1], 2);
}

/* Shapes whose byte count does not fit in size_t: the product of the two
 * dimensions, one dimension alone, and the data plus the header. */
static void test_shape_overflow(void **state)
{
    (void)state;
    char p[128], hdr[160], want[64];
    path(p, "ovf.npy");
    wr_dtype t;
    int nd;
    size_t sh[2];
    snprintf(hdr, sizeof hdr, "{'descr': '<f8', 'fortran_order': False, "
             "'shape': (%zu, %zu), }", (size_t)1 << 32, (size_t)1 << 32);
    size_t size = npy_with_header(p, hdr, 0);
    assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    assert_message_has("shape overflows");
    snprintf(want, sizeof want, "the file has %zu bytes", size);
    assert_message_has(want);
    snprintf(hdr, sizeof hdr, "{'descr': '<f8', 'fortran_order': False, "
             "'shape': (%zu,), }", SIZE_MAX / 8);
    npy_with_header(p, hdr, 0);
    assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    assert_message_has("shape overflows");
    /* SIZE_MAX / 16 complex elements: SIZE_MAX - 15 data bytes, which the
     * header's own length pushes past SIZE_MAX. */
    snprintf(hdr, sizeof hdr, "{'descr': '<c16', 'fortran_order': False, "
             "'shape': (%zu,), }", SIZE_MAX / 16);
    npy_with_header(p, hdr, 0);
    assert_status(wr_npy_info(p, &t, &nd, sh), WR_EFORMAT);
    assert_message_has("shape overflows");
    assert_message_has("header do not fit in size_t");
}

static void test_existing_file_survives_failed_write(void **state)
{
    (void)state;
    char p[128];
    path(p, "keep.npy");
    size_t shape[2] = {2, 2};
    double a[4] = {1, 2, 3, 4}, b[4];
    assert_ok(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, shape, a));
    /* A failing write (bad argument after the file exists) keeps the old one. */
    size_t bad[2] = {2, 2};
    assert_status(wr_npy_write(p, WR_DTYPE_FLOAT64, 2, bad, NULL), WR_EINVAL);
    int nd;
    size_t sh[2];
    assert_ok(wr_npy_read(p, WR_DTYPE_FLOAT64, &nd, sh, b, 4));
    assert_memory_equal(a, b, sizeof a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_rejects),
        cmocka_unit_test(test_existing_file_survives_failed_write),
        cmocka_unit_test(test_declared_larger_than_file),
        cmocka_unit_test(test_shape_overflow),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
