/* H.264 MP4 writer with an encoder thread (see render.h, docs/design.md "Platform facts" for the
 * libav* call sequence).  The renderer pushes RGBA frames into a bounded
 * queue of LEVR_VIDEO_QUEUE slots; the worker converts them to yuv420p with
 * swscale, encodes with libx264 and muxes.  Output goes to a temporary file
 * beside PATH (util/util_outfile.h), renamed to PATH by levr_video_finish. */
#include "levitator/render.h"
#include "util/util_outfile.h"
#include "util/util_ext.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define LEVR_VIDEO_QUEUE 4   /* frames in flight: memory = 4 x w x h x 4 bytes */

struct LevrVideo {
    char path[4096];
    LevOutPath out;        /* the atomic output (util/util_outfile.h) */
    int w, h;                       /* px */
    AVFormatContext *oc;
    AVStream *st;
    AVCodecContext *cc;
    struct SwsContext *sws;
    AVFrame *yuv;
    AVPacket *pkt;
    int64_t next_pts;               /* frames */
    /* queue, guarded by mu */
    pthread_mutex_t mu;
    pthread_cond_t cv_space, cv_work;
    uint8_t *slot[LEVR_VIDEO_QUEUE];
    int head, count;
    int done;                       /* producer finished */
    int failed;                     /* worker hit an error (err filled) */
    char err[512];
    int thread_started;
    pthread_t thread;
};

static void averr(char *buf, size_t n, const char *what, int code)
{
    char e[128];
    av_strerror(code, e, sizeof e);
    snprintf(buf, n, "%s: %s", what, e);
}

/* Send one frame (NULL: flush) and write every packet that comes out. */
static int encode(LevrVideo *v, AVFrame *frame)
{
    int rc = avcodec_send_frame(v->cc, frame);
    if (rc < 0) {
        averr(v->err, sizeof v->err, "video: encoding", rc);
        return -1;
    }
    for (;;) {
        rc = avcodec_receive_packet(v->cc, v->pkt);
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF)
            return 0;
        if (rc < 0) {
            averr(v->err, sizeof v->err, "video: encoding", rc);
            return -1;
        }
        av_packet_rescale_ts(v->pkt, v->cc->time_base, v->st->time_base);
        v->pkt->stream_index = v->st->index;
        rc = av_interleaved_write_frame(v->oc, v->pkt);
        av_packet_unref(v->pkt);
        if (rc < 0) {
            averr(v->err, sizeof v->err, "video: writing", rc);
            return -1;
        }
    }
}

static int encode_rgba(LevrVideo *v, const uint8_t *rgba)
{
    if (av_frame_make_writable(v->yuv) < 0) {
        snprintf(v->err, sizeof v->err, "video: frame not writable");
        return -1;
    }
    const uint8_t *src[1] = {rgba};
    const int stride[1] = {v->w * 4};
    sws_scale(v->sws, src, stride, 0, v->h, v->yuv->data, v->yuv->linesize);
    v->yuv->pts = v->next_pts++;
    return encode(v, v->yuv);
}

static void *worker(void *arg)
{
    LevrVideo *v = arg;
    for (;;) {
        pthread_mutex_lock(&v->mu);
        while (v->count == 0 && !v->done)
            pthread_cond_wait(&v->cv_work, &v->mu);
        if (v->count == 0 && v->done) {
            pthread_mutex_unlock(&v->mu);
            break;
        }
        uint8_t *frame = v->slot[v->head];
        pthread_mutex_unlock(&v->mu);

        int rc = encode_rgba(v, frame);

        pthread_mutex_lock(&v->mu);
        v->head = (v->head + 1) % LEVR_VIDEO_QUEUE;
        v->count--;
        if (rc != 0)
            v->failed = 1;
        pthread_cond_signal(&v->cv_space);
        pthread_mutex_unlock(&v->mu);
        if (rc != 0)
            break;
    }
    return NULL;
}

static void video_free(LevrVideo *v)
{
    if (v->cc)
        avcodec_free_context(&v->cc);
    if (v->oc) {
        if (v->oc->pb)
            avio_closep(&v->oc->pb);
        avformat_free_context(v->oc);
    }
    sws_freeContext(v->sws);
    av_frame_free(&v->yuv);
    av_packet_free(&v->pkt);
    for (int k = 0; k < LEVR_VIDEO_QUEUE; k++)
        free(v->slot[k]);
    pthread_mutex_destroy(&v->mu);
    pthread_cond_destroy(&v->cv_space);
    pthread_cond_destroy(&v->cv_work);
    free(v);
}

