/* Polar grid: radii, trapezoid-in-r x rectangle-in-theta quadrature,
 * spectral d_theta with FFTW plans over all rings (docs/theory.md Sec. 5).
 * See include/wrinkle/grid.h for the rule and the thread-safety contract. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "grid_private.h"

wr_status wr_grid_params_default(wr_grid_params *p)
{
    WR_TRY(wr_check_ptr(p, "wr_grid_params_default", "p"));
    memset(p, 0, sizeof *p);
    p->nr = 64;
    p->ntheta = 256;
    p->r_min = 1.0;
    p->r_max = 2.0;
    p->sector = 1;
    return WR_OK;
}

static wr_status validate(const wr_grid_params *p)
{
    static const char *f = "wr_grid_create";
    WR_TRY(wr_check_ptr(p, f, "params"));
    if (p->nr < 2)
        return wr_fail(WR_EINVAL, "%s: nr = %zu must be >= 2", f, p->nr);
    if (p->ntheta < 4)
        return wr_fail(WR_EINVAL, "%s: ntheta = %zu must be >= 4", f,
                       p->ntheta);
    if (p->ntheta > (size_t)INT32_MAX || p->nr > (size_t)INT32_MAX ||
        p->nr > SIZE_MAX / p->ntheta / sizeof(fftw_complex))
        return wr_fail(WR_EINVAL, "%s: grid %zu x %zu is too large", f, p->nr,
                       p->ntheta);
    if (p->plan_measure != 0 && p->plan_measure != 1)
        return wr_fail(WR_EINVAL, "%s: plan_measure = %d must be 0 or 1", f,
                       p->plan_measure);
    if (p->sector > 1024)
        return wr_fail(WR_EINVAL, "%s: sector = %u must be <= 1024", f,
                       p->sector);
    if (p->radii) {
        for (size_t i = 0; i < p->nr; i++) {
            if (!isfinite(p->radii[i]) || !(p->radii[i] > 0))
                return wr_fail(WR_EINVAL, "%s: radii[%zu] = %g must be finite "
                               "and > 0", f, i, p->radii[i]);
            if (i > 0 && !(p->radii[i] > p->radii[i - 1]))
                return wr_fail(WR_EINVAL, "%s: radii must be strictly "
                               "increasing (radii[%zu] = %g <= radii[%zu] = "
                               "%g)", f, i, p->radii[i], i - 1,
                               p->radii[i - 1]);
        }
    } else {
        WR_TRY(wr_check_positive(p->r_min, f, "r_min"));
        WR_TRY(wr_check_finite(p->r_max, f, "r_max"));
        if (!(p->r_max > p->r_min))
            return wr_fail(WR_EINVAL, "%s: r_max = %g must exceed r_min = %g",
                           f, p->r_max, p->r_min);
    }
    return WR_OK;
}

static void fill_geometry(wr_grid *g, const wr_grid_params *p)
{
    size_t nr = g->nr, nt = g->ntheta;
    for (size_t i = 0; i < nr; i++)
        g->r[i] = p->radii ? p->radii[i]
                           : (i + 1 == nr ? p->r_max
                                          : p->r_min + (p->r_max - p->r_min) *
                                                (double)i / (double)(nr - 1));
    for (size_t i = 0; i + 1 < nr; i++)
        g->h[i] = g->r[i + 1] - g->r[i];
    for (size_t i = 0; i < nr; i++)
        g->w[i] = 0.5 * ((i > 0 ? g->h[i - 1] : 0.0) +
                         (i + 1 < nr ? g->h[i] : 0.0));
    for (size_t j = 0; j < nt; j++) {
        double n = j < (nt + 1) / 2 ? (double)j : (double)j - (double)nt;
        if (nt % 2 == 0 && j == nt / 2)
            n = 0.0;
        g->kn[j] = (double)g->sector * n;
    }
    g->q = 2.0 * M_PI / (double)nt;
}

/* Allocation of a valid p (saturating at SIZE_MAX). */
static size_t grid_bytes(const wr_grid_params *p)
{
    size_t b = sizeof(wr_grid);
    b = wr_bytes_add(b, wr_bytes(3 * p->nr - 1, sizeof(double)));
    b = wr_bytes_add(b, wr_bytes(p->ntheta, sizeof(double)));
    return wr_bytes_add(b, wr_bytes(wr_bytes(p->nr, p->ntheta),
                                    sizeof(fftw_complex)));
}

wr_status wr_grid_memory_bytes(const wr_grid_params *p, size_t *bytes)
{
    WR_TRY(wr_check_ptr(bytes, "wr_grid_memory_bytes", "bytes"));
    WR_TRY(validate(p));
    *bytes = grid_bytes(p);
    return WR_OK;
}

