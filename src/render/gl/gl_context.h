/* levitator — the one interface to an off-screen GL context.  Prefix: levgl_
 *
 * A context gives GL 3.3+ core (Mesa llvmpipe: 4.5 core) and the renderer
 * draws into its own FBOs, so it only needs a current context.  Backends:
 *   osmesa  gl_osmesa.c: OSMesa (Mesa < 25.1 ships it)
 *   egl     gl_egl.c: EGL on Mesa's surfaceless platform
 *           (EGL_MESA_platform_surfaceless, no surface: FBOs only); llvmpipe
 *           with no GPU, the GPU's driver when there is one
 *   auto    osmesa, else egl
 * The gl* entry points come from libOSMesa, whose shared glapi dispatch
 * (libglapi) also serves Mesa's EGL contexts: one build runs both.
 */
#ifndef LEV_GL_CONTEXT_H
#define LEV_GL_CONTEXT_H

#include <stddef.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

typedef struct LevGlContext LevGlContext;

/* Create a context of backend "osmesa", "egl" or "auto" (NULL = "auto")
 * and make it current.  NULL with err filled on failure. */
LevGlContext *levgl_create(const char *backend, int width, int height, char *err, size_t err_size);
/* Make the context current on the calling thread; 0 or -1. */
int levgl_make_current(LevGlContext *c);
void levgl_destroy(LevGlContext *c);
/* Backend name of a context: "osmesa" or "egl". */
const char *levgl_backend(const LevGlContext *c);

/* The backends (gl_osmesa.c, gl_egl.c); each context starts with its ops. */
typedef struct LevGlOps {
    const char *name;
    int (*make_current)(LevGlContext *c);
    void (*destroy)(LevGlContext *c);
} LevGlOps;

LevGlContext *levgl_osmesa_create(int width, int height, char *err, size_t err_size);
LevGlContext *levgl_egl_create(int width, int height, char *err, size_t err_size);

#endif
