/* Open-loop input signals: constant, steps, pulse, pulse train, ramp, sine, CSV. */
#include "core/core_input.h"

#include <math.h>
#include <string.h>

/* input.type's names, indexed by the enum (model.h): the scene's key table
 * (src/scene/scene_keys.c) stores a type by its name through this table. */
static const char *const INPUT_TYPE_NAMES[] = {
    [LEV_INPUT_CONSTANT] = "constant",
    [LEV_INPUT_STEPS] = "steps",
    [LEV_INPUT_PULSE] = "pulse",
    [LEV_INPUT_PULSE_TRAIN] = "pulse_train",
    [LEV_INPUT_RAMP] = "ramp",
    [LEV_INPUT_SINE] = "sine",
    [LEV_INPUT_CSV] = "csv",
    [LEV_INPUT_PID] = "pid",
    [LEV_INPUT_STATE_FEEDBACK] = "state_feedback",
    [LEV_INPUT_PLUGIN] = "plugin",
    [LEV_INPUT_EXTERNAL] = "external",
    [LEV_INPUT_LOG] = "log",
};
#define N_INPUT_TYPES (int)(sizeof INPUT_TYPE_NAMES / sizeof INPUT_TYPE_NAMES[0])

const char *lev_input_type_name(LevInputType t)
{
    return (int)t >= 0 && (int)t < N_INPUT_TYPES && INPUT_TYPE_NAMES[t] ? INPUT_TYPE_NAMES[t] : "?";
}

int lev_input_type_parse(const char *name)
{
    for (int t = 0; name && t < N_INPUT_TYPES; t++)
        if (INPUT_TYPE_NAMES[t] && !strcmp(name, INPUT_TYPE_NAMES[t]))
            return t;
    return -1;
}

bool lev_input_is_closed_loop(const LevInputSpec *in)
{
    return in->type == LEV_INPUT_PID || in->type == LEV_INPUT_STATE_FEEDBACK ||
           in->type == LEV_INPUT_PLUGIN || in->type == LEV_INPUT_EXTERNAL;
}

/* Index of the last pair with pairs[k].t <= t, or -1 (pairs sorted by t). */
static int last_at_or_before(const LevPair *pairs, int n, double t)
{
    int lo = 0, hi = n - 1, found = -1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (pairs[mid].t <= t) {
            found = mid;
            lo = mid + 1;
        } else {
            hi = mid - 1;
        }
    }
    return found;
}

static double pulse_train(const LevInputSpec *in, double t)
{
    double total = 0.0;
    for (int k = 0; k < in->n_train; k++)
        total += in->train[k].t;
    double u = t - in->start;
    if (u < 0.0 || total <= 0.0)
        return in->base;
    if (u >= total) {
        if (!in->repeat)
            return in->base;
        u = fmod(u, total);
    }
    for (int k = 0; k < in->n_train; k++) {
        if (u < in->train[k].t)
            return in->train[k].value;
        u -= in->train[k].t;
    }
    return in->train[in->n_train - 1].value; /* rounding at the very end */
}

static double sampled(const LevInputSpec *in, double t)
{
    int k = last_at_or_before(in->samples, in->n_samples, t);
    if (k < 0)
        return in->samples[0].value;
    if (!in->linear || k == in->n_samples - 1)
        return in->samples[k].value;
    const LevPair *a = &in->samples[k], *b = &in->samples[k + 1];
    double span = b->t - a->t;
    return span > 0.0 ? a->value + (b->value - a->value) * (t - a->t) / span : b->value;
}

double lev_input_open_loop(const LevInputSpec *in, double t)
{
    switch (in->type) {
    case LEV_INPUT_CONSTANT:
        return in->volts;
    case LEV_INPUT_STEPS: {
        int k = last_at_or_before(in->steps, in->n_steps, t);
        return k < 0 ? 0.0 : in->steps[k].value;
    }
    case LEV_INPUT_PULSE:
        return (t >= in->start && t < in->start + in->width) ? in->level : in->base;
    case LEV_INPUT_PULSE_TRAIN:
        return pulse_train(in, t);
    case LEV_INPUT_RAMP:
        if (t < in->start)
            return in->from;
        if (t >= in->start + in->duration)
            return in->to;
        return in->from + (in->to - in->from) * (t - in->start) / in->duration;
    case LEV_INPUT_SINE:
        return in->offset + in->amplitude * sin(2.0 * M_PI * in->frequency * t + in->phase);
    case LEV_INPUT_CSV:
    case LEV_INPUT_LOG:   /* the log's samples, held */
        return in->n_samples > 0 ? sampled(in, t) : 0.0;
    case LEV_INPUT_PID:
    case LEV_INPUT_STATE_FEEDBACK:
    case LEV_INPUT_PLUGIN:
    case LEV_INPUT_EXTERNAL:
        break;
    }
    return 0.0;
}
