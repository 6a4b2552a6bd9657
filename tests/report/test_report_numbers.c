/* The report's numbers (levrep_buf_json_num, src/report/report_text.c): the
 * text of x with `digits` significant digits, checked against properties
 * computed here and not by the writer: it reads back within half a unit of
 * the last digit kept (the decade of x taken from printf's %e exponent), it
 * has at most `digits` significant digits, no trailing zero after a point,
 * no lone point, no "-0"; and the values next to a power of ten (one ulp
 * below or above 10^k, where log10 can round either way) print as 10^k. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "report/report_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The text levrep_buf_json_num writes for x. */
static void text_of(double x, int digits, char *out, size_t size)
{
    LevRepBuf b = {0};
    levrep_buf_json_num(&b, x, digits);
    assert_false(b.oom);
    assert_non_null(b.s);
    assert_true(strlen(b.s) < size);
    snprintf(out, size, "%s", b.s);
    levrep_buf_free(&b);
}

/* Significant digits of a decimal text with a point: every digit from the
 * first non-zero one on. */
static int significant(const char *s)
{
    int n = 0, started = 0;
    for (; *s; s++) {
        if (*s < '0' || *s > '9')
            continue;
        started |= *s != '0';
        n += started;
    }
    return n;
}

static void check_one(double x, int digits)
{
    char s[64], e[64];
    text_of(x, digits, s, sizeof s);
    /* the decade of |x| from printf: d.ddddde+XX */
    snprintf(e, sizeof e, "%.*e", digits - 1, fabs(x));
    int decade = atoi(strchr(e, 'e') + 1);
    double unit = pow(10.0, decade - (digits - 1));   /* value of the last digit kept */
    char *end;
    double back = strtod(s, &end);
    if (*end || fabs(back - x) > 0.5 * unit * (1 + 1e-9) + 4 * fabs(x) * 0x1p-52)
        fail_msg("%.17g with %d digits: \"%s\" (reads %.17g, error %.3g > %.3g)", x, digits, s,
                 back, fabs(back - x), 0.5 * unit);
    const char *dot = strchr(s, '.');
    if (dot && !strchr(s, 'e')) {   /* (an integer's zeros are not counted: "1000") */
        if (dot[1] == '\0' || s[strlen(s) - 1] == '0')
            fail_msg("%.17g: \"%s\" ends in a point or a zero", x, s);
        int sig = significant(s);
        if (sig > digits)
            fail_msg("%.17g: \"%s\" has %d significant digits, asked %d", x, s, sig, digits);
    }
    if (!strcmp(s, "-0"))
        fail_msg("%.17g: negative zero written", x);
}

static void test_random_values(void **state)
{
    (void)state;
    srand(12345);
    for (int i = 0; i < 200000; i++) {
        double m = (double)rand() / RAND_MAX;                 /* [0, 1] */
        double x = pow(10.0, -5 + 15 * m) * (rand() & 1 ? -1 : 1);
        check_one(x, 4 + i % 6);
        check_one((float)x, 6);   /* the traces are floats */
    }
}

static void test_next_to_powers_of_ten(void **state)
{
    (void)state;
    static const char *const want[] = {"0.0001", "0.001", "0.01", "0.1", "1", "10", "100",
                                       "1000", "10000", "100000", "1000000", "10000000",
                                       "100000000"};
    for (int k = -4; k <= 8; k++) {
        double p = strtod(want[k + 4], NULL);   /* the double nearest 10^k */
        for (int digits = 4; digits <= 9; digits++) {
            double near[] = {p, nextafter(p, 0), nextafter(p, 1e300), nextafter(nextafter(p, 0), 0)};
            for (int j = 0; j < 4; j++) {
                char s[64];
                text_of(near[j], digits, s, sizeof s);
                if (strcmp(s, want[k + 4]))
                    fail_msg("%.17g with %d digits: \"%s\", not \"%s\"", near[j], digits, s,
                             want[k + 4]);
                check_one(near[j], digits);
                check_one(-near[j], digits);
            }
            /* one unit of the last digit below: all of its digits kept */
            double below = p * (1 - pow(10.0, -digits));
            check_one(below, digits);
        }
    }
}

static void test_special(void **state)
{
    (void)state;
    char s[64];
    text_of(NAN, 6, s, sizeof s);
    assert_string_equal(s, "null");
    text_of(INFINITY, 6, s, sizeof s);
    assert_string_equal(s, "null");
    text_of(-0.0, 6, s, sizeof s);
    assert_string_equal(s, "0");
    text_of(-1e-12, 6, s, sizeof s);
    assert_string_equal(s, "-1e-12");
    text_of(2.5e-7, 6, s, sizeof s);
    assert_string_equal(s, "2.5e-7");
    text_of(123456789012.0, 6, s, sizeof s);
    assert_string_equal(s, "1.23457e11");
    text_of(0.15, 6, s, sizeof s);
    assert_string_equal(s, "0.15");
    text_of(-0.000123456789, 6, s, sizeof s);
    assert_string_equal(s, "-0.000123457");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_values),
        cmocka_unit_test(test_next_to_powers_of_ten),
        cmocka_unit_test(test_special),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
