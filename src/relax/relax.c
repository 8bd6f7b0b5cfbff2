/* FvK relaxer: creation of a handle (automatic r_fine, initial state:
 * Lame in-plane solution plus seeded zeta noise), its accessors, the
 * memory estimate, and energy and stresses of a given state
 * (docs/theory.md Sec. 6).  The top of the relaxer's files (relax_state.h
 * lists them): the options are in relax_options.c, the arrays, grid and
 * masses in relax_state.c, the energy in relax_fvk.c, the integrators in
 * relax_integrate.c, the preconditioner in relax_precond.c; see
 * include/wrinkle/relax.h for the contract. */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "relax_state.h"

/* splitmix64: reproducible from the seed on every platform. */
static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static wr_status initial_state(wr_relax *rx)
{
    const size_t nt = rx->nt, n = rx->n;
    for (size_t i = 0; i < rx->nr; i++) {
        double u = 0.0;
        if (rx->o.init == WR_RELAX_INIT_LAME) {
            wr_lame_point lp;
            WR_TRY(wr_lame_eval(&rx->p, rx->r[i], &lp));
            u = lp.u_r;
        }
        for (size_t j = 0; j < nt; j++)
            rx->x[i * nt + j] = u;
    }
    uint64_t s = rx->o.seed;
    for (size_t k = 0; k < n; k++) {
        double u = (double)(splitmix64(&s) >> 11) * 0x1.0p-53;
        rx->x[2 * n + k] = rx->o.zeta_noise * (2.0 * u - 1.0);
    }
    return WR_OK;
}

wr_status wr_relax_create(const wr_params *p, const wr_relax_options *o,
                          wr_relax **out)
{
    static const char *f = "wr_relax_create";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(p, f, "p"));
    WR_TRY(wr_check_ptr(o, f, "o"));
    WR_TRY(wr_params_validate(p));
    if (!isfinite(p->r_out))
        return wr_fail(WR_EDOMAIN, "%s: the relaxer needs a finite r_out", f);
    WR_TRY(wr_relax_check_options(p, o));
    wr_relax *rx = calloc(1, sizeof *rx);
    if (!rx)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    rx->p = *p;
    rx->o = *o;
    rx->o.integrator = wr_relax_integrator_of(o);
    rx->nr = o->nr;
    rx->nt = o->ntheta;
    double rf = o->r_fine, L;
    if (rf == 0.0)
        rf = wr_tft_extent(p, &L) == WR_OK ? fmin(p->r_out, 1.25 * L) : p->r_out;
    wr_clear_error();
    double *radii = malloc(o->nr * sizeof *radii);
    wr_status s = radii ? wr_relax_radii_default(p->r_out, rf, o->fine_fraction,
                                                 o->nr, radii)
                        : wr_fail(WR_ENOMEM, "%s: out of memory", f);
    if (s == WR_OK)
        s = wr_relax_alloc(rx, radii);
    free(radii);
    if (s == WR_OK)
        s = initial_state(rx);
    if (s != WR_OK) {
        wr_relax_destroy(rx);
        return s;
    }
    wr_relax_reset_integrator(rx);
    rx->checkpoint_write = wr_relax_checkpoint_write;
    *out = rx;
    return WR_OK;
}

wr_status wr_relax_memory_bytes(const wr_relax_options *o, size_t *bytes)
{
    static const char *f = "wr_relax_memory_bytes";
    WR_TRY(wr_check_ptr(o, f, "o"));
    WR_TRY(wr_check_ptr(bytes, f, "bytes"));
    if (o->nr < 8 || o->ntheta < 4)
        return wr_fail(WR_EINVAL, "%s: grid %zu x %zu must be at least 8 x 4",
                       f, o->nr, o->ntheta);
    size_t run = wr_bytes(wr_bytes(o->nr, o->ntheta),
                          3 * wr_relax_backup_fields(o) * sizeof(double));
    *bytes = wr_bytes_add(wr_relax_bytes(o), run);
    return WR_OK;
}
/* ---- accessors ------------------------------------------------------------ */

wr_status wr_relax_shape(const wr_relax *rx, size_t *nr, size_t *ntheta)
{
    WR_TRY(wr_check_ptr(rx, "wr_relax_shape", "rx"));
    WR_TRY(wr_check_ptr(nr, "wr_relax_shape", "nr"));
    WR_TRY(wr_check_ptr(ntheta, "wr_relax_shape", "ntheta"));
    *nr = rx->nr;
    *ntheta = rx->nt;
    return WR_OK;
}

