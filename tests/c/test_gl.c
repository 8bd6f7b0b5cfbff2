/* Tests of the Ginzburg-Landau functional (gl.h) against independent
 * values: exact gradients vs fourth-order central differences on
 * non-uniform radial grids for random complex fields (every term, every
 * option); U_psi of analytic fields vs GSL quadrature (second order in r,
 * spectral in theta); U_nonlin = 0 for the slaved amplitude; U_m = 0 where
 * the local wrinkle number equals m_bar (and its closed form elsewhere);
 * grad U_psi = 0 for a pure state of Eq. 13 to discretisation error; the
 * phase gauge; .npy round trip; measurements; argument checks; the fused
 * kernel against the generic loop over the terms (gl_energy.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_bessel.h>

#include "gl_private.h" /* wr_gl_priv_set_fused */
#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Smooth non-uniform radii on [a, b]: r = a + (b - a)(s + 0.3 s (1 - s)). */
static void smooth_radii(double a, double b, size_t n, double *r)
{
    for (size_t i = 0; i < n; i++) {
        double s = (double)i / (double)(n - 1);
        r[i] = a + (b - a) * (s + 0.3 * s * (1.0 - s));
    }
}

#define grid_on wr_test_grid

static wr_params lame_params(void)
{
    wr_params p;
    wr_params_default(&p); /* tau 6, Bo 27, sqrt(Bo eps) = 0.01, Y 1e4 */
    return p;
}

/* ---- argument checks ---------------------------------------------------- */

static void test_rejections(void **state)
{
    (void)state;
    double r[4] = {2.0, 2.1, 2.2, 2.3};
    wr_grid *g = grid_on(r, 4, 8, 1);
    wr_params p = lame_params();
    wr_gl_options o;
    wr_gl *gl = (wr_gl *)0x1;
    assert_status(wr_gl_options_default(NULL), WR_EINVAL);
    wr_gl_options_default(&o);
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL); /* carrier 0 */
    assert_null(gl);
    o.carrier = 100;
    assert_status(wr_gl_create_lame(NULL, &p, &o, &gl), WR_EINVAL);
    assert_status(wr_gl_create_lame(g, NULL, &o, &gl), WR_EINVAL);
    assert_status(wr_gl_create_lame(g, &p, NULL, &gl), WR_EINVAL);
    assert_status(wr_gl_create_lame(g, &p, &o, NULL), WR_EINVAL);
    o.um_form = 7;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    wr_gl_options_default(&o);
    o.carrier = 100;
    o.hoop = -1;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    o.hoop = 0;
    o.shear = 3;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    o.shear = 0;
    o.bc_outer = 2;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    o.bc_outer = 0;
    o.eta = -1;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    o.eta = 0;
    o.weight_psi = NAN;
    assert_status(wr_gl_create_lame(g, &p, &o, &gl), WR_EINVAL);
    o.weight_psi = 1;
    /* radii outside the sheet */
    double rin[4] = {0.5, 1.0, 1.5, 2.0};
    wr_grid *g2 = grid_on(rin, 4, 8, 1);
    assert_status(wr_gl_create_lame(g2, &p, &o, &gl), WR_EDOMAIN);
    wr_grid_destroy(g2);
    /* caller background with a bad value */
    double srr[4] = {1, 1, 1, 1}, phi2[4] = {0, 0, -1e-3, 0}, stt[4] = {1, 1, 1, 1},
           mb[4] = {100, 100, 100, 100};
    wr_gl_background bg = {1e-4, 27, 1e4, srr, phi2, stt, mb, NULL, 0.3, INFINITY};
    assert_status(wr_gl_create(g, &bg, &o, &gl), WR_EINVAL);
    phi2[2] = 0;
    bg.B = 0;
    assert_status(wr_gl_create(g, &bg, &o, &gl), WR_EINVAL);
    bg.B = 1e-4;
    bg.m_bar = NULL;
    assert_status(wr_gl_create(g, &bg, &o, &gl), WR_EINVAL);
    bg.m_bar = mb;
    assert_ok(wr_gl_create(g, &bg, &o, &gl));
    double complex psi[32] = {0};
    wr_gl_energy e;
    double v;
    assert_status(wr_gl_eval(gl, NULL, &e, NULL), WR_EINVAL);
    assert_status(wr_gl_eval(gl, psi, NULL, NULL), WR_EINVAL);
    assert_status(wr_gl_eval_term(gl, 3, psi, &v, NULL), WR_EINVAL);
    psi[5] = NAN;
    assert_status(wr_gl_eval(gl, psi, &e, NULL), WR_ENUMERIC);
    psi[5] = 0;
    assert_status(wr_gl_gradcheck(gl, psi, 0, 1, &v), WR_EINVAL);
    assert_status(wr_gl_init_random(g, -1.0, 1, 0, psi), WR_EINVAL);
    assert_status(wr_gl_init_random(g, 1.0, 1, 2, psi), WR_EINVAL);
    assert_status(wr_gl_init_slaved(NULL, psi), WR_EINVAL);
    assert_status(wr_gl_init_pure(g, &p, 2.1, 100, 0, psi, NULL), WR_EINVAL);
    assert_status(wr_gl_init_pure(g, &p, 2.1, 0, 1, psi, NULL), WR_EINVAL);
    assert_status(wr_gl_init_pure(g, &p, 3.5, 100, 1, psi, NULL), WR_EDOMAIN);
    int wind[4];
    size_t cnt;
    assert_status(wr_gl_winding(g, NULL, wind), WR_EINVAL);
    assert_status(wr_gl_defects(g, psi, NULL, 3, &cnt), WR_EINVAL);
    assert_status(wr_gl_modulation_length(g, psi, NULL, NULL), WR_EINVAL);
    assert_status(wr_gl_ell_par_eq17(NULL, &v), WR_EINVAL);
    wr_gl_destroy(gl);
    wr_gl_destroy(NULL);
    wr_grid_destroy(g);
}

