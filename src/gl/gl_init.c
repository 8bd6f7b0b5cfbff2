/* Initial fields for the Ginzburg-Landau amplitude (gl.h): the slaved
 * monochromatic amplitude 2 r Phi / m_a (main text, before Eq. 12), the
 * pure states of Eq. 13 (scales.h, SI after S24), seeded Gaussian noise
 * (GSL), and .npy read/write of Psi with its radii (npy.h). */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "gl_private.h"

wr_status wr_gl_init_slaved(const wr_gl *gl, double complex *psi)
{
    WR_TRY(wr_check_ptr(gl, "wr_gl_init_slaved", "gl"));
    WR_TRY(wr_check_ptr(psi, "wr_gl_init_slaved", "psi"));
    const wr_grid *g = gl->g;
    for (size_t i = 0; i < g->nr; i++) {
        double a = 2.0 * g->r[i] * sqrt(gl->phi2[i]) / (double)gl->o.carrier;
        for (size_t j = 0; j < g->ntheta; j++)
            psi[i * g->ntheta + j] = a;
    }
    return WR_OK;
}

wr_status wr_gl_init_local(const wr_gl *gl, double complex *psi)
{
    WR_TRY(wr_check_ptr(gl, "wr_gl_init_local", "gl"));
    WR_TRY(wr_check_ptr(psi, "wr_gl_init_local", "psi"));
    const wr_grid *g = gl->g;
    double k = (double)g->sector;
    for (size_t i = 0; i < g->nr; i++) {
        double a = 2.0 * g->r[i] * sqrt(gl->phi2[i]) / (double)gl->o.carrier;
        double n = k * round((gl->mbar[i] - (double)gl->o.carrier) / k);
        if (fabs(n) >= k * (double)g->ntheta / 2.0)
            return wr_fail(WR_EDOMAIN, "wr_gl_init_local: local number "
                           "m_bar - m_a = %g at r = %g is not resolved by "
                           "ntheta = %zu", n, g->r[i], g->ntheta);
        for (size_t j = 0; j < g->ntheta; j++)
            psi[i * g->ntheta + j] = a * cexp(I * n * wr_grid_theta(g, j));
    }
    return WR_OK;
}

wr_status wr_gl_init_pure(const wr_grid *g, const wr_params *p, double r_a,
                          int carrier, int sign, double complex *psi,
                          int *n_out)
{
    static const char *f = "wr_gl_init_pure";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    if (carrier < 1)
        return wr_fail(WR_EINVAL, "%s: carrier = %d must be >= 1", f, carrier);
    if (sign != 1 && sign != -1)
        return wr_fail(WR_EINVAL, "%s: sign = %d must be +1 or -1", f, sign);
    wr_pure_state st;
    WR_TRY(wr_pure_state_params(p, r_a, (double)carrier, &st));
    double k = (double)g->sector;
    double n = k * fmax(1.0, round(st.d * r_a / k));
    if (n >= (double)g->ntheta * k / 2.0)
        return wr_fail(WR_EDOMAIN, "%s: azimuthal number %g of the pure state "
                       "is not resolved by ntheta = %zu", f, n, g->ntheta);
    st.d = n / r_a;
    st.kappa = sqrt(4.0 * st.sigma_tt_abs / st.sigma_rr) * st.d;
    for (size_t i = 0; i < g->nr; i++)
        for (size_t j = 0; j < g->ntheta; j++) {
            double v;
            WR_TRY(wr_pure_state_value(&st, r_a, sign, g->r[i],
                                       wr_grid_theta(g, j), &v));
            psi[i * g->ntheta + j] = v;
        }
    if (n_out)
        *n_out = (int)n;
    return WR_OK;
}

wr_status wr_gl_init_random(const wr_grid *g, double amplitude,
                            unsigned long seed, int add, double complex *psi)
{
    static const char *f = "wr_gl_init_random";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    WR_TRY(wr_check_finite(amplitude, f, "amplitude"));
    if (amplitude < 0)
        return wr_fail(WR_EINVAL, "%s: amplitude = %g must be >= 0", f,
                       amplitude);
    if (add != 0 && add != 1)
        return wr_fail(WR_EINVAL, "%s: add = %d must be 0 or 1", f, add);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    gsl_rng_set(rng, seed);
    double s = amplitude / sqrt(2.0);
    size_t n = g->nr * g->ntheta;
    for (size_t k = 0; k < n; k++) {
        double x = gsl_ran_gaussian_ziggurat(rng, 1.0);
        double y = gsl_ran_gaussian_ziggurat(rng, 1.0);
        double complex z = s * x + I * (s * y);
        psi[k] = add ? psi[k] + z : z;
    }
    gsl_rng_free(rng);
    return WR_OK;
}

/* "<stem>_r.npy" for "<stem>.npy", else path + "_r.npy"; malloc'd. */
static char *radii_name(const char *path)
{
    size_t n = strlen(path);
    char *out = malloc(n + 8);
    if (!out)
        return NULL;
    memcpy(out, path, n + 1);
    if (n >= 4 && strcmp(path + n - 4, ".npy") == 0)
        out[n - 4] = '\0';
    strcat(out, "_r.npy");
    return out;
}

wr_status wr_gl_psi_write(const wr_grid *g, const char *path,
                          const char *radii_path, const double complex *psi)
{
    static const char *f = "wr_gl_psi_write";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(path, f, "path"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    size_t shape[2] = {g->nr, g->ntheta};
    WR_TRY(wr_npy_write(path, WR_DTYPE_COMPLEX128, 2, shape,
                        (const double *)psi));
    char *rp = radii_path ? NULL : radii_name(path);
    if (!radii_path && !rp)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    size_t rs[2] = {g->nr, 1};
    wr_status s = wr_npy_write(radii_path ? radii_path : rp,
                               WR_DTYPE_FLOAT64, 1, rs, g->r);
    free(rp);
    return s;
}

wr_status wr_gl_psi_read(const wr_grid *g, const char *path,
                         double complex *psi)
{
    static const char *f = "wr_gl_psi_read";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(path, f, "path"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    wr_dtype dt;
    int ndim;
    size_t shape[2];
    WR_TRY(wr_npy_info(path, &dt, &ndim, shape));
    if (dt != WR_DTYPE_COMPLEX128 || ndim != 2 || shape[0] != g->nr ||
        shape[1] != g->ntheta)
        return wr_fail(WR_EINVAL, "%s: %s holds a %s array of shape (%zu, %zu)"
                       " (ndim %d); the grid needs complex128 (%zu, %zu)", f,
                       path, wr_dtype_name(dt) ? wr_dtype_name(dt) : "?",
                       shape[0], shape[1], ndim, g->nr, g->ntheta);
    WR_TRY(wr_npy_read(path, WR_DTYPE_COMPLEX128, &ndim, shape,
                       (double *)psi, 2 * g->nr * g->ntheta));
    for (size_t k = 0; k < g->nr * g->ntheta; k++)
        if (!isfinite(creal(psi[k])) || !isfinite(cimag(psi[k])))
            return wr_fail(WR_EFORMAT, "%s: %s holds a non-finite value at "
                           "flat index %zu", f, path, k);
    return WR_OK;
}
