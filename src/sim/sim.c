/* The levitator in ODE: one dynamic sphere in a tube (grille, wall, cap), the
 * DC motor advanced exactly, fan thrust and drag applied as forces each step.
 *
 * Time stepping (each step of h = dt; docs/design.md, "Time stepping"):
 *   1. the voltage for [t, t + h) was fixed at the end of the previous step
 *      (input at t, saturated to [0, v_max], current limit) -- s->dyn.v;
 *   2. the motor is advanced exactly: omega at t, t + h/2 and t + h;
 *   3. forces on the body: the air law of fan.model at the mid-step
 *      velocity (implicit midpoint, closed form; src/core/core_air.h:
 *      paper thrust C omega^2 averaged over the step (Simpson) and drag
 *      -B |v| v; gap_flow k_L s |s|; airspeed B z |z|), the lateral
 *      disturbance; gravity is the world's. Contacts are not in the
 *      midpoint: at rest against a wall the drag vanishes anyway; on an
 *      impact step it is that of free flight, an error of one step's drag
 *      in the bounce speed (h B v^2 / m, 0.01 m/s at 0.93 m/s and
 *      dt = 1 ms), which vanishes with dt;
 *   4. collisions (grille, wall, cap) -> contact joints; dWorldStep; joints emptied;
 *   5. the voltage for the next step is computed at t + h.
 *
 * Why the reported position is X - h/2 V: dWorldStep is symplectic Euler,
 *   V' = V + h a,  X' = X + h V'.
 * With x := X - (h/2) V it follows x' = x + h (V + V') / 2, the trapezoidal rule,
 * so (x, V) is second-order accurate when a is the step's average acceleration
 * (step 3). ODE's X runs half a step ahead along the velocity; it is what the
 * contacts see (the offset h/2 |V| vanishes at rest and as dt -> 0). */
#include "levitator/sim.h"

#include "core/core_air.h"
#include "core/core_gsl.h"
#include "core/core_input.h"
#include "core/core_motor.h"
#include "sim/sim_tube.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <ode/ode.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { WALL_GRILLE = 0, WALL_TUBE = 1, WALL_CAP = 2, N_WALLS = 3 };

/* Contact softness (measured: resting penetration ~1e-4 mm for a 2 g sphere;
 * docs/design.md, "Platform facts"). */
#define CONTACT_SOFT_ERP  0.5
#define CONTACT_SOFT_CFM  1e-4
/* Impacts (a speculative arrival, a bounce) use a hard contact, so that the
 * restitution does not depend on the contact softness and thus on dt. */
#define CONTACT_HARD_CFM  1e-10
#define BOUNCE_MIN_SPEED  0.02  /* m/s, below this an impact does not bounce */

/* What changes while a run goes on, beside ODE's body, the generator's state
 * and the controller's: saved and restored as it is (lev_state_save/load, one
 * memcpy each way).  Eight-byte fields first, then the counters and flags. */
typedef struct SimDyn {
    /* time */
    long   n;              /* full steps taken; t = n * dt + t_short */
    double t_short;        /* s, time of the shortened steps (lev_step_h); 0 without */
    double f_ext;          /* N, external vertical force (lev_sim_set_force), held */
    double h_last;         /* s, the last step's h (dt, or a shortened one) */
    /* motor [i_a, omega] at t and the voltage held over [t, t + dt) */
    double x[2];
    double v, v_cmd;       /* V */
    double fan_angle;      /* rad */
    /* contacts: the last step's, and what carries into the next */
    double depth[N_WALLS];            /* m, penetration at the step's start */
    double approach[N_WALLS];         /* m/s, approach speed of the contact */
    double arrival[N_WALLS];          /* m/s, approach speed if the contact acts */
    double pending[N_WALLS];          /* m/s, arrival speed to bounce back from next step */
    double bounce_min[N_WALLS];       /* m/s, slowest arrival that bounces (see add_contact) */
    double normal[N_WALLS][3];
    double force[N_WALLS];            /* N, normal force of the contact joint in the last step */
    /* disturbance */
    double f_dist[2];      /* N, (x, z) */
    double next_redraw;    /* s */
    double quat_prev[4];   /* the body's quaternion before the last step (lev_state_load) */
    unsigned contact_bits;            /* LEV_CONTACT_* that acted in the last step */
    unsigned joined;                  /* walls with a contact joint this step */
    bool   sat_voltage, sat_current;
    bool   speculative[N_WALLS];
} SimDyn;

struct LevState {
    SimDyn dyn;            /* calloc'd and only ever set field by field or by memcpy
                            * from a saved one: its padding stays zero, so equal
                            * states save equal bytes */
    double dt;             /* s, copy of the model's */
    LevMotorZoh zoh;       /* the motor discretised at dt */
    LevMotorZoh zoh_short; /* the motor over the last shortened step's h (0: none yet) */
    /* ODE */
    dWorldID world;
    dThreadingImplementationID threading;   /* the world's own (see ode_acquire) */
    dBodyID  body;
    dGeomID  sphere, walls[N_WALLS];
    dJointGroupID contacts;
    dJointFeedback feedback[N_WALLS];       /* the contact joints' forces, this step */
    gsl_rng *rng;          /* the disturbance's generator */
    /* closed loop: the controller (ctx owned by the state), else ctrl.command == NULL */
    LevSimController ctrl;
    LevSimControllerState ctrl_state;   /* how to save ctrl.ctx (lev_state_save) */
};

