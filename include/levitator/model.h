/* levitator — the immutable model: physical parameters and the loaded scene.
 *
 * CONVENTIONS (shared by every module)
 *   - SI units everywhere; the unit of each field is in the comment beside it.
 *   - World frame: ODE's, y axis up, tube axis along y through x = z = 0,
 *     fan grille at world y = 0, top cap at world y = tube_length.
 *   - "y" in every output is the height of the sphere's lowest point above
 *     the grille: y = centre_y - radius (0 when resting on the grille).
 *   - Quaternions are ODE's order (w, x, y, z).
 *
 * A LevModel is filled once by levs_scene_load() (or lev_model_default())
 * and then only read: every step function takes `const LevModel *`.
 */
#ifndef LEVITATOR_MODEL_H
#define LEVITATOR_MODEL_H

#include "levitator/export.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "levitator/export.h"

/* The fan's law (fan.model; docs/design.md, "The model"). */
typedef enum LevFanModel {
    LEV_FAN_PAPER = 0,   /* F = C w^2 (+ drag -B |vy| vy): the paper's eq. 6 and 1 */
    LEV_FAN_GAP_FLOW,    /* F = k_L s |s|, s = (k_V w - A_ball vy) / A_gap: air through the annular gap */
    LEV_FAN_AIRSPEED     /* F = B z |z|, z = a - k_h y - vy: FloatShield's law (a: the lag actuator's air speed) */
} LevFanModel;

/* The motor's model (motor.model). */
typedef enum LevMotorModel {
    LEV_MOTOR_DC = 0,    /* the DC motor of the paper (eq. 18): state [i_a, w] */
    LEV_MOTOR_PT2,       /* w'' = (k_s v - w) / T^2 - 2 d w' / T: state [w', w] */
    LEV_MOTOR_LAG        /* a' = (k_s (u - u_0) - a) / T: state [0, a], a the air speed (m/s) */
} LevMotorModel;

/* Physical parameters (scene keys in brackets). */
typedef struct LevParams {
    LevFanModel fan_model;      /* [fan.model] */
    LevMotorModel motor_model;  /* [motor.model] */
    /* DC motor: L di/dt = v - R i - k w ; J dw/dt = k i - b w   (paper eq. 18) */
    double R;            /* ohm        [motor.resistance] */
    double L;            /* H          [motor.inductance] */
    double k;            /* V s/rad = N m/A, k_T = k_v  [motor.k] */
    double J;            /* kg m^2     [motor.inertia] */
    double b;            /* N m s      [motor.viscous_friction] */
    double v_max;        /* V, applied voltage is clamped to [0, v_max]  [motor.v_max] */
    double i_max;        /* A, current limit of the driver; 0 = none  [motor.i_max] */
    /* PT2 motor (motor.model pt2; v_max applies too):
     *   w'' = (k_s v - w) / T^2 - 2 d w' / T                         (PyMoskito's ball in tube) */
    double T_m;          /* s          [motor.time_constant] */
    double d_m;          /* 1, damping [motor.damping] */
    double k_s;          /* rad/s per V [motor.gain]; motor.model lag: m/s per input unit */
    /* lag actuator (motor.model lag; T_m and k_s above): a' = (k_s (u - u_0) - a) / T_m,
     * u in the input's unit (percent for FloatShield, v_max = 100) */
    double u_0;          /* input unit  [motor.u_offset] */
    /* fan: thrust on the sphere F = C w^2 along +y                     (paper eq. 6) */
    double C;            /* N s^2      [fan.thrust_coeff] */
    /* fan, fan.model gap_flow: F = k_L s |s|, s = (k_V w - A_ball vy) / A_gap m/s,
     * A_ball = pi r^2, A_gap = pi (R_tube^2 - r^2); no drag term B */
    double k_V;          /* m^3 per rad, volume flow per fan angle  [fan.flow_coeff] */
    double k_L;          /* N s^2/m^2  [fan.force_coeff] */
    /* fan, fan.model airspeed: F = B z |z|, z = a - k_h y - vy (B: sphere.drag_coeff) */
    double k_h;          /* 1/s, air speed lost per metre of height [fan.height_decay] */
    /* sphere: m dv/dt = C w^2 - B |v| v - m g                          (paper eq. 1, drag sign fixed) */
    double m;            /* kg         [sphere.mass] */
    double radius;       /* m          [sphere.radius] */
    double B;            /* kg/m       [sphere.drag_coeff] */
    double restitution;  /* 0..1       [sphere.restitution] */
    double friction;     /* Coulomb mu [sphere.friction] */
    /* tube */
    double tube_length;  /* m          [tube.length] */
    double tube_radius;  /* m, inner   [tube.inner_radius] */
    double g;            /* m/s^2      [gravity] */
} LevParams;

