/* Internals of the HTML report (src/report/): the cases as kept between
 * levrep_add_case and levrep_write, the JSON/HTML text helpers. */
#ifndef LEV_REPORT_INT_H
#define LEV_REPORT_INT_H

#include "report/report.h"

#include <stdbool.h>
#include <stdio.h>

/* src/report/report.css and report.js, embedded by src/report/embed.sh. */
extern const char levrep_report_css[];
extern const char levrep_report_js[];

enum { LEVREP_PASS, LEVREP_FAIL, LEVREP_ERROR, LEVREP_MISSING };
enum { LEVREP_OUT_CSV, LEVREP_OUT_EVENTS, LEVREP_OUT_SNAPSHOT, LEVREP_OUT_VIDEO, LEVREP_N_OUT };
extern const char *const levrep_out_keys[LEVREP_N_OUT];   /* "csv", "events", ... */
extern const char *const levrep_verdict_names[4];         /* "pass", "fail", ... */

/* Bounds of the page: the missing cases listed one a row (the rest counted:
 * a forged sweep.json with "cases": 99999999, or a 3 x 10^6-case sweep with
 * one case run, stays a small page), and the rows of the plain table. */
#define LEVREP_MAX_MISSING_ROWS 1000
#define LEVREP_TABLE_ROWS 2000

/* The sparkline of a row: LEVREP_SPARK points of y(t), min/max of 20 buckets. */
#define LEVREP_SPARK 40

typedef struct LevRepParam {
    int idx;            /* into LevReport.param_names */
    double value;       /* NAN when not a number */
    char *text;         /* the value as JSON text */
    char *name;         /* the parameter's name until levrep_case_adopt sets idx, then NULL */
} LevRepParam;

typedef struct LevRepCase {
    int id;             /* "case" of the summary, else the order of addition */
    int verdict;        /* LEVREP_* */
    char *dir;          /* the case folder relative to the HTML file, or NULL */
    char *error;        /* the run's error, or why the summary is missing */
    char *scene;
    int exit_code;
    bool has_seed;
    long long seed;
    int n_params;
    LevRepParam *params;
    int n_fail;
    char **fail_text;   /* failing expectations */
    double *fail_value; /* NAN when null */
    double *metric;     /* LevReport.n_cols values, NAN when null */
    double wall_time, sim_time;
    int n_unsettled;    /* control segments with no settling time (never settled) */
    char *outputs[LEVREP_N_OUT];  /* file names inside dir, or NULL */
    /* the summary's trace (float: 10 000 cases x 800 values stay small) */
    int n_trace;
    float *tr_t, *tr_y, *tr_v, *tr_sp;   /* tr_sp NULL without a setpoint */
    char *extra_json;   /* {"expectations":[..],"control":[..]} for the detail */
} LevRepCase;

typedef struct LevRepCol {
    char *path;         /* dotted path into the summary: "contact.wall.time" */
    char *label;
    const char *unit;
    bool plot;          /* one of meta.report.metrics */
} LevRepCol;

struct LevReport {
    char *title;
    char *meta_text;    /* sweep.json re-emitted (plain JSON), or NULL */
    char *sweep, *scene, *version;
    char *test;         /* meta "test": the test file or list of a test run */
    char **grid, **samples;
    int n_grid, n_samples;
    bool seeds;
    int n_cases_meta;   /* "cases" of sweep.json, -1 when absent */
    int n_cols;
    LevRepCol *cols;
    int n_params;
    char **param_names;
    int n_cases, cap_cases;
    LevRepCase *cases;
    int n_missing_listed;
    long n_missing_unlisted;   /* past LEVREP_MAX_MISSING_ROWS: counted, no row */
};

/* report.c */
int levrep_param_index(LevReport *r, const char *name);
/* levrep_add_case in two halves, so that summaries are parsed on several
 * threads and added in case order: the parse reads nothing of r but its
 * columns (0; -1 not a summary, err says why; -2 out of memory; c is blank
 * on failure), the adoption gives the parameters their columns and moves c
 * into r (0, or -1 out of memory: c is then still the caller's). */
struct json_tokener;   /* tok: lev_json_tokener_new's, kept by one thread (or NULL) */
int levrep_case_parse(const LevReport *r, LevRepCase *c, const char *text, size_t len,
                      const char *case_dir_rel, struct json_tokener *tok, char *err,
                      size_t err_size);
int levrep_case_adopt(LevReport *r, LevRepCase *c);
void levrep_case_free(LevRepCase *c);
/* fn(ctx, thread, i) for each i in [0, n) once, on up to levrep_threads()
 * threads (thread < levrep_threads(): an index into the caller's per-thread
 * scratch); the cores of the machine, at most 8, or LEV_REPORT_THREADS. */
void levrep_parallel(int n, void (*fn)(void *ctx, int thread, int i), void *ctx);
int levrep_threads(void);

/* report_text.c: growing strings and escapes */
typedef struct LevRepBuf {
    char *s;
    size_t n, cap;
    bool oom;
} LevRepBuf;
void levrep_buf_add(LevRepBuf *b, const char *s, size_t n);
void levrep_buf_puts(LevRepBuf *b, const char *s);
void levrep_buf_printf(LevRepBuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A JSON string (quotes included) safe inside <script>: <, >, & and the
 * line separators written as \u escapes. NULL: null. */
void levrep_buf_json_str(LevRepBuf *b, const char *s);
/* A number with `digits` significant digits, null when not finite. */
void levrep_buf_json_num(LevRepBuf *b, double x, int digits);
/* JSON text (from json-c) made safe inside <script>: <, >, & (only found in
 * strings) written as \u escapes. */
void levrep_buf_json_raw(LevRepBuf *b, const char *json);
/* Text escaped for HTML content or attribute values. */
void levrep_buf_html(LevRepBuf *b, const char *s);
void levrep_buf_free(LevRepBuf *b);
char *levrep_strdup(const char *s);

/* report_detail.c: write DIRABS/detail.js for case c: its text (touches
 * nothing but b: runs on several threads), then the file (unchanged bytes
 * not rewritten; b freed). */
int levrep_write_detail(const LevRepCase *c, const char *dir_abs, char *err, size_t err_size);
void levrep_detail_text(LevRepBuf *b, const LevRepCase *c, const char *dir_abs);
int levrep_detail_commit(LevRepBuf *b, const char *dir_abs, char *err, size_t err_size);
/* The detail object of c from its summary only (trace, expectations). */
void levrep_detail_from_summary(LevRepBuf *b, const LevRepCase *c);

#endif
