/* Coarse-grained (Ginzburg-Landau) energy of a complex wrinkle amplitude
 * Psi(r, theta) on a polar grid, its exact gradient, L-BFGS minimisation,
 * initial fields, .npy I/O and measurements (docs/theory.md Secs. 4-5, 7;
 * paper Eqs. 10, 12, 13, 15, 16, 17).
 *
 * Ansatz (Eq. 12): zeta = Re[Psi exp(i m_a theta)], m_a the integer
 * carrier; the local wrinkle number is m = m_a + d_theta arg Psi.
 * Units: library units of params.h (R_in = 1, gamma_in = 1, B = eps,
 * K = Bo, Y = stretch); energies in gamma_in R_in^2; Psi is a length.
 *
 * ---------------------------------------------------------------------
 * The discrete energy is the definition.  Notation: grid.h (radii r_i,
 * trapezoid weights w_i, intervals h_i, q = 2 pi/ntheta, spectral D =
 * d_theta); rho = |Psi|^2, J = Im(conj(Psi) D Psi) (= |Psi|^2 d_theta
 * arg Psi where Psi != 0), q_i = m_bar(r_i) - m_a.  Background at r_i:
 * sigma_rr, Phi^2, |sigma_tt|, m_bar.  Every sum runs over i, j.
 *
 *  U_m (Eq. 10, (B/2) int dtheta int dr |Psi|^2 r^-3 m^2 (m - m_bar)^2):
 *    WR_GL_UM_COVARIANT:
 *      (B/2) sum w_i q r_i^-3 M_i^2 |D Psi - i q_i Psi|^2
 *      = Eq. 10 + (B/2) int r^-3 M^2 (d_theta |Psi|)^2  (the smectic /
 *      superconductor form).
 *    WR_GL_UM_EXACT (default):
 *      (B/2) sum w_i q r_i^-3 M_i^2 (J - q_i rho)^2 / (rho + eta^2)
 *      = Eq. 10 exactly as eta -> 0 wherever Psi != 0.
 *    Why exact is the default: the quadratic-response test (docs/gl.md)
 *    finds the covariant form's extra (d_theta |Psi|)^2 term overpricing
 *    amplitude modulations (c_gl/c_fvk up to 1.48 at n = m/4, against
 *    0.98-1.07 with the exact form).  What the covariant form offers (it
 *    was the default before): it is a smooth quadratic form in Psi,
 *    finite and differentiable at the zeros of Psi where defects sit, with
 *    no regularisation parameter; the exact form's 1/(rho + eta^2) makes
 *    the energy landscape stiff (curvature ~ 1/eta^2) exactly at the
 *    defect cores L-BFGS has to cross.  Price (stated, not hidden): the
 *    extra term has coefficient (B/2) M^2 r^-3 = sqrt(BK)/(2r) at M =
 *    m_bar, against (1/2) 4 |sigma_tt| / r = 4 sqrt(BK)/r of U_psi's
 *    azimuthal term (|sigma_tt| = 2 sqrt(BK)): for a real modulated
 *    amplitude it raises the azimuthal stiffness by the factor 9/8.
 *    Select the covariant form for minimisations through many defects.
 *    M_i^2 (the m^2 prefactor): WR_GL_MSQ_MBAR (default) m_bar(r_i)^2 or
 *    WR_GL_MSQ_CARRIER m_a^2; equal to the theory's order in a narrow
 *    annulus.  m_bar^2 is the default because it keeps U_m invariant under
 *    the phase gauge (below) and is local (no reference to m_a).
 *    eta: absolute regulariser (a length, like Psi); 0 in the options means
 *    1e-3 max_i 2 r_i Phi_i / m_bar(r_i) (1e-3 if Phi = 0 everywhere),
 *    which does not depend on m_a, so that the gauge below holds.
 *
 *  U_psi (Eq. 16, (1/2) int dtheta int r dr [sigma_rr |d_r Psi|^2
 *         + 4 |sigma_tt| r^-2 |d_theta Psi|^2]):
 *      (1/2) sum_j q sum_{i<nr-1} h_i (c_i + c_{i+1})/2 |Psi_{i+1,j} -
 *      Psi_{i,j}|^2 / h_i^2  +  (1/2) sum w_i q (4 |sigma_tt|_i / r_i)
 *      |D Psi|^2,   c_i = r_i sigma_rr(r_i).
 *    Its Euler-Lagrange equation with r sigma_rr = const (Lame) is Eq. 13.
 *
 *  U_nonlin (Eq. 15, (Y/2) int dtheta int r dr {[m_a^2 |Psi|^2/(4 r^2)
 *            - Phi^2]^2 + (m_a^2/(4 r^4)) |Psi|^4 (d_theta arg Psi)^2}):
 *    hoop term, with S = m_a^2 rho (WR_GL_HOOP_EXPANDED, Eq. 15) or
 *    S = |(D + i m_a) Psi|^2 (WR_GL_HOOP_EXACT, default: the exact fast-averaged
 *    wasted length of zeta = Re[Psi e^{i m_a theta}] is S/(4 r^2); Eq. 15's
 *    m_a^2 |Psi|^2 is its leading term, the difference is 2 m_a J +
 *    |D Psi|^2):
 *      WR_GL_HOOP_RING: (Y/2) sum_i w_i r_i 2 pi
 *                 [ <S>_i / (4 r_i^2) - Phi_i^2 ]^2,
 *        <S>_i = (1/ntheta) sum_j S_ij (SI Sec. 4: u_theta absorbs any
 *        zero-mean azimuthal variation of the wasted length);
 *      WR_GL_HOOP_POINTWISE: (Y/2) sum w_i q r_i [ S_ij/(4 r_i^2) -
 *                 Phi_i^2 ]^2  (Eq. 15 literally; charges every amplitude
 *                 modulation at the stiff scale Y);
 *      WR_GL_HOOP_NONLOCAL (default): E_in(W), the elastic energy of the in-plane
 *                 field that the hoop eigenstrain W = S/(4 r^2) - Phi^2
 *                 forces on the whole sheet [1, r_out] once relaxed
 *                 (src/relax/inplane.h: u_r, u_theta minimise the plane-stress
 *                 energy with e_tt = (d_theta u_theta + u_r)/r + W, free
 *                 edges; per azimuthal mode, banded in r).  W lives on the
 *                 cells of the grid (the mean of its two nodes); the sheet
 *                 is the grid's radii, uniform cells of the first spacing
 *                 from 1 to r_0, and cells growing by 1.15 from the last
 *                 spacing out to r_out (W = 0 outside the grid; r_out =
 *                 inf: the sheet is cut at 1000 times the last grid
 *                 radius, a relative error of order 1e-6).  The
 *                 axisymmetric part is relieved by u_r, the azimuthal
 *                 modulations of the wasted length by u_r and u_theta
 *                 together: the physics neither the ring (all relieved)
 *                 nor the pointwise form (none relieved) has.  Exact
 *                 gradient (the relaxed hoop stress).  The shear term
 *                 (below) is a pointwise price of the same strain's J part:
 *                 use WR_GL_SHEAR_NONE with the exact hoop strain to avoid
 *                 counting it twice.
 *    shear term: f (Y/2) sum w_i q r_i (m_a^2/(4 r_i^4)) J^2, with
 *      f = 1 (WR_GL_SHEAR_EQ15, prefactor 1/8 of Eq. 15) or f = 1/2
 *      (WR_GL_SHEAR_SI, the 1/16 of the SI's coarse-grained strain
 *      energy; docs/theory.md Sec. 3, inconsistency 3), or f = 0
 *      (WR_GL_SHEAR_NONE).  Note: (m_a^2/(4 r^4)) J^2 is exactly the square
 *      of the cross term 2 m_a J / (4 r^2) of the exact hoop strain S/(4r^2)
 *      above, i.e. the pointwise hoop constraint expanded about J = 0.  For
 *      Psi = a e^{i n theta} on the slaved amplitude it costs
 *      n^2 |Psi|^2 ln(L/r) / (2 r^2) per area against U_m's
 *      sqrt(BK) (n - q)^2 |Psi|^2 / (2 r), a ratio ln(L/r) / (r sqrt(BK))
 *      of ~10 at r = 2.4 for tau = 6, sqrt(Bo eps) = 0.01: it pins the local
 *      wrinkle number near m_a (n = q / (1 + ratio)).  With the ring-averaged
 *      exact hoop strain the J dependence of the wasted length is already
 *      counted, and WR_GL_SHEAR_NONE avoids counting it twice.
 *
 *  Prefactor variants (docs/theory.md Sec. 8.2).  The SI forms are the
 *  defaults: they predicted the FvK energy differences between metastable
 *  states better than the published ones (docs/gl.md, "The energy test");
 *  wr_gl_options_published() selects the published forms:
 *    U_m:   B/2 (Eq. 10, WR_GL_UM_PREF_EQ10) or B (WR_GL_UM_PREF_SI: the
 *           SI's ring energy r^3 Phi^2 (B m^2/r^4 + K/m^2) of the slaved
 *           amplitude expanded to second order about m_bar, second
 *           derivative 8 B Phi^2/r^2): every c_m above is doubled.
 *    U_psi: Eq. 16's (1/2) sigma_rr and (1/2) 4 |sigma_tt| = 2 |sigma_tt|
 *           (WR_GL_PSI_PREF_EQ16) or the SI's coarse-grained densities
 *           (1/4) sigma_rr |d_r Psi|^2 + (1/2) |sigma_tt| r^-2 |d_theta
 *           Psi|^2 (WR_GL_PSI_PREF_SI): the radial sum above times 1/2,
 *           the azimuthal sum times 1/4 (Eq. 13's factor 4 becomes 2).
 *    shear: 1/8 (Eq. 15) or 1/16 (SI), option shear above.
 *
 *  total = weight_m U_m + weight_psi U_psi + weight_nonlin U_nonlin
 *          (weights default 1; the breakdown reports unweighted terms).
 *
 * Gradient convention: grad[k] = dE/dRe Psi_k + i dE/dIm Psi_k, the exact
 * derivative of the discrete sums above (D^T = -D), so L-BFGS sees a
 * consistent pair and finite differences agree to round-off.
 *
 * Phase gauge Psi -> Psi e^{i k theta}, m_a -> m_a - k (same zeta): exact
 * invariants (for band-limited fields whose shifted spectrum stays below
 * Nyquist) are U_m in both forms with M^2 = m_bar^2, and the hoop term
 * with WR_GL_HOOP_EXACT (ring or pointwise).  Not invariant: U_psi
 * (|d_theta Psi|^2 changes), the expanded hoop term m_a^2 |Psi|^2, the
 * shear term (m_a^2 J^2), and U_m with M^2 = m_a^2.
 *
 * Radial boundaries: WR_GL_BC_NATURAL (free, default) or
 * WR_GL_BC_DIRICHLET at each end.  The energy is the same sum either way;
 * Dirichlet means the end ring is not a variable of the minimiser: it is
 * held at the value it has in the field passed to wr_gl_minimize() (the
 * initialisers below put the slaved amplitude 2 r Phi / m_a there).
 *
 * psi_scale = max_i 2 r_i Phi_i / m_a (the slaved amplitude), or 1 where
 * Phi = 0 everywhere; used for defaults (eta, noise) and for scaling the
 * minimiser's variables.
 *
 * Evaluation: one pass over the rings (src/gl/gl_energy.c): each ring
 * executes its own forward + backward FFT for D Psi, the terms (one file
 * each, the table of src/gl/gl_terms.c) over its points, and forward +
 * backward for D^T T, in cache.
 * Threads: above 16384 grid points the ring loop runs OpenMP-parallel
 * (OMP_NUM_THREADS / omp_set_num_threads); per-point values are computed
 * as in a serial loop and per-ring energies are added in ring order, so
 * results are bit-identical for any thread count.  The per-ring FFT plans
 * are single-threaded (made in wr_gl_create with FFTW's planner set to one
 * thread, then restored); the planner flag (FFTW_ESTIMATE / FFTW_MEASURE)
 * is the grid's.  The point loops are built for x86-64-v3 (AVX2, FMA) and
 * the baseline where GCC supports function multi-versioning; the CPU
 * picks one, and the two may differ in the last bits.
 *
 * Thread-safety: a wr_gl keeps its own scratch; use one thread per object.
 * Several objects may share one grid (grid.h contract).
 */
