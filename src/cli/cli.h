/* levitator — subcommands of the command-line program (src/cli/main.c dispatches).
 * Each returns the process exit status: 0 ok, 1 runtime failure, 2 bad usage
 * or bad scene. */
#ifndef LEV_CLI_H
#define LEV_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "levitator/model.h"
#include "run/run_verdict.h"   /* LEV_EXIT_* */

int lev_cli_run(int argc, char **argv);       /* levitator run SCENE ...      (src/cli/cli_run.c) */
int lev_cli_analyze(int argc, char **argv);   /* levitator analyze SCENE ...  (src/cli/cli_analyze.c) */
int lev_cli_identify(int argc, char **argv);  /* levitator identify [CSV] ... (src/cli/cli_identify.c) */
int lev_cli_plot(int argc, char **argv);      /* levitator plot CSV... --out  (src/cli/cli_plot.c) */

int lev_cli_imgdiff(int argc, char **argv);   /* levitator imgdiff A B ...    (src/cli/cli_imgdiff.c) */
int lev_cli_report(int argc, char **argv);    /* levitator report DIR ...     (src/cli/cli_report.c) */
int lev_cli_test(int argc, char **argv);      /* levitator test SCENE...      (src/cli/cli_test.c) */
int lev_cli_sweep(int argc, char **argv);     /* levitator sweep SWEEP.yaml   (src/cli/cli_sweep.c) */
int lev_cli_keys(int argc, char **argv);      /* levitator keys               (src/cli/cli_keys.c) */
int lev_cli_fmu(int argc, char **argv);       /* levitator fmu SCENE -o FMU   (src/cli/cli_fmu.c) */
int lev_cli_fit(int argc, char **argv);       /* levitator fit SCENE --log .. (src/cli/cli_fit.c) */

/* The commands of the program, their synopses and entry points (one table:
 * src/cli/cli_usage.c), ended by a row of NULLs. */
typedef struct LevCliCommand {
    const char *name;
    int (*main)(int argc, char **argv);
    const char *synopsis;   /* after "levitator NAME "; '\n' starts a continuation line */
    const char *details;    /* printed after the synopsis by the command's --help, or NULL */
} LevCliCommand;

extern const LevCliCommand lev_cli_commands[];
const LevCliCommand *lev_cli_find(const char *name);

/* Print the usage of command `name` ("usage: levitator NAME ..."), or of
 * every command and the exit statuses when name is NULL. */
void lev_cli_usage(FILE *f, const char *name);

/* "levitator NAME: <message>" and NAME's usage on stderr; returns LEV_EXIT_USAGE. */
int lev_cli_usage_error(const char *name, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
