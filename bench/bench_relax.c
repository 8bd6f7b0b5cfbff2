/* Benchmark of the explicit Foppl-von Karman relaxer (relax.h; docs/theory.md
 * Sec. 6): the preconditioned relaxer against plain FIRE (steps and
 * seconds to converge at five sizes up to 256 x 512, fitted exponents),
 * the step targets as medians over seeds 1, 2, 3 (P, P with the
 * hoop term, plain FIRE at 80 x 128; both P at 160 x 256),
 * then, for plain FIRE, steps per second and time to converge at three
 * sizes, FIRE
 * against damped velocity Verlet to the same force tolerance from the same
 * start, the cost of one step against the number of grid points N (fitted
 * exponent of t_step ~ N^a over a 64-fold range of N), and 1 vs 2 OpenMP
 * threads for a step (plain FIRE and the default preconditioned relaxer)
 * under the run's OpenMP wait policy (passive unless OMP_WAIT_POLICY says
 * otherwise: cli/omp_wait.h).
 *
 * Set-up: default parameters (tau = 6, Bo = 27, sqrt(Bo eps) = 0.01,
 * Y = 1e4, nu = 0.3) with R_out = 10, default relaxer options (Lame start
 * plus 1e-4 zeta noise, seed 1, stretched grid) at the given nr x ntheta;
 * convergence is force_inf <= 1e-4 (the default ftol; etol off).
 *
 * Output: table on stdout, build/bench/out/relax.json.  Without the
 * relaxer in the build it writes {"available": false}. */
#include <math.h>
#include <omp.h>

#include "bench_common.h"
#include "wrinkle.h"
#if defined(__has_include)
#if __has_include("wrinkle/relax.h")
#include "wrinkle/relax.h"
#define HAVE_RELAX 1
#endif
#endif

#ifndef HAVE_RELAX
int main(void)
{
    char path[512];
    FILE *f = bench_open("relax", path, sizeof path);
    if (!f)
        return 1;
    fputs("{\"available\": false}\n", f);
    printf("relaxer: not in this build\n");
    return fclose(f) != 0;
}
#else

#define FTOL 1e-4

/* Seed of the zeta perturbation of the handles made here (section 0b
 * varies it). */
static uint64_t bench_seed = 1;

static wr_relax *make_pc(size_t nr, size_t nt, wr_relax_integrator integ,
                         wr_relax_precond pc)
{
    wr_params p;
    wr_params_default(&p);
    p.r_out = 10.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    o.integrator = integ;
    o.precond = pc;
    o.seed = bench_seed;
    wr_relax *rx = NULL;
    if (wr_relax_create(&p, &o, &rx) != WR_OK) {
        fprintf(stderr, "bench_relax: %s\n", wr_last_error());
        return NULL;
    }
    return rx;
}

/* Today's path: diagonal masses. */
static wr_relax *make(size_t nr, size_t nt, wr_relax_integrator integ)
{
    return make_pc(nr, nt, integ, WR_RELAX_PRECOND_NONE);
}

typedef struct conv {
    double seconds;
    unsigned long steps;
    wr_relax_stop stop;
    double force;
} conv;

/* Relax from the start to force_inf <= FTOL (or the time cap). */
static int converge_pc(size_t nr, size_t nt, wr_relax_integrator integ,
                       wr_relax_precond pc, double cap,
                       unsigned long max_steps, conv *c)
{
    wr_relax *rx = make_pc(nr, nt, integ, pc);
    if (!rx)
        return -1;
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.ftol = FTOL;
    ro.etol = 0.0;
    ro.max_steps = max_steps;
    ro.max_seconds = cap;
    wr_relax_result r;
    double t0 = bench_now();
    wr_status s = wr_relax_run(rx, &ro, &r);
    c->seconds = bench_now() - t0;
    wr_relax_destroy(rx);
    if (s != WR_OK && s != WR_EMAXTIME && s != WR_EMAXITER) {
        fprintf(stderr, "bench_relax: %s\n", wr_last_error());
        return -1;
    }
    c->steps = (unsigned long)r.steps;
    c->stop = r.stop;
    c->force = r.force_inf;
    return 0;
}

