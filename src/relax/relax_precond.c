/* Preconditioner of the FvK relaxer: the linearised discrete operator about
 * an axisymmetric reference state (docs/relax.md, "Preconditioner").
 *
 * P is the Hessian of the discrete energy of relax_fvk.c at a state with
 * axisymmetric in-plane displacement and zeta = 0 whose cells carry the
 * ring-averaged stresses sigma_rr(c), sigma_tt(c) of the current state,
 * made positive definite:
 *   in-plane block   the stretching Hessian (exact: the stretching energy is
 *                    quadratic in u_r, u_theta for any zeta), plus a shift
 *                    PC_SHIFT * C * node area on both fields for the zero
 *                    modes (rigid rotation and translation, the Nyquist
 *                    rotation-like ring mode);
 *   zeta block       B Lap_h^T W Lap_h + K W + Grad_h^T W sigma_rr^+ Grad_h
 *                    (Kirchhoff bending: B [nu Lap_h^T W Lap_h + (1 - nu)
 *                    (Hrr^T W Hrr + Htt^T W Htt + 2 k^2 Hrt^T W Hrt)])
 *                    + k^2 Avg_h^T W sigma_tt^+ / r^2 Avg_h, with the exact
 *                    stencils, weights and theta symbols of the energy
 *                    (sigma^+ = max(sigma, 0): hoop compression makes the
 *                    true Hessian indefinite, so it is clipped).
 * At zeta = 0 with tensile stresses P is the exact Hessian (a test).  At a
 * wrinkled state the zeta-zeta Hessian also holds the geometric stiffness
 * C (D zeta)^2 (D delta zeta)^2 / r^4 and relatives, which the in-plane
 * displacement relaxes (inextensional modes); P leaves it out, and the
 * integrator eliminates the in-plane field exactly instead
 * (relax_integrate.c), so the zeta block only has to match the Schur
 * complement, whose stiff end is bending, substrate and tension.
 * The reference is axisymmetric, so P is block diagonal in the azimuthal
 * Fourier mode q = 0..ntheta/2 (D has the symbol i k, k = 0 at the Nyquist
 * index; D2 has -q^2).  For mode q the in-plane unknowns are
 * (a_i, b_i) = (û_r, i û_theta)_i (interleaved), which makes both blocks
 * real symmetric banded matrices in r: half bandwidth 3 (in-plane) and 2
 * (zeta).  They are factored by the banded Cholesky of band.c (GSL's
 * layout and algorithm); applying P^-1 is a
 * real FFT per ring, one banded solve per mode (real and imaginary parts
 * as two right-hand sides) and an inverse FFT: O(N log N).
 *
 * Determinism: every ring's FFT and every mode's solve is independent of
 * the others and of the thread that does it, so results are bit-identical
 * for any thread count; P depends only on the stored reference stresses,
 * which a checkpoint keeps. */
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "inplane.h"
#include "relax_state.h"

#define PC_BU WR_RELAX_PC_BU /* band columns (half bandwidth + 1), in-plane */
#define PC_BZ WR_RELAX_PC_BZ /* band columns, zeta */
/* Zero-mode shift, relative to C per unit area: the softest physical
 * in-plane mode costs about C / R_out^2 per unit area. */
#define PC_SHIFT 1e-6

static int has_hoop(const wr_relax *rx)
{
    return rx->o.precond == WR_RELAX_PRECOND_HOOP;
}

/* In-plane block of mode q: the stretching Hessian of inplane.c with the
 * mass factors, plus the zero-mode shift. */
static void assemble_inplane(const wr_relax *rx, size_t q, double *A)
{
    const double nu = rx->p.nu, C = rx->p.stretch / (1.0 - nu * nu);
    const double s0 = rx->o.mass_scale[0], s1 = rx->o.mass_scale[1];
    const double sc[4] = {sqrt(s0), sqrt(s1), sqrt(s0), sqrt(s1)};
    wr_inplane_assemble(rx->nr, rx->h, rx->rm, rx->dth, C, nu,
                        wr_relax_kq(rx, q), sc, A);
    for (size_t i = 0; i < rx->nr; i++) {
        const double d = PC_SHIFT * C * rx->wn[i] * rx->dth;
        A[2 * i * PC_BU] += d * s0;
        A[(2 * i + 1) * PC_BU] += d * s1;
    }
}