/* ---- gradients ---------------------------------------------------------- */

/* Fourth-order central difference of one term (term < 0: total). */
static double energy_of(wr_gl *gl, int term, const double complex *x)
{
    if (term < 0) {
        wr_gl_energy e;
        assert_ok(wr_gl_eval(gl, x, &e, NULL));
        return e.total;
    }
    double v;
    assert_ok(wr_gl_eval_term(gl, (wr_gl_term)term, x, &v, NULL));
    return v;
}

static double check_term(wr_gl *gl, int term, double complex *x, size_t n,
                         size_t nsample, gsl_rng *rng)
{
    double complex *g = malloc(n * sizeof *g);
    double *fd = malloc(nsample * sizeof *fd), *an = malloc(nsample * sizeof *an);
    if (term < 0) {
        wr_gl_energy e;
        assert_ok(wr_gl_eval(gl, x, &e, g));
    } else {
        double v;
        assert_ok(wr_gl_eval_term(gl, (wr_gl_term)term, x, &v, g));
    }
    double h = 1e-4 * wr_gl_psi_scale(gl), fmx = 0;
    for (size_t s = 0; s < nsample; s++) {
        size_t k = gsl_rng_uniform_int(rng, 2 * n);
        double *c = (double *)x + k, c0 = *c, f[4];
        const double off[4] = {2, 1, -1, -2};
        for (int m = 0; m < 4; m++) {
            *c = c0 + off[m] * h;
            f[m] = energy_of(gl, term, x);
        }
        *c = c0;
        fd[s] = (-f[0] + 8 * f[1] - 8 * f[2] + f[3]) / (12 * h);
        an[s] = ((double *)g)[k];
        fmx = fmax(fmx, fabs(fd[s]));
    }
    double worst = 0;
    for (size_t s = 0; s < nsample; s++)
        worst = fmax(worst, fabs(an[s] - fd[s]) / fmax(fabs(fd[s]), 1e-3 * fmx));
    free(g);
    free(fd);
    free(an);
    return worst;
}

/* The functional of options o on the Lame background p, and in psi the
 * slaved amplitude plus complex noise of amplitude amp psi_scale (seed). */
static wr_gl *random_state(const wr_grid *g, const wr_params *p,
                           const wr_gl_options *o, double amp,
                           unsigned long seed, double complex *psi)
{
    wr_gl *gl;
    assert_ok(wr_gl_create_lame(g, p, o, &gl));
    assert_ok(wr_gl_init_slaved(gl, psi));
    assert_ok(wr_gl_init_random(g, amp * wr_gl_psi_scale(gl), seed, 1, psi));
    return gl;
}

