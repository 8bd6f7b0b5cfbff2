/* The hoop term of U_nonlin: the first term of paper Eq. 15,
 * (Y/2) int dtheta int r dr [S / (4 r^2) - Phi^2]^2 (physics.md Sec. 4,
 * "Hoop constraint" and "exact-hoop-strain variant"; the last line of the
 * SI's coarse-grained strain density, SI "Strain and energy densities",
 * eq:c-g-urad-0-main; the ring average of SI Sec. 4, "Minimizing the
 * coarse-grained energy").  Hoop strain S (option hoop_strain) m_a^2 |Psi|^2
 * (Eq. 15) or |(D + i m_a) Psi|^2 (exact); form (option hoop), with
 * kap_i = 1/(4 r_i^2), c_h,i = (Y/2) w_i r_i 2 pi (ring, nonlocal) or
 * (Y/2) w_i q r_i (pointwise):
 *   ring       c_h,i [kap_i <S>_i - Phi_i^2]^2, <S>_i the ring mean
 *   pointwise  c_h,i sum_j [kap_i S_ij - Phi_i^2]^2
 *   nonlocal   E_in(W), W_ij = kap_i S_ij - Phi_i^2, the relaxed in-plane
 *              energy of the whole sheet (gl_nonlocal.c), a whole-field
 *              stage; the ring value c_h stands for it in the
 *              preconditioner.
 * Slot WR_GL_TERM_NONLIN. */
#include <string.h>

#include "gl_term.h"

/* Hoop strain S_ij (gl.h): m_a^2 rho (expanded) or |(D + i m_a) Psi|^2. */
static inline double hoop_s(int exact, double ma, double complex p,
                            double complex d)
{
    if (!exact)
        return ma * ma * (creal(p) * creal(p) + cimag(p) * cimag(p));
    double complex Z = d + ma * wr_gl_mul_i(p);
    return creal(Z) * creal(Z) + cimag(Z) * cimag(Z);
}

/* Add f * grad S into P, T. */
static inline void hoop_grad(int exact, double ma, double f, double complex p,
                             double complex d, double complex *P,
                             double complex *T)
{
    if (!exact) {
        *P += f * 2.0 * ma * ma * p;
    } else {
        double complex Z = d + ma * wr_gl_mul_i(p);
        *T += f * 2.0 * Z;
        *P -= f * 2.0 * ma * wr_gl_mul_i(Z);
    }
}

static void hoop_coefficients(const wr_gl *gl, double *k)
{
    const wr_grid *g = gl->g;
    const size_t nr = g->nr;
    const double q = g->q;
    for (size_t i = 0; i < nr; i++) {
        double r = g->r[i], w = g->w[i];
        k[WR_GL_HOOP_CH * nr + i] =
            0.5 * gl->Y * w * r *
            (gl->o.hoop != WR_GL_HOOP_POINTWISE ? 2.0 * M_PI : q);
        k[WR_GL_HOOP_KAP * nr + i] = 1.0 / (4.0 * r * r);
    }
}

/* ---- the non-local form: its sheet, and the node values W_ij ---------- */

static size_t hoop_bytes(const wr_grid *g, const wr_gl_options *o,
                         double r_out)
{
    return o->hoop == WR_GL_HOOP_NONLOCAL ? wr_gl_nonlocal_bytes(g, r_out) : 0;
}

static wr_status hoop_setup(const wr_gl *gl, const double *k,
                            const wr_gl_background *bg, void **state)
{
    (void)k;
    if (gl->o.hoop != WR_GL_HOOP_NONLOCAL)
        return WR_OK;
    wr_gl_nonlocal *nl;
    WR_TRY(wr_gl_nonlocal_create(gl->g, gl->Y, bg->nu, bg->r_out, &nl));
    *state = nl;
    return WR_OK;
}

static void hoop_release(void *state) { wr_gl_nonlocal_destroy(state); }

/* Node values W_ij = kap_i S_ij - Phi_i^2 of ring i (D Psi into the ring's
 * scratch row for the exact hoop strain; the ring stage computes it
 * again). */