/* The reported centre (m) and height y (m): ODE's position taken half a step
 * back along the velocity (see the header comment). Rolling round the curved
 * wall, that back-extrapolation along the tangent would leave the circle by
 * (h v_t / 2)^2 / (2 rho), a second-order amount: the horizontal position is
 * put back within the wall's reach. */
static double reported_centre(const LevModel *m, const LevState *s, double c[3])
{
    const dReal *X = dBodyGetPosition(s->body);
    const dReal *V = dBodyGetLinearVel(s->body);
    for (int k = 0; k < 3; k++)
        c[k] = X[k] - 0.5 * m->dt * V[k];
    const double lim = m->p.tube_radius - m->p.radius;
    double rho = hypot(c[0], c[2]);
    if (rho > lim) {
        c[0] *= lim / rho;
        c[2] *= lim / rho;
    }
    return c[1] - m->p.radius;
}

/* A: the armature current of a DC motor; a PT2 or lag motor has none and
 * reports 0 (the first state is w', or unused; docs/design.md, "The model"). */
static double sample_i_a(const LevModel *m, const LevState *s)
{
    return m->p.motor_model == LEV_MOTOR_DC ? s->dyn.x[0] : 0.0;
}

/* ODE is initialised while a state lives, reference-counted (no
 * atexit(dCloseODE)): a shared object holding this code (the FMU, src/fmu)
 * can be unloaded without shutting ODE down for the process, and ODE counts
 * its own dInitODE2/dCloseODE pairs, so each copy of this code pairs its own.
 * At each first state (0 -> 1): dInitODE2, the tube's geom class registered
 * anew (a dCloseODE since may have cleared ODE's user classes) and the
 * collider table filled (on first use it is not thread-safe), all under the
 * lock.  Each thread that creates or steps a world also asks for ODE's
 * per-thread data once per initialisation (dAllocateODEDataForThread; a no-op
 * where ODE keeps none).  With a threading implementation of their own per
 * world (lev_sim_create), worlds in different threads share nothing: ODE's
 * default one is a single global job list, and two threads stepping through
 * it abort. */
static pthread_mutex_t ode_lock = PTHREAD_MUTEX_INITIALIZER;
static long ode_users;
static _Atomic unsigned ode_generation;   /* counts the initialisations (0 -> 1) */

static void ode_thread_data(void)
{
    static _Thread_local unsigned thread_generation = 0;
    unsigned g = atomic_load(&ode_generation);
    if (thread_generation != g) {
        dAllocateODEDataForThread(dAllocateMaskAll);
        thread_generation = g;
    }
}

static void ode_acquire(void)
{
    pthread_mutex_lock(&ode_lock);
    if (ode_users++ == 0) {
        dInitODE2(0);
        ode_generation++;
        lev_tube_class_forget();   /* ODE may have been closed since: register it anew */
        dGeomID a = dCreateSphere(0, 1.0), b = lev_tube_wall_create(2.0);
        dContactGeom cg;
        dCollide(a, b, 1, &cg, (int)sizeof cg);
        dGeomDestroy(a);
        dGeomDestroy(b);
    }
    pthread_mutex_unlock(&ode_lock);
    ode_thread_data();
}

static void ode_release(void)
{
    pthread_mutex_lock(&ode_lock);
    if (--ode_users == 0)
        dCloseODE();
    pthread_mutex_unlock(&ode_lock);
}

/* s, the state's time: n full steps and the shortened ones */
static double sim_time(const LevState *s) { return (double)s->dyn.n * s->dt + s->dyn.t_short; }

/* Fix the voltage for the step that starts now (docs/design.md, "Time
 * stepping", first item).  Returns 0, or LEV_STEP_CONTROLLER_FAILED. */
static int choose_voltage(const LevModel *m, LevState *s, char *err, size_t err_size)
{
    double t = sim_time(s);
    if (s->ctrl.command) {
        /* the controller sees the true state (its sensor model adds the rest)
         * and the voltage applied over the step that just ended */
        double c[3];
        double y = reported_centre(m, s, c);
        double truth[4] = {sample_i_a(m, s), s->dyn.x[1], y, dBodyGetLinearVel(s->body)[1]};
        if (s->ctrl.command(s->ctrl.ctx, m, t, truth, s->dyn.v, &s->dyn.v_cmd, err, err_size) != 0)
            return LEV_STEP_CONTROLLER_FAILED;
    } else {
        /* Evaluate breakpoints a hair after t so that n*dt rounding never delays a
         * step that is due at this very time (signals are right-continuous). */
        s->dyn.v_cmd = lev_input_open_loop(&m->input, t + 1e-6 * m->dt);
    }
    s->dyn.v = lev_motor_drive(&s->zoh, &m->p, s->dyn.x, s->dyn.v_cmd, &s->dyn.sat_voltage, &s->dyn.sat_current);
    return 0;
}