#ifndef WRINKLE_GL_H
#define WRINKLE_GL_H

#include "grid.h"
#include "params.h"
#include "relax.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_gl wr_gl;

typedef enum wr_gl_um_form {
    WR_GL_UM_COVARIANT = 0, /* |(D - i q) Psi|^2                  */
    WR_GL_UM_EXACT = 1      /* (J - q rho)^2 / (rho + eta^2), default */
} wr_gl_um_form;

typedef enum wr_gl_msq {
    WR_GL_MSQ_MBAR = 0,   /* m^2 -> m_bar(r)^2, default */
    WR_GL_MSQ_CARRIER = 1 /* m^2 -> m_a^2               */
} wr_gl_msq;

typedef enum wr_gl_hoop {
    WR_GL_HOOP_RING = 0,      /* ring-averaged constraint              */
    WR_GL_HOOP_POINTWISE = 1, /* pointwise in theta (Eq. 15)           */
    WR_GL_HOOP_NONLOCAL = 2   /* the relaxed in-plane response of the
                                 whole sheet (background nu, r_out),
                                 default                               */
} wr_gl_hoop;

typedef enum wr_gl_hoop_strain {
    WR_GL_HOOP_EXPANDED = 0, /* S = m_a^2 |Psi|^2 (Eq. 15)          */
    WR_GL_HOOP_EXACT = 1     /* S = |(d_theta + i m_a) Psi|^2, default */
} wr_gl_hoop_strain;

