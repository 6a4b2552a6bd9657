/* Scene loader (levs_): keys, nesting, overrides, preset order, hover, CSV
 * input, and the message of every error class (file, line, key). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/scene.h"
#include "levitator/sim.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef LEV_BAD_SCENES_DIR
#define LEV_BAD_SCENES_DIR "tests/bad_scenes"
#endif

static char err[2048];

/* |a - b| <= tol, in double (cmocka 1.1.5 compares only floats); tol 0 = exact. */
#define assert_near(a, b, tol) near_((a), (b), (tol), #a, __FILE__, __LINE__)
static void near_(double a, double b, double tol, const char *what, const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s:%d: %s = %.17g, want %.17g (tol %g)\n", file, line, what, a, b, tol);
        fail();
    }
}

static int load(const char *text, const char *const *ov, int n, LevModel *m)
{
    err[0] = '\0';
    return levs_scene_load_string("t.yaml", text, ov, n, m, err, sizeof err);
}

/* Load must fail with a message containing `want`. */
static void expect_fail(const char *text, const char *const *ov, int n, const char *want)
{
    LevModel m;
    int rc = load(text, ov, n, &m);
    if (rc != -1 || strstr(err, want) == NULL)
        print_error("scene:\n%s\nwant rc -1 and '%s'\ngot rc %d: '%s'\n", text, want, rc, err);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, want));
    assert_null(strchr(err, '\n'));           /* one message, one line */
    /* freed: nothing left to release */
    assert_null(m.input.steps);
    assert_null(m.input.file);
    assert_null(m.input.samples);
    assert_int_equal(m.input.n_steps, 0);
}

static void expect_msg(const char *text, const char *want)
{
    expect_fail(text, NULL, 0, want);
}

/* ---- successful loads ------------------------------------------------ */

static void test_empty_scene_is_default(void **st)
{
    (void)st;
    LevModel m, d;
    assert_int_equal(load("", NULL, 0, &m), 0);
    lev_model_default(&d);
    assert_string_equal(m.source, "t.yaml");
    assert_string_equal(m.preset, "paper");
    /* the paper's eq. 25 numbers, written out here */
    assert_near(m.p.R, 5.8, 1e-15);
    assert_near(m.p.L, 1e-3, 1e-18);
    assert_near(m.p.k, 0.0038, 1e-18);
    assert_near(m.p.m, 0.002, 1e-18);
    assert_near(m.p.g, 9.81, 1e-15);
    assert_near(m.duration, d.duration, 0);
    assert_near(m.dt, d.dt, 0);
    assert_int_equal(m.render.width, d.render.width);
    lev_model_free(&m);
    /* a comment-only file and a null document are empty scenes too */
    assert_int_equal(load("# nothing\n", NULL, 0, &m), 0);
    lev_model_free(&m);
    assert_int_equal(load("~\n", NULL, 0, &m), 0);
    lev_model_free(&m);
    /* an empty section: every key below it commented out */
    assert_int_equal(load("motor:\n  # resistance: 6\nduration: 3\n", NULL, 0, &m), 0);
    assert_near(m.p.R, 5.8, 1e-15);
    assert_near(m.duration, 3, 0);
    lev_model_free(&m);
}

static const char FAMILIES[] =
    "preset: paper\n"
    "duration: 2.5\n"
    "dt: 0.0005\n"
    "seed: 18446744073709551615\n"
    "motor:\n"
    "  resistance: 6.1\n"
    "  inductance: 2e-3\n"
    "  k: 0.004\n"
    "  inertia: 1.0e-6\n"
    "  viscous_friction: 3e-6\n"
    "  v_max: 12\n"
    "  i_max: 1.5\n"
    "fan: {thrust_coeff: 9e-8}\n"
    "sphere: {mass: 0.0025, radius: 0.02, drag_coeff: 0.03, restitution: 0.5, friction: 0.1}\n"
    "tube:\n"
    "  length: 1.2\n"
    "  inner_radius: 0.03\n"
    "gravity: 1.62\n"
    "initial: {y: 0.1, vy: -0.5, x: 0.001, z: -0.002, vx: 0.03, vz: -0.04, omega: 100, i_a: 0.25}\n"
    "input:\n"
    "  type: pid\n"
    "  volts: 4.5\n"
    "  steps:\n"
    "    - [0, 3]\n"
    "    - [1.5, 4.25]\n"
    "  base: 1\n"
    "  level: 6\n"
    "  start: 0.5\n"
    "  width: 0.25\n"
    "  train: [[0.1, 5], [0.2, 2]]\n"
    "  repeat: true\n"
    "  from: 0\n"
    "  to: 9\n"
    "  duration: 3\n"
    "  offset: 3.2\n"
    "  amplitude: 0.5\n"
    "  frequency: 2\n"
    "  phase: -1.5\n"
    "  file: data/in.csv\n"
    "  interp: linear\n"
    "  kp: 40\n"
    "  ki: 10\n"
    "  kd: 8\n"
    "  d_filter: 0.01\n"
    "  sample_period: 0.002\n"
    "  anti_windup: back_calculation\n"
    "  tracking_time: 0.2\n"
    "  setpoints: [[0, 0.3], [2, 0.5], [2, 0.6]]\n"
    "  setpoint_ramp: True\n"
    "  q: [1, 2, 300, 4, 0.5]\n"
    "  r: 0.1\n"
    "  observer_speed: 5\n"
    "sensor:\n"
    "  period: 0.004\n"
    "  noise_std: 0.001\n"
    "  quantization: 0.0005\n"
    "  delay: 0.003\n"
    "  range_min: 0.01\n"
    "  range_max: 1.1\n"
    "  tachometer: true\n"
    "  tach_noise_std: 2\n"
    "disturbance: {force_std: 1e-4, interval: 0.1}\n"
    "output: {csv_period: 0.01}\n"
    "render: {width: 320, height: 240, fps: 60, msaa: 2, camera: wide}\n";

