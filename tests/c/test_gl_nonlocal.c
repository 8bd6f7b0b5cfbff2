/* Tests of the GL functional's non-local hoop term (gl.h,
 * WR_GL_HOOP_NONLOCAL; src/gl/gl_nonlocal.c on src/relax/inplane.c):
 *   - the exact gradient against finite differences (both hoop strains,
 *     with and without the shear term, full circle and a 2-fold sector);
 *   - the mapping: on a grid that is the whole sheet [1, r_out] the term
 *     equals the in-plane response energy of the cell-mean eigenstrain;
 *   - the phase gauge (exact hoop strain: Psi e^{i k theta} with carrier
 *     m_a - k has the same zeta, so the same term);
 *   - the response to an amplitude modulation (1 + a cos n theta)/sqrt(1 +
 *     a^2/2): the a^2 coefficient of the term falls with n and stays below
 *     the pointwise form's (printed per n), and the ring mean is exactly
 *     neutral (mode 0 unchanged);
 *   - an unbounded sheet, and a grid beyond r_out. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_term.h"
#include "inplane.h"
#include "testutil.h"

static wr_params sheet(double r_out)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 6.0;
    p.bo = 27.0;
    p.eps = 3.7037037037037037e-06;
    p.stretch = 1e3;
    p.r_out = r_out;
    p.nu = 0.3;
    return p;
}

static wr_grid *grid(size_t nr, size_t nt, double r0, double r1, unsigned k)
{
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = nr;
    gp.ntheta = nt;
    gp.r_min = r0;
    gp.r_max = r1;
    gp.sector = k;
    wr_grid *g = NULL;
    assert_ok(wr_grid_create(&gp, &g));
    return g;
}

static wr_gl *make(const wr_grid *g, double r_out, wr_gl_hoop_strain hs,
                   wr_gl_shear sh, int carrier)
{
    wr_params p = sheet(r_out);
    wr_gl_options o;
    wr_gl_options_default(&o);
    o.carrier = carrier;
    o.hoop = WR_GL_HOOP_NONLOCAL;
    o.hoop_strain = hs;
    o.shear = sh;
    o.weight_nonlin = 0.7;
    wr_gl *gl = NULL;
    assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
    return gl;
}

static void test_gradient(void **state)
{
    (void)state;
    for (unsigned k = 1; k <= 2; k++) {
        wr_grid *g = grid(20, 48, 1.0, 2.6, k);
        double complex *psi = malloc(20 * 48 * sizeof *psi);
        assert_non_null(psi);
        for (int combo = 0; combo < 4; combo++) {
            wr_gl *gl = make(g, 8.0, combo & 1, (combo >> 1) ? WR_GL_SHEAR_NONE
                                                             : WR_GL_SHEAR_SI,
                             100);
            assert_ok(wr_gl_init_slaved(gl, psi));
            assert_ok(wr_gl_init_random(g, 0.5 * wr_gl_psi_scale(gl),
                                        11 + (unsigned long)combo, 1, psi));
            double err;
            assert_ok(wr_gl_gradcheck(gl, psi, 80, 5, &err));
            printf("nonlocal hoop, sector %u, strain %s, shear %s: gradient "
                   "check %.3g\n", k, (combo & 1) ? "exact" : "expanded",
                   (combo >> 1) ? "none" : "SI", err);
            assert_true(err <= 1e-6);
            wr_gl_destroy(gl);
        }
        free(psi);
        wr_grid_destroy(g);
    }
}

/* Grid = sheet: no cells added; the term is wr_inplane_energy of the cell
 * means of W_ij = S_ij/(4 r^2) - Phi^2. */
