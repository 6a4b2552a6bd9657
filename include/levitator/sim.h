/* levitator — the simulation: ODE world, motor, forces, contacts.  Prefix: lev_
 *
 * Usage:
 *     LevState *s = lev_state_create(&model, err, sizeof err);
 *     LevSample smp;
 *     lev_sample(&model, s, &smp);                // t = 0
 *     while (lev_time(s) < model.duration - model.dt/2) {
 *         if (lev_step(&model, s, err, sizeof err) != 0) break;   // blow-up
 *         lev_sample(&model, s, &smp);
 *     }
 *     lev_state_destroy(s);
 */
#ifndef LEVITATOR_SIM_H
#define LEVITATOR_SIM_H

#include "levitator/model.h"

typedef struct LevState LevState;   /* opaque, mutable, owns the ODE world */

enum {
    LEV_CONTACT_GRILLE = 1u << 0,
    LEV_CONTACT_WALL   = 1u << 1,
    LEV_CONTACT_CAP    = 1u << 2,
};

/* What an observer (CSV, events, renderer, summary) sees after each step.
 * Plain values: nothing here points into ODE. */
typedef struct LevSample {
    double t;            /* s */
    double v;            /* V, applied over the step that starts at t (after saturation and current limit) */
    double v_cmd;        /* V, commanded by the input or controller, before saturation */
    double i_a;          /* A */
    double omega;        /* rad/s */
    double y;            /* m, lowest point above the grille */
    double vy;           /* m/s */
    double pos[3];       /* m, sphere centre in the world frame */
    double vel[3];       /* m/s */
    double quat[4];      /* sphere orientation (w, x, y, z) */
    double fan_angle;    /* rad, integral of omega, wrapped to [0, 2 pi) */
    double radial;       /* m, distance of the centre from the tube axis */
    unsigned contacts;   /* LEV_CONTACT_* bits during the last step */
    double depth[3];     /* m, penetration at grille, wall, cap in the last step (0 if none) */
    double normal_speed[3]; /* m/s, approach speed toward grille, wall, cap at the start of the last step */
    bool sat_voltage;    /* v_cmd was outside [0, v_max] */
    bool sat_current;    /* the driver's current limit changed the voltage (lowered when driving, raised when braking) */
    /* closed loop (NaN in open loop) */
    double setpoint;     /* m */
    double y_meas;       /* m, last sensor reading the controller used */
    double u;            /* V, controller output before saturation (= v_cmd) */
    double xhat[4];      /* observer estimate [i_a, omega, y, vy] (NaN if none) */
} LevSample;

/* Create the world at t = 0 from the model's initial state.  Returns NULL and
 * fills err on failure (bad model for the simulator).  The model must outlive
 * the state. */
LevState *lev_state_create(const LevModel *m, char *err, size_t err_size);
void lev_state_destroy(LevState *s);

/* Advance one step of m->dt.  Returns 0, or -1 with err filled ("t = ...:
 * state ...") when the state is no longer finite or runs away. */
int lev_step(const LevModel *m, LevState *s, char *err, size_t err_size);

/* Describe the current state (after the last step, or t = 0). */
void lev_sample(const LevModel *m, const LevState *s, LevSample *out);

double lev_time(const LevState *s);   /* s */

/* A 32-bit, never zero seed for GSL's generators from the scene's 64-bit seed
 * and a stream number (0: disturbance), so that every seed gives its own run. */
unsigned long lev_seed32(uint64_t seed, uint64_t stream);
long   lev_step_count(const LevState *s);

#endif