static int converge_capped(size_t nr, size_t nt, wr_relax_integrator integ,
                           double cap, unsigned long max_steps, conv *c)
{
    return converge_pc(nr, nt, integ, WR_RELAX_PRECOND_NONE, cap, max_steps, c);
}

static int converge(size_t nr, size_t nt, wr_relax_integrator integ,
                    double cap, conv *c)
{
    return converge_capped(nr, nt, integ, cap, 100000000UL, c);
}

static const char *stop_name(wr_relax_stop s)
{
    return s == WR_RELAX_STOP_FORCE  ? "force"
           : s == WR_RELAX_STOP_TIME ? "time cap"
           : s == WR_RELAX_STOP_STEPS ? "step cap"
                                      : "other";
}

/* Least-squares slope of log y against log x. */
static double loglog_slope(const double *x, const double *y, int n)
{
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (int k = 0; k < n; k++) {
        mx += log(x[k]) / n;
        my += log(y[k]) / n;
    }
    for (int k = 0; k < n; k++) {
        sxy += (log(x[k]) - mx) * (log(y[k]) - my);
        sxx += (log(x[k]) - mx) * (log(x[k]) - mx);
    }
    return sxy / sxx;
}

/* 0. Preconditioned against plain relaxation, same case, five sizes: steps
 * and seconds to force_inf <= FTOL (1 thread).  The plain path is capped
 * (time) on the two finest grids: its figures there are lower bounds. */
static int bench_precond(bench_json *j, int quick, double cap)
{
    static const size_t cs[5][2] = {{24, 32}, {40, 64}, {80, 128}, {160, 256},
                                    {256, 512}};
    const int ns = quick ? 3 : 5;
    double npts[5], stp[5], sec[5];
    printf("Preconditioned (P, damped, the default) against plain FIRE "
           "(diagonal masses), 1 thread, to force_inf <= %g\n", FTOL);
    printf("%10s %9s %10s %10s %10s %9s %9s\n", "nr x nth", "P steps",
           "P seconds", "plain stp", "plain sec", "step rat", "time rat");
    bj_open(j, "precond", '[');
    for (int s = 0; s < ns; s++) {
        conv a, b;
        if (converge_pc(cs[s][0], cs[s][1], WR_RELAX_AUTO,
                        WR_RELAX_PRECOND_LINEAR, 10 * cap, 100000000UL, &a) != 0)
            return -1;
        double pcap = s >= 3 ? cap : 10 * cap;
        if (converge_pc(cs[s][0], cs[s][1], WR_RELAX_FIRE,
                        WR_RELAX_PRECOND_NONE, pcap, 100000000UL, &b) != 0)
            return -1;
        const int bound = b.stop != WR_RELAX_STOP_FORCE;
        npts[s] = (double)(cs[s][0] * cs[s][1]);
        stp[s] = (double)a.steps;
        sec[s] = a.seconds;
        printf("%4zux%-5zu %9lu %10.4g %s%9lu %10.4g %s%8.1f %s%8.1f\n",
               cs[s][0], cs[s][1], a.steps, a.seconds, bound ? ">" : " ",
               b.steps, b.seconds, bound ? ">" : " ",
               (double)b.steps / (double)a.steps, bound ? ">" : " ",
               b.seconds / a.seconds);
        bj_open(j, NULL, '{');
        bj_int(j, "nr", (long)cs[s][0]);
        bj_int(j, "ntheta", (long)cs[s][1]);
        bj_int(j, "precond_steps", (long)a.steps);
        bj_num(j, "precond_seconds", a.seconds);
        bj_str(j, "precond_stop", stop_name(a.stop));
        bj_int(j, "plain_steps", (long)b.steps);
        bj_num(j, "plain_seconds", b.seconds);
        bj_str(j, "plain_stop", stop_name(b.stop));
        bj_key(j, "plain_is_lower_bound");
        fputs(bound ? "true" : "false", j->f);
        bj_close(j, '}');
    }
    bj_close(j, ']');
    double es = loglog_slope(npts, stp, ns), et = loglog_slope(npts, sec, ns);
    printf("preconditioned: steps ~ N^%.3f, time to solution ~ N^%.3f over "
           "N = %.0f..%.0f\n", es, et, npts[0], npts[ns - 1]);
    bj_num(j, "precond_steps_exponent", es);
    bj_num(j, "precond_time_exponent", et);
    return 0;
}


