/* Video and recorder tests: encode a moving sphere, decode the MP4 with
 * libavformat/libavcodec (frame count, size, duration, frames differ);
 * bad settings fail with usage_error and create no file. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <sys/wait.h>
#include <signal.h>

#include "render_fixture.h"
#include "video_check.h"

#include <dirent.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    return make_scratch_dir(tmpdir, sizeof tmpdir, "/tmp/levr_video_XXXXXX");
}

static int teardown(void **state)
{
    (void)state;
    return remove_scratch_dir(tmpdir);
}

static uint8_t *last_luma;   /* the last decoded frame's luma (decode), w * h */

static void decode(const char *path, int *n, int *w, int *h, double *duration, int *n_differ)
{
    free(last_luma);
    last_luma = NULL;
    decode_video(path, n, w, h, duration, n_differ, &last_luma);
}

static void test_video_moving_sphere(void **state)
{
    (void)state;
    char path[300];
    snprintf(path, sizeof path, "%s/move.mp4", tmpdir);
    LevRenderSpec spec = {.width = 320, .height = 240, .fps = 30, .msaa = 4, .camera = "split"};
    char err[512] = "";
    LevrRenderer *r = levr_create(&spec, err, sizeof err);
    assert_non_null(r);
    LevrVideo *v = levr_video_create(path, 320, 240, 30, err, sizeof err);
    assert_non_null(v);
    static LevrFrame f;
    for (int k = 0; k < 30; k++) {
        fixture_frame(&f, 0.1 + 0.02 * k, 0, "split");
        f.t = k / 30.0;
        f.fan_angle = 0.3 * k;
        assert_int_equal(levr_draw(r, &f), 0);
        assert_int_equal(levr_video_observe(v, levr_pixels(r, NULL, NULL), err, sizeof err), 0);
    }
    struct stat st;
    assert_int_not_equal(stat(path, &st), 0);   /* not in place before close */
    assert_int_equal(levr_video_finish(v, err, sizeof err), 0);
    levr_destroy(r);
    assert_int_equal(count_entries(tmpdir), 1);   /* no temp file left */
    int n, w = 0, h = 0, n_differ;
    double dur;
    decode(path, &n, &w, &h, &dur, &n_differ);
    assert_int_equal(n, 30);
    assert_int_equal(w, 320);
    assert_int_equal(h, 240);
    assert_true(fabs(dur - 1.0) < 0.05);   /* 30 frames at 30 fps */
    assert_int_equal(n_differ, 29);
    unlink(path);
}

/* 20 frames of a moving sphere encoded at crf (render.crf) into path; returns its size. */
static long encode_crf(const char *path, int crf)
{
    LevRenderSpec spec = {.width = 320, .height = 240, .fps = 30, .msaa = 4, .camera = "split"};
    char err[512] = "";
    LevrRenderer *r = levr_create(&spec, err, sizeof err);
    assert_non_null(r);
    LevrVideo *v = levr_video_create_crf(path, 320, 240, 30, crf, err, sizeof err);
    assert_non_null(v);
    static LevrFrame f;
    for (int k = 0; k < 20; k++) {
        fixture_frame(&f, 0.1 + 0.02 * k, 0, "split");
        f.t = k / 30.0;
        f.fan_angle = 0.3 * k;
        assert_int_equal(levr_draw(r, &f), 0);
        assert_int_equal(levr_video_observe(v, levr_pixels(r, NULL, NULL), err, sizeof err), 0);
    }
    assert_int_equal(levr_video_finish(v, err, sizeof err), 0);
    levr_destroy(r);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    return (long)st.st_size;
}

static int same_bytes(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    assert_non_null(fa);
    assert_non_null(fb);
    int ca, cb, same = 1;
    do {
        ca = fgetc(fa);
        cb = fgetc(fb);
        if (ca != cb)
            same = 0;
    } while (same && ca != EOF);
    fclose(fa);
    fclose(fb);
    return same;
}