/* zeta block of mode q (bending, substrate, tensile part of the reference
 * stresses). */
static void assemble_zeta(const wr_relax *rx, size_t q, double *A)
{
    const double B = rx->p.eps, K = rx->p.bo, k = wr_relax_kq(rx, q);
    const double q2 = (double)q * (double)q, s = rx->o.mass_scale[2];
    memset(A, 0, rx->nr * PC_BZ * sizeof *A);
    for (size_t i = 0; i < rx->nr; i++) {
        const double wd = rx->wn[i] * rx->dth, ri2 = rx->r[i] * rx->r[i];
        const size_t b0 = wr_relax_lbase(rx, i);
        const size_t idx[3] = {b0, b0 + 1, b0 + 2};
        double l[3] = {rx->lc[3 * i], rx->lc[3 * i + 1], rx->lc[3 * i + 2]};
        l[i - b0] -= q2 / ri2;
        if (rx->o.bending == WR_RELAX_BENDING_LAPLACIAN) {
            wr_band_add_outer(A, PC_BZ, 3, idx, l, s * B * wd);
        } else {
            /* nu lap^2 + (1 - nu) (H_rr^2 + H_tt^2 + 2 H_rt^2), H_tt =
             * lap - H_rr, |H_rt| = k |(lc - lrr) - e_i / r^2| (relax_fvk.c) */
            const double nu = rx->p.nu, *a = rx->lrr + 3 * i;
            double tt[3], rt[3];
            for (int t = 0; t < 3; t++) {
                tt[t] = l[t] - a[t];
                rt[t] = rx->lc[3 * i + t] - a[t];
            }
            rt[i - b0] -= 1.0 / ri2;
            wr_band_add_outer(A, PC_BZ, 3, idx, l, s * B * wd * nu);
            wr_band_add_outer(A, PC_BZ, 3, idx, a, s * B * wd * (1.0 - nu));
            wr_band_add_outer(A, PC_BZ, 3, idx, tt, s * B * wd * (1.0 - nu));
            wr_band_add_outer(A, PC_BZ, 3, idx, rt,
                              2.0 * s * B * wd * (1.0 - nu) * k * k);
        }
        A[i * PC_BZ] += s * K * wd;
    }
    const double *srr = rx->pc_ref, *stt = srr + rx->nr;
    for (size_t c = 0; c + 1 < rx->nr; c++) {
        const double h = rx->h[c], m = rx->rm[c], w = m * h * rx->dth;
        const size_t idx[2] = {c, c + 1};
        const double gr[2] = {-1.0 / h, 1.0 / h}, av[2] = {0.5, 0.5};
        wr_band_add_outer(A, PC_BZ, 2, idx, gr, s * w * fmax(srr[c], 0.0));
        wr_band_add_outer(A, PC_BZ, 2, idx, av,
                  s * w * fmax(stt[c], 0.0) * k * k / (m * m));
    }
}

wr_status wr_relax_pc_build(wr_relax *rx)
{
    const long nk = (long)rx->nk;
    int bad = 0;
#pragma omp parallel for schedule(dynamic, 8) reduction(| : bad) \
    if (rx->n >= WR_RELAX_OMP_MIN)
    for (long ql = 0; ql < nk; ql++) {
        const size_t q = (size_t)ql;
        double *bu = wr_relax_pc_bu(rx, q), *bz = wr_relax_pc_bz(rx, q);
        assemble_inplane(rx, q, bu);
        assemble_zeta(rx, q, bz);
        if (wr_band_factor(bu, 2 * rx->nr, PC_BU) != 0 ||
            wr_band_factor(bz, rx->nr, PC_BZ) != 0)
            bad = 1;
    }
    if (bad)
        return wr_fail(WR_ENUMERIC, "wr_relax_run: the preconditioner is not "
                       "positive definite (reference stresses not finite?)");
    if (has_hoop(rx))
        WR_TRY(wr_relax_hoop_build(rx));
    rx->pc_ready = 1;
    return WR_OK;
}

