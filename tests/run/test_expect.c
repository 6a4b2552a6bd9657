/* Expectations and the summary's numbers, without a simulation: the JSON
 * number format, the grammar's errors, the window observer on samples built
 * by hand (values known exactly), the trace spacing. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "run/run_expect.h"
#include "util/util_json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void shortest_reads_back(void **st)
{
    (void)st;
    const double xs[] = {0.1, 0.2 + 0.1, 1.0 / 3.0, 9.81, 487.9619, 1e-300, -2.5e300,
                         0.0018000000000000002, 5e-324, 123456789012345.0};
    for (size_t k = 0; k < sizeof xs / sizeof xs[0]; k++) {
        char b[40];
        lev_fmt_shortest(b, sizeof b, xs[k]);
        if (strtod(b, NULL) != xs[k])
            fail_msg("%.17g written as %s", xs[k], b);
    }
    char b[40];
    lev_fmt_shortest(b, sizeof b, 0.1);
    assert_string_equal(b, "0.1");          /* not 0.10000000000000001 */
    lev_fmt_shortest(b, sizeof b, 500.0);
    assert_string_equal(b, "500");          /* not 5e+02 */
    lev_fmt_shortest(b, sizeof b, NAN);
    assert_string_equal(b, "null");
    lev_fmt_shortest(b, sizeof b, -INFINITY);
    assert_string_equal(b, "null");
    lev_fmt_shortest(b, sizeof b, -0.0);
    assert_string_equal(b, "0");
}

/* A model with the given expectations, as from --set (line 0) or a file. */
static void model_with(LevModel *m, const char *const *text, int n, int line)
{
    lev_model_default(m);
    snprintf(m->source, sizeof m->source, "dir/scene.yaml");
    m->duration = 1.0;
    m->dt = 0.001;
    m->expect.text = calloc((size_t)n, sizeof *m->expect.text);
    m->expect.line = calloc((size_t)n, sizeof *m->expect.line);
    for (int i = 0; i < n; i++) {
        m->expect.text[i] = strdup(text[i]);
        m->expect.line[i] = line ? line + i : 0;
    }
    m->expect.n = n;
}