static void test_gradients_random(void **state)
{
    (void)state;
    const size_t nr = 10, nt = 24, n = nr * nt;
    double r[10];
    smooth_radii(2.2, 2.6, nr, r);
    wr_params p = lame_params();
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11);
    double complex *psi = malloc(n * sizeof *psi);
    for (unsigned k = 1; k <= 2; k++) {
        wr_grid *g = grid_on(r, nr, nt, k);
        for (int combo = 0; combo < 32; combo++) {
            wr_gl_options o;
            wr_gl_options_default(&o);
            wr_gl_options_published(&o); /* the published forms */
            o.carrier = 124;
            o.um_form = combo & 1;
            o.hoop = (combo >> 1) & 1;
            o.hoop_strain = (combo >> 2) & 1;
            o.msq = (combo >> 3) & 1;
            o.shear = (combo >> 4) & 1;
            o.weight_m = 2.0;
            o.weight_psi = 0.5;
            wr_gl *gl = random_state(g, &p, &o, 0.7, 100 + combo, psi);
            for (int term = -1; term < 3; term++) {
                size_t ns = (term < 0 && combo == 0) ? 240 : 60;
                double err = check_term(gl, term, psi, n, ns, rng);
                if (err > 1e-6)
                    print_error("combo %d sector %u term %d: err %.3g\n",
                                combo, k, term, err);
                assert_true(err <= 1e-6);
            }
            double err;
            assert_ok(wr_gl_gradcheck(gl, psi, 50, 3, &err));
            assert_true(err <= 1e-6);
            wr_gl_destroy(gl);
        }
        wr_grid_destroy(g);
    }
    free(psi);
    gsl_rng_free(rng);
}

/* ---- the fused kernel against the generic loop --------------------------- */

/* For the forms the fused kernel handles (covariant U_m, ring-averaged
 * expanded hoop strain: the published forms) with every shear, prefactor
 * and m^2 choice, non-unit weights, two sectors and an odd ntheta: the
 * energy breakdown and the gradient of wr_gl_eval with the kernel equal
 * the generic loop over the terms' ring stages to 1e-13 (relative to the
 * term, and to the largest gradient component).  The two differ only in
 * the order of the sums (the kernel's are SIMD reductions). */
static void test_fused_generic(void **state)
{
    (void)state;
    const size_t nrs[3] = {10, 24, 9}, nts[3] = {24, 96, 25};
    const unsigned secs[3] = {1, 2, 1};
    wr_params p = lame_params();
    double worst_e = 0.0, worst_g = 0.0;
    for (int gi = 0; gi < 3; gi++) {
        const size_t nr = nrs[gi], nt = nts[gi], n = nr * nt;
        double r[24];
        smooth_radii(2.2, 2.6, nr, r);
        wr_grid *g = grid_on(r, nr, nt, secs[gi]);
        double complex *psi = malloc(n * sizeof *psi);
        double complex *ga = malloc(n * sizeof *ga), *gb = malloc(n * sizeof *gb);
        for (int combo = 0; combo < 24; combo++) {
            wr_gl_options o;
            wr_gl_options_default(&o);
            wr_gl_options_published(&o);
            o.carrier = 124;
            o.shear = combo % 3;
            o.um_prefactor = (combo / 3) & 1;
            o.psi_prefactor = (combo / 6) & 1;
            o.msq = (combo / 12) & 1;
            o.weight_m = 1.5;
            o.weight_psi = 0.7;
            o.weight_nonlin = 2.0;
            wr_gl *gl = random_state(g, &p, &o, 0.5, 40 + combo, psi);
            wr_gl_energy ea, eb;
            assert_ok(wr_gl_eval(gl, psi, &ea, ga)); /* fused */
            wr_gl_priv_set_fused(gl, 0);
            assert_ok(wr_gl_eval(gl, psi, &eb, gb)); /* generic */
            const double va[4] = {ea.u_m, ea.u_psi, ea.u_nonlin, ea.total};
            const double vb[4] = {eb.u_m, eb.u_psi, eb.u_nonlin, eb.total};
            for (int k = 0; k < 4; k++) {
                assert_true(vb[k] > 0);
                worst_e = fmax(worst_e, fabs(va[k] - vb[k]) / vb[k]);
                assert_close(va[k], vb[k], 1e-13, 0.0);
            }
            double gmax = 0.0, dmax = 0.0;
            for (size_t j = 0; j < n; j++) {
                gmax = fmax(gmax, cabs(gb[j]));
                dmax = fmax(dmax, cabs(ga[j] - gb[j]));
            }
            assert_true(gmax > 0);
            worst_g = fmax(worst_g, dmax / gmax);
            assert_true(dmax <= 1e-13 * gmax);
            wr_gl_destroy(gl);
        }
        free(psi);
        free(ga);
        free(gb);
        wr_grid_destroy(g);
    }
    print_message("fused vs generic: energies %.2g, gradient %.2g (relative)\n",
                  worst_e, worst_g);
}

/* ---- U_psi of analytic fields ------------------------------------------- */

static double sin2_over_r(double r, void *u)
{
    (void)u;
    double s = sin(2 * r);
    return s * s / r;
}

/* Background for analytic tests: sigma_rr = 1/r, |sigma_tt| = s0 (or s0 r),
 * Phi = 0, m_bar = 10, B = K = Y = 1. */
