/* The `wrinkle sweep` driver shared by the serial tool (cmd_sweep.c) and
 * the MPI driver (mpi/wrinkle_sweep_mpi.c): option parsing, resume, the
 * distribution of pending cases over ranks (case k of the pending list to
 * rank k mod size), the table written by rank 0 as each case finishes, and
 * the phase boundary + fit at the end (sweep.h).  The transport is
 * abstract so that the tool itself never needs MPI. */
#ifndef WRINKLE_CLI_SWEEP_MAIN_H
#define WRINKLE_CLI_SWEEP_MAIN_H

#include "cli.h"

typedef struct sweep_comm {
    int rank, size;
    void *ctx;
    /* rank 0 -> all: broadcast bytes (no-op for one rank) */
    int (*bcast)(void *ctx, void *buf, size_t bytes);
    /* worker -> rank 0: a finished row */
    int (*send_row)(void *ctx, const wr_sweep_row *row);
    /* rank 0: receive a row; block = 0 returns 0 at once if none waits;
     * returns 1 if a row was received, 0 if none, -1 on error */
    int (*recv_row)(void *ctx, wr_sweep_row *row, int block);
} sweep_comm;

/* Run the sweep subcommand (argv[0] is the command name) over comm; returns
 * the exit code (the same on every rank). */
int sweep_main(int argc, char **argv, const sweep_comm *comm);

#endif
