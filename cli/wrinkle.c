/* `wrinkle`: command-line front end of libwrinkle.  Dispatches to one
 * subcommand per file (cmd_<name>.c). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const struct {
    const char *name;
    int (*run)(int, char **);
    const char *summary;
} commands[] = {
    {"tft", cmd_tft, "tension-field-theory fields and the paper's predictions"},
    {"gl", cmd_gl, "minimise the Ginzburg-Landau energy of a wrinkle amplitude"},
    {"relax", cmd_relax, "relax a Foppl-von Karman sheet to a wrinkle pattern"},
    {"analyze", cmd_analyze, "measure wrinkle number, defects, modulation length"},
    {"analyze-image", cmd_analyze_image, "analyse a photograph (PGM) of a sheet"},
    {"sweep", cmd_sweep, "phase-diagram sweep over (tau, Bo)"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: wrinkle COMMAND [OPTIONS]\n\n"
               "libwrinkle %s: energetics of wrinkle patterns in thin sheets\n\n"
               "commands:\n", wr_version());
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-14s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n  wrinkle COMMAND --help   options of a command\n"
               "  wrinkle --version        print the version\n\n"
               "Options are GNU long options: --opt VALUE or --opt=VALUE, an\n"
               "unambiguous prefix for the whole name (--max-st for --max-steps),\n"
               "-- before a positional argument that starts with --.  Output\n"
               "paths (--out) are checked before any work.\n");
}

/* OpenMP threads wait passively at barriers unless the environment says
 * otherwise: on a shared machine a spinning barrier takes the core from the
 * other work and two threads end up slower than one (docs/bench.md,
 * "Threads under load").  libgomp reads OMP_WAIT_POLICY when it is
 * loaded, before main, so the tool sets it and executes itself once more. */
static void passive_openmp(char **argv)
{
    if (getenv("OMP_WAIT_POLICY") || getenv("WRINKLE_NO_REEXEC"))
        return;
    if (setenv("OMP_WAIT_POLICY", "PASSIVE", 0) != 0 ||
        setenv("WRINKLE_NO_REEXEC", "1", 0) != 0)
        return;
    execv("/proc/self/exe", argv); /* returns only on failure: go on */
}

int main(int argc, char **argv)
{
    passive_openmp(argv);
    if (argc < 2) {
        cli_error("missing command (see wrinkle --help)");
        return CLI_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        !strcmp(argv[1], "help")) {
        usage(stdout);
        return CLI_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("wrinkle %s\n", wr_version());
        return CLI_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    cli_error("unknown command '%s' (see wrinkle --help)", argv[1]);
    return CLI_EXIT_USAGE;
}
