/* A case in one call (include/wrinkle/case.h): automatic grid
 * (wr_relax_resolution), coarse-to-fine start (wr_relax_resolution_level,
 * wr_relax_create_from) or a protocol (protocol.h), the relaxation to the
 * stopping rule (relax.h), the final checkpoint, then the measures and the
 * class (case_measure.c).  No equations of its own: the recipe that
 * `wrinkle relax`, the sweeps, Python and `make demo` share. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case_internal.h"
#include "internal.h"

wr_status wr_case_default(wr_case *c)
{
    WR_TRY(wr_check_ptr(c, "wr_case_default", "c"));
    memset(c, 0, sizeof *c);
    WR_TRY(wr_params_default(&c->params));
    c->params.r_out = 10.0;
    WR_TRY(wr_relax_options_default(&c->relax));
    c->relax.nr = c->relax.ntheta = 0; /* the automatic grid */
    WR_TRY(wr_relax_run_options_default(&c->run));
    c->levels = WR_CASE_LEVELS_AUTO;
    return WR_OK;
}

wr_status wr_case_validate(const wr_case *c)
{
    static const char *f = "wr_case_validate";
    WR_TRY(wr_check_ptr(c, f, "c"));
    WR_TRY(wr_params_validate(&c->params));
    if (!isfinite(c->params.r_out))
        return wr_fail(WR_EDOMAIN, "%s: the relaxer needs a finite sheet "
                       "(r_out = %g)", f, c->params.r_out);
    if (c->levels > 6)
        return wr_fail(WR_EINVAL, "%s: levels must be 1..6 or 0 (automatic), "
                       "not %u", f, c->levels);
    if (c->protocol) {
        wr_protocol_options po;
        WR_TRY(wr_protocol_parse(c->protocol, &po));
        if (c->levels > 1)
            return wr_fail(WR_EINVAL, "%s: a protocol starts from the "
                           "seeded sheet; not with levels > 1 (%u)", f,
                           c->levels);
    }
    return WR_OK;
}

/* Steps, seconds and refreshes of the levels add up; the rest is the
 * last level's. */
static void add_result(wr_relax_result *acc, const wr_relax_result *r)
{
    uint64_t steps = acc->steps + r->steps, run = acc->steps_run + r->steps_run;
    double sec = acc->seconds + r->seconds, ps = acc->precond_seconds;
    uint64_t pr = acc->precond_refreshes;
    *acc = *r;
    acc->steps = steps;
    acc->steps_run = run;
    acc->seconds = sec;
    acc->precond_refreshes = pr + r->precond_refreshes;
    acc->precond_seconds = ps + r->precond_seconds;
}

/* Run one coarse grid (options lo) by run, add its result to acc, tell
 * done (with the caller's user pointer). */
static wr_status run_level(wr_relax *cur, const wr_relax_options *lo,
                           const wr_relax_run_options *run,
                           wr_case_level_fn done, wr_relax_result *acc)
{
    wr_relax_result r;
    memset(&r, 0, sizeof r);
    wr_status s = wr_relax_run(cur, run, &r);
    add_result(acc, &r);
    if (done)
        done(lo, &r, run->user);
    return s;
}

/* Relax on the coarser grids, coarsest first, and replace *rx by its grid
 * started from the last of them (unchanged if every level is below the
 * relaxer's smallest grid). */
static wr_status coarse_levels(wr_relax **rx, unsigned levels,
                               const wr_relax_run_options *ro,
                               wr_case_level_fn done, wr_relax_result *acc,
                               unsigned *ran)
{
    wr_params p;
    wr_relax_options fo;
    WR_TRY(wr_relax_params(*rx, &p, &fo));
    wr_relax *cur = NULL;
    wr_status s = WR_OK;
    for (long l = (long)levels - 1; l >= 0 && s == WR_OK; l--) {
        wr_relax_options lo = fo;
        s = wr_relax_resolution_level(fo.nr, fo.ntheta, (unsigned)l, &lo.nr,
                                      &lo.ntheta);
        if (s == WR_EDOMAIN) { /* below the relaxer's smallest grid */
            s = WR_OK;
            continue;
        }
        if (s != WR_OK)
            break;
        wr_relax *next = NULL;
        s = cur ? wr_relax_create_from(cur, &lo, &next)
                : (l == 0 ? WR_OK : wr_relax_create(&p, &lo, &next));
        if (s != WR_OK)
            break;
        if (l == 0) { /* the finest grid: the caller runs it */
            if (next) {
                wr_relax_destroy(*rx);
                *rx = next;
            }
            break;
        }
        wr_relax_destroy(cur);
        cur = next;
        s = run_level(cur, &lo, ro, done, acc);
        ++*ran;
        if (s == WR_EMAXITER || s == WR_EMAXTIME)
            s = WR_OK; /* an unconverged coarse level still starts the next */
    }
    wr_relax_destroy(cur);
    return s;
}

/* The run ended on its rule, a limit or the monitor: its state is a
 * result (checkpointed, measured). */
