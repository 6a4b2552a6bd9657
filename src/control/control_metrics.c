/* Step-response metrics of a closed-loop run, and the end-of-run summary. */
#include "levitator/control.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int levc_step_metrics(const double *t, const double *y, const bool *sat, int n, double t0,
                      double y0, double y1, LevcStepMetrics *out)
{
    if (n < 2 || y1 == y0)
        return -1;
    double span = y1 - y0, a = fabs(span);
    out->t0 = t0;
    out->y0 = y0;
    out->y1 = y1;

    /* s = normalized progress, 0 at y0, 1 at y1, for either direction */
    double t10 = NAN, t90 = NAN;
    double peak = -INFINITY;
    double sum2 = 0.0;
    int nsat = 0;
    {
        /* rise: first crossings of s = 0.1 and 0.9 */
        double sp = (y[0] - y0) / span;
        if (sp >= 0.1) t10 = t[0];
        if (sp >= 0.9) t90 = t[0];
        for (int i = 0; i < n; i++) {
            double s = (y[i] - y0) / span;
            if (i > 0) {
                if (isnan(t10) && s >= 0.1)
                    t10 = t[i - 1] + (0.1 - sp) / (s - sp) * (t[i] - t[i - 1]);
                if (isnan(t90) && s >= 0.9)
                    t90 = t[i - 1] + (0.9 - sp) / (s - sp) * (t[i] - t[i - 1]);
            }
            sp = s;
            peak = fmax(peak, s);
            double e = y1 - y[i];
            sum2 += e * e;
            if (sat && sat[i])
                nsat++;
        }
    }
    out->rise_time = (isnan(t10) || isnan(t90)) ? NAN : t90 - t10;
    out->overshoot = peak > 1.0 ? 100.0 * (peak - 1.0) : 0.0;
    out->rms = sqrt(sum2 / n);
    out->sat_fraction = (double)nsat / n;

    /* settling: the last sample outside the 2 % band, and the entry after it */
    double band = 0.02 * a;
    int last_out = -1;
    for (int i = 0; i < n; i++)
        if (fabs(y[i] - y1) > band)
            last_out = i;
    if (last_out == n - 1) {
        out->settling_time = NAN;
    } else if (last_out < 0) {
        out->settling_time = t[0] - t0;
    } else {
        /* interpolate where |y - y1| meets the band between last_out and last_out + 1 */
        int i = last_out;
        double e0 = fabs(y[i] - y1), e1 = fabs(y[i + 1] - y1);
        double f = (e0 - band) / (e0 - e1);
        out->settling_time = t[i] + f * (t[i + 1] - t[i]) - t0;
    }

    /* the largest error once settled: from the first sample after last_out */
    out->error_max = NAN;
    if (last_out < n - 1) {
        out->error_max = 0.0;
        for (int i = last_out + 1; i < n; i++)
            out->error_max = fmax(out->error_max, fabs(y[i] - y1));
    }

    /* steady-state error over the last 10 % of the window's duration */
    double tstart = t[n - 1] - 0.1 * (t[n - 1] - t[0]);
    double se = 0.0;
    int ns = 0;
    for (int i = 0; i < n; i++)
        if (t[i] >= tstart) {
            se += y1 - y[i];
            ns++;
        }
    out->sse = ns > 0 ? se / ns : NAN;
    return 0;
}

/* ---- streaming ---------------------------------------------------------------- */

void levc_stream_init(LevcStepStream *s, double t0, double y0, double y1, double t_first,
                      double t_last)
{
    memset(s, 0, sizeof *s);
    s->t0 = t0;
    s->y0 = y0;
    s->y1 = y1;
    s->t_tail = t_last - 0.1 * (t_last - t_first);
    s->t10 = s->t90 = NAN;
    s->t_entry = NAN;
    s->peak = -INFINITY;
}

