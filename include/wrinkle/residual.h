/* The residual tension-field state of the Lamé set-up: the axisymmetric
 * state whose wrinkled zone carries the residual hoop compression of a
 * finite bendability, its extent, fields and energy (docs/theory.md
 * Sec. 8.1; paper Eq. 9 and the slaved-amplitude ring
 * energy of the SI; physics.md Secs. 8.1 and 9.2).
 *
 * Library units (params.h): R_in = 1, gamma_in = 1, B = eps, K = Bo,
 * Y = p->stretch, dead loads 1 (inward, r = 1) and 1/tau (outward, R_out).
 *
 * Hoop stress.  m(r) wrinkles on the ring of radius r with slaved amplitude
 * (zeta = f cos(m theta), Phi^2 = <(d_theta zeta)^2> / (2 r^2) = f^2 m^2 /
 * (4 r^2)) cost bending + substrate energy s(r) Phi^2 per area with
 *     s(r) = eps m^2 / r^2 + Bo r^2 / m^2        (Eq. 9; 2 sqrt(Bo eps) at
 *                                                 m = m_bar(r)),
 * so the zone carries sigma_tt = -s(r) (the price of wasted hoop length).
 *
 * The state.  Wrinkled zone 1 <= r <= L, with I(r) = int_1^r s dx and
 * K(r) = int_1^r s(x) ln x dx:
 *     sigma_tt = -s(r),  d(r sigma_rr)/dr = sigma_tt,  sigma_rr(1) = 1
 *       =>  sigma_rr = (1 - I(r)) / r;
 *     eps_rr = (sigma_rr + nu s)/Y,  eps_tt^el = (-s - nu sigma_rr)/Y;
 *     u_r(r) = u_r(L) - int_r^L eps_rr dx
 *            = u_r(L) - [ (1 - I(L)) ln L - (1 - I(r)) ln r + K(L) - K(r)
 *                         + nu (I(L) - I(r)) ] / Y       (by parts);
 *     Phi^2  = eps_tt^el - u_r / r  (>= 0 is checked; 0 at r = L).
 * Flat zone L <= r <= R_out: sigma_rr = A + C/r^2, sigma_tt = A - C/r^2,
 *     u_r = r (sigma_tt - nu sigma_rr)/Y, with sigma_rr and sigma_tt = -s(L)
 *     continuous at L:  A = (sigma_rr(L) - s(L))/2,  C = L^2 (sigma_rr(L) +
 *     s(L))/2, and L the root of  A + C/R_out^2 = 1/tau  (A = 1/tau for
 *     R_out = INFINITY).  u_r is continuous at L by construction.
 * For constant s (m = m_bar, or a given s) this is wr_tft_extent_residual's
 * construction and L is its closed form; s = 0 is the TFT state of tft.h
 * (sigma_rr = 1/r, u_r = (ln(r/L) - nu)/Y, Phi^2 = ln(L/r)/(Y r)).
 *
 * Energy, in the relaxer's convention (relax.h: E = E_stretch + E_bend +
 * E_subst + E_bdry):
 *     E_res = U_stretch + E_bdry + E_slaved,
 *     U_stretch = int (sigma_rr^2 + sigma_tt^2 - 2 nu sigma_rr sigma_tt)
 *                 / (2 Y) dA   (= (C/2)(eps_rr^2 + eps_tt^2 + 2 nu eps_rr
 *                 eps_tt) of the elastic strains, C = Y/(1 - nu^2)),
 *     E_bdry    = -W = 2 pi [u_r(1) - (R_out/tau) u_r(R_out)],
 *     E_slaved  = int_zone s Phi^2 dA (bending + substrate of the wrinkles).
 * With s = 0 this is U_dom_exact of tft.h term by term (its U - W).  Since
 * the state is in equilibrium, int sigma : eps_total dA = W and eps_el =
 * eps_total + Phi^2 e_tt, so U_stretch = (W - E_slaved)/2 and
 *     E_res = -U_stretch     (Clapeyron; an identity the tests check, not
 *                             how E_res is computed).
 * The zone integrals use 32-point Gauss-Legendre rules on 64 equal
 * intervals of [1, L] (plus a table's radii as breakpoints), s(r)
 * integrated the same way from the nearest knot; the flat zone is closed
 * form.  This is exact to rounding for smooth m(r); a callback m(r) with
 * kinks should be given as a table instead.
 */
#ifndef WRINKLE_RESIDUAL_H
#define WRINKLE_RESIDUAL_H