static wr_gl *analytic_gl(const wr_grid *g, double s0, int stt_prop_r,
                          int bc)
{
    size_t nr = wr_grid_nr(g);
    const double *r = wr_grid_radii(g);
    double *buf = malloc(4 * nr * sizeof *buf);
    double *srr = buf, *phi2 = buf + nr, *stt = buf + 2 * nr, *mb = buf + 3 * nr;
    for (size_t i = 0; i < nr; i++) {
        srr[i] = 1.0 / r[i];
        phi2[i] = 0.0;
        stt[i] = stt_prop_r ? s0 * r[i] : s0;
        mb[i] = 10.0;
    }
    wr_gl_background bg = {1.0, 1.0, 1.0, srr, phi2, stt, mb, NULL, 0.3, INFINITY};
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the published forms */
    o.carrier = 10;
    o.bc_inner = o.bc_outer = bc;
    wr_gl *gl;
    assert_ok(wr_gl_create(g, &bg, &o, &gl));
    free(buf);
    return gl;
}

static double upsi_of(size_t nr, size_t nt, int profile, double *exact)
{
    const double s0 = 0.3;
    const int n = 3;
    double *r = calloc(nr, sizeof *r);
    smooth_radii(1.0, 2.0, nr, r);
    wr_grid *g = grid_on(r, nr, nt, 1);
    wr_gl *gl = analytic_gl(g, s0, 0, WR_GL_BC_NATURAL);
    double complex *psi = malloc(nr * nt * sizeof *psi);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double th = wr_grid_theta(g, j);
            double ang = profile == 0 ? cos(n * th) : exp(cos(th));
            psi[i * nt + j] = sin(2 * r[i]) * ang;
        }
    double v;
    assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_PSI, psi, &v, NULL));
    /* (1/2) int dtheta int dr [f'^2 A + 4 s0 f^2 / r C], A = int g^2,
     * C = int g'^2: cos(n th): A = C/n^2 = pi; exp(cos): A = 2 pi I0(2),
     * C = pi I1(2). */
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
    gsl_function F = {sin2_over_r, NULL};
    double i2, err;
    gsl_integration_qag(&F, 1.0, 2.0, 0, 1e-12, 200, GSL_INTEG_GAUSS61, w, &i2, &err);
    gsl_integration_workspace_free(w);
    double i1 = 2.0 * (1.0 + (sin(8.0) - sin(4.0)) / 4.0);
    double A = profile == 0 ? M_PI : 2 * M_PI * gsl_sf_bessel_I0(2.0);
    double C = profile == 0 ? M_PI * n * n : M_PI * gsl_sf_bessel_I1(2.0);
    *exact = 0.5 * (i1 * A + 4 * s0 * i2 * C);
    free(psi);
    free(r);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
    return v;
}

static void test_upsi_analytic(void **state)
{
    (void)state;
    double ex, e[3];
    const size_t nrs[3] = {17, 33, 65};
    for (int k = 0; k < 3; k++)
        e[k] = fabs(upsi_of(nrs[k], 8, 0, &ex) - ex) / ex;
    double p1 = log2(e[0] / e[1]), p2 = log2(e[1] / e[2]);
    print_message("U_psi, f(r) cos(3 theta): rel err %.3e %.3e %.3e, "
                  "observed orders %.3f %.3f\n", e[0], e[1], e[2], p1, p2);
    assert_true(p1 > 1.9 && p1 < 2.1 && p2 > 1.9 && p2 < 2.1);
    assert_true(e[2] < 2e-4);
    /* theta: band-limited cos(3 theta) is exact for ntheta > 6, the
     * analytic exp(cos theta) converges spectrally (same radial grid). */
    double a8 = upsi_of(65, 8, 0, &ex), a32 = upsi_of(65, 32, 0, &ex);
    assert_close(a8, a32, 1e-14, 0);
    double ref = upsi_of(65, 64, 1, &ex), d[4];
    const size_t nts[4] = {6, 8, 12, 16};
    for (int k = 0; k < 4; k++)
        d[k] = fabs(upsi_of(65, nts[k], 1, &ex) - ref) / ref;
    print_message("U_psi, f(r) exp(cos theta): theta errors %.2e %.2e %.2e "
                  "%.2e at ntheta 6 8 12 16\n", d[0], d[1], d[2], d[3]);
    /* geometric (spectral) decay: each step of 4 in ntheta gains > 1e3 */
    assert_true(d[2] < 1e-3 * d[1] && d[1] < 1e-4 && d[3] < 1e-12);
    /* the converged theta rule leaves only the radial error */
    assert_close(ref, ex, 2e-4, 0);
}

/* ---- U_nonlin of the slaved amplitude ------------------------------------ */