/* A (time, value) pair: (s, V) for steps, (s duration, V) for pulse trains,
 * (s, m) for setpoints, (s, V) for CSV samples. */
typedef struct LevPair {
    double t;
    double value;
} LevPair;

typedef enum LevInputType {
    LEV_INPUT_CONSTANT = 0, /* input.volts */
    LEV_INPUT_STEPS,        /* input.steps: [[t, V], ...], held; 0 V before the first */
    LEV_INPUT_PULSE,        /* input.{base, level, start, width} */
    LEV_INPUT_PULSE_TRAIN,  /* input.train: [[duration, V], ...] from input.start, then input.base; input.repeat */
    LEV_INPUT_RAMP,         /* input.{from, to, start, duration}: from V until start, linear to `to`, held */
    LEV_INPUT_SINE,         /* input.{offset, amplitude, frequency (Hz), phase (rad)}: offset + amplitude sin(2 pi f t + phase) */
    LEV_INPUT_CSV,          /* input.{file, interp: hold|linear}: t,v samples */
    LEV_INPUT_PID,          /* closed loop */
    LEV_INPUT_STATE_FEEDBACK,/* closed loop */
    LEV_INPUT_PLUGIN,       /* closed loop: a C plugin (input.library, input.params; levitator/controller.h) */
    LEV_INPUT_EXTERNAL,     /* closed loop: a process over a pipe (input.command, input.timeout) */
    LEV_INPUT_LOG           /* input.log: a measured log's input replayed (units, offsets, delay; held) */
} LevInputType;

typedef enum LevAntiWindup {
    LEV_AW_CLAMP = 0,       /* conditional integration (default) */
    LEV_AW_BACK_CALC,       /* back-calculation with tracking time input.tracking_time */
    LEV_AW_OFF
} LevAntiWindup;

typedef struct LevInputSpec {
    LevInputType type;
    /* open loop */
    double volts;                       /* V, constant */
    LevPair *steps;    int n_steps;     /* (s, V), sorted by time */
    double base, level, start, width;   /* V, V, s, s (pulse; base/start also train, start ramp/sine) */
    LevPair *train;    int n_train;     /* (duration s, V) */
    bool repeat;                        /* pulse_train repeats forever */
    double from, to, duration;          /* ramp: V, V, s */
    double offset, amplitude, frequency, phase; /* sine: V, V, Hz, rad */
    /* the scene said `hover` (v* of lev_equilibrium) for these voltages */
    bool volts_hover, base_hover, level_hover, from_hover, to_hover, offset_hover;
    char *file;                         /* csv: path as resolved against the scene's folder */
    bool linear;                        /* csv: interpolate linearly (else hold) */
    LevPair *samples;  int n_samples;   /* csv: loaded (s, V) samples, sorted */
    /* closed loop */
    double kp, ki, kd;                  /* V/m, V/(m s), V s/m */
    double d_filter;                    /* s, time constant of the derivative filter */
    double sample_period;               /* s, controller period (default 0.01) */
    LevAntiWindup anti_windup;
    double tracking_time;               /* s, back-calculation tracking time constant */
    LevPair *setpoints; int n_setpoints;/* (s, m), held (or ramped: setpoint_ramp) */
    bool setpoint_ramp;                 /* interpolate linearly between setpoints */
    double q[5];  int n_q;              /* LQR state weights: diag over [i, w, y, vy, integral] */
    double r;                           /* LQR input weight, 1/V^2 */
    double observer_speed;              /* observer poles this many times faster than the controller's */
    /* your own controller (docs/design.md, "Inputs and controllers") */
    char *library;                      /* plugin: shared object, resolved against the scene's folder */
    char *params;                       /* plugin: "kp=1.5 ki=1" from the input.params mapping (or NULL) */
    char **command;    int n_command;   /* external: argv (NULL-terminated, n_command >= 1) */
    double timeout;                     /* external: s, the longest wait for one answer */
    int protocol;                       /* external: 1 (default) or 2 (the header carries the facts) */
    /* log (src/scene/scene_log.h): the descriptor's path; its input is in samples (held) */
    char *log;
    LevPair *measured;  int n_measured; /* log: (s, m) the measured heights, for the summary */
} LevInputSpec;

