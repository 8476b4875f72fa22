/* fss step: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_step(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss step: not yet implemented in this build\n");
    return 2;
}
