/* `wrinkle sweep`: the phase-diagram sweep run serially (one "rank"); the
 * driver is cli/sweep_main.c, the MPI variant mpi/wrinkle_sweep_mpi.c. */
#include "sweep_main.h"

static int no_bcast(void *ctx, void *buf, size_t bytes)
{
    (void)ctx;
    (void)buf;
    (void)bytes;
    return 0;
}

static int no_send(void *ctx, const wr_sweep_row *row)
{
    (void)ctx;
    (void)row;
    return -1;
}

static int no_recv(void *ctx, wr_sweep_row *row, int block)
{
    (void)ctx;
    (void)row;
    (void)block;
    return -1;
}

int cmd_sweep(int argc, char **argv)
{
    sweep_comm serial = {0, 1, NULL, no_bcast, no_send, no_recv};
    return sweep_main(argc, argv, &serial);
}