static int outcome(wr_status s)
{
    return s == WR_OK || s == WR_EMAXITER || s == WR_EMAXTIME ||
           s == WR_ESTOPPED;
}

/* A plain checkpoint must not leave a protocol's side files beside it. */
static void remove_side_files(const char *ck)
{
    size_t n = strlen(ck) + 16;
    char *sp = malloc(n);
    if (!sp)
        return;
    snprintf(sp, n, "%s.protocol", ck);
    unlink(sp);
    snprintf(sp, n, "%s.best", ck);
    unlink(sp);
    free(sp);
}

static wr_status final_checkpoint(const char *ck, const wr_relax *rx,
                                  const wr_protocol *pr)
{
    if (pr)
        return wr_protocol_checkpoint_write(pr, ck);
    remove_side_files(ck);
    return wr_relax_checkpoint_write(rx, ck);
}

/* The grid rule: what is 0 in o from the automatic grid. */
static wr_status resolve_grid(const wr_params *p, wr_relax_options *o)
{
    size_t nr, nt;
    WR_TRY(wr_relax_resolution(p, o->r_fine, o->fine_fraction, &nr, &nt));
    if (o->ntheta == 0)
        o->ntheta = nt;
    if (o->nr == 0)
        o->nr = nr;
    return WR_OK;
}

wr_status wr_case_auto_start(const wr_params *p, const wr_relax_options *o,
                             size_t nr, size_t ntheta, size_t *nr_start,
                             size_t *ntheta_start)
{
    static const char *f = "wr_case_auto_start";
    WR_TRY(wr_check_ptr(p, f, "p"));
    WR_TRY(wr_check_ptr(o, f, "o"));
    WR_TRY(wr_check_ptr(nr_start, f, "nr_start"));
    WR_TRY(wr_check_ptr(ntheta_start, f, "ntheta_start"));
    size_t ar, at;
    WR_TRY(wr_relax_resolution(p, o->r_fine, o->fine_fraction, &ar, &at));
    int big = nr >= 2 && nr - 1 >= 2 * (ar - 1) && ntheta >= 2 * at;
    *nr_start = big ? ar : 0;
    *ntheta_start = big ? at : 0;
    return WR_OK;
}

/* The automatic start: relax *rx's sheet on the grid nr0 x nt0 and
 * replace *rx by its grid started from that state.  No periodic
 * checkpoints on the start grid (a checkpoint holds the case's grid).  A
 * start that ends on a limit or the monitor still carries its state over
 * (the case's checkpoint and measures are then the grid's) and returns
 * that status, so that the grid is not run; max_steps ends the start
 * only (each grid has its own); a fault carries nothing (*rx NULL). */
static wr_status auto_start(wr_relax **rx, size_t nr0, size_t nt0,
                            const wr_relax_run_options *ro,
                            wr_case_level_fn done, wr_relax_result *acc)
{
    wr_params p;
    wr_relax_options fo, lo;
    WR_TRY(wr_relax_params(*rx, &p, &fo));
    /* the fine grid's handle goes first: at 4x the paper's automatic grid
     * it holds 1.4 GB, and its replacement as much again */
    wr_relax_destroy(*rx);
    *rx = NULL;
    lo = fo;
    lo.nr = nr0;
    lo.ntheta = nt0;
    wr_relax *cur = NULL, *next = NULL;
    WR_TRY(wr_relax_create(&p, &lo, &cur));
    wr_relax_run_options co = *ro;
    co.checkpoint_every = 0;
    wr_status s = run_level(cur, &lo, &co, done, acc);
    if (outcome(s)) {
        char why[512];
        snprintf(why, sizeof why, "%s", wr_last_error());
        wr_status cs = wr_relax_create_from(cur, &fo, &next);
        if (cs != WR_OK)
            s = cs;
        else if (s != WR_OK)
            wr_fail(s, "%s", why); /* the start's reason stays the message */
    }
    wr_relax_destroy(cur);
    *rx = next;
    return s == WR_EMAXITER ? WR_OK : s;
}

/* Relax *rx (first on the start grid start[0] x start[1] if start is
 * given and start[0] nonzero, else on its coarser levels if levels > 1)
 * into *res; *ran counts the coarse grids relaxed.  After coarse grids the
 * grid's run gets what is left of max_seconds (the case's wall clock);
 * max_steps is each grid's, as each protocol stage's. */
static wr_status relax_levels(wr_relax **rx, unsigned levels,
                              const size_t start[2],
                              const wr_relax_run_options *ro,
                              wr_case_level_fn level_done,
                              wr_relax_result *res, unsigned *ran)
{
    wr_relax_result acc;
    memset(&acc, 0, sizeof acc);
    *ran = 0;
    wr_status s = WR_OK;
    if (start && start[0]) {
        s = auto_start(rx, start[0], start[1], ro, level_done, &acc);
        *ran = 1;
    } else if (levels > 1) {
        s = coarse_levels(rx, levels, ro, level_done, &acc, ran);
    }
    wr_relax_run_options fro = *ro;
    if (s == WR_OK && *ran && ro->max_seconds > 0) {
        double left = ro->max_seconds - acc.seconds;
        fro.max_seconds = left > 1e-9 ? left : 1e-9;
    }
    if (s == WR_OK) {
        wr_relax_result fine;
        memset(&fine, 0, sizeof fine);
        s = wr_relax_run(*rx, &fro, &fine);
        add_result(&acc, &fine);
    }
    *res = acc;
    return s;
}

