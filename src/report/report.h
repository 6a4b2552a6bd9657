/* The HTML report of a sweep or a test run: one self-contained
 * page (CSS and JS inline, nothing fetched from the network) built from the
 * run summaries (docs/design.md, "Interface contract"), plus one small cases/<k>/detail.js per case
 * folder, loaded by a <script> tag when the case is opened (so 10 000 cases
 * stay a few MB; fetch() of file:// is blocked in Chromium, script tags are
 * not).  Readable without JS: a plain table of every case.
 *
 * All functions return 0 on success, -1 with err filled ("WHAT: why"). */
#ifndef LEV_REPORT_H
#define LEV_REPORT_H

#include <stddef.h>

typedef struct LevReport LevReport;

/* title: the page title (NULL: "levitator report"); meta_json: the contents of
 * DIR/sweep.json, or NULL for a test run (which may also pass
 * {"test": "FILE or scenes", "scene": .., "version": ..}: the page's header
 * shows sweep, test, scene and version; version defaults to this program's).
 * Returns NULL with err filled when meta_json is not a JSON object or memory
 * runs out. */
LevReport *levrep_create(const char *title, const char *meta_json, char *err, size_t err_size);

/* One case from its summary JSON text.  case_dir_rel: the case's folder
 * relative to the HTML file (its links and detail.js go there), or NULL (the
 * detail, drawn from the summary's trace, is then embedded in the page).
 * The summary is copied: the caller keeps summary_json_text. */
int levrep_add_case(LevReport *r, const char *summary_json_text, const char *case_dir_rel,
                    char *err, size_t err_size);

/* A case whose summary is missing (not finished, or unreadable: why, may be
 * NULL); listed with the verdict "missing". */
int levrep_add_missing(LevReport *r, int case_id, const char *case_dir_rel, const char *why,
                       char *err, size_t err_size);

/* Write the page atomically (a temporary in the same folder, then renamed),
 * and each case folder's detail.js (read from the case's run.csv and
 * events.csv when present, else from its summary's trace). */
int levrep_write(LevReport *r, const char *html_path, char *err, size_t err_size);

/* The report of a sweep folder: DIR/sweep.json (optional) and
 * DIR/cases/<k>/summary.json, sorted by case number, the k without a summary
 * listed as missing.  html_path NULL: DIR/report.html. */
int levrep_from_dir(const char *dir, const char *html_path, char *err, size_t err_size);

/* Counts of the cases added so far (any pointer may be NULL). */
void levrep_counts(const LevReport *r, int *cases, int *passed, int *failed, int *errors,
                   int *missing);

void levrep_destroy(LevReport *r);

#endif
