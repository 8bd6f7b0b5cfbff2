/* FvK relaxer: handle, stretched radial grid, mass scaling, initial state
 * and the explicit integrators FIRE 2.0 and damped velocity Verlet
 * (physics.md Sec. 6; Guénolé et al., Comput. Mater. Sci. 175, 109584
 * (2020), Algorithm 2 with semi-implicit Euler).  The energy is in
 * relax_fvk.c; see include/wrinkle/relax.h for the contract. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "relax_internal.h"

/* FIRE 2.0 constants (the paper's defaults). */
#define FIRE_FINC 1.1
#define FIRE_FDEC 0.5
#define FIRE_ALPHA0 0.25
#define FIRE_FALPHA 0.99
#define FIRE_NDELAY 20
#define FIRE_DTMIN_FRAC 0.02
/* Damped Verlet step control. */
#define DAMP_NGROW 20

wr_status wr_relax_options_default(wr_relax_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_relax_options_default", "o"));
    memset(o, 0, sizeof *o);
    o->nr = 160;
    o->ntheta = 256;
    o->r_fine = 0.0;
    o->fine_fraction = 0.8;
    o->init = WR_RELAX_INIT_LAME;
    o->seed = 1;
    o->zeta_noise = 1e-4;
    o->integrator = WR_RELAX_FIRE;
    o->dt_init = 0.1;
    o->dt_max = 0.5;
    o->damping = 0.05;
    o->mass_scale[0] = o->mass_scale[1] = o->mass_scale[2] = 1.0;
    return WR_OK;
}

wr_status wr_relax_run_options_default(wr_relax_run_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_relax_run_options_default", "o"));
    memset(o, 0, sizeof *o);
    o->max_steps = 200000;
    o->max_seconds = 0.0;
    o->ftol = 1e-4;
    o->etol = 1e-9;
    o->etol_window = 1000;
    o->history_every = 100;
    return WR_OK;
}

/* ---- grid --------------------------------------------------------------- */

static double geom_sum(double h, double q, size_t n)
{
    double s = 0.0, t = h;
    for (size_t k = 0; k < n; k++) {
        t *= q;
        s += t;
    }
    return s;
}

wr_status wr_relax_radii_default(double r_out, double r_fine,
                                 double fine_fraction, size_t nr, double *r)
{
    static const char *f = "wr_relax_radii_default";
    WR_TRY(wr_check_ptr(r, f, "r"));
    WR_TRY(wr_check_finite(r_out, f, "r_out"));
    if (!(r_out > 1.0))
        return wr_fail(WR_EINVAL, "%s: r_out = %g must be > 1", f, r_out);
    if (!(r_fine > 1.0 && r_fine <= r_out))
        return wr_fail(WR_EINVAL, "%s: r_fine = %g must lie in (1, r_out = %g]",
                       f, r_fine, r_out);
    if (!(fine_fraction > 0.0 && fine_fraction <= 1.0))
        return wr_fail(WR_EINVAL, "%s: fine_fraction = %g must lie in (0, 1]", f,
                       fine_fraction);
    if (nr < 3)
        return wr_fail(WR_EINVAL, "%s: nr = %zu must be >= 3", f, nr);
    size_t nc = nr - 1, nf = (size_t)(fine_fraction * (double)nc + 0.5);
    if (nf < 1)
        nf = 1;
    if (r_fine >= r_out || nf >= nc) {
        for (size_t i = 0; i < nr; i++)
            r[i] = 1.0 + (r_out - 1.0) * (double)i / (double)nc;
        r[nc] = r_out;
        return WR_OK;
    }
    size_t ng = nc - nf;
    double h = (r_fine - 1.0) / (double)nf, rest = r_out - r_fine, q = 1.0;
    for (size_t i = 0; i <= nf; i++)
        r[i] = 1.0 + h * (double)i;
    if (h * (double)ng >= rest) {
        for (size_t k = 1; k <= ng; k++)
            r[nf + k] = r_fine + rest * (double)k / (double)ng;
    } else {
        double lo = 1.0, hi = 2.0;
        while (geom_sum(h, hi, ng) < rest)
            hi *= 2.0;
        for (int it = 0; it < 200; it++) {
            q = 0.5 * (lo + hi);
            if (geom_sum(h, q, ng) < rest)
                lo = q;
            else
                hi = q;
        }
        double t = h;
        for (size_t k = 1; k <= ng; k++) {
            t *= q;
            r[nf + k] = r[nf + k - 1] + t;
        }
    }
    r[nc] = r_out;
    return WR_OK;
}

