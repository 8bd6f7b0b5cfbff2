/* A case: one sheet relaxed and measured in one call (docs/relax.md "One
 * case in one call").  The recipe that `wrinkle relax`, `wrinkle sweep`
 * (and its MPI driver), Python (wrinkle.case) and `make demo` share:
 *
 *   1. the grid: relax.nr and relax.ntheta as given, or where 0 the
 *      automatic grid wr_relax_resolution (ntheta the smallest 2^a 3^b >=
 *      max(64, 4 m_bar(L)), radial spacing <= min(lambda_bar/8, 0.02) over
 *      [1, 1.25 L], geometric beyond; docs/relax.md);
 *   2. the start: with levels L > 1, relaxations on the grids coarser by
 *      2^(L-1), .., 2 in each direction (wr_relax_resolution_level; levels
 *      below the relaxer's smallest grid are skipped), each carried to the
 *      next (wr_relax_create_from: spectral in theta, cubic in r); levels
 *      WR_CASE_LEVELS_AUTO (0, the default): a relaxation on the automatic
 *      grid carried to the grid when the grid is at least twice the
 *      automatic one in each direction (wr_case_auto_start), none
 *      otherwise; or the protocol's path (protocol.h) when protocol is
 *      given;
 *   3. the relaxation to the stopping rule of run (relax.h: by default
 *      force_inf <= 1e-4 and a relative energy change <= 1e-6 over the
 *      last 1000 steps);
 *   4. the measures of the relaxed zeta by the pattern analysis with the
 *      sheet's flat floor (wr_analysis_params_for_sheet, analysis.h): ring
 *      amplitudes, wrinkled flags and dominant modes, the extent
 *      (wr_analysis_extent: L_measured, NaN for a flat sheet, and L_fit),
 *      the TFT extents L_tft (wr_tft_extent) and L_residual
 *      (wr_tft_extent_residual), zeta_max;
 *   5. the class, by the one summary rule: wr_analysis_summarize over the
 *      rings r <= L_measured (at least 2); no wrinkled ring (L_measured
 *      NaN): class flat, no defects.
 *
 * Steps and seconds of the result count every level and stage.  Threads
 * and FFTW planning: as relax.h (wr_case_run creates handles). */
#ifndef WRINKLE_CASE_H
#define WRINKLE_CASE_H

#include <stddef.h>

#include "analysis.h"
#include "params.h"
#include "protocol.h"
#include "relax.h"

