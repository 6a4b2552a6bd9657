/* levitator — linear analysis.  Prefix: leva_
 *
 * State x = [i_a (A), omega (rad/s), y (m), vy (m/s)], inputs u = [v (V), g (m/s^2)],
 * output y; with motor.model pt2 the first state is omega' (rad/s^2) instead
 * of i_a (its operating value 0); with motor.model lag (fan.model airspeed)
 * the second state is the air speed a (m/s), the input u is in the input's
 * unit (percent for FloatShield) and the first state is unused: a decoupled
 * zero row and column, left out of the transfer function and its poles
 * (LevaLinear.order = 3).  Deviation variables about the hover equilibrium, except for the
 * paper's variant, which is the paper's eq. 28/29 as printed.
 *
 * Mapping to absolute values (leva_operating_point):
 *   LEVA_CORRECT: x_abs = x_op + x with x_op = [i*, w*, y_op, 0] (any height is an
 *                 equilibrium, y_op = 0, so y and vy are absolute already, but for
 *                 the airspeed law with a height decay), u = u_abs - u_op
 *                 with u_op = [v*, g]: at the model's gravity the g input is 0.
 *   LEVA_PAPER:   x_op = 0, u_op = 0: the states are absolute and the second input
 *                 is gravity itself (B_g g = -24.34 m/s^2 at g = 9.81).
 */
#ifndef LEVITATOR_ANALYSIS_H
#define LEVITATOR_ANALYSIS_H

#include "levitator/export.h"

#include <stdbool.h>
#include <stddef.h>

#include "levitator/model.h"

typedef enum LevaVariant {
    LEVA_CORRECT = 0,   /* Jacobian of eq. 18 (drag -B|vy|vy) at hover: vy' = (2 C w_h / m) dw - dg */
    LEVA_PAPER          /* paper eq. 28: vy' = 0.0346 w - 11.2295 vy - 24.34 (constant carried by the g input) */
} LevaVariant;

typedef struct LevaLinear {
    LevaVariant variant;
    LevEquilibrium eq;  /* operating point (hover) */
    double A[4][4];     /* (4 x 4) 1/s */
    double B[4][2];     /* (4 x 2) columns: v, g */
    double C[4];        /* (1 x 4) output y */
    double D[2];        /* (1 x 2) */
    double g;           /* m/s^2, the model's gravity (operating value of the g input) */
    /* For LEVA_PAPER the model is affine, not in deviations: the g input is
     * scaled so that g_in = gravity gives the paper's constant -24.34. */
    double y_op;        /* m, the operating height: 0, but for fan.model airspeed
                         * with fan.height_decay > 0 (one hover height per input) */
    int order;          /* states that are states: 4, or 3 (motor.model lag) */
} LevaLinear;

/* Fill *out with the linearization of the model with parameters p: LEVA_CORRECT
 * the Jacobian of the laws p names (fan.model, motor.model) at hover;
 * LEVA_PAPER the paper's eq. 28, meaningful only when leva_paper_applies(p). */
LEV_API void leva_linearize(const LevParams *p, LevaVariant variant, LevaLinear *out);
/* The same at height y (m): only fan.model airspeed with fan.height_decay
 * k_h > 0 depends on it (its hover air speed a* = sqrt(m g / B) + k_h y);
 * then x_op = [0, a*, y, 0]. leva_linearize is y = 0. */
LEV_API void leva_linearize_at(const LevParams *p, LevaVariant variant, double y, LevaLinear *out);

/* True for the paper's model (fan.model paper, motor.model dc), the only one
 * the paper's variant describes. */
LEV_API bool leva_paper_applies(const LevParams *p);

/* Whether p has a hover point to linearize at: the paper's fan needs
 * fan.thrust_coeff > 0 (omega* = sqrt(g m / C)), and gravity must be >= 0.
 * 0, or -1 with "KEY: must be ... to linearize at hover (got X)" in err. */
LEV_API int leva_hover_check(const LevParams *p, char *err, size_t err_size);

/* "correct" or "paper". */
LEV_API const char *leva_variant_name(LevaVariant v);

/* Operating point of the linear model in absolute values (see the mapping
 * above): x_abs = x_op + x, u_abs = u_op + u.  */
LEV_API void leva_operating_point(const LevaLinear *lin, double x_op[4], double u_op[2]);

/* ---- transfer function, poles, zeros ------------------------------------ */

typedef struct LevaComplex {
    double re, im;
} LevaComplex;