static int cmp_ul(const void *a, const void *b)
{
    unsigned long x = *(const unsigned long *)a, y = *(const unsigned long *)b;
    return (x > y) - (x < y);
}

/* Median of three step counts. */
static unsigned long median3(const conv *c)
{
    unsigned long s[3] = {c[0].steps, c[1].steps, c[2].steps};
    qsort(s, 3, sizeof s[0], cmp_ul);
    return s[1];
}

/* 0b. The targets, median over seeds 1, 2, 3: steps of the
 * default P (linear), of P with the hoop term and of plain FIRE at
 * 80 x 128, the two P at 160 x 256; printed: FIRE / P at 80 x 128 (target
 * >= 20) and P(160 x 256) / P(80 x 128) (target <= 1.5).  Quick runs do
 * 80 x 128 only. */
static int bench_seeds(bench_json *j, int quick, double cap)
{
    static const wr_relax_precond pcs[2] = {WR_RELAX_PRECOND_LINEAR,
                                            WR_RELAX_PRECOND_HOOP};
    conv c[2][2][3], pl[3];
    const int ng = quick ? 1 : 2;
    for (int s = 0; s < 3; s++) {
        bench_seed = (uint64_t)s + 1;
        for (int g = 0; g < ng; g++)
            for (int k = 0; k < 2; k++)
                if (converge_pc(80u << g, 128u << g, WR_RELAX_AUTO, pcs[k],
                                10 * cap, 100000000UL, &c[k][g][s]) != 0)
                    return -1;
        if (converge_pc(80, 128, WR_RELAX_FIRE, WR_RELAX_PRECOND_NONE,
                        10 * cap, 100000000UL, &pl[s]) != 0)
            return -1;
    }
    bench_seed = 1;
    const unsigned long fire = median3(pl);
    printf("Steps to force_inf <= %g, seeds 1 2 3 (median), 1 thread\n", FTOL);
    printf("%-22s %24s %24s\n", "metric", "80x128", "160x256");
    bj_open(j, "seeds", '{');
    bj_int(j, "fire_80x128", (long)fire);
    printf("%-22s %7lu %7lu %7lu -> %5lu\n", "plain FIRE", pl[0].steps,
           pl[1].steps, pl[2].steps, fire);
    for (int k = 0; k < 2; k++) {
        const char *name = k ? "hoop" : "linear";
        unsigned long m[2] = {median3(c[k][0]), ng > 1 ? median3(c[k][1]) : 0};
        double sec = c[k][0][0].seconds + c[k][0][1].seconds +
                     c[k][0][2].seconds;
        printf("%-22s %7lu %7lu %7lu -> %5lu", k ? "P + hoop term" : "P (default)",
               c[k][0][0].steps, c[k][0][1].steps, c[k][0][2].steps, m[0]);
        if (ng > 1)
            printf("  %7lu %7lu %7lu -> %5lu", c[k][1][0].steps,
                   c[k][1][1].steps, c[k][1][2].steps, m[1]);
        printf("\n%-22s FIRE / P at 80x128: %.1fx (target >= 20)", "",
               (double)fire / (double)m[0]);
        if (ng > 1)
            printf(", 160x256 / 80x128: %.2fx (target <= 1.5)",
                   (double)m[1] / (double)m[0]);
        printf(", %.3g s for the three 80x128 runs\n", sec);
        bj_open(j, name, '{');
        bj_int(j, "steps_80x128", (long)m[0]);
        if (ng > 1)
            bj_int(j, "steps_160x256", (long)m[1]);
        bj_num(j, "fire_ratio_80x128", (double)fire / (double)m[0]);
        if (ng > 1)
            bj_num(j, "doubling_ratio", (double)m[1] / (double)m[0]);
        bj_num(j, "seconds_80x128", sec);
        bj_close(j, '}');
    }
    bj_close(j, '}');
    return 0;
}

/* A kernel: `steps` more relaxer steps on one handle, no tolerance. */
typedef struct step_ctx {
    wr_relax *rx;
    unsigned long done;
    int threads;
} step_ctx;

