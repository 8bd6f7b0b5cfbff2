/* Shared report of the analysis subcommands (see report.h): m(r) by the
 * paper's autocorrelation method and by the dominant mode, the two-peak
 * Fourier estimate, ell_par/lambda as the spacing of the envelope's
 * buffers (SI: "the size of a smectic region corresponds to a
 * half-wavelength of the modulation envelope"), the zone and half-height
 * widths, the buffer count per ring, defects and the defect-free /
 * defect-rich class (analysis.h; docs/theory.md Sec. 7, docs/analysis.md),
 * all read from one analysed field (wr_field_analysis). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report.h"

void report_help(FILE *f)
{
    fputs(
"analysis options:\n"
"  --kmin K        remove azimuthal modes k < K before analysis (default 3)\n"
"  --threshold T   relative change of m across the zone (and resolved\n"
"                  defects per wrinkle) at or above which the pattern is\n"
"                  defect-rich (default 0.05)\n"
"  --amp-floor A   absolute ring rms below which a ring is flat (default 0:\n"
"                  none; for a relax directory with sheet.json the sheet's\n"
"                  own scale, see docs/analysis.md)\n"
"  --noise N       noise rms per sample of the field (default: estimated)\n"
"  --split K       two-peak Fourier estimate with the paper's split: peaks\n"
"                  below and above K (default: automatic)\n", f);
}

int report_parse_value(const char *a, const char *v, wr_analysis_params *p)
{
    if (!strcmp(a, "--kmin")) {
        long k;
        if (cli_parse_long(a, v, 1, 1L << 22, &k))
            return -1;
        p->highpass_kmin = (size_t)k;
        return 0;
    }
    if (strcmp(a, "--threshold") && strcmp(a, "--split") &&
        strcmp(a, "--amp-floor") && strcmp(a, "--noise"))
        return 1;
    double x;
    if (cli_parse_double(a, v, &x))
        return -1;
    if (!strcmp(a, "--threshold"))
        p->defect_rich_threshold = x;
    else if (!strcmp(a, "--amp-floor"))
        p->amp_floor = x;
    else if (!strcmp(a, "--noise"))
        p->noise_rms = x;
    else
        p->fourier_split = x;
    return 0;
}

struct results {
    double *macf, *mdom, *mc, *amp;
    wr_ring_zones *z;
    unsigned char *wr;
    wr_fourier_peaks *fp;
    wr_defect *d;
    size_t nd;
    wr_analysis_summary s;
    wr_wrinkle_extent ext;
};

static void free_results(struct results *x)
{
    free(x->macf);
    free(x->mdom);
    free(x->mc);
    free(x->amp);
    free(x->z);
    free(x->wr);
    free(x->fp);
    free(x->d);
}

/* Every measure of the field f, analysed once with the plan a. */
static int run(const char *cmd, const wr_analysis *a, const double *f,
               size_t nr, struct results *x)
{
    wr_status s;
    x->macf = malloc(nr * sizeof *x->macf);
    x->mdom = malloc(nr * sizeof *x->mdom);
    x->mc = malloc(nr * sizeof *x->mc);
    x->amp = malloc(nr * sizeof *x->amp);
    x->z = malloc(nr * sizeof *x->z);
    x->wr = malloc(nr);
    x->fp = malloc(nr * sizeof *x->fp);
    if (!x->macf || !x->mdom || !x->mc || !x->amp || !x->z || !x->wr ||
        !x->fp) {
        cli_error("%s: out of memory", cmd);
        return CLI_EXIT_FAIL;
    }
    wr_field_analysis *fa;
    if ((s = wr_field_analysis_create(a, f, &fa)))
        return cli_lib_error(cmd, s);
    size_t n2;
    if ((s = wr_field_analysis_wrinkle_number(fa, x->macf, x->mdom, x->mc)) ||
        (s = wr_field_analysis_ring_amplitude(fa, x->amp, x->wr)) ||
        (s = wr_field_analysis_fourier_peaks(fa, x->fp)) ||
        (s = wr_field_analysis_zones(fa, x->z)) ||
        (s = wr_field_analysis_summarize(fa, &x->s)) ||
        (s = wr_field_analysis_defects(fa, NULL, 0, &x->nd)) ||
        (s = wr_field_analysis_extent(fa, &x->ext)))
        goto fail;
    x->d = malloc((x->nd ? x->nd : 1) * sizeof *x->d);
    if (!x->d) {
        wr_field_analysis_destroy(fa);
        cli_error("%s: out of memory", cmd);
        return CLI_EXIT_FAIL;
    }
    if ((s = wr_field_analysis_defects(fa, x->d, x->nd, &n2)))
        goto fail;
    wr_field_analysis_destroy(fa);
    return CLI_EXIT_OK;
fail:
    wr_field_analysis_destroy(fa);
    return cli_lib_error(cmd, s);
}

static void print_pair(FILE *o, double a, double b)
{
    fputc('[', o);
    json_number(o, a);
    fputs(", ", o);
    json_number(o, b);
    fputc(']', o);
}

