/* levitator — command-line entry point: dispatches to the subcommands of
 * lev_cli_commands (src/cli/cli_usage.c). */
#include "cli/cli.h"
#include "levitator/version.h"
#include "core/core_gsl.h"

#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    lev_gsl_quiet();   /* GSL reports a status instead of abort() (core/core_gsl.h) */
    if (argc < 2) {
        lev_cli_usage(stderr, NULL);
        return LEV_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        lev_cli_usage(stdout, NULL);
        return LEV_EXIT_OK;
    }
    if (!strcmp(cmd, "--version")) {
        printf("levitator %s\n", LEV_VERSION);
        return LEV_EXIT_OK;
    }
    const LevCliCommand *c = lev_cli_find(cmd);
    if (c)
        return c->main(argc - 1, argv + 1);
    fprintf(stderr, "levitator: unknown command '%s'\n", cmd);
    lev_cli_usage(stderr, NULL);
    return LEV_EXIT_USAGE;
}