/* Luma PSNR (dB) of the last decoded frame against RGBA pixels, through
 * BT.601 limited range (swscale's default): Y = 16 + (65.481 R + 128.553 G
 * + 24.966 B) / 255. */
static double luma_psnr(const uint8_t *rgba, int w, int h)
{
    double sse = 0;
    for (int i = 0; i < w * h; i++) {
        const uint8_t *p = rgba + 4 * i;
        double y = 16 + (65.481 * p[0] + 128.553 * p[1] + 24.966 * p[2]) / 255;
        double e = y - last_luma[i];
        sse += e * e;
    }
    double mse = sse / (w * h);
    return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
}

/* render.crf: the same frames at the same crf give the same bytes (twice);
 * a higher crf (lower quality) a smaller file that still decodes; a crf
 * outside 0..51 is refused. */
static void test_video_crf(void **state)
{
    (void)state;
    char a[300], b[300], c[300], err[256];
    snprintf(a, sizeof a, "%s/a.mp4", tmpdir);
    snprintf(b, sizeof b, "%s/b.mp4", tmpdir);
    snprintf(c, sizeof c, "%s/c.mp4", tmpdir);
    long na = encode_crf(a, LEV_RENDER_CRF_DEFAULT), nb = encode_crf(b, LEV_RENDER_CRF_DEFAULT);
    long nc = encode_crf(c, 32);
    print_message("crf %d: %ld bytes (twice: %ld); crf 32: %ld bytes\n", LEV_RENDER_CRF_DEFAULT, na, nb, nc);
    assert_true(na == nb && same_bytes(a, b));
    assert_true(nc < na * 3 / 4);
    /* the last frame's source pixels, for the quality of each */
    LevRenderSpec spec = {.width = 320, .height = 240, .fps = 30, .msaa = 4, .camera = "split"};
    LevrRenderer *r = levr_create(&spec, err, sizeof err);
    assert_non_null(r);
    static LevrFrame f;
    fixture_frame(&f, 0.1 + 0.02 * 19, 0, "split");
    f.t = 19 / 30.0;
    f.fan_angle = 0.3 * 19;
    assert_int_equal(levr_draw(r, &f), 0);
    int n, w = 0, h = 0, n_differ;
    double dur;
    decode(a, &n, &w, &h, &dur, &n_differ);
    double qa = luma_psnr(levr_pixels(r, NULL, NULL), w, h);
    decode(c, &n, &w, &h, &dur, &n_differ);
    double qc = luma_psnr(levr_pixels(r, NULL, NULL), w, h);
    levr_destroy(r);
    print_message("last frame luma PSNR: crf %d %.2f dB, crf 32 %.2f dB\n", LEV_RENDER_CRF_DEFAULT, qa, qc);
    assert_int_equal(n, 20);
    assert_true(qa >= 40.0);   /* crisp: text edges survive */
    assert_true(qa > qc + 3);
    free(last_luma);
    last_luma = NULL;
    assert_null(levr_video_create_crf(a, 320, 240, 30, 52, err, sizeof err));
    assert_non_null(strstr(err, "render.crf"));
    unlink(a);
    unlink(b);
    unlink(c);
}

static void expect_usage_error(const LevModel *m, const LevrRecordOptions *o, const char *what)
{
    bool usage = false;
    char err[512] = "";
    LevrRecorder *rec = levr_recorder_create(m, o, &usage, err, sizeof err);
    print_message("%s -> %s\n", what, err);
    assert_null(rec);
    assert_true(usage);
    assert_true(strlen(err) > 0);
    assert_int_equal(count_entries(tmpdir), 0);   /* nothing created */
}

