/* The hoop term of the relaxer's preconditioner (precond hoop; docs/relax.md,
 * "The hoop term"): P' = P + U L L^T U^T, a low-rank update of the
 * per-mode banded P of relax_precond.c, applied by the Woodbury identity.
 *
 * Why: the dynamics moves zeta on the energy minimised over the in-plane
 * field, whose Hessian is the Schur complement S.  Besides P's bending,
 * substrate and tension, S holds J^T K J: the linearised strain of a zeta
 * change (J) through the relaxed in-plane stiffness (K).  The in-plane
 * field relaxes most of it, but not the hoop strain of the low azimuthal
 * modes that a change of the wrinkle pattern forces: with a = D zeta_0,mid
 * / m_c^2 per cell (zeta_0 the zeta of the last refresh; relax_fvk.c's
 * e_tt term, D zeta at the midpoint the average of the two nodes) the
 * linearised hoop strain is W = a D(dzeta)_mid, and its modes
 * s = 0 .. S (S = WR_RELAX_HOOP_S) are what the term keeps, through the
 * relaxed stiffness K_s of inplane.h (wr_inplane_mode_stiffness):
 *   (1/2) sum_s sum_{Re, Im} W_s^T K~_s W_s,  K~_0 = K_0 / nt,
 *   K~_s = 2 K_s / nt (s > 0), times the zeta mass factor,
 * W_s the unnormalised spectrum of W at mode s (real and imaginary parts:
 * 2 S + 1 real components per cell).  L is block diagonal, L_s L_s^T =
 * K~_s from the eigenvectors and the (clipped) eigenvalues, computed once
 * per handle (it depends on the grid only).
 *
 * Mode space (unnormalised real FFT, c_q = 1 at q = 0 and the Nyquist
 * index, else 2; x . y = (1/nt) sum_q c_q Re(x_q^H y_q) over rings): with
 * b_c = (e_c + e_c+1) / 2 (ring to midpoint) and gamma = b_c^T dzeta_q,
 * each component of W at cell c is sum_q Re(conj(P_acq) gamma), with
 * P_acq from the pattern's a (build_pattern has the formula), so
 *   t = U^T g:       t_ac = sum_q Re(conj(P_acq) b_c^T g_q),
 *   U y:             (U y)_q = (nt / c_q) sum_ac y_ac P_acq b_c,
 *   M = U^T P^-1 U:  M_(ac),(bd) = sum_q (nt / c_q) Re(conj(P_acq) P_bdq)
 *                                  b_c^T P_q^-1 b_d,
 *   P'^-1 F = P^-1 F - P^-1 U L (I + L^T M L)^-1 L^T U^T P^-1 F.
 * A refresh costs nc banded solves per mode (the columns P_q^-1 b_d), two
 * dense products with L and a dense Cholesky of the capacitance
 * I + L^T M L (order R = (2 S + 1) nc, symmetric positive definite as M is
 * positive semidefinite): O(nk nc nr + R^2 nc + R^3); an application one
 * extra banded solve per mode and O(R^2) dense work.  Modes with no pattern
 * (k_q = 0) are left out.
 *
 * Determinism: every sum runs in a fixed order (over modes serially, or per
 * output element), so results do not depend on the thread count. */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

#include "band.h"
#include "inplane.h"
#include "relax_state.h"

#define PC_BZ WR_RELAX_PC_BZ

static size_t ncomp(const wr_relax *rx)
{
    return 2 * rx->hp_s + 1;
}

/* Mode s of component a: 0 for a = 0, then (a + 1) / 2 (real, imaginary). */
static size_t comp_mode(size_t a)
{
    return (a + 1) / 2;
}

/* Coefficients P_acq (complex, over cells c) of component a, mode q. */
static double *coef(const wr_relax *rx, size_t q, size_t a)
{
    return rx->hp_p + 2 * (q * ncomp(rx) + a) * (rx->nr - 1);
}

static double *correction(const wr_relax *rx, size_t q)
{
    return rx->hp_rhs + 2 * q * rx->nr;
}

