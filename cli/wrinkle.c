/* `wrinkle`: command-line front end of libwrinkle.  Dispatches to one
 * subcommand per file (cmd_<name>.c). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "omp_wait.h"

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
    {"render", cmd_render, "draw a synthetic photograph (PGM) of a relaxed sheet"},
    {"sweep", cmd_sweep, "phase-diagram sweep over (tau, Bo)"},
    {"plot", cmd_plot, "draw the figure of a relax output directory (Python)"},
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

int main(int argc, char **argv)
{
    cli_passive_openmp(argv); /* omp_wait.h */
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
