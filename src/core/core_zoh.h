/* The one zero-order-hold discretization of the project (motor, design
 * models, linear plants):
 *
 *   x' = A x + B u,  u held over [t, t + h):
 *   x(t + h) = Phi x(t) + Gam u,  exp([[A, B], [0, 0]] h) = [[Phi, Gam], [0, I]]
 *
 * through GSL's matrix exponential (gsl_linalg_exponential_ss). */
#ifndef LEV_CORE_ZOH_H
#define LEV_CORE_ZOH_H

#define LEV_ZOH_MAX 8   /* n + m */

/* A (n x n) and B (n x m) row-major, n + m <= LEV_ZOH_MAX; Phi (n x n) and
 * Gam (n x m) row-major out.  Returns 0, or -1 when GSL fails or the result
 * is not finite (GSL's error handler is off during the call: no abort). */
int lev_zoh(int n, int m, const double *A, const double *B, double h, double *Phi, double *Gam);

#endif