static void test_every_family(void **st)
{
    (void)st;
    LevModel m;
    /* the file sets the keys of every input type: with the type switched by
     * --set, the file's keys of other types are not an error (scene_check.c) */
    const char *const sw[] = { "input.type=pid" };
    int rc = load(FAMILIES, sw, 1, &m);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_near(m.duration, 2.5, 0);
    assert_near(m.dt, 0.0005, 0);
    assert_true(m.seed == UINT64_MAX);
    assert_near(m.p.R, 6.1, 0);
    assert_near(m.p.L, 2e-3, 0);
    assert_near(m.p.k, 0.004, 0);
    assert_near(m.p.J, 1e-6, 0);
    assert_near(m.p.b, 3e-6, 0);
    assert_near(m.p.v_max, 12, 0);
    assert_near(m.p.i_max, 1.5, 0);
    assert_near(m.p.C, 9e-8, 0);
    assert_near(m.p.m, 0.0025, 0);
    assert_near(m.p.radius, 0.02, 0);
    assert_near(m.p.B, 0.03, 0);
    assert_near(m.p.restitution, 0.5, 0);
    assert_near(m.p.friction, 0.1, 0);
    assert_near(m.p.tube_length, 1.2, 0);
    assert_near(m.p.tube_radius, 0.03, 0);
    assert_near(m.p.g, 1.62, 0);
    assert_near(m.init.y, 0.1, 0);
    assert_near(m.init.vy, -0.5, 0);
    assert_near(m.init.x, 0.001, 0);
    assert_near(m.init.z, -0.002, 0);
    assert_near(m.init.vx, 0.03, 0);
    assert_near(m.init.vz, -0.04, 0);
    assert_near(m.init.omega, 100, 0);
    assert_near(m.init.i_a, 0.25, 0);
    assert_false(m.init.omega_hover);
    assert_int_equal(m.input.type, LEV_INPUT_PID);
    assert_near(m.input.volts, 4.5, 0);
    assert_int_equal(m.input.n_steps, 2);
    assert_near(m.input.steps[1].t, 1.5, 0);
    assert_near(m.input.steps[1].value, 4.25, 0);
    assert_near(m.input.base, 1, 0);
    assert_near(m.input.level, 6, 0);
    assert_near(m.input.start, 0.5, 0);
    assert_near(m.input.width, 0.25, 0);
    assert_int_equal(m.input.n_train, 2);
    assert_near(m.input.train[0].t, 0.1, 0);
    assert_near(m.input.train[1].value, 2, 0);
    assert_true(m.input.repeat);
    assert_near(m.input.from, 0, 0);
    assert_near(m.input.to, 9, 0);
    assert_near(m.input.duration, 3, 0);
    assert_near(m.input.offset, 3.2, 0);
    assert_near(m.input.amplitude, 0.5, 0);
    assert_near(m.input.frequency, 2, 0);
    assert_near(m.input.phase, -1.5, 0);
    assert_string_equal(m.input.file, "data/in.csv");  /* from a string: as written */
    assert_true(m.input.linear);
    assert_int_equal(m.input.n_samples, 0);           /* type pid: the CSV is not read */
    assert_near(m.input.kp, 40, 0);
    assert_near(m.input.ki, 10, 0);
    assert_near(m.input.kd, 8, 0);
    assert_near(m.input.d_filter, 0.01, 0);
    assert_near(m.input.sample_period, 0.002, 0);
    assert_int_equal(m.input.anti_windup, LEV_AW_BACK_CALC);
    assert_near(m.input.tracking_time, 0.2, 0);
    assert_int_equal(m.input.n_setpoints, 3);
    assert_near(m.input.setpoints[2].value, 0.6, 0);
    assert_true(m.input.setpoint_ramp);
    assert_int_equal(m.input.n_q, 5);
    assert_near(m.input.q[2], 300, 0);
    assert_near(m.input.q[4], 0.5, 0);
    assert_near(m.input.r, 0.1, 0);
    assert_near(m.input.observer_speed, 5, 0);
    assert_near(m.sensor.period, 0.004, 0);
    assert_near(m.sensor.noise_std, 0.001, 0);
    assert_near(m.sensor.quantization, 0.0005, 0);
    assert_near(m.sensor.delay, 0.003, 0);
    assert_near(m.sensor.range_min, 0.01, 0);
    assert_near(m.sensor.range_max, 1.1, 0);
    assert_true(m.sensor.tachometer);
    assert_near(m.sensor.tach_noise_std, 2, 0);
    assert_near(m.dist_force_std, 1e-4, 0);
    assert_near(m.dist_interval, 0.1, 0);
    assert_near(m.csv_period, 0.01, 0);
    assert_int_equal(m.render.width, 320);
    assert_int_equal(m.render.height, 240);
    assert_near(m.render.fps, 60, 0);
    assert_int_equal(m.render.msaa, 2);
    assert_string_equal(m.render.camera, "wide");
    lev_model_free(&m);
}

static void test_choices_and_bool_aliases(void **st)
{
    (void)st;
    static const struct { const char *text; LevAntiWindup aw; } aw[] = {
        { "input: {anti_windup: clamp}", LEV_AW_CLAMP },
        { "input: {anti_windup: off}", LEV_AW_OFF },
        { "input: {anti_windup: true}", LEV_AW_CLAMP },
        { "input: {anti_windup: false}", LEV_AW_OFF },
        { "input: {anti_windup: back_calculation}", LEV_AW_BACK_CALC },
    };
    const char *const pid[] = { "input.type=pid", "input.setpoints=[[0, 0.5]]" };
    for (size_t i = 0; i < sizeof aw / sizeof aw[0]; i++) {
        LevModel m;
        assert_int_equal(load(aw[i].text, pid, 2, &m), 0);
        assert_int_equal(m.input.anti_windup, aw[i].aw);
        lev_model_free(&m);
    }
    static const char *const types[] = { "constant", "steps", "pulse", "pulse_train", "ramp",
                                         "sine", "csv", "pid", "state_feedback", "plugin",
                                         "external" };
    static const LevInputType tv[] = { LEV_INPUT_CONSTANT, LEV_INPUT_STEPS, LEV_INPUT_PULSE,
                                       LEV_INPUT_PULSE_TRAIN, LEV_INPUT_RAMP, LEV_INPUT_SINE,
                                       LEV_INPUT_CSV, LEV_INPUT_PID, LEV_INPUT_STATE_FEEDBACK,
                                       LEV_INPUT_PLUGIN, LEV_INPUT_EXTERNAL };
    for (size_t i = 0; i < 11; i++) {
        char text[512];
        /* enough of each type's requirements to pass the cross-checks */
        snprintf(text, sizeof text,
                 "input:\n  steps: [[0, 1]]\n  width: 0.1\n  train: [[0.1, 2]]\n"
                 "  setpoints: [[0, 0.5]]\n  library: x.so\n  command: [x]\n");
        char ty[64];
        snprintf(ty, sizeof ty, "input.type=%s", types[i]);
        const char *const ov[] = { ty };
        LevModel m;
        if (tv[i] == LEV_INPUT_CSV)
            continue;   /* needs a file: test_csv_* */
        int rc = load(text, ov, 1, &m);
        if (rc)
            print_error("%s\n", err);
        assert_int_equal(rc, 0);
        assert_int_equal(m.input.type, tv[i]);
        lev_model_free(&m);
    }
    LevModel m;
    assert_int_equal(load("input: {type: csv, interp: hold}\nrender: {camera: track}",
                          (const char *const[]){ "input.type=constant" }, 1, &m), 0);
    assert_false(m.input.linear);
    assert_string_equal(m.render.camera, "track");
    lev_model_free(&m);
}

