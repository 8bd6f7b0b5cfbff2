/* State of the FvK relaxer: the handle's arrays (one table drives
 * allocation, freeing and the byte count), the stretched radial grid, the
 * Laplacian stencils and the mass scaling (docs/theory.md Sec. 6), FFTW
 * plans, and destruction.  The layout is in relax_state.h; the handle is
 * made by wr_relax_create (relax.c) or wr_relax_checkpoint_read
 * (relax_checkpoint.c). */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "relax_state.h"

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
 * + d * nr^2 + e * nk (+ the preconditioner's factors where fac is set),
 * allocated only with a preconditioner where pc is 1, only with the hoop
 * term (precond hoop) where pc is 2.  This table drives allocation,
 * freeing and the memory estimate. */
typedef struct relax_array {
    size_t off; /* offsetof(wr_relax, member) */
    unsigned a, b, c, d, e;
    unsigned char pc, fac;
} relax_array;

#define HOOP_NA (2 * WR_RELAX_HOOP_S + 1) /* hoop components */
#define RA(m, a, b, c, pc, fac) {offsetof(wr_relax, m), a, b, c, 0, 0, pc, fac}
#define RH(m, a, b, c, d, e) {offsetof(wr_relax, m), a, b, c, d, e, 2, 0}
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
    RH(hp_zref, 0, 1, 0, 0, 0), RH(hp_p, 0, 0, 2 * HOOP_NA, 0, 0),
    RH(hp_rhs, 0, 0, 2, 0, 0),  RH(hp_qw, 0, 0, 0, 0, 1),
    RH(hp_l, 0, 0, 0, WR_RELAX_HOOP_S + 1, 0),
    RH(hp_cap, 0, 0, 0, HOOP_NA * HOOP_NA, 0),
    RH(hp_tmp, 0, 0, 0, HOOP_NA * HOOP_NA, 0), RH(hp_ty, 3 * HOOP_NA, 0, 0, 0, 0),
};
#undef RA
#undef RH
#undef HOOP_NA
#define N_ARRAYS (sizeof relax_arrays / sizeof relax_arrays[0])

static double **array_ptr(wr_relax *rx, size_t k)
{
    return (double **)((char *)rx + relax_arrays[k].off);
}

/* Doubles of array k (0 if the options do not allocate it), saturating. */
static size_t array_len(const relax_array *ra, const wr_relax_options *o)
{
    const size_t nr = o->nr, nt = o->ntheta, nk = nt / 2 + 1;
    if ((ra->pc == 1 && o->precond == WR_RELAX_PRECOND_NONE) ||
        (ra->pc == 2 && o->precond != WR_RELAX_PRECOND_HOOP))
        return 0;
    if (ra->fac)
        return wr_relax_pc_fac_len(nr, nk);
    size_t n = wr_bytes(nr, nt);
    size_t d = wr_bytes_add(wr_bytes(ra->a, nr), wr_bytes(ra->b, n));
    d = wr_bytes_add(d, wr_bytes(ra->c, wr_bytes(nr, nk)));
    d = wr_bytes_add(d, wr_bytes(ra->d, wr_bytes(nr, nr)));
    return wr_bytes_add(d, wr_bytes(ra->e, nk));
}

size_t wr_relax_bytes(const wr_relax_options *o)
{
    size_t d = 0;
    for (size_t k = 0; k < N_ARRAYS; k++)
        d = wr_bytes_add(d, array_len(&relax_arrays[k], o));
    return wr_bytes_add(wr_bytes(d, sizeof(double)), sizeof(wr_relax));
}

wr_status wr_relax_alloc(wr_relax *rx, const double *radii)
{
    const size_t nr = rx->nr, nt = rx->nt, n = nr * nt;
    WR_TRY(wr_check_memory("wr_relax_create", "the relaxer",
                           wr_relax_bytes(&rx->o)));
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
