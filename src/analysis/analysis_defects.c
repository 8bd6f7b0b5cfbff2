/* Pattern analysis, part 2 (analysis.h; docs/theory.md Secs. 4, 7; paper
 * Eq. 12, SI Sec. 7D): demodulation of a real field to the complex
 * amplitude Psi (band-limited analytic signal along theta times
 * exp(-i m_a theta)), wrinkle dislocations as plaquettes with net phase
 * winding +-2 pi counted only where the amplitude is resolved (docs/theory.md
 * Sec. 8.4: resolved plaquettes and the loops around closed unresolved
 * regions; open regions, buffers crossing the zone, in analysis_buffers.c),
 * and the flat / defect-free / defect-rich classification from the change
 * of wrinkle number and the resolved defects.  The envelope and zones are
 * in analysis_zones.c. */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

void wr_an_ring_analytic(wr_analysis *a, size_t i)
{
    double complex *z = (double complex *)a->cbuf;
    double kc = a->kc[i], b = a->bw[i];
    for (size_t k = 0; k < a->nt; k++)
        z[k] = 0;
    for (size_t k = a->p.highpass_kmin; k < a->nk; k++) {
        if (fabs((double)k - kc) > b)
            continue;
        double w = (2 * k == a->nt) ? 1.0 : 2.0;
        z[k] = w * (a->kbuf[k][0] + I * a->kbuf[k][1]) / (double)a->nt;
    }
    fftw_execute_dft(a->c2b, a->cbuf, a->cbuf);
}

/* Dominant mode of the ring-summed high-passed power (wrinkled rings; 0 if
 * there is none). */
static long auto_carrier(wr_analysis *a, const double *f)
{
    double *acc = a->env; /* nk <= nt entries of scratch */
    memset(acc, 0, a->nk * sizeof *acc);
    for (size_t i = 0; i < a->nr; i++) {
        if (a->flat[i])
            continue;
        wr_an_ring_spectrum(a, f, i);
        for (size_t k = 0; k < a->nk; k++)
            acc[k] += a->pw[k];
    }
    size_t best = a->p.highpass_kmin;
    for (size_t k = best; k < a->nk; k++)
        if (acc[k] > acc[best])
            best = k;
    return acc[best] > 0 ? (long)best : 0;
}

/* Psi of ring i (0 on flat rings) into dst[nt]. */
static void ring_psi(wr_analysis *a, const double *f, size_t i, long ma,
                     double complex *dst)
{
    if (a->flat[i]) {
        for (size_t j = 0; j < a->nt; j++)
            dst[j] = 0;
        return;
    }
    wr_an_ring_spectrum(a, f, i);
    wr_an_ring_analytic(a, i);
    const double complex *z = (const double complex *)a->cbuf;
    for (size_t j = 0; j < a->nt; j++) {
        double th = 2 * M_PI * (double)j / (double)a->nt;
        dst[j] = z[j] * cexp(-I * (double)ma * th);
    }
}

static wr_status prepare(wr_analysis *a, const double *f, const char *fn)
{
    return wr_an_prepare(a, f, NULL, NULL, fn);
}

wr_status wr_analysis_demodulate(wr_analysis *a, const double *f,
                                 long m_carrier, double *psi, long *m_used)
{
    const char *fn = "wr_analysis_demodulate";
    WR_TRY(prepare(a, f, fn));
    if (wr_check_ptr(psi, fn, "psi"))
        return wr_an_fail(a, WR_EINVAL);
    if (m_carrier < 0 || m_carrier >= (long)(a->nt / 2)) {
        wr_fail(WR_EINVAL, "%s: m_carrier = %ld must be in [0, %zu)", fn,
                m_carrier, a->nt / 2);
        return wr_an_fail(a, WR_EINVAL);
    }
    long ma = m_carrier > 0 ? m_carrier : auto_carrier(a, f);
    for (size_t i = 0; i < a->nr; i++)
        ring_psi(a, f, i, ma, (double complex *)psi + i * a->nt);
    if (m_used)
        *m_used = ma;
    return WR_OK;
}

