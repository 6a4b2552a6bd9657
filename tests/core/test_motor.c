/* Motor: paper coefficients, exact ZOH against the analytic solution, DC gain,
 * current limit; the PT2 motor against its under-damped step response. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/model.h"
#include "core/core_motor.h"

#include <math.h>

#define REL(a, b) (fabs((a) - (b)) / fmax(fabs(b), 1e-300))

static void paper_coefficients_exact(void **st)
{
    (void)st;
    LevParams p;
    lev_params_paper(&p);
    /* paper eq. 25, to double precision */
    assert_true(REL(1.0 / p.L, 1000.0) < 1e-15);
    assert_true(REL(p.R / p.L, 5800.0) < 1e-15);
    assert_true(REL(p.k / p.L, 3.8) < 1e-15);
    assert_true(REL(p.k / p.J, 4810.12) < 1e-15);
    assert_true(REL(p.b / p.J, 2.3) < 1e-15);
    assert_true(REL(p.C / p.m, 4.12e-5) < 1e-15);
    assert_true(REL(p.B / p.m, 11.2295) < 1e-15);
    assert_true(REL(p.J, 7.9e-7) < 0.001);     /* paper eq. 24: about 7.9e-7 */
    LevEquilibrium e = lev_equilibrium(&p);
    assert_true(fabs(e.omega - 487.96) < 0.005);
    assert_true(fabs(e.v - 3.2075) < 0.00005);
}

/* Analytic step response of x' = A x + b v from rest: closed form with the two
 * real eigenvalues, independent of the GSL matrix exponential. */
static void analytic(const LevParams *p, double v, double t, double x[2])
{
    double a = -p->R / p->L, bb = -p->k / p->L, c = p->k / p->J, d = -p->b / p->J;
    double tr = a + d, det = a * d - bb * c;
    double disc = sqrt(tr * tr / 4 - det);
    double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
    /* steady state: A x_ss = -b v */
    double iss = -(d * (v / p->L)) / det;      /* Cramer: A [i w] = [-v/L, 0] */
    double wss = (c * (v / p->L)) / det;
    /* e^{At} = ((A - l2 I) e^{l1 t} - (A - l1 I) e^{l2 t}) / (l1 - l2), applied to x0 - x_ss */
    double y0[2] = {-iss, -wss};
    double e1 = exp(l1 * t), e2 = exp(l2 * t);
    double M[2][2] = {
        {((a - l2) * e1 - (a - l1) * e2) / (l1 - l2), bb * (e1 - e2) / (l1 - l2)},
        {c * (e1 - e2) / (l1 - l2), ((d - l2) * e1 - (d - l1) * e2) / (l1 - l2)},
    };
    x[0] = iss + M[0][0] * y0[0] + M[0][1] * y0[1];
    x[1] = wss + M[1][0] * y0[0] + M[1][1] * y0[1];
}

static void zoh_matches_analytic_at_every_dt(void **st)
{
    (void)st;
    LevParams p;
    lev_params_paper(&p);
    const double dts[] = {1e-5, 1e-4, 1e-3, 1e-2};
    for (int k = 0; k < 4; k++) {
        LevMotorZoh z;
        assert_int_equal(lev_motor_zoh(&p, dts[k], &z), 0);
        double x[2] = {0, 0};
        long n = lround(0.6 / dts[k]);
        double worst_w = 0, worst_i = 0;
        for (long s = 1; s <= n; s++) {
            lev_motor_advance(&z, false, x, 9.0, x);
            if (s % (n / 60) == 0) {
                double ref[2];
                analytic(&p, 9.0, (double)s * dts[k], ref);
                worst_i = fmax(worst_i, fabs(x[0] - ref[0]));
                worst_w = fmax(worst_w, fabs(x[1] - ref[1]));
            }
        }
        assert_true(worst_w < 1e-7 * 1369.2);
        assert_true(worst_i < 1e-9);
    }
}

static void steady_state_matches_dc_gain(void **st)
{
    (void)st;
    LevParams p;
    lev_params_paper(&p);
    LevMotorZoh z;
    assert_int_equal(lev_motor_zoh(&p, 1e-3, &z), 0);
    /* the voltages of the paper's Table 4 */
    const double volts[] = {1.2, 2, 3, 4, 5, 6, 7, 8, 9};
    double gain = p.k / (p.R * p.b + p.k * p.k); /* rad/s per V */
    assert_true(fabs(gain - 152.13) < 0.01);
    for (int k = 0; k < 9; k++) {
        double x[2] = {0, 0};
        for (int s = 0; s < 5000; s++)
            lev_motor_advance(&z, false, x, volts[k], x);
        assert_true(REL(x[1], gain * volts[k]) < 1e-9);
        assert_true(REL(x[0], p.b * gain * volts[k] / p.k) < 1e-9);
    }
    /* 9 V: 1369.2 rad/s; slow time constant about 183 ms */
    assert_true(fabs(9.0 * gain - 1369.2) < 0.1);
    double x[2] = {0, 0};
    double t63 = 0;
    for (int s = 1; s <= 2000; s++) {
        lev_motor_advance(&z, false, x, 9.0, x);
        if (t63 == 0 && x[1] >= 0.632 * 9.0 * gain)
            t63 = s * 1e-3;
    }
    assert_true(t63 > 0.175 && t63 < 0.19);
}