LevrVideo *levr_video_create(const char *path, int width, int height, double fps,
                           char *err, size_t err_size)
{
    return levr_video_create_crf(path, width, height, fps, LEV_RENDER_CRF_DEFAULT, err, err_size);
}

LevrVideo *levr_video_create_crf(const char *path, int width, int height, double fps, int crf,
                               char *err, size_t err_size)
{
    if (crf < 0 || crf > 51) {
        snprintf(err, err_size, "%s: render.crf %d is not in 0..51", path, crf);
        return NULL;
    }
    if (width <= 0 || height <= 0 || width % 2 || height % 2) {
        snprintf(err, err_size, "%s: H.264 needs an even width and height, not %dx%d", path, width, height);
        return NULL;
    }
    if (!(fps > 0) || fps > 1000) {
        snprintf(err, err_size, "%s: frame rate %g is not in (0, 1000]", path, fps);
        return NULL;
    }
    const AVCodec *codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) {
        snprintf(err, err_size, "video: libx264 encoder not available");
        return NULL;
    }
    LevrVideo *v = calloc(1, sizeof *v);
    if (!v) {
        snprintf(err, err_size, "video: out of memory");
        return NULL;
    }
    pthread_mutex_init(&v->mu, NULL);
    pthread_cond_init(&v->cv_space, NULL);
    pthread_cond_init(&v->cv_work, NULL);
    v->w = width;
    v->h = height;
    if (snprintf(v->path, sizeof v->path, "%s", path) >= (int)sizeof v->path) {
        snprintf(err, err_size, "%s: path too long", path);
        video_free(v);
        return NULL;
    }
    av_log_set_level(AV_LOG_ERROR);
    int rc = avformat_alloc_output_context2(&v->oc, NULL, lev_path_has_ext(v->path, ".mkv") ? "matroska" : "mp4", v->path);
    if (rc < 0 || !v->oc) {
        averr(err, err_size, "video: mp4 muxer", rc);
        video_free(v);
        return NULL;
    }
    v->st = avformat_new_stream(v->oc, NULL);
    v->cc = avcodec_alloc_context3(codec);
    v->yuv = av_frame_alloc();
    v->pkt = av_packet_alloc();
    if (!v->st || !v->cc || !v->yuv || !v->pkt) {
        snprintf(err, err_size, "video: out of memory");
        video_free(v);
        return NULL;
    }
    AVRational rate = av_d2q(fps, 100000);
    v->cc->width = width;
    v->cc->height = height;
    v->cc->pix_fmt = AV_PIX_FMT_YUV420P;
    v->cc->time_base = av_inv_q(rate);
    v->cc->framerate = rate;
    v->cc->gop_size = 2 * (int)(fps + 0.5);
    v->cc->thread_count = 2;
    av_opt_set(v->cc->priv_data, "preset", "veryfast", 0);
    /* constant quality (render.crf): x264's rate control depends only on the
     * frames, so the bytes stay the same run after run */
    char crf_text[16];
    snprintf(crf_text, sizeof crf_text, "%d", crf);
    av_opt_set(v->cc->priv_data, "crf", crf_text, 0);
    if (v->oc->oformat->flags & AVFMT_GLOBALHEADER)
        v->cc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if ((rc = avcodec_open2(v->cc, codec, NULL)) < 0 ||
        (rc = avcodec_parameters_from_context(v->st->codecpar, v->cc)) < 0) {
        averr(err, err_size, "video: opening libx264", rc);
        video_free(v);
        return NULL;
    }
    v->st->time_base = v->cc->time_base;
    v->st->avg_frame_rate = rate;
    v->yuv->format = AV_PIX_FMT_YUV420P;
    v->yuv->width = width;
    v->yuv->height = height;
    v->sws = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
                            SWS_BILINEAR, NULL, NULL, NULL);
    if (av_frame_get_buffer(v->yuv, 0) < 0 || !v->sws) {
        snprintf(err, err_size, "video: out of memory");
        video_free(v);
        return NULL;
    }
    for (int k = 0; k < LEVR_VIDEO_QUEUE; k++)
        if (!(v->slot[k] = malloc((size_t)width * (size_t)height * 4))) {
            snprintf(err, err_size, "video: out of memory");
            video_free(v);
            return NULL;
        }
    /* the first file is created here, after every check */
    if (lev_outpath_begin(&v->out, path, false, err, err_size) != 0) {
        video_free(v);
        return NULL;
    }
    if ((rc = avio_open(&v->oc->pb, lev_outpath_file(&v->out), AVIO_FLAG_WRITE)) < 0) {
        char what[4200];
        snprintf(what, sizeof what, "%s: cannot write", path);
        averr(err, err_size, what, rc);
        lev_outpath_abort(&v->out);
        video_free(v);
        return NULL;
    }
    if ((rc = avformat_write_header(v->oc, NULL)) < 0) {
        averr(err, err_size, "video: writing the header", rc);
        lev_outpath_abort(&v->out);
        video_free(v);
        return NULL;
    }
    if (pthread_create(&v->thread, NULL, worker, v) != 0) {
        snprintf(err, err_size, "video: cannot start the encoder thread");
        lev_outpath_abort(&v->out);
        video_free(v);
        return NULL;
    }
    v->thread_started = 1;
    return v;
}

