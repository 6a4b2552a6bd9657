/* Your own controller, below the command line: the stepped session
 * (levitator/session.h) against a run of input.type csv of the same voltages,
 * input.params as text, and an external controller that dies is reaped. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/scene.h"
#include "levitator/session.h"
#include "run/run.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define N_REC 3000

typedef struct Rec {
    long n;
    LevSample s[N_REC];
} Rec;

static int record(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err;
    (void)n;
    Rec *r = ctx;
    if (r->n < N_REC)
        r->s[r->n] = *s;
    r->n++;
    return 0;
}

/* A voltage sequence that saturates at both ends and crosses hover: 0 V,
 * a ramp, above v_max (clamped to 9 V), and noise-like values. */
static double volts_at(long k)
{
    if (k < 200)
        return 0.0;
    if (k < 1200)
        return 2.5 + 1.5e-3 * (double)(k - 200);      /* 2.5 .. 4 V */
    if (k < 1400)
        return 12.0;                                  /* beyond motor.v_max */
    return 3.2 + 0.3 * sin(0.37 * (double)k) - 0.2 * cos(1.3 * (double)k);
}

/* session step(v_k) == run of input.type csv with rows (k dt, v_k), hold:
 * every double of every sample the same bits. */
static void test_session_equals_csv_input_run(void **st)
{
    (void)st;
    const long n = 2000;
    const double dt = 0.001;
    char path[] = "/tmp/lev_session_XXXXXX.csv";
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "t,v\n");
    for (long k = 0; k < n; k++)
        fprintf(f, "%.17g,%.17g\n", (double)k * dt, volts_at(k));
    fclose(f);
    char file_set[600];
    snprintf(file_set, sizeof file_set, "input.file=%s", path);
    const char *sets[] = {"duration=2", "dt=0.001", "initial.y=0.1", "input.type=csv",
                          "input.interp=hold", file_set};
    char err[1024];
    LevModel m;
    if (levs_scene_load("scenes/hover.yaml", sets, 6, &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    static Rec rec;
    rec.n = 0;
    LevObserver obs = {&rec, record};
    LevRunResult res;
    assert_int_equal(lev_run(&m, &obs, 1, NULL, &res, err, sizeof err), 0);
    assert_int_equal(rec.n, n + 1);
    lev_model_free(&m);

    /* the session on the same scene (its input is ignored) */
    LevSession *s = lev_session_open("scenes/hover.yaml", sets, 3, err, sizeof err);
    if (!s)
        fail_msg("%s", err);
    LevObs o;
    assert_int_equal(lev_session_reset(s, &o, err, sizeof err), 0);
    assert_true(o.t == 0.0 && o.y == rec.s[0].y && o.omega == rec.s[0].omega);
    int sat_seen = 0;
    for (long k = 0; k < n; k++) {
        if (lev_session_step(s, volts_at(k), &o, err, sizeof err) != 0)
            fail_msg("step %ld: %s", k, err);
        const LevSample *r = &rec.s[k + 1];
        /* row k of the CSV run holds the voltage over [k dt, (k+1) dt) */
        const double applied = rec.s[k].v;
        if (memcmp(&o.t, &r->t, sizeof o.t) || memcmp(&o.y, &r->y, sizeof o.y) ||
            memcmp(&o.vy, &r->vy, sizeof o.vy) || memcmp(&o.omega, &r->omega, sizeof o.omega) ||
            memcmp(&o.i_a, &r->i_a, sizeof o.i_a) || memcmp(&o.v, &applied, sizeof o.v) ||
            o.contacts != r->contacts)
            fail_msg("step %ld differs: y %.17g vs %.17g, v %.17g vs %.17g", k, o.y, r->y, o.v,
                     applied);
        sat_seen |= (o.v == 9.0);
    }
    assert_true(sat_seen);   /* 12 V was clamped to motor.v_max = 9 V */
    /* the duration is reached: one more step is refused */
    assert_int_equal(lev_session_steps_left(s), 0);
    assert_int_equal(lev_session_step(s, 3.0, &o, err, sizeof err), -1);
    assert_non_null(strstr(err, "step after the end of the run"));
    lev_session_close(s);
    unlink(path);
}

static void test_session_bad_scene_message(void **st)
{
    (void)st;
    char err[1024] = "";
    const char *sets[] = {"dt=5"};
    assert_null(lev_session_open("scenes/hover.yaml", sets, 1, err, sizeof err));
    assert_string_equal(err, "--set dt: must be in [1e-05, 0.01] (got 5)");
    assert_null(lev_session_open("scenes/no-such.yaml", NULL, 0, err, sizeof err));
    assert_non_null(strstr(err, "scenes/no-such.yaml"));
}

/* input.params: scene order, one space, %.17g (0.1 is not exact in binary) */
static void test_params_text(void **st)
{
    (void)st;
    LevModel m;
    char err[512];
    const char *y = "input: {type: plugin, library: x.so, setpoints: [[0, 0.2]],\n"
                    "        params: {kp: 1.5, ki: 1.0, tf: 0.1, n: -3e2}}\n";
    if (levs_scene_load_string("p.yaml", y, NULL, 0, &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_string_equal(m.input.params, "kp=1.5 ki=1 tf=0.10000000000000001 n=-300");
    assert_string_equal(m.input.library, "x.so");
    lev_model_free(&m);
    const char *bad = "input: {type: plugin, library: x.so, setpoints: [[0, 0.2]],\n"
                      "        params: {kp: fast}}\n";
    assert_int_not_equal(levs_scene_load_string("p.yaml", bad, NULL, 0, &m, err, sizeof err), 0);
    assert_string_equal(err, "p.yaml:2: input.params: kp: must be a finite number or one of "
                             "hover, hover_voltage, hover_omega, hover_current, v_max, i_max, dt "
                             "(got fast)");
    const char *cmd = "input: {type: external, command: [python3, 'a b.py', -v], setpoints: [[0, 0.2]]}\n";
    if (levs_scene_load_string("c.yaml", cmd, NULL, 0, &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(m.input.n_command, 3);
    assert_string_equal(m.input.command[1], "a b.py");
    assert_null(m.input.command[3]);
    assert_true(m.input.timeout == 1.0);
    lev_model_free(&m);
}

/* An external controller that dies mid-run: the step fails as a controller
 * failure, and after destroy no child of ours is left (reaped: no zombie). */
static void test_external_dies_is_reaped(void **st)
{
    (void)st;
    const char *lev = getenv("LEV");
    char dir[900], echo[1024];   /* LEV is BUILD/levitator */
    snprintf(dir, sizeof dir, "%s", lev ? lev : "build/levitator");
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    snprintf(echo, sizeof echo, "%s/examples/controllers/echo_controller", dir);
    if (access(echo, X_OK) != 0)
        fail_msg("%s: run make examples", echo);
    char *abs = realpath(echo, NULL);   /* the command runs in the scene's folder */
    assert_non_null(abs);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "input.command=[%s, '3.2', '5']", abs);
    free(abs);
    const char *sets[] = {"duration=1", "input.type=external", "input.setpoints=[[0, 0.2]]", cmd};
    LevModel m;
    char err[1024];
    if (levs_scene_load("scenes/hover.yaml", sets, 4, &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    LevState *s = lev_state_create(&m, err, sizeof err);
    if (!s)
        fail_msg("%s", err);
    int rc = 0;
    long k;
    for (k = 0; k < 1000 && rc == 0; k++)
        rc = lev_step(&m, s, err, sizeof err);
    assert_int_equal(rc, LEV_STEP_CONTROLLER_FAILED);
    assert_non_null(strstr(err, "exited with status 3 at t = 0.050000 s"));
    lev_state_destroy(s);
    int status;
    errno = 0;
    assert_int_equal(waitpid(-1, &status, WNOHANG), -1);
    assert_int_equal(errno, ECHILD);
    lev_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_session_equals_csv_input_run),
        cmocka_unit_test(test_session_bad_scene_message),
        cmocka_unit_test(test_params_text),
        cmocka_unit_test(test_external_dies_is_reaped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
