/* levitator — how a fuzz input is split into a scene and --set overrides;
 * shared by the libFuzzer target (fuzz_scene.c) and its regression test
 * (tests/scene/test_fuzz_regress.c), so both feed the loader exactly the same way.
 *
 * The input is the YAML text of a scene. Each line that starts with "#set "
 * also gives one override (the rest of the line, up to 8), applied after the
 * file as `--set` would be; to YAML those lines are comments. A NUL byte ends
 * the YAML text (as in levs_scene_load_string) and everything after it is
 * taken as more overrides, one per NUL-separated piece, so overrides may hold
 * any byte, newlines included.
 *
 * A scene that loads is then taken one stage further, as `run` would: its
 * plant is created (the controller designed, the motor discretized, GSL
 * reached with the fuzzed values), the closed-loop metrics set up, a few
 * steps taken, and the scene's `expect:` lines parsed (the expectation
 * syntax of `run` and `test`). Each stage may fail with a message; none may
 * abort or hang. */
#ifndef LEV_FUZZ_INPUT_H
#define LEV_FUZZ_INPUT_H

#include "levitator/scene.h"
#include "levitator/control.h"
#include "run/run.h"
#include "run/run_expect.h"
#include "core/core_input.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { LEV_FUZZ_MAX_SETS = 8, LEV_FUZZ_MAX_LEN = 1 << 16 };

/* Loads the scene that `data` describes. Returns the loader's result (0 or
 * -1), or 1 if the input was skipped (too long, out of memory). err gets the
 * message of a failed load. */
static inline int lev_fuzz_load(const uint8_t *data, size_t size, char *err, size_t err_size)
{
    if (size > LEV_FUZZ_MAX_LEN)
        return 1;
    char *buf = malloc(size + 1);
    if (!buf)
        return 1;
    memcpy(buf, data, size);
    buf[size] = '\0';
    const char *sets[LEV_FUZZ_MAX_SETS];
    int n = 0;
    size_t yaml_len = strlen(buf);
    char *lines = malloc(yaml_len + 1); /* copy of the YAML text, cut into "#set " lines */
    if (!lines) {
        free(buf);
        return 1;
    }
    memcpy(lines, buf, yaml_len + 1);
    for (char *p = lines; p && *p && n < LEV_FUZZ_MAX_SETS;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        if (!strncmp(p, "#set ", 5))
            sets[n++] = p + 5;
        p = nl ? nl + 1 : NULL;
    }
    for (size_t k = yaml_len + 1; k < size && n < LEV_FUZZ_MAX_SETS; k += strlen(buf + k) + 1)
        sets[n++] = buf + k;
    LevModel m;
    err[0] = '\0';
    int rc = levs_scene_load_string("fuzz.yaml", buf, sets, n, &m, err, err_size);
    if (rc == 0) {
        char perr[1024] = "";
        LevExpectSet ex;
        if (lev_expect_parse(&m, &ex, perr, sizeof perr) == 0) {
            lev_expect_free(&ex);
        } else if (perr[0] == '\0') {
            lev_model_free(&m);
            free(lines);
            free(buf);
            return -1;   /* a refusal without a message */
        }
        perr[0] = '\0';
        LevPlant p;
        if (lev_plant_create(&m, LEV_PLANT_NONLINEAR, &p, perr, sizeof perr) == 0) {
            LevcMetrics *mm = lev_input_is_closed_loop(&m.input)
                                  ? levc_metrics_create(&m, perr, sizeof perr) : NULL;
            long steps = lev_run_steps(&m);
            for (long k = 0; k < steps && k < 8; k++) {
                if (p.step(&m, p.ctx, perr, sizeof perr) != 0)
                    break;
                LevSample s;
                p.sample(&m, p.ctx, &s);
                if (mm)
                    levc_metrics_add(mm, s.t, s.y, false);
            }
            levc_metrics_destroy(mm);
            lev_plant_destroy(&p);
        } else if (perr[0] == '\0') {
            /* a refusal must say why: the CLI prints it as the scene's error */
            snprintf(err, err_size, "%s", "");
            lev_model_free(&m);
            free(lines);
            free(buf);
            return -1;
        }
        lev_model_free(&m);
    }
    free(lines);
    free(buf);
    return rc;
}

#endif