static void test_recorder_bad_settings(void **state)
{
    (void)state;
    LevModel m;
    lev_model_default(&m);
    m.duration = 1.0;
    char video[300], frames[300], snap[300], bad[300];
    snprintf(video, sizeof video, "%s/v.mp4", tmpdir);
    snprintf(frames, sizeof frames, "%s/frames", tmpdir);
    snprintf(snap, sizeof snap, "%s/s.png", tmpdir);
    snprintf(bad, sizeof bad, "%s/no/such/dir/v.mp4", tmpdir);
    LevrRecordOptions o = {.video_path = video, .quiet = true};

    m.render.width = 321;
    expect_usage_error(&m, &o, "odd width");
    m.render.width = 320;
    m.render.height = 240;
    m.render.fps = 0;
    expect_usage_error(&m, &o, "zero fps");
    m.render.fps = 30;
    o.video_path = bad;
    expect_usage_error(&m, &o, "missing folder");
    o.video_path = "/dev/null/v.mp4";   /* a file, not a folder (root may write anywhere) */
    expect_usage_error(&m, &o, "unwritable path");
    o.video_path = NULL;
    o.frames_dir = bad;
    expect_usage_error(&m, &o, "frames in a missing folder");
    o.frames_dir = NULL;
    double t = 2.0;
    const char *paths[1] = {snap};
    o.n_snapshots = 1;
    o.snapshot_t = &t;
    o.snapshot_path = paths;
    expect_usage_error(&m, &o, "snapshot after the end");
    t = 0.5;
    snprintf(m.render.camera, sizeof m.render.camera, "fisheye");
    expect_usage_error(&m, &o, "unknown camera");
    (void)frames;
}

/* A hand-driven run at dt = 10 ms: the recorder writes one PNG per frame time
 * k / fps in [0, duration] and the snapshot, and a video of as many frames. */
static void test_recorder_run(void **state)
{
    (void)state;
    LevModel m;
    lev_model_default(&m);
    m.duration = 0.5;
    m.dt = 0.01;
    m.render.width = 160;
    m.render.height = 120;
    m.render.fps = 20;
    char video[300], frames[300], snap[300];
    snprintf(video, sizeof video, "%s/run.mp4", tmpdir);
    snprintf(frames, sizeof frames, "%s/frames", tmpdir);
    snprintf(snap, sizeof snap, "%s/snap.png", tmpdir);
    double t_snap = 0.25;
    const char *paths[1] = {snap};
    LevrRecordOptions o = {.video_path = video, .frames_dir = frames, .n_snapshots = 1,
                          .snapshot_t = &t_snap, .snapshot_path = paths, .quiet = true};
    bool usage = true;
    char err[512] = "";
    LevrRecorder *rec = levr_recorder_create(&m, &o, &usage, err, sizeof err);
    assert_non_null(rec);
    LevSample s;
    memset(&s, 0, sizeof s);
    s.quat[0] = 1;
    s.setpoint = NAN;
    for (int k = 0; k <= 50; k++) {
        s.t = k * m.dt;
        s.y = 0.3 * s.t;
        s.pos[1] = s.y + m.p.radius;
        assert_int_equal(levr_recorder_observe(rec, &s, err, sizeof err), 0);
    }
    assert_int_equal(levr_recorder_finish(rec, err, sizeof err), 0);
    levr_recorder_destroy(rec);
    assert_int_equal(count_entries(frames), 11);   /* t = 0, 0.05, ..., 0.5 */
    char f10[400];
    snprintf(f10, sizeof f10, "%s/frame_000010.png", frames);
    uint8_t *px = NULL;
    int w, h;
    assert_int_equal(levr_png_read(f10, &px, &w, &h, err, sizeof err), 0);
    assert_int_equal(w, 160);
    assert_int_equal(h, 120);
    free(px);
    assert_int_equal(levr_png_read(snap, &px, &w, &h, err, sizeof err), 0);
    free(px);
    int n, vw = 0, vh = 0, n_differ;
    double dur;
    decode(video, &n, &vw, &vh, &dur, &n_differ);
    assert_int_equal(n, 11);
    assert_int_equal(vw, 160);
    assert_int_equal(count_entries(tmpdir), 3);   /* run.mp4, frames/, snap.png: no temp files */
}

/* `levitator run --video` end to end: the CLI (next to this binary's
 * folder: BUILD/levitator) writes an MP4 that decodes to duration * fps + 1
 * frames of 640x480 and lasts that long; the sphere rises, so frames differ. */