static void test_mapping(void **state)
{
    (void)state;
    const size_t nr = 16, nt = 32, nc = nr - 1;
    wr_grid *g = grid(nr, nt, 1.0, 7.0, 1);
    wr_gl *gl = make(g, 7.0, WR_GL_HOOP_EXPANDED, WR_GL_SHEAR_NONE, 80);
    size_t off, ncells;
    const wr_gl_nonlocal *nl = wr_gl_term_state(gl, &wr_gl_term_hoop);
    assert_non_null(nl);
    wr_gl_nonlocal_cells(nl, &off, &ncells);
    assert_int_equal(off, 0);
    assert_int_equal(ncells, nc);
    double complex *psi = malloc(nr * nt * sizeof *psi);
    double *W = malloc(nc * nt * sizeof *W);
    assert_non_null(psi && W);
    assert_ok(wr_gl_init_slaved(gl, psi));
    assert_ok(wr_gl_init_random(g, 0.3 * wr_gl_psi_scale(gl), 3, 1, psi));
    double u;
    assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, psi, &u, NULL));
    double phi2[16];
    assert_ok(wr_gl_get_background(gl, NULL, phi2, NULL, NULL, NULL));
    for (size_t c = 0; c < nc; c++)
        for (size_t j = 0; j < nt; j++) {
            double w2[2];
            for (int t = 0; t < 2; t++) {
                size_t i = c + (size_t)t;
                double r = g->r[i], a = cabs(psi[i * nt + j]);
                w2[t] = 80.0 * 80.0 * a * a / (4.0 * r * r) - phi2[i];
            }
            W[c * nt + j] = 0.5 * (w2[0] + w2[1]);
        }
    wr_inplane *ip = NULL;
    assert_ok(wr_inplane_create(g->r, nr, nt, 1, 1e3, 0.3, &ip));
    double E;
    wr_inplane_energy(ip, W, &E, NULL);
    printf("grid = sheet: U_nonlin %.15g, in-plane response %.15g\n", u, E);
    assert_close(u, E, 1e-12, 0.0);
    wr_inplane_destroy(ip);
    free(psi);
    free(W);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
}

/* Psi_slaved (1 + b cos 3 theta): band-limited; the gauge moves its
 * spectrum by k. */
static void test_gauge(void **state)
{
    (void)state;
    const size_t nr = 18, nt = 64;
    wr_grid *g = grid(nr, nt, 1.0, 2.4, 1);
    wr_gl *a = make(g, 10.0, WR_GL_HOOP_EXACT, WR_GL_SHEAR_NONE, 100);
    wr_gl *b = make(g, 10.0, WR_GL_HOOP_EXACT, WR_GL_SHEAR_NONE, 97);
    double complex *p = malloc(nr * nt * sizeof *p), *q = malloc(nr * nt * sizeof *q);
    assert_non_null(p && q);
    assert_ok(wr_gl_init_slaved(a, p));
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double th = 2.0 * M_PI * (double)j / (double)nt;
            p[i * nt + j] *= 1.0 + 0.3 * cos(3.0 * th) + 0.1 * I * sin(2.0 * th);
            q[i * nt + j] = p[i * nt + j] * cexp(3.0 * I * th);
        }
    double ua, ub;
    assert_ok(wr_gl_eval_term(a, WR_GL_TERM_NONLIN, p, &ua, NULL));
    assert_ok(wr_gl_eval_term(b, WR_GL_TERM_NONLIN, q, &ub, NULL));
    printf("gauge: m_a 100 %.15g, m_a 97 with e^{3 i theta} %.15g\n", ua, ub);
    assert_close(ua, ub, 1e-10, 0.0);
    free(p);
    free(q);
    wr_gl_destroy(a);
    wr_gl_destroy(b);
    wr_grid_destroy(g);
}

static double term_at(wr_gl *gl, const double complex *base, size_t nr,
                      size_t nt, int n, double amp)
{
    double complex *p = malloc(nr * nt * sizeof *p);
    assert_non_null(p);
    const double s = 1.0 / sqrt(1.0 + 0.5 * amp * amp);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double th = 2.0 * M_PI * (double)j / (double)nt;
            p[i * nt + j] = base[i * nt + j] * (1.0 + amp * cos(n * th)) * s;
        }
    double u;
    assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, p, &u, NULL));
    free(p);
    return u;
}

