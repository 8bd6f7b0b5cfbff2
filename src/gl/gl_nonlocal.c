/* The in-plane response behind the non-local form of the hoop term
 * (term_hoop.c; gl.h, WR_GL_HOOP_NONLOCAL): the
 * relaxed in-plane response of the whole sheet to the hoop eigenstrain
 * W = S / (4 r^2) - Phi^2 that the wrinkle amplitude imposes
 * (src/relax/inplane.h has the in-plane energy and its elimination; issue of the
 * quadratic response, docs/gl.md).
 *
 * The sheet's radii: uniform cells of the grid's first spacing from 1 to
 * r_0 (if r_0 > 1), the grid's radii, then cells growing by 1.15 from the
 * last spacing out to r_out (the last one absorbs the remainder); an
 * unbounded sheet (r_out = inf) is cut at 1000 times the last grid radius,
 * where the in-plane field of the zone has decayed (the axisymmetric part
 * as 1/r: a relative change of the energy of order (r_{nr-1}/R)^2 =
 * 1e-6).  W is set
 * on the grid's cells as the mean of the two node values and is 0 on the
 * other cells; dE/dW_node is half the gradient of each adjacent grid cell
 * (the exact transpose).  term_hoop.c computes the node values W_ij and
 * adds weight * kap_i * dE/dW_ij * grad S_ij to the gradient. */
#include <stdlib.h>
#include <string.h>

#include "gl_private.h"
#include "inplane.h"

#define NL_GROWTH 1.15
#define NL_FAR 1000.0 /* r_out = inf: the sheet ends at NL_FAR r_{nr-1} */

struct wr_gl_nonlocal {
    const wr_grid *g;
    struct wr_inplane *ip; /* the sheet, whose cell off + c is the grid's c */
    size_t off, nc;
    double *w, *gw; /* cell hoop eigenstrain and its gradient [nc][ntheta] */
    double *node;   /* node values, then coefficients [nr][ntheta]        */
};

void wr_gl_nonlocal_destroy(wr_gl_nonlocal *nl)
{
    if (!nl)
        return;
    wr_inplane_destroy(nl->ip);
    free(nl->w);
    free(nl->gw);
    free(nl->node);
    free(nl);
}

double *wr_gl_nonlocal_nodes(wr_gl_nonlocal *nl) { return nl->node; }

void wr_gl_nonlocal_cells(const wr_gl_nonlocal *nl, size_t *off, size_t *nc)
{
    *off = nl->off;
    *nc = nl->nc;
}

/* The sheet's radii (see the top of the file) into rad (may be NULL: count
 * only); returns their number, *nin the cells added inside r_0. */
static size_t sheet_radii(const wr_grid *g, double r_out, size_t *nin,
                          double *rad)
{
    const size_t nr = g->nr;
    const double r0 = g->r[0], r1 = g->r[nr - 1], h0 = g->h[0];
    const size_t ni = r0 > 1.0 + 1e-9 * h0 ? (size_t)ceil((r0 - 1.0) / h0 - 1e-9)
                                           : 0;
    for (size_t k = 0; rad && k < ni; k++)
        rad[k] = 1.0 + (r0 - 1.0) * (double)k / (double)ni;
    if (rad)
        memcpy(rad + ni, g->r, nr * sizeof *rad);
    size_t k = ni + nr;
    for (double r = r1, h = g->h[nr - 2]; r_out - r > 1e-9 * h; k++) {
        h *= NL_GROWTH;
        r = (r_out - (r + h) < 0.5 * h) ? r_out : r + h;
        if (rad)
            rad[k] = r;
    }
    *nin = ni;
    return k;
}

size_t wr_gl_nonlocal_bytes(const wr_grid *g, double r_out)
{
    if (g->nr < 2 || !(r_out >= g->r[g->nr - 1]))
        return 0;
    if (isinf(r_out))
        r_out = NL_FAR * g->r[g->nr - 1];
    size_t nin;
    const size_t nn = sheet_radii(g, r_out, &nin, NULL), nt = g->ntheta;
    size_t d = wr_bytes_add(wr_bytes(2 * (nn - 1), nt), wr_bytes(g->nr, nt));
    return wr_bytes_add(wr_bytes_add(wr_inplane_bytes(nn, nt),
                                     sizeof(wr_gl_nonlocal)),
                        wr_bytes(d, sizeof(double)));
}

