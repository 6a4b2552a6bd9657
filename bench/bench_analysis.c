/* Analysis benchmark: median wall time (microseconds, median of 21 runs) of
 *   - a full `analyze` computation of one variant: linearization at hover,
 *     transfer functions v -> y and g -> y, poles, zeros, ranks, margins, Bode
 *     data on 400 frequencies and the root locus at 400 gains;
 *   - both variants (correct + paper), which is what `levitator analyze` computes;
 *   - `identify` on the paper's Tables 3 and 4: the least-squares fits alone
 *     (data in memory) and with the CSV read (data/paper_motor.csv).
 * Nothing is written.  Usage: bench_analysis [SCENE] [REPEATS] (default
 * scenes/paper_pulse.yaml, 21; REPEATS odd, at most 101). */
#include "util/util_csvread.h"
#include "levitator/analysis.h"
#include "levitator/scene.h"
#include "run/run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef LEV_DATA_DIR
#define LEV_DATA_DIR "data"
#endif

enum { MAX_REPS = 101, NW = 400, NK = 400 };

/* Everything `analyze` computes for one variant; the sink defeats dead-code removal. */
typedef struct Work {
    double w[NW], mag[NW], ph[NW];
    double K[NK];
    LevaComplex cl[NK * 4];
    double sink;
} Work;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int analyze_one(const LevParams *p, LevaVariant v, Work *wk)
{
    LevaLinear lin;
    LevaTransfer tf, tf_g;
    LevaComplex poles[4], zeros[4];
    LevaRanks rk;
    LevaMargins mg;
    leva_linearize(p, v, &lin);
    leva_transfer(&lin, 0, &tf);
    leva_transfer(&lin, 1, &tf_g);
    int np = leva_poles(&tf, poles), nz = leva_zeros(&tf, zeros);
    if (np < 0 || nz < 0)
        return -1;
    leva_ranks(&lin, &rk);
    leva_margins(&tf, &mg);
    LevaStability st = leva_stability(poles, np);
    char verdict[256];
    leva_verdict(&tf, verdict, sizeof verdict);
    double lo, hi;
    leva_freq_range(&tf, &lo, &hi);
    leva_bode(&tf, lo, hi, NW, wk->w, wk->mag, wk->ph);
    /* gains log-spaced over 8 decades around the scale of the loop (as the plot does) */
    double k0 = tf.num[tf.num_deg] != 0.0 ? fabs(tf.den[3] / tf.num[tf.num_deg]) : 1.0;
    if (!(k0 > 0.0) || !isfinite(k0))
        k0 = 1.0;
    for (int i = 0; i < NK; i++)
        wk->K[i] = k0 * pow(10.0, -4.0 + 8.0 * i / (NK - 1));
    if (leva_rlocus(&tf, wk->K, NK, wk->cl) != 0)
        return -1;
    wk->sink += wk->mag[NW / 2] + wk->cl[NK * 2].re + (double)(rk.controllability + st) +
                (isfinite(mg.phase_deg) ? mg.phase_deg : 0.0) + (double)verdict[0] + tf_g.num[0];
    return 0;
}

typedef struct Motor {
    LevCsvTable t;
    double *i, *w, *e;
    int n;
} Motor;

static int motor_load(const char *path, Motor *m, char *err, size_t n)
{
    if (lev_csvread(path, &m->t, err, n) != 0)
        return -1;
    int ci = lev_csvread_col(&m->t, "current"), cw = lev_csvread_col(&m->t, "speed"),
        ce = lev_csvread_col(&m->t, "back_emf");
    m->n = m->t.n_rows;
    m->i = malloc(sizeof(double) * 3 * (size_t)(m->n > 0 ? m->n : 1));
    if (ci < 0 || cw < 0 || ce < 0 || !m->i) {
        snprintf(err, n, "%s: needs columns current, speed, back_emf", path);
        free(m->i);
        lev_csvread_free(&m->t);
        return -1;
    }
    m->w = m->i + m->n;
    m->e = m->i + 2 * m->n;
    for (int r = 0; r < m->n; r++) {
        const double *row = m->t.data + (size_t)r * (size_t)m->t.n_cols;
        m->i[r] = row[ci];
        m->w[r] = row[cw];
        m->e[r] = row[ce];
    }
    return 0;
}

