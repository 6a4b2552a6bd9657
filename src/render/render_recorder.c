/* The recorder: an observer of a run that renders frames at render.fps (for
 * the video and the PNG sequence) and at snapshot times (see render.h). */
#include "levitator/render.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct LevrRecorder {
    const LevModel *m;
    LevrRecordOptions o;
    LevrRenderer *r;
    LevrVideo *video;
    LevrHistory hist;
    LevrFrame frame;
    long next_frame;        /* index k of the next frame time k / fps */
    long frames_written;
    int *snap_done;         /* per snapshot */
    double last_t;          /* s, time of the frame now in the renderer (NAN: none) */
    int progress;           /* draw a progress bar */
    int last_pct;
};

/* The folder of path is writable ("." when path has no slash). */
static int folder_writable(const char *path, char *dir, size_t n)
{
    snprintf(dir, n, "%s", path);
    char *slash = strrchr(dir, '/');
    if (!slash)
        snprintf(dir, n, ".");
    else if (slash == dir)
        slash[1] = 0;
    else
        *slash = 0;
    struct stat st;
    return stat(dir, &st) == 0 && S_ISDIR(st.st_mode) && access(dir, W_OK | X_OK) == 0;
}

/* A user mistake: fill err, set *usage, return NULL. */
static LevrRecorder *usage_fail(bool *usage, char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
    *usage = true;
    return NULL;
}

LevrRecorder *levr_recorder_create(const LevModel *m, const LevrRecordOptions *o,
                                  bool *usage_error, char *err, size_t err_size)
{
    char dir[4096];
    const LevRenderSpec *rs = &m->render;
    bool moving = o->video_path || o->frames_dir;
    *usage_error = false;
    if (!o->video_path && !o->frames_dir && o->n_snapshots == 0) {
        snprintf(err, err_size, "render: nothing to record");
        *usage_error = true;
        return NULL;
    }
    if (o->gl && !lev_gl_backend_valid(o->gl))
        return usage_fail(usage_error, err, err_size, "--gl: '%s' is not " LEV_GL_BACKENDS, o->gl);
    if (lev_render_spec_check(rs, moving, o->video_path != NULL, err, err_size) != 0) {
        *usage_error = true;
        return NULL;
    }
    if (o->video_path) {
        if (!folder_writable(o->video_path, dir, sizeof dir))
            return usage_fail(usage_error, err, err_size, "%s: folder is missing or not writable", o->video_path);
    }
    if (o->frames_dir) {
        struct stat st;
        if (stat(o->frames_dir, &st) == 0) {
            if (!S_ISDIR(st.st_mode) || access(o->frames_dir, W_OK | X_OK) != 0)
                return usage_fail(usage_error, err, err_size, "%s: not a writable folder", o->frames_dir);
        } else if (!folder_writable(o->frames_dir, dir, sizeof dir)) {
            return usage_fail(usage_error, err, err_size, "%s: cannot create the folder (parent missing or not writable)", o->frames_dir);
        }
    }
    for (int k = 0; k < o->n_snapshots; k++) {
        double t = o->snapshot_t[k];
        if (!(t >= 0 && t <= m->duration + 0.5 * m->dt)) {
            snprintf(err, err_size, "--snapshot %g=%s: time is outside [0, %g] s", t, o->snapshot_path[k], m->duration);
            *usage_error = true;
            return NULL;
        }
        if (!folder_writable(o->snapshot_path[k], dir, sizeof dir))
            return usage_fail(usage_error, err, err_size, "%s: folder is missing or not writable", o->snapshot_path[k]);
    }

    LevrRecorder *rec = calloc(1, sizeof *rec);
    if (rec)
        rec->snap_done = calloc((size_t)(o->n_snapshots > 0 ? o->n_snapshots : 1), sizeof *rec->snap_done);
    if (!rec || !rec->snap_done) {
        free(rec);
        snprintf(err, err_size, "render: out of memory");
        return NULL;
    }
    rec->m = m;
    rec->o = *o;
    rec->last_t = NAN;
    rec->last_pct = -1;
    levr_history_init(&rec->hist, rs->chart.window > 0 ? rs->chart.window : LEV_HISTORY_WINDOW);
    rec->r = levr_create_gl(rs, o->gl, err, err_size);
    if (!rec->r) {
        levr_recorder_destroy(rec);
        return NULL;
    }
    if (o->frames_dir && mkdir(o->frames_dir, 0777) != 0 && errno != EEXIST) {
        snprintf(err, err_size, "%s: cannot create the folder: %s", o->frames_dir, strerror(errno));
        levr_recorder_destroy(rec);
        return NULL;
    }
    if (o->video_path) {
        rec->video = levr_video_create_crf(o->video_path, rs->width, rs->height, rs->fps, rs->crf,
                                           err, err_size);
        if (!rec->video) {
            levr_recorder_destroy(rec);
            return NULL;
        }
    }
    rec->progress = o->video_path && !o->quiet && isatty(2);
    return rec;
}

