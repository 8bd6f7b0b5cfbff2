/* Resources (issue "robustness"): memory estimates before allocating, a
 * caller-set memory budget honoured with a clear refusal, allocation
 * failures reported (WR_ENOMEM), never fatal.
 *  - wr_grid_memory_bytes / wr_gl_memory_bytes / wr_gl_minimize_memory_bytes
 *    / wr_relax_memory_bytes match the heap growth measured with mallinfo2
 *    (glibc) to within FFTW's plan overhead;
 *  - with wr_set_memory_limit below the estimate, create/minimise refuse
 *    with WR_ENOMEM, a message naming both numbers, and allocate nothing;
 *  - the budget is per thread;
 *  - a grid of 2^30 x 2^20 points (16 PiB) without a budget fails with
 *    WR_ENOMEM from the allocator (reported, not fatal). */
#include <complex.h>
#include <malloc.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

/* Under AddressSanitizer an impossible malloc must return NULL as in a
 * normal build (default: abort).  Ignored without ASan. */
const char *__asan_default_options(void);
const char *__asan_default_options(void)
{
    return "allocator_may_return_null=1";
}

static size_t heap_in_use(void)
{
    struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd;
}

/* mallinfo2 reports nothing under valgrind or ASan (their own allocators):
 * probe with a known allocation. */
static int heap_measurable(void)
{
    size_t h0 = heap_in_use();
    void *p = malloc(1u << 20);
    int ok = p && heap_in_use() >= h0 + (1u << 20);
    free(p);
    return ok;
}

static wr_grid_params grid_params(size_t nr, size_t nt)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = nr;
    gp.ntheta = nt;
    gp.r_min = 1.0;
    gp.r_max = 3.0;
    return gp;
}

static void test_estimates_match_heap(void **state)
{
    (void)state;
    wr_set_memory_limit(0);
    wr_grid_params gp = grid_params(96, 512);
    size_t est, gl_est, min_est;
    assert_ok(wr_grid_memory_bytes(&gp, &est));
    assert_true(est >= 96 * 512 * 16);
    size_t h0 = heap_in_use();
    wr_grid *g;
    assert_ok(wr_grid_create(&gp, &g));
    size_t used = heap_in_use() - h0;
    int measure = heap_measurable();
    print_message("grid 96 x 512: estimate %zu bytes, heap growth %zu%s\n",
                  est, used, measure ? "" : " (not measurable here)");
    if (measure) {
        assert_true(used + 64 >= est);           /* every estimated byte */
        assert_true(used <= est + (512u << 10)); /* + FFTW plans (< 512 KiB) */
    }

    wr_params p;
    wr_params_default(&p);
    p.r_out = 50.0;
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 40;
    assert_ok(wr_gl_memory_bytes_for(g, &o, p.r_out, &gl_est));
    size_t base;
    assert_ok(wr_gl_memory_bytes(g, &base));
    assert_true(o.hoop != WR_GL_HOOP_NONLOCAL || gl_est > base);
    h0 = heap_in_use();
    wr_gl *gl;
    assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
    used = heap_in_use() - h0;
    print_message("GL functional: estimate %zu bytes, heap growth %zu\n",
                  gl_est, used);
    if (measure)
        assert_true(used + 1024 >= gl_est &&
                    used <= gl_est + (256u << 10)); /* + FFTW's plans: ring
                    plans and the minimiser's strided transforms (< 256 KiB) */

    wr_gl_min_options mo;
    assert_ok(wr_gl_min_options_default(&mo));
    assert_ok(wr_gl_minimize_memory_bytes(gl, &mo, &min_est));
    size_t n = 2 * 96 * 512;
    assert_true(min_est >= 8 * n * (2 * 10 + 6)); /* L-BFGS with 10 pairs */
    mo.memory = 0; /* NLopt's default subspace: much more storage */
    size_t min0;
    assert_ok(wr_gl_minimize_memory_bytes(gl, &mo, &min0));
    assert_true(min0 > min_est);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
}

static void test_budget_refusal(void **state)
{
    (void)state;
    wr_grid_params gp = grid_params(64, 256);
    size_t est;
    assert_ok(wr_grid_memory_bytes(&gp, &est));
    wr_set_memory_limit(est - 1);
    assert_int_equal(wr_memory_limit(), est - 1);
    wr_grid *g = (wr_grid *)&g; /* must be reset to NULL */
    size_t h0 = heap_in_use();
    assert_status(wr_grid_create(&gp, &g), WR_ENOMEM);
    assert_null(g);
    assert_int_equal(heap_in_use(), h0);
    char want[64];
    snprintf(want, sizeof want, "needs %zu bytes", est);
    assert_non_null(strstr(wr_last_error(), want));
    assert_non_null(strstr(wr_last_error(), "memory limit"));
    wr_set_memory_limit(est);
    assert_ok(wr_grid_create(&gp, &g));

    /* GL functional and minimisation under the same budget */
    wr_params p;
    wr_params_default(&p);
    p.r_out = 50.0;
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 40;
    wr_gl *gl = NULL;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_ENOMEM);
    assert_null(gl);
    assert_non_null(strstr(wr_last_error(), "GL functional"));
    wr_set_memory_limit(0);
    assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
    double complex *psi = malloc(64 * 256 * sizeof *psi);
    assert_non_null(psi);
    assert_ok(wr_gl_init_slaved(gl, psi));
    wr_gl_min_options mo;
    wr_gl_min_result r;
    size_t mest;
    assert_ok(wr_gl_min_options_default(&mo));
    assert_ok(wr_gl_minimize_memory_bytes(gl, &mo, &mest));
    wr_set_memory_limit(mest / 2);
    assert_status(wr_gl_minimize(gl, psi, &mo, &r), WR_ENOMEM);
    assert_non_null(strstr(wr_last_error(), "minimisation"));
    wr_set_memory_limit(0);
    free(psi);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
}

