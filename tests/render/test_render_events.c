/* Short events reach the video: in scenes/default.yaml
 * the sphere bounces off the cap for 2 ms (4.364-4.366 s) and off the
 * grille for 2 ms (5.597-5.599 s), both between two frames at 30 fps.  The
 * frame after each (frame 131 at 131/30 = 4.3667 s, frame 168 at 5.6 s)
 * lights the badge of that contact; the frame before does not; the chart
 * sample that holds the bounce carries its bit.  Checked first on the draw
 * data (levr_span_*, levr_history_*: no GL), with the contact times taken
 * from the run's own samples, then on the pixels of frame 131 written by
 * the recorder (--frames): the HUD has the red of a lit badge that the same
 * sample drawn without the interval's events lacks. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render/render_internal.h"
#include "levitator/scene.h"
#include "run/run.h"
#include "overlay_pixels.h"
#include "record_fixture.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { NF = 200 };   /* frames kept (6 s at 30 fps: 181) */

typedef struct Watch {
    const LevModel *m;
    LevrSpan span;
    LevrHistory hist;
    long next;            /* next frame index */
    double prev_t;        /* s, time of the previous frame */
    unsigned lit[NF];     /* contacts of frame k with the interval's events */
    unsigned now[NF];     /* contacts of frame k's sample alone */
    unsigned chart[NF];   /* OR of the chart samples' events in frame k's interval */
    double cap_t0, cap_t1, gr_t0, gr_t1;   /* s, first bounce seen on each, from samples */
    int done_cap, done_gr;
    LevSample s131;       /* the sample of frame 131 */
    LevrRecorder *rec;    /* NULL: data only */
} Watch;

static int observe(void *ctx, const LevSample *s, char *err, size_t n)
{
    Watch *w = ctx;
    double fps = w->m->render.fps, half = 0.5 * w->m->dt;
    /* the bounces, straight from the samples: the first run of cap
     * contact, and the first run of grille contact after it (the first and
     * last sample times of each run) */
    int cap = (s->contacts & LEV_CONTACT_CAP) != 0, gr = (s->contacts & LEV_CONTACT_GRILLE) != 0;
    if (cap && !(w->cap_t0 > 0))
        w->cap_t0 = s->t;
    if (cap && w->cap_t0 > 0 && w->done_cap == 0)
        w->cap_t1 = s->t;
    if (!cap && w->cap_t0 > 0)
        w->done_cap = 1;
    if (gr && w->done_cap && !(w->gr_t0 > 0))
        w->gr_t0 = s->t;
    if (gr && w->gr_t0 > 0 && w->done_gr == 0)
        w->gr_t1 = s->t;
    if (!gr && w->gr_t0 > 0)
        w->done_gr = 1;
    levr_span_push(&w->span, s);
    levr_history_push_sample(&w->hist, s);
    while (s->t >= w->next / fps - half && w->next < NF) {
        static LevrFrame f;
        levr_frame_fill(w->m, s, &f);
        w->now[w->next] = f.contacts;
        levr_span_apply(&w->span, w->prev_t, &f);
        w->lit[w->next] = f.contacts;
        levr_history_fill(&w->hist, &f);
        for (int k = 0; k < f.n_history; k++)
            if (f.hist_t[k] > w->prev_t)
                w->chart[w->next] |= f.hist_ev[k];
        if (w->next == 131)
            w->s131 = *s;
        w->prev_t = s->t;
        w->next++;
    }
    return w->rec ? levr_recorder_observe(w->rec, s, err, n) : 0;
}

/* A watch of a run of m from its first sample, without a recorder. */
static void watch_init(Watch *w, const LevModel *m)
{
    memset(w, 0, sizeof *w);
    w->m = m;
    w->prev_t = -INFINITY;
    levr_span_init(&w->span);
    levr_history_init(&w->hist, LEV_HISTORY_WINDOW);
}

