/* One case of `wrinkle sweep` (see sweep_case.h): the case (case.h,
 * wr_case_run) at (tau, Bo, eps): the Lamé annulus relaxed with the
 * explicit FvK relaxer (relax.h, docs/theory.md Sec. 6) on the automatic
 * grid of `wrinkle relax` and classified by the case's summary rule (the
 * pattern analysis with the sheet's flat floor over the rings
 * r <= L_measured, analysis.h, docs/theory.md Sec. 7). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sweep_case.h"

#define TRY(expr)                \
    do {                         \
        wr_status try_s_ = (expr); \
        if (try_s_ != WR_OK)     \
            return try_s_;       \
    } while (0)

void sweep_case_defaults(sweep_case_opts *o)
{
    memset(o, 0, sizeof *o);
    o->r_out = 10.0;
    o->stretch = 1e4; /* wr_params_default, as every command */
    o->nu = 0.3;
    o->max_steps = 200000;
    o->ftol = 1e-4;
    o->etol = -1; /* the library's default */
    o->require_both = 1; /* the library's default: force and energy */
    o->noise = 1e-4;
    o->seed = 1;
}

void sweep_case_help(FILE *f)
{
    fputs(
"relax options (as for wrinkle relax): --rout R (10) --stretch Y (1e4)\n"
"  --poisson NU (0.3) --nr N --ntheta M (default: from L and lambda_bar)\n"
"  --max-steps K (200000) --ftol F (1e-4) --etol F (1e-6 relative over the\n"
"  last 1000 steps) --converge both|either (both: a case converges when the\n"
"  force and the energy criterion hold, which takes at least 1000 steps;\n"
"  either: when one does, the old default)\n"
"  --max-seconds S per case (none); column stop of the table: the criteria\n"
"  that held (force, energy, force_and_energy) or steps, time, none\n"
"  --seed S (1) --noise A (1e-4); --save-fields D: keep D/case-ID/zeta.npy\n"
"  and radii.npy of every case (D must exist)\n"
"  --protocol NAME[:PARAMS] (seed): the relaxation protocol of every case\n"
"  (wrinkle relax --protocol help); --max-steps then counts per stage and\n"
"  --max-seconds per case; column protocol of the table: its canonical\n"
"  spec, with ';' for ','\n", f);
}

int sweep_case_parse(const char *a, const char *v, sweep_case_opts *o)
{
    long x;
    int rc;
    if (!strcmp(a, "--rout"))
        rc = cli_parse_double(a, v, &o->r_out);
    else if (!strcmp(a, "--stretch"))
        rc = cli_parse_double(a, v, &o->stretch);
    else if (!strcmp(a, "--poisson"))
        rc = cli_parse_double(a, v, &o->nu);
    else if (!strcmp(a, "--nr"))
        rc = cli_parse_long(a, v, 8, 1000000, &o->nr);
    else if (!strcmp(a, "--ntheta"))
        rc = cli_parse_long(a, v, 16, 1000000, &o->ntheta);
    else if (!strcmp(a, "--max-steps"))
        rc = cli_parse_long(a, v, 1, 4000000000000000000L, &o->max_steps);
    else if (!strcmp(a, "--ftol"))
        rc = cli_parse_double(a, v, &o->ftol);
    else if (!strcmp(a, "--etol")) {
        rc = cli_parse_double(a, v, &o->etol);
        if (!rc && !(o->etol >= 0)) {
            cli_error("sweep: --etol must be >= 0, not '%s'", v);
            rc = -1;
        }
    }
    else if (!strcmp(a, "--converge")) {
        rc = 0;
        if (!strcmp(v, "either"))
            o->require_both = 0;
        else if (!strcmp(v, "both"))
            o->require_both = 1;
        else {
            cli_error("sweep: --converge must be either or both, not '%s'", v);
            rc = -1;
        }
    } else if (!strcmp(a, "--max-seconds"))
        rc = cli_parse_double(a, v, &o->max_seconds);
    else if (!strcmp(a, "--noise"))
        rc = cli_parse_double(a, v, &o->noise);
    else if (!strcmp(a, "--seed")) {
        rc = cli_parse_long(a, v, 0, 4000000000000000000L, &x);
        o->seed = (unsigned long long)x;
    } else if (!strcmp(a, "--protocol")) {
        rc = cli_parse_name(a, wr_protocol_parse(v, &o->po));
        char spec[sizeof ((wr_sweep_row *)0)->protocol];
        if (!rc && wr_protocol_format(&o->po, spec, sizeof spec) != WR_OK) {
            cli_error("%s %s: its canonical spec does not fit the %zu "
                      "characters of the table's protocol column: give "
                      "fewer digits", a, v, sizeof spec - 1);
            rc = -1;
        }
        o->have_protocol = !rc;
        o->protocol = v;
    } else if (!strcmp(a, "--save-fields")) {
        o->save_dir = v;
        rc = 0;
    } else
        return 0;
    return rc ? -1 : 1;
}

wr_status sweep_case_params(const sweep_case_opts *o, const wr_sweep_case *c,
                            wr_params *p, cli_si *case_si)
{
    if (o->si) {
        cli_si t = *o->si;
        t.rin = NULL; /* the copy owns no list */
        t.nrin = 0;
        t.d.r_in = o->si->rin[c->id % o->si->nrin];
        t.d.tau = c->tau;
        t.d.gamma_in = 0;
        t.d.poisson = o->nu;
        if (!t.have_rout)
            t.d.r_out = o->r_out * t.d.r_in;
        TRY(wr_params_from_dimensional(&t.d, p));
        TRY(wr_units_from_dimensional(&t.d, &t.u));
        if (case_si)
            *case_si = t;
        return WR_OK;
    }
    wr_params_default(p);
    p->tau = c->tau;
    p->bo = c->bo;
    p->eps = c->eps;
    p->stretch = o->stretch;
    p->nu = o->nu;
    p->r_out = o->r_out;
    if (case_si)
        cli_si_init(case_si);
    return wr_params_validate(p);
}