typedef enum wr_gl_shear {
    WR_GL_SHEAR_EQ15 = 0, /* 1/8 (Eq. 15)           */
    WR_GL_SHEAR_SI = 1,   /* 1/16 (SI)              */
    WR_GL_SHEAR_NONE = 2  /* term omitted (see above), default */
} wr_gl_shear;

typedef enum wr_gl_bc {
    WR_GL_BC_NATURAL = 0,  /* free end, default           */
    WR_GL_BC_DIRICHLET = 1 /* end ring held fixed         */
} wr_gl_bc;

typedef enum wr_gl_term {
    WR_GL_TERM_M = 0,
    WR_GL_TERM_PSI = 1,
    WR_GL_TERM_NONLIN = 2
} wr_gl_term;

/* Prefactors in doubt (docs/theory.md Sec. 8.2); the SI forms are the
 * defaults since the energy test against the FvK sheet (docs/gl.md). */
typedef enum wr_gl_um_prefactor {
    WR_GL_UM_PREF_EQ10 = 0, /* B/2 (Eq. 10)                               */
    WR_GL_UM_PREF_SI = 1    /* B (expansion of the SI ring energy), default */
} wr_gl_um_prefactor;

typedef enum wr_gl_psi_prefactor {
    WR_GL_PSI_PREF_EQ16 = 0, /* (1/2) sigma_rr, 2 |sigma_tt| (Eq. 16)      */
    WR_GL_PSI_PREF_SI = 1    /* (1/4) sigma_rr, (1/2) |sigma_tt| (SI), default */
} wr_gl_psi_prefactor;

