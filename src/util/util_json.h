/* Writing JSON by hand: numbers in the shortest form that reads back to the
 * same double (null for NaN and infinities, which JSON cannot hold), strings
 * quoted with every control character, quote and backslash escaped. */
#ifndef LEV_UTIL_JSON_H
#define LEV_UTIL_JSON_H

#include <stddef.h>
#include <stdio.h>

struct json_object;

/* x in the fewest significant digits (up to 17) that strtod reads back
 * exactly; "null" when not finite.  Returns the length written into buf
 * (size >= 32). */
int  lev_fmt_shortest(char *buf, size_t size, double x);
void lev_json_num(FILE *f, double x);
/* s quoted and escaped (lev_text_escape, LEV_TEXT_JSON); NULL writes null. */
void lev_json_str(FILE *f, const char *s);
/* [x0, x1, ...] with lev_json_num, ", " between. */
void lev_json_num_list(FILE *f, const double *x, int n);
/* ["s0", "s1", ...] with lev_json_str, ", " between. */
void lev_json_str_list(FILE *f, const char *const *s, int n);

/* ---- one UTF-8-safe text writer for JSON, XML and HTML ----------------------
 * Every text the program writes into a JSON, XML or HTML file goes through
 * lev_text_escape, so that the file is valid UTF-8 and well-formed whatever
 * bytes a scene name, a message or a golden's file name holds:
 *   - a byte that does not start a valid UTF-8 character (0xff, a lone
 *     surrogate ED A0 80, an overlong form, a character cut short) becomes
 *     U+FFFD (JSON: \ufffd);
 *   - JSON: quote, backslash and control characters escaped, and also <, >,
 *     & and U+2028/U+2029 as \u escapes, so that the same text is safe
 *     inside an HTML <script> block; noncharacters (U+FFFE...) as \u;
 *   - JSON_RAW: text that is JSON already (json-c's output): only <, >, &,
 *     U+2028/U+2029 and invalid bytes escaped;
 *   - XML and HTML: & < > " ' as entities; control characters but tab,
 *     newline and CR dropped, U+FFFE/U+FFFF replaced (XML 1.0 cannot hold
 *     them). */
typedef enum { LEV_TEXT_JSON, LEV_TEXT_JSON_RAW, LEV_TEXT_XML, LEV_TEXT_HTML } LevTextMode;
typedef void (*LevTextSink)(void *ctx, const char *s, size_t n);
void lev_text_escape(const char *s, LevTextMode mode, LevTextSink put, void *ctx);
void lev_text_write(FILE *f, const char *s, LevTextMode mode);
/* The UTF-8 character at s (n bytes left): its length (1..4) and code point,
 * or 0 when the bytes are not one (see above). */
int  lev_utf8_char(const unsigned char *s, size_t n, unsigned *cp);
/* Drop a character cut short at the end of s (snprintf into a full buffer
 * cuts anywhere): the text then ends on a character boundary. */
void lev_utf8_truncate(char *s);

/* ---- one bounded reader for every JSON file the program reads ----------------
 * (a case's summary.json, DIR/sweep.json): the limits are checked before the
 * work is done: the size (LEV_JSON_MAX_BYTES) before parsing, the depth
 * while parsing (json-c's tokener stops at LEV_JSON_MAX_DEPTH), the count of
 * values before anyone walks them.  The top must be an object.  NULL with
 * err = "NAME: what is wrong"; else the caller puts the object. */
#define LEV_JSON_MAX_BYTES (16 << 20)
#define LEV_JSON_MAX_DEPTH 32
#define LEV_JSON_MAX_NODES 200000
struct json_object *lev_json_parse(const char *text, size_t len, const char *name, char *err,
                                   size_t err_size);
struct json_object *lev_json_read_file(const char *path, char *err, size_t err_size);
/* The same reader with a tokener made by lev_json_tokener_new and kept
 * between files (json_tokener_free it; NULL: one made for this text): a
 * report of 10 000 summaries allocates one tokener, not one per file (each
 * a large allocation, which makes malloc consolidate the small chunks the
 * last file's objects left).  The limits are the same. */
struct json_tokener;
struct json_tokener *lev_json_tokener_new(void);
struct json_object *lev_json_parse_with(struct json_tokener *tok, const char *text, size_t len,
                                        const char *name, char *err, size_t err_size);
/* The whole of a regular file (a FIFO, a device or a folder is refused, never
 * opened for a blocking read), at most max bytes, NUL-terminated; *len its
 * length.  NULL with err filled and errno set (ENOENT: no such file). */
char *lev_file_read_bounded(const char *path, size_t max, size_t *len, char *err,
                            size_t err_size);

#endif
