/* Modules of our own opened with dlopen at first use (docs/design.md, Layers
 * and interfaces): the rendering and plotting layer lives in
 * levitator-render.so so that a command which draws nothing never maps
 * OSMesa/EGL/LLVM, libav* or PLplot; the FMU packer (zip, XML) in
 * levitator-pack.so, so that no other command maps libzip or libxml2 (ICU). This finds the file and opens it; the
 * caller resolves its one entry symbol. */
#ifndef LEV_UTIL_MODULE_H
#define LEV_UTIL_MODULE_H

#include <stddef.h>

/* Open module `name` (a file name, no folder) from the first folder of the
 * search list that holds it: the folder of the shared library holding this
 * code and its levitator/ subfolder (when the caller is liblevitator.so), the
 * folder of the running program, PROGRAM_DIR/../lib/levitator, then
 * `compiled_dir` (the install tree's PREFIX/lib/levitator, or the build
 * folder). RTLD_NOW | RTLD_LOCAL: nothing of the module leaks into the global
 * scope. Returns the handle, or NULL with err naming every path tried and why
 * each failed. */
void *lev_module_open(const char *name, const char *compiled_dir, char *err, size_t err_size);

/* lev_module_open for another module: err begins "cannot load WHAT NAME
 * (WHY_NEEDED); tried:" (lev_module_open is this with the rendering
 * module's words). */
void *lev_module_open_for(const char *name, const char *what, const char *why_needed,
                          const char *compiled_dir, char *err, size_t err_size);

/* The module's entry symbol `sym` in handle h, or NULL with err filled. */
void *lev_module_symbol(void *h, const char *path_hint, const char *sym, char *err,
                        size_t err_size);

/* Keep every loaded shared object whose file name ends in `suffix` mapped
 * until exit (dlopen RTLD_NOLOAD | RTLD_NODELETE). Mesa's EGL unloads its DRI
 * driver (and libdrm_*, libsensors, libelf with it) at eglTerminate, while
 * blocks it allocated stay referenced only from its data: LeakSanitizer then
 * reports them as leaks from an unknown module (docs/design.md, Platform
 * facts). Returns how many objects it pinned. */
int lev_module_pin(const char *suffix);

#endif
