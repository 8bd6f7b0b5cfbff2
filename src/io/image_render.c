/* Synthetic photographs of a wrinkled sheet (image.h, "Synthetic
 * photographs"; docs/experiments.md): wr_image_render draws the reflected-
 * light image I = b g (1 + c S / max|S|) of a polar field zeta (S the slope
 * across the wrinkles, the slope along one lamp's direction, minus the
 * squared tilt, or zeta itself), darkens the drop r < r[0], blurs, adds
 * noise and clips; wr_polar_integrate_theta undoes the slope's weighting
 * of mode k by k on a polar profile read back from such an image.
 *
 * Equations: theta_hat . grad zeta = (1/r) d zeta/d theta, r_hat . grad
 * zeta = d zeta/dr, s . grad zeta = cos(theta - a) d zeta/dr - sin(theta -
 * a) (1/r) d zeta/d theta for s = (cos a, sin a); each ring's Fourier
 * series zeta_i(theta) = sum_k F_k e^{i k theta} / N is evaluated on M >= N
 * angles by a zero-padded inverse FFT (d/dtheta: F_k -> i k F_k);
 * d/dr by the 3-point Lagrange derivative on non-uniform radii.  The noise
 * is Box-Muller on two uniforms from splitmix64 of (seed, pixel). */
#include <fftw3.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define RENDER_MAX_PIXELS ((size_t)1 << 28)
#define RENDER_MAX_M ((size_t)1 << 20)

void wr_render_params_default(wr_render_params *p)
{
    if (!p)
        return;
    memset(p, 0, sizeof *p);
    p->width = 512;
    p->height = 512;
    p->cx = 255.5;
    p->cy = 255.5;
    p->scale = 40;
    p->light = WR_LIGHT_HOOP;
    p->light_angle = 0;
    p->contrast = 0.4;
    p->background = 0.5;
    p->dark = 0.08;
    p->gradient = 0.3;
    p->gradient_angle = 0.5;
    p->blur_px = 1;
    p->noise = 0.02;
    p->seed = 1;
}

/* x in [lo, hi] (and finite), else WR_EINVAL naming it. */
static wr_status check_range(const char *fn, const char *name, double x,
                             double lo, double hi)
{
    if (!(isfinite(x) && x >= lo && x <= hi))
        return wr_fail(WR_EINVAL, "%s: %s = %g must be in [%g, %g]", fn, name,
                       x, lo, hi);
    return WR_OK;
}

static wr_status check_params(const char *fn, const wr_render_params *p)
{
    if (p->width < 2 || p->height < 2 ||
        p->width > RENDER_MAX_PIXELS / p->height)
        return wr_fail(WR_EINVAL, "%s: image size %zu x %zu must be >= 2 x 2 "
                       "and <= 2^28 pixels", fn, p->width, p->height);
    WR_TRY(wr_check_finite(p->cx, fn, "cx"));
    WR_TRY(wr_check_finite(p->cy, fn, "cy"));
    if (!(isfinite(p->scale) && p->scale > 0 && p->scale <= 1e6))
        return wr_fail(WR_EINVAL, "%s: scale = %g pixels per unit of r must "
                       "be in (0, 1e6]", fn, p->scale);
    if ((int)p->light < (int)WR_LIGHT_HOOP || (int)p->light > (int)WR_LIGHT_HEIGHT)
        return wr_fail(WR_EINVAL, "%s: light = %d is not a wr_light (0..3)", fn,
                       (int)p->light);
    WR_TRY(wr_check_finite(p->light_angle, fn, "light_angle"));
    WR_TRY(wr_check_finite(p->gradient_angle, fn, "gradient_angle"));
    WR_TRY(check_range(fn, "contrast", p->contrast, 0, 1));
    if (!(isfinite(p->background) && p->background > 0 && p->background <= 1))
        return wr_fail(WR_EINVAL, "%s: background = %g must be in (0, 1]", fn,
                       p->background);
    WR_TRY(check_range(fn, "dark", p->dark, 0, 1));
    WR_TRY(check_range(fn, "gradient", p->gradient, 0, 1));
    WR_TRY(check_range(fn, "blur_px", p->blur_px, 0, 1e3));
    WR_TRY(check_range(fn, "noise", p->noise, 0, 1));
    return WR_OK;
}

