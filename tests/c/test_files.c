/* Crash-safe files (issue "robustness"): every file libwrinkle writes goes
 * through src/io/fileio.h (temporary sibling, fflush + fsync, rename).
 *  - audit: no library source other than src/io/fileio.c opens a file for
 *    writing (scanned from the source tree when run from the repository);
 *  - a successful write leaves no temporary behind, a failed one leaves the
 *    previous file untouched;
 *  - a writer killed with SIGKILL in the middle of rewriting a file leaves
 *    the previous complete file (or the new complete one), never a torn one.
 * Checkpoint files of the relaxer get the same kill test in test_relax_*. */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"

static char dir[64];

static const char *path_in(const char *name)
{
    static char buf[2][320];
    static int k;
    k ^= 1;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static int count_entries(const char *d)
{
    int n = 0;
    DIR *dp = opendir(d);
    if (!dp)
        return -1;
    struct dirent *e;
    while ((e = readdir(dp)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(dp);
    return n;
}

/* Remove leftover temporaries with the given prefix; returns 1 if any. */
static int remove_temporaries(const char *prefix)
{
    int found = 0;
    DIR *dp = opendir(dir);
    struct dirent *e;
    while (dp && (e = readdir(dp)))
        if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) {
            unlink(path_in(e->d_name));
            found = 1;
        }
    if (dp)
        closedir(dp);
    return found;
}

/* ---- audit of the sources ---------------------------------------------------- */

/* Does a source line open a file for writing outside fileio.c? */
static int writes_directly(const char *line)
{
    if (strstr(line, "fopen(") &&
        (strstr(line, "\"w") || strstr(line, "\"a") || strstr(line, "+\"")))
        return 1;
    if (strstr(line, "open(") &&
        (strstr(line, "O_CREAT") || strstr(line, "O_WRONLY") ||
         strstr(line, "O_RDWR")))
        return 1;
    if (strstr(line, "creat(") || strstr(line, "fdopen(") ||
        strstr(line, "freopen(") || strstr(line, "rename("))
        return 1;
    return 0;
}

/* Audit one module folder src/MODULE; returns the number of .c files read. */
static int audit_module(const char *module, int *bad)
{
    char d[256];
    snprintf(d, sizeof d, "src/%s", module);
    DIR *dp = opendir(d);
    if (!dp)
        return 0;
    int files = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        size_t n = strlen(e->d_name);
        if (n < 3 || strcmp(e->d_name + n - 2, ".c") != 0 ||
            strcmp(e->d_name, "fileio.c") == 0)
            continue;
        char p[600], line[1024];
        snprintf(p, sizeof p, "%s/%s", d, e->d_name);
        FILE *f = fopen(p, "r");
        assert_non_null(f);
        files++;
        for (int ln = 1; fgets(line, sizeof line, f); ln++)
            if (writes_directly(line)) {
                print_error("%s:%d writes a file without fileio.h: %s", p, ln,
                            line);
                (*bad)++;
            }
        fclose(f);
    }
    closedir(dp);
    return files;
}

/* Every library source (the .c files of each src/ module) writes files
 * through fileio.h. */
static void test_audit_sources(void **state)
{
    (void)state;
    DIR *dp = opendir("src");
    if (!dp) {
        print_message("not run from the repository root: audit skipped\n");
        skip();
    }
    int files = 0, modules = 0, bad = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        if (e->d_name[0] == '.')
            continue;
        int k = audit_module(e->d_name, &bad);
        files += k;
        modules += k > 0;
    }
    closedir(dp);
    print_message("audit: %d sources in %d modules\n", files, modules);
    assert_true(modules >= 7 && files > 30);
    assert_int_equal(bad, 0);
}

/* ---- success and failure leave no debris ------------------------------------- */

static void test_write_leaves_no_temporary(void **state)
{
    (void)state;
    double v[4] = {1, 2, 3, 4};
    size_t sh[2] = {4, 1};
    int before = count_entries(dir);
    assert_ok(wr_npy_write(path_in("a.npy"), WR_DTYPE_FLOAT64, 1, sh, v));
    assert_ok(wr_npy_write(path_in("a.npy"), WR_DTYPE_FLOAT64, 1, sh, v));
    assert_int_equal(count_entries(dir), before + 1);
    struct stat st;
    assert_int_equal(stat(path_in("a.npy"), &st), 0);
    assert_int_equal(st.st_mode & 0777, 0644);
    assert_int_equal(st.st_size, 128 + 4 * 8);
}

