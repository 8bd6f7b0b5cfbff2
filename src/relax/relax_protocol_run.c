/* Stage loop of a relaxation protocol (include/wrinkle/protocol.h;
 * physics.md Sec. 9.5, docs/relax.md "Protocols"): the handle of each
 * stage of the plan (a seeded start, the previous stage's state carried to
 * its tau, or the best state plus a uniform kick of zeta), the stage
 * records, and wr_protocol_run, which keeps the lowest converged state at
 * the target parameters (converged beats unconverged) and writes the
 * checkpoint of relax_protocol_checkpoint.c as each stage begins.  Specs,
 * plan and accessors are in relax_protocol.c. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "relax_protocol_internal.h"

/* ---- stages -------------------------------------------------------------- */

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* A handle at tau on the target's grid whose state is src's (RETARGET)
 * or the best state with a kick (KICK). */
static wr_status start_from_state(wr_protocol *pr, const wr_pstage *st,
                                  const wr_relax *src)
{
    wr_params p = pr->p;
    wr_relax_options o = pr->o;
    p.tau = st->tau;
    if (st->kind == WR_PST_RETARGET)
        o.r_fine = pr->r_fine;
    WR_TRY(wr_relax_create(&p, &o, &pr->cur));
    size_t nr, nt, n;
    wr_relax_shape(src, &nr, &nt);
    n = nr * nt;
    double *x = malloc(3 * n * sizeof *x);
    if (!x)
        return wr_fail(WR_ENOMEM, "wr_protocol_run: out of memory");
    wr_relax_get_state(src, x, x + n, x + 2 * n);
    if (st->kind == WR_PST_KICK) {
        double zmax = 0.0;
        for (size_t k = 0; k < n; k++)
            zmax = fmax(zmax, fabs(x[2 * n + k]));
        uint64_t s = st->seed * 0x100000001B3ull + st->kick;
        for (size_t k = 0; k < n; k++) {
            double u = (double)(splitmix64(&s) >> 11) * 0x1.0p-53;
            x[2 * n + k] += st->amp * zmax * (2.0 * u - 1.0);
        }
    }
    wr_status s = wr_relax_set_state(pr->cur, x, x + n, x + 2 * n);
    free(x);
    return s;
}

static void stage_name(const wr_protocol *pr, const wr_pstage *st, char *b,
                       size_t cap)
{
    if (st->kind == WR_PST_KICK)
        snprintf(b, cap, "kick %u a=%.3g", st->kick, st->amp);
    else if (st->kind == WR_PST_RETARGET || st->tau != pr->p.tau)
        snprintf(b, cap, "tau %.6g", st->tau);
    else
        snprintf(b, cap, "seed %llu", (unsigned long long)st->seed);
}

/* Create the handle of stage pr->done. */
static wr_status begin_stage(wr_protocol *pr)
{
    const wr_pstage *st = &pr->plan[pr->done];
    wr_status s;
    if (st->kind == WR_PST_START) {
        wr_params p = pr->p;
        wr_relax_options o = pr->o;
        o.seed = st->seed;
        if (st->tau != p.tau) {
            p.tau = st->tau;
            o.r_fine = pr->r_fine;
        }
        s = wr_relax_create(&p, &o, &pr->cur);
    } else if (st->kind == WR_PST_RETARGET) {
        const wr_relax *src = pr->prev ? pr->prev : pr->best;
        if (!src)
            return wr_fail(WR_EFAILED, "wr_protocol_run: stage %zu has no "
                           "previous state", pr->done);
        s = start_from_state(pr, st, src);
    } else {
        if (!pr->best)
            return wr_fail(WR_EFAILED, "wr_protocol_run: kick %u before any "
                           "state at the target", st->kick);
        s = start_from_state(pr, st, pr->best);
    }
    wr_relax_destroy(pr->prev);
    pr->prev = NULL;
    if (s != WR_OK) {
        wr_relax_destroy(pr->cur);
        pr->cur = NULL;
        return s;
    }
    pr->started = 1;
    pr->stage_seconds = 0.0;
    return WR_OK;
}

