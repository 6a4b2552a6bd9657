/* Contact and saturation events (see run_events.h). */
#include "run/run_events.h"

#include "run/run_csv.h"

#include <math.h>
#include <stdlib.h>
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
    /* the first five columns are the original contract; the rest were added at
     * the end: duration (s), the peak penetration in micrometres, the contacts
     * merged into the event */
    fputs("start,end,kind,impact_speed,peak_penetration,duration,peak_penetration_um,contacts\n",
          e->out.fp);
    return 0;
}

static void write_row(LevEventLog *e, const LevEventRow *r)
{
    char line[320], *p = line;
    p += lev_fmt_fixed(p, r->start, 7); *p++ = ',';
    p += lev_fmt_fixed(p, r->end, 7);   *p++ = ',';
    p += sprintf(p, "%s,", KIND_NAMES[r->kind]);
    if (r->kind <= LEV_EV_CAP) {
        p += lev_fmt_fixed(p, r->impact, 6); *p++ = ',';
        p += lev_fmt_fixed(p, r->peak, 9);   *p++ = ',';
    } else {
        *p++ = ',';
        *p++ = ',';
    }
    p += lev_fmt_fixed(p, r->held, 7); *p++ = ',';
    if (r->kind <= LEV_EV_CAP)
        p += lev_fmt_fixed(p, r->peak * 1e6, 3);
    *p++ = ',';
    p += sprintf(p, "%ld\n", r->contacts);
    if (fwrite(line, 1, (size_t)(p - line), e->out.fp) != (size_t)(p - line))
        e->failed = true;
}

static int row_cmp(const void *a, const void *b)
{
    const LevEventRow *x = a, *y = b;
    if (x->start != y->start)
        return x->start < y->start ? -1 : 1;
    return x->kind - y->kind;
}

/* Write the finished rows that start before `before` (the earliest start of
 * an event still open; events yet to come start after the current sample,
 * so with none open every finished row can go), in start order. */
static void flush_rows(LevEventLog *e, double before)
{
    if (e->n_rows == 0)
        return;
    qsort(e->rows, e->n_rows, sizeof *e->rows, row_cmp);
    size_t k = 0;
    while (k < e->n_rows && e->rows[k].start < before)
        write_row(e, &e->rows[k++]);
    memmove(e->rows, e->rows + k, (e->n_rows - k) * sizeof *e->rows);
    e->n_rows -= k;
}

/* The open event of kind k is over (its end: end_at[k]): queue its row. */
static void finish_event(LevEventLog *e, int k)
{
    double t_end = e->end_at[k];
    e->open[k] = false;
    e->active[k] = false;
    if (!e->writing)
        return;
    if (e->n_rows == e->cap_rows) {
        size_t nc = e->cap_rows ? 2 * e->cap_rows : 64;
        LevEventRow *r = realloc(e->rows, nc * sizeof *r);
        if (!r) {
            e->failed = true;
            return;
        }
        e->rows = r;
        e->cap_rows = nc;
    }
    e->rows[e->n_rows++] = (LevEventRow){e->start[k], t_end, e->impact[k], e->peak[k],
                                         e->held[k], e->merged[k], k};
}

/* The earliest start of an open event, or infinity when none is open. */
static double earliest_open(const LevEventLog *e)
{
    double t = INFINITY;
    for (int k = 0; k < LEV_EV_KINDS; k++)
        if (e->open[k] && e->start[k] < t)
            t = e->start[k];
    return t;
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
    /* the time of the sample before: a run of samples from this one covers
     * the steps from it on (run_events.h) */
    double t_prev = e->samples > 0 ? e->t_last : s->t;
    e->samples++;
    e->t_last = s->t;
    if (s->y < e->y_min) e->y_min = s->y;
    if (s->y > e->y_max) e->y_max = s->y;
    bool finished = false;
    for (int k = 0; k < LEV_EV_KINDS; k++) {
        const bool contact = k <= LEV_EV_CAP;
        /* the gap after the last contact has passed: the event is over.  (The
         * 1e-9 s slack keeps a gap of exactly LEV_EVENT_MERGE_GAP in whole
         * steps from depending on rounding.) */
        if (e->open[k] && !e->active[k] &&
            (!contact || s->t - e->last_end[k] >= LEV_EVENT_MERGE_GAP - 1e-9)) {
            finish_event(e, k);
            finished = true;
        }
        if (on[k] && !e->active[k]) {
            e->active[k] = true;
            if (e->open[k]) {
                e->merged[k]++;          /* back within the gap: the same event */
            } else {
                e->open[k] = true;
                e->start[k] = t_prev;
                e->held[k] = 0.0;
                e->count[k]++;
                e->impact[k] = contact ? s->normal_speed[k] : 0.0;
                e->peak[k] = 0.0;
                e->merged[k] = 1;
            }
        } else if (!on[k] && e->active[k]) {
            e->active[k] = false;
            e->last_end[k] = s->t;
            if (!contact) {
                finish_event(e, k);
                finished = true;
            }
        }
        if (on[k]) {
            e->end_at[k] = s->t;
            if (e->samples > 1) {   /* the sample describes the step that ended at s->t */
                e->time_in[k] += e->dt;
                e->held[k] += e->dt;
            }
            if (contact) {
                if (s->depth[k] > e->peak[k]) e->peak[k] = s->depth[k];
                if (s->depth[k] > e->peak_all[k]) e->peak_all[k] = s->depth[k];
            }
        }
    }
    if (finished && e->writing)
        flush_rows(e, earliest_open(e));
    return 0;   /* a failure is reported by lev_events_finish */
}

int lev_events_close(LevEventLog *e, char *err, size_t n)
{
    for (int k = 0; k < LEV_EV_KINDS; k++)
        if (e->open[k])
            finish_event(e, k);
    if (!e->writing)
        return 0;
    flush_rows(e, INFINITY);
    free(e->rows);
    e->rows = NULL;
    if (e->failed) {
        lev_outfile_abort(&e->out);
        e->writing = false;
        snprintf(err, n, "%s: out of memory or write failed", e->out.path);
        return -1;
    }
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
    free(e->rows);
    e->rows = NULL;
    e->writing = false;
}
