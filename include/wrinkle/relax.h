/* Explicit-time Foppl-von Karman relaxer of the Lamé set-up (docs/theory.md
 * Sec. 6; paper SI Sec. 7A, which used ABAQUS/Explicit with fictitious
 * damping).
 *
 * State: in-plane displacements u_r, u_theta and deflection zeta on the
 * annulus [1, R_out] (library units, params.h), nodes at radii r_i
 * (i = 0..nr-1, r_0 = 1, r_{nr-1} = R_out, a stretched grid: uniform over
 * [1, r_fine], geometric beyond) times ntheta uniform angles
 * theta_j = 2 pi j / ntheta.  Arrays are C-contiguous [nr][ntheta].
 *
 * The discrete energy is the definition; forces are minus its exact
 * gradient.  With h_i = r_{i+1} - r_i, midpoints m = (r_i + r_{i+1})/2,
 * D the spectral d/dtheta (Nyquist mode zeroed) and D2 the spectral
 * d^2/dtheta^2, C = Y/(1 - nu^2):
 *
 *   E_stretch = sum_{cells i, j} (C/2) [e_rr^2 + e_tt^2 + 2 nu e_rr e_tt
 *               + 2 (1 - nu) e_rt^2]  m h_i dtheta, evaluated at midpoints:
 *     e_rr = (u_r,i+1 - u_r,i)/h + z_r^2/2,  z_r = (zeta_i+1 - zeta_i)/h,
 *     e_tt = (D u_t + u_r)/m + (D zeta)^2/(2 m^2),
 *     e_rt = (1/2)(D u_r/m + (u_t,i+1 - u_t,i)/h - u_t/m + z_r D zeta/m)
 *     (u_r, u_t, D u_r, ... at the midpoint are averages of the two nodes;
 *     e_rt includes -u_theta/r: docs/theory.md Sec. 3, inconsistency 4)
 *   E_bend    = sum_{nodes} (B/2) [(lap zeta)^2 - 2 (1 - nu) det H]
 *               r_i Delta_i dtheta  (Kirchhoff, the default; the term
 *               det H is dropped with bending = laplacian),
 *     lap zeta = [m_+ (zeta_i+1 - zeta_i)/h_i - m_- (zeta_i - zeta_i-1)/h_i-1]
 *                / (r_i Delta_i) + D2 zeta / r_i^2,  Delta_i = (h_i-1 + h_i)/2
 *     (the full polar Laplacian in conservative form; at the two edge
 *     nodes the one-sided quadratic through three nodes, half cells kept),
 *     H = grad grad zeta with H_rr = zeta_rr (three-point second
 *     difference; the edge quadratic at the edges), H_tt = lap zeta - H_rr
 *     (= zeta_r / r + D2 zeta / r^2 with the central zeta_r), H_rt =
 *     d_r(D zeta) / r - D zeta / r^2 (the same zeta_r stencil applied to
 *     D zeta): det H = H_rr H_tt - H_rt^2.  Pointwise, the density is
 *     (B/2) [H_rr^2 + H_tt^2 + 2 nu H_rr H_tt + 2 (1 - nu) H_rt^2] >= 0.
 *     The det term integrates to edge terms only; on fields that vanish
 *     near both edges the two forms differ by O(h^2).
 *   E_subst   = sum_{nodes} (K/2) zeta^2 r_i Delta_i dtheta (trapezoid, half
 *     cells at the two edges)
 *   E_bdry    = dtheta [ sum_j u_r(1, theta_j) - (R_out/tau) sum_j u_r(R_out,
 *     theta_j) ]  (dead loads gamma_in = 1 inward at r = 1, gamma_out =
 *     1/tau outward at R_out, along the reference radial direction).
 * Rigid rotations (u_theta = omega r) and translations (u_r = a cos theta,
 * u_theta = -a sin theta) cost exactly zero (up to round-off).
 *
 * Dynamics: M dv/dt = F with per-field, per-ring masses M (mass scaling:
 * the Jacobi estimate of the stiffness diagonal, times caller factors), so
 * that a step of about 1 is stable for every field.  Integrators: FIRE 2.0
 * (Guénolé et al. 2020, semi-implicit Euler, half step back on uphill steps,
 * step cap dt_max) and damped velocity Verlet (viscous damping, step grown
 * by 1.1 up to dt_max after 20 steps of falling mechanical energy and halved
 * after a rise).
 *
 * Stopping: by default when both the force criterion force_inf <= ftol
 * (force_inf = max over nodes and fields of |dE/dx| / (r_i Delta_i
 * dtheta), the functional derivative, in units of gamma_in / R_in) and the
 * energy criterion, relative energy change |E_n - E_{n-w}| / |E_n| <= etol
 * over a window of the last w steps, hold (require_both; with
 * require_both = 0, when either does); max_steps (total, counted across
 * resumes); max_seconds (wall clock of this run call).  The energy change
 * is INFINITY until the handle has w steps since its start (or since
 * wr_relax_set_state), so a run that must meet the energy criterion takes
 * at least w steps; the window is part of a checkpoint.
 *
 * Determinism and threads: the energy and forces are computed with OpenMP
 * over rings; every ring's FFTs are executed inside that loop (FFTW
 * new-array execute of one 1-D plan), per-ring partial sums are added in a
 * fixed order.  Results are therefore bit-identical for any number of
 * threads, and a resumed run continues bit-identically.  FFTW's own threads
 * are not used (the ring loop already parallelises the transforms).
 *
 * Thread-safety: FFTW planning happens only in wr_relax_create and
 * wr_relax_checkpoint_read (serialise them with any other FFTW planning);
 * calls on different handles may run concurrently, one handle is not
 * reentrant. */
