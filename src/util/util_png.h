/* levitator — PNG files (libpng) and the PSNR of two images.  The public
 * names levr_png_write, levr_png_read and levr_psnr (levitator/render.h)
 * are these (src/core/core_png.c). */
#ifndef LEV_UTIL_PNG_H
#define LEV_UTIL_PNG_H

#include <stddef.h>
#include <stdint.h>

/* Write an RGBA8 image (top row first) to path atomically: a temp file in
 * the same folder, renamed into place.  0, or -1 with err filled. */
int lev_png_write(const char *path, const uint8_t *rgba, int w, int h, char *err,
                  size_t err_size);

/* Read any PNG as RGBA8 (top row first).  The caller frees *rgba.
 * 0, or -1 with err filled. */
int lev_png_read(const char *path, uint8_t **rgba, int *w, int *h, char *err, size_t err_size);

/* PSNR (dB) of two RGBA8 images of n pixels over the R, G, B channels:
 * 10 log10(255^2 / MSE), +inf when identical.  *n_diff (if not NULL): the
 * pixels that differ in any channel. */
double lev_psnr(const uint8_t *a, const uint8_t *b, size_t n, size_t *n_diff);

/* A PNG written to a given file as it is (no temporary of its own), for a
 * caller that manages the atomic output itself: the recorder writes a
 * snapshot or a frame into its temporary file at the snapshot time and
 * renames it with the run's other outputs at the end.
 * RGBA8, top row first, into `file`; `name` in messages.  0, or -1 with err
 * filled (the file may be left partly written: the caller removes it). */
int lev_png_write_file(const char *file, const char *name, const uint8_t *rgba, int w, int h,
                       char *err, size_t err_size);

#endif
