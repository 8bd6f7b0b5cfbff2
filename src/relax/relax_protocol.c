/* Relaxation protocols (include/wrinkle/protocol.h; physics.md Sec. 9.5,
 * docs/relax.md "Protocols"): specs and their parameters, the plan of
 * stages of each protocol (the ramp's geometric taus), creation,
 * destruction and accessors.  The stage loop that keeps the lowest
 * converged state at the target parameters is in relax_protocol_run.c,
 * the side-file checkpoint in relax_protocol_checkpoint.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "relax_protocol_internal.h"

static const char *const proto_names[WR_PROTOCOL_COUNT] = {
    "seed", "ramp", "anneal", "multistart", "lowest"};
static const char *const proto_docs[WR_PROTOCOL_COUNT] = {
    "the seeded start relaxed once (the default); no parameters",
    "quasi-static loading: steps=N (4) stages at tau_k, tau_k - 2 geometric "
    "from (tau_w - 2)(1 + start) (start=0.25, tau_w = 2 + 4 sqrt(Bo eps)) "
    "to tau - 2, each from the previous state; ramp:1 is seed",
    "the seeded relaxation, then kicks=K (4) kicks of the best zeta by "
    "uniform noise of amp=A (0.5) times max|zeta|, times decay=D (0.5) per "
    "kick, each relaxed; the lowest converged state is kept",
    "starts=K (4) relaxations from seeds seed .. seed+K-1; the lowest "
    "converged state is kept",
    "the seeded relaxation (seeded=1; 0: none), ramp with steps=N (4) and "
    "start=0.25, then kicks=J (2) kicks of the lower of the two as in "
    "anneal (amp=0.5, decay=0.5): ramps found the lowest states at tau 4 "
    "and 5, seeds at tau 6, 7 and the paper's case (docs/low_lying.md)"};

const char *wr_protocol_name(int k)
{
    return k >= 0 && k < WR_PROTOCOL_COUNT ? proto_names[k] : NULL;
}

const char *wr_protocol_doc(int k)
{
    return k >= 0 && k < WR_PROTOCOL_COUNT ? proto_docs[k] : NULL;
}

/* ---- specs ------------------------------------------------------------- */

static void defaults(wr_protocol_kind k, wr_protocol_options *o)
{
    memset(o, 0, sizeof *o);
    o->kind = k;
    o->steps = 4;
    o->start = 0.25;
    o->starts = 4;
    o->kicks = k == WR_PROTOCOL_LOWEST ? 2 : 4;
    o->amp = 0.5;
    o->decay = 0.5;
    o->seeded = 1;
}

/* The keys of a protocol, its first key first (the bare-number form). */
static const char *const *keys_of(wr_protocol_kind k)
{
    static const char *const none[] = {NULL};
    static const char *const ramp[] = {"steps", "start", NULL};
    static const char *const anneal[] = {"kicks", "amp", "decay", NULL};
    static const char *const multi[] = {"starts", NULL};
    static const char *const low[] = {"steps", "kicks", "start", "amp",
                                      "decay", "seeded", NULL};
    switch (k) {
    case WR_PROTOCOL_RAMP: return ramp;
    case WR_PROTOCOL_ANNEAL: return anneal;
    case WR_PROTOCOL_MULTISTART: return multi;
    case WR_PROTOCOL_LOWEST: return low;
    default: return none;
    }
}