static int render_sample(LevrRecorder *rec, const LevSample *s, char *err, size_t err_size)
{
    if (rec->last_t == s->t)
        return 0;   /* the renderer already holds this sample's picture */
    levr_frame_fill(rec->m, s, &rec->frame);
    levr_history_fill(&rec->hist, &rec->frame);
    if (levr_draw(rec->r, &rec->frame) != 0) {
        snprintf(err, err_size, "%s", levr_last_error(rec->r));
        return -1;
    }
    rec->last_t = s->t;
    return 0;
}

static void progress(LevrRecorder *rec, double t)
{
    if (!rec->progress)
        return;
    int pct = (int)(100 * t / (rec->m->duration > 0 ? rec->m->duration : 1));
    if (pct > 100)
        pct = 100;
    if (pct == rec->last_pct)
        return;
    rec->last_pct = pct;
    char bar[41];
    int n = pct * 40 / 100;
    for (int k = 0; k < 40; k++)
        bar[k] = k < n ? '#' : '.';
    bar[40] = 0;
    fprintf(stderr, "\rrender: [%s] %3d%%  t = %.2f s  frames %ld", bar, pct, t, rec->frames_written);
    fflush(stderr);
}

int levr_recorder_observe(LevrRecorder *rec, const LevSample *s, char *err, size_t err_size)
{
    double half = 0.5 * rec->m->dt;
    levr_history_push_sample(&rec->hist, s);
    if (rec->video || rec->o.frames_dir) {
        double fps = rec->m->render.fps;
        /* every frame time k / fps reached by this sample (several when fps > 1 / dt) */
        while (s->t >= rec->next_frame / fps - half) {
            if (render_sample(rec, s, err, err_size) != 0)
                return -1;
            int w, h;
            const uint8_t *px = levr_pixels(rec->r, &w, &h);
            if (rec->video && levr_video_observe(rec->video, px, err, err_size) != 0)
                return -1;
            if (rec->o.frames_dir) {
                char path[4200];
                snprintf(path, sizeof path, "%s/frame_%06ld.png", rec->o.frames_dir, rec->next_frame);
                if (levr_png_write(path, px, w, h, err, err_size) != 0)
                    return -1;
            }
            rec->next_frame++;
            rec->frames_written++;
        }
        progress(rec, s->t);
    }
    for (int k = 0; k < rec->o.n_snapshots; k++) {
        if (rec->snap_done[k] || s->t < rec->o.snapshot_t[k] - half)
            continue;
        if (render_sample(rec, s, err, err_size) != 0)
            return -1;
        int w, h;
        const uint8_t *px = levr_pixels(rec->r, &w, &h);
        if (levr_png_write(rec->o.snapshot_path[k], px, w, h, err, err_size) != 0)
            return -1;
        rec->snap_done[k] = 1;
    }
    return 0;
}

int levr_recorder_finish(LevrRecorder *rec, char *err, size_t err_size)
{
    if (rec->progress) {
        rec->last_pct = -1;
        progress(rec, rec->m->duration);
        fputc('\n', stderr);
    }
    for (int k = 0; k < rec->o.n_snapshots; k++)
        if (!rec->snap_done[k]) {
            snprintf(err, err_size, "%s: the run ended before t = %g s", rec->o.snapshot_path[k],
                     rec->o.snapshot_t[k]);
            return -1;
        }
    if (rec->video) {
        LevrVideo *v = rec->video;
        rec->video = NULL;
        if (levr_video_finish(v, err, err_size) != 0)
            return -1;
    }
    return 0;
}

void levr_recorder_destroy(LevrRecorder *rec)
{
    if (!rec)
        return;
    levr_video_abort(rec->video);
    levr_destroy(rec->r);
    free(rec->snap_done);
    free(rec);
}