static void test_unonlin_slaved(void **state)
{
    (void)state;
    const size_t nr = 12, nt = 16;
    double r[12];
    smooth_radii(1.2, 2.9, nr, r);
    wr_grid *g = grid_on(r, nr, nt, 1);
    wr_params p = lame_params();
    double complex psi[12 * 16], zero[12 * 16] = {0};
    for (int hoop = 0; hoop < 2; hoop++)
        for (int hs = 0; hs < 2; hs++) {
            wr_gl_options o;
            wr_gl_options_default(&o);
            wr_gl_options_published(&o); /* the published forms */
            o.carrier = 90;
            o.hoop = hoop;
            o.hoop_strain = hs;
            wr_gl *gl;
            assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
            double v, v0;
            assert_ok(wr_gl_init_slaved(gl, psi));
            assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, psi, &v, NULL));
            assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_NONLIN, zero, &v0, NULL));
            assert_true(v0 > 0);
            assert_close(v, 0.0, 0, 1e-24 * v0 + 1e-300);
            /* U_nonlin(0) = (Y/2) 2 pi sum w r Phi^4 (hand formula) */
            double phi2[12], want = 0;
            const double *w = wr_grid_weights(g);
            assert_ok(wr_gl_get_background(gl, NULL, phi2, NULL, NULL, NULL));
            for (size_t i = 0; i < nr; i++)
                want += 0.5 * p.stretch * 2 * M_PI * w[i] * r[i] * phi2[i] * phi2[i];
            assert_close(v0, want, 1e-13, 0);
            wr_gl_destroy(gl);
        }
    wr_grid_destroy(g);
}

/* ---- U_m ------------------------------------------------------------------ */

static void test_um_at_mbar(void **state)
{
    (void)state;
    wr_params p = lame_params();
    double mfac = pow(p.bo / p.eps, 0.25);
    const int ma = 120;
    const int nloc[6] = {-3, -1, 0, 2, 4, 7};
    double r[6];
    for (int i = 0; i < 6; i++)
        r[i] = (ma + nloc[i]) / mfac; /* m_bar(r_i) = m_a + n_i exactly */
    const size_t nt = 32;
    wr_grid *g = grid_on(r, 6, nt, 1);
    double complex psi[6 * 32];
    for (int form = 0; form < 2; form++)
        for (int msq = 0; msq < 2; msq++) {
            wr_gl_options o;
            wr_gl_options_default(&o);
            wr_gl_options_published(&o); /* the published forms */
            o.carrier = ma;
            o.um_form = form;
            o.msq = msq;
            wr_gl *gl;
            assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
            for (int i = 0; i < 6; i++)
                for (size_t j = 0; j < nt; j++)
                    psi[i * nt + j] = (1e-4 + 1e-5 * i) *
                                      cexp(I * nloc[i] * wr_grid_theta(g, j));
            double v;
            assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_M, psi, &v, NULL));
            assert_close(v, 0.0, 0, 1e-25);
            /* local number off by one everywhere: Eq. 10 by hand,
             * (B/2) 2 pi sum w A^2 r^-3 M^2 (m - m_bar)^2, m - m_bar = 1 */
            for (int i = 0; i < 6; i++)
                for (size_t j = 0; j < nt; j++)
                    psi[i * nt + j] *= cexp(I * wr_grid_theta(g, j));
            assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_M, psi, &v, NULL));
            const double *w = wr_grid_weights(g);
            double want = 0;
            for (int i = 0; i < 6; i++) {
                double A = 1e-4 + 1e-5 * i, M = msq ? ma : ma + nloc[i];
                want += 0.5 * p.eps * 2 * M_PI * w[i] * A * A * M * M /
                        (r[i] * r[i] * r[i]);
            }
            /* the exact form has |Psi|^2 / (|Psi|^2 + eta^2) */
            assert_close(v, want, form ? 1e-4 : 1e-12, 0);
            wr_gl_destroy(gl);
        }
    wr_grid_destroy(g);
}

/* ---- pure state: grad U_psi = 0 to discretisation error -------------------- */