static double *lfac(const wr_relax *rx, size_t s)
{
    const size_t nc = rx->nr - 1;
    return rx->hp_l + s * nc * nc;
}

/* L_s with L_s L_s^T = sm K~_s, K~_0 = K_0 / nt, K~_s = 2 K_s / nt (mode s
 * of the relaxed stiffness, wr_inplane_mode_stiffness), from the
 * eigenvectors and the clipped eigenvalues of the symmetrised matrix. */
static wr_status factor_stiffness(wr_relax *rx, size_t s)
{
    const size_t nc = rx->nr - 1;
    double *K = rx->hp_tmp, *Ls = lfac(rx, s);
    WR_TRY(wr_inplane_mode_stiffness(rx->r, rx->nr, rx->nt, rx->p.stretch,
                                     rx->p.nu, (double)s, K));
    const double sc = (s ? 2.0 : 1.0) / (double)rx->nt * rx->o.mass_scale[2];
    for (size_t c = 0; c < nc; c++)
        for (size_t d = 0; d <= c; d++) {
            const double a = 0.5 * sc * (K[c * nc + d] + K[d * nc + c]);
            K[c * nc + d] = K[d * nc + c] = a;
        }
    gsl_vector *ev = gsl_vector_alloc(nc);
    gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(nc);
    if (!ev || !w) {
        gsl_vector_free(ev);
        gsl_eigen_symmv_free(w);
        return wr_fail(WR_ENOMEM, "wr_relax_run: out of memory (hoop term)");
    }
    gsl_matrix_view A = gsl_matrix_view_array(K, nc, nc);
    gsl_matrix_view V = gsl_matrix_view_array(Ls, nc, nc);
    int rc = gsl_eigen_symmv(&A.matrix, ev, &V.matrix, w);
    if (rc == 0)
        rc = gsl_eigen_symmv_sort(ev, &V.matrix, GSL_EIGEN_SORT_VAL_DESC);
    for (size_t j = 0; rc == 0 && j < nc; j++) {
        const double e = sqrt(fmax(gsl_vector_get(ev, j), 0.0));
        for (size_t c = 0; c < nc; c++)
            Ls[c * nc + j] *= e;
    }
    gsl_vector_free(ev);
    gsl_eigen_symmv_free(w);
    if (rc != 0)
        return wr_fail(WR_ENUMERIC, "wr_relax_run: eigenvectors of the hoop "
                       "stiffness failed (GSL error %d)", rc);
    return WR_OK;
}

/* a_j (complex) of one cell at any index j (mod nt) from its half
 * spectrum ah[nk]. */
static void ahat(const wr_relax *rx, const double *ah, long j, double out[2])
{
    const long nt = (long)rx->nt;
    j = ((j % nt) + nt) % nt;
    if ((size_t)j < rx->nk) {
        out[0] = ah[2 * j];
        out[1] = ah[2 * j + 1];
    } else {
        out[0] = ah[2 * (nt - j)];
        out[1] = -ah[2 * (nt - j) + 1];
    }
}

/* P_acq of the zeta at the last refresh (hp_zref) and the kept modes'
 * weights nt / c_q (0: left out).  With a = D zeta_mid / m^2 per cell and
 * gamma = b_c^T dzeta_q = x + i y, mode s of the linearised hoop strain
 * W = a D dzeta_mid is (circular indices)
 *   W_s = (k/nt) [i alpha x - beta y],  alpha = a_(s-q) - a_(s+q),
 *                                       beta = a_(s-q) + a_(s+q),
 * so Re W_s = Re(conj(P) gamma) with P = (k/nt)(-Im alpha - i Re beta),
 * Im W_s with P = (k/nt)(Re alpha - i Im beta). */
