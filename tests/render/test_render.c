/* GL tests of the renderer on hand-built frames (no physics):
 * the sphere's pixels sit where its centre projects, and pixels are
 * deterministic (twice in a row; LP_NUM_THREADS = 1 vs 2 in child processes). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render_fixture.h"
#include "sphere_check.h"

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

static void check_sphere(LevrRenderer *r, const char *camera, int view, double y, double x)
{
    static LevrFrame f;
    fixture_frame(&f, y, x, camera);
    assert_int_equal(levr_draw(r, &f), 0);
    int w, h;
    const uint8_t *px = levr_pixels(r, &w, &h);
    assert_sphere_at(r, &f, view, px, w, h);
}

static void test_sphere_position_split(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(640, 480);
    double heights[3] = {0.0, 0.35, 0.82};
    for (int k = 0; k < 3; k++) {
        check_sphere(r, "split", LEVR_VIEW_CLOSEUP, heights[k], 0);
        check_sphere(r, "split", LEVR_VIEW_WHOLE, heights[k], 0);
    }
    /* a projected sphere further down in the image is lower in the tube */
    LevrFrame *f = malloc(sizeof *f);
    fixture_frame(f, 0.2, 0, "split");
    double lo[3] = {0, 0.2, 0}, hi[3] = {0, 0.7, 0}, x0, y0, x1, y1;
    assert_int_equal(levr_project(r, f, LEVR_VIEW_WHOLE, lo, &x0, &y0), 0);
    assert_int_equal(levr_project(r, f, LEVR_VIEW_WHOLE, hi, &x1, &y1), 0);
    assert_true(y0 > y1 + 100);
    free(f);
    levr_destroy(r);
}

static void test_sphere_position_track_wide(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(480, 360);
    check_sphere(r, "track", LEVR_VIEW_CLOSEUP, 0.5, 0);
    check_sphere(r, "track", LEVR_VIEW_CLOSEUP, 0.1, 0.003);   /* off axis, touching the wall */
    check_sphere(r, "wide", LEVR_VIEW_WHOLE, 0.6, 0);
    check_sphere(r, "wide", LEVR_VIEW_WHOLE, 0.2, 0);
    /* views the layout does not have */
    LevrFrame *f = malloc(sizeof *f);
    fixture_frame(f, 0.2, 0, "track");
    double p[3] = {0, 0.2, 0}, x, y;
    assert_int_equal(levr_project(r, f, LEVR_VIEW_WHOLE, p, &x, &y), -1);
    free(f);
    levr_destroy(r);
}

static void test_deterministic_twice(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(320, 240);
    LevrFrame *f = malloc(sizeof *f);
    fixture_frame(f, 0.4, 0, "split");
    assert_int_equal(levr_draw(r, f), 0);
    size_t n = 320 * 240 * 4;
    uint8_t *a = malloc(n);
    memcpy(a, levr_pixels(r, NULL, NULL), n);
    fixture_frame(f, 0.1, 0, "split");   /* something else in between */
    assert_int_equal(levr_draw(r, f), 0);
    assert_memory_not_equal(a, levr_pixels(r, NULL, NULL), n);
    fixture_frame(f, 0.4, 0, "split");
    assert_int_equal(levr_draw(r, f), 0);
    assert_memory_equal(a, levr_pixels(r, NULL, NULL), n);
    free(a);
    free(f);
    levr_destroy(r);
}

/* Child mode (argv: --child THREADS): LP_NUM_THREADS is set before the
 * context exists; the raw pixels go to stdout. */
static int child_main(const char *threads)
{
    setenv("LP_NUM_THREADS", threads, 1);
    LevRenderSpec spec = {.width = 320, .height = 240, .fps = 30, .msaa = 4, .camera = "split"};
    char err[256];
    LevrRenderer *r = levr_create(&spec, err, sizeof err);
    static LevrFrame f;
    fixture_frame(&f, 0.3, 0.002, "split");
    if (!r || levr_draw(r, &f) != 0)
        return 3;
    const uint8_t *p = levr_pixels(r, NULL, NULL);
    size_t n = 320 * 240 * 4;
    int ok = fwrite(p, 1, n, stdout) == n;
    levr_destroy(r);
    return ok ? 0 : 4;
}

/* Re-execute this binary (fork + exec: a process with llvmpipe threads must
 * not go on after a bare fork) and read the child's pixels from a pipe. */
static void render_in_child(const char *threads, uint8_t *out, size_t n)
{
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], 1);
        execl("/proc/self/exe", "test_render", "--child", threads, (char *)NULL);
        _exit(5);
    }
    close(fd[1]);
    size_t got = 0;
    while (got < n) {
        ssize_t k = read(fd[0], out + got, n - got);
        if (k <= 0)
            break;
        got += (size_t)k;
    }
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_int_equal(got, n);
}

static void test_deterministic_threads(void **state)
{
    (void)state;
    size_t n = 320 * 240 * 4;
    uint8_t *a = malloc(n), *b = malloc(n);
    render_in_child("1", a, n);
    render_in_child("2", b, n);
    assert_memory_equal(a, b, n);
    free(a);
    free(b);
}

/* The renderer keeps static layers, skips views that did not change and
 * redraws only the moving parts' rects: none of it may show.  A sequence of
 * frames (sphere rising from the grille through the tube, fan turning,
 * contacts and setpoint coming and going, the camera switching layouts, a
 * frame repeated) drawn by one renderer equals each frame drawn by a fresh
 * renderer, pixel for pixel. */
