/* levitator — the plain description of one picture.  Physics fills it
 * (lev_draw_frame_fill), the renderer reads only this: no ODE, no model
 * internals.  All lengths in metres in the world frame of model.h (y up,
 * grille at y = 0, tube axis through x = z = 0). */
#ifndef LEVITATOR_DRAW_H
#define LEVITATOR_DRAW_H

#include <stdbool.h>

#define LEV_HISTORY_MAX 1024   /* strip-chart samples the frame can carry */

typedef struct LevDrawFrame {
    /* geometry */
    double tube_length;      /* m */
    double tube_radius;      /* m, inner */
    double sphere_radius;    /* m */
    double sphere_pos[3];    /* m, centre */
    double sphere_quat[4];   /* (w, x, y, z) */
    double fan_angle;        /* rad */
    unsigned contacts;       /* LEV_CONTACT_* bits, for highlighting */
    /* HUD */
    double t;                /* s */
    double v;                /* V applied */
    double v_max;            /* V, full scale of the voltage chart */
    double omega;            /* rad/s */
    double y;                /* m, lowest point above the grille */
    double setpoint;         /* m, NaN in open loop */
    /* strip chart: the last n samples, oldest first, times in s */
    int    n_history;
    double hist_t[LEV_HISTORY_MAX];
    double hist_y[LEV_HISTORY_MAX];   /* m */
    double hist_v[LEV_HISTORY_MAX];   /* V */
    double history_window;            /* s shown by the strip chart */
    /* camera: "split", "track", "wide" (render.camera) */
    char camera[32];
} LevDrawFrame;

#endif
