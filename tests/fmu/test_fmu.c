/* A small FMU importer (C, dlopen; no Python needed): packs scenes/default.yaml
 * with `levitator fmu` for FMI 2 and 3, unzips each into a temporary folder
 * (libzip), reads modelDescription.xml (libxml2), checks it against the
 * binary's exported symbols and the variables it declares, and runs the
 * standard calling sequences (instantiate, setup, enter/exit initialization,
 * doStep with steps of dt, 2.5 dt and an irregular sequence, get/set state and
 * roll back, serialise, terminate, free).  The results are compared with
 * `levitator run` (its CSV) and with the same scene stepped in this process
 * through the library: bit-identical for steps that are multiples of dt,
 * within 1e-9 m otherwise.  Also: ldd of the extracted binary (clean
 * LD_LIBRARY_PATH) finds everything inside the FMU or in Debian's base
 * system; two instances in one process are independent; the external force
 * against the analytic fall with quadratic drag; nothing on stdout/stderr;
 * unloading the FMU leaves ODE usable for the process. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "core/core_input.h"
#include "fmu/fmi2.h"
#include "fmu/fmi3.h"
#include "levitator/scene.h"
#include "levitator/sim.h"

#include <dlfcn.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zip.h>

#define SCENE "scenes/default.yaml"

/* ---- the standard's function lists (FMI 2.0.4 sec. 2.1, 4.2; FMI 3.0 sec. 2.2-4) ---- */
static const char *const FMI2_FUNCS[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    /* Co-Simulation */
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus"};
static const char *const FMI3_FUNCS[] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3EnterEventMode",
    "fmi3Terminate", "fmi3Reset", "fmi3GetFloat32", "fmi3GetFloat64", "fmi3GetInt8",
    "fmi3GetUInt8", "fmi3GetInt16", "fmi3GetUInt16", "fmi3GetInt32", "fmi3GetUInt32",
    "fmi3GetInt64", "fmi3GetUInt64", "fmi3GetBoolean", "fmi3GetString", "fmi3GetBinary",
    "fmi3GetClock", "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt8", "fmi3SetUInt8",
    "fmi3SetInt16", "fmi3SetUInt16", "fmi3SetInt32", "fmi3SetUInt32", "fmi3SetInt64",
    "fmi3SetUInt64", "fmi3SetBoolean", "fmi3SetString", "fmi3SetBinary", "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies", "fmi3GetFMUState",
    "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState", "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative", "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal", "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    /* Model Exchange */
    "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep", "fmi3SetTime",
    "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
    "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates",
    /* Co-Simulation */
    "fmi3EnterStepMode", "fmi3GetOutputDerivatives", "fmi3DoStep",
    /* Scheduled Execution */
    "fmi3ActivateModelPartition"};
#define COUNT(a) (sizeof(a) / sizeof(a)[0])

/* ---- the packed FMUs, extracted ------------------------------------------------ */

typedef struct Var {
    char name[96], causality[16], type[16], unit[32];
    unsigned vr;
    double start;
    bool has_start;
} Var;

typedef struct Fmu {
    int fmi;
    char dir[512], binary[1024], res[1100], token[80], model_id[64];
    char log_cats[8][32];
    int n_cats;
    char units[64][32];
    int n_units;
    Var vars[200];
    int n_vars;
    bool variable_steps;
    double dt_default;
    void *h;   /* dlopen handle */
} Fmu;

static Fmu F2, F3;
static LevModel M;                  /* the scene, loaded by the library */
static double *REF_Y, *REF_VY;      /* the scene stepped in-process: y, vy after k steps */
static long N_REF;
static char (*CSV_Y)[24];           /* levitator run's CSV: y as printed */
static long N_CSV;
static char TMP[256];

/* What is compared: the default scene (REF_Y, its input), or a flight
 * without contacts (FLIGHT_Y, a constant voltage): REF points at one. */
static const double *REF;
static double VOLTS = NAN;   /* V, constant; NaN: the scene's input */
static double *FLIGHT_Y;
static long N_FLIGHT;
static double FLIGHT_PAR[4];   /* initial.y, initial.vy, initial.omega, initial.i_a of the flight */
static const char *const FLIGHT_KEYS[4] = {"initial.y", "initial.vy", "initial.omega", "initial.i_a"};
#define FLIGHT_T 2.0   /* s */
static double FLIGHT_V;        /* V */
static double FLIGHT_FINE;     /* m, y at FLIGHT_T stepped at dt / 20 */

static double scene_volts(double t)
{
    return isnan(VOLTS) ? lev_input_open_loop(&M.input, t + 1e-6 * M.dt) : VOLTS;
}

static const char *lev_bin(void)
{
    const char *l = getenv("LEV");
    return l && *l ? l : "build/levitator";
}

static void mkdirs(const char *path)
{
    char p[1024];
    snprintf(p, sizeof p, "%s", path);
    for (char *s = p + 1; *s; s++)
        if (*s == '/') {
            *s = '\0';
            mkdir(p, 0755);
            *s = '/';
        }
    mkdir(p, 0755);
}

static int unzip_to(const char *zipfile, const char *dir)
{
    int e = 0;
    zip_t *z = zip_open(zipfile, ZIP_RDONLY, &e);
    if (!z)
        return -1;
    zip_int64_t n = zip_get_num_entries(z, 0);
    char buf[65536];
    for (zip_int64_t i = 0; i < n; i++) {
        const char *name = zip_get_name(z, (zip_uint64_t)i, 0);
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        char *slash = strrchr(path, '/');
        *slash = '\0';
        mkdirs(path);
        *slash = '/';
        zip_file_t *f = zip_fopen_index(z, (zip_uint64_t)i, 0);
        FILE *o = fopen(path, "wb");
        if (!f || !o)
            return -1;
        zip_int64_t r;
        while ((r = zip_fread(f, buf, sizeof buf)) > 0)
            fwrite(buf, 1, (size_t)r, o);
        zip_fclose(f);
        fclose(o);
        chmod(path, 0755);
    }
    zip_close(z);
    return 0;
}

static void attr(xmlNode *n, const char *name, char *out, size_t size)
{
    xmlChar *v = xmlGetProp(n, BAD_CAST name);
    snprintf(out, size, "%s", v ? (const char *)v : "");
    xmlFree(v);
}

static xmlNode *child(xmlNode *n, const char *name)
{
    for (xmlNode *c = n ? n->children : NULL; c; c = c->next)
        if (c->type == XML_ELEMENT_NODE && !strcmp((const char *)c->name, name))
            return c;
    return NULL;
}

static void read_description(Fmu *f)
{
    char path[1100], s[128];
    snprintf(path, sizeof path, "%s/modelDescription.xml", f->dir);
    xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
    assert_non_null(doc);
    xmlNode *root = xmlDocGetRootElement(doc);
    attr(root, "fmiVersion", s, sizeof s);
    assert_string_equal(s, f->fmi == 2 ? "2.0" : "3.0");
    attr(root, f->fmi == 2 ? "guid" : "instantiationToken", f->token, sizeof f->token);
    assert_true(strlen(f->token) > 30);
    xmlNode *cs = child(root, "CoSimulation");
    assert_non_null(cs);
    attr(cs, "modelIdentifier", f->model_id, sizeof f->model_id);
    attr(cs, "canHandleVariableCommunicationStepSize", s, sizeof s);
    f->variable_steps = !strcmp(s, "true");
    attr(cs, f->fmi == 2 ? "canGetAndSetFMUstate" : "canGetAndSetFMUState", s, sizeof s);
    assert_string_equal(s, "true");
    for (xmlNode *u = child(child(root, "UnitDefinitions"), "Unit"); u; u = u->next)
        if (u->type == XML_ELEMENT_NODE)
            attr(u, "name", f->units[f->n_units++], sizeof f->units[0]);
    for (xmlNode *c = child(child(root, "LogCategories"), "Category"); c; c = c->next)
        if (c->type == XML_ELEMENT_NODE)
            attr(c, "name", f->log_cats[f->n_cats++], sizeof f->log_cats[0]);
    attr(child(root, "DefaultExperiment"), "stepSize", s, sizeof s);
    f->dt_default = strtod(s, NULL);
    for (xmlNode *v = child(root, "ModelVariables")->children; v; v = v->next) {
        if (v->type != XML_ELEMENT_NODE)
            continue;
        Var *x = &f->vars[f->n_vars++];
        xmlNode *tn = v;
        if (f->fmi == 2) {   /* <ScalarVariable ...><Real start unit/></ScalarVariable> */
            for (tn = v->children; tn && tn->type != XML_ELEMENT_NODE; tn = tn->next)
                ;
            assert_non_null(tn);
        }
        snprintf(x->type, sizeof x->type, "%s", (const char *)tn->name);
        attr(v, "name", x->name, sizeof x->name);
        attr(v, "causality", x->causality, sizeof x->causality);
        attr(v, "valueReference", s, sizeof s);
        x->vr = (unsigned)strtoul(s, NULL, 10);
        attr(tn, "unit", x->unit, sizeof x->unit);
        attr(tn, "start", s, sizeof s);
        x->has_start = s[0] != '\0';
        x->start = strtod(s, NULL);
    }
    xmlFreeDoc(doc);
}

