/* Banded SPD matrices of the preconditioners (band.h): assembly of outer
 * products, the banded Cholesky factorisation (the algorithm and storage
 * of GSL's gsl_linalg_cholesky_band_decomp, written here so that a matrix
 * that is not positive definite is a return value, not a call of GSL's
 * global error handler from inside an OpenMP loop), and the two-column
 * substitutions and products with the factor. */
#include <math.h>

#include "band.h"

void wr_band_add_outer(double *A, size_t bw, int nt, const size_t *idx,
                       const double *g, double w)
{
    for (int a = 0; a < nt; a++)
        for (int b = 0; b < nt; b++)
            if (idx[a] >= idx[b] && idx[a] - idx[b] < bw)
                A[idx[b] * bw + (idx[a] - idx[b])] += w * g[a] * g[b];
}

int wr_band_factor(double *A, size_t N, size_t bw)
{
    for (size_t j = 0; j < N; j++) {
        /* L(i, p) = A[p * bw + (i - p)] for 0 <= i - p < bw */
        double d = A[j * bw];
        for (size_t k = 1; k < bw && k <= j; k++) {
            const double l = A[(j - k) * bw + k];
            d -= l * l;
        }
        if (!(d > 0) || !isfinite(d))
            return -1;
        const double ljj = sqrt(d);
        A[j * bw] = ljj;
        for (size_t i = j + 1; i < N && i - j < bw; i++) {
            double s = A[j * bw + (i - j)];
            for (size_t p = i + 1 > bw ? i + 1 - bw : 0; p < j; p++)
                s -= A[p * bw + (i - p)] * A[p * bw + (j - p)];
            A[j * bw + (i - j)] = s / ljj;
        }
    }
    return 0;
}

void wr_band_solve_l(const double *L, size_t N, size_t bw, double *y)
{
    for (size_t i = 0; i < N; i++) {
        double a = y[2 * i], b = y[2 * i + 1];
        for (size_t k = 1; k < bw && k <= i; k++) {
            const double l = L[(i - k) * bw + k];
            a -= l * y[2 * (i - k)];
            b -= l * y[2 * (i - k) + 1];
        }
        const double d = 1.0 / L[i * bw];
        y[2 * i] = a * d;
        y[2 * i + 1] = b * d;
    }
}

void wr_band_solve_lt(const double *L, size_t N, size_t bw, double *y)
{
    for (size_t j = N; j-- > 0;) {
        double a = y[2 * j], b = y[2 * j + 1];
        for (size_t k = 1; k < bw && j + k < N; k++) {
            const double l = L[j * bw + k];
            a -= l * y[2 * (j + k)];
            b -= l * y[2 * (j + k) + 1];
        }
        const double d = 1.0 / L[j * bw];
        y[2 * j] = a * d;
        y[2 * j + 1] = b * d;
    }
}

void wr_band_solve(const double *L, size_t N, size_t bw, double *y)
{
    wr_band_solve_l(L, N, bw, y);
    wr_band_solve_lt(L, N, bw, y);
}

void wr_band_mul_lt(const double *L, size_t N, size_t bw, const double *y,
                    double *t)
{
    for (size_t j = 0; j < N; j++) { /* t_j = sum_k L(j + k, j) y_{j+k} */
        double a = 0.0, b = 0.0;
        for (size_t k = 0; k < bw && j + k < N; k++) {
            a += L[j * bw + k] * y[2 * (j + k)];
            b += L[j * bw + k] * y[2 * (j + k) + 1];
        }
        t[2 * j] = a;
        t[2 * j + 1] = b;
    }
}

void wr_band_mul_l(const double *L, size_t N, size_t bw, const double *t,
                   double *y)
{
    for (size_t i = 0; i < N; i++) { /* y_i = sum_k L(i, i - k) t_{i-k} */
        double a = 0.0, b = 0.0;
        for (size_t k = 0; k < bw && k <= i; k++) {
            a += L[(i - k) * bw + k] * t[2 * (i - k)];
            b += L[(i - k) * bw + k] * t[2 * (i - k) + 1];
        }
        y[2 * i] = a;
        y[2 * i + 1] = b;
    }
}
