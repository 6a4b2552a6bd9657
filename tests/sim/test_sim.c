/* The 3D simulation against physics: hover, free fall and landing, accuracy
 * against GSL odeiv2 on the 1-D equations, the cap at 9 V, saturation, the wall
 * under a lateral disturbance, determinism, stability at every dt. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/model.h"
#include "levitator/sim.h"
#include "run/run_events.h"
#include "sim_run.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void hover_model(LevModel *m, double y0)
{
    lev_model_default(m);
    LevEquilibrium e = lev_equilibrium(&m->p);
    m->init.y = y0;
    m->init.omega = e.omega;
    m->init.i_a = e.i_a;
    m->input.type = LEV_INPUT_CONSTANT;
    m->input.volts = e.v;
}

/* ---- hover -------------------------------------------------------------- */
static void hover_stays_put(void **st)
{
    (void)st;
    LevModel m;
    hover_model(&m, 0.45);
    m.duration = 10.0;
    HoverCtx h = {0.45, 0, 0};
    run(&m, hover_fn, &h);
    assert_true(h.worst < 1e-6);
    assert_int_equal(h.contacts, 0);
}

/* ---- free fall and landing ----------------------------------------------- */
typedef struct { double v_at_08, y_end, vy_end, min_y_late; unsigned c_end; } FallCtx;
static void fall_fn(const LevSample *s, void *c)
{
    FallCtx *f = c;
    if (fabs(s->t - 0.8) < 1e-9)
        f->v_at_08 = s->vy;
    if (s->t > 2.5)
        f->min_y_late = fmin(f->min_y_late, s->y);
    f->y_end = s->y;
    f->vy_end = s->vy;
    f->c_end = s->contacts;
}
static void free_fall_terminal_speed_and_landing(void **st)
{
    (void)st;
    LevModel m;
    lev_model_default(&m);
    m.init.y = 0.9;
    m.input.volts = 0.0;
    m.duration = 3.0;
    FallCtx f = {0, 0, 0, 1, 0};
    run(&m, fall_fn, &f);
    double vt = sqrt(m.p.g * m.p.m / m.p.B); /* 0.93466 m/s */
    assert_true(fabs(vt - 0.93466) < 1e-5);
    /* at t = 0.8 s still airborne (about 0.2 m up), tanh(g t / vt) = 1 - 1e-7 */
    assert_true(fabs(-f.v_at_08 - vt) / vt < 1e-3);
    /* rests on the grille: penetration under 0.1 mm, at rest, touching */
    assert_true(f.min_y_late > -1e-4);
    assert_true(fabs(f.y_end) < 1e-4);
    assert_true(fabs(f.vy_end) < 1e-3);
    assert_true(f.c_end & LEV_CONTACT_GRILLE);
}

/* ---- accuracy against GSL odeiv2 ----------------------------------------- */
typedef struct { const LevParams *p; double v; } RefParams;
static int ref_rhs(double t, const double x[4], double dx[4], void *params)
{
    (void)t;
    const RefParams *rp = params;
    const LevParams *p = rp->p;
    dx[0] = (rp->v - p->R * x[0] - p->k * x[1]) / p->L;         /* eq. 18 */
    dx[1] = (p->k * x[0] - p->b * x[1]) / p->J;
    dx[2] = x[3];
    dx[3] = (p->C * x[1] * x[1] - p->B * fabs(x[3]) * x[3]) / p->m - p->g;
    return GSL_SUCCESS;
}