static wr_status set_key(wr_protocol_options *o, const char *name,
                         const char *key, const char *val)
{
    static const char *f = "wr_protocol_parse";
    char *end;
    double v = strtod(val, &end);
    if (!*val || *end || !isfinite(v))
        return wr_fail(WR_EINVAL, "%s: %s: %s = '%s' is not a number", f, name,
                       key, val);
    int integer = !strcmp(key, "steps") || !strcmp(key, "starts") ||
                  !strcmp(key, "kicks") || !strcmp(key, "seeded");
    if (integer && v != floor(v))
        return wr_fail(WR_EINVAL, "%s: %s: %s = %s must be an integer", f, name,
                       key, val);
    if (!strcmp(key, "steps") && !(v >= 1 && v <= 64))
        return wr_fail(WR_EINVAL, "%s: %s: steps = %s must be in 1..64", f, name,
                       val);
    if (!strcmp(key, "starts") && !(v >= 1 && v <= 1000))
        return wr_fail(WR_EINVAL, "%s: %s: starts = %s must be in 1..1000", f,
                       name, val);
    if (!strcmp(key, "kicks") && !(v >= 0 && v <= 1000))
        return wr_fail(WR_EINVAL, "%s: %s: kicks = %s must be in 0..1000", f,
                       name, val);
    if (!strcmp(key, "seeded") && !(v == 0 || v == 1))
        return wr_fail(WR_EINVAL, "%s: %s: seeded = %s must be 0 or 1", f,
                       name, val);
    if (!strcmp(key, "start") && !(v > 0 && v <= 100))
        return wr_fail(WR_EINVAL, "%s: %s: start = %s must be in (0, 100]", f,
                       name, val);
    if (!strcmp(key, "amp") && !(v > 0 && v <= 10))
        return wr_fail(WR_EINVAL, "%s: %s: amp = %s must be in (0, 10]", f,
                       name, val);
    if (!strcmp(key, "decay") && !(v > 0 && v <= 1))
        return wr_fail(WR_EINVAL, "%s: %s: decay = %s must be in (0, 1]", f,
                       name, val);
    if (!strcmp(key, "steps"))
        o->steps = (unsigned)v;
    else if (!strcmp(key, "starts"))
        o->starts = (unsigned)v;
    else if (!strcmp(key, "kicks"))
        o->kicks = (unsigned)v;
    else if (!strcmp(key, "start"))
        o->start = v;
    else if (!strcmp(key, "amp"))
        o->amp = v;
    else if (!strcmp(key, "seeded"))
        o->seeded = (unsigned)v;
    else
        o->decay = v;
    return WR_OK;
}

/* One "key=value" or bare "value" (the first key) item. */
static wr_status parse_item(wr_protocol_options *o, const char *name,
                            char *item)
{
    static const char *f = "wr_protocol_parse";
    const char *const *keys = keys_of(o->kind);
    if (!keys[0])
        return wr_fail(WR_EINVAL, "%s: protocol %s takes no parameters, not "
                       "'%s'", f, name, item);
    char *eq = strchr(item, '=');
    if (!eq)
        return set_key(o, name, keys[0], item);
    *eq = '\0';
    for (size_t k = 0; keys[k]; k++)
        if (!strcmp(item, keys[k]))
            return set_key(o, name, keys[k], eq + 1);
    char list[80] = "";
    for (size_t k = 0; keys[k]; k++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s",
                 k ? ", " : "", keys[k]);
    return wr_fail(WR_EINVAL, "%s: protocol %s has no parameter '%s' (it has "
                   "%s)", f, name, item, list);
}

wr_status wr_protocol_parse(const char *spec, wr_protocol_options *o)
{
    static const char *f = "wr_protocol_parse";
    WR_TRY(wr_check_ptr(spec, f, "spec"));
    WR_TRY(wr_check_ptr(o, f, "o"));
    char buf[256];
    if (strlen(spec) >= sizeof buf)
        return wr_fail(WR_EINVAL, "%s: spec too long (%zu characters)", f,
                       strlen(spec));
    strcpy(buf, spec);
    char *params = strchr(buf, ':');
    if (params)
        *params++ = '\0';
    int kind = -1;
    for (int k = 0; k < WR_PROTOCOL_COUNT; k++)
        if (!strcasecmp(buf, proto_names[k]))
            kind = k;
    if (kind < 0)
        return wr_fail(WR_EINVAL, "%s: unknown protocol '%s' (seed, ramp, "
                       "anneal, multistart, lowest)", f, buf);
    wr_protocol_options t;
    defaults((wr_protocol_kind)kind, &t);
    if (params && !*params)
        return wr_fail(WR_EINVAL, "%s: '%s': empty parameters after ':'", f,
                       spec);
    for (char *it = params; it;) {
        char *next = strchr(it, ',');
        if (next)
            *next++ = '\0';
        if (!*it)
            return wr_fail(WR_EINVAL, "%s: '%s': empty parameter", f, spec);
        WR_TRY(parse_item(&t, proto_names[kind], it));
        it = next;
    }
    *o = t;
    return WR_OK;
}

/* x with the fewest significant digits (up to 17) that read back as x,
 * and at least the digits of its integer part (20, not 2e+01). */
static const char *shortest(char out[32], double x)
{
    int prec = 1;
    if (fabs(x) >= 10.0 && isfinite(x))
        prec = fabs(x) >= 1e17 ? 17 : (int)floor(log10(fabs(x))) + 1;
    for (; prec <= 17; prec++) {
        snprintf(out, 32, "%.*g", prec, x);
        if (strtod(out, NULL) == x)
            break;
    }
    return out;
}

