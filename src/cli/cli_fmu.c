/* levitator fmu SCENE -o FILE.fmu [--fmi 2|3]: pack a scene into a
 * self-contained FMU (docs/design.md, "FMU"): modelDescription.xml (libxml2),
 * the FMI binary built beside the program (levitator-fmi2.so /
 * levitator-fmi3.so, src/fmu) as binaries/PLATFORM/levitator.so, the shared
 * libraries it needs beyond Debian's base system (found with ldd; the binary's
 * run path is $ORIGIN), and resources/ with the scene, the files it names and
 * a manifest (levitator-fmu.txt).  The zip (libzip) is written to a temporary
 * file and renamed over FILE.fmu only when complete. */
#include "cli/cli.h"
#include "fmu/fmu_vars.h"
#include "levitator/scene.h"
#include "levitator/version.h"
#include "util/util_outfile.h"

#include <libgen.h>
#include <libxml/xmlwriter.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zip.h>

#ifndef LEV_FMU_DIR
#define LEV_FMU_DIR "."
#endif

#define MODEL_ID "levitator"

/* Debian's base system: present on every Debian 12 machine, not bundled */
static bool base_lib(const char *name)
{
    static const char *const BASE[] = {"linux-vdso.so", "ld-linux", "libc.so", "libm.so",
                                       "libstdc++.so", "libgcc_s.so", "libz.so", "libpthread.so",
                                       "libdl.so", "librt.so"};
    for (size_t k = 0; k < sizeof BASE / sizeof BASE[0]; k++)
        if (!strncmp(name, BASE[k], strlen(BASE[k])))
            return true;
    return false;
}

/* The FMI binary of version fmi: beside the program, else the build folder. */
static int find_binary(int fmi, char *out, size_t size)
{
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        snprintf(out, size, "%s/levitator-fmi%d.so", dirname(exe), fmi);
        if (access(out, R_OK) == 0)
            return 0;
    }
    snprintf(out, size, "%s/levitator-fmi%d.so", LEV_FMU_DIR, fmi);
    return access(out, R_OK) == 0 ? 0 : -1;
}

/* ---- modelDescription.xml ------------------------------------------------- */

/* SI base-unit exponents of the units the variables use (kg, m, s, A, rad) */
static const struct { const char *name; int kg, m, s, A, rad; double factor; } UNITS[] = {
    {"V", 1, 2, -3, -1, 0, 1}, {"A", 0, 0, 0, 1, 0, 1}, {"ohm", 1, 2, -3, -2, 0, 1},
    {"H", 1, 2, -2, -2, 0, 1}, {"kg", 1, 0, 0, 0, 0, 1}, {"m", 0, 1, 0, 0, 0, 1},
    {"s", 0, 0, 1, 0, 0, 1}, {"m/s", 0, 1, -1, 0, 0, 1}, {"m/s^2", 0, 1, -2, 0, 0, 1},
    {"rad/s", 0, 0, -1, 0, 1, 1}, {"rad", 0, 0, 0, 0, 1, 1}, {"N", 1, 1, -2, 0, 0, 1},
    {"Hz", 0, 0, -1, 0, 0, 1}, {"kg m^2", 1, 2, 0, 0, 0, 1}, {"kg/m", 1, -1, 0, 0, 0, 1},
    {"V s/rad", 1, 2, -2, -1, -1, 1}, {"N m s/rad", 1, 2, -1, 0, -1, 1},
    {"N s^2/rad^2", 1, 1, 0, 0, -2, 1}, {"m^3/rad", 0, 3, 0, 0, -1, 1},
    {"N s^2/m^2", 1, -1, 0, 0, 0, 1}, {"rad/(V s)", -1, -2, 2, 1, 1, 1},
    {"V/m", 1, 1, -3, -1, 0, 1}, {"V/(m s)", 1, 1, -4, -1, 0, 1}, {"V s/m", 1, 1, -2, -1, 0, 1},
    {"1/V^2", -2, -4, 6, 2, 0, 1}, {"rad/s^2", 0, 0, -2, 0, 1, 1},
};

#define X(call) do { if ((call) < 0) goto xml_fail; } while (0)

static void fmt_num(char *buf, size_t size, double v) { snprintf(buf, size, "%.17g", v); }