static double pure_residual(size_t nr)
{
    const size_t nt = 16;
    const double s0 = 0.25;
    const int n = 2;
    const double kappa = 2 * sqrt(s0) * n;
    double *r = malloc(nr * sizeof *r);
    smooth_radii(1.0, 2.0, nr, r);
    wr_grid *g = grid_on(r, nr, nt, 1);
    /* |sigma_tt| = s0 r, sigma_rr = 1/r: Eq. 13 with constant
     * coefficients, d_r^2 Psi + 4 s0 d_theta^2 Psi = 0. */
    wr_gl *gl = analytic_gl(g, s0, 1, WR_GL_BC_DIRICHLET);
    double complex *psi = malloc(nr * nt * sizeof *psi);
    double complex *grad = malloc(nr * nt * sizeof *grad);
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++)
            psi[i * nt + j] = exp(kappa * (r[i] - 1.5)) * cos(n * wr_grid_theta(g, j));
    double v;
    assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_PSI, psi, &v, grad));
    /* residual relative to the size of one of the two balancing terms:
     * q w_i kappa^2 |Psi| (the radial part of the gradient at node i). */
    const double *w = wr_grid_weights(g);
    double worst = 0;
    for (size_t i = 1; i + 1 < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double scale = wr_grid_qtheta(g) * w[i] * kappa * kappa *
                           exp(kappa * (r[i] - 1.5));
            worst = fmax(worst, cabs(grad[i * nt + j]) / scale);
        }
    free(r);
    free(psi);
    free(grad);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
    return worst;
}

static void test_pure_state(void **state)
{
    (void)state;
    double a = pure_residual(21), b = pure_residual(41), c = pure_residual(81);
    print_message("pure state: relative grad U_psi %.3e %.3e %.3e (nr 21 41 81)\n",
                  a, b, c);
    assert_true(b < a / 3.5 && c < b / 3.5 && c < 2e-4);
    /* Lame pure state about r_a from scales.h: amplitude c at r_a. */
    wr_params p = lame_params();
    double r[3] = {2.3, 2.4, 2.5};
    wr_grid *g = grid_on(r, 3, 256, 1);
    double complex psi[3 * 256];
    int nn;
    assert_ok(wr_gl_init_pure(g, &p, 2.4, 125, 1, psi, &nn));
    wr_pure_state st;
    assert_ok(wr_pure_state_params(&p, 2.4, 125, &st));
    assert_int_equal(nn, (int)lround(st.d * 2.4));
    assert_close(creal(psi[256]), st.c, 1e-14, 0);
    wr_grid_destroy(g);
}

/* ---- phase gauge ----------------------------------------------------------- */

static double shear_by_hand(const wr_grid *g, const wr_params *p, int ma,
                            const double complex *psi)
{
    size_t nr = wr_grid_nr(g), nt = wr_grid_ntheta(g);
    double complex *d = malloc(nr * nt * sizeof *d);
    wr_grid_dtheta((wr_grid *)g, psi, d);
    const double *r = wr_grid_radii(g), *w = wr_grid_weights(g);
    double s = 0;
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double J = cimag(conj(psi[i * nt + j]) * d[i * nt + j]);
            s += 0.5 * p->stretch * w[i] * wr_grid_qtheta(g) * r[i] *
                 (double)ma * ma / (4 * pow(r[i], 4)) * J * J;
        }
    free(d);
    return s;
}

