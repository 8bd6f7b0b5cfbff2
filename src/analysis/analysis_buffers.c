/* Pattern analysis, defects in buffers (analysis.h; docs/theory.md Sec.
 * 8.4, docs/analysis.md "defects in buffers"; paper main text on
 * defect-rich zones): wrinkle dislocations that sit inside an
 * amplitude-suppressed buffer crossing the wrinkled zone.  Such a buffer is
 * an unresolved region touching the first or last ring (or a flat ring), so
 * the loop around it is not closed in the data and the plaquette rule of
 * analysis_defects.c cannot count its charge.  Instead, on every ring, the
 * gap of unresolved nodes between two resolved nodes L (before) and R
 * (after) is bridged by the carrier:
 *   slip s = wrap(arg Psi(R) - arg Psi(L) - (k_c - m_a) dtheta),
 * the measured phase difference across the gap against the carrier phase
 * advance over the gap's width dtheta = theta_R - theta_L (Psi carries
 * exp(i (k - m_a) theta) for wrinkle number k).  Far from a dislocation the
 * pattern inside the buffer continues the carrier and s stays near a
 * constant (0, or pi across a sign change of a modulated amplitude); a
 * dislocation inside the gap adds one wrinkle across it, so following the
 * gap ring by ring the continuous (unwrapped) slip S changes by 2 pi past
 * the core: every such change is one dislocation, of sign -dS / (2 pi)
 * (S falls by 2 pi where the wrinkle number grows outward, the +1 of
 * analysis.h; the band of plaquettes between two rings then winds +1
 * counter-clockwise).  The state n = the multiple of 2 pi that S is near
 * changes with a hysteresis of pi / 2 (S must pass (2 n +- 1) pi by pi / 2),
 * so that noise about a slip of pi does not count; the defect is placed
 * where S last crossed (2 n +- 1) pi: between the two rings, at the middle
 * of the gap.  Gaps wider than WR_SLIP_MAX_GAP local wavelengths are not
 * bridged (the carrier's uncertainty times the width must stay well below
 * pi); a gap that splits or merges with another ends its track. */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

typedef struct gap {
    size_t jl, jr;      /* resolved nodes before / after the gap          */
    size_t reg;         /* region label                                    */
    double s;           /* wrapped slip on this ring                      */
    double th;          /* middle of the gap                              */
    double S;           /* unwrapped slip along the track                 */
    long n;             /* hysteresis state: S is near 2 pi n             */
    int crossed;        /* a crossing of (2 k + 1) pi was seen            */
    size_t cross_ir;    /* ... between rings cross_ir and cross_ir + 1     */
    double cross_th;    /* ... at this angle                              */
} gap;

/* Phase wrapped to (-pi, pi]. */
static double wrap(double x)
{
    return carg(cexp(I * x));
}

static int is_open_gap(const wr_an_regions *rg, size_t q)
{
    size_t l = rg->lab[q];
    return l != 0 && rg->reg_open[l - 1];
}

/* Gaps of ring i (bounded by resolved nodes, in open regions, at most
 * WR_SLIP_MAX_GAP local wavelengths wide) into g[]; returns their number. */
static size_t ring_gaps(const wr_field_analysis *F, const double complex *psi,
                        long ma, const wr_an_regions *rg, size_t i, gap *g)
{
    const size_t nt = F->nt;
    const size_t *lab = rg->lab + i * nt;
    size_t j0 = nt;
    for (size_t j = 0; j < nt; j++)
        if (lab[j] == 0) {
            j0 = j;
            break;
        }
    if (j0 == nt || F->flat[i])
        return 0; /* no resolved node: nothing to bridge */
    const double dth = 2 * M_PI / (double)nt;
    const double maxw = WR_SLIP_MAX_GAP * 2 * M_PI / F->kc[i];
    size_t ng = 0;
    for (size_t k = 0; k < nt;) {
        size_t jl = (j0 + k) % nt, len = 0;
        while (k + len + 1 < nt && lab[(jl + len + 1) % nt] != 0)
            len++;
        k += len + 1;
        if (len == 0 || !is_open_gap(rg, i * nt + (jl + 1) % nt))
            continue;
        size_t jr = (jl + len + 1) % nt;
        double w = (double)(len + 1) * dth;
        if (lab[jr] != 0 || w > maxw)
            continue;
        const double complex *p = psi + i * nt;
        double meas = carg(p[jr] * conj(p[jl]));
        double pred = (F->kc[i] - (double)ma) * w;
        gap *G = &g[ng++];
        G->jl = jl;
        G->jr = jr;
        G->reg = lab[(jl + 1) % nt];
        G->s = wrap(meas - pred);
        G->th = fmod(((double)jl + 0.5 * (double)(len + 1)) * dth, 2 * M_PI);
        G->S = G->s;
        G->n = 0;
        G->crossed = 0;
    }
    return ng;
}

