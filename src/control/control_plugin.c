/* input.type plugin: a controller in a shared object (levitator/controller.h).
 * Loaded at run start, before any output exists, so that a missing library,
 * a file that is not a whole shared object, a missing symbol, a data symbol
 * where the function should be, a wrong ABI number or a refused create is a
 * bad scene (exit 2, nothing written).
 *
 * Before dlopen (which maps the file and would die of SIGBUS on a page past
 * the end of a truncated file, and would run its constructors): the path is a
 * file path, never a bare name for the linker's search path ("ctrl.so" ->
 * "./ctrl.so", the scene's folder being resolved by the scene loader); the
 * file is a regular file of plausible size whose ELF header is this
 * machine's (64-bit, little-endian, ET_DYN) and whose program headers and
 * loadable segments lie inside the file.  After dlopen: the symbol
 * lev_controller_plugin must lie in an executable segment (dl_iterate_phdr),
 * so that a variable of that name is refused instead of being called. */
#define _GNU_SOURCE 1   /* dl_iterate_phdr, dladdr */
#include "control/control_law.h"
#include "control/control_internal.h"

#include <dlfcn.h>
#include <elf.h>
#include <errno.h>
#include <fcntl.h>
#include <link.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PLUGIN_MAX_BYTES (1024L * 1024 * 1024)   /* a controller is kB to MB; 1 GiB is no plugin */

typedef struct Plugin {
    void *handle;                /* dlopen */
    const LevCtrlPlugin *api;
    void *self;                  /* the plugin's own state */
    const char *source;          /* scene, for messages (the model outlives the law) */
    char library[1024];          /* the path given to dlopen */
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

/* pread exactly n bytes at off: 0, or -1. */
static int read_at(int fd, void *buf, size_t n, off_t off)
{
    size_t got = 0;
    while (got < n) {
        ssize_t r = pread(fd, (char *)buf + got, n - got, off + (off_t)got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        got += (size_t)r;
    }
    return 0;
}

int levc_plugin_check_file(const char *path, char *why, size_t why_size)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);   /* O_NONBLOCK: a FIFO does not hang */
    if (fd < 0) {
        levc_set_err(why, why_size, "%s", errno == ENOENT ? "no such file" : strerror(errno));
        return -1;
    }
    struct stat st;
    int rc = -1;
    Elf64_Ehdr eh;
    if (fstat(fd, &st) != 0) {
        levc_set_err(why, why_size, "%s", strerror(errno));
    } else if (!S_ISREG(st.st_mode)) {
        levc_set_err(why, why_size, "not a regular file");
    } else if (st.st_size < (off_t)sizeof eh || st.st_size > PLUGIN_MAX_BYTES) {
        levc_set_err(why, why_size, "%lld bytes: not a shared object (a plugin has %zu to %ld)",
                     (long long)st.st_size, sizeof eh, PLUGIN_MAX_BYTES);
    } else if (read_at(fd, &eh, sizeof eh, 0) != 0 || memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) {
        levc_set_err(why, why_size, "not an ELF file (build it with cc -shared -fPIC)");
    } else if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB ||
               eh.e_type != ET_DYN
#if defined(__x86_64__)
               || eh.e_machine != EM_X86_64
#elif defined(__aarch64__)
               || eh.e_machine != EM_AARCH64
#endif
    ) {
        levc_set_err(why, why_size, "an ELF file, but not a shared object for this machine "
                     "(class %d, type %d, machine %d)", eh.e_ident[EI_CLASS], eh.e_type,
                     eh.e_machine);
    } else if (eh.e_phentsize != sizeof(Elf64_Phdr) || eh.e_phnum == 0 ||
               eh.e_phoff > (uint64_t)st.st_size ||
               (uint64_t)eh.e_phnum * sizeof(Elf64_Phdr) > (uint64_t)st.st_size - eh.e_phoff) {
        levc_set_err(why, why_size, "truncated or damaged: the program headers are not inside "
                     "the file (%lld bytes)", (long long)st.st_size);
    } else {
        rc = 0;
        for (int i = 0; rc == 0 && i < eh.e_phnum; i++) {
            Elf64_Phdr ph;
            if (read_at(fd, &ph, sizeof ph, (off_t)(eh.e_phoff + (uint64_t)i * sizeof ph)) != 0) {
                rc = -1;
                levc_set_err(why, why_size, "cannot read program header %d", i);
            } else if ((ph.p_type == PT_LOAD || ph.p_type == PT_DYNAMIC) &&
                       (ph.p_offset > (uint64_t)st.st_size ||
                        ph.p_filesz > (uint64_t)st.st_size - ph.p_offset)) {
                /* the loader maps it: a page past the end of the file is SIGBUS */
                rc = -1;
                levc_set_err(why, why_size, "truncated: segment %d ends at byte %llu, the file "
                             "has %lld", i, (unsigned long long)(ph.p_offset + ph.p_filesz),
                             (long long)st.st_size);
            }
        }
    }
    close(fd);
    return rc;
}

