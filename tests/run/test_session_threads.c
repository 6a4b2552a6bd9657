/* Independent simulations in separate threads: 8 threads
 * x 8 sessions each, 20 repeats, every result equal bit for bit to the same
 * sessions stepped one after another in one thread.  The scene rubs the
 * sphere along the wall under a seeded disturbance (contacts, friction,
 * the random generator) and each session gets its own seed and voltages. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/session.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#define N_THREADS 8
#define N_PER 8
#define N_STEPS 400

typedef struct Job {
    int index;       /* 0 .. N_THREADS * N_PER - 1 */
    LevObs last;     /* after N_STEPS */
    double y_sum;    /* m, over every step: a digest of the trajectory */
    int failed;
    char err[512];
} Job;

static void run_one(Job *j)
{
    char seed[64], y0[64];
    snprintf(seed, sizeof seed, "seed=%d", 11 + j->index);
    snprintf(y0, sizeof y0, "initial.y=%.3f", 0.3 + 0.002 * j->index);
    const char *sets[] = {"duration=1", seed, y0};
    LevSession *s = lev_session_open("scenes/wall_contact.yaml", sets, 3, j->err, sizeof j->err);
    if (!s) {
        j->failed = 1;
        return;
    }
    LevObs o;
    j->y_sum = 0.0;
    for (int k = 0; k < N_STEPS; k++) {
        double v = 3.1 + 0.4 * sin(0.05 * k + j->index);
        if (lev_session_step(s, v, &o, j->err, sizeof j->err) != 0) {
            j->failed = 1;
            break;
        }
        j->y_sum += o.y;
    }
    j->last = o;
    lev_session_close(s);
}

static void *thread_main(void *arg)
{
    Job *jobs = arg;
    for (int i = 0; i < N_PER; i++)
        run_one(&jobs[i]);
    return NULL;
}

static void threads_equal_sequential(void **state)
{
    (void)state;
    static Job ref[N_THREADS * N_PER], got[N_THREADS * N_PER];
    for (int i = 0; i < N_THREADS * N_PER; i++) {
        memset(&ref[i], 0, sizeof ref[i]);
        ref[i].index = i;
        run_one(&ref[i]);
        if (ref[i].failed)
            fail_msg("sequential %d: %s", i, ref[i].err);
    }
    for (int rep = 0; rep < 20; rep++) {
        for (int i = 0; i < N_THREADS * N_PER; i++) {
            memset(&got[i], 0, sizeof got[i]);
            got[i].index = i;
        }
        pthread_t th[N_THREADS];
        for (int t = 0; t < N_THREADS; t++)
            assert_int_equal(pthread_create(&th[t], NULL, thread_main, &got[t * N_PER]), 0);
        for (int t = 0; t < N_THREADS; t++)
            pthread_join(th[t], NULL);
        for (int i = 0; i < N_THREADS * N_PER; i++) {
            if (got[i].failed)
                fail_msg("repeat %d, session %d: %s", rep, i, got[i].err);
            const LevObs *a = &got[i].last, *b = &ref[i].last;
            if (a->t != b->t || a->y != b->y || a->vy != b->vy || a->omega != b->omega ||
                a->i_a != b->i_a || a->v != b->v || a->contacts != b->contacts ||
                got[i].y_sum != ref[i].y_sum)
                fail_msg("repeat %d, session %d: y %.17g, sequential %.17g", rep, i,
                         got[i].last.y, ref[i].last.y);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(threads_equal_sequential)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
