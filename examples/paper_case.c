/* The paper's case (Fig. 4C-D: tau 6, Bo 27, sqrt(Bo eps) 0.01, Y 1e3,
 * R_out 12, seed 5) relaxed and measured in one call (case.h).  Usage:
 * paper_case [NR NTHETA] (default: the automatic grid, minutes; `make
 * check` runs 40 x 128).  Exit status 0 if it converged and wrinkled. */
#include <stdio.h>
#include <stdlib.h>

#include <wrinkle.h>

int main(int argc, char **argv)
{
    wr_case c;
    wr_case_result r;
    wr_case_default(&c);
    c.params.stretch = 1e3; /* tau 6, Bo 27, sqrt(Bo eps) 0.01: defaults */
    c.params.r_out = 12.0;
    c.relax.seed = 5;
    c.relax.nr = argc > 2 ? strtoul(argv[1], NULL, 10) : 0; /* 0: automatic */
    c.relax.ntheta = argc > 2 ? strtoul(argv[2], NULL, 10) : 0;
    wr_status s = wr_case_run(&c, &r, NULL);
    printf("%zu x %zu: %s after %llu steps, energy %.10g, L_measured %.4f "
           "(L_residual %.4f), %s, %zu defects\n", r.nr, r.ntheta,
           s ? wr_last_error() : "converged", (unsigned long long)r.relax.steps,
           r.relax.energy.total, r.L_measured, r.L_residual,
           wr_pattern_class_name(r.pattern), r.summary.n_defects);
    wr_case_result_free(&r);
    return s == WR_OK && r.pattern != WR_PATTERN_FLAT ? 0 : 1;
}
