/* The in-plane elastic response of the annulus to a prescribed hoop
 * eigenstrain W (src/relax/inplane.h has the equations): the stretching Hessian
 * per azimuthal mode (shared with the relaxer's preconditioner) and the
 * relaxed response energy E(W) = min_u E_in(u; W) with its gradient, the
 * relaxed cell hoop stress.
 *
 * Per mode q, with the cell strain functionals err, ett (4 entries on a_c,
 * b_c, a_c+1, b_c+1) and the weight w = C m h dtheta:
 *   b = sum_c w (ett + nu err) W_c,  x = -A^-1 b,
 *   E_q = (1/2) sum_c w |W_c|^2 + (1/2) b . x,
 *   dE/dW_c = w (W_c + (ett + nu err) . x),
 * real and imaginary parts as two right-hand sides; E = (1/nt) sum_q c_q
 * E_q with c_q = 1 for q = 0 and the Nyquist index, 2 otherwise (Parseval
 * for the unnormalised real FFT). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include "band.h"
#include "inplane.h"
#include "internal.h"

/* Zero-mode shift, relative to C per unit area (see inplane.h). */
#define INPLANE_SHIFT 1e-10

/* Strain functionals of one cell for mode k on (a_c, b_c, a_c+1, b_c+1). */
static void cell_strains(double h, double m, double k, double err[4],
                         double ett[4], double ert[4])
{
    err[0] = -1.0 / h;
    err[1] = 0.0;
    err[2] = 1.0 / h;
    err[3] = 0.0;
    ett[0] = 0.5 / m;
    ett[1] = 0.5 * k / m;
    ett[2] = 0.5 / m;
    ett[3] = 0.5 * k / m;
    ert[0] = 0.25 * k / m;
    ert[1] = 0.5 * (1.0 / h + 0.5 / m);
    ert[2] = 0.25 * k / m;
    ert[3] = 0.5 * (-1.0 / h + 0.5 / m);
}

/* The stretching energy of each cell written as (1 - nu)(e_rr^2 + e_tt^2)
 * + nu (e_rr + e_tt)^2 + 2 (1 - nu) e_rt^2 (times C/2), each strain a real
 * functional of (a, b). */
void wr_inplane_assemble(size_t nr, const double *h, const double *rm,
                         double dth, double C, double nu, double k,
                         const double sc[4], double *A)
{
    memset(A, 0, 2 * nr * WR_INPLANE_BW * sizeof *A);
    for (size_t c = 0; c + 1 < nr; c++) {
        const double w = C * rm[c] * h[c] * dth;
        const size_t idx[4] = {2 * c, 2 * c + 1, 2 * c + 2, 2 * c + 3};
        double err[4], ett[4], ert[4], sum[4];
        cell_strains(h[c], rm[c], k, err, ett, ert);
        for (int t = 0; t < 4; t++) {
            err[t] *= sc[t];
            ett[t] *= sc[t];
            ert[t] *= sc[t];
            sum[t] = err[t] + ett[t];
        }
        wr_band_add_outer(A, WR_INPLANE_BW, 4, idx, err, w * (1.0 - nu));
        wr_band_add_outer(A, WR_INPLANE_BW, 4, idx, ett, w * (1.0 - nu));
        wr_band_add_outer(A, WR_INPLANE_BW, 4, idx, sum, w * nu);
        wr_band_add_outer(A, WR_INPLANE_BW, 4, idx, ert, 2.0 * w * (1.0 - nu));
    }
}

/* Arguments shared by wr_inplane_create and wr_inplane_mode_stiffness. */
static wr_status check_sheet(const char *f, const double *radii, size_t nr,
                             size_t nt, double Y, double nu)
{
    WR_TRY(wr_check_ptr(radii, f, "radii"));
    if (nr < 3 || nt < 4)
        return wr_fail(WR_EINVAL, "%s: %zu radii x %zu angles (at least 3 x 4)",
                       f, nr, nt);
    if (!(isfinite(Y) && Y > 0.0) || !(isfinite(nu) && nu > -1.0 && nu < 0.5))
        return wr_fail(WR_EINVAL, "%s: Y = %g must be > 0 and nu = %g in "
                       "(-1, 0.5)", f, Y, nu);
    for (size_t i = 0; i < nr; i++)
        if (!(isfinite(radii[i]) && radii[i] > 0.0 &&
              (i == 0 || radii[i] > radii[i - 1])))
            return wr_fail(WR_EINVAL, "%s: radii must be finite, > 0 and "
                           "strictly increasing (radius %zu = %g)", f, i,
                           radii[i]);
    return WR_OK;
}