typedef struct {
    RefFollow ref;
    RefParams rp;
    double x[4];
} AccCtx;
static void acc_fn(const LevSample *s, void *c)
{
    AccCtx *a = c;
    ref_follow(&a->ref, s);
    a->rp.v = s->v; /* the voltage held over the next step */
}
static void pulse_model(LevModel *m, double dt)
{
    hover_model(m, 0.3);
    LevEquilibrium e = lev_equilibrium(&m->p);
    m->dt = dt;
    m->duration = 4.0;
    m->input.type = LEV_INPUT_PULSE;
    m->input.base = e.v;
    m->input.level = e.v + 0.15;
    m->input.start = 0.5;
    m->input.width = 0.5;
}
static double max_error(double dt, double *y_min, double *y_max)
{
    LevModel m;
    pulse_model(&m, dt);
    AccCtx a;
    memset(&a, 0, sizeof a);
    a.rp.p = &m.p;
    gsl_odeiv2_system sys = {ref_rhs, NULL, 4, &a.rp};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-7, 1e-12, 1e-10);
    a.x[0] = m.init.i_a;
    a.x[1] = m.init.omega;
    a.x[2] = m.init.y;
    a.x[3] = m.init.vy;
    ref_follow_init(&a.ref, d, a.x, 2);
    run(&m, acc_fn, &a);
    gsl_odeiv2_driver_free(d);
    assert_int_equal(a.ref.contacts, 0); /* a pure 1-D run: no wall touched */
    if (y_min) *y_min = a.ref.y_min;
    if (y_max) *y_max = a.ref.y_max;
    return a.ref.worst;
}
static void accuracy_against_odeiv2(void **st)
{
    (void)st;
    double lo, hi;
    double e1 = max_error(1e-3, &lo, &hi);
    double e2 = max_error(5e-4, NULL, NULL);
    fprintf(stderr, "accuracy: y in [%.4f, %.4f] m; max |dy| = %.3g m at dt = 1 ms, %.3g m at "
                    "0.5 ms (ratio %.2f)\n", lo, hi, e1, e2, e1 / e2);
    assert_true(hi - lo > 0.1);   /* the pulse moves the sphere by more than 10 cm */
    assert_true(e1 <= 2e-4);
    assert_true(e1 / e2 >= 1.8);
}
static void stable_and_convergent_at_every_dt(void **st)
{
    (void)st;
    const double dts[] = {1e-2, 3e-3, 1e-3, 1e-4, 1e-5};
    double prev = INFINITY;
    for (int k = 0; k < 5; k++) {
        double e = max_error(dts[k], NULL, NULL);
        fprintf(stderr, "dt = %g s: max |dy| = %.3g m\n", dts[k], e);
        assert_true(e < 0.01);     /* 1 cm even at 10 ms */
        assert_true(e < prev);
        prev = e;
    }
    assert_true(prev < 1e-6);
}

/* ---- cap and saturation --------------------------------------------------- */
typedef struct { double y_max, v_max; unsigned c_end; double y_end; } CapCtx;
static void cap_fn(const LevSample *s, void *c)
{
    CapCtx *k = c;
    k->y_max = fmax(k->y_max, s->y);
    k->v_max = fmax(k->v_max, s->v);
    k->c_end = s->contacts;
    k->y_end = s->y;
    assert_true(s->v <= 9.0);
    assert_true(s->v_cmd == 12.0);
    assert_true(s->sat_voltage);
}
static void cap_pins_sphere_and_voltage_saturates(void **st)
{
    (void)st;
    LevModel m;
    lev_model_default(&m);
    m.input.volts = 12.0;
    m.duration = 5.0;
    CapCtx c = {-1, 0, 0, 0};
    run(&m, cap_fn, &c);
    double top = m.p.tube_length - 2 * m.p.radius;
    assert_true(c.y_max <= top + 1e-4);
    assert_true(c.v_max == 9.0);
    assert_true(c.c_end & LEV_CONTACT_CAP);
    assert_true(fabs(c.y_end - top) < 1e-4);
}

