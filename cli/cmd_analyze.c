/* `wrinkle analyze`: placeholder until the module lands; fails clearly. */
#include "cli.h"

int cmd_analyze(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    cli_error("analyze: not available in this build yet");
    return CLI_EXIT_FAIL;
}
