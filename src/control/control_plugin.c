/* input.type plugin: a controller in a shared object (levitator/controller.h).
 * Loaded at run start, before any output exists, so that a missing library,
 * a missing symbol, a wrong ABI number or a refused create is a bad scene
 * (exit 2, nothing written). */
#include "control/control_law.h"
#include "control/control_internal.h"

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct Plugin {
    void *handle;                /* dlopen */
    const LevCtrlPlugin *api;
    void *self;                  /* the plugin's own state */
    const char *source;          /* scene, for messages (the model outlives the law) */
    const char *library;
} Plugin;

static int plugin_step(void *ctx, const LevCtrlSample *s, double *u, char *err, size_t err_size)
{
    Plugin *p = ctx;
    double v = p->api->step(p->self, s);
    if (!isfinite(v)) {
        levc_set_err(err, err_size, "%s: input.library: %s: step returned %g at t = %.6f s "
                     "(a command must be a finite voltage)", p->source, p->library, v, s->t);
        return -1;
    }
    *u = v;
    return 0;
}

static void plugin_destroy(void *ctx)
{
    Plugin *p = ctx;
    if (!p)
        return;
    if (p->api && p->self && p->api->destroy)
        p->api->destroy(p->self);
    if (p->handle)
        dlclose(p->handle);
    free(p);
}

int levc_plugin_open(const LevModel *m, double T, LevcLaw *out, char *err, size_t err_size)
{
    const char *lib = m->input.library;
    Plugin *p = calloc(1, sizeof *p);
    if (!p) {
        levc_set_err(err, err_size, "%s: out of memory", m->source);
        return -1;
    }
    p->source = m->source;
    p->library = lib;
    /* RTLD_LOCAL: two plugins may both define step(), create(), ... */
    p->handle = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!p->handle) {
        const char *why = dlerror();
        levc_set_err(err, err_size, "%s: input.library: cannot load %s: %s", m->source, lib,
                     why ? why : "unknown reason");
        plugin_destroy(p);
        return -1;
    }
    dlerror();
    /* POSIX: a function pointer read through an object pointer's bytes */
    const LevCtrlPlugin *(*entry)(void);
    void *sym = dlsym(p->handle, "lev_controller_plugin");
    const char *why = dlerror();
    if (!sym || why) {
        levc_set_err(err, err_size, "%s: input.library: %s does not export lev_controller_plugin: %s",
                     m->source, lib, why ? why : "the symbol is NULL");
        plugin_destroy(p);
        return -1;
    }
    *(void **)(&entry) = sym;
    p->api = entry();
    if (!p->api) {
        levc_set_err(err, err_size, "%s: input.library: %s: lev_controller_plugin() returned NULL",
                     m->source, lib);
        plugin_destroy(p);
        return -1;
    }
    if (p->api->abi != LEV_CONTROLLER_ABI) {
        levc_set_err(err, err_size, "%s: input.library: %s: plugin ABI %d, this levitator speaks "
                     "ABI %d (rebuild it against levitator/controller.h)", m->source, lib,
                     p->api->abi, LEV_CONTROLLER_ABI);
        p->api = NULL;
        plugin_destroy(p);
        return -1;
    }
    if (!p->api->create || !p->api->step) {
        levc_set_err(err, err_size, "%s: input.library: %s: the plugin has no %s function",
                     m->source, lib, p->api->create ? "step" : "create");
        p->api = NULL;
        plugin_destroy(p);
        return -1;
    }
    char perr[512] = "";
    p->self = p->api->create(T, m->input.params ? m->input.params : "", perr, sizeof perr);
    if (!p->self) {
        perr[sizeof perr - 1] = '\0';
        levc_set_err(err, err_size, "%s: input.params: %s refused to create the controller: %s",
                     m->source, lib, perr[0] ? perr : "(no message)");
        plugin_destroy(p);
        return -1;
    }
    *out = (LevcLaw){p, plugin_step, plugin_destroy};
    return 0;
}
