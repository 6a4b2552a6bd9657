/* The recorder: an observer of a run that renders frames at render.fps (for
 * the video and the PNG sequence) and at snapshot times (see render.h). */
#include "levitator/render.h"
#include "util/util_clock.h"
#include "util/util_outfile.h"
#include "util/util_png.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <limits.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

struct LevrRecorder {
    const LevModel *m;
    LevrRecordOptions o;
    LevrRenderer *r;
    LevrVideo *video;
    LevrHistory hist;
    LevrSpan span;          /* when each event was last seen (every step) */
    double prev_frame_t;    /* s, time of the last video frame (-inf: none yet) */
    LevrFrame frame;
    long next_frame;        /* index k of the next frame time k / fps */
    long frames_written;
    int *snap_done;         /* per snapshot */
    /* Every output is written to a temporary and renamed only when the run
     * ended well or was interrupted (levr_recorder_prepare, _commit): a failed
     * run leaves every existing snapshot, frame and video as it was. */
    LevOutPath *snap_out;   /* per snapshot: its temporary file, made at create */
    char frames_tmp[4200];  /* the frames' temporary folder beside frames_dir ("" none) */
    bool sealed;            /* levr_recorder_prepare succeeded */
    double last_t;          /* s, time of the frame now in the renderer (NAN: none) */
    int progress;           /* draw a progress bar */
    double wall0;           /* s, monotonic clock at create, for the ETA */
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
    if ((o->video_path && !*o->video_path) || (o->frames_dir && !*o->frames_dir))
        return usage_fail(usage_error, err, err_size, "%s: an empty file name",
                          o->video_path && !*o->video_path ? "--video" : "--frames");
    if (o->video_path) {
        struct stat vst;
        if (stat(o->video_path, &vst) == 0 && !S_ISREG(vst.st_mode))
            return usage_fail(usage_error, err, err_size, "%s: not a regular file (the video needs one)",
                              o->video_path);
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
    size_t ns = (size_t)(o->n_snapshots > 0 ? o->n_snapshots : 1);
    if (rec) {
        rec->snap_done = calloc(ns, sizeof *rec->snap_done);
        rec->snap_out = calloc(ns, sizeof *rec->snap_out);
    }
    if (!rec || !rec->snap_done || !rec->snap_out) {
        if (rec) {
            free(rec->snap_done);
            free(rec->snap_out);
        }
        free(rec);
        snprintf(err, err_size, "render: out of memory");
        return NULL;
    }
    /* the snapshots' temporary files now: a folder, a device or an empty name
     * is refused before the run (a bad option, exit 2) */
    for (int k = 0; k < o->n_snapshots; k++)
        if (lev_outpath_begin(&rec->snap_out[k], o->snapshot_path[k], false, err, err_size) != 0) {
            *usage_error = true;
            levr_recorder_destroy(rec);
            return NULL;
        }
    rec->m = m;
    rec->o = *o;
    rec->last_t = NAN;
    rec->prev_frame_t = -INFINITY;
    levr_span_init(&rec->span);
    rec->last_pct = -1;
    levr_history_init(&rec->hist, rs->chart.window > 0 ? rs->chart.window : LEV_HISTORY_WINDOW);
    rec->r = levr_create_gl(rs, o->gl, err, err_size);
    if (!rec->r) {
        levr_recorder_destroy(rec);
        return NULL;
    }
    if (o->frames_dir) {
        /* DIR.tmp-XXXXXX beside DIR (its trailing slashes dropped, the name cut
         * to fit NAME_MAX); renamed to DIR, or its frames moved into an
         * existing DIR, by levr_recorder_commit */
        char base[4096];
        snprintf(base, sizeof base, "%s", o->frames_dir);
        size_t bl = strlen(base);
        while (bl > 1 && base[bl - 1] == '/')
            base[--bl] = '\0';
        const char *sl = strrchr(base, '/');
        size_t dl = sl ? (size_t)(sl - base) + 1 : 0;
        size_t nl = bl - dl;
        if (nl + 11 > NAME_MAX)
            nl = NAME_MAX - 11;
        snprintf(rec->frames_tmp, sizeof rec->frames_tmp, "%.*s.tmp-XXXXXX", (int)(dl + nl), base);
        if (!mkdtemp(rec->frames_tmp)) {
            snprintf(err, err_size, "%s: cannot create the folder: %s", o->frames_dir, strerror(errno));
            rec->frames_tmp[0] = '\0';
            levr_recorder_destroy(rec);
            return NULL;
        }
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
    rec->wall0 = lev_wall_seconds();
    return rec;
}

/* Draw the picture of sample s, with every event since t_from lit (s). */
static int render_sample(LevrRecorder *rec, const LevSample *s, double t_from, char *err,
                         size_t err_size)
{
    if (rec->last_t == s->t)
        return 0;   /* the renderer already holds this sample's picture */
    levr_frame_fill(rec->m, s, &rec->frame);
    levr_span_apply(&rec->span, t_from, &rec->frame);
    levr_history_fill(&rec->hist, &rec->frame);
    levr_frame_measured(rec->m, &rec->frame);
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
    /* the time left at the rate so far: a run of days (dt 1e-5 s, duration
     * 1e6 s) says so, and SIGINT stops it with the outputs so far */
    double wall = lev_wall_seconds() - rec->wall0;
    double frac = t / (rec->m->duration > 0 ? rec->m->duration : 1);
    char eta[32] = "";
    if (frac > 0 && frac < 1) {
        double left = wall * (1 - frac) / frac;
        if (left >= 86400)
            snprintf(eta, sizeof eta, "  ETA %.1f d", left / 86400);
        else if (left >= 3600)
            snprintf(eta, sizeof eta, "  ETA %.1f h", left / 3600);
        else
            snprintf(eta, sizeof eta, "  ETA %.0f s", left);
    }
    fprintf(stderr, "\rrender: [%s] %3d%%  t = %.2f s  frames %ld%s   ", bar, pct, t,
            rec->frames_written, eta);
    fflush(stderr);
}

int levr_recorder_observe(LevrRecorder *rec, const LevSample *s, char *err, size_t err_size)
{
    double half = 0.5 * rec->m->dt;
    double fps = rec->m->render.fps > 0 ? rec->m->render.fps : 30;
    levr_history_push_sample(&rec->hist, s);
    levr_span_push(&rec->span, s);
    if (rec->video || rec->o.frames_dir) {
        /* every frame time k / fps reached by this sample (several when fps > 1 / dt);
         * a frame shows the events of every step since the frame before it */
        while (s->t >= rec->next_frame / fps - half) {
            if (render_sample(rec, s, rec->prev_frame_t, err, err_size) != 0)
                return -1;
            rec->prev_frame_t = s->t;
            int w, h;
            const uint8_t *px = levr_pixels(rec->r, &w, &h);
            if (rec->video && levr_video_observe(rec->video, px, err, err_size) != 0)
                return -1;
            if (rec->o.frames_dir) {
                char path[4300], name[4300];
                snprintf(path, sizeof path, "%s/frame_%06ld.png", rec->frames_tmp, rec->next_frame);
                snprintf(name, sizeof name, "%s/frame_%06ld.png", rec->o.frames_dir, rec->next_frame);
                if (lev_png_write_file(path, name, px, w, h, err, err_size) != 0)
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
        /* a snapshot shows what a video frame at its time would: the events
         * of the 1 / fps before it */
        if (render_sample(rec, s, s->t - 1.0 / fps + half, err, err_size) != 0)
            return -1;
        int w, h;
        const uint8_t *px = levr_pixels(rec->r, &w, &h);
        if (lev_png_write_file(lev_outpath_file(&rec->snap_out[k]), rec->o.snapshot_path[k], px, w,
                               h, err, err_size) != 0)
            return -1;
        rec->snap_done[k] = 1;
    }
    return 0;
}

int levr_recorder_prepare(LevrRecorder *rec, bool interrupted, char *err, size_t err_size)
{
    if (rec->progress) {
        rec->last_pct = -1;
        progress(rec, rec->m->duration);
        fputc('\n', stderr);
    }
    for (int k = 0; k < rec->o.n_snapshots; k++) {
        if (rec->snap_done[k])
            continue;
        if (!interrupted) {
            snprintf(err, err_size, "%s: the run ended before t = %g s", rec->o.snapshot_path[k],
                     rec->o.snapshot_t[k]);
            return -1;
        }
        /* interrupted before its time: that snapshot is not taken, and the
         * video and frames so far are still kept */
        lev_outpath_abort(&rec->snap_out[k]);
    }
    if (rec->video && levr_video_seal(rec->video, err, err_size) != 0) {
        rec->video = NULL;   /* sealing failed: freed, its temporary removed */
        return -1;
    }
    rec->sealed = true;
    return 0;
}

/* Remove the frames' temporary folder and what is in it. */
static void frames_tmp_remove(LevrRecorder *rec)
{
    if (!rec->frames_tmp[0])
        return;
    DIR *d = opendir(rec->frames_tmp);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                continue;
            char p[4600];
            snprintf(p, sizeof p, "%s/%s", rec->frames_tmp, e->d_name);
            unlink(p);
        }
        closedir(d);
    }
    rmdir(rec->frames_tmp);
    rec->frames_tmp[0] = '\0';
}

int levr_recorder_commit(LevrRecorder *rec, char *err, size_t err_size)
{
    if (!rec->sealed) {
        snprintf(err, err_size, "render: the recorder was not prepared");
        return -1;
    }
    int rc = 0;
    for (int k = 0; k < rec->o.n_snapshots; k++)
        if (rec->snap_done[k] && rc == 0 && lev_outpath_commit(&rec->snap_out[k], err, err_size) != 0)
            rc = -1;
    if (rc == 0 && rec->frames_tmp[0]) {
        struct stat st;
        if (stat(rec->o.frames_dir, &st) != 0) {
            if (rename(rec->frames_tmp, rec->o.frames_dir) != 0) {
                snprintf(err, err_size, "%s: cannot rename into place: %s", rec->o.frames_dir,
                         strerror(errno));
                rc = -1;
            } else {
                rec->frames_tmp[0] = '\0';
            }
        } else {
            for (long k = 0; rc == 0 && k < rec->next_frame; k++) {
                char from[4300], to[4300];
                snprintf(from, sizeof from, "%s/frame_%06ld.png", rec->frames_tmp, k);
                snprintf(to, sizeof to, "%s/frame_%06ld.png", rec->o.frames_dir, k);
                if (rename(from, to) != 0) {
                    snprintf(err, err_size, "%s: cannot rename into place: %s", to, strerror(errno));
                    rc = -1;
                }
            }
        }
    }
    if (rec->video) {
        LevrVideo *v = rec->video;
        rec->video = NULL;
        if (rc == 0)
            rc = levr_video_commit(v, err, err_size);
        else
            levr_video_abort(v);
    }
    return rc;
}

int levr_recorder_finish(LevrRecorder *rec, char *err, size_t err_size)
{
    if (levr_recorder_prepare(rec, false, err, err_size) != 0)
        return -1;
    return levr_recorder_commit(rec, err, err_size);
}

void levr_recorder_destroy(LevrRecorder *rec)
{
    if (!rec)
        return;
    levr_video_abort(rec->video);
    for (int k = 0; rec->snap_out && k < rec->o.n_snapshots; k++)
        lev_outpath_abort(&rec->snap_out[k]);
    frames_tmp_remove(rec);
    levr_destroy(rec->r);
    free(rec->snap_done);
    free(rec->snap_out);
    free(rec);
}
