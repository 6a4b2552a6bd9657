/* levitator — the state of a plant that is not the 3-D world (the linear
 * plants, src/run/run_linear.c; the 1-D plant, src/run/run_plant1d.c). */
#ifndef LEV_RUN_PLANT_STATE_H
#define LEV_RUN_PLANT_STATE_H

#include "levitator/model.h"
#include "core/core_motor.h"

#include <stdbool.h>
#include <stddef.h>

/* What the linear and the 1-D plants keep alike: the motor's hold and
 * driver, the voltage of the step that starts now, the flags, the fan's
 * angle and the step count. */
typedef struct LevPlantDrive {
    LevMotorZoh zoh;
    double v, v_cmd;        /* V, for the step that starts now */
    bool sat_voltage, sat_current;
    unsigned contacts;
    double fan_angle;       /* rad */
    long n;
} LevPlantDrive;

/* The voltage of step n: the open-loop input at t = n dt (a hair past it,
 * so that a step of the input at t is taken) through the driver
 * (lev_motor_drive: supply and current limit) at motor state x. */
void lev_plant_drive_choose(const LevModel *m, LevPlantDrive *d, const double *x);

/* A zeroed state of `size` bytes whose LevMotorZoh at byte offset zoh_at
 * (offsetof, e.g. of d.zoh) holds the motor discretized at m->dt, the same zero-order hold
 * as the simulator (lev_motor_zoh).  malloc'd (the plant's destroy frees
 * it), or NULL with err: "sim: out of memory", or "SCENE: motor: cannot
 * discretize the motor at dt = DT s" (a bad scene). */
void *lev_plant_state_new(const LevModel *m, size_t size, size_t zoh_at, char *err,
                          size_t err_size);

#endif
