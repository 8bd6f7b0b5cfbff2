/* Tension-field-theory (TFT) fields of the Lamé set-up and the axisymmetric
 * Lamé state (docs/theory.md Sec. 2; paper Eqs. 4-6, SI Eqs. S1-S5, S8, SI 7C).
 *
 * Library units (see params.h): R_in = 1, gamma_in = 1, Y = p->stretch.
 *
 * Wrinkled zone 1 < r < L (Eq. 4, S3, Eq. 5):
 *     sigma_rr = 1/r,  sigma_tt = 0,  u_r = (ln(r/L) - nu)/Y,
 *     Phi^2 = ln(L/r) / (Y r).
 * Extent L: infinite R_out: L = tau/2; finite R_out (SI Sec. 7C):
 *     L = (R_out/tau) (R_out - sqrt(R_out^2 - tau^2)),
 *     tau = 2 L R_out^2 / (L^2 + R_out^2).
 * Unwrinkled zone L < r < R_out: sigma_rr = A + C/r^2, sigma_tt = A - C/r^2,
 *     A = 1/(2L), C = L/2, u_r = r (sigma_tt - nu sigma_rr)/Y.
 * If the axisymmetric state has no hoop compression at r = 1 (tau <= 2 for
 * an unbounded sheet, tau <= 2 R_out^2/(R_out^2 + 1) for a finite one) the
 * TFT state is the Lamé state and every radius is in the flat zone.
 */
#ifndef WRINKLE_TFT_H
#define WRINKLE_TFT_H

#include "params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wr_zone {
    WR_ZONE_FLAT = 0,    /* unwrinkled (tensile) zone, L < r <= R_out */
    WR_ZONE_WRINKLED = 1 /* wrinkled zone, 1 <= r <= L                */
} wr_zone;

/* TFT state at one radius. */
typedef struct wr_tft_point {
    wr_zone zone;
    double sigma_rr;  /* radial stress                        */
    double sigma_tt;  /* hoop stress (0 in the wrinkled zone) */
    double u_r;       /* radial displacement                  */
    double phi2;      /* wasted hoop length Phi^2 (Eq. 5)     */
    double dphi2_dr;  /* d Phi^2 / dr                         */
} wr_tft_point;

/* Axisymmetric (unwrinkled) Lamé state at one radius. */
typedef struct wr_lame_point {
    double sigma_rr;
    double sigma_tt;
    double u_r;
} wr_lame_point;

/* Energies relative to the stress-free state including the boundary work
 * (docs/theory.md Sec. 2).  Units gamma_in R_in^2. */
typedef struct wr_tft_energies {
    double u_lame;       /* closed form, Lamé (compressed) state       */
    double u_dom;        /* closed form, TFT (wrinkled) state          */
    double u_lame_exact; /* exact finite annulus, by GSL quadrature    */
    double u_dom_exact;  /* exact finite annulus TFT, by GSL quadrature */
    double u_dom_eq6;    /* R_out-independent part, Eq. 6              */
} wr_tft_energies;

/* Extent L of the wrinkled zone.  WR_EDOMAIN if there is no wrinkled zone
 * (L <= 1) or tau > R_out (no planar equilibrium). */
WR_API wr_status wr_tft_extent(const wr_params *p, double *L);

/* Extent of the wrinkled zone with the residual hoop compression of a
 * finite bendability (docs/theory.md Sec. 8.1; Eq. 9): in the zone
 * 1 < r < L the hoop stress is -s instead of TFT's 0, so
 * d(r sigma_rr)/dr = -s and sigma_rr = (1 - s (r - 1)) / r; outside, the
 * Lamé fields A + C/r^2, A - C/r^2 with sigma_rr and sigma_tt = -s matched
 * at L and sigma_rr(R_out) = 1/tau.  Eliminating A and C gives
 *     (1 + s) (1/L + L/R_out^2) / 2 - s = 1/tau,
 * i.e. with q = 2 (1/tau + s) / (1 + s):  1/L + L/R_out^2 = q, whose root
 * below R_out is L = 2 / (q (1 + sqrt(1 - 4 / (q R_out)^2))) (L = 1/q for
 * R_out = INFINITY).  s = 0 is wr_tft_extent; s = 2 sqrt(B K) =
 * 2 sqrt(Bo eps) (units gamma_in / R_in) is Eq. 9's residual at m = m_bar.
 * s < 0 (any negative value) selects 2 sqrt(Bo eps) from p; s NaN or
 * infinite is WR_EINVAL.  Values (tests/c/test_tft.c, an independent
 * root-find of the matching conditions): tau = 6, R_out = 12: 3.2154
 * (s = 0), 2.8907 (sqrt(Bo eps) = 0.01), 2.4345 (0.03); tau = 5,
 * R_out = 10, sqrt(Bo eps) = 0.04: 2.0062.  WR_EDOMAIN if there is no
 * wrinkled zone (L <= 1: tau below the onset 2 / (1 - s) for
 * R_out = INFINITY, to first order S8's 2 + 4 sqrt(Bo eps)), if q R_out < 2 (no
 * planar equilibrium) or if sigma_rr(L) <= 0 (s too large). */
