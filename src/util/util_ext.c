/* Output formats by extension (see util_ext.h). */
#include "util/util_ext.h"

#include <stdio.h>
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

const char *lev_figure_device(const char *path)
{
    return lev_path_has_ext(path, ".png") ? "pngcairo"
           : lev_path_has_ext(path, ".pdf") ? "pdfcairo"
           : lev_path_has_ext(path, ".svg") ? "svgcairo"
                                            : NULL;
}

int lev_figure_check(const char *option, const char *path, char *err, size_t err_size)
{
    if (lev_figure_device(path))
        return 0;
    snprintf(err, err_size, "%s: %s: unsupported figure format (use .png, .pdf or .svg)", option,
             path);
    return -1;
}
