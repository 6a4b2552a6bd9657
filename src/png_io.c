/* PNG files through libpng's simplified API: atomic writes (temp file in the
 * same folder, then rename) and a reader for imgdiff and the tests. */
#include "levitator/render.h"

#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int levr_png_write(const char *path, const uint8_t *rgba, int w, int h,
                   char *err, size_t err_size)
{
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid()) >= (int)sizeof tmp) {
        snprintf(err, err_size, "%s: path too long", path);
        return -1;
    }
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        snprintf(err, err_size, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    img.width = (png_uint_32)w;
    img.height = (png_uint_32)h;
    img.format = PNG_FORMAT_RGBA;
    int ok = png_image_write_to_stdio(&img, f, 0, rgba, (png_int_32)w * 4, NULL);
    if (fclose(f) != 0)
        ok = 0;
    if (!ok) {
        snprintf(err, err_size, "%s: cannot write PNG: %s", path,
                 img.message[0] ? img.message : "I/O error");
        png_image_free(&img);
        unlink(tmp);
        return -1;
    }
    if (rename(tmp, path) != 0) {
        snprintf(err, err_size, "%s: cannot rename the temp file: %s", path, strerror(errno));
        unlink(tmp);
        return -1;
    }
    return 0;
}

int levr_png_read(const char *path, uint8_t **rgba, int *w, int *h,
                  char *err, size_t err_size)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    *rgba = NULL;
    if (!png_image_begin_read_from_file(&img, path)) {
        snprintf(err, err_size, "%s: cannot read PNG: %s", path, img.message);
        return -1;
    }
    img.format = PNG_FORMAT_RGBA;
    size_t n = PNG_IMAGE_SIZE(img);
    uint8_t *buf = malloc(n);
    if (!buf) {
        png_image_free(&img);
        snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }
    if (!png_image_finish_read(&img, NULL, buf, 0, NULL)) {
        snprintf(err, err_size, "%s: cannot decode PNG: %s", path, img.message);
        free(buf);
        return -1;
    }
    *rgba = buf;
    *w = (int)img.width;
    *h = (int)img.height;
    return 0;
}
