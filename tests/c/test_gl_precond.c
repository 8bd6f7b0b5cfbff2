/* Tests of the GL minimiser's preconditioner (src/gl/gl_precond.c):
 *   - F and F^-1 (the rotated orthonormal real Fourier map) are inverse and
 *     orthogonal: |F v| = |v| (Nyquist-free v);
 *   - with the nonlinear weight 0 the energy is the quadratic form the
 *     preconditioner factors, so E(T y) / E_0 = |y|^2 / 2 to round-off for
 *     random y (covariant U_m; natural ends, and Dirichlet ends held at 0):
 *     P is the exact Hessian;
 *   (the minimisations with and without it: tests/c/test_gl_minimize.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gl_private.h"
#include "testutil.h"

static uint64_t rng = 4242;
static double urand(void) { return wr_test_urand(&rng); }

typedef struct fixture {
    wr_grid *g;
    wr_gl *gl;
    size_t nr, nt;
} fixture;

static void make_bc(fixture *F, size_t nr, size_t nt, double wn, int bc)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = nr;
    gp.ntheta = nt;
    gp.r_min = 1.2;
    gp.r_max = 2.0;
    assert_ok(wr_grid_create(&gp, &F->g));
    wr_params p;
    wr_params_default(&p);
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = 60;
    o.um_form = WR_GL_UM_COVARIANT; /* quadratic: P is its exact Hessian */
    o.weight_nonlin = wn;
    o.bc_inner = o.bc_outer = bc;
    assert_ok(wr_gl_create_lame(F->g, &p, &o, &F->gl));
    F->nr = nr;
    F->nt = nt;
}

static void make(fixture *F, size_t nr, size_t nt, double wn)
{
    make_bc(F, nr, nt, wn, WR_GL_BC_NATURAL);
}

static void drop(fixture *F)
{
    wr_gl_destroy(F->gl);
    wr_grid_destroy(F->g);
}

static void test_transform(void **st)
{
    (void)st;
    const size_t nts[2] = {32, 33};
    for (int t = 0; t < 2; t++) {
        fixture F;
        make(&F, 6, nts[t], 1.0);
        size_t n = F.nr * F.nt;
        double complex *v = malloc(n * sizeof *v), *w = malloc(n * sizeof *w);
        for (size_t k = 0; k < n; k++)
            v[k] = CMPLX(urand(), urand());
        wr_gl_priv_drop_nyquist(F.nt, F.nr, v);
        wr_gl_pc *pc;
        assert_ok(wr_gl_pc_create(F.gl, 0, F.nr, &pc));
        assert_ok(wr_gl_pc_build(pc, F.gl, v, 1.0)); /* sets the phase */
        size_t nv = wr_gl_pc_nvars(pc);
        double *y = malloc(nv * sizeof *y);
        wr_gl_pc_to_modes(pc, v, y);
        double n2v = 0, n2y = 0;
        for (size_t k = 0; k < n; k++)
            n2v += creal(v[k] * conj(v[k]));
        for (size_t k = 0; k < nv; k++)
            n2y += y[k] * y[k];
        assert_close(n2y, n2v, 1e-13, 0);
        wr_gl_pc_from_modes(pc, y, w);
        for (size_t k = 0; k < n; k++)
            assert_close(cabs(w[k] - v[k]), 0, 0, 1e-13);
        free(y);
        free(v);
        free(w);
        wr_gl_pc_destroy(pc);
        drop(&F);
    }
}

/* E(T y) / E_0 against |y|^2 / 2 with wn = 0 (E_0 = 1 here). */
static void test_exact_quadratic(void **st)
{
    (void)st;
    fixture F;
    make(&F, 12, 48, 0.0);
    size_t n = F.nr * F.nt;
    double complex *v = malloc(n * sizeof *v);
    for (size_t k = 0; k < n; k++)
        v[k] = CMPLX(urand(), urand());
    wr_gl_priv_drop_nyquist(F.nt, F.nr, v);
    wr_gl_pc *pc;
    assert_ok(wr_gl_pc_create(F.gl, 0, F.nr, &pc));
    assert_ok(wr_gl_pc_build(pc, F.gl, v, 1.0));
    size_t nv = wr_gl_pc_nvars(pc);
    double *y = malloc(nv * sizeof *y);
    for (int trial = 0; trial < 3; trial++) {
        for (size_t k = 0; k < n; k++)
            v[k] = CMPLX(urand(), urand());
        wr_gl_priv_drop_nyquist(F.nt, F.nr, v);
        wr_gl_pc_to_modes(pc, v, y); /* y: the real components of a field */
        double y2 = 0;
        for (size_t k = 0; k < nv; k++)
            y2 += y[k] * y[k];
        wr_gl_pc_solve_lt(pc, y);
        wr_gl_pc_from_modes(pc, y, v); /* v = T y0 */
        wr_gl_energy e;
        assert_ok(wr_gl_eval(F.gl, v, &e, NULL));
        print_message("E(T y) = %.15g, |y|^2/2 = %.15g\n", e.total, 0.5 * y2);
        assert_close(e.total, 0.5 * y2, 1e-9, 0);
    }
    free(y);
    free(v);
    wr_gl_pc_destroy(pc);
    drop(&F);
}


/* Dirichlet ends held at 0: the radial intervals to the fixed rings belong
 * to P too, so E(T y) = |y|^2 / 2 again over the free rings [1, nr - 1). */
static void test_exact_quadratic_dirichlet(void **st)
{
    (void)st;
    fixture F;
    make_bc(&F, 10, 32, 0.0, WR_GL_BC_DIRICHLET);
    size_t n = F.nr * F.nt, nf = F.nr - 2;
    double complex *v = calloc(n, sizeof *v);
    wr_gl_pc *pc;
    assert_ok(wr_gl_pc_create(F.gl, 1, nf, &pc));
    assert_ok(wr_gl_pc_build(pc, F.gl, v, 1.0));
    size_t nv = wr_gl_pc_nvars(pc);
    double *y = malloc(nv * sizeof *y);
    double complex *w = malloc(nf * F.nt * sizeof *w);
    for (size_t k = 0; k < nf * F.nt; k++)
        w[k] = CMPLX(urand(), urand());
    wr_gl_priv_drop_nyquist(F.nt, nf, w);
    wr_gl_pc_to_modes(pc, w, y);
    double y2 = 0;
    for (size_t k = 0; k < nv; k++)
        y2 += y[k] * y[k];
    wr_gl_pc_solve_lt(pc, y);
    wr_gl_pc_from_modes(pc, y, v + F.nt); /* rings 0 and nr-1 stay 0 */
    wr_gl_energy e;
    assert_ok(wr_gl_eval(F.gl, v, &e, NULL));
    print_message("Dirichlet: E(T y) = %.15g, |y|^2/2 = %.15g\n", e.total,
                  0.5 * y2);
    assert_close(e.total, 0.5 * y2, 1e-9, 0);
    /* a plan for other free rings is refused */
    wr_gl_pc *bad;
    assert_status(wr_gl_pc_create(F.gl, 0, F.nr, &bad), WR_EFAILED);
    free(w);
    free(y);
    free(v);
    wr_gl_pc_destroy(pc);
    drop(&F);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transform),
        cmocka_unit_test(test_exact_quadratic),
        cmocka_unit_test(test_exact_quadratic_dirichlet),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