static void motor_free(Motor *m)
{
    free(m->i);
    lev_csvread_free(&m->t);
}

/* The CLI's defaults: R 5.8 ohm, L 1 mH, t_m 0.18 s (paper Section 2). */
static int identify_one(const Motor *m, double *sink, char *err, size_t n)
{
    LevaMotorId a, b;
    if (leva_identify_motor(m->i, m->w, m->e, m->n, 5.8, 1e-3, 0.18, false, &a, err, n) != 0 ||
        leva_identify_motor(m->i, m->w, m->e, m->n, 5.8, 1e-3, 0.18, true, &b, err, n) != 0)
        return -1;
    *sink += a.J + b.J;
    return 0;
}

enum { JOB_CORRECT, JOB_PAPER, JOB_BOTH, JOB_ID, JOB_ID_CSV };

static double median_us(int job, const LevParams *p, const char *csv, const Motor *mot,
                        int reps, Work *wk)
{
    double t[MAX_REPS];
    char err[512] = "";
    for (int r = 0; r < reps; r++) {
        int bad = 0;
        double t0 = lev_wall_seconds();
        switch (job) {
        case JOB_CORRECT:
            bad = analyze_one(p, LEVA_CORRECT, wk);
            break;
        case JOB_PAPER:
            bad = analyze_one(p, LEVA_PAPER, wk);
            break;
        case JOB_BOTH:
            bad = analyze_one(p, LEVA_CORRECT, wk) || analyze_one(p, LEVA_PAPER, wk);
            break;
        case JOB_ID:
            bad = identify_one(mot, &wk->sink, err, sizeof err);
            break;
        default: {
            Motor m;
            bad = motor_load(csv, &m, err, sizeof err) || identify_one(&m, &wk->sink, err,
                                                                        sizeof err);
            if (!bad)
                motor_free(&m);
        }
        }
        t[r] = lev_wall_seconds() - t0;
        if (bad) {
            fprintf(stderr, "bench: job %d failed%s%s\n", job, err[0] ? ": " : "", err);
            exit(1);
        }
        err[0] = '\0';
    }
    qsort(t, (size_t)reps, sizeof t[0], cmp_double);
    return 1e6 * t[reps / 2];
}

int main(int argc, char **argv)
{
    const char *scene = argc > 1 ? argv[1] : "scenes/paper_pulse.yaml";
    int reps = argc > 2 ? atoi(argv[2]) : 21;
    if (reps < 1 || reps > MAX_REPS)
        reps = 21;
    const char *csv = LEV_DATA_DIR "/paper_motor.csv";
    char err[1024];
    LevModel m;
    if (levs_scene_load(scene, NULL, 0, &m, err, sizeof err) != 0) {
        fprintf(stderr, "bench: %s\n", err);
        return 2;
    }
    Motor mot;
    if (motor_load(csv, &mot, err, sizeof err) != 0) {
        fprintf(stderr, "bench: %s\n", err);
        lev_model_free(&m);
        return 2;
    }
    static Work wk;
    double us[5];
    for (int j = JOB_CORRECT; j <= JOB_ID_CSV; j++)
        us[j] = median_us(j, &m.p, csv, &mot, reps, &wk);
    static const char *const what[5] = {
        "analyze, correct variant",
        "analyze, paper variant",
        "analyze, both variants (what the CLI does)",
        "identify, paper tables: fits only",
        "identify, paper tables: CSV read + fits",
    };
    char head[64];
    snprintf(head, sizeof head, "analysis, median of %d (Bode %d, locus %d)", reps, NW, NK);
    printf("| %-46s | %12s | %10s |\n", head, "us", "runs/s");
    for (int j = 0; j < 5; j++)
        printf("| %-46s | %12.2f | %10.0f |\n", what[j], us[j], 1e6 / us[j]);
    if (wk.sink == 12345.678)   /* never true in practice; keeps the work observable */
        fputs("bench: sink\n", stderr);
    motor_free(&mot);
    lev_model_free(&m);
    return 0;
}
