/* levitator — what one instant of a run looks like to its observers (CSV,
 * events, summary, renderer) and to controllers: plain values, nothing here
 * points into ODE or GL.  Every plant (the 3-D ODE model, the linear models)
 * fills the same struct. */
#ifndef LEVITATOR_SAMPLE_H
#define LEVITATOR_SAMPLE_H

#include <stdbool.h>

enum {
    LEV_CONTACT_GRILLE = 1u << 0,
    LEV_CONTACT_WALL   = 1u << 1,
    LEV_CONTACT_CAP    = 1u << 2,
};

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
    double normal_force[3]; /* N, normal force of the grille, wall, cap contact over the last step (0 if
                             * none; for the wall including the push that keeps the sphere on its curve) */
    double angvel[3];    /* rad/s, the sphere's angular velocity in the world frame (spin) */
    bool sat_voltage;    /* v_cmd was outside [0, v_max] */
    bool sat_current;    /* the driver's current limit changed the voltage (lowered when driving, raised when braking) */
    /* closed loop (NaN in open loop) */
    double setpoint;     /* m */
    double y_meas;       /* m, last sensor reading the controller used */
    double u;            /* V, controller output before saturation (= v_cmd) */
    double xhat[4];      /* observer estimate [i_a, omega, y, vy] (NaN if none) */
} LevSample;

#endif
