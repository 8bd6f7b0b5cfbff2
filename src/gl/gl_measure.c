/* Measurements on a complex wrinkle amplitude Psi (docs/theory.md Sec. 7, gl.h):
 * winding per ring, phase defects (plaquettes with net winding +-1),
 * azimuthal modulation length of |Psi| per ring, and Eq. 17 at the grid
 * radii. */
#include <stdlib.h>
#include <string.h>

#include "gl_private.h"

/* Phase increment from a to b wrapped into (-pi, pi]. */
static double dphase(double complex a, double complex b)
{
    return carg(b * conj(a));
}

wr_status wr_gl_winding(const wr_grid *g, const double complex *psi,
                        int *winding)
{
    static const char *f = "wr_gl_winding";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    WR_TRY(wr_check_ptr(winding, f, "winding"));
    size_t nt = g->ntheta;
    for (size_t i = 0; i < g->nr; i++) {
        const double complex *p = psi + i * nt;
        double s = 0.0;
        for (size_t j = 0; j < nt; j++)
            s += dphase(p[j], p[(j + 1) % nt]);
        winding[i] = (int)lround(s / (2.0 * M_PI)) * (int)g->sector;
    }
    return WR_OK;
}

wr_status wr_gl_defects(const wr_grid *g, const double complex *psi,
                        wr_gl_defect *out, size_t cap, size_t *count)
{
    static const char *f = "wr_gl_defects";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    WR_TRY(wr_check_ptr(count, f, "count"));
    if (cap > 0)
        WR_TRY(wr_check_ptr(out, f, "out"));
    size_t nt = g->ntheta, n = 0;
    double dth = 2.0 * M_PI / (double)g->sector / (double)nt;
    for (size_t i = 0; i + 1 < g->nr; i++) {
        const double complex *a = psi + i * nt, *b = psi + (i + 1) * nt;
        for (size_t j = 0; j < nt; j++) {
            size_t jp = (j + 1) % nt;
            double s = dphase(a[j], b[j]) + dphase(b[j], b[jp]) +
                       dphase(b[jp], a[jp]) + dphase(a[jp], a[j]);
            long c = lround(s / (2.0 * M_PI));
            if (c == 0)
                continue;
            if (n < cap) {
                out[n].r = 0.5 * (g->r[i] + g->r[i + 1]);
                out[n].theta = ((double)j + 0.5) * dth;
                out[n].charge = (int)c;
            }
            n++;
        }
    }
    *count = n;
    return WR_OK;
}

wr_status wr_gl_modulation_length(const wr_grid *g, const double complex *psi,
                                  double *ell, double *mode)
{
    static const char *f = "wr_gl_modulation_length";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(psi, f, "psi"));
    WR_TRY(wr_check_ptr(ell, f, "ell"));
    size_t nt = g->ntheta, nr = g->nr;
    double complex *buf = wr_grid_priv_alloc(nr * nt);
    if (!buf)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    for (size_t k = 0; k < nr * nt; k++)
        buf[k] = creal(psi[k]) * creal(psi[k]) + cimag(psi[k]) * cimag(psi[k]);
    fftw_execute_dft(g->fwd, (fftw_complex *)buf, (fftw_complex *)buf);
    for (size_t i = 0; i < nr; i++) {
        const double complex *c = buf + i * nt;
        double mean = cabs(c[0]), best = 0.0;
        size_t jb = 0;
        for (size_t j = 1; j <= nt / 2; j++)
            if (cabs(c[j]) > best) {
                best = cabs(c[j]);
                jb = j;
            }
        double p = (double)jb * (double)g->sector;
        /* contrast 2 |c_p| / c_0 below WR_GL_MIN_CONTRAST: unmodulated */
        int ok = mean > 0 && 2.0 * best >= WR_GL_MIN_CONTRAST * mean;
        ell[i] = ok ? 2.0 * M_PI * g->r[i] / p : NAN;
        if (mode)
            mode[i] = mean > 0 && best > 1e-12 * mean ? p : NAN;
    }
    wr_grid_priv_free(buf);
    return WR_OK;
}

wr_status wr_gl_ell_par_eq17(const wr_gl *gl, double *ell)
{
    static const char *f = "wr_gl_ell_par_eq17";
    WR_TRY(wr_check_ptr(gl, f, "gl"));
    WR_TRY(wr_check_ptr(ell, f, "ell"));
    const wr_grid *g = gl->g;
    for (size_t i = 0; i < g->nr; i++) {
        double v = NAN;
        if (isfinite(gl->dlogphi[i]) &&
            wr_ell_par_covariant(gl->B, gl->K, gl->sigma_rr[i], 1.0 / g->r[i],
                                 gl->dlogphi[i], &v) != WR_OK)
            v = NAN;
        ell[i] = v;
    }
    wr_clear_error();
    return WR_OK;
}
