/* OSMesa backend of gl_context.h: a core-profile 3.3 request gives GL 4.5
 * core on Mesa 22 (llvmpipe).  Link only -lOSMesa (PLATFORM.md: with -lGL
 * first, every GL call silently does nothing). */
#include "gl_context.h"

#include <GL/osmesa.h>
#include <stdio.h>
#include <stdlib.h>

struct LevGlContext {
    OSMesaContext ctx;
    int width, height;      /* px */
    unsigned char *buffer;  /* width * height * 4, the default framebuffer */
};

LevGlContext *levgl_create(int width, int height, char *err, size_t err_size)
{
    if (width <= 0 || height <= 0) {
        snprintf(err, err_size, "gl: bad size %dx%d", width, height);
        return NULL;
    }
    LevGlContext *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, err_size, "gl: out of memory");
        return NULL;
    }
    const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA,
        OSMESA_DEPTH_BITS, 24,
        OSMESA_STENCIL_BITS, 0,
        OSMESA_ACCUM_BITS, 0,
        OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3,
        OSMESA_CONTEXT_MINOR_VERSION, 3,
        0
    };
    c->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!c->ctx) {
        snprintf(err, err_size, "gl: OSMesaCreateContextAttribs (core 3.3) failed");
        free(c);
        return NULL;
    }
    c->width = width;
    c->height = height;
    c->buffer = malloc((size_t)width * (size_t)height * 4);
    if (!c->buffer || levgl_make_current(c) != 0) {
        snprintf(err, err_size, "gl: cannot make the OSMesa context current");
        levgl_destroy(c);
        return NULL;
    }
    return c;
}

int levgl_make_current(LevGlContext *c)
{
    if (!OSMesaMakeCurrent(c->ctx, c->buffer, GL_UNSIGNED_BYTE, c->width, c->height))
        return -1;
    OSMesaPixelStore(OSMESA_Y_UP, 0);   /* row 0 = top, like images */
    return 0;
}

void levgl_destroy(LevGlContext *c)
{
    if (!c)
        return;
    if (c->ctx)
        OSMesaDestroyContext(c->ctx);
    free(c->buffer);
    free(c);
}

const char *levgl_backend(void)
{
    return "osmesa";
}
