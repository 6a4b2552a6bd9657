/* Tests of the closed-loop controllers: metrics on closed-form
 * signals, the LQR against the DARE, observer poles and convergence, PID
 * anti-windup on toy plants, the sensor model.  Plants here are the full
 * 4-state linearization (with the electrical pole), advanced exactly with
 * this file's own ZOH; the controller designs on its reduced 3-state model. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>

#include "levitator/analysis.h"
#include "levitator/control.h"

/* ---- helpers ---------------------------------------------------------------- */

static void sf_model(LevModel *m, int nq)
{
    lev_model_default(m);
    LevEquilibrium e = lev_equilibrium(&m->p);
    m->input.type = LEV_INPUT_STATE_FEEDBACK;
    double q[5] = {0.0, 0.0, 1e4, 1e2, 1e5};
    memcpy(m->input.q, q, sizeof q);
    m->input.n_q = nq;
    m->input.r = 1.0;
    m->input.observer_speed = 3.0;
    m->init.y = 0.3;
    m->init.omega = e.omega;
    m->init.i_a = e.i_a;
}

/* Exact ZOH of the full 4-state linear model over dt: x+ = Phi x + Gam du. */
typedef struct Plant {
    double Phi[4][4], Gam[4];
    double x[4];              /* deviations [i, w] about hover, absolute y, vy */
    LevEquilibrium eq;
    double v_max;
} Plant;

static void plant_init(Plant *pl, const LevParams *p, double dt)
{
    LevaLinear lin;
    leva_linearize(p, LEVA_CORRECT, &lin);
    double M[25] = {0}, E[25];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            M[i * 5 + j] = lin.A[i][j] * dt;
        M[i * 5 + 4] = lin.B[i][0] * dt;
    }
    gsl_matrix_view mv = gsl_matrix_view_array(M, 5, 5), ev = gsl_matrix_view_array(E, 5, 5);
    assert_int_equal(gsl_linalg_exponential_ss(&mv.matrix, &ev.matrix, GSL_PREC_DOUBLE), 0);
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            pl->Phi[i][j] = E[i * 5 + j];
        pl->Gam[i] = E[i * 5 + 4];
    }
    memset(pl->x, 0, sizeof pl->x);
    pl->eq = lin.eq;
    pl->v_max = p->v_max;
}

static void plant_truth(const Plant *pl, double tr[4])
{
    tr[0] = pl->x[0] + pl->eq.i_a;
    tr[1] = pl->x[1] + pl->eq.omega;
    tr[2] = pl->x[2];
    tr[3] = pl->x[3];
}

static double plant_step(Plant *pl, double u)
{
    double v = u < 0.0 ? 0.0 : (u > pl->v_max ? pl->v_max : u);
    double xn[4];
    for (int i = 0; i < 4; i++) {
        xn[i] = pl->Gam[i] * (v - pl->eq.v);
        for (int j = 0; j < 4; j++)
            xn[i] += pl->Phi[i][j] * pl->x[j];
    }
    memcpy(pl->x, xn, sizeof xn);
    return v;
}

static void eig(int n, const double *A, double *re, double *im)
{
    double a[16];
    memcpy(a, A, sizeof(double) * (size_t)(n * n));
    gsl_matrix_view av = gsl_matrix_view_array(a, (size_t)n, (size_t)n);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
    gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
    assert_int_equal(gsl_eigen_nonsymm(&av.matrix, ev, w), 0);
    for (int i = 0; i < n; i++) {
        re[i] = GSL_REAL(gsl_vector_complex_get(ev, (size_t)i));
        im[i] = GSL_IMAG(gsl_vector_complex_get(ev, (size_t)i));
    }
    gsl_eigen_nonsymm_free(w);
    gsl_vector_complex_free(ev);
}

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? 1 : (x > y ? -1 : 0);
}

/* ---- metrics ------------------------------------------------------------------ */

static void check_first_order(double y0, double y1)
{
    /* y = y0 + D (1 - exp(-(t - t0)/tau)) on [t0, t0 + W] */
    const double tau = 0.5, t0 = 1.0, W = 3.0, h = 1e-4, D = y1 - y0;
    int n = (int)lround(W / h) + 1;
    double *t = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    bool *sat = calloc((size_t)n, sizeof(bool));
    int nsat = 0;
    for (int i = 0; i < n; i++) {
        t[i] = t0 + i * h;
        y[i] = y0 + D * (1.0 - exp(-(t[i] - t0) / tau));
        sat[i] = t[i] < t0 + 0.25;
        nsat += sat[i];
    }
    LevcStepMetrics sm;
    assert_int_equal(levc_step_metrics(t, y, sat, n, t0, y0, y1, &sm), 0);
    assert_true(fabs(sm.rise_time - tau * log(9.0)) < 1e-6);
    assert_true(sm.overshoot == 0.0);
    assert_true(fabs(sm.settling_time - tau * log(50.0)) < 1e-6);
    /* mean of y1 - y = D e^(-s/tau) over s in [2.7, 3]: D tau / 0.3 (e^-5.4 - e^-6) */
    double sse = D * tau / (0.1 * W) * (exp(-0.9 * W / tau) - exp(-W / tau));
    assert_true(fabs(sm.sse - sse) < 2e-3 * fabs(sse));
    double rms = fabs(D) * sqrt(tau / (2.0 * W) * (1.0 - exp(-2.0 * W / tau)));
    assert_true(fabs(sm.rms - rms) < 1e-3 * rms);
    assert_true(fabs(sm.sat_fraction - (double)nsat / n) < 1e-12);
    assert_true(fabs(sm.sat_fraction - 0.25 / W) < 1e-3);
    free(t); free(y); free(sat);
}