/* Converged beats unconverged; then the lower energy. */
static int better(const wr_protocol *pr, wr_status s, const wr_relax_result *r)
{
    if (!pr->best)
        return 1;
    int c = s == WR_OK, cb = pr->rec[pr->best_stage].converged;
    if (c != cb)
        return c;
    return r->energy.total < pr->best_res.energy.total;
}

/* Record stage pr->done, keep its handle if it is the best so far at the
 * target (or as the next stage's start), advance. */
static void end_stage(wr_protocol *pr, wr_status s, const wr_relax_result *r)
{
    const wr_pstage *st = &pr->plan[pr->done];
    wr_protocol_stage *rec = &pr->rec[pr->done];
    memset(rec, 0, sizeof *rec);
    stage_name(pr, st, rec->name, sizeof rec->name);
    rec->tau = st->tau;
    rec->energy = r->energy.total;
    rec->steps = r->steps;
    rec->seconds = pr->stage_seconds + r->seconds;
    rec->status = (int)s;
    rec->stop = r->stop;
    rec->converged = s == WR_OK;
    if (st->target && better(pr, s, r)) {
        wr_relax_destroy(pr->best);
        pr->best = pr->cur;
        pr->best_stage = (long)pr->done;
        pr->best_res = *r;
    } else if (!st->target) {
        pr->prev = pr->cur;
    } else {
        wr_relax_destroy(pr->cur);
    }
    pr->cur = NULL;
    pr->started = 0;
    pr->stage_seconds = 0.0;
    pr->done++;
}

static void fill_result(const wr_protocol *pr, uint64_t run_steps,
                        wr_relax_result *res)
{
    if (!res)
        return;
    *res = pr->best_res;
    res->steps = 0;
    res->seconds = 0.0;
    for (size_t k = 0; k < pr->done; k++) {
        res->steps += pr->rec[k].steps;
        res->seconds += pr->rec[k].seconds;
    }
    res->steps_run = run_steps;
}

wr_status wr_protocol_run(wr_protocol *pr, const wr_relax_run_options *ro,
                          wr_relax_result *res)
{
    static const char *f = "wr_protocol_run";
    WR_TRY(wr_check_ptr(pr, f, "pr"));
    WR_TRY(wr_check_ptr(ro, f, "ro"));
    if (pr->taken)
        return wr_fail(WR_EINVAL, "%s: the result relaxer was taken", f);
    const double t_end = wr_seconds() + ro->max_seconds;
    uint64_t run_steps = 0;
    while (pr->done < pr->nplan) {
        if (!pr->started) {
            WR_TRY(begin_stage(pr));
            if (ro->checkpoint_every > 0 && ro->checkpoint_path)
                WR_TRY(wr_protocol_checkpoint_write(pr, ro->checkpoint_path));
        }
        wr_relax_run_options r = *ro;
        if (ro->max_seconds > 0) {
            double left = t_end - wr_seconds();
            r.max_seconds = left > 1e-9 ? left : 1e-9;
        }
        wr_relax_result rr;
        memset(&rr, 0, sizeof rr);
        wr_status s = wr_relax_run(pr->cur, &r, &rr);
        run_steps += rr.steps_run;
        if (s != WR_OK && s != WR_EMAXITER) {
            pr->stage_seconds += rr.seconds;
            if (res) {
                fill_result(pr, run_steps, res);
                *res = rr;
                res->steps_run = run_steps;
            }
            return s;
        }
        end_stage(pr, s, &rr);
    }
    fill_result(pr, run_steps, res);
    if (!pr->best)
        return wr_fail(WR_EFAILED, "%s: no stage at the target", f);
    if (!pr->rec[pr->best_stage].converged)
        return wr_fail(WR_EMAXITER, "%s: no stage at the target converged "
                       "(the lowest, stage %ld, is kept)", f, pr->best_stage);
    return WR_OK;
}
