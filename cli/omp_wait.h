/* Passive OpenMP waiting for the programs around the library: the
 * `wrinkle` tool (cli/wrinkle.c) and the benchmark programs
 * (bench/bench_*.c) call cli_passive_openmp(argv) first thing in main().
 *
 * OpenMP threads then wait passively at barriers unless the environment
 * says otherwise: on a shared machine a spinning barrier takes the core
 * from the other work and two threads end up slower than one
 * (docs/bench.md, "Threads under load").  libgomp reads OMP_WAIT_POLICY
 * when it is loaded, before main, so the program sets it and executes
 * itself once more (/proc/self/exe, same argv).  An OMP_WAIT_POLICY already
 * in the environment wins (OMP_WAIT_POLICY=active measures spinning), and
 * WRINKLE_NO_REEXEC=1 keeps the program from re-executing itself (the
 * policy is then libgomp's default).  Header-only: not part of the
 * library, which never touches the environment. */
#ifndef WRINKLE_CLI_OMP_WAIT_H
#define WRINKLE_CLI_OMP_WAIT_H

#include <stdlib.h>
#include <unistd.h>

static inline void cli_passive_openmp(char **argv)
{
    if (getenv("OMP_WAIT_POLICY") || getenv("WRINKLE_NO_REEXEC"))
        return;
    if (setenv("OMP_WAIT_POLICY", "PASSIVE", 0) != 0 ||
        setenv("WRINKLE_NO_REEXEC", "1", 0) != 0)
        return;
    execv("/proc/self/exe", argv); /* returns only on failure: go on */
}

#endif
