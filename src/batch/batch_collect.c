/* The sweep folder: meta, case paths, summary.csv (see batch_collect.h). */
#include "batch/batch_collect.h"

#include "levitator/version.h"
#include "util/util_json.h"
#include "util/util_outfile.h"

#include <json-c/json.h>
#include <zlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void lev_sweep_case_dir(const char *dir, long k, char *buf, size_t size)
{
    snprintf(buf, size, "%s/cases/%ld", dir, k);
}

void lev_sweep_case_summary(const char *dir, long k, char *buf, size_t size)
{
    snprintf(buf, size, "%s/cases/%ld/summary.json", dir, k);
}

char *lev_sweep_case_inputs(const LevSweep *sw, long k)
{
    /* the scene's CRC, once per process (the sweep file names one scene) */
    static char crc_of[4096];
    static unsigned long crc;
    static size_t scene_len;
    if (strcmp(crc_of, sw->scene) != 0) {
        char err[512];
        size_t len;
        char *text = lev_file_read_bounded(sw->scene, 64u << 20, &len, err, sizeof err);
        if (!text)
            return NULL;
        crc = crc32(0L, (const Bytef *)text, (uInt)len);
        scene_len = len;
        free(text);
        snprintf(crc_of, sizeof crc_of, "%s", sw->scene);
    }
    int nov = lev_sweep_n_overrides(sw);
    char **ov = calloc((size_t)nov + 1, sizeof *ov);
    int n = ov ? lev_sweep_overrides(sw, k, ov) : -1;
    if (n < 0) {
        free(ov);
        return NULL;
    }
    size_t len = 128;
    for (int i = 0; i < n; i++)
        len += strlen(ov[i]) + 1;
    char *s = malloc(len);
    if (s) {
        size_t at = (size_t)snprintf(s, len, "scene %zu bytes crc32 %08lx\n", scene_len, crc);
        for (int i = 0; i < n; i++)
            at += (size_t)snprintf(s + at, len - at, "%s\n", ov[i]);
    }
    lev_sweep_free_overrides(ov, n);
    free(ov);
    return s;
}

int lev_sweep_write_case_inputs(const char *dir, long k, const char *inputs, char *err,
                                size_t err_size)
{
    char p[4200];
    snprintf(p, sizeof p, "%s/cases/%ld/inputs.txt", dir, k);
    LevOutFile out;
    if (lev_outfile_open(&out, p, err, err_size) != 0)
        return -1;
    fputs(inputs, out.fp);
    return lev_outfile_commit(&out, err, err_size);
}

bool lev_sweep_case_finished(const char *dir, long k, const char *inputs, bool *failed,
                             char *why, size_t why_size)
{
    if (failed)
        *failed = false;
    char p[4200], err[1024];
    char dummy[8];
    if (!why) {
        why = dummy;
        why_size = sizeof dummy;
    }
    why[0] = '\0';
    lev_sweep_case_summary(dir, k, p, sizeof p);
    struct stat st;
    if (stat(p, &st) != 0)
        return false;   /* not run (or killed before its summary) */
    snprintf(p, sizeof p, "%s/cases/%ld/inputs.txt", dir, k);
    size_t len;
    char *rec = lev_file_read_bounded(p, 1u << 20, &len, err, sizeof err);
    bool same = rec && inputs && !strcmp(rec, inputs);
    free(rec);
    if (!same) {
        snprintf(why, why_size, "its recorded inputs differ from the sweep's (or are missing)");
        return false;
    }
    lev_sweep_case_summary(dir, k, p, sizeof p);
    json_object *o = lev_json_read_file(p, err, sizeof err), *v;
    if (!o) {
        snprintf(why, why_size, "%s", err);
        return false;
    }
    bool done = json_object_object_get_ex(o, "verdict", &v) &&
                json_object_is_type(v, json_type_string) &&
                strcmp(json_object_get_string(v), "error") != 0;
    if (done && failed)
        *failed = !strcmp(json_object_get_string(v), "fail");
    json_object_put(o);
    if (!done)
        snprintf(why, why_size, "its run ended in an error");
    return done;
}

