/* JSON numbers and strings (see util_json.h). */
#include "util/util_json.h"

#include <math.h>
#include <stdlib.h>

int lev_fmt_shortest(char *buf, size_t size, double x)
{
    if (!isfinite(x))
        return snprintf(buf, size, "null");
    if (x == 0.0)
        return snprintf(buf, size, "0");   /* also -0: JSON readers differ on "-0" */
    if (x == trunc(x) && fabs(x) < 1e15)
        return snprintf(buf, size, "%.0f", x);   /* integers as written: 500, not 5e+02 */
    /* %.17g always reads back exactly (IEEE double); fewer digits often do */
    for (int p = 1; p <= 17; p++) {
        int n = snprintf(buf, size, "%.*g", p, x);
        if (p == 17 || strtod(buf, NULL) == x)
            return n;
    }
    return 0;
}

void lev_json_num(FILE *f, double x)
{
    char b[40];
    lev_fmt_shortest(b, sizeof b, x);
    fputs(b, f);
}

void lev_json_str(FILE *f, const char *s)
{
    if (!s) {
        fputs("null", f);
        return;
    }
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"':  fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (*p < 0x20 || *p == 0x7f)
                fprintf(f, "\\u%04x", *p);
            else
                fputc(*p, f);
        }
    }
    fputc('"', f);
}

void lev_json_num_list(FILE *f, const double *x, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; i++) {
        if (i)
            fputs(", ", f);
        lev_json_num(f, x[i]);
    }
    fputc(']', f);
}

void lev_json_str_list(FILE *f, const char *const *s, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; i++) {
        if (i)
            fputs(", ", f);
        lev_json_str(f, s[i]);
    }
    fputc(']', f);
}
