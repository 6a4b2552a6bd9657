/* The recorder's outputs under hostile conditions, from the CLI: an
 * interrupted run with a snapshot still pending finalizes the MP4 (decoded
 * here with libavformat/libavcodec), and a run that fails at runtime leaves
 * every existing video, snapshot, frame and events file as it was
 * (docs/design.md, Interface contract). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <sys/wait.h>
#include <signal.h>

#include <dirent.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "video_check.h"

static char tmpdir[256];
static char cli[600] = "build/levitator";

static int setup(void **state)
{
    (void)state;
    return make_scratch_dir(tmpdir, sizeof tmpdir, "/tmp/lev_hostile_XXXXXX");
}

static int teardown(void **state)
{
    (void)state;
    return remove_scratch_dir(tmpdir);
}

static void decode(const char *path, int *n, int *w, int *h, double *duration, int *n_differ)
{
    decode_video(path, n, w, h, duration, n_differ, NULL);
}


/* Entries of dir whose name holds ".tmp-" (temporaries left behind). */
static int count_tmp(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        if (strstr(e->d_name, ".tmp-"))
            n++;
    if (d)
        closedir(d);
    return n;
}

static void put_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* The file holds exactly text. */
static void assert_text(const char *path, const char *text)
{
    char buf[256] = "";
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    assert_string_equal(buf, text);
}

/* SIGTERM while a snapshot is still pending (t = 500 s of a 600 s run): exit
 * 143, the MP4 so far playable, whole CSV rows, the events, no snapshot, no
 * temporary.  Before, the pending snapshot failed the commit before the video
 * was finalized and the MP4 was lost. */
static void test_sigterm_pending_snapshot(void **state)
{
    (void)state;
    char video[300], csv[300], ev[300], shot[300];
    snprintf(video, sizeof video, "%s/v.mp4", tmpdir);
    snprintf(csv, sizeof csv, "%s/c.csv", tmpdir);
    snprintf(ev, sizeof ev, "%s/e.csv", tmpdir);
    snprintf(shot, sizeof shot, "%s/s.png", tmpdir);
    char snap[320];
    snprintf(snap, sizeof snap, "500=%s", shot);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/dev/null", "w", stderr);
        execl(cli, cli, "run", "scenes/default.yaml", "--set", "duration=600", "--set",
              "render.width=160", "--set", "render.height=120", "--video", video, "--csv", csv,
              "--events", ev, "--snapshot", snap, (char *)NULL);
        _exit(127);
    }
    /* wait until it renders (its temporaries are there), then 2 s more */
    for (int k = 0; k < 200 && count_tmp(tmpdir) < 4; k++)
        usleep(100000);
    sleep(2);
    kill(pid, SIGTERM);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + SIGTERM);
    int n = 0, w = 0, h = 0, n_differ = 0;
    double dur = 0;
    decode(video, &n, &w, &h, &dur, &n_differ);
    print_message("interrupted with a snapshot pending: %d frames %dx%d, %.3f s\n", n, w, h, dur);
    assert_true(n >= 1);
    assert_int_equal(w, 160);
    assert_true(fabs(dur - n / 30.0) < 0.1);
    struct stat st;
    assert_int_not_equal(stat(shot, &st), 0);      /* never reached: not written */
    assert_int_equal(stat(ev, &st), 0);
    FILE *f = fopen(csv, "r");
    assert_non_null(f);
    int c, last = 0;
    while ((c = fgetc(f)) != EOF)
        last = c;
    fclose(f);
    assert_int_equal(last, '\n');
    assert_int_equal(count_tmp(tmpdir), 0);
    assert_int_equal(count_entries(tmpdir), 3);   /* video, CSV, events */
}

/* A run that fails at runtime (the CSV on /dev/full: ENOSPC at its first
 * flush, after the snapshot time and several frames) leaves the existing
 * video, snapshot, events and frames as they were, and no temporary. */
static void test_failed_run_keeps_outputs(void **state)
{
    (void)state;
    char video[300], ev[300], shot[300], frames[300], frame0[340], snap[320];
    snprintf(video, sizeof video, "%s/v.mp4", tmpdir);
    snprintf(ev, sizeof ev, "%s/e.csv", tmpdir);
    snprintf(shot, sizeof shot, "%s/s.png", tmpdir);
    snprintf(frames, sizeof frames, "%s/frames", tmpdir);
    snprintf(frame0, sizeof frame0, "%s/frame_000000.png", frames);
    snprintf(snap, sizeof snap, "0.05=%s", shot);
    put_file(video, "old video");
    put_file(ev, "old events");
    put_file(shot, "old snapshot");
    assert_int_equal(mkdir(frames, 0777), 0);
    put_file(frame0, "old frame");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/dev/null", "w", stderr);
        execl(cli, cli, "run", "scenes/default.yaml", "--set", "duration=3", "--set",
              "render.width=64", "--set", "render.height=48", "--video", video, "--csv",
              "/dev/full", "--events", ev, "--snapshot", snap, "--frames", frames, "--quiet",
              (char *)NULL);
        _exit(127);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 1);
    assert_text(video, "old video");
    assert_text(ev, "old events");
    assert_text(shot, "old snapshot");
    assert_text(frame0, "old frame");
    assert_int_equal(count_entries(frames), 1);
    assert_int_equal(count_tmp(tmpdir), 0);
    assert_int_equal(count_entries(tmpdir), 4);
}

int main(int argc, char **argv)
{
    find_cli(cli, sizeof cli, argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_sigterm_pending_snapshot, setup, teardown),
        cmocka_unit_test_setup_teardown(test_failed_run_keeps_outputs, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