static const Var *var(const Fmu *f, const char *name)
{
    for (int k = 0; k < f->n_vars; k++)
        if (!strcmp(f->vars[k].name, name))
            return &f->vars[k];
    return NULL;
}

static void pack(Fmu *f, int fmi)
{
    f->fmi = fmi;
    char fmu[400], cmd[1400];
    snprintf(fmu, sizeof fmu, "%s/levitator%d.fmu", TMP, fmi);
    snprintf(cmd, sizeof cmd, "%s fmu %s -o %s --fmi %d 2>/dev/null", lev_bin(), SCENE, fmu, fmi);
    assert_int_equal(system(cmd), 0);
    snprintf(f->dir, sizeof f->dir, "%s/x%d", TMP, fmi);
    assert_int_equal(unzip_to(fmu, f->dir), 0);
    read_description(f);
    snprintf(f->binary, sizeof f->binary, "%s/binaries/%s/%s.so", f->dir,
             fmi == 2 ? "linux64" : "x86_64-linux", f->model_id);
    snprintf(f->res, sizeof f->res, "%s/resources", f->dir);
    f->h = dlopen(f->binary, RTLD_NOW | RTLD_LOCAL);
    if (!f->h)
        fail_msg("dlopen %s: %s", f->binary, dlerror());
}

static int setup(void **state)
{
    (void)state;
    snprintf(TMP, sizeof TMP, "/tmp/lev-fmu-XXXXXX");
    if (!mkdtemp(TMP))
        return -1;
    char err[1024];
    if (levs_scene_load(SCENE, NULL, 0, &M, err, sizeof err) != 0)
        return -1;
    /* the reference: the scene stepped through the library, in this process */
    N_REF = lround(M.duration / M.dt);
    REF_Y = malloc(sizeof *REF_Y * (size_t)(N_REF + 1));
    REF_VY = malloc(sizeof *REF_VY * (size_t)(N_REF + 1));
    LevState *st = lev_state_create(&M, err, sizeof err);
    LevSample smp;
    for (long k = 0; k <= N_REF; k++) {
        lev_sample(&M, st, &smp);
        REF_Y[k] = smp.y;
        REF_VY[k] = smp.vy;
        if (k < N_REF && lev_step(&M, st, err, sizeof err) != 0)
            return -1;
    }
    lev_state_destroy(st);
    REF = REF_Y;
    /* a flight: from 0.3 m, rising at 0.2 m/s, the fan at the hover point
     * (the motor in its steady state: no electrical transient within a step):
     * the drag slows it, it touches nothing for FLIGHT_T */
    LevModel hov;
    const char *hs[] = {"initial.omega=hover", "initial.i_a=hover", "input.type=constant",
                        "input.volts=hover"};
    if (levs_scene_load(SCENE, hs, 4, &hov, err, sizeof err) != 0)
        return -1;
    FLIGHT_PAR[0] = 0.3;
    FLIGHT_PAR[1] = 0.2;
    FLIGHT_PAR[2] = hov.init.omega;
    FLIGHT_PAR[3] = hov.init.i_a;
    const double v_flight = hov.input.volts;
    VOLTS = v_flight;
    lev_model_free(&hov);
    char fs[6][64];
    const char *fsp[6];
    for (int k = 0; k < 4; k++)
        snprintf(fs[k], sizeof fs[k], "%s=%.17g", FLIGHT_KEYS[k], FLIGHT_PAR[k]);
    snprintf(fs[4], sizeof fs[4], "input.type=constant");
    snprintf(fs[5], sizeof fs[5], "input.volts=%.17g", VOLTS);
    for (int k = 0; k < 6; k++)
        fsp[k] = fs[k];
    LevModel mf;
    if (levs_scene_load(SCENE, fsp, 6, &mf, err, sizeof err) != 0)
        return -1;
    N_FLIGHT = lround(FLIGHT_T / mf.dt);
    FLIGHT_Y = malloc(sizeof *FLIGHT_Y * (size_t)(N_FLIGHT + 1));
    st = lev_state_create(&mf, err, sizeof err);
    for (long k = 0; k <= N_FLIGHT; k++) {
        lev_sample(&mf, st, &smp);
        FLIGHT_Y[k] = smp.y;
        if (smp.contacts)
            return -1;   /* not a flight */
        if (k < N_FLIGHT && lev_step(&mf, st, err, sizeof err) != 0)
            return -1;
    }
    lev_state_destroy(st);
    lev_model_free(&mf);
    /* the same flight at dt / 20: the accurate answer both runs approach */
    snprintf(fs[0], sizeof fs[0], "dt=%.17g", M.dt / 20.0);
    fsp[0] = fs[0];
    const char *fine_sets[7];
    for (int k = 0; k < 6; k++)
        fine_sets[k] = fs[k];
    char y0[64];
    snprintf(y0, sizeof y0, "%s=%.17g", FLIGHT_KEYS[0], FLIGHT_PAR[0]);
    fine_sets[6] = y0;
    if (levs_scene_load(SCENE, fine_sets, 7, &mf, err, sizeof err) != 0)
        return -1;
    st = lev_state_create(&mf, err, sizeof err);
    for (long k = 0; k < 20 * N_FLIGHT; k++)
        if (lev_step(&mf, st, err, sizeof err) != 0)
            return -1;
    lev_sample(&mf, st, &smp);
    FLIGHT_FINE = smp.y;
    lev_state_destroy(st);
    lev_model_free(&mf);
    FLIGHT_V = v_flight;
    VOLTS = NAN;
    /* levitator run's CSV */
    char cmd[600], csv[400];
    snprintf(csv, sizeof csv, "%s/run.csv", TMP);
    snprintf(cmd, sizeof cmd, "%s run %s --quiet --csv %s", lev_bin(), SCENE, csv);
    if (system(cmd) != 0)
        return -1;
    FILE *f = fopen(csv, "r");
    CSV_Y = malloc(sizeof *CSV_Y * (size_t)(N_REF + 2));
    char line[512];
    if (!f || !fgets(line, sizeof line, f))   /* header t,v,i_a,omega,y,... */
        return -1;
    while (fgets(line, sizeof line, f) && N_CSV <= N_REF) {
        char *p = line;
        for (int c = 0; c < 4; c++)
            p = strchr(p, ',') + 1;
        snprintf(CSV_Y[N_CSV++], sizeof CSV_Y[0], "%.*s", (int)strcspn(p, ","), p);
    }
    fclose(f);
    pack(&F2, 2);
    pack(&F3, 3);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (F2.h)
        dlclose(F2.h);
    if (F3.h)
        dlclose(F3.h);
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", TMP);
    if (system(cmd) != 0)
        return -1;
    lev_model_free(&M);
    free(REF_Y);
    free(REF_VY);
    free(FLIGHT_Y);
    free(CSV_Y);
    return 0;
}

/* ---- the logger ------------------------------------------------------------------ */