/* Phase difference arg(q / p) in (-pi, pi]. */
static double dphase(double complex p, double complex q)
{
    return carg(q * conj(p));
}

/* Winding (in units of 2 pi) of the plaquette with lower-left corner j on
 * the ring pair (lo, hi), counter-clockwise in the (r, theta) plane. */
static int winding(const double complex *lo, const double complex *hi,
                   size_t j, size_t nt)
{
    size_t jn = (j + 1) % nt;
    double s = dphase(lo[j], hi[j]) + dphase(hi[j], hi[jn]) +
               dphase(hi[jn], lo[jn]) + dphase(lo[jn], lo[j]);
    return (int)lround(s / (2 * M_PI));
}

int wr_an_push_defect(wr_an_defects *L, double r, double th, int sign,
                      size_t ir, size_t jt)
{
    if (L->n == L->cap) {
        size_t nc = L->cap ? 2 * L->cap : 64;
        wr_defect *nd = realloc(L->d, nc * sizeof *nd);
        if (!nd)
            return -1;
        L->d = nd;
        L->cap = nc;
    }
    wr_defect *d = &L->d[L->n++];
    d->r = r;
    d->theta = th;
    d->sign = sign;
    d->ir = ir;
    d->jt = jt;
    return 0;
}

static int cmp_defect(const void *x, const void *y)
{
    const wr_defect *a = x, *b = y;
    if (a->ir != b->ir)
        return a->ir < b->ir ? -1 : 1;
    if (a->jt != b->jt)
        return a->jt < b->jt ? -1 : 1;
    return (a->sign > b->sign) - (a->sign < b->sign);
}

#define NO_REGION ((size_t)-1)

typedef struct region {
    long q;        /* summed winding of the plaquettes touching it */
    size_t qmin;   /* its node of least |Psi|                       */
    double amin;
} region;

/* Scratch of the defect search. */
typedef struct search {
    double complex *psi;   /* nr * nt                                  */
    size_t *lab, *stack;   /* labels (0 resolved), flood-fill stack     */
    region *reg;
    unsigned char *open;   /* per region                                */
    size_t nreg;
} search;

static void search_free(search *S)
{
    free(S->psi);
    free(S->lab);
    free(S->stack);
    free(S->reg);
    free(S->open);
}

/* Psi of every ring and the resolved nodes (lab = 0 resolved, else
 * NO_REGION until labelled). */
static void resolve_nodes(wr_analysis *a, const double *f, long ma, search *S)
{
    const size_t nt = a->nt;
    for (size_t i = 0; i < a->nr; i++) {
        double complex *p = S->psi + i * nt;
        size_t *lab = S->lab + i * nt;
        ring_psi(a, f, i, ma, p);
        if (a->flat[i]) {
            for (size_t j = 0; j < nt; j++)
                lab[j] = NO_REGION;
            continue;
        }
        /* ring_psi left the ring's analytic signal in a->cbuf */
        double emax = wr_an_ring_envelope(a, i, a->rbuf);
        double t = fmax(a->p.resolve_frac * emax,
                        a->p.resolve_snr * a->sigpsi[i]);
        for (size_t j = 0; j < nt; j++)
            lab[j] = cabs(p[j]) >= t && t > 0 ? 0 : NO_REGION;
    }
}

/* Flood-fill the unresolved region of node q0 (8-connected, periodic in
 * theta) with label l = S->nreg. */
