/* Relaxer checkpoints under faults (issue "robustness"; format in
 * src/relax/relax_checkpoint.c, API in relax.h):
 *  - a writer process killed with SIGKILL while it rewrites its checkpoint
 *    every step leaves a checkpoint that loads and resumes (the previous or
 *    the new one, never a torn one);
 *  - wrong byte order (the endianness tag of a big-endian writer, or the
 *    whole file byte-swapped), an empty file and a directory are rejected
 *    with a specific status and message;
 *  - files whose CRC32 is recomputed after tampering (so only the content
 *    checks can catch them): non-increasing radii, a NaN in the state, an
 *    unknown integrator, a NaN step size -- WR_EFORMAT, never a crash or a
 *    handle that later produces NaN.
 *  - a header declaring more bytes than the file has (both numbers in the
 *    message), and sizes whose products would wrap 64 bits.
 * Truncated, corrupted, foreign, future-version and trailing-garbage files
 * are covered by test_relax.c. */
#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#include "testutil.h"

static char dir[64];
static char ck[128];

/* Offsets in a version-3 checkpoint (src/relax/relax_checkpoint.c); version 2
 * lacks the u32 bending at OFF_BENDING. */
#define OFF_VERSION 8
#define OFF_TAG 12
#define OFF_NR 16
#define OFF_INTEGRATOR (104 + 8 + 8 + 4 + 8 + 8)
#define OFF_BENDING 204
#define OFF_DT (204 + 4 + 8)
#define OFF_EWIN 264

static wr_relax *make_relax(size_t nr, size_t nt)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    o.zeta_noise = 1e-3;
    o.seed = 7;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    return rx;
}

static wr_relax_run_options steps(uint64_t n)
{
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = n;
    ro.ftol = 0.0;
    ro.etol = 0.0;
    return ro;
}

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    *n = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc(*n);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, *n, f), *n);
    fclose(f);
    return b;
}

static const char *spit(const char *name, const unsigned char *b, size_t n,
                        int fix_crc)
{
    static char path[192];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    unsigned char *c = malloc(n);
    assert_non_null(c);
    memcpy(c, b, n);
    if (fix_crc && n >= 4) {
        uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), c, (uInt)(n - 4));
        memcpy(c + n - 4, &crc, 4);
    }
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(c, 1, n, f), n);
    fclose(f);
    free(c);
    return path;
}

static void expect_reject(const char *path, wr_status st, const char *needle)
{
    wr_relax *rx = (wr_relax *)&rx;
    assert_status(wr_relax_checkpoint_read(path, &rx), st);
    assert_null(rx);
    if (!strstr(wr_last_error(), needle)) {
        print_error("message \"%s\" lacks \"%s\"\n", wr_last_error(), needle);
        fail();
    }
}

/* Number of temporaries (a checkpoint being written) in dir; removes them
 * if clean is set. */
static int temporaries(int clean)
{
    int n = 0;
    DIR *dp = opendir(dir);
    struct dirent *e;
    while (dp && (e = readdir(dp)))
        if (strstr(e->d_name, ".tmp.")) {
            char p[400];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            if (clean)
                unlink(p);
            n++;
        }
    if (dp)
        closedir(dp);
    return n;
}

/* ---- kill -9 mid-checkpoint --------------------------------------------- */

