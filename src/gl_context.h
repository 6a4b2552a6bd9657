/* levitator — the one interface to an off-screen GL context.  Prefix: levgl_
 *
 * A context gives GL 3.3+ core (OSMesa: 4.5 core, llvmpipe) and owns its
 * default framebuffer of width x height RGBA8.  The renderer draws into its
 * own FBOs and only needs a current context: another backend (EGL surfaceless,
 * a GPU) is one more file implementing these three functions.
 */
#ifndef LEV_GL_CONTEXT_H
#define LEV_GL_CONTEXT_H

#include <stddef.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

typedef struct LevGlContext LevGlContext;

/* Create a context (and make it current).  NULL with err filled on failure. */
LevGlContext *levgl_create(int width, int height, char *err, size_t err_size);
/* Make the context current on the calling thread; 0 or -1. */
int levgl_make_current(LevGlContext *c);
void levgl_destroy(LevGlContext *c);
/* Backend name and GL renderer string, for logs ("osmesa", "llvmpipe ..."). */
const char *levgl_backend(void);

#endif