/* ---- wall under disturbance ------------------------------------------------ */
typedef struct { double r_max; long wall_steps; } WallCtx;
static void wall_fn(const LevSample *s, void *c)
{
    WallCtx *w = c;
    w->r_max = fmax(w->r_max, s->radial);
    if (s->contacts & LEV_CONTACT_WALL)
        w->wall_steps++;
}
static void wall_contains_sphere(void **st)
{
    (void)st;
    LevModel m;
    hover_model(&m, 0.5);
    m.duration = 60.0;
    m.dist_force_std = 0.01;   /* N: half the weight, per axis */
    m.dist_interval = 0.05;
    WallCtx w = {0, 0};
    run(&m, wall_fn, &w);
    assert_true(w.r_max <= m.p.tube_radius - m.p.radius + 1e-4);
    assert_true(w.r_max > m.p.tube_radius - m.p.radius - 1e-4); /* it got there */
    assert_true(w.wall_steps > 100);
}

/* ---- determinism ----------------------------------------------------------- */
typedef struct { double *buf; long n, cap; } RecCtx;
static void rec_fn(const LevSample *s, void *c)
{
    RecCtx *r = c;
    if (r->n + 4 > r->cap) return;
    r->buf[r->n++] = s->y;
    r->buf[r->n++] = s->pos[0];
    r->buf[r->n++] = s->pos[2];
    r->buf[r->n++] = s->omega;
}
static void same_seed_same_bits(void **st)
{
    (void)st;
    LevModel m;
    hover_model(&m, 0.5);
    m.duration = 5.0;
    m.dist_force_std = 0.01;
    RecCtx a = {calloc(30000, sizeof(double)), 0, 30000};
    RecCtx b = {calloc(30000, sizeof(double)), 0, 30000};
    run(&m, rec_fn, &a);
    run(&m, rec_fn, &b);
    assert_int_equal(a.n, b.n);
    assert_memory_equal(a.buf, b.buf, (size_t)a.n * sizeof(double));
    m.seed = 2;   /* and another seed gives another run */
    RecCtx c = {calloc(30000, sizeof(double)), 0, 30000};
    run(&m, rec_fn, &c);
    assert_true(memcmp(a.buf, c.buf, (size_t)a.n * sizeof(double)) != 0);
    free(a.buf); free(b.buf); free(c.buf);
}


/* ---- at rest against a wall: no chatter, at any dt ------------------------------ */
typedef struct { double t_from, vy_max, y_min, y_max; unsigned need; long missing; } RestCtx;
static void rest_fn(const LevSample *s, void *c)
{
    RestCtx *r = c;
    if (s->t < r->t_from)
        return;
    r->vy_max = fmax(r->vy_max, fabs(s->vy));
    r->y_min = fmin(r->y_min, s->y);
    r->y_max = fmax(r->y_max, s->y);
    if (!(s->contacts & r->need))
        r->missing++;
}
static void rest_without_chatter(void **st)
{
    (void)st;
    const double dts[] = {1e-3, 1e-2};
    for (int k = 0; k < 2; k++) {
        LevModel m;
        lev_model_default(&m);   /* pinned under the cap at 9 V */
        m.dt = dts[k];
        m.input.volts = 9.0;
        m.duration = 5.0;
        RestCtx r = {4.0, 0, 1e9, -1e9, LEV_CONTACT_CAP, 0};
        run(&m, rest_fn, &r);
        double top = m.p.tube_length - 2 * m.p.radius;
        fprintf(stderr, "cap, dt = %g: |vy| <= %.3g m/s, y - top in [%.3g, %.3g] m\n", dts[k],
                r.vy_max, r.y_min - top, r.y_max - top);
        assert_true(r.vy_max < 1e-6);
        assert_true(r.y_max <= top + 1e-4 && r.y_min >= top - 1e-4);
        assert_int_equal(r.missing, 0);
        lev_model_default(&m);   /* resting on the grille after a fall */
        m.dt = dts[k];
        m.init.y = 0.9;
        m.duration = 4.0;
        RestCtx g = {3.0, 0, 1e9, -1e9, LEV_CONTACT_GRILLE, 0};
        run(&m, rest_fn, &g);
        assert_true(g.vy_max < 1e-6);
        assert_true(fabs(g.y_max) < 1e-4 && fabs(g.y_min) < 1e-4);
        assert_int_equal(g.missing, 0);
    }
}

