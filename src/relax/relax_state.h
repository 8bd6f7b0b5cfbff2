/* State of the FvK relaxer: the private layout of the handle
 * (include/wrinkle/relax.h), its constants and inline helpers, and the
 * functions its source files share.  Not installed.  The files, bottom to
 * top (each calls only files listed before it):
 *   relax_state.c      handle arrays, radial grid, stencils, masses
 *   relax_options.c    option defaults, validation, automatic values
 *   relax_fft.c        private azimuthal spectral derivatives (FFTW)
 *   relax_fvk.c        discrete FvK energy and its exact gradient (Sec. 6)
 *   relax_hoop.c       the hoop term of P (precond hoop: a Woodbury
 *                      update of the per-mode factors)
 *   relax_precond.c    the preconditioner P (linearised discrete operator)
 *   relax_integrate.c  FIRE 2.0 / damped Verlet, plain or preconditioned;
 *                      writes checkpoints through the handle's hook
 *   relax_checkpoint.c checkpoint file
 *   relax.c            creation, initial state, accessors (sets the hook)
 *   relax_output.c     history CSV, VTS writer, pattern measures
 *   relax_multilevel.c coarse-to-fine start */
#ifndef WRINKLE_RELAX_STATE_H
#define WRINKLE_RELAX_STATE_H

#include <fftw3.h>

#include "inplane.h"
#include "internal.h"
#include "wrinkle/relax.h"

#define WR_RELAX_EWIN 1000 /* capacity of the energy window */
#define WR_RELAX_HCOLS 8   /* columns of a history row */
/* Grids with fewer nodes run the ring loops serially (thread start-up and
 * barriers cost more than they save). */
#define WR_RELAX_OMP_MIN 16384

struct wr_relax {
    wr_params p;
    wr_relax_options o;
    size_t nr, nt, n, nk; /* n = nr*nt, nk = nt/2 + 1 */
    double dth;
    /* Arrays: every double array of the handle is listed once in the table
     * of relax_state.c (relax_arrays), which drives allocation, freeing and
     * the memory estimate. */
    double *r;   /* [nr] radii */
    double *h;   /* [nr-1] spacings */
    double *rm;  /* [nr-1] midpoints */
    double *wn;  /* [nr] node area / dtheta (trapezoid, half cells at edges) */
    double *lc;  /* [nr][3] radial Laplacian stencil of node i on the nodes
                    wr_relax_lbase(i) + 0, 1, 2 */
    double *lrr; /* [nr][3] zeta_rr stencil on the same nodes (Kirchhoff:
                    lc - lrr is the zeta_r / r stencil) */
    double *mass;    /* [3][nr] */
    /* state, velocities, forces: [3][n] = u_r, u_theta, zeta */
    double *x, *v, *f;
    /* scratch: theta derivatives at nodes (D ur, D ut, D z, D2 z) */
    double *dur, *dut, *dz, *d2z;
    /* scratch: cell cotangents, 8 arrays of (nr-1)*nt */
    double *cc;
    /* scratch: node cotangents P (for -D), Q (for D2) */
    double *pn, *qz;
    double *lam;     /* bending cotangent per node (of lap zeta) */
    double *lamk;    /* [2][n] Kirchhoff cotangents per node: of H_rr, and
                        of d_r(D zeta) / r (relax_fvk.c) */
    double *ring_e;  /* [nr][4] per-ring energy partials */
    double *ring_d;  /* [3][nr][3] per-(field, ring) partial sums of the
                        integrator's dot products (relax_integrate.c) */
    double *spec;    /* [nr][2][nk] complex, interleaved: FFT buffers */
    /* preconditioner (relax_precond.c; allocated only with a precond) */
    double *pc_ref;  /* [2][nr] reference ring-averaged stresses per cell:
                        sigma_rr, sigma_tt (nr-1 of each row's nr used) */
    double *pc_fac;  /* per-mode banded Cholesky factors */
    double *pc_ring; /* [3][nr][nk] complex: ring spectra */
    double *pc_mode; /* [nk][3 nr][2]: mode-major right-hand sides */
    double *g;       /* [3][n] P^-1 F (or F / mass without a precond) */
    double *pm;      /* [3][n] momentum P v */
    /* hoop term (relax_hoop.c; allocated only with precond hoop);
     * nc = nr - 1 cells */
    double *hp_zref; /* [n] zeta at the last refresh (checkpointed) */
    double *hp_p;    /* [nk][nc] complex: pattern spectrum p_cq */
    double *hp_rhs;  /* [nk][nr][2]: per-mode correction right-hand sides */
    double *hp_qw;   /* [nk] weight of mode q (0: mode left out) */
    double *hp_l;    /* [nc][nc] L, L L^T = the relaxed hoop stiffness */
    double *hp_cap;  /* [nc][nc] Cholesky factor of the capacitance */
    double *hp_tmp;  /* [nc][nc] scratch of a refresh */
    double *hp_ty;   /* [3][nr] scratch: t, L^T t, y */
    int hp_lready;   /* hp_l computed (depends on the grid only) */
    size_t hp_s;     /* hoop-strain modes 0 .. hp_s in the term */
    size_t hp_nact;  /* modes kept at the last refresh */
    uint64_t pc_step, pc_refreshes; /* step of the last refresh, count */
    int pc_ready;      /* P built for the current reference stresses */
    double pc_seconds; /* wall time of refreshes in the current run call */
    fftw_plan fwd, bwd;
    /* integrator state */
    uint64_t step;
    double dt, alpha;
    int64_t npos, nneg;
    double emech_prev; /* damped: last mechanical energy */
    double ewin[WR_RELAX_EWIN + 1];
    uint64_t ewin_count;
    wr_relax_energy e;
    double force_inf;
    int have_force;
    /* history */
    double *hist;
    size_t nhist, hcap;
    /* Checkpoint writer of a run (checkpoint_every > 0): the integrator
     * calls it; set to wr_relax_checkpoint_write where a handle is made
     * (wr_relax_create, wr_relax_checkpoint_read). */
    wr_status (*checkpoint_write)(const wr_relax *rx, const char *path);
};