static char cli[600] = "build/levitator";

static void test_cli_video(void **state)
{
    (void)state;
    char video[300], cmd[1400];
    snprintf(video, sizeof video, "%s/cli.mp4", tmpdir);
    snprintf(cmd, sizeof cmd, "'%s' run scenes/default.yaml --quiet --set duration=2 --video '%s'",
             cli, video);
    assert_int_equal(system(cmd), 0);
    int n, w = 0, h = 0, n_differ;
    double dur;
    decode(video, &n, &w, &h, &dur, &n_differ);
    print_message("cli.mp4: %d frames %dx%d, %.3f s, %d consecutive pairs differ\n", n, w, h, dur, n_differ);
    assert_int_equal(n, 2 * 30 + 1);
    assert_int_equal(w, 640);
    assert_int_equal(h, 480);
    assert_true(fabs(dur - 61.0 / 30) < 0.04);
    assert_true(n_differ >= 30);   /* the HUD clock alone changes every frame */
    assert_int_equal(count_entries(tmpdir), 1);   /* no temp file left */
}

/* SIGTERM in the middle of a long video run: exit 143, the MP4 so far
 * finalized and decodable, the CSV flushed, no temporary file left. */
/* Bytes in the files of dir (the run's temporaries while it goes on). */
static long dir_bytes(const char *dir)
{
    long total = 0;
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct dirent *e;
    char path[600];
    struct stat st;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (stat(path, &st) == 0 && S_ISREG(st.st_mode))
            total += (long)st.st_size;
    }
    closedir(d);
    return total;
}

static void test_cli_video_sigterm(void **state)
{
    (void)state;
    char video[300], csv[300];
    snprintf(video, sizeof video, "%s/long.mp4", tmpdir);
    snprintf(csv, sizeof csv, "%s/long.csv", tmpdir);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/dev/null", "w", stderr);
        execl(cli, cli, "run", "scenes/default.yaml", "--set", "duration=600", "--set",
              "render.width=320", "--set", "render.height=240", "--video", video, "--csv", csv,
              (char *)NULL);
        _exit(127);
    }
    /* SIGTERM once the run has made progress, not after a fixed time (a loaded
     * machine renders slowly): about 1 s of simulated time of CSV rows (1000
     * rows of ~120 bytes at dt = 1 ms, 30 frames drawn on the way), at most 120 s */
    for (int k = 0; k < 1200 && dir_bytes(tmpdir) < 150000; k++)
        usleep(100000);
    kill(pid, SIGTERM);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + SIGTERM);
    int n, w = 0, h = 0, n_differ;
    double dur;
    decode(video, &n, &w, &h, &dur, &n_differ);
    print_message("interrupted: %d frames %dx%d, %.3f s\n", n, w, h, dur);
    assert_true(n >= 5);                     /* it had drawn about 30 frames */
    assert_true(n < 600 * 30);
    assert_int_equal(w, 320);
    assert_true(fabs(dur - n / 30.0) < 0.1); /* a whole, playable file */
    FILE *f = fopen(csv, "r");
    assert_non_null(f);
    int lines = 0, c, last = 0;
    while ((c = fgetc(f)) != EOF) {
        lines += c == '\n';
        last = c;
    }
    fclose(f);
    assert_true(lines > 100);
    assert_int_equal(last, '\n');           /* whole rows */
    assert_int_equal(count_entries(tmpdir), 2);   /* the video and the CSV, no temporaries */
}

int main(int argc, char **argv)
{
    find_cli(cli, sizeof cli, argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_cli_video, setup, teardown),
        cmocka_unit_test_setup_teardown(test_cli_video_sigterm, setup, teardown),
        cmocka_unit_test_setup_teardown(test_video_moving_sphere, setup, teardown),
        cmocka_unit_test_setup_teardown(test_video_crf, setup, teardown),
        cmocka_unit_test_setup_teardown(test_recorder_bad_settings, setup, teardown),
        cmocka_unit_test_setup_teardown(test_recorder_run, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