static int write_units(xmlTextWriterPtr w, const LevfVar *v, int n)
{
    X(xmlTextWriterStartElement(w, BAD_CAST "UnitDefinitions"));
    for (size_t u = 0; u < sizeof UNITS / sizeof UNITS[0]; u++) {
        bool used = false;
        for (int k = 0; k < n && !used; k++)
            used = v[k].unit && !strcmp(v[k].unit, UNITS[u].name);
        if (!used)
            continue;
        X(xmlTextWriterStartElement(w, BAD_CAST "Unit"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST UNITS[u].name));
        X(xmlTextWriterStartElement(w, BAD_CAST "BaseUnit"));
        const int e[5] = {UNITS[u].kg, UNITS[u].m, UNITS[u].s, UNITS[u].A, UNITS[u].rad};
        const char *names[5] = {"kg", "m", "s", "A", "rad"};
        for (int j = 0; j < 5; j++)
            if (e[j])
                X(xmlTextWriterWriteFormatAttribute(w, BAD_CAST names[j], "%d", e[j]));
        X(xmlTextWriterEndElement(w));
        X(xmlTextWriterEndElement(w));
    }
    /* a unit without a row above: declared by name only */
    for (int k = 0; k < n; k++) {
        if (!v[k].unit)
            continue;
        bool known = false, first = true;
        for (size_t u = 0; u < sizeof UNITS / sizeof UNITS[0] && !known; u++)
            known = !strcmp(v[k].unit, UNITS[u].name);
        for (int j = 0; j < k && first; j++)
            first = !(v[j].unit && !strcmp(v[j].unit, v[k].unit));
        if (known || !first)
            continue;
        X(xmlTextWriterStartElement(w, BAD_CAST "Unit"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST v[k].unit));
        X(xmlTextWriterEndElement(w));
    }
    X(xmlTextWriterEndElement(w));
    return 0;
xml_fail:
    return -1;
}

static const char *causality_name(LevfCausality c)
{
    return c == LEVF_INDEPENDENT ? "independent" : c == LEVF_INPUT ? "input"
                                  : c == LEVF_OUTPUT                ? "output"
                                                                    : "parameter";
}

static int write_var2(xmlTextWriterPtr w, const LevfVar *v)
{
    char num[64];
    X(xmlTextWriterStartElement(w, BAD_CAST "ScalarVariable"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST v->name));
    X(xmlTextWriterWriteFormatAttribute(w, BAD_CAST "valueReference", "%u", v->vr));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "description", BAD_CAST v->description));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "causality", BAD_CAST causality_name(v->causality)));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "variability",
                                  BAD_CAST(v->causality == LEVF_PARAMETER ? "fixed"
                                           : v->boolean                   ? "discrete"
                                                                          : "continuous")));
    if (v->causality == LEVF_PARAMETER)
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "initial", BAD_CAST "exact"));
    X(xmlTextWriterStartElement(w, BAD_CAST(v->boolean ? "Boolean" : "Real")));
    if (v->causality == LEVF_INPUT || v->causality == LEVF_PARAMETER) {
        fmt_num(num, sizeof num, v->start);
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "start", BAD_CAST num));
    }
    if (v->unit)
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "unit", BAD_CAST v->unit));
    X(xmlTextWriterEndElement(w));
    X(xmlTextWriterEndElement(w));
    return 0;
xml_fail:
    return -1;
}

static int write_var3(xmlTextWriterPtr w, const LevfVar *v)
{
    char num[64];
    X(xmlTextWriterStartElement(w, BAD_CAST(v->boolean ? "Boolean" : "Float64")));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST v->name));
    X(xmlTextWriterWriteFormatAttribute(w, BAD_CAST "valueReference", "%u", v->vr));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "description", BAD_CAST v->description));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "causality", BAD_CAST causality_name(v->causality)));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "variability",
                                  BAD_CAST(v->causality == LEVF_PARAMETER ? "fixed"
                                           : v->boolean                   ? "discrete"
                                                                          : "continuous")));
    if (v->causality == LEVF_INPUT || v->causality == LEVF_PARAMETER) {
        fmt_num(num, sizeof num, v->start);
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "start", BAD_CAST num));
    }
    if (v->unit)
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "unit", BAD_CAST v->unit));
    X(xmlTextWriterEndElement(w));
    return 0;
xml_fail:
    return -1;
}