/* A key the input type does not read is an error naming the key and the type
 * (file or --set); a CSV period between two multiples of dt names them. */
static void test_unused_keys_and_csv_period(void **st)
{
    (void)st;
    expect_msg("input: {type: constant, setpoints: [[0, 2.0]]}\n",
               "t.yaml:1: input.setpoints: not used by input.type constant (it reads input.volts)");
    expect_msg("input:\n  type: pulse\n  width: 1\n  kp: 3\n",
               "t.yaml:4: input.kp: not used by input.type pulse");
    const char *const volts[] = { "input.volts=9" };
    expect_fail("input: {type: pulse, width: 1}\n", volts, 1,
                "--set input.volts: not used by input.type pulse (it reads input.base, input.level, "
                "input.start, input.width)");
    const char *const kp[] = { "input.kp=9" };
    expect_fail("", kp, 1, "--set input.kp: not used by input.type constant");
    /* switching the type by --set leaves the file's keys behind, but not --set's */
    const char *const sw[] = { "input.type=constant", "input.width=2" };
    expect_fail("input: {type: pulse, width: 1}\n", sw, 2, "--set input.width: not used by input.type constant");
    LevModel m;
    assert_int_equal(load("input: {type: pulse, width: 1}\n", sw, 1, &m), 0);
    lev_model_free(&m);
    expect_msg("output: {csv_period: 0.0015}\n",
               "t.yaml:1: output.csv_period: 0.0015 s is not a whole number of steps of dt = 0.001 s "
               "(nearest valid: 0.001 or 0.002)");
    expect_msg("dt: 0.002\noutput: {csv_period: 0.005}\n",
               "(nearest valid: 0.004 or 0.006)");
    static const char *const ok[] = { "output: {csv_period: 0.003}\n",
                                      "dt: 0.002\noutput: {csv_period: 0.001}\n",
                                      "dt: 0.0001\noutput: {csv_period: 0.0107}\n",
                                      "output: {csv_period: 0}\n" };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        int rc = load(ok[i], NULL, 0, &m);
        if (rc)
            print_error("%s: %s\n", ok[i], err);
        assert_int_equal(rc, 0);
        lev_model_free(&m);
    }
}

static void test_overrides_win_over_file(void **st)
{
    (void)st;
    const char *text = "motor:\n  resistance: 6\n  k: 0.004\ninput:\n  type: steps\n  steps: [[0, 3], [1, 4]]\n";
    const char *const ov[] = {
        "motor.resistance=7",
        "input.steps=[[0,3],[1.5,4]]",
        " sphere.mass = 0.003",           /* spaces around the key are allowed */
        "motor={k: 0.005, inertia: 2e-6}", /* a section as a flow mapping */
        "motor.resistance=8",             /* later overrides win */
        "render.camera='track'",
        "sensor.delay=0.004",
    };
    LevModel m;
    int rc = load(text, ov, 7, &m);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_near(m.p.R, 8, 0);
    assert_near(m.p.k, 0.005, 0);
    assert_near(m.p.J, 2e-6, 0);
    assert_near(m.p.m, 0.003, 0);
    assert_int_equal(m.input.n_steps, 2);
    assert_near(m.input.steps[1].t, 1.5, 0);
    assert_near(m.input.steps[1].value, 4, 0);
    assert_string_equal(m.render.camera, "track");
    assert_near(m.sensor.delay, 0.004, 0);
    lev_model_free(&m);
}

static void test_preset_applied_first(void **st)
{
    (void)st;
    /* preset written last in the file, and again as an override: the keys
     * written around it still win */
    const char *text = "motor: {resistance: 6.5}\nsphere: {mass: 0.004}\npreset: paper\n";
    const char *const ov[] = { "sphere.mass=0.005", "preset=paper" };
    LevModel m;
    assert_int_equal(load(text, ov, 2, &m), 0);
    assert_near(m.p.R, 6.5, 0);
    assert_near(m.p.m, 0.005, 0);
    assert_near(m.p.k, 0.0038, 1e-18);   /* from the preset */
    assert_string_equal(m.preset, "paper");
    lev_model_free(&m);
}

static void test_hover_resolved_after_all_keys(void **st)
{
    (void)st;
    /* hover written before the parameters it depends on, and one of them overridden */
    const char *text = "initial: {omega: hover, i_a: hover}\n"
                       "sphere: {mass: 0.003}\n"
                       "fan: {thrust_coeff: 1.0e-7}\n"
                       "motor: {k: 0.005, viscous_friction: 2e-6}\n";
    const char *const ov[] = { "gravity=9.0" };
    LevModel m;
    assert_int_equal(load(text, ov, 1, &m), 0);
    double w = sqrt(9.0 * 0.003 / 1.0e-7);   /* C w^2 = m g */
    double i = 2e-6 * w / 0.005;              /* k i = b w */
    assert_near(m.init.omega, w, 1e-12 * w);
    assert_near(m.init.i_a, i, 1e-12 * i);
    assert_true(m.init.omega_hover);
    assert_true(m.init.i_a_hover);
    lev_model_free(&m);

    /* the paper's preset: sqrt(g m / C) = 487.96 rad/s */
    assert_int_equal(load("initial: {omega: hover}", NULL, 0, &m), 0);
    assert_near(m.init.omega, 487.96, 0.005);
    assert_false(m.init.i_a_hover);
    assert_near(m.init.i_a, 0, 0);
    lev_model_free(&m);

    /* a number after hover clears it; hover quoted is still the string hover */
    const char *const ov2[] = { "initial.omega=100", "initial.i_a='hover'" };
    assert_int_equal(load("initial: {omega: hover}", ov2, 2, &m), 0);
    assert_near(m.init.omega, 100, 0);
    assert_false(m.init.omega_hover);
    assert_true(m.init.i_a_hover);
    lev_model_free(&m);
}