wr_status wr_relax_check_options(const wr_params *p, const wr_relax_options *o)
{
    static const char *f = "wr_relax_create";
    if (o->nr < 8)
        return wr_fail(WR_EINVAL, "%s: nr = %zu must be >= 8", f, o->nr);
    if (o->ntheta < 4)
        return wr_fail(WR_EINVAL, "%s: ntheta = %zu must be >= 4", f, o->ntheta);
    if (o->nr > 1000000 || o->ntheta > 1000000 ||
        o->nr * o->ntheta > (size_t)50000000)
        return wr_fail(WR_ENOMEM, "%s: grid %zu x %zu exceeds the budget of 5e7 "
                       "nodes", f, o->nr, o->ntheta);
    if (o->r_fine != 0.0 && !(o->r_fine > 1.0 && o->r_fine <= p->r_out))
        return wr_fail(WR_EINVAL, "%s: r_fine = %g must be 0 (auto) or lie in "
                       "(1, r_out = %g]", f, o->r_fine, p->r_out);
    if (!(o->fine_fraction > 0.0 && o->fine_fraction <= 1.0))
        return wr_fail(WR_EINVAL, "%s: fine_fraction = %g must lie in (0, 1]", f,
                       o->fine_fraction);
    if (o->init != WR_RELAX_INIT_LAME && o->init != WR_RELAX_INIT_ZERO)
        return wr_fail(WR_EINVAL, "%s: unknown init %d", f, (int)o->init);
    if (o->integrator != WR_RELAX_FIRE && o->integrator != WR_RELAX_DAMPED)
        return wr_fail(WR_EINVAL, "%s: unknown integrator %d", f,
                       (int)o->integrator);
    if (!(isfinite(o->zeta_noise) && o->zeta_noise >= 0.0))
        return wr_fail(WR_EINVAL, "%s: zeta_noise = %g must be finite and >= 0",
                       f, o->zeta_noise);
    WR_TRY(wr_check_positive(o->dt_init, f, "dt_init"));
    WR_TRY(wr_check_positive(o->dt_max, f, "dt_max"));
    if (o->dt_max < o->dt_init)
        return wr_fail(WR_EINVAL, "%s: dt_max = %g must be >= dt_init = %g", f,
                       o->dt_max, o->dt_init);
    if (!(isfinite(o->damping) && o->damping >= 0.0))
        return wr_fail(WR_EINVAL, "%s: damping = %g must be finite and >= 0", f,
                       o->damping);
    for (int k = 0; k < 3; k++)
        if (!(isfinite(o->mass_scale[k]) && o->mass_scale[k] > 0.0))
            return wr_fail(WR_EINVAL, "%s: mass_scale[%d] = %g must be > 0", f,
                           k, o->mass_scale[k]);
    return WR_OK;
}

/* Per-field, per-ring masses: an estimate of the diagonal of the Hessian
 * (stretching ~ C (1/h^2 + k_max^2/r^2), bending ~ B (4/h^2 + k^2/r^2)^2,
 * tension ~ 2 (2/h^2 + k^2/r^2), substrate K), each times the node area,
 * so that steps of order 1 are stable for every field and ring. */
