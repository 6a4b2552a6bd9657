/* Writing JSON by hand: numbers in the shortest form that reads back to the
 * same double (null for NaN and infinities, which JSON cannot hold), strings
 * quoted with every control character, quote and backslash escaped. */
#ifndef LEV_UTIL_JSON_H
#define LEV_UTIL_JSON_H

#include <stdio.h>

/* x in the fewest significant digits (up to 17) that strtod reads back
 * exactly; "null" when not finite.  Returns the length written into buf
 * (size >= 32). */
int  lev_fmt_shortest(char *buf, size_t size, double x);
void lev_json_num(FILE *f, double x);
/* s quoted and escaped; NULL writes null.  Bytes >= 0x80 are copied (the
 * text is UTF-8 as the scene was). */
void lev_json_str(FILE *f, const char *s);
/* [x0, x1, ...] with lev_json_num, ", " between. */
void lev_json_num_list(FILE *f, const double *x, int n);
/* ["s0", "s1", ...] with lev_json_str, ", " between. */
void lev_json_str_list(FILE *f, const char *const *s, int n);

#endif
