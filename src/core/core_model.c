/* The `paper` preset and the defaults of every scene key. */
#include "levitator/model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void lev_params_paper(LevParams *p)
{
    /* Paper eq. 25:
     *   di/dt = 1000 v - 5800 i - 3.8 w      -> 1/L = 1000, R/L = 5800, k/L = 3.8
     *   dw/dt = 4810.12 i - 2.3 w            -> k/J = 4810.12, b/J = 2.3
     *   dv/dt = 4.12e-5 w^2 - 11.2295 |v| v - 9.81  -> C/m, B/m
     * The coefficients are reproduced exactly when the step divides by the
     * same numbers back (tests check this to double precision). */
    p->L = 1e-3;
    p->R = 5800.0 * p->L;          /* 5.8 ohm */
    p->k = 3.8 * p->L;             /* 0.0038 V s/rad */
    p->J = p->k / 4810.12;         /* about 7.9e-7 kg m^2 */
    p->b = 2.3 * p->J;             /* N m s */
    p->v_max = 9.0;
    p->i_max = 0.0;
    p->m = 0.002;
    p->C = 4.12e-5 * p->m;         /* 8.24e-8 N s^2 */
    p->B = 11.2295 * p->m;         /* 0.022459 kg/m */
    p->radius = 0.025;
    p->restitution = 0.3;
    p->friction = 0.2;
    p->tube_length = 1.0;
    p->tube_radius = 0.0285;
    p->g = 9.81;
}

void lev_model_default(LevModel *m)
{
    memset(m, 0, sizeof *m);
    snprintf(m->source, sizeof m->source, "<default>");
    snprintf(m->preset, sizeof m->preset, "paper");
    lev_params_paper(&m->p);
    m->duration = 10.0;
    m->dt = 1e-3;
    m->seed = 1;
    m->input.type = LEV_INPUT_CONSTANT;
    m->input.sample_period = 0.01;
    m->input.anti_windup = LEV_AW_CLAMP;
    m->input.tracking_time = 0.1;
    m->input.d_filter = 0.02;
    m->input.r = 1.0;
    m->input.observer_speed = 3.0;
    m->input.timeout = 1.0;
    m->sensor.range_min = 0.0;
    m->sensor.range_max = 2.0;
    m->dist_interval = 0.05;
    m->render.width = 640;
    m->render.height = 480;
    m->render.fps = 30.0;
    m->render.msaa = 4;
    snprintf(m->render.camera, sizeof m->render.camera, "split");
    m->render.crf = LEV_RENDER_CRF_DEFAULT;
    m->render.chart.window = 5.0;
}

void lev_model_free(LevModel *m)
{
    free(m->input.steps);
    free(m->input.train);
    free(m->input.file);
    free(m->input.samples);
    free(m->input.setpoints);
    free(m->input.library);
    free(m->input.params);
    for (int k = 0; k < m->input.n_command; k++)
        free(m->input.command[k]);
    free(m->input.command);
    m->input.library = m->input.params = NULL;
    m->input.command = NULL;
    m->input.n_command = 0;
    m->input.steps = m->input.train = m->input.samples = m->input.setpoints = NULL;
    m->input.file = NULL;
    m->input.n_steps = m->input.n_train = m->input.n_samples = m->input.n_setpoints = 0;
    lev_textlist_free(&m->expect);
}

void lev_textlist_free(LevTextList *l)
{
    for (int k = 0; k < l->n; k++)
        free(l->text[k]);
    free(l->text);
    free(l->line);
    l->text = NULL;
    l->line = NULL;
    l->n = 0;
}

LevEquilibrium lev_equilibrium(const LevParams *p)
{
    LevEquilibrium e;
    e.omega = sqrt(p->g * p->m / p->C);   /* C w^2 = m g */
    e.i_a = p->b * e.omega / p->k;        /* k i = b w */
    e.v = p->R * e.i_a + p->k * e.omega;  /* v = R i + k w */
    return e;
}

long lev_run_steps(const LevModel *m)
{
    /* the last sample is at the largest n dt <= duration (1e-9 relative slack
     * for rounding: 10 s at 1 ms is 10000 steps, 0.5 s at 3 ms is 166) */
    return (long)floor(m->duration / m->dt * (1.0 + 1e-9));
}

int lev_render_spec_check(const LevRenderSpec *rs, bool moving, bool video, char *err,
                          size_t err_size)
{
    if (rs->width < LEV_RENDER_MIN_PX || rs->height < LEV_RENDER_MIN_PX ||
        rs->width > LEV_RENDER_MAX_PX || rs->height > LEV_RENDER_MAX_PX) {
        snprintf(err, err_size, "render.width/height: %dx%d is outside %d..%d px", rs->width,
                 rs->height, LEV_RENDER_MIN_PX, LEV_RENDER_MAX_PX);
        return -1;
    }
    if (rs->msaa != 0 && rs->msaa != 1 && rs->msaa != 2 && rs->msaa != 4) {
        snprintf(err, err_size, "render.msaa: %d is not 0, 1, 2 or 4", rs->msaa);
        return -1;
    }
    const char *c = rs->camera;
    if (c[0] && strcmp(c, "split") && strcmp(c, "track") && strcmp(c, "wide")) {
        snprintf(err, err_size, "render.camera: '%s' is not split, track or wide", c);
        return -1;
    }
    if (moving && !(rs->fps > 0 && rs->fps <= LEV_RENDER_MAX_FPS)) {
        snprintf(err, err_size, "render.fps: %g must be in (0, %g]", rs->fps, LEV_RENDER_MAX_FPS);
        return -1;
    }
    const LevChartSpec *ch = &rs->chart;
    if (ch->n_left_range == 2 && !(ch->left_range[0] < ch->left_range[1])) {
        snprintf(err, err_size, "render.chart.left_range: [%g, %g] needs min < max",
                 ch->left_range[0], ch->left_range[1]);
        return -1;
    }
    if (ch->n_right_range == 2 && !(ch->right_range[0] < ch->right_range[1])) {
        snprintf(err, err_size, "render.chart.right_range: [%g, %g] needs min < max",
                 ch->right_range[0], ch->right_range[1]);
        return -1;
    }
    if (ch->window < 0 || ch->window > 3600 || rs->crf < 0 || rs->crf > 51) {
        snprintf(err, err_size, "render.chart.window/render.crf: %g s, %d outside 0..3600 s, 0..51",
                 ch->window, rs->crf);
        return -1;
    }
    if (video && (rs->width % 2 || rs->height % 2)) {
        snprintf(err, err_size,
                 "render.width/height: H.264 video needs an even render.width and "
                 "render.height, not %dx%d", rs->width, rs->height);
        return -1;
    }
    return 0;
}

bool lev_gl_backend_valid(const char *name)
{
    return name && (!strcmp(name, "osmesa") || !strcmp(name, "egl") || !strcmp(name, "auto"));
}

double lev_travel_top(const LevParams *p) { return p->tube_length - 2.0 * p->radius; }

int lev_setpoint_unreachable(const LevModel *m)
{
    const double top = lev_travel_top(&m->p);
    for (int k = 0; k < m->input.n_setpoints; k++) {
        double h = m->input.setpoints[k].value;
        if (!(h >= 0.0 && h <= top + 1e-12))   /* (NaN fails too) */
            return k;
    }
    return -1;
}