/* G(s) = num(s) / den(s), descending powers: num[0] s^num_deg + ... + num[num_deg].
 * den is monic, den_deg = 4.  Leading numerator coefficients that are zero to
 * rounding are dropped (num_deg < 4), trailing denominator coefficients that
 * are zero to rounding are set to exactly 0 (poles at the origin). */
typedef struct LevaTransfer {
    int num_deg;
    int den_deg;
    double num[5];
    double den[5];
} LevaTransfer;

/* Transfer function from input `input` (0 = v, 1 = g) to y, from the state
 * space by Faddeev-LeVerrier: den = det(sI - A), num = C adj(sI - A) b + D det(sI - A). */
LEV_API void leva_transfer(const LevaLinear *lin, int input, LevaTransfer *tf);

/* Roots of den (poles) or num (zeros), zero roots exact; complex pairs adjacent,
 * sorted by real part descending.  Returns the count (<= 4), or -1 if GSL fails. */
LEV_API int leva_poles(const LevaTransfer *tf, LevaComplex out[4]);
LEV_API int leva_zeros(const LevaTransfer *tf, LevaComplex out[4]);

/* G(j w), w in rad/s. */
LEV_API LevaComplex leva_freqresp(const LevaTransfer *tf, double w);

/* ---- ranks --------------------------------------------------------------- */

/* Numerical rank of a row-major rows x cols matrix by SVD: columns scaled to unit
 * norm (rank is invariant), singular values above 1e-10 * sigma_max count; -1
 * when the SVD fails (entries that are not finite). */
LEV_API int leva_rank(const double *M, int rows, int cols);

typedef struct LevaRanks {
    int controllability;        /* [b Ab A^2b A^3b], b = the v column alone */
    int controllability_vg;     /* same with both inputs [v, g] (4 x 8) */
    int observability;          /* [C; CA; CA^2; CA^3] */
    int output_controllability; /* [CB CAB CA^2B CA^3B D] with B = [v, g] (1 x 10) */
    int output_controllability_v; /* same for v alone (1 x 5) */
} LevaRanks;
LEV_API void leva_ranks(const LevaLinear *lin, LevaRanks *out);

/* ---- frequency response and margins ------------------------------------- */

/* Margins of the open loop G = v -> y under negative unity feedback.  NAN where
 * not defined (no crossing of |G| = 1, or of phase = -180 deg, in the frequency
 * range [1e-4, 1e7] rad/s scaled to the poles).  With several crossings, the one
 * closest to instability is reported. */
typedef struct LevaMargins {
    double gain;            /* gain margin, factor 1/|G(j w_pc)| (dB = 20 log10) */
    double gain_crossover;  /* rad/s, |G| = 1 (where the phase margin is read) */
    double phase_deg;       /* phase margin, deg, 180 + arg G(j w_gc) in (-180, 180] */
    double phase_crossover; /* rad/s, arg G = -180 deg (where the gain margin is read) */
} LevaMargins;
LEV_API int leva_margins(const LevaTransfer *tf, LevaMargins *out);

/* Bode data on n log-spaced frequencies in [w_min, w_max] rad/s: magnitude in dB,
 * phase in degrees, unwrapped (continuous, from the factored form). */
LEV_API void leva_bode(const LevaTransfer *tf, double w_min, double w_max, int n,
                       double *w, double *mag_db, double *phase_deg);

/* Frequency range covering the poles and zeros (two decades either side). */
LEV_API void leva_freq_range(const LevaTransfer *tf, double *w_min, double *w_max);

/* Phase of G(j w), deg, unwrapped as in leva_bode. */
LEV_API double leva_phase_deg(const LevaTransfer *tf, double w);

/* Root locus of 1 + K G(s) = 0: for each of the nK gains K[i], the den_deg roots
 * of den + K num into poles[i * den_deg ...].  Returns 0, or -1 if GSL fails. */
LEV_API int leva_rlocus(const LevaTransfer *tf, const double *K, int nK, LevaComplex *poles);

/* ---- stability verdict --------------------------------------------------- */

typedef enum LevaStability {
    LEVA_STABLE = 0,        /* every pole in the open left half plane */
    LEVA_MARGINAL,          /* simple poles on the imaginary axis, the rest stable */
    LEVA_UNSTABLE           /* a pole in the right half plane, or a repeated one on the axis */
} LevaStability;
LEV_API LevaStability leva_stability(const LevaComplex *poles, int n);
LEV_API const char *leva_stability_name(LevaStability s);

