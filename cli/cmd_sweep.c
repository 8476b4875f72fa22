/* fss sweep: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_sweep(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss sweep: not yet implemented in this build\n");
    return 2;
}
