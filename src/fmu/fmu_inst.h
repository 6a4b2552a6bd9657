/* One FMU instance over the simulator (levitator/sim.h), for both FMI
 * versions (fmu_fmi2.c, fmu_fmi3.c: thin wrappers).  Prefix: levf_
 *
 * The instance loads the packed scene from the FMU's resources/ folder
 * (resources/levitator-fmu.txt names it), exposes the variables of
 * fmu_vars.h, and advances the simulation over a communication step [tc, tc + h)
 * in internal steps of dt, the last one shortened (lev_step_h).  Statuses are
 * FMI's: 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal (the same numbers in
 * FMI 2 and 3).  No output to stdout or stderr: messages go to the logger. */
#ifndef LEV_FMU_INST_H
#define LEV_FMU_INST_H

#include "fmu/fmu_vars.h"
#include "levitator/sim.h"

#include <stdbool.h>
#include <stddef.h>

enum { LEVF_OK = 0, LEVF_WARNING = 1, LEVF_DISCARD = 2, LEVF_ERROR = 3, LEVF_FATAL = 4 };

/* the log categories of modelDescription.xml, as bits */
enum { LEVF_LOG_ERROR = 1u << 0, LEVF_LOG_WARNING = 1u << 1, LEVF_LOG_EVENTS = 1u << 2,
       LEVF_LOG_CALLS = 1u << 3, LEVF_LOG_ALL = 0xfu };
extern const char *const levf_log_categories[4];        /* logStatusError, ... in bit order */
extern const char *const levf_log_descriptions[4];

/* the logger: status, category, the message (no format: already formatted) */
typedef void (*LevfLogger)(void *env, const char *instance, int status, const char *category,
                           const char *message);

typedef enum { LEVF_INSTANTIATED, LEVF_INIT, LEVF_STEPPING, LEVF_TERMINATED, LEVF_FAILED } LevfPhase;

/* What changes during a run beside the simulator's state: saved with it
 * in the FMU state as it is (levf_state_get/set). */
typedef struct LevfRun {
    double u_volt, u_sp, u_force; /* inputs: V, m, N */
    double t;                     /* s, FMU time at the last communication point */
    double v_applied;             /* V, over the last internal step */
    LevfPhase phase;
    bool sat_v, sat_i;            /* over the last internal step */
} LevfRun;

typedef struct LevfInst {
    char name[128];
    int fmi;                      /* 2 or 3 */
    LevfLogger log;
    void *env;
    unsigned log_on;              /* LEVF_LOG_* enabled (errors and warnings always go out) */
    char res[4096];               /* resources folder, ending in '/' */
    char scene[8400];             /* the scene file in it */
    char *base_sets[4];           /* overrides that put the scene's files into resources/ */
    int n_base_sets;
    LevModel m;                   /* the model as last loaded (parameters applied) */
    bool have_model;
    LevfVar vars[LEVF_MAX_VARS];  /* start values of the packed scene */
    int n_vars;
    double par[LEVF_MAX_VARS];    /* a parameter's value as set, by variable index */
    bool par_set[LEVF_MAX_VARS];
    bool dirty;                   /* parameters changed: model and state to rebuild */
    LevState *st;
    bool closed;                  /* the scene's controller commands (setpoint input) */
    LevfRun run;                  /* inputs, time, last step's outputs, phase */
    double t0;                    /* s, the start time: FMU time = t0 + simulation time */
    bool stop_defined;
    double t_stop;                /* s */
    char err[1024];
} LevfInst;

/* Create an instance: token must be the GUID of this FMU's variables
 * (levf_guid), res the resources folder (a path; FMI 2's file: URI is decoded
 * by the caller with levf_uri_path).  NULL after logging why. */
LevfInst *levf_new(const char *name, int fmi, const char *token, const char *res,
                   LevfLogger log, void *env, bool log_on);
void levf_free(LevfInst *in);
/* The path of a file: URI (file:///a/b, file:/a/b, file://localhost/a/b,
 * %XX decoded) into buf; -1 if it is no file: URI. */
int levf_uri_path(const char *uri, char *buf, size_t size);

int levf_set_debug_logging(LevfInst *in, bool on, size_t n, const char *const cats[]);
int levf_setup(LevfInst *in, double t0, bool stop_defined, double t_stop);
int levf_enter_init(LevfInst *in);
int levf_exit_init(LevfInst *in);
int levf_terminate(LevfInst *in);
int levf_reset(LevfInst *in);

int levf_get_real(LevfInst *in, const unsigned vr[], size_t n, double out[]);
int levf_set_real(LevfInst *in, const unsigned vr[], size_t n, const double v[]);
int levf_get_bool(LevfInst *in, const unsigned vr[], size_t n, bool out[]);
/* Refuse an operation the FMU does not have (a type it declares no variable
 * of, Model Exchange under FMI 3, ...), logging why.  Returns LEVF_ERROR. */
int levf_refuse(LevfInst *in, const char *what);

/* Advance [tc, tc + h).  *terminated: the stop time was reached (the step
 * then ends there, status Discard).  *last: the time reached. */
int levf_do_step(LevfInst *in, double tc, double h, bool *terminated, double *last);

/* The FMU state: a malloc'd blob (everything that changes during a run:
 * the simulator's state, the inputs, the time), saved, restored, freed;
 * serialised as its bytes. */
typedef struct LevfSaved {
    size_t size;                  /* bytes of data */
    unsigned char data[];
} LevfSaved;
int levf_state_get(LevfInst *in, LevfSaved **io);   /* *io reused when not NULL */
int levf_state_set(LevfInst *in, const LevfSaved *s);
int levf_state_deserialize(LevfInst *in, const void *bytes, size_t size, LevfSaved **out);

void levf_logf(LevfInst *in, int status, unsigned cat, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