static void test_hover_voltages(void **st)
{
    (void)st;
    const char *text = "motor: {resistance: 6, k: 0.005, viscous_friction: 2e-6}\n"
                       "sphere: {mass: 0.003}\nfan: {thrust_coeff: 1.0e-7}\ngravity: 9.5\n"
                       "input: {volts: hover, base: hover, level: 9, from: hover, to: hover, offset: hover}\n";
    LevModel m;
    int rc = load(text, (const char *const[]){ "input.type=constant" }, 1, &m);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    double w = sqrt(9.5 * 0.003 / 1.0e-7), i = 2e-6 * w / 0.005;
    double v = 6 * i + 0.005 * w;             /* v* = R i* + k w* */
    assert_near(m.input.volts, v, 1e-12 * v);
    assert_near(m.input.base, v, 1e-12 * v);
    assert_near(m.input.from, v, 1e-12 * v);
    assert_near(m.input.to, v, 1e-12 * v);
    assert_near(m.input.offset, v, 1e-12 * v);
    assert_near(m.input.level, 9, 0);
    lev_model_free(&m);
    /* the paper: v* = R b omega* / k + k omega* = 3.2075 V */
    assert_int_equal(load("input: {volts: hover}", NULL, 0, &m), 0);
    assert_near(m.input.volts, 3.2075, 5e-5);
    lev_model_free(&m);
}

/* Every scene shipped in scenes/ loads (the one registry of scenes). */
static void test_shipped_scenes_load(void **st)
{
    (void)st;
    DIR *d = opendir("scenes");
    if (!d)
        print_error("cannot open scenes/ (run from the repository root)\n");
    assert_non_null(d);
    int n = 0, failed = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len <= 5 || strcmp(e->d_name + len - 5, ".yaml") != 0)
            continue;
        char path[512];
        snprintf(path, sizeof path, "scenes/%s", e->d_name);
        LevModel m;
        if (levs_scene_load(path, NULL, 0, &m, err, sizeof err) != 0) {
            print_error("%s\n", err);
            failed++;
            continue;
        }
        if (m.input.type == LEV_INPUT_CSV && m.input.n_samples < 1) {
            print_error("%s: no CSV samples\n", path);
            failed++;
        }
        lev_model_free(&m);
        n++;
    }
    closedir(d);
    assert_int_equal(failed, 0);
    assert_true(n >= 1);
}

/* ---- error classes: file, line and key --------------------------------- */

static void test_exact_messages(void **st)
{
    (void)st;
    LevModel m;
    assert_int_equal(load("# a scene\nsphere:\n  radius: 0.02\n\n  mass: -0.002\n", NULL, 0, &m), -1);
    assert_string_equal(err, "t.yaml:5: sphere.mass: must be in [1e-09, 1000] (got -0.002)");
    assert_int_equal(load("dt: 1\n", NULL, 0, &m), -1);
    assert_string_equal(err, "t.yaml:1: dt: must be in [1e-05, 0.01] (got 1)");
    const char *const ov[] = { "motor.v_max=2000" };
    assert_int_equal(load("", ov, 1, &m), -1);
    assert_string_equal(err, "--set motor.v_max: must be > 0 and <= 1000 (got 2000)");
    assert_int_equal(load("motor:\n  k: \"3\"\n", NULL, 0, &m), -1);
    assert_string_equal(err, "t.yaml:2: motor.k: must be a number, not a string (got \"3\")");
}

static void test_unknown_and_duplicate_keys(void **st)
{
    (void)st;
    expect_msg("duration: 1\nfoo: 3\n", "t.yaml:2: foo: unknown key");
    expect_msg("motor:\n  resistance: 5\n  resistence: 5\n", "t.yaml:3: motor.resistence: unknown key");
    expect_msg("\n\nmotor.k: 0.004\n", "t.yaml:3: motor.k: unknown key");
    expect_msg("motor:\n  k: 0.004\n  k: 0.005\n", "t.yaml:3: motor.k: duplicate key (first at line 2)");
    expect_msg("motor:\n  k: 0.004\nduration: 3\nmotor:\n  R: 1\n", "t.yaml:4: motor: duplicate key");
    expect_msg("motor: 3\n", "t.yaml:1: motor: must be a mapping");
    expect_msg("motor:\n  k:\n    a: 1\n", "t.yaml:3: motor.k: must be a number, not a mapping");
    expect_msg("preset: paper\npreset: paper\n", "t.yaml:2: preset: duplicate key");
    expect_msg("preset: bogus\n", "t.yaml:1: preset: unknown preset");
    expect_msg("- 1\n- 2\n", "t.yaml:1: a scene must be a mapping");
    expect_msg("[1, 2]: 3\n", "t.yaml:1: scene: keys must be names");
}