static wr_status check_field(const char *fn, const double *zeta, size_t nr,
                             size_t ntheta, const double *r, size_t min_nr)
{
    if (nr < min_nr || ntheta < 4 || ntheta > ((size_t)1 << 24) ||
        nr > RENDER_MAX_PIXELS / ntheta)
        return wr_fail(WR_EINVAL, "%s: nr = %zu, ntheta = %zu: need nr >= %zu, "
                       "4 <= ntheta <= 2^24 and nr ntheta <= 2^28", fn, nr,
                       ntheta, min_nr);
    for (size_t i = 0; i < nr; i++)
        if (!(isfinite(r[i]) && r[i] > 0 && (i == 0 || r[i] > r[i - 1])))
            return wr_fail(WR_EINVAL, "%s: r[%zu] = %g: radii must be finite, "
                           "> 0 and strictly increasing", fn, i, r[i]);
    for (size_t q = 0; q < nr * ntheta; q++)
        if (!isfinite(zeta[q]))
            return wr_fail(WR_EINVAL, "%s: zeta[%zu][%zu] = %g is not finite", fn,
                           q / ntheta, q % ntheta, zeta[q]);
    return WR_OK;
}

/* Largest distance (pixels) from (cx, cy) to a corner of the image. */
static double corner_distance(const wr_render_params *p)
{
    double dx = fmax(fabs(p->cx), fabs((double)(p->width - 1) - p->cx));
    double dy = fmax(fabs(p->cy), fabs((double)(p->height - 1) - p->cy));
    return hypot(dx, dy);
}

/* Fine angle count: power of two >= ntheta and >= 4 pi rho (rho: pixels of
 * the outermost ring the image shows), at most RENDER_MAX_M. */
static size_t fine_count(size_t ntheta, double rho_px)
{
    size_t m = 16;
    while (m < RENDER_MAX_M && ((double)m < 4 * M_PI * rho_px || m < ntheta))
        m *= 2;
    return m < ntheta ? ntheta : m;
}

/* The per-ring spectra and fine-grid fields of one render. */
typedef struct fine_grid {
    size_t nr, nt, m, nk;
    double *z, *dth;       /* [nr][m]: zeta and d zeta/d theta on M angles */
    fftw_complex *spec;    /* [m/2 + 1] */
    double *ring;          /* [max(nt, m)] */
    fftw_plan fwd, bwd;
} fine_grid;

static void fine_free(fine_grid *f)
{
    if (f->fwd)
        fftw_destroy_plan(f->fwd);
    if (f->bwd)
        fftw_destroy_plan(f->bwd);
    fftw_free(f->spec);
    fftw_free(f->ring);
    free(f->z);
    free(f->dth);
}

/* zeta and d zeta/d theta of every ring on M angles (Fourier series). */
static wr_status fine_build(const char *fn, const double *zeta, size_t nr,
                            size_t nt, size_t m, int need_z, fine_grid *f)
{
    memset(f, 0, sizeof *f);
    f->nr = nr;
    f->nt = nt;
    f->m = m;
    f->nk = m / 2 + 1;
    size_t nkin = nt / 2 + 1, len = nt > m ? nt : m;
    size_t need = wr_bytes(wr_bytes(nr, m), (need_z ? 2 : 1) * sizeof(double));
    need = wr_bytes_add(need, wr_bytes(f->nk, sizeof(fftw_complex)));
    need = wr_bytes_add(need, wr_bytes(len, sizeof(double)));
    WR_TRY(wr_check_memory(fn, "the resampled rings", need));
    f->dth = malloc(nr * m * sizeof *f->dth);
    f->z = need_z ? malloc(nr * m * sizeof *f->z) : NULL;
    f->spec = fftw_malloc(f->nk * sizeof *f->spec);
    f->ring = fftw_malloc(len * sizeof *f->ring);
    if (!f->dth || (need_z && !f->z) || !f->spec || !f->ring) {
        fine_free(f);
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    }
    f->fwd = fftw_plan_dft_r2c_1d((int)nt, f->ring, f->spec, FFTW_ESTIMATE);
    f->bwd = fftw_plan_dft_c2r_1d((int)m, f->spec, f->ring, FFTW_ESTIMATE);
    if (!f->fwd || !f->bwd) {
        fine_free(f);
        return wr_fail(WR_EFAILED, "%s: FFTW planning failed", fn);
    }
    fftw_complex *in = fftw_malloc(nkin * sizeof *in);
    if (!in) {
        fine_free(f);
        return wr_fail(WR_ENOMEM, "%s: out of memory", fn);
    }
    const double inv = 1.0 / (double)nt;
    const int even = nt % 2 == 0;
    for (size_t i = 0; i < nr; i++) {
        memcpy(f->ring, zeta + i * nt, nt * sizeof *f->ring);
        fftw_execute(f->fwd); /* spec[0..nkin) */
        memcpy(in, f->spec, nkin * sizeof *in);
        for (int pass = need_z ? 0 : 1; pass < 2; pass++) {
            memset(f->spec, 0, f->nk * sizeof *f->spec);
            for (size_t k = 0; k < nkin; k++) {
                double re = in[k][0] * inv, im = in[k][1] * inv;
                int nyq = even && k == nt / 2;
                if (pass == 0) { /* zeta: the Nyquist mode split in two */
                    f->spec[k][0] = nyq && m > nt ? 0.5 * re : re;
                    f->spec[k][1] = nyq && m > nt ? 0.5 * im : im;
                } else if (!nyq) { /* i k F_k */
                    f->spec[k][0] = -(double)k * im;
                    f->spec[k][1] = (double)k * re;
                }
            }
            fftw_execute(f->bwd); /* ring[0..m) */
            memcpy((pass == 0 ? f->z : f->dth) + i * m, f->ring,
                   m * sizeof *f->ring);
        }
    }
    fftw_free(in);
    return WR_OK;
}