static void build_pattern(wr_relax *rx)
{
    const size_t nr = rx->nr, nc = nr - 1, nt = rx->nt, nk = rx->nk;
    const size_t na = ncomp(rx);
    double *spec = rx->pc_ring; /* scratch outside a solve: [nr][nk], then
                                   a cell's half spectrum of a */
    double *ah = spec + 2 * nr * nk;
    for (size_t i = 0; i < nr; i++)
        fftw_execute_dft_r2c(rx->fwd, rx->hp_zref + i * nt,
                             (fftw_complex *)(spec + 2 * i * nk));
    for (size_t c = 0; c < nc; c++) {
        const double im2 = 1.0 / (rx->rm[c] * rx->rm[c]);
        for (size_t q = 0; q < nk; q++) { /* a = i k zeta_mid / m^2 */
            const double *z0 = spec + 2 * (c * nk + q), *z1 = z0 + 2 * nk;
            const double k = wr_relax_kq(rx, q);
            ah[2 * q] = -k * 0.5 * (z0[1] + z1[1]) * im2;
            ah[2 * q + 1] = k * 0.5 * (z0[0] + z1[0]) * im2;
        }
        for (size_t q = 0; q < nk; q++) {
            const double f = wr_relax_kq(rx, q) / (double)nt;
            for (size_t a = 0; a < na; a++) {
                const long s = (long)comp_mode(a);
                double am[2], ap[2];
                ahat(rx, ah, s - (long)q, am);
                ahat(rx, ah, s + (long)q, ap);
                const double al[2] = {am[0] - ap[0], am[1] - ap[1]};
                const double be[2] = {am[0] + ap[0], am[1] + ap[1]};
                double *P = coef(rx, q, a) + 2 * c;
                const int re = a == 0 || a % 2 == 1;
                P[0] = f * (re ? -al[1] : al[0]);
                P[1] = f * (re ? -be[0] : -be[1]);
            }
        }
    }
    for (size_t q = 0; q < nk; q++) {
        const double *P = coef(rx, q, 0);
        double s = 0.0;
        for (size_t k = 0; k < 2 * na * nc; k++)
            s += P[k] * P[k];
        rx->hp_qw[q] = s;
    }
    rx->hp_nact = 0;
    for (size_t q = 0; q < nk; q++) {
        const double cq = (q == 0 || 2 * q == nt) ? 1.0 : 2.0;
        const int keep = rx->hp_qw[q] > 0.0;
        rx->hp_qw[q] = keep ? (double)nt / cq : 0.0;
        rx->hp_nact += (size_t)keep;
    }
}

/* M += w_q Re(conj(P_acq) P_bdq) b_c^T P_q^-1 b_d over the kept modes
 * (serially), column pairs in parallel (each element's sum in mode
 * order). */
static wr_status build_m(wr_relax *rx, double *M)
{
    const size_t nr = rx->nr, nc = nr - 1, nk = rx->nk, na = ncomp(rx);
    const size_t R = na * nc;
    const long npair = (long)((nc + 1) / 2);
    memset(M, 0, R * R * sizeof *M);
    int bad = 0;
#pragma omp parallel reduction(| : bad) if (rx->n >= WR_RELAX_OMP_MIN)
    {
        double *x = malloc(2 * nr * sizeof *x);
        if (!x)
            bad = 1;
        for (size_t q = 0; q < nk; q++) {
            if (rx->hp_qw[q] == 0.0)
                continue;
            const double *L = wr_relax_pc_bz(rx, q), wq = rx->hp_qw[q];
#pragma omp for schedule(dynamic, 4)
            for (long jl = 0; jl < npair; jl++) {
                if (!x)
                    continue;
                const size_t d0 = 2 * (size_t)jl, two = d0 + 1 < nc ? 2 : 1;
                memset(x, 0, 2 * nr * sizeof *x);
                x[2 * d0] = x[2 * (d0 + 1)] = 0.5;
                if (two == 2)
                    x[2 * (d0 + 1) + 1] = x[2 * (d0 + 2) + 1] = 0.5;
                /* rows above d0 are zero: forward substitution from d0 */
                wr_band_solve_l(L + d0 * PC_BZ, nr - d0, PC_BZ, x + 2 * d0);
                wr_band_solve_lt(L, nr, PC_BZ, x);
                for (size_t e = 0; e < two; e++) {
                    const size_t d = d0 + e;
                    for (size_t b = 0; b < na; b++) {
                        const double *pd = coef(rx, q, b) + 2 * d;
                        for (size_t a = 0; a < na; a++) {
                            const double *pa = coef(rx, q, a);
                            double *m = M + (a * nc) * R + b * nc + d;
                            for (size_t c = 0; c < nc; c++) {
                                const double g =
                                    0.5 * (x[2 * c + e] + x[2 * c + 2 + e]);
                                m[c * R] += wq * g *
                                            (pa[2 * c] * pd[0] +
                                             pa[2 * c + 1] * pd[1]);
                            }
                        }
                    }
                }
            }
        }
        free(x);
    }
    if (bad)
        return wr_fail(WR_ENOMEM, "wr_relax_run: out of memory (hoop term)");
    return WR_OK;
}

