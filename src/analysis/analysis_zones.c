/* Pattern analysis, buffers and zones (analysis.h; docs/theory.md Sec. 8.5;
 * paper SI Sec. 7 and the pure state after S24): the envelope |Psi| of a
 * ring, its amplitude-suppressed buffers (envelope nodes) and the smectic
 * zones between them, and from them
 *   - ell_par / lambda, the mean distance between consecutive buffer
 *     centres in local wavelengths (k_c / N for N buffers round the ring),
 *     the quantity of Eq. 17 (the SI's n = pi r / ell_par: "the size of a
 *     smectic region corresponds to a half-wavelength of the modulation
 *     envelope"); rings with fewer than WR_MIN_BUFFERS buffers have none;
 *   - the zone width, the edge-to-edge width of the smectic part (envelope
 *     at least WR_ZONE_EDGE_FRAC of the median peak of the ring's zones);
 *   - the half-height width of each zone about its own peak (the measure
 *     this library called ell_par before; 2/3 of the spacing for
 *     |cos n theta|).
 * The envelopes are the analysed field's (analysis_field.c). */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

/* Buffer minima of the envelope e[n] by hysteresis (a buffer starts below
 * lo E_max, a zone above hi E_max), in walking order from the envelope's
 * maximum; returns their number (mins[] has room for n / 2 + 2). */
static size_t buffer_minima(const double *e, size_t n, double lo, double hi,
                            size_t *mins, double *emax)
{
    size_t jmax = 0;
    for (size_t j = 1; j < n; j++)
        if (e[j] > e[jmax])
            jmax = j;
    *emax = e[jmax];
    double tl = lo * e[jmax], th = hi * e[jmax];
    int high = 1;
    size_t nb = 0, bmin = 0;
    double bv = INFINITY;
    for (size_t k = 1; k <= n; k++) {
        size_t j = (jmax + k) % n;
        double v = e[j];
        if (high && v < tl) {
            high = 0;
            bv = v;
            bmin = j;
        } else if (!high) {
            if (v < bv) {
                bv = v;
                bmin = j;
            }
            if (v > th) {
                high = 1;
                mins[nb++] = bmin;
            }
        }
    }
    return nb; /* the walk ends at jmax, which is high */
}

/* Offset (in samples from a0) where e, sampled at a0 + t, crosses level v
 * between t and t + dir (linear interpolation). */
static double crossing(const double *e, size_t n, size_t a0, size_t t, int dir,
                       double v)
{
    double y0 = e[(a0 + t) % n];
    double y1 = e[(a0 + t + (size_t)(dir > 0 ? 1 : n - 1)) % n];
    return (double)t + (double)dir * (y0 - v) / (y0 - y1);
}

/* Offset of the largest envelope sample in the zone a0 .. a0 + span. */
static size_t zone_peak(const double *e, size_t n, size_t a0, size_t span)
{
    size_t pk = 0;
    for (size_t t = 0; t <= span; t++)
        if (e[(a0 + t) % n] > e[(a0 + pk) % n])
            pk = t;
    return pk;
}

/* Widths of the zone between buffer minima a0 and a0 + span, peak at pk:
 * the half-height width about its peak (*hh) and the edge-to-edge width of
 * the part at or above the level `edge` (*ew), both in samples. */
static void zone_widths(const double *e, size_t n, size_t a0, size_t span,
                        size_t pk, double edge, double *hh, double *ew)
{
    double half = 0.5 * e[(a0 + pk) % n];
    size_t u = pk, l = pk;
    while (u < span && e[(a0 + u + 1) % n] >= half)
        u++;
    while (l > 0 && e[(a0 + l - 1) % n] >= half)
        l--;
    double right = u < span ? crossing(e, n, a0, u, +1, half) : (double)u;
    double left = l > 0 ? crossing(e, n, a0, l, -1, half) : (double)l;
    *hh = right - left;
    if (!(e[(a0 + pk) % n] >= edge)) { /* a zone below the edge level */
        *ew = 0;
        return;
    }
    /* first and last samples at or above `edge` */
    size_t f = 0, g = span;
    while (f < pk && e[(a0 + f) % n] < edge)
        f++;
    while (g > pk && e[(a0 + g) % n] < edge)
        g--;
    left = f > 0 ? crossing(e, n, a0, f, -1, edge) : (double)f;
    right = g < span ? crossing(e, n, a0, g, +1, edge) : (double)g;
    *ew = right - left;
}

static int cmp_dbl(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* Buffers and zones of the envelope e[n]: the number of buffers N (= of
 * zones; (size_t)-1 if out of memory), and the mean half-height and
 * edge-to-edge zone widths in samples (NaN if N = 0).  The edge level is
 * WR_ZONE_EDGE_FRAC times the median of the zones' peaks (the largest
 * envelope of a noisy ring would lift it). */
