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

/* The facts every controller receives (levitator/controller.h), from the
 * design model (lev_design_params: the nominal scene, not a sweep's
 * perturbed plant) and the controller period T (s). */
void levc_facts(const LevModel *m, double T, LevCtrlFacts *f);

/* Check a plugin file before dlopen: a regular file of plausible size, a
 * 64-bit little-endian ET_DYN ELF for this machine whose program headers and
 * loadable segments lie inside the file (a truncated one would be SIGBUS
 * inside dlopen).  0, or -1 with the reason in why ("no such file",
 * "truncated: ..."). */
int levc_plugin_check_file(const char *path, char *why, size_t why_size);

/* The external controller's answer to one sample: the bytes of one line
 * (without its newline; n of them, NULs included).  One finite number with
 * blanks around it (and a Windows \r at the end) is accepted into *v: 0.
 * Anything else -1 (a NUL inside, two numbers, "nan", "1e999", ...).  Pure:
 * the fuzz harness calls it (tests/fuzz/fuzz_answer.c). */
int levc_parse_answer(const char *line, size_t n, double *v);

/* The flag that, once set, makes an external controller's wait end at once
 * with "interrupted" (run/run_job.c points it at lev_job_stop: SIGINT and
 * SIGTERM).  NULL: the wait goes on to input.timeout. */
void levc_set_stop_flag(volatile int *flag);

#endif