static void test_metrics_first_order(void **state)
{
    (void)state;
    check_first_order(0.2, 0.5);   /* up */
    check_first_order(0.5, 0.3);   /* down */
}

/* Underdamped 2nd order, unit step: y = 1 - e^(-z wn t) / sqrt(1 - z^2) sin(wd t + acos z) */
static const double Z2 = 0.3, WN2 = 5.0;
static double so(double t, void *p)
{
    double off = p ? *(double *)p : 0.0;
    double wd = WN2 * sqrt(1.0 - Z2 * Z2);
    return 1.0 - exp(-Z2 * WN2 * t) / sqrt(1.0 - Z2 * Z2) * sin(wd * t + acos(Z2)) - off;
}
static double so_band(double t, void *p)
{
    (void)p;
    return fabs(so(t, NULL) - 1.0) - 0.02;
}
static double brent(double (*f)(double, void *), void *par, double a, double b)
{
    gsl_function F = {f, par};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &F, a, b);
    double r = a;
    for (int i = 0; i < 200; i++) {
        gsl_root_fsolver_iterate(s);
        r = gsl_root_fsolver_root(s);
        double lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 1e-12, 0.0) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    return r;
}

static void test_metrics_second_order(void **state)
{
    (void)state;
    const double h = 1e-3, W = 4.0;
    int n = (int)lround(W / h) + 1;
    double *t = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    const double y0 = 0.2, y1 = 0.5, t0 = 2.0;
    for (int i = 0; i < n; i++) {
        t[i] = t0 + i * h;
        y[i] = y0 + (y1 - y0) * so(i * h, NULL);
    }
    LevcStepMetrics sm;
    assert_int_equal(levc_step_metrics(t, y, NULL, n, t0, y0, y1, &sm), 0);
    double os = 100.0 * exp(-M_PI * Z2 / sqrt(1.0 - Z2 * Z2));      /* closed form */
    assert_true(fabs(sm.overshoot - os) < 0.01);
    double tp = M_PI / (WN2 * sqrt(1.0 - Z2 * Z2));                 /* y rises monotonically to tp */
    double l10 = 0.1, l90 = 0.9;
    double tr = brent(so, &l90, 1e-9, tp) - brent(so, &l10, 1e-9, tp);
    assert_true(fabs(sm.rise_time - tr) < 1e-5);
    /* settling: the last root of |y - 1| = 0.02, bracketed by a scan of the formula */
    double ts = NAN;
    for (double a = W - 1e-3; a > 0.0; a -= 1e-3)
        if (so_band(a, NULL) > 0.0) {
            ts = brent(so_band, NULL, a, a + 1e-3);
            break;
        }
    assert_true(isfinite(ts));
    assert_true(fabs(sm.settling_time - ts) < 2e-4);
    assert_true(sm.sat_fraction == 0.0);
    free(t); free(y);
}

static void test_metrics_refuses_degenerate(void **state)
{
    (void)state;
    double t[3] = {0, 1, 2}, y[3] = {0, 1, 1};
    LevcStepMetrics sm;
    assert_int_equal(levc_step_metrics(t, y, NULL, 1, 0.0, 0.0, 1.0, &sm), -1);
    assert_int_equal(levc_step_metrics(t, y, NULL, 3, 0.0, 1.0, 1.0, &sm), -1);
    /* never reaching 90 %: no rise time, no settling */
    double y2[3] = {0, 0.5, 0.5};
    assert_int_equal(levc_step_metrics(t, y2, NULL, 3, 0.0, 0.0, 1.0, &sm), 0);
    assert_true(isnan(sm.rise_time));
    assert_true(isnan(sm.settling_time));
}

/* ---- streaming metrics against the array version ------------------------------ */

static void metrics_equal(const LevcStepMetrics *a, const LevcStepMetrics *b)
{
    const double va[] = {a->t0, a->y0, a->y1, a->rise_time, a->overshoot, a->settling_time,
                         a->sse, a->rms, a->sat_fraction};
    const double vb[] = {b->t0, b->y0, b->y1, b->rise_time, b->overshoot, b->settling_time,
                         b->sse, b->rms, b->sat_fraction};
    for (size_t i = 0; i < sizeof va / sizeof va[0]; i++) {
        if (isnan(va[i]) || isnan(vb[i]))
            assert_true(isnan(va[i]) && isnan(vb[i]));
        else
            assert_true(fabs(va[i] - vb[i]) <= 1e-12 * fmax(1.0, fabs(va[i])));
    }
}

/* closed-form responses: first order, underdamped second order (overshoot,
 * several band exits), a response that never settles (a slow ramp) */
static double closed_form(int kind, double s)
{
    switch (kind) {
    case 0: return 1.0 - exp(-s / 0.4);
    case 1: return so(s, NULL);
    default: return 0.2 * s;
    }
}

