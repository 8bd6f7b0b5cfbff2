/* U_m, the wrinkle-number term of the GL energy: paper Eq. 10,
 * (B/2) int dtheta int dr |Psi|^2 r^-3 m^2 (m - m_bar)^2 (physics.md
 * Sec. 4; the SI's coarse-grained bending density's first line with the
 * substrate density, SI "Strain and energy densities", eq:c-g-ubend-main
 * and eq:c-g-usub-main).  Discrete sums of gl.h:
 *   covariant  c_m,i |D Psi - i q_i Psi|^2
 *   exact      c_m,i (J - q_i rho)^2 / (rho + eta^2)   (default)
 * with c_m,i = f (B/2) w_i q r_i^-3 M_i^2, q_i = m_bar(r_i) - m_a, M_i =
 * m_bar(r_i) or m_a (option msq), f = 1 (Eq. 10, WR_GL_UM_PREF_EQ10) or 2
 * (the SI's ring energy expanded about m_bar, WR_GL_UM_PREF_SI; physics.md
 * Sec. 8 item 2, docs/theory.md Sec. 8.2).  Slot WR_GL_TERM_M. */
#include "gl_term.h"

static void um_coefficients(const wr_gl *gl, double *k)
{
    const wr_grid *g = gl->g;
    const wr_gl_options *o = &gl->o;
    const size_t nr = g->nr;
    const double q = g->q, ma = (double)o->carrier;
    const double fm = o->um_prefactor == WR_GL_UM_PREF_SI ? 2.0 : 1.0;
    double emax = 0.0;
    for (size_t i = 0; i < nr; i++) {
        double r = g->r[i], w = g->w[i];
        double M = o->msq == WR_GL_MSQ_MBAR ? gl->mbar[i] : ma;
        k[WR_GL_UM_CM * nr + i] = fm * 0.5 * gl->B * w * q * M * M / (r * r * r);
        k[WR_GL_UM_QM * nr + i] = gl->mbar[i] - ma;
        emax = fmax(emax, 2.0 * r * sqrt(gl->phi2[i]) / gl->mbar[i]);
    }
    /* eta^2 (gl.h): the default from m_bar, not m_a, so the gauge holds */
    double eta = o->eta > 0 ? o->eta : 1e-3 * (emax > 0 ? emax : 1.0);
    k[WR_GL_UM_NCOEF * nr] = eta * eta;
}

static inline __attribute__((always_inline)) double
um_points(const wr_gl_ring *c, const int exact, const int grad)
{
    const double complex *p = c->p, *d = c->d;
    double complex *P = c->P, *T = c->T;
    const double cm = c->k[WR_GL_UM_CM * c->nr + c->i];
    const double qm = c->k[WR_GL_UM_QM * c->nr + c->i];
    const double eta2 = c->k[WR_GL_UM_NCOEF * c->nr];
    const double gm = 2.0 * c->w * cm;
    double em = 0.0;
    for (size_t j = 0; j < c->nt; j++) {
        const double complex pj = p[j], dj = d[j];
        if (!exact) {
            double complex Z = dj - qm * wr_gl_mul_i(pj);
            em += creal(Z) * creal(Z) + cimag(Z) * cimag(Z);
            if (grad) {
                double complex G = gm * Z;
                T[j] += G;
                P[j] += qm * wr_gl_mul_i(G);
            }
        } else {
            double rho = creal(pj) * creal(pj) + cimag(pj) * cimag(pj);
            double J = wr_gl_im_conj_mul(pj, dj);
            double u = J - qm * rho, den = rho + eta2;
            em += u * u / den;
            if (grad) {
                double a = gm * u / den;
                double b = 0.5 * gm * u * u / (den * den);
                P[j] += a * (-wr_gl_mul_i(dj) - 2.0 * qm * pj) - 2.0 * b * pj;
                T[j] += a * wr_gl_mul_i(pj);
            }
        }
    }
    return cm * em;
}

static void um_ring(const wr_gl_ring *c, double *e)
{
    const int exact = c->gl->o.um_form == WR_GL_UM_EXACT;
    if (exact)
        e[0] = c->P ? um_points(c, 1, 1) : um_points(c, 1, 0);
    else
        e[0] = c->P ? um_points(c, 0, 1) : um_points(c, 0, 0);
}

/* The covariant form's quadratic part, for either form (gl_precond.c):
 * 2 w c_m [(k^2 + Q^2) on a and c, -2 Q k between them], Q = q_i. */
static void um_pc_diag(const wr_gl_pc_ring *c, double d[3])
{
    const double cm0 = c->k[WR_GL_UM_CM * c->nr + c->i];
    const double Q = c->k[WR_GL_UM_QM * c->nr + c->i], cm = 2.0 * c->w * cm0;
    const double x = cm * (c->k2 + Q * Q);
    d[0] += x;
    d[1] += x;
    d[2] += -2.0 * c->w * 2.0 * cm0 * Q * c->kq;
}

const wr_gl_term_desc wr_gl_term_um = {
    .name = "u_m",
    .slot = WR_GL_TERM_M,
    .ncoef = WR_GL_UM_NCOEF,
    .nscalar = 1, /* eta^2 */
    .nparts = 1,
    .coefficients = um_coefficients,
    .ring = um_ring,
    .pc_diag = um_pc_diag,
};