wr_status wr_protocol_format(const wr_protocol_options *o, char *buf,
                             size_t cap)
{
    char a[32], b[32], c[32];
    static const char *f = "wr_protocol_format";
    WR_TRY(wr_check_ptr(o, f, "o"));
    WR_TRY(wr_check_ptr(buf, f, "buf"));
    const char *n = wr_protocol_name((int)o->kind);
    if (!n)
        return wr_fail(WR_EINVAL, "%s: unknown protocol %d", f, (int)o->kind);
    int w;
    switch (o->kind) {
    case WR_PROTOCOL_RAMP:
        w = snprintf(buf, cap, "ramp:steps=%u,start=%s", o->steps,
                     shortest(a, o->start));
        break;
    case WR_PROTOCOL_ANNEAL:
        w = snprintf(buf, cap, "anneal:kicks=%u,amp=%s,decay=%s", o->kicks,
                     shortest(a, o->amp), shortest(b, o->decay));
        break;
    case WR_PROTOCOL_MULTISTART:
        w = snprintf(buf, cap, "multistart:starts=%u", o->starts);
        break;
    case WR_PROTOCOL_LOWEST:
        w = snprintf(buf, cap, "lowest:steps=%u,kicks=%u,start=%s,amp=%s,"
                     "decay=%s,seeded=%u", o->steps, o->kicks,
                     shortest(a, o->start), shortest(b, o->amp),
                     shortest(c, o->decay), o->seeded);
        break;
    default:
        w = snprintf(buf, cap, "%s", n);
    }
    if (w < 0 || (size_t)w >= cap)
        return wr_fail(WR_EINVAL, "%s: buffer of %zu bytes too small", f, cap);
    return WR_OK;
}

/* ---- plan ---------------------------------------------------------------- */

static void add_stage(wr_protocol *pr, wr_pstage_kind k, double tau,
                      uint64_t seed, unsigned kick, double amp)
{
    wr_pstage *s = &pr->plan[pr->nplan++];
    *s = (wr_pstage){k, tau, seed, kick, amp, tau == pr->p.tau};
}

static void add_kicks(wr_protocol *pr)
{
    double a = pr->po.amp;
    for (unsigned k = 1; k <= pr->po.kicks; k++, a *= pr->po.decay)
        add_stage(pr, WR_PST_KICK, pr->p.tau, pr->o.seed, k, a);
}

/* The ramp's taus: tau_k - 2 = (tau_0 - 2) q^k, q = ((tau - 2) /
 * (tau_0 - 2))^(1/(N-1)); the last is the target exactly. */
static wr_status add_ramp(wr_protocol *pr)
{
    const unsigned n = pr->po.steps;
    if (n == 1) {
        add_stage(pr, WR_PST_START, pr->p.tau, pr->o.seed, 0, 0);
        return WR_OK;
    }
    double tw;
    WR_TRY(wr_tft_threshold(&pr->p, &tw));
    double d0 = (tw - 2.0) * (1.0 + pr->po.start), d1 = pr->p.tau - 2.0;
    if (!(d0 > 0 && d1 > d0))
        return wr_fail(WR_EDOMAIN, "wr_protocol_create: ramp: the target tau "
                       "= %g is not above the start tau_0 = %g (threshold "
                       "tau_w = %g, start = %g)", pr->p.tau, 2.0 + d0, tw,
                       pr->po.start);
    for (unsigned k = 0; k < n; k++) {
        double tau = k + 1 == n ? pr->p.tau
                                : 2.0 + d0 * pow(d1 / d0, (double)k / (n - 1));
        add_stage(pr, k ? WR_PST_RETARGET : WR_PST_START, tau, pr->o.seed, 0,
                  0);
    }
    return WR_OK;
}

wr_status wr_protocol_make_plan(wr_protocol *pr)
{
    const wr_protocol_options *po = &pr->po;
    size_t cap = 1 + po->steps + po->starts + po->kicks;
    pr->plan = calloc(cap, sizeof *pr->plan);
    pr->rec = calloc(cap, sizeof *pr->rec);
    if (!pr->plan || !pr->rec)
        return wr_fail(WR_ENOMEM, "wr_protocol_create: out of memory");
    pr->nplan = 0;
    switch (po->kind) {
    case WR_PROTOCOL_SEED:
        add_stage(pr, WR_PST_START, pr->p.tau, pr->o.seed, 0, 0);
        break;
    case WR_PROTOCOL_RAMP:
        WR_TRY(add_ramp(pr));
        break;
    case WR_PROTOCOL_ANNEAL:
        add_stage(pr, WR_PST_START, pr->p.tau, pr->o.seed, 0, 0);
        add_kicks(pr);
        break;
    case WR_PROTOCOL_MULTISTART:
        for (unsigned k = 0; k < po->starts; k++)
            add_stage(pr, WR_PST_START, pr->p.tau, pr->o.seed + k, 0, 0);
        break;
    case WR_PROTOCOL_LOWEST:
        if (po->seeded && po->steps > 1) /* ramp:1 is the seeded start */
            add_stage(pr, WR_PST_START, pr->p.tau, pr->o.seed, 0, 0);
        WR_TRY(add_ramp(pr));
        add_kicks(pr);
        break;
    default:
        return wr_fail(WR_EINVAL, "wr_protocol_create: unknown protocol %d",
                       (int)po->kind);
    }
    wr_protocol_resolve_r_fine(pr);
    return WR_OK;
}

