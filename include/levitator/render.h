/* levitator — off-screen rendering, PNG and video output.  Prefix: levr_
 *
 * Three stages (as in MuJoCo's mjv/mjr): physics fills a LevrFrame
 * (draw.h, pure data), levr_draw() turns it into pixels with GL 3.3+ core
 * (OSMesa or EGL surfaceless, behind src/render/gl/gl_context.h), levr_pixels() hands
 * them out.
 * Nothing here includes or reads ODE.
 *
 * Images are RGBA8, top row first, alpha 255.
 */
#ifndef LEVITATOR_RENDER_H
#define LEVITATOR_RENDER_H

#include "levitator/export.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "levitator/draw.h"
#include "levitator/model.h"
#include "levitator/sample.h"

/* ---- renderer -------------------------------------------------------------- */

typedef struct LevrRenderer LevrRenderer;

/* Create a renderer of spec->width x spec->height px with spec->msaa samples
 * (0/1 = none, 2 or 4).  Owns its GL context, FBOs and the HUD font.
 * NULL with err filled on failure. */
LEV_API LevrRenderer *levr_create(const LevRenderSpec *spec, char *err, size_t err_size);
/* The same with a GL backend: "osmesa", "egl" (Mesa's surfaceless EGL) or
 * "auto" / NULL (OSMesa if it works, else EGL). */
LEV_API LevrRenderer *levr_create_gl(const LevRenderSpec *spec, const char *gl, char *err,
                                     size_t err_size);
/* The backend r runs on: "osmesa" or "egl". */
LEV_API const char *levr_gl_backend(const LevrRenderer *r);

/* Draw one frame.  Returns 0, or -1 on a GL error (see levr_last_error). */
LEV_API int levr_draw(LevrRenderer *r, const LevrFrame *f);

/* The last frame's pixels, RGBA8, top row first, valid until the next
 * levr_draw or levr_destroy.  *w and *h (may be NULL) receive the size. */
LEV_API const uint8_t *levr_pixels(const LevrRenderer *r, int *w, int *h);

/* Message of the last failure of levr_draw ("" if none). */
LEV_API const char *levr_last_error(const LevrRenderer *r);

LEV_API void levr_destroy(LevrRenderer *r);

/* Views of a layout: camera "split" has LEVR_VIEW_WHOLE (left) and
 * LEVR_VIEW_CLOSEUP (right); "track" only the close-up; "wide" only the
 * whole rig. */
enum { LEVR_VIEW_WHOLE = 0, LEVR_VIEW_CLOSEUP = 1 };

/* Project the world point xyz (m) through the camera of `view` as levr_draw
 * would for frame f.  *px, *py: image pixel coordinates (x to the right, y
 * down from the top row, pixel centres at k + 0.5).  Returns 0, or -1 when
 * the layout has no such view or the point is behind the camera. */
LEV_API int levr_project(const LevrRenderer *r, const LevrFrame *f, int view,
                         const double xyz[3], double *px, double *py);

/* ---- PNG ------------------------------------------------------------------- */

/* Write an RGBA8 image (top row first) to path atomically: a temp file in
 * the same folder, renamed into place.  0, or -1 with err filled. */
LEV_API int levr_png_write(const char *path, const uint8_t *rgba, int w, int h,
                           char *err, size_t err_size);

/* Read any PNG as RGBA8 (top row first).  The caller frees *rgba.
 * 0, or -1 with err filled. */
LEV_API int levr_png_read(const char *path, uint8_t **rgba, int *w, int *h,
                          char *err, size_t err_size);

/* PSNR (dB) of two RGBA8 images of n pixels over the R, G, B channels:
 * 10 log10(255^2 / MSE), +inf when identical.  *n_diff (if not NULL): the
 * pixels that differ in any channel. */
LEV_API double levr_psnr(const uint8_t *a, const uint8_t *b, size_t n, size_t *n_diff);

/* ---- video ----------------------------------------------------------------- */

/* H.264 MP4 writer (libx264, yuv420p, time base 1/fps).  Frames are encoded
 * by a worker thread fed through a small bounded queue, so encoding overlaps
 * rendering; memory stays flat.  Writes to a temp file in the folder of path
 * and renames it at levr_video_finish. */