static void fill_region(const wr_analysis *a, search *S, size_t q0, size_t l)
{
    const size_t nr = a->nr, nt = a->nt;
    region *R = &S->reg[l - 1];
    size_t sp = 0;
    R->q = 0;
    R->qmin = q0;
    R->amin = INFINITY;
    S->open[l - 1] = 0;
    S->stack[sp++] = q0;
    S->lab[q0] = l;
    while (sp) {
        size_t q = S->stack[--sp], i = q / nt, j = q % nt;
        double am = cabs(S->psi[q]);
        if (am < R->amin) {
            R->amin = am;
            R->qmin = q;
        }
        if (i == 0 || i + 1 == nr || a->flat[i])
            S->open[l - 1] = 1;
        for (int di = -1; di <= 1; di++) {
            if ((di < 0 && i == 0) || (di > 0 && i + 1 == nr))
                continue;
            for (int dj = -1; dj <= 1; dj++) {
                size_t qq = (size_t)((long)i + di) * nt +
                            (j + nt + (size_t)(dj + 1) - 1) % nt;
                if (S->lab[qq] == NO_REGION) {
                    S->lab[qq] = l;
                    S->stack[sp++] = qq;
                }
            }
        }
    }
}

/* Label the unresolved regions 1..nreg; -1 if out of memory. */
static int label_regions(const wr_analysis *a, search *S)
{
    size_t n = a->nr * a->nt;
    for (size_t q0 = 0; q0 < n; q0++) {
        if (S->lab[q0] != NO_REGION)
            continue;
        if (S->nreg % 64 == 0) {
            region *nrg = realloc(S->reg, (S->nreg + 64) * sizeof *nrg);
            unsigned char *no = realloc(S->open, S->nreg + 64);
            if (nrg)
                S->reg = nrg;
            if (no)
                S->open = no;
            if (!nrg || !no)
                return -1;
        }
        S->nreg++;
        fill_region(a, S, q0, S->nreg);
    }
    return 0;
}

/* Plaquettes: resolved ones give defects, the others add their winding to
 * the region they touch; -1 if out of memory. */
static int plaquettes(const wr_analysis *a, search *S, wr_an_defects *L)
{
    const size_t nr = a->nr, nt = a->nt;
    for (size_t i = 0; i + 1 < nr; i++) {
        const double complex *lo = S->psi + i * nt, *hi = lo + nt;
        for (size_t j = 0; j < nt; j++) {
            size_t jn = (j + 1) % nt;
            size_t c[4] = {i * nt + j, (i + 1) * nt + j, (i + 1) * nt + jn,
                           i * nt + jn};
            size_t rg = 0;
            for (int k = 0; k < 4; k++)
                if (S->lab[c[k]])
                    rg = S->lab[c[k]];
            int w = (a->flat[i] || a->flat[i + 1]) ? 0 : winding(lo, hi, j, nt);
            if (rg) {
                S->reg[rg - 1].q += w;
                continue;
            }
            for (int k = 0; k < abs(w); k++)
                if (wr_an_push_defect(L, 0.5 * (a->r[i] + a->r[i + 1]),
                                      2 * M_PI * ((double)j + 0.5) / (double)nt,
                                      w > 0 ? 1 : -1, i, j))
                    return -1;
        }
    }
    return 0;
}

/* Closed regions hold |q| defects of sign q at their node of least |Psi|;
 * open ones are counted in *n_open.  -1 if out of memory. */
static int region_defects(const wr_analysis *a, const search *S,
                          wr_an_defects *L, size_t *n_open)
{
    const size_t nt = a->nt;
    for (size_t k = 0; k < S->nreg; k++) {
        if (S->open[k]) {
            (*n_open)++;
            continue;
        }
        size_t i = S->reg[k].qmin / nt, j = S->reg[k].qmin % nt;
        for (long c = 0; c < labs(S->reg[k].q); c++)
            if (wr_an_push_defect(L, a->r[i], 2 * M_PI * (double)j / (double)nt,
                                  S->reg[k].q > 0 ? 1 : -1, i, j))
                return -1;
    }
    return 0;
}

/* Resolved defects (see analysis.h) into *L (sorted); the number of open
 * regions and of the defects found inside them (by the phase slip across
 * buffers, analysis_buffers.c).  Rings already prepared. */