int lev_sweep_write_meta(const LevSweep *sw, const char *dir, char *err, size_t err_size)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/sweep.json", dir);
    LevOutFile out;
    if (lev_outfile_open(&out, path, err, err_size) != 0)
        return -1;
    FILE *f = out.fp;
    fputs("{\n  \"sweep\": ", f);
    lev_json_str(f, sw->path);
    fputs(",\n  \"scene\": ", f);
    lev_json_str(f, sw->scene);
    fputs(",\n  \"version\": ", f);
    lev_json_str(f, LEV_VERSION);
    fputs(",\n  \"grid\": [", f);
    for (int i = 0; i < sw->n_grid; i++) {
        if (i)
            fputs(", ", f);
        lev_json_str(f, sw->grid[i].key);
    }
    fprintf(f, "],\n  \"seeds\": %s,\n  \"samples\": [", sw->has_seeds ? "true" : "false");
    for (int i = 0; i < sw->n_sample_keys; i++) {
        if (i)
            fputs(", ", f);
        lev_json_str(f, sw->sample[i].key);
    }
    fputs("],\n  \"report\": {\"metrics\": ", f);
    lev_json_str_list(f, (const char *const *)sw->report_metrics, sw->n_report_metrics);
    fputs("},\n  \"outputs\": [", f);
    const char *names[4] = {"csv", "events", "video", "snapshot"};
    bool on[4] = {sw->out_csv, sw->out_events, sw->out_video, sw->out_snapshot};
    int w = 0;
    for (int i = 0; i < 4; i++)
        if (on[i])
            fprintf(f, "%s\"%s\"", w++ ? ", " : "", names[i]);
    fprintf(f, "],\n  \"cases\": %ld\n}\n", sw->n_cases);
    return lev_outfile_commit(&out, err, err_size);
}

/* ---- summary.csv ------------------------------------------------------------ */

/* More metric columns than any summary has: a forged summary with 100 000
 * leaves is refused, not written as a 100 000-column table. */
#define MAX_COLS 4096

typedef struct Cols {
    char **name;
    int n, cap;
    json_object *index;   /* name -> column (json-c's hash table: no quadratic lookup) */
    bool too_many;
} Cols;

static int col_index(Cols *c, const char *name, bool add)
{
    json_object *v;
    if (c->index && json_object_object_get_ex(c->index, name, &v))
        return json_object_get_int(v);
    if (!add)
        return -1;
    if (!c->index && !(c->index = json_object_new_object()))
        return -1;
    if (c->n >= MAX_COLS) {
        c->too_many = true;
        return -1;
    }
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 64;
        char **nn = realloc(c->name, (size_t)cap * sizeof *nn);
        if (!nn)
            return -1;
        c->name = nn;
        c->cap = cap;
    }
    c->name[c->n] = strdup(name);
    if (!c->name[c->n])
        return -1;
    json_object_object_add(c->index, name, json_object_new_int(c->n));
    return c->n++;
}

/* Keys of the summary that are not metrics (or have their own column). */
static bool skipped(const char *top)
{
    static const char *const S[] = {"scene", "ok", "verdict", "error", "expectations", "trace",
                                    "case", "params", "seed", "outputs"};
    for (size_t i = 0; i < sizeof S / sizeof S[0]; i++)
        if (!strcmp(top, S[i]))
            return true;
    return false;
}

/* Walk the numeric leaves below o named prefix; add columns and/or store
 * values (vals[col], malloc'd text). */
static void walk(json_object *o, const char *prefix, Cols *c, char **vals, bool add)
{
    char name[512];
    if (json_object_is_type(o, json_type_object)) {
        json_object_object_foreach(o, k, v) {
            if (!*prefix && skipped(k))
                continue;
            snprintf(name, sizeof name, "%s%s%s", prefix, *prefix ? "." : "", k);
            walk(v, name, c, vals, add);
        }
    } else if (json_object_is_type(o, json_type_array)) {
        size_t n = json_object_array_length(o);
        for (size_t i = 0; i < n; i++) {
            snprintf(name, sizeof name, "%s.%zu", prefix, i);
            walk(json_object_array_get_idx(o, i), name, c, vals, add);
        }
    } else if (json_object_is_type(o, json_type_int) || json_object_is_type(o, json_type_double) ||
               json_object_is_type(o, json_type_boolean) || o == NULL) {
        /* null leaves name a column too (an undefined metric of this case) */
        int ci = col_index(c, prefix, add);
        if (ci < 0 || !vals)
            return;
        char b[40] = "";
        if (json_object_is_type(o, json_type_int))
            snprintf(b, sizeof b, "%lld", (long long)json_object_get_int64(o));
        else if (json_object_is_type(o, json_type_double))
            lev_fmt_shortest(b, sizeof b, json_object_get_double(o));
        else if (json_object_is_type(o, json_type_boolean))
            snprintf(b, sizeof b, "%d", json_object_get_boolean(o) ? 1 : 0);
        if (!strcmp(b, "null"))
            b[0] = '\0';
        free(vals[ci]);
        vals[ci] = strdup(b);
    }
}

/* A CSV field: quoted when it holds a comma, quote or newline. */
static void field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* summary.csv into f: a header (case, the grid and sample keys, seed, ok, the
 * metric columns), then one row per collected case js[k] (a missing case has
 * no row). */