static void load_default(LevModel *m, const char *duration)
{
    char err[1024];
    const char *sets[] = {duration};
    if (levs_scene_load("scenes/default.yaml", sets, 1, m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(m->render.fps == 30);
}

static void test_bounces_in_draw_data(void **state)
{
    (void)state;
    static LevModel m;
    load_default(&m, "duration=6");
    static Watch w;
    watch_init(&w, &m);
    LevObserver obs = {&w, observe};
    LevRunResult res;
    char err[1024];
    if (lev_run(&m, &obs, 1, NULL, &res, err, sizeof err) != 0)
        fail_msg("%s", err);
    print_message("cap bounce %.4f-%.4f s, grille bounce %.4f-%.4f s\n", w.cap_t0, w.cap_t1,
                  w.gr_t0, w.gr_t1);
    /* the case to test: both bounces shorter than a frame and between
     * frames 130 | 131 and 167 | 168 */
    assert_true(w.cap_t0 > 130 / 30.0 && w.cap_t1 > w.cap_t0 && w.cap_t1 <= 131 / 30.0 + 1e-9);
    assert_true(w.gr_t0 > 167 / 30.0 && w.gr_t1 > w.gr_t0 && w.gr_t1 <= 168 / 30.0 + 1e-9);
    /* the frame's own sample misses them (what the video showed before) */
    assert_false(w.now[131] & LEV_CONTACT_CAP);
    assert_false(w.now[168] & LEV_CONTACT_GRILLE);
    /* the frame after each bounce shows it, the frames around it do not */
    assert_true(w.lit[131] & LEV_CONTACT_CAP);
    assert_false(w.lit[130] & LEV_CONTACT_CAP);
    assert_true(w.lit[168] & LEV_CONTACT_GRILLE);
    assert_false(w.lit[167] & LEV_CONTACT_GRILLE);
    /* every frame whose interval holds a cap or grille contact (from the
     * samples' times) lights it, and no other: the first cap bounce's frame
     * is the only one lit for the cap between 4.0 and 4.4 s */
    for (int k = 120; k < 132; k++)
        assert_int_equal((w.lit[k] & LEV_CONTACT_CAP) != 0, k == 131);
    /* the chart: the samples of frame 131's interval carry the cap bit */
    assert_true(w.chart[131] & LEVR_EV_CAP);
    assert_true(w.chart[168] & LEVR_EV_GRILLE);
    assert_false(w.chart[130] & LEVR_EV_CAP);
    lev_model_free(&m);
}

static void rm_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        char p[600];
        if (e->d_name[0] == '.')
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

/* Frame 131 as the recorder writes it: its HUD has >= 100 red (C_WARN) px
 * more than the same sample drawn from levr_frame_fill alone (the cap badge
 * off). */
static void test_frame131_pixels(void **state)
{
    (void)state;
    static LevModel m;
    load_default(&m, "duration=4.37");
    char dir[256], err[1024];
    snprintf(dir, sizeof dir, "/tmp/test_render_events_%ld", (long)getpid());
    LevrRecordOptions o = {.frames_dir = dir, .quiet = true};
    static Watch w;
    watch_init(&w, &m);
    if (record_run(&m, &o, &w.rec, (LevObserver){&w, observe}, err, sizeof err) != 0)
        fail_msg("%s", err);
    char png[300];
    snprintf(png, sizeof png, "%s/frame_000131.png", dir);
    uint8_t *px = NULL;
    int wd = 0, ht = 0;
    int rc = levr_png_read(png, &px, &wd, &ht, err, sizeof err);
    rm_dir(dir);
    if (rc != 0)
        fail_msg("%s", err);

    LevrRenderer *r = levr_create(&m.render, err, sizeof err);
    assert_non_null(r);
    static LevrFrame f;
    levr_frame_fill(&m, &w.s131, &f);
    assert_false(f.contacts & LEV_CONTACT_CAP);
    assert_int_equal(levr_draw(r, &f), 0);
    const uint8_t *plain = levr_pixels(r, NULL, NULL);
    Layout L;
    levr_make_layout(r, &f, &L);
    int y1 = (int)(L.hud[1] + L.hud[3]);
    int n_frame = count_rgb(px, wd, (int)L.column_x, 0, wd, y1, C_WARN, 3, NULL, NULL);
    int n_plain = count_rgb(plain, wd, (int)L.column_x, 0, wd, y1, C_WARN, 3, NULL, NULL);
    print_message("frame 131 (t = %.4f s): red HUD px %d, its sample alone %d\n", w.s131.t,
                  n_frame, n_plain);
    assert_true(n_frame >= n_plain + 100);
    free(px);
    levr_destroy(r);
    lev_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bounces_in_draw_data),
        cmocka_unit_test(test_frame131_pixels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
