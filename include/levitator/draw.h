/* levitator — the plain description of one picture.  Physics fills it
 * (levr_frame_fill), the renderer reads only this: no ODE, no model
 * internals.  All lengths in metres in the world frame of model.h (y up,
 * grille at y = 0, tube axis through x = z = 0). */
#ifndef LEVITATOR_DRAW_H
#define LEVITATOR_DRAW_H

#include "levitator/export.h"

#include <stdbool.h>

#include "levitator/export.h"
#include "levitator/model.h"
#include "levitator/sample.h"

#define LEV_HISTORY_MAX 1024   /* strip-chart samples the frame can carry */

typedef struct LevrFrame {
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
    double v;                /* V applied (lag: the input u in its unit, u_unit) */
    double v_max;            /* V, full scale of the voltage chart */
    double omega;            /* rad/s (lag: the air speed a, m/s) */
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
    /* ---- added with the saturation HUD and the configurable chart ---- */
    double v_cmd;            /* V, commanded before saturation (NaN: unknown, = v) */
    double i_a;              /* A, armature current (NaN: unknown) */
    double i_max;            /* A, the driver's current limit (0: none) */
    bool   sat_voltage;      /* v_cmd outside [0, v_max] */
    bool   sat_current;      /* the current limit changed the voltage */
    double hist_sp[LEV_HISTORY_MAX];   /* m, setpoint (NaN in open loop) */
    double hist_vcmd[LEV_HISTORY_MAX]; /* V, commanded (NaN: unknown) */
    double hist_i[LEV_HISTORY_MAX];    /* A (NaN: unknown) */
    double hist_r[LEV_HISTORY_MAX];    /* m, radial offset of the centre from the axis */
    LevChartSpec chart;      /* channels and ranges (render.chart.*) */
    /* Names of the fan and motor models, shown in the HUD when not empty.
     * levr_frame_fill leaves it empty: the model's names are filled here by
     * whoever knows them (the scene's fan.model / motor.model). */
    char model_label[64];
    /* ---- events between frames ----
     * contacts, sat_voltage and sat_current above hold the state at t only
     * as levr_frame_fill leaves them; levr_span_apply ORs in every event of
     * the frame's interval (a 2 ms bounce between two frames at 30 fps). */
    double contact_pos[3];   /* m, centre at the latest wall contact of the interval
                              * when the sphere is off the wall at t (NaN: use sphere_pos) */
    unsigned hist_ev[LEV_HISTORY_MAX]; /* LEVR_EV_* bits held within each chart sample's
                                        * interval (since the sample kept before it) */
    /* render.measured: a measured log's ball, drawn as a translucent ghost
     * beside the simulated one, and its height as a second chart trace
     * (levr_frame_measured fills them; the renderer reads no file) */
    bool   has_measured;
    double measured_y;                 /* m, the measured lowest point at t (NaN: outside the log) */
    double hist_meas[LEV_HISTORY_MAX]; /* m, at hist_t (NaN: none) */
    /* ---- what the input and the actuator are (motor.model; the lag actuator) ----
     * levr_frame_fill names them from the model; empty strings (a frame built
     * by hand) mean the DC motor's: input "V", actuator "fan" in rpm. */
    char u_unit[8];          /* unit of v, v_cmd, hist_v, hist_vcmd: "V" (dc, pt2), "%" (lag,
                              * motor.v_max = 100: percent), "" (lag: the input's own unit) */
    char u_symbol[8];        /* the input's symbol in the limit badge and chart: "V" or "u" */
    char act_label[16];      /* the actuator row: "fan" (omega, shown in rpm) or "airspeed" */
    char act_unit[8];        /* "rpm" (omega in rad/s x 60 / 2 pi) or "m/s" (omega holds a) */
    bool no_current;         /* lag, pt2: no armature current (i_a NaN, no current row, one
                              * limit badge "<u_symbol> limit", a current chart titled n/a) */
} LevrFrame;

/* Events a frame or a chart sample can carry: the contact bits of sample.h,
 * then the driver's limits. */