static void controller_destroy(LevSimController *c)
{
    if (c->destroy)
        c->destroy(c->ctx);
    memset(c, 0, sizeof *c);
}

LevState *lev_sim_create(const LevModel *m, const LevSimController *ctrl, char *err,
                         size_t err_size)
{
    LevSimController c = ctrl ? *ctrl : (LevSimController){0};
    lev_gsl_quiet();   /* the motor's matrix exponential reports, never aborts */
    LevState *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, err_size, "sim: out of memory");
        controller_destroy(&c);
        return NULL;
    }
    s->ctrl = c;
    if (lev_motor_zoh(&m->p, m->dt, &s->zoh) != 0) {
        snprintf(err, err_size,
                 "%s: motor: these parameters cannot be advanced exactly at dt = %g s "
                 "(the discrete motor misses its DC gain k / (R b + k^2); electrical time "
                 "constant L/R = %g s, mechanical J/b = %g s): check motor.inductance, "
                 "motor.k, motor.inertia", m->source, m->dt, m->p.L / m->p.R, m->p.J / m->p.b);
        controller_destroy(&s->ctrl);
        free(s);
        return NULL;
    }
    ode_acquire();
    const LevParams *p = &m->p;
    s->world = dWorldCreate();
    s->threading = dThreadingAllocateSelfThreadedImplementation();
    if (s->threading)
        dWorldSetStepThreadingImplementation(
            s->world, dThreadingImplementationGetFunctions(s->threading), s->threading);
    dWorldSetGravity(s->world, 0.0, -p->g, 0.0);
    s->body = dBodyCreate(s->world);
    dMass mass;
    dMassSetSphereTotal(&mass, p->m, p->radius);
    dBodySetMass(s->body, &mass);
    s->sphere = dCreateSphere(0, p->radius);
    dGeomSetBody(s->sphere, s->body);
    s->walls[WALL_GRILLE] = dCreatePlane(0, 0.0, 1.0, 0.0, 0.0);             /* y >= 0 */
    s->walls[WALL_TUBE] = lev_tube_wall_create(p->tube_radius);
    s->walls[WALL_CAP] = dCreatePlane(0, 0.0, -1.0, 0.0, -p->tube_length);   /* y <= L */
    s->contacts = dJointGroupCreate(0);

    /* initial state: reported centre x0 -> ODE's X0 = x0 + h/2 V0 */
    double h = m->dt;
    double vel[3] = {m->init.vx, m->init.vy, m->init.vz};
    double X0[3] = {m->init.x + 0.5 * h * vel[0], m->init.y + p->radius + 0.5 * h * vel[1],
                    m->init.z + 0.5 * h * vel[2]};
    /* ...but never inside a wall: a start at a wall moving into it starts on it */
    X0[1] = fmin(fmax(X0[1], p->radius), p->tube_length - p->radius);
    double rho0 = hypot(X0[0], X0[2]), lim = p->tube_radius - p->radius;
    if (rho0 > lim) {
        X0[0] *= lim / rho0;
        X0[2] *= lim / rho0;
    }
    dBodySetPosition(s->body, X0[0], X0[1], X0[2]);
    dBodySetLinearVel(s->body, vel[0], vel[1], vel[2]);
    lev_initial_motor(m, s->dyn.x);   /* dc [i_a, w], pt2 [w', w], lag [0, a] */

    /* contacts at t = 0: the walls the sphere starts touching (within 1 nm) */
    dGeomSphereSetRadius(s->sphere, p->radius + 1e-9);
    for (int k = 0; k < N_WALLS; k++) {
        dContactGeom cg;
        if (dCollide(s->sphere, s->walls[k], 1, &cg, (int)sizeof cg) == 1)
            s->dyn.contact_bits |= 1u << k;
    }
    dGeomSphereSetRadius(s->sphere, p->radius);
    s->dt = m->dt;
    s->dyn.h_last = m->dt;
    s->rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!s->rng) {   /* GSL's handler is off: NULL, not abort() */
        snprintf(err, err_size, "sim: out of memory");
        lev_state_destroy(s);
        return NULL;
    }
    gsl_rng_set(s->rng, lev_seed32(m->seed, 0));
    s->dyn.next_redraw = 0.0;
    if (choose_voltage(m, s, err, err_size) != 0) {
        lev_state_destroy(s);
        return NULL;
    }
    return s;
}

void lev_state_destroy(LevState *s)
{
    if (!s)
        return;
    if (s->world) {
        dJointGroupDestroy(s->contacts);
        for (int k = 0; k < N_WALLS; k++)
            dGeomDestroy(s->walls[k]);
        dGeomDestroy(s->sphere);
        if (s->threading)
            dWorldSetStepThreadingImplementation(s->world, NULL, NULL);
        dWorldDestroy(s->world); /* destroys the body */
        if (s->threading)
            dThreadingFreeImplementation(s->threading);
        ode_release();
    }
    if (s->rng)
        gsl_rng_free(s->rng);
    controller_destroy(&s->ctrl);
    free(s);
}