#ifndef WRINKLE_RELAX_H
#define WRINKLE_RELAX_H

#include <stdint.h>

#include "params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_relax wr_relax;

typedef enum wr_relax_integrator {
    WR_RELAX_FIRE = 0,   /* FIRE 2.0                                        */
    WR_RELAX_DAMPED = 1, /* damped velocity Verlet                          */
    WR_RELAX_AUTO = 2    /* default: damped with the preconditioner, FIRE with
                            diagonal masses (resolved by wr_relax_create;
                            wr_relax_params returns the resolved one)       */
} wr_relax_integrator;

/* Metric (mass matrix) of the dynamics. */
typedef enum wr_relax_precond {
    WR_RELAX_PRECOND_NONE = 0,  /* per-field, per-ring diagonal masses       */
    WR_RELAX_PRECOND_LINEAR = 1, /* the linearised discrete operator about
                                    the axisymmetric reference state
                                    (default)                               */
    WR_RELAX_PRECOND_HOOP = 2    /* linear plus the relaxed stiffness of the
                                    ring-averaged hoop strain that a change
                                    of the wrinkle pattern forces (a
                                    low-rank Woodbury term; docs/relax.md) */
} wr_relax_precond;

/* Bending energy of the sheet (docs/theory.md Sec. 6; physics.md 8.3). */
typedef enum wr_relax_bending {
    WR_RELAX_BENDING_KIRCHHOFF = 0, /* (B/2) (lap zeta)^2 - B (1 - nu)
                                       det(grad grad zeta): the Kirchhoff
                                       plate, bending Poisson ratio nu, as in
                                       ABAQUS shells (default)             */
    WR_RELAX_BENDING_LAPLACIAN = 1  /* (B/2) (lap zeta)^2 alone: a free edge
                                       with bending Poisson ratio 1        */
} wr_relax_bending;

typedef enum wr_relax_init {
    WR_RELAX_INIT_LAME = 0, /* exact axisymmetric Lamé displacement (default) */
    WR_RELAX_INIT_ZERO = 1  /* undeformed sheet */
} wr_relax_init;

