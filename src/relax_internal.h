/* Private layout of the FvK relaxer handle (include/wrinkle/relax.h) and
 * the functions its source files share.  Not installed.
 *   relax_fvk.c        discrete FvK energy and its exact gradient (Sec. 6)
 *   relax_fft.c        private azimuthal spectral derivatives (FFTW)
 *   relax.c            handle, grid, masses, FIRE 2.0 / damped Verlet
 *   relax_checkpoint.c checkpoint file
 *   relax_output.c     history CSV, VTS writer, pattern measures */
#ifndef WRINKLE_RELAX_INTERNAL_H
#define WRINKLE_RELAX_INTERNAL_H

#include <fftw3.h>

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
    double *r;   /* [nr] radii */
    double *h;   /* [nr-1] spacings */
    double *rm;  /* [nr-1] midpoints */
    double *wn;  /* [nr] node area / dtheta (trapezoid) */
    double *la, *lb; /* [nr] radial Laplacian coefficients (0 at the ends) */
    double *mass;    /* [3][nr] */
    /* state, velocities, forces: [3][n] = u_r, u_theta, zeta */
    double *x, *v, *f;
    /* scratch: theta derivatives at nodes (D ur, D ut, D z, D2 z) */
    double *dur, *dut, *dz, *d2z;
    /* scratch: cell cotangents, 8 arrays of (nr-1)*nt */
    double *cc;
    /* scratch: node cotangents C (direct), P (for -D), Q (for D2) */
    double *cn, *pn, *qz;
    double *lam;     /* bending cotangent per node */
    double *ring_e;  /* [nr][4] per-ring energy partials */
    fftw_complex *spec; /* [nr][2][nk] */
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
};

/* Allocate every array of a handle whose p, o, nr, nt are set and whose
 * radii are given; computes the grid tables and masses, plans FFTW. */
wr_status wr_relax_alloc(wr_relax *rx, const double *radii);

/* Validate creation options against parameters (message names the field). */
wr_status wr_relax_check_options(const wr_params *p, const wr_relax_options *o);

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

/* Append a history row for the current state. */
wr_status wr_relax_hist_push(wr_relax *rx);

#endif
