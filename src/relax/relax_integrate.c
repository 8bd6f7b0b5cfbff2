/* Explicit integrators of the FvK relaxer: FIRE 2.0 (Guénolé et al.,
 * Comput. Mater. Sci. 175, 109584 (2020), Algorithm 2 with semi-implicit
 * Euler) and damped velocity Verlet, with either metric of
 * include/wrinkle/relax.h: diagonal per-field, per-ring masses, or the
 * preconditioner P of relax_precond.c as the mass matrix (Packwood et al.,
 * J. Chem. Phys. 144, 164109 (2016)): a = P^-1 F, kinetic energy v.P v,
 * FIRE's mixing v = (1 - alpha) v + alpha (|v|_P / |P^-1 F|_P) P^-1 F.
 * With P the momentum p = P v is carried along (every update of v is
 * linear in v and P^-1 F, so p follows with F), recomputed as P v when P
 * is refreshed, and stored in checkpoints; the run loop, stopping rules and
 * step guards are in this file too.  Checkpoints are written through the
 * handle's hook rx->checkpoint_write (relax_checkpoint.c's writer, set
 * where the handle is made). */
#include <stdlib.h>
#include <string.h>

#include "relax_state.h"

/* FIRE 2.0 constants (the paper's defaults). */
#define FIRE_FINC 1.1
#define FIRE_FDEC 0.5
#define FIRE_ALPHA0 0.25
#define FIRE_FALPHA 0.99
#define FIRE_NDELAY 20
#define FIRE_DTMIN_FRAC 0.02
/* Damped Verlet step control. */
#define DAMP_NGROW 20

static int has_pc(const wr_relax *rx)
{
    return rx->o.precond != WR_RELAX_PRECOND_NONE;
}

void wr_relax_reset_integrator(wr_relax *rx)
{
    memset(rx->v, 0, 3 * rx->n * sizeof(double));
    if (rx->pm)
        memset(rx->pm, 0, 3 * rx->n * sizeof(double));
    rx->dt = wr_relax_dt_init(rx);
    rx->alpha = FIRE_ALPHA0;
    rx->npos = rx->nneg = 0;
    rx->emech_prev = NAN;
    rx->ewin_count = 0;
    rx->have_force = 0;
}


/* The loops over whole [k][n] arrays below run OpenMP-parallel over
 * (field, ring) blocks of ntheta values: every element is computed alone,
 * so the result does not depend on the thread count; the sums of dots()
 * are taken per block and added in block order. */
#define OMP_BLOCKS                                                            \
    _Pragma("omp parallel for schedule(static) if (rx->n >= WR_RELAX_OMP_MIN)")

/* Forces F = -grad E and their max-norm in one sweep (the same value as
 * wr_fvk_force_inf: per-block maxima combined by max, exact in any order). */
static void eval_force(wr_relax *rx)
{
    const size_t nt = rx->nt, nr = rx->nr;
    const long nb = (long)(3 * nr);
    double m = 0.0;
    wr_fvk_energy(rx, rx->x, &rx->e, rx->f);
#pragma omp parallel for schedule(static) reduction(max : m) \
    if (rx->n >= WR_RELAX_OMP_MIN)
    for (long bl = 0; bl < nb; bl++) {
        double *f = rx->f + (size_t)bl * nt, s = 0.0;
        for (size_t j = 0; j < nt; j++) {
            f[j] = -f[j];
            double t = fabs(f[j]);
            s = t > s ? t : s;
        }
        s /= rx->wn[(size_t)bl % nr] * rx->dth;
        m = s > m ? s : m;
    }
    rx->force_inf = m;
}

/* u += H_uu^-1 F_u at the current forces.  P's in-plane block is
 * S^1/2 H_uu S^1/2 + shift S (S the mass factors of u_r, u_theta; 1 by
 * default), so the step is S^1/2 P_uu^-1 S^1/2 F_u (the scaling is skipped
 * for unit factors, which keeps default runs bit-identical). */
