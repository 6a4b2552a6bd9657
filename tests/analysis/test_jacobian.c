/* The linearization of every combination of laws (fan.model paper |
 * gap_flow, motor.model dc | pt2, and FloatShield's fan.model airspeed with
 * motor.model lag, with and without a height decay) against central finite
 * differences of the nonlinear 1-D equations, written here from the physics;
 * the hover point is an equilibrium of each. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/analysis.h"
#include "levitator/model.h"

#include <math.h>
#include <stdio.h>

/* x = [i_a or w' or -, w or a, y, vy], u = [v, g] */
static void rhs(const LevParams *p, const double x[4], const double u[2], double dx[4])
{
    if (p->motor_model == LEV_MOTOR_LAG) {
        /* the air speed follows k (u - u_0) with time constant T */
        dx[0] = 0.0;
        dx[1] = (p->k_s * (u[0] - p->u_0) - x[1]) / p->T_m;
    } else if (p->motor_model == LEV_MOTOR_PT2) {
        dx[0] = (p->k_s * u[0] - x[1]) / (p->T_m * p->T_m) - 2.0 * p->d_m * x[0] / p->T_m;
        dx[1] = x[0];
    } else {
        dx[0] = (u[0] - p->R * x[0] - p->k * x[1]) / p->L;
        dx[1] = (p->k * x[0] - p->b * x[1]) / p->J;
    }
    dx[2] = x[3];
    if (p->fan_model == LEV_FAN_AIRSPEED) {
        /* drag of the air relative to the ball, whose speed decays with height */
        double z = x[1] - p->k_h * x[2] - x[3];
        dx[3] = p->B * z * fabs(z) / p->m - u[1];
    } else if (p->fan_model == LEV_FAN_GAP_FLOW) {
        double ab = M_PI * p->radius * p->radius;
        double ag = M_PI * (p->tube_radius * p->tube_radius - p->radius * p->radius);
        double s = (p->k_V * x[1] - ab * x[3]) / ag;
        dx[3] = p->k_L * s * fabs(s) / p->m - u[1];
    } else {
        dx[3] = (p->C * x[1] * x[1] - p->B * fabs(x[3]) * x[3]) / p->m - u[1];
    }
}

static void check(const LevParams *p, const char *name)
{
    LevaLinear lin;
    leva_linearize_at(p, LEVA_CORRECT, 0.3, &lin);
    const double x0[4] = {lin.eq.i_a, lin.eq.omega, 0.3, 0.0}, u0[2] = {lin.eq.v, p->g};
    double f0[4];
    rhs(p, x0, u0, f0);
    for (int i = 0; i < 4; i++)   /* hover is an equilibrium */
        assert_true(fabs(f0[i]) < 1e-9 * (1.0 + fabs(lin.A[i][1] * x0[1])));
    double worst = 0.0;
    for (int j = 0; j < 6; j++) {
        double xp[4], xm[4], up[2], um[2];
        for (int i = 0; i < 4; i++)
            xp[i] = xm[i] = x0[i];
        up[0] = um[0] = u0[0];
        up[1] = um[1] = u0[1];
        double *vp = j < 4 ? &xp[j] : &up[j - 4], *vm = j < 4 ? &xm[j] : &um[j - 4];
        double base = j < 4 ? x0[j] : u0[j - 4];
        double h = 1e-7 * fmax(1.0, fabs(base));   /* -B|vy|vy at 0: the difference is -B h / m */
        *vp += h;
        *vm -= h;
        double fp[4], fm[4];
        rhs(p, xp, up, fp);
        rhs(p, xm, um, fm);
        for (int i = 0; i < 4; i++) {
            double fd = (fp[i] - fm[i]) / (2.0 * h);
            double an = j < 4 ? lin.A[i][j] : lin.B[i][j - 4];
            double err = fabs(fd - an) / (1.0 + fabs(an));
            if (err > 1e-5)
                fail_msg("%s: d f%d / d %s%d: analytic %.10g, finite differences %.10g", name, i,
                         j < 4 ? "x" : "u", j < 4 ? j : j - 4, an, fd);
            worst = fmax(worst, err);
        }
    }
    fprintf(stderr, "%s: A, B within %.2g (relative) of central differences; omega* %.6g rad/s, "
                    "v* %.6g V, dvy'/dvy %.6g 1/s\n", name, worst, lin.eq.omega, lin.eq.v,
            lin.A[3][3]);
}

