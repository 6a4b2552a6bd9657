/* The numeric CSV reader (src/util/util_csvread.c): the default (header required) and
 * the scene loader's options (header optional, columns by position or by the
 * caller's names, extra fields ignored, the line cap), on hand-written files
 * whose numbers and line numbers are read off the text below. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "util/util_csvread.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

/* A temp file under /tmp holding `len` bytes of text; path into buf. */
static void tmp_file(char *buf, size_t size, const char *text, size_t len)
{
    snprintf(buf, size, "/tmp/levcsv_XXXXXX");
    int fd = mkstemp(buf);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    fclose(f);
}

/* Read `text` with opt; returns lev_csvread_opt's result. */
static int read_text(const char *text, const LevCsvOptions *opt, LevCsvTable *t, LevCsvError *e)
{
    char path[64];
    tmp_file(path, sizeof path, text, strlen(text));
    int rc = lev_csvread_opt(path, opt, t, e);
    unlink(path);
    return rc;
}

/* lev_csvread on `text`: must fail with err == PATH + want. */
static void expect_default_err(const char *text, const char *want)
{
    char path[64], full[256], err[1024];
    tmp_file(path, sizeof path, text, strlen(text));
    LevCsvTable t;
    assert_int_equal(lev_csvread(path, &t, err, sizeof err), -1);
    assert_int_equal(t.n_cols, 0);
    assert_null(t.data);
    snprintf(full, sizeof full, "%s%s", path, want);
    if (strcmp(err, full))
        print_error("got  '%s'\nwant '%s'\n", err, full);
    assert_string_equal(err, full);
    unlink(path);
}

/* ---- the default: a header names the columns ------------------------- */

