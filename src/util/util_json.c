/* JSON numbers and strings (see util_json.h). */
#include "util/util_json.h"

#include <json-c/json.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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
    lev_text_write(f, s, LEV_TEXT_JSON);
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

/* ---- UTF-8 text for JSON, XML and HTML ------------------------------------ */

int lev_utf8_char(const unsigned char *s, size_t n, unsigned *cp)
{
    if (n == 0)
        return 0;
    unsigned c = s[0];
    int len;
    unsigned min;
    if (c < 0x80) {
        *cp = c;
        return 1;
    } else if (c >= 0xc2 && c <= 0xdf) {
        len = 2, min = 0x80, c &= 0x1f;
    } else if (c >= 0xe0 && c <= 0xef) {
        len = 3, min = 0x800, c &= 0x0f;
    } else if (c >= 0xf0 && c <= 0xf4) {
        len = 4, min = 0x10000, c &= 0x07;
    } else {
        return 0;   /* a continuation byte, 0xc0/0xc1 (overlong), 0xf5..0xff */
    }
    if ((size_t)len > n)
        return 0;   /* cut short */
    for (int i = 1; i < len; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        c = (c << 6) | (s[i] & 0x3f);
    }
    if (c < min || c > 0x10ffff || (c >= 0xd800 && c <= 0xdfff))
        return 0;   /* overlong, past Unicode, or a (lone) surrogate */
    *cp = c;
    return len;
}

void lev_utf8_truncate(char *s)
{
    size_t n = strlen(s), k = n;
    int back = 0;
    while (k > 0 && back < 3 && ((unsigned char)s[k - 1] & 0xc0) == 0x80) {
        k--;
        back++;
    }
    if (k == 0)
        return;
    unsigned lead = (unsigned char)s[k - 1];
    int want = lead >= 0xf0 ? 4 : lead >= 0xe0 ? 3 : lead >= 0xc0 ? 2 : 1;
    if (want > 1 && back + 1 < want)
        s[k - 1] = '\0';   /* a character cut by a buffer's end: dropped whole */
}

/* \uXXXX of code point cp (a surrogate pair above the BMP) */
static void put_u(LevTextSink put, void *ctx, unsigned cp)
{
    char b[16];
    int n;
    if (cp >= 0x10000) {
        cp -= 0x10000;
        n = snprintf(b, sizeof b, "\\u%04x\\u%04x", 0xd800 + (cp >> 10), 0xdc00 + (cp & 0x3ff));
    } else {
        n = snprintf(b, sizeof b, "\\u%04x", cp);
    }
    put(ctx, b, (size_t)n);
}

void lev_text_escape(const char *text, LevTextMode mode, LevTextSink put, void *ctx)
{
    static const char FFFD[] = "\xef\xbf\xbd";
    const unsigned char *s = (const unsigned char *)text, *run = s;
    size_t n = strlen(text);
    const unsigned char *end = s + n;
    bool json = mode == LEV_TEXT_JSON || mode == LEV_TEXT_JSON_RAW;
    while (s < end) {
        unsigned cp;
        int len = lev_utf8_char(s, (size_t)(end - s), &cp);
        const char *esc = NULL;
        bool keep = true;
        if (len == 0) {
            len = 1;   /* not UTF-8: U+FFFD in its place */
            keep = false;
            if (json)
                esc = "\\ufffd";
            else
                esc = FFFD;
        } else if (cp == '<' || cp == '>' || cp == '&' || cp == '"' || cp == '\'') {
            if (json) {
                if (cp == '"' && mode == LEV_TEXT_JSON)
                    esc = "\\\"";
                else if (cp != '"' && cp != '\'')
                    keep = false;   /* \u003c: safe inside <script> */
            } else {
                esc = cp == '<' ? "&lt;" : cp == '>' ? "&gt;" : cp == '&' ? "&amp;"
                    : cp == '"' ? "&quot;" : (mode == LEV_TEXT_XML ? "&apos;" : "&#39;");
            }
        } else if (cp == 0x2028 || cp == 0x2029) {
            if (json)
                keep = false;   /* they end a line in JavaScript */
        } else if ((cp & 0xfffe) == 0xfffe) {
            /* a noncharacter: JSON may escape it, XML 1.0 cannot hold U+FFFE/U+FFFF */
            if (json)
                keep = mode == LEV_TEXT_JSON_RAW;
            else if (cp <= 0xffff)
                esc = FFFD;
        } else if (cp < 0x20 || cp == 0x7f) {
            if (mode == LEV_TEXT_JSON) {
                esc = cp == '\n' ? "\\n" : cp == '\r' ? "\\r" : cp == '\t' ? "\\t" : NULL;
                keep = false;
            } else if (!json && cp != '\t' && cp != '\n' && cp != '\r' && cp != 0x7f) {
                esc = "";   /* XML 1.0 cannot hold them: dropped */
            }
        } else if (cp == '\\' && mode == LEV_TEXT_JSON) {
            esc = "\\\\";
        }
        if (keep && !esc) {
            s += len;
            continue;
        }
        put(ctx, (const char *)run, (size_t)(s - run));
        if (esc)
            put(ctx, esc, strlen(esc));
        else
            put_u(put, ctx, cp);
        s += len;
        run = s;
    }
    put(ctx, (const char *)run, (size_t)(s - run));
}

static void file_sink(void *ctx, const char *s, size_t n)
{
    if (n)
        fwrite(s, 1, n, (FILE *)ctx);
}

