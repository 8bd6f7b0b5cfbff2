/* The discrete Ginzburg-Landau energy terms U_m (Eq. 10), U_psi (Eq. 16)
 * and U_nonlin (Eq. 15) of gl.h, each written once: the same loop gives
 * the value and, when asked, its exact gradient.
 *
 * Gradient bookkeeping: every term is a sum of pointwise functions of
 * Psi_ij and (D Psi)_ij (plus radial differences in U_psi).  A term adds
 * dE/dPsi into P and dE/d(D Psi) into T (both as d/dRe + i d/dIm); at the
 * end grad = P + D^T T = P - D T (D is real and skew-symmetric, grid.h),
 * one FFT pair for all terms together.  Complex-gradient identities used
 * below (a, b complex, v real): grad_b Re(conj(Z) b) = Z,
 * grad |b|^2 = 2 b, grad_b Im(conj(a) b) = i a, grad_a Im(conj(a) b) = -i b. */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "gl_private.h"

/* i z and Im(conj(a) b) in real arithmetic (a complex product would go
 * through the C99 Annex G NaN-checking multiply). */
static inline double complex mul_i(double complex z)
{
    return CMPLX(-cimag(z), creal(z));
}

static inline double im_conj_mul(double complex a, double complex b)
{
    return creal(a) * cimag(b) - cimag(a) * creal(b);
}

/* Rings are processed in parallel (OpenMP) above this many grid points;
 * every per-point value is computed as in a serial loop and the per-ring
 * energies are added in ring order, so results are bit-identical for any
 * number of threads. */
#define WR_GL_OMP_MIN 16384

static double ring_sum(const double *e, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += e[i];
    return s;
}

/* U_m.  Covariant: c |Z|^2, Z = D Psi - i q Psi.
 * Exact: c u^2 / (rho + eta^2), u = J - q rho. */
static double term_m(const wr_gl *gl, const double complex *psi,
                     const double complex *dpsi, double wgt,
                     double complex *P, double complex *T)
{
    const wr_grid *g = gl->g;
    size_t nt = g->ntheta;
    int exact = gl->o.um_form == WR_GL_UM_EXACT;
    double eta2 = gl->eta2;
#pragma omp parallel for schedule(static) if (g->nr * nt >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)g->nr; il++) {
        size_t i = (size_t)il;
        double c = gl->c_m[i], qm = gl->q_m[i], ring = 0.0;
        const double complex *p = psi + i * nt, *d = dpsi + i * nt;
        for (size_t j = 0; j < nt; j++) {
            if (!exact) {
                double complex Z = d[j] - qm * mul_i(p[j]);
                ring += creal(Z) * creal(Z) + cimag(Z) * cimag(Z);
                if (P) {
                    double complex G = 2.0 * wgt * c * Z;
                    T[i * nt + j] += G;
                    P[i * nt + j] += qm * mul_i(G);
                }
            } else {
                double rho = creal(p[j]) * creal(p[j]) + cimag(p[j]) * cimag(p[j]);
                double J = im_conj_mul(p[j], d[j]);
                double u = J - qm * rho, den = rho + eta2;
                ring += u * u / den;
                if (P) {
                    double a = 2.0 * wgt * c * u / den;
                    double b = wgt * c * u * u / (den * den);
                    P[i * nt + j] += a * (-mul_i(d[j]) - 2.0 * qm * p[j]) -
                                     2.0 * b * p[j];
                    T[i * nt + j] += a * mul_i(p[j]);
                }
            }
        }
        gl->ering[i] = c * ring;
    }
    return ring_sum(gl->ering, g->nr);
}