static void compute_masses(wr_relax *rx)
{
    const size_t nr = rx->nr;
    const double nu = rx->p.nu, C = rx->p.stretch / (1.0 - nu * nu);
    const double km = 0.5 * (double)rx->nt, B = rx->p.eps, K = rx->p.bo;
    for (size_t i = 0; i < nr; i++) {
        double su = 0.0, hmin = INFINITY;
        for (int s = 0; s < 2; s++) {
            if ((s == 0 && i == 0) || (s == 1 && i + 1 == nr))
                continue;
            size_t c = s == 0 ? i - 1 : i;
            double h = rx->h[c], r = rx->rm[c], w = r * h * rx->dth;
            su += C * w * ((1.0 / h + 1.0 / r) * (1.0 / h + 1.0 / r) +
                           km * km / (4.0 * r * r));
            hmin = fmin(hmin, h);
        }
        double r = rx->r[i], wd = rx->wn[i] * rx->dth;
        double kr2 = km * km / (r * r), ih2 = 1.0 / (hmin * hmin);
        double sb = 4.0 * ih2 + kr2;
        double sz = wd * (0.5 * B * sb * sb + 2.0 * (2.0 * ih2 + kr2 / 3.0) + K);
        rx->mass[i] = su * rx->o.mass_scale[0];
        rx->mass[nr + i] = su * rx->o.mass_scale[1];
        rx->mass[2 * nr + i] = sz * rx->o.mass_scale[2];
    }
}

static void grid_tables(wr_relax *rx)
{
    const size_t nr = rx->nr;
    for (size_t c = 0; c + 1 < nr; c++) {
        rx->h[c] = rx->r[c + 1] - rx->r[c];
        rx->rm[c] = 0.5 * (rx->r[c] + rx->r[c + 1]);
    }
    for (size_t i = 0; i < nr; i++) {
        double hl = i > 0 ? rx->h[i - 1] : 0.0, hh = i + 1 < nr ? rx->h[i] : 0.0;
        double del = 0.5 * (hl + hh);
        rx->wn[i] = rx->r[i] * del;
        rx->la[i] = rx->lb[i] = 0.0;
        if (i > 0 && i + 1 < nr) {
            rx->la[i] = rx->rm[i] / (hh * rx->r[i] * del);
            rx->lb[i] = rx->rm[i - 1] / (hl * rx->r[i] * del);
        }
    }
}

/* Bytes of the arrays of wr_relax_alloc (sizes[] below: 13 nr + 24 n
 * doubles) plus the FFT buffer and the handle (saturating at SIZE_MAX). */
static size_t relax_bytes(size_t nr, size_t nt)
{
    size_t n = wr_bytes(nr, nt);
    size_t d = wr_bytes_add(wr_bytes(13, nr), wr_bytes(24, n));
    size_t b = wr_bytes_add(wr_bytes(d, sizeof(double)), sizeof(wr_relax));
    return wr_bytes_add(b, wr_bytes(wr_bytes(2 * nr, nt / 2 + 1),
                                    sizeof(fftw_complex)));
}

wr_status wr_relax_memory_bytes(const wr_relax_options *o, size_t *bytes)
{
    static const char *f = "wr_relax_memory_bytes";
    WR_TRY(wr_check_ptr(o, f, "o"));
    WR_TRY(wr_check_ptr(bytes, f, "bytes"));
    if (o->nr < 8 || o->ntheta < 4)
        return wr_fail(WR_EINVAL, "%s: grid %zu x %zu must be at least 8 x 4",
                       f, o->nr, o->ntheta);
    size_t b = relax_bytes(o->nr, o->ntheta);
    size_t run = wr_bytes(wr_bytes(o->nr, o->ntheta),
                          (o->integrator == WR_RELAX_DAMPED ? 9 : 6) *
                              sizeof(double));
    *bytes = wr_bytes_add(b, run);
    return WR_OK;
}

