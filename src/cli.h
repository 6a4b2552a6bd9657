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

/* Load SCENE with --set overrides into *m (the caller frees it with
 * lev_model_free).  Returns 0, or -1 with the loader's message in err. */
int lev_cli_load_scene(const char *path, const char *const *sets, int n_sets, LevModel *m,
                       char *err, size_t err_size);
int lev_cli_imgdiff(int argc, char **argv);   /* levitator imgdiff A B ...    (src/cli_imgdiff.c) */
int lev_cli_report(int argc, char **argv);    /* levitator report DIR ...     (src/cli_report.c) */

#endif
