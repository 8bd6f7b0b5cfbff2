/* Discrete Foppl-von Karman energy of the annulus and its exact gradient
 * (docs/theory.md Sec. 6; strains of Sec. 3, inconsistency 4, with the
 * -u_theta/r term; formulas in include/wrinkle/relax.h).
 *
 * Stretching lives on radial cells (midpoint rule, linear interpolation
 * between the two nodes), bending (Kirchhoff or Laplacian form, relax.h)
 * and substrate on nodes.  The strain of a
 * cell point is computed once by cell_strain(); the energy and its
 * cotangents (derivatives of the cell energy with respect to the cell
 * quantities) come from the same numbers, and the node gradient is
 * assembled as the exact transpose: averages -> half of the cotangent to
 * each node, differences -> +-1/h, D -> -D, D2 -> D2 (relax_fft.c). */
#include <string.h>

#include "relax_state.h"

enum { G_URM, G_DUR, G_URR, G_UTM, G_DUT, G_UTR, G_ZR, G_DZ, G_N };

/* Midpoint quantities of one cell point. */
typedef struct cell_pt {
    double r, urm, utm, durm, dutm, dzm, urr, utr, zr;
    double err, ett, ert;
} cell_pt;

static void cell_strain(cell_pt *c)
{
    c->err = c->urr + 0.5 * c->zr * c->zr;
    c->ett = (c->dutm + c->urm) / c->r + 0.5 * c->dzm * c->dzm / (c->r * c->r);
    c->ert = 0.5 * (c->durm / c->r + c->utr - c->utm / c->r +
                    c->zr * c->dzm / c->r);
}

static void cell_load(const wr_relax *rx, const double *x, size_t c, size_t j,
                      cell_pt *q)
{
    const size_t n = rx->n, a = c * rx->nt + j, b = a + rx->nt;
    const double *ur = x, *ut = x + n, *z = x + 2 * n;
    const double h = rx->h[c];
    q->r = rx->rm[c];
    q->urm = 0.5 * (ur[a] + ur[b]);
    q->utm = 0.5 * (ut[a] + ut[b]);
    q->durm = 0.5 * (rx->dur[a] + rx->dur[b]);
    q->dutm = 0.5 * (rx->dut[a] + rx->dut[b]);
    q->dzm = 0.5 * (rx->dz[a] + rx->dz[b]);
    q->urr = (ur[b] - ur[a]) / h;
    q->utr = (ut[b] - ut[a]) / h;
    q->zr = (z[b] - z[a]) / h;
    cell_strain(q);
}

/* Stretching energy of cell c; cotangents into rx->cc if grad. */
static double cell_energy(wr_relax *rx, const double *x, size_t c, int grad)
{
    const double nu = rx->p.nu, C = rx->p.stretch / (1.0 - nu * nu);
    const double w = rx->rm[c] * rx->h[c] * rx->dth;
    const size_t nc = (rx->nr - 1) * rx->nt;
    double e = 0.0;
    for (size_t j = 0; j < rx->nt; j++) {
        cell_pt q;
        cell_load(rx, x, c, j, &q);
        e += 0.5 * C * (q.err * q.err + q.ett * q.ett + 2.0 * nu * q.err * q.ett +
                        2.0 * (1.0 - nu) * q.ert * q.ert);
        if (!grad)
            continue;
        const double nrr = w * C * (q.err + nu * q.ett);
        const double ntt = w * C * (q.ett + nu * q.err);
        const double nrt = w * C * (1.0 - nu) * q.ert; /* (1/2) * 2C(1-nu) e_rt */
        double *g = rx->cc + c * rx->nt + j;
        g[G_URM * nc] = ntt / q.r;
        g[G_DUR * nc] = nrt / q.r;
        g[G_URR * nc] = nrr;
        g[G_UTM * nc] = -nrt / q.r;
        g[G_DUT * nc] = ntt / q.r;
        g[G_UTR * nc] = nrt;
        g[G_ZR * nc] = nrr * q.zr + nrt * q.dzm / q.r;
        g[G_DZ * nc] = ntt * q.dzm / (q.r * q.r) + nrt * q.zr / q.r;
    }
    return e * w;
}

