/* Linear analysis against closed forms and independent GSL computations. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include <gsl/gsl_complex.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "levitator/analysis.h"

static void assert_rel(double got, double want, double tol)
{
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= tol))
        fail_msg("got %.17g, want %.17g (rel err %.3g > %.3g)", got, want, err, tol);
}

/* G(jw) = C (jw I - A)^-1 b straight from the state space (complex LU). */
static gsl_complex g_direct(const LevaLinear *L, double w)
{
    gsl_matrix_complex *M = gsl_matrix_complex_alloc(4, 4);
    gsl_vector_complex *b = gsl_vector_complex_alloc(4), *x = gsl_vector_complex_alloc(4);
    gsl_permutation *p = gsl_permutation_alloc(4);
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            gsl_matrix_complex_set(M, i, j, gsl_complex_rect(-L->A[i][j], i == j ? w : 0.0));
        gsl_vector_complex_set(b, i, gsl_complex_rect(L->B[i][0], 0.0));
    }
    int s;
    gsl_linalg_complex_LU_decomp(M, p, &s);
    gsl_linalg_complex_LU_solve(M, p, b, x);
    gsl_complex g = gsl_complex_rect(L->D[0], 0.0);
    for (int i = 0; i < 4; i++)
        g = gsl_complex_add(g, gsl_complex_mul_real(gsl_vector_complex_get(x, i), L->C[i]));
    gsl_matrix_complex_free(M);
    gsl_vector_complex_free(b);
    gsl_vector_complex_free(x);
    gsl_permutation_free(p);
    return g;
}

static void test_equilibrium(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    LevaLinear L;
    leva_linearize(&p, LEVA_CORRECT, &L);
    double w = sqrt(p.g * p.m / p.C);
    assert_rel(L.eq.omega, w, 1e-14);
    assert_true(fabs(L.eq.omega - 487.96) < 0.01);
    assert_rel(L.eq.i_a, p.b * w / p.k, 1e-14);
    assert_true(fabs(L.eq.v - 3.2075) < 1e-4);
    assert_rel(L.eq.v, p.R * p.b * w / p.k + p.k * w, 1e-14);
}

static void test_correct_tf(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    LevaLinear L;
    leva_linearize(&p, LEVA_CORRECT, &L);
    LevaTransfer tf;
    leva_transfer(&L, 0, &tf);
    double w = sqrt(p.g * p.m / p.C);
    assert_int_equal(tf.num_deg, 0);
    assert_rel(tf.num[0], (1.0 / p.L) * (p.k / p.J) * (2.0 * p.C * w / p.m), 1e-9);
    /* den = s^2 (s^2 + (R/L + b/J) s + (R b + k^2)/(L J)) */
    assert_int_equal(tf.den_deg, 4);
    assert_rel(tf.den[0], 1.0, 1e-15);
    double a1 = p.R / p.L + p.b / p.J, a0 = (p.R * p.b + p.k * p.k) / (p.L * p.J);
    assert_rel(tf.den[1], a1, 1e-9);
    assert_rel(tf.den[2], a0, 1e-9);
    assert_true(tf.den[3] == 0.0 && tf.den[4] == 0.0);

    /* poles: 0, 0 and the roots of s^2 + a1 s + a0 (stable quadratic formula) */
    LevaComplex pl[4];
    assert_int_equal(leva_poles(&tf, pl), 4);
    double q = -0.5 * (a1 + sqrt(a1 * a1 - 4.0 * a0));
    double r_fast = q, r_slow = a0 / q;
    assert_true(pl[0].re == 0.0 && pl[0].im == 0.0 && pl[1].re == 0.0 && pl[1].im == 0.0);
    assert_rel(pl[2].re, r_slow, 1e-9);
    assert_rel(pl[3].re, r_fast, 1e-9);
    assert_true(pl[2].im == 0.0 && pl[3].im == 0.0);
    assert_true(fabs(r_fast + 5797) < 5);      /* the electrical pole, near -5797 1/s (R/L + ...) */
    assert_true(fabs(-1.0 / r_slow - 0.183) < 0.001);   /* slow time constant about 183 ms */
    LevaComplex z[4];
    assert_int_equal(leva_zeros(&tf, z), 0);
    assert_int_equal(leva_stability(pl, 4), LEVA_UNSTABLE);
}