void levc_stream_add(LevcStepStream *s, double t, double y, bool sat)
{
    double span = s->y1 - s->y0;
    double sv = (y - s->y0) / span;          /* progress: 0 at y0, 1 at y1 */
    double e = y - s->y1;
    double band = 0.02 * fabs(span);
    double ea = fabs(e);
    bool out = ea > band;
    if (s->n == 0) {
        s->t_start = t;
        if (sv >= 0.1) s->t10 = t;
        if (sv >= 0.9) s->t90 = t;
    } else {
        /* first crossings, interpolated between the previous sample and this one */
        if (isnan(s->t10) && sv >= 0.1)
            s->t10 = s->t_prev + (0.1 - s->s_prev) / (sv - s->s_prev) * (t - s->t_prev);
        if (isnan(s->t90) && sv >= 0.9)
            s->t90 = s->t_prev + (0.9 - s->s_prev) / (sv - s->s_prev) * (t - s->t_prev);
        /* back into the band: where |y - y1| meets it, between the two samples */
        if (s->was_out && !out) {
            double f = (s->e_prev - band) / (s->e_prev - ea);
            s->t_entry = s->t_prev + f * (t - s->t_prev) - s->t0;
        }
    }
    s->peak = fmax(s->peak, sv);
    double d = s->y1 - y;
    s->sum2 += d * d;
    if (sat)
        s->n_sat++;
    if (t >= s->t_tail) {
        s->sum_tail += d;
        s->n_tail++;
    }
    /* the error once settled: reset at each exit from the band (the last
     * entry is the settling time, so what is left at the end is its max) */
    s->emax_in = out ? 0.0 : fmax(s->emax_in, ea);
    if (out)
        s->ever_out = true;
    s->was_out = out;
    s->t_prev = t;
    s->s_prev = sv;
    s->e_prev = ea;
    s->n++;
}

int levc_stream_result(const LevcStepStream *s, LevcStepMetrics *out)
{
    if (s->n < 2 || s->y1 == s->y0)
        return -1;
    out->t0 = s->t0;
    out->y0 = s->y0;
    out->y1 = s->y1;
    out->rise_time = (isnan(s->t10) || isnan(s->t90)) ? NAN : s->t90 - s->t10;
    out->overshoot = s->peak > 1.0 ? 100.0 * (s->peak - 1.0) : 0.0;
    out->rms = sqrt(s->sum2 / (double)s->n);
    out->sat_fraction = (double)s->n_sat / (double)s->n;
    if (s->was_out)
        out->settling_time = NAN;            /* outside the band at the end */
    else if (!s->ever_out)
        out->settling_time = s->t_start - s->t0;
    else
        out->settling_time = s->t_entry;
    out->sse = s->n_tail > 0 ? s->sum_tail / (double)s->n_tail : NAN;
    out->error_max = s->was_out ? NAN : s->emax_in;
    return 0;
}

/* ---- the schedule's steps ---------------------------------------------------- */

/* A sample at t belongs to the window [ta, tb) when ta - EPS <= t < tb - EPS. */
#define WIN_EPS 1e-12

typedef struct MetricsStep {
    double ta, tb;              /* s, the window (tb = INFINITY for the last) */
    bool reported;              /* a real step (y1 != y0) with samples on the grid */
    LevcStepStream st;
} MetricsStep;

struct LevcMetrics {
    int n;                      /* windows: one per setpoint */
    int cur;                    /* the window the last sample fell in */
    MetricsStep *w;
};

LevcMetrics *levc_metrics_create(const LevModel *m, char *err, size_t err_size)
{
    const LevInputSpec *in = &m->input;
    LevcMetrics *mm = calloc(1, sizeof *mm);
    int ns = in->n_setpoints;
    if (mm && ns > 0)
        mm->w = calloc((size_t)ns, sizeof *mm->w);
    if (!mm || (ns > 0 && !mm->w)) {
        if (err && err_size)
            snprintf(err, err_size, "%s: out of memory for the closed-loop metrics", m->source);
        free(mm);
        return NULL;
    }
    mm->n = ns;
    /* the sample grid: t = j dt for j = 0 .. N */
    const double dt = m->dt;
    const long N = lround(m->duration / dt);
    for (int k = 0; k < ns; k++) {
        MetricsStep *w = &mm->w[k];
        w->ta = in->setpoints[k].t;
        w->tb = k + 1 < ns ? in->setpoints[k + 1].t : INFINITY;
        double y0 = k == 0 ? m->init.y : in->setpoints[k - 1].value;
        double y1 = in->setpoints[k].value;
        /* first and last grid samples of the window */
        /* clamped to [0, N + 1] as doubles before the conversion: a setpoint
         * time far past the run (1e16 s / dt overflows a long) would otherwise
         * convert to a wrapped index and the loops below would not end */
        long j0 = (long)fmin((double)N + 1.0, fmax(0.0, ceil((w->ta - WIN_EPS) / dt) - 1.0));
        while (j0 <= N && (double)j0 * dt < w->ta - WIN_EPS)
            j0++;
        long j1 = N;
        if (isfinite(w->tb)) {
            j1 = (long)fmin((double)N, fmax(-1.0, floor((w->tb - WIN_EPS) / dt) + 1.0));
            while (j1 >= 0 && !((double)j1 * dt < w->tb - WIN_EPS))
                j1--;
        }
        w->reported = fabs(y1 - y0) >= 1e-12 && j1 > j0;
        levc_stream_init(&w->st, w->ta, y0, y1, (double)j0 * dt, (double)j1 * dt);
    }
    return mm;
}

