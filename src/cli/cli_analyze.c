/* levitator analyze SCENE [--json] [--paper] [--bode FILE.png] [--rlocus FILE.png]
 *
 * Linearization at hover of the scene's model: the correct Jacobian and the
 * paper's eq. 28 variant side by side (text), or one of them as JSON (the keys:
 * docs/design.md, "Interface contract").  On another model (fan.model
 * gap_flow, motor.model pt2) the Jacobian of its laws alone: the paper's
 * variant describes the paper's model only. */
#include "cli/cli.h"
#include "util/util_json.h"
#include "util/util_pathid.h"
#include "levitator/scene.h"
#include "plot/plot.h"
#include "util/util_ext.h"
#include "levitator/analysis.h"
#include "levitator/model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Report {
    LevaLinear lin;
    LevaTransfer tf;        /* v -> y */
    LevaTransfer tf_g;      /* g -> y */
    LevaComplex poles[4], zeros[4];
    int np, nz;
    LevaRanks rank;
    LevaMargins mg;
    LevaStability stab;
    char verdict[256];
} Report;

/* At height y (m): the operating height of the airspeed law with a height
 * decay (the scene's initial.y, where its `hover` is resolved too). */
static int report_make(const LevParams *p, LevaVariant v, double y, Report *r)
{
    memset(r, 0, sizeof *r);
    leva_linearize_at(p, v, y, &r->lin);
    leva_transfer(&r->lin, 0, &r->tf);
    leva_transfer(&r->lin, 1, &r->tf_g);
    r->np = leva_poles(&r->tf, r->poles);
    r->nz = leva_zeros(&r->tf, r->zeros);
    if (r->np < 0 || r->nz < 0)
        return -1;
    leva_ranks(&r->lin, &r->rank);
    leva_margins(&r->tf, &r->mg);
    r->stab = leva_stability(r->poles, r->np);
    leva_verdict(&r->tf, r->verdict, sizeof r->verdict);
    return 0;
}

/* ---- JSON ------------------------------------------------------------------- */

static void jroots(FILE *f, const LevaComplex *z, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", {\"re\": " : "{\"re\": ", f);
        lev_json_num(f, z[i].re);
        fputs(", \"im\": ", f);
        lev_json_num(f, z[i].im);
        fputc('}', f);
    }
    fputc(']', f);
}

static void json_matrix(FILE *f, const double *a, int rows, int cols)
{
    fputc('[', f);
    for (int i = 0; i < rows; i++) {
        fputs(i ? ", " : "", f);
        lev_json_num_list(f, a + i * cols, cols);
    }
    fputc(']', f);
}

/* A member of a JSON object whose value is a number. */
typedef struct JsonNum {
    const char *key;
    double value;
} JsonNum;

/* {"key0": value0, "key1": value1, ...}, the numbers by lev_json_num. */
static void json_nums(FILE *f, const JsonNum *m, int n)
{
    fputc('{', f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", m[i].key);
        lev_json_num(f, m[i].value);
    }
    fputc('}', f);
}

/* The names of the input columns of B, their units, and of the states. */
static const char *input0_name(const LevParams *p)
{
    return p->motor_model == LEV_MOTOR_LAG ? "input" : "voltage";
}
static const char *state0_name(const LevParams *p)
{
    return p->motor_model == LEV_MOTOR_PT2 ? "omega_dot"
           : p->motor_model == LEV_MOTOR_LAG ? "unused" : "i_a";
}