static void test_failed_write_keeps_old_file(void **state)
{
    (void)state;
    double v[2] = {7, 8}, back[2];
    size_t sh[2] = {2, 1};
    assert_ok(wr_npy_write(path_in("keep.npy"), WR_DTYPE_FLOAT64, 1, sh, v));
    int before = count_entries(dir);
    /* The target is a non-empty directory: rename fails after the data was
     * written and synced; the temporary must be removed. */
    assert_int_equal(mkdir(path_in("isdir.npy"), 0755), 0);
    FILE *f = fopen(path_in("isdir.npy/x"), "w");
    assert_non_null(f);
    fclose(f);
    assert_status(wr_npy_write(path_in("isdir.npy"), WR_DTYPE_FLOAT64, 1, sh, v),
                  WR_EIO);
    assert_non_null(strstr(wr_last_error(), "isdir.npy"));
    assert_int_equal(count_entries(dir), before + 1);
    /* Invalid arguments never touch an existing file. */
    assert_status(wr_npy_write(path_in("keep.npy"), WR_DTYPE_FLOAT64, 3, sh, v),
                  WR_EINVAL);
    assert_ok(wr_npy_read(path_in("keep.npy"), WR_DTYPE_FLOAT64, NULL, NULL,
                          back, 2));
    assert_memory_equal(back, v, sizeof v);
}

/* ---- kill -9 in the middle of a rewrite -------------------------------------- */

#define BIG (1u << 19) /* 4 MiB of doubles per file */

static void fill(double *a, double tag)
{
    for (size_t i = 0; i < BIG; i++)
        a[i] = tag + (double)i;
}

static void test_kill_writer_mid_write(void **state)
{
    (void)state;
    double *a = malloc(BIG * sizeof *a), *b = malloc(BIG * sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    size_t sh[2] = {BIG, 1};
    char target[320]; /* path_in() reuses two static buffers */
    snprintf(target, sizeof target, "%s", path_in("big.npy"));
    fill(a, 0.0);
    assert_ok(wr_npy_write(target, WR_DTYPE_FLOAT64, 1, sh, a));
    int seen_new = 0, torn_tmp = 0;
    for (int round = 0; round < 6; round++) {
        fflush(NULL);
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) { /* writer: rewrite the file forever with B, A, B... */
            double *c = malloc(BIG * sizeof *c);
            for (unsigned k = 1;; k++) {
                fill(c, (k & 1) ? 1e9 : 0.0);
                wr_npy_write(target, WR_DTYPE_FLOAT64, 1, sh, c);
            }
        }
        struct timespec ts = {0, (5 + 7 * round) * 1000000L};
        nanosleep(&ts, NULL);
        assert_int_equal(kill(pid, SIGKILL), 0);
        int st;
        assert_int_equal(waitpid(pid, &st, 0), pid);
        assert_true(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
        /* The target is complete: either version, every element. */
        assert_ok(wr_npy_read(target, WR_DTYPE_FLOAT64, NULL, NULL, b, BIG));
        double tag = b[0];
        assert_true(tag == 0.0 || tag == 1e9);
        seen_new += tag == 1e9;
        torn_tmp += remove_temporaries("big.npy.tmp.");
        for (size_t i = 0; i < BIG; i += 4099)
            assert_true(b[i] == tag + (double)i);
        assert_true(b[BIG - 1] == tag + (double)(BIG - 1));
    }
    print_message("kill -9 rounds: %d of 6 killed mid-write (temporary left), "
                  "%d of 6 found the new version\n", torn_tmp, seen_new);
    free(a);
    free(b);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/wr_files_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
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
        cmocka_unit_test(test_audit_sources),
        cmocka_unit_test(test_write_leaves_no_temporary),
        cmocka_unit_test(test_failed_write_keeps_old_file),
        cmocka_unit_test(test_kill_writer_mid_write),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
