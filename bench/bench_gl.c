/* Benchmark of the Ginzburg-Landau energy + exact gradient (gl.h):
 * wall-clock time per grid point of wr_gl_eval with gradient on uniform
 * polar grids 64x256 ... 512x2048 (the headline is 256 x 1024), Lame
 * background tau = 6, Bo = 27, sqrt(Bo eps) = 0.01, default options.
 * Prints one line per size and a JSON fragment. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wrinkle.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ns per grid point of one energy+gradient evaluation, or -1. */
static double bench(size_t nr, size_t nt)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = nr;
    gp.ntheta = nt;
    gp.r_min = 1.0;
    gp.r_max = 3.0;
    gp.plan_measure = 1;
    wr_params p;
    wr_params_default(&p);
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 104;
    wr_grid *g = NULL;
    wr_gl *gl = NULL;
    double complex *psi = malloc(nr * nt * sizeof *psi);
    double complex *grad = malloc(nr * nt * sizeof *grad);
    double res = -1;
    if (!psi || !grad || wr_grid_create(&gp, &g) != WR_OK ||
        wr_gl_create_lame(g, &p, &o, &gl) != WR_OK)
        goto done;
    wr_gl_init_slaved(gl, psi);
    wr_gl_init_random(g, 0.1 * wr_gl_psi_scale(gl), 1, 1, psi);
    wr_gl_energy e;
    wr_gl_eval(gl, psi, &e, grad); /* warm-up */
    long reps = 0;
    double t0 = now(), t;
    do {
        if (wr_gl_eval(gl, psi, &e, grad) != WR_OK)
            goto done;
        reps++;
        t = now() - t0;
    } while (t < 0.4 || reps < 3);
    res = 1e9 * t / (double)reps / (double)(nr * nt);
done:
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
    free(psi);
    free(grad);
    return res;
}

int main(void)
{
    const size_t sizes[4][2] = {{64, 256}, {128, 512}, {256, 1024}, {512, 2048}};
    double ns[4];
    for (int k = 0; k < 4; k++) {
        ns[k] = bench(sizes[k][0], sizes[k][1]);
        if (ns[k] < 0) {
            fprintf(stderr, "bench_gl: %s\n", wr_last_error());
            return 1;
        }
        printf("gl energy+gradient %zu x %zu: %.2f ns per grid point "
               "(%.3f ms per evaluation)\n", sizes[k][0], sizes[k][1], ns[k],
               ns[k] * (double)(sizes[k][0] * sizes[k][1]) * 1e-6);
    }
    printf("{\"gl_eval_grad_ns_per_point\": {");
    for (int k = 0; k < 4; k++)
        printf("%s\"%zux%zu\": %.3f", k ? ", " : "", sizes[k][0], sizes[k][1],
               ns[k]);
    printf("}}\n");
    return 0;
}
