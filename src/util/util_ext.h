/* levitator — output formats chosen by a file name's extension. */
#ifndef LEV_UTIL_EXT_H
#define LEV_UTIL_EXT_H

#include <stdbool.h>

/* True when path ends in ext (e.g. ".mkv"), ignoring case, with a name before it. */
bool lev_path_has_ext(const char *path, const char *ext);
/* --video: ".mp4" (MP4) or ".mkv" (Matroska), both H.264. */
bool lev_video_path_ok(const char *path);

#endif
