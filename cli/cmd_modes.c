/* fss modes: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_modes(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss modes: not yet implemented in this build\n");
    return 2;
}