void wr_protocol_resolve_r_fine(wr_protocol *pr)
{
    double L;
    pr->r_fine = pr->o.r_fine;
    if (pr->r_fine == 0.0) /* as wr_relax_create resolves it */
        pr->r_fine = wr_tft_extent(&pr->p, &L) == WR_OK
                         ? fmin(pr->p.r_out, 1.25 * L)
                         : pr->p.r_out;
    wr_clear_error();
}

wr_status wr_protocol_create(const wr_params *p, const wr_relax_options *o,
                             const wr_protocol_options *po, wr_protocol **out)
{
    static const char *f = "wr_protocol_create";
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    WR_TRY(wr_check_ptr(p, f, "p"));
    WR_TRY(wr_check_ptr(o, f, "o"));
    WR_TRY(wr_check_ptr(po, f, "po"));
    WR_TRY(wr_params_validate(p));
    if (!isfinite(p->r_out))
        return wr_fail(WR_EDOMAIN, "%s: the relaxer needs a finite r_out", f);
    char spec[160];
    WR_TRY(wr_protocol_format(po, spec, sizeof spec));
    wr_protocol_options chk;
    WR_TRY(wr_protocol_parse(spec, &chk)); /* the same bounds as a spec */
    wr_protocol *pr = calloc(1, sizeof *pr);
    if (!pr)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    pr->p = *p;
    pr->o = *o;
    pr->po = *po;
    pr->best_stage = -1;
    wr_status s = wr_protocol_make_plan(pr);
    if (s != WR_OK) {
        wr_protocol_destroy(pr);
        return s;
    }
    *out = pr;
    return WR_OK;
}

void wr_protocol_destroy(wr_protocol *pr)
{
    if (!pr)
        return;
    wr_relax_destroy(pr->cur);
    wr_relax_destroy(pr->best);
    wr_relax_destroy(pr->prev);
    free(pr->plan);
    free(pr->rec);
    free(pr);
}

/* ---- accessors ----------------------------------------------------------- */

wr_status wr_protocol_progress(const wr_protocol *pr, size_t *planned,
                               size_t *done)
{
    WR_TRY(wr_check_ptr(pr, "wr_protocol_progress", "pr"));
    if (planned)
        *planned = pr->nplan;
    if (done)
        *done = pr->done;
    return WR_OK;
}

wr_status wr_protocol_stage_info(const wr_protocol *pr, size_t k,
                                 wr_protocol_stage *st)
{
    WR_TRY(wr_check_ptr(pr, "wr_protocol_stage_info", "pr"));
    WR_TRY(wr_check_ptr(st, "wr_protocol_stage_info", "st"));
    if (k >= pr->done)
        return wr_fail(WR_EINVAL, "wr_protocol_stage_info: stage %zu not done "
                       "(%zu of %zu done)", k, pr->done, pr->nplan);
    *st = pr->rec[k];
    return WR_OK;
}

wr_status wr_protocol_get_options(const wr_protocol *pr,
                                  wr_protocol_options *po)
{
    WR_TRY(wr_check_ptr(pr, "wr_protocol_get_options", "pr"));
    WR_TRY(wr_check_ptr(po, "wr_protocol_get_options", "po"));
    *po = pr->po;
    return WR_OK;
}

const wr_relax *wr_protocol_relaxer(const wr_protocol *pr)
{
    if (!pr || pr->taken)
        return NULL;
    if (pr->done == pr->nplan)
        return pr->best;
    return pr->cur ? pr->cur : pr->best;
}

wr_status wr_protocol_take_relaxer(wr_protocol *pr, wr_relax **out)
{
    static const char *f = "wr_protocol_take_relaxer";
    WR_TRY(wr_check_ptr(pr, f, "pr"));
    WR_TRY(wr_check_ptr(out, f, "out"));
    *out = NULL;
    const wr_relax *r = wr_protocol_relaxer(pr);
    if (!r)
        return wr_fail(WR_EINVAL, "%s: no relaxer (not run, or taken)", f);
    if (r == pr->best)
        pr->best = NULL;
    else
        pr->cur = NULL;
    *out = (wr_relax *)r;
    pr->taken = 1;
    return WR_OK;
}
