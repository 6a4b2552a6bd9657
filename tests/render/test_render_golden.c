/* Golden images: hand-built frames rendered at 320x240 and compared with
 * tests/golden/NAME.png by decoded pixels, PSNR >= 40 dB.
 * `test_render_golden --write DIR` regenerates them (make golden). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render_fixture.h"

#include <stdlib.h>

#define GOLDEN_DIR "tests/golden"
#define GOLDEN_W 320
#define GOLDEN_H 240
#define GOLDEN_MIN_PSNR 40.0   /* dB */

typedef struct Golden {
    const char *name;
    double y, x;               /* m: lowest point above the grille, lateral offset */
    unsigned contacts;
    const char *camera;
} Golden;

/* paper geometry: tube length 1 m, inner radius 28.5 mm, sphere radius 25 mm */
static const Golden GOLDEN[] = {
    {"on_grille", 0.0, 0.0, LEV_CONTACT_GRILLE, "split"},
    {"mid_tube", 0.45, 0.0, 0, "split"},
    {"pinned_cap", 1.0 - 0.05, 0.0, LEV_CONTACT_CAP, "split"},
    {"touching_wall", 0.3, 0.0285 - 0.025, LEV_CONTACT_WALL, "track"},
    {"wide", 0.6, 0.0, 0, "wide"},
};
#define N_GOLDEN (int)(sizeof GOLDEN / sizeof GOLDEN[0])

static LevrRenderer *renderer;

static const uint8_t *render_golden(const Golden *g)
{
    static LevrFrame f;
    fixture_frame(&f, g->y, g->x, g->camera);
    f.contacts = g->contacts;
    if (levr_draw(renderer, &f) != 0)
        return NULL;
    return levr_pixels(renderer, NULL, NULL);
}

static double psnr(const uint8_t *a, const uint8_t *b, size_t n_px)
{
    double sse = 0;
    for (size_t i = 0; i < n_px; i++)
        for (int c = 0; c < 3; c++) {
            double e = (double)a[4 * i + c] - (double)b[4 * i + c];
            sse += e * e;
        }
    double mse = sse / (3.0 * (double)n_px);
    return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
}

static void test_golden(void **state)
{
    (void)state;
    for (int k = 0; k < N_GOLDEN; k++) {
        char path[256], err[512];
        snprintf(path, sizeof path, "%s/%s.png", GOLDEN_DIR, GOLDEN[k].name);
        uint8_t *ref = NULL;
        int w = 0, h = 0;
        if (levr_png_read(path, &ref, &w, &h, err, sizeof err) != 0)
            fail_msg("%s (run `make golden`)", err);
        assert_int_equal(w, GOLDEN_W);
        assert_int_equal(h, GOLDEN_H);
        const uint8_t *px = render_golden(&GOLDEN[k]);
        assert_non_null(px);
        double p = psnr(px, ref, (size_t)w * (size_t)h);
        print_message("%s: PSNR %.2f dB\n", GOLDEN[k].name, p);
        assert_true(p >= GOLDEN_MIN_PSNR);
        /* and the images differ from each other: the check can fail */
        if (k > 0) {
            uint8_t *other = NULL;
            snprintf(path, sizeof path, "%s/%s.png", GOLDEN_DIR, GOLDEN[k - 1].name);
            assert_int_equal(levr_png_read(path, &other, &w, &h, err, sizeof err), 0);
            assert_true(psnr(px, other, (size_t)w * (size_t)h) < GOLDEN_MIN_PSNR);
            free(other);
        }
        free(ref);
    }
}

static int setup(void **state)
{
    (void)state;
    LevRenderSpec spec = {.width = GOLDEN_W, .height = GOLDEN_H, .fps = 30, .msaa = 4, .camera = "split"};
    char err[256];
    renderer = levr_create(&spec, err, sizeof err);
    if (!renderer)
        fprintf(stderr, "test_render_golden: %s\n", err);
    return renderer ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    levr_destroy(renderer);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "--write")) {
        if (setup(NULL) != 0)
            return 1;
        for (int k = 0; k < N_GOLDEN; k++) {
            char path[512], err[512];
            snprintf(path, sizeof path, "%s/%s.png", argv[2], GOLDEN[k].name);
            const uint8_t *px = render_golden(&GOLDEN[k]);
            if (!px || levr_png_write(path, px, GOLDEN_W, GOLDEN_H, err, sizeof err) != 0) {
                fprintf(stderr, "test_render_golden: %s\n", px ? err : levr_last_error(renderer));
                return 1;
            }
            fprintf(stderr, "golden: wrote %s\n", path);
        }
        teardown(NULL);
        return 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
