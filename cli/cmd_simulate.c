/* fss simulate: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_simulate(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss simulate: not yet implemented in this build\n");
    return 2;
}