static void current_limit_holds(void **st)
{
    (void)st;
    LevParams p;
    lev_params_paper(&p);
    LevMotorZoh z;
    assert_int_equal(lev_motor_zoh(&p, 1e-3, &z), 0);
    double x[2] = {0, 0};
    bool any = false;
    for (int s = 0; s < 10000; s++) { /* 10 s: 23 mechanical time constants J / b */
        bool lim;
        double v = lev_motor_current_limit(&z, 0.3, x, 9.0, &lim);
        any |= lim;
        assert_true(v >= 0.0 && v <= 9.0);
        lev_motor_advance(&z, false, x, v, x);
        assert_true(x[0] <= 0.3 + 1e-12);
    }
    assert_true(any);
    /* The no-load current at 9 V is b w / k = 0.65 A (the paper's I_o), above the
     * limit: the speed settles where the limited torque balances friction,
     * k i_max = b w. */
    assert_true(REL(x[1], p.k * 0.3 / p.b) < 1e-6);
}

/* A current-limited driver limits the braking current too: spun up to full
 * speed, then switched to 0 V, the back-EMF would drive -k w / R = -0.9 A. */
static void current_limit_both_ways(void **st)
{
    (void)st;
    LevParams p;
    lev_params_paper(&p);
    LevMotorZoh z;
    assert_int_equal(lev_motor_zoh(&p, 1e-3, &z), 0);
    double x[2] = {0, 0};
    bool braked = false;
    for (int s = 0; s < 8000; s++) {
        double cmd = s < 4000 ? 9.0 : 0.0;
        bool lim;
        double v = lev_motor_current_limit(&z, 0.4, x, cmd, &lim);
        if (s >= 4000 && lim) {
            braked = true;
            assert_true(v > 0.0);   /* the driver raises the voltage to hold the limit */
        }
        lev_motor_advance(&z, false, x, v, x);
        assert_true(fabs(x[0]) <= 0.4 + 1e-12);
    }
    assert_true(braked);
    /* without the limit the same braking reaches well below -0.4 A */
    double y[2] = {0, 0}, i_min = 0;
    for (int s = 0; s < 8000; s++) {
        lev_motor_advance(&z, false, y, s < 4000 ? 9.0 : 0.0, y);
        i_min = fmin(i_min, y[0]);
    }
    assert_true(i_min < -0.5);
}

/* PT2 motor (motor.model pt2), x = [w', w], from rest at v = V0: with
 * wn = 1/T, r = sqrt(1 - d^2), wd = wn r (under-damped, d < 1),
 *   w(t)  = k_s V0 [1 - e^{-d wn t} (cos wd t + d/r sin wd t)]
 *   w'(t) = k_s V0 (wn / r) e^{-d wn t} sin wd t
 * at dt = 0.1, 1 and 10 ms and over a whole 50 ms step; no current limit. */
static void pt2_zoh_matches_underdamped_step(void **st)
{
    (void)st;
    LevParams p;
    lev_params_balltube_tud(&p);
    assert_true(p.d_m < 1.0);
    const double V0 = 6.0, K = p.k_s * V0, wn = 1.0 / p.T_m, d = p.d_m;
    const double r = sqrt(1.0 - d * d), wd = wn * r;
    const double dts[] = {1e-4, 1e-3, 1e-2, 5e-2};
    for (int k = 0; k < 4; k++) {
        LevMotorZoh z;
        assert_int_equal(lev_motor_zoh(&p, dts[k], &z), 0);
        double x[2] = {0, 0}, worst = 0.0;
        long n = lround(2.0 / dts[k]);
        for (long s = 1; s <= n; s++) {
            lev_motor_advance(&z, false, x, V0, x);
            double t = (double)s * dts[k], e = exp(-d * wn * t);
            double w = K * (1.0 - e * (cos(wd * t) + d / r * sin(wd * t)));
            double dw = K * wn / r * e * sin(wd * t);
            worst = fmax(worst, fmax(fabs(x[1] - w) / K, fabs(x[0] - dw) / (K * wn)));
        }
        assert_true(worst < 1e-10);
        bool limited;
        assert_true(lev_motor_current_limit(&z, 0.1, x, V0, &limited) == V0 && !limited);
    }
    /* the under-damped overshoot: e^{-pi d / r} = 3.38 % above k_s V0 at t = pi / wd */
    LevMotorZoh z;
    double tp = M_PI / wd, x[2] = {0, 0};
    assert_int_equal(lev_motor_zoh(&p, tp, &z), 0);
    lev_motor_advance(&z, false, x, V0, x);
    assert_true(fabs(x[1] / K - 1.0 - exp(-M_PI * d / r)) < 1e-12);
    assert_true(fabs(exp(-M_PI * d / r) - 0.03377) < 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_coefficients_exact),
        cmocka_unit_test(zoh_matches_analytic_at_every_dt),
        cmocka_unit_test(steady_state_matches_dc_gain),
        cmocka_unit_test(current_limit_holds),
        cmocka_unit_test(current_limit_both_ways),
        cmocka_unit_test(pt2_zoh_matches_underdamped_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
