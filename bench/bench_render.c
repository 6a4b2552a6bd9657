/* Renderer benchmark: frames/s at 640x480 with 4x MSAA, split
 * camera, with LP_NUM_THREADS = 1 and 2 (median of 3 runs of 200 frames of a
 * sphere sweeping the whole tube, grille to cap), and the wall time of
 * `levitator run scenes/default.yaml --set duration=10 --video x.mp4` end
 * to end (10 s, 30 fps, 640x480: physics, render, encode), median of 3.
 * Prints markdown rows like bench_physics.
 * Usage: bench_render [LEVITATOR_BINARY]      (the table)
 *        bench_render --fps                    (one fps figure, for the table) */
#include "levitator/render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A sphere sweeping 0 .. 0.94 m (both tube ends in the close-up) with a
 * plausible HUD. */
static void frame_at(const LevModel *m, LevrHistory *h, LevrFrame *f, double t)
{
    LevSample s;
    memset(&s, 0, sizeof s);
    s.t = t;
    s.v = 3.2 + 0.8 * sin(2 * t);
    s.omega = 490 + 60 * sin(2 * t);
    s.y = 0.47 - 0.47 * cos(0.9 * t);
    s.pos[1] = s.y + m->p.radius;
    s.quat[0] = 1;
    s.fan_angle = fmod(s.omega * t, 2 * M_PI);
    s.setpoint = NAN;
    levr_history_push(h, t, s.y, s.v);
    levr_frame_fill(m, &s, f);
    levr_history_fill(h, f);
}

/* Frames/s of one 200-frame run (after a warm-up frame: shader compile). */
static double fps_run(void)
{
    LevModel m;
    lev_model_default(&m);   /* 640x480, 30 fps, 4x MSAA, split */
    char err[512];
    static LevrFrame f;
    static LevrHistory h;
    LevrRenderer *r = levr_create(&m.render, err, sizeof err);
    if (!r) {
        fprintf(stderr, "bench_render: %s\n", err);
        exit(1);
    }
    levr_history_init(&h, 5);
    frame_at(&m, &h, &f, 0);
    levr_draw(r, &f);
    double t0 = now();
    for (int k = 0; k < 200; k++) {
        frame_at(&m, &h, &f, k / 30.0);
        if (levr_draw(r, &f) != 0) {
            fprintf(stderr, "bench_render: %s\n", levr_last_error(r));
            exit(1);
        }
    }
    double fps = 200 / (now() - t0);
    levr_destroy(r);
    return fps;
}

/* Median fps of 3 runs in a child with LP_NUM_THREADS = n (llvmpipe reads
 * it once per process). */
static double fps_threads(const char *self, int n)
{
    double v[3];
    for (int k = 0; k < 3; k++) {
        char cmd[4200];
        snprintf(cmd, sizeof cmd, "LP_NUM_THREADS=%d '%s' --fps", n, self);
        FILE *p = popen(cmd, "r");
        if (!p || fscanf(p, "%lf", &v[k]) != 1) {
            fprintf(stderr, "bench_render: %s failed\n", cmd);
            exit(1);
        }
        pclose(p);
    }
    qsort(v, 3, sizeof *v, cmp);
    return v[1];
}

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--fps")) {
        printf("%.2f\n", fps_run());
        return 0;
    }
    const char *cli = argc > 1 ? argv[1] : "build/levitator";
    double f1 = fps_threads(argv[0], 1), f2 = fps_threads(argv[0], 2);
    char path[64], cmd[4300];
    snprintf(path, sizeof path, "/tmp/bench_render_%ld.mp4", (long)getpid());
    snprintf(cmd, sizeof cmd, "'%s' run scenes/default.yaml --set duration=10 --quiet --video %s",
             cli, path);
    double video[3];
    for (int k = 0; k < 3; k++) {
        double t0 = now();
        if (system(cmd) != 0) {
            fprintf(stderr, "bench_render: %s failed\n", cmd);
            return 1;
        }
        video[k] = now() - t0;
    }
    unlink(path);
    qsort(video, 3, sizeof *video, cmp);
    printf("| %-46s | %12s | %10s |\n", "render 640x480 4x MSAA split (median of 3)", "frames/s", "target");
    printf("| %-46s | %12.1f | %10s |\n", "LP_NUM_THREADS=1", f1, ">= 100");
    printf("| %-46s | %12.1f | %10s |\n", "LP_NUM_THREADS=2", f2, ">= 100");
    printf("| %-46s | %12s | %10s |\n", "video end to end (median of 3)", "s", "target");
    printf("| %-46s | %12.2f | %10s |\n", "default.yaml 10 s 30 fps 640x480, run --video", video[1], "<= 4");
    return 0;
}
