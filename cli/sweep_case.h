/* One case of `wrinkle sweep`: relax the sheet at (tau, Bo, eps) and
 * analyse its zeta (relax.h, analysis.h).  Options and their parsing live
 * here so that the sweep driver does not depend on the relaxer's details. */
#ifndef WRINKLE_CLI_SWEEP_CASE_H
#define WRINKLE_CLI_SWEEP_CASE_H

#include "si_options.h"

typedef struct sweep_case_opts {
    double r_out, stretch, nu;
    long nr, ntheta, max_steps;
    double ftol, etol, noise, max_seconds;
    int require_both;  /* --converge both (default) | either */
    unsigned long long seed;
    const char *save_dir; /* keep DIR/case-ID/{zeta,radii}.npy, or NULL */
    int have_protocol;    /* --protocol given (else the seeded run)        */
    const char *protocol; /* its spec (argv)                               */
    wr_protocol_options po;
    /* SI input (si_options.h: the material fixed, si->rin the list of
     * R_in; case k of tau i has R_in = rin[k], id i nrin + k), or NULL */
    const cli_si *si;
} sweep_case_opts;

void sweep_case_defaults(sweep_case_opts *o);
/* 1 if (a, v) was a relax option (parsed), 0 if not, -1 on a bad value. */
int sweep_case_parse(const char *a, const char *v, sweep_case_opts *o);
void sweep_case_help(FILE *f);
/* The sheet of case c: its tau, Bo, eps with the sweep's stretch, nu and
 * R_out/R_in, or, with SI input, the conversion of the material with
 * R_in = si->rin[c->id % nrin], tau = c->tau and R_out (--rout-m, else
 * R_out/R_in = --rout's 10) into *p, and that SI input into *case_si (if
 * not NULL).  The grid's Bo and eps come from the same conversion. */
wr_status sweep_case_params(const sweep_case_opts *o, const wr_sweep_case *c,
                            wr_params *p, cli_si *case_si);
/* Fill w (id, tau, bo, eps already set) with the case's outcome. */
void sweep_case_run(const sweep_case_opts *o, const wr_sweep_case *c,
                    wr_sweep_row *w);

#endif
