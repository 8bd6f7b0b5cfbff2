/* Shared helpers of the benchmark programs (bench/bench_*.c, run by
 * scripts/bench.sh): a monotonic clock, interleaved repeated timing runs
 * with median / min / max, and a tiny JSON writer.  Each program prints a
 * human-readable table on stdout and writes its figures to
 * $WR_BENCH_OUT/<name>.json (default build/bench/out), which
 * bench/collect.py merges into bench/results.json.  Not part of the
 * library.  Like the `wrinkle` tool, every program starts with
 * cli_passive_openmp(argv) (cli/omp_wait.h): OpenMP threads wait passively
 * unless OMP_WAIT_POLICY is set (OMP_WAIT_POLICY=active measures
 * spinning barriers). */
#ifndef WRINKLE_BENCH_COMMON_H
#define WRINKLE_BENCH_COMMON_H

#include <complex.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>

#include "omp_wait.h" /* cli/: passive OpenMP waiting by default */
#include "wrinkle.h"

/* The GL problem of every benchmark: the defect-rich Lamé case of
 * wr_params_default() on nr radii uniform in [1, 3] and nt angles, carrier
 * 104, and, if psi is not NULL, the start field (slaved amplitude plus 10%
 * seeded noise).  On failure nothing is left allocated. */
static inline wr_status bench_gl_problem(size_t nr, size_t nt,
                                         int plan_measure, wr_grid **g,
                                         wr_gl **gl, double complex *psi)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = nr;
    gp.ntheta = nt;
    gp.r_min = 1.0;
    gp.r_max = 3.0;
    gp.plan_measure = plan_measure;
    wr_params p;
    wr_params_default(&p);
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the problem of earlier results, and the
                                    NumPy reference's functional */
    o.carrier = 104;
    *g = NULL;
    *gl = NULL;
    wr_status s = wr_grid_create(&gp, g);
    if (s == WR_OK)
        s = wr_gl_create_lame(*g, &p, &o, gl);
    if (s == WR_OK && psi)
        s = wr_gl_init_slaved(*gl, psi);
    if (s == WR_OK && psi)
        s = wr_gl_init_random(*g, 0.1 * wr_gl_psi_scale(*gl), 1, 1, psi);
    if (s != WR_OK) {
        wr_gl_destroy(*gl);
        wr_grid_destroy(*g);
        *g = NULL;
        *gl = NULL;
    }
    return s;
}

static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU seconds of the whole process (all threads).  For a single-threaded
 * kernel this is the time it would take on an otherwise idle core: on a
 * loaded machine the wall time also counts the time slices other jobs
 * got, so single-thread figures are reported both ways. */
static inline double bench_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Median, min and max of n samples (n >= 1). */
typedef struct bench_stat {
    double median, min, max;
    int runs;
} bench_stat;

static int bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static inline bench_stat bench_stats(const double *v, int n)
{
    double s[64];
    bench_stat r = {0.0, 0.0, 0.0, n};
    if (n < 1 || n > 64)
        return r;
    memcpy(s, v, (size_t)n * sizeof *s);
    qsort(s, (size_t)n, sizeof *s, bench_cmp);
    r.min = s[0];
    r.max = s[n - 1];
    r.median = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    return r;
}

static inline bench_stat bench_scale(bench_stat s, double f)
{
    s.median *= f;
    s.min *= f;
    s.max *= f;
    return s;
}

/* A timed kernel: one call of fn(ctx) is one unit of work. */
typedef int (*bench_fn)(void *ctx);

/* Wall seconds per call of `calls` back-to-back calls (< 0 if a call
 * failed); *cpu (may be NULL) gets process CPU seconds per call. */
static inline double bench_run_cpu(bench_fn fn, void *ctx, long calls,
                                   double *cpu)
{
    double c0 = bench_cpu(), t0 = bench_now();
    for (long c = 0; c < calls; c++)
        if (fn(ctx) != 0)
            return -1.0;
    double t = (bench_now() - t0) / (double)calls;
    if (cpu)
        *cpu = (bench_cpu() - c0) / (double)calls;
    return t;
}

static inline double bench_run(bench_fn fn, void *ctx, long calls)
{
    return bench_run_cpu(fn, ctx, calls, NULL);
}

/* Number of calls that makes one run last about tmin seconds (>= 2). */
static inline long bench_calibrate(bench_fn fn, void *ctx, double tmin)
{
    double t = bench_run(fn, ctx, 1); /* also a warm-up */
    if (t < 0)
        return -1;
    t = bench_run(fn, ctx, 2);
    if (t <= 0)
        return 1000;
    long c = (long)(tmin / t) + 1;
    return c < 2 ? 2 : c;
}

