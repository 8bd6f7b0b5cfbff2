/* The discrete Ginzburg-Landau energy terms U_m (Eq. 10), U_psi (Eq. 16)
 * and U_nonlin (Eq. 15) of gl.h, each written once: the same loop gives
 * the value and, when asked, its exact gradient.
 *
 * Gradient bookkeeping: every term is a sum of pointwise functions of
 * Psi_ij and (D Psi)_ij (plus radial differences in U_psi).  A term adds
 * dE/dPsi into P and dE/d(D Psi) into T (both as d/dRe + i d/dIm); at the
 * end grad = P + D^T T = P - D T (D is real and skew-symmetric, grid.h),
 * one FFT pair for all terms together.
 *
 * Fused evaluation: D acts ring by ring, so the whole evaluation is one
 * pass over the rings; each ring does its own forward + backward FFT for
 * D Psi, all terms in one sweep over its points (reading the neighbouring
 * rings of Psi for the radial differences), and forward + backward for
 * D T, all in cache.  Memory traffic is one read of Psi (three rows at a
 * time) and one write of the gradient.  Complex-gradient identities used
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

/* Function multi-versioning for the point loops: x86-64-v3 (AVX2, FMA)
 * next to the baseline where the compiler supports it; the CPU picks one
 * at load time (results are then the same for any thread count, and may
 * differ in the last bits between the two paths). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__linux__) && !defined(WR_NO_TARGET_CLONES)
#define WR_TARGET_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define WR_TARGET_CLONES
#endif

static double ring_sum(const double *e, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += e[i];
    return s;
}

/* Hoop strain S_ij (gl.h): m_a^2 rho (expanded) or |(D + i m_a) Psi|^2. */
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

/* In-place spectral d_theta of one ring in the scratch (row of ld values,
 * 64-byte aligned like the row the per-ring plans were made on). */
/* row *= i k / ntheta (k = the grid's wavenumbers, Nyquist 0), in real
 * arithmetic. */
WR_TARGET_CLONES
static void scale_ik(size_t nt, const double *restrict kn, double scale,
                     double *restrict row)
{
#pragma omp simd
    for (size_t j = 0; j < nt; j++) {
        double k = kn[j] * scale, re = row[2 * j], im = row[2 * j + 1];
        row[2 * j] = -k * im;
        row[2 * j + 1] = k * re;
    }
}

/* P -= t; returns sum of 0 * P, which is NaN exactly when some component
 * of P is not finite (the finiteness test, fused). */
WR_TARGET_CLONES
static double sub_check(size_t n2, double *restrict P,
                        const double *restrict t)
{
    double z = 0.0;
#pragma omp simd reduction(+ : z)
    for (size_t j = 0; j < n2; j++) {
        P[j] -= t[j];
        z += 0.0 * P[j];
    }
    return z;
}

static void ring_dtheta_from(const wr_gl *gl, const double complex *src,
                             double complex *row)
{
    const wr_grid *g = gl->g;
    size_t nt = g->ntheta;
    if (src == row)
        fftw_execute_dft(gl->rfwd, (fftw_complex *)row, (fftw_complex *)row);
    else /* FFTW does not write the input of an out-of-place 1-D plan */
        fftw_execute_dft(gl->rfwd_oop, (fftw_complex *)src,
                         (fftw_complex *)row);
    scale_ik(nt, g->kn, 1.0 / (double)nt, (double *)row);
    fftw_execute_dft(gl->rbwd, (fftw_complex *)row, (fftw_complex *)row);
}

static void ring_dtheta(const wr_gl *gl, double complex *row)
{
    ring_dtheta_from(gl, row, row);
}

/* Per-ring constants of the point sweep. */
typedef struct ring_ctx {
    const double complex *p, *d, *up, *dn; /* up/dn = p where absent    */
    double complex *P, *t;
    const double *hw; /* nonlocal hoop: per-point factor of grad S, or NULL */
    size_t nt;
    double w0, w1, w2, ma, eta2, cm, qm, cth, kap, phi2, ch, csh, cup, cdn;
    double H, fring;
} ring_ctx;

typedef struct ring_sums {
    double em, erad, eth, hoop, shear;
} ring_sums;

/* The sweep over the points of one ring.  Always inlined with constant
 * flags at the call sites below, so that the default options get a
 * branch-free loop the compiler can vectorise. */
