/* The shear (orientation) term of U_nonlin: the second term of paper
 * Eq. 15, (Y/2) int dtheta int r dr (m_a^2 / (4 r^4)) |Psi|^4 (d_theta
 * arg Psi)^2, with |Psi|^4 (d_theta arg Psi)^2 = J^2, J = Im(conj(Psi)
 * D Psi) (physics.md Sec. 4; the Im{...}^2 term of the SI's coarse-grained
 * strain density, SI "Strain and energy densities", eq:c-g-urad-0-main).
 * Discrete sum of gl.h: c_sh,i sum_j J_ij^2, c_sh,i = f (Y/2) w_i q r_i
 * m_a^2 / (4 r_i^4), f = 1 (Eq. 15's 1/8, WR_GL_SHEAR_EQ15) or 1/2 (the
 * SI's 1/16, WR_GL_SHEAR_SI; physics.md Sec. 3, inconsistency 3); the term
 * is off with WR_GL_SHEAR_NONE (the default).  Slot WR_GL_TERM_NONLIN. */
#include "gl_term.h"

static int shear_active(const wr_gl_options *o)
{
    return o->shear != WR_GL_SHEAR_NONE;
}

/* Built for every option (f = 0 without the term): the fused kernel of
 * gl_energy.c reads it. */
static void shear_coefficients(const wr_gl *gl, double *k)
{
    const wr_grid *g = gl->g;
    const double q = g->q, ma = (double)gl->o.carrier;
    const double fsh = gl->o.shear == WR_GL_SHEAR_SI     ? 0.5
                       : gl->o.shear == WR_GL_SHEAR_NONE ? 0.0
                                                         : 1.0;
    for (size_t i = 0; i < g->nr; i++) {
        double r = g->r[i], w = g->w[i];
        k[WR_GL_SHEAR_CSH * g->nr + i] = fsh * 0.5 * gl->Y * w * q * r * ma *
                                         ma / (4.0 * r * r * r * r);
    }
}

static inline __attribute__((always_inline)) double
shear_points(const wr_gl_ring *c, const int grad)
{
    const double complex *p = c->p, *d = c->d;
    double complex *P = c->P, *T = c->T;
    const double csh = c->k[WR_GL_SHEAR_CSH * c->nr + c->i];
    const double gsh = c->w * 2.0 * csh;
    double shear = 0.0;
    for (size_t j = 0; j < c->nt; j++) {
        const double complex pj = p[j], dj = d[j];
        double J = wr_gl_im_conj_mul(pj, dj);
        shear += J * J;
        if (grad) {
            double a = gsh * J;
            P[j] -= a * wr_gl_mul_i(dj);
            T[j] += a * wr_gl_mul_i(pj);
        }
    }
    return csh * shear;
}

static void shear_ring(const wr_gl_ring *c, double *e)
{
    e[0] = c->P ? shear_points(c, 1) : shear_points(c, 0);
}

/* The phase stiffness 2 w c_sh rho k^2 on c. */
static void shear_pc_diag(const wr_gl_pc_ring *c, double d[3])
{
    if (c->w != 0.0)
        d[1] += 2.0 * c->w * c->k[WR_GL_SHEAR_CSH * c->nr + c->i] * c->rho *
                c->k2;
}

const wr_gl_term_desc wr_gl_term_shear = {
    .name = "shear",
    .slot = WR_GL_TERM_NONLIN,
    .ncoef = WR_GL_SHEAR_NCOEF,
    .nparts = 1,
    .active = shear_active,
    .coefficients = shear_coefficients,
    .ring = shear_ring,
    .pc_diag = shear_pc_diag,
};