wr_status wr_relax_alloc(wr_relax *rx, const double *radii)
{
    const size_t nr = rx->nr, nt = rx->nt, n = nr * nt;
    WR_TRY(wr_check_memory("wr_relax_create", "the relaxer",
                           relax_bytes(nr, nt)));
    rx->n = n;
    rx->nk = nt / 2 + 1;
    rx->dth = 2.0 * M_PI / (double)nt;
    double **arrs[] = {&rx->r, &rx->h, &rx->rm, &rx->wn, &rx->la, &rx->lb,
                       &rx->mass, &rx->x, &rx->v, &rx->f, &rx->dur, &rx->dut,
                       &rx->dz, &rx->d2z, &rx->cc, &rx->pn, &rx->qz, &rx->lam,
                       &rx->ring_e};
    size_t sizes[] = {nr, nr, nr, nr, nr, nr, 3 * nr, 3 * n, 3 * n, 3 * n, n,
                      n, n, n, 8 * n, n, n, n, 4 * nr};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        *arrs[k] = calloc(sizes[k], sizeof(double));
        if (!*arrs[k])
            return wr_fail(WR_ENOMEM, "wr_relax_create: out of memory (%zu x %zu "
                           "grid)", nr, nt);
    }
    rx->spec = fftw_malloc(2 * nr * rx->nk * sizeof(fftw_complex));
    if (!rx->spec)
        return wr_fail(WR_ENOMEM, "wr_relax_create: out of memory (FFT buffers)");
    memcpy(rx->r, radii, nr * sizeof(double));
    for (size_t i = 0; i + 1 < nr; i++)
        if (!(rx->r[i + 1] > rx->r[i]))
            return wr_fail(WR_EINVAL, "wr_relax_create: radii not strictly "
                           "increasing at index %zu", i);
    grid_tables(rx);
    compute_masses(rx);
    /* Plan on private buffers; executed with the new-array interface. */
    double *tr = fftw_malloc(nt * sizeof(double));
    if (!tr)
        return wr_fail(WR_ENOMEM, "wr_relax_create: out of memory (FFT plan)");
    unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
    rx->fwd = fftw_plan_dft_r2c_1d((int)nt, tr, rx->spec, flags);
    rx->bwd = fftw_plan_dft_c2r_1d((int)nt, rx->spec, tr, flags | FFTW_DESTROY_INPUT);
    fftw_free(tr);
    if (!rx->fwd || !rx->bwd)
        return wr_fail(WR_EFAILED, "wr_relax_create: FFTW planning failed for "
                       "ntheta = %zu", nt);
    return WR_OK;
}

void wr_relax_destroy(wr_relax *rx)
{
    if (!rx)
        return;
    double *arrs[] = {rx->r, rx->h, rx->rm, rx->wn, rx->la, rx->lb, rx->mass,
                      rx->x, rx->v, rx->f, rx->dur, rx->dut, rx->dz, rx->d2z,
                      rx->cc, rx->pn, rx->qz, rx->lam, rx->ring_e, rx->hist};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++)
        free(arrs[k]);
    if (rx->fwd)
        fftw_destroy_plan(rx->fwd);
    if (rx->bwd)
        fftw_destroy_plan(rx->bwd);
    fftw_free(rx->spec);
    free(rx);
}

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

