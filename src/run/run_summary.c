/* The run summary: statistics observer, metric paths, JSON (see run_summary.h). */
#include "run/run_summary.h"

#include "core/core_input.h"
#include "run/run_verdict.h"
#include "util/util_json.h"
#include "util/util_outfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void lev_sumstats_init(LevSumStats *s, const LevModel *m)
{
    memset(s, 0, sizeof *s);
    s->y_min = INFINITY;
    s->y_max = -INFINITY;
    s->y_final = NAN;
    s->total = lev_run_steps(m) + 1;
    s->closed_loop = lev_input_is_closed_loop(&m->input);
    if (m->input.type == LEV_INPUT_LOG) {
        s->meas = m->input.measured;
        s->n_meas = m->input.n_measured;
    }
}

/* The measured rows at or before this sample, against the simulated height
 * interpolated linearly from the sample before. */
static void compare_measured(LevSumStats *s, double t, double y)
{
    while (s->k_meas < s->n_meas && s->meas[s->k_meas].t <= t + 1e-9) {
        double tk = s->meas[s->k_meas].t, yk = s->meas[s->k_meas].value;
        double yhat = y;
        if (s->seen > 0 && t > s->prev_t && tk < t)
            yhat = s->prev_y + (y - s->prev_y) * (tk - s->prev_t) / (t - s->prev_t);
        s->e2 += (yk - yhat) * (yk - yhat);
        s->ym += yk;
        s->ym2 += yk * yk;
        s->n_cmp++;
        s->k_meas++;
    }
    s->prev_t = t;
    s->prev_y = y;
}

/* MATLAB compare's fit %, 100 (1 - ||y - yhat|| / ||y - mean y||), and the RMSE (mm). */
static double measured_fit(const LevSumStats *s)
{
    if (s->n_cmp < 2)
        return NAN;
    double d2 = s->ym2 - s->ym * s->ym / (double)s->n_cmp;
    return d2 > 0.0 ? 100.0 * (1.0 - sqrt(s->e2) / sqrt(d2)) : NAN;
}

static double measured_rmse_mm(const LevSumStats *s)
{
    return s->n_cmp ? 1e3 * sqrt(s->e2 / (double)s->n_cmp) : NAN;
}

/* Trace point j of P sits at sample round(j (total - 1) / (P - 1)): evenly
 * spread, the first and the last sample included. */
static long trace_index(const LevSumStats *s, int j)
{
    int p = s->total < LEV_TRACE_POINTS ? (int)s->total : LEV_TRACE_POINTS;
    if (p <= 1)
        return 0;
    return lround((double)j * (double)(s->total - 1) / (double)(p - 1));
}

int lev_sumstats_observe(void *ctx, const LevSample *smp, char *err, size_t err_size)
{
    (void)err; (void)err_size;
    LevSumStats *s = ctx;
    double y = smp->y;
    s->n++;
    if (y < s->y_min) s->y_min = y;
    if (y > s->y_max) s->y_max = y;
    s->y_sum += y;
    s->y_final = y;
    if (s->n_meas)
        compare_measured(s, smp->t, y);
    if (s->n_trace < LEV_TRACE_POINTS && s->seen == trace_index(s, s->n_trace)) {
        s->t[s->n_trace] = smp->t;
        s->y[s->n_trace] = y;
        s->v[s->n_trace] = smp->v;
        s->sp[s->n_trace] = smp->setpoint;
        s->n_trace++;
    }
    s->seen++;
    return 0;
}

/* ---- metric paths ---------------------------------------------------------- */

static const char *const CONTACTS[3] = {"grille", "wall", "cap"};
static const char *const SATS[2] = {"voltage", "current"};
static const char *const CONTROL_FIELDS[] = {"t0", "setpoint", "rise_time", "overshoot",
                                             "settling_time", "steady_state_error", "error_max"};
#define N_CONTROL_FIELDS 7

static double control_field(const LevSummary *s, int k, int f)
{
    const LevInputSpec *in = &s->m->input;
    if (f == 0)
        return in->setpoints[k].t;
    if (f == 1)
        return in->setpoints[k].value;
    LevcStepMetrics sm;
    if (!s->metrics || levc_metrics_get(s->metrics, k, &sm) != 0)
        return NAN;
    switch (f) {
    case 2: return sm.rise_time;
    case 3: return sm.overshoot;
    case 4: return sm.settling_time;
    case 5: return sm.sse;
    default: return sm.error_max;
    }
}

/* "control.K.FIELD" -> k, f; -1 when the form does not match. */
static int parse_control(const char *path, int *k, int *f)
{
    if (strncmp(path, "control.", 8) != 0)
        return -1;
    char *end;
    long kk = strtol(path + 8, &end, 10);
    if (end == path + 8 || *end != '.' || kk < 0 || kk > 1000000 || path[8] == '-' || path[8] == '+')
        return -1;
    for (int i = 0; i < N_CONTROL_FIELDS; i++)
        if (!strcmp(end + 1, CONTROL_FIELDS[i])) {
            *k = (int)kk;
            *f = i;
            return 0;
        }
    return -1;
}

