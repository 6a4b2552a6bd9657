/* levitator — the local pool of the batch commands (`test`, `sweep`): worker
 * processes forked once, after start-up, that take cases from a shared
 * counter until none is left.  Each case runs in a worker with its own model
 * and state (the worker loads it), so results do not depend on the number of
 * workers or on which worker ran a case; a worker reports each case to the
 * parent over its own pipe.
 *
 * SIGINT and SIGTERM (lev_job_catch_signals, installed by lev_pool_run): the
 * parent passes the signal on to the workers, which stop the running case at
 * its current step (the job then exits 128 + signal) and take no other. */
#ifndef LEV_BATCH_POOL_H
#define LEV_BATCH_POOL_H

#include <stdbool.h>
#include <stddef.h>

/* In a worker: run case k.  Returns its exit status; *payload (malloc'd, or
 * NULL) and *len are handed to the parent's done(). */
typedef int (*LevPoolWork)(void *ctx, long k, char **payload, size_t *len);
/* In the parent, in the order cases finish: exit is the case's status, or -1
 * when its worker died (payload then holds the reason as text). */
typedef void (*LevPoolDone)(void *ctx, long k, int exit, const char *payload, size_t len);

typedef struct LevPoolSpec {
    const long *cases;          /* the case numbers to run, in order */
    long n;
    int jobs;                   /* workers (at most n) */
    bool quiet_workers;         /* the workers' stderr to /dev/null */
    LevPoolWork work;
    LevPoolDone done;
    void *ctx;
} LevPoolSpec;

/* Run every case.  Returns 0 when all were run, 128 + signal when stopped by
 * SIGINT/SIGTERM, or -1 when the workers could not be started (errno). */
int lev_pool_run(const LevPoolSpec *p);

/* The number of online CPUs (at least 1). */
int lev_pool_cpus(void);

#endif
