/* Linearization of the levitator at hover (correct Jacobian, and the paper's variant). */
#include "levitator/analysis.h"
#include "core/core_gsl.h"

#include <string.h>

/* The paper's eq. 28 coefficients, as printed. */
#define PAPER_SLOPE    0.0346   /* m s^-2 per rad/s */
#define PAPER_DAMPING  11.2295  /* 1/s */
#define PAPER_CONSTANT (-24.34) /* m/s^2 */

void leva_linearize(const LevParams *p, LevaVariant variant, LevaLinear *out)
{
    lev_gsl_quiet();   /* the analysis that follows reports GSL's statuses */
    memset(out, 0, sizeof *out);
    out->variant = variant;
    out->eq = lev_equilibrium(p);
    out->g = p->g;

    /* Motor rows, exact (the motor is linear), paper eq. 18. */
    out->A[0][0] = -p->R / p->L;
    out->A[0][1] = -p->k / p->L;
    out->A[1][0] = p->k / p->J;
    out->A[1][1] = -p->b / p->J;
    out->B[0][0] = 1.0 / p->L;
    out->A[2][3] = 1.0;             /* y' = vy */
    out->C[2] = 1.0;

    if (variant == LEVA_CORRECT) {
        /* f(w, vy, g) = C w^2 / m - B |vy| vy / m - g
         * df/dw = 2 C w* / m ; df/dvy = -2 B |vy*| / m = 0 at rest ; df/dg = -1 */
        out->A[3][1] = 2.0 * p->C * out->eq.omega / p->m;
        out->A[3][3] = 0.0;
        out->B[3][1] = -1.0;
    } else {
        /* Paper eq. 28: vy' = 0.0346 w - 11.2295 vy - 24.34, with the constant
         * carried by the second input: B_g * g = -24.34 at g = gravity. */
        out->A[3][1] = PAPER_SLOPE;
        out->A[3][3] = -PAPER_DAMPING;
        out->B[3][1] = PAPER_CONSTANT / p->g;
    }
}