void levc_metrics_destroy(LevcMetrics *mm)
{
    if (!mm)
        return;
    free(mm->w);
    free(mm);
}

void levc_metrics_add(LevcMetrics *mm, double t, double y, bool sat)
{
    while (mm->cur < mm->n && t >= mm->w[mm->cur].tb - WIN_EPS)
        mm->cur++;
    if (mm->cur >= mm->n)
        return;
    MetricsStep *w = &mm->w[mm->cur];
    if (t >= w->ta - WIN_EPS && w->reported)
        levc_stream_add(&w->st, t, y, sat);
}

int levc_metrics_steps(const LevcMetrics *mm)
{
    return mm->n;
}

int levc_metrics_get(const LevcMetrics *mm, int k, LevcStepMetrics *out)
{
    if (k < 0 || k >= mm->n || !mm->w[k].reported)
        return -1;
    return levc_stream_result(&mm->w[k].st, out);
}

/* Print one metric, "-" when not defined. */
static void put(FILE *f, const char *name, double v, double scale, const char *unit, const char *fmt)
{
    fprintf(f, "%s ", name);
    if (isnan(v))
        fputs("-", f);
    else {
        /* never a negative zero ("-0.00" when |v| rounds to 0) */
        char b[64];
        snprintf(b, sizeof b, fmt, v * scale);
        fputs(b[0] == '-' && strspn(b + 1, "0.") == strlen(b + 1) ? b + 1 : b, f);
    }
    fprintf(f, " %s", unit);
}

int levc_metrics_write(const LevcMetrics *mm, FILE *f)
{
    int reported = 0;
    for (int k = 0; k < mm->n; k++) {
        LevcStepMetrics sm;
        if (levc_metrics_get(mm, k, &sm) != 0)
            continue;
        reported++;
        fprintf(f, "control: step %d at %.3f s: %.4f -> %.4f m: ", reported, sm.t0, sm.y0, sm.y1);
        put(f, "rise", sm.rise_time, 1.0, "s,", "%.3f");
        put(f, " overshoot", sm.overshoot, 1.0, "%,", "%.1f");
        put(f, " settling", sm.settling_time, 1.0, "s,", "%.3f");
        put(f, " sse", sm.sse, 1e3, "mm,", "%.2f");
        put(f, " rms", sm.rms, 1e3, "mm,", "%.2f");
        put(f, " saturated", sm.sat_fraction, 100.0, "%", "%.1f");
        fputc('\n', f);
    }
    return reported;
}

/* ---- saved state (levitator/session.h): the windows, plain data ------------ */

size_t levc_metrics_state_size(const LevcMetrics *mm)
{
    return sizeof mm->cur + sizeof(MetricsStep) * (size_t)mm->n;
}

void levc_metrics_state_save(const LevcMetrics *mm, void *buf)
{
    unsigned char *p = buf;
    memcpy(p, &mm->cur, sizeof mm->cur);
    if (mm->n > 0)
        memcpy(p + sizeof mm->cur, mm->w, sizeof(MetricsStep) * (size_t)mm->n);
}

int levc_metrics_state_load(LevcMetrics *mm, const void *buf, size_t size)
{
    if (size != levc_metrics_state_size(mm))
        return -1;
    const unsigned char *p = buf;
    memcpy(&mm->cur, p, sizeof mm->cur);
    if (mm->n > 0)
        memcpy(mm->w, p + sizeof mm->cur, sizeof(MetricsStep) * (size_t)mm->n);
    return 0;
}
