/* PNG files through libpng's simplified API: atomic writes (temp file in the
 * same folder, then rename) and a reader for imgdiff and the tests.  util's
 * own: the public names of levitator/render.h (levr_png_write, levr_png_read,
 * levr_psnr) call these (src/core/core_png.c). */
#include "util/util_outfile.h"
#include "util/util_png.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int lev_png_write_file(const char *file, const char *name, const uint8_t *rgba, int w, int h,
                       char *err, size_t err_size)
{
    FILE *f = fopen(file, "wbe");
    if (!f) {
        snprintf(err, err_size, "%s: cannot write: %s", name, strerror(errno));
        return -1;
    }
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    img.width = (png_uint_32)w;
    img.height = (png_uint_32)h;
    img.format = PNG_FORMAT_RGBA;
    int ok = png_image_write_to_stdio(&img, f, 0, rgba, (png_int_32)w * 4, NULL);
    int saved = errno;
    if (fclose(f) != 0) {
        ok = 0;
        saved = errno;
    }
    if (!ok) {
        snprintf(err, err_size, "%s: cannot write PNG: %s", name,
                 img.message[0] ? img.message : strerror(saved));
        png_image_free(&img);
        return -1;
    }
    return 0;
}

int lev_png_write(const char *path, const uint8_t *rgba, int w, int h,
                  char *err, size_t err_size)
{
    LevOutPath out;   /* atomic (util_outfile.h) */
    if (lev_outpath_begin(&out, path, false, err, err_size) != 0)
        return -1;
    if (lev_png_write_file(lev_outpath_file(&out), path, rgba, w, h, err, err_size) != 0) {
        lev_outpath_abort(&out);
        return -1;
    }
    return lev_outpath_commit(&out, err, err_size);
}

int lev_png_read(const char *path, uint8_t **rgba, int *w, int *h,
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

double lev_psnr(const uint8_t *a, const uint8_t *b, size_t n, size_t *n_diff)
{
    size_t nd = 0;
    double sse = 0;
    for (size_t i = 0; i < n; i++) {
        int differs = 0;
        for (int c = 0; c < 3; c++) {
            int e = (int)a[4 * i + c] - (int)b[4 * i + c];
            sse += (double)e * e;
            differs |= e != 0;
        }
        nd += (size_t)differs;
    }
    if (n_diff)
        *n_diff = nd;
    double mse = sse / (3.0 * (double)n);
    return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
}