static void write_table(FILE *f, const LevSweep *sw, json_object **js, Cols *cols)
{
    fputs("case", f);
    for (int i = 0; i < sw->n_grid; i++) {
        fputc(',', f);
        field(f, sw->grid[i].key);
    }
    for (int i = 0; i < sw->n_sample_keys; i++) {
        fputc(',', f);
        field(f, sw->sample[i].key);
    }
    fputs(",seed,ok", f);
    for (int i = 0; i < cols->n; i++) {
        fputc(',', f);
        field(f, cols->name[i]);
    }
    fputc('\n', f);
    char **vals = calloc((size_t)cols->n + 1, sizeof *vals);
    for (long k = 0; k < sw->n_cases && vals; k++) {
        if (!js[k])
            continue;
        const char *key[2 * LEV_SWEEP_MAX_KEYS], *txt[2 * LEV_SWEEP_MAX_KEYS];
        char buf[40 * LEV_SWEEP_MAX_KEYS];
        unsigned long long seed;
        int np = lev_sweep_params(sw, k, key, txt, buf, sizeof buf, &seed);
        fprintf(f, "%ld", k);
        for (int i = 0; i < np; i++) {
            fputc(',', f);
            field(f, txt[i]);
        }
        json_object *o;
        fputc(',', f);
        if (json_object_object_get_ex(js[k], "seed", &o) && json_object_is_type(o, json_type_int))
            fprintf(f, "%llu", (unsigned long long)json_object_get_uint64(o));
        bool ok = json_object_object_get_ex(js[k], "ok", &o) && json_object_get_boolean(o);
        fprintf(f, ",%d", ok ? 1 : 0);
        for (int i = 0; i < cols->n; i++) {
            free(vals[i]);
            vals[i] = NULL;
        }
        walk(js[k], "", cols, vals, false);
        for (int i = 0; i < cols->n; i++) {
            fputc(',', f);
            if (vals[i])
                field(f, vals[i]);
        }
        fputc('\n', f);
    }
    if (vals)
        for (int i = 0; i < cols->n; i++)
            free(vals[i]);
    free(vals);
}

int lev_sweep_collect(const LevSweep *sw, const char *dir, long *missing, char *err,
                      size_t err_size)
{
    *missing = 0;
    json_object **js = calloc((size_t)sw->n_cases, sizeof *js);
    if (!js) {
        snprintf(err, err_size, "out of memory for %ld cases", sw->n_cases);
        return -1;
    }
    Cols cols = {0};
    long shown = 0, stale = 0;
    for (long k = 0; k < sw->n_cases; k++) {
        char p[4200];
        lev_sweep_case_summary(dir, k, p, sizeof p);
        /* a case run with other inputs (another grid order, another scene
         * text) is not this sweep's: missing, not mislabelled */
        char q[4200], *rec = NULL, *want = NULL, e2[256];
        size_t rl;
        snprintf(q, sizeof q, "%s/cases/%ld/inputs.txt", dir, k);
        bool have = access(p, F_OK) == 0;
        if (have) {
            rec = lev_file_read_bounded(q, 1u << 20, &rl, e2, sizeof e2);
            want = lev_sweep_case_inputs(sw, k);
            have = rec && want && !strcmp(rec, want);
            if (!have)
                stale++;
        }
        free(rec);
        free(want);
        if (!have) {
            if ((*missing)++ == 0)
                fprintf(stderr, "levitator: sweep: missing cases (not finished):");
            if (shown++ < 1000)
                fprintf(stderr, " %ld", k);
            continue;
        }
        js[k] = lev_json_read_file(p, err, err_size);
        if (!js[k]) {
            for (long i = 0; i < k; i++)
                json_object_put(js[i]);
            free(js);
            for (int i = 0; i < cols.n; i++)
                free(cols.name[i]);
            free(cols.name);
            json_object_put(cols.index);
            return -1;
        }
        walk(js[k], "", &cols, NULL, true);
        if (cols.too_many) {
            snprintf(err, err_size, "%s: more than %d metric columns over the cases; not a "
                     "summary levitator wrote", p, MAX_COLS);
            for (long i = 0; i <= k; i++)
                json_object_put(js[i]);
            free(js);
            for (int i = 0; i < cols.n; i++)
                free(cols.name[i]);
            free(cols.name);
            json_object_put(cols.index);
            return -1;
        }
    }

    if (*missing) {
        if (shown > 1000)
            fprintf(stderr, " ...");
        fprintf(stderr, " (%ld of %ld)\n", *missing, sw->n_cases);
    }
    if (stale)
        fprintf(stderr, "levitator: sweep: %ld case%s ran with other inputs (the sweep file or "
                "its scene changed since): run the sweep again to rerun them\n", stale,
                stale == 1 ? "" : "s");
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.csv", dir);
    LevOutFile out;
    int rc = lev_outfile_open(&out, path, err, err_size);
    if (rc == 0) {
        write_table(out.fp, sw, js, &cols);
        rc = lev_outfile_commit(&out, err, err_size);
    }
    for (long k = 0; k < sw->n_cases; k++)
        json_object_put(js[k]);
    free(js);
    for (int i = 0; i < cols.n; i++)
        free(cols.name[i]);
    free(cols.name);
    json_object_put(cols.index);
    return rc;
}
