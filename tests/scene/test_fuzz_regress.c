/* The fuzz harness's inputs outside the fuzzer: every input the fuzzer ever
 * crashed on (tests/fuzz/regress/) must now load or fail with a message; the
 * shipped and bad scenes go through the same splitting (tests/fuzz/fuzz_input.h)
 * with the results they have as files. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fuzz/fuzz_input.h"

#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The bytes of a file; *size set. NULL if unreadable. */
static uint8_t *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    uint8_t *b = malloc(cap);
    size_t got;
    while (b && (got = fread(b + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            uint8_t *nb = realloc(b, 2 * cap);
            if (!nb) {
                free(b);
                b = NULL;
                break;
            }
            b = nb;
            cap *= 2;
        }
    }
    fclose(f);
    *size = n;
    return b;
}

typedef void (*FileCheck)(const char *path, const uint8_t *data, size_t size);

/* Runs check on every file of dir whose name ends with suffix (NULL: every
 * file but README*). Returns how many. */
static int each_file(const char *dir, const char *suffix, FileCheck check)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d))) {
        const char *name = e->d_name;
        size_t len = strlen(name);
        if (name[0] == '.' || !strncmp(name, "README", 6))
            continue;
        if (suffix && (len < strlen(suffix) || strcmp(name + len - strlen(suffix), suffix)))
            continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        size_t size = 0;
        uint8_t *data = read_all(path, &size);
        assert_non_null(data);
        check(path, data, size);
        free(data);
        n++;
    }
    closedir(d);
    return n;
}

static void check_regress(const char *path, const uint8_t *data, size_t size)
{
    char err[1024];
    int rc = lev_fuzz_load(data, size, err, sizeof err);
    if (rc == -1 && err[0] == '\0')
        fail_msg("%s: failed without a message", path);
    assert_true(rc == 0 || rc == -1 || (rc == 1 && size > LEV_FUZZ_MAX_LEN));
}

static void test_regress_inputs(void **state)
{
    (void)state;
    each_file("tests/fuzz/regress", NULL, check_regress);
}

static void check_good(const char *path, const uint8_t *data, size_t size)
{
    char err[1024];
    /* levs_scene_load_string resolves input.file against the current folder */
    assert_int_equal(chdir("scenes"), 0);
    int rc = lev_fuzz_load(data, size, err, sizeof err);
    assert_int_equal(chdir(".."), 0);
    if (rc != 0)
        fail_msg("%s: %s", path, err);
}

static void test_scenes_load(void **state)
{
    (void)state;
    assert_true(each_file("scenes", ".yaml", check_good) >= 5);
}

/* A bad scene fails with a message; when its "# expect:" text starts with
 * ":LINE: KEY" (a key of the file, not a path: those resolve elsewhere), the
 * same text. */
static void check_bad(const char *path, const uint8_t *data, size_t size)
{
    char err[1024], want[512] = "";
    const char *tag = "# expect: ";
    if (size > strlen(tag) && !memcmp(data, tag, strlen(tag))) {
        size_t k = 0;
        for (size_t i = strlen(tag); i < size && data[i] != '\n' && k + 1 < sizeof want; i++)
            want[k++] = (char)data[i];
        want[k] = '\0';
    }
    int rc = lev_fuzz_load(data, size, err, sizeof err);
    if (rc != -1 || err[0] == '\0')
        fail_msg("%s: rc %d, want an error", path, rc);
    bool has_nul = memchr(data, '\0', size) != NULL;   /* the harness splits there */
    if (want[0] == ':' && !has_nul && !strstr(want, "input.file") && !strstr(err, want))
        fail_msg("%s: want '%s' in '%s'", path, want, err);
}

static void test_bad_scenes_fail(void **state)
{
    (void)state;
    assert_true(each_file("tests/bad_scenes", ".yaml", check_bad) >= 40);
}

/* "#set " lines and NUL-separated pieces are overrides, after the file. */
static void test_overrides_split(void **state)
{
    (void)state;
    char err[1024];
    const char a[] = "duration: 5\n#set sphere.mass=-1\n";
    assert_int_equal(lev_fuzz_load((const uint8_t *)a, strlen(a), err, sizeof err), -1);
    assert_non_null(strstr(err, "--set sphere.mass: "));
    const char b[] = "duration: 5\0dt=1";
    assert_int_equal(lev_fuzz_load((const uint8_t *)b, sizeof b - 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "--set dt: must be in [1e-05, 0.01]"));
    const char c[] = "duration: 5\0dt=0.002\0seed=7";
    assert_int_equal(lev_fuzz_load((const uint8_t *)c, sizeof c - 1, err, sizeof err), 0);
    const char d[] = "sphere:\n  mass: 0.002\n#set sphere\n";
    assert_int_equal(lev_fuzz_load((const uint8_t *)d, strlen(d), err, sizeof err), -1);
    assert_non_null(strstr(err, "--set sphere: expected KEY=VALUE"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regress_inputs),
        cmocka_unit_test(test_scenes_load),
        cmocka_unit_test(test_bad_scenes_fail),
        cmocka_unit_test(test_overrides_split),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
