/* Phase-diagram sweeps over (tau, Bo) (paper Fig. 2I and Eq. 3; docs/theory.md
 * Sec. 3 "Phase boundary"): the case grid, the results table (CSV, one row
 * per finished case, rewritten crash-safely after every case so that an
 * interrupted sweep resumes by skipping the cases already in it), the
 * phase boundary Bo_c(tau) from bracketing cases and the least-squares fit
 * log Bo_c = log A + b log(tau - 2), to be compared with the paper's
 * b = -3.4 +- 0.3 (simulations and experiments, tau - 2 > 1) and the
 * theory's b = -4 (tau - 2 << 1).
 *
 * Cases.  A grid of ntau x nbo cases, id = itau * nbo + ibo, with either
 * sqrt(Bo eps) = S fixed (eps = S^2 / Bo, the paper's choice S = 0.01) or a
 * fixed eps.
 *
 * Table (results.csv).  A header line then one line per case, sorted by id
 * (so a table is identical whatever order or number of processes produced
 * it); numbers are written with 17 significant digits and read back
 * exactly.  Columns (WR_SWEEP_CSV_HEADER):
 *   id, tau, bo, eps           the case
 *   status                     name of the wr_status of the case's relax
 *                              run or of its analysis
 *                              (wr_sweep_status_name: converged,
 *                              max_steps, max_seconds, numeric, ...)
 *   converged                  yes | no (yes iff status is converged: a
 *                              force or energy tolerance was met)
 *   steps                      relax steps taken
 *   class                      defect-free | defect-rich | flat (no
 *                              wrinkles) | none (the case failed)
 *   n_defects, net_charge, dm, defects_per_wrinkle, m_inner, m_outer,
 *   m_mean                     from wr_analysis_summarize (analysis.h):
 *                              resolved defects, change of m
 *   L_measured, L_fit          wr_analysis_extent (analysis.h)
 *   energy, force_inf          relax measures
 *   stop                       the relax run's stop (wr_relax_stop_name):
 *                              for a converged case the criteria that held
 *                              (force, energy, force_and_energy), else
 *                              steps, time, monitor; none if not recorded
 *                              (the case failed before or without a run,
 *                              or the row comes from a table written before
 *                              this column: such tables, 19 columns, are
 *                              still read, and rewritten with it)
 *   protocol                   the relaxation protocol of the case
 *                              (protocol.h, the canonical spec with ';'
 *                              for ',', e.g. lowest:starts=3;kicks=2;...;
 *                              seed for a seeded run and for rows of
 *                              tables written before this column)
 * A number without a value is written "nan" (never 0).
 * Wall-clock times are deliberately not in the table (they would make two
 * runs of the same sweep differ).
 *
 * Phase boundary.  Per distinct tau, the classified cases (class
 * defect-free or defect-rich) sorted by Bo, by default only the converged
 * ones (unconverged cases are counted in n_unconverged and left out unless
 * WR_PHASE_INCLUDE_UNCONVERGED is given); defect-rich is expected above
 * Bo_c (the energy gain
 * of defects grows with the substrate stiffness, paper main text after
 * Eq. 3).  The split between consecutive cases with the fewest
 * misclassified cases (defect-rich below or defect-free above) is chosen,
 * ties to the lower split; Bo_c = sqrt(Bo_lo Bo_hi) of the two cases around
 * it.  If every case of a tau has one class the tau is not bracketed and
 * takes no part in the fit (bo_c = NaN; bo_lo or bo_hi gives the bound,
 * the other is NaN).
 *
 * Fit.  Ordinary least squares (GSL gsl_fit_linear) of y = log Bo_c on
 * x = log(tau - 2) over the bracketed points with tau > 2; the standard
 * errors are GSL's, from the residual variance (n - 2 degrees of freedom);
 * with exactly two points the line is exact and the errors are reported
 * as INFINITY (undetermined).  At least two distinct tau are needed.
 */
#ifndef WRINKLE_SWEEP_H
#define WRINKLE_SWEEP_H

#include <stdint.h>

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WR_SWEEP_CSV_HEADER                                                  \
    "id,tau,bo,eps,status,converged,steps,class,n_defects,net_charge,dm,"    \
    "defects_per_wrinkle,m_inner,m_outer,m_mean,L_measured,L_fit,energy,"    \
    "force_inf,stop,protocol"

