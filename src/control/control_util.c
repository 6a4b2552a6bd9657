/* The small helpers every file of src/control uses (control_internal.h):
 * messages into a caller's buffer, clamping.  They call nothing of the
 * folder, so the folder's files depend on this one and not on each other's
 * back. */
#include "control/control_internal.h"

#include <stdarg.h>
#include <stdio.h>

void levc_set_err(char *err, size_t n, const char *fmt, ...)
{
    if (!err || n == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
}

double levc_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}