wr_status wr_grid_create(const wr_grid_params *p, wr_grid **out)
{
    static const char *f = "wr_grid_create";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(validate(p));
    WR_TRY(wr_check_memory(f, "the grid", grid_bytes(p)));
    wr_grid *g = calloc(1, sizeof *g);
    if (!g)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    g->nr = p->nr;
    g->ntheta = p->ntheta;
    g->sector = p->sector > 1 ? p->sector : 1;
    g->r = malloc(g->nr * sizeof *g->r);
    g->w = malloc(g->nr * sizeof *g->w);
    g->h = malloc((g->nr - 1) * sizeof *g->h);
    g->kn = malloc(g->ntheta * sizeof *g->kn);
    g->scratch = fftw_malloc(g->nr * g->ntheta * sizeof(fftw_complex));
    if (!g->r || !g->w || !g->h || !g->kn || !g->scratch) {
        wr_grid_destroy(g);
        return wr_fail(WR_ENOMEM, "%s: out of memory for a %zu x %zu grid", f,
                       p->nr, p->ntheta);
    }
    fill_geometry(g, p);
    int n = (int)g->ntheta;
    unsigned flags = (p->plan_measure ? FFTW_MEASURE : FFTW_ESTIMATE);
    g->plan_flags = flags;
    g->fwd = fftw_plan_many_dft(1, &n, (int)g->nr, g->scratch, NULL, 1, n,
                                g->scratch, NULL, 1, n, FFTW_FORWARD, flags);
    g->bwd = fftw_plan_many_dft(1, &n, (int)g->nr, g->scratch, NULL, 1, n,
                                g->scratch, NULL, 1, n, FFTW_BACKWARD, flags);
    if (!g->fwd || !g->bwd) {
        wr_grid_destroy(g);
        return wr_fail(WR_EFAILED, "%s: FFTW could not plan %zu transforms of "
                       "length %zu", f, p->nr, p->ntheta);
    }
    *out = g;
    return WR_OK;
}

void wr_grid_destroy(wr_grid *g)
{
    if (!g)
        return;
    if (g->fwd)
        fftw_destroy_plan(g->fwd);
    if (g->bwd)
        fftw_destroy_plan(g->bwd);
    fftw_free(g->scratch);
    free(g->r);
    free(g->w);
    free(g->h);
    free(g->kn);
    free(g);
}

size_t wr_grid_nr(const wr_grid *g) { return g ? g->nr : 0; }
size_t wr_grid_ntheta(const wr_grid *g) { return g ? g->ntheta : 0; }
unsigned wr_grid_sector(const wr_grid *g) { return g ? g->sector : 0; }
const double *wr_grid_radii(const wr_grid *g) { return g ? g->r : NULL; }
const double *wr_grid_weights(const wr_grid *g) { return g ? g->w : NULL; }
double wr_grid_qtheta(const wr_grid *g) { return g ? g->q : 0.0; }

double wr_grid_theta(const wr_grid *g, size_t j)
{
    if (!g)
        return 0.0;
    return 2.0 * M_PI / (double)g->sector * (double)j / (double)g->ntheta;
}

double wr_grid_wavenumber(const wr_grid *g, size_t j)
{
    return (g && j < g->ntheta) ? g->kn[j] : 0.0;
}

wr_status wr_grid_integrate(const wr_grid *g, const double *f, double *value)
{
    static const char *fn = "wr_grid_integrate";
    WR_TRY(wr_check_ptr(g, fn, "grid"));
    WR_TRY(wr_check_ptr(f, fn, "f"));
    WR_TRY(wr_check_ptr(value, fn, "value"));
    double s = 0.0;
    for (size_t i = 0; i < g->nr; i++) {
        double ring = 0.0;
        for (size_t j = 0; j < g->ntheta; j++)
            ring += f[i * g->ntheta + j];
        s += g->w[i] * ring;
    }
    s *= g->q;
    if (!isfinite(s))
        return wr_fail(WR_ENUMERIC, "%s: the integral is not finite", fn);
    *value = s;
    return WR_OK;
}

void wr_grid_priv_dtheta(const wr_grid *g, double complex *buf)
{
    fftw_complex *b = (fftw_complex *)buf;
    size_t nt = g->ntheta;
    double scale = 1.0 / (double)nt;
    fftw_execute_dft(g->fwd, b, b);
    for (size_t i = 0; i < g->nr; i++) {
        double complex *row = buf + i * nt;
        for (size_t j = 0; j < nt; j++) {
            double k = g->kn[j] * scale; /* row *= i k, in real arithmetic */
            row[j] = CMPLX(-k * cimag(row[j]), k * creal(row[j]));
        }
    }
    fftw_execute_dft(g->bwd, b, b);
}

double complex *wr_grid_priv_alloc(size_t n)
{
    return (double complex *)fftw_malloc(n * sizeof(fftw_complex));
}

void wr_grid_priv_free(double complex *p) { fftw_free(p); }

wr_status wr_grid_dtheta(wr_grid *g, const double complex *in,
                         double complex *out)
{
    static const char *fn = "wr_grid_dtheta";
    WR_TRY(wr_check_ptr(g, fn, "grid"));
    WR_TRY(wr_check_ptr(in, fn, "in"));
    WR_TRY(wr_check_ptr(out, fn, "out"));
    size_t n = g->nr * g->ntheta;
    double complex *s = (double complex *)g->scratch;
    memmove(s, in, n * sizeof *s);
    wr_grid_priv_dtheta(g, s);
    memcpy(out, s, n * sizeof *s);
    return WR_OK;
}
