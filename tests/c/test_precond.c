/* Tests of the relaxer's preconditioner (src/relax/relax_precond.c) and of the
 * second-order bending quadrature (src/relax/relax_state.c,
 * src/relax/relax_fvk.c):
 *   - P v equals the Hessian-vector product of the discrete energy at an
 *     axisymmetric reference state (central differences of the exact
 *     gradient), and P^-1 (P v) = v;
 *   - the hoop term (precond hoop): at a wrinkled zeta_0, P' v - P v equals
 *     J^T K_S J v, the relaxed in-plane response (inplane.c's E(W) and its
 *     gradient, an independent path: FFTs and per-mode solves over the
 *     whole field) to the linearised hoop strain W = D zeta_0,mid
 *     D v_mid / m^2 kept in the modes 0..WR_RELAX_HOOP_S, and the Woodbury
 *     solve inverts P' (P'^-1 P' v = v);
 *   - the preconditioned and the plain FIRE reach the same energy;
 *   - the discrete bending energy of zeta = f(r) cos(20 theta) converges at
 *     second order to the integral computed by quadrature (observed order
 *     printed). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_integration.h>

#include "inplane.h"
#include "relax_state.h"
#include "testutil.h"

static uint64_t rng = 987654321;
static double urand(void) { return wr_test_urand(&rng); }

/* tau 1.5, R_out 3: the Lamé hoop stress is tensile everywhere (sigma_tt(1)
 * = 0.25), so no clipping is active and P is the exact Hessian. */
static wr_relax *tensile_sheet_pc(size_t nr, size_t nt, double noise,
                                  wr_relax_precond pc)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 1.5;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    p.nu = 0.3;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    o.zeta_noise = noise;
    o.precond = pc;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    return rx;
}

static wr_relax *tensile_sheet(size_t nr, size_t nt, double noise)
{
    return tensile_sheet_pc(nr, nt, noise, WR_RELAX_PRECOND_LINEAR);
}

/* Done-when: P v = H v (central differences) to 1e-6 relative. */
static void test_hessian(void **state)
{
    (void)state;
    wr_relax *rx = tensile_sheet(24, 32, 0.0);
    const size_t n = rx->n, m = 3 * n;
    assert_ok(wr_relax_pc_refresh(rx));
    for (size_t c = 0; c + 1 < rx->nr; c++) /* the reference is tensile */
        assert_true(rx->pc_ref[c] > 0.0 && rx->pc_ref[rx->nr + c] > 0.0);
    double *v = malloc(m * sizeof *v), *pv = malloc(m * sizeof *pv);
    double *xp = malloc(m * sizeof *xp), *xm = malloc(m * sizeof *xm);
    double *gp = malloc(m * sizeof *gp), *gm = malloc(m * sizeof *gm);
    double *back = malloc(m * sizeof *back), *v0 = malloc(m * sizeof *v0);
    assert_non_null(v && pv && xp && xm && gp && gm && back && v0);
    /* fields of unit size in each block, smooth enough to be physical */
    for (size_t k = 0; k < m; k++)
        v[k] = urand() * (k < 2 * n ? 1e-3 : 1e-2);
    memcpy(v0, v, m * sizeof *v);
    assert_ok(wr_relax_pc_apply(rx, v, pv));
    assert_memory_equal(v, v0, m * sizeof *v); /* input untouched */
    const double t = 1e-4;
    for (size_t k = 0; k < m; k++) {
        xp[k] = rx->x[k] + t * v[k];
        xm[k] = rx->x[k] - t * v[k];
    }
    wr_relax_energy e;
    wr_fvk_energy(rx, xp, &e, gp);
    wr_fvk_energy(rx, xm, &e, gm);
    const char *name[3] = {"u_r", "u_theta", "zeta"};
    for (int fld = 0; fld < 3; fld++) {
        double num = 0.0, den = 0.0;
        for (size_t k = (size_t)fld * n; k < (size_t)(fld + 1) * n; k++) {
            double hv = (gp[k] - gm[k]) / (2.0 * t);
            num = fmax(num, fabs(pv[k] - hv));
            den = fmax(den, fabs(hv));
        }
        printf("P v against H v, %s block: max |P v - H v| / max |H v| = %.3g\n",
               name[fld], num / den);
        assert_true(num / den <= 1e-6);
    }
    /* P^-1 (P v) = v */
    wr_relax_pc_solve(rx, pv, back, WR_PC_ALL);
    double num = 0.0, den = 0.0;
    for (size_t k = 0; k < m; k++) {
        num = fmax(num, fabs(back[k] - v[k]));
        den = fmax(den, fabs(v[k]));
    }
    printf("P^-1 P v against v: %.3g\n", num / den);
    assert_true(num / den <= 1e-8);
    free(v);
    free(pv);
    free(xp);
    free(xm);
    free(gp);
    free(gm);
    free(back);
    free(v0);
    wr_relax_destroy(rx);
}

