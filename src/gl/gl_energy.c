/* Evaluation of the discrete Ginzburg-Landau energy of gl.h: the terms of
 * the table wr_gl_terms[] (gl_terms.c; U_m Eq. 10, U_psi Eq. 16, U_nonlin
 * Eq. 15 as its hoop and shear terms), each written once in its own file,
 * summed into the breakdown by slot, and the exact gradient.
 *
 * Gradient bookkeeping: every term is a sum of pointwise functions of
 * Psi_ij and (D Psi)_ij (plus radial differences in U_psi, and the
 * non-local hoop form's whole-field stage).  A term adds dE/dPsi into P
 * and dE/d(D Psi) into T (both as d/dRe + i d/dIm); at the end grad = P +
 * D^T T = P - D T (D is real and skew-symmetric, grid.h), one FFT pair
 * for all terms together.
 *
 * Evaluation by rings: D acts ring by ring, so the whole evaluation is one
 * pass over the rings; each ring does its own forward + backward FFT for
 * D Psi, the terms' ring stages in table order (reading the neighbouring
 * rings of Psi for the radial differences), and forward + backward for
 * D T, all in cache.  Memory traffic is one read of Psi (three rows at a
 * time) and one write of the gradient.
 *
 * Fused kernel: for the published forms (covariant U_m, ring-averaged
 * expanded hoop strain, any shear) with gradient, sweep_default does all
 * four terms of a ring in one hand-fused loop; wr_gl_priv_set_fused(gl, 0)
 * turns it off, and tests/c/test_gl.c checks it against the generic loop
 * to 1e-13. */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "gl_term.h"

static double ring_sum(const double *e, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += e[i];
    return s;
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

void wr_gl_priv_set_fused(wr_gl *gl, int on)
{
    if (gl)
        gl->fused = on != 0;
}

/* The fused kernel: the published forms' sweep (covariant U_m, expanded
 * ring-averaged hoop strain, U_psi, the shear term with coefficient 0 if
 * it is off) with gradient, in real arithmetic on the interleaved (re, im)
 * pairs: the same sums as the four terms' ring stages (term_um.c,
 * term_psi.c, term_hoop.c, term_shear.c) with the constant parts of P
 * folded, Psi = (pr, pi), D Psi = (dr, di):
 *   Z = D Psi - i q Psi,  l = Psi_{i+1} - Psi,  J = pr di - pi dr,
 *   T = gm Z + gth D Psi + a i Psi,  a = gsh J,
 *   P = i q gm Z + gdn (Psi - Psi_{i-1}) - gup l + hh Psi - a i D Psi,
 * hh = gh H 2 m_a^2 (ring constant).  The sums are OpenMP simd reductions
 * (reassociated in a fixed order for a given build and CPU path, the same
 * for any number of threads).  Built for x86-64-v3 (AVX2, FMA) next to the
 * baseline where the compiler supports function multi-versioning; the CPU
 * picks one at load time. */
typedef struct ring_sums {
    double em, erad, eth, shear;
} ring_sums;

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
    ring_sums r = {em, erad, eth, shear};
    return r;
}

/* The terms of the fused kernel, when it applies to gl (else NULL): with
 * gradient, every slot, covariant U_m, ring-averaged expanded hoop
 * strain, and no active term the kernel does not know. */
typedef struct fused_terms {
    const wr_gl_term_inst *um, *psi, *hoop, *shear;
} fused_terms;

static int fused_applies(const wr_gl *gl, unsigned mask, fused_terms *f)
{
    if (!gl->fused || mask != WR_GL_SLOTS_ALL ||
        gl->o.um_form != WR_GL_UM_COVARIANT ||
        gl->o.hoop != WR_GL_HOOP_RING ||
        gl->o.hoop_strain != WR_GL_HOOP_EXPANDED)
        return 0;
    memset(f, 0, sizeof *f);
    for (size_t t = 0; t < gl->nterm; t++) {
        const wr_gl_term_inst *ti = &gl->term[t];
        const wr_gl_term_desc *d = ti->d;
        if (d == &wr_gl_term_um)
            f->um = ti;
        else if (d == &wr_gl_term_psi)
            f->psi = ti;
        else if (d == &wr_gl_term_hoop)
            f->hoop = ti;
        else if (d == &wr_gl_term_shear)
            f->shear = ti;
        else if (ti->on)
            return 0;
    }
    return f->um && f->psi && f->hoop && f->shear;
}

