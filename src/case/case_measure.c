/* The record and measures of a relaxed case (include/wrinkle/case.h,
 * steps 4-5): the pattern analysis of zeta with the sheet's flat floor
 * (wr_analysis_params_for_sheet; docs/theory.md Sec. 7): ring rms
 * amplitudes, wrinkled flags and dominant modes, the extent L_measured /
 * L_fit (wr_analysis_extent, docs/theory.md Sec. 8.1), the TFT extents,
 * and the one summary rule: wr_analysis_summarize over the rings
 * r <= L_measured (at least 2); a sheet without a wrinkled ring
 * (L_measured NaN) is flat. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_internal.h"
#include "internal.h"

void wr_case_result_init(wr_case_result *res)
{
    memset(res, 0, sizeof *res);
    res->L_measured = res->L_fit = res->L_tft = res->L_residual = NAN;
    res->zeta_max = NAN;
    res->levels = 1;
    res->pattern = WR_PATTERN_FLAT;
    res->summary.pattern = WR_PATTERN_FLAT;
    res->summary.m_mean = res->summary.m_inner = res->summary.m_outer = NAN;
    res->summary.defects_per_wrinkle = NAN;
}

void wr_case_result_free(wr_case_result *res)
{
    if (!res)
        return;
    free(res->stages);
    free(res->r);
    free(res->amp);
    free(res->m);
    free(res->wrinkled);
    res->stages = NULL;
    res->r = res->amp = res->m = NULL;
    res->wrinkled = NULL;
    res->n_stages = 0;
}

/* The seeded run as a one-stage protocol record. */
static wr_status seed_stage(wr_status s, const wr_relax_result *run,
                            wr_case_result *res)
{
    snprintf(res->protocol, sizeof res->protocol, "seed");
    wr_protocol_stage *t = calloc(1, sizeof *t);
    if (!t)
        return wr_fail(WR_ENOMEM, "wr_case_measure: out of memory");
    snprintf(t->name, sizeof t->name, "seed %llu",
             (unsigned long long)res->options.seed);
    t->tau = res->params.tau;
    t->energy = run->energy.total;
    t->steps = run->steps;
    t->seconds = run->seconds;
    t->status = (int)s;
    t->stop = run->stop;
    t->converged = s == WR_OK;
    res->stages = t;
    res->n_stages = 1;
    return WR_OK;
}

static wr_status protocol_stages(const wr_protocol *pr, wr_case_result *res)
{
    wr_protocol_options po;
    size_t done;
    WR_TRY(wr_protocol_get_options(pr, &po));
    WR_TRY(wr_protocol_format(&po, res->protocol, sizeof res->protocol));
    WR_TRY(wr_protocol_progress(pr, NULL, &done));
    res->stages = calloc(done ? done : 1, sizeof *res->stages);
    if (!res->stages)
        return wr_fail(WR_ENOMEM, "wr_case_measure: out of memory");
    for (size_t k = 0; k < done; k++)
        WR_TRY(wr_protocol_stage_info(pr, k, &res->stages[k]));
    res->n_stages = done;
    return WR_OK;
}

/* The class over the rings r <= L_measured (at least 2). */
static wr_status summarize(const wr_analysis_params *ap, const double *z,
                           wr_case_result *res)
{
    size_t nr = res->nr, n = 0;
    while (n < nr && res->r[n] <= res->L_measured)
        n++;
    if (n < 2)
        n = nr < 2 ? nr : 2;
    wr_analysis *a = NULL;
    WR_TRY(wr_analysis_create(n, res->ntheta, res->r, ap, &a));
    wr_status s = wr_analysis_summarize(a, z, &res->summary);
    wr_analysis_destroy(a);
    WR_TRY(s);
    res->n_summary = n;
    res->pattern = res->summary.pattern;
    return WR_OK;
}

static wr_status measures(const wr_relax *rx, wr_case_result *res)
{
    size_t nr = res->nr, nt = res->ntheta;
    res->r = malloc(nr * sizeof *res->r);
    res->amp = malloc(nr * sizeof *res->amp);
    res->m = malloc(nr * sizeof *res->m);
    res->wrinkled = malloc(nr);
    double *z = malloc(nr * nt * sizeof *z);
    wr_analysis *a = NULL;
    wr_analysis_params ap;
    wr_wrinkle_extent ext;
    wr_status s = WR_OK;
    if (!res->r || !res->amp || !res->m || !res->wrinkled || !z)
        s = wr_fail(WR_ENOMEM, "wr_case_measure: out of memory");
    if (!s)
        s = wr_relax_get_state(rx, NULL, NULL, z);
    if (!s)
        s = wr_relax_radii(rx, res->r);
    if (!s)
        s = wr_analysis_params_for_sheet(&res->params, &ap);
    if (!s)
        s = wr_analysis_create(nr, nt, res->r, &ap, &a);
    wr_field_analysis *fa = NULL; /* the field analysed once */
    if (!s)
        s = wr_field_analysis_create(a, z, &fa);
    if (!s)
        s = wr_field_analysis_ring_amplitude(fa, res->amp, res->wrinkled);
    if (!s)
        s = wr_field_analysis_wrinkle_number(fa, NULL, res->m, NULL);
    if (!s)
        s = wr_field_analysis_extent(fa, &ext);
    wr_field_analysis_destroy(fa);
    wr_analysis_destroy(a);
    if (!s) {
        res->L_measured = ext.L_measured;
        res->L_fit = ext.L_fit;
        res->zeta_max = 0;
        for (size_t k = 0; k < nr * nt; k++)
            res->zeta_max = fmax(res->zeta_max, fabs(z[k]));
        if (wr_tft_extent(&res->params, &res->L_tft) != WR_OK)
            res->L_tft = NAN;
        if (wr_tft_extent_residual(&res->params, -1.0, &res->L_residual) !=
            WR_OK)
            res->L_residual = NAN;
        if (isfinite(res->L_measured))
            s = summarize(&ap, z, res);
    }
    free(z);
    if (!s)
        res->measured = 1;
    return s;
}

wr_status wr_case_measure(const wr_relax *rx, const wr_protocol *pr,
                          wr_status run_status, const wr_relax_result *run,
                          wr_case_result *res)
{
    static const char *f = "wr_case_measure";
    WR_TRY(wr_check_ptr(res, f, "res"));
    wr_case_result_init(res);
    WR_TRY(wr_check_ptr(run, f, "run"));
    const wr_relax *held = pr ? wr_protocol_relaxer(pr) : rx;
    if (!held)
        return wr_fail(WR_EINVAL, "%s: no relaxer (rx NULL, or a protocol "
                       "before its first stage)", f);
    res->status = run_status;
    res->relax = *run;
    res->relaxed = 1;
    WR_TRY(wr_relax_params(held, &res->params, &res->options));
    WR_TRY(wr_relax_shape(held, &res->nr, &res->ntheta));
    WR_TRY(pr ? protocol_stages(pr, res) : seed_stage(run_status, run, res));
    if (run_status == WR_ENUMERIC) /* the state is not finite */
        return WR_OK;
    return measures(held, res);
}