/* W = D z0_mid D v_mid / m^2 on the cells, kept in the modes 0..S. */
static void hoop_strain(wr_relax *rx, const double *dz0, const double *v,
                        double *W)
{
    const size_t nr = rx->nr, nt = rx->nt, nk = rx->nk;
    double *dv = malloc(rx->n * sizeof *dv);
    double *sp = fftw_malloc(2 * nk * sizeof *sp); /* interleaved */
    assert_non_null(dv);
    assert_non_null(sp);
    for (size_t i = 0; i < nr; i++)
        wr_fvk_ring_deriv(rx, i, v + i * nt, dv + i * nt, NULL);
    for (size_t c = 0; c + 1 < nr; c++) {
        double *w = W + c * nt;
        for (size_t j = 0; j < nt; j++)
            w[j] = 0.25 * (dz0[c * nt + j] + dz0[(c + 1) * nt + j]) *
                   (dv[c * nt + j] + dv[(c + 1) * nt + j]) /
                   (rx->rm[c] * rx->rm[c]);
        fftw_execute_dft_r2c(rx->fwd, w, (fftw_complex *)sp);
        for (size_t q = WR_RELAX_HOOP_S + 1; q < nk; q++)
            sp[2 * q] = sp[2 * q + 1] = 0.0;
        fftw_execute_dft_c2r(rx->bwd, (fftw_complex *)sp, w);
        for (size_t j = 0; j < nt; j++)
            w[j] /= (double)nt;
    }
    free(dv);
    fftw_free(sp);
}

