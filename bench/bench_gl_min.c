/* Benchmark of the Ginzburg-Landau minimiser (gl.h: L-BFGS of NLopt on the
 * discrete energy of Eqs. 10, 15, 16 with its exact gradient), with the
 * preconditioner (precond = WR_GL_PRECOND_LINEAR, the default) and without
 * it: wall time, evaluations and iterations from a fixed start to a fixed
 * energy, the figure bench/reference/bench_numpy.py and
 * bench/bench_gl_scipy.py compare with scipy.optimize.minimize(method =
 * "L-BFGS-B").
 *
 * Problem (per size nr x ntheta = 64x256, 128x512): [1, 3], Lame
 * background of the default parameters, carrier 104, default options;
 * start Psi_0 = slaved amplitude + 10% complex noise (seed 1) without its
 * ring Nyquist modes (see wr_gl_priv_drop_nyquist), written to
 * build/bench/out/gl_min_psi0_<nr>x<nt>.npy for the SciPy runs.  A tight
 * reference run of each method (ftol_rel = 1e-15, xtol_rel = 0, restarted
 * from its result until a restart gains less than 1e-13 relative; the
 * preconditioned one at most 3 runs of 3000 evaluations) gives
 * its final energy E*_m; the two can end in different local minima (the
 * preconditioned run ends lower), so the common target is the higher one,
 * E_t = max(E*_none, E*_linear) + 1e-6 |E*|, which every method reaches
 * (the start is ~10 |E*| above), and each timed run stops (monitor) at
 * the first accepted step below E_t.
 *
 * Output: table on stdout, build/bench/out/gl_min.json ("seconds",
 * "evaluations", "iterations": the default, preconditioned method; the
 * same keys with "_none": without the preconditioner). */
#include <complex.h>
#include <math.h>

#include "bench_common.h"
#include "gl_private.h"
#include "wrinkle.h"

#define TOL_REL 1e-6

typedef struct problem {
    wr_grid *g;
    wr_gl *gl;
    double complex *psi0, *psi;
    size_t n;
} problem;

static void problem_free(problem *P)
{
    wr_gl_destroy(P->gl);
    wr_grid_destroy(P->g);
    free(P->psi0);
    free(P->psi);
}

static int problem_make(problem *P, size_t nr, size_t nt)
{
    memset(P, 0, sizeof *P);
    P->n = nr * nt;
    P->psi0 = malloc(P->n * sizeof *P->psi0);
    P->psi = malloc(P->n * sizeof *P->psi);
    if (!P->psi0 || !P->psi ||
        bench_gl_problem(nr, nt, 1, &P->g, &P->gl, P->psi0) != WR_OK)
        return -1;
    /* the start both minimisers get is the one wr_gl_minimize projects */
    wr_gl_priv_drop_nyquist(nt, nr, P->psi0);
    return 0;
}

static int stop_at(const wr_gl_iter_info *info, void *user)
{
    return info->energy <= *(const double *)user;
}

