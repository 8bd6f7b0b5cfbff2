/* Relaxation protocols: paths through the FvK relaxer (relax.h) that look
 * for low-lying metastable states (physics.md Sec. 9.5; docs/relax.md
 * "Protocols").  Which metastable state a relaxation lands in depends on
 * its path; a protocol is a fixed sequence of stages, each a relaxation to
 * the caller's stopping rule (by default wr_relax_run_options_default:
 * force_inf <= 1e-4 and a relative energy change <= 1e-6 over 1000 steps),
 * and keeps the lowest converged state at the target parameters.
 *
 * Protocols (spec "NAME[:PARAMS]", PARAMS a bare number for the first
 * parameter or key=value pairs separated by commas):
 *   seed                   one stage: the relaxer's seeded start (the
 *                          default; identical to wr_relax_create + run).
 *   ramp[:steps=N,start=S] quasi-static loading: N stages (default 4) at
 *                          tau_k with tau_k - 2 geometric from
 *                          (tau_w - 2)(1 + S) (tau_w = wr_tft_threshold,
 *                          2 + 4 sqrt(Bo eps); S default 0.25) to the
 *                          target tau - 2, k = 0..N-1; stage 0 is the seeded
 *                          start at tau_0, each later stage starts from the
 *                          previous relaxed state (velocities reset).  All
 *                          stages use the target's grid.  N = 1 is `seed`
 *                          bit for bit.  Cost: about N relaxations.
 *   anneal[:kicks=K,amp=A,decay=D]
 *                          the seeded relaxation, then K kicks (default 4):
 *                          kick k (1..K) adds to the best state's zeta
 *                          uniform noise in [-a_k, a_k] max|zeta| per node,
 *                          a_k = A D^(k-1) (defaults A = 0.5, D = 0.5),
 *                          seeded by (seed, k), and relaxes; the lowest
 *                          converged state is kept.  Cost: K + 1
 *                          relaxations (kicked ones are usually shorter).
 *   multistart[:starts=K]  K relaxations (default 4) from seeds seed,
 *                          seed + 1, .., seed + K - 1; the lowest converged
 *                          is kept.  Cost: K relaxations.
 *   lowest[:steps=N,kicks=J,start=S,amp=A,decay=D,seeded=E]
 *                          the seeded relaxation at the target (E = 1,
 *                          the default; none with E = 0 or N = 1), ramp
 *                          (default N = 4, S = 0.25), then J kicks
 *                          (default 2, A = 0.5, D = 0.5) of the lower of
 *                          the two as in anneal: quasi-static loading
 *                          found the lowest states at tau 4 and 5 and
 *                          plain seeds at tau 6, 7 and the paper's case
 *                          (docs/low_lying.md), so both are tried and the
 *                          kicks polish the better.  Cost: N + J + 1
 *                          relaxations (N + J with E = 0 or N = 1).  E = 0 is the plan before E
 *                          existed (ramp, then kicks of its end).
 * Every stage is recorded (wr_protocol_stage): name, tau, energy, steps,
 * seconds, stop and whether it converged.
 *
 * Run options (wr_protocol_run): max_steps applies to each stage (a
 * stage's handle counts from 0), max_seconds to the whole call, the
 * monitor sees every step of every stage (a nonzero return stops the
 * protocol with WR_ESTOPPED; a checkpoint written then resumes it),
 * checkpoint_every/checkpoint_path write the current stage's relaxer
 * checkpoint, and the protocol's side files (below) at every stage start.
 * A stage that ends on max_steps is recorded and not kept (the protocol
 * goes on); max_seconds, the monitor or a failure end the protocol with
 * that status.
 *
 * Checkpoint: wr_protocol_checkpoint_write(pr, path) writes the relaxer
 * checkpoint of the current stage to path (a plain relax.h checkpoint,
 * so `wrinkle relax --resume` of a finished protocol works), the best
 * state so far (a relax checkpoint) to path + ".best" when it is not the
 * current handle, and the protocol state to the side file path +
 * ".protocol": a text file "wrinkle-protocol 1" with the spec, target
 * parameters and base seed, the next stage index, the stage records and
 * the best stage's result (doubles as C99 hex floats, exact), ending in
 * a CRC32 line.  The relax checkpoint format (CK_VERSION) is unchanged.
 * wr_protocol_checkpoint_read continues bit-identically.
 *
 * Threads: as relax.h (FFTW planning in create/read; one handle is not
 * reentrant). */
#ifndef WRINKLE_PROTOCOL_H
#define WRINKLE_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#include "relax.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_protocol wr_protocol;