/* [r, v[i]] for the wrinkled rings (v strided by `stride` bytes). */
static void print_pairs_s(FILE *o, const char *key, const double *r, size_t nr,
                          const struct results *x, const void *v,
                          size_t stride)
{
    fprintf(o, ", \"%s\": [", key);
    int first = 1;
    for (size_t i = 0; i < nr; i++) {
        if (!x->wr[i])
            continue;
        fputs(first ? "" : ", ", o);
        print_pair(o, r[i], *(const double *)((const char *)v + i * stride));
        first = 0;
    }
    fputc(']', o);
}

static void print_pairs(FILE *o, const char *key, const double *r, size_t nr,
                        const struct results *x, const double *v)
{
    print_pairs_s(o, key, r, nr, x, v, sizeof *v);
}

/* Buffers and zones: ell_par (buffer spacing), zone and half-height widths
 * as [r, value], n_buffers as [r, N], for the wrinkled rings. */
static void print_zones(FILE *o, const double *r, size_t nr,
                        const struct results *x)
{
    const size_t st = sizeof *x->z;
    print_pairs_s(o, "ell_par_over_lambda", r, nr, x,
                  &x->z[0].ell_par_over_lambda, st);
    print_pairs_s(o, "zone_width_over_lambda", r, nr, x,
                  &x->z[0].zone_width_over_lambda, st);
    print_pairs_s(o, "halfheight_width_over_lambda", r, nr, x,
                  &x->z[0].halfheight_width_over_lambda, st);
    fputs(", \"n_buffers\": [", o);
    int first = 1;
    for (size_t i = 0; i < nr; i++) {
        if (!x->wr[i])
            continue;
        fputs(first ? "[" : ", [", o);
        json_number(o, r[i]);
        fprintf(o, ", %zu]", x->z[i].n_buffers);
        first = 0;
    }
    fputc(']', o);
}

static void print_json(FILE *o, const double *r, size_t nr,
                       const struct results *x, const cli_si *si)
{
    fputs("{\"class\": ", o);
    json_string(o, wr_pattern_class_name(x->s.pattern));
    fprintf(o, ", \"wrinkled_rings\": %zu", x->s.n_wrinkled);
    print_pairs(o, "m_of_r", r, nr, x, x->macf);
    print_pairs(o, "m_carrier", r, nr, x, x->mc);
    fprintf(o, ", \"defects\": %zu, \"net_charge\": %ld, \"open_regions\": %zu, "
            "\"buffer_defects\": %zu, \"defect_positions\": [", x->nd,
            x->s.net_charge, x->s.n_open_regions, x->s.n_buffer_defects);
    for (size_t k = 0; k < x->nd; k++) {
        fputs(k ? ", [" : "[", o);
        json_number(o, x->d[k].r);
        fputs(", ", o);
        json_number(o, x->d[k].theta);
        fprintf(o, ", %d]", x->d[k].sign);
    }
    fputs("], \"m_inner\": ", o);
    json_number(o, x->s.m_inner);
    fputs(", \"m_outer\": ", o);
    json_number(o, x->s.m_outer);
    if (x->s.n_wrinkled)
        fprintf(o, ", \"dm\": %ld", x->s.dm);
    else
        fputs(", \"dm\": null", o);
    fputs(", \"defects_per_wrinkle\": ", o);
    json_number(o, x->s.defects_per_wrinkle);
    print_zones(o, r, nr, x);
    fputs(", \"L_measured\": ", o);
    json_number(o, x->ext.L_measured);
    fputs(", \"L_fit\": ", o);
    json_number(o, x->ext.L_fit);
    fputs(", \"fourier\": [", o);
    int first = 1;
    for (size_t i = 0; i < nr; i++) {
        if (!x->wr[i])
            continue;
        const wr_fourier_peaks *q = &x->fp[i];
        fputs(first ? "{\"r\": " : ", {\"r\": ", o);
        json_number(o, r[i]);
        fputs(", \"k1\": ", o);
        json_number(o, q->k1);
        fputs(", \"k2\": ", o);
        json_number(o, q->k2);
        fputs(", \"ell_par_over_lambda\": ", o);
        json_number(o, q->ell_par_over_lambda);
        fputc('}', o);
        first = 0;
    }
    fputc(']', o);
    if (si) { /* the run's SI input (sheet.json): lengths in m */
        cli_si_json_begin(o, si);
        cli_si_json_length(o, si, "R_in", 1.0);
        cli_si_json_length(o, si, "L_measured", x->ext.L_measured);
        cli_si_json_length(o, si, "L_fit", x->ext.L_fit);
        cli_si_json_end(o, si);
    }
    fputs("}\n", o);
}

/* CSV number: %.17g, or "nan" where there is no value. */
static void csv_number(FILE *o, double v)
{
    if (isfinite(v))
        fprintf(o, "%.17g", v);
    else
        fputs("nan", o);
}