/* Interleaved timing of nk kernels: runs rounds, each running every
 * kernel once for its calibrated number of calls, so that a change of
 * machine load affects all kernels alike.  out[k] gets wall seconds per
 * call, cpu[k] (cpu may be NULL) process CPU seconds per call.  Returns 0,
 * or -1 if a kernel failed. */
static inline int bench_interleaved(int nk, bench_fn *fn, void **ctx,
                                    int runs, double tmin, bench_stat *out,
                                    bench_stat *cpu)
{
    long calls[8];
    double t[8][64], c[8][64];
    if (nk > 8 || runs > 64)
        return -1;
    for (int k = 0; k < nk; k++)
        if ((calls[k] = bench_calibrate(fn[k], ctx[k], tmin)) < 0)
            return -1;
    for (int r = 0; r < runs; r++)
        for (int k = 0; k < nk; k++)
            if ((t[k][r] = bench_run_cpu(fn[k], ctx[k], calls[k],
                                         &c[k][r])) < 0)
                return -1;
    for (int k = 0; k < nk; k++) {
        out[k] = bench_stats(t[k], runs);
        if (cpu)
            cpu[k] = bench_stats(c[k], runs);
    }
    return 0;
}

/* Repetitions and run length; WR_BENCH_QUICK=1 shortens everything (for a
 * smoke test, not for quoting). */
static inline int bench_quick(void)
{
    const char *q = getenv("WR_BENCH_QUICK");
    return q && strcmp(q, "1") == 0;
}

/* The OpenMP wait policy of this run, lower case: "passive" (the default,
 * cli/omp_wait.h), "active", or "default" (libgomp's own: spinning for a
 * while, then sleeping) when OMP_WAIT_POLICY is unset or empty. */
static inline const char *bench_wait_policy(void)
{
    const char *w = getenv("OMP_WAIT_POLICY");
    if (!w || !*w)
        return "default";
    if (!strcasecmp(w, "passive"))
        return "passive";
    if (!strcasecmp(w, "active"))
        return "active";
    return "other";
}

/* WR_BENCH_THREADS_ONLY=1: only the 1 vs 2 thread figures, written to
 * <name>_threads_<policy>.json (scripts/bench.sh reruns them with
 * OMP_WAIT_POLICY=active for comparison: on a loaded machine a spinning
 * OpenMP thread whose partner is descheduled wastes its time slice at
 * every barrier). */
static inline int bench_threads_only(void)
{
    const char *q = getenv("WR_BENCH_THREADS_ONLY");
    return q && strcmp(q, "1") == 0;
}

static inline const char *bench_name(const char *base, char *buf, size_t cap)
{
    if (!bench_threads_only())
        return base;
    snprintf(buf, cap, "%s_threads_%s", base, bench_wait_policy());
    return buf;
}

/* ---- JSON output ---------------------------------------------------- */

typedef struct bench_json {
    FILE *f;
    int first; /* no comma before the next member */
} bench_json;

static inline FILE *bench_open(const char *name, char *path, size_t cap)
{
    const char *dir = getenv("WR_BENCH_OUT");
    if (!dir || !*dir)
        dir = "build/bench/out";
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "%s: cannot create %s: %s\n", name, dir,
                strerror(errno));
        return NULL;
    }
    snprintf(path, cap, "%s/%s.json", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "%s: cannot write %s: %s\n", name, path,
                strerror(errno));
    return f;
}

static inline void bj_sep(bench_json *j)
{
    if (!j->first)
        fputs(", ", j->f);
    j->first = 0;
}

static inline void bj_key(bench_json *j, const char *key)
{
    bj_sep(j);
    if (key)
        fprintf(j->f, "\"%s\": ", key);
}

static inline void bj_open(bench_json *j, const char *key, char brace)
{
    bj_key(j, key);
    fputc(brace, j->f);
    j->first = 1;
}

static inline void bj_close(bench_json *j, char brace)
{
    fputc(brace, j->f);
    j->first = 0;
}

static inline void bj_num(bench_json *j, const char *key, double v)
{
    bj_key(j, key);
    if (v == v && v - v == 0)
        fprintf(j->f, "%.6g", v);
    else
        fputs("null", j->f);
}

static inline void bj_int(bench_json *j, const char *key, long v)
{
    bj_key(j, key);
    fprintf(j->f, "%ld", v);
}

static inline void bj_str(bench_json *j, const char *key, const char *s)
{
    bj_key(j, key);
    fputc('"', j->f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', j->f);
        if ((unsigned char)*s >= 0x20)
            fputc(*s, j->f);
    }
    fputc('"', j->f);
}

static inline void bj_stat(bench_json *j, const char *key, bench_stat s)
{
    bj_open(j, key, '{');
    bj_num(j, "median", s.median);
    bj_num(j, "min", s.min);
    bj_num(j, "max", s.max);
    bj_int(j, "runs", s.runs);
    bj_close(j, '}');
}

#endif
