/* Tests of the in-plane response to a hoop eigenstrain (src/relax/inplane.c):
 *   - against the relaxer's exact in-plane elimination
 *     (wr_relax_eliminate_inplane) on the same radii: for zeta = g(theta)
 *     on every ring (zeta_r = 0, so the relaxer's strains are inplane.h's
 *     with W = (D g)^2 / (2 m^2)), E_relax*(zeta) - E_relax*(0) - bending -
 *     substrate = E(W) + sum w sigma_tt^Lame W (the linear term of the
 *     loaded sheet), to 1e-6 relative, for g = a cos k theta (W in the
 *     modes 0 and 2k) with k = 1, 2, 3, 5 and a two-mode g;
 *   - the gradient (E is exactly quadratic: central differences agree to
 *     round-off);
 *   - 0 <= E(W) <= (1/2) sum w C W^2 (relaxation only lowers the energy of
 *     the unrelaxed eigenstrain), per mode;
 *   - the mode stiffness matrix K_k (wr_inplane_mode_stiffness): its
 *     quadratic form equals the mode energy of wr_inplane_energy_modes for
 *     single-mode fields (k = 0, 1, 3; 1e-10 relative), K_k is symmetric,
 *     and K_0 annihilates the uniform expansion W = 1/m (u_r = const);
 *   - bad arguments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "inplane.h"
#include "relax_state.h"
#include "testutil.h"

static const double Y = 100.0, NU = 0.3;

static wr_relax *make_sheet(size_t nr, size_t nt)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = Y;
    p.r_out = 3.5;
    p.nu = NU;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    o.zeta_noise = 0.0;
    o.r_fine = 2.0;
    o.fine_fraction = 0.6;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    return rx;
}

/* Relax u at fixed zeta (all rings g); returns stretch + boundary. */
static double eliminated(wr_relax *rx, const double *g)
{
    const size_t n = rx->n, nt = rx->nt;
    for (size_t i = 0; i < rx->nr; i++)
        memcpy(rx->x + 2 * n + i * nt, g, nt * sizeof *g);
    double res;
    assert_ok(wr_relax_eliminate_inplane(rx, &res));
    assert_true(res < 1e-10);
    wr_relax_energy e;
    wr_fvk_energy(rx, rx->x, &e, NULL);
    return e.stretch + e.boundary;
}

static void test_against_relaxer(void **state)
{
    (void)state;
    const size_t nr = 40, nt = 32, nc = nr - 1;
    wr_relax *rx = make_sheet(nr, nt);
    wr_inplane *ip = NULL;
    assert_ok(wr_inplane_create(rx->r, nr, nt, 1, Y, NU, &ip));
    double *g = calloc(nt, sizeof *g), *dg = calloc(nt, sizeof *dg);
    double *W = calloc(nc * nt, sizeof *W), *stt = malloc(nc * sizeof *stt);
    double *srr = malloc(nc * sizeof *srr), *rm = malloc(nc * sizeof *rm);
    double *em = malloc((nt / 2 + 1) * sizeof *em);
    assert_non_null(g && dg && W && stt && srr && rm && em);
    const double e0 = eliminated(rx, g);
    assert_ok(wr_relax_stresses(rx, rm, srr, stt));
    const int ks[5] = {1, 2, 3, 5, 0};
    for (int t = 0; t < 5; t++) {
        const double a = 0.02;
        for (size_t j = 0; j < nt; j++) {
            double th = 2.0 * M_PI * (double)j / (double)nt;
            if (ks[t]) {
                g[j] = a * cos(ks[t] * th);
                dg[j] = -a * ks[t] * sin(ks[t] * th);
            } else { /* two modes */
                g[j] = a * cos(2.0 * th) + 0.5 * a * sin(7.0 * th);
                dg[j] = -2.0 * a * sin(2.0 * th) + 3.5 * a * cos(7.0 * th);
            }
        }
        double lin = 0.0;
        for (size_t c = 0; c < nc; c++)
            for (size_t j = 0; j < nt; j++) {
                W[c * nt + j] = dg[j] * dg[j] / (2.0 * rx->rm[c] * rx->rm[c]);
                lin += rx->rm[c] * rx->h[c] * rx->dth * stt[c] * W[c * nt + j];
            }
        const double e1 = eliminated(rx, g);
        wr_relax_energy eb;
        wr_fvk_energy(rx, rx->x, &eb, NULL);
        double E;
        wr_inplane_energy(ip, W, &E, NULL);
        wr_inplane_energy_modes(ip, W, em);
        const double got = e1 - e0 - lin;
        printf("zeta = g(theta), %s%d: relaxer %.12e, E(W) %.12e (mode 0 "
               "%.4e, mode %d %.4e), relative difference %.2e\n",
               ks[t] ? "cos k theta, k = " : "two modes, ", ks[t] ? ks[t] : 2,
               got, E, em[0], ks[t] ? 2 * ks[t] : 4, em[ks[t] ? 2 * ks[t] : 4],
               fabs(got - E) / E);
        assert_close(got, E, 1e-6, 0.0);
        assert_true(eb.bend > 0.0); /* the state really was deflected */
        memset(g, 0, nt * sizeof *g);
    }
    free(g);
    free(dg);
    free(W);
    free(stt);
    free(srr);
    free(rm);
    free(em);
    wr_inplane_destroy(ip);
    wr_relax_destroy(rx);
}