static void test_kill_mid_checkpoint(void **state)
{
    (void)state;
    int mid = 0;
    uint64_t last_step = 3;
    {   /* the previous checkpoint: 3 steps */
        wr_relax *rx = make_relax(48, 256);
        wr_relax_run_options ro = steps(3);
        assert_status(wr_relax_run(rx, &ro, NULL), WR_EMAXITER);
        assert_ok(wr_relax_checkpoint_write(rx, ck));
        wr_relax_destroy(rx);
    }
    for (int round = 0; round < 6; round++) {
        fflush(NULL);
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            /* writer: resume from the checkpoint, then rewrite it over and
             * over (0.6 MB each), one more relax step every 64 writes, so
             * that most of its time is spent inside a checkpoint write.
             * 48 x 256 nodes stay below the relaxer's OpenMP threshold:
             * libgomp's thread pool does not survive fork(). */
            wr_relax *rx = NULL;
            if (wr_relax_checkpoint_read(ck, &rx) != WR_OK)
                _exit(2);
            wr_relax_result res;
            wr_relax_run_options ro = steps(0);
            wr_relax_run(rx, &ro, &res);
            for (uint64_t k = 0;; k++) {
                if (k % 64 == 0) {
                    ro = steps(res.steps + 1);
                    wr_relax_run(rx, &ro, &res);
                }
                wr_relax_checkpoint_write(rx, ck);
            }
        }
        /* kill at a varying moment (no busy waiting: the machine is shared) */
        struct timespec ts = {0, (200 + 113 * round) * 1000000L};
        nanosleep(&ts, NULL);
        assert_int_equal(kill(pid, SIGKILL), 0);
        int st;
        assert_int_equal(waitpid(pid, &st, 0), pid);
        assert_true(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
        mid += temporaries(1) > 0;
        /* the checkpoint on disk loads and resumes */
        wr_relax *rx = NULL;
        assert_ok(wr_relax_checkpoint_read(ck, &rx));
        wr_relax_result res;
        size_t nr, nt;
        assert_ok(wr_relax_shape(rx, &nr, &nt));
        assert_int_equal(nr, 48);
        wr_relax_run_options ro = steps(0);
        assert_status(wr_relax_run(rx, &ro, &res), WR_EMAXITER);
        assert_true(res.steps >= last_step); /* never goes back */
        last_step = res.steps;
        ro = steps(res.steps + 2);
        assert_status(wr_relax_run(rx, &ro, &res), WR_EMAXITER);
        assert_true(isfinite(res.energy.total));
        wr_relax_destroy(rx);
    }
    print_message("kill -9: %d of 6 rounds killed mid-write (temporary left); "
                  "checkpoint at step %llu loads\n", mid,
                  (unsigned long long)last_step);
    assert_true(last_step >= 3);
}

/* ---- byte order, empty file, directory ------------------------------------ */

static void test_byte_order_and_io(void **state)
{
    (void)state;
    wr_relax *rx = make_relax(8, 8);
    wr_relax_run_options ro = steps(5);
    assert_status(wr_relax_run(rx, &ro, NULL), WR_EMAXITER);
    char good[192];
    snprintf(good, sizeof good, "%s/good.wrc", dir);
    assert_ok(wr_relax_checkpoint_write(rx, good));
    wr_relax_destroy(rx);
    size_t n;
    unsigned char *b = slurp(good, &n);
    /* the tag a big-endian writer stores */
    unsigned char be[4] = {0x01, 0x02, 0x03, 0x04};
    memcpy(b + OFF_TAG, be, 4);
    expect_reject(spit("be.wrc", b, n, 1), WR_EFORMAT, "byte order");
    /* the whole file as a big-endian host would have written it: every
     * 4- and 8-byte field swapped; the tag check fires first */
    free(b);
    b = slurp(good, &n);
    for (size_t k = 8; k + 8 <= 16; k += 4) {
        unsigned char t[4];
        for (int i = 0; i < 4; i++)
            t[i] = b[k + 3 - i];
        memcpy(b + k, t, 4);
    }
    for (size_t k = 16; k + 8 <= n - 4; k += 8)
        for (int i = 0; i < 4; i++) {
            unsigned char t = b[k + i];
            b[k + i] = b[k + 7 - i];
            b[k + 7 - i] = t;
        }
    expect_reject(spit("swapped.wrc", b, n, 0), WR_EFORMAT, "version");
    free(b);
    expect_reject(spit("empty.wrc", (const unsigned char *)"", 0, 0), WR_EFORMAT,
                  "truncated");
    /* a directory: fopen succeeds and ftell reports LONG_MAX; reading it
     * used to malloc that (WR_ENOMEM, an abort under ASan) */
    wr_relax *out = NULL;
    assert_status(wr_relax_checkpoint_read(dir, &out), WR_EIO);
    assert_null(out);
    assert_non_null(strstr(wr_last_error(), "not a regular file"));
}

/* ---- valid CRC, bad content -------------------------------------------------- */

