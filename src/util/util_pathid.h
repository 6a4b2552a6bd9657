/* levitator — is this output one of the inputs, or another output?  One check
 * for every command (run, test, sweep, plot, analyze, imgdiff, identify).
 *
 * Strings are not enough: `./a.csv`, `a.csv`, a symbolic link and a hard link
 * all name one file.  Files that exist are compared by device and inode;
 * files that do not exist yet by their resolved path (realpath of the folder
 * + the last component), which is what they will be once written.  Devices,
 * FIFOs and "-" (stdout) are written in place and never clash: `--csv
 * /dev/null --events /dev/null` is fine. */
#ifndef LEV_UTIL_PATHID_H
#define LEV_UTIL_PATHID_H

#include <stdbool.h>
#include <stddef.h>

typedef struct LevPathRole {
    const char *path;     /* NULL: not given (skipped) */
    const char *what;     /* for the message: "--csv", "the scene", "input.file" */
} LevPathRole;

/* Returns 0 when no output names an input or another output; otherwise -1
 * with err = "OUTPUT: --csv is also the scene (FILE)" and the like.  The
 * caller reports it as a usage error (exit 2) before writing anything. */
int lev_paths_check(const LevPathRole *outputs, int n_out, const LevPathRole *inputs, int n_in,
                    char *err, size_t err_size);

#endif
