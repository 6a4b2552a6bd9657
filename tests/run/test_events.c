/* The events observer on scripted samples: contacts closer than
 * LEV_EVENT_MERGE_GAP merge into one event (duration, peak penetration over
 * all its contacts, approach speed of its first contact, contacts merged),
 * rows come sorted by start time, saturation is not merged. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "run/run_events.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DT 0.001

/* One scripted sample every DT; bits of contacts, the depth and approach
 * speed at the wall, the voltage saturation flag. */
static void feed(LevEventLog *e, long k, unsigned bits, double wall_depth, double wall_speed,
                 bool sat)
{
    LevSample s;
    memset(&s, 0, sizeof s);
    s.t = (double)k * DT;
    s.y = 0.1;
    s.contacts = bits;
    s.depth[1] = wall_depth;
    s.normal_speed[1] = wall_speed;
    s.depth[0] = (bits & LEV_CONTACT_GRILLE) ? 2e-6 : 0.0;
    s.normal_speed[0] = (bits & LEV_CONTACT_GRILLE) ? 0.5 : 0.0;
    s.sat_voltage = sat;
    assert_int_equal(lev_events_observe(e, &s), 0);
}

static void scripted_merge_and_sort(void **st)
{
    (void)st;
    LevModel m;
    lev_model_default(&m);
    m.dt = DT;
    char path[] = "/tmp/lev_events_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    LevEventLog e;
    char err[256];
    assert_int_equal(lev_events_create(&e, &m, path, err, sizeof err), 0);
    /* wall: touches at steps 100-102 (speed 0.2), 105-106, 110 (3 and 4 ms gaps:
     * one event), then again at 200 (90 ms later: a second event).
     * grille: touches at 150-160, while the voltage saturates from 104 to 300:
     * the voltage event starts before the grille one but ends after it. */
    for (long k = 0; k <= 400; k++) {
        unsigned bits = 0;
        double depth = 0.0, speed = 0.0;
        if ((k >= 100 && k <= 102) || (k >= 105 && k <= 106) || k == 110 || k == 200) {
            bits |= LEV_CONTACT_WALL;
            depth = k == 105 ? 3.5e-6 : 1e-6;
            speed = k == 100 ? 0.2 : k == 105 ? 0.9 : 0.0;   /* the first contact's speed counts */
        }
        if (k >= 150 && k <= 160)
            bits |= LEV_CONTACT_GRILLE;
        feed(&e, k, bits, depth, speed, k >= 104 && k < 300);
    }
    assert_int_equal(lev_events_finish(&e, err, sizeof err), 0);
    assert_int_equal(e.count[LEV_EV_WALL], 2);
    assert_int_equal(e.count[LEV_EV_GRILLE], 1);
    assert_int_equal(e.count[LEV_EV_VOLTAGE], 1);
    /* 3 + 2 + 1 + 1 samples in wall contact, the first not counted (t = 0 is not it) */
    assert_true(fabs(e.time_in[LEV_EV_WALL] - 7 * DT) < 1e-12);

    /* the rows, byte for byte (decimals as documented) */
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line,
        "start,end,kind,impact_speed,peak_penetration,duration,peak_penetration_um,contacts\n");
    /* one interval definition (run_events.h): samples k0..k1 cover the steps
     * (t[k0 - 1], t[k1]]: start = (k0 - 1) DT, end = k1 DT; duration = the
     * steps that show it (wall: 3 + 2 + 1 = 6 of the 11 from 99 to 110 ms;
     * their sum 6 + 1 = 7 DT is time_in above) */
    const char *want[] = {
        "0.0990000,0.1100000,wall,0.200000,0.000003500,0.0060000,3.500,3\n",
        "0.1030000,0.2990000,voltage,,,0.1960000,,1\n",
        "0.1490000,0.1600000,grille,0.500000,0.000002000,0.0110000,2.000,1\n",
        "0.1990000,0.2000000,wall,0.000000,0.000001000,0.0010000,1.000,1\n",
    };
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        assert_non_null(fgets(line, sizeof line, f));
        assert_string_equal(line, want[k]);
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    unlink(path);
}

/* A gap of exactly LEV_EVENT_MERGE_GAP splits; one step less merges. */
static void gap_boundary(void **st)
{
    (void)st;
    LevModel m;
    lev_model_default(&m);
    m.dt = DT;
    const long gap_steps = (long)llround(LEV_EVENT_MERGE_GAP / DT);
    for (int split = 0; split <= 1; split++) {
        LevEventLog e;
        char err[256];
        assert_int_equal(lev_events_create(&e, &m, NULL, err, sizeof err), 0);
        long second = 10 + gap_steps + (split ? 0 : -1);   /* contact ends at step 11 */
        for (long k = 0; k <= 100; k++)
            feed(&e, k, (k == 10 || k == second + 1) ? LEV_CONTACT_WALL : 0u, 0.0, 0.0, false);
        assert_int_equal(lev_events_finish(&e, err, sizeof err), 0);
        assert_int_equal(e.count[LEV_EV_WALL], split ? 2 : 1);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scripted_merge_and_sort),
        cmocka_unit_test(gap_boundary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