static void nonlocal_nodes(const wr_gl *gl, const double *k,
                           wr_gl_nonlocal *nl, size_t i,
                           const double complex *psi)
{
    const size_t nt = gl->g->ntheta;
    const double complex *p = psi + i * nt;
    const int exact_h = gl->o.hoop_strain == WR_GL_HOOP_EXACT;
    const double ma = (double)gl->o.carrier;
    const double kap = k[WR_GL_HOOP_KAP * gl->g->nr + i], ph = gl->phi2[i];
    double complex *d = gl->dpsi + i * gl->ld;
    if (exact_h) {
        memcpy(d, p, nt * sizeof *d);
        wr_gl_ring_dtheta(gl, d);
    }
    double *o = wr_gl_nonlocal_nodes(nl) + i * nt;
    for (size_t j = 0; j < nt; j++)
        o[j] = kap * hoop_s(exact_h, ma, p[j], exact_h ? d[j] : 0.0) - ph;
}

/* Whole-field stage of the non-local form: the nodes of every ring, the
 * in-plane energy, and with grad the nodes' gradient coefficients for the
 * ring stage. */
static double hoop_field(const wr_gl *gl, const double *k, void *state,
                         const double complex *psi, double w, int grad)
{
    wr_gl_nonlocal *nl = state;
    if (!nl)
        return 0.0;
    const size_t nr = gl->g->nr, n = nr * gl->g->ntheta;
    (void)n;
#pragma omp parallel for schedule(static) if (n >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)nr; il++)
        nonlocal_nodes(gl, k, nl, (size_t)il, psi);
    return wr_gl_nonlocal_eval(nl, k + WR_GL_HOOP_KAP * nr, w, grad);
}

/* ---- the ring stage ----------------------------------------------------- */

double wr_gl_hoop_ring_residual(const wr_gl_ring *c)
{
    const int exact_h = c->gl->o.hoop_strain == WR_GL_HOOP_EXACT;
    const double ma = (double)c->gl->o.carrier;
    const size_t nt = c->nt;
    double sum = 0.0;
    if (!exact_h) {
        const double *pp = (const double *)c->p;
#pragma omp simd reduction(+ : sum)
        for (size_t j = 0; j < 2 * nt; j++)
            sum += pp[j] * pp[j];
        sum *= ma * ma;
    } else {
        for (size_t j = 0; j < nt; j++)
            sum += hoop_s(exact_h, ma, c->p[j], c->d[j]);
    }
    const double kap = c->k[WR_GL_HOOP_KAP * c->nr + c->i];
    return kap * sum / (double)nt - c->gl->phi2[c->i];
}

enum { RING, POINTWISE, NONLOCAL };

/* The points of ring i for the form (RING: h = H the ring residual,
 * NONLOCAL: the gradient factor from the whole-field stage); returns the
 * pointwise form's sum of h^2. */
static inline __attribute__((always_inline)) double
hoop_points(const wr_gl_ring *c, const int exact_h, const int form,
            const int grad, double H)
{
    const double complex *p = c->p, *d = c->d;
    double complex *P = c->P, *T = c->T;
    const size_t nt = c->nt;
    const double ma = (double)c->gl->o.carrier, phi2 = c->gl->phi2[c->i];
    const double ch = c->k[WR_GL_HOOP_CH * c->nr + c->i];
    const double kap = c->k[WR_GL_HOOP_KAP * c->nr + c->i];
    const double fring = form == RING ? 1.0 / (double)nt : 1.0;
    const double gh = c->w * 2.0 * ch * kap * fring;
    const double *hw = form == NONLOCAL
                           ? wr_gl_nonlocal_nodes((wr_gl_nonlocal *)c->state) +
                                 c->i * nt
                           : NULL;
    double hoop = 0.0;
    for (size_t j = 0; j < nt; j++) {
        const double complex pj = p[j], dj = d[j];
        double h = H;
        if (form == POINTWISE) {
            h = kap * hoop_s(exact_h, ma, pj, dj) - phi2;
            hoop += h * h;
        }
        /* ring: d/dS_ij of ch H^2 = 2 ch H kap / nt;
         * pointwise: d/dS_ij of ch h^2 = 2 ch h kap;
         * nonlocal: w kap dE/dW_ij (gl_nonlocal.c). */
        if (grad)
            hoop_grad(exact_h, ma, form == NONLOCAL ? hw[j] : gh * h, pj, dj,
                      &P[j], &T[j]);
    }
    return hoop;
}