static void test_ranks(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    for (int v = 0; v < 2; v++) {
        LevaLinear L;
        leva_linearize(&p, v ? LEVA_PAPER : LEVA_CORRECT, &L);
        LevaRanks r;
        leva_ranks(&L, &r);
        assert_int_equal(r.controllability, 4);
        assert_int_equal(r.controllability_vg, 4);
        assert_int_equal(r.observability, 4);
        assert_int_equal(r.output_controllability, 1);
        assert_int_equal(r.output_controllability_v, 1);
    }
    /* a rank-2 matrix: two outer products; and a rank-deficient controllability:
     * with the slope dvy'/domega = 0 the sphere is cut off from the motor */
    double M[16];
    const double u1[4] = {1, 2, 3, 4}, v1[4] = {1, 0, -1, 2}, u2[4] = {0, 1, 0, 1e3},
                 v2[4] = {5, 1, 1, 1};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            M[i * 4 + j] = u1[i] * v1[j] + u2[i] * v2[j];
    assert_int_equal(leva_rank(M, 4, 4), 2);
    LevaLinear L;
    leva_linearize(&p, LEVA_CORRECT, &L);
    L.A[3][1] = 0.0;
    LevaRanks r;
    leva_ranks(&L, &r);
    assert_int_equal(r.controllability, 2);
    assert_int_equal(r.output_controllability_v, 0);
}

static void test_paper_tf(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    LevaLinear L;
    leva_linearize(&p, LEVA_PAPER, &L);
    LevaTransfer tf;
    leva_transfer(&L, 0, &tf);
    assert_int_equal(tf.num_deg, 0);
    assert_true(fabs(tf.num[0] - 166430) / 166430 < 5e-5);   /* 4 significant digits */
    /* paper eq. 30: s^4 + 5810 s^3 + 96770 s^2 + 354990 s (rounded in the paper) */
    assert_true(fabs(tf.den[1] - 5810) / 5810 < 1e-3);
    assert_true(fabs(tf.den[2] - 96770) / 96770 < 1e-3);
    assert_true(fabs(tf.den[3] - 354990) / 354990 < 1e-3);
    assert_true(tf.den[4] == 0.0);
    /* exact: s (s + 11.2295)(s^2 + 5802.3 s + (5800 * 2.3 + 3.8 * 4810.12)) */
    double a1 = 5802.3, a0 = 5800 * 2.3 + 3.8 * 4810.12, d = 11.2295;
    assert_rel(tf.den[1], a1 + d, 1e-9);
    assert_rel(tf.den[2], a0 + d * a1, 1e-9);
    assert_rel(tf.den[3], d * a0, 1e-9);
    LevaComplex pl[4];
    assert_int_equal(leva_poles(&tf, pl), 4);
    assert_true(pl[0].re == 0.0);
    assert_int_equal(leva_stability(pl, 4), LEVA_MARGINAL);
}

static void test_margins(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    for (int v = 0; v < 2; v++) {
        LevaLinear L;
        leva_linearize(&p, v ? LEVA_PAPER : LEVA_CORRECT, &L);
        LevaTransfer tf;
        leva_transfer(&L, 0, &tf);
        LevaMargins m;
        leva_margins(&tf, &m);
        /* |G| = 1 at the gain crossover, phase margin = 180 + arg G there */
        assert_true(isfinite(m.gain_crossover));
        gsl_complex g = g_direct(&L, m.gain_crossover);
        assert_rel(gsl_complex_abs(g), 1.0, 1e-9);
        double pm = 180.0 + gsl_complex_arg(g) * 180.0 / M_PI;
        if (pm > 180.0)
            pm -= 360.0;
        assert_true(fabs(pm - m.phase_deg) < 1e-7);
        if (v == 1) {
            /* paper: arg G = -180 at the phase crossover, gain margin 1/|G| there */
            assert_true(isfinite(m.phase_crossover) && isfinite(m.gain));
            g = g_direct(&L, m.phase_crossover);
            assert_true(GSL_REAL(g) < 0.0);
            assert_true(fabs(GSL_IMAG(g)) / gsl_complex_abs(g) < 1e-9);
            assert_rel(m.gain, 1.0 / gsl_complex_abs(g), 1e-9);
            assert_true(m.phase_deg > 0.0 && m.gain > 1.0);   /* the paper: both positive */
        } else {
            /* correct: G = -K / (w^2 (jw - p1)(jw - p2)) has Im G > 0 for every w > 0,
             * so the phase never reaches -180: no gain margin, and PM < 0 */
            assert_true(isnan(m.gain) && isnan(m.phase_crossover));
            for (double w = 1e-4; w < 1e7; w *= 1.1)
                assert_true(GSL_IMAG(g_direct(&L, w)) > 0.0);
            assert_true(m.phase_deg < 0.0);
        }
    }
}