/* First node of the Laplacian stencil of node i (i - 1 inside; the three
 * nodes next to an edge at the edges). */
static inline size_t wr_relax_lbase(const wr_relax *rx, size_t i)
{
    if (i == 0)
        return 0;
    if (i + 1 == rx->nr)
        return rx->nr - 3;
    return i - 1;
}

/* Hoop-strain modes s = 0 .. WR_RELAX_HOOP_S of the hoop term
 * (relax_hoop.c; 2 S + 1 real components per cell). */
#define WR_RELAX_HOOP_S 2

/* Band columns (half bandwidth + 1) of the preconditioner's per-mode
 * factors (relax_precond.c): in-plane, then zeta. */
#define WR_RELAX_PC_BU WR_INPLANE_BW
#define WR_RELAX_PC_BZ 3

/* Doubles of the preconditioner's factor storage for nr rings and nk
 * modes. */
static inline size_t wr_relax_pc_fac_len(size_t nr, size_t nk)
{
    return nk * nr * (2 * WR_RELAX_PC_BU + WR_RELAX_PC_BZ);
}

/* Factor storage of mode q: in-plane (2 nr x PC_BU), then zeta
 * (nr x PC_BZ); GSL band layout: AB(j, k) = A(j + k, j). */
static inline double *wr_relax_pc_bu(const wr_relax *rx, size_t q)
{
    return rx->pc_fac + q * rx->nr * (2 * WR_RELAX_PC_BU + WR_RELAX_PC_BZ);
}
static inline double *wr_relax_pc_bz(const wr_relax *rx, size_t q)
{
    return wr_relax_pc_bu(rx, q) + 2 * rx->nr * WR_RELAX_PC_BU;
}

/* Mode-major right-hand sides of mode q: in-plane (2 nr x 2), zeta
 * (nr x 2: real and imaginary parts interleaved). */
static inline double *wr_relax_pc_mode_u(const wr_relax *rx, size_t q)
{
    return rx->pc_mode + 6 * q * rx->nr;
}
static inline double *wr_relax_pc_mode_z(const wr_relax *rx, size_t q)
{
    return wr_relax_pc_mode_u(rx, q) + 4 * rx->nr;
}

