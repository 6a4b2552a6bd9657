/* levitator — the C plugin ABI for your own controller (input.type plugin).
 *
 * A plugin is a shared object exporting one symbol, lev_controller_plugin,
 * that returns a pointer to a static LevCtrlPlugin.  The simulator calls
 *     self = create(sample_period, params, err, err_size)   once, before the run
 *     u = step(self, &sample)                               once per sample period
 *     destroy(self)                                         once, after the run
 * where params is the scene's input.params mapping as "kp=1.5 ki=1" (scene
 * order, one space, %.17g; "" without params), sample_period is in seconds
 * (input.sample_period rounded to a whole number of physics steps), and
 * create returns NULL with a message in err to refuse the parameters.  The
 * sample carries the height the scene's sensor model measured, the setpoint
 * of input.setpoints and the voltage applied over the last sample period;
 * step returns the commanded voltage (clamped to [0, motor.v_max] by the
 * simulator, held until the next sample).  A NaN or infinite command stops
 * the run (exit 1).  See docs/design.md, "Inputs and controllers".
 *
 * The ABI grows only by adding fields at the end of LevCtrlSample and
 * bumping LEV_CONTROLLER_ABI; a plugin whose abi differs is refused. */
#ifndef LEVITATOR_CONTROLLER_H
#define LEVITATOR_CONTROLLER_H

#include "levitator/export.h"

#include <stddef.h>

#define LEV_CONTROLLER_ABI 1
typedef struct LevCtrlSample {
    double t;         /* s, sample time */
    double y;         /* m, measured height: the scene's sensor model applied */
    double setpoint;  /* m */
    double v_prev;    /* V, voltage applied over the last sample period */
} LevCtrlSample;
typedef struct LevCtrlPlugin {
    int abi;          /* LEV_CONTROLLER_ABI */
    void *(*create)(double sample_period, const char *params, char *err, size_t err_size);
    double (*step)(void *self, const LevCtrlSample *s);   /* commanded voltage */
    void (*destroy)(void *self);
} LevCtrlPlugin;
/* the one symbol a plugin exports (the plugin defines it, not the library) */
LEV_API const LevCtrlPlugin *lev_controller_plugin(void);

#endif
