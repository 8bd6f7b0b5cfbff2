/* The in-plane elastic response of the annulus to a prescribed hoop
 * eigenstrain: the shared in-plane operator of the FvK relaxer's
 * preconditioner (relax_precond.c) and of the GL functional's non-local
 * hoop term (gl_energy.c, WR_GL_HOOP_NONLOCAL).  Not installed.
 *
 * Sheet: radii r_0 < ... < r_{nr-1} (cells c = [r_c, r_c+1], h_c, midpoints
 * m_c), nt uniform angles, plane-stress modulus C = Y / (1 - nu^2), free
 * edges.  Strains of relax_fvk.c without zeta, plus a cell hoop strain W:
 *   e_rr = (u_r,c+1 - u_r,c)/h,  e_tt = (D u_t + u_r)/m + W_cj,
 *   e_rt = (1/2)(D u_r / m + (u_t,c+1 - u_t,c)/h - u_t / m)
 * (node values averaged to the midpoint), and the energy
 *   E_in(u; W) = sum_{c, j} (C/2) [e_rr^2 + e_tt^2 + 2 nu e_rr e_tt
 *                + 2 (1 - nu) e_rt^2] m_c h_c dtheta.
 * W is the wasted length that a wrinkle amplitude takes out of the hoop
 * direction (the fast average of (d_theta zeta)^2 / (2 r^2)); the relaxed
 * response energy is
 *   E(W) = min_u E_in(u; W) = (1/2) W^T (D - G^T A^-1 G) W,
 * exactly quadratic in W, and its gradient (envelope theorem) the cell hoop
 * stress of the relaxed state times the cell weight:
 *   dE/dW_cj = C (e_tt + nu e_rr)_cj m_c h_c dtheta.
 * A is block diagonal in the azimuthal mode q; for mode q the unknowns
 * (a_i, b_i) = (u_r^, i u_theta^)_i make it a real symmetric banded matrix
 * (half bandwidth 3), factored once by band.c.  Rigid rotation (q = 0),
 * translation (q = 1) and the Nyquist rotation-like mode are zero modes of
 * A; they carry no strain, so G W is orthogonal to them and a shift of
 * INPLANE_SHIFT C per unit area on the diagonal makes A definite without
 * changing any strain beyond round-off. */
#ifndef WRINKLE_INPLANE_H
#define WRINKLE_INPLANE_H

#include <stddef.h>

#include "wrinkle/common.h"

/* Band columns of a mode's in-plane matrix (half bandwidth + 1). */
#define WR_INPLANE_BW 4

/* The stretching Hessian of mode k (k = 0 at the Nyquist index for D) on
 * (a_i, b_i) interleaved, 2 nr unknowns, no shift, rows and columns scaled
 * by sc = (sqrt s_a, sqrt s_b, sqrt s_a, sqrt s_b) (the relaxer's mass
 * factors; 1 for the plain operator); A is 2 nr x WR_INPLANE_BW, zeroed
 * here. */
void wr_inplane_assemble(size_t nr, const double *h, const double *rm,
                         double dth, double C, double nu, double k,
                         const double sc[4], double *A);

/* The relaxed stiffness of mode k (the wavenumber; 0 for theta-constant
 * fields) as a dense (nr-1) x (nr-1) row-major matrix K: for a hoop
 * eigenstrain whose unnormalised spectrum at mode k is W_c (complex, per
 * cell) the mode's relaxed energy is E_k = (1/2) W^H K W (inplane.c's E_q;
 * E(W) = (1/nt) sum_q c_q E_q).  K = diag(w) - G^T A_k^-1 G is symmetric
 * positive semidefinite; a theta-constant field W_cj = w_c has W_c = nt w_c,
 * so its energy is (nt/2) w^T K w.  Radii and the sheet as for
 * wr_inplane_create (full circle, dtheta = 2 pi / nt).  Costs nr - 1
 * banded solves of the mode's matrix. */
wr_status wr_inplane_mode_stiffness(const double *radii, size_t nr, size_t nt,
                                    double Y, double nu, double k, double *K);

typedef struct wr_inplane wr_inplane;

/* Factor the nt/2 + 1 mode matrices of the sheet on radii[nr] (nr >= 3,
 * strictly increasing, > 0) with nt >= 4 angles on a k-fold sector
 * (sector k = 0 or 1: the full circle; else the nt angles span 2 pi / k,
 * mode q is the wavenumber k q, and E is the energy of the whole annulus,
 * dtheta = 2 pi / nt as in grid.h).  Plans FFTW (not concurrently with
 * other planning). */
wr_status wr_inplane_create(const double *radii, size_t nr, size_t nt,
                            unsigned sector, double Y, double nu,
                            wr_inplane **out);
void wr_inplane_destroy(wr_inplane *ip);
/* Bytes wr_inplane_create allocates (FFTW's two plans not included). */
size_t wr_inplane_bytes(size_t nr, size_t nt);

/* E(W) of a cell field W [nr-1][nt] and, if grad != NULL, dE/dW
 * [nr-1][nt].  Not reentrant on one object (own scratch). */
void wr_inplane_energy(wr_inplane *ip, const double *W, double *E,
                       double *grad);

/* Energy per azimuthal mode q = 0 .. nt/2 (the sum over q is E(W)) into
 * e[nt/2 + 1]. */
void wr_inplane_energy_modes(wr_inplane *ip, const double *W, double *e);

#endif
