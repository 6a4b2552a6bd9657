/* levitator — the built-in laws' state, shared by control.c (create, command,
 * saved state) and the law files control_pid.c and control_lqr.c (not public).
 * Those two call only control_util.c; control.c calls them (no cycle:
 * tests/cli/test_layers.sh). */
#ifndef LEV_CONTROL_BUILTIN_H
#define LEV_CONTROL_BUILTIN_H

#include "levitator/control.h"

#include <stdbool.h>

/* What a built-in law changes as it runs: saved and restored as it is
 * (levc_state_save/load, with the sampler's state after it). */
typedef struct LevcDyn {
    /* PID */
    double integ;                /* V, ki * integral of the error */
    double dfilt;                /* m/s, filtered -dy/dt */
    double y_prev;               /* m */
    /* state feedback */
    double xhat[LEVC_NX];        /* [omega - w_h, y, vy] */
    double chain[LEVC_MAX_DELAY];/* m, estimated heights 1 .. nd samples ago */
    double z;                    /* m s, integral of (y_meas - setpoint), shifted by the set-point weight */
    double sp_prev;              /* m, the setpoint at the last sample */
    bool started;                /* the law has run once */
} LevcDyn;

struct LevcController {
    LevInputType type;
    bool sf;                     /* state feedback (else PID) */
    LevcDesign d;
    LevcSampler *smp;            /* sensor, setpoints, sample clock, held command */
    double v_hover;              /* V */
    double v_max;                /* V */
    double R_ohm, k_v;           /* ohm, V s/rad: for the quasi-static current estimate */
    double T;                    /* s, controller period */
    LevcDyn dyn;                 /* what the laws change (saved with levc_state_save) */
};

/* One PID sample: the command u (V, before saturation) from the setpoint sp
 * and the reading ym (m); updates the integral and the filtered derivative
 * (control_pid.c). */
double levc_pid_sample(LevcController *c, const LevModel *m, double sp, double ym);

/* One LQR + observer sample: the command u (V, before saturation) from the
 * setpoint sp (m), the readings ym (m) and wm (rad/s) and the mean applied
 * voltage over the last interval v_avg (V); predicts, corrects and steps the
 * integrator (control_lqr.c). */
double levc_sf_sample(LevcController *c, const LevModel *m, double sp, double ym, double wm,
                      double v_avg);

#endif
