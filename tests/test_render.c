/* GL tests of the renderer on hand-built frames (no physics):
 * the sphere's pixels sit where its centre projects, and pixels are
 * deterministic (twice in a row; LP_NUM_THREADS = 1 vs 2 in child processes). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render_fixture.h"

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

static LevRenderer *make_renderer(int w, int h)
{
    LevRenderSpec spec = {.width = w, .height = h, .fps = 30, .msaa = 4, .camera = "split"};
    char err[256] = "";
    LevRenderer *r = levr_create(&spec, err, sizeof err);
    if (!r)
        print_error("levr_create: %s\n", err);
    assert_non_null(r);
    return r;
}

/* The white (bright, neutral) pixels within `win` px of (cx, cy): centroid,
 * extents (px, pixel edges). */
typedef struct Blob {
    double mx, my;
    double left, right, top, bottom;
} Blob;

static int is_white(const uint8_t *p)
{
    int lo = p[0], hi = p[0];
    for (int c = 1; c < 3; c++) {
        lo = p[c] < lo ? p[c] : lo;
        hi = p[c] > hi ? p[c] : hi;
    }
    return lo > 140 && hi - lo < 24;
}

/* The connected region of white pixels that contains (sx, sy), limited to
 * `win` px around it (so HUD text or labels elsewhere never count). */
static int white_blob(const uint8_t *px, int w, int h, double cx, double cy, double win, Blob *b)
{
    int x0 = (int)(cx - win), y0 = (int)(cy - win), side = (int)(2 * win) + 1;
    unsigned char *seen = calloc((size_t)side * (size_t)side, 1);
    int *stack = malloc((size_t)side * (size_t)side * sizeof *stack);
    double sx = 0, sy = 0;
    int n = 0, top = 0;
    b->left = b->top = 1e9;
    b->right = b->bottom = -1e9;
    int start = ((int)cy - y0) * side + ((int)cx - x0);
    stack[top++] = start;
    seen[start] = 1;
    while (top > 0) {
        int i = stack[--top], x = x0 + i % side, y = y0 + i / side;
        if (x < 0 || y < 0 || x >= w || y >= h || !is_white(px + 4 * ((size_t)y * (size_t)w + (size_t)x)))
            continue;
        sx += x + 0.5;
        sy += y + 0.5;
        n++;
        b->left = x < b->left ? x : b->left;
        b->right = x + 1 > b->right ? x + 1 : b->right;
        b->top = y < b->top ? y : b->top;
        b->bottom = y + 1 > b->bottom ? y + 1 : b->bottom;
        static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; k++) {
            int xx = x + dx[k] - x0, yy = y + dy[k] - y0;
            if (xx < 0 || yy < 0 || xx >= side || yy >= side || seen[yy * side + xx])
                continue;
            seen[yy * side + xx] = 1;
            stack[top++] = yy * side + xx;
        }
    }
    free(seen);
    free(stack);
    if (n) {
        b->mx = sx / n;
        b->my = sy / n;
    }
    return n;
}

static void check_sphere(LevRenderer *r, const char *camera, int view, double y, double x)
{
    static LevDrawFrame f;
    fixture_frame(&f, y, x, camera);
    assert_int_equal(levr_draw(r, &f), 0);
    int w, h;
    const uint8_t *px = levr_pixels(r, &w, &h);
    double c[3] = {f.sphere_pos[0], f.sphere_pos[1], f.sphere_pos[2]};
    double top[3] = {c[0], c[1] + f.sphere_radius, c[2]};
    double pcx, pcy, ptx, pty;
    assert_int_equal(levr_project(r, &f, view, c, &pcx, &pcy), 0);
    assert_int_equal(levr_project(r, &f, view, top, &ptx, &pty), 0);
    double rad = fabs(pcy - pty);   /* px */
    Blob b = {0, 0, 0, 0, 0, 0};
    /* start a third of a radius above the centre: lit, so white */
    int n = white_blob(px, w, h, pcx, pcy - rad / 3, 1.6 * rad + 2, &b);
    /* most of the disc must be white (its lower part is in the shade): pi r^2 */
    double area = M_PI * rad * rad;
    print_message("%s view %d y=%.3f: centre (%.1f, %.1f), r %.1f px, white %d (disc %.0f), "
                  "centroid (%.1f, %.1f), x %.1f..%.1f, top %.1f\n",
                  camera, view, y, pcx, pcy, rad, n, area, b.mx, b.my, b.left, b.right, b.top);
    assert_true(n > 0.55 * area);
    assert_true(n < 1.2 * area + 10);
    /* The key light comes from above, so the white region is the lit top of
     * the disc: check its horizontal centre and width and its top edge,
     * which lighting does not move. */
    double tol = 1.5 + 0.03 * rad;   /* px */
    assert_true(fabs(b.mx - pcx) < tol);
    assert_true(fabs(0.5 * (b.left + b.right) - pcx) < tol);
    assert_true(fabs(0.5 * (b.right - b.left) - rad) < tol);
    assert_true(fabs(b.top - (pcy - rad)) < tol);
    assert_true(b.my < pcy && b.my > pcy - 0.5 * rad);
}

static void test_sphere_position_split(void **state)
{
    (void)state;
    LevRenderer *r = make_renderer(640, 480);
    double heights[3] = {0.0, 0.35, 0.82};
    for (int k = 0; k < 3; k++) {
        check_sphere(r, "split", LEVR_VIEW_CLOSEUP, heights[k], 0);
        check_sphere(r, "split", LEVR_VIEW_WHOLE, heights[k], 0);
    }
    /* a projected sphere further down in the image is lower in the tube */
    LevDrawFrame *f = malloc(sizeof *f);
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
    LevRenderer *r = make_renderer(480, 360);
    check_sphere(r, "track", LEVR_VIEW_CLOSEUP, 0.5, 0);
    check_sphere(r, "track", LEVR_VIEW_CLOSEUP, 0.1, 0.003);   /* off axis, touching the wall */
    check_sphere(r, "wide", LEVR_VIEW_WHOLE, 0.6, 0);
    check_sphere(r, "wide", LEVR_VIEW_WHOLE, 0.2, 0);
    /* views the layout does not have */
    LevDrawFrame *f = malloc(sizeof *f);
    fixture_frame(f, 0.2, 0, "track");
    double p[3] = {0, 0.2, 0}, x, y;
    assert_int_equal(levr_project(r, f, LEVR_VIEW_WHOLE, p, &x, &y), -1);
    free(f);
    levr_destroy(r);
}

static void test_deterministic_twice(void **state)
{
    (void)state;
    LevRenderer *r = make_renderer(320, 240);
    LevDrawFrame *f = malloc(sizeof *f);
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
    LevRenderer *r = levr_create(&spec, err, sizeof err);
    static LevDrawFrame f;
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
        cmocka_unit_test(test_bad_spec),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
