/* The FMU's variables (fmu_vars.h): inputs, outputs, the scene's parameters. */
#include "fmu/fmu_vars.h"

#include "levitator/version.h"
#include "scene/scene_internal.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const LevfVar OUTPUTS[LEVF_N_OUT] = {
    [LEVF_OUT_Y] = {"y", 0, false, LEVF_OUTPUT, "m", "height of the sphere's lowest point above the grille", 0, -1},
    [LEVF_OUT_VY] = {"vy", 0, false, LEVF_OUTPUT, "m/s", "vertical velocity of the sphere", 0, -1},
    [LEVF_OUT_X] = {"x", 0, false, LEVF_OUTPUT, "m", "horizontal position of the centre (tube axis = 0)", 0, -1},
    [LEVF_OUT_Z] = {"z", 0, false, LEVF_OUTPUT, "m", "horizontal position of the centre, the other axis", 0, -1},
    [LEVF_OUT_OMEGA] = {"omega", 0, false, LEVF_OUTPUT, "rad/s", "fan speed", 0, -1},
    [LEVF_OUT_CURRENT] = {"current", 0, false, LEVF_OUTPUT, "A", "armature current (0 for motor.model pt2)", 0, -1},
    [LEVF_OUT_VOLTAGE] = {"applied_voltage", 0, false, LEVF_OUTPUT, "V",
                          "voltage applied over the last internal step (after saturation and current limit)", 0, -1},
    [LEVF_OUT_PENETRATION] = {"penetration", 0, false, LEVF_OUTPUT, "m",
                              "deepest penetration into a wall over the last internal step", 0, -1},
    [LEVF_OUT_GRILLE] = {"contact_grille", 0, true, LEVF_OUTPUT, NULL, "the sphere touched the grille in the last internal step", 0, -1},
    [LEVF_OUT_WALL] = {"contact_wall", 0, true, LEVF_OUTPUT, NULL, "the sphere touched the tube wall in the last internal step", 0, -1},
    [LEVF_OUT_CAP] = {"contact_cap", 0, true, LEVF_OUTPUT, NULL, "the sphere touched the top cap in the last internal step", 0, -1},
    [LEVF_OUT_SAT_V] = {"saturated_voltage", 0, true, LEVF_OUTPUT, NULL,
                        "the command was outside [0, motor.v_max] over the last internal step", 0, -1},
    [LEVF_OUT_SAT_I] = {"saturated_current", 0, true, LEVF_OUTPUT, NULL,
                        "the driver's current limit changed the voltage over the last internal step", 0, -1},
};

bool levf_closed_loop(const LevModel *m) { return m->input.type >= LEV_INPUT_PID; }

/* Is key table row r a parameter of an FMU of model m? */
static bool is_param(const LevModel *m, const KeyRow *r)
{
    if (r->kind != K_NUM)
        return false;
    const char *n = r->name;
    if (!strncmp(n, "render.", 7) || !strncmp(n, "output.", 7) || !strcmp(n, "duration"))
        return false;
    bool closed = levf_closed_loop(m);
    if (!strncmp(n, "sensor.", 7))
        return closed;   /* the controller's sensor */
    if (strncmp(n, "input.", 6))
        return true;
    /* input.*: the voltage input replaces an open-loop input; a controller's own gains */
    static const char *const USES[] = {
        [LEV_INPUT_PID] = "|kp|ki|kd|d_filter|sample_period|tracking_time|",
        [LEV_INPUT_STATE_FEEDBACK] = "|r|observer_speed|sample_period|tracking_time|",
        [LEV_INPUT_PLUGIN] = "|sample_period|",
        [LEV_INPUT_EXTERNAL] = "|sample_period|",
    };
    if (!closed || (size_t)m->input.type >= sizeof USES / sizeof USES[0] || !USES[m->input.type])
        return false;
    char word[64];
    snprintf(word, sizeof word, "|%s|", n + 6);
    return strstr(USES[m->input.type], word) != NULL;
}

double levf_param_value(const LevModel *m, int row)
{
    return *(const double *)((const char *)m + levs_rows[row].off);
}

int levf_vars(const LevModel *m, int fmi_version, LevfVar *out)
{
    int n = 0;
    if (fmi_version == 3)
        out[n++] = (LevfVar){"time", LEVF_VR_TIME, false, LEVF_INDEPENDENT, "s", "simulation time", 0, -1};
    bool closed = levf_closed_loop(m);
    out[n++] = (LevfVar){"voltage", LEVF_VR_VOLTAGE, false, LEVF_INPUT, "V",
                         closed ? "commanded voltage (unused: the scene's controller commands)"
                                : "commanded voltage, held over each communication step (replaces the scene's input)",
                         0.0, -1};
    out[n++] = (LevfVar){"setpoint", LEVF_VR_SETPOINT, false, LEVF_INPUT, "m",
                         closed ? "height setpoint of the scene's controller (replaces input.setpoints)"
                                : "height setpoint (unused: the scene has no controller)",
                         closed && m->input.n_setpoints > 0 ? m->input.setpoints[0].value : 0.0, -1};
    out[n++] = (LevfVar){"force", LEVF_VR_FORCE, false, LEVF_INPUT, "N",
                         "external vertical force on the sphere (+ up), held over each communication step", 0.0, -1};
    for (int k = 0; k < LEVF_N_OUT; k++) {
        out[n] = OUTPUTS[k];
        out[n++].vr = LEVF_VR_OUT + (unsigned)k;
    }
    for (size_t i = 0; i < levs_n_rows && n < LEVF_MAX_VARS; i++) {
        const KeyRow *r = &levs_rows[i];
        if (!is_param(m, r))
            continue;
        const char *u = levs_key_unit(r->name);
        out[n++] = (LevfVar){r->name, LEVF_VR_PARAM + (unsigned)i, false, LEVF_PARAMETER,
                             (!strcmp(u, "-") || !strcmp(u, "1")) ? NULL : u,
                             "scene key (levitator keys)", levf_param_value(m, (int)i), (int)i};
    }
    return n;
}

/* FNV-1a, 64 bits */
static uint64_t fnv(uint64_t h, const char *s)
{
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211ull;
    }
    return h;
}

void levf_guid(const LevfVar *v, int n, int fmi_version, char *buf, size_t size)
{
    uint64_t h1 = 14695981039346656037ull, h2 = 1469598103934665603ull;
    char item[256];
    snprintf(item, sizeof item, "levitator %s fmi %d;", LEV_VERSION, fmi_version);
    h1 = fnv(h1, item);
    h2 = fnv(h2, "levitator-fmu");
    h2 = fnv(h2, item);
    for (int k = 0; k < n; k++) {
        snprintf(item, sizeof item, "%s|%u|%d|%d;", v[k].name, v[k].vr, (int)v[k].boolean,
                 (int)v[k].causality);
        h1 = fnv(h1, item);
        h2 = fnv(h2 ^ h1, item);
    }
    snprintf(buf, size, "{%08x-%04x-%04x-%04x-%012llx}", (unsigned)(h1 >> 32),
             (unsigned)((h1 >> 16) & 0xffff), (unsigned)(h1 & 0xffff), (unsigned)(h2 >> 48),
             (unsigned long long)(h2 & 0xffffffffffffull));
}