/* U_psi: radial differences (trapezoid per interval) + azimuthal term. */
static double term_psi(const wr_gl *gl, const double complex *psi,
                       const double complex *dpsi, double wgt,
                       double complex *P, double complex *T)
{
    const wr_grid *g = gl->g;
    size_t nt = g->ntheta, nr = g->nr;
    /* Ring i owns interval [i, i+1] for the energy and row i of P, to which
     * the intervals below (+G) and above (-G) contribute in that order. */
#pragma omp parallel for schedule(static) if (nr * nt >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)nr; il++) {
        size_t i = (size_t)il;
        double ring = 0.0;
        const double complex *a = psi + i * nt;
        if (P && i > 0) {
            double cb = gl->c_rad[i - 1];
            const double complex *lo = psi + (i - 1) * nt;
            for (size_t j = 0; j < nt; j++)
                P[i * nt + j] += 2.0 * wgt * cb * (a[j] - lo[j]);
        }
        if (i + 1 < nr) {
            double c = gl->c_rad[i];
            const double complex *b = psi + (i + 1) * nt;
            for (size_t j = 0; j < nt; j++) {
                double complex dlt = b[j] - a[j];
                ring += creal(dlt) * creal(dlt) + cimag(dlt) * cimag(dlt);
                if (P)
                    P[i * nt + j] -= 2.0 * wgt * c * dlt;
            }
            ring *= c;
        }
        gl->ering[i] = ring;
    }
    double e = ring_sum(gl->ering, nr - 1);
#pragma omp parallel for schedule(static) if (nr * nt >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)nr; il++) {
        size_t i = (size_t)il;
        double c = gl->c_th[i], ring = 0.0;
        const double complex *d = dpsi + i * nt;
        for (size_t j = 0; j < nt; j++) {
            ring += creal(d[j]) * creal(d[j]) + cimag(d[j]) * cimag(d[j]);
            if (T)
                T[i * nt + j] += 2.0 * wgt * c * d[j];
        }
        gl->ering[i] = c * ring;
    }
    for (size_t i = 0; i < nr; i++) /* continue the sum in ring order */
        e += gl->ering[i];
    return e;
}

/* Hoop strain S_ij and the complex vector Z with grad S = 2 ... (below). */
static inline double hoop_s(int exact, double ma, double complex p,
                            double complex d)
{
    if (!exact)
        return ma * ma * (creal(p) * creal(p) + cimag(p) * cimag(p));
    double complex Z = d + ma * mul_i(p);
    return creal(Z) * creal(Z) + cimag(Z) * cimag(Z);
}

/* Add f * grad S into P, T. */
static inline void hoop_grad(int exact, double ma, double f, double complex p,
                             double complex d, double complex *P,
                             double complex *T)
{
    if (!exact) {
        *P += f * 2.0 * ma * ma * p;
    } else {
        double complex Z = d + ma * mul_i(p);
        *T += f * 2.0 * Z;
        *P -= f * 2.0 * ma * mul_i(Z);
    }
}

/* U_nonlin: hoop term (ring-averaged or pointwise) + shear term. */
static double term_nonlin(const wr_gl *gl, const double complex *psi,
                          const double complex *dpsi, double wgt,
                          double complex *P, double complex *T)
{
    const wr_grid *g = gl->g;
    size_t nt = g->ntheta;
    int exact = gl->o.hoop_strain == WR_GL_HOOP_EXACT;
    int ring_avg = gl->o.hoop == WR_GL_HOOP_RING;
    double ma = (double)gl->o.carrier;
#pragma omp parallel for schedule(static) if (g->nr * nt >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)g->nr; il++) {
        size_t i = (size_t)il;
        const double complex *p = psi + i * nt, *d = dpsi + i * nt;
        double kap = gl->kap[i], phi2 = gl->phi2[i], ch = gl->c_hoop[i];
        double H = 0.0, hoop = 0.0, shear = 0.0;
        if (ring_avg) {
            double sum = 0.0;
            for (size_t j = 0; j < nt; j++)
                sum += hoop_s(exact, ma, p[j], d[j]);
            H = kap * sum / (double)nt - phi2;
            hoop = H * H;
        }
        for (size_t j = 0; j < nt; j++) {
            double h = H;
            if (!ring_avg) {
                h = kap * hoop_s(exact, ma, p[j], d[j]) - phi2;
                hoop += h * h;
            }
            double J = im_conj_mul(p[j], d[j]);
            shear += J * J;
            if (P) {
                /* ring: d/dS_ij of ch H^2 = 2 ch H kap / nt;
                 * pointwise: d/dS_ij of ch h^2 = 2 ch h kap. */
                double f = wgt * 2.0 * ch * h * kap /
                           (ring_avg ? (double)nt : 1.0);
                hoop_grad(exact, ma, f, p[j], d[j], &P[i * nt + j],
                          &T[i * nt + j]);
                double a = wgt * 2.0 * gl->c_sh[i] * J;
                P[i * nt + j] -= a * mul_i(d[j]);
                T[i * nt + j] += a * mul_i(p[j]);
            }
        }
        gl->ering[i] = ch * hoop + gl->c_sh[i] * shear;
    }
    return ring_sum(gl->ering, g->nr);
}