/* Redraw the lateral disturbance every `interval` seconds (N, per axis). */
static void update_disturbance(const LevModel *m, LevState *s, double t)
{
    if (m->dist_force_std <= 0.0)
        return;
    if (t + 1e-6 * m->dt >= s->dyn.next_redraw) {
        s->dyn.f_dist[0] = gsl_ran_gaussian_ziggurat(s->rng, m->dist_force_std);
        s->dyn.f_dist[1] = gsl_ran_gaussian_ziggurat(s->rng, m->dist_force_std);
        s->dyn.next_redraw += m->dist_interval;
    }
}

/* Contacts are speculative (Catto's "speculative contacts"): the sphere's
 * collision geom is inflated by a margin that covers this step's travel, so a
 * wall is seen before it is reached. For a wall at gap d > 0 the contact only
 * forbids approaching faster than d / h (dContactMotionN = -d / h): the sphere
 * arrives exactly at the wall instead of sinking up to |v| h into it. The true
 * approach speed of such an arrival is kept and used as the bounce target of
 * the next step (restitution), since ODE's own bounce sees only the limited
 * speed. */
static void add_contact(const LevModel *m, LevState *s, int wall, const dContactGeom *cg,
                        double margin, const double a_free[3])
{
    const double h = m->dt;
    const dReal *X = dBodyGetPosition(s->body);
    const dReal *V = dBodyGetLinearVel(s->body);
    const dReal *n = cg->normal;   /* the way the sphere moves to separate (o1 = sphere) */
    double gap = margin - cg->depth; /* m, > 0: not touching yet */
    double vn = V[0] * n[0] + V[1] * n[1] + V[2] * n[2];
    double w0 = -vn;                                                    /* m/s toward the wall */
    double a_in = -(a_free[0] * n[0] + a_free[1] * n[1] + a_free[2] * n[2]); /* m/s^2 toward it */
    /* A bounce slower than 2 h |a| would be over within about four steps (its
     * flight lasts 2 u / a): the step cannot resolve it, so such an arrival is
     * inelastic. This also keeps a sphere pressed against a wall at rest. */
    double bounce_min = fmax(BOUNCE_MIN_SPEED, 2.0 * h * fabs(a_in));

    dContact c;
    memset(&c, 0, sizeof c);
    c.geom = *cg;
    c.geom.depth = gap < 0.0 ? -gap : 0.0;
    for (int k = 0; k < 3; k++)
        c.geom.pos[k] = X[k] - n[k] * m->p.radius;   /* on the sphere's surface */
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    c.surface.mu = m->p.friction;
    c.surface.soft_erp = CONTACT_SOFT_ERP;
    c.surface.soft_cfm = CONTACT_SOFT_CFM;
    if (gap > 0.0) {
        c.surface.mode |= dContactMotionN;
        c.surface.motionN = -gap / h;
        c.surface.soft_cfm = CONTACT_HARD_CFM;
        /* the speed it would hit with, should it arrive during this step:
         * free flight over the gap, w^2 = w0^2 + 2 a gap */
        double w2 = w0 * w0 + 2.0 * a_in * gap;
        s->dyn.arrival[wall] = w2 > 0.0 ? sqrt(w2) : 0.0;
    } else if (s->dyn.pending[wall] > 0.0) {
        c.surface.mode |= dContactMotionN;
        c.surface.motionN = m->p.restitution * s->dyn.pending[wall];
        c.surface.soft_cfm = CONTACT_HARD_CFM;
        s->dyn.arrival[wall] = s->dyn.pending[wall];
    } else {
        c.surface.mode |= dContactBounce;
        c.surface.bounce = m->p.restitution;
        c.surface.bounce_vel = bounce_min;
        if (w0 > bounce_min)
            c.surface.soft_cfm = CONTACT_HARD_CFM;
        s->dyn.arrival[wall] = w0;
    }
    s->dyn.bounce_min[wall] = bounce_min;
    s->dyn.pending[wall] = 0.0;
    s->dyn.speculative[wall] = gap > 0.0;
    s->dyn.depth[wall] = c.geom.depth;
    s->dyn.normal[wall][0] = n[0];
    s->dyn.normal[wall][1] = n[1];
    s->dyn.normal[wall][2] = n[2];
    dJointID j = dJointCreateContact(s->world, s->contacts, &c);
    dJointAttach(j, s->body, 0);
    dJointSetFeedback(j, &s->feedback[wall]);
    s->dyn.joined |= 1u << wall;
}

