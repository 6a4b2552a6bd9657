/* levitator — measured logs: a small YAML descriptor naming a data file of
 * columns (docs/design.md, "Measured logs").  Prefix: levs_log_
 *
 *     file: run1.txt          # CSV or whitespace columns; a non-numeric first line is a header
 *     period: 0.025           # s, when there is no t column
 *     columns: [y, u]         # t, y, u, omega, current, or - to skip
 *     units: {y: mm, u: percent}   # y: m | mm | cm; u: V | percent | duty | pwm8
 *     y_offset: 0.0           # m, added after the unit conversion
 *     y_sign: 1               # -1: y = y_offset - reading (a sensor looking down)
 *     rows: [0, -1]           # first and last data row used (negative: from the end)
 *     u_offset: 0             # input offset, in the log's input unit   (replay only)
 *     u_gain: 1               # input gain                              (replay only)
 *     delay: 0                # s, transport delay of the input          (replay only)
 *
 * Row k: y measured at t_k (k period, or the t column less its first used
 * value), before the input changes; u applied over [t_k, t_{k+1}).  The
 * model's input (V, the scene's unit; percent of motor.v_max and so on) is
 *     v = u_gain * unit(u - u_offset),
 * applied from t_k + delay. */
#ifndef LEV_SCENE_LOG_H
#define LEV_SCENE_LOG_H

#include "levitator/model.h"

#include <stdbool.h>
#include <stddef.h>

typedef enum LevLogUnitU {
    LEV_LOG_U_VOLTS = 0,  /* V, as the scene's motor.v_max */
    LEV_LOG_U_PERCENT,    /* 0..100 of motor.v_max */
    LEV_LOG_U_DUTY,       /* 0..1 of motor.v_max */
    LEV_LOG_U_PWM8        /* 0..255 of motor.v_max */
} LevLogUnitU;

typedef struct LevLog {
    char path[512];       /* the descriptor, as given */
    char data[1024];      /* the data file, resolved against the descriptor's folder */
    int n;                /* rows used, >= 1 */
    double *t;            /* s, n sample instants from 0, strictly increasing */
    double *y;            /* m, model height (units, sign, offset applied); NULL without a y column */
    double *u;            /* input in the log's unit, as read; NULL without a u column */
    double *omega;        /* rad/s, NULL without the column */
    double *current;      /* A, NULL without the column */
    int *line;            /* the data file's line of each used row */
    double period;        /* s, the descriptor's period (0 with a t column) */
    double y_scale;       /* m per unit of the y column (1, 1e-3, 1e-2) */
    double y_offset;      /* m */
    double y_sign;        /* +1 or -1 */
    LevLogUnitU u_unit;
    double u_offset;      /* log unit */
    double u_gain;        /* 1 */
    double delay;         /* s, >= 0 */
    int row_first, row_last;  /* as written in `rows` */
} LevLog;

/* Load the descriptor at path and its data file into *out.  Returns 0, or -1
 * with err "FILE:LINE: KEY: what is wrong" (the descriptor) or
 * "DATA:LINE: COLUMN: what is wrong" (the data file) and *out empty.
 * levs_log_free releases it. */
int levs_log_load(const char *path, LevLog *out, char *err, size_t err_size);
void levs_log_free(LevLog *log);

/* The model's input (V, the scene's unit) for a reading u of the log's input
 * unit, with input offset u_offset (log unit) and gain u_gain:
 *     v = u_gain * s (u - u_offset),  s = 1 (V), v_max/100, v_max, v_max/255. */
double levs_log_volts(LevLogUnitU unit, double v_max, double u, double u_offset, double u_gain);

/* The log's input as held samples (s, V) for input.type csv/log: sample k at
 * t_k + delay, value levs_log_volts(u_k); a first sample at t = 0 holds u_0
 * while a delay lasts.  Returns a malloc'd array of *n pairs, NULL (out of
 * memory, or a log without u). */
LevPair *levs_log_samples(const LevLog *log, double v_max, double u_offset, double u_gain,
                          double delay, int *n);

/* "V", "percent", "duty", "pwm8". */
const char *levs_log_unit_name(LevLogUnitU u);

#endif
