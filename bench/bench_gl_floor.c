/* Benchmark of the Ginzburg-Landau energy + exact gradient (gl.h, the
 * discrete Eqs. 10, 15, 16) against its FFT floor, and its 1 vs 2 thread
 * speed-up.
 *
 * One wr_gl_eval with gradient executes exactly four batched FFTs (all nr
 * rings at once, length ntheta, complex in place, src/gl/gl_energy.c):
 * forward + backward for D Psi, forward + backward for D^T T.  The floor
 * kernel executes the grid's own two plans (src/core/grid_private.h; made with
 * FFTW_MEASURE, plan_measure = 1) twice on two scratch buffers of the same
 * alignment, nothing else, in the same process and interleaved with the
 * evaluation runs.  The value-only evaluation needs two of them.
 *
 * Sizes nr x ntheta = 64x256 ... 512x2048 on [1, 3], Lame background of
 * the default parameters (tau = 6, Bo = 27, sqrt(Bo eps) = 0.01, Y = 1e4),
 * carrier 104 (m_bar at r = 2), default options, Psi = slaved amplitude +
 * 10% complex noise.  Threads: OMP_NUM_THREADS-independent; for n = 1, 2
 * the grid is planned after fftw_plan_with_nthreads(n) and
 * omp_set_num_threads(n) is set, at 256 x 1024.
 *
 * Output: table on stdout, build/bench/out/gl_floor.json.
 *
 * Whole-process mode (for timing from outside, e.g. /usr/bin/time):
 * WR_BENCH_KERNEL=eval|floor|setup [WR_BENCH_CALLS=N] builds the
 * 256 x 1024 problem, runs N (default 400) energy+gradient evaluations or
 * N floor kernels (four FFTs) or nothing, prints the last energy and exits;
 * (t_eval - t_setup) / (t_floor - t_setup) is then the ratio to the floor. */
#include <complex.h>
#include <fftw3.h>
#include <omp.h>

#include "bench_common.h"
#include "grid_private.h"
#include "wrinkle.h"

typedef struct eval_ctx {
    wr_gl *gl;
    const wr_grid *g;
    double complex *psi, *grad;
    double complex *a, *b; /* floor buffers */
    long calls;
} eval_ctx;

static int k_eval_grad(void *c)
{
    eval_ctx *x = c;
    wr_gl_energy e;
    return wr_gl_eval(x->gl, x->psi, &e, x->grad) != WR_OK;
}

static int k_eval_value(void *c)
{
    eval_ctx *x = c;
    wr_gl_energy e;
    return wr_gl_eval(x->gl, x->psi, &e, NULL) != WR_OK;
}

/* Unnormalised forward + backward multiplies by ntheta: refill the
 * buffers every 32 calls (one copy per 128 FFTs) to stay far from
 * overflow. */
static void refill(eval_ctx *x)
{
    size_t n = x->g->nr * x->g->ntheta;
    if (x->calls++ % 32 == 0) {
        memcpy(x->a, x->psi, n * sizeof *x->a);
        memcpy(x->b, x->psi, n * sizeof *x->b);
    }
}

static int k_floor4(void *c)
{
    eval_ctx *x = c;
    refill(x);
    fftw_execute_dft(x->g->fwd, (fftw_complex *)x->a, (fftw_complex *)x->a);
    fftw_execute_dft(x->g->bwd, (fftw_complex *)x->a, (fftw_complex *)x->a);
    fftw_execute_dft(x->g->fwd, (fftw_complex *)x->b, (fftw_complex *)x->b);
    fftw_execute_dft(x->g->bwd, (fftw_complex *)x->b, (fftw_complex *)x->b);
    return 0;
}

static int k_floor2(void *c)
{
    eval_ctx *x = c;
    refill(x);
    fftw_execute_dft(x->g->fwd, (fftw_complex *)x->a, (fftw_complex *)x->a);
    fftw_execute_dft(x->g->bwd, (fftw_complex *)x->a, (fftw_complex *)x->a);
    return 0;
}

/* Control for the thread figures: a trivially parallel loop with no
 * memory traffic (a harmonic sum), whose 2-thread speed-up is what the
 * machine offers at the moment (about 2 on an idle 2-core machine). */
static volatile double control_sink;

static int k_control(void *c)
{
    (void)c;
    double s = 0.0;
#pragma omp parallel for reduction(+ : s) schedule(static)
    for (long i = 0; i < 4000000L; i++)
        s += 1.0 / (double)(i + 1);
    control_sink = s;
    return 0;
}