wr_status wr_gl_nonlocal_create(const wr_grid *g, double Y, double nu,
                                double r_out, wr_gl_nonlocal **out)
{
    static const char *f = "wr_gl_create";
    *out = NULL;
    const size_t nr = g->nr, nt = g->ntheta;
    if (nr < 2)
        return wr_fail(WR_EINVAL, "%s: hoop nonlocal needs >= 2 radii", f);
    const double r0 = g->r[0], r1 = g->r[nr - 1];
    if (r_out == 0.0) /* a background filled before the fields existed */
        return wr_fail(WR_EINVAL, "%s: hoop nonlocal (the default) needs the "
                       "sheet's Poisson ratio and outer radius: set "
                       "wr_gl_background.nu and .r_out (r_out may be "
                       "INFINITY), or choose another hoop form", f);
    if (!(r_out >= r1 * (1.0 - 1e-12)))
        return wr_fail(WR_EDOMAIN, "%s: hoop nonlocal: the sheet's outer "
                       "radius r_out = %g must be >= the last grid radius %g",
                       f, r_out, r1);
    if (isinf(r_out)) /* an unbounded sheet, cut far out (gl.h) */
        r_out = NL_FAR * r1;
    if (!(isfinite(nu) && nu > -1.0 && nu < 0.5))
        return wr_fail(WR_EINVAL, "%s: hoop nonlocal: background nu = %g must "
                       "be in (-1, 0.5)", f, nu);
    if (r0 < 1.0 - 1e-12)
        return wr_fail(WR_EDOMAIN, "%s: hoop nonlocal: the grid starts at r = "
                       "%g, inside the hole (R_in = 1)", f, r0);
    size_t nin;
    const size_t nn = sheet_radii(g, r_out, &nin, NULL);
    double *rad = malloc(nn * sizeof *rad);
    if (!rad)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    sheet_radii(g, r_out, &nin, rad);
    wr_gl_nonlocal *nl = calloc(1, sizeof *nl);
    if (!nl) {
        free(rad);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    nl->g = g;
    wr_status s = wr_inplane_create(rad, nn, nt, g->sector, Y, nu, &nl->ip);
    free(rad);
    if (s != WR_OK) {
        wr_gl_nonlocal_destroy(nl);
        return s;
    }
    nl->off = nin;
    nl->nc = nn - 1;
    nl->w = calloc(nl->nc * nt, sizeof(double));
    nl->gw = calloc(nl->nc * nt, sizeof(double));
    nl->node = calloc(nr * nt, sizeof(double));
    if (!nl->w || !nl->gw || !nl->node) {
        wr_gl_nonlocal_destroy(nl);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    *out = nl;
    return WR_OK;
}

double wr_gl_nonlocal_eval(wr_gl_nonlocal *nl, const double *kap,
                           double weight, int grad)
{
    const wr_grid *g = nl->g;
    const size_t nr = g->nr, nt = g->ntheta, off = nl->off;
    double *node = nl->node, *w = nl->w, *gw = nl->gw;
    for (size_t c = 0; c + 1 < nr; c++) {
        const double *a = node + c * nt, *b = a + nt;
        double *wc = w + (off + c) * nt;
        for (size_t j = 0; j < nt; j++)
            wc[j] = 0.5 * (a[j] + b[j]);
    }
    double E;
    wr_inplane_energy(nl->ip, w, &E, grad ? gw : NULL);
    if (!grad)
        return E;
    for (size_t i = 0; i < nr; i++) {
        const double *lo = i > 0 ? gw + (off + i - 1) * nt : NULL;
        const double *hi = i + 1 < nr ? gw + (off + i) * nt : NULL;
        const double f = 0.5 * weight * kap[i];
        double *o = node + i * nt;
        for (size_t j = 0; j < nt; j++)
            o[j] = f * ((lo ? lo[j] : 0.0) + (hi ? hi[j] : 0.0));
    }
    return E;
}