wr_status wr_relax_pc_refresh(wr_relax *rx)
{
    double *srr = rx->pc_ref, *stt = srr + rx->nr;
    wr_fvk_stresses(rx, rx->x, srr, stt);
    for (size_t c = 0; c + 1 < rx->nr; c++)
        if (!isfinite(srr[c]) || !isfinite(stt[c]))
            return wr_fail(WR_ENUMERIC, "wr_relax_run: reference stress not "
                           "finite at cell %zu", c);
    if (has_hoop(rx))
        memcpy(rx->hp_zref, rx->x + 2 * rx->n, rx->n * sizeof *rx->hp_zref);
    WR_TRY(wr_relax_pc_build(rx));
    rx->pc_step = rx->step;
    rx->pc_refreshes++;
    return WR_OK;
}

/* ---- application --------------------------------------------------------- */

/* Spectrum of field fld, ring i (interleaved re, im; nk values). */
static double *ring_spec(const wr_relax *rx, size_t fld, size_t i)
{
    return rx->pc_ring + 2 * (fld * rx->nr + i) * rx->nk;
}

/* Fields [f0, f1) of a part (WR_PC_INPLANE: 0, 1; WR_PC_ZETA: 2). */
static size_t part_f0(int part)
{
    return (part & WR_PC_INPLANE) ? 0 : 2;
}
static size_t part_f1(int part)
{
    return (part & WR_PC_ZETA) ? 3 : 2;
}

/* Forward transforms of the fields of a part of x into the mode-major
 * buffer, with the in-plane rows (û_r, i û_theta).  to_modes and
 * from_modes are called inside a parallel region (their loops are
 * orphaned worksharing: serial outside one). */
static void to_modes(wr_relax *rx, const double *x, int part)
{
    const size_t nr = rx->nr, nt = rx->nt, nk = rx->nk, f0 = part_f0(part);
    const long nb = (long)((part_f1(part) - f0) * nr);
#pragma omp for schedule(dynamic, 16)
    for (long bl = 0; bl < nb; bl++) {
        const size_t fld = f0 + (size_t)bl / nr, i = (size_t)bl % nr;
        fftw_execute_dft_r2c(rx->fwd, (double *)x + fld * rx->n + i * nt,
                             (fftw_complex *)ring_spec(rx, fld, i));
    }
    const long nkl = (long)nk;
#pragma omp for schedule(dynamic, 4)
    for (long ql = 0; ql < nkl; ql++) {
        const size_t q = (size_t)ql;
        double *u = wr_relax_pc_mode_u(rx, q);
        double *z = wr_relax_pc_mode_z(rx, q);
        for (size_t i = 0; i < nr && (part & WR_PC_INPLANE); i++) {
            const double *sr = ring_spec(rx, 0, i) + 2 * q;
            const double *st = ring_spec(rx, 1, i) + 2 * q;
            u[4 * i] = sr[0];
            u[4 * i + 1] = sr[1];
            u[4 * i + 2] = -st[1]; /* i * (re + i im) */
            u[4 * i + 3] = st[0];
        }
        for (size_t i = 0; i < nr && (part & WR_PC_ZETA); i++) {
            const double *sz = ring_spec(rx, 2, i) + 2 * q;
            z[2 * i] = sz[0];
            z[2 * i + 1] = sz[1];
        }
    }
}