static wr_status setup_failed(wr_case_result *res, wr_status s)
{
    res->status = s;
    return s;
}

static wr_status case_go(const wr_case *c, wr_relax *rx, wr_protocol *pr,
                         const size_t start[2], wr_case_result *res,
                         wr_relax **out);

wr_status wr_case_run(const wr_case *c, wr_case_result *res, wr_relax **out)
{
    WR_TRY(wr_check_ptr(res, "wr_case_run", "res"));
    wr_case_result_init(res);
    if (out)
        *out = NULL;
    wr_warnings warn;
    warn.count = 0;
    wr_status s = wr_case_validate(c);
    if (s == WR_OK)
        s = wr_params_warnings(&c->params, &warn);
    res->warnings = warn;
    wr_relax_options o = c ? c->relax : (wr_relax_options){0};
    if (s == WR_OK)
        s = resolve_grid(&c->params, &o);
    size_t start[2] = {0, 0};
    if (s == WR_OK && !c->protocol && c->levels == WR_CASE_LEVELS_AUTO)
        s = wr_case_auto_start(&c->params, &o, o.nr, o.ntheta, &start[0],
                               &start[1]);
    if (s != WR_OK)
        return setup_failed(res, s);
    wr_relax *rx = NULL;
    wr_protocol *pr = NULL;
    if (c->protocol) {
        wr_protocol_options po;
        s = wr_protocol_parse(c->protocol, &po);
        if (s == WR_OK)
            s = wr_protocol_create(&c->params, &o, &po, &pr);
    } else {
        s = wr_relax_create(&c->params, &o, &rx);
    }
    if (s != WR_OK)
        return setup_failed(res, s);
    s = case_go(c, rx, pr, start, res, out);
    res->warnings = warn;
    return s;
}

wr_status wr_case_continue(const wr_case *c, wr_relax *rx, wr_protocol *pr,
                           wr_case_result *res, wr_relax **out)
{
    return case_go(c, rx, pr, NULL, res, out);
}

/* wr_case_continue, with the automatic start grid of wr_case_run. */
static wr_status case_go(const wr_case *c, wr_relax *rx, wr_protocol *pr,
                         const size_t start[2], wr_case_result *res,
                         wr_relax **out)
{
    static const char *f = "wr_case_continue";
    wr_status s = wr_check_ptr(c, f, "c");
    if (s == WR_OK)
        s = wr_check_ptr(res, f, "res");
    if (s == WR_OK && !rx == !pr)
        s = wr_fail(WR_EINVAL, "%s: give one of rx and pr", f);
    /* WR_CASE_LEVELS_AUTO is 1 here: rx's (or pr's) state is the start */
    const unsigned levels = c && c->levels ? c->levels : 1;
    if (s == WR_OK && (levels > 6 || (pr && levels > 1)))
        s = wr_fail(WR_EINVAL, "%s: levels must be 1..6 or 0 (1 with a "
                    "protocol), not %u", f, levels);
    if (out)
        *out = NULL;
    if (s != WR_OK) {
        if (res) {
            wr_case_result_init(res);
            res->status = s;
        }
        wr_protocol_destroy(pr);
        wr_relax_destroy(rx);
        return s;
    }
    wr_relax_result rr;
    memset(&rr, 0, sizeof rr);
    unsigned coarse = 0;
    s = pr ? wr_protocol_run(pr, &c->run, &rr)
           : relax_levels(&rx, levels, start, &c->run, c->level_done, &rr,
                          &coarse);
    wr_status ret = s;
    char why[512]; /* the run's reason, kept across the measures */
    snprintf(why, sizeof why, "%s", wr_last_error());
    if (!(pr ? wr_protocol_relaxer(pr) : rx)) { /* no stage ran */
        wr_protocol_destroy(pr);
        wr_case_result_init(res);
        res->status = s;
        return s != WR_OK ? s : wr_fail(WR_EFAILED, "%s: the protocol "
                                        "ended without a state", f);
    }
    wr_status cs = WR_OK;
    if (outcome(s) && c->checkpoint)
        cs = final_checkpoint(c->checkpoint, rx, pr);
    wr_status ms = wr_case_measure(rx, pr, s, &rr, res);
    res->levels = coarse + 1;
    wr_status ts = WR_OK;
    if (out && pr)
        ts = wr_protocol_take_relaxer(pr, out);
    else if (out) {
        *out = rx;
        rx = NULL;
    }
    wr_protocol_destroy(pr);
    wr_relax_destroy(rx);
    if (cs != WR_OK)
        ret = cs;
    else if (ms != WR_OK && outcome(s))
        ret = ms;
    else if (ts != WR_OK)
        ret = ts;
    else if (ret != WR_OK)
        wr_fail(ret, "%s", why);
    return ret;
}
