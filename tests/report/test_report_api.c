/* The HTML report's C API (src/report/report.h): a test run's report (no
 * sweep.json, no case folders: the detail is inline), the counts, bad input,
 * the escapes that keep a hostile message from ending the page's <script>,
 * levrep_from_dir with missing and broken summaries.  The page in a
 * browser: tests/report/test_report.sh (LEVREP_TEST_HTML=FILE: the test run's
 * page is also written there). */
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
#include <sys/stat.h>
#include <unistd.h>

static const char PASS_SUMMARY[] =
    "{\"scene\":\"scenes/hover.yaml\",\"ok\":true,\"verdict\":\"pass\",\"error\":null,\"exit\":0,"
    "\"steps\":100,\"simulated_time\":1.0,\"wall_time\":0.01,"
    "\"y\":{\"min\":0.1,\"max\":0.2,\"final\":0.15,\"mean\":0.15},"
    "\"contact\":{\"grille\":{\"time\":0,\"count\":0,\"peak_penetration\":null},"
    "\"wall\":{\"time\":0.25,\"count\":1,\"peak_penetration\":1e-6},\"cap\":{\"time\":0,\"count\":0,\"peak_penetration\":null}},"
    "\"saturated\":{\"voltage\":{\"time\":0,\"count\":0},\"current\":{\"time\":0,\"count\":0}},"
    "\"control\":[{\"t0\":0,\"setpoint\":0.2,\"rise_time\":0.5,\"overshoot\":0.1,\"settling_time\":1,"
    "\"steady_state_error\":0.001,\"error_max\":0.1},{\"t0\":5,\"setpoint\":0.3,\"rise_time\":0.4,"
    "\"overshoot\":0.3,\"settling_time\":2,\"steady_state_error\":0.002,\"error_max\":0.1}],"
    "\"expectations\":[{\"text\":\"y.max < 0.31\",\"ok\":true,\"value\":0.2}],"
    "\"trace\":{\"t\":[0,0.5,1],\"y\":[0.1,0.2,0.15],\"v\":[3,3.2,3.1],\"setpoint\":null}}";

static const char FAIL_SUMMARY[] =
    "{\"scene\":\"scenes/top_cap.yaml\",\"ok\":false,\"verdict\":\"fail\",\"error\":null,\"exit\":3,"
    "\"y\":{\"min\":0.1,\"max\":0.9},"
    "\"expectations\":[{\"text\":\"y.max < 0.5 </script><b>\",\"ok\":false,\"value\":0.9}],"
    "\"trace\":{\"t\":[0,1],\"y\":[0.1,0.9],\"v\":[3,9],\"setpoint\":[0.5,0.5]}}";

static const char ERROR_SUMMARY[] =
    "{\"scene\":\"scenes/bad.yaml\",\"ok\":false,\"verdict\":\"error\","
    "\"error\":\"bad.yaml:3: <script>alert(1)</script>\",\"exit\":2}";

