/* Step-response metrics of a closed-loop run, and the end-of-run summary. */
#include "levitator/control.h"

#include <math.h>

int levc_step_metrics(const double *t, const double *y, const bool *sat, int n, double t0,
                      double y0, double y1, LevStepMetrics *out)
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

/* Print one metric, "-" when not defined. */
static void put(FILE *f, const char *name, double v, double scale, const char *unit, const char *fmt)
{
    fprintf(f, "%s ", name);
    if (isnan(v))
        fputs("-", f);
    else
        fprintf(f, fmt, v * scale);
    fprintf(f, " %s", unit);
}

int levc_summary_write(const LevModel *m, const double *t, const double *y, const bool *sat,
                       int n, FILE *f)
{
    const LevInputSpec *in = &m->input;
    int reported = 0;
    if (n < 2)
        return 0;
    /* steps: (time, from, to); the first from initial.y */
    int ns = in->n_setpoints;
    for (int k = 0; k < ns; k++) {
        double t0 = in->setpoints[k].t;
        double y0 = k == 0 ? m->init.y : in->setpoints[k - 1].value;
        double y1 = in->setpoints[k].value;
        double tend = k + 1 < ns ? in->setpoints[k + 1].t : INFINITY;
        if (fabs(y1 - y0) < 1e-12 || t0 > t[n - 1])
            continue;
        int i0 = 0;
        while (i0 < n && t[i0] < t0 - 1e-12)
            i0++;
        int i1 = i0;
        while (i1 < n && t[i1] < tend - 1e-12)
            i1++;
        LevStepMetrics sm;
        if (levc_step_metrics(t + i0, y + i0, sat ? sat + i0 : NULL, i1 - i0, t0, y0, y1, &sm) != 0)
            continue;
        reported++;
        fprintf(f, "control: step %d at %.3f s: %.4f -> %.4f m: ", reported, t0, y0, y1);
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
