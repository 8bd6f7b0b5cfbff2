/* Pattern analysis, demodulation, defects, classification (analysis.h;
 * docs/theory.md Secs. 4, 7; paper Eq. 12, SI Sec. 7D): demodulation of a
 * real field to the complex amplitude Psi (band-limited analytic signal
 * along theta times exp(-i m_a theta)), wrinkle dislocations as plaquettes
 * with net phase winding +-2 pi counted only where the amplitude is resolved
 * (docs/theory.md Sec. 8.4: resolved plaquettes and the loops around closed
 * unresolved regions; open regions, buffers crossing the zone, in
 * analysis_buffers.c), and the flat / defect-free / defect-rich
 * classification from the change of wrinkle number and the resolved defects.
 * All of it reads the analysed field (analysis_field.c: the rings' analytic
 * signals and envelopes, the automatic carrier); the defect search runs once
 * per field and is kept for the count, the list and the summary. */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

/* Psi with carrier m_carrier (0: automatic) into psi; arguments checked. */
static wr_status demodulate(wr_field_analysis *F, long m_carrier,
                            double *psi, long *m_used, const char *fn)
{
    if (m_carrier < 0 || m_carrier >= (long)(F->nt / 2))
        return wr_fail(WR_EINVAL, "%s: m_carrier = %ld must be in [0, %zu)",
                       fn, m_carrier, F->nt / 2);
    WR_TRY(wr_an_field_analytic(F, fn));
    long ma = m_carrier > 0 ? m_carrier : wr_an_field_auto_carrier(F);
    for (size_t i = 0; i < F->nr; i++)
        wr_an_field_ring_psi(F, i, ma, (double complex *)psi + i * F->nt);
    if (m_used)
        *m_used = ma;
    return WR_OK;
}

wr_status wr_field_analysis_demodulate(wr_field_analysis *F, long m_carrier,
                                       double *psi, long *m_used)
{
    const char *fn = "wr_field_analysis_demodulate";
    WR_TRY(wr_an_field_check(F, psi, "psi", fn));
    wr_status s = demodulate(F, m_carrier, psi, m_used, fn);
    return s ? wr_an_field_fail(F, s) : WR_OK;
}

wr_status wr_analysis_demodulate(wr_analysis *a, const double *f,
                                 long m_carrier, double *psi, long *m_used)
{
    const char *fn = "wr_analysis_demodulate";
    wr_field_analysis *F;
    WR_TRY(wr_an_prepare(a, f, NULL, NULL, fn, &F));
    wr_status s = wr_check_ptr(psi, fn, "psi");
    if (!s)
        s = demodulate(F, m_carrier, psi, m_used, fn);
    wr_field_analysis_destroy(F);
    return s ? wr_an_fail(a, s) : WR_OK;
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

/* Psi of every ring (carrier ma) and the resolved nodes (lab = 0
 * resolved, else NO_REGION until labelled). */
static void resolve_nodes(const wr_field_analysis *F, long ma, search *S)
{
    const wr_analysis *a = F->a;
    const size_t nt = F->nt;
    for (size_t i = 0; i < F->nr; i++) {
        double complex *p = S->psi + i * nt;
        size_t *lab = S->lab + i * nt;
        wr_an_field_ring_psi(F, i, ma, p);
        if (F->flat[i]) {
            for (size_t j = 0; j < nt; j++)
                lab[j] = NO_REGION;
            continue;
        }
        double t = fmax(a->p.resolve_frac * F->emax[i],
                        a->p.resolve_snr * F->sigpsi[i]);
        for (size_t j = 0; j < nt; j++)
            lab[j] = cabs(p[j]) >= t && t > 0 ? 0 : NO_REGION;
    }
}

/* Flood-fill the unresolved region of node q0 (8-connected, periodic in
 * theta) with label l = S->nreg. */
static void fill_region(const wr_field_analysis *F, search *S, size_t q0,
                        size_t l)
{
    const size_t nr = F->nr, nt = F->nt;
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
        if (i == 0 || i + 1 == nr || F->flat[i])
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
static int label_regions(const wr_field_analysis *F, search *S)
{
    size_t n = F->nr * F->nt;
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
        fill_region(F, S, q0, S->nreg);
    }
    return 0;
}

/* Plaquettes: resolved ones give defects, the others add their winding to
 * the region they touch; -1 if out of memory. */
static int plaquettes(const wr_field_analysis *F, search *S, wr_an_defects *L)
{
    const size_t nr = F->nr, nt = F->nt;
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
            int w = (F->flat[i] || F->flat[i + 1]) ? 0 : winding(lo, hi, j, nt);
            if (rg) {
                S->reg[rg - 1].q += w;
                continue;
            }
            for (int k = 0; k < abs(w); k++)
                if (wr_an_push_defect(L, 0.5 * (F->a->r[i] + F->a->r[i + 1]),
                                      2 * M_PI * ((double)j + 0.5) / (double)nt,
                                      w > 0 ? 1 : -1, i, j))
                    return -1;
        }
    }
    return 0;
}

/* Closed regions hold |q| defects of sign q at their node of least |Psi|;
 * open ones are counted in *n_open.  -1 if out of memory. */
static int region_defects(const wr_field_analysis *F, const search *S,
                          wr_an_defects *L, size_t *n_open)
{
    const size_t nt = F->nt;
    for (size_t k = 0; k < S->nreg; k++) {
        if (S->open[k]) {
            (*n_open)++;
            continue;
        }
        size_t i = S->reg[k].qmin / nt, j = S->reg[k].qmin % nt;
        for (long c = 0; c < labs(S->reg[k].q); c++)
            if (wr_an_push_defect(L, F->a->r[i], 2 * M_PI * (double)j / (double)nt,
                                  S->reg[k].q > 0 ? 1 : -1, i, j))
                return -1;
    }
    return 0;
}