static void test_wrong_types(void **st)
{
    (void)st;
    expect_msg("duration: abc\n", "t.yaml:1: duration: must be a number (got abc)");
    expect_msg("duration: '3'\n", "t.yaml:1: duration: must be a number, not a string");
    expect_msg("duration:\n", "t.yaml:1: duration: must be a number (got null)");
    expect_msg("duration: [1]\n", "t.yaml:1: duration: must be a number, not a sequence");
    expect_msg("duration: .nan\n", "t.yaml:1: duration: must be a finite number (got .nan)");
    expect_msg("\nduration: -.inf\n", "t.yaml:2: duration: must be a finite number (got -.inf)");
    expect_msg("duration: 1e999\n", "t.yaml:1: duration: must be a finite number");
    expect_msg("render:\n  width: 320.5\n", "t.yaml:2: render.width: must be an integer (got 320.5)");
    expect_msg("render:\n  width: 8\n", "t.yaml:2: render.width: must be in [16, 8192] (got 8)");
    expect_msg("render: {msaa: 8}\n", "t.yaml:1: render.msaa: must be 0, 1, 2 or 4 (got 8)");
    expect_msg("seed: -1\n", "t.yaml:1: seed: must be >= 0 (got -1)");
    expect_msg("seed: 1.5\n", "t.yaml:1: seed: must be an integer (got 1.5)");
    expect_msg("seed: 18446744073709551616\n", "t.yaml:1: seed: must be < 2^64");
    expect_msg("input:\n  repeat: yes\n", "t.yaml:2: input.repeat: must be true or false (got yes)");
    expect_msg("input:\n  repeat: 'true'\n", "t.yaml:2: input.repeat: must be true or false (got \"true\")");
    expect_msg("input:\n  type: step\n", "t.yaml:2: input.type: must be constant, steps, pulse");
    expect_msg("input:\n  interp: 1\n", "t.yaml:2: input.interp: must be hold or linear (got 1)");
    expect_msg("input: {anti_windup: maybe}\n", "input.anti_windup: must be clamp, back_calculation or off");
    expect_msg("render: {camera: top}\n", "t.yaml:1: render.camera: must be split, track or wide (got top)");
    expect_msg("initial: {omega: fast}\n", "t.yaml:1: initial.omega: must be a number or hover (got fast)");
    expect_msg("input: {file: ''}\n", "t.yaml:1: input.file: must be a file name");
    expect_msg("input: {file: [a]}\n", "t.yaml:1: input.file: must be a file name, not a sequence");
}

static void test_ranges(void **st)
{
    (void)st;
    expect_msg("duration: 0\n", "t.yaml:1: duration: must be > 0 and <= 1e+06 (got 0)");
    expect_msg("dt: 1e-6\n", "t.yaml:1: dt: must be in [1e-05, 0.01] (got 1e-6)");
    expect_msg("motor: {viscous_friction: -1e-9}\n", "motor.viscous_friction: must be >= 0 (got -1e-9)");
    expect_msg("motor: {i_max: -1}\n", "t.yaml:1: motor.i_max: must be >= 0");
    expect_msg("sphere: {restitution: 1.5}\n", "t.yaml:1: sphere.restitution: must be in [0, 1] (got 1.5)");
    expect_msg("gravity: 1001\n", "t.yaml:1: gravity: must be in [0, 1000] (got 1001)");
    expect_msg("input: {sample_period: 0}\n", "t.yaml:1: input.sample_period: must be > 0 and <= 1 (got 0)");
    expect_msg("input: {frequency: -2}\n", "t.yaml:1: input.frequency: must be >= 0");
    expect_msg("disturbance: {interval: 0}\n", "t.yaml:1: disturbance.interval: must be > 0");
    expect_msg("render: {fps: 0}\n", "t.yaml:1: render.fps: must be in [0.1, 1000] (got 0)");
}

static void test_lists(void **st)
{
    (void)st;
    expect_msg("input:\n  steps: 3\n", "t.yaml:2: input.steps: must be a list of [t, V] pairs (got 3)");
    expect_msg("input:\n  steps:\n    - [0, 3]\n    - [1, x]\n",
               "t.yaml:4: input.steps: element 2 must be a [t, V] pair of numbers");
    expect_msg("input:\n  steps:\n    - [0, 3, 4]\n", "t.yaml:3: input.steps: element 1 must be a [t, V] pair");
    expect_msg("input:\n  steps: [[0, .nan]]\n", "t.yaml:2: input.steps: element 1: must be finite numbers");
    expect_msg("input:\n  steps:\n    - [0, 3]\n    - [0, 4]\n",
               "t.yaml:4: input.steps: element 2: times must be strictly increasing (got 0 after 0)");
    expect_msg("input:\n  steps: [[-1, 3]]\n", "t.yaml:2: input.steps: element 1: time must be >= 0 (got -1)");
    expect_msg("input:\n  train:\n    - [0.1, 3]\n    - [0, 4]\n",
               "t.yaml:4: input.train: element 2: duration must be > 0 (got 0)");
    expect_msg("input:\n  setpoints: [[1, 0.3], [0.5, 0.4]]\n",
               "t.yaml:2: input.setpoints: element 2: times must be non-decreasing (got 0.5 after 1)");
    expect_msg("input:\n  q: [1, 2, 3]\n", "t.yaml:2: input.q: must have 4 or 5 entries (got 3)");
    expect_msg("input:\n  q: [1, 2, 3, 4, 5, 6]\n", "t.yaml:2: input.q: must have 4 or 5 entries (got 6)");
    expect_msg("input:\n  q: [1, 2, -3, 4]\n", "t.yaml:2: input.q: element 3 must be in [0, 1e+12] (got -3)");
    expect_msg("input:\n  q: 1\n", "t.yaml:2: input.q: must be a list of 4 or 5 numbers");
}

static void test_yaml_syntax_errors(void **st)
{
    (void)st;
    expect_msg("duration: 1\nmotor:\n  k: [1, 2\n", "t.yaml:4: YAML syntax error: did not find expected ',' or ']'");
    expect_msg("a: b: c\n", "t.yaml:1: YAML syntax error: mapping values are not allowed");
    expect_msg("motor:\n  k: 1\n bad: 2\n", "t.yaml:3: YAML syntax error:");
    expect_msg("duration: *nope\n", "t.yaml:1: YAML syntax error: found undefined alias");
    expect_msg("duration: 1\n---\ndt: 0.001\n", "t.yaml:3: more than one YAML document");
}

