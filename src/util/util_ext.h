/* levitator — output formats chosen by a file name's extension. */
#ifndef LEV_UTIL_EXT_H
#define LEV_UTIL_EXT_H

#include <stdbool.h>
#include <stddef.h>

/* True when path ends in ext (e.g. ".mkv"), ignoring case, with a name before it. */
bool lev_path_has_ext(const char *path, const char *ext);
/* --video: ".mp4" (MP4) or ".mkv" (Matroska), both H.264. */
bool lev_video_path_ok(const char *path);
/* The PLplot device of a figure file by its extension: ".png" pngcairo, ".pdf"
 * pdfcairo, ".svg" svgcairo; NULL for any other (the commands exit 2 before
 * computing).  Here, not in src/plot, so that checking a name does not load
 * the render module. */
const char *lev_figure_device(const char *path);
/* 0 when path names a supported figure format; else -1 with err
 * "OPTION: FILE: unsupported figure format (use .png, .pdf or .svg)". */
int lev_figure_check(const char *option, const char *path, char *err, size_t err_size);

#endif
