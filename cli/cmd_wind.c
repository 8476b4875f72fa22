/* fss wind: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_wind(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss wind: not yet implemented in this build\n");
    return 2;
}
