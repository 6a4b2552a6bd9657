/* Many independent sessions of one scene stepped in one call
 * (levitator/session.h, "many independent sessions"): the Python binding's
 * VecSimulation, where one foreign call per step of all n amortises the
 * interpreter's overhead. */
#include "levitator/session.h"

#include "run/run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct LevVec {
    int n;
    uint64_t seed;
    LevSession **s;      /* n */
    uint64_t *episode;   /* n, resets so far */
};

/* splitmix64's finaliser (Steele, Lea, Flood 2014): a bijection of 64 bits
 * that scatters nearby inputs, so that seeds (seed, i, e) of nearby i and e
 * give unrelated streams. */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

uint64_t lev_vec_seed(uint64_t seed, uint64_t index, uint64_t episode)
{
    return mix64(mix64(mix64(seed) ^ index) ^ episode);
}

void lev_vec_close(LevVec *v)
{
    if (!v)
        return;
    for (int i = 0; i < v->n; i++)
        lev_session_close(v->s[i]);
    free(v->s);
    free(v->episode);
    free(v);
}

static int reset_one(LevVec *v, int i, const double *initial, char *err, size_t err_size)
{
    uint64_t sd = lev_vec_seed(v->seed, (uint64_t)i, v->episode[i]);
    if (lev_session_reset_with(v->s[i], 1, sd, initial, NULL, err, err_size) != 0)
        return -1;
    /* stepped one after another: one ODE working memory for all (cache) */
    if (i > 0 && lev_session_share_memory(v->s[i], v->s[0]) != 0) {
        snprintf(err, err_size, "levitator: out of memory");
        return -1;
    }
    v->episode[i]++;
    return 0;
}

LevVec *lev_vec_open(const char *scene, const char *const *sets, int n_sets, int n,
                     uint64_t seed, char *err, size_t err_size)
{
    if (n < 1 || n > 1 << 20) {
        snprintf(err, err_size, "levitator: n = %d simulations: must be 1 .. %d", n, 1 << 20);
        return NULL;
    }
    LevVec *v = calloc(1, sizeof *v);
    if (!v || !(v->s = calloc((size_t)n, sizeof *v->s)) ||
        !(v->episode = calloc((size_t)n, sizeof *v->episode))) {
        snprintf(err, err_size, "levitator: out of memory");
        lev_vec_close(v);
        return NULL;
    }
    v->n = n;
    v->seed = seed;
    for (int i = 0; i < n; i++) {
        v->s[i] = lev_session_open(scene, sets, n_sets, err, err_size);
        if (v->s[i])
            lev_session_set_quiet(v->s[i], true);
        if (!v->s[i] || reset_one(v, i, NULL, err, err_size) != 0) {
            lev_vec_close(v);
            return NULL;
        }
    }
    return v;
}

int lev_vec_size(const LevVec *v) { return v->n; }
LevSession *lev_vec_session(LevVec *v, int i) { return i >= 0 && i < v->n ? v->s[i] : NULL; }

void lev_vec_reseed(LevVec *v, uint64_t seed)
{
    v->seed = seed;
    memset(v->episode, 0, sizeof *v->episode * (size_t)v->n);
}

int lev_vec_reset(LevVec *v, int i, const double *initial, double *obs, char *err,
                  size_t err_size)
{
    int lo = i < 0 ? 0 : i, hi = i < 0 ? v->n : i + 1;
    if (i >= v->n) {
        snprintf(err, err_size, "levitator: index %d: must be < %d", i, v->n);
        return -1;
    }
    for (int k = lo; k < hi; k++) {
        if (reset_one(v, k, initial ? initial + 3 * (k - lo) : NULL, err, err_size) != 0)
            return -1;
        if (obs)
            lev_session_state(v->s[k], obs + (size_t)LEV_SESSION_STATE_DIM * (size_t)(k - lo));
    }
    return 0;
}

int lev_vec_step(LevVec *v, const double *volts, long n_steps, const uint8_t *reset,
                 const double *initial, int autoreset, double *obs, uint8_t *status)
{
    int not_running = 0;
    char err[256];
    for (int i = 0; i < v->n; i++) {
        LevSession *s = v->s[i];
        int st = lev_session_status(s);
        if ((reset && reset[i]) || (autoreset && st != LEV_SESSION_RUNNING)) {
            /* reset instead of a step: the failure's message stays readable */
            if (reset_one(v, i, initial ? initial + 3 * (size_t)i : NULL, err, sizeof err) == 0)
                st = LEV_VEC_RESET;
        } else if (st == LEV_SESSION_RUNNING) {
            lev_session_advance(s, volts[i], n_steps);
            st = lev_session_status(s);
        }
        status[i] = (uint8_t)st;
        not_running += st != LEV_SESSION_RUNNING;
        lev_session_state(s, obs + (size_t)LEV_SESSION_STATE_DIM * (size_t)i);
    }
    return not_running;
}

const char *lev_vec_error(const LevVec *v, int i)
{
    return i >= 0 && i < v->n ? lev_session_error(v->s[i]) : "";
}
