/* levitator — a PNG written to a given file as it is (no temporary of its
 * own), for a caller that manages the atomic output itself: the recorder
 * writes a snapshot or a frame into its temporary file at the snapshot time
 * and renames it with the run's other outputs at the end (levr_png_write is
 * the atomic one, include/levitator/render.h). */
#ifndef LEV_UTIL_PNG_H
#define LEV_UTIL_PNG_H

#include <stddef.h>
#include <stdint.h>

/* RGBA8, top row first, into `file`; `name` in messages.  0, or -1 with err
 * filled (the file may be left partly written: the caller removes it). */
int lev_png_write_file(const char *file, const char *name, const uint8_t *rgba, int w, int h,
                       char *err, size_t err_size);

#endif