struct wfn {
    wr_inplane *ip;
};

static double e_of(const double *x, void *u)
{
    double E;
    wr_inplane_energy(((struct wfn *)u)->ip, x, &E, NULL);
    return E;
}

/* A graded grid r_i = 1 + 0.1 i + 0.01 i^2 and its response object. */
static wr_inplane *graded_sheet(double *r, size_t nr, size_t nt)
{
    for (size_t i = 0; i < nr; i++)
        r[i] = 1.0 + 0.1 * (double)i + 0.01 * (double)(i * i);
    wr_inplane *ip = NULL;
    assert_ok(wr_inplane_create(r, nr, nt, 1, Y, NU, &ip));
    return ip;
}

static void test_gradient_and_bounds(void **state)
{
    (void)state;
    uint64_t rng = 4242;
    const size_t nr = 14, nt = 16, nc = nr - 1, nk = nt / 2 + 1;
    double r[14];
    wr_inplane *ip = graded_sheet(r, nr, nt);
    double *W = malloc(nc * nt * sizeof *W), *gr = malloc(nc * nt * sizeof *gr);
    double em[9];
    assert_non_null(W && gr);
    for (size_t k = 0; k < nc * nt; k++)
        W[k] = 1e-3 * wr_test_urand(&rng);
    double E;
    wr_inplane_energy(ip, W, &E, gr);
    struct wfn u = {ip};
    double err = wr_test_gradcheck(e_of, &u, W, nc * nt, gr, NULL, 0, 1e-6, 1e-3);
    printf("in-plane response gradient: max relative error %.3g\n", err);
    assert_true(err <= 1e-6);
    /* bounds, mode by mode: single-mode fields */
    const double C = Y / (1.0 - NU * NU), dth = 2.0 * M_PI / (double)nt;
    for (size_t q = 0; q < nk; q++) {
        double un = 0.0;
        for (size_t c = 0; c < nc; c++)
            for (size_t j = 0; j < nt; j++) {
                double v = (1.0 + 0.3 * (double)c) * cos((double)q * dth * (double)j);
                W[c * nt + j] = 1e-3 * v;
                un += 0.5 * C * 0.5 * (r[c] + r[c + 1]) * (r[c + 1] - r[c]) * dth *
                      1e-6 * v * v;
            }
        wr_inplane_energy(ip, W, &E, NULL);
        wr_inplane_energy_modes(ip, W, em);
        printf("mode %zu: relaxed %.4e of unrelaxed %.4e (ratio %.3f)\n", q, E,
               un, E / un);
        assert_true(E >= 0.0 && E <= un * (1.0 + 1e-12));
        assert_close(em[q], E, 1e-10, 1e-30);
    }
    free(W);
    free(gr);
    wr_inplane_destroy(ip);
}

