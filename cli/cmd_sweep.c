/* `wrinkle sweep`: placeholder until the module lands; fails clearly. */
#include "cli.h"

int cmd_sweep(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    cli_error("sweep: not available in this build yet");
    return CLI_EXIT_FAIL;
}