static void newton_inplane(wr_relax *rx)
{
    const size_t n = rx->n, nt = rx->nt;
    const long nb = (long)(2 * rx->nr);
    const double c0 = sqrt(rx->o.mass_scale[0]), c1 = sqrt(rx->o.mass_scale[1]);
    const int unit = c0 == 1.0 && c1 == 1.0;
    if (!unit)
        for (size_t i = 0; i < 2 * n; i++)
            rx->f[i] *= i < n ? c0 : c1;
    wr_relax_pc_solve(rx, rx->f, rx->g, WR_PC_INPLANE);
    OMP_BLOCKS
    for (long bl = 0; bl < nb; bl++) {
        double *x = rx->x + (size_t)bl * nt;
        const double *g = rx->g + (size_t)bl * nt;
        const double c = (size_t)bl < rx->nr ? c0 : c1;
        if (unit)
            for (size_t j = 0; j < nt; j++)
                x[j] += g[j];
        else
            for (size_t j = 0; j < nt; j++)
                x[j] += c * g[j];
    }
}

/* Forces (minus the gradient) at the current state, and M^-1 F.
 *
 * With P and elim set, the in-plane field is first eliminated: the energy
 * is quadratic in (u_r, u_theta) for fixed zeta with the constant Hessian
 * that is P's in-plane block (up to the zero-mode shift), so
 * u += P_uu^-1 F_u is its exact minimiser; the forces are then evaluated
 * again, F_u vanishes to round-off, and only zeta moves in the dynamics
 * (g_u = 0), on the energy minimised over u, whose Hessian is the Schur
 * complement that P's zeta block stands for.  A step then costs two energy
 * evaluations and one banded solve per mode and block.  Without elim (the
 * force at the start of a run, and after an undone step) the state is not
 * changed, so that a resumed run is bit-identical. */
static void compute_force(wr_relax *rx, int elim)
{
    eval_force(rx);
    if (has_pc(rx) && rx->pc_ready) {
        const size_t nt = rx->nt;
        const long nb = (long)(2 * rx->nr);
        if (elim) {
            newton_inplane(rx);
            eval_force(rx);
        }
        OMP_BLOCKS
        for (long bl = 0; bl < nb; bl++)
            memset(rx->g + (size_t)bl * nt, 0, nt * sizeof *rx->g);
        wr_relax_pc_solve(rx, rx->f, rx->g, WR_PC_ZETA);
    }
    rx->have_force = 1;
}

/* Sums over rings in a fixed order: P = F.v, |v|_M^2 = v.M v,
 * |F|_{M^-1}^2 = F.M^-1 F (M the masses or P). */
static void dots(const wr_relax *rx, double *P, double *vv, double *ff)
{
    const size_t nt = rx->nt, nr = rx->nr;
    const long nb = (long)(3 * nr);
    const int pc = has_pc(rx);
    double *d = rx->ring_d;
    OMP_BLOCKS
    for (long bl = 0; bl < nb; bl++) {
        const size_t o = (size_t)bl * nt;
        const double *v = rx->v + o, *F = rx->f + o;
        double a = 0.0, b = 0.0, c = 0.0;
        if (pc) {
            const double *p = rx->pm + o, *g = rx->g + o;
            for (size_t j = 0; j < nt; j++) {
                a += F[j] * v[j];
                b += v[j] * p[j];
                c += F[j] * g[j];
            }
        } else {
            for (size_t j = 0; j < nt; j++) {
                a += F[j] * v[j];
                b += v[j] * v[j];
                c += F[j] * F[j];
            }
        }
        d[3 * bl] = a;
        d[3 * bl + 1] = b;
        d[3 * bl + 2] = c;
    }
    double sp = 0.0, sv = 0.0, sf = 0.0;
    for (size_t b = 0; b < 3 * nr; b++) {
        const double m = rx->mass[b];
        sp += d[3 * b];
        sv += pc ? d[3 * b + 1] : m * d[3 * b + 1];
        sf += pc ? d[3 * b + 2] : d[3 * b + 2] / m;
    }
    *P = sp;
    *vv = sv;
    *ff = sf;
}

/* v = decay * v + h M^-1 F, block by block (field, ring); with P also
 * p = decay * p + h F. */
