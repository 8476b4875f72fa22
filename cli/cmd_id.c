/* fss id: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_id(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss id: not yet implemented in this build\n");
    return 2;
}