/* Creation options: grid, initial state, integrator.  Everything here is
 * stored in a checkpoint.  Fill with wr_relax_options_default(). */
typedef struct wr_relax_options {
    size_t nr;            /* radial nodes, >= 8                               */
    size_t ntheta;        /* azimuthal nodes, >= 4                            */
    double r_fine;        /* end of the uniform fine part, 1 < r_fine <= R_out;
                             0: min(R_out, 1.25 L_tft) (or R_out if no L)     */
    double fine_fraction; /* fraction of radial cells in [1, r_fine], (0, 1]   */
    wr_relax_init init;   /* initial displacement                              */
    uint64_t seed;        /* seed of the zeta perturbation                     */
    double zeta_noise;    /* amplitude of the uniform random zeta perturbation
                             in [-a, a] (0: none, an axisymmetric run)         */
    wr_relax_integrator integrator;
    double dt_init;       /* initial step (scaled time), >= 0 (0: automatic) */
    double dt_max;        /* step cap, >= dt_init, >= 0 (0: automatic)         */
    double damping;       /* viscous damping rate (damped integrator, in the
                             time of the metric), >= 0                         */
    double mass_scale[3]; /* factors on the masses (or on the rows and columns
                             of P, as sqrt) of u_r, u_theta, zeta, > 0       */
    wr_relax_precond precond; /* metric of the dynamics                       */
    uint64_t precond_every;   /* refresh P from the current state every k
                                 steps, >= 1                                   */
    wr_relax_bending bending; /* bending energy (default Kirchhoff)            */
} wr_relax_options;

/* Automatic steps with the preconditioner (P-time): the stiffest mode P
 * leaves, the wrinkle amplitude at the inner edge, has lambda(P^-1 H) of
 * about 60 in the paper's case (docs/relax.md), so semi-implicit steps
 * above 2/sqrt(60) = 0.26 are unstable. */
#define WR_RELAX_PC_DT_INIT 0.25
#define WR_RELAX_PC_DT_MAX 0.25
/* With the hoop term (precond hoop) the stiffest mode left has
 * lambda(P'^-1 S) of about 33 (bench case, 80 x 128): 2/sqrt(33) = 0.35. */
#define WR_RELAX_HOOP_DT 0.3

/* Defaults: nr = 160, ntheta = 256, r_fine = 0 (auto), fine_fraction = 0.8,
 * init = Lamé, seed = 1, zeta_noise = 1e-4, integrator = auto (damped with
 * the preconditioner, FIRE without), dt_init = dt_max = 0 (automatic: 0.1
 * and 0.5 with diagonal masses; WR_RELAX_PC_DT_INIT and WR_RELAX_PC_DT_MAX
 * with the preconditioner), damping = 0.2, mass_scale = {1, 1, 1},
 * precond = linear, precond_every = 100, bending = Kirchhoff.
 *
 * With precond = linear the dynamics is M dv/dt = F with M = P, the
 * Hessian of the discrete energy about an axisymmetric state carrying the
 * current ring-averaged stresses (tensile part only in the zeta block;
 * docs/relax.md): velocities follow a = P^-1 F, FIRE's power, mixing and
 * kinetic energy are measured in the P-metric, and each step costs one
 * banded solve per azimuthal mode on top of the energy (the integrator
 * stays explicit).  Steps are in P-time. */
WR_API wr_status wr_relax_options_default(wr_relax_options *o);

/* Per-term breakdown of the discrete energy (units gamma_in R_in^2). */
typedef struct wr_relax_energy {
    double stretch;   /* E_stretch */
    double bend;      /* E_bend    */
    double substrate; /* E_subst   */
    double boundary;  /* E_bdry    */
    double total;     /* their sum */
} wr_relax_energy;

