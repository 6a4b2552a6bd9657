/* The run loop (see run.h). */
#include "run/run.h"

#include <math.h>
#include <string.h>
#include <time.h>

double lev_wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int notify(const LevObserver *obs, int n_obs, const LevSample *s, char *err, size_t n)
{
    for (int k = 0; k < n_obs; k++)
        if (obs[k].observe(obs[k].ctx, s, err, n) != 0)
            return -1;
    return 0;
}

long lev_run_steps(const LevModel *m)
{
    /* the last sample is at the largest n dt <= duration (1e-9 relative slack
     * for rounding: 10 s at 1 ms is 10000 steps, 0.5 s at 3 ms is 166) */
    return (long)floor(m->duration / m->dt * (1.0 + 1e-9));
}

int lev_run_state(const LevModel *m, LevState *s, const LevObserver *obs, int n_obs,
                  volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size)
{
    double t0 = lev_wall_seconds();
    res->interrupted = false;
    long n_steps = lev_run_steps(m);
    LevSample smp;
    lev_sample(m, s, &smp);
    int rc = notify(obs, n_obs, &smp, err, err_size);
    for (long k = lev_step_count(s); rc == 0 && k < n_steps; k++) {
        if (stop_flag && *stop_flag) {
            res->interrupted = true;
            break;
        }
        if (lev_step(m, s, err, err_size) != 0) {
            rc = -1;
            break;
        }
        lev_sample(m, s, &smp);
        rc = notify(obs, n_obs, &smp, err, err_size);
    }
    res->t_end = lev_time(s);
    res->steps = lev_step_count(s);
    res->wall_s = lev_wall_seconds() - t0;
    return rc;
}

int lev_run(const LevModel *m, const LevObserver *obs, int n_obs, volatile int *stop_flag,
            LevRunResult *res, char *err, size_t err_size)
{
    memset(res, 0, sizeof *res);
    LevState *s = lev_state_create(m, err, err_size);
    if (!s)
        return -1;
    int rc = lev_run_state(m, s, obs, n_obs, stop_flag, res, err, err_size);
    lev_state_destroy(s);
    return rc;
}