typedef struct wr_gl_options {
    int carrier;                   /* m_a >= 1 (required)                */
    wr_gl_um_form um_form;
    wr_gl_msq msq;
    wr_gl_hoop hoop;
    wr_gl_hoop_strain hoop_strain;
    wr_gl_shear shear;
    double eta;                    /* >= 0; 0: default (see above)      */
    double weight_m, weight_psi, weight_nonlin; /* finite, >= 0        */
    wr_gl_bc bc_inner, bc_outer;
    wr_gl_um_prefactor um_prefactor;
    wr_gl_psi_prefactor psi_prefactor;
} wr_gl_options;

/* Defaults: carrier 0 (must be set), exact U_m, m_bar^2, nonlocal hoop,
 * exact hoop strain, no shear term, eta 0, weights 1, natural ends, the SI
 * prefactors (U_m B, U_psi 1/4 and 1/2); docs/gl.md "The quadratic-response
 * test" and "The energy test".  Note: a zeroed struct has the published
 * prefactors with the former local forms (the enum values 0), i.e. what
 * wr_gl_options_published() selects. */
WR_API wr_status wr_gl_options_default(wr_gl_options *o);
/* Set o to the published forms: the three prefactors (Eq. 10's B/2,
 * Eq. 16's 1/2 and 2 |sigma_tt|, Eq. 15's 1/8 shear) with the former local
 * forms (covariant U_m, ring-averaged hoop, expanded hoop strain), leaving
 * the rest (carrier, weights, eta, ends). */
WR_API wr_status wr_gl_options_published(wr_gl_options *o);

/* Background fields at the grid radii, caller-owned arrays of nr values
 * (copied by wr_gl_create): any TFT geometry (Eq. 18) can be used.
 * sigma_rr > 0, phi2 >= 0, sigma_tt_abs >= 0, m_bar > 0; dlogphi
 * (Phi'/Phi, for Eq. 17 only) may be NULL or hold NaN where undefined. */
typedef struct wr_gl_background {
    double B, K, Y;          /* bending, substrate, stretching moduli > 0 */
    const double *sigma_rr;
    const double *phi2;
    const double *sigma_tt_abs;
    const double *m_bar;
    const double *dlogphi;
    double nu;               /* Poisson ratio, and outer radius of the sheet
                                (R_in = 1, r_out >= the last grid radius,
                                may be inf): used by WR_GL_HOOP_NONLOCAL
                                only (nu in (-1, 0.5)) */
    double r_out;
} wr_gl_background;

/* Energy breakdown (unweighted terms) and weighted total. */
typedef struct wr_gl_energy {
    double u_m, u_psi, u_nonlin, total;
} wr_gl_energy;