static void ctx_free(eval_ctx *x)
{
    wr_gl_destroy(x->gl);
    wr_grid_destroy((wr_grid *)x->g);
    free(x->psi);
    free(x->grad);
    wr_grid_priv_free(x->a);
    wr_grid_priv_free(x->b);
    memset(x, 0, sizeof *x);
}

static int ctx_make(eval_ctx *x, size_t nr, size_t nt)
{
    memset(x, 0, sizeof *x);
    size_t n = nr * nt;
    x->psi = malloc(n * sizeof *x->psi);
    x->grad = malloc(n * sizeof *x->grad);
    x->a = wr_grid_priv_alloc(n);
    x->b = wr_grid_priv_alloc(n);
    wr_grid *g = NULL;
    int bad = !x->psi || !x->grad || !x->a || !x->b ||
              bench_gl_problem(nr, nt, 1, &g, &x->gl, x->psi) != WR_OK;
    x->g = g;
    if (bad) {
        ctx_free(x);
        return -1;
    }
    return 0;
}

static void set_threads(int n)
{
    fftw_plan_with_nthreads(n);
    omp_set_num_threads(n);
}

static int kernel_mode(const char *k)
{
    const char *c = getenv("WR_BENCH_CALLS");
    long n = c ? atol(c) : 400;
    set_threads(1);
    eval_ctx x;
    if (ctx_make(&x, 256, 1024) != 0) {
        fprintf(stderr, "bench_gl_floor: %s\n", wr_last_error());
        return 1;
    }
    int floor = !strcmp(k, "floor"), setup = !strcmp(k, "setup");
    if (!floor && !setup && strcmp(k, "eval") != 0) {
        fprintf(stderr, "bench_gl_floor: WR_BENCH_KERNEL=%s is not eval, "
                "floor or setup\n", k);
        return 2;
    }
    for (long i = 0; i < (setup ? 0 : n); i++)
        if ((floor ? k_floor4 : k_eval_grad)(&x) != 0)
            return 1;
    wr_gl_energy e;
    wr_gl_eval(x.gl, x.psi, &e, NULL);
    printf("%s x %ld: E = %.17g\n", k, setup ? 0 : n, e.total);
    ctx_free(&x);
    return 0;
}