static void test_cross_checks(void **st)
{
    (void)st;
    /* the key named is the last one set among those involved, at its line */
    expect_msg("duration: 1\nsphere:\n  radius: 0.03\n",
               "t.yaml:3: sphere.radius: needs sphere.radius < tube.inner_radius (got 0.03 >= 0.0285)");
    expect_msg("sphere: {radius: 0.01}\ntube:\n  inner_radius: 0.009\n",
               "t.yaml:3: tube.inner_radius: needs sphere.radius < tube.inner_radius");
    expect_msg("tube: {length: 0.04}\n", "t.yaml:1: tube.length: needs tube.length > 2 sphere.radius");
    expect_msg("\ninitial: {y: 0.96}\n",
               "t.yaml:2: initial.y: needs initial.y in [0, tube.length - 2 sphere.radius] = [0, 0.95] (got 0.96)");
    expect_msg("initial: {y: -0.01}\n", "t.yaml:1: initial.y: needs initial.y in [0,");
    expect_msg("initial:\n  x: 0.003\n  z: 0.0025\n", "t.yaml:3: initial.z: needs hypot(initial.x, initial.z)");
    expect_msg("duration: 0.005\ndt: 0.01\n", "t.yaml:2: dt: needs dt <= duration (got 0.01 > 0.005)");
    expect_msg("input: {sample_period: 0.0005}\n",
               "t.yaml:1: input.sample_period: needs input.sample_period >= dt (got 0.0005 < 0.001)");
    expect_msg("sensor:\n  range_min: 2\n", "t.yaml:2: sensor.range_min: needs sensor.range_min < sensor.range_max");
    expect_msg("input:\n  type: steps\n", "t.yaml:2: input.type: input.type steps needs a non-empty input.steps");
    expect_msg("input:\n  type: steps\n  steps: []\n", "t.yaml:3: input.steps: input.type steps needs a non-empty");
    expect_msg("input:\n  type: pulse\n", "t.yaml:2: input.type: input.type pulse needs input.width > 0");
    expect_msg("input:\n  type: pulse_train\n", "t.yaml:2: input.type: input.type pulse_train needs a non-empty input.train");
    expect_msg("input:\n  type: csv\n", "t.yaml:2: input.type: input.type csv needs input.file");
    expect_msg("input:\n  type: pid\n", "t.yaml:2: input.type: input.type pid needs a non-empty input.setpoints");
    expect_msg("input:\n  type: state_feedback\n  setpoints: []\n",
               "t.yaml:3: input.setpoints: input.type state_feedback needs a non-empty input.setpoints");
    expect_msg("fan: {thrust_coeff: 0}\n\ninitial: {omega: hover}\n",
               "t.yaml:3: initial.omega: hover needs fan.thrust_coeff > 0 (got 0)");
    /* setpoint heights within the travel [0, tube.length - 2 sphere.radius]:
     * the paper's 1 m tube and 25 mm sphere give [0, 0.95] m; the line of the pair */
    expect_msg("input:\n  type: pid\n  setpoints:\n    - [0, 0.2]\n    - [5, 1.2]\n    - [9, 0.3]\n",
               "t.yaml:5: input.setpoints: height 1.2 m is outside the tube's travel [0, 0.95] m");
    expect_msg("input:\n  type: state_feedback\n  setpoints:\n    - [0, -0.01]\n",
               "t.yaml:4: input.setpoints: height -0.01 m is outside the tube's travel [0, 0.95] m");
    expect_msg("input: {type: pid, setpoints: [[0, 0.2], [1, 0.951]]}\n",
               "t.yaml:1: input.setpoints: height 0.951 m is outside the tube's travel [0, 0.95] m");
    /* a shorter tube from another key: still the pair's line, with the new travel
     * 0.5 - 2 x 0.025 = 0.45 m */
    expect_msg("input:\n  type: pid\n  setpoints:\n    - [0, 0.2]\n    - [8, 0.5]\ntube: {length: 0.5}\n",
               "t.yaml:5: input.setpoints: height 0.5 m is outside the tube's travel [0, 0.45] m");
    const char *const ovsp[] = { "input.setpoints=[[0, 0.2], [5, 1.2]]" };
    expect_fail("input:\n  type: pid\n  setpoints:\n    - [0, 0.2]\n", ovsp, 1,
                "--set input.setpoints: height 1.2 m is outside the tube's travel [0, 0.95] m");
    {
        /* the ends of the travel are reachable */
        static const char *const good[] = {
            "input: {type: pid, setpoints: [[0, 0], [1, 0.95]]}\n",
            "input: {type: state_feedback, setpoints: [[0, 0.95]]}\n",
        };
        for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
            LevModel m;
            int rc = load(good[i], NULL, 0, &m);
            if (rc)
                print_error("%s: %s\n", good[i], err);
            assert_int_equal(rc, 0);
            lev_model_free(&m);
        }
    }
    /* an override broke it: --set and that key */
    const char *const ov[] = { "sphere.radius=0.029" };
    expect_fail("duration: 1\n", ov, 1, "--set sphere.radius: needs sphere.radius < tube.inner_radius");
    const char *const ov2[] = { "dt=0.01" };
    expect_fail("duration: 0.005\n", ov2, 1, "--set dt: needs dt <= duration");
}

static void test_set_errors(void **st)
{
    (void)st;
    const char *const a[] = { "motor.k" };
    expect_fail("", a, 1, "--set motor.k: expected KEY=VALUE");
    const char *const b[] = { "=3" };
    expect_fail("", b, 1, "--set =3: empty key before '='");
    const char *const c[] = { "motor.kk=3" };
    expect_fail("", c, 1, "--set motor.kk: unknown key");
    const char *const d[] = { "motor.k=abc" };
    expect_fail("", d, 1, "--set motor.k: must be a number (got abc)");
    const char *const e[] = { "input.steps=[[0,3],[1.5,4]" };
    expect_fail("", e, 1, "--set input.steps: YAML syntax error:");
    const char *const f[] = { "motor.k=" };
    expect_fail("", f, 1, "--set motor.k: missing value after '='");
    const char *const g[] = { "motor={k: -1}" };
    expect_fail("", g, 1, "--set motor.k: must be > 0 (got -1)");
    const char *const h[] = { "preset=other" };
    expect_fail("", h, 1, "--set preset: unknown preset");
    const char *const i[] = { "sphere.mass=.inf" };
    expect_fail("", i, 1, "--set sphere.mass: must be a finite number (got .inf)");
    /* the file's error comes first: one message */
    expect_fail("dt: 5\n", a, 1, "t.yaml:1: dt: must be in");
}