/* sample_period > 0: the zero-order-hold discrete model over it (Ad, Bd). */
static void json_report(FILE *f, const LevModel *m, const Report *r, double sample_period)
{
    const LevaLinear *L = &r->lin;
    fputs("{\n", f);
    fprintf(f, "  \"variant\": \"%s\",\n", leva_variant_name(L->variant));
    fputs("  \"scene\": ", f);
    fputc('"', f);
    for (const char *c = m->source; *c; c++) {
        if (*c == '"' || *c == '\\')
            fputc('\\', f);
        if ((unsigned char)*c >= 0x20)
            fputc(*c, f);
    }
    fputs("\",\n", f);
    fprintf(f, "  \"fan_model\": \"%s\",\n  \"motor_model\": \"%s\",\n",
            lev_fan_model_name(m->p.fan_model), lev_motor_model_name(m->p.motor_model));
    const JsonNum eq[] = {
        {"omega", L->eq.omega}, {"i_a", L->eq.i_a}, {"v", L->eq.v}, {"y", L->y_op},
    };
    fputs("  \"equilibrium\": ", f);
    json_nums(f, eq, (int)(sizeof eq / sizeof eq[0]));
    /* B's columns: the actuator's input (V; lag: the input's unit, percent
     * for FloatShield) and gravity (m/s^2) */
    fprintf(f, ",\n  \"inputs\": [\"%s\", \"gravity\"],\n  \"input_units\": [\"%s\", \"m/s^2\"],\n"
               "  \"states\": [\"%s\", \"%s\", \"y\", \"vy\"],\n",
            input0_name(&m->p), m->p.motor_model == LEV_MOTOR_LAG ? "input unit" : "V",
            state0_name(&m->p), m->p.motor_model == LEV_MOTOR_LAG ? "airspeed" : "omega");
    fputs("  \"A\": ", f);
    json_matrix(f, &L->A[0][0], 4, 4);
    fputs(",\n  \"B\": ", f);
    json_matrix(f, &L->B[0][0], 4, 2);
    fputs(",\n  \"C\": [", f);
    lev_json_num_list(f, L->C, 4);
    fputs("],\n  \"D\": [", f);
    lev_json_num_list(f, L->D, 2);
    fputs("],\n  \"tf\": {\"input\": \"v\", \"num\": ", f);
    lev_json_num_list(f, r->tf.num, r->tf.num_deg + 1);
    fputs(", \"den\": ", f);
    lev_json_num_list(f, r->tf.den, r->tf.den_deg + 1);
    fputs("},\n  \"tf_g\": {\"input\": \"g\", \"num\": ", f);
    lev_json_num_list(f, r->tf_g.num, r->tf_g.num_deg + 1);
    fputs(", \"den\": ", f);
    lev_json_num_list(f, r->tf_g.den, r->tf_g.den_deg + 1);
    fputs("},\n  \"poles\": ", f);
    jroots(f, r->poles, r->np);
    fputs(",\n  \"zeros\": ", f);
    jroots(f, r->zeros, r->nz);
    fprintf(f, ",\n  \"rank\": {\"controllability\": %d, \"controllability_vg\": %d, "
               "\"observability\": %d, \"output_controllability\": %d, "
               "\"output_controllability_v\": %d, \"order\": %d},\n",
            r->rank.controllability, r->rank.controllability_vg, r->rank.observability,
            r->rank.output_controllability, r->rank.output_controllability_v, L->order);
    /* then python-control's stability_margins names: wgc (|L| = 1, where the
     * phase margin is read) = gain_crossover, wpc (arg L = -180, where the
     * gain margin is read) = phase_crossover; spelled out as well */
    const JsonNum mg[] = {
        {"gain", r->mg.gain},
        {"gain_db", isfinite(r->mg.gain) ? 20.0 * log10(r->mg.gain) : NAN},   /* 20 log10 |gain| */
        {"gain_crossover", r->mg.gain_crossover},
        {"phase_deg", r->mg.phase_deg},
        {"phase_crossover", r->mg.phase_crossover},
        {"wgc", r->mg.gain_crossover},
        {"wpc", r->mg.phase_crossover},
        {"phase_margin_frequency", r->mg.gain_crossover},
        {"gain_margin_frequency", r->mg.phase_crossover},
    };
    fputs("  \"margins\": ", f);
    json_nums(f, mg, (int)(sizeof mg / sizeof mg[0]));
    fputs(",\n", f);
    if (sample_period > 0.0) {
        /* x[k+1] = Ad x[k] + Bd u[k], u held over each period (zero-order hold):
         * Ad = e^{A T}, Bd = int_0^T e^{A s} ds B (leva_zoh) */
        double Ad[4][4], Bd[4][2];
        leva_zoh(L, sample_period, Ad, Bd);   /* checked by the caller */
        fputs("  \"discrete\": {\"method\": \"zoh\", \"sample_period\": ", f);
        lev_json_num(f, sample_period);
        fputs(", \"Ad\": ", f);
        json_matrix(f, &Ad[0][0], 4, 4);
        fputs(", \"Bd\": ", f);
        json_matrix(f, &Bd[0][0], 4, 2);
        fputs(", \"C\": [", f);
        lev_json_num_list(f, L->C, 4);
        fputs("], \"D\": [", f);
        lev_json_num_list(f, L->D, 2);
        fputs("]},\n", f);
    }
    fprintf(f, "  \"stability\": \"%s\",\n  \"verdict\": \"%s\"\n}\n",
            leva_stability_name(r->stab), r->verdict);
}