static void reset_integrator(wr_relax *rx)
{
    memset(rx->v, 0, 3 * rx->n * sizeof(double));
    rx->dt = rx->o.dt_init;
    rx->alpha = FIRE_ALPHA0;
    rx->npos = rx->nneg = 0;
    rx->emech_prev = NAN;
    rx->ewin_count = 0;
    rx->have_force = 0;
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
    reset_integrator(rx);
    *out = rx;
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
    reset_integrator(rx);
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

/* ---- integrators ------------------------------------------------------------ */

/* Forces (minus the gradient) at the current state. */
static void compute_force(wr_relax *rx)
{
    const size_t m = 3 * rx->n;
    wr_fvk_energy(rx, rx->x, &rx->e, rx->f);
    for (size_t k = 0; k < m; k++)
        rx->f[k] = -rx->f[k];
    rx->force_inf = wr_fvk_force_inf(rx, rx->f);
    rx->have_force = 1;
}


/* Sums over rings in a fixed order: P = F.v, |v|_M^2, |F|_{1/M}^2, KE. */
static void dots(const wr_relax *rx, double *P, double *vv, double *ff)
{
    const size_t nt = rx->nt, nr = rx->nr;
    double sp = 0.0, sv = 0.0, sf = 0.0;
    for (size_t fld = 0; fld < 3; fld++)
        for (size_t i = 0; i < nr; i++) {
            const double m = rx->mass[fld * nr + i];
            const size_t o = fld * rx->n + i * nt;
            double a = 0.0, b = 0.0, c = 0.0;
            for (size_t j = 0; j < nt; j++) {
                double v = rx->v[o + j], F = rx->f[o + j];
                a += F * v;
                b += v * v;
                c += F * F;
            }
            sp += a;
            sv += m * b;
            sf += c / m;
        }
    *P = sp;
    *vv = sv;
    *ff = sf;
}

/* v = decay * v + h F / m, block by block (field, ring). */
static void kick(wr_relax *rx, double decay, double h)
{
    const size_t nt = rx->nt, nb = 3 * rx->nr;
#pragma omp parallel for schedule(static) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long bl = 0; bl < (long)nb; bl++) {
        const size_t b = (size_t)bl, o = (b / rx->nr) * rx->n + (b % rx->nr) * nt;
        const double c = h / rx->mass[b];
        double *v = rx->v + o;
        const double *F = rx->f + o;
        for (size_t j = 0; j < nt; j++)
            v[j] = decay * v[j] + c * F[j];
    }
}

static void drift(wr_relax *rx, double h)
{
    const size_t m = 3 * rx->n;
    for (size_t k = 0; k < m; k++)
        rx->x[k] += h * rx->v[k];
}

static void fire_step(wr_relax *rx)
{
    const size_t m = 3 * rx->n;
    const double dtmax = rx->o.dt_max, dtmin = FIRE_DTMIN_FRAC * dtmax;
    double P, vv, ff;
    dots(rx, &P, &vv, &ff);
    if (P > 0.0) {
        rx->npos++;
        rx->nneg = 0;
        if (rx->npos > FIRE_NDELAY) {
            rx->dt = fmin(rx->dt * FIRE_FINC, dtmax);
            rx->alpha *= FIRE_FALPHA;
        }
    } else {
        rx->npos = 0;
        rx->nneg++;
        if (rx->step >= FIRE_NDELAY) { /* initial delay */
            if (rx->dt * FIRE_FDEC >= dtmin)
                rx->dt *= FIRE_FDEC;
            rx->alpha = FIRE_ALPHA0;
        }
        for (size_t k = 0; k < m; k++) {
            rx->x[k] -= 0.5 * rx->dt * rx->v[k];
            rx->v[k] = 0.0;
        }
    }
    const double dt = rx->dt;
    kick(rx, 1.0, dt);
    dots(rx, &P, &vv, &ff);
    const double a = rx->alpha, s = ff > 0.0 ? sqrt(vv / ff) : 0.0;
    const size_t nt = rx->nt, nb = 3 * rx->nr;
#pragma omp parallel for schedule(static) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long bl = 0; bl < (long)nb; bl++) {
        const size_t b = (size_t)bl, o = (b / rx->nr) * rx->n + (b % rx->nr) * nt;
        const double c = a * s / rx->mass[b];
        double *v = rx->v + o, *x = rx->x + o;
        const double *F = rx->f + o;
        for (size_t j = 0; j < nt; j++) {
            v[j] = (1.0 - a) * v[j] + c * F[j];
            x[j] += dt * v[j];
        }
    }
    compute_force(rx);
}

/* Damped velocity Verlet: m dv/dt = F - gamma m v, damping applied as an
 * exact decay exp(-gamma dt / 2) on each half kick.  A rise of the
 * mechanical energy E + KE (instability) rejects the step and halves dt;
 * DAMP_NGROW accepted steps in a row grow it by 1.1 up to dt_max. */
