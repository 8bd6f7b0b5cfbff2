/* Shared report of `wrinkle analyze` and `wrinkle analyze-image`: runs the
 * pattern analysis (analysis.h) on a polar field and prints a table or the
 * JSON object documented in docs/analysis.md. */
#ifndef WRINKLE_CLI_REPORT_H
#define WRINKLE_CLI_REPORT_H

#include "si_options.h"

/* Common analysis options (--kmin, --threshold, --split, --amp-floor,
 * --noise) for the value callback of cli_parse_args(): 0 if `a` was one of
 * them, -1 on a bad value, 1 if it is not one of them. */
int report_parse_value(const char *a, const char *v, wr_analysis_params *p);

/* Help text of the common options. */
void report_help(FILE *f);

enum { REPORT_TABLE = 0, REPORT_JSON = 1, REPORT_CSV = 2 };

/* Analyse f[nr][nt] at radii r and print in the given format (REPORT_*);
 * returns an exit code. */
int report_analysis(const char *cmd, const double *f, const double *r,
                    size_t nr, size_t nt, const wr_analysis_params *p,
                    int format);
/* The same with the run's SI input (sheet.json, si_options.h; NULL or not
 * given: none): the JSON gains "si" (R_in, L_measured, L_fit in m), the
 * table mm beside L_measured and L_fit. */
int report_analysis_si(const char *cmd, const double *f, const double *r,
                       size_t nr, size_t nt, const wr_analysis_params *p,
                       int format, const cli_si *si);

#endif
