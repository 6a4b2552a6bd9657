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
bool lev_sweep_case_finished(const char *dir, long k);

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