/* ---- text, two columns ---------------------------------------------------- */

#define COLW 40

static void row(const char *label, const char *a, const char *b)
{
    printf("  %-22s %-*s %s\n", label, COLW, a, b);
}

static void fmt_poly(char *buf, size_t n, const double *c, int deg)
{
    size_t w = 0;
    buf[0] = '\0';
    for (int k = 0; k <= deg && w < n; k++) {
        int pw = deg - k;
        double a = c[k];
        if (a == 0.0 && deg > 0)
            continue;
        const char *sign = w == 0 ? (a < 0 ? "-" : "") : (a < 0 ? " - " : " + ");
        char term[48];
        if (pw == 0)
            snprintf(term, sizeof term, "%.6g", fabs(a));
        else if (fabs(a) == 1.0)
            snprintf(term, sizeof term, pw == 1 ? "s" : "s^%d", pw);
        else
            snprintf(term, sizeof term, pw == 1 ? "%.6g s" : "%.6g s^%d", fabs(a), pw);
        w += (size_t)snprintf(buf + w, n - w, "%s%s", sign, term);
    }
    if (w == 0)
        snprintf(buf, n, "0");
}

static void fmt_root(char *buf, size_t n, LevaComplex z)
{
    if (z.im == 0.0)
        snprintf(buf, n, "%.6g", z.re);
    else
        snprintf(buf, n, "%.6g %c %.6gj", z.re, z.im < 0 ? '-' : '+', fabs(z.im));
}

static void fmt_opt(char *buf, size_t n, double x, const char *unit, const char *none)
{
    if (isfinite(x))
        snprintf(buf, n, "%.6g%s", x, unit);
    else
        snprintf(buf, n, "%s", none);
}

