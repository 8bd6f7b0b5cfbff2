/* Benchmark of peak resident memory per grid point of the GL minimiser
 * (gl.h: grid + functional + caller field + wr_gl_minimize with NLopt
 * L-BFGS, memory 10) and of the FvK relaxer (relax.h: handle + a short
 * run), each run in a fresh child process (this program re-executed with
 * arguments) whose ru_maxrss is read with wait4(); an "empty" child (same
 * binary, libraries loaded, nothing allocated) is the baseline that is
 * subtracted.  Reported per size as (maxrss - empty) / N, N = nr * ntheta,
 * and as the least-squares slope of maxrss against N (bytes per point
 * without the fixed part).
 *
 * Output: table on stdout, build/bench/out/memory.json. */
#define _DEFAULT_SOURCE
#include <complex.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_common.h"
#include "wrinkle.h"
#if defined(__has_include)
#if __has_include("wrinkle/relax.h")
#include "wrinkle/relax.h"
#define HAVE_RELAX 1
#endif
#endif

static int child_gl(size_t nr, size_t nt)
{
    wr_grid *g = NULL;
    wr_gl *gl = NULL;
    double complex *psi = malloc(nr * nt * sizeof *psi);
    if (!psi || bench_gl_problem(nr, nt, 0, &g, &gl, psi) != WR_OK)
        return 1;
    wr_gl_min_options mo;
    wr_gl_min_options_default(&mo);
    mo.maxeval = 25; /* past the 10 stored L-BFGS pairs */
    wr_gl_min_result res;
    wr_gl_minimize(gl, psi, &mo, &res);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
    free(psi);
    return res.evaluations > 0 ? 0 : 1;
}

#ifdef HAVE_RELAX
static int child_relax(size_t nr, size_t nt)
{
    wr_params p;
    wr_params_default(&p);
    p.r_out = 10.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    wr_relax *rx = NULL;
    if (wr_relax_create(&p, &o, &rx) != WR_OK)
        return 1;
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = 20;
    ro.ftol = 0.0;
    ro.etol = 0.0;
    wr_relax_result res;
    wr_status s = wr_relax_run(rx, &ro, &res);
    wr_relax_destroy(rx);
    return (s == WR_OK || s == WR_EMAXITER) ? 0 : 1;
}
#endif

/* Peak RSS in bytes of `self what nr nt`, or -1. */
static double spawn(const char *self, const char *what, size_t nr, size_t nt)
{
    char a[32], b[32];
    snprintf(a, sizeof a, "%zu", nr);
    snprintf(b, sizeof b, "%zu", nt);
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        char *argv[] = {(char *)self, "child", (char *)what, a, b, NULL};
        execv(self, argv);
        _exit(127);
    }
    int st;
    struct rusage ru;
    if (wait4(pid, &st, 0, &ru) != pid || !WIFEXITED(st) ||
        WEXITSTATUS(st) != 0)
        return -1;
    return 1024.0 * (double)ru.ru_maxrss; /* Linux: kilobytes */
}

/* Least-squares slope of y against x. */
static double slope(const double *x, const double *y, int n)
{
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (int k = 0; k < n; k++) {
        mx += x[k] / n;
        my += y[k] / n;
    }
    for (int k = 0; k < n; k++) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
    }
    return sxy / sxx;
}

static int measure(bench_json *j, const char *self, const char *what,
                   const size_t (*sizes)[2], int ns, double empty)
{
    double npts[8], rss[8];
    bj_open(j, what, '{');
    bj_open(j, "sizes", '[');
    for (int s = 0; s < ns; s++) {
        size_t nr = sizes[s][0], nt = sizes[s][1];
        double v[3];
        for (int r = 0; r < 3; r++)
            if ((v[r] = spawn(self, what, nr, nt)) < 0) {
                fprintf(stderr, "bench_memory: child %s %zux%zu failed\n",
                        what, nr, nt);
                return -1;
            }
        bench_stat st = bench_stats(v, 3);
        npts[s] = (double)(nr * nt);
        rss[s] = st.median;
        double per = (st.median - empty) / npts[s];
        printf("%-6s %4zux%-5zu peak RSS %8.1f MiB, %7.1f bytes per point "
               "above the empty process\n", what, nr, nt,
               st.median / 1048576.0, per);
        bj_open(j, NULL, '{');
        bj_int(j, "nr", (long)nr);
        bj_int(j, "ntheta", (long)nt);
        bj_stat(j, "maxrss_bytes", st);
        bj_num(j, "bytes_per_point", per);
        bj_close(j, '}');
    }
    bj_close(j, ']');
    double sl = slope(npts, rss, ns);
    printf("%-6s slope of peak RSS against N: %.1f bytes per point\n", what,
           sl);
    bj_num(j, "slope_bytes_per_point", sl);
    bj_close(j, '}');
    return 0;
}

int main(int argc, char **argv)
{
    cli_passive_openmp(argv); /* omp_wait.h, via bench_common.h */
    if (argc == 5 && strcmp(argv[1], "child") == 0) {
        size_t nr = strtoul(argv[3], NULL, 10), nt = strtoul(argv[4], NULL, 10);
        if (strcmp(argv[2], "empty") == 0)
            return 0;
        if (strcmp(argv[2], "gl") == 0)
            return child_gl(nr, nt);
#ifdef HAVE_RELAX
        if (strcmp(argv[2], "relax") == 0)
            return child_relax(nr, nt);
#endif
        return 2;
    }
    const char *self = "/proc/self/exe";
    char exe[4096];
    ssize_t len = readlink(self, exe, sizeof exe - 1);
    if (len <= 0)
        return 1;
    exe[len] = '\0';
    int quick = bench_quick();
    static const size_t gl_sizes[3][2] = {{64, 256}, {128, 512}, {256, 1024}};
    char path[512];
    FILE *f = bench_open("memory", path, sizeof path);
    if (!f)
        return 1;
    bench_json j = {f, 1};
    bj_open(&j, NULL, '{');
    double e[3];
    for (int r = 0; r < 3; r++)
        e[r] = spawn(exe, "empty", 0, 0);
    bench_stat se = bench_stats(e, 3);
    printf("Peak resident memory (child processes, median of 3)\n");
    printf("empty process: %.1f MiB\n", se.median / 1048576.0);
    bj_stat(&j, "empty_maxrss_bytes", se);
    if (measure(&j, exe, "gl", gl_sizes, quick ? 2 : 3, se.median) != 0)
        return 1;
#ifdef HAVE_RELAX
    static const size_t rx_sizes[3][2] = {{64, 128}, {128, 256}, {256, 512}};
    if (measure(&j, exe, "relax", rx_sizes, quick ? 2 : 3, se.median) != 0)
        return 1;
#else
    printf("relax: not in this build\n");
#endif
    bj_close(&j, '}');
    fputc('\n', f);
    if (fclose(f) != 0)
        return 1;
    return 0;
}