typedef struct LevrVideo LevrVideo;

/* Width and height must be even.  NULL with err filled on failure.
 * Quality: x264's constant rate factor LEV_RENDER_CRF_DEFAULT. */
LEV_API LevrVideo *levr_video_create(const char *path, int width, int height, double fps,
                                   char *err, size_t err_size);
/* The same with constant rate factor crf, 0 (lossless) .. 51 (render.crf). */
LEV_API LevrVideo *levr_video_create_crf(const char *path, int width, int height, double fps,
                                         int crf,
                                       char *err, size_t err_size);
/* Queue one RGBA8 frame (top row first; copied, may block while the queue
 * is full).  0, or -1 with err filled if the encoder failed. */
LEV_API int levr_video_observe(LevrVideo *v, const uint8_t *rgba, char *err, size_t err_size);
/* Flush, write the trailer, rename into place and free.  0 or -1. */
LEV_API int levr_video_finish(LevrVideo *v, char *err, size_t err_size);
/* levr_video_finish in two halves, so that a run renames its outputs together
 * only when every one closed well: levr_video_seal writes the trailer and
 * closes the file (the temporary kept; on failure v is freed and the
 * temporary removed), then levr_video_commit renames it and frees v, or
 * levr_video_abort removes it. */
LEV_API int levr_video_seal(LevrVideo *v, char *err, size_t err_size);
LEV_API int levr_video_commit(LevrVideo *v, char *err, size_t err_size);
/* Stop, remove the temp file and free (no output). */
LEV_API void levr_video_abort(LevrVideo *v);

/* ---- recorder: the renderer as an observer of a run ------------------------ */

typedef struct LevrRecordOptions {
    const char *video_path;        /* NULL: none */
    const char *frames_dir;        /* NULL: none; frame_000000.png ... at render.fps */
    int n_snapshots;
    const double *snapshot_t;      /* s */
    const char *const *snapshot_path;
    bool quiet;                    /* no progress bar (also off when stderr is not a tty) */
    const char *gl;                /* GL backend (levr_create_gl); NULL: auto */
} LevrRecordOptions;

typedef struct LevrRecorder LevrRecorder;

/* Validates options against the model (even size for video, fps > 0,
 * snapshot times within [0, duration], writable folders); on error returns
 * NULL, fills err and sets *usage_error = true when it is the user's fault
 * (exit 2), false for a runtime failure (exit 1).  Creates no file on error.
 * The model must outlive the recorder. */
LEV_API LevrRecorder *levr_recorder_create(const LevModel *m, const LevrRecordOptions *o,
                                          bool *usage_error, char *err, size_t err_size);
/* Called with the sample at t = 0 and after every step.  Renders a frame when
 * t reaches the next frame time (k / fps) or a snapshot time (first sample
 * with t >= T - dt/2).  Returns 0 or -1 (err filled). */
LEV_API int levr_recorder_observe(LevrRecorder *rec, const LevSample *s, char *err,
                                  size_t err_size);
/* Flush the video, rename outputs into place.  0 or -1. */
LEV_API int levr_recorder_finish(LevrRecorder *rec, char *err, size_t err_size);
/* levr_recorder_finish in two halves, for a run that commits all its outputs
 * together: _prepare ends the progress line, checks the snapshots (one not
 * taken is an error, unless the run was interrupted: then it is skipped) and
 * seals the video (a playable MP4 in its temporary file); _commit renames
 * the snapshots, the frames and the video into place.  0, or -1 with err;
 * levr_recorder_destroy after either removes what was not committed. */
LEV_API int levr_recorder_prepare(LevrRecorder *rec, bool interrupted, char *err, size_t err_size);
LEV_API int levr_recorder_commit(LevrRecorder *rec, char *err, size_t err_size);
/* Free; removes unfinished temp outputs. */
LEV_API void levr_recorder_destroy(LevrRecorder *rec);

/* Names before the prefixes were made one per module (kept for one release). */
typedef LevrRenderer LevRenderer;
typedef LevrRecorder LevRecorder;
typedef LevrRecordOptions LevRecordOptions;
#define levr_video_open  levr_video_create
#define levr_video_push  levr_video_observe
#define levr_video_close levr_video_finish

#endif