static void test_stream_matches_array(void **state)
{
    (void)state;
    const double h = 1e-3, W = 3.0, t0 = 1.5;
    int n = (int)lround(W / h) + 1;
    double *t = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    bool *sat = malloc(sizeof(bool) * (size_t)n);
    const double steps[2][2] = {{0.2, 0.5}, {0.6, 0.35}};
    for (int kind = 0; kind < 3; kind++)
        for (int dir = 0; dir < 2; dir++) {
            double y0 = steps[dir][0], y1 = steps[dir][1];
            for (int i = 0; i < n; i++) {
                t[i] = t0 + 0.004 + i * h;   /* the window starts a little after the step */
                y[i] = y0 + (y1 - y0) * closed_form(kind, t[i] - t0);
                sat[i] = (i / 37) % 3 == 0;
            }
            LevcStepMetrics a, b;
            assert_int_equal(levc_step_metrics(t, y, sat, n, t0, y0, y1, &a), 0);
            LevcStepStream st;
            levc_stream_init(&st, t0, y0, y1, t[0], t[n - 1]);
            for (int i = 0; i < n; i++)
                levc_stream_add(&st, t[i], y[i], sat[i]);
            assert_int_equal(levc_stream_result(&st, &b), 0);
            metrics_equal(&a, &b);
            if (kind == 1) {   /* and both are the closed-form overshoot */
                double os = 100.0 * exp(-M_PI * Z2 / sqrt(1.0 - Z2 * Z2));
                assert_true(fabs(b.overshoot - os) < 0.01);
            }
            if (kind == 2)
                assert_true(isnan(b.settling_time));
        }
    /* degenerate: one sample, or no step */
    LevcStepStream st;
    LevcStepMetrics b;
    levc_stream_init(&st, 0.0, 0.0, 1.0, 0.0, 1.0);
    levc_stream_add(&st, 0.0, 0.0, false);
    assert_int_equal(levc_stream_result(&st, &b), -1);
    levc_stream_init(&st, 0.0, 1.0, 1.0, 0.0, 1.0);
    levc_stream_add(&st, 0.0, 0.0, false);
    levc_stream_add(&st, 1.0, 0.0, false);
    assert_int_equal(levc_stream_result(&st, &b), -1);
    free(t); free(y); free(sat);
}

/* The schedule observer on a run-like signal (t = j dt): each step's window
 * cut out here by hand and given to levc_step_metrics gives the same numbers. */
