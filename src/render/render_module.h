/* The rendering module's one entry point (docs/design.md, Layers and
 * interfaces). The render layer (src/render, src/render/gl, src/plot) is built
 * into levitator-render.so, which alone links OSMesa/EGL (and through Mesa
 * LLVM), libav*, PLplot and FreeType. The program and liblevitator.so carry
 * the functions of levitator/render.h and plot/plot.h as forwarders
 * (src/run/run_render_load.c) that dlopen the module on first use and call
 * through this table; the static archive liblevitator.a holds the real
 * functions directly and needs no module.
 *
 * A function of render.h or plot.h called from outside the render layer needs
 * a field here, a line in render_module.c and a forwarder in
 * run_render_load.c (else the program fails to link: the loud way). Change the
 * table only by bumping LEVR_MODULE_ABI. */
#ifndef LEV_RENDER_MODULE_H
#define LEV_RENDER_MODULE_H

#include "levitator/analysis.h"
#include "levitator/render.h"
#include "plot/plot.h"

#define LEVR_MODULE_ABI    3   /* 2: recorder_prepare, recorder_commit; 3: titles for plot_bode, plot_rlocus */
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

    LevrRenderer *(*create_gl)(const LevRenderSpec *spec, const char *gl, char *err, size_t n);
    const char *(*gl_backend)(const LevrRenderer *r);
    int (*draw)(LevrRenderer *r, const LevrFrame *f);
    const uint8_t *(*pixels)(const LevrRenderer *r, int *w, int *h);
    const char *(*last_error)(const LevrRenderer *r);
    void (*destroy)(LevrRenderer *r);
    int (*project)(const LevrRenderer *r, const LevrFrame *f, int view, const double xyz[3],
                   double *px, double *py);

    LevrVideo *(*video_create)(const char *path, int width, int height, double fps, char *err,
                               size_t n);
    int (*video_observe)(LevrVideo *v, const uint8_t *rgba, char *err, size_t n);
    int (*video_finish)(LevrVideo *v, char *err, size_t n);
    void (*video_abort)(LevrVideo *v);

    LevrRecorder *(*recorder_create)(const LevModel *m, const LevrRecordOptions *o,
                                     bool *usage_error, char *err, size_t n);
    int (*recorder_observe)(LevrRecorder *rec, const LevSample *s, char *err, size_t n);
    int (*recorder_finish)(LevrRecorder *rec, char *err, size_t n);
    void (*recorder_destroy)(LevrRecorder *rec);

    int (*plot_panels)(const char *path, int width, int height, int cols, int rows,
                       const char *title, const LevaPanel *p, int np, char *err, size_t n);
    int (*plot_bode)(const char *path, const LevaTransfer *correct, const LevaTransfer *paper,
                     const char *title, char *err, size_t n);
    int (*plot_rlocus)(const char *path, const LevaTransfer *tf, const char *name,
                       const char *title, char *err, size_t n);

    /* the run's outputs committed together (levr_recorder_prepare, _commit) */
    int (*recorder_prepare)(LevrRecorder *rec, bool interrupted, char *err, size_t n);
    int (*recorder_commit)(LevrRecorder *rec, char *err, size_t n);
} LevrModule;

/* The one symbol the module exports (LEVR_MODULE_SYMBOL). */
const LevrModule *levr_module(void);

#endif