/* Create from caller-supplied background arrays, or from the Lame TFT
 * fields of p (tft.h: sigma_rr, Phi^2; |sigma_tt| = 2 sqrt(B K) (Eq. 9),
 * m_bar = r (K/B)^(1/4), B = eps, K = Bo, Y = stretch; radii must lie in
 * [1, R_out]; Phi^2 = 0 in the flat zone).  The grid must outlive the
 * object.  destroy(NULL) is a no-op.  Both create calls and destroy use
 * the FFTW planner (per-ring plans): not concurrently with other planning. */
WR_API wr_status wr_gl_create(const wr_grid *g, const wr_gl_background *bg,
                              const wr_gl_options *o, wr_gl **out);
WR_API wr_status wr_gl_create_lame(const wr_grid *g, const wr_params *p,
                                   const wr_gl_options *o, wr_gl **out);
WR_API void wr_gl_destroy(wr_gl *gl);

/* Bytes wr_gl_create() allocates on grid g (coefficient arrays and two
 * nr x ntheta complex scratch fields; the grid's own memory and FFTW's
 * plans, a few 10 KiB, not included;
 * wr_gl_create_lame() needs 6 nr doubles more while it runs).  Both create
 * calls refuse with WR_ENOMEM when their need exceeds wr_memory_limit(). */
WR_API wr_status wr_gl_memory_bytes(const wr_grid *g, size_t *bytes);
/* (wr_gl_memory_bytes leaves out the non-local hoop term of the default
 * options: use this one.)  The same for options o on a sheet out to r_out (may be inf): adds the
 * non-local hoop term's in-plane operator (2 N (ntheta/2 + 1) (4 + 4)
 * doubles and 3 N ntheta more, N the sheet's radii: the grid's plus the
 * cells added out to r_out; gl.h, WR_GL_HOOP_NONLOCAL). */
WR_API wr_status wr_gl_memory_bytes_for(const wr_grid *g,
                                        const wr_gl_options *o, double r_out,
                                        size_t *bytes);

/* Accessors. */
WR_API const wr_grid *wr_gl_grid(const wr_gl *gl);
WR_API wr_status wr_gl_get_options(const wr_gl *gl, wr_gl_options *o);
WR_API double wr_gl_psi_scale(const wr_gl *gl);
/* Copy the background arrays (nr values each; any pointer may be NULL). */
WR_API wr_status wr_gl_get_background(const wr_gl *gl, double *sigma_rr,
                                      double *phi2, double *sigma_tt_abs,
                                      double *m_bar, double *dlogphi);

/* Total energy with breakdown; grad (nr*ntheta, may be NULL) receives the
 * gradient of the weighted total.  No allocation, no planning.
 * WR_ENUMERIC if the energy or gradient is not finite. */
WR_API wr_status wr_gl_eval(wr_gl *gl, const wr_complex *psi,
                            wr_gl_energy *e, wr_complex *grad);

/* One term (unweighted) and its gradient (may be NULL). */
WR_API wr_status wr_gl_eval_term(wr_gl *gl, wr_gl_term term,
                                 const wr_complex *psi, double *value,
                                 wr_complex *grad);

/* Finite-difference check of the total gradient at psi: nsample random
 * real components (chosen with a GSL RNG seeded by seed), fourth-order
 * central differences with step 1e-2 psi_scale (exact for the quartic
 * polynomial energy up to round-off; 1e-3 psi_scale with the rational
 * exact U_m); returns the largest
 * |g - fd| / max(|fd|, 1e-3 max|fd|) over the sample. */
WR_API wr_status wr_gl_gradcheck(wr_gl *gl, const wr_complex *psi,
                                 size_t nsample, unsigned long seed,
                                 double *max_rel_err);

/* ---- initial fields (gl_init.c) --------------------------------------- */

/* Slaved monochromatic amplitude Psi = 2 r Phi(r) / m_a (Eq. 12 with the
 * ansatz of the main text; U_nonlin = 0 for both hoop modes). */
WR_API wr_status wr_gl_init_slaved(const wr_gl *gl, wr_complex *psi);

/* Slaved amplitude with the local wrinkle number of each ring set to the
 * favoured one: Psi = (2 r Phi / m_a) exp(i n_i theta), n_i the multiple
 * of the sector k nearest to m_bar(r_i) - m_a, so m = m_a + n_i ~ m_bar
 * (U_m ~ 0); the winding jumps between rings where n_i changes, i.e. the
 * field starts with the phase slips a defect-rich pattern needs. */
WR_API wr_status wr_gl_init_local(const wr_gl *gl, wr_complex *psi);

/* Pure state of Eq. 13 about r_a (scales.h, wr_pure_state_*):
 * Psi = c exp(s kappa (r - r_a)) cos(n theta), with the azimuthal number
 * d r_a rounded to the nearest multiple n of the sector k (periodicity),
 * kappa = sqrt(4 |sigma_tt| / sigma_rr) n / r_a so that Eq. 13 with
 * coefficients frozen at r_a holds exactly; sign s = +1 or -1.
 * Reports n (may be NULL).  Needs the Lame parameters p. */