static void test_metrics_schedule(void **state)
{
    (void)state;
    LevModel m;
    lev_model_default(&m);
    m.dt = 1e-3;
    m.duration = 9.0;
    m.init.y = 0.1;
    /* 0.1 -> 0.4 at 0.5 s, no step at 3 s, 0.4 -> 0.25 at 6 s */
    LevPair sp[3] = {{0.5, 0.4}, {3.0, 0.4}, {6.0, 0.25}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 3;
    char err[256];
    LevcMetrics *mm = levc_metrics_create(&m, err, sizeof err);
    assert_non_null(mm);
    assert_int_equal(levc_metrics_steps(mm), 3);
    long N = lround(m.duration / m.dt);
    double *t = malloc(sizeof(double) * (size_t)(N + 1)), *y = malloc(sizeof(double) * (size_t)(N + 1));
    bool *sat = malloc(sizeof(bool) * (size_t)(N + 1));
    for (long j = 0; j <= N; j++) {
        t[j] = (double)j * m.dt;
        double yy = 0.1;
        if (t[j] >= 0.5)
            yy = 0.1 + 0.3 * so(t[j] - 0.5, NULL);
        if (t[j] >= 6.0)
            yy = 0.4 - 0.15 * (1.0 - exp(-(t[j] - 6.0) / 0.3));
        y[j] = yy;
        sat[j] = j % 5 == 0;
        levc_metrics_add(mm, t[j], y[j], sat[j]);
    }
    /* windows by index: [500, 3000) for step 1, [6000, N] for step 3 */
    LevcStepMetrics a, b;
    assert_int_equal(levc_step_metrics(t + 500, y + 500, sat + 500, 2500, 0.5, 0.1, 0.4, &a), 0);
    assert_int_equal(levc_metrics_get(mm, 0, &b), 0);
    metrics_equal(&a, &b);
    assert_int_equal(levc_metrics_get(mm, 1, &b), -1);        /* 0.4 -> 0.4: not a step */
    assert_int_equal(levc_step_metrics(t + 6000, y + 6000, sat + 6000, (int)(N + 1 - 6000), 6.0,
                                       0.4, 0.25, &a), 0);
    assert_int_equal(levc_metrics_get(mm, 2, &b), 0);
    metrics_equal(&a, &b);
    assert_true(fabs(b.rise_time - 0.3 * log(9.0)) < 1e-3);   /* first order, tau 0.3 s */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(levc_metrics_write(mm, f), 2);
    fclose(f);
    assert_non_null(strstr(buf, "control: step 2 at 6.000 s: 0.4000 -> 0.2500 m: rise"));
    free(buf);
    levc_metrics_destroy(mm);
    free(t); free(y); free(sat);
}

static void test_setpoint_schedule(void **state)
{
    (void)state;
    LevModel m;
    lev_model_default(&m);
    m.init.y = 0.1;
    assert_true(levc_setpoint(&m, 3.0) == 0.1);
    LevPair sp[3] = {{1.0, 0.2}, {5.0, 0.5}, {10.0, 0.3}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 3;
    assert_true(levc_setpoint(&m, 0.0) == 0.2);
    assert_true(levc_setpoint(&m, 4.999) == 0.2);
    assert_true(levc_setpoint(&m, 5.0) == 0.5);
    assert_true(levc_setpoint(&m, 12.0) == 0.3);
    m.input.setpoint_ramp = true;
    assert_true(fabs(levc_setpoint(&m, 3.0) - 0.35) < 1e-15);
    assert_true(fabs(levc_setpoint(&m, 7.5) - 0.4) < 1e-15);
    assert_true(levc_setpoint(&m, 11.0) == 0.3);
}

/* ---- design ------------------------------------------------------------------- */

static void test_zoh_closed_form(void **state)
{
    (void)state;
    LevModel m;
    sf_model(&m, 5);
    LevcDesign d;
    char err[256];
    assert_int_equal(levc_design(&m, &d, err, sizeof err), 0);
    /* w' = -a w + b u, y'' = c w: ZOH by hand */
    const LevParams *p = &m.p;
    double a = p->b / p->J + p->k * p->k / (p->J * p->R), b = p->k / (p->J * p->R);
    double c = 2.0 * p->C * sqrt(p->g * p->m / p->C) / p->m, T = d.T;
    assert_true(fabs(T - 0.01) < 1e-15);
    double e = exp(-a * T);
    double ad[3][3] = {{e, 0, 0},
                       {c / a * (T - (1 - e) / a), 1, T},
                       {c * (1 - e) / a, 0, 1}};
    double bd[3] = {b * (1 - e) / a,
                    c * b / a * (T * T / 2 - T / a + (1 - e) / (a * a)),
                    c * b / a * (T - (1 - e) / a)};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            assert_true(fabs(d.Ad[i][j] - ad[i][j]) < 1e-12 * fmax(1.0, fabs(ad[i][j])));
        assert_true(fabs(d.Bd[i] - bd[i]) < 1e-9 * fabs(bd[i]));
    }
    /* the reduced pole is within 0.1 % of the full motor's slow pole */
    LevaLinear lin;
    leva_linearize(p, LEVA_CORRECT, &lin);
    double tr = lin.A[0][0] + lin.A[1][1];
    double det = lin.A[0][0] * lin.A[1][1] - lin.A[0][1] * lin.A[1][0];
    double fast = (tr - sqrt(tr * tr - 4 * det)) / 2.0;    /* about -5797 1/s */
    double slow = -det / fast;                             /* rate of the root nearer 0, 1/s */
    assert_true(fabs(a - slow) < 1e-3 * slow);
    /* and keeps the DC gain 152.13 rad/s per volt */
    assert_true(fabs(b / a - 152.13) < 0.01);
}

static void check_dare(int nq, double q0)
{
    LevModel m;
    sf_model(&m, nq);
    m.input.q[0] = q0;
    LevcDesign d;
    char err[256];
    assert_int_equal(levc_design(&m, &d, err, sizeof err), 0);
    int n = d.n;
    assert_int_equal(n, nq == 5 ? 4 : 3);
    /* residual of P = A'PA - (A'PB + N)(R + B'PB)^-1 (B'PA + N') + Q, computed here */
    double APB[4] = {0}, BPB = 0.0, res = 0.0, pmax = 0.0;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++)
            for (int l = 0; l < n; l++)
                APB[i] += d.Ad[k][i] * d.P[k][l] * d.Bd[l];
    for (int k = 0; k < n; k++)
        for (int l = 0; l < n; l++)
            BPB += d.Bd[k] * d.P[k][l] * d.Bd[l];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double apa = 0.0;
            for (int k = 0; k < n; k++)
                for (int l = 0; l < n; l++)
                    apa += d.Ad[k][i] * d.P[k][l] * d.Ad[l][j];
            double r = apa - (APB[i] + d.N[i]) * (APB[j] + d.N[j]) / (d.R + BPB) + d.Q[i][j] - d.P[i][j];
            res = fmax(res, fabs(r));
            pmax = fmax(pmax, fabs(d.P[i][j]));
        }
    assert_true(res < 1e-9 * pmax);
    /* K = (R + B'PB)^-1 (B'PA + N') */
    for (int j = 0; j < n; j++)
        assert_true(fabs(d.K[j] - (APB[j] + d.N[j]) / (d.R + BPB)) < 1e-8 * fmax(1e-3, fabs(d.K[j])));
    /* P symmetric positive definite: Cholesky succeeds */
    double Pc[16];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            Pc[i * n + j] = d.P[i][j];
    gsl_matrix_view pv = gsl_matrix_view_array(Pc, (size_t)n, (size_t)n);
    gsl_set_error_handler_off();
    assert_int_equal(gsl_linalg_cholesky_decomp1(&pv.matrix), 0);
    /* closed loop inside the unit circle, and the design reports the same eigenvalues */
    double Acl[16], re[4], im[4];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            Acl[i * n + j] = d.Ad[i][j] - d.Bd[i] * d.K[j];
    eig(n, Acl, re, im);
    double mods[4], dmods[4];
    for (int i = 0; i < n; i++) {
        mods[i] = hypot(re[i], im[i]);
        dmods[i] = hypot(d.ctrl_re[i], d.ctrl_im[i]);
        assert_true(mods[i] < 1.0);
    }
    qsort(mods, (size_t)n, sizeof(double), cmp_desc);
    qsort(dmods, (size_t)n, sizeof(double), cmp_desc);
    for (int i = 0; i < n; i++)
        assert_true(fabs(mods[i] - dmods[i]) < 1e-9);
}

static void test_lqr_satisfies_dare(void **state)
{
    (void)state;
    check_dare(5, 0.0);     /* with the integrator */
    check_dare(4, 0.0);     /* without */
    check_dare(5, 10.0);    /* a weight on the current: cross term */
}

static void test_design_errors(void **state)
{
    (void)state;
    LevModel m;
    char err[256];
    sf_model(&m, 3);
    assert_null(levc_create(&m, err, sizeof err));
    assert_non_null(strstr(err, "input.q"));
    sf_model(&m, 5);
    m.input.r = 0.0;
    assert_null(levc_create(&m, err, sizeof err));
    assert_non_null(strstr(err, "input.r"));
    sf_model(&m, 5);
    m.input.q[2] = 0.0;     /* no weight on the height: the loop cannot be stabilized by the cost */
    m.input.q[4] = 0.0;
    m.input.q[3] = 0.0;
    assert_null(levc_create(&m, err, sizeof err));
    assert_non_null(strstr(err, "input.q"));
}

