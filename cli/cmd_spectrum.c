/* fss spectrum: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_spectrum(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss spectrum: not yet implemented in this build\n");
    return 2;
}