static void kick(wr_relax *rx, double decay, double h)
{
    const size_t nt = rx->nt, nb = 3 * rx->nr;
    const int pc = has_pc(rx);
#pragma omp parallel for schedule(dynamic, 4) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long bl = 0; bl < (long)nb; bl++) {
        const size_t b = (size_t)bl, o = (b / rx->nr) * rx->n + (b % rx->nr) * nt;
        double *v = rx->v + o;
        const double *F = rx->f + o;
        if (pc) {
            double *p = rx->pm + o;
            const double *g = rx->g + o;
            for (size_t j = 0; j < nt; j++) {
                v[j] = decay * v[j] + h * g[j];
                p[j] = decay * p[j] + h * F[j];
            }
            continue;
        }
        const double c = h / rx->mass[b];
        for (size_t j = 0; j < nt; j++)
            v[j] = decay * v[j] + c * F[j];
    }
}

/* FIRE's mixing and drift: v = (1 - a) v + a s M^-1 F, x += dt v. */
static void mix_drift(wr_relax *rx, double a, double s, double dt)
{
    const size_t nt = rx->nt, nb = 3 * rx->nr;
    const int pc = has_pc(rx);
#pragma omp parallel for schedule(dynamic, 4) if (rx->n >= WR_RELAX_OMP_MIN)
    for (long bl = 0; bl < (long)nb; bl++) {
        const size_t b = (size_t)bl, o = (b / rx->nr) * rx->n + (b % rx->nr) * nt;
        double *v = rx->v + o, *x = rx->x + o;
        const double *F = rx->f + o;
        if (pc) {
            double *p = rx->pm + o;
            const double *g = rx->g + o;
            for (size_t j = 0; j < nt; j++) {
                v[j] = (1.0 - a) * v[j] + a * s * g[j];
                p[j] = (1.0 - a) * p[j] + a * s * F[j];
                x[j] += dt * v[j];
            }
            continue;
        }
        const double c = a * s / rx->mass[b];
        for (size_t j = 0; j < nt; j++) {
            v[j] = (1.0 - a) * v[j] + c * F[j];
            x[j] += dt * v[j];
        }
    }
}

static void drift(wr_relax *rx, double h)
{
    const size_t nt = rx->nt;
    const long nb = (long)(3 * rx->nr);
    OMP_BLOCKS
    for (long bl = 0; bl < nb; bl++) {
        double *x = rx->x + (size_t)bl * nt;
        const double *v = rx->v + (size_t)bl * nt;
        for (size_t j = 0; j < nt; j++)
            x[j] += h * v[j];
    }
}

/* a *= s over a [3][n] array. */
static void scale(wr_relax *rx, double *a, double s)
{
    const size_t nt = rx->nt;
    const long nb = (long)(3 * rx->nr);
    OMP_BLOCKS
    for (long bl = 0; bl < nb; bl++) {
        double *y = a + (size_t)bl * nt;
        for (size_t j = 0; j < nt; j++)
            y[j] *= s;
    }
}

static void fire_step(wr_relax *rx)
{
    const size_t m = 3 * rx->n;
    const double dtmax = wr_relax_dt_max(rx), dtmin = FIRE_DTMIN_FRAC * dtmax;
    double P, vv, ff;
    dots(rx, &P, &vv, &ff);
    if (P > 0.0) {
        rx->npos++;
        rx->nneg = 0;
        if (rx->npos > FIRE_NDELAY) {
            rx->dt = fmin(rx->dt * FIRE_FINC, dtmax);
            rx->alpha *= FIRE_FALPHA;
        }
    } else {
        rx->npos = 0;
        rx->nneg++;
        if (rx->step >= FIRE_NDELAY) { /* initial delay */
            if (rx->dt * FIRE_FDEC >= dtmin)
                rx->dt *= FIRE_FDEC;
            rx->alpha = FIRE_ALPHA0;
        }
        drift(rx, -0.5 * rx->dt);
        memset(rx->v, 0, m * sizeof *rx->v);
        if (has_pc(rx))
            memset(rx->pm, 0, m * sizeof *rx->pm);
    }
    const double dt = rx->dt;
    kick(rx, 1.0, dt);
    dots(rx, &P, &vv, &ff);
    mix_drift(rx, rx->alpha, ff > 0.0 ? sqrt(vv / ff) : 0.0, dt);
    compute_force(rx, 1);
}