/* The shifted stretching Hessian of mode k, factored in place into A
 * (2 nr x WR_INPLANE_BW); 0 on success, -1 if not positive definite. */
static int factor_mode(const double *radii, size_t nr, const double *h,
                       const double *rm, double dth, double C, double nu,
                       double k, double *A)
{
    const double one[4] = {1.0, 1.0, 1.0, 1.0};
    wr_inplane_assemble(nr, h, rm, dth, C, nu, k, one, A);
    for (size_t i = 0; i < nr; i++) {
        double hl = i > 0 ? h[i - 1] : 0.0, hh = i + 1 < nr ? h[i] : 0.0;
        double d = INPLANE_SHIFT * C * radii[i] * 0.5 * (hl + hh) * dth;
        A[2 * i * WR_INPLANE_BW] += d;
        A[(2 * i + 1) * WR_INPLANE_BW] += d;
    }
    return wr_band_factor(A, 2 * nr, WR_INPLANE_BW);
}

/* Per mode k and cell pair (c, d): K_cd = w_c delta_cd - g_c . A^-1 g_d
 * with g_c = w_c (ett + nu err) on the unknowns of cell c (the real part;
 * the imaginary part has the same real matrix).  Two columns per solve. */
wr_status wr_inplane_mode_stiffness(const double *radii, size_t nr, size_t nt,
                                    double Y, double nu, double k, double *K)
{
    static const char *f = "wr_inplane_mode_stiffness";
    WR_TRY(wr_check_ptr(K, f, "K"));
    WR_TRY(check_sheet(f, radii, nr, nt, Y, nu));
    if (!(isfinite(k) && k >= 0.0))
        return wr_fail(WR_EINVAL, "%s: k = %g must be finite and >= 0", f, k);
    const size_t nc = nr - 1;
    const double C = Y / (1.0 - nu * nu), dth = 2.0 * M_PI / (double)nt;
    double *h = calloc(nc, sizeof *h), *rm = calloc(nc, sizeof *rm);
    double *A = malloc(2 * nr * WR_INPLANE_BW * sizeof *A);
    double *x = malloc(4 * nr * sizeof *x);
    if (!h || !rm || !A || !x) {
        free(h);
        free(rm);
        free(A);
        free(x);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    for (size_t c = 0; c < nc; c++) {
        h[c] = radii[c + 1] - radii[c];
        rm[c] = 0.5 * (radii[c] + radii[c + 1]);
    }
    wr_status s = WR_OK;
    if (factor_mode(radii, nr, h, rm, dth, C, nu, k, A) != 0)
        s = wr_fail(WR_ENUMERIC, "%s: the in-plane operator of mode %g is not "
                    "positive definite", f, k);
    for (size_t d = 0; s == WR_OK && d < nc; d += 2) {
        /* columns d and d + 1 (if any) as the two interleaved sides */
        memset(x, 0, 4 * nr * sizeof *x);
        for (size_t col = 0; col < 2 && d + col < nc; col++) {
            const size_t e = d + col;
            const double w = C * rm[e] * h[e] * dth;
            double err[4], ett[4], ert[4];
            cell_strains(h[e], rm[e], k, err, ett, ert);
            for (int t = 0; t < 4; t++)
                x[2 * (2 * e + (size_t)t) + col] = w * (ett[t] + nu * err[t]);
        }
        wr_band_solve(A, 2 * nr, WR_INPLANE_BW, x);
        for (size_t c = 0; c < nc; c++) {
            const double w = C * rm[c] * h[c] * dth;
            double err[4], ett[4], ert[4];
            cell_strains(h[c], rm[c], k, err, ett, ert);
            for (size_t col = 0; col < 2 && d + col < nc; col++) {
                double gx = 0.0;
                for (int t = 0; t < 4; t++)
                    gx += w * (ett[t] + nu * err[t]) *
                          x[2 * (2 * c + (size_t)t) + col];
                K[c * nc + d + col] = (c == d + col ? w : 0.0) - gx;
            }
        }
    }
    free(h);
    free(rm);
    free(A);
    free(x);
    return s;
}

struct wr_inplane {
    size_t nr, nc, nt, nk;
    unsigned sector;
    double C, nu, dth;
    double *h, *rm;   /* [nc] */
    double *fac;      /* [nk][2 nr][WR_INPLANE_BW] factors */
    double *spec;     /* [nc][nk] complex (interleaved): W, then dE/dW */
    double *bq, *xq;  /* [nk][2 nr][2]: right-hand sides and solutions */
    double *eq;       /* [nk] mode energies */
    fftw_plan fwd, bwd;
};

static double k_odd(const wr_inplane *ip, size_t q)
{
    return (ip->nt % 2 == 0 && q == ip->nt / 2) ? 0.0
                                                : (double)q * (double)ip->sector;
}

static double mode_weight(const wr_inplane *ip, size_t q)
{
    return (q == 0 || (ip->nt % 2 == 0 && q == ip->nt / 2)) ? 1.0 : 2.0;
}

size_t wr_inplane_bytes(size_t nr, size_t nt)
{
    const size_t nk = nt / 2 + 1, nc = nr > 0 ? nr - 1 : 0;
    size_t d = wr_bytes_add(wr_bytes(2, nc), wr_bytes(nk, 2 * nr * WR_INPLANE_BW));
    d = wr_bytes_add(d, wr_bytes(2 * nc, nk));
    d = wr_bytes_add(d, wr_bytes(nk, 8 * nr));
    d = wr_bytes_add(d, nk);
    return wr_bytes_add(wr_bytes(d, sizeof(double)), sizeof(wr_inplane));
}

void wr_inplane_destroy(wr_inplane *ip)
{
    if (!ip)
        return;
    if (ip->fwd)
        fftw_destroy_plan(ip->fwd);
    if (ip->bwd)
        fftw_destroy_plan(ip->bwd);
    free(ip->h);
    free(ip->rm);
    free(ip->fac);
    fftw_free(ip->spec);
    free(ip->bq);
    free(ip->xq);
    free(ip->eq);
    free(ip);
}

wr_status wr_inplane_create(const double *radii, size_t nr, size_t nt,
                            unsigned sector, double Y, double nu,
                            wr_inplane **out)
{
    static const char *f = "wr_inplane_create";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(check_sheet(f, radii, nr, nt, Y, nu));
    wr_inplane *ip = calloc(1, sizeof *ip);
    if (!ip)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    ip->nr = nr;
    ip->nc = nr - 1;
    ip->nt = nt;
    ip->nk = nt / 2 + 1;
    ip->sector = sector ? sector : 1;
    ip->nu = nu;
    ip->C = Y / (1.0 - nu * nu);
    ip->dth = 2.0 * M_PI / (double)nt;
    const size_t nk = ip->nk, nc = ip->nc;
    ip->h = malloc(nc * sizeof *ip->h);
    ip->rm = malloc(nc * sizeof *ip->rm);
    ip->fac = malloc(nk * 2 * nr * WR_INPLANE_BW * sizeof *ip->fac);
    ip->spec = fftw_malloc(2 * nc * nk * sizeof *ip->spec);
    ip->bq = malloc(nk * 4 * nr * sizeof *ip->bq);
    ip->xq = malloc(nk * 4 * nr * sizeof *ip->xq);
    ip->eq = malloc(nk * sizeof *ip->eq);
    if (!ip->h || !ip->rm || !ip->fac || !ip->spec || !ip->bq || !ip->xq ||
        !ip->eq) {
        wr_inplane_destroy(ip);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    for (size_t c = 0; c < nc; c++) {
        ip->h[c] = radii[c + 1] - radii[c];
        ip->rm[c] = 0.5 * (radii[c] + radii[c + 1]);
    }
    for (size_t q = 0; q < nk; q++) {
        double *A = ip->fac + q * 2 * nr * WR_INPLANE_BW;
        if (factor_mode(radii, nr, ip->h, ip->rm, ip->dth, ip->C, nu,
                        k_odd(ip, q), A) != 0) {
            wr_inplane_destroy(ip);
            return wr_fail(WR_ENUMERIC, "%s: the in-plane operator of mode %zu "
                           "is not positive definite", f, q);
        }
    }
    /* one ring, new-array execute on caller rows of any alignment */
    double *rr = fftw_malloc(nt * sizeof *rr);
    if (!rr) {
        wr_inplane_destroy(ip);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    ip->fwd = fftw_plan_dft_r2c_1d((int)nt, rr, (fftw_complex *)ip->spec,
                                   FFTW_ESTIMATE | FFTW_UNALIGNED);
    ip->bwd = fftw_plan_dft_c2r_1d((int)nt, (fftw_complex *)ip->spec, rr,
                                   FFTW_ESTIMATE | FFTW_UNALIGNED |
                                   FFTW_DESTROY_INPUT);
    fftw_free(rr);
    if (!ip->fwd || !ip->bwd) {
        wr_inplane_destroy(ip);
        return wr_fail(WR_EFAILED, "%s: FFTW planning failed", f);
    }
    *out = ip;
    return WR_OK;
}

/* Transforms, solves and mode energies; gradient spectra into spec if
 * grad. */
static void solve_modes(wr_inplane *ip, const double *W, int grad)
{
    const size_t nr = ip->nr, nc = ip->nc, nt = ip->nt, nk = ip->nk;
    const long ncl = (long)nc, nkl = (long)nk;
#pragma omp parallel for schedule(static) if (nc * nt >= 16384)
    for (long cl = 0; cl < ncl; cl++)
        fftw_execute_dft_r2c(ip->fwd, (double *)W + (size_t)cl * nt,
                             (fftw_complex *)(ip->spec + 2 * (size_t)cl * nk));
#pragma omp parallel for schedule(dynamic, 4) if (nc * nt >= 16384)
    for (long ql = 0; ql < nkl; ql++) {
        const size_t q = (size_t)ql;
        const double k = k_odd(ip, q), nu = ip->nu;
        double *b = ip->bq + 4 * nr * q, *x = ip->xq + 4 * nr * q;
        memset(b, 0, 4 * nr * sizeof *b);
        double ew = 0.0;
        for (size_t c = 0; c < nc; c++) {
            const double w = ip->C * ip->rm[c] * ip->h[c] * ip->dth;
            const double *s = ip->spec + 2 * (c * nk + q);
            double err[4], ett[4], ert[4];
            cell_strains(ip->h[c], ip->rm[c], k, err, ett, ert);
            for (int t = 0; t < 4; t++) {
                const double g = w * (ett[t] + nu * err[t]);
                b[2 * (2 * c + (size_t)t)] += g * s[0];
                b[2 * (2 * c + (size_t)t) + 1] += g * s[1];
            }
            ew += w * (s[0] * s[0] + s[1] * s[1]);
        }
        memcpy(x, b, 4 * nr * sizeof *x);
        wr_band_solve(ip->fac + q * 2 * nr * WR_INPLANE_BW, 2 * nr,
                      WR_INPLANE_BW, x);
        double bx = 0.0;
        for (size_t u = 0; u < 4 * nr; u++) {
            x[u] = -x[u];
            bx += b[u] * x[u];
        }
        ip->eq[q] = mode_weight(ip, q) / (double)nt * 0.5 * (ew + bx);
        if (!grad)
            continue;
        for (size_t c = 0; c < nc; c++) {
            const double w = ip->C * ip->rm[c] * ip->h[c] * ip->dth;
            double *s = ip->spec + 2 * (c * nk + q);
            double err[4], ett[4], ert[4];
            cell_strains(ip->h[c], ip->rm[c], k, err, ett, ert);
            double gr = s[0], gi = s[1];
            for (int t = 0; t < 4; t++) {
                const double g = ett[t] + nu * err[t];
                gr += g * x[2 * (2 * c + (size_t)t)];
                gi += g * x[2 * (2 * c + (size_t)t) + 1];
            }
            s[0] = w * gr;
            s[1] = w * gi;
        }
        if (q == 0 || k == 0.0) /* real modes: no imaginary part */
            for (size_t c = 0; c < nc; c++)
                ip->spec[2 * (c * nk + q) + 1] = 0.0;
    }
}

void wr_inplane_energy(wr_inplane *ip, const double *W, double *E,
                       double *grad)
{
    solve_modes(ip, W, grad != NULL);
    double e = 0.0;
    for (size_t q = 0; q < ip->nk; q++)
        e += ip->eq[q];
    *E = e;
    if (!grad)
        return;
    const size_t nt = ip->nt, nk = ip->nk;
    const double s = 1.0 / (double)nt;
#pragma omp parallel for schedule(static) if (ip->nc * nt >= 16384)
    for (long cl = 0; cl < (long)ip->nc; cl++) {
        double *g = grad + (size_t)cl * nt;
        fftw_execute_dft_c2r(ip->bwd,
                             (fftw_complex *)(ip->spec + 2 * (size_t)cl * nk), g);
        for (size_t j = 0; j < nt; j++)
            g[j] *= s;
    }
}

void wr_inplane_energy_modes(wr_inplane *ip, const double *W, double *e)
{
    solve_modes(ip, W, 0);
    memcpy(e, ip->eq, ip->nk * sizeof *e);
}