/* ---- restitution: rebound / impact speed = e, at any dt ------------------------- */
typedef struct { double v_in, v_out; int phase; } BounceCtx;
static void bounce_fn(const LevSample *s, void *c)
{
    BounceCtx *b = c;
    if (b->phase == 0) {                 /* falling: fastest approach */
        b->v_in = fmin(b->v_in, s->vy);
        if (s->contacts & LEV_CONTACT_GRILLE)
            b->phase = 1;
    } else if (b->phase == 1) {          /* rebounding: fastest departure */
        if (s->vy > b->v_out)
            b->v_out = s->vy;
        else if (b->v_out > 0 && s->vy < b->v_out)
            b->phase = 2;
    }
}
static void restitution_at_every_dt(void **st)
{
    (void)st;
    const double dts[] = {1e-5, 1e-3, 1e-2};
    const double es[] = {0.8, 0.3};
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 2; j++) {
            LevModel m;
            lev_model_default(&m);
            m.dt = dts[k];
            m.init.y = 0.3;
            m.p.restitution = es[j];
            m.duration = 1.0;
            BounceCtx b = {0, 0, 0};
            run(&m, bounce_fn, &b);
            /* the sample after the bounce step has already felt a step of gravity
             * and drag: allow for it */
            double ratio = b.v_out / -b.v_in, slack = 0.002 + dts[k] * 9.81 / 0.9;
            fprintf(stderr, "restitution %.1f, dt = %g: rebound / impact = %.5f\n", es[j], dts[k],
                    ratio);
            assert_true(b.phase == 2);
            assert_true(fabs(ratio - es[j]) <= slack * es[j] + 1e-3);
        }
}

/* ---- round the curved wall: frictionless sliding loses speed to the drag only ------- */
typedef struct { double speed_end, r_min, r_max; } OrbitCtx;
static void orbit_fn(const LevSample *s, void *c)
{
    OrbitCtx *o = c;
    o->speed_end = hypot(s->vel[0], s->vel[2]);
    if (s->t > 0.1) {
        o->r_min = fmin(o->r_min, s->radial);
        o->r_max = fmax(o->r_max, s->radial);
    }
}
static void wall_orbit_keeps_speed(void **st)
{
    (void)st;
    const double dts[] = {1e-4, 1e-3, 1e-2};
    for (int k = 0; k < 3; k++) {
        LevModel m;
        hover_model(&m, 0.5);
        m.dt = dts[k];
        m.duration = 2.0;
        m.p.friction = 0.0;
        double lim = m.p.tube_radius - m.p.radius;
        m.init.x = lim;
        m.init.vz = 0.3;          /* m/s along the wall: 0.3 / 3.5 mm = 86 rad/s */
        OrbitCtx o = {0, 1e9, -1e9};
        run(&m, orbit_fn, &o);
        /* the wall's normal force does no work: only the drag acts along the path,
         * dv/dt = -(B/m) v^2, so v(t) = v0 / (1 + (B/m) v0 t) */
        double expect = 0.3 / (1.0 + m.p.B / m.p.m * 0.3 * m.duration);
        fprintf(stderr, "orbit, dt = %g: speed %.5f m/s after 2 s (drag alone: %.5f), radial in "
                        "[%.4f, %.4f] mm\n", dts[k], o.speed_end, expect, o.r_min * 1e3,
                o.r_max * 1e3);
        /* at 10 ms a step turns the sphere by up to 0.86 rad (7 steps a turn):
         * allow 3 % and 0.2 mm off the wall there, 1 % and 0.1 mm otherwise */
        bool coarse = dts[k] > 5e-3;
        assert_true(fabs(o.speed_end - expect) < (coarse ? 0.03 : 0.01) * expect);
        assert_true(o.r_min > lim - (coarse ? 2e-4 : 1e-4) && o.r_max <= lim + 1e-9);
    }
}

