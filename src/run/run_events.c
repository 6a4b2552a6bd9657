/* Contact and saturation events (see events.h). */
#include "run/run_events.h"

#include "run/run_csv.h"

#include <math.h>
#include <string.h>

static const char *const KIND_NAMES[LEV_EV_KINDS] = {"grille", "wall", "cap", "voltage", "current"};

const char *lev_event_kind_name(LevEventKind k) { return KIND_NAMES[k]; }

int lev_events_create(LevEventLog *e, const LevModel *m, const char *path, char *err, size_t n)
{
    memset(e, 0, sizeof *e);
    e->dt = m->dt;
    e->y_min = INFINITY;
    e->y_max = -INFINITY;
    if (!path)
        return 0;
    if (lev_outfile_open(&e->out, path, err, n) != 0)
        return -1;
    e->writing = true;
    fputs("start,end,kind,impact_speed,peak_penetration\n", e->out.fp);
    return 0;
}

static void close_event(LevEventLog *e, int k, double t_end)
{
    e->active[k] = false;
    if (!e->writing)
        return;
    char line[256], *p = line;
    p += lev_fmt_fixed(p, e->start[k], 7); *p++ = ',';
    p += lev_fmt_fixed(p, t_end, 7);       *p++ = ',';
    p += sprintf(p, "%s,", KIND_NAMES[k]);
    if (k <= LEV_EV_CAP) {
        p += lev_fmt_fixed(p, e->impact[k], 6); *p++ = ',';
        p += lev_fmt_fixed(p, e->peak[k], 9);
    } else {
        *p++ = ',';
    }
    *p++ = '\n';
    fwrite(line, 1, (size_t)(p - line), e->out.fp);
}

int lev_events_observe(LevEventLog *e, const LevSample *s)
{
    bool on[LEV_EV_KINDS] = {
        (s->contacts & LEV_CONTACT_GRILLE) != 0,
        (s->contacts & LEV_CONTACT_WALL) != 0,
        (s->contacts & LEV_CONTACT_CAP) != 0,
        s->sat_voltage,
        s->sat_current,
    };
    e->samples++;
    e->t_last = s->t;
    if (s->y < e->y_min) e->y_min = s->y;
    if (s->y > e->y_max) e->y_max = s->y;
    for (int k = 0; k < LEV_EV_KINDS; k++) {
        if (on[k] && !e->active[k]) {
            e->active[k] = true;
            e->start[k] = s->t;
            e->count[k]++;
            e->impact[k] = k <= LEV_EV_CAP ? s->normal_speed[k] : 0.0;
            e->peak[k] = 0.0;
        } else if (!on[k] && e->active[k]) {
            close_event(e, k, s->t);
        }
        if (on[k]) {
            if (e->samples > 1)   /* the sample describes the step that ended at s->t */
                e->time_in[k] += e->dt;
            if (k <= LEV_EV_CAP) {
                if (s->depth[k] > e->peak[k]) e->peak[k] = s->depth[k];
                if (s->depth[k] > e->peak_all[k]) e->peak_all[k] = s->depth[k];
            }
        }
    }
    return 0;
}

int lev_events_close(LevEventLog *e, char *err, size_t n)
{
    for (int k = 0; k < LEV_EV_KINDS; k++)
        if (e->active[k])
            close_event(e, k, e->t_last);
    if (!e->writing)
        return 0;
    if (lev_outfile_close(&e->out, err, n) != 0) {
        e->writing = false;   /* the temporary file is gone */
        return -1;
    }
    return 0;
}

int lev_events_commit(LevEventLog *e, char *err, size_t n)
{
    if (!e->writing)
        return 0;
    e->writing = false;
    return lev_outfile_rename(&e->out, err, n);
}

int lev_events_finish(LevEventLog *e, char *err, size_t n)
{
    if (lev_events_close(e, err, n) != 0)
        return -1;
    return lev_events_commit(e, err, n);
}

void lev_events_abort(LevEventLog *e)
{
    if (e->writing)
        lev_outfile_abort(&e->out);
    e->writing = false;
}