static void text_report(const LevModel *m, const Report *c, const Report *p)
{
    char a[160], b[160];
    const LevParams *P = &m->p;
    const LevEquilibrium *e = &c->lin.eq;
    printf("levitator analyze: %s (preset %s)\n\n", m->source, m->preset);
    printf("Equilibrium at hover (any height y; vy = 0):\n");
    printf("  omega* = sqrt(g m / C) = %.6g rad/s\n", e->omega);
    printf("  i_a*   = b omega* / k  = %.6g A\n", e->i_a);
    printf("  v*     = R i_a* + k omega* = %.6g V\n\n", e->v);
    printf("States x = [i_a, omega, y, vy], inputs u = [v, g], output y.\n\n");
    row("", "correct (Jacobian at hover)", "paper (eq. 28-30 as printed)");
    row("states", "deviations from hover", "absolute");
    snprintf(a, sizeof a, "%.6g (= 2 C omega*/m)", c->lin.A[3][1]);
    snprintf(b, sizeof b, "%.6g (= 2 C w/m at w = %.4g)", p->lin.A[3][1],
             p->lin.A[3][1] * P->m / (2.0 * P->C));
    row("dvy'/domega  1/(m s)", a, b);
    snprintf(a, sizeof a, "%.6g (drag B|vy|vy has slope 0 at rest)", c->lin.A[3][3]);
    snprintf(b, sizeof b, "%.6g (B/m taken as linear damping)", p->lin.A[3][3]);
    row("dvy'/dvy     1/s", a, b);
    snprintf(a, sizeof a, "%.6g (dvy'/dg)", c->lin.B[3][1]);
    snprintf(b, sizeof b, "%.6g (x g = %.4g m/s^2, eq. 28 constant)", p->lin.B[3][1],
             p->lin.B[3][1] * P->g);
    row("B[vy][g]", a, b);
    printf("\n");
    const Report *rs[2] = {c, p};
    for (int v = 0; v < 2; v++) {
        const LevaLinear *L = &rs[v]->lin;
        printf("%s model:\n", v ? "Paper's" : "Correct");
        for (int i = 0; i < 4; i++)
            printf("  %s [%12.6g %12.6g %12.6g %12.6g]   %s [%10.6g %10.6g]\n",
                   i == 0 ? "A =" : "   ", L->A[i][0], L->A[i][1], L->A[i][2], L->A[i][3],
                   i == 0 ? "B =" : "   ", L->B[i][0], L->B[i][1]);
        printf("  C = [%g %g %g %g]   D = [%g %g]\n\n", L->C[0], L->C[1], L->C[2], L->C[3],
               L->D[0], L->D[1]);
    }
    row("", "correct", "paper");
    fmt_poly(a, sizeof a, c->tf.num, c->tf.num_deg);
    fmt_poly(b, sizeof b, p->tf.num, p->tf.num_deg);
    row("G(s) = Y/V  num", a, b);
    fmt_poly(a, sizeof a, c->tf.den, c->tf.den_deg);
    fmt_poly(b, sizeof b, p->tf.den, p->tf.den_deg);
    row("            den", a, b);
    fmt_poly(a, sizeof a, c->tf_g.num, c->tf_g.num_deg);
    fmt_poly(b, sizeof b, p->tf_g.num, p->tf_g.num_deg);
    row("Y/G_in      num", a, b);
    for (int i = 0; i < 4; i++) {
        a[0] = b[0] = '\0';
        if (i < c->np)
            fmt_root(a, sizeof a, c->poles[i]);
        if (i < p->np)
            fmt_root(b, sizeof b, p->poles[i]);
        row(i == 0 ? "poles  1/s" : "", a, b);
    }
    snprintf(a, sizeof a, "%s", c->nz ? "" : "none");
    snprintf(b, sizeof b, "%s", p->nz ? "" : "none");
    if (c->nz)
        fmt_root(a, sizeof a, c->zeros[0]);
    if (p->nz)
        fmt_root(b, sizeof b, p->zeros[0]);
    row("zeros  1/s", a, b);
    snprintf(a, sizeof a, "%d (v alone), %d (v and g)", c->rank.controllability,
             c->rank.controllability_vg);
    snprintf(b, sizeof b, "%d (v alone), %d (v and g)", p->rank.controllability,
             p->rank.controllability_vg);
    row("rank controllability", a, b);
    snprintf(a, sizeof a, "%d", c->rank.observability);
    snprintf(b, sizeof b, "%d", p->rank.observability);
    row("rank observability", a, b);
    snprintf(a, sizeof a, "%d (of 1)", c->rank.output_controllability);
    snprintf(b, sizeof b, "%d (of 1)", p->rank.output_controllability);
    row("rank output ctrl.", a, b);
    char t[64];
    if (isfinite(c->mg.gain))
        snprintf(a, sizeof a, "%.6g (%.4g dB) at %.6g rad/s", c->mg.gain,
                 20 * log10(c->mg.gain), c->mg.phase_crossover);
    else
        snprintf(a, sizeof a, "none (phase never crosses -180)");
    if (isfinite(p->mg.gain))
        snprintf(b, sizeof b, "%.6g (%.4g dB) at %.6g rad/s", p->mg.gain,
                 20 * log10(p->mg.gain), p->mg.phase_crossover);
    else
        snprintf(b, sizeof b, "none (phase never crosses -180)");
    row("gain margin", a, b);
    fmt_opt(t, sizeof t, c->mg.phase_deg, " deg", "none (|G| never 1)");
    if (isfinite(c->mg.phase_deg))
        snprintf(a, sizeof a, "%s at %.6g rad/s", t, c->mg.gain_crossover);
    else
        snprintf(a, sizeof a, "%s", t);
    fmt_opt(t, sizeof t, p->mg.phase_deg, " deg", "none (|G| never 1)");
    if (isfinite(p->mg.phase_deg))
        snprintf(b, sizeof b, "%s at %.6g rad/s", t, p->mg.gain_crossover);
    else
        snprintf(b, sizeof b, "%s", t);
    row("phase margin", a, b);
    row("open loop", leva_stability_name(c->stab), leva_stability_name(p->stab));
    printf("\nVerdict, correct: %s.\n", c->verdict);
    printf("Verdict, paper:   %s.\n\n", p->verdict);
    printf("Where they differ:\n"
           "  - damping: the paper linearizes the drag B|vy|vy (its eq. 28: -11.2295 vy, i.e.\n"
           "    B/m as if the drag were linear); the Jacobian of B|vy|vy at vy = 0 is 0, so the\n"
           "    correct model has a double integrator (poles 0, 0) where the paper has 0 and\n"
           "    -11.2295: the paper's open loop looks marginally stable, the true one is unstable.\n"
           "  - slope: 0.0346 is not 2 C omega*/m = %.5g at the hover speed %.5g rad/s;\n"
           "    it corresponds to omega = %.4g rad/s. Numerator %.6g (paper) vs %.6g.\n"
           "  - the paper carries gravity and the Taylor constant (-24.34 m/s^2) on the g input\n"
           "    of an affine model in absolute states; the correct model uses deviations, so\n"
           "    its g input is the deviation of gravity (B = -1).\n",
           c->lin.A[3][1], e->omega, p->lin.A[3][1] * P->m / (2.0 * P->C), p->tf.num[p->tf.num_deg],
           c->tf.num[c->tf.num_deg]);
}