static void test_gauge(void **state)
{
    (void)state;
    const size_t nr = 8, nt = 32;
    const int ma = 125, k = 3;
    double r[8];
    smooth_radii(2.3, 2.5, nr, r);
    wr_grid *g = grid_on(r, nr, nt, 1);
    wr_params p = lame_params();
    double complex psi[8 * 32], psk[8 * 32];
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    double complex coef[8][9]; /* band-limited: modes -4..4 per ring */
    for (size_t i = 0; i < nr; i++)
        for (int n = 0; n < 9; n++)
            coef[i][n] = 2e-5 * (gsl_rng_uniform(rng) - 0.5 +
                                 I * (gsl_rng_uniform(rng) - 0.5));
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double th = wr_grid_theta(g, j);
            double complex v = 1e-4;
            for (int n = -4; n <= 4; n++)
                v += coef[i][n + 4] * cexp(I * n * th);
            psi[i * nt + j] = v;
            psk[i * nt + j] = v * cexp(I * k * th);
        }
    gsl_rng_free(rng);
    for (int combo = 0; combo < 8; combo++) {
        wr_gl_options o;
        wr_gl_options_default(&o);
        wr_gl_options_published(&o); /* the published forms */
        o.um_form = combo & 1;
        o.hoop = (combo >> 1) & 1;
        o.hoop_strain = WR_GL_HOOP_EXACT;
        o.msq = (combo >> 2) & 1;
        wr_gl *a, *b;
        o.carrier = ma;
        assert_ok(wr_gl_create_lame(g, &p, &o, &a));
        o.carrier = ma - k;
        assert_ok(wr_gl_create_lame(g, &p, &o, &b));
        double um_a, um_b, nl_a, nl_b, up_a, up_b;
        assert_ok(wr_gl_eval_term(a, WR_GL_TERM_M, psi, &um_a, NULL));
        assert_ok(wr_gl_eval_term(b, WR_GL_TERM_M, psk, &um_b, NULL));
        assert_ok(wr_gl_eval_term(a, WR_GL_TERM_NONLIN, psi, &nl_a, NULL));
        assert_ok(wr_gl_eval_term(b, WR_GL_TERM_NONLIN, psk, &nl_b, NULL));
        assert_ok(wr_gl_eval_term(a, WR_GL_TERM_PSI, psi, &up_a, NULL));
        assert_ok(wr_gl_eval_term(b, WR_GL_TERM_PSI, psk, &up_b, NULL));
        if (o.msq == WR_GL_MSQ_MBAR)
            assert_close(um_b, um_a, 1e-11, 0);      /* invariant */
        else
            assert_true(fabs(um_b - um_a) > 1e-3 * um_a);
        /* exact hoop strain: U_nonlin minus the shear term is invariant */
        double ha = nl_a - shear_by_hand(g, &p, ma, psi);
        double hb = nl_b - shear_by_hand(g, &p, ma - k, psk);
        assert_close(hb, ha, 1e-9, 1e-12 * nl_a);
        assert_true(fabs(up_b - up_a) > 1e-6 * up_a);  /* U_psi is not */
        wr_gl_destroy(a);
        wr_gl_destroy(b);
    }
    /* expanded hoop strain is not invariant */
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the published forms */
    wr_gl *a, *b;
    o.carrier = ma;
    assert_ok(wr_gl_create_lame(g, &p, &o, &a));
    o.carrier = ma - k;
    assert_ok(wr_gl_create_lame(g, &p, &o, &b));
    double nl_a, nl_b;
    assert_ok(wr_gl_eval_term(a, WR_GL_TERM_NONLIN, psi, &nl_a, NULL));
    assert_ok(wr_gl_eval_term(b, WR_GL_TERM_NONLIN, psk, &nl_b, NULL));
    double ha = nl_a - shear_by_hand(g, &p, ma, psi);
    double hb = nl_b - shear_by_hand(g, &p, ma - k, psk);
    assert_true(fabs(hb - ha) > 1e-6 * fabs(ha));
    wr_gl_destroy(a);
    wr_gl_destroy(b);
    wr_grid_destroy(g);
}

/* ---- .npy I/O ------------------------------------------------------------- */

static void test_npy_io(void **state)
{
    (void)state;
    double r[5] = {1.5, 1.6, 1.8, 2.0, 2.1};
    wr_grid *g = grid_on(r, 5, 8, 1);
    double complex psi[40], back[40];
    assert_ok(wr_gl_init_random(g, 1.0, 9, 0, psi));
    const char *path = "build/tests/test_gl_psi.npy";
    assert_ok(wr_gl_psi_write(g, path, NULL, psi));
    assert_ok(wr_gl_psi_read(g, path, back));
    for (int k = 0; k < 40; k++)
        assert_true(psi[k] == back[k]);
    wr_dtype dt;
    int nd;
    size_t shape[2];
    double rr[5];
    assert_ok(wr_npy_read("build/tests/test_gl_psi_r.npy", WR_DTYPE_FLOAT64, &nd,
                          shape, rr, 5));
    assert_int_equal(nd, 1);
    for (int i = 0; i < 5; i++)
        assert_true(rr[i] == r[i]);
    assert_ok(wr_npy_info(path, &dt, &nd, shape));
    assert_int_equal(dt, WR_DTYPE_COMPLEX128);
    wr_grid *g2 = grid_on(r, 5, 16, 1);
    double complex big[80];
    assert_status(wr_gl_psi_read(g2, path, big), WR_EINVAL);
    assert_status(wr_gl_psi_read(g, "build/tests/no_such_file.npy", back), WR_EIO);
    wr_grid_destroy(g2);
    wr_grid_destroy(g);
    remove(path);
    remove("build/tests/test_gl_psi_r.npy");
}

/* ---- measurements ------------------------------------------------------- */

