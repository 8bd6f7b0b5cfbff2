/* Private layout of a relaxation protocol (include/wrinkle/protocol.h),
 * shared by relax_protocol.c (specs, plan, accessors),
 * relax_protocol_checkpoint.c (side files) and relax_protocol_run.c
 * (stages), in this order from the bottom.  Not installed. */
#ifndef WRINKLE_RELAX_PROTOCOL_INTERNAL_H
#define WRINKLE_RELAX_PROTOCOL_INTERNAL_H

#include "internal.h"
#include "wrinkle/protocol.h"

/* How a stage gets its start: a seeded handle (at tau), the previous
 * stage's state carried to tau, or the best state plus a kick. */
typedef enum { WR_PST_START, WR_PST_RETARGET, WR_PST_KICK } wr_pstage_kind;

typedef struct wr_pstage {
    wr_pstage_kind kind;
    double tau;
    uint64_t seed; /* START: the handle's seed; KICK: the noise's */
    unsigned kick; /* KICK: 1-based index */
    double amp;    /* KICK: noise amplitude relative to max |zeta| */
    int target;    /* at the target tau: a candidate for the kept state */
} wr_pstage;

struct wr_protocol {
    wr_params p;           /* target parameters                         */
    wr_relax_options o;    /* options of every stage's handle           */
    wr_protocol_options po;
    double r_fine;         /* the target's resolved r_fine (ramp)       */
    wr_pstage *plan;
    size_t nplan;
    wr_protocol_stage *rec; /* [nplan] records, done of them filled     */
    size_t done;
    int started;           /* cur is stage `done`, begun                */
    double stage_seconds;  /* seconds of stage `done` in earlier calls  */
    wr_relax *cur, *best, *prev;
    long best_stage;       /* -1: none                                  */
    wr_relax_result best_res;
    int taken;             /* the result handle was handed out          */
};

/* Build the plan of pr->po for pr->p, pr->o (allocates plan and rec). */
wr_status wr_protocol_make_plan(wr_protocol *pr);
/* pr->r_fine from pr->o.r_fine (0: resolved as wr_relax_create does). */
void wr_protocol_resolve_r_fine(wr_protocol *pr);

#endif
