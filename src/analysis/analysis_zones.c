/* Pattern analysis, part 3 (analysis.h; docs/theory.md Sec. 8.5; paper SI
 * Sec. 7 and the pure state after S24): the envelope |Psi| of a ring, its
 * amplitude-suppressed buffers (envelope nodes) and the smectic zones
 * between them, and from them
 *   - ell_par / lambda, the mean distance between consecutive buffer
 *     centres in local wavelengths (k_c / N for N buffers round the ring),
 *     the quantity of Eq. 17 (the SI's n = pi r / ell_par: "the size of a
 *     smectic region corresponds to a half-wavelength of the modulation
 *     envelope"); rings with fewer than WR_MIN_BUFFERS buffers have none;
 *   - the zone width, the edge-to-edge width of the smectic part (envelope
 *     at least WR_ZONE_EDGE_FRAC of the median peak of the ring's zones);
 *   - the half-height width of each zone about its own peak (the measure
 *     this library called ell_par before; 2/3 of the spacing for
 *     |cos n theta|). */
#include <stdlib.h>
#include <string.h>

#include "analysis_internal.h"

#include <complex.h>

/* Circular moving average of x[n] over w samples (odd) into y. */
static void smooth_circular(const double *x, double *y, size_t n, size_t w)
{
    size_t h = w / 2;
    if (2 * h + 1 > n)
        h = (n - 1) / 2;
    double s = 0;
    for (size_t k = 0; k < 2 * h + 1; k++)
        s += x[(n - h + k) % n];
    for (size_t j = 0; j < n; j++) {
        y[j] = s / (double)(2 * h + 1);
        s += x[(j + h + 1) % n] - x[(j + n - h) % n];
    }
}

double wr_an_ring_envelope(wr_analysis *a, size_t i, double *y)
{
    const double complex *z = (const double complex *)a->cbuf;
    for (size_t j = 0; j < a->nt; j++)
        a->env[j] = cabs(z[j]);
    /* one local wavelength, at most a quarter of the two-peak spacing: a
     * spacing of two wavelengths (the paper's 55 / 92) keeps its nodes
     * (one wavelength filled them to 0.41 of the maximum) */
    size_t w = (size_t)lround(a->swin[i]) | 1u;
    smooth_circular(a->env, y, a->nt, w);
    double m = 0;
    for (size_t j = 0; j < a->nt; j++)
        m = fmax(m, y[j]);
    return m;
}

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

wr_status wr_analysis_zones(wr_analysis *a, const double *f, wr_ring_zones *out)
{
    const char *fn = "wr_analysis_zones";
    WR_TRY(wr_an_prepare(a, f, out, "out", fn));
    for (size_t i = 0; i < a->nr; i++) {
        wr_ring_zones z = {NAN, NAN, NAN, 0, 0};
        if (!a->flat[i]) {
            wr_an_ring_spectrum(a, f, i);
            wr_an_ring_analytic(a, i);
            wr_an_ring_envelope(a, i, a->rbuf);
            double hh, ew;
            size_t nb = ring_zones(a->rbuf, a->nt, a->p.envelope_lo,
                                   a->p.envelope_hi, &hh, &ew);
            if (nb == (size_t)-1) {
                wr_fail(WR_ENOMEM, "%s: out of memory", fn);
                return wr_an_fail(a, WR_ENOMEM);
            }
            /* samples -> local wavelengths: lambda = nt / k_c samples */
            double per = a->kc[i] / (double)a->nt;
            z.n_buffers = nb;
            z.spacing_ok = nb >= WR_MIN_BUFFERS;
            if (nb > 0) {
                z.halfheight_width_over_lambda = hh * per;
                z.zone_width_over_lambda = ew * per;
            }
            /* mean of the N consecutive centre-to-centre distances round
             * the ring: 2 pi / N exactly, i.e. k_c / N wavelengths */
            if (z.spacing_ok)
                z.ell_par_over_lambda = a->kc[i] / (double)nb;
        }
        out[i] = z;
    }
    return WR_OK;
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
    for (size_t i = 0; s == WR_OK && i < a->nr; i++) {
        ell_over_lambda[i] = z[i].ell_par_over_lambda;
        if (n_buffers)
            n_buffers[i] = z[i].n_buffers;
    }
    free(z);
    return s;
}
