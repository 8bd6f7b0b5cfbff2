/* Options of the FvK relaxer (include/wrinkle/relax.h): the table of
 * wr_relax_options, described once (options.h: name, type, default,
 * bounds, one-line doc; the order of the checkpoint's options block,
 * relax_checkpoint.c) with its defaults, validation and setting by name;
 * the defaults and validation of wr_relax_run_options (messages name the
 * field); and what the automatic values resolve to: the integrator
 * (WR_RELAX_AUTO) and the step sizes (dt_init = dt_max = 0).  No
 * equations; the physics of the options is in docs/relax.md. */
#include <string.h>

#include "option_table.h"
#include "relax_state.h"

/* Automatic steps (options dt_init = dt_max = 0), in the time of the
 * metric: diagonal masses, or P. */
#define DT_INIT_DIAG 0.1
#define DT_MAX_DIAG 0.5

static const char *init_name(int v)
{
    return wr_relax_init_name((wr_relax_init)v);
}
static const char *integrator_name(int v)
{
    return wr_relax_integrator_name((wr_relax_integrator)v);
}
static const char *precond_name(int v)
{
    return wr_relax_precond_name((wr_relax_precond)v);
}
static const char *bending_name(int v)
{
    return wr_relax_bending_name((wr_relax_bending)v);
}

#define FIELD(f, ty) WR_OPT_FIELD(wr_relax_options, f, ty, 1)
#define ANY .min = -HUGE_VAL, .max = HUGE_VAL
#define NONNEG .min = 0, .max = HUGE_VAL
/* The order of --help and of the reported keys (nr, ntheta, bending,
 * precond, precond_every, as the JSON had them before the table).  since:
 * the checkpoint version that first stores the field (nr and ntheta are in
 * its header, since 0: not in the options block); the block holds the
 * fields of each version in this order, a later version's after them. */
static const wr_opt_entry entries[] = {
    {.info = {FIELD(nr, WR_OPTION_SIZE), .symbol = "N", .def = 160,
              .min = 8, .max = 1e6, .flags = WR_OPTION_ZERO | WR_OPTION_REPORT,
              .doc = "radial nodes (0: automatic, where offered)"}},
    {.info = {FIELD(ntheta, WR_OPTION_SIZE), .symbol = "M", .def = 256,
              .min = 4, .max = 1e6, .flags = WR_OPTION_ZERO | WR_OPTION_REPORT,
              .doc = "azimuthal nodes (0: automatic, where offered)"}},
    {.info = {FIELD(r_fine, WR_OPTION_DOUBLE), .symbol = "R", .def = 0,
              .min = 1, .max = HUGE_VAL,
              .flags = WR_OPTION_MIN_OPEN | WR_OPTION_ZERO,
              .doc = "end of the uniform fine part of the radii, <= R_out "
                     "(0: min(R_out, 1.25 L_tft))"}, .since = 1},
    {.info = {FIELD(fine_fraction, WR_OPTION_DOUBLE), .symbol = "F",
              .def = 0.8, .min = 0, .max = 1, .flags = WR_OPTION_MIN_OPEN,
              .doc = "fraction of the radial cells in [1, R]"}, .since = 1},
    {.info = {FIELD(init, WR_OPTION_ENUM), .def = WR_RELAX_INIT_LAME, ANY,
              .value_name = init_name,
              .doc = "initial displacement: lame, the exact axisymmetric "
                     "one; zero, none"}, .since = 1},
    {.info = {FIELD(seed, WR_OPTION_UINT64), .symbol = "S", .def = 1, ANY,
              .doc = "seed of the zeta perturbation"}, .since = 1},
    {.info = {FIELD(zeta_noise, WR_OPTION_DOUBLE), .alias = "noise",
              .symbol = "A", .def = 1e-4, NONNEG,
              .doc = "amplitude of the uniform random zeta perturbation in "
                     "[-A, A] (0: none, an axisymmetric run)"}, .since = 1},
    {.info = {FIELD(integrator, WR_OPTION_ENUM), .def = WR_RELAX_AUTO, ANY,
              .value_name = integrator_name,
              .doc = "fire, FIRE 2.0; damped, damped velocity Verlet; auto, "
                     "damped with the preconditioner, fire without"},
     .since = 1},
    {.info = {FIELD(dt_init, WR_OPTION_DOUBLE), .symbol = "D", .def = 0,
              NONNEG, .doc = "initial step, in the time of the metric "
                             "(0: automatic)"}, .since = 1},
    {.info = {FIELD(dt_max, WR_OPTION_DOUBLE), .symbol = "D", .def = 0,
              NONNEG, .doc = "step cap, >= the initial step (0: automatic)"},
     .since = 1},
    {.info = {FIELD(damping, WR_OPTION_DOUBLE), .symbol = "G", .def = 0.2,
              NONNEG, .doc = "viscous damping rate of the damped integrator"},
     .since = 1},
    {.info = {WR_OPT_FIELD(wr_relax_options, mass_scale, WR_OPTION_DOUBLE, 3),
              .symbol = "S", .def = 1, .min = 0, .max = HUGE_VAL,
              .flags = WR_OPTION_MIN_OPEN,
              .doc = "factors on the masses of u_r, u_theta, zeta"},
     .since = 1},
    {.info = {FIELD(bending, WR_OPTION_ENUM),
              .def = WR_RELAX_BENDING_KIRCHHOFF, ANY,
              .flags = WR_OPTION_REPORT, .value_name = bending_name,
              .doc = "bending energy: kirchhoff, the Kirchhoff plate; "
                     "laplacian, (B/2) (lap zeta)^2 alone"},
     .since = 3, .before = WR_RELAX_BENDING_LAPLACIAN},
    {.info = {FIELD(precond, WR_OPTION_ENUM), .def = WR_RELAX_PRECOND_LINEAR,
              ANY, .flags = WR_OPTION_REPORT, .value_name = precond_name,
              .doc = "metric of the dynamics: linear, the linearised discrete "
                     "operator; hoop, linear plus the relaxed hoop-strain "
                     "stiffness; none, diagonal masses"}, .since = 1},
    {.info = {FIELD(precond_every, WR_OPTION_UINT64), .symbol = "K",
              .def = 100, .min = 1, .max = HUGE_VAL,
              .flags = WR_OPTION_REPORT,
              .doc = "refresh the preconditioner from the current state "
                     "every K steps"}, .since = 1},
};
static const wr_option_table table = WR_OPT_TABLE(wr_relax_options, entries);