/* The theta symbol of D for mode q (0 at the Nyquist index). */
static inline double wr_relax_kq(const wr_relax *rx, size_t q)
{
    return (rx->nt % 2 == 0 && q == rx->nt / 2) ? 0.0 : (double)q;
}

/* Options (relax_options.c). */
/* Validate creation options against parameters (message names the field). */
wr_status wr_relax_check_options(const wr_params *p, const wr_relax_options *o);
/* Validate run options (message names the field). */
wr_status wr_relax_check_run_options(const wr_relax_run_options *ro);
/* The integrator o resolves to (WR_RELAX_AUTO: damped with P, FIRE
 * with diagonal masses). */
wr_relax_integrator wr_relax_integrator_of(const wr_relax_options *o);
/* Integrator defaults of the handle's preconditioner (dt_init, dt_max
 * given as 0 in the options). */
double wr_relax_dt_init(const wr_relax *rx);
double wr_relax_dt_max(const wr_relax *rx);

/* Handle (relax_state.c). */
/* Allocate every array of a handle whose p, o, nr, nt are set and whose
 * radii are given; computes the grid tables and masses, plans FFTW. */
wr_status wr_relax_alloc(wr_relax *rx, const double *radii);
/* Bytes of the handle's arrays and the handle for options o (saturating
 * at SIZE_MAX). */
size_t wr_relax_bytes(const wr_relax_options *o);

/* Energy (relax_fvk.c; spectral derivatives in relax_fft.c). */
/* Energy and gradient (grad may be NULL) of state x ([3][n]). */
void wr_fvk_energy(wr_relax *rx, const double *x, wr_relax_energy *e,
                   double *grad);

/* Spectral d/dtheta and d^2/dtheta^2 of one ring (either output may be
 * NULL); adjoint: out += -D(pin) + D2(qin) (qin may be NULL). */
void wr_fvk_ring_deriv(const wr_relax *rx, size_t i, const double *in,
                       double *d1, double *d2);
void wr_fvk_ring_adjoint(const wr_relax *rx, size_t i, double *pin,
                         const double *qin, double *out);

/* Ring-averaged stresses at the nr-1 midpoints. */
void wr_fvk_stresses(wr_relax *rx, const double *x, double *srr, double *stt);

/* Force max-norm (functional derivative) of a force/gradient array. */
double wr_fvk_force_inf(const wr_relax *rx, const double *f);

/* Preconditioner (relax_precond.c).  pc_build assembles and factors P from
 * the stored reference stresses; pc_refresh stores those of the current
 * state first.  pc_solve: g = P^-1 F; pc_apply: out = P v (from the
 * factors); part selects the fields (the other fields of g are left as
 * they are). */
wr_status wr_relax_pc_build(wr_relax *rx);
wr_status wr_relax_pc_refresh(wr_relax *rx);
enum { WR_PC_INPLANE = 1, WR_PC_ZETA = 2, WR_PC_ALL = 3 };
void wr_relax_pc_solve(wr_relax *rx, const double *F, double *g, int part);
wr_status wr_relax_pc_apply(wr_relax *rx, const double *v, double *out);

/* Hoop term of P (relax_hoop.c), precond hoop only.  hoop_build: after
 * the per-mode factors of P are built, from the stored hp_zref;
 * hoop_solve_fix: inside wr_relax_pc_solve, after the per-mode zeta
 * solves, turns P^-1 F into P'^-1 F (Woodbury; called inside a parallel
 * region: orphaned worksharing); hoop_dot and hoop_add: P' v = P v +
 * U L L^T U^T v on the mode buffers (t from the mode buffers before the
 * product, then the term added after it). */
wr_status wr_relax_hoop_build(wr_relax *rx);
void wr_relax_hoop_solve_fix(wr_relax *rx);
void wr_relax_hoop_dot(wr_relax *rx);
void wr_relax_hoop_add(wr_relax *rx);

/* Integrator (relax_integrate.c). */
/* Append a history row for the current state. */
wr_status wr_relax_hist_push(wr_relax *rx);
/* Reset velocities and the integrator scalars. */
void wr_relax_reset_integrator(wr_relax *rx);
/* Number of [3][n] arrays a run keeps to undo a step. */
size_t wr_relax_backup_fields(const wr_relax_options *o);

#endif