/* The [3][n] arrays a step may have to undo, in a fixed order: state and
 * velocities (FIRE), plus forces (damped, which keeps the forces of the
 * rejected step's start); with P also the momentum and P^-1 F. */
static size_t backup_arrays(wr_relax *rx, double **a)
{
    size_t k = 0;
    a[k++] = rx->x;
    a[k++] = rx->v;
    if (has_pc(rx))
        a[k++] = rx->pm;
    if (rx->o.integrator == WR_RELAX_DAMPED) {
        a[k++] = rx->f;
        if (has_pc(rx))
            a[k++] = rx->g;
    }
    return k;
}

size_t wr_relax_backup_fields(const wr_relax_options *o)
{
    const int pc = o->precond != WR_RELAX_PRECOND_NONE;
    return wr_relax_integrator_of(o) == WR_RELAX_DAMPED ? 3 + 2 * (size_t)pc
                                                        : 2 + (size_t)pc;
}

static void backup(wr_relax *rx, double *bk, int restore)
{
    double *a[5];
    const size_t na = backup_arrays(rx, a), nt = rx->nt, nb3 = 3 * rx->nr;
    const long nb = (long)(na * nb3);
    OMP_BLOCKS
    for (long bl = 0; bl < nb; bl++) {
        const size_t k = (size_t)bl / nb3, o = ((size_t)bl % nb3) * nt;
        double *src = a[k] + o, *dst = bk + (size_t)bl * nt;
        if (restore)
            memcpy(src, dst, nt * sizeof *bk);
        else
            memcpy(dst, src, nt * sizeof *bk);
    }
}

/* Damped velocity Verlet: m dv/dt = F - gamma m v, damping applied as an
 * exact decay exp(-gamma dt / 2) on each half kick.  A rise of the
 * mechanical energy E + KE (instability) rejects the step and halves dt;
 * DAMP_NGROW accepted steps in a row grow it by 1.1 up to dt_max. */
static wr_status damped_step(wr_relax *rx, double *bk)
{
    double P, vv, ff;
    if (isnan(rx->emech_prev)) {
        dots(rx, &P, &vv, &ff);
        rx->emech_prev = rx->e.total + 0.5 * vv;
    }
    for (int attempt = 0; attempt < 60; attempt++) {
        const double dt = rx->dt, dec = exp(-0.5 * rx->o.damping * dt);
        const wr_relax_energy e0 = rx->e;
        const double f0 = rx->force_inf;
        backup(rx, bk, 0);
        kick(rx, dec, 0.5 * dt);
        drift(rx, dt);
        compute_force(rx, 1);
        kick(rx, 1.0, 0.5 * dt);
        scale(rx, rx->v, dec);
        if (has_pc(rx))
            scale(rx, rx->pm, dec);
        dots(rx, &P, &vv, &ff);
        double em = rx->e.total + 0.5 * vv;
        double scale = fabs(rx->e.stretch) + fabs(rx->e.bend) +
                       fabs(rx->e.substrate) + fabs(rx->e.boundary);
        if (isfinite(em) && em <= rx->emech_prev + 1e-12 * scale) {
            rx->emech_prev = em;
            if (++rx->npos >= DAMP_NGROW) {
                rx->dt = fmin(rx->dt * FIRE_FINC, wr_relax_dt_max(rx));
                rx->npos = 0;
            }
            return WR_OK;
        }
        backup(rx, bk, 1);
        rx->e = e0;
        rx->force_inf = f0;
        rx->dt *= 0.5;
        rx->npos = 0;
        rx->nneg++;
    }
    return wr_fail(WR_ENUMERIC, "wr_relax_run: damped step rejected 60 times at "
                   "step %llu (dt = %g)", (unsigned long long)rx->step, rx->dt);
}