/* Monitor information, passed after every completed step. */
typedef struct wr_relax_info {
    uint64_t step;      /* steps completed (across resumes)     */
    double energy;      /* total energy                          */
    double force_inf;   /* max-norm force (see above)            */
    double energy_change; /* relative energy change over the window, or
                             INFINITY while the window is not full */
    double dt;          /* current step                          */
    double elapsed;     /* wall seconds of this run call         */
} wr_relax_info;

/* Nonzero return stops the run with WR_ESTOPPED (state stays consistent,
 * a checkpoint written afterwards resumes bit-identically). */
typedef int (*wr_relax_monitor)(const wr_relax_info *info, void *user);

/* Run controls (not part of the trajectory; give them again on resume). */
typedef struct wr_relax_run_options {
    uint64_t max_steps;     /* stop when the total step count reaches it     */
    double max_seconds;     /* wall-clock limit of this call, 0: none        */
    double ftol;            /* force_inf tolerance, >= 0                      */
    double etol;            /* relative energy change tolerance, >= 0 (0: off) */
    uint64_t etol_window;   /* window w in steps, 1..1000                     */
    uint64_t history_every; /* record the energy history every k steps, >= 1  */
    uint64_t checkpoint_every; /* 0: never; else write every k steps          */
    const char *checkpoint_path; /* required if checkpoint_every > 0         */
    wr_relax_monitor monitor;    /* may be NULL */
    void *user;
    int require_both;       /* nonzero (default): stop only when both the
                               force and the energy criterion hold; 0: when
                               either does.  etol = 0 switches the energy
                               criterion off (then the force alone stops) */
} wr_relax_run_options;

/* Defaults: max_steps = 200000, max_seconds = 0, ftol = 1e-4,
 * etol = 1e-6, etol_window = 1000, require_both = 1 (converged means
 * force_inf <= 1e-4 and a relative energy change <= 1e-6 over the last
 * 1000 steps), history_every = 100, no checkpoints.  (Versions 0.1.x
 * defaulted to etol = 1e-9 and require_both = 0, which in practice stopped
 * on the force alone, before the pattern had stopped rearranging.) */
WR_API wr_status wr_relax_run_options_default(wr_relax_run_options *o);

/* Stop reason and final measures of a run.  A converged run (WR_OK)
 * names the criteria that held at its last step: FORCE or ENERGY alone,
 * or BOTH (always BOTH with require_both and etol > 0; with require_both
 * = 0, BOTH when the two held at the same step).  Names (names.h,
 * wr_relax_stop_name): "force", "energy", "steps", "time", "monitor",
 * "force_and_energy". */
typedef enum wr_relax_stop {
    WR_RELAX_STOP_FORCE = 0,   /* force_inf <= ftol (alone)     */
    WR_RELAX_STOP_ENERGY = 1,  /* energy change <= etol (alone) */
    WR_RELAX_STOP_STEPS = 2,   /* max_steps reached (also the
                                  value of a WR_ENUMERIC stop)  */
    WR_RELAX_STOP_TIME = 3,    /* max_seconds reached           */
    WR_RELAX_STOP_MONITOR = 4, /* monitor returned nonzero      */
    WR_RELAX_STOP_BOTH = 5     /* force_inf <= ftol and energy
                                  change <= etol                */
} wr_relax_stop;

/* Nonzero if stop is a convergence (FORCE, ENERGY or BOTH): the stop of a
 * run that returned WR_OK. */
WR_API int wr_relax_stop_converged(wr_relax_stop stop);

typedef struct wr_relax_result {
    wr_relax_stop stop;
    uint64_t steps;         /* total steps completed           */
    uint64_t steps_run;     /* steps of this call              */
    double seconds;         /* wall seconds of this call       */
    wr_relax_energy energy; /* final breakdown                 */
    double force_inf;
    double energy_change;   /* relative, over the window (INFINITY if short) */
    double dt;
    uint64_t precond_refreshes; /* refreshes of P in this call (0: none)  */
    double precond_seconds;     /* wall seconds spent in them             */
} wr_relax_result;