static int k_steps(void *v)
{
    step_ctx *x = v;
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.ftol = 0.0;
    ro.etol = 0.0;
    ro.max_steps = x->done + 10;
    wr_relax_result r;
    omp_set_num_threads(x->threads);
    wr_status s = wr_relax_run(x->rx, &ro, &r);
    x->done = (unsigned long)r.steps;
    return !(s == WR_OK || s == WR_EMAXITER);
}

static void conv_json(bench_json *j, const char *key, const conv *c, int n)
{
    double t[16];
    for (int k = 0; k < n; k++)
        t[k] = c[k].seconds;
    bj_stat(j, key, bench_stats(t, n));
}

int main(int argc, char **argv)
{
    (void)argc;
    cli_passive_openmp(argv); /* omp_wait.h, via bench_common.h */
    int quick = bench_quick(), runs = quick ? 1 : 3;
    double tmin = quick ? 0.05 : 0.25, cap = quick ? 10.0 : 120.0;
    char path[512], nb[128];
    FILE *f = bench_open(bench_name("relax", nb, sizeof nb), path,
                         sizeof path);
    if (!f)
        return 1;
    bench_json j = {f, 1};
    bj_open(&j, NULL, '{');
    bj_key(&j, "available");
    fputs("true", f);
    bj_num(&j, "ftol", FTOL);
    bj_num(&j, "r_out", 10.0);
    omp_set_num_threads(1);
    if (bench_threads_only())
        goto threads;
    if (bench_precond(&j, quick, cap) != 0 || bench_seeds(&j, quick, cap) != 0)
        return 1;

    /* 1. steps per second and time to converge (FIRE), three sizes */
    static const size_t cs[3][2] = {{24, 32}, {40, 64}, {80, 128}};
    printf("Relaxer (plain FIRE, 1 thread) to force_inf <= %g, median of %d runs\n",
           FTOL, runs);
    printf("%10s %10s %8s %12s %10s\n", "nr x nth", "seconds", "steps",
           "steps/s", "stop");
    bj_open(&j, "sizes", '[');
    for (int s = 0; s < (quick ? 2 : 3); s++) {
        conv c[16];
        double sps[16];
        for (int r = 0; r < runs; r++) {
            if (converge(cs[s][0], cs[s][1], WR_RELAX_FIRE, cap, &c[r]) != 0)
                return 1;
            sps[r] = (double)c[r].steps / c[r].seconds;
        }
        bench_stat st = bench_stats(sps, runs);
        double tt[16];
        for (int r = 0; r < runs; r++)
            tt[r] = c[r].seconds;
        printf("%4zux%-5zu %10.4g %8lu %12.4g %10s\n", cs[s][0], cs[s][1],
               bench_stats(tt, runs).median, c[0].steps, st.median,
               stop_name(c[0].stop));
        bj_open(&j, NULL, '{');
        bj_int(&j, "nr", (long)cs[s][0]);
        bj_int(&j, "ntheta", (long)cs[s][1]);
        bj_stat(&j, "steps_per_second", st);
        conv_json(&j, "converge_seconds", c, runs);
        bj_int(&j, "converge_steps", (long)c[0].steps);
        bj_str(&j, "converge_stop", stop_name(c[0].stop));
        bj_num(&j, "final_force_inf", c[0].force);
        bj_close(&j, '}');
    }
    bj_close(&j, ']');

    /* 2. FIRE against damped dynamics, same start and tolerance */
    size_t nr = 40, nt = 64;
    conv cf[16], cd[16];
    for (int r = 0; r < runs; r++)
        if (converge(nr, nt, WR_RELAX_FIRE, cap, &cf[r]) != 0 ||
            converge(nr, nt, WR_RELAX_DAMPED, cap, &cd[r]) != 0)
            return 1;
    double ratio = (double)cd[0].steps / (double)cf[0].steps;
    printf("FIRE vs damped at %zux%zu: %lu vs %lu steps (%.2fx fewer), "
           "%.3g s vs %.3g s (damped stop: %s)\n", nr, nt, cf[0].steps,
           cd[0].steps, ratio, cf[0].seconds, cd[0].seconds,
           stop_name(cd[0].stop));
    bj_open(&j, "compare", '{');
    bj_int(&j, "nr", (long)nr);
    bj_int(&j, "ntheta", (long)nt);
    bj_int(&j, "fire_steps", (long)cf[0].steps);
    bj_int(&j, "damped_steps", (long)cd[0].steps);
    bj_str(&j, "damped_stop", stop_name(cd[0].stop));
    bj_num(&j, "step_ratio", ratio);
    conv_json(&j, "fire_seconds", cf, runs);
    conv_json(&j, "damped_seconds", cd, runs);
    bj_close(&j, '}');

    /* ... and once on a finer grid, where damped dynamics is capped at
     * 10x FIRE's steps (it needs far more): a lower bound on the ratio. */
    if (!quick) {
        conv lf, ld;
        if (converge(64, 96, WR_RELAX_FIRE, cap, &lf) != 0 ||
            converge_capped(64, 96, WR_RELAX_DAMPED, cap, 10 * lf.steps,
                            &ld) != 0)
            return 1;
        int bound = ld.stop != WR_RELAX_STOP_FORCE;
        double lr = (double)ld.steps / (double)lf.steps;
        printf("FIRE vs damped at 64x96: %lu vs %s%lu steps (%s%.2fx fewer; "
               "damped stop: %s, force_inf %.3g)\n", lf.steps,
               bound ? "> " : "", ld.steps, bound ? "> " : "", lr,
               stop_name(ld.stop), ld.force);
        bj_open(&j, "compare_fine", '{');
        bj_int(&j, "nr", 64);
        bj_int(&j, "ntheta", 96);
        bj_int(&j, "fire_steps", (long)lf.steps);
        bj_int(&j, "damped_steps", (long)ld.steps);
        bj_str(&j, "damped_stop", stop_name(ld.stop));
        bj_num(&j, "damped_final_force_inf", ld.force);
        bj_num(&j, "step_ratio", lr);
        bj_key(&j, "step_ratio_is_lower_bound");
        fputs(bound ? "true" : "false", f);
        bj_num(&j, "fire_seconds", lf.seconds);
        bj_num(&j, "damped_seconds", ld.seconds);
        bj_close(&j, '}');
    }

    /* 3. cost per step against N (1 thread), interleaved */
    static const size_t ss[4][2] = {{32, 64}, {64, 128}, {128, 256},
                                    {256, 512}};
    int nsz = quick ? 3 : 4;
    step_ctx sc[4];
    bench_fn fn[4];
    void *cx[4];
    for (int s = 0; s < nsz; s++) {
        if (!(sc[s].rx = make(ss[s][0], ss[s][1], WR_RELAX_FIRE)))
            return 1;
        sc[s].done = 0;
        sc[s].threads = 1;
        fn[s] = k_steps;
        cx[s] = &sc[s];
    }
    bench_stat st[4], cp[4];
    if (bench_interleaved(nsz, fn, cx, quick ? 3 : 5, tmin, st, cp) != 0) {
        fprintf(stderr, "bench_relax: %s\n", wr_last_error());
        return 1;
    }
    double lx[4], ly[4], lyc[4], mx = 0, my = 0, myc = 0, sxy = 0, sxyc = 0,
           sxx = 0;
    bj_open(&j, "scaling", '{');
    bj_open(&j, "sizes", '[');
    for (int s = 0; s < nsz; s++) {
        double n = (double)(ss[s][0] * ss[s][1]);
        bench_stat one = bench_scale(st[s], 0.1); /* 10 steps per call */
        bench_stat onec = bench_scale(cp[s], 0.1);
        lx[s] = log(n);
        ly[s] = log(one.median);
        lyc[s] = log(onec.median);
        mx += lx[s] / nsz;
        my += ly[s] / nsz;
        myc += lyc[s] / nsz;
        printf("step %4zux%-5zu (N = %7.0f): %.4g s, %.1f ns per point\n",
               ss[s][0], ss[s][1], n, one.median, 1e9 * one.median / n);
        bj_open(&j, NULL, '{');
        bj_int(&j, "nr", (long)ss[s][0]);
        bj_int(&j, "ntheta", (long)ss[s][1]);
        bj_int(&j, "points", (long)n);
        bj_stat(&j, "step_s", one);
        bj_stat(&j, "step_cpu_s", onec);
        bj_num(&j, "ns_per_point", 1e9 * one.median / n);
        bj_close(&j, '}');
        wr_relax_destroy(sc[s].rx);
    }
    bj_close(&j, ']');
    for (int s = 0; s < nsz; s++) {
        sxy += (lx[s] - mx) * (ly[s] - my);
        sxyc += (lx[s] - mx) * (lyc[s] - myc);
        sxx += (lx[s] - mx) * (lx[s] - mx);
    }
    double expo = sxy / sxx;
    printf("cost per step ~ N^%.3f (CPU time: N^%.3f) over N = %zu..%zu\n",
           expo, sxyc / sxx,
           ss[0][0] * ss[0][1], ss[nsz - 1][0] * ss[nsz - 1][1]);
    bj_num(&j, "exponent", expo);
    bj_num(&j, "exponent_cpu", sxyc / sxx);
    bj_int(&j, "n_min", (long)(ss[0][0] * ss[0][1]));
    bj_int(&j, "n_max", (long)(ss[nsz - 1][0] * ss[nsz - 1][1]));
    bj_close(&j, '}');

    /* 4. 1 vs 2 threads for a step at 160 x 256: plain FIRE (diagonal
     * masses; the figure of earlier runs) and the default relaxer (the
     * preconditioner, damped dynamics, in-plane elimination, a refresh of
     * P every 100 steps), the four kernels interleaved. */
threads:;
    step_ctx t1 = {make(160, 256, WR_RELAX_FIRE), 0, 1};
    step_ctx t2 = {make(160, 256, WR_RELAX_FIRE), 0, 2};
    step_ctx p1 = {make_pc(160, 256, WR_RELAX_AUTO, WR_RELAX_PRECOND_LINEAR),
                   0, 1};
    step_ctx p2 = {make_pc(160, 256, WR_RELAX_AUTO, WR_RELAX_PRECOND_LINEAR),
                   0, 2};
    if (!t1.rx || !t2.rx || !p1.rx || !p2.rx)
        return 1;
    bench_fn tf[4] = {k_steps, k_steps, k_steps, k_steps};
    void *tc[4] = {&t1, &t2, &p1, &p2};
    bench_stat ts[4];
    if (bench_interleaved(4, tf, tc, quick ? 3 : 7, tmin, ts, NULL) != 0)
        return 1;
    for (int k = 0; k < 4; k++)
        ts[k] = bench_scale(ts[k], 0.1);
    printf("step at 160x256 (OMP_WAIT_POLICY %s), plain FIRE: %.4g s "
           "(1 thread), %.4g s (2 threads), speed-up %.2f\n",
           bench_wait_policy(), ts[0].median, ts[1].median,
           ts[0].median / ts[1].median);
    printf("step at 160x256 (OMP_WAIT_POLICY %s), default (P, damped): "
           "%.4g s (1 thread), %.4g s (2 threads), speed-up %.2f\n",
           bench_wait_policy(), ts[2].median, ts[3].median,
           ts[2].median / ts[3].median);
    bj_open(&j, "threads", '{');
    bj_str(&j, "wait_policy", bench_wait_policy());
    bj_int(&j, "nr", 160);
    bj_int(&j, "ntheta", 256);
    bj_stat(&j, "step_1_s", ts[0]);
    bj_stat(&j, "step_2_s", ts[1]);
    bj_num(&j, "speedup", ts[0].median / ts[1].median);
    bj_stat(&j, "precond_step_1_s", ts[2]);
    bj_stat(&j, "precond_step_2_s", ts[3]);
    bj_num(&j, "precond_speedup", ts[2].median / ts[3].median);
    bj_close(&j, '}');
    wr_relax_destroy(t1.rx);
    wr_relax_destroy(t2.rx);
    wr_relax_destroy(p1.rx);
    wr_relax_destroy(p2.rx);
    bj_close(&j, '}');
    fputc('\n', f);
    return fclose(f) != 0;
}
#endif