static void test_relax_estimate_and_budget(void **state)
{
    (void)state;
    wr_set_memory_limit(0);
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    wr_relax_options o;
    assert_ok(wr_relax_options_default(&o));
    o.nr = 64;
    o.ntheta = 128;
    size_t est;
    assert_ok(wr_relax_memory_bytes(&o, &est));
    /* with the preconditioner (default): 16 nr + 30 n + 27 nr nk doubles
     * of arrays (relax_state.c); the damped run (default with P) backs up
     * x, v, the momentum, F and P^-1 F (15 n) */
    size_t n = 64 * 128, nk = 128 / 2 + 1, run = 15 * n * sizeof(double);
    assert_true(est >= (16 * 64 + 30 * n + 27 * 64 * nk) * sizeof(double) + run);
    wr_relax_options od = o;
    od.precond = WR_RELAX_PRECOND_NONE;
    size_t est_diag;
    assert_ok(wr_relax_memory_bytes(&od, &est_diag));
    assert_true(est_diag >= (13 * 64 + 24 * n) * sizeof(double) +
                                6 * n * sizeof(double));
    assert_true(est_diag < est);
    size_t h0 = heap_in_use();
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    size_t used = heap_in_use() - h0;
    print_message("relaxer 64 x 128: estimate %zu bytes (handle %zu + run %zu),"
                  " heap growth of create %zu\n", est, est - run, run, used);
    if (heap_measurable())
        assert_true(used + 4096 >= est - run && used <= est - run + (512u << 10));
    /* a run needs its backup: refused below it, the handle untouched */
    char path[64];
    snprintf(path, sizeof path, "/tmp/wr_res_%d.wrc", (int)getpid());
    assert_ok(wr_relax_checkpoint_write(rx, path));
    wr_relax_run_options ro;
    assert_ok(wr_relax_run_options_default(&ro));
    ro.max_steps = 2;
    wr_set_memory_limit(run - 1);
    assert_status(wr_relax_run(rx, &ro, NULL), WR_ENOMEM);
    assert_non_null(strstr(wr_last_error(), "memory limit"));
    /* create and checkpoint read refuse over the budget */
    wr_relax *other = (wr_relax *)&other;
    assert_status(wr_relax_create(&p, &o, &other), WR_ENOMEM);
    assert_null(other);
    assert_status(wr_relax_checkpoint_read(path, &other), WR_ENOMEM);
    assert_null(other);
    wr_set_memory_limit(0);
    assert_status(wr_relax_run(rx, &ro, NULL), WR_EMAXITER);
    remove(path);
    wr_relax_destroy(rx);
}

static void *limit_in_thread(void *arg)
{
    size_t *seen = arg;
    seen[0] = wr_memory_limit(); /* not inherited: 0 */
    wr_set_memory_limit(12345);
    seen[1] = wr_memory_limit();
    return NULL;
}

static void test_budget_per_thread(void **state)
{
    (void)state;
    wr_set_memory_limit(1u << 20);
    size_t seen[2];
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, limit_in_thread, seen), 0);
    assert_int_equal(pthread_join(t, NULL), 0);
    assert_int_equal(seen[0], 0);
    assert_int_equal(seen[1], 12345);
    assert_int_equal(wr_memory_limit(), 1u << 20);
    wr_set_memory_limit(0);
}

static void test_allocation_failure_reported(void **state)
{
    (void)state;
    wr_set_memory_limit(0);
    wr_grid_params gp = grid_params((size_t)1 << 30, (size_t)1 << 20);
    size_t est;
    assert_ok(wr_grid_memory_bytes(&gp, &est));
    assert_true(est > ((size_t)1 << 54));
    wr_grid *g;
    assert_status(wr_grid_create(&gp, &g), WR_ENOMEM);
    assert_null(g);
    assert_non_null(strstr(wr_last_error(), "out of memory"));
    /* with a budget the refusal comes before any allocation */
    wr_set_memory_limit((size_t)1 << 30);
    assert_status(wr_grid_create(&gp, &g), WR_ENOMEM);
    assert_non_null(strstr(wr_last_error(), "memory limit"));
    wr_set_memory_limit(0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_estimates_match_heap),
        cmocka_unit_test(test_budget_refusal),
        cmocka_unit_test(test_relax_estimate_and_budget),
        cmocka_unit_test(test_budget_per_thread),
        cmocka_unit_test(test_allocation_failure_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