/* The elimination is exact for any mass factors of u_r, u_theta (P's
 * in-plane block is then S^1/2 H S^1/2 + shift S): the same minimum as with
 * unit factors, to round-off. */
static void test_eliminate_mass_scales(void **state)
{
    (void)state;
    const double sc[4][2] = {{1, 1}, {3, 1}, {1, 0.3}, {0.4, 0.4}};
    double e[4], res[4];
    uint64_t rng = 777;
    double *z = NULL;
    for (int k = 0; k < 4; k++) {
        wr_params p;
        wr_params_default(&p);
        p.tau = 3.0;
        p.bo = 5.0;
        p.eps = 1e-3;
        p.stretch = Y;
        p.r_out = 3.5;
        wr_relax_options o;
        wr_relax_options_default(&o);
        o.nr = 24;
        o.ntheta = 32;
        o.zeta_noise = 0.0;
        o.mass_scale[0] = sc[k][0];
        o.mass_scale[1] = sc[k][1];
        wr_relax *rx = NULL;
        assert_ok(wr_relax_create(&p, &o, &rx));
        const size_t n = rx->n;
        if (!z) {
            z = malloc(n * sizeof *z);
            assert_non_null(z);
            for (size_t i = 0; i < n; i++)
                z[i] = 0.02 * wr_test_urand(&rng);
        }
        memcpy(rx->x + 2 * n, z, n * sizeof *z);
        assert_ok(wr_relax_eliminate_inplane(rx, &res[k]));
        wr_relax_energy en;
        wr_fvk_energy(rx, rx->x, &en, NULL);
        e[k] = en.total;
        printf("mass factors %g, %g: eliminated energy %.15g, residual %.2g\n",
               sc[k][0], sc[k][1], e[k], res[k]);
        assert_true(res[k] < 1e-9);
        assert_close(e[k], e[0], 1e-12, 0.0);
        wr_relax_destroy(rx);
    }
    free(z);
}

/* K_k against the mode energies: W = a_c cos(k theta) + b_c sin(k theta)
 * has the spectrum (nt/2)(a - i b) at k > 0, so E_k = (nt/4)(a.K a + b.K b);
 * W = a_c at k = 0 has nt a, so E_0 = (nt/2) a.K a. */