enum {
    LEVR_EV_GRILLE = LEV_CONTACT_GRILLE,
    LEVR_EV_WALL = LEV_CONTACT_WALL,
    LEVR_EV_CAP = LEV_CONTACT_CAP,
    LEVR_EV_VLIMIT = 1u << 3,
    LEVR_EV_ILIMIT = 1u << 4,
    LEVR_EV_CONTACTS = LEV_CONTACT_GRILLE | LEV_CONTACT_WALL | LEV_CONTACT_CAP
};

/* The events of one sample as LEVR_EV_* bits. */
LEV_API unsigned levr_sample_events(const LevSample *s);

/* When each event was last seen: pushed every step, so a frame drawn at
 * 1/fps can show what happened between two frames. */
typedef struct LevrSpan {
    double t_last[5];        /* s, latest sample time of each LEVR_EV_* bit (-inf: never) */
    double wall_pos[3];      /* m, centre at the latest wall contact */
} LevrSpan;

LEV_API void levr_span_init(LevrSpan *sp);
LEV_API void levr_span_push(LevrSpan *sp, const LevSample *s);
/* Light in f every event seen at a sample time in (t_from, f->t] (contacts,
 * sat_voltage, sat_current) and move contact_pos to the latest wall contact
 * among them.  t_from: the time of the previous frame (-INFINITY: none). */
LEV_API void levr_span_apply(const LevrSpan *sp, double t_from, LevrFrame *f);

/* Fill the geometry, HUD values, chart settings and camera of *f from the
 * model and one sample (pure data, no GL).  Leaves the strip chart empty
 * (n_history = 0, history_window = the model's render.chart.window): see
 * levr_history_fill. */
#define LEV_HISTORY_WINDOW 5.0   /* s */
LEV_API void levr_frame_fill(const LevModel *m, const LevSample *s, LevrFrame *f);

/* A ring of recent samples for the strip chart.  Push every sample; it keeps
 * a new sample only once the newest kept one lies at least
 * window / (LEV_HISTORY_MAX - 2) s after the one before it (the newest
 * sample always replaces the newest slot until then), so kept samples are at
 * least that far apart and LEV_HISTORY_MAX of them span the whole window at
 * any dt. */
typedef struct LevrHistory {
    double window;                 /* s */
    double spacing;                /* s, minimum time between kept samples */
    int head;                      /* index of the newest sample */
    int n;                         /* samples held */
    double t[LEV_HISTORY_MAX];     /* s */
    double y[LEV_HISTORY_MAX];     /* m */
    double v[LEV_HISTORY_MAX];     /* V */
    double sp[LEV_HISTORY_MAX];    /* m, setpoint (NaN: none) */
    double vcmd[LEV_HISTORY_MAX];  /* V, commanded (NaN: unknown) */
    double i[LEV_HISTORY_MAX];     /* A (NaN: unknown) */
    double r[LEV_HISTORY_MAX];     /* m, radial offset */
    unsigned ev[LEV_HISTORY_MAX];  /* LEVR_EV_* bits of every sample folded into the slot */
} LevrHistory;

LEV_API void levr_history_init(LevrHistory *h, double window_s);
/* Push (t, y, v); the other channels NaN. */
LEV_API void levr_history_push(LevrHistory *h, double t, double y, double v);
/* Push every channel of a sample (t, y, v, setpoint, v_cmd, i_a, radial). */
LEV_API void levr_history_push_sample(LevrHistory *h, const LevSample *s);
/* Copy the samples within the window before the newest one into f (oldest
 * first, plus the one sample before the window so the line reaches the left
 * edge) and set f->history_window. */
LEV_API void levr_history_fill(const LevrHistory *h, LevrFrame *f);

/* The measured heights of the model's render.measured log (none: has_measured
 * false) at f->t and at each f->hist_t, linear between the log's samples,
 * NaN outside its time range.  Call after levr_history_fill. */
LEV_API void levr_frame_measured(const LevModel *m, LevrFrame *f);

/* Names before the prefixes were made one per module (kept for one release). */
typedef LevrFrame LevDrawFrame;
typedef LevrHistory LevDrawHistory;
#define lev_draw_frame_fill   levr_frame_fill
#define lev_draw_history_init levr_history_init
#define lev_draw_history_push levr_history_push
#define lev_draw_history_fill levr_history_fill

#endif
