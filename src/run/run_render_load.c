/* The functions of levitator/render.h and plot/plot.h as the program and
 * liblevitator.so carry them: forwarders into levitator-render.so, opened
 * with dlopen on first use (render_module.h; docs/design.md, Layers and
 * interfaces). So `levitator run --csv`, analyze or identify without plots,
 * and --version never map OSMesa/EGL/LLVM, libav* or PLplot: start-up is
 * that of ODE + GSL + libyaml.
 *
 * Not in liblevitator.a: the static archive holds the real functions.
 * The module stays loaded until exit (never dlclose'd: Mesa and PLplot keep
 * process-wide state, and leak reports need its frames). */
#include "render/render_module.h"
#include "levitator/version.h"
#include "util/util_module.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

#ifndef LEV_MODULE_DIR
#define LEV_MODULE_DIR "/usr/local/lib/levitator"
#endif

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static const LevrModule *g_mod;     /* set once, under g_lock */
static char g_fail[4096];           /* why the first load failed ("" if it did not) */

static const LevrModule *module_check(void *h, char *err, size_t n)
{
    const LevrModule *(*entry)(void) = NULL;
    void *sym = lev_module_symbol(h, LEVR_MODULE_FILE, LEVR_MODULE_SYMBOL, err, n);
    if (!sym)
        return NULL;
    memcpy(&entry, &sym, sizeof entry);   /* object to function pointer (POSIX dlsym) */
    const LevrModule *m = entry();
    static const size_t want[LEVR_MODULE_N_LAYOUT] = LEVR_MODULE_LAYOUT;
    if (!m || m->abi != LEVR_MODULE_ABI) {
        snprintf(err, n, "%s is of another build (module ABI %d, this program's %d): rebuild "
                 "or reinstall both", LEVR_MODULE_FILE, m ? m->abi : -1, LEVR_MODULE_ABI);
        return NULL;
    }
    if (strcmp(m->version, LEV_VERSION) != 0 || memcmp(m->layout, want, sizeof want) != 0) {
        snprintf(err, n, "%s is of another build (version %s, this program's %s, or the "
                 "structure sizes differ): rebuild or reinstall both", LEVR_MODULE_FILE,
                 m->version, LEV_VERSION);
        return NULL;
    }
    return m;
}

/* The module's table, loading it the first time; NULL with err filled (the
 * same message every time: a failed load is not retried). */
static const LevrModule *mod(char *err, size_t n)
{
    pthread_mutex_lock(&g_lock);
    if (!g_mod && !g_fail[0]) {
        void *h = lev_module_open(LEVR_MODULE_FILE, LEV_MODULE_DIR, g_fail, sizeof g_fail);
        if (h) {
            g_mod = module_check(h, g_fail, sizeof g_fail);
            if (!g_mod && !g_fail[0])
                snprintf(g_fail, sizeof g_fail, "%s: unusable", LEVR_MODULE_FILE);
        } else if (!g_fail[0]) {
            snprintf(g_fail, sizeof g_fail, "%s: not found", LEVR_MODULE_FILE);
        }
    }
    const LevrModule *m = g_mod;
    pthread_mutex_unlock(&g_lock);
    if (!m && err && n)
        snprintf(err, n, "%s", g_fail);
    return m;
}

/* For calls on an object the module made (so it is loaded), and calls with no
 * error channel: the table, or NULL after one message on stderr. */
static const LevrModule *loaded(void)
{
    char err[4096];
    const LevrModule *m = mod(err, sizeof err);
    if (!m)
        fprintf(stderr, "levitator: %s\n", err);
    return m;
}

/* ---- renderer ---- */

LevrRenderer *levr_create(const LevRenderSpec *spec, char *err, size_t err_size)
{
    return levr_create_gl(spec, NULL, err, err_size);
}

LevrRenderer *levr_create_gl(const LevRenderSpec *spec, const char *gl, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->create_gl(spec, gl, err, err_size) : NULL;
}

const char *levr_gl_backend(const LevrRenderer *r)
{
    const LevrModule *m = loaded();
    return m ? m->gl_backend(r) : "none";
}

int levr_draw(LevrRenderer *r, const LevrFrame *f)
{
    const LevrModule *m = loaded();
    return m ? m->draw(r, f) : -1;
}

const uint8_t *levr_pixels(const LevrRenderer *r, int *w, int *h)
{
    const LevrModule *m = loaded();
    return m ? m->pixels(r, w, h) : NULL;
}

const char *levr_last_error(const LevrRenderer *r)
{
    const LevrModule *m = loaded();
    return m ? m->last_error(r) : g_fail;
}

void levr_destroy(LevrRenderer *r)
{
    if (r && g_mod)
        g_mod->destroy(r);
}

int levr_project(const LevrRenderer *r, const LevrFrame *f, int view, const double xyz[3],
                 double *px, double *py)
{
    const LevrModule *m = loaded();
    return m ? m->project(r, f, view, xyz, px, py) : -1;
}

/* ---- video ---- */

LevrVideo *levr_video_create(const char *path, int width, int height, double fps, char *err,
                             size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->video_create(path, width, height, fps, err, err_size) : NULL;
}

int levr_video_observe(LevrVideo *v, const uint8_t *rgba, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->video_observe(v, rgba, err, err_size) : -1;
}

int levr_video_finish(LevrVideo *v, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->video_finish(v, err, err_size) : -1;
}

void levr_video_abort(LevrVideo *v)
{
    if (v && g_mod)
        g_mod->video_abort(v);
}

/* ---- recorder ---- */

LevrRecorder *levr_recorder_create(const LevModel *model, const LevrRecordOptions *o,
                                   bool *usage_error, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    if (!m) {
        *usage_error = false;   /* the installation's fault: exit 1 */
        return NULL;
    }
    return m->recorder_create(model, o, usage_error, err, err_size);
}

int levr_recorder_observe(LevrRecorder *rec, const LevSample *s, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->recorder_observe(rec, s, err, err_size) : -1;
}

int levr_recorder_finish(LevrRecorder *rec, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->recorder_finish(rec, err, err_size) : -1;
}

int levr_recorder_prepare(LevrRecorder *rec, bool interrupted, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->recorder_prepare(rec, interrupted, err, err_size) : -1;
}

int levr_recorder_commit(LevrRecorder *rec, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->recorder_commit(rec, err, err_size) : -1;
}

void levr_recorder_destroy(LevrRecorder *rec)
{
    if (rec && g_mod)
        g_mod->recorder_destroy(rec);
}

/* ---- plots ---- */

int leva_plot_panels(const char *path, int width, int height, int cols, int rows,
                     const char *title, const LevaPanel *p, int np, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->plot_panels(path, width, height, cols, rows, title, p, np, err, err_size) : -1;
}

int leva_plot_bode(const char *path, const LevaTransfer *correct, const LevaTransfer *paper,
                   const char *title, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->plot_bode(path, correct, paper, title, err, err_size) : -1;
}

int leva_plot_rlocus(const char *path, const LevaTransfer *tf, const char *name,
                     const char *title, char *err, size_t err_size)
{
    const LevrModule *m = mod(err, err_size);
    return m ? m->plot_rlocus(path, tf, name, title, err, err_size) : -1;
}
