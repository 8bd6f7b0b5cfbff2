/* Preconditioner of the GL minimiser (gl.h, wr_gl_min_options.precond;
 * docs/gl.md "Preconditioned L-BFGS"): a change of variables Psi = T y
 * that makes the Hessian of E(T y) close to the identity, so that L-BFGS
 * sees a well-conditioned problem.
 *
 * Coordinates.  Psi on the free rings is rotated by a global phase,
 * Psi' = exp(-i phi) Psi with phi = arg(sum Psi^2) / 2 (so that Psi' is
 * mostly real where Psi has one dominant phase), and its two real fields
 * a = Re Psi', b = Im Psi' are expanded per ring in the orthonormal real
 * Fourier basis (F: an r2c FFT scaled by 1/sqrt(nt) at q = 0 and the
 * Nyquist index, sqrt(2/nt) between; F^T = F^-1).  For mode q the
 * unknowns of ring i are (â_qi, c_qi = i b̂_qi), interleaved, each a
 * complex coefficient (two right-hand sides: its real and imaginary
 * parts).  In these unknowns the quadratic parts of the energy are real
 * symmetric and banded in r (half bandwidth 3), block diagonal in q; each
 * term gives its block (pc_diag, pc_band of its descriptor, gl_term.h):
 *   U_m (covariant)  2 w_m c_m [(k^2 + Q^2) on â and c, -2 Q k between
 *                    them]   (Q = m_bar - m_a, k the symbol of D_theta)
 *   U_psi            2 w_psi c_th k^2 on â and c, and the radial
 *                    differences 2 w_psi c_rad (e_i - e_i+1)(.)^T
 *   U_nonlin         about the ring intensity rho_i = <|Psi|^2>: the hoop
 *                    term's amplitude stiffness 2 c_h (2 kap m_a^2)^2 rho
 *                    (on â at q = 0 only for the ring-averaged hoop, / nt;
 *                    on every q pointwise), its tension 2 c_h H 2 kap m_a^2
 *                    where positive, and the phase stiffness of the shear
 *                    term 2 c_sh rho k^2 on c,
 * which is the exact Hessian when the nonlinear weight is 0 (a test), and
 * its amplitude / phase split about a real, ring-uniform Psi' otherwise.
 * Each block P_q (divided by the objective's scale E_0) is factored,
 * P_q = L_q L_q^T (band.c, shared with the relaxer's preconditioner), and
 *   Psi = exp(i phi) F^-1 L^-T y,    dE/dy = L^-1 F exp(-i phi) dE/dPsi,
 * one strided r2c (or c2r) FFT of each field over all free rings (plans
 * made by wr_gl_create, so that minimising never calls the planner) and a
 * banded substitution per mode.  With Dirichlet ends the radial intervals
 * to the fixed rings add to the diagonal of the first and last free ring.  The Nyquist mode (even ntheta) is not a
 * variable: it is the mode wr_gl_minimize projects out. */
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "gl_term.h"

#define PC_BW WR_GL_PC_BW /* band columns: half bandwidth 3 */
#define PC_SHIFT 1e-12   /* relative diagonal shift (positive definiteness) */

struct wr_gl_pc {
    size_t nt, nf, nk, i0;  /* ntheta, free rings [i0, i0 + nf), modes   */
    double cph, sph;        /* exp(i phi)                                */
    double *fac;            /* nk blocks of 2 nf x PC_BW                 */
    double *spec;           /* r2c spectra: field (a, b) x ring x mode   */
    double *mode;           /* mode-major unknowns: nk x 2 nf complex    */
    double *alpha;          /* nk orthonormal scales                     */
    fftw_plan fa, fb, ba, bb; /* the wr_gl's (not owned)                 */
};

size_t wr_gl_pc_nvars(const wr_gl_pc *pc)
{
    return 4 * pc->nk * pc->nf;
}

static double *spec_at(const wr_gl_pc *pc, int fld, size_t i)
{
    return pc->spec + 2 * ((size_t)fld * pc->nf + i) * pc->nk;
}

static int nyquist(const wr_gl_pc *pc, size_t q)
{
    return pc->nt % 2 == 0 && q == pc->nt / 2;
}

void wr_gl_pc_destroy(wr_gl_pc *pc)
{
    if (!pc)
        return;
    fftw_free(pc->spec);
    free(pc->fac);
    free(pc->mode);
    free(pc->alpha);
    free(pc);
}

