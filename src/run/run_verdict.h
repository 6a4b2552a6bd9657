/* levitator — the program's exit statuses and the verdict of a run, defined
 * once (the CLI, the job, the batch pool and the report use these;
 * docs/design.md, "Interface contract").  A run's verdict follows from its
 * exit status: 0 pass, 3 fail (an expectation failed), anything else error. */
#ifndef LEV_RUN_VERDICT_H
#define LEV_RUN_VERDICT_H

#define LEV_EXIT_OK      0   /* done */
#define LEV_EXIT_RUNTIME 1   /* a runtime failure (blow-up, I/O, a controller that failed) */
#define LEV_EXIT_USAGE   2   /* bad usage or a bad scene: nothing written */
#define LEV_EXIT_EXPECT  3   /* the run went well but an expectation failed */

typedef enum LevVerdict {
    LEV_VERDICT_PASS = 0,
    LEV_VERDICT_FAIL,
    LEV_VERDICT_ERROR,
    LEV_N_VERDICTS
} LevVerdict;

/* The verdicts' names in enum order (the summary's "verdict"), as an
 * initializer list for tables that add names of their own (the report's
 * "missing"). */
#define LEV_VERDICT_NAMES "pass", "fail", "error"

/* The verdict of a run that exited with `exit` (LEV_EXIT_*, or 128 + signal). */
LevVerdict lev_verdict_of_exit(int exit);
/* "pass", "fail" or "error". */
const char *lev_verdict_name(LevVerdict v);
/* The verdict named `name`, or -1 when it is none of them. */
int lev_verdict_parse(const char *name);

#endif
