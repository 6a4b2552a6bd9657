/* levitator — the state of a plant that is not the 3-D world (the linear
 * plants, src/run/run_linear.c; the 1-D plant, src/run/run_plant1d.c). */
#ifndef LEV_RUN_PLANT_STATE_H
#define LEV_RUN_PLANT_STATE_H

#include "levitator/model.h"

#include <stddef.h>

/* A zeroed state of `size` bytes whose LevMotorZoh at byte offset zoh_at
 * (offsetof) holds the motor discretized at m->dt, the same zero-order hold
 * as the simulator (lev_motor_zoh).  malloc'd (the plant's destroy frees
 * it), or NULL with err: "sim: out of memory", or "SCENE: motor: cannot
 * discretize the motor at dt = DT s" (a bad scene). */
void *lev_plant_state_new(const LevModel *m, size_t size, size_t zoh_at, char *err,
                          size_t err_size);

#endif
