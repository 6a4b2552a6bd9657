/* levitator test SCENE... [--jobs N] [--junit FILE.xml] [--summary FILE.json]
 *                         [--set KEY=VALUE]...
 *
 * Each scene is one test case: it passes when it runs and all its
 * expectations (expect:) hold.  The cases run in the local pool (worker
 * processes forked once, batch/batch_pool.h); the table on stdout lists them
 * in the order given whatever --jobs is.  Exit 0 when every case passed, 1
 * otherwise, 2 for bad usage only (a bad scene is a case in error). */
#include "batch/batch_pool.h"
#include "cli/cli.h"
#include "report/report.h"
#include "levitator/scene.h"
#include "run/run_job.h"
#include "util/util_json.h"
#include "util/util_outfile.h"
#include "util/util_pathid.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_SETS 256

/* What a worker sends back for one case, then the summary JSON. */
typedef struct TestOut {
    int exit;
    double wall;                /* s, load and run */
    char error[1024];
    char failed[2048];
    int n_expect, n_failed;
} TestOut;

typedef struct TestCase {
    bool done;
    TestOut out;
    char *json;                 /* the run summary */
} TestCase;

typedef struct TestCtx {
    char **scenes;
    int n;
    const char *sets[MAX_SETS];
    int n_sets;
    TestCase *c;
    int finished;
    bool progress;
} TestCtx;

static int test_work(void *vctx, long k, char **payload, size_t *len)
{
    TestCtx *t = vctx;
    const char *scene = t->scenes[k];
    TestOut o;
    memset(&o, 0, sizeof o);
    double t0 = lev_wall_seconds();
    char *json = NULL;
    LevModel m;
    if (levs_scene_load(scene, t->sets, t->n_sets, &m, o.error, sizeof o.error) != 0) {
        o.exit = LEV_EXIT_USAGE;
        lev_job_error_summary(scene, o.error, o.exit, NULL, NULL, &json);
    } else {
        LevJobSpec spec = {.plant = LEV_PLANT_NONLINEAR, .quiet = true, .summary_text = &json};
        LevJobResult res;
        o.exit = lev_job_run(&m, &spec, &res);
        snprintf(o.error, sizeof o.error, "%s", res.error);
        snprintf(o.failed, sizeof o.failed, "%s", res.failed);
        lev_utf8_truncate(o.failed);   /* a long message cut inside a character */
        o.n_expect = res.n_expect;
        o.n_failed = res.n_failed;
        lev_model_free(&m);
    }
    lev_utf8_truncate(o.error);
    o.wall = lev_wall_seconds() - t0;
    size_t jl = json ? strlen(json) : 0;
    *payload = malloc(sizeof o + jl);
    if (*payload) {
        memcpy(*payload, &o, sizeof o);
        if (jl)
            memcpy(*payload + sizeof o, json, jl);
        *len = sizeof o + jl;
    }
    free(json);
    return o.exit;
}

static void test_done(void *vctx, long k, int exit, const char *payload, size_t len)
{
    TestCtx *t = vctx;
    TestCase *c = &t->c[k];
    c->done = true;
    if (exit < 0 || len < sizeof(TestOut)) {
        memset(&c->out, 0, sizeof c->out);
        c->out.exit = LEV_EXIT_RUNTIME;
        snprintf(c->out.error, sizeof c->out.error, "%.*s", (int)len, payload ? payload : "");
    } else {
        memcpy(&c->out, payload, sizeof c->out);
        size_t jl = len - sizeof(TestOut);
        c->json = malloc(jl + 1);
        if (c->json) {
            memcpy(c->json, payload + sizeof(TestOut), jl);
            c->json[jl] = '\0';
        }
    }
    t->finished++;
    if (t->progress)
        fprintf(stderr, "\r\033[K[%d/%d] %s", t->finished, t->n, t->scenes[k]);
}

static const char *verdict(const TestCase *c)
{
    if (!c->done)
        return lev_verdict_name(LEV_VERDICT_ERROR);
    return lev_verdict_name(lev_verdict_of_exit(c->out.exit));
}