static void test_missing_file(void **st)
{
    (void)st;
    LevModel m;
    err[0] = '\0';
    assert_int_equal(levs_scene_load("/nonexistent/dir/x.yaml", NULL, 0, &m, err, sizeof err), -1);
    assert_string_equal(err, "/nonexistent/dir/x.yaml: cannot read: No such file or directory");
    assert_int_equal(levs_scene_load("/tmp", NULL, 0, &m, err, sizeof err), -1);
    assert_string_equal(err, "/tmp: cannot read: Is a directory");
}

/* ---- CSV input -------------------------------------------------------- */

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* A temp CSV under /tmp (mkstemp); path into buf. */
static void tmp_csv(char *buf, size_t size, const char *text)
{
    snprintf(buf, size, "/tmp/levs_csv_XXXXXX");
    int fd = mkstemp(buf);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static const char GOOD_CSV[] = "t,v\n# a comment\n\n0, 1.5\n0.5,2\n0.5,3\n1.25,4 # trailing comment\r\n";

static void check_good_samples(const LevModel *m)
{
    assert_int_equal(m->input.n_samples, 4);
    static const double t[] = { 0, 0.5, 0.5, 1.25 }, v[] = { 1.5, 2, 3, 4 };
    for (int i = 0; i < 4; i++) {
        assert_near(m->input.samples[i].t, t[i], 0);
        assert_near(m->input.samples[i].value, v[i], 0);
    }
}

static void test_csv_relative_to_scene_folder(void **st)
{
    (void)st;
    char dir[64], sub[96], csv[128], scene[128], cwd[1024];
    snprintf(dir, sizeof dir, "/tmp/levs_scene_XXXXXX");
    assert_non_null(mkdtemp(dir));
    snprintf(sub, sizeof sub, "%s/data", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    snprintf(csv, sizeof csv, "%s/data/in.csv", dir);
    snprintf(scene, sizeof scene, "%s/scene.yaml", dir);
    write_file(csv, GOOD_CSV);
    write_file(scene, "input:\n  type: csv\n  file: data/in.csv\n  interp: linear\n");

    LevModel m;
    int rc = levs_scene_load(scene, NULL, 0, &m, err, sizeof err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_string_equal(m.source, scene);
    assert_string_equal(m.input.file, csv);
    assert_true(m.input.linear);
    check_good_samples(&m);
    lev_model_free(&m);

    /* an override resolves against the current directory */
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(sub), 0);
    const char *const ov[] = { "input.file=in.csv" };
    rc = levs_scene_load(scene, ov, 1, &m, err, sizeof err);
    assert_int_equal(chdir(cwd), 0);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_string_equal(m.input.file, "in.csv");
    check_good_samples(&m);
    lev_model_free(&m);

    /* the same relative name in the file but from the wrong folder fails, naming the resolved path */
    const char *const ov2[] = { "input.file=data/in.csv" };
    rc = levs_scene_load(scene, ov2, 1, &m, err, sizeof err);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, "--set input.file: cannot read 'data/in.csv': No such file or directory"));

    unlink(csv);
    unlink(scene);
    rmdir(sub);
    rmdir(dir);
}

static void test_csv_without_header(void **st)
{
    (void)st;
    char path[64], text[256];
    tmp_csv(path, sizeof path, "0,1\n1e-1,2.5\n");
    snprintf(text, sizeof text, "input: {type: csv, file: '%s'}\n", path);
    LevModel m;
    assert_int_equal(load(text, NULL, 0, &m), 0);
    assert_int_equal(m.input.n_samples, 2);
    assert_near(m.input.samples[1].t, 0.1, 0);
    assert_near(m.input.samples[1].value, 2.5, 0);
    assert_false(m.input.linear);
    lev_model_free(&m);
    unlink(path);
}