static void jacobians_vs_finite_differences(void **st)
{
    (void)st;
    for (int preset = 0; preset < 2; preset++)
        for (int fan = 0; fan < 2; fan++)
            for (int mot = 0; mot < 2; mot++) {
                LevParams p;
                lev_params_preset(preset ? "balltube_tud" : "paper", &p);
                p.fan_model = (LevFanModel)fan;
                p.motor_model = (LevMotorModel)mot;
                char name[96];
                snprintf(name, sizeof name, "%s, fan %s, motor %s", preset ? "balltube_tud" : "paper",
                         lev_fan_model_name(p.fan_model), lev_motor_model_name(p.motor_model));
                check(&p, name);
            }
    /* FloatShield's law, as published (k_h = 0) and with a height decay, an
     * input offset and the lag's own time constant */
    for (int k = 0; k < 3; k++) {
        LevParams p;
        lev_params_floatshield(&p);
        p.k_h = k == 0 ? 0.0 : k == 1 ? 4.0 : 25.0;
        p.u_0 = k == 2 ? 12.5 : 0.0;
        char name[96];
        snprintf(name, sizeof name, "floatshield, fan airspeed, motor lag, k_h %g", p.k_h);
        check(&p, name);
        LevaLinear lin;
        leva_linearize_at(&p, LEVA_CORRECT, 0.3, &lin);
        assert_int_equal(lin.order, 3);
        assert_true(lin.y_op == (k == 0 ? 0.0 : 0.3));
        /* the transfer function leaves the unused state out: third order */
        LevaTransfer tf;
        leva_transfer(&lin, 0, &tf);
        assert_int_equal(tf.den_deg, 3);
        /* with d = 2 B z_h / m (z_h the hover's relative air speed), from the
         * block structure: G(s) = (k/T) d / ((s + 1/T) (s^2 + d s + k_h d)),
         * an independent check of num and den */
        double d = lin.A[3][1], g0 = p.k_s / p.T_m * d, a = 1.0 / p.T_m;
        double den[4] = {1.0, a + d, a * d + p.k_h * d, a * p.k_h * d};
        assert_int_equal(tf.num_deg, 0);
        assert_true(fabs(tf.num[0] - g0) < 1e-12 * g0);
        for (int i = 0; i < 4; i++)
            assert_true(fabs(tf.den[i] - den[i]) < 1e-12 * (1.0 + fabs(den[i])));
    }
}

/* The gap law damps the ball (dvy'/dvy < 0 at hover), the paper's drag does
 * not (slope 0 at rest); the paper preset's two laws share the thrust slope. */
static void gap_law_damps_paper_law_does_not(void **st)
{
    (void)st;
    LevParams p;
    lev_params_paper(&p);
    LevaLinear a, b;
    leva_linearize(&p, LEVA_CORRECT, &a);
    p.fan_model = LEV_FAN_GAP_FLOW;
    leva_linearize(&p, LEVA_CORRECT, &b);
    assert_true(a.A[3][3] == 0.0);
    assert_true(b.A[3][3] < -1.0);
    assert_true(fabs(a.A[3][1] - b.A[3][1]) < 1e-12 * a.A[3][1]);
    assert_true(leva_paper_applies(&(LevParams){.fan_model = LEV_FAN_PAPER}));
    assert_false(leva_paper_applies(&p));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(jacobians_vs_finite_differences),
        cmocka_unit_test(gap_law_damps_paper_law_does_not),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
