/* Ginzburg-Landau functional objects: options, background fields (Lame TFT
 * fields of Sec. 2 with |sigma_tt| = 2 sqrt(BK) of Eq. 9 and m_bar of
 * Eq. 11, or caller-supplied arrays for any geometry, Eq. 18); the terms
 * of the discrete energy of gl.h build their per-ring coefficients from
 * them (the table of gl_terms.c). */
#include <stdlib.h>
#include <string.h>

#include "gl_term.h"

wr_status wr_gl_options_default(wr_gl_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_gl_options_default", "o"));
    memset(o, 0, sizeof *o);
    /* the forms the quadratic-response test selects (docs/gl.md) */
    o->um_form = WR_GL_UM_EXACT;
    o->msq = WR_GL_MSQ_MBAR;
    o->hoop = WR_GL_HOOP_NONLOCAL;
    o->hoop_strain = WR_GL_HOOP_EXACT;
    o->shear = WR_GL_SHEAR_NONE;
    o->weight_m = o->weight_psi = o->weight_nonlin = 1.0;
    o->bc_inner = o->bc_outer = WR_GL_BC_NATURAL;
    o->um_prefactor = WR_GL_UM_PREF_SI;
    o->psi_prefactor = WR_GL_PSI_PREF_SI;
    return WR_OK;
}

wr_status wr_gl_options_published(wr_gl_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_gl_options_published", "o"));
    o->um_form = WR_GL_UM_COVARIANT;
    o->hoop = WR_GL_HOOP_RING;
    o->hoop_strain = WR_GL_HOOP_EXPANDED;
    o->um_prefactor = WR_GL_UM_PREF_EQ10;
    o->psi_prefactor = WR_GL_PSI_PREF_EQ16;
    o->shear = WR_GL_SHEAR_EQ15;
    return WR_OK;
}

static wr_status check_enum(int v, int max, const char *name)
{
    if (v < 0 || v > max)
        return wr_fail(WR_EINVAL, "wr_gl_create: options.%s = %d is not a "
                       "valid choice (0..%d)", name, v, max);
    return WR_OK;
}

static wr_status check_weight(double w, const char *name)
{
    if (!isfinite(w) || w < 0)
        return wr_fail(WR_EINVAL, "wr_gl_create: options.%s = %g must be "
                       "finite and >= 0", name, w);
    return WR_OK;
}

static wr_status validate_options(const wr_gl_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_gl_create", "options"));
    if (o->carrier < 1)
        return wr_fail(WR_EINVAL, "wr_gl_create: options.carrier = %d must "
                       "be an integer >= 1", o->carrier);
    WR_TRY(check_enum((int)o->um_form, 1, "um_form"));
    WR_TRY(check_enum((int)o->msq, 1, "msq"));
    WR_TRY(check_enum((int)o->hoop, 2, "hoop"));
    WR_TRY(check_enum((int)o->hoop_strain, 1, "hoop_strain"));
    WR_TRY(check_enum((int)o->shear, 2, "shear"));
    WR_TRY(check_enum((int)o->bc_inner, 1, "bc_inner"));
    WR_TRY(check_enum((int)o->bc_outer, 1, "bc_outer"));
    WR_TRY(check_enum((int)o->um_prefactor, 1, "um_prefactor"));
    WR_TRY(check_enum((int)o->psi_prefactor, 1, "psi_prefactor"));
    if (!isfinite(o->eta) || o->eta < 0)
        return wr_fail(WR_EINVAL, "wr_gl_create: options.eta = %g must be "
                       "finite and >= 0", o->eta);
    WR_TRY(check_weight(o->weight_m, "weight_m"));
    WR_TRY(check_weight(o->weight_psi, "weight_psi"));
    WR_TRY(check_weight(o->weight_nonlin, "weight_nonlin"));
    return WR_OK;
}

static wr_status check_array(const double *a, size_t n, const char *name,
                             int allow_zero)
{
    WR_TRY(wr_check_ptr(a, "wr_gl_create", name));
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i]) || a[i] < 0 || (!allow_zero && a[i] == 0))
            return wr_fail(WR_EINVAL, "wr_gl_create: background %s[%zu] = %g "
                           "must be finite and %s", name, i, a[i],
                           allow_zero ? ">= 0" : "> 0");
    return WR_OK;
}

static wr_status validate_background(const wr_gl_background *bg, size_t nr)
{
    static const char *f = "wr_gl_create";
    WR_TRY(wr_check_ptr(bg, f, "background"));
    WR_TRY(wr_check_positive(bg->B, f, "background B"));
    WR_TRY(wr_check_positive(bg->K, f, "background K"));
    WR_TRY(wr_check_positive(bg->Y, f, "background Y"));
    WR_TRY(check_array(bg->sigma_rr, nr, "sigma_rr", 0));
    WR_TRY(check_array(bg->phi2, nr, "phi2", 1));
    WR_TRY(check_array(bg->sigma_tt_abs, nr, "sigma_tt_abs", 1));
    WR_TRY(check_array(bg->m_bar, nr, "m_bar", 0));
    return WR_OK;
}

