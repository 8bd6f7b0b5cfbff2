/* The spectral azimuthal derivative of one ring of the GL grid (grid.h's
 * D, Sec. 5 of docs/theory.md), used by the evaluation (gl_energy.c) and
 * by the terms (term_*.c): forward FFT, multiply by i k (Nyquist 0),
 * backward FFT, with the per-ring plans the GL object made once. */
#include "gl_term.h"

/* row *= i k / ntheta (k = the grid's wavenumbers, Nyquist 0), in real
 * arithmetic. */
WR_TARGET_CLONES
static void scale_ik(size_t nt, const double *restrict kn, double scale,
                     double *restrict row)
{
#pragma omp simd
    for (size_t j = 0; j < nt; j++) {
        double k = kn[j] * scale, re = row[2 * j], im = row[2 * j + 1];
        row[2 * j] = -k * im;
        row[2 * j + 1] = k * re;
    }
}

/* Spectral d_theta of one ring from src into row (in place when src ==
 * row; rows of ld values, 64-byte aligned like the row the per-ring plans
 * were made on). */
void wr_gl_ring_dtheta_from(const wr_gl *gl, const double complex *src,
                            double complex *row)
{
    const wr_grid *g = gl->g;
    size_t nt = g->ntheta;
    if (src == row)
        fftw_execute_dft(gl->rfwd, (fftw_complex *)row, (fftw_complex *)row);
    else /* FFTW does not write the input of an out-of-place 1-D plan */
        fftw_execute_dft(gl->rfwd_oop, (fftw_complex *)src,
                         (fftw_complex *)row);
    scale_ik(nt, g->kn, 1.0 / (double)nt, (double *)row);
    fftw_execute_dft(gl->rbwd, (fftw_complex *)row, (fftw_complex *)row);
}

void wr_gl_ring_dtheta(const wr_gl *gl, double complex *row)
{
    wr_gl_ring_dtheta_from(gl, row, row);
}