WR_API wr_status wr_gl_init_pure(const wr_grid *g, const wr_params *p,
                                 double r_a, int carrier, int sign,
                                 wr_complex *psi, int *n_out);

/* Seeded complex Gaussian noise (GSL mt19937, seed): Psi = amplitude
 * (X + i Y)/sqrt(2), X, Y ~ N(0, 1) i.i.d.; add = 1 adds it to psi. */
WR_API wr_status wr_gl_init_random(const wr_grid *g, double amplitude,
                                   unsigned long seed, int add,
                                   wr_complex *psi);

/* ---- .npy I/O (gl_init.c) ---------------------------------------------- */

/* Write psi as complex128 (nr, ntheta) to path and the radii as float64
 * (nr,) to radii_path (NULL: path with ".npy" replaced by "_r.npy", or
 * "_r.npy" appended).  Crash-safe writes (npy.h). */
WR_API wr_status wr_gl_psi_write(const wr_grid *g, const char *path,
                                 const char *radii_path,
                                 const wr_complex *psi);
/* Read a complex128 (nr, ntheta) file into psi; the shape must match the
 * grid (WR_EINVAL otherwise, with both shapes in the message). */
WR_API wr_status wr_gl_psi_read(const wr_grid *g, const char *path,
                                wr_complex *psi);

/* ---- minimisation (gl_minimize.c) --------------------------------------- */

typedef struct wr_gl_iter_info {
    long iteration;   /* accepted steps (new best energy) so far         */
    long evaluations; /* energy+gradient evaluations so far              */
    double energy;    /* best total energy                               */
    double grad_inf;  /* max-norm gradient (free components) at the best */
    double seconds;   /* elapsed wall-clock seconds                      */
} wr_gl_iter_info;

/* Called at each accepted step; a nonzero return stops the run
 * (WR_ESTOPPED). */
typedef int (*wr_gl_monitor)(const wr_gl_iter_info *info, void *user);

/* Preconditioner of the minimiser (wr_gl_min_options.precond). */
typedef enum wr_gl_precond {
    WR_GL_PRECOND_NONE = 0,   /* variables Psi / psi_scale                   */
    WR_GL_PRECOND_LINEAR = 1  /* Psi = T y with T^T H T ~ 1: the quadratic
                                 part of the energy per azimuthal mode,
                                 banded in r (docs/gl.md, gl_precond.c)     */
} wr_gl_precond;

typedef struct wr_gl_min_options {
    double ftol_rel;  /* >= 0, relative energy change (default 1e-12)    */
    double xtol_rel;  /* >= 0, relative step (default 1e-10)             */
    long maxeval;     /* >= 0, 0 = unlimited (default 20000)             */
    double maxtime;   /* seconds >= 0, 0 = unlimited (default 0)         */
    int memory;       /* L-BFGS pairs, 0 = NLopt default, <= 1000 (10)   */
    wr_gl_monitor monitor; /* may be NULL                                */
    void *user;
    int precond;      /* wr_gl_precond (default WR_GL_PRECOND_LINEAR)    */
    long precond_every; /* >= 0: rebuild the preconditioner at the current
                           field and restart L-BFGS every this many
                           evaluations (0: never; default 0)             */
    int starts;         /* >= 1: multistart, the global strategy: run 1 is
                           from psi, run k > 1 from psi plus complex
                           Gaussian noise of amplitude start_noise *
                           psi_scale (wr_gl_init_random, seed start_seed +
                           k); the lowest final state is kept (default 1) */
    double start_noise; /* >= 0, finite (default 0.1)                     */
    unsigned long start_seed; /* (default 1)                              */
} wr_gl_min_options;

typedef struct wr_gl_min_result {
    wr_status status;   /* WR_OK: converged (ftol/xtol/gradient);
                           WR_EMAXITER, WR_EMAXTIME, WR_ESTOPPED,
                           WR_EROUNDOFF, WR_ENUMERIC, WR_EFAILED          */
    int nlopt_result;   /* raw nlopt_result                              */
    long iterations, evaluations;
    wr_gl_energy energy; /* at the returned field                        */
    double grad_inf;     /* max-norm gradient over free components       */
    double seconds;
} wr_gl_min_result;

WR_API wr_status wr_gl_min_options_default(wr_gl_min_options *o);

