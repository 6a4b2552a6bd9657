/* levitator — command-line entry point: dispatches to the subcommands. */
#include "cli.h"
#include "levitator/version.h"

#include <stdio.h>
#include <string.h>

static const char USAGE[] =
    "usage: levitator run SCENE [--csv FILE|-] [--events FILE] [--video FILE.mp4] [--frames DIR]\n"
    "                           [--snapshot T=FILE.png]... [--set KEY=VALUE]... [--quiet]\n"
    "                           [--model nonlinear|linear|paper-linear] [--gl osmesa|egl|auto]\n"
    "       levitator analyze SCENE [--json] [--paper] [--bode FILE.png] [--rlocus FILE.png]\n"
    "                               [--set KEY=VALUE]...\n"
    "       levitator identify [FILE.csv] [--json] [--plot FILE.png] [--spinup FILE.png]\n"
    "                          [--tm S] [--resistance OHM] [--inductance H] [--intercept]\n"
    "       levitator plot CSV... --out FILE.png [--labels a,b,...] [--title TEXT]\n"
    "       levitator imgdiff A.png B.png [--min-psnr DB] [--diff OUT.png]\n"
    "       levitator report DIR [--out FILE.html]\n"
    "       levitator --help | --version\n"
    "\n"
    "Simulates a pneumatic levitator (DC motor, fan, 2 g sphere in a tube) in 3D.\n"
    "Exit status: 0 success, 1 runtime failure, 2 bad usage or bad scene,\n"
    "128 + signal when run is interrupted (SIGINT 130, SIGTERM 143).\n";

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(USAGE, stderr);
        return LEV_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        fputs(USAGE, stdout);
        return LEV_EXIT_OK;
    }
    if (!strcmp(cmd, "--version")) {
        printf("levitator %s\n", LEV_VERSION);
        return LEV_EXIT_OK;
    }
    if (!strcmp(cmd, "run"))
        return lev_cli_run(argc - 1, argv + 1);
    if (!strcmp(cmd, "analyze"))
        return lev_cli_analyze(argc - 1, argv + 1);
    if (!strcmp(cmd, "identify"))
        return lev_cli_identify(argc - 1, argv + 1);
    if (!strcmp(cmd, "plot"))
        return lev_cli_plot(argc - 1, argv + 1);
    if (!strcmp(cmd, "imgdiff"))
        return lev_cli_imgdiff(argc - 1, argv + 1);
    if (!strcmp(cmd, "report"))
        return lev_cli_report(argc - 1, argv + 1);
    fprintf(stderr, "levitator: unknown command '%s'\n%s", cmd, USAGE);
    return LEV_EXIT_USAGE;
}
