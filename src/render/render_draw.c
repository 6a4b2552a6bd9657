/* The plain picture description: from a sample to a LevrFrame, and the
 * strip-chart history ring.  No GL, no ODE. */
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
    f->history_window = LEV_HISTORY_WINDOW;
    snprintf(f->camera, sizeof f->camera, "%s", m->render.camera[0] ? m->render.camera : "split");
}

void levr_history_init(LevrHistory *h, double window_s)
{
    memset(h, 0, sizeof *h);
    h->window = window_s > 0 ? window_s : LEV_HISTORY_WINDOW;
    h->spacing = h->window / (LEV_HISTORY_MAX - 2);
    h->head = -1;
}

void levr_history_push(LevrHistory *h, double t, double y, double v)
{
    /* The newest slot is overwritten until it lies `spacing` after the one
     * before it: the chart always ends at the current sample. */
    int prev = h->n >= 2 ? (h->head + LEV_HISTORY_MAX - 1) % LEV_HISTORY_MAX : -1;
    if (h->n == 0 || (prev >= 0 && t - h->t[prev] < h->spacing && t >= h->t[h->head])) {
        if (h->n == 0) {
            h->head = 0;
            h->n = 1;
        }
    } else {
        h->head = (h->head + 1) % LEV_HISTORY_MAX;
        if (h->n < LEV_HISTORY_MAX)
            h->n++;
    }
    h->t[h->head] = t;
    h->y[h->head] = y;
    h->v[h->head] = v;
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
    }
    f->n_history = count;
}
