/* Tests of the demodulation of a real pattern into GL variables, the
 * relaxed sheet's background, C_bar and the prefactor variants (gl.h,
 * src/gl/gl_demod.c; docs/theory.md Secs. 4, 7, 8.2):
 *   - a synthetic slaved pattern zeta = Re[Psi0 e^{i m_a theta}] built from
 *     a known, modulated Psi0 on a fine input grid is demodulated onto a GL
 *     grid with other radii: Psi within 1e-4 of Psi0, the GL energy within
 *     1e-3 (done-when 1 of issue 13 asks for 1%); on coinciding radii to
 *     round-off; the automatic carrier is the dominant mode;
 *   - the background of a relaxer handle: Lamé stresses of the exact
 *     axisymmetric start, Phi^2 = 0 there, and Phi^2 = A^2 m^2/(4 r^2) for
 *     zeta = A cos(m theta);
 *   - C_bar against the closed form of int 2 pi r 2 sqrt(BK) ln(L/r)/(Y r);
 *   - the prefactor variants: U_m doubles, radial U_psi halves, azimuthal
 *     U_psi quarters, gradients still exact;
 *   - every rejection. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define grid_on wr_test_grid

/* tau 6, Bo 27, sqrt(Bo eps) = 0.05 (m_bar = 23.2 r), unbounded sheet. */
static wr_params test_params(void)
{
    wr_params p;
    wr_params_default(&p);
    p.eps = 0.0025 / 27.0;
    return p;
}

enum { MA = 46 };

/* The known amplitude: slaved radial profile times a modulation with
 * modes -5, 2, -1, 5 (band-limited, |n| <= 5). */
static double complex psi0(const wr_params *p, double r, double th)
{
    wr_tft_point t;
    wr_tft_eval(p, r, &t);
    double a = 2.0 * r * sqrt(t.phi2) / MA * (1.0 + 0.2 * sin(3.0 * (r - 1.5)));
    return a * ((1.0 + 0.3 * cos(3.0 * th)) * cexp(2.0 * I * th) +
                0.2 * I * cexp(-5.0 * I * th));
}

/* Input pattern on nr_in x nt_in at radii rin. */
static double *pattern(const wr_params *p, size_t nr_in, size_t nt_in,
                       const double *rin)
{
    double *z = malloc(nr_in * nt_in * sizeof *z);
    for (size_t i = 0; i < nr_in; i++)
        for (size_t j = 0; j < nt_in; j++) {
            double th = 2.0 * M_PI * (double)j / (double)nt_in;
            z[i * nt_in + j] = creal(psi0(p, rin[i], th) * cexp(I * MA * th));
        }
    return z;
}

struct cmp {
    double psi_err, e_err;
    wr_gl_energy e, e0;
    wr_gl_demod_info info;
};

static struct cmp demod_compare(const double *rgl, size_t nr, size_t nt,
                                size_t nr_in, size_t nt_in, const double *rin,
                                int carrier)
{
    wr_params p = test_params();
    wr_grid *g = grid_on(rgl, nr, nt, 1);
    double *z = pattern(&p, nr_in, nt_in, rin);
    size_t n = nr * nt;
    double complex *ps = malloc(n * sizeof *ps), *ref = malloc(n * sizeof *ref);
    wr_gl_demod_options o;
    assert_ok(wr_gl_demod_options_default(&o));
    o.carrier = carrier;
    struct cmp c;
    assert_ok(wr_gl_demodulate(g, nr_in, nt_in, rin, z, &o, ps, &c.info));
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            double th = wr_grid_theta(g, j);
            /* the carrier found may differ from MA: same zeta */
            double complex r0 = psi0(&p, rgl[i], th) *
                                cexp(I * (MA - c.info.carrier) * th);
            ref[i * nt + j] = r0;
            num = fmax(num, cabs(ps[i * nt + j] - r0));
            den = fmax(den, cabs(r0));
        }
    c.psi_err = num / den;
    wr_gl_options go;
    wr_gl_options_default(&go);
    wr_gl_options_published(&go); /* the published forms */
    go.carrier = c.info.carrier;
    wr_gl *gl;
    assert_ok(wr_gl_create_lame(g, &p, &go, &gl));
    assert_ok(wr_gl_eval(gl, ps, &c.e, NULL));
    assert_ok(wr_gl_eval(gl, ref, &c.e0, NULL));
    c.e_err = fabs(c.e.total - c.e0.total) / fabs(c.e0.total);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
    free(z);
    free(ps);
    free(ref);
    return c;
}

static void uniform(double a, double b, size_t n, double *r)
{
    for (size_t i = 0; i < n; i++)
        r[i] = a + (b - a) * (double)i / (double)(n - 1);
}