/* Strided plans over the free rings of an interleaved complex field: field
 * f (0: re, 1: im) of row i at ((double *)psi)[2 (i nt + j) + f], spectra
 * as spec_at.  Made by wr_gl_create with the planner single-threaded. */
wr_status wr_gl_pc_plan(wr_gl *gl)
{
    const size_t nt = gl->g->ntheta, nr = gl->g->nr, nk = nt / 2 + 1;
    const size_t i0 = gl->o.bc_inner == WR_GL_BC_DIRICHLET ? 1 : 0;
    const size_t i1 = nr - (gl->o.bc_outer == WR_GL_BC_DIRICHLET ? 1 : 0);
    gl->pc_i0 = i0;
    gl->pc_nf = i1 > i0 ? i1 - i0 : 0;
    if (gl->pc_nf == 0)
        return WR_OK; /* nothing to minimise; wr_gl_minimize says so */
    const int n = (int)nt, how = (int)gl->pc_nf, nki = (int)nk;
    double *tmp = fftw_alloc_real(2 * nt * gl->pc_nf);
    double *sp = fftw_alloc_real(4 * nk * gl->pc_nf);
    if (!tmp || !sp) {
        fftw_free(tmp);
        fftw_free(sp);
        return wr_fail(WR_ENOMEM, "wr_gl_create: out of memory (FFT plans)");
    }
    fftw_complex *sa = (fftw_complex *)sp;
    fftw_complex *sb = (fftw_complex *)(sp + 2 * gl->pc_nf * nk);
    const unsigned fl = FFTW_ESTIMATE | FFTW_UNALIGNED;
    gl->pc_fa = fftw_plan_many_dft_r2c(1, &n, how, tmp, NULL, 2, 2 * n, sa,
                                       NULL, 1, nki, fl);
    gl->pc_fb = fftw_plan_many_dft_r2c(1, &n, how, tmp + 1, NULL, 2, 2 * n,
                                       sb, NULL, 1, nki, fl);
    gl->pc_ba = fftw_plan_many_dft_c2r(1, &n, how, sa, NULL, 1, nki, tmp,
                                       NULL, 2, 2 * n, fl);
    gl->pc_bb = fftw_plan_many_dft_c2r(1, &n, how, sb, NULL, 1, nki, tmp + 1,
                                       NULL, 2, 2 * n, fl);
    fftw_free(tmp);
    fftw_free(sp);
    if (!gl->pc_fa || !gl->pc_fb || !gl->pc_ba || !gl->pc_bb)
        return wr_fail(WR_EFAILED, "wr_gl_create: FFTW could not plan the "
                       "preconditioner's transforms");
    return WR_OK;
}

void wr_gl_pc_to_modes(wr_gl_pc *pc, const double complex *v, double *y)
{
    double *in = (double *)v;
    fftw_execute_dft_r2c(pc->fa, in, (fftw_complex *)spec_at(pc, 0, 0));
    fftw_execute_dft_r2c(pc->fb, in + 1, (fftw_complex *)spec_at(pc, 1, 0));
    const double c = pc->cph, s = pc->sph;
    for (size_t q = 0; q < pc->nk; q++) {
        double *m = y + 4 * q * pc->nf;
        const double al = nyquist(pc, q) ? 0.0 : pc->alpha[q];
        for (size_t i = 0; i < pc->nf; i++) {
            const double *sa = spec_at(pc, 0, i) + 2 * q;
            const double *sb = spec_at(pc, 1, i) + 2 * q;
            /* rotate by exp(-i phi): a' = c a + s b, b' = c b - s a */
            double ar = al * (c * sa[0] + s * sb[0]);
            double ai = al * (c * sa[1] + s * sb[1]);
            double br = al * (c * sb[0] - s * sa[0]);
            double bi = al * (c * sb[1] - s * sa[1]);
            m[4 * i] = ar;
            m[4 * i + 1] = ai;
            m[4 * i + 2] = -bi; /* c = i b' */
            m[4 * i + 3] = br;
        }
    }
}