static char LOG_CAT[64], LOG_MSG[2048];
static int LOG_N;

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                    fmi2String category, fmi2String message, ...)
{
    (void)env, (void)name, (void)st;
    char buf[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    snprintf(LOG_CAT, sizeof LOG_CAT, "%s", category);
    snprintf(LOG_MSG, sizeof LOG_MSG, "%s", buf);
    LOG_N++;
    /* every category is declared */
    bool ok = false;
    for (int k = 0; k < F2.n_cats; k++)
        ok |= !strcmp(F2.log_cats[k], category);
    if (!ok)
        fail_msg("logger called with undeclared category '%s'", category);
}

static void logger3(fmi3InstanceEnvironment env, fmi3Status st, fmi3String category,
                    fmi3String message)
{
    (void)env, (void)st;
    snprintf(LOG_CAT, sizeof LOG_CAT, "%s", category);
    snprintf(LOG_MSG, sizeof LOG_MSG, "%s", message);
    LOG_N++;
    bool ok = false;
    for (int k = 0; k < F3.n_cats; k++)
        ok |= !strcmp(F3.log_cats[k], category);
    if (!ok)
        fail_msg("logger called with undeclared category '%s'", category);
}

/* __extension__: dlsym gives an object pointer; POSIX makes it the function */
#define SYM(f, name) (__extension__(__typeof__(&name))sym((f), #name))
static void *sym(const Fmu *f, const char *name)
{
    void *p = dlsym(f->h, name);
    if (!p)
        fail_msg("%s: no symbol %s", f->binary, name);
    return p;
}

/* ---- the binary against the standard and the description ------------------------------ */

static void check_exports(const Fmu *f, const char *const *list, size_t n)
{
    char cmd[1200], line[256];
    snprintf(cmd, sizeof cmd, "nm -D --defined-only '%s'", f->binary);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t found = 0;
    while (fgets(line, sizeof line, p)) {
        char addr[64], type[8], name[128];
        if (sscanf(line, "%63s %7s %127s", addr, type, name) != 3)
            continue;
        bool listed = false;
        for (size_t k = 0; k < n; k++)
            listed |= !strcmp(list[k], name);
        if (!listed)
            fail_msg("%s exports %s, which is no FMI %d function", f->binary, name, f->fmi);
        found++;
    }
    assert_int_equal(pclose(p), 0);
    assert_int_equal(found, n);   /* each exactly once */
    for (size_t k = 0; k < n; k++)
        sym(f, list[k]);
    print_message("FMI %d: %zu exported functions\n", f->fmi, found);
}

static void test_exports(void **state)
{
    (void)state;
    check_exports(&F2, FMI2_FUNCS, COUNT(FMI2_FUNCS));
    check_exports(&F3, FMI3_FUNCS, COUNT(FMI3_FUNCS));
}

static void check_description(const Fmu *f)
{
    assert_true(f->variable_steps);
    assert_string_equal(f->model_id, "levitator");
    assert_true(f->dt_default == M.dt);
    static const struct { const char *name, *causality, *unit; bool boolean; } WANT[] = {
        {"voltage", "input", "V", false}, {"setpoint", "input", "m", false},
        {"force", "input", "N", false}, {"y", "output", "m", false}, {"vy", "output", "m/s", false},
        {"x", "output", "m", false}, {"z", "output", "m", false}, {"omega", "output", "rad/s", false},
        {"current", "output", "A", false}, {"applied_voltage", "output", "V", false},
        {"penetration", "output", "m", false}, {"contact_grille", "output", "", true},
        {"contact_wall", "output", "", true}, {"contact_cap", "output", "", true},
        {"saturated_voltage", "output", "", true}, {"saturated_current", "output", "", true},
        {"sphere.mass", "parameter", "kg", false}, {"sphere.radius", "parameter", "m", false},
        {"fan.thrust_coeff", "parameter", "N s^2/rad^2", false},
        {"motor.resistance", "parameter", "ohm", false}, {"motor.v_max", "parameter", "V", false},
        {"gravity", "parameter", "m/s^2", false}, {"dt", "parameter", "s", false},
    };
    for (size_t k = 0; k < COUNT(WANT); k++) {
        const Var *v = var(f, WANT[k].name);
        if (!v)
            fail_msg("FMI %d: no variable %s", f->fmi, WANT[k].name);
        assert_string_equal(v->causality, WANT[k].causality);
        assert_string_equal(v->unit, WANT[k].unit);
        assert_string_equal(v->type, WANT[k].boolean ? "Boolean" : f->fmi == 2 ? "Real" : "Float64");
    }
    /* the scene's numbers are the parameters' start values */
    assert_true(var(f, "sphere.mass")->start == M.p.m);
    assert_true(var(f, "fan.thrust_coeff")->start == M.p.C);
    assert_true(var(f, "motor.resistance")->start == M.p.R);
    assert_true(var(f, "dt")->start == M.dt);
    for (int k = 0; k < f->n_vars; k++) {
        const Var *v = &f->vars[k];
        /* value references unique within a type, units declared */
        for (int j = 0; j < k; j++)
            assert_false(f->vars[j].vr == v->vr);
        if (v->unit[0]) {
            bool declared = false;
            for (int u = 0; u < f->n_units; u++)
                declared |= !strcmp(f->units[u], v->unit);
            if (!declared)
                fail_msg("FMI %d: %s: unit '%s' not in UnitDefinitions", f->fmi, v->name, v->unit);
        }
        if (!strcmp(v->causality, "parameter") || !strcmp(v->causality, "input"))
            assert_true(v->has_start);
    }
    if (f->fmi == 3)
        assert_string_equal(var(f, "time")->causality, "independent");
}

static void test_description(void **state)
{
    (void)state;
    check_description(&F2);
    check_description(&F3);
    /* a closed-loop scene: its controller's gains are parameters, the setpoint
     * input starts at its first setpoint; the open-loop keys are not there */
    static Fmu P;
    P.fmi = 2;
    char fmu[400], cmd[1400], err[1024];
    snprintf(fmu, sizeof fmu, "%s/pid.fmu", TMP);
    snprintf(cmd, sizeof cmd, "%s fmu scenes/pid_setpoints.yaml -o %s 2>/dev/null", lev_bin(), fmu);
    assert_int_equal(system(cmd), 0);
    snprintf(P.dir, sizeof P.dir, "%s/pid", TMP);
    assert_int_equal(unzip_to(fmu, P.dir), 0);
    read_description(&P);
    LevModel m;
    assert_int_equal(levs_scene_load("scenes/pid_setpoints.yaml", NULL, 0, &m, err, sizeof err), 0);
    assert_non_null(var(&P, "input.kp"));
    assert_true(var(&P, "input.kp")->start == m.input.kp);
    assert_true(var(&P, "setpoint")->start == m.input.setpoints[0].value);
    assert_null(var(&P, "input.volts"));
    assert_null(var(&F2, "input.kp"));
    lev_model_free(&m);
    /* a bad scene: exit status 2, nothing written */
    snprintf(cmd, sizeof cmd, "%s fmu tests/bad_scenes/does-not-exist.yaml -o %s/bad.fmu 2>/dev/null",
             lev_bin(), TMP);
    assert_int_equal(WEXITSTATUS(system(cmd)), 2);
    snprintf(fmu, sizeof fmu, "%s/bad.fmu", TMP);
    assert_int_not_equal(access(fmu, F_OK), 0);
    /* bad input leaves an existing file as it was: a bad key, --fmi 4, an external controller */
    char keep[400], bad[400];
    snprintf(keep, sizeof keep, "%s/keep.fmu", TMP);
    snprintf(bad, sizeof bad, "%s/bad.yaml", TMP);
    FILE *f = fopen(keep, "w");
    fputs("old", f);
    fclose(f);
    const char *texts[] = {"preset: paper\nsphere:\n  mass: -1\n",
                           "preset: paper\ninput:\n  type: external\n  command: [\"/bin/true\"]\n"
                           "  setpoints: [[0, 0.2]]\n"};
    for (int k = 0; k < 3; k++) {
        f = fopen(bad, "w");
        fputs(texts[k == 2 ? 1 : 0], f);
        fclose(f);
        snprintf(cmd, sizeof cmd, "%s fmu %s -o %s%s 2>%s/err", lev_bin(), k == 1 ? SCENE : bad, keep,
                 k == 1 ? " --fmi 4" : "", TMP);
        assert_int_equal(WEXITSTATUS(system(cmd)), 2);
        char text[16] = "";
        f = fopen(keep, "r");
        assert_non_null(fgets(text, sizeof text, f));
        fclose(f);
        assert_string_equal(text, "old");
    }
    /* the loader's message names file, line and key */
    f = fopen(bad, "w");
    fputs(texts[0], f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s fmu %s -o %s 2>&1 | grep -q 'bad.yaml:3: sphere.mass'", lev_bin(), bad, keep);
    assert_int_equal(system(cmd), 0);
}

/* ldd, without LD_LIBRARY_PATH: every library inside the FMU or Debian's base system */
static void check_ldd(const Fmu *f)
{
    static const char *const BASE[] = {"libc.so.6", "libm.so.6", "libstdc++.so.6", "libgcc_s.so.1",
                                       "libz.so.1", "libpthread.so.0", "libdl.so.2", "librt.so.1"};
    char cmd[1200], line[1024], bindir[1100];
    snprintf(bindir, sizeof bindir, "%s", f->binary);
    *strrchr(bindir, '/') = '\0';
    snprintf(cmd, sizeof cmd, "env -u LD_LIBRARY_PATH -u LD_PRELOAD ldd '%s'", f->binary);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    int inside = 0;
    while (fgets(line, sizeof line, p)) {
        if (strstr(line, "not found"))
            fail_msg("ldd: %s", line);
        char name[256], path[800];
        if (sscanf(line, " %255s => %799s", name, path) != 2)
            continue;
        if (!strncmp(path, bindir, strlen(bindir))) {
            inside++;
            continue;
        }
        bool base = false;
        for (size_t k = 0; k < COUNT(BASE); k++)
            base |= !strcmp(name, BASE[k]);
        if (!base)
            fail_msg("ldd: %s resolves outside the FMU to %s (not Debian's base system)", name, path);
    }
    assert_int_equal(pclose(p), 0);
    assert_true(inside >= 3);   /* libode, libgsl, libyaml at least */
}

static void test_ldd(void **state)
{
    (void)state;
    check_ldd(&F2);
    check_ldd(&F3);
}

/* ---- FMI 2 calling sequences ------------------------------------------------------ */

typedef struct Api2 {
    __typeof__(&fmi2Instantiate) instantiate;
    __typeof__(&fmi2FreeInstance) free_instance;
    __typeof__(&fmi2SetupExperiment) setup;
    __typeof__(&fmi2EnterInitializationMode) enter_init;
    __typeof__(&fmi2ExitInitializationMode) exit_init;
    __typeof__(&fmi2Terminate) terminate;
    __typeof__(&fmi2GetReal) get_real;
    __typeof__(&fmi2SetReal) set_real;
    __typeof__(&fmi2GetBoolean) get_bool;
    __typeof__(&fmi2DoStep) do_step;
    __typeof__(&fmi2GetFMUstate) get_state;
    __typeof__(&fmi2SetFMUstate) set_state;
    __typeof__(&fmi2FreeFMUstate) free_state;
    __typeof__(&fmi2SerializedFMUstateSize) ser_size;
    __typeof__(&fmi2SerializeFMUstate) serialize;
    __typeof__(&fmi2DeSerializeFMUstate) deserialize;
    __typeof__(&fmi2GetBooleanStatus) get_bool_status;
    __typeof__(&fmi2GetRealStatus) get_real_status;
} Api2;

static Api2 api2(void)
{
    Api2 a = {SYM(&F2, fmi2Instantiate), SYM(&F2, fmi2FreeInstance), SYM(&F2, fmi2SetupExperiment),
              SYM(&F2, fmi2EnterInitializationMode), SYM(&F2, fmi2ExitInitializationMode),
              SYM(&F2, fmi2Terminate), SYM(&F2, fmi2GetReal), SYM(&F2, fmi2SetReal),
              SYM(&F2, fmi2GetBoolean), SYM(&F2, fmi2DoStep), SYM(&F2, fmi2GetFMUstate),
              SYM(&F2, fmi2SetFMUstate), SYM(&F2, fmi2FreeFMUstate),
              SYM(&F2, fmi2SerializedFMUstateSize), SYM(&F2, fmi2SerializeFMUstate),
              SYM(&F2, fmi2DeSerializeFMUstate), SYM(&F2, fmi2GetBooleanStatus),
              SYM(&F2, fmi2GetRealStatus)};
    return a;
}

static const fmi2CallbackFunctions CB2 = {logger2, calloc, free, NULL, NULL};

static fmi2Component new2(const Api2 *a, const char *token)
{
    char uri[1200];
    snprintf(uri, sizeof uri, "file://%s", F2.res);
    return a->instantiate("lev", fmi2CoSimulation, token ? token : F2.token, uri, &CB2, fmi2False,
                          fmi2False);
}

static unsigned vr2(const char *name) { return var(&F2, name)->vr; }

/* The scene's open-loop input at simulation time t: what the importer feeds in. */

/* The default scene's sphere hits the cap at 4.36 s: a step split across an
 * impact meets the wall at another instant (contacts act per step), so the
 * split runs agree within 1e-9 m up to it, and differ by up to millimetres
 * in the bounces after it (printed, not compared). */
#define T_IMPACT 4.3
static double DEV_AFTER;

/* Step c from simulation time 0 to t_end in steps pattern[k % n] (s), feeding
 * the scene's input, starting at FMU time t0.  At each point that is a whole
 * number of dt: *max_dev = max |y - reference|; bitwise: y must equal the
 * reference and print as the CSV does. */
static void drive2(const Api2 *a, fmi2Component c, double t0, const double *pattern, int n,
                   double t_end, bool bitwise, double *max_dev, int *compared)
{
    const unsigned vy = vr2("y"), vv = vr2("voltage");
    double t = t0, s = 0.0;   /* FMU time, simulation time */
    for (int k = 0; s < t_end - 1e-9; k++) {
        double u = scene_volts(s);
        assert_int_equal(a->set_real(c, &vv, 1, &u), fmi2OK);
        double h = pattern[k % n];
        assert_int_equal(a->do_step(c, t, h, fmi2True), fmi2OK);
        t += h;
        s += h;
        double y;
        assert_int_equal(a->get_real(c, &vy, 1, &y), fmi2OK);
        double kd = s / M.dt;
        long kr = lround(kd);
        if (fabs(kd - (double)kr) > 1e-6 || kr > (REF == REF_Y ? N_REF : N_FLIGHT))
            continue;
        if (!bitwise && s > T_IMPACT) {   /* after the first impact in flight: reported, not compared */
            DEV_AFTER = fmax(DEV_AFTER, fabs(y - REF[kr]));
            continue;
        }
        ++*compared;
        *max_dev = fmax(*max_dev, fabs(y - REF[kr]));
        if (bitwise) {
            if (y != REF[kr])
                fail_msg("t = %.6f s: y = %.17g m, the library's run %.17g m", s, y, REF[kr]);
            /* the CSV prints 9 decimals: y rounds to what it shows */
            if (REF == REF_Y && kr < N_CSV && !(fabs(y - strtod(CSV_Y[kr], NULL)) <= 5.000001e-10))
                fail_msg("t = %.6f s: y = %.17g m, levitator run's CSV %s m", s, y, CSV_Y[kr]);
        }
    }
}

static fmi2Component started2(const Api2 *a, double t0, bool stop, double t_stop)
{
    fmi2Component c = new2(a, NULL);
    assert_non_null(c);
    assert_int_equal(a->setup(c, fmi2False, 0.0, t0, stop, t_stop), fmi2OK);
    assert_int_equal(a->enter_init(c), fmi2OK);
    assert_int_equal(a->exit_init(c), fmi2OK);
    return c;
}

static void test_fmi2_steps(void **state)
{
    (void)state;
    Api2 a = api2();
    const double dt = M.dt;
    const double step_dt[] = {dt}, step_2dt[] = {2 * dt}, step_25[] = {2.5 * dt};
    /* irregular, summing to 10 dt (the input's edges are multiples of 0.1 s) */
    const double irregular[] = {1.3 * dt, 0.7 * dt, 3.1 * dt, 0.4 * dt, 4.5 * dt};
    struct { const double *p; int n; bool bitwise; const char *name; } cases[] = {
        {step_dt, 1, true, "dt"}, {step_2dt, 1, true, "2 dt"},
        {step_25, 1, false, "2.5 dt"}, {irregular, 5, false, "irregular"}};
    for (size_t k = 0; k < COUNT(cases); k++) {
        fmi2Component c = started2(&a, 0.0, false, 0.0);
        double dev = 0.0;
        int n = 0;
        drive2(&a, c, 0.0, cases[k].p, cases[k].n, M.duration, cases[k].bitwise, &dev, &n);
        print_message("FMI 2, steps of %s: %d points compared, max |y - run| = %.3g m "
                      "(after the impact at 4.36 s: %.3g m)\n", cases[k].name, n, dev, DEV_AFTER);
        DEV_AFTER = 0.0;
        /* the default scene lifts off the grille at 0.84 s: a split step sees
         * the lift-off a fraction of a step apart (contacts act per step) */
        assert_true(n >= 800);
        assert_true(dev <= (cases[k].bitwise ? 0.0 : 1e-6));
        assert_int_equal(a.terminate(c), fmi2OK);
        a.free_instance(c);
    }
}

/* A flight (no contacts): steps of 2.5 dt and an irregular sequence against
 * the library's run in steps of dt.  The two step sequences differ by the
 * integration error of the scheme (second order): 2.2e-9 m after 2 s here,
 * while each is within 1.5e-9 m of the same flight stepped at dt / 20, the
 * split one no less accurate than the run. */
static void flight_params2(const Api2 *a, fmi2Component c)
{
    for (int k = 0; k < 4; k++) {
        const unsigned vr = vr2(FLIGHT_KEYS[k]);
        assert_int_equal(a->set_real(c, &vr, 1, &FLIGHT_PAR[k]), fmi2OK);
    }
}

static void test_fmi2_split_steps_in_flight(void **state)
{
    (void)state;
    Api2 a = api2();
    const double dt = M.dt, step_25[] = {2.5 * dt};
    const double irregular[] = {1.3 * dt, 0.7 * dt, 3.1 * dt, 0.4 * dt, 4.5 * dt};
    const struct { const double *p; int n; const char *name; } cases[] = {
        {step_25, 1, "2.5 dt"}, {irregular, 5, "irregular"}};
    REF = FLIGHT_Y;
    VOLTS = FLIGHT_V;
    double worst = 0.0;
    int fewest = 1 << 30;
    for (size_t k = 0; k < COUNT(cases); k++) {
        fmi2Component c = new2(&a, NULL);
        assert_non_null(c);
        assert_int_equal(a.setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        assert_int_equal(a.enter_init(c), fmi2OK);
        flight_params2(&a, c);
        assert_int_equal(a.exit_init(c), fmi2OK);
        double dev = 0.0;
        int n = 0;
        drive2(&a, c, 0.0, cases[k].p, cases[k].n, FLIGHT_T, false, &dev, &n);
        const unsigned vy = vr2("y");
        double y_end;
        assert_int_equal(a.get_real(c, &vy, 1, &y_end), fmi2OK);
        print_message("FMI 2, flight, steps of %s: %d points compared, max |y - run| = %.3g m; "
                      "at %g s against dt/20: FMU %.3g m, run %.3g m\n", cases[k].name, n, dev,
                      FLIGHT_T, fabs(y_end - FLIGHT_FINE), fabs(FLIGHT_Y[N_FLIGHT] - FLIGHT_FINE));
        a.free_instance(c);
        /* no less accurate than the run in steps of dt (both second order) */
        assert_true(fabs(y_end - FLIGHT_FINE) <= fabs(FLIGHT_Y[N_FLIGHT] - FLIGHT_FINE) + 1e-10);
        worst = fmax(worst, dev);
        fewest = n < fewest ? n : fewest;
    }
    REF = REF_Y;
    VOLTS = NAN;
    /* the two step sequences differ by the scheme's own error, ~1e-9 m here */
    assert_true(fewest >= 390 && worst <= 5e-9);
}

static void test_fmi2_start_time_and_stop(void **state)
{
    (void)state;
    Api2 a = api2();
    const double dt = M.dt, step[] = {dt};
    /* start at 10 s: the same run, shifted */
    fmi2Component c = started2(&a, 10.0, false, 0.0);
    double dev = 0.0;
    int n = 0;
    drive2(&a, c, 10.0, step, 1, 2.0, true, &dev, &n);
    assert_true(dev == 0.0 && n >= 2000);
    a.free_instance(c);
    /* stop time 0.5 s: the step across it ends there (Discard, terminated) */
    c = started2(&a, 0.0, true, 0.5);
    const unsigned vy = vr2("y");
    double t = 0.0;
    for (int k = 0; k < 499; k++, t += dt)
        assert_int_equal(a.do_step(c, t, dt, fmi2True), fmi2OK);
    assert_int_equal(a.do_step(c, t, 3 * dt, fmi2True), fmi2Discard);
    fmi2Boolean term = fmi2False;
    fmi2Real last = 0.0, y;
    assert_int_equal(a.get_bool_status(c, fmi2Terminated, &term), fmi2OK);
    assert_int_equal(a.get_real_status(c, fmi2LastSuccessfulTime, &last), fmi2OK);
    assert_true(term);
    assert_true(fabs(last - 0.5) < 1e-12);
    assert_int_equal(a.get_real(c, &vy, 1, &y), fmi2OK);
    assert_true(y == REF_Y[500]);
    assert_int_equal(a.do_step(c, last, dt, fmi2True), fmi2Error);   /* after the end */
    assert_int_equal(a.terminate(c), fmi2OK);
    a.free_instance(c);
}

/* y after n steps of h from the current point */
static void run_on2(const Api2 *a, fmi2Component c, double *t, double h, int n, double *ys)
{
    const unsigned vy = vr2("y"), vv = vr2("voltage");
    for (int k = 0; k < n; k++) {
        double u = scene_volts(*t);
        assert_int_equal(a->set_real(c, &vv, 1, &u), fmi2OK);
        assert_int_equal(a->do_step(c, *t, h, fmi2False), fmi2OK);
        *t += h;
        assert_int_equal(a->get_real(c, &vy, 1, &ys[k]), fmi2OK);
    }
}

static void test_fmi2_rollback(void **state)
{
    (void)state;
    Api2 a = api2();
    const double h = 2.5 * M.dt;   /* shortened steps in the saved state too */
    fmi2Component c = started2(&a, 0.0, false, 0.0);
    double t = 0.0, ys[400], again[400], serial[400];
    run_on2(&a, c, &t, h, 400, ys);   /* to 1 s: in flight */
    fmi2FMUstate s = NULL;
    assert_int_equal(a.get_state(c, &s), fmi2OK);
    const double t_saved = t;
    run_on2(&a, c, &t, h, 400, ys);
    /* roll back, step again: the same numbers, bit for bit */
    assert_int_equal(a.set_state(c, s), fmi2OK);
    t = t_saved;
    run_on2(&a, c, &t, h, 400, again);
    assert_memory_equal(ys, again, sizeof ys);
    /* through the serialised bytes, into a fresh instance */
    size_t size = 0;
    assert_int_equal(a.ser_size(c, s, &size), fmi2OK);
    fmi2Byte *bytes = malloc(size);
    assert_int_equal(a.serialize(c, s, bytes, size), fmi2OK);
    fmi2Component c2 = started2(&a, 0.0, false, 0.0);
    fmi2FMUstate s2 = NULL;
    assert_int_equal(a.deserialize(c2, bytes, size, &s2), fmi2OK);
    assert_int_equal(a.set_state(c2, s2), fmi2OK);
    t = t_saved;
    run_on2(&a, c2, &t, h, 400, serial);
    assert_memory_equal(ys, serial, sizeof ys);
    /* garbage is refused */
    bytes[0] ^= 0x55;
    fmi2FMUstate bad = NULL;
    assert_int_equal(a.deserialize(c2, bytes, size, &bad), fmi2Error);
    free(bytes);
    assert_int_equal(a.free_state(c, &s), fmi2OK);
    assert_int_equal(a.free_state(c2, &s2), fmi2OK);
    a.free_instance(c);
    a.free_instance(c2);
}

/* The FMU state holds the instance's inputs and last-step outputs too: after
 * a rollback the inputs read back as they were set before the save (not as
 * set since), the applied voltage and the saturation flag are the saved
 * step's, and stepping on without setting any input gives the run that
 * followed the save, bit for bit.  A voltage of twice motor.v_max saturates
 * to v_max. */
static void test_fmi2_state_keeps_inputs_and_outputs(void **state)
{
    (void)state;
    Api2 a = api2();
    fmi2Component c = started2(&a, 0.0, false, 0.0);
    const unsigned in_vr[2] = {vr2("voltage"), vr2("force")}, vy = vr2("y"),
                   vapp = vr2("applied_voltage"), vsat = vr2("saturated_voltage");
    const double v_max = var(&F2, "motor.v_max")->start;
    const double saved_in[2] = {2.0 * v_max, 1e-3}, other_in[2] = {0.25 * v_max, 0.0};
    assert_int_equal(a.set_real(c, in_vr, 2, saved_in), fmi2OK);
    double t = 0.0;
    for (int k = 0; k < 300; k++, t += M.dt)
        assert_int_equal(a.do_step(c, t, M.dt, fmi2True), fmi2OK);
    fmi2FMUstate s = NULL;
    assert_int_equal(a.get_state(c, &s), fmi2OK);
    const double t_saved = t;
    double ys[200], again[200];
    for (int k = 0; k < 200; k++, t += M.dt) {
        assert_int_equal(a.do_step(c, t, M.dt, fmi2True), fmi2OK);
        assert_int_equal(a.get_real(c, &vy, 1, &ys[k]), fmi2OK);
    }
    /* other inputs, steps at them: unsaturated, another applied voltage */
    assert_int_equal(a.set_real(c, in_vr, 2, other_in), fmi2OK);
    for (int k = 0; k < 50; k++, t += M.dt)
        assert_int_equal(a.do_step(c, t, M.dt, fmi2True), fmi2OK);
    double got[2], v_applied;
    fmi2Boolean sat;
    assert_int_equal(a.get_real(c, &vapp, 1, &v_applied), fmi2OK);
    assert_int_equal(a.get_bool(c, &vsat, 1, &sat), fmi2OK);
    assert_true(v_applied == other_in[0]);
    assert_false(sat);
    /* back: the saved inputs and outputs, the saved run */
    assert_int_equal(a.set_state(c, s), fmi2OK);
    assert_int_equal(a.get_real(c, in_vr, 2, got), fmi2OK);
    assert_true(got[0] == saved_in[0] && got[1] == saved_in[1]);
    assert_int_equal(a.get_real(c, &vapp, 1, &v_applied), fmi2OK);
    assert_int_equal(a.get_bool(c, &vsat, 1, &sat), fmi2OK);
    assert_true(v_applied == v_max);
    assert_true(sat);
    t = t_saved;
    for (int k = 0; k < 200; k++, t += M.dt) {
        assert_int_equal(a.do_step(c, t, M.dt, fmi2True), fmi2OK);
        assert_int_equal(a.get_real(c, &vy, 1, &again[k]), fmi2OK);
    }
    assert_memory_equal(ys, again, sizeof ys);
    assert_int_equal(a.free_state(c, &s), fmi2OK);
    a.free_instance(c);
}

static void test_fmi2_two_instances_and_parameters(void **state)
{
    (void)state;
    Api2 a = api2();
    /* B: a heavier sphere (a parameter), interleaved with A */
    fmi2Component A = started2(&a, 0.0, false, 0.0);
    fmi2Component B = new2(&a, NULL);
    assert_non_null(B);
    const unsigned vm = vr2("sphere.mass"), vy = vr2("y"), vv = vr2("voltage");
    const double mass = 1.25 * M.p.m;
    assert_int_equal(a.setup(B, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    assert_int_equal(a.set_real(B, &vm, 1, &mass), fmi2OK);
    assert_int_equal(a.enter_init(B), fmi2OK);
    assert_int_equal(a.exit_init(B), fmi2OK);
    assert_int_equal(a.set_real(B, &vm, 1, &mass), fmi2Error);   /* fixed after initialization */
    /* B's reference: the library with the same override */
    char err[1024];
    LevModel mb;
    const char *sets[] = {"sphere.mass=0.0025"};
    char set[64];
    snprintf(set, sizeof set, "sphere.mass=%.17g", mass);
    sets[0] = set;
    assert_int_equal(levs_scene_load(SCENE, sets, 1, &mb, err, sizeof err), 0);
    LevState *st = lev_state_create(&mb, err, sizeof err);
    assert_non_null(st);
    double t = 0.0;
    bool differs = false;
    for (long k = 0; k < 2500; k++, t += M.dt) {
        double u = scene_volts(t), ya, yb;
        assert_int_equal(a.set_real(A, &vv, 1, &u), fmi2OK);
        assert_int_equal(a.set_real(B, &vv, 1, &u), fmi2OK);
        assert_int_equal(a.do_step(A, t, M.dt, fmi2True), fmi2OK);
        assert_int_equal(a.do_step(B, t, M.dt, fmi2True), fmi2OK);
        assert_int_equal(lev_step(&mb, st, err, sizeof err), 0);
        assert_int_equal(a.get_real(A, &vy, 1, &ya), fmi2OK);
        assert_int_equal(a.get_real(B, &vy, 1, &yb), fmi2OK);
        LevSample smp;
        lev_sample(&mb, st, &smp);
        assert_true(ya == REF_Y[k + 1]);
        assert_true(yb == smp.y);
        differs |= ya != yb;
    }
    assert_true(differs);
    double got;
    assert_int_equal(a.get_real(B, &vm, 1, &got), fmi2OK);
    assert_true(got == mass);
    lev_state_destroy(st);
    lev_model_free(&mb);
    a.free_instance(A);
    a.free_instance(B);
}

/* The external force: 2 m g up, fan off: the sphere rises as if gravity
 * pointed up, against the drag -B |v| v:
 *   v(t) = v_t tanh(g t / v_t),  y(t) = (v_t^2 / g) ln cosh(g t / v_t),  v_t = sqrt(m g / B) */
static void test_fmi2_force(void **state)
{
    (void)state;
    Api2 a = api2();
    fmi2Component c = started2(&a, 0.0, false, 0.0);
    const double m = var(&F2, "sphere.mass")->start, g = var(&F2, "gravity")->start,
                 B = var(&F2, "sphere.drag_coeff")->start;
    const unsigned vf = vr2("force"), vy = vr2("y"), vvy = vr2("vy"), vv = vr2("voltage");
    const double f = 2.0 * m * g, zero = 0.0;
    assert_int_equal(a.set_real(c, &vv, 1, &zero), fmi2OK);
    assert_int_equal(a.set_real(c, &vf, 1, &f), fmi2OK);
    double t = 0.0;
    for (int k = 0; k < 100; k++, t += 2 * M.dt)
        assert_int_equal(a.do_step(c, t, 2 * M.dt, fmi2True), fmi2OK);
    double y, v;
    assert_int_equal(a.get_real(c, &vy, 1, &y), fmi2OK);
    assert_int_equal(a.get_real(c, &vvy, 1, &v), fmi2OK);
    const double vt = sqrt(m * g / B), T = 0.2;
    const double y_exact = vt * vt / g * log(cosh(g * T / vt)), v_exact = vt * tanh(g * T / vt);
    print_message("force 2 m g for 0.2 s: y = %.9f m (analytic %.9f), vy = %.9f m/s (%.9f)\n", y,
                  y_exact, v, v_exact);
    assert_true(fabs(y - y_exact) < 1e-5);
    assert_true(fabs(v - v_exact) < 1e-4);
    a.free_instance(c);
}

static void test_fmi2_refusals(void **state)
{
    (void)state;
    Api2 a = api2();
    LOG_N = 0;
    fmi2Component c = new2(&a, "{00000000-0000-0000-0000-000000000000}");
    assert_null(c);
    assert_true(LOG_N >= 1);
    assert_string_equal(LOG_CAT, "logStatusError");
    assert_non_null(strstr(LOG_MSG, "does not match"));
    char uri[1200];
    snprintf(uri, sizeof uri, "file://%s", F2.res);
    assert_null(a.instantiate("me", fmi2ModelExchange, F2.token, uri, &CB2, fmi2False, fmi2False));
    /* a doStep that does not follow on */
    c = started2(&a, 0.0, false, 0.0);
    assert_int_equal(a.do_step(c, 0.5, M.dt, fmi2True), fmi2Error);
    assert_non_null(strstr(LOG_MSG, "the FMU is at"));
    a.free_instance(c);
}

/* A closed-loop scene (PID, sensor noise): the setpoint input replaces the
 * scene's schedule; the run equals the library's with input.setpoints
 * [[0, 0.4]], bit for bit; the sphere settles at the setpoint; a rollback
 * restores the controller and the sensor's noise generator too. */
static void test_fmi2_closed_loop_setpoint(void **state)
{
    (void)state;
    char bin[1200];
    snprintf(bin, sizeof bin, "%s/pid/binaries/linux64/levitator.so", TMP);
    void *h = dlopen(bin, RTLD_NOW | RTLD_LOCAL);
    assert_non_null(h);
    Fmu P = {.fmi = 2, .h = h};
    snprintf(P.dir, sizeof P.dir, "%s/pid", TMP);
    snprintf(P.binary, sizeof P.binary, "%.1000s", bin);
    read_description(&P);
    __typeof__(&fmi2Instantiate) inst = SYM(&P, fmi2Instantiate);
    __typeof__(&fmi2SetReal) set_real = SYM(&P, fmi2SetReal);
    __typeof__(&fmi2GetReal) get_real = SYM(&P, fmi2GetReal);
    __typeof__(&fmi2DoStep) do_step = SYM(&P, fmi2DoStep);
    __typeof__(&fmi2GetFMUstate) get_state = SYM(&P, fmi2GetFMUstate);
    __typeof__(&fmi2SetFMUstate) set_state = SYM(&P, fmi2SetFMUstate);
    char uri[1200];
    snprintf(uri, sizeof uri, "file://%s/resources", P.dir);
    fmi2Component c = inst("pid", fmi2CoSimulation, P.token, uri, &CB2, fmi2False, fmi2False);
    assert_non_null(c);
    const unsigned vsp = var(&P, "setpoint")->vr, vy = var(&P, "y")->vr;
    const double sp = 0.4;
    assert_int_equal(SYM(&P, fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    assert_int_equal(SYM(&P, fmi2EnterInitializationMode)(c), fmi2OK);
    assert_int_equal(set_real(c, &vsp, 1, &sp), fmi2OK);
    assert_int_equal(SYM(&P, fmi2ExitInitializationMode)(c), fmi2OK);
    LevModel m;
    char err[1024];
    const char *sets[] = {"input.setpoints=[[0, 0.4]]"};
    assert_int_equal(levs_scene_load("scenes/pid_setpoints.yaml", sets, 1, &m, err, sizeof err), 0);
    LevState *st = lev_state_create(&m, err, sizeof err);
    assert_non_null(st);
    double t = 0.0, y = 0.0, ys[500], again[500];
    fmi2FMUstate saved = NULL;
    for (long k = 0; k < 8000; k++, t += m.dt) {
        if (k == 3000)
            assert_int_equal(get_state(c, &saved), fmi2OK);
        assert_int_equal(do_step(c, t, m.dt, fmi2True), fmi2OK);
        assert_int_equal(lev_step(&m, st, err, sizeof err), 0);
        assert_int_equal(get_real(c, &vy, 1, &y), fmi2OK);
        if (k >= 3000 && k < 3500)
            ys[k - 3000] = y;
        LevSample smp;
        lev_sample(&m, st, &smp);
        if (y != smp.y)
            fail_msg("t = %.3f s: y = %.17g m, the library's %.17g m", t + m.dt, y, smp.y);
    }
    print_message("closed loop, setpoint 0.4 m: y(8 s) = %.4f m\n", y);
    assert_true(fabs(y - sp) < 0.01);
    assert_int_equal(set_state(c, saved), fmi2OK);
    t = 3000 * m.dt;
    for (int k = 0; k < 500; k++, t += m.dt) {
        assert_int_equal(do_step(c, t, m.dt, fmi2True), fmi2OK);
        assert_int_equal(get_real(c, &vy, 1, &again[k]), fmi2OK);
    }
    assert_memory_equal(ys, again, sizeof ys);
    SYM(&P, fmi2FreeFMUstate)(c, &saved);
    SYM(&P, fmi2FreeInstance)(c);
    lev_state_destroy(st);
    lev_model_free(&m);
    dlclose(h);
}

/* The files a scene names travel in resources/: a plugin controller (its
 * state cannot be saved: refused with the reason) and a CSV input. */
static void run_packed(const char *scene, const char *tag, bool plugin)
{
    static Fmu P;
    memset(&P, 0, sizeof P);
    P.fmi = 2;
    char fmu[400], cmd[1400];
    snprintf(fmu, sizeof fmu, "%s/%s.fmu", TMP, tag);
    snprintf(cmd, sizeof cmd, "%s fmu %s -o %s 2>/dev/null", lev_bin(), scene, fmu);
    assert_int_equal(system(cmd), 0);
    snprintf(P.dir, sizeof P.dir, "%s/%s", TMP, tag);
    assert_int_equal(unzip_to(fmu, P.dir), 0);
    read_description(&P);
    snprintf(P.binary, sizeof P.binary, "%.900s/binaries/linux64/levitator.so", P.dir);
    P.h = dlopen(P.binary, RTLD_NOW | RTLD_LOCAL);
    assert_non_null(P.h);
    char uri[1200];
    snprintf(uri, sizeof uri, "file://%.900s/resources", P.dir);
    fmi2Component c = SYM(&P, fmi2Instantiate)(tag, fmi2CoSimulation, P.token, uri, &CB2, fmi2False,
                                               fmi2False);
    assert_non_null(c);
    assert_int_equal(SYM(&P, fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    assert_int_equal(SYM(&P, fmi2EnterInitializationMode)(c), fmi2OK);
    assert_int_equal(SYM(&P, fmi2ExitInitializationMode)(c), fmi2OK);
    double t = 0.0;
    for (int k = 0; k < 200; k++, t += 0.005)
        assert_int_equal(SYM(&P, fmi2DoStep)(c, t, 0.005, fmi2True), fmi2OK);
    fmi2FMUstate st = NULL;
    LOG_N = 0;
    int rc = SYM(&P, fmi2GetFMUstate)(c, &st);
    if (plugin) {
        assert_int_equal(rc, fmi2Error);
        assert_true(LOG_N >= 1);
        assert_non_null(strstr(LOG_MSG, "cannot be saved"));
    } else {
        assert_int_equal(rc, fmi2OK);
        SYM(&P, fmi2FreeFMUstate)(c, &st);
    }
    SYM(&P, fmi2FreeInstance)(c);
    dlclose(P.h);
}

static void test_fmi2_named_files(void **state)
{
    (void)state;
    run_packed("scenes/csv_input.yaml", "csv", false);
    if (access("build/examples/controllers/pid_plugin.so", R_OK) == 0)
        run_packed("examples/controllers/pid_plugin.yaml", "plugin", true);
    else
        print_message("skipped: the plugin (make examples)\n");
}

/* Nothing on stdout or stderr: a whole run with logging on, both descriptors
 * redirected to a file that must stay empty. */
static void test_fmi2_quiet(void **state)
{
    (void)state;
    Api2 a = api2();
    char path[400];
    snprintf(path, sizeof path, "%s/out.txt", TMP);
    fflush(stdout);
    fflush(stderr);
    int o1 = dup(1), o2 = dup(2);
    FILE *f = fopen(path, "w");
    dup2(fileno(f), 1);
    dup2(fileno(f), 2);
    char uri[1200];
    snprintf(uri, sizeof uri, "file://%s", F2.res);
    fmi2Component c = a.instantiate("quiet", fmi2CoSimulation, F2.token, uri, &CB2, fmi2False, fmi2True);
    if (c) {
        a.setup(c, fmi2False, 0.0, 0.0, fmi2True, 0.3);
        a.enter_init(c);
        a.exit_init(c);
        double t = 0.0;
        for (int k = 0; k < 120; k++, t += 2.5 * M.dt)
            a.do_step(c, t, 2.5 * M.dt, fmi2True);
        a.terminate(c);
        a.free_instance(c);
    }
    fflush(stdout);
    fflush(stderr);
    dup2(o1, 1);
    dup2(o2, 2);
    close(o1);
    close(o2);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fclose(f);
    assert_non_null(c);
    assert_int_equal(size, 0);
}

/* ---- FMI 3 ----------------------------------------------------------------------- */

static fmi3Instance new3(const char *token)
{
    char res[1200];
    snprintf(res, sizeof res, "%s/", F3.res);
    return SYM(&F3, fmi3InstantiateCoSimulation)("lev3", token ? token : F3.token, res, false,
                                                  false, false, false, NULL, 0, NULL, logger3, NULL);
}

static fmi3Instance started3(double t0, bool stop, double t_stop)
{
    fmi3Instance c = new3(NULL);
    assert_non_null(c);
    assert_int_equal(SYM(&F3, fmi3EnterInitializationMode)(c, false, 0.0, t0, stop, t_stop), fmi3OK);
    assert_int_equal(SYM(&F3, fmi3ExitInitializationMode)(c), fmi3OK);
    return c;
}

static unsigned vr3(const char *name) { return var(&F3, name)->vr; }

static void drive3(fmi3Instance c, double t0, const double *pattern, int n, double t_end,
                   bool bitwise, double *max_dev, int *compared)
{
    const fmi3ValueReference vy = vr3("y"), vv = vr3("voltage");
    __typeof__(&fmi3DoStep) do_step = SYM(&F3, fmi3DoStep);
    __typeof__(&fmi3GetFloat64) get = SYM(&F3, fmi3GetFloat64);
    __typeof__(&fmi3SetFloat64) set = SYM(&F3, fmi3SetFloat64);
    double t = t0, s = 0.0;
    for (int k = 0; s < t_end - 1e-9; k++) {
        double u = scene_volts(s), h = pattern[k % n], last, y;
        fmi3Boolean ev = true, term = true, early = true;
        assert_int_equal(set(c, &vv, 1, &u, 1), fmi3OK);
        assert_int_equal(do_step(c, t, h, true, &ev, &term, &early, &last), fmi3OK);
        assert_false(ev || term || early);
        t += h;
        s += h;
        assert_true(fabs(last - t) < 1e-12);
        assert_int_equal(get(c, &vy, 1, &y, 1), fmi3OK);
        double kd = s / M.dt;
        long kr = lround(kd);
        if (fabs(kd - (double)kr) > 1e-6 || kr > (REF == REF_Y ? N_REF : N_FLIGHT))
            continue;
        if (!bitwise && s > T_IMPACT) {
            DEV_AFTER = fmax(DEV_AFTER, fabs(y - REF[kr]));
            continue;
        }
        ++*compared;
        *max_dev = fmax(*max_dev, fabs(y - REF[kr]));
        if (bitwise && y != REF[kr])
            fail_msg("FMI 3, t = %.6f s: y = %.17g m, the library's run %.17g m", s, y, REF[kr]);
    }
}

static void test_fmi3_sequence(void **state)
{
    (void)state;
    const double dt = M.dt, step_dt[] = {dt}, step_25[] = {2.5 * dt};
    const double irregular[] = {1.3 * dt, 0.7 * dt, 3.1 * dt, 0.4 * dt, 4.5 * dt};
    struct { const double *p; int n; bool bitwise; const char *name; } cases[] = {
        {step_dt, 1, true, "dt"}, {step_25, 1, false, "2.5 dt"}, {irregular, 5, false, "irregular"}};
    for (size_t k = 0; k < COUNT(cases); k++) {
        fmi3Instance c = started3(0.0, false, 0.0);
        double dev = 0.0;
        int n = 0;
        drive3(c, 0.0, cases[k].p, cases[k].n, M.duration, cases[k].bitwise, &dev, &n);
        print_message("FMI 3, steps of %s: %d points compared, max |y - run| = %.3g m "
                      "(after the impact at 4.36 s: %.3g m)\n", cases[k].name, n, dev, DEV_AFTER);
        DEV_AFTER = 0.0;
        assert_true(n >= 800 && dev <= (cases[k].bitwise ? 0.0 : 1e-6));
        assert_int_equal(SYM(&F3, fmi3Terminate)(c), fmi3OK);
        SYM(&F3, fmi3FreeInstance)(c);
    }
    /* the flight, in steps of 2.5 dt, from start time 7 s */
    REF = FLIGHT_Y;
    VOLTS = FLIGHT_V;
    fmi3Instance f = new3(NULL);
    assert_non_null(f);
    assert_int_equal(SYM(&F3, fmi3EnterInitializationMode)(f, false, 0.0, 7.0, false, 0.0), fmi3OK);
    for (int k = 0; k < 4; k++) {
        const fmi3ValueReference vr = vr3(FLIGHT_KEYS[k]);
        assert_int_equal(SYM(&F3, fmi3SetFloat64)(f, &vr, 1, &FLIGHT_PAR[k], 1), fmi3OK);
    }
    assert_int_equal(SYM(&F3, fmi3ExitInitializationMode)(f), fmi3OK);
    double fdev = 0.0;
    int fn = 0;
    drive3(f, 7.0, step_25, 1, FLIGHT_T, false, &fdev, &fn);
    print_message("FMI 3, flight, steps of 2.5 dt from 7 s: %d points compared, max |y - run| = %.3g m\n",
                  fn, fdev);
    SYM(&F3, fmi3FreeInstance)(f);
    REF = REF_Y;
    VOLTS = NAN;
    assert_true(fn >= 390 && fdev <= 5e-9);
    /* roll back through get/set state and the serialised bytes */
    fmi3Instance c = started3(3.0, false, 0.0);
    double dev = 0.0, y1, y2, y3, last;
    int n = 0;
    drive3(c, 3.0, step_25, 1, 1.0, false, &dev, &n);
    fmi3FMUState s = NULL, s2 = NULL;
    assert_int_equal(SYM(&F3, fmi3GetFMUState)(c, &s), fmi3OK);
    const fmi3ValueReference vy = vr3("y");
    fmi3Boolean ev, term, early;
    assert_int_equal(SYM(&F3, fmi3DoStep)(c, 4.0, 0.3, true, &ev, &term, &early, &last), fmi3OK);
    SYM(&F3, fmi3GetFloat64)(c, &vy, 1, &y1, 1);
    assert_int_equal(SYM(&F3, fmi3SetFMUState)(c, s), fmi3OK);
    assert_int_equal(SYM(&F3, fmi3DoStep)(c, 4.0, 0.3, true, &ev, &term, &early, &last), fmi3OK);
    SYM(&F3, fmi3GetFloat64)(c, &vy, 1, &y2, 1);
    size_t size;
    assert_int_equal(SYM(&F3, fmi3SerializedFMUStateSize)(c, s, &size), fmi3OK);
    fmi3Byte *bytes = malloc(size);
    assert_int_equal(SYM(&F3, fmi3SerializeFMUState)(c, s, bytes, size), fmi3OK);
    assert_int_equal(SYM(&F3, fmi3DeserializeFMUState)(c, bytes, size, &s2), fmi3OK);
    assert_int_equal(SYM(&F3, fmi3SetFMUState)(c, s2), fmi3OK);
    assert_int_equal(SYM(&F3, fmi3DoStep)(c, 4.0, 0.3, true, &ev, &term, &early, &last), fmi3OK);
    SYM(&F3, fmi3GetFloat64)(c, &vy, 1, &y3, 1);
    assert_true(y1 == y2 && y1 == y3);
    free(bytes);
    SYM(&F3, fmi3FreeFMUState)(c, &s);
    SYM(&F3, fmi3FreeFMUState)(c, &s2);
    SYM(&F3, fmi3FreeInstance)(c);
    /* stop time: the step across it ends there */
    c = started3(0.0, true, 0.01);
    assert_int_equal(SYM(&F3, fmi3DoStep)(c, 0.0, 0.02, true, &ev, &term, &early, &last), fmi3Discard);
    assert_true(term);
    assert_true(fabs(last - 0.01) < 1e-12);
    SYM(&F3, fmi3FreeInstance)(c);
}

static void test_fmi3_refusals(void **state)
{
    (void)state;
    LOG_N = 0;
    assert_null(new3("{bad}"));
    assert_true(LOG_N >= 1);
    assert_string_equal(LOG_CAT, "logStatusError");
    char res[1200];
    snprintf(res, sizeof res, "%s/", F3.res);
    LOG_N = 0;
    assert_null(SYM(&F3, fmi3InstantiateModelExchange)("me", F3.token, res, false, false, NULL, logger3));
    assert_true(LOG_N >= 1);
    assert_non_null(strstr(LOG_MSG, "Model Exchange"));
    fmi3Instance c = started3(0.0, false, 0.0);
    LOG_N = 0;
    /* Model Exchange and event functions: present, refused with a reason */
    assert_int_equal(SYM(&F3, fmi3EnterEventMode)(c), fmi3Error);
    assert_int_equal(SYM(&F3, fmi3SetTime)(c, 1.0), fmi3Error);
    size_t nx;
    assert_int_equal(SYM(&F3, fmi3GetNumberOfContinuousStates)(c, &nx), fmi3Error);
    assert_int_equal(LOG_N, 3);
    assert_string_equal(LOG_CAT, "logStatusError");
    SYM(&F3, fmi3FreeInstance)(c);
}

/* Unload both FMUs, then run the library in this process: ODE is still up
 * (no atexit(dCloseODE) at unload; the FMU's ODE initialisation is counted). */
static void test_unload_then_run(void **state)
{
    (void)state;
    assert_int_equal(dlclose(F2.h), 0);
    assert_int_equal(dlclose(F3.h), 0);
    F2.h = F3.h = NULL;
    char err[1024];
    LevState *st = lev_state_create(&M, err, sizeof err);
    assert_non_null(st);
    LevSample smp;
    for (long k = 0; k < 2000; k++)
        assert_int_equal(lev_step(&M, st, err, sizeof err), 0);
    lev_sample(&M, st, &smp);
    assert_true(smp.y == REF_Y[2000]);
    lev_state_destroy(st);
    /* and load again: a fresh FMU works too */
    F2.h = dlopen(F2.binary, RTLD_NOW | RTLD_LOCAL);
    assert_non_null(F2.h);
    Api2 a = api2();
    fmi2Component c = started2(&a, 0.0, false, 0.0);
    double dev = 0.0;
    int n = 0;
    const double step[] = {M.dt};
    drive2(&a, c, 0.0, step, 1, 0.5, true, &dev, &n);
    a.free_instance(c);
}

/* each test starts on the default scene's reference (a failed one may not have restored it) */
static int on_default(void **state)
{
    (void)state;
    REF = REF_Y;
    VOLTS = NAN;
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_exports, on_default),
        cmocka_unit_test_setup(test_description, on_default),
        cmocka_unit_test_setup(test_ldd, on_default),
        cmocka_unit_test_setup(test_fmi2_steps, on_default),
        cmocka_unit_test_setup(test_fmi2_split_steps_in_flight, on_default),
        cmocka_unit_test_setup(test_fmi2_start_time_and_stop, on_default),
        cmocka_unit_test_setup(test_fmi2_rollback, on_default),
        cmocka_unit_test_setup(test_fmi2_state_keeps_inputs_and_outputs, on_default),
        cmocka_unit_test_setup(test_fmi2_two_instances_and_parameters, on_default),
        cmocka_unit_test_setup(test_fmi2_force, on_default),
        cmocka_unit_test_setup(test_fmi2_refusals, on_default),
        cmocka_unit_test_setup(test_fmi2_closed_loop_setpoint, on_default),
        cmocka_unit_test_setup(test_fmi2_named_files, on_default),
        cmocka_unit_test_setup(test_fmi2_quiet, on_default),
        cmocka_unit_test_setup(test_fmi3_sequence, on_default),
        cmocka_unit_test_setup(test_fmi3_refusals, on_default),
        cmocka_unit_test_setup(test_unload_then_run, on_default),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
