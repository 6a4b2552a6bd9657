/* The report's "never settled" count: a case counts when one of its
 * set-point steps has metrics but no settling time (it left the +-2 % band
 * and was outside it at the end).  A segment without a step has every metric
 * null (the summary's contract: zero size or no samples), as a PID scene's
 * hover at initial.y before its first step or a set-point at the run's very
 * end; such a case settled every step it made and is not counted. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "report/report.h"
#include "text_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* the head of a passing summary, then its control segments and the rest */
#define HEAD "{\"scene\":\"scenes/pid_setpoints.yaml\",\"ok\":true,\"verdict\":\"pass\",\"error\":null," \
             "\"exit\":0,\"steps\":16000,\"simulated_time\":16,\"wall_time\":0.01," \
             "\"y\":{\"min\":0.19,\"max\":0.6,\"final\":0.5,\"mean\":0.4},\"control\":["
#define TAIL "],\"expectations\":[],\"trace\":{\"t\":[0,8,16],\"y\":[0.2,0.2,0.5],\"v\":[3.2,3.2,3.2]," \
             "\"setpoint\":[0.2,0.5,0.5]}}"
/* no step: initial.y equals the first set-point, or a set-point at the end */
#define NO_STEP(t0, sp) "{\"t0\":" #t0 ",\"setpoint\":" #sp ",\"rise_time\":null,\"overshoot\":null," \
                        "\"settling_time\":null,\"steady_state_error\":null,\"error_max\":null}"
#define SETTLED "{\"t0\":8,\"setpoint\":0.5,\"rise_time\":0.77,\"overshoot\":21.8,\"settling_time\":5.68," \
                "\"steady_state_error\":-0.0002,\"error_max\":0.006}"
/* overshoot 39.2 %, still outside the band at the end: no settling time */
#define UNSETTLED "{\"t0\":8,\"setpoint\":0.5,\"rise_time\":1.18,\"overshoot\":39.2,\"settling_time\":null," \
                  "\"steady_state_error\":0.004,\"error_max\":null}"

/* the page of a test run's report of the summaries texts[0..n-1] (the caller frees) */
static char *page_of(const char *const *texts, int n)
{
    char err[512], dir[] = "/tmp/levrep_us_XXXXXX", html[128];
    assert_non_null(mkdtemp(dir));
    snprintf(html, sizeof html, "%s/r.html", dir);
    LevReport *r = levrep_create("settling", NULL, err, sizeof err);
    assert_non_null(r);
    for (int k = 0; k < n; k++)
        assert_int_equal(levrep_add_case(r, texts[k], NULL, err, sizeof err), 0);
    assert_int_equal(levrep_write(r, html, err, sizeof err), 0);
    levrep_destroy(r);
    char *s = text_file_read(html, NULL);
    assert_non_null(s);
    unlink(html);
    rmdir(dir);
    return s;
}

/* one case of three has a step that never settled: the tile says 1, and only
 * that case carries the mark ("us") that the table and the plots read */
static void test_only_unsettled_steps_count(void **state)
{
    (void)state;
    const char *texts[] = {
        HEAD NO_STEP(0, 0.2) "," SETTLED "," NO_STEP(16, 0.3) TAIL,   /* as a sweep ending at a set-point */
        HEAD NO_STEP(0, 0.2) "," UNSETTLED "," NO_STEP(16, 0.3) TAIL,
        HEAD SETTLED TAIL,
    };
    char *s = page_of(texts, 3);
    assert_non_null(strstr(s, "id=\"count-unsettled\">1<"));
    assert_int_equal(text_count(s, "\"us\":"), 1);
    assert_non_null(strstr(s, "\"us\":1"));
    free(s);
}

/* every step settled, some segments without a step: no tile at all */
static void test_segments_without_a_step_are_not_unsettled(void **state)
{
    (void)state;
    const char *texts[] = {
        HEAD NO_STEP(0, 0.2) "," SETTLED "," NO_STEP(16, 0.3) TAIL,
        HEAD NO_STEP(0, 0.2) TAIL,
    };
    char *s = page_of(texts, 2);
    assert_null(strstr(s, "count-unsettled"));
    assert_int_equal(text_count(s, "\"us\":"), 0);
    free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_only_unsettled_steps_count),
        cmocka_unit_test(test_segments_without_a_step_are_not_unsettled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
