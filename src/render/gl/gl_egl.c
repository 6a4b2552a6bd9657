/* EGL backend of gl_context.h: Mesa's surfaceless platform
 * (eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)), a GL 3.3 core
 * context without a config or surface (EGL_KHR_no_config_context,
 * EGL_KHR_surfaceless_context): the renderer draws into FBOs.  On Mesa 22
 * with no GPU: GL 4.5 core on llvmpipe.  The gl* calls go through libOSMesa's
 * exports, which dispatch through Mesa's shared libglapi to whichever Mesa
 * context is current, EGL's included (without OSMesa, link libOpenGL). */
#include "render/gl/gl_context.h"
#include "util/util_module.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct EglContext {
    const LevGlOps *ops;    /* first: see gl_context.c */
    EGLDisplay dpy;
    EGLContext ctx;
} EglContext;

static int egl_make_current(LevGlContext *gc);
static void egl_destroy(LevGlContext *gc);
static const LevGlOps EGL_OPS = {"egl", egl_make_current, egl_destroy};

static int has_ext(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = list; p && (p = strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == 0))
            return 1;
    return 0;
}

LevGlContext *levgl_egl_create(int width, int height, char *err, size_t err_size)
{
    (void)width;
    (void)height;   /* no default framebuffer: FBOs only */
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_ext(client, "EGL_MESA_platform_surfaceless") || !has_ext(client, "EGL_EXT_platform_base")) {
        snprintf(err, err_size, "gl: egl: EGL_MESA_platform_surfaceless is not available (libegl-mesa0)");
        return NULL;
    }
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) {
        snprintf(err, err_size, "gl: egl: no eglGetPlatformDisplayEXT");
        return NULL;
    }
    EglContext *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, err_size, "gl: out of memory");
        return NULL;
    }
    c->ops = &EGL_OPS;
    c->dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major = 0, minor = 0;
    if (c->dpy == EGL_NO_DISPLAY || !eglInitialize(c->dpy, &major, &minor)) {
        snprintf(err, err_size, "gl: egl: eglInitialize (surfaceless) failed: 0x%04x", (unsigned)eglGetError());
        free(c);
        return NULL;
    }
    lev_module_pin("_dri.so");   /* the DRI driver stays mapped after eglTerminate */
    const char *ext = eglQueryString(c->dpy, EGL_EXTENSIONS);
    if (!has_ext(ext, "EGL_KHR_no_config_context") || !has_ext(ext, "EGL_KHR_surfaceless_context") ||
        !eglBindAPI(EGL_OPENGL_API)) {
        snprintf(err, err_size, "gl: egl: no desktop GL without a config or surface on this display");
        eglTerminate(c->dpy);
        free(c);
        return NULL;
    }
    const EGLint attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION, 3,
        EGL_CONTEXT_MINOR_VERSION, 3,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        EGL_NONE
    };
    c->ctx = eglCreateContext(c->dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (c->ctx == EGL_NO_CONTEXT) {
        snprintf(err, err_size, "gl: egl: eglCreateContext (GL 3.3 core) failed: 0x%04x", (unsigned)eglGetError());
        eglTerminate(c->dpy);
        free(c);
        return NULL;
    }
    if (egl_make_current((LevGlContext *)c) != 0) {
        snprintf(err, err_size, "gl: egl: eglMakeCurrent failed: 0x%04x", (unsigned)eglGetError());
        egl_destroy((LevGlContext *)c);
        return NULL;
    }
    return (LevGlContext *)c;
}

static int egl_make_current(LevGlContext *gc)
{
    EglContext *c = (EglContext *)gc;
    return eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx) ? 0 : -1;
}

static void egl_destroy(LevGlContext *gc)
{
    EglContext *c = (EglContext *)gc;
    if (!c)
        return;
    eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (c->ctx != EGL_NO_CONTEXT)
        eglDestroyContext(c->dpy, c->ctx);
    eglTerminate(c->dpy);
    free(c);
}
