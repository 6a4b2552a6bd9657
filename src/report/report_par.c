/* The report's work over many cases on several threads (see report_int.h):
 * parsing 10 000 summaries with json-c and formatting their detail.js is
 * most of a report's time, and each case is independent.  Item i goes to
 * thread i mod T, so the work is spread evenly and nothing is shared but
 * what fn writes into item i's own slot. */
#include "report/report_int.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

#define MAX_THREADS 8

int levrep_threads(void)
{
    const char *e = getenv("LEV_REPORT_THREADS");
    long n = e && *e ? strtol(e, NULL, 10) : sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > MAX_THREADS ? MAX_THREADS : (int)n;
}

typedef struct {
    int first, step, n;
    void (*fn)(void *ctx, int thread, int i);
    void *ctx;
} Share;

static void *worker(void *arg)
{
    Share *s = arg;
    for (int i = s->first; i < s->n; i += s->step)
        s->fn(s->ctx, s->first, i);
    return NULL;
}

void levrep_parallel(int n, void (*fn)(void *ctx, int thread, int i), void *ctx)
{
    int t = levrep_threads();
    if (t > n)
        t = n;
    Share share[MAX_THREADS];
    pthread_t tid[MAX_THREADS];
    bool started[MAX_THREADS] = {false};
    for (int k = 0; k < t; k++)
        share[k] = (Share){.first = k, .step = t, .n = n, .fn = fn, .ctx = ctx};
    /* thread 0 is this one; a thread that cannot start leaves its items to
     * this one (same results, later) */
    for (int k = 1; k < t; k++)
        started[k] = pthread_create(&tid[k], NULL, worker, &share[k]) == 0;
    if (t > 0)
        worker(&share[0]);
    for (int k = 1; k < t; k++) {
        if (started[k])
            pthread_join(tid[k], NULL);
        else
            worker(&share[k]);
    }
}