static void test_measurements(void **state)
{
    (void)state;
    const size_t nr = 21, nt = 64;
    double r[21];
    smooth_radii(1.0, 3.0, nr, r);
    wr_grid *g = grid_on(r, nr, nt, 1);
    double complex *psi = malloc(nr * nt * sizeof *psi);
    /* a vortex z - z0 at r0 = 2.05, theta0 = 1.0 */
    double x0 = 2.05 * cos(1.0), y0 = 2.05 * sin(1.0);
    for (int sgn = 1; sgn >= -1; sgn -= 2) {
        for (size_t i = 0; i < nr; i++)
            for (size_t j = 0; j < nt; j++) {
                double th = wr_grid_theta(g, j);
                psi[i * nt + j] = (r[i] * cos(th) - x0) + sgn * I * (r[i] * sin(th) - y0);
            }
        wr_gl_defect d[4];
        size_t cnt;
        assert_ok(wr_gl_defects(g, psi, d, 4, &cnt));
        assert_int_equal(cnt, 1);
        assert_int_equal(d[0].charge, sgn);
        assert_close(d[0].r, 2.05, 0, 0.11);
        assert_close(d[0].theta, 1.0, 0, 2 * M_PI / nt);
        int wind[21];
        assert_ok(wr_gl_winding(g, psi, wind));
        assert_int_equal(wind[0], 0);
        assert_int_equal(wind[nr - 1], sgn);
    }
    /* modulation length of r cos(5 theta) e^{3 i theta}: pi r / 5 */
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double th = wr_grid_theta(g, j);
            psi[i * nt + j] = i == 0 ? 1.0 : r[i] * cos(5 * th) * cexp(3 * I * th);
        }
    double ell[21], mode[21];
    assert_ok(wr_gl_modulation_length(g, psi, ell, mode));
    assert_true(isnan(ell[0]) && isnan(mode[0]));
    for (size_t i = 1; i < nr; i++) {
        assert_close(ell[i], M_PI * r[i] / 5, 1e-14, 0);
        assert_close(mode[i], 10, 0, 0);
    }
    wr_grid_destroy(g);
    /* sector: winding counts the full circle */
    wr_grid *gs = grid_on(r, 2, 16, 4);
    for (size_t i = 0; i < 2; i++)
        for (size_t j = 0; j < 16; j++)
            psi[i * 16 + j] = cexp(I * 4.0 * (double)(i + 1) * wr_grid_theta(gs, j));
    int ws[2];
    assert_ok(wr_gl_winding(gs, psi, ws));
    assert_int_equal(ws[0], 4);
    assert_int_equal(ws[1], 8);
    wr_grid_destroy(gs);
    /* Eq. 17 at the grid radii equals scales.h's wr_ell_par */
    wr_params p = lame_params();
    double rr[4] = {1.2, 2.0, 2.4, 2.9};
    wr_grid *g4 = grid_on(rr, 4, 8, 1);
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the published forms */
    o.carrier = 100;
    wr_gl *gl;
    assert_ok(wr_gl_create_lame(g4, &p, &o, &gl));
    double e17[4];
    assert_ok(wr_gl_ell_par_eq17(gl, e17));
    for (int i = 0; i < 4; i++) {
        double want;
        assert_ok(wr_ell_par(&p, rr[i], &want));
        assert_close(e17[i], want, 1e-13, 0);
    }
    wr_gl_destroy(gl);
    wr_grid_destroy(g4);
    free(psi);
}

/* init_local: winding n_i = round(m_bar - m_a), U_m far below slaved. */
static void test_init_local(void **state)
{
    (void)state;
    const size_t nr = 16, nt = 128;
    double r[16];
    smooth_radii(1.5, 2.8, nr, r);
    wr_grid *g = grid_on(r, nr, nt, 1);
    wr_params p = lame_params();
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the published forms */
    o.carrier = 110;
    wr_gl *gl;
    assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
    double complex *psi = malloc(nr * nt * sizeof *psi);
    double mb[16], um_loc, um_sl;
    int w[16];
    assert_ok(wr_gl_init_local(gl, psi));
    assert_ok(wr_gl_winding(g, psi, w));
    assert_ok(wr_gl_get_background(gl, NULL, NULL, NULL, mb, NULL));
    for (size_t i = 0; i < nr; i++)
        assert_int_equal(w[i], (int)lround(mb[i] - 110));
    assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_M, psi, &um_loc, NULL));
    assert_ok(wr_gl_init_slaved(gl, psi));
    assert_ok(wr_gl_eval_term(gl, WR_GL_TERM_M, psi, &um_sl, NULL));
    assert_true(um_loc < 1e-3 * um_sl);
    assert_status(wr_gl_init_local(gl, NULL), WR_EINVAL);
    free(psi);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
}

int main(void)
{
    gsl_set_error_handler_off(); /* the test checks statuses itself */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_gradients_random),
        cmocka_unit_test(test_fused_generic),
        cmocka_unit_test(test_upsi_analytic),
        cmocka_unit_test(test_unonlin_slaved),
        cmocka_unit_test(test_um_at_mbar),
        cmocka_unit_test(test_pure_state),
        cmocka_unit_test(test_gauge),
        cmocka_unit_test(test_npy_io),
        cmocka_unit_test(test_measurements),
        cmocka_unit_test(test_init_local),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
