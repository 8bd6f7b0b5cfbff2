/* FvK relaxer: handle and its arrays, stretched radial grid, Laplacian
 * stencils, mass scaling, initial state and accessors (docs/theory.md Sec. 6).
 * The energy is in relax_fvk.c, the integrators in relax_integrate.c, the
 * preconditioner in relax_precond.c; see include/wrinkle/relax.h for the
 * contract. */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "relax_internal.h"

/* Automatic steps (options dt_init = dt_max = 0), in the time of the
 * metric: diagonal masses, or P. */
#define DT_INIT_DIAG 0.1
#define DT_MAX_DIAG 0.5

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
    o->integrator = WR_RELAX_AUTO;
    o->dt_init = 0.0;
    o->dt_max = 0.0;
    o->damping = 0.2;
    o->mass_scale[0] = o->mass_scale[1] = o->mass_scale[2] = 1.0;
    o->precond = WR_RELAX_PRECOND_LINEAR;
    o->precond_every = 100;
    o->bending = WR_RELAX_BENDING_KIRCHHOFF;
    return WR_OK;
}

wr_status wr_relax_run_options_default(wr_relax_run_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_relax_run_options_default", "o"));
    memset(o, 0, sizeof *o);
    o->max_steps = 200000;
    o->max_seconds = 0.0;
    o->ftol = 1e-4;
    o->etol = 1e-6;
    o->etol_window = 1000;
    o->history_every = 100;
    o->require_both = 1;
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
    if (o->integrator != WR_RELAX_FIRE && o->integrator != WR_RELAX_DAMPED &&
        o->integrator != WR_RELAX_AUTO)
        return wr_fail(WR_EINVAL, "%s: unknown integrator %d", f,
                       (int)o->integrator);
    if (!(isfinite(o->zeta_noise) && o->zeta_noise >= 0.0))
        return wr_fail(WR_EINVAL, "%s: zeta_noise = %g must be finite and >= 0",
                       f, o->zeta_noise);
    if (!(isfinite(o->dt_init) && o->dt_init >= 0.0))
        return wr_fail(WR_EINVAL, "%s: dt_init = %g must be finite and >= 0 "
                       "(0: automatic)", f, o->dt_init);
    if (!(isfinite(o->dt_max) && o->dt_max >= 0.0))
        return wr_fail(WR_EINVAL, "%s: dt_max = %g must be finite and >= 0 "
                       "(0: automatic)", f, o->dt_max);
    if (o->dt_max > 0.0 && o->dt_max < o->dt_init)
        return wr_fail(WR_EINVAL, "%s: dt_max = %g must be >= dt_init = %g", f,
                       o->dt_max, o->dt_init);
    if (o->precond != WR_RELAX_PRECOND_NONE &&
        o->precond != WR_RELAX_PRECOND_LINEAR)
        return wr_fail(WR_EINVAL, "%s: unknown precond %d", f, (int)o->precond);
    if (o->precond_every < 1)
        return wr_fail(WR_EINVAL, "%s: precond_every must be >= 1", f);
    if (o->bending != WR_RELAX_BENDING_KIRCHHOFF &&
        o->bending != WR_RELAX_BENDING_LAPLACIAN)
        return wr_fail(WR_EINVAL, "%s: unknown bending %d (kirchhoff or "
                       "laplacian)", f, (int)o->bending);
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

/* Spacings, midpoints, node weights and the radial Laplacian stencils:
 * inside, the conservative form (1/r) d_r(r d_r) on nodes i-1, i, i+1;
 * at the two edges, z_rr + z_r / r from the quadratic through the edge
 * node and its two neighbours (first order in z_rr, second in z_r), so the
 * edge half cells enter the bending energy and the quadrature stays second
 * order. */
static void grid_tables(wr_relax *rx)
{
    const size_t nr = rx->nr;
    for (size_t c = 0; c + 1 < nr; c++) {
        rx->h[c] = rx->r[c + 1] - rx->r[c];
        rx->rm[c] = 0.5 * (rx->r[c] + rx->r[c + 1]);
    }
    for (size_t i = 0; i < nr; i++) {
        double hl = i > 0 ? rx->h[i - 1] : 0.0, hh = i + 1 < nr ? rx->h[i] : 0.0;
        double del = 0.5 * (hl + hh), *c = rx->lc + 3 * i;
        double *crr = rx->lrr + 3 * i;
        rx->wn[i] = rx->r[i] * del;
        if (i > 0 && i + 1 < nr) {
            double la = rx->rm[i] / (hh * rx->r[i] * del);
            double lb = rx->rm[i - 1] / (hl * rx->r[i] * del);
            c[0] = lb;
            c[1] = -(la + lb);
            c[2] = la;
            /* zeta_rr: the three-point second difference; then lc - lrr is
             * (zeta_i+1 - zeta_i-1) / (2 Delta_i r_i), the central zeta_r / r */
            crr[0] = 1.0 / (hl * del);
            crr[1] = -1.0 / (hl * del) - 1.0 / (hh * del);
            crr[2] = 1.0 / (hh * del);
            continue;
        }
        /* one-sided: nodes e (edge), e +- 1, e +- 2 at distances 0, a, a + b */
        const int lo = i == 0;
        const double a = lo ? rx->h[0] : rx->h[nr - 2];
        const double b = lo ? rx->h[1] : rx->h[nr - 3];
        const double sg = lo ? 1.0 : -1.0, ir = 1.0 / rx->r[i];
        double zz[3] = {2.0 / (a * (a + b)), -2.0 / (a * b), 2.0 / (b * (a + b))};
        double zr[3] = {-(2.0 * a + b) / (a * (a + b)), (a + b) / (a * b),
                        -a / (b * (a + b))};
        for (int t = 0; t < 3; t++) { /* t: distance order from the edge */
            c[lo ? t : 2 - t] = zz[t] + sg * zr[t] * ir;
            crr[lo ? t : 2 - t] = zz[t];
        }
    }
}

/* The double arrays of a handle: length a * nr + b * n + c * nr * nk
 * (+ the preconditioner's factors where fac is set), allocated only with a
 * preconditioner where pc is set.  This table drives allocation, freeing
 * and the memory estimate. */
typedef struct relax_array {
    size_t off; /* offsetof(wr_relax, member) */
    unsigned a, b, c;
    unsigned char pc, fac;
} relax_array;

#define RA(m, a, b, c, pc, fac) {offsetof(wr_relax, m), a, b, c, pc, fac}
static const relax_array relax_arrays[] = {
    RA(r, 1, 0, 0, 0, 0),      RA(h, 1, 0, 0, 0, 0),
    RA(rm, 1, 0, 0, 0, 0),     RA(wn, 1, 0, 0, 0, 0),
    RA(lc, 3, 0, 0, 0, 0),     RA(mass, 3, 0, 0, 0, 0),
    RA(x, 0, 3, 0, 0, 0),      RA(v, 0, 3, 0, 0, 0),
    RA(f, 0, 3, 0, 0, 0),      RA(dur, 0, 1, 0, 0, 0),
    RA(dut, 0, 1, 0, 0, 0),    RA(dz, 0, 1, 0, 0, 0),
    RA(d2z, 0, 1, 0, 0, 0),    RA(cc, 0, 8, 0, 0, 0),
    RA(pn, 0, 1, 0, 0, 0),     RA(qz, 0, 1, 0, 0, 0),
    RA(lam, 0, 1, 0, 0, 0),    RA(ring_e, 4, 0, 0, 0, 0),
    RA(ring_d, 9, 0, 0, 0, 0),
    RA(lrr, 3, 0, 0, 0, 0),    RA(lamk, 0, 2, 0, 0, 0),
    RA(spec, 0, 0, 4, 0, 0),   RA(pc_ref, 2, 0, 0, 1, 0),
    RA(pc_fac, 0, 0, 0, 1, 1),
    RA(pc_ring, 0, 0, 6, 1, 0), RA(pc_mode, 0, 0, 6, 1, 0),
    RA(g, 0, 3, 0, 1, 0),      RA(pm, 0, 3, 0, 1, 0),
};
#undef RA
#define N_ARRAYS (sizeof relax_arrays / sizeof relax_arrays[0])

static double **array_ptr(wr_relax *rx, size_t k)
{
    return (double **)((char *)rx + relax_arrays[k].off);
}

/* Doubles of array k (0 if the options do not allocate it), saturating. */
static size_t array_len(const relax_array *ra, const wr_relax_options *o)
{
    const size_t nr = o->nr, nt = o->ntheta, nk = nt / 2 + 1;
    if (ra->pc && o->precond == WR_RELAX_PRECOND_NONE)
        return 0;
    if (ra->fac)
        return wr_relax_pc_fac_len(nr, nk);
    size_t n = wr_bytes(nr, nt);
    return wr_bytes_add(wr_bytes_add(wr_bytes(ra->a, nr), wr_bytes(ra->b, n)),
                        wr_bytes(ra->c, wr_bytes(nr, nk)));
}

/* Bytes of the handle's arrays and the handle (saturating at SIZE_MAX). */
static size_t relax_bytes(const wr_relax_options *o)
{
    size_t d = 0;
    for (size_t k = 0; k < N_ARRAYS; k++)
        d = wr_bytes_add(d, array_len(&relax_arrays[k], o));
    return wr_bytes_add(wr_bytes(d, sizeof(double)), sizeof(wr_relax));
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
    *bytes = wr_bytes_add(relax_bytes(o), run);
    return WR_OK;
}

wr_relax_integrator wr_relax_integrator_of(const wr_relax_options *o)
{
    if (o->integrator != WR_RELAX_AUTO)
        return o->integrator;
    return o->precond == WR_RELAX_PRECOND_NONE ? WR_RELAX_FIRE : WR_RELAX_DAMPED;
}

double wr_relax_dt_init(const wr_relax *rx)
{
    if (rx->o.dt_init > 0.0)
        return rx->o.dt_init;
    return rx->o.precond == WR_RELAX_PRECOND_NONE ? DT_INIT_DIAG
                                                  : WR_RELAX_PC_DT_INIT;
}

double wr_relax_dt_max(const wr_relax *rx)
{
    if (rx->o.dt_max > 0.0)
        return fmax(rx->o.dt_max, wr_relax_dt_init(rx));
    double d = rx->o.precond == WR_RELAX_PRECOND_NONE ? DT_MAX_DIAG
                                                      : WR_RELAX_PC_DT_MAX;
    return fmax(d, wr_relax_dt_init(rx));
}

wr_status wr_relax_alloc(wr_relax *rx, const double *radii)
{
    const size_t nr = rx->nr, nt = rx->nt, n = nr * nt;
    WR_TRY(wr_check_memory("wr_relax_create", "the relaxer", relax_bytes(&rx->o)));
    rx->n = n;
    rx->nk = nt / 2 + 1;
    rx->dth = 2.0 * M_PI / (double)nt;
    for (size_t k = 0; k < N_ARRAYS; k++) {
        size_t len = array_len(&relax_arrays[k], &rx->o);
        if (!len)
            continue;
        *array_ptr(rx, k) = calloc(len, sizeof(double));
        if (!*array_ptr(rx, k))
            return wr_fail(WR_ENOMEM, "wr_relax_create: out of memory (%zu x %zu "
                           "grid)", nr, nt);
    }
    memcpy(rx->r, radii, nr * sizeof(double));
    for (size_t i = 0; i + 1 < nr; i++)
        if (!(rx->r[i + 1] > rx->r[i]))
            return wr_fail(WR_EINVAL, "wr_relax_create: radii not strictly "
                           "increasing at index %zu", i);
    grid_tables(rx);
    compute_masses(rx);
    /* Plan on private buffers; executed with the new-array interface. */
    double *tr = fftw_malloc(nt * sizeof(double));
    fftw_complex *tc = fftw_malloc(rx->nk * sizeof(fftw_complex));
    wr_status s = WR_OK;
    if (!tr || !tc) {
        s = wr_fail(WR_ENOMEM, "wr_relax_create: out of memory (FFT plan)");
    } else {
        unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
        rx->fwd = fftw_plan_dft_r2c_1d((int)nt, tr, tc, flags);
        rx->bwd = fftw_plan_dft_c2r_1d((int)nt, tc, tr,
                                       flags | FFTW_DESTROY_INPUT);
        if (!rx->fwd || !rx->bwd)
            s = wr_fail(WR_EFAILED, "wr_relax_create: FFTW planning failed "
                        "for ntheta = %zu", nt);
    }
    fftw_free(tr);
    fftw_free(tc);
    return s;
}

void wr_relax_destroy(wr_relax *rx)
{
    if (!rx)
        return;
    for (size_t k = 0; k < N_ARRAYS; k++)
        free(*array_ptr(rx, k));
    free(rx->hist);
    if (rx->fwd)
        fftw_destroy_plan(rx->fwd);
    if (rx->bwd)
        fftw_destroy_plan(rx->bwd);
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