static wr_status find_defects(wr_analysis *a, const double *f,
                              wr_an_defects *L, size_t *n_open,
                              size_t *n_buffer)
{
    const size_t nr = a->nr, nt = a->nt, n = nr * nt;
    const char *fn = "wr_analysis_defects";
    long ma = auto_carrier(a, f);
    search S = {malloc(n * sizeof *S.psi), malloc(n * sizeof *S.lab),
                malloc(n * sizeof *S.stack), NULL, NULL, 0};
    wr_status st = WR_OK;
    *n_open = *n_buffer = 0;
    if (!S.psi || !S.lab || !S.stack) {
        st = wr_fail(WR_ENOMEM, "%s: out of memory for %zu x %zu nodes", fn,
                     nr, nt);
        goto done;
    }
    resolve_nodes(a, f, ma, &S);
    if (label_regions(a, &S) || plaquettes(a, &S, L) ||
        region_defects(a, &S, L, n_open)) {
        st = wr_fail(WR_ENOMEM, "%s: out of memory", fn);
        goto done;
    }
    wr_an_regions rg = {S.lab, S.open};
    st = wr_an_buffer_defects(a, S.psi, ma, &rg, L, n_buffer);
    if (!st && L->n > 1)
        qsort(L->d, L->n, sizeof *L->d, cmp_defect);
done:
    search_free(&S);
    return st;
}

wr_status wr_analysis_defects(wr_analysis *a, const double *f, wr_defect *out,
                              size_t cap, size_t *count)
{
    const char *fn = "wr_analysis_defects";
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(count, fn, "count") || (cap > 0 && wr_check_ptr(out, fn, "out")))
        return wr_an_fail(a, WR_EINVAL);
    WR_TRY(prepare(a, f, fn));
    wr_an_defects L = {NULL, 0, 0};
    size_t nopen, nbuf;
    wr_status s = find_defects(a, f, &L, &nopen, &nbuf);
    if (s) {
        free(L.d);
        return wr_an_fail(a, s);
    }
    *count = L.n;
    if (L.n && cap) /* cap = 0, out = NULL: a count query */
        memcpy(out, L.d, (L.n < cap ? L.n : cap) * sizeof *out);
    free(L.d);
    return WR_OK;
}

wr_status wr_analysis_summarize(wr_analysis *a, const double *f,
                                wr_analysis_summary *s)
{
    const char *fn = "wr_analysis_summarize";
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(s, fn, "s"))
        return wr_an_fail(a, WR_EINVAL);
    WR_TRY(prepare(a, f, fn));
    memset(s, 0, sizeof *s);
    s->m_inner = s->m_outer = s->m_mean = s->defects_per_wrinkle = NAN;
    double msum = 0;
    for (size_t i = 0; i < a->nr; i++) {
        if (a->flat[i])
            continue;
        if (s->n_wrinkled == 0)
            s->m_inner = a->kc[i];
        s->m_outer = a->kc[i];
        s->n_wrinkled++;
        msum += a->kc[i];
    }
    if (s->n_wrinkled == 0) {
        s->pattern = WR_PATTERN_FLAT;
        return WR_OK;
    }
    wr_an_defects L = {NULL, 0, 0};
    wr_status st = find_defects(a, f, &L, &s->n_open_regions,
                                &s->n_buffer_defects);
    if (st) {
        free(L.d);
        return wr_an_fail(a, st);
    }
    s->n_defects = L.n;
    for (size_t k = 0; k < L.n; k++)
        s->net_charge += L.d[k].sign;
    free(L.d);
    s->m_mean = msum / (double)s->n_wrinkled;
    s->defects_per_wrinkle = (double)s->n_defects / s->m_mean;
    s->dm = lround(s->m_outer - s->m_inner);
    double t = a->p.defect_rich_threshold;
    int rich = (double)labs(s->dm) >= fmax(1.0, t * s->m_inner) ||
               (double)s->n_defects >= fmax(1.0, t * s->m_mean);
    s->pattern = rich ? WR_PATTERN_DEFECT_RICH : WR_PATTERN_DEFECT_FREE;
    return WR_OK;
}
