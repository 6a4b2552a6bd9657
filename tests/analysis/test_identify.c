/* Motor identification against the normal equations solved here. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "levitator/analysis.h"

/* the paper's Tables 3 and 4 (current A, speed rad/s, back-EMF V) */
static const double I[9] = {0.11, 0.15, 0.21, 0.28, 0.38, 0.45, 0.54, 0.64, 0.65};
static const double W[9] = {240.8, 394.1, 596.8, 795.7, 916.1, 1005.1, 1225, 1308.8, 1361.1};
static const double E[9] = {0.56, 1.13, 1.78, 2.38, 2.80, 3.39, 3.87, 4.29, 5.23};

static void assert_rel(double got, double want, double tol)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= tol))
        fail_msg("got %.17g, want %.17g (rel err %.3g > %.3g)", got, want, err, tol);
}

/* normal equations: through the origin m = Sxy / Sxx; affine by Cramer's rule on
 * [n Sx; Sx Sxx] [c; m] = [Sy; Sxy] */
static void normal_eq(const double *x, const double *y, int n, double *m0, double *rss0,
                      double *m1, double *c1, double *rss1, double *r2_1)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < n; k++) {
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
    }
    *m0 = sxy / sxx;
    double det = n * sxx - sx * sx;
    *m1 = (n * sxy - sx * sy) / det;
    *c1 = (sxx * sy - sx * sxy) / det;
    double mean = sy / n, tss = 0;
    *rss0 = *rss1 = 0;
    for (int k = 0; k < n; k++) {
        *rss0 += (y[k] - *m0 * x[k]) * (y[k] - *m0 * x[k]);
        *rss1 += (y[k] - *m1 * x[k] - *c1) * (y[k] - *m1 * x[k] - *c1);
        tss += (y[k] - mean) * (y[k] - mean);
    }
    *r2_1 = 1.0 - *rss1 / tss;
}

static void check(bool icept)
{
    LevaMotorId id;
    char err[256];
    assert_int_equal(leva_identify_motor(I, W, E, 9, 5.8, 1e-3, 0.18, icept, &id, err, sizeof err), 0);
    double m0, rss0, m1, c1, rss1, r2;
    normal_eq(W, E, 9, &m0, &rss0, &m1, &c1, &rss1, &r2);
    assert_rel(id.kv_origin.slope, m0, 1e-12);
    assert_rel(id.kv_origin.rss, rss0, 1e-9);
    assert_rel(id.kv_affine.slope, m1, 1e-10);
    assert_rel(id.kv_affine.intercept, c1, 1e-9);
    assert_rel(id.kv_affine.rss, rss1, 1e-9);
    assert_rel(id.kv_affine.r2, r2, 1e-12);
    double k = icept ? m1 : m0;
    assert_rel(id.k, k, 1e-10);
    double tau[9];
    for (int j = 0; j < 9; j++)
        tau[j] = k * I[j];
    normal_eq(W, tau, 9, &m0, &rss0, &m1, &c1, &rss1, &r2);
    assert_rel(id.b_origin.slope, m0, 1e-10);
    assert_rel(id.b_affine.slope, m1, 1e-9);
    assert_rel(id.b_affine.intercept, c1, 1e-8);
    double b = icept ? m1 : m0;
    assert_rel(id.b, b, 1e-9);
    double J = 0.18 * (5.8 * b + k * k) / 5.8;    /* paper eq. 24 */
    assert_rel(id.J, J, 1e-9);
    assert_rel(id.k_over_J, k / J, 1e-9);
    assert_rel(id.b_over_J, b / J, 1e-9);
    assert_rel(id.R_over_L, 5800.0, 1e-15);
    assert_rel(id.k_over_L, k / 1e-3, 1e-9);
}

static void test_fits_origin(void **state)
{
    (void)state;
    check(false);
}

static void test_fits_intercept_reproduce_paper(void **state)
{
    (void)state;
    check(true);
    /* the paper's k_v = 0.0038 (eq. 19), B_m = 1.9e-6 (eq. 23), I = 7.9e-7 (eq. 24) */
    LevaMotorId id;
    char err[256];
    assert_int_equal(leva_identify_motor(I, W, E, 9, 5.8, 1e-3, 0.18, true, &id, err, sizeof err), 0);
    assert_true(fabs(id.k - 0.0038) < 0.00005);
    assert_true(fabs(id.b - 1.9e-6) < 0.05e-6);
    assert_true(fabs(id.J - 7.9e-7) < 0.15e-7);
}

static void test_exact_line_and_errors(void **state)
{
    (void)state;
    /* data on an exact line: slope found, RSS 0, R^2 1 */
    double x[5] = {1, 2, 3, 4, 5}, y[5];
    for (int k = 0; k < 5; k++)
        y[k] = 0.25 * x[k] + 1.5;
    LevaFit f;
    assert_int_equal(leva_fit_line(x, y, 5, true, &f), 0);
    assert_rel(f.slope, 0.25, 1e-12);
    assert_rel(f.intercept, 1.5, 1e-12);
    assert_true(f.rss < 1e-24 && fabs(f.r2 - 1.0) < 1e-12);
    /* too few rows */
    LevaMotorId id;
    char err[256];
    assert_int_equal(leva_identify_motor(I, W, E, 2, 5.8, 1e-3, 0.18, false, &id, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fits_origin),
        cmocka_unit_test(test_fits_intercept_reproduce_paper),
        cmocka_unit_test(test_exact_line_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
