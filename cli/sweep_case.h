/* One case of `wrinkle sweep`: relax the sheet at (tau, Bo, eps) and
 * analyse its zeta (relax.h, analysis.h).  Options and their parsing live
 * here so that the sweep driver does not depend on the relaxer's details. */
#ifndef WRINKLE_CLI_SWEEP_CASE_H
#define WRINKLE_CLI_SWEEP_CASE_H

#include "cli.h"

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
} sweep_case_opts;

void sweep_case_defaults(sweep_case_opts *o);
/* 1 if (a, v) was a relax option (parsed), 0 if not, -1 on a bad value. */
int sweep_case_parse(const char *a, const char *v, sweep_case_opts *o);
void sweep_case_help(FILE *f);
/* Fill w (id, tau, bo, eps already set) with the case's outcome. */
void sweep_case_run(const sweep_case_opts *o, const wr_sweep_case *c,
                    wr_sweep_row *w);

#endif
