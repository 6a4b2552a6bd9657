/* The YAML loader (src/util/util_yaml.c) against libyaml's own loader
 * (yaml_parser_load), the independent reference: for every scene, sweep,
 * bad scene and fuzz seed in the repository and for hand-written texts
 * (anchors, aliases, flow and block styles, empty values, comments), both
 * trees must be the same node for node: type, value, style, marks, items,
 * pairs.  Then the refusals, each at its line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/util_yaml.h"
#include "fuzz/yaml_same.h"
#include "text_file.h"

/* Compare the two loaders on text; returns 1 when both built a tree. */
static int compare(const char *text, size_t len, const char *what)
{
    yaml_document_t a, b;
    LevYamlError e;
    int docs = 0;
    LevYamlScan rc = lev_yaml_load(text, len, 64, 1000000, &a, &e);
    int ok = yaml_reference_load(text, len, &b, &docs);
    if (rc != LEV_YAML_SCAN_OK) {
        /* refused: libyaml refuses it too, or it is one of the loader's own
         * refusals (a tag, a NUL, a second document: libyaml loads those) */
        if (ok)
            yaml_document_delete(&b);
        if (rc == LEV_YAML_SCAN_SYNTAX && ok)
            fail_msg("%s: refused at line %d (%s), libyaml loads it", what, e.line, e.problem);
        if (rc == LEV_YAML_SCAN_MULTI && docs < 2)
            fail_msg("%s: refused as %d documents", what, docs);
        return 0;
    }
    if (!ok)
        fail_msg("%s: loaded, libyaml refuses it", what);
    char why[256];
    if (!yaml_same_tree(&a, &b, why, sizeof why))
        fail_msg("%s: %s", what, why);
    yaml_document_delete(&a);
    yaml_document_delete(&b);
    return 1;
}

/* Every YAML text of the repository: scenes, sweeps, bad scenes, logs'
 * descriptors, fuzz seeds. */
static void test_repository_texts(void **state)
{
    (void)state;
    const char *pats[] = {"scenes/*.yaml", "sweeps/*.yaml", "examples/*/*.yaml",
                          "tests/bad_scenes/*.yaml", "tests/*/*.yaml", "tests/fuzz/corpus*/*",
                          "tests/fuzz/regress/*", "tests/fuzz/regress_batch/*"};
    int files = 0, trees = 0;
    for (size_t p = 0; p < sizeof pats / sizeof *pats; p++) {
        glob_t g;
        if (glob(pats[p], 0, NULL, &g) != 0)
            continue;
        for (size_t i = 0; i < g.gl_pathc; i++) {
            size_t len = 0;
            char *s = text_file_read(g.gl_pathv[i], &len);
            assert_non_null(s);
            trees += compare(s, len, g.gl_pathv[i]);
            files++;
            free(s);
        }
        globfree(&g);
    }
    /* run from the repository's top folder: the scenes alone are > 20 */
    assert_true(files > 100);
    assert_true(trees > 60);
}

static void test_hand_written(void **state)
{
    (void)state;
    const char *t[] = {
        "",
        "# only a comment\n",
        "a: 1\n",
        "a:\nb: ~\nc: ''\n",
        "a: &x 1\nb: *x\nc: [*x, *x]\n",
        "a: &m {p: 1, q: [2, 3]}\nb: *m\n",
        "a: &s [1, &t 2, *t]\nb: [*s, *t]\n",
        "a: &r [*r]\n",                                   /* an alias inside its own anchor */
        "- a\n- - b\n  - c\n- {d: e}\n",
        "? complex\n: key\n",
        "a: |\n  block\n  text\nb: >\n  folded\n  text\n",
        "a: \"dq \\u00e9 \\t\"\nb: 'sq ''x'''\n",
        "{a: [1, {b: [2, [3, [4]]]}]}\n",
        "a: 1\n...\n",
        "--- \na: 1\n",
        "%YAML 1.1\n---\na: 1\n",
        "key with spaces: value # comment\n",
        "a: [1,\n  2,\n  3]\n",
        "[]\n",
        "{}\n",
        "plain\n",
    };
    for (size_t i = 0; i < sizeof t / sizeof *t; i++) {
        char what[64];
        snprintf(what, sizeof what, "text %zu", i);
        assert_int_equal(compare(t[i], strlen(t[i]), what), 1);
    }
    /* the first two have no root, the rest do */
    yaml_document_t d;
    LevYamlError e;
    assert_int_equal(lev_yaml_load("", 0, 64, 100, &d, &e), LEV_YAML_SCAN_OK);
    assert_null(yaml_document_get_root_node(&d));
    yaml_document_delete(&d);
}