static wr_status damped_step(wr_relax *rx, double *bx, double *bv, double *bf)
{
    const size_t m = 3 * rx->n;
    double P, vv, ff;
    if (isnan(rx->emech_prev)) {
        dots(rx, &P, &vv, &ff);
        rx->emech_prev = rx->e.total + 0.5 * vv;
    }
    for (int attempt = 0; attempt < 60; attempt++) {
        const double dt = rx->dt, dec = exp(-0.5 * rx->o.damping * dt);
        const wr_relax_energy e0 = rx->e;
        const double f0 = rx->force_inf;
        memcpy(bx, rx->x, m * sizeof *bx);
        memcpy(bv, rx->v, m * sizeof *bv);
        memcpy(bf, rx->f, m * sizeof *bf);
        kick(rx, dec, 0.5 * dt);
        drift(rx, dt);
        compute_force(rx);
        kick(rx, 1.0, 0.5 * dt);
        for (size_t k = 0; k < m; k++)
            rx->v[k] *= dec;
        dots(rx, &P, &vv, &ff);
        double em = rx->e.total + 0.5 * vv;
        double scale = fabs(rx->e.stretch) + fabs(rx->e.bend) +
                       fabs(rx->e.substrate) + fabs(rx->e.boundary);
        if (isfinite(em) && em <= rx->emech_prev + 1e-12 * scale) {
            rx->emech_prev = em;
            if (++rx->npos >= DAMP_NGROW) {
                rx->dt = fmin(rx->dt * FIRE_FINC, rx->o.dt_max);
                rx->npos = 0;
            }
            return WR_OK;
        }
        memcpy(rx->x, bx, m * sizeof *bx);
        memcpy(rx->v, bv, m * sizeof *bv);
        memcpy(rx->f, bf, m * sizeof *bf);
        rx->e = e0;
        rx->force_inf = f0;
        rx->dt *= 0.5;
        rx->npos = 0;
        rx->nneg++;
    }
    return wr_fail(WR_ENUMERIC, "wr_relax_run: damped step rejected 60 times at "
                   "step %llu (dt = %g)", (unsigned long long)rx->step, rx->dt);
}

wr_status wr_relax_hist_push(wr_relax *rx)
{
    if (rx->nhist == rx->hcap) {
        size_t cap = rx->hcap ? 2 * rx->hcap : 256;
        double *h = realloc(rx->hist, cap * WR_RELAX_HCOLS * sizeof *h);
        if (!h)
            return wr_fail(WR_ENOMEM, "wr_relax_run: out of memory (history)");
        rx->hist = h;
        rx->hcap = cap;
    }
    double *row = rx->hist + rx->nhist * WR_RELAX_HCOLS;
    row[0] = (double)rx->step;
    row[1] = rx->e.stretch;
    row[2] = rx->e.bend;
    row[3] = rx->e.substrate;
    row[4] = rx->e.boundary;
    row[5] = rx->e.total;
    row[6] = rx->force_inf;
    row[7] = rx->dt;
    rx->nhist++;
    return WR_OK;
}

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double energy_change(const wr_relax *rx, uint64_t w)
{
    if (rx->ewin_count <= w)
        return INFINITY;
    double a = rx->ewin[rx->step % (WR_RELAX_EWIN + 1)];
    double b = rx->ewin[(rx->step - w) % (WR_RELAX_EWIN + 1)];
    return fabs(a - b) / fmax(fabs(a), 1e-300);
}

static wr_status check_run_options(const wr_relax_run_options *ro)
{
    static const char *f = "wr_relax_run";
    if (!(isfinite(ro->max_seconds) && ro->max_seconds >= 0.0))
        return wr_fail(WR_EINVAL, "%s: max_seconds = %g must be finite and >= 0",
                       f, ro->max_seconds);
    if (!(isfinite(ro->ftol) && ro->ftol >= 0.0))
        return wr_fail(WR_EINVAL, "%s: ftol = %g must be finite and >= 0", f,
                       ro->ftol);
    if (!(isfinite(ro->etol) && ro->etol >= 0.0))
        return wr_fail(WR_EINVAL, "%s: etol = %g must be finite and >= 0", f,
                       ro->etol);
    if (ro->etol_window < 1 || ro->etol_window > WR_RELAX_EWIN)
        return wr_fail(WR_EINVAL, "%s: etol_window = %llu must lie in 1..%d", f,
                       (unsigned long long)ro->etol_window, WR_RELAX_EWIN);
    if (ro->history_every < 1)
        return wr_fail(WR_EINVAL, "%s: history_every must be >= 1", f);
    if (ro->checkpoint_every > 0 && !ro->checkpoint_path)
        return wr_fail(WR_EINVAL, "%s: checkpoint_every > 0 needs a "
                       "checkpoint_path", f);
    return WR_OK;
}