int levr_video_observe(LevrVideo *v, const uint8_t *rgba, char *err, size_t err_size)
{
    pthread_mutex_lock(&v->mu);
    while (v->count == LEVR_VIDEO_QUEUE && !v->failed)
        pthread_cond_wait(&v->cv_space, &v->mu);
    if (v->failed) {
        snprintf(err, err_size, "%s", v->err);
        pthread_mutex_unlock(&v->mu);
        return -1;
    }
    int idx = (v->head + v->count) % LEVR_VIDEO_QUEUE;
    pthread_mutex_unlock(&v->mu);
    /* the slot is ours: the worker only reads slots below head + count */
    memcpy(v->slot[idx], rgba, (size_t)v->w * (size_t)v->h * 4);
    pthread_mutex_lock(&v->mu);
    v->count++;
    pthread_cond_signal(&v->cv_work);
    pthread_mutex_unlock(&v->mu);
    return 0;
}

static void stop_worker(LevrVideo *v)
{
    if (!v->thread_started)
        return;
    pthread_mutex_lock(&v->mu);
    v->done = 1;
    pthread_cond_signal(&v->cv_work);
    pthread_mutex_unlock(&v->mu);
    pthread_join(v->thread, NULL);
    v->thread_started = 0;
}

int levr_video_finish(LevrVideo *v, char *err, size_t err_size)
{
    if (levr_video_seal(v, err, err_size) != 0)
        return -1;
    return levr_video_commit(v, err, err_size);
}

int levr_video_commit(LevrVideo *v, char *err, size_t err_size)
{
    int rc = lev_outpath_commit(&v->out, err, err_size);
    video_free(v);
    return rc;
}

int levr_video_seal(LevrVideo *v, char *err, size_t err_size)
{
    stop_worker(v);
    int ok = !v->failed && encode(v, NULL) == 0;
    if (ok) {
        int rc = av_write_trailer(v->oc);
        if (rc < 0) {
            averr(v->err, sizeof v->err, "video: writing the trailer", rc);
            ok = 0;
        }
    }
    if (v->oc->pb && avio_closep(&v->oc->pb) < 0 && ok) {
        snprintf(v->err, sizeof v->err, "%.400s: error closing the file", v->path);
        ok = 0;
    }
    if (!ok) {
        snprintf(err, err_size, "%s", v->err);
        lev_outpath_abort(&v->out);
        video_free(v);
    }
    return ok ? 0 : -1;
}

void levr_video_abort(LevrVideo *v)
{
    if (!v)
        return;
    pthread_mutex_lock(&v->mu);
    v->failed = 1;   /* the worker stops after the frame in hand */
    pthread_mutex_unlock(&v->mu);
    stop_worker(v);
    if (v->oc && v->oc->pb)
        avio_closep(&v->oc->pb);
    lev_outpath_abort(&v->out);
    video_free(v);
}