/* The model description of an FMU of model m (FMI fmi) as a malloc'd string. */
static char *model_description(const LevModel *m, int fmi, const char *scene_name)
{
    LevfVar v[LEVF_MAX_VARS];
    int n = levf_vars(m, fmi, v);
    char guid[64], num[64], name[512];
    levf_guid(v, n, fmi, guid, sizeof guid);
    char *out = NULL;
    xmlBufferPtr buf = xmlBufferCreate();
    xmlTextWriterPtr w = buf ? xmlNewTextWriterMemory(buf, 0) : NULL;
    if (!w)
        goto xml_fail;
    X(xmlTextWriterSetIndent(w, 1));
    X(xmlTextWriterStartDocument(w, NULL, "UTF-8", NULL));
    X(xmlTextWriterStartElement(w, BAD_CAST "fmiModelDescription"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "fmiVersion", BAD_CAST(fmi == 2 ? "2.0" : "3.0")));
    snprintf(name, sizeof name, "levitator %.400s", scene_name);
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "modelName", BAD_CAST name));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST(fmi == 2 ? "guid" : "instantiationToken"), BAD_CAST guid));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "description",
                                  BAD_CAST "pneumatic levitator: a sphere in a tube lifted by a "
                                           "motor-driven fan (ODE physics)"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "generationTool", BAD_CAST "levitator " LEV_VERSION));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "variableNamingConvention", BAD_CAST "structured"));
    if (fmi == 2)
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "numberOfEventIndicators", BAD_CAST "0"));

    X(xmlTextWriterStartElement(w, BAD_CAST "CoSimulation"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "modelIdentifier", BAD_CAST MODEL_ID));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "canHandleVariableCommunicationStepSize", BAD_CAST "true"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST(fmi == 2 ? "canGetAndSetFMUstate" : "canGetAndSetFMUState"),
                                  BAD_CAST "true"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST(fmi == 2 ? "canSerializeFMUstate" : "canSerializeFMUState"),
                                  BAD_CAST "true"));
    fmt_num(num, sizeof num, m->dt);
    if (fmi == 2) {
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "canNotUseMemoryManagementFunctions", BAD_CAST "true"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "canInterpolateInputs", BAD_CAST "false"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "maxOutputDerivativeOrder", BAD_CAST "0"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "providesDirectionalDerivative", BAD_CAST "false"));
    } else {
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "fixedInternalStepSize", BAD_CAST num));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "hasEventMode", BAD_CAST "false"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "providesIntermediateUpdate", BAD_CAST "false"));
    }
    X(xmlTextWriterEndElement(w));

    if (write_units(w, v, n) != 0)
        goto xml_fail;
    X(xmlTextWriterStartElement(w, BAD_CAST "LogCategories"));
    static const char *const CATS[4][2] = {
        {"logStatusError", "errors: a bad parameter, a numerical blow-up, a call out of order"},
        {"logStatusWarning", "warnings: a step that ends at the stop time"},
        {"logEvents", "instantiation, initialization, termination, resets"},
        {"logCalls", "every doStep"}};
    for (int k = 0; k < 4; k++) {
        X(xmlTextWriterStartElement(w, BAD_CAST "Category"));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST CATS[k][0]));
        X(xmlTextWriterWriteAttribute(w, BAD_CAST "description", BAD_CAST CATS[k][1]));
        X(xmlTextWriterEndElement(w));
    }
    X(xmlTextWriterEndElement(w));
    X(xmlTextWriterStartElement(w, BAD_CAST "DefaultExperiment"));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "startTime", BAD_CAST "0"));
    char dur[64];
    fmt_num(dur, sizeof dur, m->duration);
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "stopTime", BAD_CAST dur));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "stepSize", BAD_CAST num));
    X(xmlTextWriterEndElement(w));

    X(xmlTextWriterStartElement(w, BAD_CAST "ModelVariables"));
    for (int k = 0; k < n; k++)
        if ((fmi == 2 ? write_var2(w, &v[k]) : write_var3(w, &v[k])) != 0)
            goto xml_fail;
    X(xmlTextWriterEndElement(w));
    X(xmlTextWriterStartElement(w, BAD_CAST "ModelStructure"));
    for (int pass = 0; pass < 2; pass++) {
        if (fmi == 2)
            X(xmlTextWriterStartElement(w, BAD_CAST(pass ? "InitialUnknowns" : "Outputs")));
        for (int k = 0; k < n; k++) {
            if (v[k].causality != LEVF_OUTPUT)
                continue;
            if (fmi == 2) {
                X(xmlTextWriterStartElement(w, BAD_CAST "Unknown"));
                X(xmlTextWriterWriteFormatAttribute(w, BAD_CAST "index", "%d", k + 1));
            } else {
                X(xmlTextWriterStartElement(w, BAD_CAST(pass ? "InitialUnknown" : "Output")));
                X(xmlTextWriterWriteFormatAttribute(w, BAD_CAST "valueReference", "%u", v[k].vr));
            }
            X(xmlTextWriterEndElement(w));
        }
        if (fmi == 2)
            X(xmlTextWriterEndElement(w));
    }
    X(xmlTextWriterEndElement(w));
    X(xmlTextWriterEndElement(w));
    X(xmlTextWriterEndDocument(w));
    xmlFreeTextWriter(w);
    w = NULL;
    out = strdup((const char *)xmlBufferContent(buf));