/* The wall is curved, its contact a tangent plane: a sphere rolling round the
 * 3.5 mm of play at speed v leaves the circle by about (v h)^2 / (2 rho) per
 * step (3 mm at 0.45 m/s and dt = 10 ms), and a tangent-plane constraint would
 * also shave v (1 - cos(v h / rho)) off its speed every step. After the step,
 * a centre beyond the wall's reach R - r is put back on it (position
 * projection) and the horizontal velocity is carried round with it: its
 * radial and tangential components in the frame at the start of the step
 * (old_n) become those in the frame at the new position, as in exact
 * circular motion, and an outward radial component is removed. Returns true
 * if it acted. */
static bool project_onto_tube(const LevModel *m, LevState *s, const double old_n[2])
{
    const double lim = m->p.tube_radius - m->p.radius;   /* m, reach of the centre */
    const dReal *X = dBodyGetPosition(s->body);
    const dReal *V = dBodyGetLinearVel(s->body);
    double rho = hypot(X[0], X[2]);
    if (rho <= lim || rho <= 0.0)
        return false;
    double nx = X[0] / rho, nz = X[2] / rho;      /* new radial direction; tangent (-nz, nx) */
    double vr = V[0] * old_n[0] + V[2] * old_n[1];          /* m/s, outward, old frame */
    double vt = -V[0] * old_n[1] + V[2] * old_n[0];         /* m/s, tangential, old frame */
    /* the wall's normal force this implies (reported only, N): the outward
     * speed it removes over the step, m vr / h, and the centripetal push that
     * carries the sphere round the curve, m vt^2 / lim */
    s->dyn.force[WALL_TUBE] += m->p.m * ((vr > 0.0 ? vr / m->dt : 0.0) + vt * vt / lim);
    if (vr > 0.0)
        vr = 0.0;
    dBodySetLinearVel(s->body, vr * nx - vt * nz, V[1], vr * nz + vt * nx);
    double r_new = lim + 0.5 * m->dt * vr;        /* so that X - h/2 V is at lim */
    dBodySetPosition(s->body, nx * r_new, X[1], nz * r_new);
    return true;
}

/* After the step: which contacts acted. A touching contact counts; a
 * speculative one counts when it pushed, i.e. the sphere arrived at the wall. */
static void settle_contacts(LevState *s)
{
    s->dyn.contact_bits = 0;
    for (int k = 0; k < N_WALLS; k++) {
        s->dyn.force[k] = 0.0;
        if (!(s->dyn.joined & (1u << k)))
            continue;
        const dReal *f = s->feedback[k].f1;
        double fn = f[0] * s->dyn.normal[k][0] + f[1] * s->dyn.normal[k][1] + f[2] * s->dyn.normal[k][2];
        s->dyn.force[k] = fn > 0.0 ? fn : 0.0;   /* a contact only pushes */
        if (s->dyn.speculative[k]) {
            if (fn <= 0.0)
                continue;
            /* bounce next step, if fast enough to resolve */
            s->dyn.pending[k] = s->dyn.arrival[k] > s->dyn.bounce_min[k] ? s->dyn.arrival[k] : 0.0;
        }
        s->dyn.contact_bits |= 1u << k;
        s->dyn.approach[k] = s->dyn.arrival[k];
    }
}

static bool finite_state(const LevModel *m, const LevState *s, const dReal *X, const dReal *V)
{
    /* the centre may not leave the tube by more than a radius (contacts hold
     * it within millimetres; only absurd forces push it through) */
    const LevParams *p = &m->p;
    if (X[1] < 0.0 || X[1] > p->tube_length || hypot(X[0], X[2]) > p->tube_radius)
        return false;
    for (int k = 0; k < 3; k++)
        if (!isfinite(X[k]) || !isfinite(V[k]) || fabs(X[k]) > 1e3 || fabs(V[k]) > 1e4)
            return false;
    return isfinite(s->dyn.x[0]) && isfinite(s->dyn.x[1]) && fabs(s->dyn.x[0]) < 1e6 && fabs(s->dyn.x[1]) < 1e7;
}

/* The blow-up message: time and state. Returns -1. */
static int blowup(const LevModel *m, const LevState *s, double t, const dReal *X, const dReal *V,
                  char *err, size_t err_size)
{
    snprintf(err, err_size,
             "sim: numerical blow-up at t = %.6f s: i_a = %g A, omega = %g rad/s, "
             "y = %g m, vy = %g m/s (check the scene's parameters and dt)",
             t, s->dyn.x[0], s->dyn.x[1], X[1] - m->p.radius, V[1]);
    return -1;
}

/* One step of h = m->dt, up to the choice of the next voltage (lev_step,
 * lev_step_h: a shortened step calls it with a copy of the model whose dt is
 * the short h and the motor's discretisation for it in s->zoh). */
