/* `wrinkle gl`: placeholder until the module lands; fails clearly. */
#include "cli.h"

int cmd_gl(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    cli_error("gl: not available in this build yet");
    return CLI_EXIT_FAIL;
}
