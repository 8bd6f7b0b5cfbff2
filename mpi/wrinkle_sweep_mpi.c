/* wrinkle-sweep-mpi: `wrinkle sweep` with the cases distributed over MPI
 * ranks (mpirun -n N bin/wrinkle-sweep-mpi --taus ... --out DIR).  The
 * driver is cli/sweep_main.c (same options, same table); here only the
 * transport: rank 0 broadcasts the pending cases, case k of them runs on
 * rank k mod N, workers send each finished row to rank 0, which writes the
 * table.  Built only where mpicc exists (the library never needs MPI).
 * With N ranks on N cores set OMP_NUM_THREADS=1. */
#include <mpi.h>

#include "sweep_main.h"

#define ROW_TAG 17

static int mpi_bcast(void *ctx, void *buf, size_t bytes)
{
    (void)ctx;
    if (bytes == 0)
        return 0;
    return MPI_Bcast(buf, (int)bytes, MPI_BYTE, 0, MPI_COMM_WORLD) == MPI_SUCCESS
               ? 0 : -1;
}

static int mpi_send(void *ctx, const wr_sweep_row *row)
{
    (void)ctx;
    return MPI_Send(row, (int)sizeof *row, MPI_BYTE, 0, ROW_TAG,
                    MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

static int mpi_recv(void *ctx, wr_sweep_row *row, int block)
{
    (void)ctx;
    if (!block) {
        int flag = 0;
        if (MPI_Iprobe(MPI_ANY_SOURCE, ROW_TAG, MPI_COMM_WORLD, &flag,
                       MPI_STATUS_IGNORE) != MPI_SUCCESS)
            return -1;
        if (!flag)
            return 0;
    }
    return MPI_Recv(row, (int)sizeof *row, MPI_BYTE, MPI_ANY_SOURCE, ROW_TAG,
                    MPI_COMM_WORLD, MPI_STATUS_IGNORE) == MPI_SUCCESS ? 1 : -1;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    sweep_comm cm = {rank, size, NULL, mpi_bcast, mpi_send, mpi_recv};
    int rc = sweep_main(argc, argv, &cm);
    MPI_Finalize();
    return rc;
}