/* Ring i by the fused kernel: the per-ring energies of the four terms in
 * their places (the shear coefficient is 0 without the term). */
static void ring_fused(wr_gl *gl, const fused_terms *f, const wr_gl_ring *c,
                       const double w[WR_GL_NSLOTS])
{
    const size_t i = c->i, nr = c->nr, nt = c->nt;
    const double cm = f->um->k[WR_GL_UM_CM * nr + i];
    const double qm = f->um->k[WR_GL_UM_QM * nr + i];
    const double cth = f->psi->k[WR_GL_PSI_CTH * nr + i];
    const double cup = i + 1 < nr ? f->psi->k[WR_GL_PSI_CRAD * nr + i] : 0.0;
    const double cdn = i > 0 ? f->psi->k[WR_GL_PSI_CRAD * nr + i - 1] : 0.0;
    const double ch = f->hoop->k[WR_GL_HOOP_CH * nr + i];
    const double kap = f->hoop->k[WR_GL_HOOP_KAP * nr + i];
    const double csh = f->shear->k[WR_GL_SHEAR_CSH * nr + i];
    const double ma = (double)gl->o.carrier;
    const double w0 = w[WR_GL_TERM_M], w1 = w[WR_GL_TERM_PSI],
                 w2 = w[WR_GL_TERM_NONLIN];
    wr_gl_ring ch_ring = *c;
    ch_ring.k = f->hoop->k;
    const double H = wr_gl_hoop_ring_residual(&ch_ring);
    const double gh = w2 * 2.0 * ch * kap * (1.0 / (double)nt);
    ring_sums r = sweep_default(nt, (const double *)c->p, (const double *)c->d,
                                (const double *)c->up, (const double *)c->dn,
                                (double *)c->P, (double *)c->T, qm,
                                2.0 * w0 * cm, 2.0 * w1 * cth, 2.0 * w1 * cup,
                                2.0 * w1 * cdn, gh * H * 2.0 * ma * ma,
                                w2 * 2.0 * csh);
    f->um->e[i] = cm * r.em;
    f->psi->e[i] = i + 1 < nr ? cup * r.erad : 0.0;
    f->psi->e[nr + i] = cth * r.eth;
    f->hoop->e[i] = ch * (H * H);
    if (f->shear->on)
        f->shear->e[i] = csh * r.shear;
}

/* Ring i: D Psi of the ring; the ring stages of the running terms (or the
 * fused kernel), P_ij = dE/dPsi_ij into grad and T_ij = dE/d(D Psi)_ij into
 * the scratch; then grad_i -= D T_i (D^T = -D).  Each term's energies of
 * ring i go to its per-ring parts. */
static void ring_kernel(wr_gl *gl, size_t i, const double complex *psi,
                        unsigned mask, const double w[WR_GL_NSLOTS],
                        const fused_terms *fz, double complex *grad)
{
    const wr_grid *g = gl->g;
    const size_t nt = g->ntheta, nr = g->nr;
    const double complex *p = psi + i * nt;
    double complex *d = gl->dpsi + i * gl->ld, *t = gl->tacc + i * gl->ld;
    if (fftw_alignment_of((double *)p) == gl->oop_align) {
        wr_gl_ring_dtheta_from(gl, p, d);
    } else {
        memcpy(d, p, nt * sizeof *d);
        wr_gl_ring_dtheta(gl, d);
    }
    wr_gl_ring c = {
        .gl = gl, .i = i, .nr = nr, .nt = nt, .p = p, .d = d,
        .up = i + 1 < nr ? psi + (i + 1) * nt : p, /* absent: difference 0 */
        .dn = i > 0 ? psi + (i - 1) * nt : p,
        .P = grad ? grad + i * nt : NULL, .T = grad ? t : NULL,
    };
    if (fz && grad) {
        ring_fused(gl, fz, &c, w);
    } else {
        if (grad) {
            memset(c.P, 0, nt * sizeof *c.P);
            memset(c.T, 0, nt * sizeof *c.T);
        }
        for (size_t k = 0; k < gl->nterm; k++) {
            const wr_gl_term_inst *ti = &gl->term[k];
            if (!ti->on || !(mask & WR_GL_SLOT_BIT(ti->d->slot)))
                continue;
            double e[WR_GL_MAX_PARTS];
            c.state = ti->state;
            c.k = ti->k;
            c.w = w[ti->d->slot];
            ti->d->ring(&c, e);
            for (size_t q = 0; q < ti->d->nparts; q++)
                ti->e[q * nr + i] = e[q];
        }
    }
    gl->gbad[i] = 0.0;
    if (grad) {
        wr_gl_ring_dtheta(gl, t);
        gl->gbad[i] = sub_check(2 * nt, (double *)c.P, (const double *)t);
    }
}

