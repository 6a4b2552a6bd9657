/* Controller benchmark: the cost of each door for your own controller, on
 * scenes/pid_setpoints.yaml with a sample at every physics step
 * (input.sample_period = dt = 1 ms), no output, median of REPEATS runs:
 *   - the built-in PID, the same PID as a C plugin (examples/controllers):
 *     steps/s, and the plugin's extra cost per sample;
 *   - an external process (examples/controllers/echo_controller, C): round
 *     trips per second (one line each way per sample);
 *   - Python's levitator.Simulation.step (ctypes): calls per second.
 * Runs interleaved (built-in, plugin, external, again), 60 s simulated each.
 * Usage: bench_controllers BUILD_DIR [REPEATS] (default build, 3). */
#include "levitator/scene.h"
#include "run/run.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_REPS = 21 };

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Wall seconds of one run of the scene with the overrides; -1 on failure. */
static double run_once(const char *const *sets, int n_sets, long *steps)
{
    {
        LevModel m;
        char err[1024];
        if (levs_scene_load("scenes/pid_setpoints.yaml", sets, n_sets, &m, err, sizeof err) != 0) {
            fprintf(stderr, "bench: %s\n", err);
            return -1;
        }
        LevRunResult res;
        if (lev_run(&m, NULL, 0, NULL, &res, err, sizeof err) != 0) {
            fprintf(stderr, "bench: %s\n", err);
            lev_model_free(&m);
            return -1;
        }
        *steps = res.steps;
        lev_model_free(&m);
        return res.wall_s;
    }
}

static double median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof t[0], cmp_double);
    return t[n / 2];
}

int main(int argc, char **argv)
{
    const char *build = argc > 1 ? argv[1] : "build";
    int reps = argc > 2 ? atoi(argv[2]) : 3;
    if (reps < 1 || reps > MAX_REPS)
        reps = 3;
    char root[PATH_MAX], bdir[PATH_MAX];
    if (!realpath(".", root) || !realpath(build, bdir)) {
        fprintf(stderr, "bench: %s: not found\n", build);
        return 1;
    }
    char lib[PATH_MAX + 64], cmd[PATH_MAX + 64];
    snprintf(lib, sizeof lib, "input.library=%s/examples/controllers/pid_plugin.so", bdir);
    snprintf(cmd, sizeof cmd, "input.command=[%s/examples/controllers/echo_controller]", bdir);
    const char *base[] = {"input.sample_period=0.001", "duration=60"};
    const char *plug[] = {base[0], base[1], "input.type=plugin", lib,
                          "input.params={kp: 3.14, ki: 1.68, kd: 1.86, tf: 0.005, "
                          "u0: 3.207529380855116, v_max: 9}"};
    const char *ext[] = {base[0], base[1], "input.type=external", cmd, "input.timeout=5"};
    long steps = 0;
    /* interleaved, so that a change of the machine's load hits all three */
    double tp[MAX_REPS], tq[MAX_REPS], te[MAX_REPS];
    for (int r = 0; r < reps; r++) {
        tp[r] = run_once(base, 2, &steps);
        tq[r] = run_once(plug, 5, &steps);
        te[r] = run_once(ext, 4, &steps);
        if (tp[r] < 0 || tq[r] < 0 || te[r] < 0)
            return 1;
    }
    double t_pid = median(tp, reps), t_plug = median(tq, reps), t_ext = median(te, reps);
    char title[80];
    snprintf(title, sizeof title, "controllers (a sample every 1 ms, median of %d)", reps);
    printf("| %-46s | %12s | %10s |\n", title, "steps/s", "vs built-in");
    printf("| %-46s | %12.0f | %10s |\n", "built-in PID", (double)steps / t_pid, "1.00x");
    printf("| %-46s | %12.0f | %9.2fx |\n", "C plugin PID (examples/controllers)", (double)steps / t_plug,
           t_pid / t_plug);
    printf("| %-46s | %12.3f | %10s |\n", "plugin extra cost per sample (us)",
           1e6 * (t_plug - t_pid) / (double)steps, "");
    printf("| %-46s | %12s | %10s |\n", "external process (C echo_controller)", "round trips/s",
           "target");
    printf("| %-46s | %12.0f | %10s |\n", "one line each way per sample", (double)steps / t_ext,
           (double)steps / t_ext >= 20000 ? ">= 20 000" : "MISSED");
    fflush(stdout);
    /* Python: levitator.Simulation.step, 200 000 calls, best of reps */
    char py[3 * PATH_MAX + 900];
    snprintf(py, sizeof py,
             "LEVITATOR_LIB='%s/liblevitator.so' PYTHONPATH='%s/python' /usr/bin/python3 -c '"
             "import levitator, time\n"
             "best = 0\n"
             "for r in range(%d):\n"
             "    sim = levitator.Simulation(\"scenes/hover.yaml\", set={\"duration\": 1000})\n"
             "    sim.reset(); step = sim.step; t0 = time.perf_counter()\n"
             "    for _ in range(200000): step(3.2)\n"
             "    best = max(best, 200000 / (time.perf_counter() - t0))\n"
             "print(\"| %%-46s | %%12.0f | %%10s |\" %% (\"Python Simulation.step (ctypes, 200 000 calls)\", best,"
             " \">= 100 000\" if best >= 100000 else \"MISSED\"))'",
             bdir, root, reps);
    printf("| %-46s | %12s | %10s |\n", "Python bindings (hover.yaml at 3.2 V, dt 1 ms)", "steps/s", "target");
    fflush(stdout);
    if (system(py) != 0)
        fprintf(stderr, "bench: the Python row failed\n");
    return 0;
}