wr_status wr_relax_radii(const wr_relax *rx, double *r)
{
    WR_TRY(wr_check_ptr(rx, "wr_relax_radii", "rx"));
    WR_TRY(wr_check_ptr(r, "wr_relax_radii", "r"));
    memcpy(r, rx->r, rx->nr * sizeof *r);
    return WR_OK;
}

wr_status wr_relax_params(const wr_relax *rx, wr_params *p, wr_relax_options *o)
{
    WR_TRY(wr_check_ptr(rx, "wr_relax_params", "rx"));
    if (p)
        *p = rx->p;
    if (o)
        *o = rx->o;
    return WR_OK;
}

wr_status wr_relax_get_state(const wr_relax *rx, double *u_r, double *u_theta,
                             double *zeta)
{
    WR_TRY(wr_check_ptr(rx, "wr_relax_get_state", "rx"));
    double *dst[3] = {u_r, u_theta, zeta};
    for (int k = 0; k < 3; k++)
        if (dst[k])
            memcpy(dst[k], rx->x + (size_t)k * rx->n, rx->n * sizeof(double));
    return WR_OK;
}

wr_status wr_relax_set_state(wr_relax *rx, const double *u_r,
                             const double *u_theta, const double *zeta)
{
    static const char *f = "wr_relax_set_state";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    const double *src[3] = {u_r, u_theta, zeta};
    const char *name[3] = {"u_r", "u_theta", "zeta"};
    for (int k = 0; k < 3; k++) {
        WR_TRY(wr_check_ptr(src[k], f, name[k]));
        for (size_t i = 0; i < rx->n; i++)
            if (!isfinite(src[k][i]))
                return wr_fail(WR_EINVAL, "%s: %s[%zu] = %g is not finite", f,
                               name[k], i, src[k][i]);
    }
    for (int k = 0; k < 3; k++)
        memcpy(rx->x + (size_t)k * rx->n, src[k], rx->n * sizeof(double));
    wr_relax_reset_integrator(rx);
    rx->pc_ready = 0; /* P follows the new state at the next run */
    return WR_OK;
}

wr_status wr_relax_energy_eval(wr_relax *rx, const double *u_r,
                               const double *u_theta, const double *zeta,
                               wr_relax_energy *e, double *g_ur, double *g_ut,
                               double *g_zeta)
{
    static const char *f = "wr_relax_energy_eval";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(u_r, f, "u_r"));
    WR_TRY(wr_check_ptr(u_theta, f, "u_theta"));
    WR_TRY(wr_check_ptr(zeta, f, "zeta"));
    WR_TRY(wr_check_ptr(e, f, "e"));
    const size_t n = rx->n;
    double *x = malloc(3 * n * sizeof *x);
    double *g = (g_ur || g_ut || g_zeta) ? malloc(3 * n * sizeof *g) : NULL;
    if (!x || ((g_ur || g_ut || g_zeta) && !g)) {
        free(x);
        free(g);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    memcpy(x, u_r, n * sizeof *x);
    memcpy(x + n, u_theta, n * sizeof *x);
    memcpy(x + 2 * n, zeta, n * sizeof *x);
    wr_fvk_energy(rx, x, e, g);
    double *dst[3] = {g_ur, g_ut, g_zeta};
    for (int k = 0; k < 3; k++)
        if (dst[k])
            memcpy(dst[k], g + (size_t)k * n, n * sizeof *g);
    free(x);
    free(g);
    if (!isfinite(e->total))
        return wr_fail(WR_ENUMERIC, "%s: the energy is not finite", f);
    return WR_OK;
}

wr_status wr_relax_stresses(wr_relax *rx, double *rm, double *sigma_rr,
                            double *sigma_tt)
{
    static const char *f = "wr_relax_stresses";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(rm, f, "rm"));
    WR_TRY(wr_check_ptr(sigma_rr, f, "sigma_rr"));
    WR_TRY(wr_check_ptr(sigma_tt, f, "sigma_tt"));
    memcpy(rm, rx->rm, (rx->nr - 1) * sizeof *rm);
    wr_fvk_stresses(rx, rx->x, sigma_rr, sigma_tt);
    return WR_OK;
}