wr_status wr_relax_hist_push(wr_relax *rx)
{
    if (rx->nhist == rx->hcap) {
        size_t cap = rx->hcap ? 2 * rx->hcap : 256;
        double *h = realloc(rx->hist, cap * WR_RELAX_HCOLS * sizeof *h);
        if (!h)
            return wr_fail(WR_ENOMEM, "wr_relax_run: out of memory (history)");
        rx->hist = h;
        rx->hcap = cap;
    }
    double *row = rx->hist + rx->nhist * WR_RELAX_HCOLS;
    row[0] = (double)rx->step;
    row[1] = rx->e.stretch;
    row[2] = rx->e.bend;
    row[3] = rx->e.substrate;
    row[4] = rx->e.boundary;
    row[5] = rx->e.total;
    row[6] = rx->force_inf;
    row[7] = rx->dt;
    rx->nhist++;
    return WR_OK;
}

static double energy_change(const wr_relax *rx, uint64_t w)
{
    if (rx->ewin_count <= w)
        return INFINITY;
    double a = rx->ewin[rx->step % (WR_RELAX_EWIN + 1)];
    double b = rx->ewin[(rx->step - w) % (WR_RELAX_EWIN + 1)];
    return fabs(a - b) / fmax(fabs(a), 1e-300);
}

int wr_relax_stop_converged(wr_relax_stop stop)
{
    return stop == WR_RELAX_STOP_FORCE || stop == WR_RELAX_STOP_ENERGY ||
           stop == WR_RELAX_STOP_BOTH;
}

static void fill_result(const wr_relax *rx, wr_relax_result *res,
                        wr_relax_stop stop, uint64_t step0, double t0,
                        uint64_t w)
{
    if (!res)
        return;
    res->stop = stop;
    res->steps = rx->step;
    res->steps_run = rx->step - step0;
    res->seconds = wr_seconds() - t0;
    res->energy = rx->e;
    res->force_inf = rx->force_inf;
    res->energy_change = energy_change(rx, w);
    res->dt = rx->dt;
}

/* A FIRE step that makes the energy or force non-finite, or lets the
 * energy run away above e_cap, is undone: state, velocities and integrator
 * scalars return to the last good step (forces recomputed from it,
 * bit-identical), and the run stops with WR_ENUMERIC.  bk holds
 * wr_relax_backup_fields() arrays of 3 n doubles. */
static wr_status fire_step_guarded(wr_relax *rx, double *bk, double e_cap)
{
    const double dt = rx->dt, alpha = rx->alpha;
    const int64_t npos = rx->npos, nneg = rx->nneg;
    backup(rx, bk, 0);
    fire_step(rx);
    if (isfinite(rx->e.total) && isfinite(rx->force_inf) &&
        rx->e.total <= e_cap)
        return WR_OK;
    const double bad_dt = rx->dt, bad_e = rx->e.total;
    backup(rx, bk, 1);
    rx->dt = dt;
    rx->alpha = alpha;
    rx->npos = npos;
    rx->nneg = nneg;
    compute_force(rx, 0);
    return wr_fail(WR_ENUMERIC, "wr_relax_run: energy %s at step %llu "
                   "(E = %g, dt = %g): the step is unstable or the load has "
                   "no equilibrium; the state of step %llu is kept",
                   isfinite(bad_e) && isfinite(rx->force_inf) ? "ran away"
                                                              : "not finite",
                   (unsigned long long)rx->step + 1, bad_e, bad_dt,
                   (unsigned long long)rx->step);
}

/* Runaway cap of a run: a stable damped dynamics never gets above its
 * starting mechanical energy E + KE (FIRE's uphill steps overshoot by far
 * less than the energy scale); 10 times the starting energy scale above it
 * is an unstable step, not physics. */
static double runaway_cap(const wr_relax *rx)
{
    double P, vv, ff;
    dots(rx, &P, &vv, &ff);
    const wr_relax_energy *e = &rx->e;
    double scale = fabs(e->stretch) + fabs(e->bend) + fabs(e->substrate) +
                   fabs(e->boundary) + 0.5 * vv;
    return e->total + 0.5 * vv + 10.0 * fmax(scale, 1e-300);
}