void wr_gl_pc_from_modes(wr_gl_pc *pc, const double *y, double complex *out)
{
    const double c = pc->cph, s = pc->sph, inv = 1.0 / (double)pc->nt;
    for (size_t q = 0; q < pc->nk; q++) {
        const double *m = y + 4 * q * pc->nf;
        /* F^-1 of orthonormal coefficients: c2r of coef / alpha, / nt */
        const double al = nyquist(pc, q) ? 0.0 : inv / pc->alpha[q];
        for (size_t i = 0; i < pc->nf; i++) {
            double *sa = spec_at(pc, 0, i) + 2 * q;
            double *sb = spec_at(pc, 1, i) + 2 * q;
            double ar = m[4 * i], ai = m[4 * i + 1];
            double br = m[4 * i + 3], bi = -m[4 * i + 2]; /* b' = -i c */
            if (q == 0 || nyquist(pc, q)) /* real fields: no imaginary part */
                ai = bi = 0.0;
            /* rotate by exp(i phi): a = c a' - s b', b = s a' + c b' */
            sa[0] = al * (c * ar - s * br);
            sa[1] = al * (c * ai - s * bi);
            sb[0] = al * (s * ar + c * br);
            sb[1] = al * (s * ai + c * bi);
        }
    }
    double *o = (double *)out;
    fftw_execute_dft_c2r(pc->ba, (fftw_complex *)spec_at(pc, 0, 0), o);
    fftw_execute_dft_c2r(pc->bb, (fftw_complex *)spec_at(pc, 1, 0), o + 1);
}

/* Block of mode q, scaled by inv_es, for the state with ring
 * intensities rho (nr values): per free ring the running terms' diagonal
 * blocks (summed unscaled in table order), then their couplings between
 * rings (gl_term.h). */
static void assemble(const wr_gl *gl, const wr_gl_pc *pc, size_t q,
                     const double *rho, double inv_es, double *A)
{
    const size_t nf = pc->nf, i0 = pc->i0;
    const double k = gl->g->kn[q], k2 = k * k;
    double w[WR_GL_NSLOTS];
    wr_gl_slot_weights(&gl->o, w);
    memset(A, 0, 2 * nf * PC_BW * sizeof *A);
    wr_gl_pc_ring c = {.gl = gl, .nr = gl->g->nr, .nt = pc->nt, .q = q,
                       .kq = k, .k2 = k2};
    for (size_t f = 0; f < nf; f++) {
        double d[3] = {0.0, 0.0, 0.0};
        c.i = i0 + f;
        c.rho = rho[c.i];
        for (size_t t = 0; t < gl->nterm; t++) {
            const wr_gl_term_inst *ti = &gl->term[t];
            if (!ti->on || !ti->d->pc_diag)
                continue;
            c.k = ti->k;
            c.w = w[ti->d->slot];
            ti->d->pc_diag(&c, d);
        }
        A[2 * f * PC_BW] += d[0] * inv_es;
        A[(2 * f + 1) * PC_BW] += d[1] * inv_es;
        A[2 * f * PC_BW + 1] += d[2] * inv_es;
    }
    for (size_t t = 0; t < gl->nterm; t++) {
        const wr_gl_term_inst *ti = &gl->term[t];
        if (ti->on && ti->d->pc_band)
            ti->d->pc_band(gl, ti->k, w[ti->d->slot], i0, nf, inv_es, A);
    }
}

