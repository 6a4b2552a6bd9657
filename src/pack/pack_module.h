/* The FMU packer's one entry point (docs/design.md, "FMU" and Layers and
 * interfaces). Writing the zip (libzip) and modelDescription.xml (libxml2,
 * which pulls in ICU; libzip pulls in libcrypto) lives in levitator-pack.so,
 * built from src/pack and opened by `levitator fmu` (src/cli/cli_fmu.c) on
 * first use with lev_module_open_for, as the renderer is: the program and
 * liblevitator.so need neither library, and no other command maps them.
 *
 * The module exports levp_module only (src/pack/pack_module.map); it carries
 * private copies of the core code it calls (the FMU's variables,
 * src/fmu/fmu_vars.c) from liblevitator.a. A module of another build (ABI,
 * version or structure sizes) is refused. */
#ifndef LEV_PACK_MODULE_H
#define LEV_PACK_MODULE_H

#include "levitator/export.h"
#include "levitator/model.h"

#include <stddef.h>

#define LEVP_MODULE_ABI    1
#define LEVP_MODULE_FILE   "levitator-pack.so"
#define LEVP_MODULE_SYMBOL "levp_module"

/* What to pack. The caller (cli_fmu.c) has checked the scene and chosen the
 * binary; the module writes the zip to zip_path (the output's temporary
 * file: the caller commits or aborts it). */
typedef struct LevpFmuJob {
    const LevModel *model;    /* the loaded scene (dt, duration, the variables' starts) */
    int fmi;                  /* 2 or 3 */
    const char *scene_path;   /* the scene file: packed as resources/BASENAME */
    const char *binary;       /* levitator-fmiN.so: packed as binaries/PLATFORM/levitator.so */
    const char *zip_path;     /* the file to write */
    const char *out_name;     /* FILE.fmu as the user named it (for messages) */
} LevpFmuJob;

/* Sizes of the structures that cross the boundary */
#define LEVP_MODULE_LAYOUT { sizeof(LevModel), sizeof(LevpFmuJob) }
#define LEVP_MODULE_N_LAYOUT 2

typedef struct LevpModule {
    int abi;                                /* LEVP_MODULE_ABI */
    const char *version;                    /* LEV_VERSION of the module's build */
    size_t layout[LEVP_MODULE_N_LAYOUT];    /* LEVP_MODULE_LAYOUT */
    /* Write the FMU of job to job->zip_path: modelDescription.xml, the
     * binary, the shared libraries it needs beyond Debian's base system
     * (ldd), resources/ (the scene, the files it names, a manifest). Returns
     * 0 and the number of bundled libraries in *n_libs, or -1 with err filled
     * (the partial file is left for the caller to abort). */
    int (*write_fmu)(const LevpFmuJob *job, int *n_libs, char *err, size_t err_size);
} LevpModule;

/* The one symbol the module exports (LEVP_MODULE_SYMBOL). */
LEV_API const LevpModule *levp_module(void);

/* The packer itself (src/pack/pack_fmu.c; the table's write_fmu). */
int levp_write_fmu(const LevpFmuJob *job, int *n_libs, char *err, size_t err_size);

#endif
