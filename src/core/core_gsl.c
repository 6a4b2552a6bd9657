/* GSL's error handler off (see core_gsl.h). */
#include "core/core_gsl.h"

#include <gsl/gsl_errno.h>

void lev_gsl_quiet(void)
{
    /* a plain store of a function pointer, the same every time: harmless to
     * repeat, and the same value if two threads race on it */
    gsl_set_error_handler_off();
}