#include "params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How the wrinkle number (hence s) is given.  Names (names.h): "mbar",
 * "constant", "function", "table", "hoop". */
typedef enum wr_residual_m_kind {
    WR_RESIDUAL_M_BAR = 0,   /* m = m_bar(r): s = 2 sqrt(Bo eps) (default)  */
    WR_RESIDUAL_M_CONST = 1, /* one m for the whole zone (defect-free)      */
    WR_RESIDUAL_M_FUNC = 2,  /* m(r) from a callback                        */
    WR_RESIDUAL_M_TABLE = 3, /* m(r) tabulated: piecewise linear in r,
                                held at the end values beyond the table     */
    WR_RESIDUAL_S_CONST = 4  /* a given constant hoop compression s >= 0
                                (s = 0: the TFT state)                      */
} wr_residual_m_kind;

/* m(r) callback: store m(r) > 0 in *m and return 0; a nonzero return stops
 * the computation with WR_ESTOPPED.  Called for 1 <= r <= the TFT extent. */
typedef int (*wr_residual_m_fn)(double r, double *m, void *user);

/* The wrinkle number.  A zeroed struct is m = m_bar(r). */
typedef struct wr_residual_m {
    wr_residual_m_kind kind;
    double m;              /* WR_RESIDUAL_M_CONST: m > 0                   */
    double s;              /* WR_RESIDUAL_S_CONST: s >= 0                  */
    wr_residual_m_fn fn;   /* WR_RESIDUAL_M_FUNC                           */
    void *user;            /*   its user pointer                           */
    size_t n;              /* WR_RESIDUAL_M_TABLE: n >= 1 points,          */
    const double *r;       /*   radii, finite, strictly increasing,        */
    const double *m_of_r;  /*   wrinkle numbers, finite, > 0               */
} wr_residual_m;

/* The state's scalars.  Energies in units gamma_in R_in^2; NaN for
 * R_out = INFINITY (they diverge there), as is every field after a
 * failure. */
typedef struct wr_residual_state {
    double L;          /* extent of the wrinkled zone, 1 < L <= R_out      */
    double s_in;       /* s(1)                                             */
    double s_L;        /* s(L) = -sigma_tt(L)                              */
    double sigma_rr_L; /* sigma_rr(L) = (1 - I(L)) / L                     */
    double A, C;       /* Lamé constants of the flat zone                  */
    double u_stretch;  /* U_stretch, whole annulus                         */
    double u_stretch_zone; /* its part in 1 < r < L                        */
    double e_boundary; /* E_bdry = -W                                      */
    double e_slaved;   /* E_slaved = int s Phi^2 dA                        */
    double energy;     /* E_res = u_stretch + e_boundary + e_slaved        */
    double phi2_max;   /* largest Phi^2 met by the zone quadrature         */
} wr_residual_state;

/* The state for the wrinkle number *m (NULL: m = m_bar(r)).
 * WR_EINVAL: bad p or *m (m <= 0 or not finite, s < 0, unknown kind, NULL
 * fn, an unordered or non-positive table, or a callback value <= 0 or not
 * finite, with the radius).  WR_EDOMAIN: no wrinkled zone (the matching
 * function A + C/R_out^2 - 1/tau is <= 0 at L = 1, i.e. the Lamé state
 * is not compressed beyond -s(1) at r = 1), no root below the TFT extent,
 * sigma_rr(L) <= 0 (s too large), or Phi^2 < 0 somewhere in the zone.
 * WR_ESTOPPED: the callback returned nonzero.  WR_ENUMERIC: s(r)
 * overflows (an absurd m).  WR_EFAILED: the root
 * finder did not converge.  On failure *out is all NaN. */
WR_API wr_status wr_residual_eval(const wr_params *p, const wr_residual_m *m,
                                  wr_residual_state *out);

/* The state and its fields at n radii 1 <= r[i] <= R_out (r[i] <= L is the
 * wrinkled zone): zone (wr_zone), sigma_rr, sigma_tt, u_r, phi2 (0 in the
 * flat zone, where nothing is wasted) and s (s(r) in the zone, NaN in the
 * flat zone).  state and every output array may be NULL. */
WR_API wr_status wr_residual_eval_array(const wr_params *p,
                                        const wr_residual_m *m, size_t n,
                                        const double *r,
                                        wr_residual_state *state, int *zone,
                                        double *sigma_rr, double *sigma_tt,
                                        double *u_r, double *phi2, double *s);

#ifdef __cplusplus
}
#endif
#endif
