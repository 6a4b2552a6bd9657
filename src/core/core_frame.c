/* The plain picture description (levitator/draw.h): from a sample to a
 * LevrFrame, and the strip-chart history ring.  No GL, no ODE: part of the
 * core, which the renderer reads (docs/design.md, "Rendering pipeline"). */
#include "levitator/draw.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void levr_frame_fill(const LevModel *m, const LevSample *s, LevrFrame *f)
{
    f->tube_length = m->p.tube_length;
    f->tube_radius = m->p.tube_radius;
    f->sphere_radius = m->p.radius;
    for (int k = 0; k < 3; k++)
        f->sphere_pos[k] = s->pos[k];
    for (int k = 0; k < 4; k++)
        f->sphere_quat[k] = s->quat[k];
    f->fan_angle = s->fan_angle;
    f->contacts = s->contacts;
    f->t = s->t;
    f->v = s->v;
    f->v_max = m->p.v_max;
    f->omega = s->omega;
    f->y = s->y;
    f->setpoint = s->setpoint;
    f->n_history = 0;
    f->history_window = m->render.chart.window > 0 ? m->render.chart.window : LEV_HISTORY_WINDOW;
    snprintf(f->camera, sizeof f->camera, "%s", m->render.camera[0] ? m->render.camera : "split");
    f->v_cmd = s->v_cmd;
    f->i_a = s->i_a;
    f->i_max = m->p.i_max;
    f->sat_voltage = s->sat_voltage;
    f->sat_current = s->sat_current;
    f->chart = m->render.chart;
    if (!(f->chart.window > 0))
        f->chart.window = LEV_HISTORY_WINDOW;
    snprintf(f->model_label, sizeof f->model_label, "%s", lev_model_label(&m->p));
    for (int k = 0; k < 3; k++)
        f->contact_pos[k] = NAN;
    /* what v and omega are: the lag actuator (motor.model lag) is driven by
     * u in the input's unit (percent when motor.v_max = 100, FloatShield)
     * and its state a (m/s, in the omega slot) is the air speed; the PT2
     * motor (motor.model pt2, state [w', w]) is driven in V and turns the
     * fan (rad/s, shown in rpm).  Neither has an armature current (sim.c
     * reports 0) nor a current limit: only the DC motor has */
    bool lag = m->p.motor_model == LEV_MOTOR_LAG;
    bool no_current = m->p.motor_model != LEV_MOTOR_DC;
    snprintf(f->u_unit, sizeof f->u_unit, "%s", !lag ? "V" : m->p.v_max == 100.0 ? "%" : "");
    snprintf(f->u_symbol, sizeof f->u_symbol, "%s", lag ? "u" : "V");
    snprintf(f->act_label, sizeof f->act_label, "%s", lag ? "airspeed" : "fan");
    snprintf(f->act_unit, sizeof f->act_unit, "%s", lag ? "m/s" : "rpm");
    f->no_current = no_current;
    if (no_current) {
        f->i_a = NAN;
        f->i_max = 0;
        f->sat_current = false;
    }
}

unsigned levr_sample_events(const LevSample *s)
{
    return (s->contacts & LEVR_EV_CONTACTS) | (s->sat_voltage ? LEVR_EV_VLIMIT : 0u) |
           (s->sat_current ? LEVR_EV_ILIMIT : 0u);
}

void levr_span_init(LevrSpan *sp)
{
    for (int k = 0; k < 5; k++)
        sp->t_last[k] = -INFINITY;
    for (int k = 0; k < 3; k++)
        sp->wall_pos[k] = NAN;
}

void levr_span_push(LevrSpan *sp, const LevSample *s)
{
    unsigned ev = levr_sample_events(s);
    for (int k = 0; k < 5; k++)
        if (ev & (1u << k))
            sp->t_last[k] = s->t;
    if (ev & LEVR_EV_WALL)
        for (int k = 0; k < 3; k++)
            sp->wall_pos[k] = s->pos[k];
}

void levr_span_apply(const LevrSpan *sp, double t_from, LevrFrame *f)
{
    /* an event of a sample in (t_from, t]: the frame's interval (the sample
     * at t_from belongs to the previous frame) */
    unsigned ev = 0;
    for (int k = 0; k < 5; k++)
        if (sp->t_last[k] > t_from && sp->t_last[k] <= f->t)
            ev |= 1u << k;
    unsigned now = f->contacts;
    f->contacts |= ev & LEVR_EV_CONTACTS;
    f->sat_voltage = f->sat_voltage || (ev & LEVR_EV_VLIMIT);
    f->sat_current = f->sat_current || (ev & LEVR_EV_ILIMIT);
    /* the wall glow where the wall was touched (when not touching it now) */
    if ((ev & LEVR_EV_WALL) && !(now & LEVR_EV_WALL) && isfinite(sp->wall_pos[0]))
        for (int k = 0; k < 3; k++)
            f->contact_pos[k] = sp->wall_pos[k];
}

