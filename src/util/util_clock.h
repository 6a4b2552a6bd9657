/* The one wall clock of the project: monotonic seconds, for wall times,
 * progress lines, timeouts and the renderer's pass timings. */
#ifndef LEV_UTIL_CLOCK_H
#define LEV_UTIL_CLOCK_H

/* s, CLOCK_MONOTONIC: only differences mean anything. */
double lev_wall_seconds(void);

#endif