static int all_finite(const double complex *a, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!isfinite(creal(a[k])) || !isfinite(cimag(a[k])))
            return 0;
    return 1;
}

/* Shared driver: terms selected by mask (bit t), weights w[t]. */
static wr_status eval_terms(wr_gl *gl, const char *fn,
                            const double complex *psi, unsigned mask,
                            const double w[3], double val[3],
                            double complex *grad)
{
    WR_TRY(wr_check_ptr(gl, fn, "gl"));
    WR_TRY(wr_check_ptr(psi, fn, "psi"));
    const wr_grid *g = gl->g;
    size_t n = g->nr * g->ntheta;
    memcpy(gl->dpsi, psi, n * sizeof *psi);
    wr_grid_priv_dtheta(g, gl->dpsi);
    double complex *P = grad, *T = grad ? gl->tacc : NULL;
    if (grad) {
        memset(P, 0, n * sizeof *P);
        memset(T, 0, n * sizeof *T);
    }
    val[0] = val[1] = val[2] = 0.0;
    if (mask & 1u)
        val[0] = term_m(gl, psi, gl->dpsi, w[0], P, T);
    if (mask & 2u)
        val[1] = term_psi(gl, psi, gl->dpsi, w[1], P, T);
    if (mask & 4u)
        val[2] = term_nonlin(gl, psi, gl->dpsi, w[2], P, T);
    if (!isfinite(val[0]) || !isfinite(val[1]) || !isfinite(val[2]))
        return wr_fail(WR_ENUMERIC, "%s: energy is not finite (U_m = %g, "
                       "U_psi = %g, U_nonlin = %g); is psi finite?", fn,
                       val[0], val[1], val[2]);
    if (grad) {
        wr_grid_priv_dtheta(g, T);
        for (size_t k = 0; k < n; k++)
            P[k] -= T[k];
        if (!all_finite(P, n))
            return wr_fail(WR_ENUMERIC, "%s: gradient is not finite", fn);
    }
    return WR_OK;
}

wr_status wr_gl_eval(wr_gl *gl, const double complex *psi, wr_gl_energy *e,
                     double complex *grad)
{
    static const char *fn = "wr_gl_eval";
    WR_TRY(wr_check_ptr(e, fn, "e"));
    WR_TRY(wr_check_ptr(gl, fn, "gl"));
    double w[3] = {gl->o.weight_m, gl->o.weight_psi, gl->o.weight_nonlin};
    double v[3];
    WR_TRY(eval_terms(gl, fn, psi, 7u, w, v, grad));
    e->u_m = v[0];
    e->u_psi = v[1];
    e->u_nonlin = v[2];
    e->total = w[0] * v[0] + w[1] * v[1] + w[2] * v[2];
    return WR_OK;
}

