/* Contact and saturation events of a run, and the end-of-run statistics.
 *
 * An event is a maximal interval of samples in which one condition holds:
 * contact with the grille, the wall or the cap, or the voltage or current
 * saturated. It starts at the first sample that shows it and ends at the first
 * that does not (or at the end of the run). For contacts it records the
 * approach speed at the first contact (m/s) and the peak penetration (m). */
#ifndef LEV_RUN_EVENTS_H
#define LEV_RUN_EVENTS_H

#include "levitator/sim.h"
#include "util/util_outfile.h"

typedef enum LevEventKind {
    LEV_EV_GRILLE = 0, LEV_EV_WALL, LEV_EV_CAP, LEV_EV_VOLTAGE, LEV_EV_CURRENT, LEV_EV_KINDS
} LevEventKind;

typedef struct LevEventLog {
    /* the events CSV (optional) */
    bool       writing;
    LevOutFile out;
    /* open events */
    bool   active[LEV_EV_KINDS];
    double start[LEV_EV_KINDS];       /* s */
    double impact[LEV_EV_KINDS];      /* m/s */
    double peak[LEV_EV_KINDS];        /* m */
    /* statistics */
    double dt;                        /* s */
    double t_last;                    /* s */
    long   count[LEV_EV_KINDS];       /* events begun */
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
