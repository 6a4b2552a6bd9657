/* The one numeric CSV reader of levitator: '#' starts a comment (a whole line
 * or the rest of one), blank lines are skipped, fields are separated by ','
 * and trimmed of white space, every data line holds one finite number per
 * column.  Lines are at most LevCsvOptions.max_line characters, so a binary
 * file or a device such as /dev/zero is refused at its first line instead of
 * being read into memory.
 *
 * Used by `identify` and `plot` (the defaults: a header line names the
 * columns; `plot` with nan_missing, for the CSVs of `run`) and by the scene loader for the samples of input.type csv
 * (header optional, columns "t,v" by position, more fields ignored). */
#ifndef LEV_UTIL_CSVREAD_H
#define LEV_UTIL_CSVREAD_H

#include <stdbool.h>
#include <stddef.h>

/* The default longest line, in characters without the newline. */
#define LEV_CSV_MAX_LINE 4096

typedef struct LevCsvTable {
    int n_cols, n_rows;
    char **names;       /* n_cols column names */
    double *data;       /* n_rows x n_cols, row-major */
    int *line;          /* file line of each row (for messages) */
    int header_line;    /* file line of the header, 0 when the file has none */
} LevCsvTable;

typedef struct LevCsvOptions {
    /* false: the first line that is not blank or a comment is the header (the
     * default).  true: that line is a header only when its first field is not
     * a number; otherwise it is the first row. */
    bool header_optional;
    /* NULL: the header names the columns (without a header they are named by
     * position, "1", "2", ..., as many as the first row has fields).
     * Otherwise the table has exactly these n_names columns, in this order,
     * whatever a header says; a header then only has to have as many fields,
     * and a short line is reported as "expected 'a,b' (got 'LINE')". */
    const char *const *names;
    int n_names;
    /* true: fields past the last column are ignored; false: they are an error. */
    bool ignore_extra;
    /* The longest line in characters (without the newline); 0: LEV_CSV_MAX_LINE. */
    int max_line;
    /* true: a field "nan" or "-nan" (what `levitator run` writes for a value
     * that does not exist, e.g. xhat_* without an observer) is read as NaN, a
     * missing value; inf and overflowing numbers stay errors. */
    bool nan_missing;
    /* The most rows (0: no limit but memory); more is an error at the first
     * row past it, so that an endless FIFO is refused instead of filling memory. */
    int max_rows;
    /* true: a line without a comma is split at runs of white space (blanks,
     * tabs), so that "0.1 2.5" and "0.1,2.5" both give two fields (measured
     * logs written by rigs and terminals). */
    bool whitespace;
} LevCsvOptions;

/* What went wrong, for a caller that words its own message (the scene loader
 * writes "CSV:LINE: input.file: WHAT").  lev_csvread() writes
 * "FILE:LINE: WHERE: WHAT" (or "FILE: WHAT" when line is 0). */
typedef struct LevCsvError {
    int sys_errno;      /* != 0: the file could not be opened or read (what = strerror) */
    int line;           /* file line, 0 when the error is about the whole file */
    char where[128];    /* a column name, "header" or "row"; "" when none */
    char what[640];     /* what is wrong */
} LevCsvError;

/* Read path into *t with opt (NULL: the defaults, header required).
 * Returns 0, or -1 with *e filled (e may be NULL) and *t empty.
 * A file with no rows is not an error here.  Free with lev_csvread_free. */
int lev_csvread_opt(const char *path, const LevCsvOptions *opt, LevCsvTable *t, LevCsvError *e);
/* lev_csvread_opt with the defaults; err = "FILE:LINE: COLUMN: what is wrong"
 * (or "FILE: ..."), for example "run.csv:7: omega: not a number: 'x'". */
int lev_csvread(const char *path, LevCsvTable *t, char *err, size_t err_size);
/* The whole of s as a finite number (strtod): 0 ok (*x set), 1 not a number,
 * 2 a number that is not finite (inf, nan, 1e999).  Shared with the scene
 * loader's YAML scalars. */
int lev_csvread_number(const char *s, double *x);
/* Index of the column named `name`, or -1. */
int lev_csvread_col(const LevCsvTable *t, const char *name);
void lev_csvread_free(LevCsvTable *t);

#endif