/* XML text: the one writer (util/util_json.h: entities, valid UTF-8, no
 * character XML 1.0 cannot hold). */
static void xml(FILE *f, const char *s)
{
    lev_text_write(f, s, LEV_TEXT_XML);
}

static int write_junit(const TestCtx *t, const char *path, double wall)
{
    char err[1024];
    LevOutFile out;
    if (lev_outfile_open(&out, path, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return -1;
    }
    FILE *f = out.fp;
    int nf = 0, ne = 0;
    for (int k = 0; k < t->n; k++) {
        nf += !strcmp(verdict(&t->c[k]), "fail");
        ne += !strcmp(verdict(&t->c[k]), "error");
    }
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
    fprintf(f, "<testsuites name=\"levitator\" tests=\"%d\" failures=\"%d\" errors=\"%d\" "
               "time=\"%.3f\">\n", t->n, nf, ne, wall);
    fprintf(f, "  <testsuite name=\"levitator test\" tests=\"%d\" failures=\"%d\" errors=\"%d\" "
               "skipped=\"0\" time=\"%.3f\">\n", t->n, nf, ne, wall);
    for (int k = 0; k < t->n; k++) {
        const TestCase *c = &t->c[k];
        const char *v = verdict(c);
        fputs("    <testcase classname=\"levitator.scene\" name=\"", f);
        xml(f, t->scenes[k]);
        fprintf(f, "\" file=\"");
        xml(f, t->scenes[k]);
        fprintf(f, "\" time=\"%.3f\"", c->out.wall);
        if (!strcmp(v, "pass")) {
            fputs("/>\n", f);
            continue;
        }
        fputs(">\n", f);
        if (!strcmp(v, "fail")) {
            fprintf(f, "      <failure type=\"expectation\" message=\"%d of %d expectations failed\">",
                    c->out.n_failed, c->out.n_expect);
            /* one failing expectation a line */
            const char *s = c->out.failed;
            while (*s) {
                const char *e = strstr(s, "; ");
                size_t n = e ? (size_t)(e - s) : strlen(s);
                char line[2048];
                snprintf(line, sizeof line, "%.*s\n", (int)n, s);
                lev_utf8_truncate(line);
                xml(f, line);
                s += n + (e ? 2 : 0);
            }
            fputs("</failure>\n", f);
        } else {
            fputs("      <error type=\"", f);
            fputs(c->out.exit == LEV_EXIT_USAGE ? "scene" : "runtime", f);
            fputs("\" message=\"", f);
            xml(f, c->out.error[0] ? c->out.error : "did not run");
            fprintf(f, "\">exit %d: ", c->out.exit);
            xml(f, c->out.error);
            fputs("</error>\n", f);
        }
        fputs("    </testcase>\n", f);
    }
    fputs("  </testsuite>\n</testsuites>\n", f);
    if (lev_outfile_commit(&out, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return -1;
    }
    return 0;
}

static int write_summaries(const TestCtx *t, const char *path)
{
    char err[1024];
    LevOutFile out;
    if (lev_outfile_open(&out, path, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return -1;
    }
    fputs("[\n", out.fp);
    int w = 0;
    for (int k = 0; k < t->n; k++) {
        const char *j = t->c[k].json;
        if (!j || !*j)
            continue;
        size_t n = strlen(j);
        while (n > 0 && j[n - 1] == '\n')
            n--;
        fprintf(out.fp, "%s%.*s", w++ ? ",\n" : "", (int)n, j);
    }
    fputs("\n]\n", out.fp);
    if (lev_outfile_commit(&out, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return -1;
    }
    return 0;
}

/* The HTML report of the run (src/report): one case per scene, its detail
 * drawn from the summary's trace (a test run has no case folders). */
static int write_report(const TestCtx *t, const char *path)
{
    char err[1024];
    char meta[256];
    snprintf(meta, sizeof meta, "{\"test\": \"%d scene%s\"}", t->n, t->n == 1 ? "" : "s");
    LevReport *r = levrep_create("levitator test", meta, err, sizeof err);
    int rc = r ? 0 : -1;
    for (int k = 0; rc == 0 && k < t->n; k++) {
        const char *j = t->c[k].json;
        if (j && *j)
            rc = levrep_add_case(r, j, NULL, err, sizeof err);
        else
            rc = levrep_add_missing(r, k, NULL, t->c[k].out.error[0] ? t->c[k].out.error : NULL,
                                    err, sizeof err);
    }
    if (rc == 0)
        rc = levrep_write(r, path, err, sizeof err);
    levrep_destroy(r);
    if (rc != 0)
        fprintf(stderr, "levitator: test: --report: %s\n", err);
    return rc;
}


/* Every output against every scene and each other (device and inode, so
 * ./s.yaml and a link to it are caught), and writable before any case
 * runs: a folder, a missing folder or an empty name fails here.  0, or exit
 * 2 with the usage message. */
static int check_outputs(const TestCtx *t, const char *junit, const char *summary,
                     const char *report)
{
    char perr[9000] = "out of memory";
    LevPathRole outs[3] = {{junit, "--junit"}, {summary, "--summary"}, {report, "--report"}};
    LevPathRole *ins = calloc((size_t)t->n, sizeof *ins);
    int bad = ins ? 0 : 1;
    for (int k = 0; k < t->n && ins; k++)
        ins[k] = (LevPathRole){t->scenes[k], "a scene"};
    for (int i = 0; i < 3 && !bad; i++)
        if (lev_path_nonempty(outs[i].path, outs[i].what, perr, sizeof perr) != 0)
            bad = 1;
    if (!bad && lev_paths_check(outs, 3, ins, t->n, perr, sizeof perr) != 0)
        bad = 1;
    for (int i = 0; i < 3 && !bad; i++) {
        char e2[1024];
        if (outs[i].path && strcmp(outs[i].path, "-") &&
            lev_outpath_probe(outs[i].path, true, e2, sizeof e2) != 0) {
            snprintf(perr, sizeof perr, "%s: %s", outs[i].what, e2);
            bad = 1;
        }
    }
    free(ins);
    if (bad)
        return lev_cli_usage_error("test", "%s", perr);
    return 0;
}

/* The table into tab, in the order given: one line per case (verdict, wall
 * time, the failing expectations or the error) and the totals.  How many
 * passed. */
static int print_table(const TestCtx *t, FILE *tab, double wall, int jobs)
{
    int w = 4;
    for (int k = 0; k < t->n; k++)
        if ((int)strlen(t->scenes[k]) > w)
            w = (int)strlen(t->scenes[k]);
    if (w > 60)
        w = 60;
    fprintf(tab, "%-*s  %-7s %9s  %s\n", w, "case", "verdict", "wall",
            "failing expectations / error");
    int np = 0, nf = 0, ne = 0;
    for (int k = 0; k < t->n; k++) {
        const TestCase *c = &t->c[k];
        const char *v = verdict(c);
        np += !strcmp(v, "pass");
        nf += !strcmp(v, "fail");
        ne += !strcmp(v, "error");
        fprintf(tab, "%-*s  %-7s %7.3f s  %s\n", w, t->scenes[k], v, c->out.wall,
                !strcmp(v, "fail") ? c->out.failed : !strcmp(v, "error") ? c->out.error : "");
    }
    fprintf(tab, "%d cases: %d passed, %d failed, %d errors (%.3f s, %d jobs)\n", t->n, np, nf, ne,
            wall, jobs < t->n ? jobs : t->n);
    return np;
}

int lev_cli_test(int argc, char **argv)
{
    TestCtx t;
    memset(&t, 0, sizeof t);
    t.scenes = calloc((size_t)argc, sizeof *t.scenes);
    const char *junit = NULL, *summary = NULL, *report = NULL;
    int jobs = lev_pool_cpus();
    if (!t.scenes)
        return LEV_EXIT_RUNTIME;
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        bool takes = !strcmp(o, "--jobs") || !strcmp(o, "-j") || !strcmp(o, "--junit") ||
                     !strcmp(o, "--summary") || !strcmp(o, "--report") || !strcmp(o, "--set");
        if (takes && k + 1 >= argc) {
            free(t.scenes);
            return lev_cli_usage_error("test", "%s needs a value", o);
        }
        if (!strcmp(o, "--jobs") || !strcmp(o, "-j")) {
            char *end;
            long j = strtol(argv[++k], &end, 10);
            if (*end || end == argv[k] || j < 1 || j > 1024) {
                free(t.scenes);
                return lev_cli_usage_error("test", "--jobs: '%s' is not a number of workers in 1..1024", argv[k]);
            }
            jobs = (int)j;
        } else if (!strcmp(o, "--junit")) {
            junit = argv[++k];
        } else if (!strcmp(o, "--summary")) {
            summary = argv[++k];
        } else if (!strcmp(o, "--report")) {
            report = argv[++k];
        } else if (!strcmp(o, "--set")) {
            if (t.n_sets == MAX_SETS) {
                free(t.scenes);
                return lev_cli_usage_error("test", "more than %s --set options", "256");
            }
            t.sets[t.n_sets++] = argv[++k];
        } else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            lev_cli_usage(stdout, "test");
            free(t.scenes);
            return LEV_EXIT_OK;
        } else if (o[0] == '-' && o[1]) {
            free(t.scenes);
            return lev_cli_usage_error("test", "unknown option '%s'", o);
        } else {
            t.scenes[t.n++] = argv[k];
        }
    }
    if (t.n == 0) {
        free(t.scenes);
        return lev_cli_usage_error("test", "%s", "no scene given");
    }
    if (report && !strcmp(report, "-")) {
        free(t.scenes);
        return lev_cli_usage_error("test", "--report needs a file name, not '%s'", report);
    }
    /* every output checked before any case runs (exit 2) */
    int bad_out = check_outputs(&t, junit, summary, report);
    if (bad_out != 0) {
        free(t.scenes);
        return bad_out;
    }
    t.c = calloc((size_t)t.n, sizeof *t.c);
    long *cases = calloc((size_t)t.n, sizeof *cases);
    if (!t.c || !cases) {
        free(t.scenes);
        free(t.c);
        free(cases);
        return LEV_EXIT_RUNTIME;
    }
    for (int k = 0; k < t.n; k++)
        cases[k] = k;
    t.progress = isatty(2);
    double t0 = lev_wall_seconds();
    LevPoolSpec ps = {cases, t.n, jobs, true, test_work, test_done, &t};
    fflush(stdout);
    int prc = lev_pool_run(&ps);
    double wall = lev_wall_seconds() - t0;
    if (t.progress)
        fputs("\r\033[K", stderr);
    if (prc < 0) {
        perror("levitator: test: cannot start the workers");
        free(t.scenes);
        free(t.c);
        free(cases);
        return LEV_EXIT_RUNTIME;
    }

    /* the table, in the order given: on stdout, or on stderr when stdout
     * carries the JUnit XML or the summaries (- for either) */
    FILE *tab = (junit && !strcmp(junit, "-")) || (summary && !strcmp(summary, "-")) ? stderr
                                                                                       : stdout;
    int np = print_table(&t, tab, wall, jobs);
    int rc = np == t.n ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
    if (junit && write_junit(&t, junit, wall) != 0)
        rc = LEV_EXIT_RUNTIME;
    if (summary && write_summaries(&t, summary) != 0)
        rc = LEV_EXIT_RUNTIME;
    if (report && write_report(&t, report) != 0)
        rc = LEV_EXIT_RUNTIME;
    if (prc > 0) {
        fprintf(stderr, "levitator: test: interrupted by signal %d\n", prc - 128);
        rc = prc;
    }
    for (int k = 0; k < t.n; k++)
        free(t.c[k].json);
    free(t.c);
    free(cases);
    free(t.scenes);
    return rc;
}