/* Minimise the total energy over the free rings (all, minus Dirichlet
 * ends) with NLopt NLOPT_LD_LBFGS; variables (without the preconditioner)
 * are Psi / psi_scale and the
 * objective is E / E_0 with E_0 the U_nonlin of Psi = 0 (or 1 if that is
 * 0), so NLopt's tolerances are relative.  psi is the initial field on
 * entry and the best field found on return (also on a limit or stop).
 * Nyquist mode: for even ntheta the discrete d_theta (zero at the Nyquist
 * bin, grid.h) does not see the ring mode (-1)^j, so that mode would cost
 * nothing in U_psi and the covariant U_m and would survive from noisy
 * initial fields as a checkerboard of |Psi|.  The minimiser therefore works
 * in the subspace without it: the mode is removed from the free rings of
 * psi on entry and from every gradient (the projected gradient is the
 * exact gradient of the energy restricted to that subspace); grad_inf and
 * the monitor report the projected gradient.  wr_gl_eval() itself is
 * unchanged (the full discrete energy).  Odd ntheta has no such mode.
 * Returns res->status; NLopt results map as: SUCCESS, FTOL_REACHED,
 * XTOL_REACHED -> WR_OK; MAXEVAL_REACHED -> WR_EMAXITER; MAXTIME_REACHED
 * -> WR_EMAXTIME; FORCED_STOP by the monitor -> WR_ESTOPPED; by a
 * non-finite energy -> WR_ENUMERIC; ROUNDOFF_LIMITED -> WR_EROUNDOFF (not
 * a success); OUT_OF_MEMORY -> WR_ENOMEM; INVALID_ARGS, FAILURE and
 * anything else -> WR_EFAILED (NLopt's L-BFGS reports a line-search
 * breakdown as FAILURE).
 * Preconditioner (precond, default WR_GL_PRECOND_LINEAR): L-BFGS runs over
 * y with Psi = T y, T^T H T ~ 1 (docs/gl.md); the variables, not the
 * energy or its minima, change; precond_every > 0 rebuilds T at the current
 * field every that many evaluations (each rebuild restarts L-BFGS).
 * Multistart (starts > 1): each run has the full budget; psi returns the
 * lowest final state of the runs (numeric or NLopt failures skipped), res
 * that run's status and energy with the iterations, evaluations and
 * seconds of all runs; a monitor stop ends the whole with the stopped
 * run's field. */
WR_API wr_status wr_gl_minimize(wr_gl *gl, wr_complex *psi,
                                const wr_gl_min_options *o,
                                wr_gl_min_result *res);

/* Bytes wr_gl_minimize() allocates for gl with options o: its variable,
 * field and gradient copies and NLopt's L-BFGS storage (about
 * 8 n (2 m + 6) bytes for n real variables and m = o->memory pairs).
 * wr_gl_minimize() refuses with WR_ENOMEM when it exceeds
 * wr_memory_limit(). */
WR_API wr_status wr_gl_minimize_memory_bytes(const wr_gl *gl,
                                             const wr_gl_min_options *o,
                                             size_t *bytes);

/* ---- measurements (gl_measure.c; docs/theory.md Sec. 7) --------------------- */

/* Winding of Psi around each ring over the full circle: k times the sum
 * of wrapped phase increments along the sector, / 2 pi.  The local
 * wrinkle number of ring i is m_a + winding[i]. */
WR_API wr_status wr_gl_winding(const wr_grid *g, const wr_complex *psi,
                               int *winding);

typedef struct wr_gl_defect {
    double r, theta; /* plaquette centre                       */
    int charge;      /* +1 or -1 (net phase winding / 2 pi)     */
} wr_gl_defect;

/* Phase defects: plaquettes (i, j)-(i+1, j)-(i+1, j+1)-(i, j+1) (periodic
 * in theta, within the sector) with net wrapped phase winding +-2 pi.  Up
 * to cap are stored in out (may be NULL if cap = 0); *count receives the
 * total number found.  The charges between rings i and i+1 sum to
 * (winding[i+1] - winding[i]) / k. */
WR_API wr_status wr_gl_defects(const wr_grid *g, const wr_complex *psi,
                               wr_gl_defect *out, size_t cap, size_t *count);

/* Azimuthal modulation length of |Psi| per ring: p_i = the full-circle
 * wavenumber of the largest non-zero Fourier mode of |Psi|^2 along ring
 * i; ell[i] = 2 pi r_i / p_i, the arc length of one lobe (for
 * |Psi| ~ |cos(n theta)|, p = 2n and ell = pi r / n: the defect-free zone
 * length ell_par of Sec. 7).  NaN where there is no modulation to measure:
 * Psi = 0, or the contrast 2 |c_p| / c_0 of that mode (1 for
 * |Psi| = |cos(n theta)|, small for a weakly rippled ring; `wrinkle gl`
 * reports it) below WR_GL_MIN_CONTRAST = 0.1, where the "length" would be
 * that of a ripple, not of defect-free zones.  mode (may be NULL) gets p_i
 * wherever |Psi|^2 has a mode above rounding (1e-12 of the mean; NaN
 * otherwise), so that the contrast of a ripple can still be reported. */