/* Done-when: the hoop term is the relaxed hoop response of its modes. */
static void test_hoop_term(void **state)
{
    (void)state;
    wr_relax *rx = tensile_sheet_pc(24, 32, 0.0, WR_RELAX_PRECOND_HOOP);
    const size_t nr = rx->nr, nt = rx->nt, n = rx->n, nc = nr - 1;
    /* a pattern of two modes, largest at the inner edge, plus noise */
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            const double t = rx->dth * (double)j, r = rx->r[i];
            rx->x[2 * n + i * nt + j] =
                0.08 * exp(-(r - 1.0)) * cos(9.0 * t) +
                0.03 * (3.0 - r) * sin(7.0 * t + 0.4) + 1e-4 * urand();
        }
    assert_ok(wr_relax_pc_refresh(rx));
    double *v = calloc(3 * n, sizeof *v), *pv = calloc(3 * n, sizeof *pv);
    double *p0 = calloc(3 * n, sizeof *p0), *back = calloc(3 * n, sizeof *back);
    double *dz0 = malloc(n * sizeof *dz0), *W = malloc(nc * nt * sizeof *W);
    double *gW = malloc(nc * nt * sizeof *gW), *jt = calloc(n, sizeof *jt);
    double *tmp = malloc(nt * sizeof *tmp);
    assert_non_null(v && pv && p0 && back && dz0 && W && gW && jt && tmp);
    for (size_t k = 0; k < n; k++)
        v[2 * n + k] = 1e-2 * urand();
    assert_ok(wr_relax_pc_apply(rx, v, pv));
    rx->o.precond = WR_RELAX_PRECOND_LINEAR; /* the same factors, no term */
    assert_ok(wr_relax_pc_apply(rx, v, p0));
    rx->o.precond = WR_RELAX_PRECOND_HOOP;
    /* independent: E(W_S) and its gradient by inplane.c, then J^T */
    for (size_t i = 0; i < nr; i++)
        wr_fvk_ring_deriv(rx, i, rx->x + 2 * n + i * nt, dz0 + i * nt, NULL);
    hoop_strain(rx, dz0, v + 2 * n, W);
    wr_inplane *ip = NULL;
    assert_ok(wr_inplane_create(rx->r, nr, nt, 1, rx->p.stretch, rx->p.nu,
                                &ip));
    double E;
    wr_inplane_energy(ip, W, &E, gW);
    /* the gradient of a modes-0..S field is in those modes: J^T g at the
     * nodes c, c+1 of cell c is (1/2) D^T(D z0_mid g / m^2) = -(1/2) D(..) */
    for (size_t c = 0; c < nc; c++) {
        for (size_t j = 0; j < nt; j++)
            tmp[j] = 0.5 * (dz0[c * nt + j] + dz0[(c + 1) * nt + j]) *
                     gW[c * nt + j] / (rx->rm[c] * rx->rm[c]);
        wr_fvk_ring_deriv(rx, 0, tmp, tmp, NULL);
        for (size_t j = 0; j < nt; j++) {
            jt[c * nt + j] -= 0.5 * tmp[j];
            jt[(c + 1) * nt + j] -= 0.5 * tmp[j];
        }
    }
    double num = 0.0, den = 0.0, quad = 0.0, dp = 0.0, base = 0.0;
    for (size_t k = 0; k < n; k++) {
        const double d = pv[2 * n + k] - p0[2 * n + k];
        num = fmax(num, fabs(d - jt[k]));
        den = fmax(den, fabs(jt[k]));
        quad += v[2 * n + k] * d;
        base += v[2 * n + k] * p0[2 * n + k];
    }
    dp = 2.0 * E;
    printf("hoop term: v.(P' - P) v = %.12e, 2 E(W_S) = %.12e (v.P v = %.4e); "
           "max |(P' - P) v - J^T grad E| / max |J^T grad E| = %.3g\n", quad,
           dp, base, num / den);
    assert_close(quad, dp, 1e-9, 0);
    assert_true(num / den <= 1e-9);
    assert_true(quad > 1e-2 * base); /* the pattern makes the term count */
    wr_relax_pc_solve(rx, pv, back, WR_PC_ZETA);
    num = den = 0.0;
    for (size_t k = 2 * n; k < 3 * n; k++) {
        num = fmax(num, fabs(back[k] - v[k]));
        den = fmax(den, fabs(v[k]));
    }
    printf("hoop term: P'^-1 P' v against v: %.3g (%zu of %zu modes kept)\n",
           num / den, rx->hp_nact, rx->nk);
    assert_true(num / den <= 1e-8);
    wr_inplane_destroy(ip);
    free(v);
    free(pv);
    free(p0);
    free(back);
    free(dz0);
    free(W);
    free(gW);
    free(jt);
    free(tmp);
    wr_relax_destroy(rx);
}

/* Manufactured field zeta = f(r) cos(20 theta), f = sin(2 r) + r^2 / 4 on
 * [1, 3]: Delta zeta = g(r) cos(20 theta), g = f'' + f'/r - 400 f / r^2,
 * and E_bend = (B/2) pi int_1^3 g^2 r dr. */
static double mf_f(double r) { return sin(2.0 * r) + 0.25 * r * r; }
static double mf_g(double r)
{
    double f = mf_f(r), f1 = 2.0 * cos(2.0 * r) + 0.5 * r;
    double f2 = -4.0 * sin(2.0 * r) + 0.5;
    return f2 + f1 / r - 400.0 * f / (r * r);
}
static double mf_integrand(double r, void *u)
{
    (void)u;
    double g = mf_g(r);
    return g * g * r;
}

/* The small sheet of the bending and same-energy tests: tau 3, Bo 5, eps
 * 1e-3, Y 100, R_out 3 (nu the default 0.3). */
static wr_params small_sheet(void)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    return p;
}

/* Bending energy of the manufactured field on a uniform nr-node grid. */
static double mf_bend(size_t nr)
{
    wr_params p = small_sheet();
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = 64;
    o.r_fine = 3.0; /* uniform */
    o.fine_fraction = 1.0;
    o.bending = WR_RELAX_BENDING_LAPLACIAN; /* the integral below */
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    const size_t n = rx->n;
    double *x = calloc(3 * n, sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < 64; j++)
            x[2 * n + i * 64 + j] =
                mf_f(rx->r[i]) * cos(20.0 * 2.0 * M_PI * (double)j / 64.0);
    wr_relax_energy e;
    assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, NULL, NULL,
                                   NULL));
    free(x);
    wr_relax_destroy(rx);
    return e.bend;
}

