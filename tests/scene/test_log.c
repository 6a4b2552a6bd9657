/* Measured logs (src/scene/scene_log.c): the descriptor's keys, units, sign,
 * offsets, row ranges, CSV and white-space columns with a header line, and
 * the bad logs (file:line of a non-numeric cell, a missing column, a t that
 * does not increase, NaN, an empty range).  The numbers are read off the
 * hand-written files below. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "scene/scene_log.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[64];

/* |a - b| <= tol in double precision (cmocka 1.1's float assertion rounds to float) */
#define assert_near(a, b, tol) assert_true(fabs((double)(a) - (double)(b)) <= (tol))

static void put(const char *name, const char *text)
{
    char p[128];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int load(const char *desc, LevLog *log, char *err, size_t n)
{
    put("log.yaml", desc);
    char p[128];
    snprintf(p, sizeof p, "%s/log.yaml", dir);
    return levs_log_load(p, log, err, n);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/levlog_XXXXXX");
    assert_non_null(mkdtemp(dir));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static void test_whitespace_header_mm_percent(void **state)
{
    (void)state;
    put("run1.txt", "height_mm power_pct\n12.0 40\n13.5\t41\n  15   42.5\n");
    LevLog log;
    char err[512];
    int rc = load("file: run1.txt\nperiod: 0.025\ncolumns: [y, u]\nunits: {y: mm, u: percent}\n",
                  &log, err, sizeof err);
    assert_int_equal(rc, 0);
    assert_int_equal(log.n, 3);
    assert_near(log.t[2], 0.05, 1e-15);
    assert_near(log.y[0], 0.012, 1e-15);
    assert_near(log.y[2], 0.015, 1e-15);
    assert_near(log.u[1], 41.0, 0.0);
    assert_int_equal(log.line[0], 2);               /* the header is line 1 */
    assert_int_equal(log.u_unit, LEV_LOG_U_PERCENT);
    /* 42.5 % of a 12 V supply is 5.1 V; with u_offset 2.5 and gain 2: 2 x 40 % of 12 V */
    assert_near(levs_log_volts(log.u_unit, 12.0, 42.5, 0.0, 1.0), 5.1, 1e-12);
    assert_near(levs_log_volts(log.u_unit, 12.0, 42.5, 2.5, 2.0), 9.6, 1e-12);
    levs_log_free(&log);
}

static void test_csv_t_column_sign_offset_rows(void **state)
{
    (void)state;
    /* a sensor looking down from 0.5 m, in cm; t in s; a skipped column */
    put("run2.csv", "0.0,7,10,1\n0.1,7,20,2\n0.3,7,30,3\n0.4,7,40,4\n");
    LevLog log;
    char err[512];
    int rc = load("file: run2.csv\ncolumns: [t, -, y, u]\nunits: {y: cm, u: V}\n"
                  "y_offset: 0.5\ny_sign: -1\nrows: [1, -2]\n", &log, err, sizeof err);
    assert_int_equal(rc, 0);
    assert_int_equal(log.n, 2);                     /* rows 1 and 2 of 0..3 */
    assert_near(log.t[0], 0.0, 0.0);
    assert_near(log.t[1], 0.2, 1e-15);      /* 0.3 - 0.1 */
    assert_near(log.y[0], 0.5 - 0.20, 1e-15);
    assert_near(log.y[1], 0.5 - 0.30, 1e-15);
    assert_near(log.u[1], 3.0, 0.0);
    assert_near(log.period, 0.0, 0.0);
    levs_log_free(&log);
}

static void test_samples_with_delay(void **state)
{
    (void)state;
    put("run3.txt", "100 0\n100 255\n");
    LevLog log;
    char err[512];
    assert_int_equal(load("file: run3.txt\nperiod: 0.5\ncolumns: [y, u]\nunits: {u: pwm8}\n",
                          &log, err, sizeof err), 0);
    int n;
    LevPair *s = levs_log_samples(&log, 9.0, 0.0, 1.0, 0.1, &n);
    assert_non_null(s);
    assert_int_equal(n, 3);
    assert_near(s[0].t, 0.0, 0.0);
    assert_near(s[0].value, 0.0, 0.0);      /* u_0 held while the delay lasts */
    assert_near(s[1].t, 0.1, 1e-15);
    assert_near(s[2].t, 0.6, 1e-15);
    assert_near(s[2].value, 9.0, 1e-12);    /* 255 of pwm8 is v_max */
    free(s);
    levs_log_free(&log);
}

/* err must start with the data file's (or the descriptor's) path, then :LINE: */
static void bad(const char *data, const char *desc, const char *file, int line, const char *what)
{
    put("bad.txt", data);
    LevLog log;
    char err[512];
    assert_int_equal(load(desc, &log, err, sizeof err), -1);
    char head[256];
    if (line > 0)
        snprintf(head, sizeof head, "%s/%s:%d: ", dir, file, line);
    else
        snprintf(head, sizeof head, "%s/%s: ", dir, file);
    if (strncmp(err, head, strlen(head)) != 0 || !strstr(err, what))
        fail_msg("expected '%s...%s', got '%s'", head, what, err);
    assert_null(log.t);
}

static void test_bad_logs(void **state)
{
    (void)state;
    const char *d = "file: bad.txt\nperiod: 0.025\ncolumns: [y, u]\n";
    bad("1 2\n3 x\n", d, "bad.txt", 2, "u: not a number: 'x'");
    bad("1 2\n3\n", d, "bad.txt", 2, "missing column");
    bad("1 2\nnan 3\n", d, "bad.txt", 2, "y: not a finite number");
    bad("0 1 2\n0.1 1 2\n0.1 1 2\n", "file: bad.txt\ncolumns: [t, y, u]\n", "bad.txt", 3,
        "t: not increasing");
    bad("1 2\n", "file: bad.txt\nperiod: 0.025\ncolumns: [y, u]\nrows: [3, -1]\n", "log.yaml", 0,
        "rows: empty range");
    bad("", d, "log.yaml", 0, "rows: empty range");
    bad("1 2\n", "file: bad.txt\ncolumns: [y, u]\n", "log.yaml", 2, "period: missing");
    bad("1 2\n", "file: bad.txt\nperiod: 0.025\ncolumns: [y, v]\n", "log.yaml", 3,
        "columns: unknown column 'v'");
    bad("1 2\n", "file: bad.txt\nperiod: 0.025\ncolumns: [y, u]\nunits: {y: inch}\n", "log.yaml",
        4, "units.y: expected m, mm or cm");
    bad("1 2\n", "file: bad.txt\nperiod: -1\ncolumns: [y, u]\n", "log.yaml", 2, "period: must be > 0");
    bad("1 2\n", "file: bad.txt\nperiod: 0.1\ncolumns: [y, u]\ny_sign: 2\n", "log.yaml", 4,
        "y_sign: must be 1 or -1");
    bad("1 2\n", "file: nope.txt\nperiod: 0.1\ncolumns: [y, u]\n", "nope.txt", 0, "cannot open");
    bad("1 2\n", "file: bad.txt\nperiod: 0.1\ncolumns: [y, u]\nspeed: 3\n", "log.yaml", 4,
        "speed: unknown key");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whitespace_header_mm_percent),
        cmocka_unit_test(test_csv_t_column_sign_offset_rows),
        cmocka_unit_test(test_samples_with_delay),
        cmocka_unit_test(test_bad_logs),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
