/* Azimuthal spectral derivatives of the FvK relaxer (physics.md Sec. 5:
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
#include "relax_internal.h"

static fftw_complex *ring_spec(const wr_relax *rx, size_t i, int which)
{
    return rx->spec + (2 * i + (size_t)which) * rx->nk;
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
    fftw_complex *a = ring_spec(rx, i, 0), *b = ring_spec(rx, i, 1);
    const double s = 1.0 / (double)rx->nt;
    fftw_execute_dft_r2c(rx->fwd, (double *)in, a);
    if (d2) {
        for (size_t q = 0; q < rx->nk; q++) {
            double k2 = -(double)q * (double)q * s;
            b[q][0] = a[q][0] * k2;
            b[q][1] = a[q][1] * k2;
        }
        fftw_execute_dft_c2r(rx->bwd, b, d2);
    }
    if (d1) {
        for (size_t q = 0; q < rx->nk; q++) {
            double k = k_odd(rx, q) * s, re = a[q][0];
            a[q][0] = -a[q][1] * k;
            a[q][1] = re * k;
        }
        fftw_execute_dft_c2r(rx->bwd, a, d1);
    }
}

void wr_fvk_ring_adjoint(const wr_relax *rx, size_t i, double *pin,
                         const double *qin, double *out)
{
    fftw_complex *a = ring_spec(rx, i, 0), *b = ring_spec(rx, i, 1);
    const double s = 1.0 / (double)rx->nt;
    const size_t nt = rx->nt;
    fftw_execute_dft_r2c(rx->fwd, pin, a);
    if (qin)
        fftw_execute_dft_r2c(rx->fwd, (double *)qin, b);
    for (size_t q = 0; q < rx->nk; q++) {
        double k = k_odd(rx, q) * s, k2 = -(double)q * (double)q * s;
        double re = a[q][0], im = a[q][1];
        /* -D: multiply by -i k */
        a[q][0] = im * k;
        a[q][1] = -re * k;
        if (qin) {
            a[q][0] += b[q][0] * k2;
            a[q][1] += b[q][1] * k2;
        }
    }
    /* pin is no longer needed: it receives the transform. */
    fftw_execute_dft_c2r(rx->bwd, a, pin);
    for (size_t j = 0; j < nt; j++)
        out[j] += pin[j];
}