xml_fail:
    if (w)
        xmlFreeTextWriter(w);
    if (buf)
        xmlBufferFree(buf);
    return out;
}

/* ---- the zip ------------------------------------------------------------------ */

static int add_file(zip_t *z, const char *name, const char *path, char *err, size_t err_size)
{
    zip_source_t *s = zip_source_file(z, path, 0, -1);
    if (!s || zip_file_add(z, name, s, ZIP_FL_OVERWRITE) < 0) {
        snprintf(err, err_size, "%s: cannot add to the FMU as %s: %s", path, name, zip_strerror(z));
        if (s)
            zip_source_free(s);
        return -1;
    }
    return 0;
}

static int add_text(zip_t *z, const char *name, char *text, char *err, size_t err_size)
{
    zip_source_t *s = zip_source_buffer(z, text, strlen(text), 1);   /* freed by libzip */
    if (!s || zip_file_add(z, name, s, ZIP_FL_OVERWRITE) < 0) {
        snprintf(err, err_size, "cannot add %s to the FMU: %s", name, zip_strerror(z));
        if (s)
            zip_source_free(s);
        else
            free(text);
        return -1;
    }
    return 0;
}

/* The shared libraries binary needs beyond the base system (ldd, with a
 * clean LD_LIBRARY_PATH), added to the zip beside it under dir. */
static int add_libraries(zip_t *z, const char *binary, const char *dir, int *count, char *err,
                         size_t err_size)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "env -u LD_LIBRARY_PATH -u LD_PRELOAD ldd '%s' 2>&1", binary);
    FILE *p = popen(cmd, "r");
    if (!p) {
        snprintf(err, err_size, "%.1000s: cannot run ldd", binary);
        return -1;
    }
    char line[4200];
    int rc = 0;
    *count = 0;
    while (fgets(line, sizeof line, p) && rc == 0) {
        char name[512], path[4096];
        if (strstr(line, "not found")) {
            snprintf(err, err_size, "%.800s: a library it needs is missing: %.800s", binary, line);
            rc = -1;
        } else if (sscanf(line, " %511s => %4095s", name, path) == 2 && path[0] == '/' &&
                   !base_lib(name)) {
            char zname[1024];
            snprintf(zname, sizeof zname, "%s/%s", dir, name);
            rc = add_file(z, zname, path, err, err_size);
            ++*count;
        }
    }
    int st = pclose(p);
    if (rc == 0 && st != 0) {
        snprintf(err, err_size, "%.1000s: ldd failed (status %d)", binary, st);
        rc = -1;
    }
    return rc;
}

static int usage(const char *fmt, const char *arg) { return lev_cli_usage_error("fmu", fmt, arg); }