wr_status wr_gl_pc_build(wr_gl_pc *pc, const wr_gl *gl,
                         const double complex *psi, double es)
{
    const size_t nt = pc->nt, nr = gl->g->nr;
    double *rho = calloc(nr, sizeof *rho);
    if (!rho)
        return wr_fail(WR_ENOMEM, "wr_gl_minimize: out of memory "
                       "(preconditioner)");
    double complex z2 = 0;
    for (size_t i = 0; i < nr; i++) {
        const double complex *row = psi + i * nt;
        double s = 0.0;
        for (size_t j = 0; j < nt; j++) {
            s += creal(row[j]) * creal(row[j]) + cimag(row[j]) * cimag(row[j]);
            if (i >= pc->i0 && i < pc->i0 + pc->nf)
                z2 += row[j] * row[j];
        }
        rho[i] = s / (double)nt;
    }
    double phi = cabs(z2) > 0 ? 0.5 * carg(z2) : 0.0;
    pc->cph = cos(phi);
    pc->sph = sin(phi);
    /* the largest unscaled diagonal, for the relative shift */
    double dmax = 0.0;
    for (size_t q = 0; q < pc->nk; q++) {
        double *A = pc->fac + q * 2 * pc->nf * PC_BW;
        assemble(gl, pc, q, rho, 1.0 / es, A);
        for (size_t f = 0; f < 2 * pc->nf; f++)
            dmax = fmax(dmax, A[f * PC_BW]);
    }
    free(rho);
    if (!(dmax > 0) || !isfinite(dmax))
        return wr_fail(WR_ENUMERIC, "wr_gl_minimize: the preconditioner's "
                       "diagonal is not positive and finite (max %g)", dmax);
    for (size_t q = 0; q < pc->nk; q++) {
        double *A = pc->fac + q * 2 * pc->nf * PC_BW;
        for (size_t f = 0; f < 2 * pc->nf; f++)
            A[f * PC_BW] += PC_SHIFT * dmax;
        if (wr_band_factor(A, 2 * pc->nf, PC_BW) != 0)
            return wr_fail(WR_ENUMERIC, "wr_gl_minimize: the preconditioner "
                           "of mode %zu is not positive definite", q);
    }
    return WR_OK;
}

wr_status wr_gl_pc_create(const wr_gl *gl, size_t i0, size_t nf,
                          wr_gl_pc **out)
{
    *out = NULL;
    wr_gl_pc *pc = calloc(1, sizeof *pc);
    if (!pc)
        return wr_fail(WR_ENOMEM, "wr_gl_minimize: out of memory "
                       "(preconditioner)");
    pc->nt = gl->g->ntheta;
    pc->nf = nf;
    pc->i0 = i0;
    pc->nk = pc->nt / 2 + 1;
    pc->cph = 1.0;
    pc->fac = malloc(pc->nk * 2 * nf * PC_BW * sizeof *pc->fac);
    pc->spec = fftw_alloc_real(4 * nf * pc->nk);
    pc->mode = malloc(4 * nf * pc->nk * sizeof *pc->mode);
    pc->alpha = malloc(pc->nk * sizeof *pc->alpha);
    if (!pc->fac || !pc->spec || !pc->mode || !pc->alpha) {
        wr_gl_pc_destroy(pc);
        return wr_fail(WR_ENOMEM, "wr_gl_minimize: out of memory "
                       "(preconditioner)");
    }
    for (size_t q = 0; q < pc->nk; q++)
        pc->alpha[q] = (q == 0 || nyquist(pc, q)) ? 1.0 / sqrt((double)pc->nt)
                                                  : sqrt(2.0 / (double)pc->nt);
    if (!gl->pc_fa || gl->pc_i0 != i0 || gl->pc_nf != nf) {
        wr_gl_pc_destroy(pc);
        return wr_fail(WR_EFAILED, "wr_gl_minimize: no preconditioner plans "
                       "for free rings [%zu, %zu)", i0, i0 + nf);
    }
    pc->fa = gl->pc_fa;
    pc->fb = gl->pc_fb;
    pc->ba = gl->pc_ba;
    pc->bb = gl->pc_bb;
    *out = pc;
    return WR_OK;
}

/* Per-mode substitutions on y (mode-major, wr_gl_pc_nvars doubles). */
void wr_gl_pc_solve_lt(const wr_gl_pc *pc, double *y)
{
    for (size_t q = 0; q < pc->nk; q++)
        wr_band_solve_lt(pc->fac + q * 2 * pc->nf * PC_BW, 2 * pc->nf, PC_BW,
                         y + 4 * q * pc->nf);
}

void wr_gl_pc_solve_l(const wr_gl_pc *pc, double *y)
{
    for (size_t q = 0; q < pc->nk; q++)
        wr_band_solve_l(pc->fac + q * 2 * pc->nf * PC_BW, 2 * pc->nf, PC_BW,
                        y + 4 * q * pc->nf);
}

void wr_gl_pc_mul_lt(const wr_gl_pc *pc, double *y)
{
    for (size_t q = 0; q < pc->nk; q++) {
        double *m = y + 4 * q * pc->nf;
        wr_band_mul_lt(pc->fac + q * 2 * pc->nf * PC_BW, 2 * pc->nf, PC_BW, m,
                       pc->mode);
        memcpy(m, pc->mode, 4 * pc->nf * sizeof *m);
    }
}