static inline __attribute__((always_inline)) ring_sums
ring_points(const ring_ctx *c, const int do_m, const int exact_m,
            const int do_psi, const int do_nl, const int exact_h,
            const int ring_avg, const int grad)
{
    const double complex *p = c->p, *d = c->d, *up = c->up, *dn = c->dn;
    double complex *P = c->P, *t = c->t;
    const double ma = c->ma, cm = c->cm, qm = c->qm, kap = c->kap;
    const double gm = 2.0 * c->w0 * cm, gth = 2.0 * c->w1 * c->cth;
    const double gup = 2.0 * c->w1 * c->cup, gdn = 2.0 * c->w1 * c->cdn;
    const double gh = c->w2 * 2.0 * c->ch * kap * c->fring;
    const double gsh = c->w2 * 2.0 * c->csh;
    ring_sums r = {0.0, 0.0, 0.0, 0.0, 0.0};
    for (size_t j = 0; j < c->nt; j++) {
        const double complex pj = p[j], dj = d[j];
        double complex Pj = 0.0, Tj = 0.0;
        if (do_m) {
            if (!exact_m) {
                double complex Z = dj - qm * mul_i(pj);
                r.em += creal(Z) * creal(Z) + cimag(Z) * cimag(Z);
                if (grad) {
                    double complex G = gm * Z;
                    Tj += G;
                    Pj += qm * mul_i(G);
                }
            } else {
                double rho = creal(pj) * creal(pj) + cimag(pj) * cimag(pj);
                double J = im_conj_mul(pj, dj);
                double u = J - qm * rho, den = rho + c->eta2;
                r.em += u * u / den;
                if (grad) {
                    double a = gm * u / den;
                    double b = 0.5 * gm * u * u / (den * den);
                    Pj += a * (-mul_i(dj) - 2.0 * qm * pj) - 2.0 * b * pj;
                    Tj += a * mul_i(pj);
                }
            }
        }
        if (do_psi) {
            r.eth += creal(dj) * creal(dj) + cimag(dj) * cimag(dj);
            double complex dl = up[j] - pj;
            r.erad += creal(dl) * creal(dl) + cimag(dl) * cimag(dl);
            if (grad) {
                Pj += gdn * (pj - dn[j]) - gup * dl;
                Tj += gth * dj;
            }
        }
        if (do_nl) {
            double h = c->H;
            if (!ring_avg && !c->hw) {
                h = kap * hoop_s(exact_h, ma, pj, dj) - c->phi2;
                r.hoop += h * h;
            }
            double J = im_conj_mul(pj, dj);
            r.shear += J * J;
            if (grad) {
                /* ring: d/dS_ij of ch H^2 = 2 ch H kap / nt;
                 * pointwise: d/dS_ij of ch h^2 = 2 ch h kap;
                 * nonlocal: w2 kap dE/dW_ij (gl_nonlocal.c). */
                hoop_grad(exact_h, ma, c->hw ? c->hw[j] : gh * h, pj, dj, &Pj,
                          &Tj);
                double a = gsh * J;
                Pj -= a * mul_i(dj);
                Tj += a * mul_i(pj);
            }
        }
        if (grad) {
            P[j] = Pj;
            t[j] = Tj;
        }
    }
    return r;
}

/* The sweep of the default options (covariant U_m, expanded ring-averaged
 * hoop strain, all three terms) with gradient, in real arithmetic on the
 * interleaved (re, im) pairs: the same sums as ring_points with the
 * constant parts of P folded, Psi = (pr, pi), D Psi = (dr, di):
 *   Z = D Psi - i q Psi,  l = Psi_{i+1} - Psi,  J = pr di - pi dr,
 *   T = gm Z + gth D Psi + a i Psi,  a = gsh J,
 *   P = i q gm Z + gdn (Psi - Psi_{i-1}) - gup l + hh Psi - a i D Psi,
 * hh = gh H 2 m_a^2 (ring constant).  The sums are OpenMP simd reductions
 * (reassociated in a fixed order for a given build and CPU path, the same
 * for any number of threads).  Built for x86-64-v3 (AVX2, FMA) next to the
 * baseline where the compiler supports function multi-versioning; the CPU
 * picks one at load time. */