/* Create a relaxer: grid, masses, FFTW plans, initial state (Lamé or zero
 * displacement plus the seeded zeta perturbation).  The parameters need a
 * finite r_out (WR_EDOMAIN otherwise); r_out >= tau is not required (a
 * run beyond it simply has no planar equilibrium). */
WR_API wr_status wr_relax_create(const wr_params *p, const wr_relax_options *o,
                                 wr_relax **out);
WR_API void wr_relax_destroy(wr_relax *rx);

/* Bytes a relaxer with options o allocates: the handle's arrays (17 nr +
 * 26 nr ntheta doubles) and FFT buffers, plus the 6 (FIRE) or 9 (damped)
 * nr ntheta doubles a run keeps to undo an unstable step; the history grows
 * by 64 bytes per recorded row on top.  wr_relax_create,
 * wr_relax_checkpoint_read and wr_relax_run refuse with WR_ENOMEM when
 * their part exceeds wr_memory_limit() (common.h). */
WR_API wr_status wr_relax_memory_bytes(const wr_relax_options *o,
                                       size_t *bytes);

/* Relax from the current state.  Returns WR_OK if the stopping rule was
 * met (both criteria, or either with require_both = 0; res->stop says
 * which held),
 * WR_EMAXITER, WR_EMAXTIME, WR_ESTOPPED (monitor), WR_ENUMERIC (NaN/Inf
 * or runaway); res (may be NULL) is filled in every case but argument
 * errors. */
WR_API wr_status wr_relax_run(wr_relax *rx, const wr_relax_run_options *ro,
                              wr_relax_result *res);

/* Coarse-to-fine start: a new handle for the sheet of src with the
 * options o (any grid; o->nr = 0 or o->ntheta = 0: twice src's, i.e.
 * 2 (nr - 1) + 1 radii and 2 ntheta angles), whose state is
 * src's interpolated field by field (spectral zero-padding or truncation in
 * theta, natural cubic spline in r); velocities and the integrator start
 * afresh, the step counter at 0, the preconditioner (if any) is built from
 * the interpolated state at the first run.  FFTW planning: as create. */
WR_API wr_status wr_relax_create_from(const wr_relax *src,
                                      const wr_relax_options *o,
                                      wr_relax **out);

/* Grid, parameters and options of a handle. */
WR_API wr_status wr_relax_shape(const wr_relax *rx, size_t *nr, size_t *ntheta);
WR_API wr_status wr_relax_radii(const wr_relax *rx, double *r /* [nr] */);
WR_API wr_status wr_relax_params(const wr_relax *rx, wr_params *p,
                                 wr_relax_options *o);

/* Copy the state out / in ([nr][ntheta] each; get: any may be NULL;
 * set: all required, finite; set resets velocities and integrator). */
WR_API wr_status wr_relax_get_state(const wr_relax *rx, double *u_r,
                                    double *u_theta, double *zeta);
WR_API wr_status wr_relax_set_state(wr_relax *rx, const double *u_r,
                                    const double *u_theta, const double *zeta);

/* Discrete energy of a given state with its exact gradient (any gradient
 * pointer may be NULL; all three NULL: value only).  Uses the handle's
 * scratch space: not concurrent with other calls on the same handle. */
WR_API wr_status wr_relax_energy_eval(wr_relax *rx, const double *u_r,
                                      const double *u_theta,
                                      const double *zeta, wr_relax_energy *e,
                                      double *g_ur, double *g_ut,
                                      double *g_zeta);

