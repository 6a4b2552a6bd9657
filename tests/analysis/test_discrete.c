/* analyze --sample-period: the zero-order-hold discrete model Ad = e^{A T},
 * Bd = int_0^T e^{A s} ds B (leva_zoh) against independent computations: a
 * fine classical Runge-Kutta integration of the continuous system over T
 * (Ad's columns from the unit states with no input, Bd's from rest with a
 * unit input held), and closed forms of the blocks that have one (the lag
 * actuator's e^{-T/tau}, gravity's -T^2/2 and -T on the double integrator). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/analysis.h"
#include "levitator/model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void f(const LevaLinear *L, const double x[4], const double u[2], double dx[4])
{
    for (int i = 0; i < 4; i++) {
        double s = L->B[i][0] * u[0] + L->B[i][1] * u[1];
        for (int j = 0; j < 4; j++)
            s += L->A[i][j] * x[j];
        dx[i] = s;
    }
}

/* x(T) from x0 under x' = A x + B u, u held, by RK4 with n steps */
static void rk4(const LevaLinear *L, const double x0[4], const double u[2], double T, long n,
                double x[4])
{
    const double h = T / (double)n;
    memcpy(x, x0, 4 * sizeof *x);
    for (long k = 0; k < n; k++) {
        double k1[4], k2[4], k3[4], k4[4], t[4];
        f(L, x, u, k1);
        for (int i = 0; i < 4; i++) t[i] = x[i] + 0.5 * h * k1[i];
        f(L, t, u, k2);
        for (int i = 0; i < 4; i++) t[i] = x[i] + 0.5 * h * k2[i];
        f(L, t, u, k3);
        for (int i = 0; i < 4; i++) t[i] = x[i] + h * k3[i];
        f(L, t, u, k4);
        for (int i = 0; i < 4; i++)
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/* The largest error of Ad, Bd relative to the largest entry of its column. */
static double zoh_vs_rk4(const LevaLinear *L, double T, double Ad[4][4], double Bd[4][2])
{
    assert_int_equal(leva_zoh(L, T, Ad, Bd), 0);
    double amax = 0.0;   /* 1/s, the fastest rate: RK4 steps well inside it */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            amax = fmax(amax, fabs(L->A[i][j]));
    long n = (long)ceil(T * amax / 2e-3) + 100;
    double worst = 0.0;
    for (int c = 0; c < 6; c++) {
        double x0[4] = {0}, u[2] = {0}, x[4];
        if (c < 4)
            x0[c] = 1.0;
        else
            u[c - 4] = 1.0;
        rk4(L, x0, u, T, n, x);
        double scale = 0.0;
        for (int i = 0; i < 4; i++)
            scale = fmax(scale, fabs(x[i]));
        for (int i = 0; i < 4; i++) {
            double z = c < 4 ? Ad[i][c] : Bd[i][c - 4];
            worst = fmax(worst, fabs(z - x[i]) / (scale > 0.0 ? scale : 1.0));
        }
    }
    return worst;
}

static void discrete_models_vs_rk4(void **st)
{
    (void)st;
    const char *presets[3] = {"paper", "balltube_tud", "floatshield"};
    const double periods[3] = {0.001, 0.01, 0.025};
    for (int k = 0; k < 3; k++)
        for (int q = 0; q < 3; q++) {
            LevParams p;
            lev_params_preset(presets[k], &p);
            if (k == 2)
                p.k_h = 5.0;   /* the height term couples y into vy' */
            LevaLinear L;
            leva_linearize_at(&p, LEVA_CORRECT, 0.1, &L);
            double Ad[4][4], Bd[4][2];
            double e = zoh_vs_rk4(&L, periods[q], Ad, Bd);
            fprintf(stderr, "%s, T = %g s: Ad, Bd within %.2g of RK4\n", presets[k], periods[q], e);
            assert_true(e < 1e-9);
            /* gravity enters vy' = ... - g alone: Bd's g column on y and vy is
             * -T^2/2 and -T exactly when vy' does not feed back on itself */
            if (L.A[3][3] == 0.0 && L.A[3][2] == 0.0) {
                const double T = periods[q];
                assert_true(fabs(Bd[2][1] + 0.5 * T * T) < 1e-12 * T * T);
                assert_true(fabs(Bd[3][1] + T) < 1e-12 * T);
                assert_true(fabs(Ad[2][3] - T) < 1e-12 * T);
            }
            if (p.motor_model == LEV_MOTOR_LAG) {
                /* the lag: Ad = e^{-T/tau}, Bd = k (1 - e^{-T/tau}); the unused state stays put */
                const double T = periods[q], e1 = exp(-T / p.T_m);
                assert_true(fabs(Ad[1][1] - e1) < 1e-14);
                assert_true(fabs(Bd[1][0] - p.k_s * (1.0 - e1)) < 1e-14 * p.k_s);
                assert_true(Ad[0][0] == 1.0 && Bd[0][0] == 0.0);
            }
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(discrete_models_vs_rk4),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
