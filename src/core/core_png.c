/* The public PNG and PSNR names of levitator/render.h: util's own functions
 * (util/util_png.c) under the names the API has always had.  In the core
 * (not the render module): reading and writing PNG needs no GL. */
#include "levitator/render.h"
#include "util/util_png.h"

int levr_png_write(const char *path, const uint8_t *rgba, int w, int h, char *err,
                   size_t err_size)
{
    return lev_png_write(path, rgba, w, h, err, err_size);
}

int levr_png_read(const char *path, uint8_t **rgba, int *w, int *h, char *err, size_t err_size)
{
    return lev_png_read(path, rgba, w, h, err, err_size);
}

double levr_psnr(const uint8_t *a, const uint8_t *b, size_t n, size_t *n_diff)
{
    return lev_psnr(a, b, n, n_diff);
}