#define WR_GL_MIN_CONTRAST 0.1
WR_API wr_status wr_gl_modulation_length(const wr_grid *g,
                                         const wr_complex *psi,
                                         double *ell, double *mode);

/* Eq. 17 at the grid radii from the background (wr_ell_par_covariant with
 * curvature 1/r and dlogphi): NaN where dlogphi is undefined. */
WR_API wr_status wr_gl_ell_par_eq17(const wr_gl *gl, double *ell);

/* ---- demodulation of a real pattern (gl_demod.c; docs/theory.md Secs. 7, 8.2) ---- */

/* zeta[nr_in][nt_in] (theta_j = 2 pi j / nt_in, full circle) at radii
 * r_in (strictly increasing, > 0) into Psi on the GL grid g (full circle;
 * its radii inside [r_in[0], r_in[nr_in-1]]):
 *   Psi(r, theta) = sum_{|n| <= band} c_n(r) e^{i n theta},
 *   c_n = 2 F_{m_a+n} / nt_in,  F_k the DFT of the input ring,
 * the analytic signal about the carrier m_a (exact for zeta = Re[Psi
 * e^{i m_a theta}] with Psi band-limited to |n| <= band < m_a), the c_n
 * interpolated linearly in r between input rings (exact where radii
 * coincide), evaluated on the GL ring by an inverse FFT (exact resampling).
 * carrier 0: the dominant mode k >= 3 of the power summed over the input
 * rings the GL grid uses.  band 0: min(m_a/2, the largest allowed); a
 * band must satisfy 1 <= band < m_a, m_a + band < nt_in/2, 2 band < g's
 * ntheta (WR_EDOMAIN otherwise).  Calls the FFTW planner (FFTW_ESTIMATE):
 * not concurrently with other planning. */
typedef struct wr_gl_demod_options {
    int carrier; /* m_a >= 1, or 0: automatic (above)                  */
    int band;    /* modes kept either side of m_a, or 0: automatic     */
} wr_gl_demod_options;

typedef struct wr_gl_demod_info {
    int carrier, band; /* the values used                              */
    double captured;   /* power of the kept band / power of all modes
                          k >= 1, over the input rings used (NaN if 0)  */
} wr_gl_demod_info;

WR_API wr_status wr_gl_demod_options_default(wr_gl_demod_options *o);
/* o may be NULL (defaults); info may be NULL. */
WR_API wr_status wr_gl_demodulate(const wr_grid *g, size_t nr_in,
                                  size_t nt_in, const double *r_in,
                                  const double *zeta,
                                  const wr_gl_demod_options *o,
                                  wr_complex *psi,
                                  wr_gl_demod_info *info);

/* Background of the relaxed sheet at the GL radii (nr values each), from
 * its ring-averaged stresses (wr_relax_stresses, at the cell midpoints,
 * interpolated linearly, clamped at the ends): sigma_rr; |sigma_tt| =
 * max(-sigma_tt, 0); Phi^2 = max((sigma_tt - nu sigma_rr)/Y - <u_r>/r, 0),
 * the ring-averaged hoop strain minus what u_r imposes, i.e. the wasted
 * length taken up by the wrinkles (for relax.h's discrete strains exactly
 * <(d_theta zeta)^2>/(2 r^2) at the midpoint); m_bar = r (K/B)^(1/4).
 * Use with wr_gl_create and B = eps, K = Bo, Y = stretch of the relaxer's
 * parameters.  WR_EDOMAIN if a GL radius lies outside the sheet or the
 * ring-averaged sigma_rr there is not positive. */
WR_API wr_status wr_gl_background_relax(wr_relax *rx, const wr_grid *g,
                                        double *sigma_rr, double *phi2,
                                        double *sigma_tt_abs, double *m_bar);

/* C_bar = int 2 sqrt(B K) Phi^2 dA over the grid (one quadrature rule):
 * the bending + substrate energy of the slaved amplitude at m = m_bar,
 * r^2 Phi^2 (B m^2/r^4 + K/m^2) per area (docs/theory.md Sec. 8.2), the part
 * of E_FvK - U_dom that the three GL terms measure from. */
WR_API wr_status wr_gl_c_bar(const wr_gl *gl, double *c_bar);

#ifdef __cplusplus
}
#endif
#endif