WR_TARGET_CLONES
static ring_sums sweep_default(size_t nt, const double *restrict p,
                               const double *restrict d,
                               const double *restrict up,
                               const double *restrict dn,
                               double *restrict P, double *restrict t,
                               double qm, double gm, double gth, double gup,
                               double gdn, double hh, double gsh)
{
    double em = 0.0, erad = 0.0, eth = 0.0, shear = 0.0;
    const double qgm = qm * gm, c1 = gdn + gup + hh;
#pragma omp simd reduction(+ : em, erad, eth, shear)
    for (size_t j = 0; j < nt; j++) {
        double pr = p[2 * j], pim = p[2 * j + 1];
        double dr = d[2 * j], di = d[2 * j + 1];
        double zr = dr + qm * pim, zi = di - qm * pr;
        double lr = up[2 * j] - pr, li = up[2 * j + 1] - pim;
        double J = pr * di - pim * dr;
        em += zr * zr + zi * zi;
        eth += dr * dr + di * di;
        erad += lr * lr + li * li;
        shear += J * J;
        double a = gsh * J;
        t[2 * j] = gm * zr + gth * dr - a * pim;
        t[2 * j + 1] = gm * zi + gth * di + a * pr;
        P[2 * j] = c1 * pr - gdn * dn[2 * j] - gup * up[2 * j] - qgm * zi +
                   a * di;
        P[2 * j + 1] = c1 * pim - gdn * dn[2 * j + 1] - gup * up[2 * j + 1] +
                       qgm * zr - a * dr;
    }
    ring_sums r = {em, erad, eth, 0.0, shear};
    return r;
}

/* Every selected term on ring i in one pass over the ring, with the ring's
 * own FFTs in cache: D Psi of the ring; the pointwise terms and the radial
 * differences to rings i-1 and i+1 (the energy of interval [i, i+1] is
 * ring i's); P_ij = dE/dPsi_ij into grad and T_ij = dE/d(D Psi)_ij into the
 * scratch; then grad_i -= D T_i (D^T = -D).  Ring i's energies go to
 * ering (U_m), e_rad (interval i), e_th (azimuthal U_psi), e_nl. */
static void ring_kernel(const wr_gl *gl, size_t i, const double complex *psi,
                        unsigned mask, const double w[3],
                        double complex *grad)
{
    const wr_grid *g = gl->g;
    const size_t nt = g->ntheta, nr = g->nr;
    const double complex *p = psi + i * nt;
    double complex *d = gl->dpsi + i * gl->ld, *t = gl->tacc + i * gl->ld;
    if (fftw_alignment_of((double *)p) == gl->oop_align) {
        ring_dtheta_from(gl, p, d);
    } else {
        memcpy(d, p, nt * sizeof *d);
        ring_dtheta(gl, d);
    }
    const int do_m = mask & 1u, do_psi = (mask >> 1) & 1u,
              do_nl = (mask >> 2) & 1u;
    const int exact_m = gl->o.um_form == WR_GL_UM_EXACT;
    const int exact_h = gl->o.hoop_strain == WR_GL_HOOP_EXACT;
    const int ring_avg = gl->o.hoop == WR_GL_HOOP_RING;
    ring_ctx c;
    c.p = p;
    c.d = d;
    c.up = i + 1 < nr ? psi + (i + 1) * nt : p; /* absent: difference 0 */
    c.dn = i > 0 ? psi + (i - 1) * nt : p;
    c.P = grad ? grad + i * nt : NULL;
    c.t = t;
    c.hw = (do_nl && gl->nl) ? gl->nl_node + i * nt : NULL;
    c.nt = nt;
    c.w0 = w[0];
    c.w1 = w[1];
    c.w2 = w[2];
    c.ma = (double)gl->o.carrier;
    c.eta2 = gl->eta2;
    c.cm = gl->c_m[i];
    c.qm = gl->q_m[i];
    c.cth = gl->c_th[i];
    c.kap = gl->kap[i];
    c.phi2 = gl->phi2[i];
    c.ch = gl->c_hoop[i];
    c.csh = gl->c_sh[i];
    c.cup = (do_psi && i + 1 < nr) ? gl->c_rad[i] : 0.0;
    c.cdn = (do_psi && i > 0) ? gl->c_rad[i - 1] : 0.0;
    c.H = 0.0;
    c.fring = ring_avg ? 1.0 / (double)nt : 1.0;
    double hoop_ring = 0.0;
    if (do_nl && ring_avg) {
        double sum = 0.0;
        if (!exact_h) {
            const double *pp = (const double *)p;
#pragma omp simd reduction(+ : sum)
            for (size_t j = 0; j < 2 * nt; j++)
                sum += pp[j] * pp[j];
            sum *= c.ma * c.ma;
        } else {
            for (size_t j = 0; j < nt; j++)
                sum += hoop_s(exact_h, c.ma, p[j], d[j]);
        }
        c.H = c.kap * sum / (double)nt - c.phi2;
        hoop_ring = c.H * c.H;
    }
    ring_sums r;
    const int dflt = mask == 7u && !exact_m && !exact_h && ring_avg;
    if (dflt && grad) {
        const double gh = c.w2 * 2.0 * c.ch * c.kap * c.fring;
        r = sweep_default(nt, (const double *)p, (const double *)d,
                          (const double *)c.up, (const double *)c.dn,
                          (double *)c.P, (double *)t, c.qm,
                          2.0 * c.w0 * c.cm, 2.0 * c.w1 * c.cth,
                          2.0 * c.w1 * c.cup, 2.0 * c.w1 * c.cdn,
                          gh * c.H * 2.0 * c.ma * c.ma, c.w2 * 2.0 * c.csh);
    }
    else if (dflt)
        r = ring_points(&c, 1, 0, 1, 1, 0, 1, 0);
    else if (grad)
        r = ring_points(&c, do_m, exact_m, do_psi, do_nl, exact_h, ring_avg, 1);
    else
        r = ring_points(&c, do_m, exact_m, do_psi, do_nl, exact_h, ring_avg, 0);
    gl->ering[i] = c.cm * r.em;
    gl->e_rad[i] = c.cup * r.erad;
    gl->e_th[i] = c.cth * r.eth;
    gl->e_nl[i] = c.ch * (ring_avg ? hoop_ring : r.hoop) + c.csh * r.shear;
    gl->gbad[i] = 0.0;
    if (grad) {
        ring_dtheta(gl, t);
        gl->gbad[i] = sub_check(2 * nt, (double *)c.P, (const double *)t);
    }
}