/* ---- wall contact at the largest dt: the contact holds within 0.1 mm ------------------ */
typedef struct { double depth_max, rho_x_max; long wall_steps; } WallDtCtx;
static void wall_dt_fn(const LevSample *s, void *c)
{
    WallDtCtx *w = c;
    w->depth_max = fmax(w->depth_max, s->depth[1]);
    if (s->contacts & LEV_CONTACT_WALL)
        w->wall_steps++;
}
static void wall_holds_at_large_dt(void **st)
{
    (void)st;
    LevModel m;
    hover_model(&m, 0.5);
    m.dt = 1e-2;
    m.duration = 60.0;
    m.dist_force_std = 0.01;
    m.dist_interval = 0.05;
    WallDtCtx w = {0, 0, 0};
    run(&m, wall_dt_fn, &w);
    fprintf(stderr, "wall, dt = 10 ms: peak penetration %.3g mm, %ld steps at the wall\n",
            w.depth_max * 1e3, w.wall_steps);
    assert_true(w.depth_max < 1e-4);
    assert_true(w.wall_steps > 100);
}

/* ---- seeds: each 64-bit seed its own disturbance ------------------------------------ */
static void every_seed_its_own_run(void **st)
{
    (void)st;
    const uint64_t pairs[][2] = {{0, 4357}, {1, 4294967297ull}, {0, 1}};
    for (int k = 0; k < 3; k++) {
        LevModel m;
        hover_model(&m, 0.5);
        m.duration = 1.0;
        m.dist_force_std = 0.01;
        RecCtx a = {calloc(8100, sizeof(double)), 0, 8100};
        RecCtx b = {calloc(8100, sizeof(double)), 0, 8100};
        m.seed = pairs[k][0];
        run(&m, rec_fn, &a);
        m.seed = pairs[k][1];
        run(&m, rec_fn, &b);
        assert_true(memcmp(a.buf, b.buf, (size_t)a.n * sizeof(double)) != 0);
        free(a.buf);
        free(b.buf);
    }
}

/* ---- time in contact counts the steps, not the samples -------------------------------- */
static void time_in_contact_counts_steps(void **st)
{
    (void)st;
    LevModel m;
    lev_model_default(&m);
    m.dt = 0.01;
    LevEventLog e;
    char err[256];
    assert_int_equal(lev_events_create(&e, &m, NULL, err, sizeof err), 0);
    LevSample s;
    memset(&s, 0, sizeof s);
    s.contacts = LEV_CONTACT_GRILLE;
    for (int k = 0; k <= 100; k++) {   /* t = 0 .. 1 s, touching throughout */
        s.t = k * 0.01;
        lev_events_observe(&e, &s);
    }
    assert_int_equal(lev_events_finish(&e, err, sizeof err), 0);
    assert_true(fabs(e.time_in[LEV_EV_GRILLE] - 1.0) < 1e-12);
    assert_int_equal(e.count[LEV_EV_GRILLE], 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hover_stays_put),
        cmocka_unit_test(free_fall_terminal_speed_and_landing),
        cmocka_unit_test(accuracy_against_odeiv2),
        cmocka_unit_test(stable_and_convergent_at_every_dt),
        cmocka_unit_test(cap_pins_sphere_and_voltage_saturates),
        cmocka_unit_test(wall_contains_sphere),
        cmocka_unit_test(same_seed_same_bits),
        cmocka_unit_test(rest_without_chatter),
        cmocka_unit_test(restitution_at_every_dt),
        cmocka_unit_test(wall_orbit_keeps_speed),
        cmocka_unit_test(wall_holds_at_large_dt),
        cmocka_unit_test(every_seed_its_own_run),
        cmocka_unit_test(time_in_contact_counts_steps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
