/* Growing strings, JSON and HTML escapes of the report (see report_int.h). */
#include "report/report_int.h"
#include "run/run_csv.h"
#include "util/util_json.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static bool grow(LevRepBuf *b, size_t more)
{
    if (b->oom)
        return false;
    if (b->n + more + 1 <= b->cap)
        return true;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->n + more + 1)
        cap *= 2;
    char *s = realloc(b->s, cap);
    if (!s) {
        b->oom = true;
        return false;
    }
    b->s = s;
    b->cap = cap;
    return true;
}

void levrep_buf_add(LevRepBuf *b, const char *s, size_t n)
{
    if (!grow(b, n))
        return;
    memcpy(b->s + b->n, s, n);
    b->n += n;
    b->s[b->n] = '\0';
}

void levrep_buf_puts(LevRepBuf *b, const char *s)
{
    levrep_buf_add(b, s, strlen(s));
}

void levrep_buf_printf(LevRepBuf *b, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if ((size_t)n < sizeof small) {
        levrep_buf_add(b, small, (size_t)n);
        return;
    }
    if (!grow(b, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf(b->s + b->n, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->n += (size_t)n;
}

static void buf_sink(void *ctx, const char *s, size_t n)
{
    if (n)
        levrep_buf_add(ctx, s, n);
}

/* one writer for every text (util/util_json.h: valid UTF-8, safe in <script>) */
void levrep_buf_json_str(LevRepBuf *b, const char *s)
{
    if (!s) {
        levrep_buf_puts(b, "null");
        return;
    }
    levrep_buf_add(b, "\"", 1);
    lev_text_escape(s, LEV_TEXT_JSON, buf_sink, b);
    levrep_buf_add(b, "\"", 1);
}

/* 10^-4 .. 10^9: the decade of a number in the fast path below */
static const double DECADE[] = {1e-4, 1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6,
                                1e7, 1e8, 1e9};

void levrep_buf_json_num(LevRepBuf *b, double x, int digits)
{
    if (!isfinite(x)) {
        levrep_buf_add(b, "null", 4);
        return;
    }
    if (x == 0) x = 0;   /* no -0 */
    double a = fabs(x);
    if (a >= 1e-4 && a < 1e9 && digits <= 9) {
        /* the fast path of lev_fmt_fixed (several times faster than printf:
         * 10 000 detail.js files hold millions of numbers), written in place.
         * e = floor(log10 a) by comparison with the decades (log10 costs as
         * much as the rest); where log10 would round up to the next decade
         * (a within an ulp below 10^k), one decimal more is asked, and that
         * decimal is a trailing zero, removed below: the same text. */
        int e = -4;
        while (e < 8 && a >= DECADE[e + 5])
            e++;
        int dec = digits - 1 - e;
        if (dec < 0) dec = 0;
        if (!grow(b, 40))
            return;
        char *s = b->s + b->n;
        int n = lev_fmt_fixed(s, x, dec);
        if (dec > 0) {   /* no trailing zeros, no lone point */
            while (s[n - 1] == '0') n--;
            if (s[n - 1] == '.') n--;
        }
        if (n == 0 || (n == 1 && s[0] == '-')) s[n++] = '0';
        b->n += (size_t)n;
        b->s[b->n] = '\0';
        return;
    }
    char s[40];
    int n = snprintf(s, sizeof s, "%.*g", digits, x);
    /* "1e-05" -> "1e-5": a few bytes per number over 10 000 cases */
    char *e = strchr(s, 'e');
    if (e) {
        char *d = e + 1;
        if (*d == '+') memmove(d, d + 1, strlen(d));
        if (*d == '-') d++;
        while (d[0] == '0' && d[1]) memmove(d, d + 1, strlen(d));
        n = (int)strlen(s);
    }
    levrep_buf_add(b, s, (size_t)n);
}

void levrep_buf_html(LevRepBuf *b, const char *s)
{
    if (s)
        lev_text_escape(s, LEV_TEXT_HTML, buf_sink, b);
}

void levrep_buf_free(LevRepBuf *b)
{
    free(b->s);
    memset(b, 0, sizeof *b);
}

char *levrep_strdup(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void levrep_buf_json_raw(LevRepBuf *b, const char *json)
{
    if (!json) {
        levrep_buf_puts(b, "null");
        return;
    }
    lev_text_escape(json, LEV_TEXT_JSON_RAW, buf_sink, b);
}