/* The case of (tau, Bo, eps) with the sweep's options (case.h). */
static wr_status fill_case(const sweep_case_opts *o, const wr_sweep_case *c,
                           wr_case *k)
{
    wr_case_default(k);
    wr_status s = sweep_case_params(o, c, &k->params, NULL);
    if (s != WR_OK)
        return s;
    k->relax.ntheta = (size_t)o->ntheta; /* 0: the automatic grid */
    k->relax.nr = (size_t)o->nr;
    /* every case on its grid from its seed: with a fixed --nr/--ntheta the
     * automatic grid, and so an automatic start, would vary from case to
     * case */
    k->levels = 1;
    k->relax.seed = o->seed;
    k->relax.zeta_noise = o->noise;
    k->run.max_steps = (uint64_t)o->max_steps;
    k->run.ftol = o->ftol;
    if (o->etol >= 0)
        k->run.etol = o->etol;
    k->run.require_both = o->require_both;
    k->run.max_seconds = o->max_seconds;
    k->protocol = o->have_protocol ? o->protocol : NULL;
    return WR_OK;
}

/* --save-fields: DIR/case-ID/zeta.npy, radii.npy, sheet.json. */
static void save_fields(const sweep_case_opts *o, const wr_sweep_case *c,
                        const wr_params *p, const wr_relax *rx, size_t nr,
                        size_t nt)
{
    const char *dir = o->save_dir;
    size_t id = c->id;
    cli_si cs;
    wr_params q;
    if (sweep_case_params(o, c, &q, &cs) != WR_OK)
        cli_si_init(&cs);
    double *z = malloc(nr * nt * sizeof *z), *r = malloc(nr * sizeof *r);
    if (!z || !r || wr_relax_get_state(rx, NULL, NULL, z) != WR_OK ||
        wr_relax_radii(rx, r) != WR_OK) {
        free(z);
        free(r);
        return;
    }
    char d[1024], f[1100];
    snprintf(d, sizeof d, "%s/case-%zu", dir, id);
    mkdir(d, 0777);
    size_t sh[2] = {nr, nt}, s1[2] = {nr, 1};
    snprintf(f, sizeof f, "%s/zeta.npy", d);
    wr_npy_write(f, WR_DTYPE_FLOAT64, 2, sh, z);
    snprintf(f, sizeof f, "%s/radii.npy", d);
    wr_npy_write(f, WR_DTYPE_FLOAT64, 1, s1, r);
    cli_si_write_sheet(d, p, &cs);
    free(z);
    free(r);
}

/* Relax and measure (wr_case_run); returns the relax status (the row is
 * filled even for an unconverged run) or a setup/analysis failure. */
static wr_status relax_case(const sweep_case_opts *o, const wr_sweep_case *c,
                            wr_sweep_row *w)
{
    wr_case k;
    wr_status fs = fill_case(o, c, &k);
    if (fs != WR_OK)
        return fs;
    wr_case_result cr;
    wr_relax *rx = NULL;
    wr_status s = wr_case_run(&k, &cr, o->save_dir ? &rx : NULL);
    if (!cr.relaxed) { /* setup failed, or a protocol ran no stage */
        wr_case_result_free(&cr);
        return s;
    }
    /* fits: sweep_case_parse refused a longer canonical spec */
    snprintf(w->protocol, sizeof w->protocol, "%.*s",
             (int)(sizeof w->protocol - 1), cr.protocol);
    wr_status st = cr.status;
    /* a fault (WR_ENUMERIC, ...) has no stop of its own to record */
    w->stop = st == WR_OK || st == WR_EMAXITER || st == WR_EMAXTIME ||
                      st == WR_ESTOPPED
                  ? (int)cr.relax.stop
                  : WR_SWEEP_NONE;
    w->steps = cr.relax.steps;
    w->energy = cr.relax.energy.total;
    w->force_inf = cr.relax.force_inf;
    if (rx && st != WR_ENUMERIC)
        save_fields(o, c, &cr.params, rx, cr.nr, cr.ntheta);
    if (cr.measured) {
        w->L_measured = cr.L_measured;
        w->L_fit = cr.L_fit;
        w->pattern = (int)cr.pattern;
    }
    if (cr.measured && isfinite(cr.L_measured)) {
        const wr_analysis_summary *sm = &cr.summary;
        w->n_defects = sm->n_defects;
        w->net_charge = sm->net_charge;
        w->dm = sm->dm;
        w->defects_per_wrinkle = sm->defects_per_wrinkle;
        w->m_inner = sm->m_inner;
        w->m_outer = sm->m_outer;
        w->m_mean = sm->m_mean;
    }
    wr_case_result_free(&cr);
    wr_relax_destroy(rx);
    if (st == WR_OK && s != WR_OK)
        st = s;
    return st;
}

void sweep_case_run(const sweep_case_opts *o, const wr_sweep_case *c,
                    wr_sweep_row *w)
{
    if (o->have_protocol) /* recorded even if the case fails */
        wr_protocol_format(&o->po, w->protocol, sizeof w->protocol);
    wr_status s = relax_case(o, c, w);
    w->status = (int)s;
    if (s == WR_ENUMERIC || (s != WR_OK && s != WR_EMAXITER && s != WR_EMAXTIME))
        w->pattern = WR_SWEEP_NONE;
}