int lev_cli_fmu(int argc, char **argv)
{
    const char *scene = NULL, *out = NULL;
    int fmi = 2;
    for (int k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--help") || !strcmp(argv[k], "-h")) {
            lev_cli_usage(stdout, "fmu");
            return LEV_EXIT_OK;
        } else if (!strcmp(argv[k], "-o") || !strcmp(argv[k], "--out")) {
            if (++k >= argc)
                return usage("%s needs a file name", argv[k - 1]);
            out = argv[k];
        } else if (!strcmp(argv[k], "--fmi")) {
            if (++k >= argc || (strcmp(argv[k], "2") && strcmp(argv[k], "3")))
                return usage("--fmi takes 2 or 3%s", "");
            fmi = argv[k][0] - '0';
        } else if (argv[k][0] == '-') {
            return usage("unknown option '%s'", argv[k]);
        } else if (scene) {
            return usage("unexpected argument '%s'", argv[k]);
        } else {
            scene = argv[k];
        }
    }
    if (!scene || !out)
        return usage("needs SCENE and -o FILE.fmu%s", "");

    char err[2048];
    LevModel m;
    if (levs_scene_load(scene, NULL, 0, &m, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return LEV_EXIT_USAGE;
    }
    int rc = LEV_EXIT_USAGE;
    zip_t *z = NULL;
    LevOutPath op;
    bool began = false;
    if (m.input.type == LEV_INPUT_EXTERNAL) {
        fprintf(stderr, "%s: input.type: external: an FMU cannot carry a controller process "
                        "(use pid, state_feedback or plugin, or an open-loop input)\n", scene);
        goto done;
    }
    char binary[4096];
    if (find_binary(fmi, binary, sizeof binary) != 0) {
        fprintf(stderr, "levitator: fmu: the FMI %d binary levitator-fmi%d.so is neither beside "
                        "the program nor in %s (build it: make fmu)\n", fmi, fmi, LEV_FMU_DIR);
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (lev_outpath_begin(&op, out, false, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        goto done;
    }
    began = true;
    rc = LEV_EXIT_RUNTIME;
    int zerr = 0;
    z = zip_open(lev_outpath_file(&op), ZIP_CREATE | ZIP_TRUNCATE, &zerr);
    if (!z) {
        fprintf(stderr, "%s: cannot write a zip (libzip error %d)\n", out, zerr);
        goto done;
    }
    char *scopy = strdup(scene);
    char scene_base[1024];
    snprintf(scene_base, sizeof scene_base, "%s", scopy ? basename(scopy) : "scene.yaml");
    free(scopy);
    char name[1024];
    snprintf(name, sizeof name, "%.*s", (int)strcspn(scene_base, "."), scene_base);
    char *xml = model_description(&m, fmi, name);
    if (!xml) {
        snprintf(err, sizeof err, "cannot write modelDescription.xml (libxml2)");
        fprintf(stderr, "levitator: fmu: %s\n", err);
        goto done;
    }
    const char *bindir = fmi == 2 ? "binaries/linux64" : "binaries/x86_64-linux";
    char zname[1024];
    snprintf(zname, sizeof zname, "%s/%s.so", bindir, MODEL_ID);
    int nlib = 0;
    char manifest[4096];
    int mw = snprintf(manifest, sizeof manifest, "scene %s\n", scene_base);
    if (add_text(z, "modelDescription.xml", xml, err, sizeof err) != 0 ||
        add_file(z, zname, binary, err, sizeof err) != 0 ||
        add_libraries(z, binary, bindir, &nlib, err, sizeof err) != 0)
        goto fail;
    snprintf(zname, sizeof zname, "resources/%.900s", scene_base);
    if (add_file(z, zname, scene, err, sizeof err) != 0)
        goto fail;
    /* the files the scene names: into resources/, and the manifest says which key */
    const struct { const char *key; const char *path; } named[] = {
        {"input.file", m.input.file}, {"input.library", m.input.library}};
    for (size_t k = 0; k < sizeof named / sizeof named[0]; k++) {
        if (!named[k].path)
            continue;
        char *pc = strdup(named[k].path);
        if (!pc)
            goto fail;
        snprintf(zname, sizeof zname, "resources/%s", basename(pc));
        mw += snprintf(manifest + mw, sizeof manifest - (size_t)mw, "file %s %s\n", named[k].key,
                       zname + strlen("resources/"));
        free(pc);
        if (add_file(z, zname, named[k].path, err, sizeof err) != 0)
            goto fail;
    }
    char *mtext = strdup(manifest);
    if (!mtext || add_text(z, "resources/levitator-fmu.txt", mtext, err, sizeof err) != 0)
        goto fail;
    if (zip_close(z) != 0) {
        snprintf(err, sizeof err, "%s: %s", out, zip_strerror(z));
        goto fail;
    }
    z = NULL;
    if (lev_outpath_commit(&op, err, sizeof err) != 0) {
        began = false;
        goto fail;
    }
    began = false;
    fprintf(stderr, "fmu: wrote %s (FMI %d Co-Simulation, %d bundled libraries)\n", out, fmi, nlib);
    rc = LEV_EXIT_OK;
    goto done;
fail:
    fprintf(stderr, "levitator: fmu: %s\n", err);
    rc = LEV_EXIT_RUNTIME;
done:
    if (z)
        zip_discard(z);
    if (began)
        lev_outpath_abort(&op);
    lev_model_free(&m);
    return rc;
}