static void test_tampered_content(void **state)
{
    (void)state;
    wr_relax *rx = make_relax(8, 8);
    wr_relax_run_options ro = steps(5);
    assert_status(wr_relax_run(rx, &ro, NULL), WR_EMAXITER);
    char good[192];
    snprintf(good, sizeof good, "%s/good2.wrc", dir);
    assert_ok(wr_relax_checkpoint_write(rx, good));
    wr_relax_destroy(rx);
    size_t n;
    unsigned char *b = slurp(good, &n);
    uint64_t nr;
    memcpy(&nr, b + OFF_NR, 8);
    const size_t off_radii = OFF_EWIN + 8 * (1000 + 1);
    const size_t off_x = off_radii + 8 * nr;
    double v;

    /* radii not increasing (interior node moved past its neighbour) */
    unsigned char *c = malloc(n);
    memcpy(c, b, n);
    memcpy(&v, c + off_radii + 8 * 2, 8);
    memcpy(c + off_radii + 8 * 3, &v, 8);
    expect_reject(spit("radii.wrc", c, n, 1), WR_EFORMAT, "radii");
    /* NaN in the displacement */
    memcpy(c, b, n);
    v = NAN;
    memcpy(c + off_x + 8 * 17, &v, 8);
    expect_reject(spit("nan.wrc", c, n, 1), WR_EFORMAT, "not finite");
    /* unknown integrator */
    memcpy(c, b, n);
    uint32_t bad = 7;
    memcpy(c + OFF_INTEGRATOR, &bad, 4);
    expect_reject(spit("integ.wrc", c, n, 1), WR_EFORMAT, "integrator");
    /* NaN step size */
    memcpy(c, b, n);
    v = NAN;
    memcpy(c + OFF_DT, &v, 8);
    expect_reject(spit("dt.wrc", c, n, 1), WR_EFORMAT, "step size");
    /* unknown bending form */
    memcpy(c, b, n);
    memcpy(c + OFF_BENDING, &bad, 4);
    expect_reject(spit("bend.wrc", c, n, 1), WR_EFORMAT, "bending");
    /* the untouched file with a recomputed CRC still loads */
    memcpy(c, b, n);
    wr_relax *ok = NULL;
    assert_ok(wr_relax_checkpoint_read(spit("same.wrc", c, n, 1), &ok));
    wr_relax_destroy(ok);
    free(c);
    free(b);
}

/* A version-2 file (no bending field: written when the Laplacian form was
 * the only one) loads as bending = laplacian; the same bytes with
 * version 3 but without the field are rejected by their size. */
static void test_version2(void **state)
{
    (void)state;
    wr_relax *rx = make_relax(12, 8);
    char path[192];
    snprintf(path, sizeof path, "%s/v3.wrc", dir);
    assert_ok(wr_relax_checkpoint_write(rx, path));
    size_t n;
    unsigned char *b = slurp(path, &n);
    uint32_t ver, bend;
    memcpy(&ver, b + OFF_VERSION, 4);
    memcpy(&bend, b + OFF_BENDING, 4);
    assert_int_equal(ver, 3);
    assert_int_equal(bend, WR_RELAX_BENDING_KIRCHHOFF);
    unsigned char *c = malloc(n - 4);
    assert_non_null(c);
    memcpy(c, b, OFF_BENDING);
    memcpy(c + OFF_BENDING, b + OFF_BENDING + 4, n - OFF_BENDING - 4);
    expect_reject(spit("v3short.wrc", c, n - 4, 1), WR_EFORMAT, "truncated");
    ver = 2;
    memcpy(c + OFF_VERSION, &ver, 4);
    wr_relax *old = NULL;
    assert_ok(wr_relax_checkpoint_read(spit("v2.wrc", c, n - 4, 1), &old));
    wr_params p;
    wr_relax_options o;
    assert_ok(wr_relax_params(old, &p, &o));
    assert_int_equal(o.bending, WR_RELAX_BENDING_LAPLACIAN);
    /* the same state: the energies differ by the det term only */
    wr_relax_energy e2, e3;
    size_t nr, nt;
    assert_ok(wr_relax_shape(rx, &nr, &nt));
    double *s = malloc(3 * nr * nt * sizeof *s);
    assert_non_null(s);
    assert_ok(wr_relax_get_state(rx, s, s + nr * nt, s + 2 * nr * nt));
    double *s2 = malloc(3 * nr * nt * sizeof *s2);
    assert_non_null(s2);
    assert_ok(wr_relax_get_state(old, s2, s2 + nr * nt, s2 + 2 * nr * nt));
    assert_memory_equal(s, s2, 3 * nr * nt * sizeof *s);
    assert_ok(wr_relax_energy_eval(rx, s, s + nr * nt, s + 2 * nr * nt, &e3,
                                   NULL, NULL, NULL));
    assert_ok(wr_relax_energy_eval(old, s, s + nr * nt, s + 2 * nr * nt, &e2,
                                   NULL, NULL, NULL));
    assert_true(e2.stretch == e3.stretch && e2.substrate == e3.substrate);
    assert_true(e2.bend != e3.bend);
    free(s);
    free(s2);
    free(c);
    free(b);
    wr_relax_destroy(old);
    wr_relax_destroy(rx);
}