static void fill_result(const wr_relax *rx, wr_relax_result *res,
                        wr_relax_stop stop, uint64_t step0, double t0,
                        uint64_t w)
{
    if (!res)
        return;
    res->stop = stop;
    res->steps = rx->step;
    res->steps_run = rx->step - step0;
    res->seconds = now_seconds() - t0;
    res->energy = rx->e;
    res->force_inf = rx->force_inf;
    res->energy_change = energy_change(rx, w);
    res->dt = rx->dt;
}

/* A FIRE step that makes the energy or force non-finite, or lets the
 * energy run away above e_cap, is undone: state, velocities and integrator
 * scalars return to the last good step (forces recomputed from it,
 * bit-identical), and the run stops with WR_ENUMERIC.  bk holds 6 n
 * doubles. */
static wr_status fire_step_guarded(wr_relax *rx, double *bk, double e_cap)
{
    const size_t m = 3 * rx->n;
    const double dt = rx->dt, alpha = rx->alpha;
    const int64_t npos = rx->npos, nneg = rx->nneg;
    memcpy(bk, rx->x, m * sizeof *bk);
    memcpy(bk + m, rx->v, m * sizeof *bk);
    fire_step(rx);
    if (isfinite(rx->e.total) && isfinite(rx->force_inf) &&
        rx->e.total <= e_cap)
        return WR_OK;
    const double bad_dt = rx->dt, bad_e = rx->e.total;
    memcpy(rx->x, bk, m * sizeof *bk);
    memcpy(rx->v, bk + m, m * sizeof *bk);
    rx->dt = dt;
    rx->alpha = alpha;
    rx->npos = npos;
    rx->nneg = nneg;
    compute_force(rx);
    return wr_fail(WR_ENUMERIC, "wr_relax_run: energy %s at step %llu "
                   "(E = %g, dt = %g): the step is unstable or the load has "
                   "no equilibrium; the state of step %llu is kept",
                   isfinite(bad_e) && isfinite(rx->force_inf) ? "ran away"
                                                              : "not finite",
                   (unsigned long long)rx->step + 1, bad_e, bad_dt,
                   (unsigned long long)rx->step);
}

/* Runaway cap of a run: a stable damped dynamics never gets above its
 * starting mechanical energy E + KE (FIRE's uphill steps overshoot by far
 * less than the energy scale); 10 times the starting energy scale above it
 * is an unstable step, not physics. */
static double runaway_cap(const wr_relax *rx)
{
    double P, vv, ff;
    dots(rx, &P, &vv, &ff);
    const wr_relax_energy *e = &rx->e;
    double scale = fabs(e->stretch) + fabs(e->bend) + fabs(e->substrate) +
                   fabs(e->boundary) + 0.5 * vv;
    return e->total + 0.5 * vv + 10.0 * fmax(scale, 1e-300);
}

