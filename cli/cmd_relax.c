/* `wrinkle relax`: placeholder until the module lands; fails clearly. */
#include "cli.h"

int cmd_relax(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    cli_error("relax: not available in this build yet");
    return CLI_EXIT_FAIL;
}