/* travel of the paper's sphere: 1.0 - 2 * 0.025 = 0.95 m, for both controllers */
static void test_setpoints_outside_travel(void **state)
{
    (void)state;
    char err[256];
    for (int pid = 0; pid < 2; pid++) {
        const double bad[] = {1.2, -0.01, 0.951}, good[] = {0.0, 0.95};
        for (int i = 0; i < 5; i++) {
            LevModel m;
            sf_model(&m, 5);
            if (pid)
                m.input.type = LEV_INPUT_PID;
            LevPair sp[2] = {{0.0, 0.3}, {1.0, i < 3 ? bad[i] : good[i - 3]}};
            m.input.setpoints = sp;
            m.input.n_setpoints = 2;
            err[0] = '\0';
            LevcController *c = levc_create(&m, err, sizeof err);
            if (i < 3) {
                assert_null(c);
                char want[128];
                snprintf(want, sizeof want, "input.setpoints: height %g m is outside the tube's "
                         "travel [0, 0.95] m", bad[i]);
                assert_non_null(strstr(err, want));
            } else {
                assert_non_null(c);
                levc_destroy(c);
            }
        }
    }
}

static void test_observer_poles_placed(void **state)
{
    (void)state;
    for (int nq = 4; nq <= 5; nq++) {
        LevModel m;
        sf_model(&m, nq);
        m.input.observer_speed = 2.5;
        LevcDesign d;
        char err[256];
        assert_int_equal(levc_design(&m, &d, err, sizeof err), 0);
        assert_false(d.kalman);
        /* error dynamics (I - L C) Ad */
        double E[9], re[3], im[3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = d.Ad[i][j];
                for (int k = 0; k < 3; k++)
                    s -= d.L[i][0] * d.Cm[0][k] * d.Ad[k][j];
                E[i * 3 + j] = s;
            }
        eig(3, E, re, im);
        /* each computed eigenvalue is one of the placed poles */
        for (int i = 0; i < 3; i++) {
            double best = INFINITY;
            for (int j = 0; j < 3; j++)
                best = fmin(best, hypot(re[i] - d.obs_re[j], im[i] - d.obs_im[j]));
            assert_true(best < 1e-6);
        }
        /* and their moduli are the 3 slowest controller moduli to the power 2.5,
         * with the controller eigenvalues computed here */
        int n = d.n;
        double Acl[16], cre[4], cim[4], cm[4], om[3];
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                Acl[i * n + j] = d.Ad[i][j] - d.Bd[i] * d.K[j];
        eig(n, Acl, cre, cim);
        for (int i = 0; i < n; i++)
            cm[i] = hypot(cre[i], cim[i]);
        for (int i = 0; i < 3; i++)
            om[i] = hypot(re[i], im[i]);
        qsort(cm, (size_t)n, sizeof(double), cmp_desc);
        qsort(om, 3, sizeof(double), cmp_desc);
        for (int i = 0; i < 3; i++)
            assert_true(fabs(om[i] - pow(cm[i], 2.5)) < 1e-6);
    }
}

/* Overshoot (%) of the design model's closed loop (perfect state, no
 * saturation) for a unit reference step, with set-point weight b, simulated
 * here from Ad, Bd, K in the b form u = -K_w w - K_y (y - b r) - K_v vy - K_z z.
 * y_out (if not NULL) gets y at samples 0 .. n-1. */
static double design_step(const LevcDesign *d, double b, double *y_out, int n)
{
    double x[4] = {0.0, 0.0, 0.0, 0.0}, peak = 0.0;
    for (int k = 0; k < n; k++) {
        if (y_out)
            y_out[k] = x[1];
        peak = fmax(peak, x[1]);
        double u = -d->K[0] * x[0] - d->K[1] * (x[1] - b) - d->K[2] * x[2] - d->K[3] * x[3];
        double xn[4];
        for (int i = 0; i < 3; i++) {
            xn[i] = d->Bd[i] * u;
            for (int j = 0; j < 3; j++)
                xn[i] += d->Ad[i][j] * x[j];
        }
        xn[3] = x[3] + d->T * (x[1] - 1.0);
        memcpy(x, xn, sizeof xn);
    }
    assert_true(fabs(x[1] - 1.0) < 1e-3);    /* settled on the reference */
    return 100.0 * fmax(0.0, peak - 1.0);
}

/* The set-point weight puts the reference zero on the slowest closed-loop
 * pole (both computed here), overshoots less than the plain servo (b = 1),
 * and the controller (integrator-jump form) on the full linear plant follows
 * the b-form response of the design model. */
