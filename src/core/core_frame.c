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
}

void levr_history_init(LevrHistory *h, double window_s)
{
    memset(h, 0, sizeof *h);
    h->window = window_s > 0 ? window_s : LEV_HISTORY_WINDOW;
    h->spacing = h->window / (LEV_HISTORY_MAX - 2);
    h->head = -1;
}

static void push(LevrHistory *h, double t, double y, double v, double sp, double vcmd, double i,
                 double r)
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
    }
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
    push(h, t, y, v, NAN, NAN, NAN, NAN);
}

void levr_history_push_sample(LevrHistory *h, const LevSample *s)
{
    push(h, s->t, s->y, s->v, s->setpoint, s->v_cmd, s->i_a, s->radial);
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
    }
    f->n_history = count;
}