static void test_synthetic_slaved(void **state)
{
    (void)state;
    enum { NRI = 241, NTI = 256, NR = 41, NT = 64 };
    double rin[NRI], rgl[NR];
    uniform(1.4, 2.6, NRI, rin);
    /* smooth non-uniform GL radii that do not coincide with the input's */
    for (size_t i = 0; i < NR; i++) {
        double s = (double)i / (NR - 1);
        rgl[i] = 1.5 + 1.0 * (s + 0.3 * s * (1.0 - s)) + 1e-4 * sin(7.0 * s);
    }
    rgl[0] = 1.5 + 0.0013;
    struct cmp c = demod_compare(rgl, NR, NT, NRI, NTI, rin, MA);
    printf("synthetic slaved, interpolated radii: max |Psi - Psi0|/max|Psi0| "
           "= %.3e, |dE|/E = %.3e (E0 = %.6e: U_m %.4e U_psi %.4e U_nonlin "
           "%.4e), band %d, captured %.15f\n", c.psi_err, c.e_err,
           c.e0.total, c.e0.u_m, c.e0.u_psi, c.e0.u_nonlin, c.info.band,
           c.info.captured);
    assert_int_equal(c.info.carrier, MA);
    assert_int_equal(c.info.band, MA / 2);
    assert_true(c.psi_err < 1e-4);
    assert_true(c.e_err < 1e-3);
    assert_close(c.info.captured, 1.0, 1e-12, 0);
    /* the field is not trivial: all three terms carry energy */
    assert_true(c.e0.u_m > 0 && c.e0.u_psi > 0 && c.e0.u_nonlin > 0);

    /* GL radii = every 6th input radius: exact up to round-off */
    double rsub[NR];
    for (size_t i = 0; i < NR; i++)
        rsub[i] = rin[6 * i];
    c = demod_compare(rsub, NR, NT, NRI, NTI, rin, MA);
    printf("coinciding radii: %.3e, |dE|/E = %.3e\n", c.psi_err, c.e_err);
    assert_true(c.psi_err < 1e-12);
    assert_true(c.e_err < 1e-10);

    /* automatic carrier: the dominant mode is MA + 2 (the e^{2 i theta}
     * part of Psi0); the same zeta in another gauge */
    c = demod_compare(rsub, NR, NT, NRI, NTI, rin, 0);
    printf("automatic carrier %d, band %d, error %.3e\n", c.info.carrier,
           c.info.band, c.psi_err);
    assert_int_equal(c.info.carrier, MA + 2);
    assert_true(c.psi_err < 1e-12);
}