/* Resolved defects (see analysis.h) of F into F->defects (sorted), the
 * number of open regions and of the defects found inside them (by the
 * phase slip across buffers, analysis_buffers.c); once. */
static wr_status field_defects(wr_field_analysis *F, const char *fn)
{
    if (F->have_defects)
        return WR_OK;
    const size_t nr = F->nr, nt = F->nt, n = nr * nt;
    WR_TRY(wr_an_field_analytic(F, fn));
    long ma = wr_an_field_auto_carrier(F);
    search S = {malloc(n * sizeof *S.psi), malloc(n * sizeof *S.lab),
                malloc(n * sizeof *S.stack), NULL, NULL, 0};
    wr_an_defects *L = &F->defects;
    wr_status st = WR_OK;
    L->n = 0;
    F->n_open = F->n_buffer = 0;
    if (!S.psi || !S.lab || !S.stack) {
        st = wr_fail(WR_ENOMEM, "%s: out of memory for %zu x %zu nodes", fn,
                     nr, nt);
        goto done;
    }
    resolve_nodes(F, ma, &S);
    if (label_regions(F, &S) || plaquettes(F, &S, L) ||
        region_defects(F, &S, L, &F->n_open)) {
        st = wr_fail(WR_ENOMEM, "%s: out of memory", fn);
        goto done;
    }
    wr_an_regions rg = {S.lab, S.open};
    st = wr_an_buffer_defects(F, S.psi, ma, &rg, L, &F->n_buffer);
    if (!st) {
        wr_an_sort_defects(L);
        F->have_defects = 1;
    }
done:
    search_free(&S);
    return st;
}

/* The defects of F into out (up to cap), their number into *count. */
static wr_status defects(wr_field_analysis *F, wr_defect *out, size_t cap,
                         size_t *count, const char *fn)
{
    WR_TRY(field_defects(F, fn));
    const wr_an_defects *L = &F->defects;
    *count = L->n;
    if (L->n && cap) /* cap = 0, out = NULL: a count query */
        memcpy(out, L->d, (L->n < cap ? L->n : cap) * sizeof *out);
    return WR_OK;
}

wr_status wr_field_analysis_defects(wr_field_analysis *F, wr_defect *out,
                                    size_t cap, size_t *count)
{
    const char *fn = "wr_field_analysis_defects";
    WR_TRY(wr_an_field_check(F, count, "count", fn));
    if (cap > 0 && wr_check_ptr(out, fn, "out"))
        return wr_an_field_fail(F, WR_EINVAL);
    wr_status s = defects(F, out, cap, count, fn);
    return s ? wr_an_field_fail(F, s) : WR_OK;
}

wr_status wr_analysis_defects(wr_analysis *a, const double *f, wr_defect *out,
                              size_t cap, size_t *count)
{
    const char *fn = "wr_analysis_defects";
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(count, fn, "count") || (cap > 0 && wr_check_ptr(out, fn, "out")))
        return wr_an_fail(a, WR_EINVAL);
    wr_field_analysis *F;
    WR_TRY(wr_an_prepare(a, f, NULL, NULL, fn, &F));
    wr_status s = defects(F, out, cap, count, fn);
    wr_field_analysis_destroy(F);
    return s ? wr_an_fail(a, s) : WR_OK;
}

/* Classification and the numbers it rests on (s checked). */
static wr_status summarize(wr_field_analysis *F, void *out, const char *fn)
{
    wr_analysis_summary *s = out;
    memset(s, 0, sizeof *s);
    s->m_inner = s->m_outer = s->m_mean = s->defects_per_wrinkle = NAN;
    double msum = 0;
    for (size_t i = 0; i < F->nr; i++) {
        if (F->flat[i])
            continue;
        if (s->n_wrinkled == 0)
            s->m_inner = F->kc[i];
        s->m_outer = F->kc[i];
        s->n_wrinkled++;
        msum += F->kc[i];
    }
    if (s->n_wrinkled == 0) {
        s->pattern = WR_PATTERN_FLAT;
        return WR_OK;
    }
    WR_TRY(field_defects(F, fn));
    const wr_an_defects *L = &F->defects;
    s->n_open_regions = F->n_open;
    s->n_buffer_defects = F->n_buffer;
    s->n_defects = L->n;
    for (size_t k = 0; k < L->n; k++)
        s->net_charge += L->d[k].sign;
    s->m_mean = msum / (double)s->n_wrinkled;
    s->defects_per_wrinkle = (double)s->n_defects / s->m_mean;
    s->dm = lround(s->m_outer - s->m_inner);
    double t = F->a->p.defect_rich_threshold;
    int rich = (double)labs(s->dm) >= fmax(1.0, t * s->m_inner) ||
               (double)s->n_defects >= fmax(1.0, t * s->m_mean);
    s->pattern = rich ? WR_PATTERN_DEFECT_RICH : WR_PATTERN_DEFECT_FREE;
    return WR_OK;
}

wr_status wr_field_analysis_summarize(wr_field_analysis *F,
                                      wr_analysis_summary *s)
{
    return wr_an_measure_field(F, summarize, s, "s",
                               "wr_field_analysis_summarize");
}

wr_status wr_analysis_summarize(wr_analysis *a, const double *f,
                                wr_analysis_summary *s)
{
    const char *fn = "wr_analysis_summarize";
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(s, fn, "s")) /* before f, as it always was */
        return wr_an_fail(a, WR_EINVAL);
    return wr_an_measure_plain(a, f, summarize, s, "s", fn);
}