/* The header of tables written before the protocol column (20 columns,
 * read with protocol "seed", the only path they had). */
#define WR_SWEEP_CSV_HEADER_V2                                               \
    "id,tau,bo,eps,status,converged,steps,class,n_defects,net_charge,dm,"    \
    "defects_per_wrinkle,m_inner,m_outer,m_mean,L_measured,L_fit,energy,"    \
    "force_inf,stop"

/* The header of tables written before the stop column (19 columns, read
 * with stop = WR_SWEEP_NONE; wr_sweep_table_add rewrites them with it). */
#define WR_SWEEP_CSV_HEADER_V1                                               \
    "id,tau,bo,eps,status,converged,steps,class,n_defects,net_charge,dm,"    \
    "defects_per_wrinkle,m_inner,m_outer,m_mean,L_measured,L_fit,energy,"    \
    "force_inf"

/* The paper's measured exponent and its error (Eq. 3), and the theory's. */
#define WR_PHASE_EXPONENT_PAPER (-3.4)
#define WR_PHASE_EXPONENT_PAPER_ERR 0.3
#define WR_PHASE_EXPONENT_THEORY (-4.0)

typedef struct wr_sweep_case {
    size_t id;
    double tau, bo, eps;
} wr_sweep_case;

/* Fill out[ntau * nbo] with the grid (ids in order).  Exactly one of
 * sqrt_bo_eps > 0 (eps = sqrt_bo_eps^2 / Bo) and eps > 0 must be given (the
 * other 0).  taus > 0 and bos > 0 finite, each list free of duplicates. */
WR_API wr_status wr_sweep_grid(const double *taus, size_t ntau,
                               const double *bos, size_t nbo,
                               double sqrt_bo_eps, double eps,
                               wr_sweep_case *out);

/* Pattern class in a row: a wr_pattern_class value (WR_PATTERN_FLAT for no
 * wrinkles), or WR_SWEEP_NONE (the case failed). */
#define WR_SWEEP_NONE (-1)

typedef struct wr_sweep_row {
    size_t id;
    double tau, bo, eps;
    int status;          /* wr_status of the case (WR_OK: converged)  */
    uint64_t steps;
    int pattern;         /* wr_pattern_class or WR_SWEEP_NONE        */
    size_t n_defects;
    long net_charge, dm;
    double defects_per_wrinkle, m_inner, m_outer, m_mean;
    double L_measured, L_fit, energy, force_inf;
    int stop;            /* wr_relax_stop of the run, or WR_SWEEP_NONE */
    char protocol[96];   /* canonical protocol spec ("" is written "seed") */
} wr_sweep_row;

/* Name of a case status in the table: "converged" (WR_OK), "invalid",
 * "domain", "no_memory", "io", "format", "numeric", "stopped",
 * "max_steps" (WR_EMAXITER), "max_seconds" (WR_EMAXTIME), "roundoff",
 * "library", "interrupted"; "unknown" otherwise (never NULL).  The table
 * is in names.c; its inverse wr_sweep_status_from_name is in names.h. */
WR_API const char *wr_sweep_status_name(int status);

/* One CSV line for row (no newline) into buf[cap]; WR_EINVAL if too small
 * (448 bytes always suffice), or if status or stop is not a value of its
 * enum (stop: or WR_SWEEP_NONE). */
WR_API wr_status wr_sweep_row_format(const wr_sweep_row *row, char *buf,
                                     size_t cap);

/* Read a table.  A missing file is an empty table (*n = 0, WR_OK).  Rows
 * go to rows[cap] (rows may be NULL if cap == 0); *n receives the total
 * (call again with a larger buffer if *n > cap).  A wrong header, a
 * malformed line (named by number), a duplicate or unsorted id is
 * WR_EFORMAT. */
WR_API wr_status wr_sweep_table_read(const char *path, wr_sweep_row *rows,
                                     size_t cap, size_t *n);

/* Add one row to the table at path (created if missing) keeping ids sorted;
 * the whole table is rewritten crash-safely (temporary file, fsync,
 * rename).  A row whose id is already present is WR_EINVAL. */
WR_API wr_status wr_sweep_table_add(const char *path, const wr_sweep_row *row);