static void print_csv(FILE *o, const double *r, size_t nr,
                      const struct results *x)
{
    fputs("r,wrinkled,amplitude,m_acf,m_dom,m_carrier,k1,k2,ell_fft,"
          "ell_par_over_lambda,zone_width_over_lambda,"
          "halfheight_width_over_lambda,n_buffers\n", o);
    for (size_t i = 0; i < nr; i++) {
        const wr_ring_zones *z = &x->z[i];
        const double v[] = {x->amp[i], x->macf[i], x->mdom[i], x->mc[i],
                            x->fp[i].k1, x->fp[i].k2,
                            x->fp[i].ell_par_over_lambda,
                            z->ell_par_over_lambda, z->zone_width_over_lambda,
                            z->halfheight_width_over_lambda};
        csv_number(o, r[i]);
        fprintf(o, ",%d", x->wr[i] ? 1 : 0);
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
            fputc(',', o);
            csv_number(o, v[k]);
        }
        fprintf(o, ",%zu\n", z->n_buffers);
    }
}

/* %w.pf or "-" where there is no value. */
static void tab_number(FILE *o, int w, int prec, double v)
{
    if (isfinite(v))
        fprintf(o, " %*.*f", w, prec, v);
    else
        fprintf(o, " %*s", w, "-");
}

static void print_table(FILE *o, const double *r, size_t nr, size_t nt,
                        const struct results *x, const cli_si *si)
{
    fprintf(o, "# %zu rings x %zu angles, %zu wrinkled\n", nr, nt,
            x->s.n_wrinkled);
    fprintf(o, "# %12s %10s %6s %5s %5s %12s %11s %10s %10s %4s\n", "r",
            "m_acf", "m_dom", "k1", "k2", "ell/lam_fft", "ell_par/lam",
            "zone/lam", "fwhm/lam", "N");
    for (size_t i = 0; i < nr; i++) {
        if (!x->wr[i]) {
            fprintf(o, "  %12.6g %10s\n", r[i], wr_zone_name(WR_ZONE_FLAT));
            continue;
        }
        const wr_fourier_peaks *q = &x->fp[i];
        fprintf(o, "  %12.6g", r[i]);
        tab_number(o, 10, 4, x->macf[i]);
        tab_number(o, 6, 0, x->mdom[i]);
        tab_number(o, 5, 0, q->k1);
        tab_number(o, 5, 0, q->k2);
        tab_number(o, 12, 4, q->ell_par_over_lambda);
        tab_number(o, 11, 4, x->z[i].ell_par_over_lambda);
        tab_number(o, 10, 4, x->z[i].zone_width_over_lambda);
        tab_number(o, 10, 4, x->z[i].halfheight_width_over_lambda);
        fprintf(o, " %4zu\n", x->z[i].n_buffers);
    }
    fprintf(o, "resolved defects: %zu (net charge %ld), %zu open unresolved "
            "region(s), %zu defect(s) found inside them\n", x->nd,
            x->s.net_charge, x->s.n_open_regions, x->s.n_buffer_defects);
    for (size_t k = 0; k < x->nd; k++)
        fprintf(o, "  r = %.6g  theta = %.6f  sign = %+d\n", x->d[k].r,
                x->d[k].theta, x->d[k].sign);
    if (x->s.n_wrinkled)
        fprintf(o, "m inner %.2f -> outer %.2f (dm = %ld), m_mean %.4g\n",
                x->s.m_inner, x->s.m_outer, x->s.dm, x->s.m_mean);
    fprintf(o, "L_measured ");
    tab_number(o, 0, 5, x->ext.L_measured);
    fprintf(o, ", L_fit");
    tab_number(o, 0, 5, x->ext.L_fit);
    if (si) {
        char b[2][40];
        fprintf(o, " (SI: L_measured %s, L_fit %s)",
                cli_si_mm_value(si, x->ext.L_measured, b[0]),
                cli_si_mm_value(si, x->ext.L_fit, b[1]));
    }
    fputc('\n', o);
    fprintf(o, "class: %s\n", wr_pattern_class_name(x->s.pattern));
}

int report_analysis(const char *cmd, const double *f, const double *r,
                    size_t nr, size_t nt, const wr_analysis_params *p,
                    int format)
{
    return report_analysis_si(cmd, f, r, nr, nt, p, format, NULL);
}

int report_analysis_si(const char *cmd, const double *f, const double *r,
                       size_t nr, size_t nt, const wr_analysis_params *p,
                       int format, const cli_si *si)
{
    if (si && !si->given)
        si = NULL;
    wr_analysis *a;
    wr_status s = wr_analysis_create(nr, nt, r, p, &a);
    if (s)
        return cli_lib_error(cmd, s);
    struct results x;
    memset(&x, 0, sizeof x);
    int rc = run(cmd, a, f, nr, &x);
    if (rc == CLI_EXIT_OK) {
        if (format == REPORT_JSON)
            print_json(stdout, r, nr, &x, si);
        else if (format == REPORT_CSV)
            print_csv(stdout, r, nr, &x);
        else
            print_table(stdout, r, nr, nt, &x, si);
    }
    free_results(&x);
    wr_analysis_destroy(a);
    return rc;
}