static void test_freqresp_and_bode(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    LevaLinear L;
    leva_linearize(&p, LEVA_PAPER, &L);
    LevaTransfer tf;
    leva_transfer(&L, 0, &tf);
    double w[50], mag[50], ph[50];
    leva_bode(&tf, 1e-2, 1e5, 50, w, mag, ph);
    for (int i = 0; i < 50; i++) {
        gsl_complex g = g_direct(&L, w[i]);
        assert_true(fabs(mag[i] - 20.0 * log10(gsl_complex_abs(g))) < 1e-8);
        /* unwrapped phase agrees with the principal value modulo 360 */
        double d = fmod(ph[i] - gsl_complex_arg(g) * 180.0 / M_PI + 720.0, 360.0);
        assert_true(d < 1e-7 || d > 360.0 - 1e-7);
        if (i)
            assert_true(fabs(ph[i] - ph[i - 1]) < 90.0);     /* continuous */
    }
    assert_true(fabs(ph[0] + 90.0) < 1.0);   /* integrator at low frequency */
}

static void test_rlocus(void **state)
{
    (void)state;
    LevParams p;
    lev_params_paper(&p);
    LevaLinear L;
    leva_linearize(&p, LEVA_PAPER, &L);
    LevaTransfer tf;
    leva_transfer(&L, 0, &tf);
    LevaMargins m;
    leva_margins(&tf, &m);
    /* closed-loop poles satisfy den + K num = 0; at K = gain margin a pair is on
     * the imaginary axis at +-j w_pc */
    double K[3] = {0.5, m.gain, 2.0 * m.gain};
    LevaComplex cl[12];
    assert_int_equal(leva_rlocus(&tf, K, 3, cl), 0);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) {
            gsl_complex s = gsl_complex_rect(cl[4 * i + j].re, cl[4 * i + j].im);
            gsl_complex v = gsl_complex_rect(K[i] * tf.num[0], 0.0);
            gsl_complex pw = gsl_complex_rect(1.0, 0.0);
            for (int k = 4; k >= 0; k--) {
                v = gsl_complex_add(v, gsl_complex_mul_real(pw, tf.den[k]));
                pw = gsl_complex_mul(pw, s);
            }
            assert_true(gsl_complex_abs(v) < 1e-6 * (tf.den[3] + K[i] * tf.num[0]) *
                                                  fmax(1.0, gsl_complex_abs(s)));
        }
    assert_int_equal(leva_stability(cl, 4), LEVA_STABLE);
    assert_int_equal(leva_stability(cl + 8, 4), LEVA_UNSTABLE);
    double best = 1e9;
    for (int j = 0; j < 4; j++)
        best = fmin(best, hypot(cl[4 + j].re, fabs(cl[4 + j].im) - m.phase_crossover));
    assert_true(best < 1e-5 * m.phase_crossover);
}

/* expm of a 2 x 2 matrix with distinct real eigenvalues, by eigen decomposition */
static void expm2(const double A[2][2], double t, double E[2][2])
{
    gsl_matrix *M = gsl_matrix_alloc(2, 2);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            gsl_matrix_set(M, i, j, A[i][j]);
    gsl_vector_complex *ev = gsl_vector_complex_alloc(2);
    gsl_matrix_complex *V = gsl_matrix_complex_alloc(2, 2);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(2);
    gsl_eigen_nonsymmv(M, ev, V, w);
    double v[2][2], l[2];
    for (int i = 0; i < 2; i++) {
        l[i] = GSL_REAL(gsl_vector_complex_get(ev, i));
        for (int j = 0; j < 2; j++)
            v[i][j] = GSL_REAL(gsl_matrix_complex_get(V, i, j));
    }
    double det = v[0][0] * v[1][1] - v[0][1] * v[1][0];
    double vi[2][2] = {{v[1][1] / det, -v[0][1] / det}, {-v[1][0] / det, v[0][0] / det}};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            E[i][j] = v[i][0] * exp(l[0] * t) * vi[0][j] + v[i][1] * exp(l[1] * t) * vi[1][j];
    gsl_eigen_nonsymmv_free(w);
    gsl_matrix_complex_free(V);
    gsl_vector_complex_free(ev);
    gsl_matrix_free(M);
}

