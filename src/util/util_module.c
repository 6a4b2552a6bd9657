/* Finding and opening a module of ours (util_module.h). */
#define _GNU_SOURCE   /* dladdr */
#include "util/util_module.h"

#include <dlfcn.h>
#include <link.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_DIRS 6

/* dirname of path into out (out = "" when path has no '/'). */
static void dir_of(const char *path, char *out, size_t n)
{
    const char *slash = strrchr(path, '/');
    if (!slash || (size_t)(slash - path) >= n) {
        out[0] = '\0';
        return;
    }
    memcpy(out, path, (size_t)(slash - path));
    out[slash - path] = '\0';
    if (out[0] == '\0')
        snprintf(out, n, "/");
}

static int add_dir(char dirs[][4096], int n, const char *d)
{
    if (!d || !d[0] || n >= MAX_DIRS)
        return n;
    for (int k = 0; k < n; k++)
        if (!strcmp(dirs[k], d))
            return n;
    snprintf(dirs[n], sizeof dirs[n], "%s", d);
    return n + 1;
}

/* Append to err (as much as fits). */
static void say(char *err, size_t err_size, const char *fmt, const char *a, const char *b)
{
    size_t used = strlen(err);
    if (used + 1 < err_size)
        snprintf(err + used, err_size - used, fmt, a, b);
}

void *lev_module_open(const char *name, const char *compiled_dir, char *err, size_t err_size)
{
    return lev_module_open_for(name, "the rendering module",
                               "needed to draw: video, frames, snapshots, plots", compiled_dir,
                               err, err_size);
}

void *lev_module_open_for(const char *name, const char *what, const char *why_needed,
                          const char *compiled_dir, char *err, size_t err_size)
{
    static char dirs[MAX_DIRS][4096];   /* only under the caller's load lock */
    char buf[4096];
    int n = 0;

    /* This code inside liblevitator.so (ctypes, pkg-config users): beside it.
     * Inside the program, dladdr names the program itself: handled below. */
    static const char anchor = 0;   /* any address inside this object will do for dladdr */
    Dl_info info;
    char self[4096];
    ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    self[len > 0 ? len : 0] = '\0';
    if (dladdr(&anchor, &info) && info.dli_fname && strstr(info.dli_fname, ".so")) {
        char real[4096];
        if (!realpath(info.dli_fname, real))
            snprintf(real, sizeof real, "%s", info.dli_fname);
        dir_of(real, buf, sizeof buf);
        n = add_dir(dirs, n, buf);
        size_t l = strlen(buf);
        if (l + sizeof "/levitator" < sizeof buf) {
            memcpy(buf + l, "/levitator", sizeof "/levitator");
            n = add_dir(dirs, n, buf);
        }
    }
    if (self[0]) {
        dir_of(self, buf, sizeof buf);
        n = add_dir(dirs, n, buf);
        size_t l = strlen(buf);
        if (l + sizeof "/../lib/levitator" < sizeof buf) {
            memcpy(buf + l, "/../lib/levitator", sizeof "/../lib/levitator");
            n = add_dir(dirs, n, buf);
        }
    }
    n = add_dir(dirs, n, compiled_dir);

    if (err_size)
        snprintf(err, err_size, "cannot load %s %s (%s); tried:", what, name, why_needed);
    for (int k = 0; k < n; k++) {
        char path[4096 + 256];
        size_t ld = strlen(dirs[k]), ln = strlen(name);
        if (ld + 1 + ln >= sizeof path)
            continue;
        memcpy(path, dirs[k], ld);
        path[ld] = '/';
        memcpy(path + ld + 1, name, ln + 1);
        struct stat st;
        if (stat(path, &st) != 0) {
            say(err, err_size, " %s (%s);", path, strerror(errno));
            continue;
        }
        void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (h)
            return h;
        const char *why = dlerror();
        say(err, err_size, " %s (%s);", path, why ? why : "dlopen failed");
    }
    size_t used = strlen(err);
    if (used && err[used - 1] == ';')
        err[used - 1] = '\0';
    return NULL;
}

void *lev_module_symbol(void *h, const char *path_hint, const char *sym, char *err,
                        size_t err_size)
{
    dlerror();
    void *p = dlsym(h, sym);
    if (!p) {
        const char *why = dlerror();
        snprintf(err, err_size, "%s: no symbol %s (%s)", path_hint, sym, why ? why : "not found");
    }
    return p;
}

typedef struct PinCtx {
    const char *suffix;
    int n;
} PinCtx;

static int pin_one(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size;
    PinCtx *p = data;
    const char *name = info->dlpi_name;
    size_t ln = name ? strlen(name) : 0, ls = strlen(p->suffix);
    if (ln >= ls && !strcmp(name + ln - ls, p->suffix) &&
        dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE))   /* the handle is kept */
        p->n++;
    return 0;
}

int lev_module_pin(const char *suffix)
{
    PinCtx p = {suffix, 0};
    dl_iterate_phdr(pin_one, &p);
    return p.n;
}
