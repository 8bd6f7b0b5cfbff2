/* Names of the values of every public enum of libwrinkle: the one table
 * that the command-line tool (its option values, --help and JSON) and the
 * Python binding (its keyword strings) use, in the manner of NLopt's
 * nlopt_algorithm_to_string / nlopt_algorithm_from_string.
 *
 * For each enum wr_X:
 *   const char *wr_X_name(wr_X v)
 *       the name of v, a static string; NULL if v is not a value of the
 *       enum (so `for (k = 0; wr_X_name(k); k++)` lists every name: the
 *       values of every enum run from 0 without gaps);
 *   wr_status wr_X_from_name(const char *name, wr_X *out)
 *       the value named `name` (case-insensitive) in *out; WR_EINVAL with a
 *       message listing the names if there is none (then *out is unchanged).
 * wr_pattern_class_name() (analysis.h) predates this header and keeps its
 * contract ("unknown", never NULL, for other values); its inverse is here.
 */
#ifndef WRINKLE_NAMES_H
#define WRINKLE_NAMES_H

#include "common.h"
#include "tft.h"
#include "residual.h"
#include "npy.h"
#include "gl.h"
#include "analysis.h"
#include "relax.h"
#include "image.h"

#ifdef __cplusplus
extern "C" {
#endif

/* "WR_OK", "WR_EINVAL", ... (the C identifiers). */
WR_API const char *wr_status_name(wr_status v);
WR_API wr_status wr_status_from_name(const char *name, wr_status *out);

/* "flat", "wrinkled". */
WR_API const char *wr_zone_name(wr_zone v);
WR_API wr_status wr_zone_from_name(const char *name, wr_zone *out);

/* Wrinkle-number kinds of the residual state (residual.h): "mbar",
 * "constant", "function", "table", "hoop". */
WR_API const char *wr_residual_m_kind_name(wr_residual_m_kind v);
WR_API wr_status wr_residual_m_kind_from_name(const char *name,
                                              wr_residual_m_kind *out);

/* "float64", "complex128" (numpy's names of '<f8' and '<c16'). */
WR_API const char *wr_dtype_name(wr_dtype v);
WR_API wr_status wr_dtype_from_name(const char *name, wr_dtype *out);

/* GL energy options (gl.h): "covariant"|"exact"; "mbar"|"carrier";
 * "ring"|"pointwise"; "expanded"|"exact"; "eq15"|"si"|"none";
 * "natural"|"dirichlet"; terms "m"|"psi"|"nonlin"; prefactors of U_m
 * "eq10"|"si" and of U_psi "eq16"|"si". */
WR_API const char *wr_gl_um_form_name(wr_gl_um_form v);
WR_API wr_status wr_gl_um_form_from_name(const char *name, wr_gl_um_form *out);
WR_API const char *wr_gl_msq_name(wr_gl_msq v);
WR_API wr_status wr_gl_msq_from_name(const char *name, wr_gl_msq *out);
WR_API const char *wr_gl_hoop_name(wr_gl_hoop v);
WR_API wr_status wr_gl_hoop_from_name(const char *name, wr_gl_hoop *out);
WR_API const char *wr_gl_hoop_strain_name(wr_gl_hoop_strain v);
WR_API wr_status wr_gl_hoop_strain_from_name(const char *name,
                                             wr_gl_hoop_strain *out);
WR_API const char *wr_gl_shear_name(wr_gl_shear v);
WR_API wr_status wr_gl_shear_from_name(const char *name, wr_gl_shear *out);
WR_API const char *wr_gl_bc_name(wr_gl_bc v);
WR_API wr_status wr_gl_bc_from_name(const char *name, wr_gl_bc *out);
WR_API const char *wr_gl_term_name(wr_gl_term v);
WR_API wr_status wr_gl_term_from_name(const char *name, wr_gl_term *out);
WR_API const char *wr_gl_um_prefactor_name(wr_gl_um_prefactor v);
WR_API wr_status wr_gl_um_prefactor_from_name(const char *name,
                                              wr_gl_um_prefactor *out);
WR_API const char *wr_gl_psi_prefactor_name(wr_gl_psi_prefactor v);
WR_API wr_status wr_gl_psi_prefactor_from_name(const char *name,
                                               wr_gl_psi_prefactor *out);
/* GL minimiser's preconditioner: "none"|"linear". */
WR_API const char *wr_gl_precond_name(wr_gl_precond v);
WR_API wr_status wr_gl_precond_from_name(const char *name,
                                         wr_gl_precond *out);

/* Pattern classes (analysis.h): "defect-free", "defect-rich", "flat". */
WR_API wr_status wr_pattern_class_from_name(const char *name,
                                            wr_pattern_class *out);

/* The sweeps' names of a case's wr_status (sweep.h, results.csv):
 * "converged", "invalid", ..., "max_steps", "max_seconds", ...; the names
 * themselves: wr_sweep_status_name() (sweep.h, "unknown" past the table). */
WR_API wr_status wr_sweep_status_from_name(const char *name, wr_status *out);

/* Relaxer (relax.h): "fire"|"damped"|"auto"; "none"|"linear" (preconditioner);
 * "kirchhoff"|"laplacian" (bending); "lame"|"zero";
 * stop reasons "force"|"energy"|"steps"|"time"|"monitor"|
 * "force_and_energy" (the criteria that held: relax.h, wr_relax_stop). */
WR_API const char *wr_relax_integrator_name(wr_relax_integrator v);
WR_API wr_status wr_relax_integrator_from_name(const char *name,
                                               wr_relax_integrator *out);
WR_API const char *wr_relax_precond_name(wr_relax_precond v);
WR_API wr_status wr_relax_precond_from_name(const char *name,
                                            wr_relax_precond *out);
WR_API const char *wr_relax_bending_name(wr_relax_bending v);
WR_API wr_status wr_relax_bending_from_name(const char *name,
                                            wr_relax_bending *out);
WR_API const char *wr_relax_init_name(wr_relax_init v);
WR_API wr_status wr_relax_init_from_name(const char *name, wr_relax_init *out);
WR_API const char *wr_relax_stop_name(wr_relax_stop v);
WR_API wr_status wr_relax_stop_from_name(const char *name, wr_relax_stop *out);

/* Light models of synthetic photographs (image.h): "hoop"|"lamp"|"tilt"|
 * "height". */
WR_API const char *wr_light_name(wr_light v);
WR_API wr_status wr_light_from_name(const char *name, wr_light *out);

#ifdef __cplusplus
}
#endif
#endif
