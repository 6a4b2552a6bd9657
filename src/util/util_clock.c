/* Monotonic wall clock (see util_clock.h). */
#include "util/util_clock.h"

#include <time.h>

double lev_wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
