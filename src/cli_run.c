/* levitator run — placeholder until the simulation core lands (issue 2). */
#include "cli.h"
#include <stdio.h>
int lev_cli_run(int argc, char **argv)
{
    (void)argc; (void)argv;
    fputs("levitator: run: not built yet\n", stderr);
    return LEV_EXIT_RUNTIME;
}
