/* Contact and saturation events of a run, and the end-of-run statistics.
 *
 * An event is a maximal run of samples in which one condition holds:
 * contact with the grille, the wall or the cap, or the voltage or current
 * saturated.  One definition of its interval serves the events CSV and the
 * summary (docs/design.md, "Events CSV"): a sample stands for the step that
 * ended at its time (the sample at t = 0 for none), so a run of samples
 * k0..k1 covers (t[k0 - 1], t[k1]]: start = t[k0 - 1] (t[0] when k0 = 0),
 * end = t[k1], the last sample that shows it; duration = the steps in it
 * that show it, dt each (= end - start unless contacts were merged), and
 * the summary's time is the sum of the durations.  Contacts of one kind separated
 * by less than LEV_EVENT_MERGE_GAP are one event (a sphere rolling along the
 * wall touches and leaves it every few steps): it records the approach speed
 * at its first contact (m/s), the peak penetration over all its contacts (m)
 * and how many contacts it merged.  Rows are written sorted by start time
 * (then by kind), so an event is held until no earlier one can still come. */
#ifndef LEV_RUN_EVENTS_H
#define LEV_RUN_EVENTS_H

#include "levitator/sim.h"
#include "util/util_outfile.h"

typedef enum LevEventKind {
    LEV_EV_GRILLE = 0, LEV_EV_WALL, LEV_EV_CAP, LEV_EV_VOLTAGE, LEV_EV_CURRENT, LEV_EV_KINDS
} LevEventKind;

/* s: contacts closer than this in time are one event (docs/design.md, "Events CSV") */
#define LEV_EVENT_MERGE_GAP 0.010

/* A finished event waiting to be written in start order. */
typedef struct LevEventRow {
    double start, end;      /* s */
    double impact, peak;    /* m/s, m (contacts) */
    double held;            /* s, time the condition held within start..end */
    long contacts;          /* contacts merged (contacts; 1 for saturation) */
    int kind;
} LevEventRow;

typedef struct LevEventLog {
    /* the events CSV (optional) */
    bool       writing;
    LevOutFile out;
    /* open events: active = the condition holds now; open = an event not yet
     * finished (active, or within the merge gap after its last contact) */
    bool   active[LEV_EV_KINDS];
    bool   open[LEV_EV_KINDS];
    double start[LEV_EV_KINDS];       /* s */
    double last_end[LEV_EV_KINDS];    /* s, first sample after the last contact of the open event
                                       * (the merge gap is counted from it) */
    double end_at[LEV_EV_KINDS];      /* s, last sample that showed the open event */
    double held[LEV_EV_KINDS];        /* s, steps of the open event that showed it */
    double impact[LEV_EV_KINDS];      /* m/s */
    double peak[LEV_EV_KINDS];        /* m */
    long   merged[LEV_EV_KINDS];      /* contacts in the open event */
    /* finished events not yet written (sorted by start when flushed) */
    LevEventRow *rows;
    size_t n_rows, cap_rows;
    bool   failed;                    /* out of memory or a write failed */
    /* statistics */
    double dt;                        /* s */
    double t_last;                    /* s */
    long   count[LEV_EV_KINDS];       /* events begun (merged contacts count once) */
    double time_in[LEV_EV_KINDS];     /* s, sum over samples of dt while active */
    double y_min, y_max;              /* m */
    double peak_all[LEV_EV_KINDS];    /* m, deepest penetration seen */
    long   samples;
} LevEventLog;

/* path NULL: statistics only. */
int  lev_events_create(LevEventLog *e, const LevModel *m, const char *path, char *err, size_t n);
int  lev_events_observe(LevEventLog *e, const LevSample *s);
/* Close open events at the last sample's time and commit the file. */
int  lev_events_finish(LevEventLog *e, char *err, size_t n);
/* lev_events_finish in two halves (util_outfile.h, lev_outfile_close): the
 * open events ended and the file closed (its temporary kept), then renamed
 * into place.  lev_events_abort after either removes the temporary. */
int  lev_events_close(LevEventLog *e, char *err, size_t n);
int  lev_events_commit(LevEventLog *e, char *err, size_t n);
void lev_events_abort(LevEventLog *e);

const char *lev_event_kind_name(LevEventKind k);

#endif
