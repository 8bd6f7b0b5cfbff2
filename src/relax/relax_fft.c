/* Azimuthal spectral derivatives of the FvK relaxer (docs/theory.md Sec. 5:
 * FFTW planned once, spectral d_theta with the Nyquist mode of the odd
 * derivative zeroed, unnormalised transforms scaled explicitly).
 *
 * One 1-D r2c and one c2r plan of length ntheta (FFTW_ESTIMATE,
 * FFTW_UNALIGNED) are made in wr_relax_alloc and executed per ring with the
 * new-array interface, so the ring loops can run under OpenMP and every
 * ring is transformed by the same code path whatever the thread count.
 *
 * D (first derivative, Nyquist zeroed) is a real antisymmetric circulant:
 * D^T = -D.  D2 (multiplier -k^2, Nyquist kept) is symmetric.  The adjoint
 * routine applies -D and D2, which makes the gradient the exact transpose
 * of the discrete energy's operators. */
#include "relax_state.h"

/* Spectrum buffer `which` (0 or 1) of ring i, as interleaved (re, im)
 * doubles (works whether or not <complex.h> preceded <fftw3.h>). */
static double *ring_spec(const wr_relax *rx, size_t i, int which)
{
    return rx->spec + 2 * (2 * i + (size_t)which) * rx->nk;
}

/* Wavenumber of index q (q <= nt/2) for D; 0 at the Nyquist index. */
static double k_odd(const wr_relax *rx, size_t q)
{
    if (rx->nt % 2 == 0 && q == rx->nt / 2)
        return 0.0;
    return (double)q;
}

void wr_fvk_ring_deriv(const wr_relax *rx, size_t i, const double *in,
                       double *d1, double *d2)
{
    double *a = ring_spec(rx, i, 0), *b = ring_spec(rx, i, 1);
    const double s = 1.0 / (double)rx->nt;
    fftw_execute_dft_r2c(rx->fwd, (double *)in, (fftw_complex *)a);
    if (d2) {
        for (size_t q = 0; q < rx->nk; q++) {
            double k2 = -(double)q * (double)q * s;
            b[2 * q] = a[2 * q] * k2;
            b[2 * q + 1] = a[2 * q + 1] * k2;
        }
        fftw_execute_dft_c2r(rx->bwd, (fftw_complex *)b, d2);
    }
    if (d1) {
        for (size_t q = 0; q < rx->nk; q++) {
            double k = k_odd(rx, q) * s, re = a[2 * q];
            a[2 * q] = -a[2 * q + 1] * k;
            a[2 * q + 1] = re * k;
        }
        fftw_execute_dft_c2r(rx->bwd, (fftw_complex *)a, d1);
    }
}

void wr_fvk_ring_adjoint(const wr_relax *rx, size_t i, double *pin,
                         const double *qin, double *out)
{
    double *a = ring_spec(rx, i, 0), *b = ring_spec(rx, i, 1);
    const double s = 1.0 / (double)rx->nt;
    const size_t nt = rx->nt;
    fftw_execute_dft_r2c(rx->fwd, pin, (fftw_complex *)a);
    if (qin)
        fftw_execute_dft_r2c(rx->fwd, (double *)qin, (fftw_complex *)b);
    for (size_t q = 0; q < rx->nk; q++) {
        double k = k_odd(rx, q) * s, k2 = -(double)q * (double)q * s;
        double re = a[2 * q], im = a[2 * q + 1];
        /* -D: multiply by -i k */
        a[2 * q] = im * k;
        a[2 * q + 1] = -re * k;
        if (qin) {
            a[2 * q] += b[2 * q] * k2;
            a[2 * q + 1] += b[2 * q + 1] * k2;
        }
    }
    /* pin is no longer needed: it receives the transform. */
    fftw_execute_dft_c2r(rx->bwd, (fftw_complex *)a, pin);
    for (size_t j = 0; j < nt; j++)
        out[j] += pin[j];
}
