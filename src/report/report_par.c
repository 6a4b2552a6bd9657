/* The report's work over many cases on several threads (see report_int.h):
 * parsing 10 000 summaries with json-c and formatting their detail.js is
 * most of a report's time, and each case is independent: nothing is shared
 * but what fn writes into item i's own slot and the thread's own scratch. */
#include "report/report_int.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdlib.h>
#include <unistd.h>

#define MAX_THREADS 8

int levrep_threads(void)
{
    const char *e = getenv("LEV_REPORT_THREADS");
    long n = e && *e ? strtol(e, NULL, 10) : sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > MAX_THREADS ? MAX_THREADS : (int)n;
}

/* Items are taken CHUNK at a time from one shared counter: a thread that
 * gets less of the machine (other programs running) takes fewer chunks, and
 * the caller's thread never waits on a share it could have done itself. */
#define CHUNK 8

typedef struct {
    atomic_int next;
    int n;
    void (*fn)(void *ctx, int thread, int i);
    void *ctx;
} Queue;

typedef struct {
    Queue *q;
    int thread;
} Worker;

static void *worker(void *arg)
{
    Worker *w = arg;
    Queue *q = w->q;
    for (;;) {
        int first = atomic_fetch_add(&q->next, CHUNK);
        if (first >= q->n)
            return NULL;
        int end = q->n - first < CHUNK ? q->n : first + CHUNK;
        for (int i = first; i < end; i++)
            q->fn(q->ctx, w->thread, i);
    }
}

void levrep_parallel(int n, void (*fn)(void *ctx, int thread, int i), void *ctx)
{
    int t = levrep_threads();
    if (t > (n + CHUNK - 1) / CHUNK)
        t = (n + CHUNK - 1) / CHUNK;
    Queue q = {.n = n, .fn = fn, .ctx = ctx};
    atomic_init(&q.next, 0);
    Worker w[MAX_THREADS];
    pthread_t tid[MAX_THREADS];
    bool started[MAX_THREADS] = {false};
    for (int k = 0; k < t; k++)
        w[k] = (Worker){.q = &q, .thread = k};
    /* thread 0 is this one; when a thread cannot start, the others take its
     * chunks (the same results) */
    for (int k = 1; k < t; k++)
        started[k] = pthread_create(&tid[k], NULL, worker, &w[k]) == 0;
    if (n > 0)
        worker(&w[0]);
    for (int k = 1; k < t; k++)
        if (started[k])
            pthread_join(tid[k], NULL);
}
