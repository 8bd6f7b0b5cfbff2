/* Options of the FvK relaxer (include/wrinkle/relax.h): the defaults of
 * wr_relax_options and wr_relax_run_options, their validation (messages
 * name the field), and what the automatic values resolve to: the
 * integrator (WR_RELAX_AUTO) and the step sizes (dt_init = dt_max = 0).
 * No equations; the physics of the options is in docs/relax.md. */
#include <string.h>

#include "relax_state.h"

/* Automatic steps (options dt_init = dt_max = 0), in the time of the
 * metric: diagonal masses, or P. */
#define DT_INIT_DIAG 0.1
#define DT_MAX_DIAG 0.5

wr_status wr_relax_options_default(wr_relax_options *o)
{
    WR_TRY(wr_check_ptr(o, "wr_relax_options_default", "o"));
    memset(o, 0, sizeof *o);
    o->nr = 160;
    o->ntheta = 256;
    o->r_fine = 0.0;
    o->fine_fraction = 0.8;
    o->init = WR_RELAX_INIT_LAME;
    o->seed = 1;
    o->zeta_noise = 1e-4;
    o->integrator = WR_RELAX_AUTO;
    o->dt_init = 0.0;
    o->dt_max = 0.0;
    o->damping = 0.2;
    o->mass_scale[0] = o->mass_scale[1] = o->mass_scale[2] = 1.0;
    o->precond = WR_RELAX_PRECOND_LINEAR;
    o->precond_every = 100;
    o->bending = WR_RELAX_BENDING_KIRCHHOFF;
    return WR_OK;
}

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

wr_status wr_relax_check_options(const wr_params *p, const wr_relax_options *o)
{
    static const char *f = "wr_relax_create";
    if (o->nr < 8)
        return wr_fail(WR_EINVAL, "%s: nr = %zu must be >= 8", f, o->nr);
    if (o->ntheta < 4)
        return wr_fail(WR_EINVAL, "%s: ntheta = %zu must be >= 4", f, o->ntheta);
    if (o->nr > 1000000 || o->ntheta > 1000000 ||
        o->nr * o->ntheta > (size_t)50000000)
        return wr_fail(WR_ENOMEM, "%s: grid %zu x %zu exceeds the budget of 5e7 "
                       "nodes", f, o->nr, o->ntheta);
    if (o->r_fine != 0.0 && !(o->r_fine > 1.0 && o->r_fine <= p->r_out))
        return wr_fail(WR_EINVAL, "%s: r_fine = %g must be 0 (auto) or lie in "
                       "(1, r_out = %g]", f, o->r_fine, p->r_out);
    if (!(o->fine_fraction > 0.0 && o->fine_fraction <= 1.0))
        return wr_fail(WR_EINVAL, "%s: fine_fraction = %g must lie in (0, 1]", f,
                       o->fine_fraction);
    if (o->init != WR_RELAX_INIT_LAME && o->init != WR_RELAX_INIT_ZERO)
        return wr_fail(WR_EINVAL, "%s: unknown init %d", f, (int)o->init);
    if (o->integrator != WR_RELAX_FIRE && o->integrator != WR_RELAX_DAMPED &&
        o->integrator != WR_RELAX_AUTO)
        return wr_fail(WR_EINVAL, "%s: unknown integrator %d", f,
                       (int)o->integrator);
    if (!(isfinite(o->zeta_noise) && o->zeta_noise >= 0.0))
        return wr_fail(WR_EINVAL, "%s: zeta_noise = %g must be finite and >= 0",
                       f, o->zeta_noise);
    if (!(isfinite(o->dt_init) && o->dt_init >= 0.0))
        return wr_fail(WR_EINVAL, "%s: dt_init = %g must be finite and >= 0 "
                       "(0: automatic)", f, o->dt_init);
    if (!(isfinite(o->dt_max) && o->dt_max >= 0.0))
        return wr_fail(WR_EINVAL, "%s: dt_max = %g must be finite and >= 0 "
                       "(0: automatic)", f, o->dt_max);
    if (o->dt_max > 0.0 && o->dt_max < o->dt_init)
        return wr_fail(WR_EINVAL, "%s: dt_max = %g must be >= dt_init = %g", f,
                       o->dt_max, o->dt_init);
    if (o->precond != WR_RELAX_PRECOND_NONE &&
        o->precond != WR_RELAX_PRECOND_LINEAR &&
        o->precond != WR_RELAX_PRECOND_HOOP)
        return wr_fail(WR_EINVAL, "%s: unknown precond %d", f, (int)o->precond);
    if (o->precond_every < 1)
        return wr_fail(WR_EINVAL, "%s: precond_every must be >= 1", f);
    if (o->bending != WR_RELAX_BENDING_KIRCHHOFF &&
        o->bending != WR_RELAX_BENDING_LAPLACIAN)
        return wr_fail(WR_EINVAL, "%s: unknown bending %d (kirchhoff or "
                       "laplacian)", f, (int)o->bending);
    if (!(isfinite(o->damping) && o->damping >= 0.0))
        return wr_fail(WR_EINVAL, "%s: damping = %g must be finite and >= 0", f,
                       o->damping);
    for (int k = 0; k < 3; k++)
        if (!(isfinite(o->mass_scale[k]) && o->mass_scale[k] > 0.0))
            return wr_fail(WR_EINVAL, "%s: mass_scale[%d] = %g must be > 0", f,
                           k, o->mass_scale[k]);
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
