/* libwrinkle parameters of the Lamé set-up (docs/theory.md Sec. 1, paper Eq. 1).
 *
 * Units inside the library: lengths in units of R_in, stresses (tensions)
 * in units of gamma_in, energies in units of gamma_in R_in^2.  Then
 *     B = eps,  K = Bo,  Y = stretch,  gamma_out = 1/tau,  R_out = r_out.
 * Dimensional input (SI units) is converted with wr_params_from_dimensional().
 */
#ifndef WRINKLE_PARAMS_H
#define WRINKLE_PARAMS_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Dimensionless parameters. */
typedef struct wr_params {
    double tau;     /* confinement gamma_in / gamma_out, > 0                 */
    double bo;      /* Bond-like number K R_in^2 / gamma_in, > 0             */
    double eps;     /* inverse bendability B / (gamma_in R_in^2), > 0        */
    double stretch; /* Y / gamma_in, > 0 (the paper has gamma_in/Y < 0.01)    */
    double r_out;   /* R_out / R_in, > 1, or INFINITY for an unbounded sheet */
    double nu;      /* Poisson ratio, -1 < nu <= 0.5                          */
} wr_params;

/* Dimensional description (SI units), as an experimentalist has it.
 * Give exactly one of tau (> 0) and gamma_in (> 0); set the other to 0. */
typedef struct wr_dimensional {
    double thickness; /* t [m]                                   */
    double young;     /* Young's modulus E [Pa]                  */
    double poisson;   /* Poisson ratio                           */
    double gamma_out; /* outer tension, e.g. gamma_lv [N/m]      */
    double rho_g;     /* substrate stiffness K = rho g [N/m^3]   */
    double r_in;      /* inner radius (drop radius) [m]          */
    double r_out;     /* outer radius [m], or INFINITY           */
    double tau;       /* gamma_in / gamma_out, or 0              */
    double gamma_in;  /* inner tension [N/m], or 0               */
} wr_dimensional;

/* Reasonable defaults (a defect-rich case far from threshold):
 * tau = 6, Bo = 27, eps = 1e-4/27 (sqrt(Bo eps) = 0.01), stretch = 1e4,
 * r_out = INFINITY, nu = 0.3. */
WR_API wr_status wr_params_default(wr_params *p);

/* Check every field; the detail message names the first bad one.  Refuses
 * the impossible: besides signs and ranges, a sheet at least as thick as
 * its inner radius (t/R_in = sqrt(12 (1 - nu^2) eps / stretch) >= 1,
 * WR_EDOMAIN): the thin-sheet model does not apply. */
WR_API wr_status wr_params_validate(const wr_params *p);

/* Plausibility warnings: valid parameters far outside the regimes of the
 * paper (docs/theory.md, "Regimes"), most often input in the wrong units.
 * Each message names the value and what it would be in the paper. */
#define WR_MAX_WARNINGS 12
typedef struct wr_warnings {
    size_t count;                        /* messages in message[]        */
    char message[WR_MAX_WARNINGS][192];  /* NUL-terminated, one line each */
} wr_warnings;

/* Warnings on dimensionless parameters (p must validate):
 *   eps > 1e-2 (the paper: 3e-8 < eps < 2e-5; far from threshold needs
 *     eps << 1);  stretch = Y/gamma_in < 10 (the paper: > 100);
 *   lambda_bar = 2 pi (eps/Bo)^(1/4) > R_in (wrinkles longer than the
 *     inner radius);  Bo outside [1e-3, 1e5] (the paper: 0.07 to 333);
 *   tau > 100 (the paper: up to 10). */
WR_API wr_status wr_params_warnings(const wr_params *p, wr_warnings *w);

/* Warnings on SI input (d must convert), then those of the converted
 * parameters: thickness outside [1 nm, 1 mm] (the paper: 60-308 nm; "in
 * nm?"), radii outside [1 um, 1 m] (1.4-44 mm; "in mm?"), Young's modulus
 * outside [1e5, 1e12] Pa (polystyrene 3.4e9 Pa; "in GPa?"), tensions
 * outside [1e-4, 1] N/m (water 0.072 N/m; "in mN/m?"), rho_g outside
 * [10, 1e6] N/m^3 (water 9.8e3), and rho_g in [500, 2000] N/m^3: a
 * density rho in kg/m^3 (water 1000) given for rho g ("looks like a
 * density"; Bo then 9.81 times too small). */
WR_API wr_status wr_dimensional_warnings(const wr_dimensional *d,
                                         wr_warnings *w);

/* Convert dimensional input: Y = E t, B = E t^3 / (12 (1 - nu^2)),
 * K = rho g; eps = B/(gamma_in R_in^2), Bo = K R_in^2/gamma_in,
 * stretch = Y/gamma_in, r_out = R_out/R_in, nu = poisson. */
WR_API wr_status wr_params_from_dimensional(const wr_dimensional *d,
                                            wr_params *out);

/* Physical scales that turn library units back into SI units:
 * length = R_in [m], tension = gamma_in [N/m], energy = gamma_in R_in^2 [J]. */
typedef struct wr_units {
    double length;  /* R_in [m]              */
    double tension; /* gamma_in [N/m]        */
    double energy;  /* gamma_in R_in^2 [J]   */
    double bending; /* B [J]                 */
    double stretching; /* Y [N/m]            */
} wr_units;
WR_API wr_status wr_units_from_dimensional(const wr_dimensional *d,
                                           wr_units *out);

#ifdef __cplusplus
}
#endif
#endif