/* The text report of a model the paper's variant does not describe: the
 * Jacobian of its own laws, the same rows as the correct column above. */
static void text_report_one(const LevModel *m, const Report *c)
{
    char a[160];
    const LevParams *P = &m->p;
    const LevEquilibrium *e = &c->lin.eq;
    const bool pt2 = P->motor_model == LEV_MOTOR_PT2, gap = P->fan_model == LEV_FAN_GAP_FLOW;
    const bool lag = P->motor_model == LEV_MOTOR_LAG, air = P->fan_model == LEV_FAN_AIRSPEED;
    printf("levitator analyze: %s (preset %s; fan.model %s, motor.model %s)\n\n", m->source,
           m->preset, lev_fan_model_name(P->fan_model), lev_motor_model_name(P->motor_model));
    if (air && P->k_h != 0.0)
        printf("Equilibrium at hover at y = %.6g m (initial.y; vy = 0):\n", c->lin.y_op);
    else
        printf("Equilibrium at hover (any height y; vy = 0):\n");
    if (air)
        printf("  a*     = sqrt(m g / B) + k_h y = %.6g m/s   (B = %.6g kg/m, k_h = %.6g 1/s)\n",
               e->omega, P->B, P->k_h);
    else if (gap)
        printf("  omega* = A_gap sqrt(m g / k_L) / k_V = %.6g rad/s   (A_gap = %.6g m^2)\n",
               e->omega, lev_area_gap(P));
    else
        printf("  omega* = sqrt(g m / C) = %.6g rad/s\n", e->omega);
    if (lag) {
        printf("  u*     = u_0 + a* / k = %.6g (input unit; k = %.6g m/s per unit)\n\n", e->v,
               P->k_s);
    } else if (pt2) {
        printf("  omega'* = 0\n");
        printf("  v*     = omega* / k_s = %.6g V\n\n", e->v);
    } else {
        printf("  i_a*   = b omega* / k  = %.6g A\n", e->i_a);
        printf("  v*     = R i_a* + k omega* = %.6g V\n\n", e->v);
    }
    if (lag)
        printf("States x = [-, a, y, vy] (deviations from hover; the first is unused), inputs\n"
               "u = [u, g] (u in the input's unit), output y.\n");
    else
        printf("States x = [%s, omega, y, vy] (deviations from hover), inputs u = [v, g], output y.\n",
               pt2 ? "omega'" : "i_a");
    printf("(The paper's eq. 28 variant describes fan.model paper with motor.model dc only.)\n\n");
    const LevaLinear *L = &c->lin;
    if (air)
        printf("  dvy'/da = 2 B z* / m = %.6g 1/s (z* = a* - k_h y* = sqrt(m g / B))\n"
               "  dvy'/dy = -k_h dvy'/da = %.6g 1/s^2\n"
               "  dvy'/dvy = -dvy'/da = %.6g 1/s (the air law's damping)\n\n", L->A[3][1],
               L->A[3][2], L->A[3][3]);
    else if (gap)
        printf("  dvy'/domega = 2 k_L k_V^2 omega* / (A_gap^2 m) = %.6g 1/(m s)\n"
               "  dvy'/dvy    = -2 k_L k_V omega* A_ball / (A_gap^2 m) = %.6g 1/s "
               "(the gap law's damping)\n\n", L->A[3][1], L->A[3][3]);
    else
        printf("  dvy'/domega = 2 C omega* / m = %.6g 1/(m s)\n  dvy'/dvy = %.6g 1/s\n\n",
               L->A[3][1], L->A[3][3]);
    for (int i = 0; i < 4; i++)
        printf("  %s [%12.6g %12.6g %12.6g %12.6g]   %s [%10.6g %10.6g]\n",
               i == 0 ? "A =" : "   ", L->A[i][0], L->A[i][1], L->A[i][2], L->A[i][3],
               i == 0 ? "B =" : "   ", L->B[i][0], L->B[i][1]);
    printf("  C = [%g %g %g %g]   D = [%g %g]\n\n", L->C[0], L->C[1], L->C[2], L->C[3], L->D[0],
           L->D[1]);
    fmt_poly(a, sizeof a, c->tf.num, c->tf.num_deg);
    printf("  G(s) = Y/V  num   %s\n", a);
    fmt_poly(a, sizeof a, c->tf.den, c->tf.den_deg);
    printf("              den   %s\n", a);
    fmt_poly(a, sizeof a, c->tf_g.num, c->tf_g.num_deg);
    printf("  Y/G_in      num   %s\n", a);
    for (int i = 0; i < c->np; i++) {
        fmt_root(a, sizeof a, c->poles[i]);
        printf("  %-17s %s\n", i == 0 ? "poles  1/s" : "", a);
    }
    if (c->nz)
        fmt_root(a, sizeof a, c->zeros[0]);
    printf("  zeros  1/s        %s\n", c->nz ? a : "none");
    printf("  rank controllability %d (v alone), %d (v and g); observability %d; output ctrl. %d (of 1)\n",
           c->rank.controllability, c->rank.controllability_vg, c->rank.observability,
           c->rank.output_controllability);
    if (isfinite(c->mg.gain))
        printf("  gain margin        %.6g (%.4g dB) at %.6g rad/s\n", c->mg.gain,
               20 * log10(c->mg.gain), c->mg.phase_crossover);
    else
        printf("  gain margin        none (phase never crosses -180)\n");
    if (isfinite(c->mg.phase_deg))
        printf("  phase margin       %.6g deg at %.6g rad/s\n", c->mg.phase_deg, c->mg.gain_crossover);
    else
        printf("  phase margin       none (|G| never 1)\n");
    printf("  open loop          %s\n", leva_stability_name(c->stab));
    printf("\nVerdict: %s.\n", c->verdict);
}

