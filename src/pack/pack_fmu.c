/* The FMU packer (pack_module.h): modelDescription.xml with libxml2's text
 * writer, the zip with libzip (docs/design.md, "FMU"). The zip holds the
 * model description, the FMI binary as binaries/PLATFORM/levitator.so, the
 * shared libraries it needs beyond Debian's base system (found with ldd; the
 * binary's run path is $ORIGIN) beside it, and resources/ with the scene,
 * the files it names and a manifest (levitator-fmu.txt). Built into
 * levitator-pack.so only. */
#include "pack/pack_module.h"
#include "fmu/fmu_vars.h"
#include "levitator/version.h"

#include <libgen.h>
#include <libxml/xmlwriter.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zip.h>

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

/* The attributes every variable has in both standards, in the same order:
 * name, valueReference, description, causality, variability. */
static int write_var_head(xmlTextWriterPtr w, const LevfVar *v)
{
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST v->name));
    X(xmlTextWriterWriteFormatAttribute(w, BAD_CAST "valueReference", "%u", v->vr));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "description", BAD_CAST v->description));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "causality", BAD_CAST causality_name(v->causality)));
    X(xmlTextWriterWriteAttribute(w, BAD_CAST "variability",
                                  BAD_CAST(v->causality == LEVF_PARAMETER ? "fixed"
                                           : v->boolean                   ? "discrete"
                                                                          : "continuous")));
    return 0;
xml_fail:
    return -1;
}

static int write_var2(xmlTextWriterPtr w, const LevfVar *v)
{
    char num[64];
    X(xmlTextWriterStartElement(w, BAD_CAST "ScalarVariable"));
    if (write_var_head(w, v) != 0)
        return -1;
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
    if (write_var_head(w, v) != 0)
        return -1;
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

int levp_write_fmu(const LevpFmuJob *job, int *n_libs, char *err, size_t err_size)
{
    const LevModel *m = job->model;
    *n_libs = 0;
    int zerr = 0;
    zip_t *z = zip_open(job->zip_path, ZIP_CREATE | ZIP_TRUNCATE, &zerr);
    if (!z) {
        snprintf(err, err_size, "%s: cannot write a zip (libzip error %d)", job->out_name, zerr);
        return -1;
    }
    char *scopy = strdup(job->scene_path);
    char scene_base[1024];
    snprintf(scene_base, sizeof scene_base, "%s", scopy ? basename(scopy) : "scene.yaml");
    free(scopy);
    char name[1024];
    snprintf(name, sizeof name, "%.*s", (int)strcspn(scene_base, "."), scene_base);
    char *xml = model_description(m, job->fmi, name);
    if (!xml) {
        snprintf(err, err_size, "cannot write modelDescription.xml (libxml2)");
        goto fail;
    }
    const char *bindir = job->fmi == 2 ? "binaries/linux64" : "binaries/x86_64-linux";
    char zname[1024];
    snprintf(zname, sizeof zname, "%s/%s.so", bindir, MODEL_ID);
    char manifest[4096];
    int mw = snprintf(manifest, sizeof manifest, "scene %s\n", scene_base);
    if (add_text(z, "modelDescription.xml", xml, err, err_size) != 0 ||
        add_file(z, zname, job->binary, err, err_size) != 0 ||
        add_libraries(z, job->binary, bindir, n_libs, err, err_size) != 0)
        goto fail;
    snprintf(zname, sizeof zname, "resources/%.900s", scene_base);
    if (add_file(z, zname, job->scene_path, err, err_size) != 0)
        goto fail;
    /* the files the scene names: into resources/, and the manifest says which key */
    const struct { const char *key; const char *path; } named[] = {
        {"input.file", m->input.file}, {"input.library", m->input.library}};
    for (size_t k = 0; k < sizeof named / sizeof named[0]; k++) {
        if (!named[k].path)
            continue;
        char *pc = strdup(named[k].path);
        if (!pc) {
            snprintf(err, err_size, "out of memory");
            goto fail;
        }
        snprintf(zname, sizeof zname, "resources/%s", basename(pc));
        mw += snprintf(manifest + mw, sizeof manifest - (size_t)mw, "file %s %s\n", named[k].key,
                       zname + strlen("resources/"));
        free(pc);
        if (add_file(z, zname, named[k].path, err, err_size) != 0)
            goto fail;
    }
    char *mtext = strdup(manifest);
    if (!mtext) {
        snprintf(err, err_size, "out of memory");
        goto fail;
    }
    if (add_text(z, "resources/levitator-fmu.txt", mtext, err, err_size) != 0)
        goto fail;
    if (zip_close(z) != 0) {
        snprintf(err, err_size, "%s: %s", job->out_name, zip_strerror(z));
        goto fail;
    }
    return 0;
fail:
    zip_discard(z);
    return -1;
}
