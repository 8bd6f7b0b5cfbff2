/* Private layout of the Ginzburg-Landau functional (gl.h): background
 * arrays and the per-ring coefficients of the discrete energy, computed
 * once at create time.  Not installed. */
#ifndef WRINKLE_GL_PRIVATE_H
#define WRINKLE_GL_PRIVATE_H

#include "grid_private.h"
#include "wrinkle/gl.h"

struct wr_gl {
    const wr_grid *g;
    wr_gl_options o;
    double B, K, Y;
    /* background, nr values each */
    double *sigma_rr, *phi2, *stt, *mbar, *dlogphi;
    /* coefficients of the discrete sums (gl.h), nr values unless noted */
    double *c_m;    /* (B/2) w_i q r_i^-3 M_i^2                         */
    double *q_m;    /* m_bar(r_i) - m_a                                 */
    double *c_rad;  /* nr-1: (1/2) q (c_i + c_{i+1})/2 / h_i            */
    double *c_th;   /* (1/2) w_i q 4 |sigma_tt|_i / r_i                  */
    double *c_hoop; /* ring: (Y/2) w_i r_i 2 pi; pointwise: (Y/2) w_i q r_i */
    double *kap;    /* 1 / (4 r_i^2)                                    */
    double *c_sh;   /* f (Y/2) w_i q r_i m_a^2 / (4 r_i^4)               */
    double *ering;  /* scratch: per-ring (per-interval) energies, summed in
                       ring order so results do not depend on the threads */
    double eta2, psi_scale;
    /* scratch, nr * ntheta, FFTW-aligned */
    double complex *dpsi, *tacc;
};

/* Remove the Nyquist mode (-1)^j of each of nrings rings of nt angles (even
 * nt; no-op for odd nt): the projection wr_gl_minimize applies to its start
 * and gradients.  Hidden (not exported); used by gl_minimize.c and bench/. */
void wr_gl_priv_drop_nyquist(size_t nt, size_t nrings, double complex *a);

#endif
