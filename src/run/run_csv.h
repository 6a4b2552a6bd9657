/* The run's CSV (docs/design.md, "Interface contract"): header, then one row per output.csv_period
 * starting at t = 0. Columns:
 *   t,v,i_a,omega,y,vy            the contract (s, V applied, A, rad/s, m, m/s)
 *   v_cmd,x,z                     V commanded; m, horizontal centre position
 *   grille,wall,cap               1 when in contact during the last step
 *   setpoint,y_meas,u,xhat_i_a,xhat_omega,xhat_y,xhat_vy   closed loop only
 *   y_measured                    open loop with a sensor (sensor.*): m, the reading */
#ifndef LEV_RUN_CSV_H
#define LEV_RUN_CSV_H

#include "levitator/sim.h"
#include "util/util_fmt.h"   /* lev_fmt_fixed, lev_no_negzero */
#include "util/util_outfile.h"

typedef struct LevCsvWriter {
    LevOutFile out;
    double period;       /* s, 0 = every sample */
    double next;         /* s, time of the next row */
    double half_dt;      /* s */
    bool   closed_loop;
    bool   y_measured;   /* open loop with a sensor: the y_measured column */
    bool   extra;        /* output.extra_columns */
    long   rows;
} LevCsvWriter;

int  lev_csv_create(LevCsvWriter *w, const LevModel *m, const char *path, char *err, size_t n);
int  lev_csv_observe(LevCsvWriter *w, const LevSample *s);
int  lev_csv_finish(LevCsvWriter *w, char *err, size_t n);    /* commit the file */
void lev_csv_abort(LevCsvWriter *w);

#endif