static void test_history_independent(void **state)
{
    (void)state;
    static const struct { double y, x, fan; unsigned contacts; double setpoint; const char *camera; } seq[] = {
        {0.0, 0, 0.0, LEV_CONTACT_GRILLE, NAN, "split"},
        {0.0, 0, 0.3, LEV_CONTACT_GRILLE, NAN, "split"},     /* only the fan moved */
        {0.0, 0, 0.3, LEV_CONTACT_GRILLE, NAN, "split"},     /* nothing moved */
        {0.02, 0, 0.6, 0, 0.3, "split"},                     /* blob shadow, setpoint */
        {0.12, 0, 0.9, 0, 0.3, "split"},                     /* close-up camera moves, bottom in view */
        {0.35, 0, 1.2, 0, 0.3, "split"},                     /* endless-tube layer */
        {0.36, 0.0035, 1.5, LEV_CONTACT_WALL, NAN, "split"},
        {0.90, 0.0035, 1.5, LEV_CONTACT_WALL, NAN, "track"},  /* camera stopped under the cap: */
        {0.92, 0.0035, 1.5, LEV_CONTACT_WALL, NAN, "track"},  /* the wall ring moves (dirty rects) */
        {0.93, 0.0, 1.5, 0, NAN, "track"},                    /* and is gone */
        {0.5, 0, 1.5, 0, NAN, "wide"},
        {0.5, 0, 1.5, 0, NAN, "split"},
        {0.95, 0, 1.8, LEV_CONTACT_CAP, NAN, "split"},
        {0.95, 0, 1.8, LEV_CONTACT_CAP, NAN, "track"},
        {0.3, 0, 2.1, 0, NAN, "split"},
    };
    int n = (int)(sizeof seq / sizeof seq[0]);
    LevrRenderer *r = make_renderer(320, 240);
    size_t bytes = 320 * 240 * 4;
    uint8_t *a = malloc(bytes);
    static LevrFrame f;
    for (int k = 0; k < n; k++) {
        fixture_frame(&f, seq[k].y, seq[k].x, seq[k].camera);
        f.fan_angle = seq[k].fan;
        f.contacts = seq[k].contacts;
        f.setpoint = seq[k].setpoint;
        assert_int_equal(levr_draw(r, &f), 0);
        memcpy(a, levr_pixels(r, NULL, NULL), bytes);
        LevrRenderer *fresh = make_renderer(320, 240);
        assert_int_equal(levr_draw(fresh, &f), 0);
        const uint8_t *b = levr_pixels(fresh, NULL, NULL);
        size_t diff = 0;
        for (size_t i = 0; i < bytes; i++)
            diff += a[i] != b[i];
        if (diff)
            print_error("frame %d (y %.2f, %s): %zu bytes differ from a fresh renderer\n", k, seq[k].y,
                        seq[k].camera, diff);
        assert_int_equal(diff, 0);
        levr_destroy(fresh);
    }
    free(a);
    levr_destroy(r);
}

/* The EGL backend (surfaceless Mesa) draws the very pixels OSMesa draws. */
static void test_backends_agree(void **state)
{
    (void)state;
    LevRenderSpec spec = {.width = 320, .height = 240, .fps = 30, .msaa = 4, .camera = "split"};
    char err[512] = "";
    static LevrFrame f;
    fixture_frame(&f, 0.3, 0, "split");
    LevrRenderer *a = levr_create_gl(&spec, "osmesa", err, sizeof err);
    assert_non_null(a);
    assert_string_equal(levr_gl_backend(a), "osmesa");
    LevrRenderer *b = levr_create_gl(&spec, "egl", err, sizeof err);
    if (!b)
        fail_msg("EGL backend: %s", err);
    assert_string_equal(levr_gl_backend(b), "egl");
    assert_int_equal(levr_draw(a, &f), 0);
    assert_int_equal(levr_draw(b, &f), 0);
    assert_memory_equal(levr_pixels(a, NULL, NULL), levr_pixels(b, NULL, NULL), 320 * 240 * 4);
    /* and the comparison sees a difference: another frame */
    fixture_frame(&f, 0.6, 0, "split");
    assert_int_equal(levr_draw(b, &f), 0);
    assert_memory_not_equal(levr_pixels(a, NULL, NULL), levr_pixels(b, NULL, NULL), 320 * 240 * 4);
    levr_destroy(a);
    levr_destroy(b);
    assert_null(levr_create_gl(&spec, "vulkan", err, sizeof err));
}

static void test_bad_spec(void **state)
{
    (void)state;
    char err[256] = "";
    LevRenderSpec spec = {.width = 320, .height = 240, .fps = 30, .msaa = 3, .camera = "split"};
    assert_null(levr_create(&spec, err, sizeof err));
    assert_non_null(strstr(err, "msaa"));
    spec.msaa = 4;
    spec.width = 0;
    assert_null(levr_create(&spec, err, sizeof err));
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "--child"))
        return child_main(argv[2]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sphere_position_split),
        cmocka_unit_test(test_sphere_position_track_wide),
        cmocka_unit_test(test_deterministic_twice),
        cmocka_unit_test(test_deterministic_threads),
        cmocka_unit_test(test_history_independent),
        cmocka_unit_test(test_backends_agree),
        cmocka_unit_test(test_bad_spec),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
