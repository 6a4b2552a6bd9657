/* Output files written atomically: data goes to a temporary file in the same
 * folder, renamed over the target only when complete. A failed or interrupted
 * run never leaves a half-written file and never clobbers an existing one. */
#ifndef LEV_OUTFILE_H
#define LEV_OUTFILE_H

#include <stdbool.h>
#include <stdio.h>

typedef struct LevOutFile {
    FILE *fp;             /* write here */
    char path[1024];      /* the target ("-" = stdout, written directly) */
    char tmp[1040];       /* the temporary file, "" for stdout */
} LevOutFile;

/* Open `path` for writing (or stdout for "-"). Returns 0, or -1 with err filled. */
int  lev_outfile_open(LevOutFile *f, const char *path, char *err, size_t err_size);
/* Flush, close and rename into place. Returns 0, or -1 with err filled (the
 * temporary file is removed). */
int  lev_outfile_commit(LevOutFile *f, char *err, size_t err_size);
/* Close and remove the temporary file (no-op if not open). */
void lev_outfile_abort(LevOutFile *f);

#endif
