/* levitator fmu SCENE -o FILE.fmu [--fmi 2|3]: pack a scene into a
 * self-contained FMU (docs/design.md, "FMU"). This command parses the
 * options, loads and checks the scene (exit 2 before anything is written),
 * finds the FMI binary built beside the program (levitator-fmi2.so /
 * levitator-fmi3.so, src/fmu) and opens the packer, levitator-pack.so
 * (src/pack: the zip with libzip, modelDescription.xml with libxml2), on
 * first use like the renderer: the program itself links neither library. The
 * packer writes a temporary file, renamed over FILE.fmu only when complete. */
#include "cli/cli.h"
#include "levitator/scene.h"
#include "levitator/version.h"
#include "pack/pack_module.h"
#include "util/util_module.h"
#include "util/util_outfile.h"

#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#ifndef LEV_FMU_DIR
#define LEV_FMU_DIR "."
#endif

/* The FMI binary of version fmi: beside the program, in PROGRAM/../lib/levitator
 * (an installed tree, also when moved), else LEV_FMU_DIR (the build folder, or
 * the install's PREFIX/lib/levitator). */
static int find_binary(int fmi, char *out, size_t size)
{
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        const char *dir = dirname(exe);
        snprintf(out, size, "%s/levitator-fmi%d.so", dir, fmi);
        if (access(out, R_OK) == 0)
            return 0;
        snprintf(out, size, "%s/../lib/levitator/levitator-fmi%d.so", dir, fmi);
        if (access(out, R_OK) == 0)
            return 0;
    }
    snprintf(out, size, "%s/levitator-fmi%d.so", LEV_FMU_DIR, fmi);
    return access(out, R_OK) == 0 ? 0 : -1;
}

/* The packer's table: levitator-pack.so from the program's folder, then
 * PROGRAM/../lib/levitator, then LEV_FMU_DIR (util_module.h); NULL with err
 * filled when it is missing or of another build. Never dlclose'd (libxml2
 * keeps process-wide state; the process ends soon after). */
static const LevpModule *pack_module(char *err, size_t n)
{
    void *h = lev_module_open_for(LEVP_MODULE_FILE, "the FMU packer",
                                  "needed by levitator fmu: zip and modelDescription.xml",
                                  LEV_FMU_DIR, err, n);
    if (!h)
        return NULL;
    void *sym = lev_module_symbol(h, LEVP_MODULE_FILE, LEVP_MODULE_SYMBOL, err, n);
    if (!sym)
        return NULL;
    const LevpModule *(*entry)(void) = NULL;
    memcpy(&entry, &sym, sizeof entry);   /* object to function pointer (POSIX dlsym) */
    const LevpModule *m = entry();
    static const size_t want[LEVP_MODULE_N_LAYOUT] = LEVP_MODULE_LAYOUT;
    if (!m || m->abi != LEVP_MODULE_ABI || strcmp(m->version, LEV_VERSION) != 0 ||
        memcmp(m->layout, want, sizeof want) != 0 || !m->write_fmu) {
        snprintf(err, n, "%s is of another build (module ABI %d, this program's %d, or another "
                 "version or structure sizes): rebuild or reinstall both", LEVP_MODULE_FILE,
                 m ? m->abi : -1, LEVP_MODULE_ABI);
        return NULL;
    }
    return m;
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
                        "the program, in its ../lib/levitator, nor in %s (build it: make fmu; "
                        "or make install)\n", fmi, fmi, LEV_FMU_DIR);
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    const LevpModule *pack = pack_module(err, sizeof err);
    if (!pack) {
        fprintf(stderr, "levitator: fmu: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (lev_outpath_begin(&op, out, false, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        goto done;
    }
    began = true;
    rc = LEV_EXIT_RUNTIME;
    const LevpFmuJob job = {.model = &m, .fmi = fmi, .scene_path = scene, .binary = binary,
                            .zip_path = lev_outpath_file(&op), .out_name = out};
    int nlib = 0;
    if (pack->write_fmu(&job, &nlib, err, sizeof err) != 0)
        goto fail;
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
    if (began)
        lev_outpath_abort(&op);
    lev_model_free(&m);
    return rc;
}