/* d f/dr at ring i of rows f[nr][m], column l: 3-point Lagrange derivative
 * (one-sided at the ends; 2 points if nr == 2). */
static double d_dr(const double *f, const double *r, size_t nr, size_t m,
                   size_t i, size_t l)
{
    if (nr == 2)
        return (f[m + l] - f[l]) / (r[1] - r[0]);
    size_t a = i == 0 ? 0 : i == nr - 1 ? nr - 3 : i - 1;
    double x0 = r[a], x1 = r[a + 1], x2 = r[a + 2], x = r[i];
    double f0 = f[a * m + l], f1 = f[(a + 1) * m + l], f2 = f[(a + 2) * m + l];
    /* derivative of the Lagrange parabola through the three points at x */
    double c0 = (2 * x - x1 - x2) / ((x0 - x1) * (x0 - x2));
    double c1 = (2 * x - x0 - x2) / ((x1 - x0) * (x1 - x2));
    double c2 = (2 * x - x0 - x1) / ((x2 - x0) * (x2 - x1));
    return c0 * f0 + c1 * f1 + c2 * f2;
}

/* S[nr][m] (into f->dth) for the light model; returns max|S|. */
static double shading(fine_grid *f, const double *r, const wr_render_params *p)
{
    const size_t nr = f->nr, m = f->m;
    double smax = 0;
    double *s = f->dth;
    for (size_t i = 0; i < nr; i++) {
        for (size_t l = 0; l < m; l++) {
            double th = 2 * M_PI * (double)l / (double)m;
            double st = f->dth[i * m + l] / r[i], v = st;
            if (p->light == WR_LIGHT_LAMP || p->light == WR_LIGHT_TILT) {
                double sr = d_dr(f->z, r, nr, m, i, l);
                v = p->light == WR_LIGHT_LAMP
                        ? cos(th - p->light_angle) * sr - sin(th - p->light_angle) * st
                        : -(sr * sr + st * st);
            } else if (p->light == WR_LIGHT_HEIGHT) {
                v = f->z[i * m + l];
            }
            s[i * m + l] = v;
            if (fabs(v) > smax)
                smax = fabs(v);
        }
    }
    return smax;
}

/* S at radius rho (r[0] <= rho <= r[nr-1]) and angle th in [0, 2 pi). */
static double sample(const double *s, const double *r, size_t nr, size_t m,
                     double rho, double th)
{
    size_t lo = 0, hi = nr - 1; /* r[lo] <= rho <= r[hi] */
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (r[mid] <= rho)
            lo = mid;
        else
            hi = mid;
    }
    double t = (rho - r[lo]) / (r[hi] - r[lo]);
    double u = th / (2 * M_PI) * (double)m;
    size_t l0 = (size_t)floor(u);
    double w = u - (double)l0;
    l0 %= m;
    size_t l1 = (l0 + 1) % m;
    double a = (1 - w) * s[lo * m + l0] + w * s[lo * m + l1];
    double b = (1 - w) * s[hi * m + l0] + w * s[hi * m + l1];
    return (1 - t) * a + t * b;
}