static void bad_expectations_name_file_line(void **st)
{
    (void)st;
    const struct { const char *text, *msg; } bad[] = {
        {"y.max", "expected one of <"},
        {"y.max =< 1", "expected one of <"},
        {"y.max < 1 2", "unexpected '2'"},
        {"y.max < 0x10", "expected a number"},
        {"y.max < nan", "expected a number"},
        {"nosuch.metric < 1", "unknown metric 'nosuch.metric'"},
        {"contact.roof.count < 1", "unknown metric"},
        {"control.0.overshoot < 1", "open loop"},
        {"y.final over [0, 1] < 1", "has no window"},
        {"y.max over [0.5, 0.1] < 1", "0 <= T0 <= T1"},
        {"y.max over [2, 3] < 1", "starts after the run"},
        {"y.max over [0 1] < 1", "expected a window"},
        {"error.max over [0, 1] < 1", "closed-loop"},
        {"snapshot 0.5 matches", "expected a PNG file"},
        {"snapshot 0.5 matches none.png psnr >= 30", "cannot read the golden image"},
        {"snapshot 0.5 matches none.png psnr < 30", "the only comparison"},
        {"snapshot 2 matches a.png psnr >= 30", "outside the run"},
        {"", "expected METRIC OP NUMBER"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        LevModel m;
        model_with(&m, &bad[k].text, 1, 7);
        LevExpectSet set;
        char err[1024] = "";
        int rc = lev_expect_parse(&m, &set, err, sizeof err);
        if (rc != -1 || !strstr(err, bad[k].msg) || strncmp(err, "dir/scene.yaml:7: expect: '", 27))
            fail_msg("'%s': rc %d, err '%s' (want '%s')", bad[k].text, rc, err, bad[k].msg);
        lev_model_free(&m);
    }
    /* from --set: the message names --set expect */
    LevModel m;
    const char *t = "y.max <";
    model_with(&m, &t, 1, 0);
    LevExpectSet set;
    char err[1024] = "";
    assert_int_equal(lev_expect_parse(&m, &set, err, sizeof err), -1);
    assert_non_null(strstr(err, "--set expect: 'y.max <'"));
    lev_model_free(&m);
}

/* Samples at t = j dt, j = 0..1000: y = t, in wall contact for 0.2 <= t < 0.3
 * and 0.5 <= t < 0.55, voltage saturated from 0.9 on. */
static void sample_at(long j, LevSample *s)
{
    memset(s, 0, sizeof *s);
    s->t = (double)j * 0.001;
    s->y = s->t;
    s->setpoint = 0.25;
    bool wall = (j >= 200 && j < 300) || (j >= 500 && j < 550);
    s->contacts = wall ? LEV_CONTACT_WALL : 0;
    s->depth[1] = wall ? 1e-6 * (double)(j % 7) : 0;
    s->sat_voltage = j >= 900;
}

static void windows_exact(void **st)
{
    (void)st;
    const char *t[] = {
        "y.max over [0.1, 0.4] == 0.4",        /* 0: y = t, the window's last sample */
        "y.min over [0.1, 0.4] == 0.1",
        "y.mean over [0, 1] > 0",              /* 2: 0.5 up to rounding */
        "contact.wall.count over [0, 1] == 2",
        "contact.wall.count over [0.25, 0.52] == 2",   /* 4: on at the start, one begun */
        "contact.wall.count over [0.31, 0.49] == 0",
        "contact.wall.time over [0, 1] > 0",   /* 6: 150 steps of 1 ms */
        "saturated.voltage.time over [0.95, 1] > 0",   /* 7: samples 950..1000, 51 steps */
        "contact.wall.peak_penetration over [0, 1] > 0", /* 8: max of 1e-6 (j mod 7) = 6e-6 */
        "saturated.voltage.count over [0.95, 1] == 1",   /* 9: on at the window's start */
    };
    int n = (int)(sizeof t / sizeof t[0]);
    LevModel m;
    model_with(&m, t, n, 1);
    LevExpectSet set;
    char err[1024] = "";
    assert_int_equal(lev_expect_parse(&m, &set, err, sizeof err), 0);
    assert_int_equal(set.n_windows, n);
    for (long j = 0; j <= 1000; j++) {
        LevSample s;
        sample_at(j, &s);
        lev_expect_observe(&set, &s, err, sizeof err);
    }
    LevSummary sum;
    memset(&sum, 0, sizeof sum);
    assert_int_equal(lev_expect_evaluate(&set, &sum), 0);
    assert_true(fabs(set.e[2].value - 0.5) < 1e-12);
    assert_true(fabs(set.e[6].value - 0.150) < 1e-12);
    assert_true(fabs(set.e[7].value - 0.051) < 1e-12);
    assert_true(fabs(set.e[8].value - 6e-6) < 1e-18);
    for (int i = 0; i < n; i++)
        if (!set.e[i].ok)
            fail_msg("'%s' failed with value %.17g", set.e[i].text, set.e[i].value);
    lev_expect_free(&set);
    lev_model_free(&m);
}

static void every_operator(void **st)
{
    (void)st;
    /* 2.0 against 1, 2, 3 with each operator: the truth table */
    const char *ops[6] = {"<", "<=", ">", ">=", "==", "!="};
    const bool want[6][3] = {{false, false, true}, {false, true, true}, {true, false, false},
                             {true, true, false}, {false, true, false}, {true, false, true}};
    for (int o = 0; o < 6; o++)
        for (int r = 0; r < 3; r++) {
            char text[64];
            snprintf(text, sizeof text, "y.max over [0, 1] %s %d", ops[o], r + 1);
            const char *t = text;
            LevModel m;
            model_with(&m, &t, 1, 1);
            LevExpectSet set;
            char err[256];
            assert_int_equal(lev_expect_parse(&m, &set, err, sizeof err), 0);
            LevSample s;
            memset(&s, 0, sizeof s);
            s.y = 2.0;
            lev_expect_observe(&set, &s, err, sizeof err);
            LevSummary sum;
            memset(&sum, 0, sizeof sum);
            lev_expect_evaluate(&set, &sum);
            if (set.e[0].ok != want[o][r])
                fail_msg("2 %s %d gave %d", ops[o], r + 1, set.e[0].ok);
            lev_expect_free(&set);
            lev_model_free(&m);
        }
}

static void trace_evenly_spread(void **st)
{
    (void)st;
    LevModel m;
    lev_model_default(&m);
    m.duration = 10.0;
    m.dt = 0.001;   /* 10001 samples */
    LevSumStats *s = malloc(sizeof *s);
    lev_sumstats_init(s, &m);
    for (long j = 0; j <= 10000; j++) {
        LevSample x;
        memset(&x, 0, sizeof x);
        x.t = (double)j * 0.001;
        x.y = (double)j;
        lev_sumstats_observe(s, &x, NULL, 0);
    }
    assert_int_equal(s->n_trace, LEV_TRACE_POINTS);
    assert_true(s->t[0] == 0.0 && fabs(s->t[LEV_TRACE_POINTS - 1] - 10.0) < 1e-12);
    for (int i = 1; i < LEV_TRACE_POINTS; i++) {
        double gap = s->y[i] - s->y[i - 1];   /* samples apart: 10000 / 199 = 50.25 */
        if (gap < 50 || gap > 51)
            fail_msg("trace points %d, %d are %g samples apart", i - 1, i, gap);
    }
    assert_true(s->y_min == 0.0 && s->y_max == 10000.0 && s->y_final == 10000.0);
    free(s);
    lev_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shortest_reads_back),
        cmocka_unit_test(bad_expectations_name_file_line),
        cmocka_unit_test(windows_exact),
        cmocka_unit_test(every_operator),
        cmocka_unit_test(trace_evenly_spread),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