int main(int argc, char **argv)
{
    (void)argc;
    cli_passive_openmp(argv); /* omp_wait.h, via bench_common.h */
    const char *kern = getenv("WR_BENCH_KERNEL");
    if (kern)
        return fftw_init_threads() ? kernel_mode(kern) : 1;
    static const size_t sizes[4][2] = {
        {64, 256}, {128, 512}, {256, 1024}, {512, 2048}};
    int quick = bench_quick(), runs = quick ? 3 : 9;
    double tmin = quick ? 0.02 : 0.12;
    if (!fftw_init_threads()) {
        fprintf(stderr, "bench_gl_floor: fftw_init_threads failed\n");
        return 1;
    }
    set_threads(1);
    char path[512], nb[128];
    FILE *f = bench_open(bench_name("gl_floor", nb, sizeof nb), path,
                         sizeof path);
    if (!f)
        return 1;
    bench_json j = {f, 1};
    bj_open(&j, NULL, '{');
    bj_str(&j, "fftw_version", fftw_version);
    bj_str(&j, "planner", "FFTW_MEASURE (wr_grid_params.plan_measure = 1)");
    bj_int(&j, "ffts_per_eval_with_gradient", 4);
    bj_int(&j, "ffts_per_eval_value_only", 2);
    bj_open(&j, "sizes", '[');
    if (!bench_threads_only()) {
        printf("GL energy+gradient against the FFT floor (1 thread; median "
               "of %d runs)\n", runs);
        printf("%10s %12s %10s %12s %8s %12s %12s %8s %10s\n", "nr x nth",
               "eval+grad s", "ns/point", "floor(4) s", "ratio", "value s",
               "floor(2) s", "ratio", "cpu ratio");
    }
    for (int s = 0; s < (bench_threads_only() ? 0 : 4); s++) {
        size_t nr = sizes[s][0], nt = sizes[s][1];
        eval_ctx x;
        if (ctx_make(&x, nr, nt) != 0) {
            fprintf(stderr, "bench_gl_floor: %s\n", wr_last_error());
            return 1;
        }
        bench_fn fn[4] = {k_eval_grad, k_floor4, k_eval_value, k_floor2};
        void *cx[4] = {&x, &x, &x, &x};
        bench_stat st[4], cp[4];
        if (bench_interleaved(4, fn, cx, runs, tmin, st, cp) != 0) {
            fprintf(stderr, "bench_gl_floor: %s\n", wr_last_error());
            return 1;
        }
        double npt = (double)(nr * nt);
        printf("%4zux%-5zu %12.4g %10.2f %12.4g %8.2f %12.4g %12.4g %8.2f "
               "%10.2f\n", nr, nt, st[0].median, 1e9 * st[0].median / npt,
               st[1].median, st[0].median / st[1].median, st[2].median,
               st[3].median, st[2].median / st[3].median,
               cp[0].median / cp[1].median);
        bj_open(&j, NULL, '{');
        bj_int(&j, "nr", (long)nr);
        bj_int(&j, "ntheta", (long)nt);
        bj_int(&j, "points", (long)(nr * nt));
        bj_stat(&j, "eval_grad_s", st[0]);
        bj_stat(&j, "eval_grad_ns_per_point", bench_scale(st[0], 1e9 / npt));
        bj_stat(&j, "fft_floor_grad_s", st[1]);
        bj_num(&j, "ratio_grad", st[0].median / st[1].median);
        bj_stat(&j, "eval_value_s", st[2]);
        bj_stat(&j, "fft_floor_value_s", st[3]);
        bj_num(&j, "ratio_value", st[2].median / st[3].median);
        bj_stat(&j, "eval_grad_cpu_s", cp[0]);
        bj_stat(&j, "fft_floor_grad_cpu_s", cp[1]);
        bj_num(&j, "ratio_grad_cpu", cp[0].median / cp[1].median);
        bj_close(&j, '}');
        ctx_free(&x);
    }
    bj_close(&j, ']');

    /* Threads: two objects planned with 1 and 2 FFTW threads, interleaved. */
    size_t nr = 256, nt = 1024;
    eval_ctx x1, x2;
    set_threads(1);
    int bad = ctx_make(&x1, nr, nt);
    set_threads(2);
    bad |= ctx_make(&x2, nr, nt);
    if (bad) {
        fprintf(stderr, "bench_gl_floor: %s\n", wr_last_error());
        return 1;
    }
    bench_stat st[6];
    bench_fn fn[6] = {k_eval_grad, k_floor4, k_eval_grad, k_floor4,
                      k_control, k_control};
    void *cx[6] = {&x1, &x1, &x2, &x2, NULL, NULL};
    /* omp_set_num_threads is per calling thread and the kernels do not
     * change it, so time the 1-thread pair, then the 2-thread pair, in
     * alternating rounds. */
    double t[6][64];
    long calls[6];
    static const int nth[6] = {1, 1, 2, 2, 1, 2};
    for (int k = 0; k < 6; k++) {
        set_threads(nth[k]);
        calls[k] = bench_calibrate(fn[k], cx[k], tmin);
    }
    for (int r = 0; r < runs; r++)
        for (int k = 0; k < 6; k++) {
            omp_set_num_threads(nth[k]);
            t[k][r] = bench_run(fn[k], cx[k], calls[k]);
        }
    for (int k = 0; k < 6; k++)
        st[k] = bench_stats(t[k], runs);
    printf("threads at %zux%zu (OMP_WAIT_POLICY %s): eval+grad %.4g s (1) "
           "%.4g s (2), speed-up %.2f; FFT floor %.4g s (1) %.4g s (2), "
           "speed-up %.2f\n", nr, nt, bench_wait_policy(), st[0].median,
           st[2].median, st[0].median / st[2].median, st[1].median,
           st[3].median, st[1].median / st[3].median);
    bj_open(&j, "threads", '{');
    bj_str(&j, "wait_policy", bench_wait_policy());
    bj_int(&j, "nr", (long)nr);
    bj_int(&j, "ntheta", (long)nt);
    bj_stat(&j, "eval_grad_1_s", st[0]);
    bj_stat(&j, "eval_grad_2_s", st[2]);
    bj_num(&j, "speedup_eval", st[0].median / st[2].median);
    bj_stat(&j, "fft_floor_1_s", st[1]);
    bj_stat(&j, "fft_floor_2_s", st[3]);
    bj_num(&j, "speedup_floor", st[1].median / st[3].median);
    bj_stat(&j, "control_1_s", st[4]);
    bj_stat(&j, "control_2_s", st[5]);
    bj_num(&j, "speedup_control", st[4].median / st[5].median);
    printf("control (trivially parallel loop): speed-up %.2f with 2 "
           "threads\n", st[4].median / st[5].median);
    bj_close(&j, '}');
    bj_close(&j, '}');
    fputc('\n', f);
    ctx_free(&x1);
    ctx_free(&x2);
    if (fclose(f) != 0) {
        fprintf(stderr, "bench_gl_floor: cannot write %s\n", path);
        return 1;
    }
    fftw_cleanup_threads();
    return 0;
}