static void test_csv_errors(void **st)
{
    (void)st;
    static const struct { const char *csv, *want; } cases[] = {
        { "t,v\n0,1\n1,abc\n", ":3: input.file: not a number: 'abc'" },
        { "0,1\nx,2\n", ":2: input.file: not a number: 'x'" },          /* a header only first */
        { "t,v\n-1,2\n", ":2: input.file: time must be >= 0 (got -1)" },
        { "0,1\n2,1\n1,1\n", ":3: input.file: times must be non-decreasing (got 1 after 2)" },
        { "t,v\n# only\n\n", ": input.file: no samples" },
        { "", ": input.file: no samples" },
        { "0 1\n", ":1: input.file: expected 't,v'" },
        { "# c\n0,inf\n", ":2: input.file: not a finite number: 'inf'" },
        { "0,\n", ":1: input.file: not a number: ''" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char path[64], text[256], want[256];
        tmp_csv(path, sizeof path, cases[i].csv);
        snprintf(text, sizeof text, "input:\n  type: csv\n  file: %s\n", path);
        snprintf(want, sizeof want, "%s%s", path, cases[i].want);
        expect_msg(text, want);
        unlink(path);
    }
    expect_msg("input:\n  type: csv\n  file: /tmp/levs_no_such_file.csv\n",
               "t.yaml:3: input.file: cannot read '/tmp/levs_no_such_file.csv': No such file or directory");
}

/* ---- initial.vx / vz reach the simulation ------------------------------ */

/* No gravity, no drag, no thrust, away from every wall: the sphere flies
 * straight, x(t) = x0 + vx t, z(t) = z0 + vz t, at constant velocity. */
static void test_initial_horizontal_velocity(void **st)
{
    (void)st;
    const double vx = 0.02, vz = -0.01, x0 = 0.0005, z0 = 0.0002;   /* m/s, m */
    const char *text = "gravity: 0\nsphere: {drag_coeff: 0}\nfan: {thrust_coeff: 0}\n"
                       "duration: 0.1\ndt: 0.001\n"
                       "initial: {y: 0.4, x: 0.0005, z: 0.0002, vx: 0.02}\n";
    const char *const ov[] = { "initial.vz=-0.01" };
    LevModel m;
    int rc = load(text, ov, 1, &m);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_near(m.init.vx, vx, 0);
    assert_near(m.init.vz, vz, 0);
    char e[512];
    LevState *s = lev_state_create(&m, e, sizeof e);
    if (!s)
        print_error("%s\n", e);
    assert_non_null(s);
    LevSample smp;
    lev_sample(&m, s, &smp);
    assert_near(smp.pos[0], x0, 1e-12);
    assert_near(smp.pos[2], z0, 1e-12);
    for (int k = 0; k < 100; k++) {   /* 0.1 s: 2 mm out of the 3.5 mm of play */
        assert_int_equal(lev_step(&m, s, e, sizeof e), 0);
        lev_sample(&m, s, &smp);
        assert_int_equal(smp.contacts, 0u);
    }
    assert_near(smp.t, 0.1, 1e-12);
    assert_near(smp.pos[0], x0 + vx * 0.1, 1e-9);
    assert_near(smp.pos[2], z0 + vz * 0.1, 1e-9);
    assert_near(smp.vel[0], vx, 1e-9);
    assert_near(smp.vel[2], vz, 1e-9);
    assert_near(smp.y, 0.4, 1e-9);
    lev_state_destroy(s);
    lev_model_free(&m);
}

/* ---- the key table against the interface contract (docs/design.md) ---- */

static void test_contract_keys_exist(void **st)
{
    (void)st;
    static const char *const keys[] = {
        "preset", "duration", "dt", "seed",
        "motor.resistance", "motor.inductance", "motor.k", "motor.inertia",
        "motor.viscous_friction", "motor.v_max", "motor.i_max", "fan.thrust_coeff",
        "sphere.mass", "sphere.radius", "sphere.drag_coeff", "sphere.restitution", "sphere.friction",
        "tube.length", "tube.inner_radius", "gravity",
        "initial.y", "initial.vy", "initial.x", "initial.z", "initial.vx", "initial.vz",
        "initial.omega", "initial.i_a",
        "input.type", "input.steps", "input.kp", "input.ki", "input.kd", "input.sample_period",
        "input.anti_windup", "input.setpoints", "input.q", "input.r",
        "sensor.period", "sensor.noise_std", "sensor.quantization", "sensor.delay",
        "disturbance.force_std", "disturbance.interval", "output.csv_period",
        "render.width", "render.height", "render.fps", "render.msaa",
    };
    char *listing = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&listing, &size);
    assert_non_null(f);
    levs_keys_print(f);
    fclose(f);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        /* a value of the wrong kind for every key: the error must be about the value */
        char ov[128], want[160];
        snprintf(ov, sizeof ov, "%s={a: 1}", keys[i]);
        const char *const o[] = { ov };
        LevModel m;
        assert_int_equal(load("", o, 1, &m), -1);
        snprintf(want, sizeof want, "--set %s: ", keys[i]);
        if (strncmp(err, want, strlen(want)) != 0 || strstr(err, "unknown key"))
            print_error("%s: %s\n", keys[i], err);
        assert_int_equal(strncmp(err, want, strlen(want)), 0);
        assert_null(strstr(err, "unknown key"));
        /* and the listing names it at the start of a line */
        snprintf(want, sizeof want, "\n%s ", keys[i]);
        assert_true(strncmp(listing, want + 1, strlen(want + 1)) == 0 || strstr(listing, want));
    }
    free(listing);
}

/* ---- tests/bad_scenes: each file's first line says "# expect: TEXT" ----- */

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

static void test_bad_scenes_folder(void **st)
{
    (void)st;
    const char *dirname = getenv("LEV_BAD_SCENES") ? getenv("LEV_BAD_SCENES") : LEV_BAD_SCENES_DIR;
    DIR *d = opendir(dirname);
    if (!d)
        print_error("cannot open %s (run from the repository root)\n", dirname);
    assert_non_null(d);
    char *names[256];
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 256) {
        size_t len = strlen(e->d_name);
        if (len > 5 && strcmp(e->d_name + len - 5, ".yaml") == 0)
            names[n++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof names[0], cmp_names);
    assert_true(n >= 40);
    int failed = 0;
    for (int i = 0; i < n; i++) {
        char path[512], line[512];
        snprintf(path, sizeof path, "%s/%s", dirname, names[i]);
        FILE *f = fopen(path, "r");
        assert_non_null(f);
        char *ok = fgets(line, sizeof line, f);
        fclose(f);
        assert_non_null(ok);
        line[strcspn(line, "\r\n")] = '\0';
        const char *tag = "# expect: ";
        if (strncmp(line, tag, strlen(tag)) != 0) {
            print_error("%s: first line must be '# expect: TEXT'\n", path);
            failed++;
            free(names[i]);
            continue;
        }
        const char *want = line + strlen(tag);
        LevModel m;
        err[0] = '\0';
        int rc = levs_scene_load(path, NULL, 0, &m, err, sizeof err);
        if (rc != -1 || !strstr(err, want) || strncmp(err, dirname, strlen(dirname)) != 0) {
            print_error("%s: want '%s', got rc %d '%s'\n", path, want, rc, err);
            failed++;
        }
        if (rc == 0)
            lev_model_free(&m);
        free(names[i]);
    }
    assert_int_equal(failed, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty_scene_is_default),
        cmocka_unit_test(test_every_family),
        cmocka_unit_test(test_choices_and_bool_aliases),
        cmocka_unit_test(test_overrides_win_over_file),
        cmocka_unit_test(test_unused_keys_and_csv_period),
        cmocka_unit_test(test_preset_applied_first),
        cmocka_unit_test(test_hover_resolved_after_all_keys),
        cmocka_unit_test(test_hover_voltages),
        cmocka_unit_test(test_shipped_scenes_load),
        cmocka_unit_test(test_exact_messages),
        cmocka_unit_test(test_unknown_and_duplicate_keys),
        cmocka_unit_test(test_wrong_types),
        cmocka_unit_test(test_ranges),
        cmocka_unit_test(test_lists),
        cmocka_unit_test(test_yaml_syntax_errors),
        cmocka_unit_test(test_cross_checks),
        cmocka_unit_test(test_set_errors),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_csv_relative_to_scene_folder),
        cmocka_unit_test(test_csv_without_header),
        cmocka_unit_test(test_csv_errors),
        cmocka_unit_test(test_initial_horizontal_velocity),
        cmocka_unit_test(test_contract_keys_exist),
        cmocka_unit_test(test_bad_scenes_folder),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