/* ---- declared sizes against the file ------------------------------------------ */

static void put_dims(unsigned char *b, uint64_t nr, uint64_t nt, uint64_t nh,
                     uint64_t pc)
{
    uint64_t d[5] = {nr, nt, nh, 1000 + 1, pc};
    memcpy(b + OFF_NR, d, sizeof d);
}

static void test_declared_sizes(void **state)
{
    (void)state;
    wr_relax *rx = make_relax(8, 8);
    char good[192], want[128];
    snprintf(good, sizeof good, "%s/good3.wrc", dir);
    assert_ok(wr_relax_checkpoint_write(rx, good));
    wr_relax_destroy(rx);
    size_t n;
    unsigned char *b = slurp(good, &n);
    /* A real file cut short by 100 bytes. */
    snprintf(want, sizeof want, "the header declares %zu bytes", n);
    expect_reject(spit("short.wrc", b, n - 100, 0), WR_EFORMAT, want);
    snprintf(want, sizeof want, "the file has %zu bytes", n - 100);
    expect_reject(spit("short.wrc", b, n - 100, 0), WR_EFORMAT, want);
    /* Its first 60 bytes with a 1000 x 1000 grid, no history, no
     * preconditioner: 264 + 8 (1001 + 1000 + 6e6) + 4 = 48016276 bytes. */
    put_dims(b, 1000, 1000, 0, 0);
    expect_reject(spit("big.wrc", b, 60, 0), WR_EFORMAT,
                  "the header declares 48016276 bytes (nr 1000 x ntheta 1000");
    expect_reject(spit("big.wrc", b, 60, 0), WR_EFORMAT, "the file has 60 bytes");
    /* Products that wrap 64 bits: nr ntheta = 2^64, 8 x 8 x history = 2^67;
     * and one within 64 bits but above the limit (1e12 nodes). */
    put_dims(b, (uint64_t)1 << 32, (uint64_t)1 << 32, 0, 0);
    expect_reject(spit("wrap.wrc", b, 60, 0), WR_EFORMAT, "inconsistent sizes");
    expect_reject(spit("wrap.wrc", b, 60, 0), WR_EFORMAT, "the file has 60 bytes");
    put_dims(b, 8, 8, (uint64_t)1 << 61, 0);
    expect_reject(spit("wrap.wrc", b, 60, 0), WR_EFORMAT, "history 2305843009213693952");
    put_dims(b, 1000000, 1000000, 0, 0);
    expect_reject(spit("wrap.wrc", b, 60, 0), WR_EFORMAT, "nr ntheta <= 5e7");
    free(b);
}

/* Regression (fuzz_checkpoint, first run): the smallest grid, 8 x 4, read
 * from its checkpoint and stepped -- the bending stencil indexed the ring
 * below as z[j - nt] with a size_t j < nt (wrapped index; undefined
 * behaviour reported by clang's pointer-overflow check) in relax_fvk.c. */
static void test_smallest_grid_roundtrip(void **state)
{
    (void)state;
    wr_relax *rx = make_relax(8, 4);
    wr_relax_run_options ro = steps(3);
    ro.history_every = 1;
    assert_status(wr_relax_run(rx, &ro, NULL), WR_EMAXITER);
    char path[192];
    snprintf(path, sizeof path, "%s/small.wrc", dir);
    assert_ok(wr_relax_checkpoint_write(rx, path));
    wr_relax_destroy(rx);
    assert_ok(wr_relax_checkpoint_read(path, &rx));
    wr_relax_result res;
    ro = steps(4);
    assert_status(wr_relax_run(rx, &ro, &res), WR_EMAXITER);
    assert_true(isfinite(res.energy.total));
    assert_int_equal(res.steps, 4);
    wr_relax_destroy(rx);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/wr_ckpt_XXXXXX");
    if (!mkdtemp(dir))
        return -1;
    snprintf(ck, sizeof ck, "%s/run.wrc", dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kill_mid_checkpoint),
        cmocka_unit_test(test_byte_order_and_io),
        cmocka_unit_test(test_tampered_content),
        cmocka_unit_test(test_smallest_grid_roundtrip),
        cmocka_unit_test(test_version2),
        cmocka_unit_test(test_declared_sizes),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