/* Inverse of to_modes, scaled by 1/ntheta, into out. */
static void from_modes(wr_relax *rx, double *out, int part)
{
    const size_t nr = rx->nr, nt = rx->nt, nk = rx->nk, f0 = part_f0(part);
    const double s = 1.0 / (double)nt;
    const long nkl = (long)nk;
#pragma omp for schedule(dynamic, 4)
    for (long ql = 0; ql < nkl; ql++) {
        const size_t q = (size_t)ql;
        const double *u = wr_relax_pc_mode_u(rx, q);
        const double *z = wr_relax_pc_mode_z(rx, q);
        for (size_t i = 0; i < nr && (part & WR_PC_INPLANE); i++) {
            double *sr = ring_spec(rx, 0, i) + 2 * q;
            double *st = ring_spec(rx, 1, i) + 2 * q;
            sr[0] = s * u[4 * i];
            sr[1] = s * u[4 * i + 1];
            st[0] = s * u[4 * i + 3]; /* -i * (re + i im) */
            st[1] = -s * u[4 * i + 2];
        }
        for (size_t i = 0; i < nr && (part & WR_PC_ZETA); i++) {
            double *sz = ring_spec(rx, 2, i) + 2 * q;
            sz[0] = s * z[2 * i];
            sz[1] = s * z[2 * i + 1];
        }
    }
    const long nb = (long)((part_f1(part) - f0) * nr);
#pragma omp for schedule(dynamic, 16)
    for (long bl = 0; bl < nb; bl++) {
        const size_t fld = f0 + (size_t)bl / nr, i = (size_t)bl % nr;
        fftw_execute_dft_c2r(rx->bwd, (fftw_complex *)ring_spec(rx, fld, i),
                             out + fld * rx->n + i * nt);
    }
}

void wr_relax_pc_solve(wr_relax *rx, const double *F, double *g, int part)
{
    const long nkl = (long)rx->nk;
    /* one region: transforms, solves and inverse transforms separated by
     * barriers, not by forks and joins */
#pragma omp parallel if (rx->n >= WR_RELAX_OMP_MIN)
    {
        to_modes(rx, F, part);
#pragma omp for schedule(dynamic, 8)
        for (long ql = 0; ql < nkl; ql++) {
            const size_t q = (size_t)ql;
            if (part & WR_PC_INPLANE)
                wr_band_solve(wr_relax_pc_bu(rx, q), 2 * rx->nr, PC_BU,
                              wr_relax_pc_mode_u(rx, q));
            if (part & WR_PC_ZETA)
                wr_band_solve(wr_relax_pc_bz(rx, q), rx->nr, PC_BZ,
                              wr_relax_pc_mode_z(rx, q));
        }
        if (has_hoop(rx) && (part & WR_PC_ZETA))
            wr_relax_hoop_solve_fix(rx); /* P^-1 -> P'^-1 (Woodbury) */
        from_modes(rx, g, part);
    }
}

wr_status wr_relax_pc_apply(wr_relax *rx, const double *v, double *out)
{
    double *t = malloc(4 * rx->nr * sizeof *t);
    if (!t)
        return wr_fail(WR_ENOMEM, "wr_relax_run: out of memory (P v)");
#pragma omp parallel if (rx->n >= WR_RELAX_OMP_MIN)
    to_modes(rx, v, WR_PC_ALL);
    if (has_hoop(rx))
        wr_relax_hoop_dot(rx); /* U^T v before the modes are overwritten */
    for (size_t q = 0; q < rx->nk; q++) {
        double *u = wr_relax_pc_mode_u(rx, q);
        double *z = wr_relax_pc_mode_z(rx, q);
        wr_band_mul_lt(wr_relax_pc_bu(rx, q), 2 * rx->nr, PC_BU, u, t);
        wr_band_mul_l(wr_relax_pc_bu(rx, q), 2 * rx->nr, PC_BU, t, u);
        wr_band_mul_lt(wr_relax_pc_bz(rx, q), rx->nr, PC_BZ, z, t);
        wr_band_mul_l(wr_relax_pc_bz(rx, q), rx->nr, PC_BZ, t, z);
    }
    free(t);
    if (has_hoop(rx))
        wr_relax_hoop_add(rx);
#pragma omp parallel if (rx->n >= WR_RELAX_OMP_MIN)
    from_modes(rx, out, WR_PC_ALL);
    return WR_OK;
}
