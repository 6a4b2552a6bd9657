/* levitator — linear analysis.  Prefix: leva_
 *
 * State x = [i_a (A), omega (rad/s), y (m), vy (m/s)], inputs u = [v (V), g (m/s^2)],
 * output y.  Deviation variables about the hover equilibrium, except for the
 * paper's variant, which is the paper's eq. 28/29 as printed.
 */
#ifndef LEVITATOR_ANALYSIS_H
#define LEVITATOR_ANALYSIS_H

#include "levitator/model.h"

typedef enum LevaVariant {
    LEVA_CORRECT = 0,   /* Jacobian of eq. 18 (drag -B|vy|vy) at hover: vy' = (2 C w_h / m) dw - dg */
    LEVA_PAPER          /* paper eq. 28: vy' = 0.0346 w - 11.2295 vy - 24.34 (constant carried by the g input) */
} LevaVariant;

typedef struct LevLinear {
    LevaVariant variant;
    LevEquilibrium eq;  /* operating point (hover) */
    double A[4][4];     /* (4 x 4) 1/s */
    double B[4][2];     /* (4 x 2) columns: v, g */
    double C[4];        /* (1 x 4) output y */
    double D[2];        /* (1 x 2) */
    /* For LEVA_PAPER the model is affine, not in deviations: the g input is
     * scaled so that g_in = gravity gives the paper's constant -24.34. */
} LevLinear;

/* Fill *out with the linearization of the model with parameters p. */
void leva_linearize(const LevParams *p, LevaVariant variant, LevLinear *out);

#endif
