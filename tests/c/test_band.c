/* Tests of the banded SPD machinery of the preconditioners (src/core/band.c):
 * the factor agrees with GSL's gsl_linalg_cholesky_band_decomp (an
 * independent implementation) to round-off, L L^T reproduces A, the
 * substitutions invert the products, and a matrix that is not positive
 * definite is reported, not aborted on. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "band.h"
#include "testutil.h"

static uint64_t rng = 12345;
static double urand(void) { return wr_test_urand(&rng); }

/* A random SPD band matrix (N x bw columns): a sum of outer products of
 * local functionals plus a diagonal. */
static void make_spd(double *A, size_t N, size_t bw)
{
    memset(A, 0, N * bw * sizeof *A);
    for (size_t c = 0; c + bw <= N; c++) {
        size_t idx[8];
        double g[8];
        for (size_t t = 0; t < bw; t++) {
            idx[t] = c + t;
            g[t] = urand();
        }
        wr_band_add_outer(A, bw, (int)bw, idx, g, 1.0 + urand() * 0.5);
    }
    for (size_t i = 0; i < N; i++)
        A[i * bw] += 1e-3 + 0.01 * fabs(urand());
}

static void test_factor_solve(void **st)
{
    (void)st;
    const size_t sizes[3][2] = {{1, 1}, {7, 3}, {60, 4}};
    for (int s = 0; s < 3; s++) {
        const size_t N = sizes[s][0], bw = sizes[s][1];
        double *A = malloc(N * bw * sizeof *A), *L = malloc(N * bw * sizeof *L);
        double *G = malloc(N * bw * sizeof *G);
        double *y = malloc(2 * N * sizeof *y), *x = malloc(2 * N * sizeof *x);
        double *t = malloc(2 * N * sizeof *t);
        make_spd(A, N, bw);
        memcpy(L, A, N * bw * sizeof *A);
        memcpy(G, A, N * bw * sizeof *A);
        assert_int_equal(wr_band_factor(L, N, bw), 0);
        gsl_matrix_view gv = gsl_matrix_view_array(G, N, bw);
        assert_int_equal(gsl_linalg_cholesky_band_decomp(&gv.matrix), 0);
        double amax = 0;
        for (size_t k = 0; k < N * bw; k++)
            amax = fmax(amax, fabs(A[k]));
        for (size_t j = 0; j < N; j++) /* GSL leaves the unused corner */
            for (size_t k = 0; k < bw && j + k < N; k++)
                assert_close(L[j * bw + k], G[j * bw + k], 1e-12, 1e-14);
        /* L L^T y = A y, and the solves invert it */
        for (size_t i = 0; i < 2 * N; i++)
            y[i] = x[i] = urand();
        wr_band_mul_lt(L, N, bw, y, t);
        wr_band_mul_l(L, N, bw, t, y);
        for (size_t i = 0; i < N; i++)
            for (int c = 0; c < 2; c++) {
                double ay = 0;
                for (size_t j = 0; j < N; j++) {
                    size_t lo = i < j ? i : j, d = i < j ? j - i : i - j;
                    if (d < bw)
                        ay += A[lo * bw + d] * x[2 * j + c];
                }
                assert_close(y[2 * i + c], ay, 1e-12, 1e-13 * amax);
            }
        wr_band_solve(L, N, bw, y);
        for (size_t i = 0; i < 2 * N; i++)
            assert_close(y[i], x[i], 1e-9, 1e-10);
        wr_band_solve_lt(L, N, bw, t); /* t = L^T x: back to x */
        for (size_t i = 0; i < 2 * N; i++)
            assert_close(t[i], x[i], 1e-9, 1e-10);
        wr_band_mul_l(L, N, bw, x, t);
        wr_band_solve_l(L, N, bw, t);
        for (size_t i = 0; i < 2 * N; i++)
            assert_close(t[i], x[i], 1e-9, 1e-10);
        free(A);
        free(L);
        free(G);
        free(y);
        free(x);
        free(t);
    }
}

static void test_not_positive(void **st)
{
    (void)st;
    /* [[1, 2], [2, 1]] (eigenvalues 3, -1) in band layout, and a NaN */
    double A[4] = {1, 2, 1, 0};
    assert_int_equal(wr_band_factor(A, 2, 2), -1);
    double B[2] = {NAN, 0};
    assert_int_equal(wr_band_factor(B, 1, 2), -1);
    double C[1] = {0};
    assert_int_equal(wr_band_factor(C, 1, 1), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_factor_solve),
        cmocka_unit_test(test_not_positive),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