static void test_setpoint_weight(void **state)
{
    (void)state;
    LevModel m;
    sf_model(&m, 5);
    LevcDesign d;
    char err[256];
    assert_int_equal(levc_design(&m, &d, err, sizeof err), 0);
    double Acl[16], re[4], im[4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            Acl[i * 4 + j] = d.Ad[i][j] - d.Bd[i] * d.K[j];
    eig(4, Acl, re, im);
    int is = 0;
    for (int i = 1; i < 4; i++)
        if (hypot(re[i], im[i]) > hypot(re[is], im[is]))
            is = i;
    assert_true(fabs(im[is]) < 1e-12);       /* the slowest pole is real for this design */
    double b = d.sp_weight;
    assert_true(b > 0.0 && b < 1.0);
    assert_true(fabs((1.0 - d.K[3] * d.T / (b * d.K[1])) - re[is]) < 1e-9);
    assert_true(fabs(d.z_jump - (1.0 - b) * d.K[1] / d.K[3]) < 1e-12 * d.z_jump);

    enum { NS = 600 };                       /* 6 s of samples */
    static double yd[NS];
    double os_b = design_step(&d, b, yd, NS), os_1 = design_step(&d, 1.0, NULL, NS);
    print_message("set-point weight b = %.4f: overshoot %.2f %% (b = 1: %.2f %%)\n", b, os_b, os_1);
    assert_true(os_b < 0.5 * os_1);

    /* the controller on the full plant: a 1 cm step at t = 0.5 s from 0.3 m */
    LevPair sp[2] = {{0.0, 0.3}, {0.5, 0.31}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 2;
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    Plant pl;
    plant_init(&pl, &m.p, m.dt);
    pl.x[2] = 0.3;
    double v = pl.eq.v, worst = 0.0;
    for (int k = 0; k < 500 + 10 * NS; k++) {
        double t = k * m.dt, tr[4];
        plant_truth(&pl, tr);
        if (k >= 500 && k % 10 == 0)
            worst = fmax(worst, fabs((pl.x[2] - 0.3) / 0.01 - yd[(k - 500) / 10]));
        v = plant_step(&pl, levc_command(c, &m, t, tr, v));
    }
    levc_destroy(c);
    print_message("controller on the full plant vs design-model b-form: worst %.4f of the step\n", worst);
    assert_true(worst < 0.01);
}

/* Closed loop on the full linear plant from a wrong initial estimate:
 * the estimate converges to the truth and the height to the setpoint. */
static void run_observer_convergence(bool tach)
{
    LevModel m;
    sf_model(&m, 5);
    m.sensor.tachometer = tach;
    LevPair sp[1] = {{0.0, 0.3}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 1;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    assert_int_equal(levc_get_design(c)->kalman, tach);
    Plant pl;
    plant_init(&pl, &m.p, m.dt);
    pl.x[1] = 25.0;            /* truth: 25 rad/s fast, 4 cm high, moving */
    pl.x[2] = 0.34;
    pl.x[3] = 0.1;
    double v = pl.eq.v;
    LevSample s;
    for (int k = 0; k <= 4000; k++) {
        double t = k * m.dt, tr[4];
        plant_truth(&pl, tr);
        double u = levc_command(c, &m, t, tr, v);
        levc_report(c, &s);
        if (k == 0)            /* the first estimate is wrong */
            assert_true(fabs(s.xhat[2] - tr[2]) > 1e-3 || fabs(s.xhat[1] - tr[1]) > 1.0);
        if (k == 1500) {       /* 1.5 s: estimate converged */
            assert_true(fabs(s.xhat[1] - tr[1]) < 0.5);
            assert_true(fabs(s.xhat[2] - tr[2]) < 2e-4);
            assert_true(fabs(s.xhat[3] - tr[3]) < 2e-3);
            assert_true(fabs(s.xhat[0] - tr[0]) < 5e-3);   /* quasi-static current */
        }
        if (k == 4000) {
            assert_true(fabs(tr[2] - 0.3) < 5e-4);
            assert_true(fabs(s.xhat[1] - tr[1]) < 0.05);
        }
        v = plant_step(&pl, u);
    }
    levc_destroy(c);
}

static void test_observer_converges(void **state)
{
    (void)state;
    run_observer_convergence(false);
    run_observer_convergence(true);
}

/* ---- sensor delay: the augmented observer ------------------------------------- */

/* The error dynamics (I - La Ca) Aa of the delay-augmented observer, built
 * here: the 3 placed poles and nd poles at 0. */
static void test_delay_observer_poles(void **state)
{
    (void)state;
    LevModel m;
    sf_model(&m, 5);
    m.sensor.delay = 0.04;
    LevcDesign d;
    char err[256];
    assert_int_equal(levc_design(&m, &d, err, sizeof err), 0);
    assert_int_equal(d.nd, 4);
    enum { N = 7 };
    double Aa[N][N] = {{0}}, E[N * N], re[N], im[N];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Aa[i][j] = d.Ad[i][j];
    Aa[3][1] = 1.0;                          /* s_1+ = y */
    for (int j = 4; j < N; j++)
        Aa[j][j - 1] = 1.0;                  /* s_j+ = s_j-1 */
    for (int i = 0; i < N; i++)              /* Ca = e_7 */
        for (int j = 0; j < N; j++)
            E[i * N + j] = Aa[i][j] - d.La[i] * Aa[N - 1][j];
    double a[N * N];
    memcpy(a, E, sizeof a);
    gsl_matrix_view av = gsl_matrix_view_array(a, N, N);
    gsl_vector_complex *ev = gsl_vector_complex_alloc(N);
    gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc(N);
    assert_int_equal(gsl_eigen_nonsymm(&av.matrix, ev, w), 0);
    for (int i = 0; i < N; i++) {
        re[i] = GSL_REAL(gsl_vector_complex_get(ev, (size_t)i));
        im[i] = GSL_IMAG(gsl_vector_complex_get(ev, (size_t)i));
    }
    gsl_eigen_nonsymm_free(w);
    gsl_vector_complex_free(ev);
    int placed = 0, zeros = 0;
    for (int i = 0; i < N; i++) {
        double best = INFINITY;
        for (int j = 0; j < 3; j++)
            best = fmin(best, hypot(re[i] - d.obs_re[j], im[i] - d.obs_im[j]));
        if (best < 1e-6)
            placed++;
        else if (hypot(re[i], im[i]) < 1e-2)   /* a 4-fold root at 0 is found to ~eps^(1/4) */
            zeros++;
    }
    assert_int_equal(placed, 3);
    assert_int_equal(zeros, 4);
}

/* A 40 ms delay on the full linear plant, driven open loop (v = v_h + 0.1
 * cos(2 pi t) V, the controller's output ignored) from a wrong estimate:
 * the augmented observer's error goes to 0 while the sphere moves; the
 * 3-state observer of the same design fed the same delayed readings
 * (computed here) keeps an error of the order of the 40 ms lag. */
static void test_delay_observer_converges(void **state)
{
    (void)state;
    LevModel m;
    sf_model(&m, 5);
    m.sensor.delay = 0.04;
    LevPair sp[1] = {{0.0, 0.3}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 1;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    const LevcDesign *d = levc_get_design(c);
    assert_int_equal(d->nd, 4);
    Plant pl;
    plant_init(&pl, &m.p, m.dt);
    pl.x[1] = 10.0;                          /* truth: 10 rad/s fast, 2 cm high */
    pl.x[2] = 0.32;
    double hist[8] = {0};                    /* true heights at the last samples */
    double xn[3] = {0.0, 0.3, 0.0};          /* the naive observer, same start as levc's */
    double v = pl.eq.v, v_acc = 0.0, err_aug = 0.0, err_naive = 0.0, err0 = 0.0;
    int n_acc = 0;
    LevSample s;
    for (int k = 0; k <= 4000; k++) {
        double t = k * m.dt, tr[4];
        plant_truth(&pl, tr);
        levc_command(c, &m, t, tr, v);
        if (k % 10 == 0) {                   /* a controller sample */
            memmove(hist + 1, hist, 7 * sizeof(double));
            hist[0] = tr[2];
            double ym = k >= 40 ? hist[4] : 0.32;   /* the reading 40 ms ago (the first one held) */
            if (k > 0) {                     /* naive: predict, then correct with the delayed reading */
                double du = v_acc / n_acc - pl.eq.v, xb[3];
                for (int i = 0; i < 3; i++) {
                    xb[i] = d->Bd[i] * du;
                    for (int j = 0; j < 3; j++)
                        xb[i] += d->Ad[i][j] * xn[j];
                }
                memcpy(xn, xb, sizeof xb);
            }
            double innov = ym - xn[1];
            for (int i = 0; i < 3; i++)
                xn[i] += d->L[i][0] * innov;
            v_acc = 0.0;
            n_acc = 0;
            levc_report(c, &s);
            if (k == 0)
                err0 = fabs(s.xhat[2] - tr[2]);
            if (t >= 2.0) {
                err_aug = fmax(err_aug, fabs(s.xhat[2] - tr[2]));
                err_naive = fmax(err_naive, fabs(xn[1] - tr[2]));
            }
        }
        double u = pl.eq.v + 0.1 * cos(2.0 * M_PI * t);
        v = plant_step(&pl, u);
        v_acc += v;
        n_acc++;
    }
    levc_destroy(c);
    print_message("40 ms delay: height estimate error %.2f mm at 0, after 2 s %.4f mm augmented, "
                  "%.3f mm 3-state\n", err0 * 1e3, err_aug * 1e3, err_naive * 1e3);
    assert_true(err0 > 1e-3);
    assert_true(err_aug < 1e-5);             /* converged (the electrical pole is all that differs) */
    assert_true(err_naive > 1e-3);           /* does not converge */
}

/* ---- PID anti-windup on a stuck sphere (truth held at y = 0) ------------------ */

static double pid_stuck(LevAntiWindup aw, int samples)
{
    LevModel m;
    lev_model_default(&m);
    m.input.type = LEV_INPUT_PID;
    m.input.kp = 10.0;
    m.input.ki = 5.0;
    m.input.kd = 0.0;
    m.input.anti_windup = aw;
    m.input.tracking_time = 0.1;
    LevPair sp[1] = {{0.0, 0.5}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 1;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    double tr[4] = {0.0, 0.0, 0.0, 0.0}, u = 0.0;
    for (int k = 0; k <= samples * 10; k++)      /* T = 10 dt */
        u = levc_command(c, &m, k * m.dt, tr, 9.0);
    levc_destroy(c);
    return u;
}

static void test_pid_anti_windup(void **state)
{
    (void)state;
    LevModel m;
    lev_model_default(&m);
    double vh = lev_equilibrium(&m.p).v, e = 0.5, T = 0.01;
    /* off: u_k = v_h + kp e + ki e k T exactly */
    for (int k = 10; k <= 400; k += 130)
        assert_true(fabs(pid_stuck(LEV_AW_OFF, k) - (vh + 10.0 * e + 5.0 * e * k * T)) < 1e-9);
    /* clamp: integrates until u passes 9 V, then holds: 9 < u <= 9 + ki e T */
    double uc = pid_stuck(LEV_AW_CLAMP, 400);
    assert_true(uc > 9.0 && uc <= 9.0 + 5.0 * e * T + 1e-12);
    assert_true(fabs(pid_stuck(LEV_AW_CLAMP, 300) - uc) < 1e-12);
    /* back-calculation: I' = ki e + (9 - u)/Tt settles at u = 9 + Tt ki e */
    assert_true(fabs(pid_stuck(LEV_AW_BACK_CALC, 600) - (9.0 + 0.1 * 5.0 * e)) < 1e-9);
}

/* PID on the full linear plant, a large step (0.1 -> 0.8 m) that saturates
 * (the derivative on the measurement drives it to 0 V on the way up):
 * conditional integration overshoots less than no anti-windup. */
static double pid_overshoot(LevAntiWindup aw, double kp, double ki, double kd)
{
    LevModel m;
    lev_model_default(&m);
    m.input.type = LEV_INPUT_PID;
    m.input.kp = kp;
    m.input.ki = ki;
    m.input.kd = kd;
    m.input.d_filter = 0.005;
    m.input.anti_windup = aw;
    LevPair sp[2] = {{0.0, 0.1}, {0.5, 0.8}};
    m.input.setpoints = sp;
    m.input.n_setpoints = 2;
    m.init.y = 0.1;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    Plant pl;
    plant_init(&pl, &m.p, m.dt);
    pl.x[2] = 0.1;
    double v = pl.eq.v, peak = 0.0;
    int nsat = 0;
    for (int k = 0; k < 8000; k++) {
        double tr[4];
        plant_truth(&pl, tr);
        double u = levc_command(c, &m, k * m.dt, tr, v);
        nsat += (u > 9.0 || u < 0.0);
        v = plant_step(&pl, u);
        peak = fmax(peak, pl.x[2]);
    }
    assert_true(nsat > 50);    /* the step does saturate */
    levc_destroy(c);
    assert_true(fabs(pl.x[2] - 0.8) < 3e-3);   /* and settles */
    return (peak - 0.8) / 0.7;
}

static void test_pid_anti_windup_overshoot(void **state)
{
    (void)state;
    double off = pid_overshoot(LEV_AW_OFF, 8.96, 6.87, 3.14);
    double on = pid_overshoot(LEV_AW_CLAMP, 8.96, 6.87, 3.14);
    assert_true(on < off - 0.03);
}

/* ---- sensor ------------------------------------------------------------------- */

static void test_sensor_quantization_delay_clip(void **state)
{
    (void)state;
    LevModel m;
    lev_model_default(&m);
    m.input.type = LEV_INPUT_PID;
    m.sensor.quantization = 1e-3;
    m.sensor.delay = 0.03;
    m.sensor.range_max = 0.3;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    LevSample s;
    int checked = 0;
    for (int k = 0; k <= 600; k++) {
        double t = k * m.dt;
        double tr[4] = {0.0, 0.0, 0.1234 + 0.5 * t, 0.0};
        levc_command(c, &m, t, tr, 3.0);
        levc_report(c, &s);
        if (k % 10 == 0 && k >= 30) {
            double yd = 0.1234 + 0.5 * (t - 0.03);       /* the reading 30 ms ago */
            double want = fmin(0.3, 1e-3 * round(yd / 1e-3));
            assert_true(fabs(s.y_meas - want) < 1e-12);
            checked++;
        }
        if (k < 30)
            assert_true(fabs(s.y_meas - 0.123) < 1e-12);  /* the first reading, held */
    }
    assert_int_equal(checked, 58);
    levc_destroy(c);
}

static void noise_run(uint64_t seed, double *out, int n)
{
    LevModel m;
    lev_model_default(&m);
    m.input.type = LEV_INPUT_PID;
    m.seed = seed;
    m.sensor.noise_std = 2e-3;
    m.sensor.period = 0.002;
    m.dt = 0.01;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    LevSample s;
    double tr[4] = {0.0, 0.0, 0.5, 0.0};
    for (int k = 0; k < n; k++) {
        levc_command(c, &m, k * m.dt, tr, 3.0);
        levc_report(c, &s);
        out[k] = s.y_meas - 0.5;
    }
    levc_destroy(c);
}

static void test_sensor_noise(void **state)
{
    (void)state;
    enum { N = 4000 };
    static double a[N], b[N], c[N];
    noise_run(7, a, N);
    noise_run(7, b, N);
    noise_run(8, c, N);
    assert_memory_equal(a, b, sizeof a);
    assert_true(memcmp(a, c, sizeof a) != 0);
    double mean = 0.0, var = 0.0;
    for (int i = 0; i < N; i++)
        mean += a[i] / N;
    for (int i = 0; i < N; i++)
        var += (a[i] - mean) * (a[i] - mean) / (N - 1);
    assert_true(fabs(mean) < 4.0 * 2e-3 / sqrt(N));
    assert_true(fabs(sqrt(var) - 2e-3) < 0.06 * 2e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_metrics_first_order),
        cmocka_unit_test(test_metrics_second_order),
        cmocka_unit_test(test_metrics_refuses_degenerate),
        cmocka_unit_test(test_stream_matches_array),
        cmocka_unit_test(test_metrics_schedule),
        cmocka_unit_test(test_setpoint_schedule),
        cmocka_unit_test(test_zoh_closed_form),
        cmocka_unit_test(test_lqr_satisfies_dare),
        cmocka_unit_test(test_design_errors),
        cmocka_unit_test(test_setpoints_outside_travel),
        cmocka_unit_test(test_setpoint_weight),
        cmocka_unit_test(test_observer_poles_placed),
        cmocka_unit_test(test_observer_converges),
        cmocka_unit_test(test_delay_observer_poles),
        cmocka_unit_test(test_delay_observer_converges),
        cmocka_unit_test(test_pid_anti_windup),
        cmocka_unit_test(test_pid_anti_windup_overshoot),
        cmocka_unit_test(test_sensor_quantization_delay_clip),
        cmocka_unit_test(test_sensor_noise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