int main(int argc, char **argv)
{
    (void)argc;
    cli_passive_openmp(argv); /* omp_wait.h, via bench_common.h */
    static const size_t sizes[2][2] = {{64, 256}, {128, 512}};
    int quick = bench_quick(), runs = quick ? 2 : 5;
    char path[512];
    FILE *f = bench_open("gl_min", path, sizeof path);
    if (!f)
        return 1;
    const char *dir = getenv("WR_BENCH_OUT");
    if (!dir || !*dir)
        dir = "build/bench/out";
    bench_json j = {f, 1};
    bj_open(&j, NULL, '{');
    bj_num(&j, "tol_rel", TOL_REL);
    bj_str(&j, "nlopt_algorithm", "NLOPT_LD_LBFGS, memory 10");
    bj_str(&j, "preconditioner", "gl_precond.c: per-mode banded quadratic "
           "part, change of variables");
    bj_open(&j, "sizes", '[');
    printf("GL minimisation (NLopt L-BFGS, preconditioned and not) to E <= "
           "E* + %g |E*| (median of %d runs)\n", TOL_REL, runs);
    printf("%10s %18s %10s %8s %8s %12s\n", "nr x nth", "E*", "seconds",
           "evals", "iters", "s per eval");
    for (int s = 0; s < (quick ? 1 : 2); s++) {
        size_t nr = sizes[s][0], nt = sizes[s][1];
        problem P;
        if (problem_make(&P, nr, nt) != 0) {
            fprintf(stderr, "bench_gl_min: %s\n", wr_last_error());
            return 1;
        }
        char npy[600];
        snprintf(npy, sizeof npy, "%s/gl_min_psi0_%zux%zu.npy", dir, nr, nt);
        if (wr_gl_psi_write(P.g, npy, NULL, P.psi0) != WR_OK) {
            fprintf(stderr, "bench_gl_min: %s\n", wr_last_error());
            return 1;
        }
        double estar_m[2] = {HUGE_VAL, HUGE_VAL};
        long refevals = 0;
        wr_gl_min_result ref;
        wr_gl_energy e0;
        wr_gl_eval(P.gl, P.psi0, &e0, NULL);
        for (int m = 0; m < 2; m++) { /* m = precond: NONE, LINEAR */
            wr_gl_min_options mo;
            wr_gl_min_options_default(&mo);
            mo.precond = m;
            mo.ftol_rel = 1e-15;
            mo.xtol_rel = 0.0;
            /* the preconditioned run creeps on towards a lower minimum long
             * after it is within 1e-8 |E*| of it (~600 evaluations at
             * 64x256): its reference is bounded to 3 runs of 3000 */
            mo.maxeval = m == WR_GL_PRECOND_LINEAR ? 3000 : 200000;
            const int restarts = m == WR_GL_PRECOND_LINEAR ? 3 : 20;
            memcpy(P.psi, P.psi0, P.n * sizeof *P.psi);
            for (int k = 0; k < restarts; k++) { /* any stop: best energy */
                wr_gl_minimize(P.gl, P.psi, &mo, &ref);
                refevals += ref.evaluations;
                double gain = estar_m[m] - ref.energy.total;
                estar_m[m] = fmin(estar_m[m], ref.energy.total);
                if (gain < 1e-13 * fabs(estar_m[m]))
                    break;
            }
        }
        double estar = fmax(estar_m[0], estar_m[1]);
        double etarget = estar + TOL_REL * fabs(estar);
        double t[2][64], tc[2][64], ev[2][64], it[2][64];
        for (int m = 0; m < 2; m++) {
            wr_gl_min_options mo;
            wr_gl_min_options_default(&mo);
            mo.precond = m;
            mo.monitor = stop_at;
            mo.user = &etarget;
            for (int r = 0; r < runs; r++) {
                wr_gl_min_result res;
                memcpy(P.psi, P.psi0, P.n * sizeof *P.psi);
                double c0 = bench_cpu(), t0 = bench_now();
                wr_gl_minimize(P.gl, P.psi, &mo, &res);
                t[m][r] = bench_now() - t0;
                tc[m][r] = bench_cpu() - c0;
                ev[m][r] = (double)res.evaluations;
                it[m][r] = (double)res.iterations;
                if (res.energy.total > etarget) {
                    fprintf(stderr, "bench_gl_min: run %d (precond %d) stopped "
                            "at E = %.17g above the target %.17g (%s)\n", r, m,
                            res.energy.total, etarget, wr_last_error());
                    return 1;
                }
            }
        }
        bench_stat st = bench_stats(t[1], runs), se = bench_stats(ev[1], runs),
                   si = bench_stats(it[1], runs);
        bench_stat sn = bench_stats(t[0], runs), sen = bench_stats(ev[0], runs),
                   sin = bench_stats(it[0], runs);
        printf("%4zux%-5zu %18.12g %10.4g %8.0f %8.0f %12.4g   linear\n", nr,
               nt, estar, st.median, se.median, si.median,
               st.median / se.median);
        printf("%10s %18s %10.4g %8.0f %8.0f %12.4g   none (%.3gx the time)\n",
               "", "", sn.median, sen.median, sin.median,
               sn.median / sen.median, sn.median / st.median);
        bj_open(&j, NULL, '{');
        bj_int(&j, "nr", (long)nr);
        bj_int(&j, "ntheta", (long)nt);
        bj_str(&j, "start_npy", npy);
        bj_key(&j, "E_star");
        fprintf(f, "%.17g", estar);
        bj_key(&j, "E_star_none");
        fprintf(f, "%.17g", estar_m[0]);
        bj_key(&j, "E_star_linear");
        fprintf(f, "%.17g", estar_m[1]);
        bj_key(&j, "E_target");
        fprintf(f, "%.17g", etarget);
        bj_key(&j, "E_start");
        fprintf(f, "%.17g", e0.total);
        bj_int(&j, "reference_evaluations", refevals);
        bj_str(&j, "reference_status", wr_strerror(ref.status));
        bj_str(&j, "precond", "linear");
        bj_stat(&j, "seconds", st);
        bj_stat(&j, "cpu_seconds", bench_stats(tc[1], runs));
        bj_stat(&j, "evaluations", se);
        bj_stat(&j, "iterations", si);
        bj_num(&j, "seconds_per_evaluation", st.median / se.median);
        bj_stat(&j, "seconds_none", sn);
        bj_stat(&j, "cpu_seconds_none", bench_stats(tc[0], runs));
        bj_stat(&j, "evaluations_none", sen);
        bj_stat(&j, "iterations_none", sin);
        bj_num(&j, "seconds_per_evaluation_none", sn.median / sen.median);
        bj_num(&j, "precond_speedup", sn.median / st.median);
        bj_close(&j, '}');
        problem_free(&P);
    }
    bj_close(&j, ']');
    bj_close(&j, '}');
    fputc('\n', f);
    if (fclose(f) != 0) {
        fprintf(stderr, "bench_gl_min: cannot write %s\n", path);
        return 1;
    }
    return 0;
}