static int step_physics(const LevModel *m, LevState *s, char *err, size_t err_size)
{
    ode_thread_data();   /* this thread's ODE data */
    const LevParams *p = &m->p;
    const double h = m->dt;
    const double t = sim_time(s);

    /* 2. motor over [t, t + h) at the held voltage: omega at t, t + h/2, t + h */
    double xm[2], x1[2];
    lev_motor_advance(&s->zoh, true, s->dyn.x, s->dyn.v, xm);
    lev_motor_advance(&s->zoh, false, s->dyn.x, s->dyn.v, x1);
    const double w0 = s->dyn.x[1], wm = xm[1], w1 = x1[1];

    /* 3. forces (fan.model; docs/design.md, "The model") */
    update_disturbance(m, s, t);
    const dReal *V = dBodyGetLinearVel(s->body);
    double c_now[3];
    LevAirStep air = {.act = {w0, wm, w1}, .y = reported_centre(m, s, c_now),
                      .v = {V[0], V[1], V[2]}, .f_ext = {s->dyn.f_dist[0], s->dyn.f_ext, s->dyn.f_dist[1]}};
    LevAirForce out;
    lev_air_step(p, h, &air, &out);   /* src/core/core_air.h: the laws and their midpoint rule */
    const double *F = out.F;
    dBodyAddForce(s->body, F[0], F[1], F[2]);
    const double speed0 = sqrt(V[0] * V[0] + V[1] * V[1] + V[2] * V[2]);
    const double a_free[3] = {F[0] / p->m, F[1] / p->m - p->g, F[2] / p->m};

    /* 4. contacts, step, joints emptied. The margin covers this step's travel:
     * |V| h plus what the forces can add, doubled, plus 0.1 mm. */
    double amag = sqrt(a_free[0] * a_free[0] + a_free[1] * a_free[1] + a_free[2] * a_free[2]);
    double margin = 2.0 * h * (speed0 + h * amag) + 1e-4;
    /* Absurd parameters (thrust or forces overflowing) must stop the run here:
     * ODE aborts the process on a non-finite radius or force. */
    if (!isfinite(margin) || !isfinite(F[0]) || !isfinite(F[1]) || !isfinite(F[2]) ||
        !isfinite(x1[0]) || !isfinite(x1[1]))
        return blowup(m, s, t, dBodyGetPosition(s->body), V, err, err_size);
    dGeomSphereSetRadius(s->sphere, p->radius + margin);
    s->dyn.joined = 0;
    for (int k = 0; k < N_WALLS; k++) {
        s->dyn.depth[k] = 0.0;
        s->dyn.approach[k] = 0.0;
        dContactGeom cg;
        if (dCollide(s->sphere, s->walls[k], 1, &cg, (int)sizeof cg) == 1)
            add_contact(m, s, k, &cg, margin, a_free);
        else
            s->dyn.pending[k] = 0.0;
    }
    const dReal *X0 = dBodyGetPosition(s->body);
    double rho0 = hypot(X0[0], X0[2]);
    double old_n[2] = {rho0 > 0.0 ? X0[0] / rho0 : 1.0, rho0 > 0.0 ? X0[2] / rho0 : 0.0};
    memcpy(s->dyn.quat_prev, dBodyGetQuaternion(s->body), sizeof s->dyn.quat_prev);
    s->dyn.h_last = h;
    dWorldStep(s->world, h);
    dJointGroupEmpty(s->contacts);
    settle_contacts(s);
    if (project_onto_tube(m, s, old_n))
        s->dyn.contact_bits |= LEV_CONTACT_WALL;

    s->dyn.x[0] = x1[0];
    s->dyn.x[1] = x1[1];
    s->dyn.fan_angle = fmod(s->dyn.fan_angle + h * (w0 + 4.0 * wm + w1) / 6.0, 2.0 * M_PI);
    if (s->dyn.fan_angle < 0.0)
        s->dyn.fan_angle += 2.0 * M_PI;
    if (h == s->dt)
        s->dyn.n++;
    else
        s->dyn.t_short += h;

    const dReal *X = dBodyGetPosition(s->body);
    V = dBodyGetLinearVel(s->body);
    if (!finite_state(m, s, X, V))
        return blowup(m, s, sim_time(s), X, V, err, err_size);
    return 0;
}

int lev_step(const LevModel *m, LevState *s, char *err, size_t err_size)
{
    int rc = step_physics(m, s, err, err_size);
    /* 5. voltage for the next step */
    return rc != 0 ? rc : choose_voltage(m, s, err, err_size);
}

/* A step of h < dt: the same physics with every dt-dependent quantity at h
 * (the model copied with dt = h, the motor discretised at h). ODE's position
 * runs half a step ahead of the reported one, X = x + (dt/2) V (header
 * comment): it is moved to x + (h/2) V for this step and back to
 * x' + (dt/2) V' after it, so the steps that follow see the usual offset. */