/* Do the gaps overlap (their closed arcs jl..jr, cyclic, in one region)? */
static int gaps_touch(const gap *x, const gap *y, size_t nt)
{
    if (x->reg != y->reg)
        return 0;
    size_t lx = (x->jr + nt - x->jl) % nt, ly = (y->jr + nt - y->jl) % nt;
    size_t d1 = (y->jl + nt - x->jl) % nt, d2 = (x->jl + nt - y->jl) % nt;
    return d1 <= lx || d2 <= ly;
}

/* The gap of prev[] that cur continues (one-to-one), or NULL. */
static const gap *continued(const gap *cur, const gap *prev, size_t np,
                            const gap *curs, size_t nc, size_t nt)
{
    const gap *hit = NULL;
    for (size_t k = 0; k < np; k++)
        if (gaps_touch(cur, &prev[k], nt)) {
            if (hit)
                return NULL; /* two gaps merge */
            hit = &prev[k];
        }
    if (!hit)
        return NULL;
    for (size_t k = 0; k < nc; k++)
        if (&curs[k] != cur && gaps_touch(&curs[k], hit, nt))
            return NULL; /* the gap splits */
    return hit;
}

/* Continue the track of p (ring i - 1) with c (ring i); a state change is
 * a defect, appended to L. */
static int advance(const wr_field_analysis *F, const gap *p, gap *c, size_t i,
                   wr_an_defects *L, size_t *found)
{
    c->S = p->S + wrap(c->s - p->s);
    c->n = p->n;
    c->crossed = p->crossed;
    c->cross_ir = p->cross_ir;
    c->cross_th = p->cross_th;
    if (floor((p->S - M_PI) / (2 * M_PI)) != floor((c->S - M_PI) / (2 * M_PI))) {
        c->crossed = 1;
        c->cross_ir = i - 1;
        c->cross_th = fmod(p->th + 0.5 * wrap(c->th - p->th) + 2 * M_PI,
                           2 * M_PI);
    }
    int sign = 0;
    if (c->S >= 2 * M_PI * (double)(c->n + 1) - M_PI / 2) {
        c->n++;
        sign = -1;
    } else if (c->S <= 2 * M_PI * (double)(c->n - 1) + M_PI / 2) {
        c->n--;
        sign = +1;
    }
    if (!sign || !c->crossed)
        return 0;
    size_t ir = c->cross_ir;
    size_t jt = (size_t)lround(c->cross_th / (2 * M_PI) * (double)F->nt) % F->nt;
    (*found)++;
    const double *r = F->a->r;
    return wr_an_push_defect(L, 0.5 * (r[ir] + r[ir + 1]), c->cross_th,
                             sign, ir, jt);
}

wr_status wr_an_buffer_defects(const wr_field_analysis *F,
                               const double complex *psi, long ma,
                               const wr_an_regions *rg, wr_an_defects *L,
                               size_t *found)
{
    const size_t nt = F->nt;
    gap *prev = malloc(nt * sizeof *prev), *cur = malloc(nt * sizeof *cur);
    wr_status st = WR_OK;
    *found = 0;
    if (!prev || !cur) {
        st = wr_fail(WR_ENOMEM, "wr_analysis_defects: out of memory");
        goto done;
    }
    size_t np = 0;
    for (size_t i = 0; i < F->nr; i++) {
        size_t nc = ring_gaps(F, psi, ma, rg, i, cur);
        for (size_t k = 0; k < nc; k++) {
            const gap *p = i > 0 ? continued(&cur[k], prev, np, cur, nc, nt)
                                 : NULL;
            if (p && advance(F, p, &cur[k], i, L, found)) {
                st = wr_fail(WR_ENOMEM, "wr_analysis_defects: out of memory");
                goto done;
            }
        }
        gap *t = prev;
        prev = cur;
        cur = t;
        np = nc;
    }
done:
    free(prev);
    free(cur);
    return st;
}
