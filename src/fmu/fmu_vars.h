/* The FMU's variables (docs/design.md, "FMU"): one list, built from the
 * scene's model, that both the packer (modelDescription.xml, src/cli/cli_fmu.c)
 * and the FMU binary (src/fmu/fmu_inst.c) use, so that value references,
 * names and the GUID agree.  Prefix: levf_
 *
 *   value references   what
 *   0                  time (FMI 3 only: the independent variable)
 *   1 ..  3            inputs voltage (V), setpoint (m), force (N)
 *   10 .. 24           outputs (LEVF_OUT_*)
 *   1000 + row         parameters: the scene key of row `row` of the key table
 *                      (src/scene/scene_keys.c), named by that key */
#ifndef LEV_FMU_VARS_H
#define LEV_FMU_VARS_H

#include "levitator/model.h"

#include <stdbool.h>
#include <stddef.h>

enum { LEVF_VR_TIME = 0, LEVF_VR_VOLTAGE = 1, LEVF_VR_SETPOINT = 2, LEVF_VR_FORCE = 3 };

/* outputs, value reference LEVF_VR_OUT + id */
enum {
    LEVF_OUT_Y, LEVF_OUT_VY, LEVF_OUT_X, LEVF_OUT_Z, LEVF_OUT_OMEGA, LEVF_OUT_CURRENT,
    LEVF_OUT_VOLTAGE, LEVF_OUT_PENETRATION,
    LEVF_OUT_GRILLE, LEVF_OUT_WALL, LEVF_OUT_CAP, LEVF_OUT_SAT_V, LEVF_OUT_SAT_I,
    LEVF_N_OUT
};
#define LEVF_VR_OUT   10u
#define LEVF_VR_PARAM 1000u

typedef enum { LEVF_INDEPENDENT, LEVF_INPUT, LEVF_OUTPUT, LEVF_PARAMETER } LevfCausality;

typedef struct LevfVar {
    const char *name;
    unsigned vr;
    bool boolean;          /* Boolean, else Real (FMI 3: Float64) */
    LevfCausality causality;
    const char *unit;      /* NULL: none */
    const char *description;
    double start;          /* inputs and parameters (a Boolean: 0 or 1) */
    int row;               /* parameters: row of the key table; else -1 */
} LevfVar;

#define LEVF_MAX_VARS 160

/* The variables of the FMU for model m (the scene as packed): inputs,
 * outputs, then a parameter for every number of the key table a user would
 * tune (not render.*, output.*, duration, nor the input.* keys of other input
 * types).  fmi3: with the independent variable time first.  Returns the
 * count (<= LEVF_MAX_VARS). */
int levf_vars(const LevModel *m, int fmi_version, LevfVar *out);

/* The closed loop: the scene's controller runs, the setpoint input applies;
 * else the voltage input replaces the scene's input. */
bool levf_closed_loop(const LevModel *m);

/* The value of parameter row `row` in m (a number of the key table). */
double levf_param_value(const LevModel *m, int row);

/* The GUID (FMI 2) / instantiation token (FMI 3) of an FMU with these
 * variables: "{8-4-4-4-12 hex digits}" from a hash of the levitator version,
 * the FMI version and every variable's name, value reference, type and
 * causality.  buf: at least 40 bytes. */
void levf_guid(const LevfVar *v, int n, int fmi_version, char *buf, size_t size);

#endif