/* One step of the chosen integrator plus the bookkeeping after it. */
static wr_status advance(wr_relax *rx, const wr_relax_run_options *ro,
                         double *bk, double e_cap)
{
    wr_status s = WR_OK;
    if (rx->o.integrator == WR_RELAX_FIRE)
        s = fire_step_guarded(rx, bk, e_cap);
    else
        s = damped_step(rx, bk, bk + 3 * rx->n, bk + 6 * rx->n);
    if (s != WR_OK)
        return s;
    rx->step++;
    rx->ewin[rx->step % (WR_RELAX_EWIN + 1)] = rx->e.total;
    rx->ewin_count++;
    if (!isfinite(rx->e.total) || !isfinite(rx->force_inf))
        return wr_fail(WR_ENUMERIC, "wr_relax_run: energy or force not finite at "
                       "step %llu (dt = %g): the step is unstable or the load "
                       "has no equilibrium", (unsigned long long)rx->step, rx->dt);
    if (rx->step % ro->history_every == 0)
        WR_TRY(wr_relax_hist_push(rx));
    if (ro->checkpoint_every && rx->step % ro->checkpoint_every == 0)
        WR_TRY(wr_relax_checkpoint_write(rx, ro->checkpoint_path));
    return WR_OK;
}

wr_status wr_relax_run(wr_relax *rx, const wr_relax_run_options *ro,
                       wr_relax_result *res)
{
    static const char *f = "wr_relax_run";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(ro, f, "ro"));
    WR_TRY(check_run_options(ro));
    const double t0 = now_seconds();
    const uint64_t step0 = rx->step, w = ro->etol_window;
    /* backup of the last good step: 9 n doubles (damped), 6 n (FIRE) */
    WR_TRY(wr_check_memory(f, "the run's backup of the state",
                           wr_bytes(rx->n, (rx->o.integrator == WR_RELAX_DAMPED
                                                ? 9 : 6) * sizeof(double))));
    double *bk = malloc((rx->o.integrator == WR_RELAX_DAMPED ? 9 : 6) * rx->n *
                        sizeof *bk);
    if (!bk)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    if (!rx->have_force) {
        compute_force(rx);
        if (rx->step == 0 && rx->nhist == 0) {
            rx->ewin[0] = rx->e.total;
            rx->ewin_count = 1;
            wr_status s = wr_relax_hist_push(rx);
            if (s != WR_OK) {
                free(bk);
                return s;
            }
        }
    }
    wr_status s = WR_OK;
    wr_relax_stop stop;
    const double e_cap = runaway_cap(rx);
    for (;;) {
        if (!isfinite(rx->e.total) || !isfinite(rx->force_inf)) {
            s = wr_fail(WR_ENUMERIC, "%s: energy or force not finite", f);
            stop = WR_RELAX_STOP_STEPS;
            break;
        }
        if (rx->force_inf <= ro->ftol) {
            stop = WR_RELAX_STOP_FORCE;
            break;
        }
        if (ro->etol > 0.0 && energy_change(rx, w) <= ro->etol) {
            stop = WR_RELAX_STOP_ENERGY;
            break;
        }
        if (rx->step >= ro->max_steps) {
            stop = WR_RELAX_STOP_STEPS;
            s = wr_fail(WR_EMAXITER, "%s: %llu steps without convergence "
                        "(force_inf = %.3g > ftol = %.3g)", f,
                        (unsigned long long)rx->step, rx->force_inf, ro->ftol);
            break;
        }
        double el = now_seconds() - t0;
        if (ro->max_seconds > 0.0 && el >= ro->max_seconds) {
            stop = WR_RELAX_STOP_TIME;
            s = wr_fail(WR_EMAXTIME, "%s: wall-clock limit %.3g s reached at "
                        "step %llu", f, ro->max_seconds,
                        (unsigned long long)rx->step);
            break;
        }
        if ((s = advance(rx, ro, bk, e_cap)) != WR_OK) {
            stop = WR_RELAX_STOP_STEPS;
            break;
        }
        if (ro->monitor) {
            wr_relax_info info = {rx->step, rx->e.total, rx->force_inf,
                                  energy_change(rx, w), rx->dt,
                                  now_seconds() - t0};
            if (ro->monitor(&info, ro->user) != 0) {
                stop = WR_RELAX_STOP_MONITOR;
                s = wr_fail(WR_ESTOPPED, "%s: stopped by the monitor at step "
                            "%llu", f, (unsigned long long)rx->step);
                break;
            }
        }
    }
    free(bk);
    fill_result(rx, res, stop, step0, t0, w);
    return s;
}
