/* Open-loop input signals (model.h LevInputType). */
#ifndef LEV_CORE_INPUT_H
#define LEV_CORE_INPUT_H

#include "levitator/model.h"

/* Commanded voltage (V) at time t (s) for an open-loop input; signals are
 * right-continuous (a step at T is in effect at t = T). Undefined for the
 * closed-loop types. */
double lev_input_open_loop(const LevInputSpec *in, double t);

/* True for input.type pid, state_feedback, plugin and external. */
bool lev_input_is_closed_loop(const LevInputSpec *in);

/* The scene's name of an input type (input.type: "constant", "steps", ...),
 * from the one table indexed by LevInputType; "?" for a value past it. */
const char *lev_input_type_name(LevInputType t);
/* The input type named `name`, or -1 when no type has that name. */
int lev_input_type_parse(const char *name);

#endif