void wr_gl_destroy(wr_gl *gl)
{
    if (!gl)
        return;
    double *arrs[] = {gl->sigma_rr, gl->phi2, gl->stt, gl->mbar,
                      gl->dlogphi, gl->gbad};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++)
        free(arrs[k]);
    if (gl->rfwd)
        fftw_destroy_plan(gl->rfwd);
    if (gl->rbwd)
        fftw_destroy_plan(gl->rbwd);
    if (gl->rfwd_oop)
        fftw_destroy_plan(gl->rfwd_oop);
    fftw_plan pcp[4] = {gl->pc_fa, gl->pc_fb, gl->pc_ba, gl->pc_bb};
    for (int k = 0; k < 4; k++)
        if (pcp[k])
            fftw_destroy_plan(pcp[k]);
    wr_grid_priv_free(gl->dpsi);
    wr_grid_priv_free(gl->tacc);
    wr_gl_terms_destroy(gl);
    free(gl);
}

/* Row stride of the scratch fields: ntheta rounded up to 4 complex values
 * (64 bytes). */
static size_t scratch_ld(size_t nt) { return (nt + 3) / 4 * 4; }

static wr_status alloc_arrays(wr_gl *gl, size_t nr, size_t nt,
                              unsigned flags)
{
    double **arrs[] = {&gl->sigma_rr, &gl->phi2, &gl->stt, &gl->mbar,
                       &gl->dlogphi, &gl->gbad};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++)
        if (!(*arrs[k] = calloc(nr, sizeof(double))))
            return wr_fail(WR_ENOMEM, "wr_gl_create: out of memory");
    gl->ld = scratch_ld(nt);
    gl->dpsi = wr_grid_priv_alloc(nr * gl->ld);
    gl->tacc = wr_grid_priv_alloc(nr * gl->ld);
    if (!gl->dpsi || !gl->tacc)
        return wr_fail(WR_ENOMEM, "wr_gl_create: out of memory for scratch "
                       "(%zu x %zu)", nr, nt);
    /* Per-ring plans, executed inside the OpenMP ring loop: single-threaded
     * whatever the caller asked FFTW for (restored afterwards). */
    int nth = fftw_planner_nthreads();
    if (nth > 1)
        fftw_plan_with_nthreads(1);
    fftw_complex *b = (fftw_complex *)gl->dpsi;
    gl->rfwd = fftw_plan_dft_1d((int)nt, b, b, FFTW_FORWARD, flags);
    gl->rbwd = fftw_plan_dft_1d((int)nt, b, b, FFTW_BACKWARD, flags);
    fftw_complex *src = (fftw_complex *)gl->tacc;
    gl->rfwd_oop = fftw_plan_dft_1d((int)nt, src, b, FFTW_FORWARD, flags);
    gl->oop_align = fftw_alignment_of((double *)src);
    wr_status ps = wr_gl_pc_plan(gl);
    if (nth > 1)
        fftw_plan_with_nthreads(nth);
    if (!gl->rfwd || !gl->rbwd || !gl->rfwd_oop)
        return wr_fail(WR_EFAILED, "wr_gl_create: FFTW planning failed");
    return ps;
}

/* psi_scale (gl.h), once per object. */
static void precompute(wr_gl *gl)
{
    const wr_grid *g = gl->g;
    double ma = (double)gl->o.carrier, smax = 0.0;
    for (size_t i = 0; i < g->nr; i++)
        smax = fmax(smax, 2.0 * g->r[i] * sqrt(gl->phi2[i]) / ma);
    gl->psi_scale = smax > 0 ? smax : 1.0;
}

/* Allocation of wr_gl_create on g (saturating at SIZE_MAX), with the
 * terms' own objects for options o (NULL: without them) on a sheet out to
 * r_out. */
static size_t gl_bytes(const wr_grid *g, const wr_gl_options *o, double r_out)
{
    size_t b = wr_bytes_add(sizeof(wr_gl), wr_bytes(6 * g->nr, sizeof(double)));
    b = wr_bytes_add(b, wr_gl_terms_bytes(g, o, r_out));
    return wr_bytes_add(b, wr_bytes(wr_bytes(g->nr, scratch_ld(g->ntheta)),
                                    2 * sizeof(double complex)));
}

wr_status wr_gl_memory_bytes(const wr_grid *g, size_t *bytes)
{
    WR_TRY(wr_check_ptr(g, "wr_gl_memory_bytes", "grid"));
    WR_TRY(wr_check_ptr(bytes, "wr_gl_memory_bytes", "bytes"));
    *bytes = gl_bytes(g, NULL, 0.0);
    return WR_OK;
}

