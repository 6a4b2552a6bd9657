/* levitator — a sweep folder (docs/design.md, Interface contract): DIR/sweep.json,
 * DIR/cases/<k>/summary.json (present = finished) and DIR/summary.csv, one
 * row per case built from the case summaries (json-c reads them). */
#ifndef LEV_BATCH_COLLECT_H
#define LEV_BATCH_COLLECT_H

#include "batch/batch_sweep.h"

#include <stdbool.h>
#include <stddef.h>

/* DIR/cases/<k> and DIR/cases/<k>/summary.json into buf. */
void lev_sweep_case_dir(const char *dir, long k, char *buf, size_t size);
void lev_sweep_case_summary(const char *dir, long k, char *buf, size_t size);

/* The recorded inputs of case k (DIR/cases/<k>/inputs.txt, written before
 * the case runs): the scene file's size and CRC-32 (zlib), then the case's
 * overrides one a line (set values, grid values, sample values, seed=S), as
 * the case loads them.  malloc'd text, or NULL when out of memory or the
 * scene cannot be read. */
char *lev_sweep_case_inputs(const LevSweep *sw, long k);
/* DIR/cases/<k>/inputs.txt from that text, atomically.  0, or -1 with err. */
int  lev_sweep_write_case_inputs(const char *dir, long k, const char *inputs, char *err,
                                 size_t err_size);
/* Whether case k is finished for this sweep: its inputs.txt equals the
 * case's inputs (inputs) and its summary.json is whole (the bounded reader
 * reads it as an object) with a verdict other than "error".  Anything else
 * (another grid order, another scene text, a run that failed at run time, a
 * truncated summary) is run again.  *failed (may be NULL): a finished case
 * whose verdict is "fail" (its expectations).  why (may be NULL) gets the reason when
 * the folder exists but is not finished. */
bool lev_sweep_case_finished(const char *dir, long k, const char *inputs, bool *failed,
                             char *why, size_t why_size);

/* DIR/sweep.json, atomically.  0, or -1 with err. */
int lev_sweep_write_meta(const LevSweep *sw, const char *dir, char *err, size_t err_size);

/* DIR/summary.csv from the finished cases (in case order): `case`, each
 * varied key as written, `seed`, `ok`, then every numeric (or boolean) leaf of
 * the summaries as a dotted name (y.max, contact.wall.time, control.1.overshoot),
 * the union over the cases in order of first appearance; the trace,
 * expectations, params and outputs are left out.  *missing: the cases without
 * a summary (named on stderr).  0, or -1 with err. */
int lev_sweep_collect(const LevSweep *sw, const char *dir, long *missing, char *err,
                      size_t err_size);

#endif