typedef enum wr_protocol_kind {
    WR_PROTOCOL_SEED = 0,
    WR_PROTOCOL_RAMP = 1,
    WR_PROTOCOL_ANNEAL = 2,
    WR_PROTOCOL_MULTISTART = 3,
    WR_PROTOCOL_LOWEST = 4
} wr_protocol_kind;

#define WR_PROTOCOL_COUNT 5

/* Name ("seed", "ramp", "anneal", "multistart", "lowest") and a one-line
 * description with the parameters and their defaults of protocol k; NULL
 * for k >= WR_PROTOCOL_COUNT. */
WR_API const char *wr_protocol_name(int k);
WR_API const char *wr_protocol_doc(int k);

/* Parsed parameters of a protocol spec. */
typedef struct wr_protocol_options {
    wr_protocol_kind kind;
    unsigned steps;  /* ramp, lowest: stages, 1..64             */
    double start;    /* ramp, lowest: tau_0 - 2 = (tau_w - 2)(1 + start) */
    unsigned starts; /* multistart: seeds, 1..1000              */
    unsigned kicks;  /* anneal, lowest: kicks, 0..1000          */
    double amp;      /* anneal, lowest: first kick, (0, 10]     */
    double decay;    /* anneal, lowest: factor per kick, (0, 1] */
    unsigned seeded; /* lowest: 1 (default) the seeded start first, 0 not */
} wr_protocol_options;

/* Parse "NAME[:PARAMS]" into o (defaults for what is not given).  Unknown
 * names, keys, values out of range or malformed numbers are WR_EINVAL with
 * a message naming them (wr_last_error). */
WR_API wr_status wr_protocol_parse(const char *spec, wr_protocol_options *o);

/* The canonical spec of o ("ramp:steps=4,start=0.25"), into buf[cap]
 * (WR_EINVAL if it does not fit; 160 bytes suffice). */
WR_API wr_status wr_protocol_format(const wr_protocol_options *o, char *buf,
                                    size_t cap);

/* One stage's record. */
typedef struct wr_protocol_stage {
    char name[48];     /* "seed 1", "tau 3.41", "kick 2 a=0.25", ...   */
    double tau;        /* tau of the stage                             */
    double energy;     /* final total energy                           */
    uint64_t steps;    /* steps of the stage                           */
    double seconds;    /* wall seconds of the stage (across resumes)   */
    int status;        /* wr_status of its run                         */
    wr_relax_stop stop;
    int converged;     /* status == WR_OK                              */
} wr_protocol_stage;

/* A protocol for sheet p on the grid and options o (the start of every
 * stage: o->seed is the base seed). */
WR_API wr_status wr_protocol_create(const wr_params *p,
                                    const wr_relax_options *o,
                                    const wr_protocol_options *po,
                                    wr_protocol **out);
WR_API void wr_protocol_destroy(wr_protocol *pr);

/* Run the remaining stages.  Returns WR_OK if the kept state converged,
 * WR_EMAXITER if no stage at the target converged (the lowest is kept),
 * else the status that ended it (WR_EMAXTIME, WR_ESTOPPED, WR_ENUMERIC,
 * ...).  res (may be NULL) receives the kept state's result, with steps
 * and seconds summed over all stages (steps_run: of this call). */
WR_API wr_status wr_protocol_run(wr_protocol *pr,
                                 const wr_relax_run_options *ro,
                                 wr_relax_result *res);

/* Stages planned and done; the record of stage k < done. */
WR_API wr_status wr_protocol_progress(const wr_protocol *pr, size_t *planned,
                                      size_t *done);
WR_API wr_status wr_protocol_stage_info(const wr_protocol *pr, size_t k,
                                        wr_protocol_stage *st);
/* The parsed options of pr. */
WR_API wr_status wr_protocol_get_options(const wr_protocol *pr,
                                         wr_protocol_options *po);

/* The relaxer holding the protocol's result: the kept (lowest) state once
 * the protocol is done, else the current stage's handle (NULL before the
 * first stage).  Borrowed: valid until the next call on pr.
 * wr_protocol_take_relaxer hands it to the caller (who destroys it);
 * afterwards pr can only be destroyed. */
WR_API const wr_relax *wr_protocol_relaxer(const wr_protocol *pr);
WR_API wr_status wr_protocol_take_relaxer(wr_protocol *pr, wr_relax **out);

/* Checkpoint of the protocol (see the top of this file). */
WR_API wr_status wr_protocol_checkpoint_write(const wr_protocol *pr,
                                              const char *path);
WR_API wr_status wr_protocol_checkpoint_read(const char *path,
                                             wr_protocol **out);
/* Nonzero if path has a protocol side file (path + ".protocol"). */
WR_API int wr_protocol_checkpoint_exists(const char *path);

#ifdef __cplusplus
}
#endif
#endif
