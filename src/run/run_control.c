/* The controllers a run can be driven by, behind the simulator's one
 * interface (LevSimController, levitator/sim.h): the model's input type picks
 * the implementation.  The built-in PID and LQR (src/control) are adapted
 * here; the simulator itself never sees them. */
#include "run/run.h"

#include "core/core_input.h"
#include "levitator/control.h"

#include <math.h>
#include <stdio.h>

static int builtin_command(void *ctx, const LevModel *m, double t, const double truth[4],
                           double v_prev, double *v_cmd, char *err, size_t err_size)
{
    (void)err;
    (void)err_size;
    *v_cmd = levc_command(ctx, m, t, truth, v_prev);
    return 0;
}

static void builtin_report(const void *ctx, LevSample *out) { levc_report(ctx, out); }

static void builtin_destroy(void *ctx) { levc_destroy(ctx); }

int lev_controller_for(const LevModel *m, LevSimController *out, char *err, size_t err_size)
{
    *out = (LevSimController){0};
    if (!lev_input_is_closed_loop(&m->input))
        return 0;
    LevcController *c = levc_create(m, err, err_size);
    if (!c)
        return -1;
    *out = (LevSimController){c, builtin_command, builtin_report, builtin_destroy};
    return 0;
}

LevState *lev_state_create(const LevModel *m, char *err, size_t err_size)
{
    LevSimController c;
    if (lev_controller_for(m, &c, err, err_size) != 0)
        return NULL;
    return lev_sim_create(m, c.command ? &c : NULL, err, err_size);
}