static void test_default_reads_rows(void **st)
{
    (void)st;
    static const char text[] =
        "# comment first\n"           /* 1 */
        "\n"                          /* 2 */
        " voltage , current,speed\r\n" /* 3: header, spaces and CR */
        "1,0.25,100\n"                /* 4 */
        "   # indented comment\n"     /* 5 */
        "2.5e0, -3 ,1e-3 # note\n"    /* 6 */
        "\t\n"                        /* 7 */
        "0x10,.5,7";                  /* 8: no final newline; strtod reads hex */
    char path[64], err[256];
    tmp_file(path, sizeof path, text, strlen(text));
    LevCsvTable t;
    int rc = lev_csvread(path, &t, err, sizeof err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    unlink(path);
    assert_int_equal(t.n_cols, 3);
    assert_int_equal(t.n_rows, 3);
    assert_int_equal(t.header_line, 3);
    assert_string_equal(t.names[0], "voltage");
    assert_string_equal(t.names[1], "current");
    assert_string_equal(t.names[2], "speed");
    assert_int_equal(lev_csvread_col(&t, "speed"), 2);
    assert_int_equal(lev_csvread_col(&t, "back_emf"), -1);
    static const double want[3][3] = { { 1, 0.25, 100 }, { 2.5, -3, 0.001 }, { 16, 0.5, 7 } };
    static const int lines[3] = { 4, 6, 8 };
    for (int r = 0; r < 3; r++) {
        assert_int_equal(t.line[r], lines[r]);
        for (int c = 0; c < 3; c++)
            assert_true(t.data[3 * r + c] == want[r][c]);
    }
    lev_csvread_free(&t);
    assert_int_equal(t.n_cols, 0);
    assert_null(t.names);
}

static void test_default_header_only(void **st)
{
    (void)st;
    LevCsvTable t;
    LevCsvError e;
    assert_int_equal(read_text("a,b\n# nothing\n", NULL, &t, &e), 0);
    assert_int_equal(t.n_cols, 2);
    assert_int_equal(t.n_rows, 0);
    lev_csvread_free(&t);
}

static void test_default_errors(void **st)
{
    (void)st;
    expect_default_err("a,b\n1,2\n3,x\n", ":3: b: not a number: 'x'");
    expect_default_err("a,b\n1,2\n3,\n", ":3: b: not a number: ''");
    expect_default_err("a,b\n1,2 3\n", ":2: b: not a number: '2 3'");
    expect_default_err("a,b\n-inf,2\n", ":2: a: not a finite number: '-inf'");
    expect_default_err("a,b\n1,nan\n", ":2: b: not a finite number: 'nan'");
    expect_default_err("a,b\n1,1e999\n", ":2: b: not a finite number: '1e999'");
    expect_default_err("a,b,c\n\n1,2\n", ":3: c: missing (the row has 2 of 3 columns)");
    expect_default_err("a,b,c\n1\n", ":2: b: missing (the row has 1 of 3 columns)");
    expect_default_err("a,b\n1,2,3\n", ":2: row: more than the header's 2 columns");
    expect_default_err("a,,b\n", ":1: header: empty column name");
    expect_default_err("a,b,\n", ":1: header: empty column name");
    expect_default_err("", ": no header line");
    expect_default_err("# only\n\n  \n", ": no header line");
}

/* nan_missing: what `run` writes for absent values (xhat_* without an
 * observer) reads as NaN; inf and 1e999 stay errors. */
static void test_nan_missing(void **st)
{
    (void)st;
    LevCsvOptions o = { .nan_missing = true };
    LevCsvTable t;
    LevCsvError e;
    assert_int_equal(read_text("a,b\n1,nan\n-nan,2\n", &o, &t, &e), 0);
    assert_int_equal(t.n_rows, 2);
    assert_true(t.data[0] == 1.0);
    assert_true(isnan(t.data[1]));
    assert_true(isnan(t.data[2]));
    assert_true(t.data[3] == 2.0);
    lev_csvread_free(&t);
    assert_int_equal(read_text("a,b\n1,inf\n", &o, &t, &e), -1);
    assert_string_equal(e.what, "not a finite number: 'inf'");
    assert_int_equal(read_text("a,b\n1,1e999\n", &o, &t, &e), -1);
}

static void test_nul_byte(void **st)
{
    (void)st;
    static const char text[] = "a,b\n1,2\0\n";   /* the NUL inside the second line */
    char path[64];
    tmp_file(path, sizeof path, text, sizeof text - 1);
    LevCsvTable t;
    LevCsvError e;
    assert_int_equal(lev_csvread_opt(path, NULL, &t, &e), -1);
    assert_int_equal(e.line, 2);
    assert_string_equal(e.what, "a NUL byte (not a text file)");
    unlink(path);
}

static void test_open_and_read_errors(void **st)
{
    (void)st;
    LevCsvTable t;
    LevCsvError e;
    char err[256];
    assert_int_equal(lev_csvread_opt("/tmp/levcsv_no_such_file.csv", NULL, &t, &e), -1);
    assert_int_equal(e.sys_errno, ENOENT);
    assert_int_equal(e.line, 0);
    assert_int_equal(lev_csvread("/tmp/levcsv_no_such_file.csv", &t, err, sizeof err), -1);
    assert_string_equal(err, "/tmp/levcsv_no_such_file.csv: cannot open: No such file or directory");
    /* a folder opens but cannot be read */
    assert_int_equal(lev_csvread_opt("/tmp", NULL, &t, &e), -1);
    assert_int_equal(e.sys_errno, EISDIR);
    assert_int_equal(lev_csvread("/tmp", &t, err, sizeof err), -1);
    assert_string_equal(err, "/tmp: cannot read: Is a directory");
    /* the errors about a file's content have no errno */
    assert_int_equal(read_text("a\nx\n", NULL, &t, &e), -1);
    assert_int_equal(e.sys_errno, 0);
    assert_int_equal(e.line, 2);
    assert_string_equal(e.where, "a");
}

/* ---- the line cap --------------------------------------------------- */

/* A file of `n` characters 'k' then "\n" (or none), read with max_line. */
static int read_long(int n, bool newline, int max_line, LevCsvTable *t, LevCsvError *e)
{
    char *text = malloc((size_t)n + 16);
    assert_non_null(text);
    memcpy(text, "x\n", 2);           /* a header, then the long line as one field */
    memset(text + 2, '1', (size_t)n);
    size_t len = 2 + (size_t)n;
    if (newline)
        text[len++] = '\n';
    char path[64];
    tmp_file(path, sizeof path, text, len);
    free(text);
    const LevCsvOptions o = { .max_line = max_line };
    int rc = lev_csvread_opt(path, &o, t, e);
    unlink(path);
    return rc;
}

static void test_line_cap(void **st)
{
    (void)st;
    LevCsvTable t;
    LevCsvError e;
    /* exactly the default cap is read as a line: 4096 digits, a number too
     * large to be finite (not "line longer than") */
    assert_int_equal(read_long(LEV_CSV_MAX_LINE, true, 0, &t, &e), -1);
    assert_int_equal(e.line, 2);
    assert_int_equal(strncmp(e.what, "not a finite number: '1111111111", 32), 0);
    /* exactly a cap of 300: 300 digits = 1.11e299, with and without the newline */
    for (int nl = 0; nl < 2; nl++) {
        assert_int_equal(read_long(300, nl, 300, &t, &e), 0);
        assert_int_equal(t.n_rows, 1);
        assert_true(t.data[0] > 1.1e299 && t.data[0] < 1.2e299);
        lev_csvread_free(&t);
        /* one more character is refused at its line, even at the end of the file */
        assert_int_equal(read_long(301, nl, 300, &t, &e), -1);
        assert_int_equal(e.line, 2);
        assert_string_equal(e.what, "line longer than 300 characters");
    }
    /* the default cap */
    assert_int_equal(read_long(LEV_CSV_MAX_LINE + 1, true, 0, &t, &e), -1);
    assert_int_equal(e.line, 2);
    assert_string_equal(e.what, "line longer than 4096 characters");
    /* /dev/zero: an endless line, refused at line 1 */
    char err[256];
    assert_int_equal(lev_csvread("/dev/zero", &t, err, sizeof err), -1);
    assert_string_equal(err, "/dev/zero:1: line longer than 4096 characters");
}

/* ---- header optional ------------------------------------------------ */

static void test_optional_header_positional(void **st)
{
    (void)st;
    const LevCsvOptions o = { .header_optional = true };
    LevCsvTable t;
    LevCsvError e;
    /* no header: columns named "1", "2", "3" by position */
    assert_int_equal(read_text("# c\n0,1,2\n3,4,5\n", &o, &t, &e), 0);
    assert_int_equal(t.header_line, 0);
    assert_int_equal(t.n_cols, 3);
    assert_int_equal(t.n_rows, 2);
    assert_int_equal(lev_csvread_col(&t, "1"), 0);
    assert_int_equal(lev_csvread_col(&t, "3"), 2);
    assert_true(t.data[5] == 5 && t.line[1] == 3);
    lev_csvread_free(&t);
    /* a header: the first field is not a number */
    assert_int_equal(read_text("\ntime,volts\n0,1\n", &o, &t, &e), 0);
    assert_int_equal(t.header_line, 2);
    assert_string_equal(t.names[1], "volts");
    assert_int_equal(t.n_rows, 1);
    assert_int_equal(t.line[0], 3);
    lev_csvread_free(&t);
    /* inf / nan are numbers, so such a first line is a row and fails as one */
    assert_int_equal(read_text("inf,1\n", &o, &t, &e), -1);
    assert_int_equal(e.line, 1);
    assert_string_equal(e.where, "1");
    assert_string_equal(e.what, "not a finite number: 'inf'");
    /* only the first line can be a header */
    assert_int_equal(read_text("0,1\nt,v\n", &o, &t, &e), -1);
    assert_int_equal(e.line, 2);
    assert_string_equal(e.what, "not a number: 't'");
    /* the first row fixes the count */
    assert_int_equal(read_text("0,1\n2,3,4\n", &o, &t, &e), -1);
    assert_string_equal(e.where, "row");
    assert_string_equal(e.what, "more than the first row's 2 columns");
    assert_int_equal(read_text("0,1\n2\n", &o, &t, &e), -1);
    assert_string_equal(e.where, "2");
    assert_string_equal(e.what, "missing (the row has 1 of 2 columns)");
    /* an empty file is no error here (the caller decides) */
    assert_int_equal(read_text("", &o, &t, &e), 0);
    assert_int_equal(t.n_rows, 0);
    lev_csvread_free(&t);
}

/* The scene loader's options: "t,v" by position, more fields ignored. */
static void test_named_columns_ignore_extra(void **st)
{
    (void)st;
    static const char *const tv[2] = { "t", "v" };
    const LevCsvOptions o = { .header_optional = true, .names = tv, .n_names = 2,
                              .ignore_extra = true };
    LevCsvTable t;
    LevCsvError e;
    assert_int_equal(read_text("time,volts,note\n0,1.5,9\n0.5, 2\n1,3,4,5 # more\n", &o, &t, &e), 0);
    assert_int_equal(t.n_cols, 2);
    assert_string_equal(t.names[0], "t");   /* the caller's names, not the header's */
    assert_string_equal(t.names[1], "v");
    assert_int_equal(t.header_line, 1);
    assert_int_equal(t.n_rows, 3);
    static const double want[6] = { 0, 1.5, 0.5, 2, 1, 3 };
    for (int i = 0; i < 6; i++)
        assert_true(t.data[i] == want[i]);
    lev_csvread_free(&t);
    /* no header */
    assert_int_equal(read_text("0,1,2\n1e-1,2.5\n", &o, &t, &e), 0);
    assert_int_equal(t.header_line, 0);
    assert_int_equal(t.n_rows, 2);
    assert_true(t.data[2] == 0.1 && t.data[3] == 2.5);
    lev_csvread_free(&t);
    /* a short row or header names the expected columns and quotes the line */
    assert_int_equal(read_text("0 1\n", &o, &t, &e), -1);
    assert_int_equal(e.line, 1);
    assert_string_equal(e.where, "");
    assert_string_equal(e.what, "expected 't,v' (got '0 1')");
    assert_int_equal(read_text("t\n0\n", &o, &t, &e), -1);
    assert_int_equal(e.line, 1);
    assert_string_equal(e.what, "expected 't,v' (got 't')");
    assert_int_equal(read_text("0,1\n  2 # c\n", &o, &t, &e), -1);
    assert_int_equal(e.line, 2);
    assert_string_equal(e.what, "expected 't,v' (got '2')");
    /* without ignore_extra the names fix the count */
    const LevCsvOptions strict = { .names = tv, .n_names = 2 };
    assert_int_equal(read_text("a,b\n0,1,2\n", &strict, &t, &e), -1);
    assert_string_equal(e.what, "more than the header's 2 columns");
    /* nonsense options */
    const LevCsvOptions bad = { .names = tv, .n_names = 0 };
    assert_int_equal(read_text("a\n", &bad, &t, &e), -1);
}

static void test_number(void **st)
{
    (void)st;
    static const struct { const char *s; int rc; double x; } cases[] = {
        { "0", 0, 0 }, { "-2.5", 0, -2.5 }, { "+1e3", 0, 1000 }, { ".25", 0, 0.25 },
        { "0x10", 0, 16 }, { "1e-400", 0, 0 },   /* underflow to zero is a number */
        { "", 1, 0 }, { "abc", 1, 0 }, { "1 2", 1, 0 }, { "1,", 1, 0 }, { " 1", 0, 1 },
        { "inf", 2, 0 }, { "-Infinity", 2, 0 }, { "nan", 2, 0 }, { "1e999", 2, 0 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double x = -7;
        int rc = lev_csvread_number(cases[i].s, &x);
        if (rc != cases[i].rc)
            print_error("'%s': %d, want %d\n", cases[i].s, rc, cases[i].rc);
        assert_int_equal(rc, cases[i].rc);
        assert_true(x == (rc == 0 ? cases[i].x : -7));   /* untouched unless a number */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_number),
        cmocka_unit_test(test_default_reads_rows),
        cmocka_unit_test(test_default_header_only),
        cmocka_unit_test(test_default_errors),
        cmocka_unit_test(test_nul_byte),
        cmocka_unit_test(test_nan_missing),
        cmocka_unit_test(test_open_and_read_errors),
        cmocka_unit_test(test_line_cap),
        cmocka_unit_test(test_optional_header_positional),
        cmocka_unit_test(test_named_columns_ignore_extra),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
