/* A PID height controller as a levitator plugin (input.type plugin).
 *
 * The law is the built-in PID's (input.type pid), written against the
 * plugin ABI only (levitator/controller.h):
 *     u = u0 + kp e + I + kd D,            e = setpoint - y
 *     D: derivative of -y filtered by 1 / (tf s + 1), backward Euler:
 *        D_k = (tf D_k-1 - (y_k - y_k-1)) / (tf + T)
 *     I += ki T e, except when u is beyond [0, v_max] and the step pushes
 *        it further (conditional integration)
 * u0 is the feed-forward (the hover voltage, V), v_max the motor's limit (V):
 * both from the scene's facts (ABI 2, LevCtrlFacts: v_hover, v_max) unless
 * params give them.
 *
 * Build:  cc -shared -fPIC -O2 -Iinclude -o pid_plugin.so pid_plugin.c
 * Params: kp ki kd (V/m, V/(m s), V s/m), tf (s), u0, v_max (V). */
#include "levitator/controller.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Pid {
    double T;                           /* s */
    double kp, ki, kd, tf, u0, v_max;
    double integ, dfilt, y_prev;
    int started;
} Pid;

/* "kp=1.5 ki=1 ..." -> fields; unknown names are an error. */
static int parse(Pid *c, const char *params, char *err, size_t err_size)
{
    struct { const char *name; double *dst; } keys[] = {
        {"kp", &c->kp}, {"ki", &c->ki}, {"kd", &c->kd}, {"tf", &c->tf}, {"u0", &c->u0},
        {"v_max", &c->v_max},
    };
    const char *p = params;
    while (*p) {
        while (*p == ' ')
            p++;
        if (!*p)
            break;
        const char *eq = strchr(p, '=');
        if (!eq) {
            snprintf(err, err_size, "expected name=value in '%s'", p);
            return -1;
        }
        size_t n = (size_t)(eq - p);
        char *end;
        double v = strtod(eq + 1, &end);
        int found = 0;
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
            if (strlen(keys[k].name) == n && !strncmp(p, keys[k].name, n)) {
                *keys[k].dst = v;
                found = 1;
            }
        if (!found) {
            snprintf(err, err_size, "unknown parameter '%.*s' (known: kp ki kd tf u0 v_max)",
                     (int)n, p);
            return -1;
        }
        p = end;
    }
    return 0;
}

static void *pid_create(const LevCtrlFacts *f, const char *params, char *err, size_t err_size)
{
    Pid *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, err_size, "out of memory");
        return NULL;
    }
    c->T = f->sample_period;
    c->u0 = f->v_hover;   /* the defaults: the scene's design model */
    c->v_max = f->v_max;
    if (parse(c, params, err, err_size) != 0) {
        free(c);
        return NULL;
    }
    if (c->tf < 0) {
        snprintf(err, err_size, "tf must be >= 0 (got %g)", c->tf);
        free(c);
        return NULL;
    }
    return c;
}

static double pid_step(void *self, const LevCtrlSample *s)
{
    Pid *c = self;
    double T = c->T, ym = s->y;
    double e = s->setpoint - ym;
    if (!c->started)
        c->y_prev = ym;
    c->started = 1;
    c->dfilt = (c->tf * c->dfilt - (ym - c->y_prev)) / (c->tf + T);
    c->y_prev = ym;
    double u = c->u0 + c->kp * e + c->integ + c->kd * c->dfilt;
    double di = c->ki * T * e;
    if (!((u > c->v_max && di > 0.0) || (u < 0.0 && di < 0.0)))
        c->integ += di;
    return u;
}

static void pid_destroy(void *self) { free(self); }

const LevCtrlPlugin *lev_controller_plugin(void)
{
    static const LevCtrlPlugin plugin = {LEV_CONTROLLER_ABI, NULL, pid_step, pid_destroy,
                                         pid_create};
    return &plugin;
}