wr_status wr_gl_memory_bytes_for(const wr_grid *g, const wr_gl_options *o,
                                 double r_out, size_t *bytes)
{
    static const char *f = "wr_gl_memory_bytes_for";
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_check_ptr(o, f, "options"));
    WR_TRY(wr_check_ptr(bytes, f, "bytes"));
    *bytes = gl_bytes(g, o, r_out);
    return WR_OK;
}

wr_status wr_gl_create(const wr_grid *g, const wr_gl_background *bg,
                       const wr_gl_options *o, wr_gl **out)
{
    static const char *f = "wr_gl_create";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(validate_options(o));
    WR_TRY(validate_background(bg, g->nr));
    size_t need = gl_bytes(g, o, bg->r_out);
    WR_TRY(wr_check_memory(f, "the GL functional", need));
    wr_gl *gl = calloc(1, sizeof *gl);
    if (!gl)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    gl->g = g;
    gl->o = *o;
    gl->B = bg->B;
    gl->K = bg->K;
    gl->Y = bg->Y;
    gl->fused = 1;
    wr_status s = alloc_arrays(gl, g->nr, g->ntheta, g->plan_flags);
    if (s != WR_OK) {
        wr_gl_destroy(gl);
        return s;
    }
    size_t nb = g->nr * sizeof(double);
    memcpy(gl->sigma_rr, bg->sigma_rr, nb);
    memcpy(gl->phi2, bg->phi2, nb);
    memcpy(gl->stt, bg->sigma_tt_abs, nb);
    memcpy(gl->mbar, bg->m_bar, nb);
    for (size_t i = 0; i < g->nr; i++)
        gl->dlogphi[i] = bg->dlogphi ? bg->dlogphi[i] : NAN;
    precompute(gl);
    if ((s = wr_gl_terms_create(gl, bg)) != WR_OK) {
        wr_gl_destroy(gl);
        return s;
    }
    *out = gl;
    return WR_OK;
}

wr_status wr_gl_create_lame(const wr_grid *g, const wr_params *p,
                            const wr_gl_options *o, wr_gl **out)
{
    static const char *f = "wr_gl_create_lame";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(g, f, "grid"));
    WR_TRY(wr_params_validate(p));
    size_t nr = g->nr;
    if (g->r[0] < 1.0 || g->r[nr - 1] > p->r_out)
        return wr_fail(WR_EDOMAIN, "%s: grid radii [%g, %g] are not inside "
                       "the sheet [1, %g]", f, g->r[0], g->r[nr - 1],
                       p->r_out);
    WR_TRY(wr_check_memory(f, "the GL functional",
                           wr_bytes_add(gl_bytes(g, NULL, 0.0),
                                        wr_bytes(6 * nr, sizeof(double)))));
    double *buf = malloc(6 * nr * sizeof *buf);
    if (!buf)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    double *srr = buf, *phi2 = buf + nr, *dphi2 = buf + 2 * nr,
           *stt = buf + 3 * nr, *mb = buf + 4 * nr, *dl = buf + 5 * nr;
    wr_status s = wr_tft_eval_array(p, nr, g->r, NULL, srr, NULL, NULL, phi2,
                                    dphi2);
    if (s == WR_OK) {
        double mfac = pow(p->bo / p->eps, 0.25);
        for (size_t i = 0; i < nr; i++) {
            stt[i] = 2.0 * sqrt(p->eps * p->bo);
            mb[i] = g->r[i] * mfac;
            dl[i] = phi2[i] > 0 ? dphi2[i] / (2.0 * phi2[i]) : NAN;
        }
        wr_gl_background bg = {p->eps, p->bo, p->stretch, srr, phi2, stt,
                               mb, dl, p->nu, p->r_out};
        s = wr_gl_create(g, &bg, o, out);
    }
    free(buf);
    return s;
}

const wr_grid *wr_gl_grid(const wr_gl *gl) { return gl ? gl->g : NULL; }

double wr_gl_psi_scale(const wr_gl *gl) { return gl ? gl->psi_scale : 0.0; }

wr_status wr_gl_get_options(const wr_gl *gl, wr_gl_options *o)
{
    WR_TRY(wr_check_ptr(gl, "wr_gl_get_options", "gl"));
    WR_TRY(wr_check_ptr(o, "wr_gl_get_options", "o"));
    *o = gl->o;
    return WR_OK;
}

wr_status wr_gl_get_background(const wr_gl *gl, double *sigma_rr,
                               double *phi2, double *sigma_tt_abs,
                               double *m_bar, double *dlogphi)
{
    WR_TRY(wr_check_ptr(gl, "wr_gl_get_background", "gl"));
    size_t nb = gl->g->nr * sizeof(double);
    if (sigma_rr)
        memcpy(sigma_rr, gl->sigma_rr, nb);
    if (phi2)
        memcpy(phi2, gl->phi2, nb);
    if (sigma_tt_abs)
        memcpy(sigma_tt_abs, gl->stt, nb);
    if (m_bar)
        memcpy(m_bar, gl->mbar, nb);
    if (dlogphi)
        memcpy(dlogphi, gl->dlogphi, nb);
    return WR_OK;
}
