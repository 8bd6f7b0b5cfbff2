/* One case of `wrinkle sweep` (see sweep_case.h).  Placeholder until the
 * relaxer is available in this build: every case fails with a clear
 * status (class "none"), so only --synthetic sweeps are meaningful. */
#include <string.h>

#include "sweep_case.h"

void sweep_case_defaults(sweep_case_opts *o)
{
    memset(o, 0, sizeof *o);
}

int sweep_case_parse(const char *a, const char *v, sweep_case_opts *o)
{
    (void)a;
    (void)v;
    (void)o;
    return 0;
}

void sweep_case_help(FILE *f)
{
    fputs("relax options: none in this build (the relaxer is not available)\n", f);
}

void sweep_case_run(const sweep_case_opts *o, const wr_sweep_case *c,
                    wr_sweep_row *w)
{
    (void)o;
    (void)c;
    w->status = WR_EFAILED;
    w->pattern = WR_SWEEP_NONE;
}