/* Refresh P from the current state; P^-1 F and the momentum P v follow. */
static wr_status pc_refresh(wr_relax *rx)
{
    const double t0 = wr_seconds();
    WR_TRY(wr_relax_pc_refresh(rx));
    memset(rx->g, 0, 2 * rx->n * sizeof *rx->g);
    wr_relax_pc_solve(rx, rx->f, rx->g, WR_PC_ZETA);
    WR_TRY(wr_relax_pc_apply(rx, rx->v, rx->pm));
    rx->emech_prev = NAN; /* damped: the kinetic energy is now v.P_new v */
    rx->pc_seconds += wr_seconds() - t0;
    return WR_OK;
}

/* One step of the chosen integrator plus the bookkeeping after it. */
static wr_status advance(wr_relax *rx, const wr_relax_run_options *ro,
                         double *bk, double e_cap)
{
    wr_status s = WR_OK;
    if (has_pc(rx) && rx->step - rx->pc_step >= rx->o.precond_every)
        WR_TRY(pc_refresh(rx));
    if (rx->o.integrator == WR_RELAX_FIRE)
        s = fire_step_guarded(rx, bk, e_cap);
    else
        s = damped_step(rx, bk);
    if (s != WR_OK)
        return s;
    rx->step++;
    rx->ewin[rx->step % (WR_RELAX_EWIN + 1)] = rx->e.total;
    rx->ewin_count++;
    if (!isfinite(rx->e.total) || !isfinite(rx->force_inf))
        return wr_fail(WR_ENUMERIC, "wr_relax_run: energy or force not finite at "
                       "step %llu (dt = %g): the step is unstable or the load "
                       "has no equilibrium", (unsigned long long)rx->step, rx->dt);
    if (rx->step % ro->history_every == 0)
        WR_TRY(wr_relax_hist_push(rx));
    if (ro->checkpoint_every && rx->step % ro->checkpoint_every == 0)
        WR_TRY(rx->checkpoint_write(rx, ro->checkpoint_path));
    return WR_OK;
}

wr_status wr_relax_run(wr_relax *rx, const wr_relax_run_options *ro,
                       wr_relax_result *res)
{
    static const char *f = "wr_relax_run";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    WR_TRY(wr_check_ptr(ro, f, "ro"));
    WR_TRY(wr_relax_check_run_options(ro));
    const double t0 = wr_seconds();
    const uint64_t step0 = rx->step, w = ro->etol_window;
    /* backup of the last good step */
    const size_t nbk = wr_relax_backup_fields(&rx->o) * 3;
    WR_TRY(wr_check_memory(f, "the run's backup of the state",
                           wr_bytes(rx->n, nbk * sizeof(double))));
    double *bk = malloc(nbk * rx->n * sizeof *bk);
    if (!bk)
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    const uint64_t ref0 = rx->pc_refreshes;
    rx->pc_seconds = 0.0;
    wr_status s = WR_OK;
    if (!rx->have_force)
        compute_force(rx, 0);
    if (has_pc(rx) && !rx->pc_ready) /* first P, from the starting state */
        s = pc_refresh(rx);
    if (s == WR_OK && rx->step == 0 && rx->nhist == 0) {
        rx->ewin[0] = rx->e.total;
        rx->ewin_count = 1;
        s = wr_relax_hist_push(rx);
    }
    if (s != WR_OK) {
        free(bk);
        return s;
    }
    wr_relax_stop stop;
    const double e_cap = runaway_cap(rx);
    for (;;) {
        if (!isfinite(rx->e.total) || !isfinite(rx->force_inf)) {
            s = wr_fail(WR_ENUMERIC, "%s: energy or force not finite", f);
            stop = WR_RELAX_STOP_STEPS;
            break;
        }
        /* etol = 0: no energy criterion, the force alone decides */
        const int fok = rx->force_inf <= ro->ftol, eon = ro->etol > 0.0;
        const int eok = eon && energy_change(rx, w) <= ro->etol;
        if (ro->require_both && eon ? fok && eok : fok || eok) {
            stop = fok && eok ? WR_RELAX_STOP_BOTH
                              : fok ? WR_RELAX_STOP_FORCE : WR_RELAX_STOP_ENERGY;
            break;
        }
        if (rx->step >= ro->max_steps) {
            stop = WR_RELAX_STOP_STEPS;
            s = wr_fail(WR_EMAXITER, "%s: %llu steps without convergence "
                        "(force_inf = %.3g, ftol = %.3g; energy change %.3g, "
                        "etol = %.3g; %s)", f, (unsigned long long)rx->step,
                        rx->force_inf, ro->ftol, energy_change(rx, w),
                        ro->etol, !eon ? "the force alone decides"
                        : ro->require_both ? "both needed" : "either suffices");
            break;
        }
        double el = wr_seconds() - t0;
        if (ro->max_seconds > 0.0 && el >= ro->max_seconds) {
            stop = WR_RELAX_STOP_TIME;
            s = wr_fail(WR_EMAXTIME, "%s: wall-clock limit %.3g s reached at "
                        "step %llu", f, ro->max_seconds,
                        (unsigned long long)rx->step);
            break;
        }
        if ((s = advance(rx, ro, bk, e_cap)) != WR_OK) {
            stop = WR_RELAX_STOP_STEPS;
            break;
        }
        if (ro->monitor) {
            wr_relax_info info = {rx->step, rx->e.total, rx->force_inf,
                                  energy_change(rx, w), rx->dt,
                                  wr_seconds() - t0};
            if (ro->monitor(&info, ro->user) != 0) {
                stop = WR_RELAX_STOP_MONITOR;
                s = wr_fail(WR_ESTOPPED, "%s: stopped by the monitor at step "
                            "%llu", f, (unsigned long long)rx->step);
                break;
            }
        }
    }
    free(bk);
    fill_result(rx, res, stop, step0, t0, w);
    if (res) {
        res->precond_refreshes = rx->pc_refreshes - ref0;
        res->precond_seconds = rx->pc_seconds;
    }
    return s;
}

