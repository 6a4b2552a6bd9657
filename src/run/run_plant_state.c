/* The state of the linear and the 1-D plants: allocated zeroed, with the
 * motor's zero-order hold at the model's step (run_plant_state.h). */
#include "run/run_plant_state.h"
#include "core/core_input.h"
#include "core/core_motor.h"

#include <stdio.h>
#include <stdlib.h>

void *lev_plant_state_new(const LevModel *m, size_t size, size_t zoh_at, char *err,
                          size_t err_size)
{
    unsigned char *r = calloc(1, size);
    if (!r) {
        snprintf(err, err_size, "sim: out of memory");
        return NULL;
    }
    if (lev_motor_zoh(&m->p, m->dt, (LevMotorZoh *)(void *)(r + zoh_at)) != 0) {
        snprintf(err, err_size, "%s: motor: cannot discretize the motor at dt = %g s", m->source,
                 m->dt);
        free(r);
        return NULL;
    }
    return r;
}

void lev_plant_drive_choose(const LevModel *m, LevPlantDrive *d, const double *x)
{
    double t = (double)d->n * m->dt;
    d->v_cmd = lev_input_open_loop(&m->input, t + 1e-6 * m->dt);
    d->v = lev_motor_drive(&d->zoh, &m->p, x, d->v_cmd, &d->sat_voltage, &d->sat_current);
}
