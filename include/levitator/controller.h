/* levitator — the C plugin ABI for your own controller (input.type plugin).
 *
 * A plugin is a shared object exporting one function, lev_controller_plugin,
 * that returns a pointer to a static LevCtrlPlugin.  The simulator calls
 *     self = create2(&facts, params, err, err_size)         once, before the run
 *            (ABI 1, or ABI 2 with create2 NULL: create(sample_period, params, ...))
 *     u = step(self, &sample)                               once per sample period
 *     destroy(self)                                         once, after the run
 * where params is the scene's input.params mapping as "kp=1.5 ki=1" (scene
 * order, one space, %.17g; "" without params; the words hover, v_max, ...
 * already replaced by numbers: docs/design.md, "Inputs and controllers"),
 * sample_period is in seconds (input.sample_period rounded to a whole number
 * of physics steps), and create returns NULL with a message in err to refuse
 * the parameters.  facts carries what the scene knows (LevCtrlFacts): the
 * nominal design model, not the perturbed plant of a sweep.  The sample
 * carries the height the scene's sensor model measured, the setpoint of
 * input.setpoints and the voltage applied over the last sample period; step
 * returns the commanded voltage (clamped to [0, motor.v_max] by the
 * simulator, held until the next sample).  A NaN or infinite command stops
 * the run (exit 1).
 *
 * The ABI grows only by adding fields at the end of the structs and bumping
 * LEV_CONTROLLER_ABI; the simulator accepts every ABI from 1 to
 * LEV_CONTROLLER_ABI (an ABI 1 plugin is read as the first four fields of
 * LevCtrlPlugin) and refuses others.  The facts are valid during create2
 * only (copy what you need). */
#ifndef LEVITATOR_CONTROLLER_H
#define LEVITATOR_CONTROLLER_H

#include "levitator/export.h"

#include <stddef.h>

#define LEV_CONTROLLER_ABI 2
typedef struct LevCtrlSample {
    double t;         /* s, sample time */
    double y;         /* m, measured height: the scene's sensor model applied */
    double setpoint;  /* m */
    double v_prev;    /* V, voltage applied over the last sample period */
} LevCtrlSample;

/* ABI 2: the scene's facts, from the design model (the scene's parameters
 * with its design: section applied, before a sweep's plant-only
 * perturbations).  The linear model is analyze --json's (the correct
 * Jacobian at hover, deviations from hover):
 *     x' = A x + B u,  y = C x + D u,
 *     x = [i_a - i* (A), omega - w* (rad/s), y (m), vy (m/s)]  (motor.model pt2:
 *         x[0] = omega' (rad/s^2)),  u = [v - v* (V), g - gravity (m/s^2)].
 * Any height is an equilibrium (y is a free integrator), so it is the model
 * at every set-point. */
typedef struct LevCtrlFacts {
    size_t size;             /* sizeof(LevCtrlFacts) as the simulator built it */
    double dt;               /* s, physics step */
    double sample_period;    /* s, the controller's period (as create's argument) */
    double v_max;            /* V, motor.v_max: commands are clamped to [0, v_max] */
    double i_max;            /* A, motor.i_max (0: no current limit) */
    double v_hover;          /* V, the hover voltage v* */
    double omega_hover;      /* rad/s, w* */
    double i_hover;          /* A, i* (0 for motor.model pt2) */
    double setpoint;         /* m, the first set-point (initial.y without a schedule) */
    double A[4][4];          /* (4 x 4) 1/s */
    double B[4][2];          /* (4 x 2) columns: voltage, gravity */
    double C[4];             /* (1 x 4) output: the height y */
    double D[2];             /* (1 x 2) */
} LevCtrlFacts;

typedef struct LevCtrlPlugin {
    int abi;          /* LEV_CONTROLLER_ABI (1 or 2) */
    void *(*create)(double sample_period, const char *params, char *err, size_t err_size);
    double (*step)(void *self, const LevCtrlSample *s);   /* commanded voltage */
    void (*destroy)(void *self);
    /* ABI 2 (not read for abi 1): used instead of create when not NULL */
    void *(*create2)(const LevCtrlFacts *facts, const char *params, char *err, size_t err_size);
} LevCtrlPlugin;
/* the one symbol a plugin exports (the plugin defines it, not the library) */
LEV_API const LevCtrlPlugin *lev_controller_plugin(void);

#endif