static void test_test_run_report(void **state)
{
    (void)state;
    char err[512], dir[] = "/tmp/levrep_XXXXXX", html[128];
    assert_non_null(mkdtemp(dir));
    snprintf(html, sizeof html, "%s/tests.html", dir);
    LevReport *r = levrep_create("scenario tests", NULL, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(levrep_add_case(r, PASS_SUMMARY, NULL, err, sizeof err), 0);
    assert_int_equal(levrep_add_case(r, FAIL_SUMMARY, NULL, err, sizeof err), 0);
    assert_int_equal(levrep_add_case(r, ERROR_SUMMARY, NULL, err, sizeof err), 0);
    assert_int_equal(levrep_add_case(r, "{\"verdict\": ", NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "summary"));
    assert_int_equal(levrep_add_case(r, "[1, 2]", NULL, err, sizeof err), -1);
    int n, pass, fail, errs, miss;
    levrep_counts(r, &n, &pass, &fail, &errs, &miss);
    assert_int_equal(n, 3);
    assert_int_equal(pass, 1);
    assert_int_equal(fail, 1);
    assert_int_equal(errs, 1);
    assert_int_equal(miss, 0);
    assert_int_equal(levrep_write(r, html, err, sizeof err), 0);
    /* tests/report/test_report.sh checks this page in Chromium too */
    if (getenv("LEVREP_TEST_HTML"))
        assert_int_equal(levrep_write(r, getenv("LEVREP_TEST_HTML"), err, sizeof err), 0);
    levrep_destroy(r);

    char *s = text_file_read(html, NULL);
    assert_non_null(s);
    assert_non_null(strstr(s, "<title>scenario tests</title>"));
    assert_non_null(strstr(s, "id=\"count-fail\">1<"));
    /* the noscript table: three rows, the hostile texts escaped */
    assert_int_equal(text_count(s, "<tr><td>"), 3);
    assert_non_null(strstr(s, "&lt;script&gt;alert(1)&lt;/script&gt;"));
    /* exactly two script elements (data + code), nothing closes them early */
    assert_int_equal(text_count(s, "</script>"), 2);
    assert_null(strstr(s, "<script>alert"));
    /* no folder: the detail inline, with every expectation and control segment */
    assert_int_equal(text_count(s, "\"x\":{\"src\":\"summary\""), 3);
    assert_non_null(strstr(s, "\"settling_time\":2"));
    /* worst control segment in the table */
    assert_non_null(strstr(s, "<td>0.3</td>"));
    assert_null(strstr(s, "http://"));
    assert_null(strstr(s, "https://"));
    free(s);
    unlink(html);
    rmdir(dir);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_from_dir(void **state)
{
    (void)state;
    char err[512], dir[] = "/tmp/levrep_XXXXXX", p[256];
    assert_non_null(mkdtemp(dir));
    snprintf(p, sizeof p, "%s/sweep.json", dir);
    write_file(p, "{\"sweep\":\"s.yaml\",\"scene\":\"scenes/hover.yaml\",\"version\":\"0.1.0\","
                  "\"grid\":[\"motor.v_max\"],\"seeds\":false,\"samples\":[],"
                  "\"report\":{\"metrics\":[\"y.max\",\"control.0.overshoot\"]},\"cases\":4}");
    snprintf(p, sizeof p, "%s/cases", dir);
    mkdir(p, 0777);
    for (int k = 0; k < 4; k++) {
        snprintf(p, sizeof p, "%s/cases/%d", dir, k);
        mkdir(p, 0777);
    }
    snprintf(p, sizeof p, "%s/cases/0/summary.json", dir);
    write_file(p, PASS_SUMMARY);
    snprintf(p, sizeof p, "%s/cases/2/summary.json", dir);
    write_file(p, FAIL_SUMMARY);
    snprintf(p, sizeof p, "%s/cases/3/summary.json", dir);
    write_file(p, "{\"verdict\":");   /* cut short: listed as missing, with why */
    assert_int_equal(levrep_from_dir(dir, NULL, err, sizeof err), 0);
    snprintf(p, sizeof p, "%s/report.html", dir);
    char *s = text_file_read(p, NULL);
    assert_non_null(s);
    assert_non_null(strstr(s, "id=\"count-all\">4<"));
    assert_non_null(strstr(s, "id=\"count-missing\">2<"));
    assert_non_null(strstr(s, "\"d\":\"cases/0\""));
    assert_non_null(strstr(s, "{\"k\":3,\"v\":3"));
    /* sweep.json's extra metric, through an array index */
    assert_non_null(strstr(s, "\"path\":\"control.0.overshoot\",\"label\":\"control.0.overshoot\",\"unit\":\"%\",\"plot\":true"));
    free(s);
    snprintf(p, sizeof p, "%s/cases/0/detail.js", dir);
    s = text_file_read(p, NULL);
    assert_non_null(s);
    assert_int_equal(strncmp(s, "window.levReportDetail(0, {", 27), 0);
    free(s);
    snprintf(p, sizeof p, "%s/cases/1/detail.js", dir);
    assert_int_equal(access(p, F_OK), -1);   /* missing: no detail */

    /* errors: no folder; an unwritable output; a broken sweep.json */
    snprintf(p, sizeof p, "%s/none", dir);
    assert_int_equal(levrep_from_dir(p, NULL, err, sizeof err), -1);
    snprintf(p, sizeof p, "%s/no/such/report.html", dir);
    assert_int_equal(levrep_from_dir(dir, p, err, sizeof err), -1);
    snprintf(p, sizeof p, "%s/sweep.json", dir);
    write_file(p, "[1,");
    assert_int_equal(levrep_from_dir(dir, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "sweep.json"));
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_test_run_report),
        cmocka_unit_test(test_from_dir),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
