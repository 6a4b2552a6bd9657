/* Checking videos and folders in the render tests: decode an MP4 with libav,
 * count a folder's entries; the scratch folder and the levitator binary of
 * the tests that run the CLI.  Include after <cmocka.h>. */
#ifndef LEV_TEST_VIDEO_CHECK_H
#define LEV_TEST_VIDEO_CHECK_H

#include <dirent.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Entries of a folder, without . and .. and hidden ones. */
static inline int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        if (e->d_name[0] != '.')
            n++;
    if (d)
        closedir(d);
    return n;
}

/* Decode every frame of an H.264 MP4 (asserting the codec and pixel format):
 * count, size, duration (s), and how many consecutive pairs differ in luma.
 * last, if not NULL, receives the last frame's luma (w * h, the caller frees). */
static inline void decode_video(const char *path, int *n, int *w, int *h, double *duration,
                                int *n_differ, uint8_t **last)
{
    AVFormatContext *fc = NULL;
    assert_int_equal(avformat_open_input(&fc, path, NULL, NULL), 0);
    assert_true(avformat_find_stream_info(fc, NULL) >= 0);
    int si = av_find_best_stream(fc, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0);
    assert_true(si >= 0);
    AVStream *st = fc->streams[si];
    assert_int_equal(st->codecpar->codec_id, AV_CODEC_ID_H264);
    assert_int_equal(st->codecpar->format, AV_PIX_FMT_YUV420P);
    const AVCodec *dec = avcodec_find_decoder(st->codecpar->codec_id);
    AVCodecContext *cc = avcodec_alloc_context3(dec);
    avcodec_parameters_to_context(cc, st->codecpar);
    assert_int_equal(avcodec_open2(cc, dec, NULL), 0);
    *duration = fc->duration / (double)AV_TIME_BASE;
    AVPacket *pkt = av_packet_alloc();
    AVFrame *fr = av_frame_alloc();
    uint8_t *prev = NULL;
    *n = 0;
    *n_differ = 0;
    for (int flushing = 0;;) {
        if (!flushing) {
            if (av_read_frame(fc, pkt) < 0) {
                flushing = 1;
                avcodec_send_packet(cc, NULL);
            } else {
                if (pkt->stream_index == si)
                    avcodec_send_packet(cc, pkt);
                av_packet_unref(pkt);
            }
        }
        int rc;
        while ((rc = avcodec_receive_frame(cc, fr)) == 0) {
            *w = fr->width;
            *h = fr->height;
            size_t sz = (size_t)fr->width * (size_t)fr->height;
            uint8_t *luma = malloc(sz);
            for (int y = 0; y < fr->height; y++)
                memcpy(luma + (size_t)y * (size_t)fr->width, fr->data[0] + (size_t)y * (size_t)fr->linesize[0], (size_t)fr->width);
            if (prev && memcmp(prev, luma, sz) != 0)
                (*n_differ)++;
            free(prev);
            prev = luma;
            (*n)++;
        }
        if (flushing && rc == AVERROR_EOF)
            break;
    }
    if (last)
        *last = prev;
    else
        free(prev);
    av_frame_free(&fr);
    av_packet_free(&pkt);
    avcodec_free_context(&cc);
    avformat_close_input(&fc);
}

/* A new empty folder from a mkdtemp template ("/tmp/NAME_XXXXXX") into dir
 * (size bytes); 0, or -1 when it cannot be made. */
static inline int make_scratch_dir(char *dir, size_t size, const char *template)
{
    snprintf(dir, size, "%s", template);
    return mkdtemp(dir) ? 0 : -1;
}

/* Remove dir and all it holds; 0, or -1. */
static inline int remove_scratch_dir(const char *dir)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* The levitator binary into cli (size bytes): $LEV when set (tests/run.sh
 * sets it), else BUILD/levitator for a test program BUILD/tests/render/NAME
 * (argv0); cli is left as it is without either. */
static inline void find_cli(char *cli, size_t size, int argc, char **argv)
{
    const char *lev = getenv("LEV");
    if (lev && *lev) {
        snprintf(cli, size, "%s", lev);
    } else if (argc > 0) {
        snprintf(cli, size, "%s", argv[0]);
        for (int up = 0; up < 3; up++) {
            char *slash = strrchr(cli, '/');
            if (!slash) {
                cli[0] = 0;
                break;
            }
            *slash = 0;
        }
        size_t n = strlen(cli);
        snprintf(cli + n, size - n, "%slevitator", n ? "/" : "");
    }
}

#endif