void lev_text_write(FILE *f, const char *s, LevTextMode mode)
{
    if (s)
        lev_text_escape(s, mode, file_sink, f);
}

/* ---- the bounded reader --------------------------------------------------- */

static long count_nodes(json_object *o, long n, long max)
{
    if (++n > max)
        return n;
    if (json_object_is_type(o, json_type_object)) {
        json_object_object_foreach(o, k, v) {
            (void)k;
            n = count_nodes(v, n, max);
            if (n > max)
                return n;
        }
    } else if (json_object_is_type(o, json_type_array)) {
        size_t len = json_object_array_length(o);
        for (size_t i = 0; i < len && n <= max; i++)
            n = count_nodes(json_object_array_get_idx(o, i), n, max);
    }
    return n;
}

struct json_tokener *lev_json_tokener_new(void)
{
    return json_tokener_new_ex(LEV_JSON_MAX_DEPTH);
}

json_object *lev_json_parse(const char *text, size_t len, const char *name, char *err,
                            size_t err_size)
{
    return lev_json_parse_with(NULL, text, len, name, err, err_size);
}

json_object *lev_json_parse_with(json_tokener *reuse, const char *text, size_t len,
                                 const char *name, char *err, size_t err_size)
{
    if (len > LEV_JSON_MAX_BYTES) {
        snprintf(err, err_size, "%s: larger than %d MB; not a file levitator wrote", name,
                 LEV_JSON_MAX_BYTES >> 20);
        return NULL;
    }
    if (memchr(text, '\0', len)) {
        snprintf(err, err_size, "%s: not JSON (a NUL byte)", name);
        return NULL;
    }
    json_tokener *tok = reuse ? reuse : lev_json_tokener_new();
    if (!tok) {
        snprintf(err, err_size, "%s: out of memory", name);
        return NULL;
    }
    if (reuse)
        json_tokener_reset(tok);   /* nothing of the last text carried over */
    json_object *o = json_tokener_parse_ex(tok, text, (int)len);
    enum json_tokener_error je = json_tokener_get_error(tok);
    size_t used = json_tokener_get_parse_end(tok);
    if (!o && je == json_tokener_continue) {
        /* a bare number at the very end ("42") waits for its terminator */
        o = json_tokener_parse_ex(tok, " ", 1);
        je = json_tokener_get_error(tok);
        used = len;
    }
    if (reuse)
        json_tokener_reset(tok);
    else
        json_tokener_free(tok);
    if (!o || je != json_tokener_success) {
        json_object_put(o);
        snprintf(err, err_size, "%s: not JSON: %s%s", name,
                 je == json_tokener_continue ? "the text ends too early"
                 : je == json_tokener_error_depth ? "nested deeper than 32 levels"
                                                  : json_tokener_error_desc(je), "");
        return NULL;
    }
    for (; used < len; used++)
        if (!strchr(" \t\r\n", text[used])) {
            json_object_put(o);
            snprintf(err, err_size, "%s: not JSON: text after the end of the value", name);
            return NULL;
        }
    if (!json_object_is_type(o, json_type_object)) {
        json_object_put(o);
        snprintf(err, err_size, "%s: not a JSON object ({...})", name);
        return NULL;
    }
    if (count_nodes(o, 0, LEV_JSON_MAX_NODES) > LEV_JSON_MAX_NODES) {
        json_object_put(o);
        snprintf(err, err_size, "%s: more than %d JSON values; not a file levitator wrote", name,
                 LEV_JSON_MAX_NODES);
        return NULL;
    }
    return o;
}

char *lev_file_read_bounded(const char *path, size_t max, size_t *len, char *err, size_t err_size)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        snprintf(err, err_size, "%s: cannot read: %s", path, strerror(e));
        errno = e;
        return NULL;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, err_size, "%s: not a regular file", path);
        close(fd);
        errno = EINVAL;
        return NULL;
    }
    if ((unsigned long long)st.st_size > max) {
        snprintf(err, err_size, "%s: larger than %zu bytes", path, max);
        close(fd);
        errno = EFBIG;
        return NULL;
    }
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *s = malloc(cap + 1);
    if (!s) {
        snprintf(err, err_size, "%s: out of memory", path);
        close(fd);
        return NULL;
    }
    for (;;) {   /* the file may have grown since fstat: at most max bytes */
        ssize_t got = read(fd, s + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            snprintf(err, err_size, "%s: cannot read: %s", path, strerror(errno));
            free(s);
            close(fd);
            return NULL;
        }
        if (got == 0)
            break;
        n += (size_t)got;
        if (n == cap) {
            if (cap > max) {
                snprintf(err, err_size, "%s: larger than %zu bytes", path, max);
                free(s);
                close(fd);
                errno = EFBIG;
                return NULL;
            }
            char *t = realloc(s, 2 * cap + 1);
            if (!t) {
                free(s);
                close(fd);
                return NULL;
            }
            s = t;
            cap *= 2;
        }
    }
    close(fd);
    s[n] = '\0';
    *len = n;
    return s;
}

json_object *lev_json_read_file(const char *path, char *err, size_t err_size)
{
    size_t len;
    char *s = lev_file_read_bounded(path, LEV_JSON_MAX_BYTES, &len, err, err_size);
    if (!s)
        return NULL;
    json_object *o = lev_json_parse(s, len, path, err, err_size);
    free(s);
    return o;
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