static void test_mode_stiffness(void **state)
{
    (void)state;
    uint64_t rng = 777;
    const size_t nr = 14, nt = 16, nc = nr - 1, nk = nt / 2 + 1;
    double r[14];
    wr_inplane *ip = graded_sheet(r, nr, nt);
    double *K = malloc(nc * nc * sizeof *K), *W = malloc(nc * nt * sizeof *W);
    double a[13], b[13], em[9];
    assert_non_null(K && W);
    const size_t ks[3] = {0, 1, 3};
    const double dth = 2.0 * M_PI / (double)nt;
    for (int t = 0; t < 3; t++) {
        const size_t k = ks[t];
        assert_ok(wr_inplane_mode_stiffness(r, nr, nt, Y, NU, (double)k, K));
        double asym = 0.0, kmax = 0.0;
        for (size_t c = 0; c < nc; c++)
            for (size_t d = 0; d < nc; d++) {
                asym = fmax(asym, fabs(K[c * nc + d] - K[d * nc + c]));
                kmax = fmax(kmax, fabs(K[c * nc + d]));
            }
        assert_true(asym <= 1e-12 * kmax);
        for (size_t c = 0; c < nc; c++) {
            a[c] = 1e-3 * wr_test_urand(&rng);
            b[c] = k ? 1e-3 * wr_test_urand(&rng) : 0.0;
            for (size_t j = 0; j < nt; j++)
                W[c * nt + j] = a[c] * cos((double)k * dth * (double)j) +
                                b[c] * sin((double)k * dth * (double)j);
        }
        double qa = 0.0, qb = 0.0;
        for (size_t c = 0; c < nc; c++)
            for (size_t d = 0; d < nc; d++) {
                qa += a[c] * K[c * nc + d] * a[d];
                qb += b[c] * K[c * nc + d] * b[d];
            }
        const double want = k ? 0.25 * (double)nt * (qa + qb)
                              : 0.5 * (double)nt * qa;
        wr_inplane_energy_modes(ip, W, em);
        printf("mode stiffness k = %zu: quadratic form %.12e, mode energy "
               "%.12e\n", k, want, em[k]);
        assert_close(want, em[k], 1e-10, 0);
        for (size_t q = 0; q < nk; q++) /* and nothing in the other modes */
            if (q != k)
                assert_true(fabs(em[q]) <= 1e-12 * em[k]);
        if (k == 0) { /* u_r = const: e_tt = c / m, cancelled by W = -c/m */
            double num = 0.0, den = 0.0, vn = 0.0;
            for (size_t c = 0; c < nc; c++)
                vn = fmax(vn, 2.0 / (r[c] + r[c + 1]));
            for (size_t c = 0; c < nc; c++) {
                double s = 0.0;
                for (size_t d = 0; d < nc; d++)
                    s += K[c * nc + d] * 2.0 / (r[d] + r[d + 1]);
                num = fmax(num, fabs(s));
                den = fmax(den, kmax * vn);
            }
            printf("K_0 (1/m): %.3g relative\n", num / den);
            assert_true(num / den <= 1e-8);
        }
    }
    /* bad arguments */
    assert_status(wr_inplane_mode_stiffness(NULL, nr, nt, Y, NU, 0.0, K),
                  WR_EINVAL);
    assert_status(wr_inplane_mode_stiffness(r, 2, nt, Y, NU, 0.0, K),
                  WR_EINVAL);
    assert_status(wr_inplane_mode_stiffness(r, nr, nt, Y, NU, -1.0, K),
                  WR_EINVAL);
    assert_status(wr_inplane_mode_stiffness(r, nr, nt, 0.0, NU, 0.0, K),
                  WR_EINVAL);
    free(K);
    free(W);
    wr_inplane_destroy(ip);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    double r[4] = {1.0, 1.5, 1.4, 2.0};
    wr_inplane *ip = (wr_inplane *)&ip;
    assert_status(wr_inplane_create(r, 4, 8, 1, Y, NU, &ip), WR_EINVAL);
    assert_null(ip);
    assert_non_null(strstr(wr_last_error(), "increasing"));
    r[2] = 1.7;
    assert_status(wr_inplane_create(r, 4, 8, 1, -1.0, NU, &ip), WR_EINVAL);
    assert_status(wr_inplane_create(r, 4, 8, 1, Y, 0.6, &ip), WR_EINVAL);
    assert_status(wr_inplane_create(r, 2, 8, 1, Y, NU, &ip), WR_EINVAL);
    assert_ok(wr_inplane_create(r, 4, 8, 1, Y, NU, &ip));
    wr_inplane_destroy(ip);
    wr_inplane_destroy(NULL);
    /* the relaxer's elimination needs the preconditioner */
    wr_params p;
    wr_params_default(&p);
    p.tau = 2.0;
    p.r_out = 3.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 10;
    o.ntheta = 8;
    o.precond = WR_RELAX_PRECOND_NONE;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(&p, &o, &rx));
    assert_status(wr_relax_eliminate_inplane(rx, NULL), WR_EINVAL);
    assert_status(wr_relax_eliminate_inplane(NULL, NULL), WR_EINVAL);
    wr_relax_destroy(rx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_relaxer),
        cmocka_unit_test(test_gradient_and_bounds),
        cmocka_unit_test(test_eliminate_mass_scales),
        cmocka_unit_test(test_mode_stiffness),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