/* rc and line of the loader on text, with max depth 3 and 10 values. */
static LevYamlScan refused(const char *text, size_t len, int line, LevYamlError *e)
{
    yaml_document_t d;
    LevYamlScan rc = lev_yaml_load(text, len, 3, 10, &d, e);
    if (rc == LEV_YAML_SCAN_OK)
        yaml_document_delete(&d);
    else
        assert_int_equal(e->line, line);
    return rc;
}

static void test_refusals(void **state)
{
    (void)state;
    LevYamlError e;
#define R(TEXT, LINE) refused(TEXT, sizeof TEXT - 1, LINE, &e)
    assert_int_equal(R("a:\n  b:\n    c: 1\n", 0), LEV_YAML_SCAN_OK);        /* depth 3 */
    assert_int_equal(R("a:\n  b:\n    c:\n      d: 1\n", 4), LEV_YAML_SCAN_DEEP);
    assert_int_equal(R("a: [1, 2, 3, 4]\n", 0), LEV_YAML_SCAN_OK);          /* 7 values */
    assert_int_equal(R("a: 1\nb: 2\nc: 3\nd: 4\ne: 5\n", 5), LEV_YAML_SCAN_MANY);
    assert_int_equal(R("a: 1\nb: !!str 2\n", 2), LEV_YAML_SCAN_TAG);
    assert_string_equal(e.tag, "tag:yaml.org,2002:str");
    assert_int_equal(R("a: 1\nb: \"x\\0y\"\n", 2), LEV_YAML_SCAN_NUL);
    assert_int_equal(R("a: 1\n---\nb: 2\n", 3), LEV_YAML_SCAN_MULTI);
    /* a problem in the second document is named as that problem */
    assert_int_equal(R("a: 1\n---\nb: !t 2\n", 3), LEV_YAML_SCAN_TAG);
    assert_int_equal(R("a: *x\n", 1), LEV_YAML_SCAN_SYNTAX);
    assert_string_equal(e.problem, "found undefined alias");
    assert_int_equal(R("a: &x 1\nb: &x 2\n", 2), LEV_YAML_SCAN_SYNTAX);
    assert_string_equal(e.problem, "found duplicate anchor");
    assert_int_equal(R("a: [1,\nb: 2\n", 3), LEV_YAML_SCAN_SYNTAX);
    /* the first problem wins: the tag on line 1 before the depth on line 2 */
    assert_int_equal(R("a: !t 1\nb: {c: {d: {e: 1}}}\n", 1), LEV_YAML_SCAN_TAG);
#undef R
}

/* Anchors are found by name, not by position: 5000 anchors, aliased in a
 * scrambled order (index 7919 k mod N), build the tree libyaml builds. */
static void test_many_anchors(void **state)
{
    (void)state;
    enum { N = 5000 };
    size_t cap = (size_t)N * 24 + 64, at = 0;
    char *s = malloc(cap);
    assert_non_null(s);
    at += (size_t)snprintf(s + at, cap - at, "a: [");
    for (int i = 0; i < N; i++)
        at += (size_t)snprintf(s + at, cap - at, "%s&a%d %d", i ? "," : "", i, i);
    at += (size_t)snprintf(s + at, cap - at, "]\nb: [");
    for (int i = 0; i < N; i++)
        at += (size_t)snprintf(s + at, cap - at, "%s*a%d", i ? "," : "", (int)(7919L * i % N));
    at += (size_t)snprintf(s + at, cap - at, "]\n");
    assert_int_equal(compare(s, at, "anchors"), 1);
    free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_repository_texts),
        cmocka_unit_test(test_hand_written),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_many_anchors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