/* One sentence on the open loop and on proportional feedback, into buf. */
LEV_API void leva_verdict(const LevaTransfer *tf, char *buf, size_t size);

/* ---- exact discretisation and linear simulation -------------------------- */

/* Zero-order-hold discretisation over dt (s): x[k+1] = Phi x[k] + Gam u[k], from
 * the exponential of the augmented matrix [[A B], [0 0]] dt (GSL).  Returns 0,
 * or -1 when the exponential fails or is not finite. */
LEV_API int leva_zoh(const LevaLinear *lin, double dt, double Phi[4][4], double Gam[4][2]);

/* A linear simulation in absolute values (see the mapping at the top). */
typedef struct LevaLinSim {
    LevaLinear lin;
    double dt;              /* s */
    double Phi[4][4];       /* (4 x 4) */
    double Gam[4][2];       /* (4 x 2) */
    double x_op[4], u_op[2];
    double x[4];            /* deviation state */
    double y_min, y_max;    /* m, stops for y when clamp (grille, cap) */
    bool clamp;             /* stop y at [y_min, y_max] with vy = 0 (inelastic) */
    double t;               /* s */
} LevaLinSim;

/* x_abs: initial absolute state [i_a, omega, y, vy].  clamp: keep y inside
 * [0, tube_length - 2 radius] like the tube does (linear models fall through
 * the grille otherwise).  Returns 0, or -1 when leva_zoh fails. */
LEV_API int leva_linsim_init(LevaLinSim *s, const LevParams *p, LevaVariant variant, double dt,
                              const double x_abs[4], bool clamp);
/* Advance dt with v (V) and gravity g (m/s^2) held over the step. */
LEV_API void leva_linsim_step(LevaLinSim *s, double v, double g);
/* Current absolute state [i_a, omega, y, vy]. */
LEV_API void leva_linsim_state(const LevaLinSim *s, double x_abs[4]);

/* ---- motor identification (paper Tables 3 and 4, eqs. 16, 22, 24) --------- */

/* A least-squares line y = slope x (+ intercept). */
typedef struct LevaFit {
    bool has_intercept;
    double slope, intercept;    /* intercept 0 for the fit through the origin */
    double slope_se;            /* standard error of the slope */
    double intercept_se;        /* standard error of the intercept (0 through the origin) */
    double rss;                 /* residual sum of squares */
    double r2;                  /* 1 - rss / sum (y - mean y)^2 (centred, for both fits) */
} LevaFit;

/* Fit through the origin (gsl_fit_mul) or with an intercept (gsl_fit_linear).
 * n >= 2 (>= 3 with the intercept).  Returns 0, or -1 if the data are degenerate. */
LEV_API int leva_fit_line(const double *x, const double *y, int n, bool intercept, LevaFit *out);

typedef struct LevaMotorId {
    int n;                      /* data points */
    double R, L, t_m;           /* ohm, H, s: given */
    LevaFit kv_origin, kv_affine;  /* back-EMF E_a = k_v w (+ c), V vs rad/s */
    LevaFit b_origin, b_affine;    /* torque k_T i_a = b w (+ tau_0), N m vs rad/s, k_T = k */
    bool use_intercept;         /* k and b are the slopes of the fits with an intercept */
    double k;                   /* V s/rad: kv_origin.slope (or kv_affine.slope) */
    double b;                   /* N m s: b_origin.slope (or b_affine.slope) */
    double J;                   /* kg m^2, J = t_m (R b + k^2) / R (paper eq. 16 solved, eq. 24) */
    /* paper eq. 25 coefficients */
    double inv_L, R_over_L, k_over_L, k_over_J, b_over_J;
} LevaMotorId;

/* Identify k, b and J from n rows of armature current i (A), speed w (rad/s)
 * and back-EMF e (V), with R (ohm), L (H) and the mechanical time constant
 * t_m (s).  k and b are the slopes through the origin (the model's form: no
 * back-EMF or torque at rest), or with use_intercept the slopes of the affine
 * fits (the paper's k_v = 0.0038 and B_m = 1.9e-6 are these).
 * Returns 0, or -1 with err filled (too few or degenerate rows). */
LEV_API int leva_identify_motor(const double *i, const double *w, const double *e, int n, double R,
                                double L, double t_m, bool use_intercept, LevaMotorId *out,
                                char *err,
                                size_t err_size);

/* Names before the prefixes were made one per module (kept for one release). */
typedef LevaLinear LevLinear;

#endif