typedef struct LevSensorSpec {          /* height sensor (time-of-flight-like) */
    double period;                      /* s, 0 = every controller sample */
    double noise_std;                   /* m, Gaussian */
    double quantization;                /* m, 0 = none */
    double delay;                       /* s */
    double range_min, range_max;        /* m, readings clipped into this range */
    bool   tachometer;                  /* the controller also reads omega */
    double tach_noise_std;              /* rad/s */
    bool   active;                      /* a sensor.* key was set (or the preset has a
                                         * sensor): open-loop runs read it too (CSV
                                         * column y_measured) */
} LevSensorSpec;

/* ---- render.chart.* and render.crf (the renderer's keys; one block) ---- */
enum { LEV_CHART_HEIGHT = 0, LEV_CHART_RADIAL = 1 };                       /* render.chart.left */
enum { LEV_CHART_VOLTAGE = 0, LEV_CHART_CURRENT = 1, LEV_CHART_NONE = 2 }; /* render.chart.right */
typedef struct LevChartSpec {           /* the strip chart of the HUD column */
    int left;                           /* LEV_CHART_HEIGHT (mm) or LEV_CHART_RADIAL (mm off the axis) */
    int right;                          /* LEV_CHART_VOLTAGE (V), _CURRENT (A) or _NONE */
    double left_range[2];  int n_left_range;   /* m; n = 0: auto (see docs/design.md, "Rendering pipeline") */
    double right_range[2]; int n_right_range;  /* V or A; n = 0: 0 .. v_max or 0 .. i_max */
    double window;                      /* s of history shown */
} LevChartSpec;
#define LEV_RENDER_CRF_DEFAULT 16       /* render.crf: H.264 constant rate factor, 0 (lossless) .. 51 */
/* ---- end of the renderer's block ---------------------------------------- */

typedef struct LevRenderSpec {
    int width, height;                  /* px */
    double fps;                         /* frames per simulated second */
    int msaa;                           /* samples: 0, 1, 2 or 4 */
    char camera[32];                    /* "split" (default), "track", "wide" */
    int crf;                            /* H.264 quality: lower is better and larger [render.crf] */
    LevChartSpec chart;                 /* [render.chart.*] */
} LevRenderSpec;

#define LEV_RENDER_MIN_PX 16            /* render.width, render.height */
#define LEV_RENDER_MAX_PX 8192
#define LEV_RENDER_MAX_FPS 1000.0
/* One frame per 10 s at least: the video's time base is 1/fps, and at 1e-300
 * frames per second the encoder cannot represent it. */
#define LEV_RENDER_MIN_FPS 0.1
/* The most samples of a frame, width x height x max(1, msaa): about 20 bytes
 * each in the framebuffers (colour, depth, resolve, cache), 2^25 = 4K UHD at
 * 4x MSAA, about 700 MB; 8192 x 8192 at 4x would take 5.4 GB. */
#define LEV_RENDER_MAX_SAMPLES (1L << 25)

/* The one check of render settings (the scene's key table enforces the same
 * ranges; this serves callers that fill a LevRenderSpec themselves): size
 * within LEV_RENDER_MIN_PX..MAX_PX, msaa 0, 1, 2 or 4, a known camera; with
 * `moving` (video or frames) fps in (0, LEV_RENDER_MAX_FPS]; with `video` an
 * even width and height (H.264).  Returns 0, or -1 with
 * "render.KEY: what is wrong" in err. */