/* Bending and substrate energy of ring i; bending cotangents into rx->lam
 * (and rx->lamk for the Kirchhoff form).
 * lap zeta at node i is sum_s lc[3i+s] zeta_{base(i)+s} + D2 zeta / r_i^2
 * (relax_state.c: conservative three-point form inside, one-sided
 * three-point form at the two edge nodes, whose half cells are kept).
 * Kirchhoff: H_rr = sum_s lrr[3i+s] zeta_{base+s}, H_tt = lap - H_rr,
 * H_rt = sum_s (lc - lrr)[3i+s] (D zeta)_{base+s} - (D zeta)_i / r_i^2, and
 * the density (B/2) [lap^2 - 2 (1 - nu) (H_rr H_tt - H_rt^2)]. */
static void node_energy(wr_relax *rx, const double *x, size_t i, double *eb,
                        double *es)
{
    const size_t nt = rx->nt, n = rx->n, b0 = wr_relax_lbase(rx, i);
    const double *z = x + 2 * n + i * nt, *d2 = rx->d2z + i * nt;
    const double wd = rx->wn[i] * rx->dth, B = rx->p.eps, K = rx->p.bo;
    const double ri2 = rx->r[i] * rx->r[i], *c = rx->lc + 3 * i;
    double *lam = rx->lam + i * nt;
    double sb = 0.0, ss = 0.0;
    /* stencil rings as pointers (z[j - nt] would wrap the size_t index) */
    const double *z0 = x + 2 * n + b0 * nt;
    const double *z1 = z0 + nt, *z2 = z1 + nt;
    if (rx->o.bending == WR_RELAX_BENDING_LAPLACIAN) {
        for (size_t j = 0; j < nt; j++) {
            ss += z[j] * z[j];
            double lap = c[0] * z0[j] + c[1] * z1[j] + c[2] * z2[j] + d2[j] / ri2;
            sb += lap * lap;
            lam[j] = B * wd * lap;
        }
    } else {
        const double *a = rx->lrr + 3 * i, om = 1.0 - rx->p.nu;
        const double g0 = c[0] - a[0], g1 = c[1] - a[1], g2 = c[2] - a[2];
        const double *t0 = rx->dz + b0 * nt, *t1 = t0 + nt, *t2 = t1 + nt;
        const double *ti = rx->dz + i * nt;
        double *la = rx->lamk + i * nt, *lt = rx->lamk + n + i * nt;
        for (size_t j = 0; j < nt; j++) {
            ss += z[j] * z[j];
            double lap = c[0] * z0[j] + c[1] * z1[j] + c[2] * z2[j] + d2[j] / ri2;
            double hrr = a[0] * z0[j] + a[1] * z1[j] + a[2] * z2[j];
            double hrt = g0 * t0[j] + g1 * t1[j] + g2 * t2[j] - ti[j] / ri2;
            sb += lap * lap - 2.0 * om * (hrr * (lap - hrr) - hrt * hrt);
            lam[j] = B * wd * (lap - om * hrr);
            la[j] = B * wd * om * (2.0 * hrr - lap);
            lt[j] = 2.0 * B * wd * om * hrt;
        }
    }
    *eb = 0.5 * B * wd * sb;
    *es = 0.5 * K * wd * ss;
}

