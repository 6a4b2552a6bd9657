/* The one usage text of the program: each command's synopsis is written here
 * once, and both `levitator --help` and `levitator CMD --help` print it. */
#include "cli/cli.h"

#include <stdio.h>
#include <string.h>

/* Synopsis lines after "levitator NAME "; '\n' starts a continuation line,
 * indented under the first option.  `details` follow the synopsis in the
 * command's own --help only. */
const LevCliCommand lev_cli_commands[] = {
    {"run", lev_cli_run,
     "SCENE [--csv FILE|-] [--events FILE] [--video FILE.mp4] [--frames DIR]\n"
     "[--snapshot T=FILE.png]... [--set KEY=VALUE]... [--quiet]\n"
     "[--model nonlinear|linear|paper-linear|paper-deviation]\n[--gl osmesa|egl|auto]",
     NULL},
    {"analyze", lev_cli_analyze,
     "SCENE [--json] [--paper] [--bode FILE.png] [--rlocus FILE.png]\n"
     "[--set KEY=VALUE]...",
     NULL},
    {"identify", lev_cli_identify,
     "[FILE.csv] [--json] [--plot FILE.png] [--spinup FILE.png]\n"
     "[--tm S] [--resistance OHM] [--inductance H] [--intercept]",
     "--intercept: take k and b from the fits with an intercept (as the paper did)\n"
     "FILE.csv: header voltage,current,speed,back_emf (V, A, rad/s, V); default "
     LEV_DATA_DIR "/paper_motor.csv\n"},
    {"plot", lev_cli_plot, "CSV... --out FILE.png|.pdf|.svg [--columns a,b,...] [--labels a,b,...]\n[--title TEXT]", NULL},
    {"imgdiff", lev_cli_imgdiff, "A.png B.png [--min-psnr DB] [--diff OUT.png]", NULL},
    {NULL, NULL, NULL, NULL},
};

const LevCliCommand *lev_cli_find(const char *name)
{
    for (const LevCliCommand *c = lev_cli_commands; c->name; c++)
        if (!strcmp(c->name, name))
            return c;
    return NULL;
}

/* "PREFIXlevitator NAME " then the synopsis, continuation lines aligned. */
static void synopsis(FILE *f, const char *prefix, const LevCliCommand *c)
{
    int indent = (int)(strlen(prefix) + strlen("levitator ") + strlen(c->name) + 1);
    fprintf(f, "%slevitator %s ", prefix, c->name);
    for (const char *s = c->synopsis; *s; s++) {
        fputc(*s, f);
        if (*s == '\n')
            fprintf(f, "%*s", indent, "");
    }
    fputc('\n', f);
}

void lev_cli_usage(FILE *f, const char *name)
{
    if (name) {
        const LevCliCommand *c = lev_cli_find(name);
        if (!c)
            return;
        synopsis(f, "usage: ", c);
        if (c->details)
            fputs(c->details, f);
        return;
    }
    for (const LevCliCommand *c = lev_cli_commands; c->name; c++)
        synopsis(f, c == lev_cli_commands ? "usage: " : "       ", c);
    fputs("       levitator --help | --version\n"
          "\n"
          "Simulates a pneumatic levitator (DC motor, fan, 2 g sphere in a tube) in 3D.\n"
          "Exit status: 0 success, 1 runtime failure, 2 bad usage or bad scene,\n"
          "128 + signal when run is interrupted (SIGINT 130, SIGTERM 143).\n", f);
}
