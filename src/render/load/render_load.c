/* The functions of levitator/render.h and plot/plot.h as the program and
 * liblevitator.so carry them: forwarders into levitator-render.so, opened
 * with dlopen on first use, generated from the list of render_api.def
 * (render_module.h; docs/design.md, "The render module"). So `levitator run
 * --csv`, analyze or identify without plots, and --version never map
 * OSMesa/EGL/LLVM, libav* or PLplot: start-up is that of ODE + GSL + libyaml.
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
    static const char api[] = ""   /* this program's list of render_api.def */
#define LEVR_FN LEVR_API_TEXT_FN
#define LEVR_FREE LEVR_API_TEXT_FREE
#include "render/render_api.def"
#undef LEVR_FN
#undef LEVR_FREE
        ;
    if (!m->api || strcmp(m->api, api) != 0) {
        snprintf(err, n, "%s is of another build (its render functions are not this "
                 "program's, src/render/render_api.def): rebuild or reinstall both",
                 LEVR_MODULE_FILE);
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

/* ---- the forwarders, one per line of render_api.def ---- */

#define LEVR_ERR    mod(err, err_size)
#define LEVR_LOADED loaded()
#define LEVR_FN(ret, name, params, args, gate, fail) \
    ret name params                                   \
    {                                                 \
        const LevrModule *lev_m_ = gate;              \
        return lev_m_ ? lev_m_->name args : (fail);   \
    }
#define LEVR_FREE(name, params, obj) \
    void name params                 \
    {                                \
        if (obj && g_mod)            \
            g_mod->name(obj);        \
    }
#include "render/render_api.def"