double lev_summary_metric(const LevSummary *s, const char *path, bool *known)
{
    *known = true;
    const LevSumStats *st = s->stats;
    const LevEventLog *ev = s->ev;
    if (!strcmp(path, "steps")) return (double)s->steps;
    if (!strcmp(path, "simulated_time")) return s->simulated_time;
    if (!strcmp(path, "wall_time")) return s->wall_time;
    if (!strcmp(path, "y.min")) return st->n ? st->y_min : NAN;
    if (!strcmp(path, "y.max")) return st->n ? st->y_max : NAN;
    if (!strcmp(path, "y.final")) return st->y_final;
    if (!strcmp(path, "y.mean")) return st->n ? st->y_sum / (double)st->n : NAN;
    if (!strcmp(path, "measured.fit_percent")) return measured_fit(st);
    if (!strcmp(path, "measured.rmse_mm")) return measured_rmse_mm(st);
    char b[96];
    for (int k = 0; k < 3; k++) {
        snprintf(b, sizeof b, "contact.%s.time", CONTACTS[k]);
        if (!strcmp(path, b)) return ev->time_in[k];
        snprintf(b, sizeof b, "contact.%s.count", CONTACTS[k]);
        if (!strcmp(path, b)) return (double)ev->count[k];
        snprintf(b, sizeof b, "contact.%s.peak_penetration", CONTACTS[k]);
        if (!strcmp(path, b)) return ev->peak_all[k];
    }
    for (int k = 0; k < 2; k++) {
        snprintf(b, sizeof b, "saturated.%s.time", SATS[k]);
        if (!strcmp(path, b)) return ev->time_in[LEV_EV_VOLTAGE + k];
        snprintf(b, sizeof b, "saturated.%s.count", SATS[k]);
        if (!strcmp(path, b)) return (double)ev->count[LEV_EV_VOLTAGE + k];
    }
    int k, f;
    if (parse_control(path, &k, &f) == 0 && s->metrics && k < s->m->input.n_setpoints)
        return control_field(s, k, f);
    *known = false;
    return NAN;
}

bool lev_summary_metric_valid(const LevModel *m, const char *path, char *err, size_t err_size)
{
    int k, f;
    if (parse_control(path, &k, &f) == 0) {
        if (!lev_input_is_closed_loop(&m->input)) {
            snprintf(err, err_size, "%s: the run is open loop (control is null)", path);
            return false;
        }
        if (k >= m->input.n_setpoints) {
            snprintf(err, err_size, "%s: the schedule has %d setpoint segments (0..%d)", path,
                     m->input.n_setpoints, m->input.n_setpoints - 1);
            return false;
        }
        return true;
    }
    /* every other path: ask a summary of nothing */
    LevSumStats st;
    LevEventLog ev;
    memset(&st, 0, sizeof st);
    memset(&ev, 0, sizeof ev);
    LevSummary s;
    memset(&s, 0, sizeof s);
    s.stats = &st;
    s.ev = &ev;
    s.m = m;
    bool known;
    lev_summary_metric(&s, path, &known);
    if (!known)
        snprintf(err, err_size, "unknown metric '%s' (y.min, y.max, y.final, y.mean, "
                                "contact.grille|wall|cap.time|count|peak_penetration, "
                                "saturated.voltage|current.time|count, steps, simulated_time, "
                                "wall_time, control.K.FIELD)", path);
    return known;
}

/* ---- JSON ------------------------------------------------------------------- */

static void key(FILE *f, const char *k)
{
    lev_json_str(f, k);
    fputs(": ", f);
}

/* A YAML scalar of a sweep parameter: a number when it reads as one. */
static void scalar(FILE *f, const char *text)
{
    char *end;
    double x = strtod(text, &end);
    if (*text && *end == '\0' && isfinite(x))
        lev_json_num(f, x);
    else
        lev_json_str(f, text);
}

