/* The one name table of input.type (core_input.c, indexed by LevInputType):
 * every name maps to its enum value and back, as written out here by hand,
 * and the scene key table's choices for input.type are exactly these names
 * (the key table stores a type by its name, not by the choice's position). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "core/core_input.h"
#include "scene/scene_internal.h"
#include "levitator/scene.h"

#include <string.h>

static const struct { const char *name; LevInputType type; } WANT[] = {
    {"constant", LEV_INPUT_CONSTANT},   {"steps", LEV_INPUT_STEPS},
    {"pulse", LEV_INPUT_PULSE},         {"pulse_train", LEV_INPUT_PULSE_TRAIN},
    {"ramp", LEV_INPUT_RAMP},           {"sine", LEV_INPUT_SINE},
    {"csv", LEV_INPUT_CSV},             {"pid", LEV_INPUT_PID},
    {"state_feedback", LEV_INPUT_STATE_FEEDBACK},
    {"plugin", LEV_INPUT_PLUGIN},       {"external", LEV_INPUT_EXTERNAL},
    {"log", LEV_INPUT_LOG},
};
#define N_WANT (int)(sizeof WANT / sizeof WANT[0])

static void test_names_both_ways(void **state)
{
    (void)state;
    for (int k = 0; k < N_WANT; k++) {
        assert_string_equal(lev_input_type_name(WANT[k].type), WANT[k].name);
        assert_int_equal(lev_input_type_parse(WANT[k].name), (int)WANT[k].type);
    }
    assert_string_equal(lev_input_type_name((LevInputType)999), "?");
    assert_string_equal(lev_input_type_name((LevInputType)-1), "?");
    assert_int_equal(lev_input_type_parse("Constant"), -1);
    assert_int_equal(lev_input_type_parse(""), -1);
    assert_int_equal(lev_input_type_parse(NULL), -1);
}

static void test_key_table_choices_are_the_names(void **state)
{
    (void)state;
    size_t r = levs_row("input.type");
    assert_true(r < levs_n_rows);
    const char *p = levs_rows[r].choices;
    assert_non_null(p);
    int n = 0;
    while (*p) {
        char word[64];
        size_t len = strcspn(p, "|");
        assert_true(len < sizeof word);
        memcpy(word, p, len);
        word[len] = '\0';
        int t = lev_input_type_parse(word);
        if (t < 0)
            print_error("input.type choice '%s' has no name in core_input.c\n", word);
        assert_true(t >= 0);
        assert_string_equal(lev_input_type_name((LevInputType)t), word);
        n++;
        p += len + (p[len] == '|');
    }
    assert_int_equal(n, N_WANT);
}

/* A scene stores the type its text names, whatever the order of the choices. */
static void test_scene_stores_the_named_type(void **state)
{
    (void)state;
    static const char *const texts[] = {"input:\n  type: sine\n", "input:\n  type: ramp\n"};
    static const LevInputType types[] = {LEV_INPUT_SINE, LEV_INPUT_RAMP};
    for (int k = 0; k < 2; k++) {
        LevModel m;
        char err[1024];
        int rc = levs_scene_load_string("t.yaml", texts[k], NULL, 0, &m, err, sizeof err);
        if (rc != 0)
            print_error("%s\n", err);
        assert_int_equal(rc, 0);
        assert_int_equal(m.input.type, types[k]);
        lev_model_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_both_ways),
        cmocka_unit_test(test_key_table_choices_are_the_names),
        cmocka_unit_test(test_scene_stores_the_named_type),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