wr_status wr_gl_eval_term(wr_gl *gl, wr_gl_term term,
                          const double complex *psi, double *value,
                          double complex *grad)
{
    static const char *fn = "wr_gl_eval_term";
    WR_TRY(wr_check_ptr(value, fn, "value"));
    if ((int)term < 0 || (int)term > 2)
        return wr_fail(WR_EINVAL, "%s: term = %d is not one of WR_GL_TERM_M, "
                       "_PSI, _NONLIN", fn, (int)term);
    double w[3] = {1.0, 1.0, 1.0}, v[3];
    WR_TRY(eval_terms(gl, fn, psi, 1u << (int)term, w, v, grad));
    *value = v[(int)term];
    return WR_OK;
}

static double total_at(wr_gl *gl, const double complex *psi)
{
    wr_gl_energy e;
    if (wr_gl_eval(gl, psi, &e, NULL) != WR_OK)
        return NAN;
    return e.total;
}

wr_status wr_gl_gradcheck(wr_gl *gl, const double complex *psi,
                          size_t nsample, unsigned long seed,
                          double *max_rel_err)
{
    static const char *fn = "wr_gl_gradcheck";
    WR_TRY(wr_check_ptr(gl, fn, "gl"));
    WR_TRY(wr_check_ptr(psi, fn, "psi"));
    WR_TRY(wr_check_ptr(max_rel_err, fn, "max_rel_err"));
    if (nsample < 1)
        return wr_fail(WR_EINVAL, "%s: nsample must be >= 1", fn);
    size_t n = gl->g->nr * gl->g->ntheta;
    double complex *x = malloc(n * sizeof *x);
    double complex *grad = malloc(n * sizeof *grad);
    double *fd = malloc(nsample * sizeof *fd), *an = malloc(nsample * sizeof *an);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    wr_status s = WR_OK;
    if (!x || !grad || !fd || !an || !rng) {
        s = wr_fail(WR_ENOMEM, "%s: out of memory", fn);
        goto done;
    }
    gsl_rng_set(rng, seed);
    memcpy(x, psi, n * sizeof *x);
    wr_gl_energy e;
    if ((s = wr_gl_eval(gl, x, &e, grad)) != WR_OK)
        goto done;
    /* The energy is a quartic polynomial in (Re, Im) Psi except for the
     * exact U_m form, so the fourth-order stencil is exact up to round-off
     * for a fairly large step, which keeps the round-off small; the
     * rational exact U_m needs a smaller step. */
    double h = (gl->o.um_form == WR_GL_UM_EXACT ? 1e-3 : 1e-2) * gl->psi_scale;
    double fdmax = 0.0;
    for (size_t k = 0; k < nsample; k++) {
        size_t idx = (size_t)gsl_rng_uniform_int(rng, (unsigned long)(2 * n));
        double *comp = (double *)x + idx;
        double x0 = *comp, f[4];
        const double off[4] = {2.0, 1.0, -1.0, -2.0};
        for (int m = 0; m < 4; m++) {
            *comp = x0 + off[m] * h;
            f[m] = total_at(gl, x);
        }
        *comp = x0;
        fd[k] = (-f[0] + 8.0 * f[1] - 8.0 * f[2] + f[3]) / (12.0 * h);
        an[k] = ((const double *)grad)[idx];
        fdmax = fmax(fdmax, fabs(fd[k]));
    }
    double worst = 0.0;
    for (size_t k = 0; k < nsample; k++) {
        double den = fmax(fabs(fd[k]), 1e-3 * fdmax);
        double err = den > 0 ? fabs(an[k] - fd[k]) / den : fabs(an[k]);
        worst = fmax(worst, isfinite(err) ? err : INFINITY);
    }
    if (!isfinite(worst))
        s = wr_fail(WR_ENUMERIC, "%s: finite differences are not finite", fn);
    *max_rel_err = worst;
done:
    gsl_rng_free(rng);
    free(x);
    free(grad);
    free(fd);
    free(an);
    return s;
}