/* Gradient of ring i, from the cell cotangents of cells i-1 and i. */
static void node_gradient(wr_relax *rx, const double *x, size_t i, double *g)
{
    const size_t nt = rx->nt, n = rx->n, nc = (rx->nr - 1) * nt;
    const int lo = i > 0, hi = i + 1 < rx->nr;
    const double *cl = rx->cc + (i - (size_t)lo) * nt, *ch = rx->cc + i * nt;
    const double ihl = lo ? 1.0 / rx->h[i - 1] : 0.0;
    const double ihh = hi ? 1.0 / rx->h[i] : 0.0;
    const double fl = lo ? 1.0 : 0.0, fh = hi ? 1.0 : 0.0;
    double *p = rx->pn + i * nt, *q = rx->qz + i * nt;
    double *gur = g + i * nt, *gut = g + n + i * nt, *gz = g + 2 * n + i * nt;
    const double *z = x + 2 * n + i * nt, *lam = rx->lam + i * nt;
    const double kw = rx->p.bo * rx->wn[i] * rx->dth, ri2 = rx->r[i] * rx->r[i];
#define CL(k) (fl * cl[(k) * nc + j])
#define CH(k) (fh * ch[(k) * nc + j])
    for (size_t j = 0; j < nt; j++) {
        gur[j] = 0.5 * (CL(G_URM) + CH(G_URM)) + ihl * CL(G_URR) - ihh * CH(G_URR);
        p[j] = 0.5 * (CL(G_DUR) + CH(G_DUR));
    }
    wr_fvk_ring_adjoint(rx, i, p, NULL, gur);
    for (size_t j = 0; j < nt; j++) {
        gut[j] = 0.5 * (CL(G_UTM) + CH(G_UTM)) + ihl * CL(G_UTR) - ihh * CH(G_UTR);
        p[j] = 0.5 * (CL(G_DUT) + CH(G_DUT));
    }
    wr_fvk_ring_adjoint(rx, i, p, NULL, gut);
    /* transpose of the radial stencils: the rings i' whose stencil holds
     * ring i (|i' - i| <= 2), each with its coefficients */
    const double *lr[5], *ar[5], *tr[5];
    double lw[5], aw[5];
    int nl = 0;
    for (size_t ip = i >= 2 ? i - 2 : 0; ip <= i + 2 && ip < rx->nr; ip++) {
        size_t b0 = wr_relax_lbase(rx, ip);
        if (i >= b0 && i < b0 + 3) {
            lr[nl] = rx->lam + ip * nt;
            ar[nl] = rx->lamk + ip * nt;
            tr[nl] = rx->lamk + n + ip * nt;
            aw[nl] = rx->lrr[3 * ip + (i - b0)];
            lw[nl++] = rx->lc[3 * ip + (i - b0)];
        }
    }
    if (rx->o.bending == WR_RELAX_BENDING_LAPLACIAN) {
        for (size_t j = 0; j < nt; j++) {
            double b = 0.0;
            for (int t = 0; t < nl; t++)
                b += lw[t] * lr[t][j];
            gz[j] = ihl * CL(G_ZR) - ihh * CH(G_ZR) + b + kw * z[j];
            p[j] = 0.5 * (CL(G_DZ) + CH(G_DZ));
            q[j] = lam[j] / ri2;
        }
    } else {
        /* H_rr through lrr; H_rt through (lc - lrr) on D zeta and -D zeta /
         * r^2: both into the cotangent of D zeta (adjoint -D below) */
        const double *lti = rx->lamk + n + i * nt;
        for (size_t j = 0; j < nt; j++) {
            double b = 0.0, d = 0.0;
            for (int t = 0; t < nl; t++) {
                b += lw[t] * lr[t][j] + aw[t] * ar[t][j];
                d += (lw[t] - aw[t]) * tr[t][j];
            }
            gz[j] = ihl * CL(G_ZR) - ihh * CH(G_ZR) + b + kw * z[j];
            p[j] = 0.5 * (CL(G_DZ) + CH(G_DZ)) + d - lti[j] / ri2;
            q[j] = lam[j] / ri2;
        }
    }
#undef CL
#undef CH
    wr_fvk_ring_adjoint(rx, i, p, q, gz);
}

