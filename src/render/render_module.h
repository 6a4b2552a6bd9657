/* The rendering module's one entry point (docs/design.md, "The render
 * module"). The render layer (src/render, src/render/gl, src/plot) is built
 * into levitator-render.so, which alone links OSMesa/EGL (and through Mesa
 * LLVM), libav*, PLplot and FreeType. The program and liblevitator.so carry
 * the functions of levitator/render.h and plot/plot.h as forwarders
 * (src/render/load/render_load.c) that dlopen the module on first use and
 * call through this table; the static archive liblevitator.a holds the real
 * functions directly and needs no module.
 *
 * The functions that cross are listed once, in src/render/render_api.def:
 * the table's fields, the table (render_module.c) and the forwarders are
 * generated from it. A render function called from outside the render layer
 * without a line there leaves the program unlinked (the loud way). The list's
 * text travels with the table (api): a module built from another list is
 * refused, so a new line needs no ABI bump; LEVR_MODULE_ABI changes only
 * with the fields before the list. */
#ifndef LEV_RENDER_MODULE_H
#define LEV_RENDER_MODULE_H

#include "levitator/analysis.h"
#include "levitator/render.h"
#include "plot/plot.h"

#define LEVR_MODULE_ABI    4   /* 2: recorder_prepare, recorder_commit; 3: titles for plot_bode, plot_rlocus;
                                * 4: the table generated from render_api.def, checked by its text (api) */
#define LEVR_MODULE_FILE   "levitator-render.so"
#define LEVR_MODULE_SYMBOL "levr_module"

/* Sizes of the structures that cross the boundary: a module built from other
 * headers is refused rather than run. */
#define LEVR_MODULE_LAYOUT { sizeof(LevModel), sizeof(LevSample), sizeof(LevRenderSpec), \
                             sizeof(LevrFrame), sizeof(LevrRecordOptions), sizeof(LevaTransfer), \
                             sizeof(LevaPanel), sizeof(LevaSeries) }
#define LEVR_MODULE_N_LAYOUT 8

typedef struct LevrModule {
    int abi;                                /* LEVR_MODULE_ABI */
    const char *version;                    /* LEV_VERSION of the module's build */
    size_t layout[LEVR_MODULE_N_LAYOUT];    /* LEVR_MODULE_LAYOUT */
    const char *api;                        /* levr_module_api() of the module's build */
    /* one field per line of render_api.def, named after its function */
#define LEVR_FN(ret, name, params, args, gate, fail) ret (*name) params;
#define LEVR_FREE(name, params, obj) void (*name) params;
#include "render/render_api.def"
#undef LEVR_FN
#undef LEVR_FREE
} LevrModule;

/* The list of render_api.def as text, "ret name(params);" per line (a
 * string literal: the table's api, and what the loader compares it with):
 *     #define LEVR_FN LEVR_API_TEXT_FN
 *     #define LEVR_FREE LEVR_API_TEXT_FREE
 *     #include "render/render_api.def"   (then #undef both) */
#define LEVR_API_TEXT_FN(ret, name, params, args, gate, fail) #ret " " #name #params ";"
#define LEVR_API_TEXT_FREE(name, params, obj) "void " #name #params ";"

/* The one symbol the module exports (LEVR_MODULE_SYMBOL; its version script
 * src/render/render_module.map). */
LEV_API const LevrModule *levr_module(void);

#endif
