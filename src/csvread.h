/* A small numeric CSV reader: '#' comment lines and blank lines are skipped,
 * the first other line is the header (column names), every later line holds
 * one number per column.  Used by `identify` and `plot`. */
#ifndef LEV_CSVREAD_H
#define LEV_CSVREAD_H

#include <stddef.h>

typedef struct LevCsvTable {
    int n_cols, n_rows;
    char **names;       /* n_cols column names */
    double *data;       /* n_rows x n_cols, row-major */
    int *line;          /* file line of each row (for messages) */
} LevCsvTable;

/* Read path into *t.  Returns 0, or -1 with err = "FILE:LINE: COLUMN: what is
 * wrong" (or "FILE: ...") and *t empty.  The caller frees with lev_csvread_free. */
int lev_csvread(const char *path, LevCsvTable *t, char *err, size_t err_size);
/* Index of the column named `name`, or -1. */
int lev_csvread_col(const LevCsvTable *t, const char *name);
void lev_csvread_free(LevCsvTable *t);

#endif