/* dl_iterate_phdr: is `addr` inside an executable PT_LOAD segment of a loaded object? */
typedef struct ExecQuery {
    uintptr_t addr;
    int found;                   /* -1 in no segment, 0 not executable, 1 executable */
} ExecQuery;

static int exec_visit(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size;
    ExecQuery *q = data;
    for (int i = 0; i < info->dlpi_phnum; i++) {
        const ElfW(Phdr) *ph = &info->dlpi_phdr[i];
        uintptr_t lo = (uintptr_t)info->dlpi_addr + ph->p_vaddr;
        if (ph->p_type == PT_LOAD && q->addr >= lo && q->addr < lo + ph->p_memsz) {
            q->found = (ph->p_flags & PF_X) ? 1 : 0;
            return 1;
        }
    }
    return 0;
}

/* 0 when sym lies in code (an executable segment of the plugin or of a
 * library it depends on); -1 with why. */
static int symbol_is_code(void *sym, char *why, size_t why_size)
{
    ExecQuery q = {(uintptr_t)sym, -1};
    dl_iterate_phdr(exec_visit, &q);
    if (q.found == 1)
        return 0;
    Dl_info di;
    const ElfW(Sym) *es = NULL;
    if (dladdr1(sym, &di, (void **)&es, RTLD_DL_SYMENT) && es &&
        ELF64_ST_TYPE(es->st_info) == STT_OBJECT)
        levc_set_err(why, why_size, "lev_controller_plugin is a variable, not a function");
    else
        levc_set_err(why, why_size, "lev_controller_plugin does not lie in code");
    return -1;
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
    /* a file path, never a name for the linker's search path (LD_LIBRARY_PATH,
     * the system's folders): the scene's folder is already in front of a
     * name written in the scene, the current folder of a --set one */
    int w = snprintf(p->library, sizeof p->library, "%s%s", strchr(lib, '/') ? "" : "./", lib);
    if (w < 0 || (size_t)w >= sizeof p->library) {
        levc_set_err(err, err_size, "%s: input.library: path too long", m->source);
        plugin_destroy(p);
        return -1;
    }
    char why[256] = "";
    if (levc_plugin_check_file(p->library, why, sizeof why) != 0) {
        levc_set_err(err, err_size, "%s: input.library: cannot load %s: %s (a plugin is a file "
                     "path, relative to the scene's folder)", m->source, p->library, why);
        plugin_destroy(p);
        return -1;
    }
    /* RTLD_LOCAL: two plugins may both define step(), create(), ... */
    p->handle = dlopen(p->library, RTLD_NOW | RTLD_LOCAL);
    if (!p->handle) {
        const char *dw = dlerror();
        levc_set_err(err, err_size, "%s: input.library: cannot load %s: %s", m->source,
                     p->library, dw ? dw : "unknown reason");
        plugin_destroy(p);
        return -1;
    }
    lib = p->library;
    dlerror();
    /* POSIX: a function pointer read through an object pointer's bytes */
    const LevCtrlPlugin *(*entry)(void);
    void *sym = dlsym(p->handle, "lev_controller_plugin");
    const char *dw = dlerror();
    if (!sym || dw) {
        levc_set_err(err, err_size, "%s: input.library: %s does not export lev_controller_plugin: %s",
                     m->source, lib, dw ? dw : "the symbol is NULL");
        plugin_destroy(p);
        return -1;
    }
    if (symbol_is_code(sym, why, sizeof why) != 0) {
        levc_set_err(err, err_size, "%s: input.library: %s: %s (export "
                     "const LevCtrlPlugin *lev_controller_plugin(void))", m->source, lib, why);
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
    const int abi = p->api->abi;
    if (abi < 1 || abi > LEV_CONTROLLER_ABI) {
        levc_set_err(err, err_size, "%s: input.library: %s: plugin ABI %d, this levitator speaks "
                     "ABI 1 to %d (rebuild it against levitator/controller.h)", m->source, lib,
                     abi, LEV_CONTROLLER_ABI);
        p->api = NULL;
        plugin_destroy(p);
        return -1;
    }
    /* an ABI 1 plugin's struct ends after destroy: create2 is not read */
    void *(*create2)(const LevCtrlFacts *, const char *, char *, size_t) =
        abi >= 2 ? p->api->create2 : NULL;
    if ((!p->api->create && !create2) || !p->api->step) {
        levc_set_err(err, err_size, "%s: input.library: %s: the plugin has no %s function",
                     m->source, lib, p->api->step ? "create" : "step");
        p->api = NULL;
        plugin_destroy(p);
        return -1;
    }
    char perr[512] = "";
    const char *params = m->input.params ? m->input.params : "";
    if (create2) {
        LevCtrlFacts facts;
        levc_facts(m, T, &facts);
        p->self = create2(&facts, params, perr, sizeof perr);
    } else {
        p->self = p->api->create(T, params, perr, sizeof perr);
    }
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
