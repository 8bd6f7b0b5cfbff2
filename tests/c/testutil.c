/* Shared test helpers (see testutil.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "testutil.h"

void wr_test_assert_close(double a, double b, double rtol, double atol,
                          const char *expr, const char *file, int line)
{
    double tol = atol + rtol * fabs(b);
    if (!(fabs(a - b) <= tol)) {
        print_error("%s:%d: %s = %.17g, expected %.17g (|diff| %.3g > tol %.3g)\n",
                    file, line, expr, a, b, fabs(a - b), tol);
        fail();
    }
}

void wr_test_assert_status(wr_status got, wr_status want, const char *expr,
                           const char *file, int line)
{
    if (got != want) {
        print_error("%s:%d: %s returned %d (%s: %s), expected %d (%s)\n", file,
                    line, expr, (int)got, wr_strerror(got), wr_last_error(),
                    (int)want, wr_strerror(want));
        fail();
    }
    if (want != WR_OK && wr_last_error()[0] == '\0') {
        print_error("%s:%d: %s failed without a detail message\n", file, line,
                    expr);
        fail();
    }
}

double wr_test_gradcheck(wr_test_fn f, void *user, double *x, size_t n,
                         const double *grad, const size_t *idx,
                         size_t nsample, double h, double floor_frac)
{
    size_t m = idx ? nsample : n;
    double fdmax = 0.0, worst = 0.0;
    double *fd = malloc(m * sizeof *fd);
    if (!fd)
        return INFINITY;
    for (size_t s = 0; s < m; s++) {
        size_t k = idx ? idx[s] : s;
        double xk = x[k], step = h * fmax(1.0, fabs(xk));
        x[k] = xk + step;
        double fp = f(x, user);
        x[k] = xk - step;
        double fm = f(x, user);
        x[k] = xk;
        fd[s] = (fp - fm) / (2.0 * step);
        fdmax = fmax(fdmax, fabs(fd[s]));
    }
    for (size_t s = 0; s < m; s++) {
        size_t k = idx ? idx[s] : s;
        double den = fmax(fabs(fd[s]), floor_frac * fdmax);
        double err = den > 0 ? fabs(grad[k] - fd[s]) / den : fabs(grad[k]);
        if (err > worst)
            worst = err;
    }
    free(fd);
    return worst;
}

wr_grid *wr_test_grid(const double *r, size_t nr, size_t nt, unsigned k)
{
    wr_grid_params p;
    wr_grid_params_default(&p);
    p.nr = nr;
    p.ntheta = nt;
    p.radii = r;
    p.sector = k;
    wr_grid *g = NULL;
    assert_ok(wr_grid_create(&p, &g));
    return g;
}

double wr_test_urand(uint64_t *state)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*state >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}