/* Done-when: the bending energy converges at second order (with the edge
 * half cells kept; without them the error is first order). */
static void test_bending_order(void **state)
{
    (void)state;
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
    gsl_function F = {mf_integrand, NULL};
    double integral, abserr;
    assert_int_equal(gsl_integration_qag(&F, 1.0, 3.0, 0.0, 1e-13, 200,
                                         GSL_INTEG_GAUSS61, w, &integral, &abserr),
                     0);
    gsl_integration_workspace_free(w);
    const double exact = 0.5 * 1e-3 * M_PI * integral;
    const size_t nrs[4] = {41, 81, 161, 321};
    double err[4];
    for (int k = 0; k < 4; k++) {
        err[k] = fabs(mf_bend(nrs[k]) - exact) / exact;
        printf("bending, h = %.5f: relative error %.3e", 2.0 / (double)(nrs[k] - 1),
               err[k]);
        if (k)
            printf(", observed order %.3f", log2(err[k - 1] / err[k]));
        printf("\n");
    }
    for (int k = 1; k < 4; k++)
        assert_true(log2(err[k - 1] / err[k]) > 1.8);
    assert_true(err[3] < 1e-3);
}

/* Relax the sheet p on an nr x nt grid with the given metric to ftol,
 * from the undeformed sheet (start NULL) or from start ([3][nr*nt]). */
static wr_relax_result relax_with(const wr_params *p, size_t nr, size_t nt,
                                  wr_relax_precond pc, const double *start,
                                  double ftol, double *final)
{
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    o.precond = pc;
    o.zeta_noise = 0.0;
    o.init = WR_RELAX_INIT_ZERO;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(p, &o, &rx));
    const size_t n = nr * nt;
    if (start)
        assert_ok(wr_relax_set_state(rx, start, start + n, start + 2 * n));
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.ftol = ftol;
    ro.etol = 0.0;
    ro.max_steps = 400000;
    wr_relax_result res;
    assert_ok(wr_relax_run(rx, &ro, &res));
    assert_int_equal(res.stop, WR_RELAX_STOP_FORCE);
    if (final)
        assert_ok(wr_relax_get_state(rx, final, final + n, final + 2 * n));
    wr_relax_destroy(rx);
    return res;
}

/* Done-when: the preconditioned and the plain path reach the same energy
 * (1e-8 relative): an axisymmetric sheet from the undeformed state, and a
 * wrinkled sheet (m = 16) from one perturbed start near a minimum (from
 * scratch the two paths may land in different metastable patterns). */
static void test_same_energy(void **state)
{
    (void)state;
    wr_params p = small_sheet();
    wr_relax_result a =
        relax_with(&p, 40, 32, WR_RELAX_PRECOND_NONE, NULL, 1e-10, NULL);
    wr_relax_result b =
        relax_with(&p, 40, 32, WR_RELAX_PRECOND_LINEAR, NULL, 1e-10, NULL);
    printf("axisymmetric: plain %llu steps E = %.15g, preconditioned %llu "
           "steps E = %.15g\n", (unsigned long long)a.steps, a.energy.total,
           (unsigned long long)b.steps, b.energy.total);
    assert_close(b.energy.total, a.energy.total, 1e-8, 0);
    /* wrinkled: a minimum from the preconditioned path, perturbed */
    wr_params q = p;
    q.tau = 4.0;
    q.bo = 1.0;
    q.eps = 1e-4;
    q.stretch = 1e3;
    q.r_out = 8.0;
    const size_t nr = 106, nt = 96, n = nr * nt;
    double *x0 = malloc(3 * n * sizeof *x0), *x1 = malloc(3 * n * sizeof *x1);
    assert_non_null(x0);
    assert_non_null(x1);
    {
        wr_relax_options o;
        wr_relax_options_default(&o);
        o.nr = nr;
        o.ntheta = nt;
        wr_relax *rx = NULL;
        assert_ok(wr_relax_create(&q, &o, &rx));
        wr_relax_run_options ro;
        wr_relax_run_options_default(&ro);
        assert_ok(wr_relax_run(rx, &ro, NULL));
        assert_ok(wr_relax_get_state(rx, x0, x0 + n, x0 + 2 * n));
        wr_relax_destroy(rx);
    }
    for (size_t k = 2 * n; k < 3 * n; k++)
        x0[k] *= 1.0 + 0.005 * urand();
    a = relax_with(&q, nr, nt, WR_RELAX_PRECOND_NONE, x0, 3e-8, x1);
    b = relax_with(&q, nr, nt, WR_RELAX_PRECOND_LINEAR, x0, 3e-8, x0);
    double dz = 0.0, zm = 0.0;
    for (size_t k = 2 * n; k < 3 * n; k++) {
        dz = fmax(dz, fabs(x0[k] - x1[k]));
        zm = fmax(zm, fabs(x1[k]));
    }
    printf("wrinkled: plain %llu steps E = %.15g, preconditioned %llu steps "
           "E = %.15g, max |zeta difference| / max |zeta| = %.3g\n",
           (unsigned long long)a.steps, a.energy.total,
           (unsigned long long)b.steps, b.energy.total, dz / zm);
    assert_close(b.energy.total, a.energy.total, 1e-8, 0);
    assert_true(dz / zm < 1e-3);
    free(x0);
    free(x1);
}