void levr_history_init(LevrHistory *h, double window_s)
{
    memset(h, 0, sizeof *h);
    h->window = window_s > 0 ? window_s : LEV_HISTORY_WINDOW;
    h->spacing = h->window / (LEV_HISTORY_MAX - 2);
    h->head = -1;
}

static void push(LevrHistory *h, double t, double y, double v, double sp, double vcmd, double i,
                 double r, unsigned ev)
{
    /* The newest slot holds the latest sample until it lies `spacing` after
     * the one before it; then it is kept and the next sample opens a new
     * slot.  Kept samples are thus >= spacing apart (ceil(spacing / dt) steps:
     * 5 ms at dt = 1 ms for a 5 s window), and the ring's 1023 intervals span
     * >= 1023 / 1022 window: the chart reaches its left edge at every dt.
     * (Testing the incoming sample instead kept the last one *before* the
     * spacing: 4 ms at dt = 1 ms, a 4.1 s chart.) */
    int prev = h->n >= 2 ? (h->head + LEV_HISTORY_MAX - 1) % LEV_HISTORY_MAX : -1;
    int open_new;
    if (h->n == 0) {
        h->head = 0;
        h->n = 1;
        open_new = 0;
    } else if (t < h->t[h->head] || h->n == 1) {
        /* time went back (a new run in the same ring): a new slot; the
         * first sample is kept: it starts the chart */
        open_new = 1;
    } else {
        open_new = h->t[h->head] - h->t[prev] >= h->spacing;
    }
    if (open_new) {
        h->head = (h->head + 1) % LEV_HISTORY_MAX;
        if (h->n < LEV_HISTORY_MAX)
            h->n++;
        h->ev[h->head] = 0;
    }
    /* the slot's events: every sample folded into it, so a 2 ms bounce
     * survives the thinning to 5 ms */
    h->ev[h->head] |= ev;
    h->t[h->head] = t;
    h->y[h->head] = y;
    h->v[h->head] = v;
    h->sp[h->head] = sp;
    h->vcmd[h->head] = vcmd;
    h->i[h->head] = i;
    h->r[h->head] = r;
}

void levr_history_push(LevrHistory *h, double t, double y, double v)
{
    push(h, t, y, v, NAN, NAN, NAN, NAN, 0);
}

void levr_history_push_sample(LevrHistory *h, const LevSample *s)
{
    push(h, s->t, s->y, s->v, s->setpoint, s->v_cmd, s->i_a, s->radial, levr_sample_events(s));
}

void levr_history_fill(const LevrHistory *h, LevrFrame *f)
{
    f->history_window = h->window;
    f->n_history = 0;
    if (h->n == 0)
        return;
    double t_new = h->t[h->head];
    int count = 0;   /* samples (newest backwards) inside the window */
    while (count < h->n) {
        int i = (h->head - count + LEV_HISTORY_MAX) % LEV_HISTORY_MAX;
        if (t_new - h->t[i] > h->window)
            break;
        count++;
    }
    if (count < h->n)   /* one sample before the window: the line reaches the left edge */
        count++;
    for (int k = 0; k < count; k++) {
        int i = (h->head - (count - 1 - k) + LEV_HISTORY_MAX) % LEV_HISTORY_MAX;
        f->hist_t[k] = h->t[i];
        f->hist_y[k] = h->y[i];
        f->hist_v[k] = h->v[i];
        f->hist_sp[k] = h->sp[i];
        f->hist_vcmd[k] = h->vcmd[i];
        f->hist_i[k] = h->i[i];
        f->hist_r[k] = h->r[i];
        f->hist_ev[k] = h->ev[i];
    }
    f->n_history = count;
}

/* Linear between the samples (s, m) of a log, NaN outside [t_0, t_n-1]. */
static double measured_at(const LevPair *s, int n, double t)
{
    if (n < 1 || !(t >= s[0].t - 1e-9) || !(t <= s[n - 1].t + 1e-9))
        return NAN;
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (s[mid].t <= t)
            lo = mid;
        else
            hi = mid;
    }
    if (hi == lo || s[hi].t <= s[lo].t)
        return s[lo].value;
    double u = (t - s[lo].t) / (s[hi].t - s[lo].t);
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    return s[lo].value + u * (s[hi].value - s[lo].value);
}

void levr_frame_measured(const LevModel *m, LevrFrame *f)
{
    f->has_measured = m->n_measured_render > 0;
    f->measured_y = NAN;
    for (int k = 0; k < f->n_history; k++)
        f->hist_meas[k] = NAN;
    if (!f->has_measured)
        return;
    f->measured_y = measured_at(m->measured_render, m->n_measured_render, f->t);
    for (int k = 0; k < f->n_history; k++)
        f->hist_meas[k] = measured_at(m->measured_render, m->n_measured_render, f->hist_t[k]);
}