static void test_modulation_response(void **state)
{
    (void)state;
    const size_t nr = 40, nt = 128;
    wr_params p = sheet(12.0);
    double L;
    assert_ok(wr_tft_extent(&p, &L));
    wr_grid *g = grid(nr, nt, 1.0, L, 1);
    wr_gl *nl = make(g, 12.0, WR_GL_HOOP_EXPANDED, WR_GL_SHEAR_NONE, 120);
    wr_gl_options o;
    assert_ok(wr_gl_get_options(nl, &o));
    o.hoop = WR_GL_HOOP_POINTWISE;
    wr_gl *pw = NULL;
    assert_ok(wr_gl_create_lame(g, &p, &o, &pw));
    double complex *base = malloc(nr * nt * sizeof *base);
    assert_non_null(base);
    assert_ok(wr_gl_init_slaved(nl, base));
    const double a = 0.02;
    const int ns[5] = {1, 2, 3, 6, 12};
    double prev = INFINITY;
    for (int t = 0; t < 5; t++) {
        double c[2];
        wr_gl *gls[2] = {nl, pw};
        for (int k = 0; k < 2; k++) {
            double e0 = term_at(gls[k], base, nr, nt, ns[t], 0.0);
            double ep = term_at(gls[k], base, nr, nt, ns[t], a);
            double em = term_at(gls[k], base, nr, nt, ns[t], -a);
            c[k] = (ep + em - 2.0 * e0) / (2.0 * a * a);
        }
        printf("modulation n = %d: a^2 coefficient of U_nonlin, nonlocal %.4e, "
               "pointwise %.4e (ratio %.4f)\n", ns[t], c[0], c[1], c[0] / c[1]);
        assert_true(c[0] > 0.0 && c[0] < c[1] && c[0] < prev);
        prev = c[0];
    }
    free(base);
    wr_gl_destroy(nl);
    wr_gl_destroy(pw);
    wr_grid_destroy(g);
}

/* An unbounded sheet (r_out = inf) is cut at 1000 r_{nr-1}: the same
 * energy as a sheet of that radius, and within 1e-4 of one of 100 r_{nr-1};
 * a grid reaching beyond r_out is refused. */
static void test_unbounded_and_rejects(void **state)
{
    (void)state;
    wr_grid *g = grid(12, 16, 1.0, 3.0, 1);
    double u[3];
    const double ro[3] = {INFINITY, 3000.0, 300.0};
    double complex *psi = malloc(12 * 16 * sizeof *psi);
    double bgv[4][12];
    assert_non_null(psi);
    wr_gl *g0 = make(g, INFINITY, WR_GL_HOOP_EXPANDED, WR_GL_SHEAR_NONE, 50);
    assert_ok(wr_gl_init_slaved(g0, psi));
    assert_ok(wr_gl_init_random(g, 0.3 * wr_gl_psi_scale(g0), 9, 1, psi));
    assert_ok(wr_gl_get_background(g0, bgv[0], bgv[1], bgv[2], bgv[3], NULL));
    wr_gl_options o;
    assert_ok(wr_gl_get_options(g0, &o));
    wr_gl_destroy(g0);
    for (int k = 0; k < 3; k++) { /* one background, three outer radii */
        wr_gl_background bg = {3.7037037037037037e-06, 27.0, 1e3, bgv[0],
                               bgv[1], bgv[2], bgv[3], NULL, 0.3, ro[k]};
        wr_gl *gl = NULL;
        assert_ok(wr_gl_create(g, &bg, &o, &gl));
        assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, psi, &u[k], NULL));
        wr_gl_destroy(gl);
    }
    printf("r_out inf %.12g, 3000 %.12g, 300 %.12g\n", u[0], u[1], u[2]);
    assert_close(u[0], u[1], 1e-12, 0.0);
    assert_close(u[0], u[2], 1e-4, 0.0);
    wr_params p = sheet(2.5);
    p.tau = 2.0;
    wr_gl_options_default(&o);
    o.carrier = 50;
    o.hoop = WR_GL_HOOP_NONLOCAL;
    wr_gl *gl = (wr_gl *)&gl;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EDOMAIN);
    assert_null(gl);
    o.hoop = (wr_gl_hoop)3;
    p = sheet(12.0);
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    wr_gl_hoop h;
    assert_ok(wr_gl_hoop_from_name("nonlocal", &h));
    assert_int_equal(h, WR_GL_HOOP_NONLOCAL);
    free(psi);
    wr_grid_destroy(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gradient),
        cmocka_unit_test(test_mapping),
        cmocka_unit_test(test_gauge),
        cmocka_unit_test(test_modulation_response),
        cmocka_unit_test(test_unbounded_and_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