void wr_fvk_energy(wr_relax *rx, const double *x, wr_relax_energy *e,
                   double *grad)
{
    const size_t nr = rx->nr, nt = rx->nt, n = rx->n;
    const long nrl = (long)nr;
    const int g = grad != NULL;
    /* One parallel region, three ring loops (each needs its neighbours'
     * results of the one before): two barriers instead of three forks and
     * joins, which matter with passive waiting. */
#pragma omp parallel if (rx->n >= WR_RELAX_OMP_MIN)
    {
#pragma omp for schedule(dynamic, 4)
        for (long il = 0; il < nrl; il++) {
            size_t i = (size_t)il;
            wr_fvk_ring_deriv(rx, i, x + i * nt, rx->dur + i * nt, NULL);
            wr_fvk_ring_deriv(rx, i, x + n + i * nt, rx->dut + i * nt, NULL);
            wr_fvk_ring_deriv(rx, i, x + 2 * n + i * nt, rx->dz + i * nt,
                              rx->d2z + i * nt);
        }
#pragma omp for schedule(dynamic, 4)
        for (long il = 0; il < nrl; il++) {
            size_t i = (size_t)il;
            double *re = rx->ring_e + 4 * i;
            re[0] = i + 1 < nr ? cell_energy(rx, x, i, g) : 0.0;
            node_energy(rx, x, i, &re[1], &re[2]);
        }
        if (g) {
#pragma omp for schedule(dynamic, 4)
            for (long il = 0; il < nrl; il++)
                node_gradient(rx, x, (size_t)il, grad);
        }
    }
    /* Dead loads: gamma_in R_in = 1 at r = 1, gamma_out R_out = R_out/tau. */
    const double fo = rx->r[nr - 1] / rx->p.tau;
    double s0 = 0.0, s1 = 0.0;
    for (size_t j = 0; j < nt; j++) {
        s0 += x[j];
        s1 += x[(nr - 1) * nt + j];
        if (g) {
            grad[j] += rx->dth;
            grad[(nr - 1) * nt + j] -= fo * rx->dth;
        }
    }
    memset(e, 0, sizeof *e);
    for (size_t i = 0; i < nr; i++) {
        e->stretch += rx->ring_e[4 * i];
        e->bend += rx->ring_e[4 * i + 1];
        e->substrate += rx->ring_e[4 * i + 2];
    }
    e->boundary = rx->dth * (s0 - fo * s1);
    e->total = e->stretch + e->bend + e->substrate + e->boundary;
}

/* Per (field, ring) maxima combined by max, which is exact and
 * order-independent (no block maximum is NaN: the comparison skips NaN), so
 * the result does not depend on the thread count. */
double wr_fvk_force_inf(const wr_relax *rx, const double *f)
{
    const long nb = (long)(3 * rx->nr);
    double m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m) \
    if (rx->n >= WR_RELAX_OMP_MIN)
    for (long bl = 0; bl < nb; bl++) {
        const size_t k = (size_t)bl / rx->nr, i = (size_t)bl % rx->nr;
        const double *a = f + k * rx->n + i * rx->nt;
        double s = 0.0;
        for (size_t j = 0; j < rx->nt; j++) {
            double t = fabs(a[j]);
            s = t > s ? t : s;
        }
        s /= rx->wn[i] * rx->dth;
        m = s > m ? s : m;
    }
    return m;
}

void wr_fvk_stresses(wr_relax *rx, const double *x, double *srr, double *stt)
{
    const size_t nr = rx->nr, nt = rx->nt, n = rx->n;
    const double nu = rx->p.nu, C = rx->p.stretch / (1.0 - nu * nu);
    const long nrl = (long)nr;
#pragma omp parallel for schedule(dynamic, 4) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long il = 0; il < nrl; il++) {
        size_t i = (size_t)il;
        wr_fvk_ring_deriv(rx, i, x + i * nt, rx->dur + i * nt, NULL);
        wr_fvk_ring_deriv(rx, i, x + n + i * nt, rx->dut + i * nt, NULL);
        wr_fvk_ring_deriv(rx, i, x + 2 * n + i * nt, rx->dz + i * nt, NULL);
    }
    /* each cell's sums in theta order, whatever thread does the cell */
#pragma omp parallel for schedule(dynamic, 4) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long cl = 0; cl < nrl - 1; cl++) {
        const size_t c = (size_t)cl;
        double a = 0.0, b = 0.0;
        for (size_t j = 0; j < nt; j++) {
            cell_pt q;
            cell_load(rx, x, c, j, &q);
            a += C * (q.err + nu * q.ett);
            b += C * (q.ett + nu * q.err);
        }
        srr[c] = a / (double)nt;
        stt[c] = b / (double)nt;
    }
}
