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

/* Whether path (existing or not) lies inside the folder dir, at any depth
 * (links resolved, as lev_paths_check compares).  An output folder's files
 * are then checked against the inputs as a whole: `sweep D/sweep.json --out
 * D`, `report D --out D/cases/0/summary.json`. */
bool lev_path_within(const char *path, const char *dir);

/* An output name that is empty ("--out ''") would write at the filesystem
 * root or the current folder under no name: a usage error everywhere.
 * Returns 0, or -1 with err = "WHAT: an empty name is not a file or folder". */
int  lev_path_nonempty(const char *path, const char *what, char *err, size_t err_size);

#endif
