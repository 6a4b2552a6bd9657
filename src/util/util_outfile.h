/* Output files written atomically: data goes to a temporary file in the same
 * folder as the target, renamed over it only when complete. A failed or
 * interrupted run never leaves a half-written file and never clobbers an
 * existing one. Symbolic links are followed (the file they name is replaced,
 * the link kept), but inside a folder the program owns (lev_outdir_own); an existing device or FIFO (/dev/null, /dev/stdout, a pipe)
 * is written in place where the caller allows it; a folder is refused. */
#ifndef LEV_UTIL_OUTFILE_H
#define LEV_UTIL_OUTFILE_H

#include <stdbool.h>
#include <stdio.h>

typedef struct LevOutPath {
    char path[1024];      /* as the user named it (for messages) */
    char final[4096];     /* where the data ends up: symbolic links resolved */
    char tmp[4096];       /* the temporary file, "" when written in place */
    bool direct;          /* an existing device or FIFO: written in place */
} LevOutPath;

/* Prepare an atomic write of `path`: creates the (empty) temporary file, so a
 * missing or unwritable folder fails here, before any work. allow_direct: an
 * existing non-regular file may be written in place (else it is an error).
 * Returns 0, or -1 with err filled ("PATH: what is wrong"). */
int  lev_outpath_begin(LevOutPath *o, const char *path, bool allow_direct, char *err,
                       size_t err_size);
/* Whether path could be written, checked before a run for an output written
 * only at its end (the summary): lev_outpath_begin, then the temporary
 * removed.  0, or -1 with err filled. */
int  lev_outpath_probe(const char *path, bool allow_direct, char *err, size_t err_size);
/* The file to write: the temporary one, or the target when direct. */
const char *lev_outpath_file(const LevOutPath *o);
/* Rename the temporary file over the target. Returns 0, or -1 with err filled
 * (the temporary file is removed). */
int  lev_outpath_commit(LevOutPath *o, char *err, size_t err_size);
/* Remove the temporary file (no-op if none). */
void lev_outpath_abort(LevOutPath *o);

/* ---- folders the program owns (a sweep's DIR) -----------------------------
 * Inside them nothing is written through a symbolic link: a link planted at
 * DIR/cases/K, DIR/cases/K/run.csv or DIR/cases/K/detail.js is never
 * followed.  lev_outdir_own registers DIR for this process (its absolute
 * path as written); lev_outpath_begin then refuses a path below it that
 * passes through a link (a linked DIR/cases/K) and, for an existing link at
 * the file's own name, does not resolve it: the temporary file (created with
 * O_EXCL, which never follows) is renamed over the link, replacing the link,
 * not the file it named.  DIR itself may be a link: the user named it. */
int  lev_outdir_own(const char *dir, char *err, size_t err_size);
/* DIR/REL as real folders (made 0777 & ~umask where missing), each level
 * below DIR checked with lstat and opened O_NOFOLLOW|O_DIRECTORY: a link or a
 * file there is refused ("DIR/cases/3: a symbolic link inside the output
 * folder; levitator never writes through one (remove it)").  Then, in that
 * folder, each of names[] that is a symbolic link is removed (a link, not the
 * file it names), and with clean_tmp each temporary `*.tmp-XXXXXX` left by a
 * run killed with SIGKILL (only for a folder no other process writes at the
 * same time: a case's, not DIR itself, which shards share).  0, or -1 with err. */
int  lev_outdir_prepare(const char *dir, const char *rel, const char *const *names, int n_names,
                        bool clean_tmp, char *err, size_t err_size);

typedef struct LevOutFile {
    FILE *fp;             /* write here */
    LevOutPath where;     /* "-" = stdout, written directly */
    char path[1024];      /* the target as named */
} LevOutFile;

/* Open `path` for writing (or stdout for "-"). Returns 0, or -1 with err filled. */
int  lev_outfile_open(LevOutFile *f, const char *path, char *err, size_t err_size);
/* Flush, close and rename into place. Returns 0, or -1 with err filled (the
 * temporary file is removed). */
int  lev_outfile_commit(LevOutFile *f, char *err, size_t err_size);
/* The two halves of lev_outfile_commit, so that a run can close every output
 * first and rename them only when all closed well (docs/design.md, Interface
 * contract: a failed run leaves every existing output as it was).
 * lev_outfile_close: flush and close, the temporary file kept; 0, or -1 with
 * err filled (the temporary file removed).  lev_outfile_rename: the closed
 * temporary file over the target. */
int  lev_outfile_close(LevOutFile *f, char *err, size_t err_size);
int  lev_outfile_rename(LevOutFile *f, char *err, size_t err_size);
/* Close and remove the temporary file (no-op if not open). */
void lev_outfile_abort(LevOutFile *f);

#endif