int lev_step_h(const LevModel *m, LevState *s, double h, char *err, size_t err_size)
{
    if (!(h > 0.0) || h >= m->dt)
        return lev_step(m, s, err, err_size);
    if (s->zoh_short.h != h && lev_motor_zoh(&m->p, h, &s->zoh_short) != 0) {
        s->zoh_short.h = 0.0;
        snprintf(err, err_size, "%s: motor: cannot be advanced exactly over a shortened step "
                 "of %g s (t = %.9g s)", m->source, h, sim_time(s));
        return -1;
    }
    LevModel mh = *m;   /* shallow: read only, for this step */
    mh.dt = h;
    const LevMotorZoh zoh = s->zoh;
    s->zoh = s->zoh_short;
    const dReal *X = dBodyGetPosition(s->body);
    const dReal *V = dBodyGetLinearVel(s->body);
    double shift = 0.5 * (h - m->dt);   /* s */
    dBodySetPosition(s->body, X[0] + shift * V[0], X[1] + shift * V[1], X[2] + shift * V[2]);
    int rc = step_physics(&mh, s, err, err_size);
    s->zoh = zoh;
    if (rc != 0)
        return rc;
    X = dBodyGetPosition(s->body);
    V = dBodyGetLinearVel(s->body);
    dBodySetPosition(s->body, X[0] - shift * V[0], X[1] - shift * V[1], X[2] - shift * V[2]);
    return choose_voltage(m, s, err, err_size);
}

void lev_sim_set_force(LevState *s, double f_y) { s->dyn.f_ext = f_y; }

int lev_sim_recommand(const LevModel *m, LevState *s, char *err, size_t err_size)
{
    return choose_voltage(m, s, err, err_size);
}

void lev_sample(const LevModel *m, const LevState *s, LevSample *out)
{
    const dReal *V = dBodyGetLinearVel(s->body);
    const dReal *q = dBodyGetQuaternion(s->body);
    memset(out, 0, sizeof *out);
    out->t = sim_time(s);
    out->v = s->dyn.v;
    out->v_cmd = s->dyn.v_cmd;
    out->i_a = sample_i_a(m, s);
    out->omega = s->dyn.x[1];
    out->y = reported_centre(m, s, out->pos);
    for (int k = 0; k < 3; k++)
        out->vel[k] = V[k];
    for (int k = 0; k < 4; k++)
        out->quat[k] = q[k];
    out->vy = V[1];
    out->fan_angle = s->dyn.fan_angle;
    out->radial = hypot(out->pos[0], out->pos[2]);
    out->contacts = s->dyn.contact_bits;
    for (int k = 0; k < N_WALLS; k++) {
        out->depth[k] = s->dyn.depth[k];
        out->normal_speed[k] = s->dyn.approach[k];
        out->normal_force[k] = s->dyn.force[k];
    }
    const dReal *W = dBodyGetAngularVel(s->body);
    for (int k = 0; k < 3; k++)
        out->angvel[k] = W[k];
    out->sat_voltage = s->dyn.sat_voltage;
    out->sat_current = s->dyn.sat_current;
    out->setpoint = out->y_meas = out->u = NAN;
    for (int k = 0; k < 4; k++)
        out->xhat[k] = NAN;
    if (s->ctrl.report)
        s->ctrl.report(s->ctrl.ctx, out);
}

double lev_time(const LevState *s) { return sim_time(s); }
double lev_held_voltage(const LevState *s) { return s->dyn.v; }

int lev_sim_share_memory(LevState *s, const LevState *from)
{
    return dWorldUseSharedWorkingMemory(s->world, from ? from->world : NULL) ? 0 : -1;
}
long lev_step_count(const LevState *s) { return s->dyn.n; }

/* ---- saving and restoring the state (lev_state_save/load) ----------------
 * The blob: a header, the state's SimDyn as it is, ODE's body, the
 * disturbance generator's state (gsl_rng_state, gsl_rng_size bytes), the
 * controller's state.  Native byte order and layout: for the same build of
 * the library only (an FMU's rollback, copy.deepcopy or pickle in one process
 * tree), not an archive.  The version changes with the layout. */
#define STATE_MAGIC   0x5345564cu   /* "LEVS" */
#define STATE_VERSION 2u

typedef struct StateBlob {
    uint32_t magic, version;
    uint64_t size;                 /* bytes of the whole blob */
    uint64_t rng_size, ctrl_size;  /* bytes after this header */
    double dt;                     /* s: a blob of another dt is refused */
    SimDyn dyn;
    /* ODE's body: position X (ODE's, half a step ahead), velocity, quaternion
     * (w, x, y, z), angular velocity */
    double pos[3], vel[3], quat[4], avel[3];
} StateBlob;

/* dBodySetQuaternion normalises what it is given (q / |q|, and the rotation
 * matrix from that), which moves a saved, already normalised q by an ulp or
 * so about half the time, and the step's world-frame inertia R I R^T with
 * it: the run would then leave the saved one in the last bits.  ODE's own
 * step normalises the unnormalised update q_prev + h dq(w, q_prev) (dWtoDQ,
 * its infinitesimal rotation): handing ODE that same update gives it the
 * same q and R, bit for bit. */
