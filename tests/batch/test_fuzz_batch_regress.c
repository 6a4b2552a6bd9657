/* The batch fuzz harness's inputs outside the fuzzer (tests/fuzz/fuzz_batch.h):
 * every input the fuzzer ever failed on (tests/fuzz/regress_batch/) and the
 * seed corpus (tests/fuzz/corpus_batch/) must be accepted or refused with a
 * message; the seeds that are whole sweeps and summaries must be accepted. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fuzz/fuzz_batch.h"

#include <dirent.h>

static uint8_t *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    uint8_t *b = malloc(LEV_FUZZ_BATCH_MAX_LEN + 1);
    *size = b ? fread(b, 1, LEV_FUZZ_BATCH_MAX_LEN + 1, f) : 0;
    fclose(f);
    return b;
}

/* Every file of dir (but dot files and README*): its result. */
static int each(const char *dir, int want_ok)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.' || !strncmp(e->d_name, "README", 6))
            continue;
        char p[1024];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        size_t size = 0;
        uint8_t *b = read_all(p, &size);
        assert_non_null(b);
        int rc = lev_fuzz_batch(b, size);
        if (rc == -2 || (want_ok && rc != 0))
            fail_msg("%s: result %d", p, rc);
        free(b);
        n++;
    }
    closedir(d);
    return n;
}

static void test_regressions(void **state)
{
    (void)state;
    each("tests/fuzz/regress_batch", 0);
}

static void test_seeds_load(void **state)
{
    (void)state;
    assert_true(each("tests/fuzz/corpus_batch", 1) >= 4);
}

/* The readers refuse what they must, with a message (independent of the
 * fuzzer: hand-made hostile JSON and sweep files). */
static void test_hostile_json(void **state)
{
    (void)state;
    char err[512];
    /* 100 000 nested arrays: the tokener's depth limit, not the stack */
    size_t n = 200000;
    char *deep = malloc(n + 3);
    assert_non_null(deep);
    deep[0] = '{';
    deep[1] = '"';
    memset(deep + 2, '[', n);
    deep[n + 2] = '\0';
    deep[1] = '[';
    deep[0] = '[';
    err[0] = '\0';
    assert_null(lev_json_parse(deep, strlen(deep), "deep", err, sizeof err));
    assert_non_null(strstr(err, "deep"));
    free(deep);
    /* a number, a list: not a summary */
    err[0] = '\0';
    assert_null(lev_json_parse("42", 2, "x", err, sizeof err));
    assert_non_null(strstr(err, "not a JSON object"));
    assert_null(lev_json_parse("[1,2,3]", 7, "x", err, sizeof err));
    assert_null(lev_json_parse("{\"a\": 1} junk", 13, "x", err, sizeof err));
    assert_null(lev_json_parse("{\"a\": 1", 7, "x", err, sizeof err));
    json_object *o = lev_json_parse("{\"a\": [1, 2]}", 13, "x", err, sizeof err);
    assert_non_null(o);
    json_object_put(o);
}

/* n nested arrays in an object: {"a":[[...]]} (depth n + 1) */
static char *nested(int n)
{
    char *s = malloc((size_t)(2 * n + 8));
    assert_non_null(s);
    strcpy(s, "{\"a\":");
    memset(s + 5, '[', (size_t)n);
    memset(s + 5 + n, ']', (size_t)n);
    strcpy(s + 5 + 2 * n, "}");
    return s;
}

/* One tokener kept between texts (the report reads 10 000 summaries with
 * one): every text gets the verdict and the message it gets alone, the
 * depth limit holds on every text, and nothing of a text cut short or
 * refused carries over into the next. */
static void test_reused_tokener(void **state)
{
    (void)state;
    struct json_tokener *tok = lev_json_tokener_new();
    assert_non_null(tok);
    char *ok_deep = nested(31), *too_deep = nested(32);   /* depth 32: the limit; 33: over */
    const char *texts[] = {"{\"a\": 1", "{\"a\": [1, 2]}", "42", "{\"b\": 2}", "[1,2,3]",
                           "{\"a\": 1} junk", "{\"c\": \"x\"}", too_deep, ok_deep, too_deep,
                           "{\"a\": tru", "{\"d\": null}"};
    for (int round = 0; round < 2; round++)
        for (size_t k = 0; k < sizeof texts / sizeof *texts; k++) {
            char e1[512] = "", e2[512] = "";
            size_t len = strlen(texts[k]);
            json_object *alone = lev_json_parse(texts[k], len, "x", e1, sizeof e1);
            json_object *kept = lev_json_parse_with(tok, texts[k], len, "x", e2, sizeof e2);
            if ((alone == NULL) != (kept == NULL) || strcmp(e1, e2))
                fail_msg("text %zu: alone %s \"%s\", with the kept tokener %s \"%s\"", k,
                         alone ? "parsed" : "refused", e1, kept ? "parsed" : "refused", e2);
            if (alone)
                assert_true(json_object_equal(alone, kept));
            json_object_put(alone);
            json_object_put(kept);
        }
    char err[512] = "";
    assert_null(lev_json_parse_with(tok, too_deep, strlen(too_deep), "x", err, sizeof err));
    assert_non_null(strstr(err, "deeper than 32"));
    json_object *o = lev_json_parse_with(tok, ok_deep, strlen(ok_deep), "x", err, sizeof err);
    assert_non_null(o);
    json_object_put(o);
    free(ok_deep);
    free(too_deep);
    json_tokener_free(tok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regressions),
        cmocka_unit_test(test_seeds_load),
        cmocka_unit_test(test_hostile_json),
        cmocka_unit_test(test_reused_tokener),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