/* Dense Cholesky in place (lower triangle, row-major); -1 if not positive
 * definite. */
static int dense_cholesky(double *A, size_t n)
{
    for (size_t j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (size_t k = 0; k < j; k++)
            d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0.0) || !isfinite(d))
            return -1;
        const double ljj = sqrt(d);
        A[j * n + j] = ljj;
        for (size_t i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (size_t k = 0; k < j; k++)
                s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / ljj;
        }
    }
    return 0;
}

/* Cap = I + L^T M L (M in hp_cap on entry; L block diagonal, block a is
 * L_s(a)), factored in place. */
static wr_status build_capacitance(wr_relax *rx)
{
    const size_t nc = rx->nr - 1, na = ncomp(rx), R = na * nc;
    double *M = rx->hp_cap, *T = rx->hp_tmp;
    const long Rl = (long)R;
#pragma omp parallel for schedule(static) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long rl = 0; rl < Rl; rl++) { /* T = M L, row r */
        const size_t r = (size_t)rl;
        double *t = T + r * R;
        memset(t, 0, R * sizeof *t);
        for (size_t b = 0; b < na; b++) {
            const double *Lb = lfac(rx, comp_mode(b));
            for (size_t d = 0; d < nc; d++) {
                const double m = M[r * R + b * nc + d], *l = Lb + d * nc;
                double *tb = t + b * nc;
                for (size_t j = 0; j < nc; j++)
                    tb[j] += m * l[j];
            }
        }
    }
#pragma omp parallel for schedule(static) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long il = 0; il < Rl; il++) { /* Cap row (a, i) */
        const size_t ii = (size_t)il, a = ii / nc, i = ii % nc;
        const double *La = lfac(rx, comp_mode(a));
        double *row = M + ii * R;
        memset(row, 0, R * sizeof *row);
        for (size_t c = 0; c < nc; c++) {
            const double l = La[c * nc + i], *t = T + (a * nc + c) * R;
            for (size_t j = 0; j < R; j++)
                row[j] += l * t[j];
        }
        row[ii] += 1.0;
    }
    if (dense_cholesky(M, R) != 0)
        return wr_fail(WR_ENUMERIC, "wr_relax_run: the hoop term's "
                       "capacitance is not positive definite (pattern not "
                       "finite?)");
    return WR_OK;
}

wr_status wr_relax_hoop_build(wr_relax *rx)
{
    if (!rx->hp_lready) {
        rx->hp_s = WR_RELAX_HOOP_S;
        for (size_t s = 0; s <= rx->hp_s; s++)
            WR_TRY(factor_stiffness(rx, s));
        rx->hp_lready = 1;
    }
    build_pattern(rx);
    WR_TRY(build_m(rx, rx->hp_cap));
    return build_capacitance(rx);
}

/* t_ac = u_ac . x for the zeta spectra x in the mode buffers (each element
 * summed in mode order); orphaned worksharing. */
static void hoop_t(wr_relax *rx, double *t)
{
    const size_t nc = rx->nr - 1, nk = rx->nk, na = ncomp(rx);
    const long ncl = (long)nc;
#pragma omp for schedule(static)
    for (long cl = 0; cl < ncl; cl++) {
        const size_t c = (size_t)cl;
        for (size_t a = 0; a < na; a++) {
            double s = 0.0;
            for (size_t q = 0; q < nk; q++) {
                if (rx->hp_qw[q] == 0.0)
                    continue;
                const double *p = coef(rx, q, a) + 2 * c;
                const double *z = wr_relax_pc_mode_z(rx, q) + 2 * c;
                s += 0.5 * (p[0] * (z[0] + z[2]) + p[1] * (z[1] + z[3]));
            }
            t[a * nc + c] = s;
        }
    }
}

