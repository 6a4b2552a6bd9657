/* levitator — subcommands of the command-line program (src/main.c dispatches).
 * Each returns the process exit status: 0 ok, 1 runtime failure, 2 bad usage
 * or bad scene. */
#ifndef LEV_CLI_H
#define LEV_CLI_H

#define LEV_EXIT_OK      0
#define LEV_EXIT_RUNTIME 1
#define LEV_EXIT_USAGE   2

#include <stddef.h>

#include "levitator/model.h"

int lev_cli_run(int argc, char **argv);       /* levitator run SCENE ...      (src/cli_run.c) */
int lev_cli_analyze(int argc, char **argv);   /* levitator analyze SCENE ...  (src/cli_analyze.c) */
int lev_cli_identify(int argc, char **argv);  /* levitator identify [CSV] ... (src/cli_identify.c) */
int lev_cli_plot(int argc, char **argv);      /* levitator plot CSV... --out  (src/cli_plot.c) */

int lev_cli_imgdiff(int argc, char **argv);   /* levitator imgdiff A B ...    (src/cli_imgdiff.c) */

#endif