static uint64_t splitmix64(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

/* A standard normal variate for pixel q of the stream `seed`. */
static double normal_at(uint64_t seed, uint64_t q)
{
    uint64_t a = splitmix64(seed ^ splitmix64(2 * q));
    uint64_t b = splitmix64(seed ^ splitmix64(2 * q + 1));
    double u1 = ((double)(a >> 11) + 0.5) / 9007199254740992.0; /* (0, 1) */
    double u2 = (double)(b >> 11) / 9007199254740992.0;
    return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

wr_status wr_image_render(const double *zeta, size_t nr, size_t ntheta,
                          const double *r, const wr_render_params *p,
                          double *img)
{
    const char *fn = "wr_image_render";
    WR_TRY(wr_check_ptr(zeta, fn, "zeta"));
    WR_TRY(wr_check_ptr(r, fn, "r"));
    WR_TRY(wr_check_ptr(p, fn, "p"));
    WR_TRY(wr_check_ptr(img, fn, "img"));
    WR_TRY(check_params(fn, p));
    WR_TRY(check_field(fn, zeta, nr, ntheta, r, 2));
    double rho = fmin(r[nr - 1] * p->scale, corner_distance(p));
    size_t m = fine_count(ntheta, rho);
    fine_grid f;
    int need_z = p->light != WR_LIGHT_HOOP;
    WR_TRY(fine_build(fn, zeta, nr, ntheta, m, need_z, &f));
    double smax = shading(&f, r, p);
    const double *s = f.dth;
    const double amp = smax > 0 ? p->contrast / smax : 0;
    const size_t w = p->width, h = p->height;
    const double xm = 0.5 * (double)(w - 1), ym = 0.5 * (double)(h - 1);
    const double span = (double)(w > h ? w : h) - 1;
    const double gx = p->gradient * cos(p->gradient_angle) / span;
    const double gy = p->gradient * sin(p->gradient_angle) / span;
    const double r0 = r[0], r1 = r[nr - 1];
    for (size_t y = 0; y < h; y++) {
        for (size_t x = 0; x < w; x++) {
            double dx = ((double)x - p->cx) / p->scale;
            double dy = ((double)y - p->cy) / p->scale;
            double g = 1 + gx * ((double)x - xm) + gy * ((double)y - ym);
            double rho_u = hypot(dx, dy), v;
            if (rho_u < r0) {
                v = p->dark;
            } else if (rho_u > r1) {
                v = p->background;
            } else {
                double th = atan2(dy, dx);
                if (th < 0)
                    th += 2 * M_PI;
                if (th >= 2 * M_PI)
                    th = 0;
                v = p->background * (1 + amp * sample(s, r, nr, m, rho_u, th));
            }
            img[y * w + x] = g * v;
        }
    }
    fine_free(&f);
    if (p->blur_px > 0)
        WR_TRY(wr_image_blur(img, w, h, p->blur_px, img));
    for (size_t q = 0; q < w * h; q++) {
        double v = img[q];
        if (p->noise > 0)
            v += p->noise * normal_at((uint64_t)p->seed, (uint64_t)q);
        img[q] = v < 0 ? 0 : v > 1 ? 1 : v;
    }
    return WR_OK;
}

wr_status wr_polar_integrate_theta(const double *in, size_t nr, size_t ntheta,
                                   const double *r, double *out)
{
    const char *fn = "wr_polar_integrate_theta";
    WR_TRY(wr_check_ptr(in, fn, "in"));
    WR_TRY(wr_check_ptr(r, fn, "r"));
    WR_TRY(wr_check_ptr(out, fn, "out"));
    WR_TRY(check_field(fn, in, nr, ntheta, r, 1));
    size_t nk = ntheta / 2 + 1;
    WR_TRY(wr_check_memory(fn, "a ring and its spectrum",
                           wr_bytes_add(wr_bytes(ntheta, sizeof(double)),
                                        wr_bytes(nk, sizeof(fftw_complex)))));
    double *ring = fftw_malloc(ntheta * sizeof *ring);
    fftw_complex *spec = fftw_malloc(nk * sizeof *spec);
    fftw_plan fwd = NULL, bwd = NULL;
    wr_status st = WR_OK;
    if (!ring || !spec) {
        st = wr_fail(WR_ENOMEM, "%s: out of memory", fn);
        goto done;
    }
    fwd = fftw_plan_dft_r2c_1d((int)ntheta, ring, spec, FFTW_ESTIMATE);
    bwd = fftw_plan_dft_c2r_1d((int)ntheta, spec, ring, FFTW_ESTIMATE);
    if (!fwd || !bwd) {
        st = wr_fail(WR_EFAILED, "%s: FFTW planning failed", fn);
        goto done;
    }
    for (size_t i = 0; i < nr; i++) {
        memcpy(ring, in + i * ntheta, ntheta * sizeof *ring);
        fftw_execute(fwd);
        spec[0][0] = spec[0][1] = 0;
        for (size_t k = 1; k < nk; k++) {
            /* F_k r / (i k N) = -i F_k r / (k N) */
            double c = r[i] / ((double)k * (double)ntheta);
            double re = spec[k][0], im = spec[k][1];
            spec[k][0] = im * c;
            spec[k][1] = -re * c;
        }
        if (ntheta % 2 == 0)
            spec[nk - 1][0] = spec[nk - 1][1] = 0;
        fftw_execute(bwd);
        memcpy(out + i * ntheta, ring, ntheta * sizeof *ring);
    }
done:
    if (fwd)
        fftw_destroy_plan(fwd);
    if (bwd)
        fftw_destroy_plan(bwd);
    fftw_free(ring);
    fftw_free(spec);
    return st;
}
