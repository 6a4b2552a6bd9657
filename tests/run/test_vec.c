/* Many sessions in one call (lev_vec_*, levitator/session.h): session i of
 * a vector steps exactly as a lone session seeded lev_vec_seed(seed, i,
 * episode) (a seeded disturbance makes the seed matter), the seeds differ
 * per index and episode, autoreset and the reset mask reset instead of
 * stepping, and a session reset alone (its ODE world new) leaves the others
 * sharing the old working memory stepping on correctly. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/session.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N 4
#define DIM LEV_SESSION_STATE_DIM

static void vec_equals_lone_sessions(void **state)
{
    (void)state;
    char err[1024];
    const char *sets[] = {"duration=0.5"};
    LevVec *v = lev_vec_open("scenes/wall_contact.yaml", sets, 1, N, 77, err, sizeof err);
    if (!v)
        fail_msg("%s", err);
    assert_int_equal(lev_vec_size(v), N);
    double volts[N], obs[N * DIM];
    uint8_t status[N];
    for (int i = 0; i < N; i++)
        volts[i] = 3.0 + 0.1 * i;
    for (int k = 0; k < 30; k++)
        assert_int_equal(lev_vec_step(v, volts, 10, NULL, NULL, 0, obs, status), 0);
    for (int i = 0; i < N; i++) {
        LevSession *s = lev_session_open("scenes/wall_contact.yaml", sets, 1, err, sizeof err);
        assert_non_null(s);
        /* episode 0: the reset of lev_vec_open */
        assert_int_equal(lev_session_reset_with(s, 1, lev_vec_seed(77, (uint64_t)i, 0), NULL,
                                                NULL, err, sizeof err), 0);
        assert_int_equal(lev_session_step_n(s, volts[i], 300), 300);
        double mine[DIM];
        lev_session_state(s, mine);
        for (int c = 0; c < DIM; c++)
            if (!(mine[c] == obs[i * DIM + c]) && !(isnan(mine[c]) && isnan(obs[i * DIM + c])))
                fail_msg("session %d, column %d: %.17g vs %.17g", i, c, obs[i * DIM + c],
                         mine[c]);
        lev_session_close(s);
    }
    /* the seeds: distinct per index and per episode */
    assert_true(lev_vec_seed(77, 0, 0) != lev_vec_seed(77, 1, 0));
    assert_true(lev_vec_seed(77, 0, 0) != lev_vec_seed(77, 0, 1));
    assert_true(lev_vec_seed(77, 0, 0) != lev_vec_seed(78, 0, 0));
    assert_true(obs[0 * DIM + LEV_ST_X] != obs[1 * DIM + LEV_ST_X]);
    lev_vec_close(v);
}

static void autoreset_and_mask(void **state)
{
    (void)state;
    char err[1024];
    const char *sets[] = {"duration=0.01"};
    LevVec *v = lev_vec_open("scenes/hover.yaml", sets, 1, N, 1, err, sizeof err);
    assert_non_null(v);
    double volts[N] = {3.2, 3.2, 3.2, 3.2}, obs[N * DIM];
    uint8_t status[N];
    assert_int_equal(lev_vec_step(v, volts, 10, NULL, NULL, 1, obs, status), N);
    for (int i = 0; i < N; i++)
        assert_int_equal(status[i], LEV_SESSION_ENDED);
    /* without autoreset an ended session stays ended */
    assert_int_equal(lev_vec_step(v, volts, 1, NULL, NULL, 0, obs, status), N);
    assert_int_equal(status[0], LEV_SESSION_ENDED);
    /* with it: reset instead of stepped, from the initial state given */
    double ini[3 * N];
    for (int i = 0; i < N; i++) {
        ini[3 * i] = 0.1 * (i + 1);
        ini[3 * i + 1] = NAN;
        ini[3 * i + 2] = NAN;
    }
    assert_int_equal(lev_vec_step(v, volts, 1, NULL, ini, 1, obs, status), N);
    for (int i = 0; i < N; i++) {
        assert_int_equal(status[i], LEV_VEC_RESET);
        assert_true(obs[i * DIM + LEV_ST_T] == 0.0);
        assert_true(obs[i * DIM + LEV_ST_Y] == 0.1 * (i + 1));
    }
    /* the mask: session 0 reset alone (a new ODE world) while the others,
     * in the old shared working memory, step on */
    assert_int_equal(lev_vec_step(v, volts, 3, NULL, NULL, 1, obs, status), 0);
    uint8_t mask[N] = {1, 0, 0, 0};
    assert_int_equal(lev_vec_step(v, volts, 2, mask, NULL, 1, obs, status), 1);
    assert_int_equal(status[0], LEV_VEC_RESET);
    assert_true(fabs(obs[1 * DIM + LEV_ST_T] - 0.005) < 1e-12);
    assert_int_equal(lev_vec_step(v, volts, 2, NULL, NULL, 1, obs, status), 0);
    assert_true(fabs(obs[0 * DIM + LEV_ST_T] - 0.002) < 1e-12);
    assert_true(fabs(obs[3 * DIM + LEV_ST_T] - 0.007) < 1e-12);
    lev_vec_close(v);
    /* a bad n or scene: NULL with a message */
    assert_null(lev_vec_open("scenes/hover.yaml", NULL, 0, 0, 1, err, sizeof err));
    assert_non_null(strstr(err, "n = 0"));
    assert_null(lev_vec_open("scenes/no-such.yaml", NULL, 0, 2, 1, err, sizeof err));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(vec_equals_lone_sessions),
                                       cmocka_unit_test(autoreset_and_mask)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
