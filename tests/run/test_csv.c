/* The CSV number format against printf and against the value it stands for. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "run/run_csv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void fixed_matches_printf_on_plain_values(void **st)
{
    (void)st;
    const struct { double x; int d; const char *want; } cases[] = {
        {0.0, 3, "0.000"}, {1.0, 0, "1"}, {-2.5, 1, "-2.5"}, {0.05, 2, "0.05"},
        {123.456, 3, "123.456"}, {-0.000123, 6, "-0.000123"}, {9.81, 9, "9.810000000"},
        {487.9619, 4, "487.9619"}, {-1e-12, 4, "0.0000"}, {0.0000005, 6, "0.000001"},
        {1e300, 3, "1.0000000000000001e+300"}, {NAN, 3, "nan"}, {-INFINITY, 2, "-inf"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char buf[64];
        int n = lev_fmt_fixed(buf, cases[k].x, cases[k].d);
        buf[n] = '\0';
        if (strcmp(buf, cases[k].want) != 0)
            fail_msg("%.17g with %d decimals: got '%s', want '%s'", cases[k].x, cases[k].d, buf,
                     cases[k].want);
    }
}

static void fixed_is_within_half_a_unit(void **st)
{
    (void)st;
    srand(7);
    for (int k = 0; k < 200000; k++) {
        double x = ((double)rand() / RAND_MAX - 0.5) * pow(10.0, rand() % 12 - 6);
        int d = rand() % 10;
        char buf[64], ref[64];
        int n = lev_fmt_fixed(buf, x, d);
        buf[n] = '\0';
        snprintf(ref, sizeof ref, "%.*f", d, x);
        /* as many decimals as asked */
        const char *dot = strchr(buf, '.');
        assert_int_equal(d == 0 ? 0 : (int)strlen(dot + 1), d);
        assert_true(d > 0 || !dot);
        /* half a unit of the last digit, blurred only by the product's rounding */
        double unit = pow(10.0, -d);
        assert_true(fabs(atof(buf) - x) <= 0.5 * unit + 4e-16 * fabs(x) * pow(10.0, d) * unit);
        /* and differs from printf by at most one unit of the last digit */
        assert_true(fabs(atof(buf) - atof(ref)) <= 1.5 * unit);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fixed_matches_printf_on_plain_values),
        cmocka_unit_test(fixed_is_within_half_a_unit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
