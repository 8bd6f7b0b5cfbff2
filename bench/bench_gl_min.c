/* Benchmark of the Ginzburg-Landau minimiser (gl.h: L-BFGS of NLopt on the
 * discrete energy of Eqs. 10, 15, 16 with its exact gradient): wall time,
 * evaluations and iterations from a fixed start to a fixed energy
 * tolerance, the figure bench/reference/bench_numpy.py compares with
 * scipy.optimize.minimize(method="L-BFGS-B") on the NumPy functional.
 *
 * Problem (per size nr x ntheta = 64x256, 128x512): [1, 3], Lame
 * background of the default parameters, carrier 104, default options;
 * start Psi_0 = slaved amplitude + 10% complex noise (seed 1) without its
 * ring Nyquist modes (see wr_gl_priv_drop_nyquist), written to
 * build/bench/out/gl_min_psi0_<nr>x<nt>.npy for the SciPy run.  A tight
 * reference (ftol_rel = 1e-15, xtol_rel = 0, restarted from its result
 * until a restart gains less than 1e-13 relative: NLopt's L-BFGS also
 * stops on a small gradient, where the energy of this flat landscape can
 * still be 1e-7 above the minimum) gives E*; the target is E <= E_t =
 * E* + 1e-6 |E*| (the start is ~10 |E*| above), and each timed run stops
 * (monitor) at the first accepted step below E_t.
 *
 * Output: table on stdout, build/bench/out/gl_min.json. */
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

int main(void)
{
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
    bj_open(&j, "sizes", '[');
    printf("GL minimisation (NLopt L-BFGS) to E <= E* + %g |E*| (median of "
           "%d runs)\n", TOL_REL, runs);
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
        wr_gl_min_options mo;
        wr_gl_min_options_default(&mo);
        mo.ftol_rel = 1e-15;
        mo.xtol_rel = 0.0;
        mo.maxeval = 200000;
        wr_gl_min_result ref;
        wr_gl_energy e0;
        memcpy(P.psi, P.psi0, P.n * sizeof *P.psi);
        wr_gl_eval(P.gl, P.psi0, &e0, NULL);
        long refevals = 0;
        double estar = HUGE_VAL;
        for (int k = 0; k < 20; k++) { /* any stop: best energy */
            wr_gl_minimize(P.gl, P.psi, &mo, &ref);
            refevals += ref.evaluations;
            double gain = estar - ref.energy.total;
            estar = fmin(estar, ref.energy.total);
            if (gain < 1e-13 * fabs(estar))
                break;
        }
        double etarget = estar + TOL_REL * fabs(estar);
        double t[64], tc[64], ev[64], it[64];
        wr_gl_min_options_default(&mo);
        mo.monitor = stop_at;
        mo.user = &etarget;
        for (int r = 0; r < runs; r++) {
            wr_gl_min_result res;
            memcpy(P.psi, P.psi0, P.n * sizeof *P.psi);
            double c0 = bench_cpu(), t0 = bench_now();
            wr_gl_minimize(P.gl, P.psi, &mo, &res);
            t[r] = bench_now() - t0;
            tc[r] = bench_cpu() - c0;
            ev[r] = (double)res.evaluations;
            it[r] = (double)res.iterations;
            if (res.energy.total > etarget) {
                fprintf(stderr, "bench_gl_min: run %d stopped at E = %.17g "
                        "above the target %.17g (%s)\n", r, res.energy.total,
                        etarget, wr_last_error());
                return 1;
            }
        }
        bench_stat st = bench_stats(t, runs), se = bench_stats(ev, runs),
                   si = bench_stats(it, runs);
        printf("%4zux%-5zu %18.12g %10.4g %8.0f %8.0f %12.4g\n", nr, nt, estar,
               st.median, se.median, si.median, st.median / se.median);
        bj_open(&j, NULL, '{');
        bj_int(&j, "nr", (long)nr);
        bj_int(&j, "ntheta", (long)nt);
        bj_str(&j, "start_npy", npy);
        bj_key(&j, "E_star");
        fprintf(f, "%.17g", estar);
        bj_key(&j, "E_target");
        fprintf(f, "%.17g", etarget);
        bj_key(&j, "E_start");
        fprintf(f, "%.17g", e0.total);
        bj_int(&j, "reference_evaluations", refevals);
        bj_str(&j, "reference_status", wr_strerror(ref.status));
        bj_stat(&j, "seconds", st);
        bj_stat(&j, "cpu_seconds", bench_stats(tc, runs));
        bj_stat(&j, "evaluations", se);
        bj_stat(&j, "iterations", si);
        bj_num(&j, "seconds_per_evaluation", st.median / se.median);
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