static void test_demod_rejections(void **state)
{
    (void)state;
    enum { NRI = 11, NTI = 64, NT = 32 };
    double rin[NRI], rgl[5], rbad[NRI];
    uniform(1.0, 2.0, NRI, rin);
    uniform(1.2, 1.8, 5, rgl);
    wr_grid *g = grid_on(rgl, 5, NT, 1), *gs = grid_on(rgl, 5, NT, 2);
    double *z = calloc(NRI * NTI, sizeof *z);
    for (size_t i = 0; i < NRI; i++)
        for (size_t j = 0; j < NTI; j++)
            z[i * NTI + j] = cos(12.0 * 2.0 * M_PI * (double)j / NTI);
    double complex ps[5 * NT];
    wr_gl_demod_options o;
    wr_gl_demod_options_default(&o);
    assert_status(wr_gl_demod_options_default(NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(NULL, NRI, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(g, NRI, NTI, NULL, z, &o, ps, NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, NULL, &o, ps, NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, NULL, NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(gs, NRI, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(g, NRI, 6, rin, z, &o, ps, NULL), WR_EINVAL);
    assert_status(wr_gl_demodulate(g, 0, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    memcpy(rbad, rin, sizeof rbad);
    rbad[4] = rbad[3];
    assert_status(wr_gl_demodulate(g, NRI, NTI, rbad, z, &o, ps, NULL), WR_EINVAL);
    rbad[4] = NAN;
    assert_status(wr_gl_demodulate(g, NRI, NTI, rbad, z, &o, ps, NULL), WR_EINVAL);
    /* GL radii outside the input */
    assert_status(wr_gl_demodulate(g, 5, NTI, rin + 6, z, &o, ps, NULL), WR_EDOMAIN);
    o.carrier = -1;
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    o.carrier = 31; /* input's highest mode is 31 */
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    o.carrier = 12;
    o.band = 16; /* 2 band >= GL ntheta 32 */
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EDOMAIN);
    o.band = 12; /* band >= carrier */
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EDOMAIN);
    o.band = -2;
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    o.band = 0;
    z[3 * NTI + 5] = INFINITY;
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EINVAL);
    /* no pattern: no carrier */
    memset(z, 0, NRI * NTI * sizeof *z);
    o.carrier = 0;
    assert_status(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, NULL), WR_EDOMAIN);
    /* band edge accepted: carrier 12, band 11 */
    for (size_t j = 0; j < NTI; j++)
        z[5 * NTI + j] = cos(12.0 * 2.0 * M_PI * (double)j / NTI);
    o.carrier = 12;
    o.band = 11;
    wr_gl_demod_info info;
    assert_ok(wr_gl_demodulate(g, NRI, NTI, rin, z, &o, ps, &info));
    assert_int_equal(info.band, 11);
    wr_grid_destroy(g);
    wr_grid_destroy(gs);
    free(z);
}

/* Relaxer handle with the exact Lamé start and no noise. */
static wr_relax *small_relax(wr_params *p)
{
    wr_params_default(p);
    p->tau = 4.0;
    p->bo = 10.0;
    p->eps = 1e-3;
    p->stretch = 1e3;
    p->r_out = 6.0;
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 40;
    o.ntheta = 32;
    o.zeta_noise = 0.0;
    wr_relax *rx = NULL;
    assert_ok(wr_relax_create(p, &o, &rx));
    return rx;
}

static void test_background_relax(void **state)
{
    (void)state;
    wr_params p;
    wr_relax *rx = small_relax(&p);
    size_t nr, nt;
    assert_ok(wr_relax_shape(rx, &nr, &nt));
    double *r = malloc(nr * sizeof *r);
    assert_ok(wr_relax_radii(rx, r));
    /* GL radii: midpoints 2..11 */
    enum { N = 10 };
    double rm[N], srr[N], phi2[N], stt[N], mb[N];
    for (size_t i = 0; i < N; i++)
        rm[i] = 0.5 * (r[i + 2] + r[i + 3]);
    wr_grid *g = grid_on(rm, N, 16, 1);
    assert_ok(wr_gl_background_relax(rx, g, srr, phi2, stt, mb));
    double worst_s = 0, worst_t = 0, worst_p = 0;
    for (size_t i = 0; i < N; i++) {
        double lr, lt;
        assert_ok(wr_lame_eval_array(&p, 1, &rm[i], &lr, &lt, NULL));
        worst_s = fmax(worst_s, fabs(srr[i] - lr) / lr);
        worst_t = fmax(worst_t, fabs(stt[i] - (lt < 0 ? -lt : 0.0)));
        worst_p = fmax(worst_p, phi2[i]);
        assert_close(mb[i], rm[i] * pow(p.bo / p.eps, 0.25), 1e-14, 0);
    }
    printf("relax background of the Lame start: sigma_rr rel err %.2e, "
           "|sigma_tt| abs err %.2e, max Phi^2 %.2e\n", worst_s, worst_t,
           worst_p);
    assert_true(worst_s < 1e-3);  /* midpoint strains of a second-order grid */
    assert_true(worst_t < 1e-3);
    assert_true(worst_p < 1e-15); /* flat sheet: no wasted length */
    /* zeta = A cos(m theta) on the same displacements: Phi^2 rises by
     * exactly <(d_theta zeta)^2>/(2 r^2) = A^2 m^2/(4 r^2) */
    double *ur = malloc(nr * nt * sizeof *ur), *ut = malloc(nr * nt * sizeof *ut),
           *z = malloc(nr * nt * sizeof *z);
    assert_ok(wr_relax_get_state(rx, ur, ut, z));
    const double A = 1e-3, m = 5.0;
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++)
            z[i * nt + j] = A * cos(m * 2.0 * M_PI * (double)j / (double)nt);
    assert_ok(wr_relax_set_state(rx, ur, ut, z));
    assert_ok(wr_gl_background_relax(rx, g, srr, phi2, stt, mb));
    for (size_t i = 0; i < N; i++)
        assert_close(phi2[i], A * A * m * m / (4.0 * rm[i] * rm[i]), 1e-9, 1e-18);
    /* rejections */
    assert_status(wr_gl_background_relax(NULL, g, srr, phi2, stt, mb), WR_EINVAL);
    assert_status(wr_gl_background_relax(rx, NULL, srr, phi2, stt, mb), WR_EINVAL);
    assert_status(wr_gl_background_relax(rx, g, NULL, phi2, stt, mb), WR_EINVAL);
    assert_status(wr_gl_background_relax(rx, g, srr, phi2, stt, NULL), WR_EINVAL);
    double rout[2] = {5.0, 7.0};
    wr_grid *g2 = grid_on(rout, 2, 16, 1);
    assert_status(wr_gl_background_relax(rx, g2, srr, phi2, stt, mb), WR_EDOMAIN);
    wr_grid_destroy(g2);
    wr_grid_destroy(g);
    wr_relax_destroy(rx);
    free(r);
    free(ur);
    free(ut);
    free(z);
}

static void test_c_bar(void **state)
{
    (void)state;
    wr_params p = test_params();
    enum { NR = 401 };
    double r[NR];
    uniform(1.0, 2.9, NR, r);
    wr_grid *g = grid_on(r, NR, 8, 1);
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the published forms */
    o.carrier = 40;
    wr_gl *gl;
    assert_ok(wr_gl_create_lame(g, &p, &o, &gl));
    double cb, L = p.tau / 2.0;
    assert_ok(wr_gl_c_bar(gl, &cb));
    /* int_a^b ln(L/r) dr = [r ln(L/r) + r]_a^b */
    double F = (2.9 * log(L / 2.9) + 2.9) - (1.0 * log(L) + 1.0);
    double ref = 2.0 * M_PI * 2.0 * sqrt(p.eps * p.bo) / p.stretch * F;
    printf("C_bar %.10e, closed form %.10e\n", cb, ref);
    assert_close(cb, ref, 1e-5, 0);
    assert_status(wr_gl_c_bar(NULL, &cb), WR_EINVAL);
    assert_status(wr_gl_c_bar(gl, NULL), WR_EINVAL);
    wr_gl_destroy(gl);
    wr_grid_destroy(g);
}

static void test_prefactor_variants(void **state)
{
    (void)state;
    wr_params p = test_params();
    enum { NR = 24, NT = 32 };
    double r[NR];
    uniform(1.8, 2.2, NR, r);
    wr_grid *g = grid_on(r, NR, NT, 1);
    double complex *rad = malloc(NR * NT * sizeof *rad),
                   *azi = malloc(NR * NT * sizeof *azi),
                   *rnd = malloc(NR * NT * sizeof *rnd);
    for (size_t i = 0; i < NR; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = wr_grid_theta(g, j);
            rad[i * NT + j] = 0.01 * sin(5.0 * r[i]);     /* d_theta = 0 */
            azi[i * NT + j] = 0.01 * cexp(3.0 * I * th);  /* d_r = 0     */
        }
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl_options_published(&o); /* the published forms */
    assert_int_equal(o.um_prefactor, WR_GL_UM_PREF_EQ10);
    assert_int_equal(o.psi_prefactor, WR_GL_PSI_PREF_EQ16);
    o.carrier = 46;
    wr_gl *pub, *si;
    assert_ok(wr_gl_create_lame(g, &p, &o, &pub));
    o.um_prefactor = WR_GL_UM_PREF_SI;
    o.psi_prefactor = WR_GL_PSI_PREF_SI;
    assert_ok(wr_gl_create_lame(g, &p, &o, &si));
    wr_gl_energy a, b;
    assert_ok(wr_gl_eval(pub, azi, &a, NULL));
    assert_ok(wr_gl_eval(si, azi, &b, NULL));
    assert_close(b.u_m, 2.0 * a.u_m, 1e-14, 0);
    assert_close(b.u_psi, 0.25 * a.u_psi, 1e-14, 0);
    assert_close(b.u_nonlin, a.u_nonlin, 1e-14, 0);
    assert_ok(wr_gl_eval(pub, rad, &a, NULL));
    assert_ok(wr_gl_eval(si, rad, &b, NULL));
    assert_close(b.u_psi, 0.5 * a.u_psi, 1e-14, 0);
    assert_true(a.u_psi > 0);
    /* gradients stay exact */
    assert_ok(wr_gl_init_slaved(si, rnd));
    assert_ok(wr_gl_init_random(g, 0.5 * wr_gl_psi_scale(si), 3, 1, rnd));
    double err;
    assert_ok(wr_gl_gradcheck(si, rnd, 120, 5, &err));
    printf("SI prefactors: gradcheck max rel err %.2e\n", err);
    assert_true(err < 1e-6);
    o.um_prefactor = 2;
    wr_gl *bad = NULL;
    assert_status(wr_gl_create_lame(g, &p, &o, &bad), WR_EINVAL);
    o.um_prefactor = 0;
    o.psi_prefactor = -1;
    assert_status(wr_gl_create_lame(g, &p, &o, &bad), WR_EINVAL);
    assert_null(bad);
    wr_gl_destroy(pub);
    wr_gl_destroy(si);
    wr_grid_destroy(g);
    free(rad);
    free(azi);
    free(rnd);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_synthetic_slaved),
        cmocka_unit_test(test_demod_rejections),
        cmocka_unit_test(test_background_relax),
        cmocka_unit_test(test_c_bar),
        cmocka_unit_test(test_prefactor_variants),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
