/* levitator — closed-loop control, shared by the files of src/control/ (not
 * public).
 *   control_util.c     levc_set_err, levc_clamp (used by every file here; calls none)
 *   control_design.c   the state-feedback design: ZOH, DARE, observer poles, Kalman
 *   control_sensor.c   the sampler: sensor model, setpoints (levc_setpoint), sample clock, hold
 *   control.c          the built-in controllers: create, run a law on the sampler, save state
 *   control_pid.c      the PID law at run time (one sample)
 *   control_lqr.c      the LQR + observer law at run time (one sample)
 *   control_metrics.c  step-response metrics */
#ifndef LEV_CONTROL_INTERNAL_H
#define LEV_CONTROL_INTERNAL_H

#include "levitator/control.h"

#include <stddef.h>

/* printf into err (if not NULL and err_size > 0). */
void levc_set_err(char *err, size_t err_size, const char *fmt, ...);
double levc_clamp(double x, double lo, double hi);

/* levc_sample_period: levitator/control.h (the run layer uses it too). */

#endif
