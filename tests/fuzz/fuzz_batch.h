/* levitator — how a fuzz input reaches the batch layer's readers; shared by
 * the libFuzzer target (fuzz_batch.c) and its regression test
 * (tests/batch/test_fuzz_batch_regress.c), so both feed them the same way.
 *
 * The first byte selects the reader, the rest is its input:
 *   'S' (or anything else): a sweep file, written to a scratch folder that
 *       holds a small scene `s.yaml` (scene: s.yaml names it), then
 *       lev_sweep_load; a loaded sweep's case 0 and its last case are turned
 *       into overrides and parameters, as `sweep` and `--collect` do;
 *   'J': a case summary: the bounded reader (lev_json_parse), then
 *       levrep_add_case as `report` and `--collect` read it;
 *   'M': a sweep.json: levrep_create as `report` reads it, then the same
 *       text as a summary.
 * Each reader may succeed or fail with a message; none may crash, leak, hang
 * or fail without a message. */
#ifndef LEV_FUZZ_BATCH_H
#define LEV_FUZZ_BATCH_H

#include "batch/batch_sweep.h"
#include "report/report.h"
#include "util/util_json.h"

#include <json-c/json.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { LEV_FUZZ_BATCH_MAX_LEN = 1 << 16 };

static const char LEV_FUZZ_SCENE[] =
    "preset: paper\n"
    "duration: 0.5\n"
    "dt: 0.001\n"
    "input: {type: constant, volts: 3.2}\n";

static char lev_fuzz_dir[64];

/* At exit: the scratch folder removed (its two files, then the folder). */
static inline void lev_fuzz_scratch_remove(void)
{
    const char *names[] = {"s.yaml", "sweep.yaml"};
    char p[128];
    for (int i = 0; i < 2; i++) {
        snprintf(p, sizeof p, "%s/%s", lev_fuzz_dir, names[i]);
        unlink(p);
    }
    rmdir(lev_fuzz_dir);
}

/* The scratch folder (created once per process, removed at exit). */
static inline const char *lev_fuzz_scratch(void)
{
    char *dir = lev_fuzz_dir;
    if (!dir[0]) {
        snprintf(dir, sizeof lev_fuzz_dir, "/tmp/lev-fuzz-batch-%ld", (long)getpid());
        mkdir(dir, 0700);
        atexit(lev_fuzz_scratch_remove);
        char p[128];
        snprintf(p, sizeof p, "%s/s.yaml", dir);
        FILE *f = fopen(p, "w");
        if (f) {
            fputs(LEV_FUZZ_SCENE, f);
            fclose(f);
        }
    }
    return dir;
}

/* 0: accepted, -1: refused with a message, -2: refused without one (a bug). */
static inline int lev_fuzz_batch(const uint8_t *data, size_t size)
{
    if (size < 1 || size > LEV_FUZZ_BATCH_MAX_LEN)
        return 0;
    char sel = (char)data[0];
    const char *text = (const char *)data + 1;
    size_t len = size - 1;
    char err[2048] = "";
    if (sel == 'J' || sel == 'M') {
        char *s = malloc(len + 1);
        if (!s)
            return 0;
        memcpy(s, text, len);
        s[len] = '\0';
        int rc = 0;
        json_object *o = lev_json_parse(s, len, "fuzz.json", err, sizeof err);
        if (!o)
            rc = err[0] ? -1 : -2;
        json_object_put(o);
        if (rc == 0 || memchr(s, '\0', len) == NULL) {
            LevReport *r = levrep_create("fuzz", sel == 'M' ? s : NULL, err, sizeof err);
            if (r) {
                err[0] = '\0';
                if (levrep_add_case(r, s, NULL, err, sizeof err) != 0 && !err[0])
                    rc = -2;
                levrep_destroy(r);
            } else if (!err[0]) {
                rc = -2;
            }
        }
        free(s);
        return rc;
    }
    const char *dir = lev_fuzz_scratch();
    char path[128];
    snprintf(path, sizeof path, "%s/sweep.yaml", dir);
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    fwrite(text, 1, len, f);
    fclose(f);
    LevSweep sw;
    if (lev_sweep_load(path, &sw, err, sizeof err) != 0)
        return err[0] ? -1 : -2;
    long ks[2] = {0, sw.n_cases - 1};
    for (int i = 0; i < 2; i++) {
        int nov = lev_sweep_n_overrides(&sw);
        char **ov = calloc((size_t)nov + 1, sizeof *ov);
        int n = ov ? lev_sweep_overrides(&sw, ks[i], ov) : -1;
        if (n > 0)
            lev_sweep_free_overrides(ov, n);
        free(ov);
        const char *key[2 * LEV_SWEEP_MAX_KEYS], *txt[2 * LEV_SWEEP_MAX_KEYS];
        char buf[40 * LEV_SWEEP_MAX_KEYS];
        unsigned long long seed;
        lev_sweep_params(&sw, ks[i], key, txt, buf, sizeof buf, &seed);
    }
    lev_sweep_free(&sw);
    return 0;
}

#endif