/* Cases of cases[n] not yet in done[ndone]: their indices into cases go to
 * pending[n], their number to *npending.  A row with a case's id but other
 * tau, Bo or eps (compared exactly) is WR_EDOMAIN: the table belongs to
 * another sweep. */
WR_API wr_status wr_sweep_pending(const wr_sweep_case *cases, size_t n,
                                  const wr_sweep_row *done, size_t ndone,
                                  size_t *pending, size_t *npending);

typedef struct wr_phase_point {
    double tau;
    double bo_c;           /* sqrt(bo_lo bo_hi), or NaN if not bracketed */
    double bo_lo, bo_hi;   /* cases around the split (NaN if none)       */
    size_t n_cases;        /* classified cases used at this tau           */
    size_t n_misclassified;/* cases on the wrong side of the split        */
    int bracketed;         /* 1 if both classes occur                     */
    size_t n_unconverged;  /* classified but unconverged cases left out
                              (0 with WR_PHASE_INCLUDE_UNCONVERGED)       */
} wr_phase_point;

/* Flag of wr_phase_boundary: use unconverged cases too. */
#define WR_PHASE_INCLUDE_UNCONVERGED 1u

/* Phase boundary per distinct tau of rows[n] (taus in increasing order);
 * up to cap points to out, *npts the total.  flags: 0 or
 * WR_PHASE_INCLUDE_UNCONVERGED. */
WR_API wr_status wr_phase_boundary(const wr_sweep_row *rows, size_t n,
                                   unsigned flags, wr_phase_point *out,
                                   size_t cap, size_t *npts);

/* Adaptive refinement of a sweep (bisection of each boundary in log Bo).
 * For each taus[i], from the classified rows[n] (flags as for
 * wr_phase_boundary): if the boundary is bracketed with bo_hi / bo_lo >
 * factor, the next case is Bo = sqrt(bo_lo bo_hi); if every case is
 * defect-rich (defect-free), the next is the smallest Bo / extend (the
 * largest Bo * extend), an extension; no classified case: none.  If the
 * table already holds the bisection point (an unconverged or failed case,
 * relative difference below 1e-12), the geometric mean of its lower half,
 * else of its upper half, is proposed; when those are held too, or an
 * extension point is, that tau is stuck (nothing proposed).  The
 * proposal for taus[i] gets the id first_id + j ntau + i, where j counts the
 * rows with id >= first_id at that tau (its earlier refinement cases), so
 * that the ids do not depend on how a sweep was interrupted; eps as in
 * wr_sweep_grid (exactly one of sqrt_bo_eps > 0 and eps > 0).  Up to cap
 * cases go to out (in the order of taus), *nout receives their number (at
 * most ntau).
 * factor > 1, extend > 1 (finite). */
WR_API wr_status wr_phase_refine(const wr_sweep_row *rows, size_t n,
                                 unsigned flags, const double *taus,
                                 size_t ntau, double factor, double extend,
                                 double sqrt_bo_eps, double eps,
                                 size_t first_id, wr_sweep_case *out,
                                 size_t cap, size_t *nout);

typedef struct wr_phase_fit {
    double exponent, exponent_stderr;       /* b and its standard error  */
    double log_prefactor, log_prefactor_stderr; /* log A (natural log)   */
    double cov;            /* covariance of (log A, b)                    */
    double sumsq;          /* residual sum of squares                     */
    size_t npoints;        /* points used (bracketed, tau > 2)            */
} wr_phase_fit;

/* Fit log Bo_c = log A + b log(tau - 2) over the usable points of pts[n]. */
WR_API wr_status wr_phase_fit_power_law(const wr_phase_point *pts, size_t n,
                                        wr_phase_fit *fit);

/* Write phase.json: {"points": [{tau, bo_c, bo_lo, bo_hi, n_cases,
 * n_misclassified, bracketed, n_unconverged}...], "fit": {exponent, exponent_stderr,
 * log_prefactor, log_prefactor_stderr, npoints} or null if fit == NULL,
 * "paper_exponent": -3.4, "paper_exponent_err": 0.3,
 * "theory_exponent": -4}.  Non-finite numbers are written as null.
 * Crash-safe. */
WR_API wr_status wr_phase_write_json(const char *path,
                                     const wr_phase_point *pts, size_t n,
                                     const wr_phase_fit *fit);

#ifdef __cplusplus
}
#endif
#endif