/* Replace the in-plane field u_r, u_theta by the exact minimiser of the
 * energy at the current zeta (the energy is quadratic in u for fixed zeta,
 * with the Hessian that is the preconditioner's in-plane block): Newton
 * steps until the in-plane force stops falling (at most 8; two or three
 * reach round-off).  residual (may be NULL) receives the final max-norm
 * in-plane force (units of force_inf).  Needs precond = linear
 * (WR_EINVAL otherwise); resets velocities and integrator as
 * wr_relax_set_state does.  The tool of the quadratic-response test
 * (docs/gl.md): perturb zeta, eliminate, read the energy. */
WR_API wr_status wr_relax_eliminate_inplane(wr_relax *rx, double *residual);

/* Ring-averaged (axisymmetric) stresses at the nr-1 midpoints
 * rm[i] = (r_i + r_{i+1})/2 of the current state, from the discrete
 * strains: sigma_rr = C (e_rr + nu e_tt), sigma_tt = C (e_tt + nu e_rr). */
WR_API wr_status wr_relax_stresses(wr_relax *rx, double *rm,
                                   double *sigma_rr, double *sigma_tt);

/* Energy history: rows of (step, stretch, bend, substrate, boundary, total,
 * force_inf, dt), one every history_every steps plus the last step of each
 * run.  n receives the row count; rows (capacity cap rows of 8 doubles)
 * may be NULL to query n. */
WR_API wr_status wr_relax_history(const wr_relax *rx, size_t *n,
                                  double *rows, size_t cap);
/* The history as CSV with a header line (crash-safe write). */
WR_API wr_status wr_relax_history_write_csv(const wr_relax *rx,
                                            const char *path);

/* DEPRECATED: use the case layer (case.h: wr_case_run, wr_case_measure),
 * whose L_measured (wr_analysis_extent with the sheet's flat floor) is the
 * one of `wrinkle relax`, the sweeps and Python, NaN for a flat sheet.
 * Kept for its callers.  A quick measure of the current zeta, independent
 * of the pattern analysis: per ring, the rms amplitude A(r) of zeta minus
 * its ring mean and the dominant azimuthal Fourier mode m(r) (k >= 1,
 * largest |zeta_k|).  Its L_measured is the largest radius where
 * A(r) >= frac * max A (linear interpolation between rings; frac = 0.2 if
 * 0 is given); if max A is below 1e-12 there is no wrinkled zone and this
 * L_measured = 1 (not NaN as everywhere else).
 * amp and m: [nr], may be NULL. */
WR_API wr_status wr_relax_measure(wr_relax *rx, double frac,
                                  double *L_measured, double *zeta_max,
                                  double *amp, double *m);

/* Deformed sheet as a VTK XML structured grid (.vts, ASCII), points
 * x = (r + u_r) cos t - u_theta sin t, y = (r + u_r) sin t + u_theta cos t,
 * z = zeta, extent
 * ntheta+1 x nr x 1 (closed in theta), point data u_r, u_theta, zeta,
 * radius.  Crash-safe write. */
WR_API wr_status wr_relax_write_vts(const wr_relax *rx, const char *path);

/* Checkpoint: versioned binary file (magic "WRLXCKPT", version, endianness
 * tag, sizes, parameters, options, step counter, integrator state,
 * radii, state, velocities, history, CRC32 of everything before it),
 * written to a temporary name, fsync'ed and renamed.  Reading rejects
 * truncated, corrupted (CRC), foreign (magic), future-version or
 * inconsistent files with WR_EFORMAT and a specific message, and creates a
 * new handle that continues bit-identically. */
WR_API wr_status wr_relax_checkpoint_write(const wr_relax *rx,
                                           const char *path);
WR_API wr_status wr_relax_checkpoint_read(const char *path, wr_relax **out);

/* Default stretched radii: nr nodes from 1 to r_out, a fraction
 * fine_fraction of the cells uniform over [1, r_fine], the rest growing
 * geometrically (continuous spacing) to r_out. */
WR_API wr_status wr_relax_radii_default(double r_out, double r_fine,
                                        double fine_fraction, size_t nr,
                                        double *r);

#ifdef __cplusplus
}
#endif
#endif