static double hoop_form(const wr_gl_ring *c, const int exact_h, double H)
{
    const int form = c->gl->o.hoop == WR_GL_HOOP_RING        ? RING
                     : c->gl->o.hoop == WR_GL_HOOP_POINTWISE ? POINTWISE
                                                             : NONLOCAL;
    if (form == POINTWISE)
        return c->P ? hoop_points(c, exact_h, POINTWISE, 1, 0.0)
                    : hoop_points(c, exact_h, POINTWISE, 0, 0.0);
    if (c->P && form == RING)
        hoop_points(c, exact_h, RING, 1, H);
    else if (c->P)
        hoop_points(c, exact_h, NONLOCAL, 1, 0.0);
    return 0.0;
}

/* Energy of ring i: c_h H^2 (ring), c_h sum_j h^2 (pointwise), 0
 * (nonlocal: the whole-field stage has it). */
static void hoop_ring(const wr_gl_ring *c, double *e)
{
    const double ch = c->k[WR_GL_HOOP_CH * c->nr + c->i];
    const int ring = c->gl->o.hoop == WR_GL_HOOP_RING;
    const double H = ring ? wr_gl_hoop_ring_residual(c) : 0.0;
    const double hoop = c->gl->o.hoop_strain == WR_GL_HOOP_EXACT
                            ? hoop_form(c, 1, H)
                            : hoop_form(c, 0, H);
    e[0] = ch * (ring ? H * H : hoop);
}

/* About the ring intensity rho: the amplitude stiffness 2 w c_h (2 kap
 * m_a^2)^2 rho (on a at q = 0 only for the ring form, / nt; on every q
 * pointwise) and the tension 2 w c_h H 2 kap m_a^2 where positive, H =
 * kap m_a^2 rho - Phi^2 (the ring value for the nonlocal form). */
static void hoop_pc_diag(const wr_gl_pc_ring *c, double d[3])
{
    if (c->w == 0.0)
        return;
    const size_t i = c->i, nt = c->nt;
    const double ma = (double)c->gl->o.carrier;
    const double kap = c->k[WR_GL_HOOP_KAP * c->nr + i];
    const double hres = kap * ma * ma * c->rho - c->gl->phi2[i];
    const double kk = 2.0 * kap * ma * ma; /* dS-coefficient */
    const double ch = 2.0 * c->w * c->k[WR_GL_HOOP_CH * c->nr + i];
    if (c->gl->o.hoop != WR_GL_HOOP_POINTWISE) {
        if (c->q == 0)
            d[0] += ch * kk * kk * c->rho / (double)nt;
        const double t = ch * hres * kk / (double)nt;
        if (t > 0) {
            d[0] += t;
            d[1] += t;
        }
    } else {
        d[0] += ch * kk * kk * c->rho;
        const double t = ch * hres * kk;
        if (t > 0) {
            d[0] += t;
            d[1] += t;
        }
    }
}

const wr_gl_term_desc wr_gl_term_hoop = {
    .name = "hoop",
    .slot = WR_GL_TERM_NONLIN,
    .ncoef = WR_GL_HOOP_NCOEF,
    .nparts = 1,
    .coefficients = hoop_coefficients,
    .bytes = hoop_bytes,
    .setup = hoop_setup,
    .release = hoop_release,
    .field = hoop_field,
    .ring = hoop_ring,
    .pc_diag = hoop_pc_diag,
};