static void set_quaternion_exactly(dBodyID body, double h, const double want[4],
                                   const double q_prev[4], const double w[3])
{
    dQuaternion q = {want[0], want[1], want[2], want[3]};
    dBodySetQuaternion(body, q);
    const dReal *got = dBodyGetQuaternion(body);
    if (got[0] == want[0] && got[1] == want[1] && got[2] == want[2] && got[3] == want[3])
        return;
    dVector3 wv = {w[0], w[1], w[2]};
    dQuaternion qp = {q_prev[0], q_prev[1], q_prev[2], q_prev[3]};
    dReal dq[4];
    dWtoDQ(wv, qp, dq);
    dQuaternion raw;
    for (int k = 0; k < 4; k++)
        raw[k] = qp[k] + h * dq[k];
    dBodySetQuaternion(body, raw);
    got = dBodyGetQuaternion(body);
    if (!(got[0] == want[0] && got[1] == want[1] && got[2] == want[2] && got[3] == want[3]))
        dBodySetQuaternion(body, q);   /* not met in the tests: within an ulp */
}

void lev_sim_set_controller_state(LevState *s, const LevSimControllerState *ops)
{
    s->ctrl_state = ops ? *ops : (LevSimControllerState){0};
}

static size_t ctrl_state_size(const LevState *s)
{
    if (!s->ctrl.command)
        return 0;
    return s->ctrl_state.size ? s->ctrl_state.size(s->ctrl.ctx) : 0;
}

size_t lev_state_size(const LevState *s)
{
    return sizeof(StateBlob) + gsl_rng_size(s->rng) + ctrl_state_size(s);
}

int lev_state_save(const LevState *s, void *buf, size_t size, char *err, size_t err_size)
{
    if (s->ctrl.command && !s->ctrl_state.save) {
        snprintf(err, err_size, "sim: this controller's state cannot be saved (a plugin or an "
                 "external process keeps it to itself)");
        return -1;
    }
    size_t need = lev_state_size(s);
    if (size < need) {
        snprintf(err, err_size, "sim: state buffer of %zu bytes, %zu needed", size, need);
        return -1;
    }
    StateBlob b;
    memset(&b, 0, sizeof b);   /* padding too: equal states give equal bytes */
    b.magic = STATE_MAGIC;
    b.version = STATE_VERSION;
    b.size = need;
    b.rng_size = gsl_rng_size(s->rng);
    b.ctrl_size = ctrl_state_size(s);
    b.dt = s->dt;
    memcpy(&b.dyn, &s->dyn, sizeof b.dyn);
    const dReal *X = dBodyGetPosition(s->body), *V = dBodyGetLinearVel(s->body);
    const dReal *q = dBodyGetQuaternion(s->body), *W = dBodyGetAngularVel(s->body);
    for (int k = 0; k < 3; k++) {
        b.pos[k] = X[k];
        b.vel[k] = V[k];
        b.avel[k] = W[k];
    }
    for (int k = 0; k < 4; k++)
        b.quat[k] = q[k];
    unsigned char *p = buf;
    memcpy(p, &b, sizeof b);
    memcpy(p + sizeof b, gsl_rng_state(s->rng), b.rng_size);
    if (b.ctrl_size)
        s->ctrl_state.save(s->ctrl.ctx, p + sizeof b + b.rng_size);
    return 0;
}

int lev_state_load(LevState *s, const void *buf, size_t size, char *err, size_t err_size)
{
    StateBlob b;
    if (size < sizeof b) {
        snprintf(err, err_size, "sim: not a saved state (%zu bytes, fewer than a header)", size);
        return -1;
    }
    memcpy(&b, buf, sizeof b);
    if (b.magic != STATE_MAGIC || b.version != STATE_VERSION || b.size != size) {
        snprintf(err, err_size, "sim: not a saved state of this version of levitator "
                 "(bad header or size)");
        return -1;
    }
    if (b.dt != s->dt || b.rng_size != gsl_rng_size(s->rng) ||
        b.ctrl_size != ctrl_state_size(s) || sizeof b + b.rng_size + b.ctrl_size != size) {
        snprintf(err, err_size, "sim: the saved state belongs to another scene (dt %g s here, "
                 "%g s saved, or another controller)", s->dt, b.dt);
        return -1;
    }
    if (s->ctrl.command && b.ctrl_size == 0 && !s->ctrl_state.save) {
        snprintf(err, err_size, "sim: this controller's state cannot be restored");
        return -1;
    }
    const unsigned char *p = buf;
    if (b.ctrl_size &&
        s->ctrl_state.load(s->ctrl.ctx, p + sizeof b + b.rng_size, b.ctrl_size) != 0) {
        snprintf(err, err_size, "sim: the saved controller state does not fit this controller");
        return -1;
    }
    memcpy(gsl_rng_state(s->rng), p + sizeof b, b.rng_size);
    memcpy(&s->dyn, &b.dyn, sizeof s->dyn);
    dBodySetPosition(s->body, b.pos[0], b.pos[1], b.pos[2]);
    dBodySetLinearVel(s->body, b.vel[0], b.vel[1], b.vel[2]);
    dBodySetAngularVel(s->body, b.avel[0], b.avel[1], b.avel[2]);
    set_quaternion_exactly(s->body, s->dyn.h_last, b.quat, s->dyn.quat_prev, b.avel);
    return 0;
}
