/* U_psi, the amplitude-gradient term of the GL energy: paper Eq. 16,
 * (1/2) int dtheta int r dr [sigma_rr |d_r Psi|^2 + 4 |sigma_tt| r^-2
 * |d_theta Psi|^2] (physics.md Sec. 4; its Euler-Lagrange equation with
 * r sigma_rr = const is Eq. 13; the second lines of the SI's
 * coarse-grained strain and bending densities, SI "Strain and energy
 * densities", eq:c-g-urad-0-main and eq:c-g-ubend-main).  Discrete sums
 * of gl.h:
 *   radial     sum_j c_rad,i |Psi_{i+1,j} - Psi_{i,j}|^2 over intervals,
 *              c_rad,i = f_r (1/2) q (c_i + c_{i+1})/2 / h_i, c_i = r_i
 *              sigma_rr(r_i)
 *   azimuthal  c_th,i |D Psi|^2, c_th,i = f_t (1/2) w_i q 4 |sigma_tt|_i / r_i
 * with f_r = f_t = 1 (Eq. 16, WR_GL_PSI_PREF_EQ16) or f_r = 1/2, f_t = 1/4
 * (the SI's densities, WR_GL_PSI_PREF_SI; physics.md Sec. 8 item 2).
 * Parts: 0 the interval [i, i+1] (0 for the last ring), 1 the azimuthal
 * sum of ring i.  Slot WR_GL_TERM_PSI. */
#include "band.h"
#include "gl_term.h"

static void psi_coefficients(const wr_gl *gl, double *k)
{
    const wr_grid *g = gl->g;
    const size_t nr = g->nr;
    const double q = g->q;
    const int si = gl->o.psi_prefactor == WR_GL_PSI_PREF_SI;
    const double frad = si ? 0.5 : 1.0, fth = si ? 0.25 : 1.0;
    for (size_t i = 0; i < nr; i++) {
        double r = g->r[i], w = g->w[i];
        k[WR_GL_PSI_CTH * nr + i] = fth * 0.5 * w * q * 4.0 * gl->stt[i] / r;
        k[WR_GL_PSI_CRAD * nr + i] =
            i + 1 < nr ? frad * 0.5 * q * 0.5 *
                             (r * gl->sigma_rr[i] +
                              g->r[i + 1] * gl->sigma_rr[i + 1]) /
                             g->h[i]
                       : 0.0;
    }
}

static inline __attribute__((always_inline)) void
psi_points(const wr_gl_ring *c, double *e, const int grad)
{
    const double complex *p = c->p, *d = c->d, *up = c->up, *dn = c->dn;
    double complex *P = c->P, *T = c->T;
    const size_t i = c->i, nr = c->nr;
    const double *crad = c->k + WR_GL_PSI_CRAD * nr;
    const double cth = c->k[WR_GL_PSI_CTH * nr + i];
    const double cup = i + 1 < nr ? crad[i] : 0.0;
    const double cdn = i > 0 ? crad[i - 1] : 0.0;
    const double gth = 2.0 * c->w * cth;
    const double gup = 2.0 * c->w * cup, gdn = 2.0 * c->w * cdn;
    double erad = 0.0, eth = 0.0;
    for (size_t j = 0; j < c->nt; j++) {
        const double complex pj = p[j], dj = d[j];
        eth += creal(dj) * creal(dj) + cimag(dj) * cimag(dj);
        double complex dl = up[j] - pj; /* 0 at the last ring */
        erad += creal(dl) * creal(dl) + cimag(dl) * cimag(dl);
        if (grad) {
            P[j] += gdn * (pj - dn[j]) - gup * dl;
            T[j] += gth * dj;
        }
    }
    e[0] = i + 1 < nr ? cup * erad : 0.0;
    e[1] = cth * eth;
}

static void psi_ring(const wr_gl_ring *c, double *e)
{
    if (c->P)
        psi_points(c, e, 1);
    else
        psi_points(c, e, 0);
}

/* Azimuthal part: 2 w c_th k^2 on a and c. */
static void psi_pc_diag(const wr_gl_pc_ring *c, double d[3])
{
    const double x = 2.0 * c->w * c->k[WR_GL_PSI_CTH * c->nr + c->i] * c->k2;
    d[0] += x;
    d[1] += x;
}

/* Radial part: 2 w c_rad (e_i - e_i+1)(.)^T on a and on c between free
 * rings; an interval to a fixed (Dirichlet) end ring adds to the diagonal
 * of the free ring. */
static void psi_pc_band(const wr_gl *gl, const double *k, double wp,
                        size_t i0, size_t nf, double inv_es, double *A)
{
    const size_t BW = WR_GL_PC_BW;
    const double *crad = k + WR_GL_PSI_CRAD * gl->g->nr;
    if (wp == 0.0)
        return;
    if (i0 > 0) { /* interval to the fixed inner ring */
        const double w = 2.0 * wp * crad[i0 - 1] * inv_es;
        A[0] += w;
        A[BW] += w;
    }
    if (i0 + nf < gl->g->nr) { /* to the fixed outer ring */
        const double w = 2.0 * wp * crad[i0 + nf - 1] * inv_es;
        A[2 * (nf - 1) * BW] += w;
        A[(2 * nf - 1) * BW] += w;
    }
    for (size_t f = 0; f + 1 < nf; f++) {
        const double w = 2.0 * wp * crad[i0 + f] * inv_es;
        const double g[2] = {1.0, -1.0};
        const size_t ia[2] = {2 * f, 2 * f + 2}, ic[2] = {2 * f + 1, 2 * f + 3};
        wr_band_add_outer(A, BW, 2, ia, g, w);
        wr_band_add_outer(A, BW, 2, ic, g, w);
    }
}

const wr_gl_term_desc wr_gl_term_psi = {
    .name = "u_psi",
    .slot = WR_GL_TERM_PSI,
    .ncoef = WR_GL_PSI_NCOEF,
    .nparts = 2,
    .coefficients = psi_coefficients,
    .ring = psi_ring,
    .pc_diag = psi_pc_diag,
    .pc_band = psi_pc_band,
};