LEV_API int lev_render_spec_check(const LevRenderSpec *rs, bool moving, bool video, char *err,
                                  size_t err_size);

/* The GL backends a run may ask for (--gl): "osmesa", "egl", "auto". */
LEV_API bool lev_gl_backend_valid(const char *name);
#define LEV_GL_BACKENDS "osmesa, egl or auto"

typedef struct LevInitial {
    double y, vy;                       /* m (lowest point above grille), m/s */
    double x, z;                        /* m, horizontal offset of the centre from the axis */
    double vx, vz;                      /* m/s, horizontal velocity */
    double omega, i_a;                  /* rad/s, A (resolved: "hover" already replaced) */
    bool omega_hover, i_a_hover;        /* the scene said "hover" */
    double omega_rate;                  /* rad/s^2, motor.model pt2: the fan's acceleration w'(0) */
    double airspeed;                    /* m/s, motor.model lag: the air speed a(0) */
    bool airspeed_hover;
} LevInitial;

/* A list of strings from the scene, each with its line in the file (0: set
 * by --set). */
typedef struct LevTextList {
    char **text;
    int *line;
    int n;
} LevTextList;

typedef struct LevModel {
    char source[512];                   /* scene file path, or "<default>" */
    char preset[32];                    /* "paper" or "balltube_tud" */
    LevParams p;
    double duration;                    /* s */
    double dt;                          /* s, 1e-5 .. 1e-2 */
    uint64_t seed;
    LevInitial init;
    LevInputSpec input;
    LevSensorSpec sensor;
    double dist_force_std;              /* N, lateral force std per horizontal axis [disturbance.force_std] */
    double dist_interval;               /* s, redraw period [disturbance.interval] */
    double csv_period;                  /* s, 0 = every step [output.csv_period] */
    bool   csv_extra;                   /* vx,vz,radial,spin_*,f_* columns [output.extra_columns] */
    LevRenderSpec render;
    char *render_measured;              /* render.measured: a measured log's descriptor (path) */
    LevPair *measured_render; int n_measured_render; /* its heights (s, m), read with the scene */
    LevTextList expect;                 /* expectations [expect], grammar in run/run_expect.h */
    /* The parameters the controllers believe (their design model): p with
     * the scene's design: section applied, and without the plant-only
     * overrides (--set plant.KEY=..., a sweep's samples:).  Valid when
     * has_design; otherwise the controllers use p (lev_design_params). */
    LevParams design;
    bool has_design;
} LevModel;

/* The parameters a controller is designed on: &m->design when the scene
 * separates them from the plant (m->has_design), else &m->p. */
LEV_API const LevParams *lev_design_params(const LevModel *m);

/* The paper's parameters (eq. 25), exact to double precision. */
LEV_API void lev_params_paper(LevParams *p);

/* The TU Dresden ball-in-tube rig (PyMoskito's values in SI units, w in
 * rad/s): fan.model gap_flow, motor.model pt2, 64.4 mm x 1.5 m tube, 60 mm
 * 2.8 g ball, 12 V supply.  The DC motor and paper fan fields keep the
 * paper's values (unused). */
LEV_API void lev_params_balltube_tud(LevParams *p);

/* FloatShield (AutomationShield): fan.model airspeed, motor.model lag,
 * input in percent (v_max 100), 3.84 g 30 mm ball, 254 mm of travel. */
LEV_API void lev_params_floatshield(LevParams *p);

/* The sensor a preset brings (floatshield: its time-of-flight sensor);
 * other presets leave s as it is. */
LEV_API void lev_sensor_preset(const char *name, LevSensorSpec *s);

/* Fill p with the named preset's parameters; -1 for an unknown name. */
LEV_API int lev_params_preset(const char *name, LevParams *p);