/* The figures (--bode, --rlocus) replace neither the scene nor each other,
 * by any spelling, and have a figure format.  0, or -1 with the message
 * printed (exit 2). */
static int check_outputs(const char *scene, const char *bode, const char *rlocus)
{
    char err[1024];
    {
        /* the plots must not replace the scene or each other, by any spelling */
        LevPathRole outs[2] = {{bode, "--bode"}, {rlocus, "--rlocus"}};
        LevPathRole ins[1] = {{scene, "the scene"}};
        if (lev_paths_check(outs, 2, ins, 1, err, sizeof err) != 0) {
            fprintf(stderr, "levitator: analyze: %s\n", err);
            return -1;
        }
    }
    if ((bode && lev_figure_check("--bode", bode, err, sizeof err) != 0) ||
        (rlocus && lev_figure_check("--rlocus", rlocus, err, sizeof err) != 0)) {
        fprintf(stderr, "levitator: analyze: %s\n", err);
        return -1;
    }
    return 0;
}

/* The text report's zero-order-hold discrete model of sel at period T (s):
 * Ad = e^{A T}, Bd = int_0^T e^{A s} ds B. */
static void print_zoh(const Report *sel, double T, double Ad[4][4], double Bd[4][2])
{
    printf("\nZero-order-hold discrete model (%s), sample period %g s:\n"
           "  x[k+1] = Ad x[k] + Bd u[k],  Ad = e^{A T},  Bd = int_0^T e^{A s} ds B\n",
           leva_variant_name(sel->lin.variant), T);
    for (int i = 0; i < 4; i++)
        printf("  %s [%12.6g %12.6g %12.6g %12.6g]   %s [%10.6g %10.6g]\n",
               i == 0 ? "Ad =" : "    ", Ad[i][0], Ad[i][1], Ad[i][2], Ad[i][3],
               i == 0 ? "Bd =" : "    ", Bd[i][0], Bd[i][1]);
}