/* wr_relax_create_from: a field band-limited in theta and linear in r is
 * carried exactly to a finer grid (zero-padding, spline), up to round-off;
 * bad arguments are refused. */
static void test_create_from(void **state)
{
    (void)state;
    wr_relax *c = tensile_sheet(24, 32, 0.0);
    const size_t n = c->n;
    double *x = malloc(3 * n * sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < 24; i++)
        for (size_t j = 0; j < 32; j++) {
            double t = 2.0 * M_PI * (double)j / 32.0, r = c->r[i];
            x[i * 32 + j] = 0.01 * r + 0.002 * (r - 1.0) * cos(3.0 * t);
            x[n + i * 32 + j] = 0.003 * r * sin(5.0 * t);
            /* Nyquist mode of the coarse ring included */
            x[2 * n + i * 32 + j] = 1e-3 * (2.0 - r) * cos(7.0 * t + 0.3) +
                                    2e-4 * r * cos(16.0 * t);
        }
    assert_ok(wr_relax_set_state(c, x, x + n, x + 2 * n));
    wr_relax_options o;
    wr_relax_params(c, NULL, &o);
    o.nr = 47;
    o.ntheta = 96;
    wr_relax *f = NULL;
    assert_ok(wr_relax_create_from(c, &o, &f));
    double err = 0.0;
    for (size_t i = 0; i < 47; i++)
        for (size_t j = 0; j < 96; j++) {
            double t = 2.0 * M_PI * (double)j / 96.0, r = f->r[i];
            const size_t k = i * 96 + j, m = f->n;
            err = fmax(err, fabs(f->x[k] - (0.01 * r + 0.002 * (r - 1.0) *
                                                       cos(3.0 * t))));
            err = fmax(err, fabs(f->x[m + k] - 0.003 * r * sin(5.0 * t)));
            err = fmax(err, fabs(f->x[2 * m + k] -
                                 (1e-3 * (2.0 - r) * cos(7.0 * t + 0.3) +
                                  2e-4 * r * cos(16.0 * t) * cos(0.0))));
        }
    printf("create_from 24 x 32 -> 47 x 96: max error %.3g\n", err);
    /* the coarse Nyquist mode cos(16 t) at the coarse nodes equals
     * cos(16 t) everywhere on the finer ring only up to its sine part,
     * which the coarse ring cannot see: here it has none */
    assert_true(err < 1e-12);
    wr_relax *bad = (wr_relax *)&bad;
    assert_status(wr_relax_create_from(NULL, &o, &bad), WR_EINVAL);
    assert_null(bad);
    o.nr = 3;
    assert_status(wr_relax_create_from(c, &o, &bad), WR_EINVAL);
    free(x);
    wr_relax_destroy(f);
    wr_relax_destroy(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hessian),
        cmocka_unit_test(test_hoop_term),
        cmocka_unit_test(test_same_energy),
        cmocka_unit_test(test_bending_order),
        cmocka_unit_test(test_create_from),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