WR_API wr_status wr_tft_extent_residual(const wr_params *p, double s,
                                        double *L);

/* Inverse: tau from a measured extent L (1 < L <= R_out; R_out may be
 * INFINITY, then tau = 2 L). */
WR_API wr_status wr_tft_tau_from_extent(double L, double r_out, double *tau);

/* Value of tau at which the wrinkled zone just appears (L = 1):
 * 2 R_out^2/(R_out^2 + 1), or 2 for an unbounded sheet. */
WR_API wr_status wr_tft_tau_onset(double r_out, double *tau);

/* Wrinkling threshold including bending and substrate (S8, large Bo):
 * tau_w = 2 + 4 sqrt(Bo eps). */
WR_API wr_status wr_tft_threshold(const wr_params *p, double *tau_w);

/* TFT fields at radius r, 1 <= r <= R_out. */
WR_API wr_status wr_tft_eval(const wr_params *p, double r, wr_tft_point *out);

/* Array version: n radii; any output pointer may be NULL. */
WR_API wr_status wr_tft_eval_array(const wr_params *p, size_t n,
                                   const double *r, int *zone,
                                   double *sigma_rr, double *sigma_tt,
                                   double *u_r, double *phi2,
                                   double *dphi2_dr);

/* Exact axisymmetric Lamé state of the finite annulus [1, R_out] (any nu),
 * sigma_rr(1) = 1, sigma_rr(R_out) = 1/tau:
 *     sigma_rr = A + C/r^2, sigma_tt = A - C/r^2,
 *     C = (1 - 1/tau)/(1 - R_out^-2), A = 1 - C,
 *     u_r = r (sigma_tt - nu sigma_rr) / Y.
 * For R_out = INFINITY this is S1 (generalised to any nu). */
WR_API wr_status wr_lame_eval(const wr_params *p, double r,
                              wr_lame_point *out);
WR_API wr_status wr_lame_eval_array(const wr_params *p, size_t n,
                                    const double *r, double *sigma_rr,
                                    double *sigma_tt, double *u_r);

/* Energies.  The closed forms, valid for R_in << R_out, are the paper's
 * S2/S5 generalised to any nu (they reduce to the published nu = 0
 * expressions):
 *   U_Lame = -pi (1/Y) [ (1+nu) - 4/tau + 2/tau^2 + (1-nu) R_out^2/tau^2 ]
 *   U_dom  = -pi (1/Y) [ ln(tau/2) + nu - 1/2 + (1-nu) R_out^2/tau^2 ]
 * (U_dom written with gamma_out^2 tau^2 = gamma_in^2 = 1).  The exact values
 * integrate the plane-stress strain energy of the exact fields over the
 * annulus (gsl_integration_qag) and subtract the work of the dead loads; they
 * differ from the closed forms by O(R_out^-2) relative.  u_dom_eq6 is
 * -pi (1/Y)(ln(tau/2) + nu - 1/2), Eq. 6.  Without a wrinkled zone the TFT
 * state is the Lamé state and u_dom = u_lame, u_dom_exact = u_lame_exact.
 * For R_out = INFINITY the absolute energies diverge: the call fails with
 * WR_EDOMAIN; use wr_tft_energy_eq6(). */
WR_API wr_status wr_tft_energies_eval(const wr_params *p, wr_tft_energies *out);

/* Eq. 6 alone (any R_out, including INFINITY). */
WR_API wr_status wr_tft_energy_eq6(const wr_params *p, double *u);

#ifdef __cplusplus
}
#endif
#endif
