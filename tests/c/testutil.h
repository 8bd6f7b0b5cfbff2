/* Shared test helpers: cmocka includes, assert_close, a finite-difference
 * gradient checker, and a status assertion that prints the detail message. */
#ifndef WRINKLE_TESTUTIL_H
#define WRINKLE_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "wrinkle.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
/* Polar grid on caller radii r[nr], nt angles, k-fold sector (asserts
 * success). */
wr_grid *wr_test_grid(const double *r, size_t nr, size_t nt, unsigned k);

/* Reproducible uniform numbers in [-1, 1) from *state (a 64-bit LCG; each
 * test keeps its own state and seed). */
double wr_test_urand(uint64_t *state);

#endif

/* |a - b| <= atol + rtol |b|, else fail with both values printed. */
#define assert_close(a, b, rtol, atol) \
    wr_test_assert_close((a), (b), (rtol), (atol), #a, __FILE__, __LINE__)
void wr_test_assert_close(double a, double b, double rtol, double atol,
                          const char *expr, const char *file, int line);

/* Assert a call succeeds; print wr_last_error() otherwise. */
#define assert_ok(call) wr_test_assert_status((call), WR_OK, #call, __FILE__, __LINE__)
/* Assert a call fails with the given status and a non-empty message. */
#define assert_status(call, st) \
    wr_test_assert_status((call), (st), #call, __FILE__, __LINE__)
void wr_test_assert_status(wr_status got, wr_status want, const char *expr,
                           const char *file, int line);

/* Finite-difference gradient check of f: R^n -> R at x (modified in place
 * and restored).  Compares grad[k] for the `nsample` indices in idx (or all
 * if idx == NULL) with central differences of step h*max(1,|x_k|); returns
 * the largest relative error |g - fd| / max(|fd|, scale), where scale is
 * floor_frac times the max-norm of the sampled FD gradient. */
typedef double (*wr_test_fn)(const double *x, void *user);
double wr_test_gradcheck(wr_test_fn f, void *user, double *x, size_t n,
                         const double *grad, const size_t *idx,
                         size_t nsample, double h, double floor_frac);

/* Polar grid on caller radii r[nr], nt angles, k-fold sector (asserts
 * success). */
wr_grid *wr_test_grid(const double *r, size_t nr, size_t nt, unsigned k);

/* Reproducible uniform numbers in [-1, 1) from *state (a 64-bit LCG; each
 * test keeps its own state and seed). */
double wr_test_urand(uint64_t *state);

#endif
