/* Private layout of the Ginzburg-Landau functional (gl.h): background
 * arrays, the terms of the energy (their descriptors: gl_term.h) with
 * their coefficients computed once at create time, scratch and plans.
 * Not installed. */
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
    /* the terms (gl_term.h, in the order of the table wr_gl_terms[]):
     * coefficients (kbuf) and per-ring energies (ebuf) of every term */
    struct wr_gl_term_inst *term;
    size_t nterm;
    double *kbuf, *ebuf;
    double *gbad; /* per ring: NaN if its gradient is not finite */
    double psi_scale;
    int fused;    /* 1: the fused kernel where it applies (gl_energy.c) */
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
};

/* One term of an object: its descriptor, whether the options select it,
 * its coefficients (ncoef columns of nr values, then nscalar values), its
 * per-ring energies (nparts columns of nr values) and own objects. */
typedef struct wr_gl_term_inst {
    const struct wr_gl_term_desc *d;
    int on;
    double *k, *e;
    void *state;
} wr_gl_term_inst;

/* The in-plane response of the sheet for the non-local hoop form
 * (gl_nonlocal.c, used by term_hoop.c): created for grid g (radii inside
 * [1, r_out]), stretching modulus Y, Poisson ratio nu; evaluation from the
 * node values W_ij in wr_gl_nonlocal_nodes(): the energy, and with grad
 * the per-node coefficients weight * kap_i * dE/dW_ij in their place (the
 * factor of grad S_ij). */
typedef struct wr_gl_nonlocal wr_gl_nonlocal;
wr_status wr_gl_nonlocal_create(const wr_grid *g, double Y, double nu,
                                double r_out, wr_gl_nonlocal **out);
/* Bytes the setup allocates on grid g for a sheet out to r_out (0 if the
 * grid does not fit). */
size_t wr_gl_nonlocal_bytes(const wr_grid *g, double r_out);
void wr_gl_nonlocal_destroy(wr_gl_nonlocal *nl);
double *wr_gl_nonlocal_nodes(wr_gl_nonlocal *nl); /* nr x ntheta */
/* The sheet's cell of the grid's cell 0, and the number of cells. */
void wr_gl_nonlocal_cells(const wr_gl_nonlocal *nl, size_t *off, size_t *nc);
double wr_gl_nonlocal_eval(wr_gl_nonlocal *nl, const double *kap,
                           double weight, int grad);

/* Use the fused kernel where it applies (on, the default) or always the
 * generic loop over the terms (off): for the test that compares them. */
void wr_gl_priv_set_fused(wr_gl *gl, int on);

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