/* Node values W_ij = kap_i S_ij - Phi_i^2 of ring i into gl->nl_node, the
 * input of the nonlocal hoop term (D Psi into the ring's scratch row for
 * the exact hoop strain; ring_kernel computes it again). */
static void nonlocal_nodes(wr_gl *gl, size_t i, const double complex *psi)
{
    const size_t nt = gl->g->ntheta;
    const double complex *p = psi + i * nt;
    const int exact_h = gl->o.hoop_strain == WR_GL_HOOP_EXACT;
    const double ma = (double)gl->o.carrier, kap = gl->kap[i], ph = gl->phi2[i];
    double complex *d = gl->dpsi + i * gl->ld;
    if (exact_h) {
        memcpy(d, p, nt * sizeof *d);
        ring_dtheta(gl, d);
    }
    double *o = gl->nl_node + i * nt;
    for (size_t j = 0; j < nt; j++)
        o[j] = kap * hoop_s(exact_h, ma, p[j], exact_h ? d[j] : 0.0) - ph;
}

/* Shared driver: terms selected by mask (bit t), weights w[t].  One fused
 * pass over the rings (OpenMP over rings above WR_GL_OMP_MIN points); the
 * per-ring energies are summed afterwards in ring order. */
static wr_status eval_terms(wr_gl *gl, const char *fn,
                            const double complex *psi, unsigned mask,
                            const double w[3], double val[3],
                            double complex *grad)
{
    WR_TRY(wr_check_ptr(gl, fn, "gl"));
    WR_TRY(wr_check_ptr(psi, fn, "psi"));
    const wr_grid *g = gl->g;
    size_t n = g->nr * g->ntheta, nr = g->nr;
    double e_hoop = 0.0;
    if ((mask & 4u) && gl->nl) {
#pragma omp parallel for schedule(static) if (n >= WR_GL_OMP_MIN)
        for (long il = 0; il < (long)nr; il++)
            nonlocal_nodes(gl, (size_t)il, psi);
        e_hoop = wr_gl_nonlocal_eval(gl, w[2], grad != NULL);
    }
#pragma omp parallel for schedule(static) if (n >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)nr; il++)
        ring_kernel(gl, (size_t)il, psi, mask, w, grad);
    val[0] = (mask & 1u) ? ring_sum(gl->ering, nr) : 0.0;
    val[1] = 0.0;
    if (mask & 2u) {
        val[1] = ring_sum(gl->e_rad, nr - 1);
        for (size_t i = 0; i < nr; i++) /* continue the sum in ring order */
            val[1] += gl->e_th[i];
    }
    val[2] = (mask & 4u) ? ring_sum(gl->e_nl, nr) + e_hoop : 0.0;
    if (!isfinite(val[0]) || !isfinite(val[1]) || !isfinite(val[2]))
        return wr_fail(WR_ENUMERIC, "%s: energy is not finite (U_m = %g, "
                       "U_psi = %g, U_nonlin = %g); is psi finite?", fn,
                       val[0], val[1], val[2]);
    if (grad && !isfinite(ring_sum(gl->gbad, nr)))
        return wr_fail(WR_ENUMERIC, "%s: gradient is not finite", fn);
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