int lev_cli_analyze(int argc, char **argv)
{
    const char *scene = NULL, *bode = NULL, *rlocus = NULL, *title = NULL, *period = NULL;
    const char *sets[64];
    int n_sets = 0;
    int json = 0, paper = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--json"))
            json = 1;
        else if (!strcmp(a, "--paper"))
            paper = 1;
        else if (!strcmp(a, "--bode") && i + 1 < argc)
            bode = argv[++i];
        else if (!strcmp(a, "--rlocus") && i + 1 < argc)
            rlocus = argv[++i];
        else if (!strcmp(a, "--title") && i + 1 < argc)
            title = argv[++i];
        else if (!strcmp(a, "--sample-period") && i + 1 < argc)
            period = argv[++i];
        else if (!strcmp(a, "--set") && i + 1 < argc && n_sets < 64)
            sets[n_sets++] = argv[++i];
        else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            lev_cli_usage(stdout, "analyze");
            return LEV_EXIT_OK;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "levitator: analyze: unknown or incomplete option '%s'\n", a);
            lev_cli_usage(stderr, "analyze");
            return LEV_EXIT_USAGE;
        } else if (!scene)
            scene = a;
        else {
            fprintf(stderr, "levitator: analyze: unexpected argument '%s'\n", a);
            lev_cli_usage(stderr, "analyze");
            return LEV_EXIT_USAGE;
        }
    }
    if (!scene) {
        lev_cli_usage(stderr, "analyze");
        return LEV_EXIT_USAGE;
    }
    double T = 0.0;   /* s, --sample-period: the ZOH discrete model */
    if (period) {
        char *end = NULL;
        T = strtod(period, &end);
        if (end == period || *end != '\0' || !(T > 0.0) || !(T <= 1e3)) {
            fprintf(stderr, "levitator: analyze: --sample-period: '%s' is not a period in "
                    "(0, 1000] s\n", period);
            return LEV_EXIT_USAGE;
        }
    }
    LevModel m;
    char err[1024];
    if (check_outputs(scene, bode, rlocus) != 0)
        return LEV_EXIT_USAGE;
    if (levs_scene_load(scene, (const char *const *)sets, n_sets, &m, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return LEV_EXIT_USAGE;
    }
    const bool paper_model = leva_paper_applies(&m.p);
    if (paper && !paper_model) {
        fprintf(stderr, "%s: --paper: the paper's eq. 28 variant describes fan.model paper with "
                "motor.model dc only (this scene: fan.model %s, motor.model %s); analyze "
                "without --paper linearizes its own laws\n", scene,
                lev_fan_model_name(m.p.fan_model), lev_motor_model_name(m.p.motor_model));
        lev_model_free(&m);
        return LEV_EXIT_USAGE;
    }
    if (leva_hover_check(&m.p, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", scene, err);
        lev_model_free(&m);
        return LEV_EXIT_USAGE;
    }
    Report rc, rp;
    if (report_make(&m.p, LEVA_CORRECT, m.init.y, &rc) != 0 ||
        (paper_model && report_make(&m.p, LEVA_PAPER, m.init.y, &rp) != 0)) {
        /* the scene's values, not the machine: a bad scene (exit 2), like a
         * controller that cannot be designed */
        fprintf(stderr, "%s: cannot analyze with these values (the poles and zeros "
                        "of the linearization at hover are not finite)\n", scene);
        lev_model_free(&m);
        return LEV_EXIT_USAGE;
    }
    const Report *sel = paper ? &rp : &rc;
    double Ad[4][4], Bd[4][2];
    if (T > 0.0 && leva_zoh(&sel->lin, T, Ad, Bd) != 0) {
        fprintf(stderr, "%s: --sample-period %g s: the matrix exponential e^{A T} of this "
                "model is not finite (choose a shorter period)\n", scene, T);
        lev_model_free(&m);
        return LEV_EXIT_USAGE;
    }
    int rcode = LEV_EXIT_OK;
    if (json)
        json_report(stdout, &m, sel, T);
    else if (paper_model)
        text_report(&m, &rc, &rp);
    else
        text_report_one(&m, &rc);
    if (!json && T > 0.0)
        print_zoh(sel, T, Ad, Bd);
    if (bode && leva_plot_bode(bode, &rc.tf, paper_model ? &rp.tf : NULL, title, err, sizeof err) != 0) {
        fprintf(stderr, "analyze: %s\n", err);
        rcode = LEV_EXIT_RUNTIME;
    }
    if (rlocus && leva_plot_rlocus(rlocus, &sel->tf, leva_variant_name(sel->lin.variant),
                                   title, err, sizeof err) != 0) {
        fprintf(stderr, "analyze: %s\n", err);
        rcode = LEV_EXIT_RUNTIME;
    }
    lev_model_free(&m);
    return rcode;
}
