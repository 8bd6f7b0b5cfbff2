/* Private view of the polar grid (grid.h) for the modules built on it:
 * the struct and the spectral-derivative kernel on caller scratch.
 * Not installed. */
#ifndef WRINKLE_GRID_PRIVATE_H
#define WRINKLE_GRID_PRIVATE_H

#include <complex.h>
#include <fftw3.h>

#include "internal.h"
#include "wrinkle/grid.h"

struct wr_grid {
    size_t nr, ntheta;
    unsigned sector;
    double *r;       /* nr radii                                   */
    double *w;       /* nr trapezoid weights                       */
    double *h;       /* nr-1 interval lengths                      */
    double *kn;      /* ntheta wavenumbers (Nyquist 0), times k    */
    double q;        /* 2 pi / ntheta                              */
    fftw_plan fwd, bwd; /* in-place, all rings                     */
    unsigned plan_flags; /* FFTW_ESTIMATE or FFTW_MEASURE          */
    fftw_complex *scratch; /* nr * ntheta, owned                   */
};

/* In-place spectral d_theta of buf (nr * ntheta, allocated with
 * wr_grid_alloc so it has FFTW's alignment).  Thread-safe for distinct
 * buffers. */
void wr_grid_priv_dtheta(const wr_grid *g, double complex *buf);

/* Aligned allocation of n complex values (fftw_malloc); NULL on failure. */
double complex *wr_grid_priv_alloc(size_t n);
void wr_grid_priv_free(double complex *p);

#endif