/* wr_relax_options_table, _default, _set */
WR_OPT_FUNCTIONS(wr_relax_options, table)

wr_status wr_relax_run_options_default(wr_relax_run_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_relax_run_options_default", "o"));
    memset(o, 0, sizeof *o);
    o->max_steps = 200000;
    o->max_seconds = 0.0;
    o->ftol = 1e-4;
    o->etol = 1e-6;
    o->etol_window = 1000;
    o->history_every = 100;
    o->require_both = 1;
    return WR_OK;
}

/* The table's bounds, then the rules across fields and parameters. */
wr_status wr_relax_check_options(const wr_params *p, const wr_relax_options *o)
{
    static const char *f = "wr_relax_create";
    /* a grid beyond the table's bounds is over the budget (WR_ENOMEM) */
    if (o->nr > 1000000 || o->ntheta > 1000000 ||
        o->nr * o->ntheta > (size_t)50000000)
        return wr_fail(WR_ENOMEM, "%s: grid %zu x %zu exceeds the budget of 5e7 "
                       "nodes", f, o->nr, o->ntheta);
    WR_TRY(wr_opt_check(&table, o, f));
    if (o->nr == 0 || o->ntheta == 0)
        return wr_fail(WR_EINVAL, "%s: nr = %zu and ntheta = %zu must be given "
                       "(0, automatic, is for wr_relax_create_from)", f, o->nr,
                       o->ntheta);
    if (o->r_fine != 0.0 && !(o->r_fine <= p->r_out))
        return wr_fail(WR_EINVAL, "%s: r_fine = %g must be 0 (auto) or lie in "
                       "(1, r_out = %g]", f, o->r_fine, p->r_out);
    if (o->dt_max > 0.0 && o->dt_max < o->dt_init)
        return wr_fail(WR_EINVAL, "%s: dt_max = %g must be >= dt_init = %g", f,
                       o->dt_max, o->dt_init);
    return WR_OK;
}

wr_status wr_relax_check_run_options(const wr_relax_run_options *ro)
{
    static const char *f = "wr_relax_run";
    if (!(isfinite(ro->max_seconds) && ro->max_seconds >= 0.0))
        return wr_fail(WR_EINVAL, "%s: max_seconds = %g must be finite and >= 0",
                       f, ro->max_seconds);
    if (!(isfinite(ro->ftol) && ro->ftol >= 0.0))
        return wr_fail(WR_EINVAL, "%s: ftol = %g must be finite and >= 0", f,
                       ro->ftol);
    if (!(isfinite(ro->etol) && ro->etol >= 0.0))
        return wr_fail(WR_EINVAL, "%s: etol = %g must be finite and >= 0", f,
                       ro->etol);
    if (ro->etol_window < 1 || ro->etol_window > WR_RELAX_EWIN)
        return wr_fail(WR_EINVAL, "%s: etol_window = %llu must lie in 1..%d", f,
                       (unsigned long long)ro->etol_window, WR_RELAX_EWIN);
    if (ro->history_every < 1)
        return wr_fail(WR_EINVAL, "%s: history_every must be >= 1", f);
    if (ro->checkpoint_every > 0 && !ro->checkpoint_path)
        return wr_fail(WR_EINVAL, "%s: checkpoint_every > 0 needs a "
                       "checkpoint_path", f);
    return WR_OK;
}

wr_relax_integrator wr_relax_integrator_of(const wr_relax_options *o)
{
    if (o->integrator != WR_RELAX_AUTO)
        return o->integrator;
    return o->precond == WR_RELAX_PRECOND_NONE ? WR_RELAX_FIRE : WR_RELAX_DAMPED;
}

double wr_relax_dt_init(const wr_relax *rx)
{
    if (rx->o.dt_init > 0.0)
        return rx->o.dt_init;
    return rx->o.precond == WR_RELAX_PRECOND_NONE   ? DT_INIT_DIAG
           : rx->o.precond == WR_RELAX_PRECOND_HOOP ? WR_RELAX_HOOP_DT
                                                    : WR_RELAX_PC_DT_INIT;
}

double wr_relax_dt_max(const wr_relax *rx)
{
    if (rx->o.dt_max > 0.0)
        return fmax(rx->o.dt_max, wr_relax_dt_init(rx));
    double d = rx->o.precond == WR_RELAX_PRECOND_NONE   ? DT_MAX_DIAG
               : rx->o.precond == WR_RELAX_PRECOND_HOOP ? WR_RELAX_HOOP_DT
                                                        : WR_RELAX_PC_DT_MAX;
    return fmax(d, wr_relax_dt_init(rx));
}
