/* `wrinkle analyze-image`: placeholder until the module lands; fails clearly. */
#include "cli.h"

int cmd_analyze_image(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    cli_error("analyze-image: not available in this build yet");
    return CLI_EXIT_FAIL;
}
