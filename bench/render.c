/* Renderer benchmark: frames/s at 640x480 with 4x MSAA (median of 3 runs of
 * 200 frames), and the wall time of a 10 s, 30 fps, 640x480 video of a
 * moving sphere (render + encode overlapped), median of 3.
 * Prints rows "bench_render: NAME VALUE UNIT". */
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

static void frame_at(const LevModel *m, LevDrawHistory *h, LevDrawFrame *f, double t)
{
    LevSample s;
    memset(&s, 0, sizeof s);
    s.t = t;
    s.v = 3.2 + 0.8 * sin(2 * t);
    s.omega = 490 + 60 * sin(2 * t);
    s.y = 0.45 + 0.3 * sin(0.9 * t);
    s.pos[1] = s.y + m->p.radius;
    s.quat[0] = 1;
    s.fan_angle = fmod(s.omega * t, 2 * M_PI);
    s.setpoint = NAN;
    lev_draw_history_push(h, t, s.y, s.v);
    lev_draw_frame_fill(m, &s, f);
    lev_draw_history_fill(h, f);
}

int main(void)
{
    LevModel m;
    lev_model_default(&m);   /* 640x480, 30 fps, 4x MSAA, split */
    if (getenv("BENCH_MSAA"))
        m.render.msaa = atoi(getenv("BENCH_MSAA"));
    if (getenv("BENCH_CAMERA"))
        snprintf(m.render.camera, sizeof m.render.camera, "%s", getenv("BENCH_CAMERA"));
    char err[512];
    static LevDrawFrame f;
    static LevDrawHistory h;
    double fps[3], video[3];
    for (int run = 0; run < 3; run++) {
        LevRenderer *r = levr_create(&m.render, err, sizeof err);
        if (!r) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        lev_draw_history_init(&h, 5);
        frame_at(&m, &h, &f, 0);
        levr_draw(r, &f);   /* warm-up: shader compile */
        double t0 = now();
        for (int k = 0; k < 200; k++) {
            frame_at(&m, &h, &f, k / 30.0);
            levr_draw(r, &f);
        }
        fps[run] = 200 / (now() - t0);

        char path[64];
        snprintf(path, sizeof path, "/tmp/bench_render_%ld.mp4", (long)getpid());
        lev_draw_history_init(&h, 5);
        t0 = now();
        LevrVideo *v = levr_video_open(path, 640, 480, 30, err, sizeof err);
        if (!v) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        for (int k = 0; k < 300; k++) {
            frame_at(&m, &h, &f, k / 30.0);
            levr_draw(r, &f);
            if (levr_video_push(v, levr_pixels(r, NULL, NULL), err, sizeof err) != 0)
                return 1;
        }
        if (levr_video_close(v, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        video[run] = now() - t0;
        unlink(path);
        levr_destroy(r);
    }
    qsort(fps, 3, sizeof *fps, cmp);
    qsort(video, 3, sizeof *video, cmp);
    printf("bench_render: render_640x480_msaa4 %.1f fps (target >= 100)\n", fps[1]);
    printf("bench_render: video_10s_30fps_640x480 %.2f s (target <= 4)\n", video[1]);
    return 0;
}