static void test_zoh(void **state)
{
    (void)state;
    /* double integrator y'' = u: Phi = [[1, dt], [0, 1]], Gam = [dt^2/2, dt] */
    LevaLinear L;
    memset(&L, 0, sizeof L);
    L.A[2][3] = 1.0;
    L.B[3][0] = 1.0;
    double Phi[4][4], Gam[4][2];
    const double dt = 0.37;
    leva_zoh(&L, dt, Phi, Gam);
    assert_rel(Phi[2][2], 1.0, 1e-14);
    assert_rel(Phi[2][3], dt, 1e-14);
    assert_rel(Phi[3][3], 1.0, 1e-14);
    assert_true(fabs(Phi[3][2]) < 1e-15);
    assert_rel(Gam[2][0], 0.5 * dt * dt, 1e-14);
    assert_rel(Gam[3][0], dt, 1e-14);

    /* the motor block at steps from 1e-5 to 1e-2 s: Phi = expm(A dt) by eigen
     * decomposition, Gam = A^-1 (Phi - I) b */
    LevParams p;
    lev_params_paper(&p);
    leva_linearize(&p, LEVA_CORRECT, &L);
    const double Am[2][2] = {{L.A[0][0], L.A[0][1]}, {L.A[1][0], L.A[1][1]}};
    const double det = Am[0][0] * Am[1][1] - Am[0][1] * Am[1][0];
    for (double h = 1e-5; h <= 1.01e-2; h *= 10.0) {
        leva_zoh(&L, h, Phi, Gam);
        double E[2][2];
        expm2(Am, h, E);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                assert_true(fabs(Phi[i][j] - E[i][j]) < 1e-12 * fmax(1.0, fabs(E[i][j])));
        double r0 = E[0][0] - 1.0, r1 = E[1][0];       /* (Phi - I) b / b0, b = [1/L, 0] */
        double g0 = (Am[1][1] * r0 - Am[0][1] * r1) / det / p.L;
        double g1 = (-Am[1][0] * r0 + Am[0][0] * r1) / det / p.L;
        assert_rel(Gam[0][0], g0, 1e-9);
        assert_rel(Gam[1][0], g1, 1e-9);
    }
}

static void test_linsim_step(void **state)
{
    (void)state;
    /* correct variant, hover + dv from t = 0: omega - w* = G0 dv [1 + (l2 e^{l1 t} -
     * l1 e^{l2 t}) / (l1 - l2)], vy and y its first and second integrals times a */
    LevParams p;
    lev_params_paper(&p);
    LevEquilibrium e = lev_equilibrium(&p);
    const double dv = 0.02, dt = 1e-3, T = 0.5;
    LevaLinSim s;
    const double x0[4] = {e.i_a, e.omega, 0.5, 0.0};
    leva_linsim_init(&s, &p, LEVA_CORRECT, dt, x0, false);
    for (int k = 0; k < (int)lround(T / dt); k++)
        leva_linsim_step(&s, e.v + dv, p.g);
    double x[4];
    leva_linsim_state(&s, x);
    double a1 = p.R / p.L + p.b / p.J, a0 = (p.R * p.b + p.k * p.k) / (p.L * p.J);
    double q = -0.5 * (a1 + sqrt(a1 * a1 - 4.0 * a0));
    double l1 = q, l2 = a0 / q, G = dv * p.k / (p.R * p.b + p.k * p.k);
    double a = 2.0 * p.C * e.omega / p.m;
    double dw = G * (1.0 + (l2 * exp(l1 * T) - l1 * exp(l2 * T)) / (l1 - l2));
    double vy = a * G * (T + (l2 / l1 * (exp(l1 * T) - 1.0) - l1 / l2 * (exp(l2 * T) - 1.0)) /
                                 (l1 - l2));
    double y = 0.5 + a * G * (0.5 * T * T + (l2 / (l1 * l1) * (exp(l1 * T) - 1.0 - l1 * T) -
                                             l1 / (l2 * l2) * (exp(l2 * T) - 1.0 - l2 * T)) /
                                                (l1 - l2));
    assert_rel(x[1] - e.omega, dw, 1e-8);
    assert_rel(x[3], vy, 1e-8);
    assert_rel(x[2] - 0.5, y - 0.5, 1e-8);

    /* paper variant, absolute: at rest with omega = 24.34 / 0.0346 the sphere stays */
    const double wp = 24.34 / 0.0346;
    const double xp[4] = {2.3 * wp / 4810.12, wp, 0.3, 0.0};
    leva_linsim_init(&s, &p, LEVA_PAPER, dt, xp, true);
    double vhold = 5800 * xp[0] / 1000 + 3.8 * wp / 1000;   /* di/dt = 0 */
    for (int k = 0; k < 1000; k++)
        leva_linsim_step(&s, vhold, p.g);
    leva_linsim_state(&s, x);
    assert_true(fabs(x[2] - 0.3) < 1e-9 && fabs(x[1] - wp) < 1e-8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_equilibrium),
        cmocka_unit_test(test_correct_tf),
        cmocka_unit_test(test_ranks),
        cmocka_unit_test(test_paper_tf),
        cmocka_unit_test(test_margins),
        cmocka_unit_test(test_freqresp_and_bode),
        cmocka_unit_test(test_rlocus),
        cmocka_unit_test(test_zoh),
        cmocka_unit_test(test_linsim_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