#ifdef __cplusplus
extern "C" {
#endif

/* levels = 0: start on the automatic grid when the grid is at least twice
 * it in each direction (wr_case_auto_start). */
#define WR_CASE_LEVELS_AUTO 0u

/* Called after each coarse level (levels > 1, or the automatic start) with
 * the level's options (its grid) and result, and run.user.  The monitor
 * (run.monitor) sees every grid's steps, each grid counting from 0. */
typedef void (*wr_case_level_fn)(const wr_relax_options *level,
                                 const wr_relax_result *res, void *user);

/* A run.  Fill with wr_case_default(), then set what differs. */
typedef struct wr_case {
    wr_params params;          /* the sheet (finite r_out)                  */
    wr_relax_options relax;    /* grid (nr, ntheta: 0 = automatic), seed,
                                  zeta_noise, bending, integrator, ...      */
    wr_relax_run_options run;  /* stopping rule (ftol, etol, require_both,
                                  max_steps, max_seconds), monitor, periodic
                                  checkpoints                               */
    const char *protocol;      /* NULL: the seeded run; else a protocol spec
                                  "NAME[:PARAMS]" (protocol.h); "seed" is
                                  the seeded run through the protocol      */
    unsigned levels;           /* coarse-to-fine levels, 1..6 (1: none; not
                                  with a protocol), or WR_CASE_LEVELS_AUTO
                                  (0, the default: wr_case_auto_start; 1
                                  with a protocol)                          */
    const char *checkpoint;    /* NULL, or where the final state is written
                                  when the run ends on its rule, a limit or
                                  the monitor: a relax checkpoint (and with
                                  a protocol its side files; without one,
                                  stale side files there are removed)       */
    wr_case_level_fn level_done; /* NULL or see above                       */
} wr_case;

/* Defaults: wr_params_default with r_out = 10 (the relaxer needs a finite
 * sheet; as `wrinkle relax --rout`), wr_relax_options_default with nr =
 * ntheta = 0 (the automatic grid), wr_relax_run_options_default, no
 * protocol, levels = WR_CASE_LEVELS_AUTO, no checkpoint, no level
 * callback. */
WR_API wr_status wr_case_default(wr_case *c);

/* WR_OK, or WR_EINVAL / WR_EDOMAIN with a message naming what is wrong:
 * parameters (wr_params_validate), an infinite r_out, levels above 6,
 * a protocol spec that does not parse, a protocol with levels > 1.
 * (The relaxer's own options are checked where they are used, by
 * wr_relax_create and wr_relax_run, with their messages.) */
WR_API wr_status wr_case_validate(const wr_case *c);

/* The outcome of a case. */
typedef struct wr_case_result {
    wr_status status;        /* of the relaxation: WR_OK (converged by the
                                rule), WR_EMAXITER, WR_EMAXTIME,
                                WR_ESTOPPED, a fault (WR_ENUMERIC, ...), or
                                the setup failure if nothing ran          */
    int relaxed;             /* nonzero: a relaxation ran; relax, params,
                                options, nr, ntheta and stages are its    */
    wr_relax_result relax;   /* stop, steps (all levels and stages),
                                seconds, energy breakdown, force_inf,
                                energy_change, dt, preconditioner         */
    wr_params params;        /* the sheet                                 */
    wr_relax_options options; /* of the relaxed grid, resolved
                                 (wr_relax_params)                        */
    size_t nr, ntheta;       /* the relaxed grid                          */
    char protocol[160];      /* canonical spec; "seed" for the seeded run */
    size_t n_stages;         /* stage records (the seeded run: one)       */
    wr_protocol_stage *stages;
    wr_warnings warnings;    /* plausibility of the parameters            */
    int measured;            /* nonzero: the measures below are the relaxed
                                state's (not after WR_ENUMERIC, whose
                                state is not finite)                      */
    double L_measured;       /* wr_analysis_extent (NaN: flat)            */
    double L_fit;            /* slaved-shape fit (NaN: none)              */
    double L_tft, L_residual; /* TFT extents (NaN if there is none)       */
    double zeta_max;         /* max |zeta|                                */
    wr_pattern_class pattern; /* class by the summary rule                */
    size_t n_summary;        /* rings summarised (r <= L_measured, at least
                                2; 0 for a flat sheet)                    */
    wr_analysis_summary summary; /* over those rings (flat: n_defects 0,
                                    m_* and defects_per_wrinkle NaN)      */
    double *r, *amp, *m;     /* per ring [nr]: radius, rms amplitude of the
                                high-passed ring, dominant mode (m_dom;
                                NaN on flat rings)                        */
    unsigned char *wrinkled; /* per ring [nr]: 1 if wrinkled              */
    unsigned levels;         /* grids relaxed, coarse ones included (1: the
                                relaxed grid alone; a protocol: 1)        */
} wr_case_result;

/* The start grid of WR_CASE_LEVELS_AUTO for the sheet p on the grid nr x
 * ntheta: the automatic grid nr0 x nt0 (wr_relax_resolution with o's
 * r_fine and fine_fraction) when nr - 1 >= 2 (nr0 - 1) and ntheta >= 2
 * nt0, else *nr_start = *ntheta_start = 0 (no coarse start).  In the
 * case: no periodic checkpoints on the start grid; max_seconds is the
 * case's (the grid's run gets what the start left), max_steps each grid's
 * (as each protocol stage's); a start that ends on max_seconds or the
 * monitor is carried to the grid and not run further (the case's
 * checkpoint and measures are the grid's, its energy the start's).  The paper's
 * case (automatic grid 251 x 729) starts there at 501 x 1458 and 1004 x
 * 2916, not at 500 x 1458.  One jump, not a chain of halvings: each
 * coarse level needs its own 1000-step energy window, and from the
 * relaxed automatic grid the 4x grid converges within about that window
 * (docs/scaling.md). */
WR_API wr_status wr_case_auto_start(const wr_params *p,
                                    const wr_relax_options *o, size_t nr,
                                    size_t ntheta, size_t *nr_start,
                                    size_t *ntheta_start);

/* Run case c (see the top of this file) into res (zeroed first; free it
 * with wr_case_result_free).  out (may be NULL) receives the relaxed
 * sheet's handle (the caller destroys it; NULL if none).  Returns WR_OK
 * if the relaxation converged by the rule and the measures succeeded;
 * else res->status's value (WR_EMAXITER, WR_EMAXTIME, WR_ESTOPPED: res
 * is filled, measured and checkpointed; a fault such as WR_ENUMERIC:
 * filled, not checkpointed), or the failure of setup (res->relaxed 0), of
 * the final checkpoint or of the measures (message: wr_last_error). */
WR_API wr_status wr_case_run(const wr_case *c, wr_case_result *res,
                             wr_relax **out);

/* The steps 2-5 for an existing handle (a checkpoint read, a state
 * carried to another grid): relax rx (first on its coarser levels if
 * c->levels > 1; the sheet, grid and seed are rx's; WR_CASE_LEVELS_AUTO
 * is 1 here, since rx's state is the start) or run the protocol pr
 * (c->levels must be 0 or 1) to c->run's rule, write c->checkpoint, measure
 * into res.  Give exactly one of rx and pr; the call takes it over (it is
 * destroyed, or its relaxer handed to *out).  c->params, c->relax and
 * c->protocol are not used.  Returns as wr_case_run. */
WR_API wr_status wr_case_continue(const wr_case *c, wr_relax *rx,
                                  wr_protocol *pr, wr_case_result *res,
                                  wr_relax **out);

/* The steps 4-5 and the record for a relaxation run by the caller: res
 * (zeroed first) receives
 * run_status, *run, the stage records (of pr if given, else one "seed S"
 * stage) and the measures of pr's relaxer (wr_protocol_relaxer) or rx.
 * Exactly what wr_case_run records. */
WR_API wr_status wr_case_measure(const wr_relax *rx, const wr_protocol *pr,
                                 wr_status run_status,
                                 const wr_relax_result *run,
                                 wr_case_result *res);

/* Free res's arrays (res itself is the caller's); res may be NULL. */
WR_API void wr_case_result_free(wr_case_result *res);

/* (sizeof of wr_case and wr_case_result for bindings: wr_struct_size,
 * options.h.) */

#ifdef __cplusplus
}
#endif
#endif