void lev_summary_json(FILE *f, const LevSummary *s)
{
    fputs("{\n  ", f);
    key(f, "scene"); lev_json_str(f, s->scene);
    fputs(",\n  ", f);
    bool ok = lev_verdict_parse(s->verdict) == LEV_VERDICT_PASS;
    key(f, "ok"); fputs(ok ? "true" : "false", f);
    fputs(",\n  ", f);
    key(f, "verdict"); lev_json_str(f, s->verdict);
    fputs(",\n  ", f);
    key(f, "error"); lev_json_str(f, s->error);
    fprintf(f, ",\n  \"exit\": %d", s->exit);
    if (s->ran) {
        fprintf(f, ",\n  \"steps\": %ld,\n  ", s->steps);
        key(f, "simulated_time"); lev_json_num(f, s->simulated_time);
        fputs(",\n  ", f);
        key(f, "wall_time"); lev_json_num(f, s->wall_time);
        bool known;
        fputs(",\n  \"y\": {", f);
        const char *yk[4] = {"min", "max", "final", "mean"};
        for (int i = 0; i < 4; i++) {
            char p[16];
            snprintf(p, sizeof p, "y.%s", yk[i]);
            fprintf(f, "%s\"%s\": ", i ? ", " : "", yk[i]);
            lev_json_num(f, lev_summary_metric(s, p, &known));
        }
        fputs("},\n  \"contact\": {", f);
        for (int k = 0; k < 3; k++) {
            fprintf(f, "%s\"%s\": {\"time\": ", k ? ", " : "", CONTACTS[k]);
            lev_json_num(f, s->ev->time_in[k]);
            fprintf(f, ", \"count\": %ld, \"peak_penetration\": ", s->ev->count[k]);
            lev_json_num(f, s->ev->peak_all[k]);
            fputc('}', f);
        }
        fputs("},\n  \"saturated\": {", f);
        for (int k = 0; k < 2; k++) {
            fprintf(f, "%s\"%s\": {\"time\": ", k ? ", " : "", SATS[k]);
            lev_json_num(f, s->ev->time_in[LEV_EV_VOLTAGE + k]);
            fprintf(f, ", \"count\": %ld}", s->ev->count[LEV_EV_VOLTAGE + k]);
        }
        fputs("},\n  \"control\": ", f);
        if (!s->metrics) {
            fputs("null", f);
        } else {
            fputc('[', f);
            for (int k = 0; k < s->m->input.n_setpoints; k++) {
                fputs(k ? ",\n    {" : "\n    {", f);
                for (int i = 0; i < N_CONTROL_FIELDS; i++) {
                    fprintf(f, "%s\"%s\": ", i ? ", " : "", CONTROL_FIELDS[i]);
                    lev_json_num(f, control_field(s, k, i));
                }
                fputc('}', f);
            }
            fputs("\n  ]", f);
        }
        if (s->stats->n_meas) {
            fputs(",\n  \"measured\": {\"fit_percent\": ", f);
            lev_json_num(f, measured_fit(s->stats));
            fputs(", \"rmse_mm\": ", f);
            lev_json_num(f, measured_rmse_mm(s->stats));
            fputc('}', f);
        }
    }
    fputs(",\n  \"expectations\": [", f);
    for (int i = 0; i < s->n_expect; i++) {
        fputs(i ? ",\n    {" : "\n    {", f);
        key(f, "text"); lev_json_str(f, s->expect[i].text);
        fprintf(f, ", \"ok\": %s, \"value\": ", s->expect[i].ok ? "true" : "false");
        lev_json_num(f, s->expect[i].value);
        fputc('}', f);
    }
    fputs(s->n_expect ? "\n  ]" : "]", f);
    if (s->ran) {
        const LevSumStats *st = s->stats;
        fputs(",\n  \"trace\": {\"t\": ", f);
        lev_json_num_list(f, st->t, st->n_trace);
        fputs(",\n            \"y\": ", f);
        lev_json_num_list(f, st->y, st->n_trace);
        fputs(",\n            \"v\": ", f);
        lev_json_num_list(f, st->v, st->n_trace);
        fputs(",\n            \"setpoint\": ", f);
        if (st->closed_loop)
            lev_json_num_list(f, st->sp, st->n_trace);
        else
            fputs("null", f);
        fputc('}', f);
    }
    if (s->c.is_case) {
        fprintf(f, ",\n  \"case\": %ld,\n  \"params\": {", s->c.index);
        for (int i = 0; i < s->c.n_params; i++) {
            if (i)
                fputs(", ", f);
            key(f, s->c.param_key[i]);
            scalar(f, s->c.param_text[i]);
        }
        fputs("},\n  \"seed\": ", f);
        if (s->c.has_seed)
            fprintf(f, "%llu", s->c.seed);
        else
            fputs("null", f);
        fputs(",\n  \"outputs\": {", f);
        const char *names[4] = {"csv", "events", "snapshot", "video"};
        const char *vals[4] = {s->c.csv, s->c.events, s->c.snapshot, s->c.video};
        int w = 0;
        for (int i = 0; i < 4; i++)
            if (vals[i]) {
                fprintf(f, "%s\"%s\": ", w++ ? ", " : "", names[i]);
                lev_json_str(f, vals[i]);
            }
        fputc('}', f);
    }
    fputs("\n}\n", f);
}

int lev_summary_write(const char *path, const LevSummary *s, char *err, size_t err_size)
{
    LevOutFile out;
    if (lev_outfile_open(&out, path, err, err_size) != 0)
        return -1;
    lev_summary_json(out.fp, s);
    return lev_outfile_commit(&out, err, err_size);
}
