/* levitator — the controllers a user brings (not public): a C plugin
 * (control_plugin.c) and an external process over a pipe
 * (control_external.c), as "laws" on the sampler (levitator/control.h,
 * LevcSampler), which owns the sensor model, the setpoints and the hold.
 * The run layer (src/run/run_control.c) puts them behind LevSimController. */
#ifndef LEV_CONTROL_LAW_H
#define LEV_CONTROL_LAW_H

#include "levitator/controller.h"
#include "levitator/model.h"

#include <stddef.h>

typedef struct LevcLaw {
    void *ctx;
    /* The command u (V, before saturation) for sample s.  0, or -1 with err
     * ("SOURCE: KEY: what happened at t = ... s"): the run stops. */
    int (*step)(void *ctx, const LevCtrlSample *s, double *u, char *err, size_t err_size);
    void (*destroy)(void *ctx);
} LevcLaw;

/* input.type plugin: dlopen input.library, check lev_controller_plugin and
 * its ABI, create with input.params and period T (s).  0, or -1 with
 * "SOURCE: input.library: reason" (a bad scene: nothing has run yet). */
int levc_plugin_open(const LevModel *m, double T, LevcLaw *out, char *err, size_t err_size);

/* input.type external: start input.command in the scene's folder and send
 * the handshake line.  0, or -1 with "SOURCE: input.command: reason". */
int levc_external_open(const LevModel *m, double T, LevcLaw *out, char *err, size_t err_size);

#endif
