/* Output formats by extension (see util_ext.h). */
#include "util/util_ext.h"

#include <string.h>
#include <strings.h>

bool lev_path_has_ext(const char *path, const char *ext)
{
    size_t n = path ? strlen(path) : 0, e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0 && path[n - e - 1] != '/';
}

bool lev_video_path_ok(const char *path)
{
    return lev_path_has_ext(path, ".mp4") || lev_path_has_ext(path, ".mkv");
}