/* Slot s of the breakdown: part by part, ring by ring, the sum over the
 * slot's running terms of that ring's part added in ring order (so that
 * the result does not depend on the threads), then the whole-field
 * energies. */
static double slot_sum(const wr_gl *gl, unsigned mask, wr_gl_term s,
                       double field)
{
    const size_t nr = gl->g->nr;
    double v = 0.0;
    for (size_t q = 0; q < WR_GL_MAX_PARTS; q++)
        for (size_t i = 0; i < nr; i++) {
            int any = 0;
            double x = 0.0;
            for (size_t k = 0; k < gl->nterm; k++) {
                const wr_gl_term_inst *ti = &gl->term[k];
                if (ti->on && ti->d->slot == s && q < ti->d->nparts &&
                    (mask & WR_GL_SLOT_BIT(s))) {
                    x = any ? x + ti->e[q * nr + i] : ti->e[q * nr + i];
                    any = 1;
                }
            }
            if (any)
                v += x;
        }
    return v + field;
}

/* Shared driver: the slots selected by mask (WR_GL_SLOT_* bits), weights
 * w[slot].  Whole-field stages first, then one pass over the rings
 * (OpenMP over rings above WR_GL_OMP_MIN points); the per-ring energies
 * are summed afterwards in ring order. */
static wr_status eval_terms(wr_gl *gl, const char *fn,
                            const double complex *psi, unsigned mask,
                            const double w[WR_GL_NSLOTS],
                            double val[WR_GL_NSLOTS], double complex *grad)
{
    WR_TRY(wr_check_ptr(gl, fn, "gl"));
    WR_TRY(wr_check_ptr(psi, fn, "psi"));
    const wr_grid *g = gl->g;
    size_t n = g->nr * g->ntheta, nr = g->nr;
    double field[WR_GL_NSLOTS] = {0.0, 0.0, 0.0};
    for (size_t k = 0; k < gl->nterm; k++) {
        wr_gl_term_inst *ti = &gl->term[k];
        const wr_gl_term s = ti->d->slot;
        if (ti->on && ti->d->field && (mask & WR_GL_SLOT_BIT(s)))
            field[s] += ti->d->field(gl, ti->k, ti->state, psi, w[s],
                                     grad != NULL);
    }
    fused_terms fz;
    const fused_terms *fp = grad && fused_applies(gl, mask, &fz) ? &fz : NULL;
#pragma omp parallel for schedule(static) if (n >= WR_GL_OMP_MIN)
    for (long il = 0; il < (long)nr; il++)
        ring_kernel(gl, (size_t)il, psi, mask, w, fp, grad);
    for (int s = 0; s < WR_GL_NSLOTS; s++)
        val[s] = (mask & WR_GL_SLOT_BIT(s))
                     ? slot_sum(gl, mask, (wr_gl_term)s, field[s])
                     : 0.0;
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
    double w[WR_GL_NSLOTS], v[WR_GL_NSLOTS];
    wr_gl_slot_weights(&gl->o, w);
    WR_TRY(eval_terms(gl, fn, psi, WR_GL_SLOTS_ALL, w, v, grad));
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
    if ((int)term < 0 || (int)term >= WR_GL_NSLOTS)
        return wr_fail(WR_EINVAL, "%s: term = %d is not one of WR_GL_TERM_M, "
                       "_PSI, _NONLIN", fn, (int)term);
    double w[WR_GL_NSLOTS] = {1.0, 1.0, 1.0}, v[WR_GL_NSLOTS];
    WR_TRY(eval_terms(gl, fn, psi, WR_GL_SLOT_BIT(term), w, v, grad));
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