/* Max-norm in-plane force at rx->f (units of force_inf). */
static double inplane_force_inf(const wr_relax *rx)
{
    double res = 0.0;
    for (size_t i = 0; i < rx->nr; i++)
        for (size_t k = 0; k < 2; k++) {
            const double *a = rx->f + k * rx->n + i * rx->nt;
            for (size_t j = 0; j < rx->nt; j++)
                res = fmax(res, fabs(a[j]) / (rx->wn[i] * rx->dth));
        }
    return res;
}

/* Exact elimination of the in-plane field (relax.h): Newton steps with the
 * in-plane block of P (newton_inplane: the exact stretching Hessian up to
 * the zero-mode shift, so each step contracts the error by the shift's
 * factor; two or three steps reach round-off).  The best state is kept; on
 * failure the state is restored. */
wr_status wr_relax_eliminate_inplane(wr_relax *rx, double *residual)
{
    static const char *f = "wr_relax_eliminate_inplane";
    WR_TRY(wr_check_ptr(rx, f, "rx"));
    if (!rx->pm)
        return wr_fail(WR_EINVAL, "%s: needs the preconditioner (precond "
                       "linear): its in-plane block is the elimination", f);
    if (!rx->pc_ready)
        WR_TRY(wr_relax_pc_refresh(rx));
    const size_t n2 = 2 * rx->n;
    double *x0 = malloc(n2 * sizeof *x0), *best = malloc(n2 * sizeof *best);
    if (!x0 || !best) {
        free(x0);
        free(best);
        return wr_fail(WR_ENOMEM, "%s: out of memory", f);
    }
    memcpy(x0, rx->x, n2 * sizeof *x0);
    double res = INFINITY, bres = INFINITY;
    wr_status s = WR_OK;
    for (int it = 0; it < 9; it++) {
        eval_force(rx);
        res = inplane_force_inf(rx);
        if (!isfinite(res)) {
            s = wr_fail(WR_ENUMERIC, "%s: in-plane force is not finite", f);
            break;
        }
        if (!(res < bres)) /* no progress: go back to the best state */
            break;
        bres = res;
        memcpy(best, rx->x, n2 * sizeof *best);
        if (res == 0.0 || it == 8)
            break;
        newton_inplane(rx);
    }
    memcpy(rx->x, s == WR_OK ? best : x0, n2 * sizeof *best);
    free(x0);
    free(best);
    rx->have_force = 0;
    wr_relax_reset_integrator(rx);
    if (s != WR_OK)
        return s;
    if (residual)
        *residual = bres;
    return WR_OK;
}
