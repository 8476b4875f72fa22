/* fss report: not implemented yet (placeholder until its issue lands). */
#include "cli.h"

int cmd_report(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "fss report: not yet implemented in this build\n");
    return 2;
}
