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
    double *e_rad, *e_th, *e_nl; /* per-ring parts of U_psi, U_nonlin */
    double *gbad;                /* per ring: NaN if its gradient is not finite */
    double eta2, psi_scale;
    /* scratch, nr rows of ld >= ntheta values (ld a multiple of 4, so that
     * every row has the 64-byte alignment of row 0 on which the per-ring
     * plans below were made): D Psi and the accumulated dE/d(D Psi) */
    size_t ld;
    double complex *dpsi, *tacc;
    fftw_plan rfwd, rbwd; /* in-place, one ring of ntheta, single-threaded */
    fftw_plan rfwd_oop;   /* out-of-place forward, a Psi row into dpsi,
                             used when the row's alignment allows it     */
    int oop_align;        /* fftw_alignment_of of its planning input     */
    /* the minimiser's preconditioner transforms (gl_precond.c), planned here
     * so that wr_gl_minimize never calls the FFTW planner: r2c / c2r of the
     * real (a) and imaginary (b) parts of the free rings, strided over the
     * interleaved field, FFTW_UNALIGNED (new-array execute) */
    size_t pc_i0, pc_nf;
    fftw_plan pc_fa, pc_fb, pc_ba, pc_bb;
    /* WR_GL_HOOP_NONLOCAL (gl_nonlocal.c): the in-plane response of the
     * sheet, whose cell nl_off + c is the grid's cell c; cell hoop
     * eigenstrain and its gradient ([nl_nc][ntheta]), node coefficients
     * of the gradient ([nr][ntheta]) */
    struct wr_inplane *nl;
    size_t nl_off, nl_nc;
    double *nl_w, *nl_gw, *nl_node;
};
/* The non-local hoop term (gl_nonlocal.c): set up at create time (grid
 * radii inside [1, r_out]); evaluation from the node values W_ij in
 * gl->nl_node: the energy, and with grad the per-node coefficients
 * weight * kap_i * dE/dW_ij in their place (the factor of grad S_ij). */
wr_status wr_gl_nonlocal_setup(wr_gl *gl, double nu, double r_out);
/* Bytes the setup allocates on grid g for a sheet out to r_out (0 if the
 * grid does not fit). */
size_t wr_gl_nonlocal_bytes(const wr_grid *g, double r_out);
void wr_gl_nonlocal_free(wr_gl *gl);
double wr_gl_nonlocal_eval(wr_gl *gl, double weight, int grad);

/* Remove the Nyquist mode (-1)^j of each of nrings rings of nt angles (even
 * nt; no-op for odd nt): the projection wr_gl_minimize applies to its start
 * and gradients.  Hidden (not exported); used by gl_minimize.c and bench/. */
void wr_gl_priv_drop_nyquist(size_t nt, size_t nrings, double complex *a);

/* The minimiser's preconditioner (gl_precond.c): the change of variables
 * Psi = exp(i phi) F^-1 L^-T y over the free rings [i0, i0 + nf). */
typedef struct wr_gl_pc wr_gl_pc;
/* The four plans of gl->pc_* (called by wr_gl_create; single-threaded
 * planner as for the ring plans). */
wr_status wr_gl_pc_plan(wr_gl *gl);
wr_status wr_gl_pc_create(const wr_gl *gl, size_t i0, size_t nf,
                          wr_gl_pc **out);
void wr_gl_pc_destroy(wr_gl_pc *pc);
/* Number of doubles of y (4 nf (ntheta/2 + 1), some of them fixed at 0:
 * the imaginary parts of the real modes and the Nyquist mode). */
size_t wr_gl_pc_nvars(const wr_gl_pc *pc);
/* Assemble and factor P at psi (the full field), scaled by 1 / es. */
wr_status wr_gl_pc_build(wr_gl_pc *pc, const wr_gl *gl,
                         const double complex *psi, double es);
/* y = F exp(-i phi) v and out = exp(i phi) F^-1 y, v and out the free
 * rings (nf ntheta values). */
void wr_gl_pc_to_modes(wr_gl_pc *pc, const double complex *v, double *y);
void wr_gl_pc_from_modes(wr_gl_pc *pc, const double *y, double complex *out);
void wr_gl_pc_solve_lt(const wr_gl_pc *pc, double *y); /* y = L^-T y */
void wr_gl_pc_solve_l(const wr_gl_pc *pc, double *y);  /* y = L^-1 y */
void wr_gl_pc_mul_lt(const wr_gl_pc *pc, double *y);   /* y = L^T y  */

#endif
