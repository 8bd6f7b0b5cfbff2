/* Banded symmetric positive definite matrices, one per azimuthal Fourier
 * mode: the shared machinery of the two preconditioners (relax_precond.c
 * for the FvK relaxer, gl_precond.c for the GL minimiser).
 *
 * Storage is GSL's band layout for gsl_linalg_cholesky_band_decomp: an N x
 * N matrix with bw columns (half bandwidth bw - 1) is AB(j, k) = A(j + k,
 * j), AB row-major N x bw; after wr_band_factor the same array holds the
 * Cholesky factor L (A = L L^T) in that layout.  Every solve and product
 * acts on two interleaved right-hand sides y[2 i], y[2 i + 1] (the real and
 * imaginary parts of one mode's coefficients): one pass over the factor
 * for both columns (GSL's own solve runs the reference CBLAS dtbsv once
 * per column). */
#ifndef WRINKLE_BAND_H
#define WRINKLE_BAND_H

#include <stddef.h>

/* A += w g g^T for a functional g with nt terms at distinct indices idx. */
void wr_band_add_outer(double *A, size_t bw, int nt, const size_t *idx,
                       const double *g, double w);

/* Cholesky factor in place (GSL's band layout and algorithm); 0 on
 * success, -1 if not positive definite (or not finite). */
int wr_band_factor(double *A, size_t N, size_t bw);

/* y := L^-1 y (forward substitution). */
void wr_band_solve_l(const double *L, size_t N, size_t bw, double *y);
/* y := L^-T y (back substitution). */
void wr_band_solve_lt(const double *L, size_t N, size_t bw, double *y);
/* y := (L L^T)^-1 y. */
void wr_band_solve(const double *L, size_t N, size_t bw, double *y);
/* t := L^T y. */
void wr_band_mul_lt(const double *L, size_t N, size_t bw, const double *y,
                    double *t);
/* y := L t. */
void wr_band_mul_l(const double *L, size_t N, size_t bw, const double *t,
                   double *y);

#endif