/* out = L^T in (trans) or L in: block-diagonal products with L. */
static void mul_l(const wr_relax *rx, const double *in, double *out, int trans)
{
    const size_t nc = rx->nr - 1, na = ncomp(rx);
    for (size_t a = 0; a < na; a++) {
        const double *L = lfac(rx, comp_mode(a)), *x = in + a * nc;
        double *y = out + a * nc;
        for (size_t i = 0; i < nc; i++) {
            double s = 0.0;
            for (size_t c = 0; c < nc; c++)
                s += (trans ? L[c * nc + i] : L[i * nc + c]) * x[c];
            y[i] = s;
        }
    }
}

/* The mode-q spectrum w_q sum_ac y_ac P_acq b_c into r (2 nr values). */
static void spread(const wr_relax *rx, size_t q, const double *y, double *r)
{
    const size_t nr = rx->nr, nc = nr - 1, na = ncomp(rx);
    const double f = 0.5 * rx->hp_qw[q];
    memset(r, 0, 2 * nr * sizeof *r);
    for (size_t a = 0; a < na; a++) {
        const double *p = coef(rx, q, a), *ya = y + a * nc;
        for (size_t c = 0; c < nc; c++) {
            const double u = f * ya[c] * p[2 * c], v = f * ya[c] * p[2 * c + 1];
            r[2 * c] += u;
            r[2 * c + 1] += v;
            r[2 * c + 2] += u;
            r[2 * c + 3] += v;
        }
    }
}

void wr_relax_hoop_solve_fix(wr_relax *rx)
{
    const size_t nr = rx->nr, R = ncomp(rx) * (nr - 1);
    double *t = rx->hp_ty, *s = t + R, *y = s + R;
    hoop_t(rx, t);
#pragma omp single
    {
        const double *C = rx->hp_cap;
        mul_l(rx, t, s, 1);
        for (size_t i = 0; i < R; i++) { /* Cap = C C^T: forward, back */
            double a = s[i];
            for (size_t k = 0; k < i; k++)
                a -= C[i * R + k] * s[k];
            s[i] = a / C[i * R + i];
        }
        for (size_t i = R; i-- > 0;) {
            double a = s[i];
            for (size_t k = i + 1; k < R; k++)
                a -= C[k * R + i] * s[k];
            s[i] = a / C[i * R + i];
        }
        mul_l(rx, s, y, 0);
    }
    const long nkl = (long)rx->nk;
#pragma omp for schedule(dynamic, 4)
    for (long ql = 0; ql < nkl; ql++) {
        const size_t q = (size_t)ql;
        if (rx->hp_qw[q] == 0.0)
            continue;
        double *r = correction(rx, q), *z = wr_relax_pc_mode_z(rx, q);
        spread(rx, q, y, r);
        wr_band_solve(wr_relax_pc_bz(rx, q), nr, PC_BZ, r);
        for (size_t k = 0; k < 2 * nr; k++)
            z[k] -= r[k];
    }
}

void wr_relax_hoop_dot(wr_relax *rx)
{
    const size_t R = ncomp(rx) * (rx->nr - 1);
    double *t = rx->hp_ty, *s = t + R, *y = s + R;
    hoop_t(rx, t);
    mul_l(rx, t, s, 1);
    mul_l(rx, s, y, 0);
}

void wr_relax_hoop_add(wr_relax *rx)
{
    const size_t nr = rx->nr, R = ncomp(rx) * (nr - 1);
    const double *y = rx->hp_ty + 2 * R;
    for (size_t q = 0; q < rx->nk; q++) {
        if (rx->hp_qw[q] == 0.0)
            continue;
        double *r = correction(rx, q), *z = wr_relax_pc_mode_z(rx, q);
        spread(rx, q, y, r);
        for (size_t k = 0; k < 2 * nr; k++)
            z[k] += r[k];
    }
}
