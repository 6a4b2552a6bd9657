/* Physics benchmark: steps per second of a scene (default scenes/wall_contact.yaml,
 * 60 s at 1 ms) with no output and with a CSV row at every step, median of 5.
 * Usage: bench_physics [SCENE] [REPEATS] */
#include "run/run_csv.h"
#include "levitator/scene.h"
#include "run/run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int observe_csv(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err; (void)n;
    return lev_csv_observe(ctx, s);
}

/* Median wall time of `reps` runs; with_csv writes every step to csv_path. */
static double timed(const LevModel *m, int reps, const char *csv_path, long *steps)
{
    double t[16];
    char err[512];
    for (int r = 0; r < reps; r++) {
        LevCsvWriter w;
        LevObserver obs = {&w, observe_csv};
        int n_obs = 0;
        if (csv_path) {
            if (lev_csv_create(&w, m, csv_path, err, sizeof err) != 0) {
                fprintf(stderr, "bench: %s\n", err);
                exit(1);
            }
            n_obs = 1;
        }
        LevRunResult res;
        double t0 = lev_wall_seconds();
        if (lev_run(m, &obs, n_obs, NULL, &res, err, sizeof err) != 0) {
            fprintf(stderr, "bench: %s\n", err);
            exit(1);
        }
        if (csv_path && lev_csv_finish(&w, err, sizeof err) != 0) {
            fprintf(stderr, "bench: %s\n", err);
            exit(1);
        }
        t[r] = lev_wall_seconds() - t0;   /* CSV commit included */
        *steps = res.steps;
    }
    qsort(t, (size_t)reps, sizeof t[0], cmp_double);
    return t[reps / 2];
}

int main(int argc, char **argv)
{
    const char *scene = argc > 1 ? argv[1] : "scenes/wall_contact.yaml";
    int reps = argc > 2 ? atoi(argv[2]) : 5;
    if (reps < 1 || reps > 16)
        reps = 5;
    char err[1024];
    LevModel m;
    const char *sets[] = {"duration=60", "dt=0.001"};
    if (levs_scene_load(scene, sets, 2, &m, err, sizeof err) != 0) {
        fprintf(stderr, "bench: %s\n", err);
        return 2;
    }
    char csv_path[] = "/tmp/levitator-bench-XXXXXX.csv";
    int fd = mkstemps(csv_path, 4);
    if (fd >= 0)
        close(fd);
    long steps = 0;
    double t_none = timed(&m, reps, NULL, &steps);
    double t_csv = timed(&m, reps, csv_path, &steps);
    remove(csv_path);
    printf("| %-46s | %12s | %10s |\n", "physics (wall_contact.yaml, 60 s, dt 1 ms)", "steps/s", "vs none");
    printf("| %-46s | %12.0f | %10s |\n", "no output (median of 5)", (double)steps / t_none, "1.00x");
    printf("| %-46s | %12.0f | %9.2fx |\n", "CSV every step (median of 5)", (double)steps / t_csv,
           t_csv / t_none);
    lev_model_free(&m);
    return 0;
}
