/* Numbers as text (util_fmt.h): the CSV's fast fixed-point writer, the HUD's
 * correctly rounded one, and the negative-zero rule of the summaries. */
#include "util/util_fmt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const double POW10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12};

/* "00" .. "99": two digits per division */
static const char DIGITS2[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

int lev_fmt_fixed(char *p, double x, int decimals)
{
    /* out of the fast path (huge or not finite): %.17g, at most 24 characters */
    if (decimals > 12 || !isfinite(x) || fabs(x) * POW10[decimals] >= 9e15)
        return sprintf(p, "%.17g", x);
    /* |x| 10^d < 9e15 < 2^53: the scaled value fits an integer exactly;
     * rounded half away from zero, as llround */
    double a = fabs(x) * POW10[decimals];
    uint64_t q = (uint64_t)(a + 0.5);
    char *start = p;
    if (x < 0.0 && q > 0)
        *p++ = '-';
    char digits[24];
    int nd = 0;
    while (q >= 100) {
        unsigned r = (unsigned)(q % 100);
        q /= 100;
        digits[nd++] = DIGITS2[2 * r + 1];
        digits[nd++] = DIGITS2[2 * r];
    }
    if (q >= 10) {
        digits[nd++] = DIGITS2[2 * q + 1];
        digits[nd++] = DIGITS2[2 * q];
    } else {
        digits[nd++] = (char)('0' + q);
    }
    while (nd <= decimals)   /* at least one digit before the point */
        digits[nd++] = '0';
    while (nd > decimals)
        *p++ = digits[--nd];
    if (decimals > 0) {
        *p++ = '.';
        while (nd > 0)
            *p++ = digits[--nd];
    }
    return (int)(p - start);
}

double lev_no_negzero(double x, int decimals)
{
    double scale = decimals >= 0 && decimals <= 12 ? POW10[decimals] : 1e12;
    return x < 0.0 && -x * scale < 0.5 ? 0.0 : x;
}

void lev_fmt_fixed_exact(char *buf, size_t n, int decimals, double x)
{
    snprintf(buf, n, "%.*f", decimals, x);
    /* "-0.0", "-0.000": a value that rounds to zero is printed without its sign */
    if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1))
        memmove(buf, buf + 1, strlen(buf));
}
