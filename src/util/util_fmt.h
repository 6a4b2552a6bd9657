/* levitator — numbers as text with a fixed number of decimals, one place for
 * every writer: the run's CSV and events (lev_fmt_fixed, fast), the HUD and
 * chart labels (lev_fmt_fixed_exact, printf's rounding), the summaries'
 * printf (lev_no_negzero).  None of them prints a negative zero. */
#ifndef LEV_UTIL_FMT_H
#define LEV_UTIL_FMT_H

#include <stddef.h>

/* Write x with `decimals` digits after the point into p (no terminator);
 * returns the number of characters (at most 24 + decimals). Rounds x 10^d
 * half away from zero (so within half a unit of the last digit, but for ties
 * blurred by the product's own rounding), several times faster than printf
 * for the fixed formats of a CSV; no "-0";
 * values too large for that (|x| 10^decimals >= 9e15), inf and nan are
 * written with %.17g. */
int lev_fmt_fixed(char *p, double x, int decimals);
/* x, or +0 when x printed with `decimals` decimals would read "-0.00..." (a
 * sphere resting a few nm into the grille): for printf("%.*f") of summaries,
 * which never show a negative zero. */
double lev_no_negzero(double x, int decimals);

/* x with `decimals` decimals into buf (n bytes, terminated): "%.*f", so
 * correctly rounded (ties of the binary value to even), without the sign of
 * a value that rounds to zero ("-0.0" is written "0.0"). */
void lev_fmt_fixed_exact(char *buf, size_t n, int decimals, double x);

#endif
