/* Coarse-to-fine start of the FvK relaxer (include/wrinkle/relax.h,
 * wr_relax_create_from): the state of a relaxed handle carried to a new
 * grid of the same sheet, by spectral zero-padding (or truncation) in theta
 * and a natural cubic spline in r (GSL), field by field.
 *
 * Theta: the r2c spectrum of each ring, scaled by 1/nt_coarse, is copied
 * mode by mode up to the smaller half length; going up, the coarse Nyquist
 * mode is shared between +-q (halved), going down the fine Nyquist mode
 * keeps the cosine part of the coarse mode there (doubled real part), so a
 * band-limited ring is reproduced exactly at the coarse nodes.  R: each fine-theta
 * column is interpolated from the coarse radii to the fine radii (both span
 * [1, R_out]). */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include "relax_state.h"

/* Resample field fld of src in theta onto nt_f points: out[nr_c][nt_f]. */
static wr_status theta_resample(const wr_relax *src, size_t fld, size_t nt_f,
                                fftw_plan bwd, double *spec_f, double *out)
{
    const size_t nt_c = src->nt, nk_c = nt_c / 2 + 1, nk_f = nt_f / 2 + 1;
    double *spec_c = malloc(2 * nk_c * sizeof *spec_c);
    double *ring = malloc(nt_c * sizeof *ring);
    if (!spec_c || !ring) {
        free(spec_c);
        free(ring);
        return wr_fail(WR_ENOMEM, "wr_relax_create_from: out of memory");
    }
    for (size_t i = 0; i < src->nr; i++) {
        memcpy(ring, src->x + fld * src->n + i * nt_c, nt_c * sizeof *ring);
        fftw_execute_dft_r2c(src->fwd, ring, (fftw_complex *)spec_c);
        memset(spec_f, 0, 2 * nk_f * sizeof *spec_f);
        const size_t nq = nk_c < nk_f ? nk_c : nk_f;
        const double sc = 1.0 / (double)nt_c;
        for (size_t q = 0; q < nq; q++) {
            spec_f[2 * q] = sc * spec_c[2 * q];
            spec_f[2 * q + 1] = sc * spec_c[2 * q + 1];
        }
        if (nt_f > nt_c && nt_c % 2 == 0) { /* coarse Nyquist: +-q share it */
            spec_f[nt_c] *= 0.5;
            spec_f[nt_c + 1] *= 0.5;
        }
        if (nt_f < nt_c && nt_f % 2 == 0) { /* fine Nyquist: the cosine part */
            spec_f[nt_f] *= 2.0;
            spec_f[nt_f + 1] = 0.0;
        }
        fftw_execute_dft_c2r(bwd, (fftw_complex *)spec_f, out + i * nt_f);
    }
    free(spec_c);
    free(ring);
    return WR_OK;
}

/* Cubic spline in r of col[nr_c] (stride nt) at the fine radii. */
static wr_status radial_resample(const double *rc, size_t nr_c, const double *th,
                                 size_t nt, const double *rf, size_t nr_f,
                                 double *dst)
{
    gsl_interp *it = gsl_interp_alloc(gsl_interp_cspline, nr_c);
    gsl_interp_accel *acc = gsl_interp_accel_alloc();
    double *col = malloc(nr_c * sizeof *col);
    wr_status s = WR_OK;
    if (!it || !acc || !col)
        s = wr_fail(WR_ENOMEM, "wr_relax_create_from: out of memory");
    for (size_t j = 0; j < nt && s == WR_OK; j++) {
        for (size_t i = 0; i < nr_c; i++)
            col[i] = th[i * nt + j];
        if (gsl_interp_init(it, rc, col, nr_c) != GSL_SUCCESS) {
            s = wr_fail(WR_EFAILED, "wr_relax_create_from: spline set-up failed");
            break;
        }
        gsl_interp_accel_reset(acc);
        for (size_t i = 0; i < nr_f; i++) {
            double r = fmin(fmax(rf[i], rc[0]), rc[nr_c - 1]);
            double v;
            if (gsl_interp_eval_e(it, rc, col, r, acc, &v) != GSL_SUCCESS) {
                s = wr_fail(WR_EFAILED, "wr_relax_create_from: spline "
                            "evaluation failed at r = %g", r);
                break;
            }
            dst[i * nt + j] = v;
        }
    }
    free(col);
    gsl_interp_accel_free(acc);
    gsl_interp_free(it);
    return s;
}

wr_status wr_relax_create_from(const wr_relax *src, const wr_relax_options *o,
                               wr_relax **out)
{
    static const char *f = "wr_relax_create_from";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(src, f, "src"));
    WR_TRY(wr_check_ptr(o, f, "o"));
    if (src->nr < 4)
        return wr_fail(WR_EINVAL, "%s: the source grid has %zu radii", f,
                       src->nr);
    wr_relax *rx = NULL;
    wr_relax_options fo = *o; /* nr, ntheta 0: twice src's */
    if (!fo.nr)
        fo.nr = 2 * (src->nr - 1) + 1;
    if (!fo.ntheta)
        fo.ntheta = 2 * src->nt;
    WR_TRY(wr_relax_create(&src->p, &fo, &rx));
    const size_t nt_f = rx->nt, nk_f = nt_f / 2 + 1;
    double *th = malloc(src->nr * nt_f * sizeof *th);
    double *spec = fftw_malloc(nk_f * sizeof(fftw_complex));
    double *tr = fftw_malloc(nt_f * sizeof(double));
    double *x = malloc(3 * rx->n * sizeof *x);
    wr_status s = WR_OK;
    fftw_plan bwd = NULL;
    if (!th || !spec || !tr || !x)
        s = wr_fail(WR_ENOMEM, "%s: out of memory", f);
    if (s == WR_OK) {
        /* planned like the handles' own: serialise with other planning */
        bwd = fftw_plan_dft_c2r_1d((int)nt_f, (fftw_complex *)spec, tr,
                                   FFTW_ESTIMATE | FFTW_UNALIGNED |
                                       FFTW_DESTROY_INPUT);
        if (!bwd)
            s = wr_fail(WR_EFAILED, "%s: FFTW planning failed", f);
    }
    for (size_t fld = 0; fld < 3 && s == WR_OK; fld++) {
        s = theta_resample(src, fld, nt_f, bwd, spec, th);
        if (s == WR_OK)
            s = radial_resample(src->r, src->nr, th, nt_f, rx->r, rx->nr,
                                x + fld * rx->n);
    }
    if (s == WR_OK)
        s = wr_relax_set_state(rx, x, x + rx->n, x + 2 * rx->n);
    if (bwd)
        fftw_destroy_plan(bwd);
    fftw_free(spec);
    fftw_free(tr);
    free(th);
    free(x);
    if (s != WR_OK) {
        wr_relax_destroy(rx);
        return s;
    }
    *out = rx;
    return WR_OK;
}