static size_t ring_zones(const double *e, size_t n, double lo, double hi,
                         double *mean_hh, double *mean_edge)
{
    size_t *mins = malloc((n / 2 + 2) * sizeof *mins);
    double *pkv = malloc((n / 2 + 2) * sizeof *pkv);
    if (!mins || !pkv) {
        free(mins);
        free(pkv);
        return (size_t)-1;
    }
    double emax;
    size_t nb = buffer_minima(e, n, lo, hi, mins, &emax);
    *mean_hh = *mean_edge = NAN;
    for (size_t k = 0; k < nb; k++) {
        size_t a0 = mins[(k + nb - 1) % nb], span = (mins[k] + n - a0) % n;
        span = span ? span : n;
        pkv[k] = e[(a0 + zone_peak(e, n, a0, span)) % n];
    }
    if (nb > 0) {
        qsort(pkv, nb, sizeof *pkv, cmp_dbl);
        double med = nb % 2 ? pkv[nb / 2] : 0.5 * (pkv[nb / 2 - 1] + pkv[nb / 2]);
        double hs = 0, es = 0;
        for (size_t k = 0; k < nb; k++) {
            /* zone k lies between buffer minima mins[k-1] and mins[k] */
            size_t a0 = mins[(k + nb - 1) % nb], span = (mins[k] + n - a0) % n;
            span = span ? span : n;
            double hh, ew;
            zone_widths(e, n, a0, span, zone_peak(e, n, a0, span),
                        WR_ZONE_EDGE_FRAC * med, &hh, &ew);
            hs += hh;
            es += ew;
        }
        *mean_hh = hs / (double)nb;
        *mean_edge = es / (double)nb;
    }
    free(mins);
    free(pkv);
    return nb;
}

/* Buffers and zones of every ring of F into out[nr]. */
static wr_status zones(wr_field_analysis *F, void *zout, const char *fn)
{
    wr_ring_zones *out = zout;
    const wr_analysis *a = F->a;
    WR_TRY(wr_an_field_analytic(F, fn));
    for (size_t i = 0; i < F->nr; i++) {
        wr_ring_zones z = {NAN, NAN, NAN, 0, 0};
        if (!F->flat[i]) {
            double hh, ew;
            size_t nb = ring_zones(F->env + i * F->nt, F->nt, a->p.envelope_lo,
                                   a->p.envelope_hi, &hh, &ew);
            if (nb == (size_t)-1)
                return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
            /* samples -> local wavelengths: lambda = nt / k_c samples */
            double per = F->kc[i] / (double)F->nt;
            z.n_buffers = nb;
            z.spacing_ok = nb >= WR_MIN_BUFFERS;
            if (nb > 0) {
                z.halfheight_width_over_lambda = hh * per;
                z.zone_width_over_lambda = ew * per;
            }
            /* mean of the N consecutive centre-to-centre distances round
             * the ring: 2 pi / N exactly, i.e. k_c / N wavelengths */
            if (z.spacing_ok)
                z.ell_par_over_lambda = F->kc[i] / (double)nb;
        }
        out[i] = z;
    }
    return WR_OK;
}

wr_status wr_field_analysis_zones(wr_field_analysis *F, wr_ring_zones *out)
{
    return wr_an_measure_field(F, zones, out, "out", "wr_field_analysis_zones");
}

wr_status wr_analysis_zones(wr_analysis *a, const double *f, wr_ring_zones *out)
{
    return wr_an_measure_plain(a, f, zones, out, "out", "wr_analysis_zones");
}

/* ell_par / lambda and N per ring from zones computed into z[nr]. */
static void ell_par(size_t nr, const wr_ring_zones *z,
                    double *ell_over_lambda, size_t *n_buffers)
{
    for (size_t i = 0; i < nr; i++) {
        ell_over_lambda[i] = z[i].ell_par_over_lambda;
        if (n_buffers)
            n_buffers[i] = z[i].n_buffers;
    }
}

wr_status wr_field_analysis_ell_par(wr_field_analysis *F,
                                    double *ell_over_lambda,
                                    size_t *n_buffers)
{
    const char *fn = "wr_field_analysis_ell_par";
    WR_TRY(wr_an_field_check(F, ell_over_lambda, "ell_over_lambda", fn));
    wr_ring_zones *z = malloc(F->nr * sizeof *z);
    wr_status s = z ? zones(F, z, fn)
                    : wr_fail(WR_ENOMEM, "%s: out of memory for %zu rings", fn,
                              F->nr);
    if (!s)
        ell_par(F->nr, z, ell_over_lambda, n_buffers);
    free(z);
    return s ? wr_an_field_fail(F, s) : WR_OK;
}

wr_status wr_analysis_ell_par(wr_analysis *a, const double *f,
                              double *ell_over_lambda, size_t *n_buffers)
{
    const char *fn = "wr_analysis_ell_par";
    WR_TRY(wr_check_ptr(a, fn, "a"));
    if (wr_check_ptr(ell_over_lambda, fn, "ell_over_lambda"))
        return wr_an_fail(a, WR_EINVAL);
    wr_ring_zones *z = malloc((a->nr ? a->nr : 1) * sizeof *z);
    if (!z) {
        wr_fail(WR_ENOMEM, "%s: out of memory for %zu rings", fn, a->nr);
        return wr_an_fail(a, WR_ENOMEM);
    }
    wr_status s = wr_analysis_zones(a, f, z);
    if (!s)
        ell_par(a->nr, z, ell_over_lambda, n_buffers);
    free(z);
    return s;
}