/* m^2: the ball's cross-section pi r^2 and the annular gap pi (R^2 - r^2). */
LEV_API double lev_area_ball(const LevParams *p);
LEV_API double lev_area_gap(const LevParams *p);

/* N, the fan's vertical force on the sphere at fan speed w (rad/s) and
 * sphere vertical speed vy (m/s), without the paper's drag term: C w^2
 * (paper) or k_L s |s| with s = (k_V w - A_ball vy) / A_gap (gap_flow);
 * airspeed: w is the air speed a (m/s), B z |z| with z = a - vy at y = 0
 * (lev_fan_force_at for a height). */
LEV_API double lev_fan_force(const LevParams *p, double w, double vy);
/* The same at height y (m; only fan.model airspeed depends on it). */
LEV_API double lev_fan_force_at(const LevParams *p, double w, double y, double vy);

/* "paper" / "gap_flow" / "airspeed", "dc" / "pt2" / "lag". */
LEV_API const char *lev_fan_model_name(LevFanModel f);
LEV_API const char *lev_motor_model_name(LevMotorModel mm);

/* The HUD's model label: "" for the paper's laws (fan paper, motor dc), else
 * "fan gap_flow, motor pt2", "fan airspeed, motor lag" and the like. */
LEV_API const char *lev_model_label(const LevParams *p);

/* Fill a model with the `paper` preset and the defaults of every key.
 * Owns nothing; safe to pass to lev_model_free(). */
LEV_API void lev_model_default(LevModel *m);

/* Free what a loaded model owns (lists, strings); the struct itself is the caller's. */
LEV_API void lev_model_free(LevModel *m);
LEV_API void lev_textlist_free(LevTextList *l);

/* Steps of a run of m: the last sample is at the largest n dt <= duration
 * (with 1e-9 relative slack for rounding), the one count every plant uses. */
LEV_API long lev_run_steps(const LevModel *m);

/* m, the top of the travel of the sphere's lowest point: heights lie in
 * [0, tube.length - 2 sphere.radius]. */
LEV_API double lev_travel_top(const LevParams *p);

/* The index of the first setpoint height outside [0, lev_travel_top] (NaN
 * included), or -1 when all are reachable: the one check the scene (with the
 * line of the pair) and the controllers (without) make. */
LEV_API int lev_setpoint_unreachable(const LevModel *m);

/* A 32-bit, never zero seed for GSL's generators from the scene's 64-bit seed
 * and a stream number (0: disturbance, 1: sensor noise), so that every seed
 * gives its own run. */
LEV_API unsigned long lev_seed32(uint64_t seed, uint64_t stream);

/* Hover equilibrium of the 1-D model (vy = 0):
 *   fan paper:    C w*^2 = m g             -> w* = sqrt(g m / C)
 *   fan gap_flow: k_L (k_V w* / A_gap)^2 = m g -> w* = A_gap sqrt(m g / k_L) / k_V
 *   motor dc:     i* = b w* / k, v* = R i* + k w*
 *   motor pt2:    v* = w* / k_s, i* = 0 (the first motor state is w' = 0). */
typedef struct LevEquilibrium {
    double omega;   /* rad/s */
    double i_a;     /* A (dc), 0 (pt2) */
    double v;       /* V */
} LevEquilibrium;
LEV_API LevEquilibrium lev_equilibrium(const LevParams *p);
/* The same at height y (m): fan.model airspeed with fan.height_decay > 0
 * hovers at one height per input,
 *   motor lag, fan airspeed: B (a* - k_h y)^2 = m g -> a* = sqrt(m g / B) + k_h y,
 *                            v* = u_0 + a* / k_s (input unit), i* = 0;
 * every other law hovers anywhere (y is ignored).  lev_equilibrium is y = 0. */
LEV_API LevEquilibrium lev_equilibrium_at(const LevParams *p, double y);

/* The motor's state at t = 0 from the scene's initial.*: dc [i_a, omega],
 * pt2 [omega_rate, omega], lag [0, airspeed] (the second slot is what the
 * air law reads: w in rad/s, or a in m/s). */
LEV_API void lev_initial_motor(const LevModel *m, double x[2]);

#endif
