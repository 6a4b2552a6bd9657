/* OSMesa backend of gl_context.h: a core-profile 3.3 request gives GL 4.5
 * core on Mesa 22 (llvmpipe).  Link only -lOSMesa (docs/design.md, "Platform facts": with -lGL
 * first, every GL call silently does nothing). */
#include "render/gl/gl_context.h"

#include <GL/osmesa.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct OsmContext {
    const LevGlOps *ops;    /* first: see gl_context.c */
    OSMesaContext ctx;
    int width, height;      /* px */
    unsigned char *buffer;  /* width * height * 4, the default framebuffer */
} OsmContext;

static int osm_make_current(LevGlContext *gc);
static void osm_destroy(LevGlContext *gc);
static const LevGlOps OSM_OPS = {"osmesa", osm_make_current, osm_destroy};

LevGlContext *levgl_osmesa_create(int width, int height, char *err, size_t err_size)
{
    if (width <= 0 || height <= 0) {
        snprintf(err, err_size, "gl: bad size %dx%d", width, height);
        return NULL;
    }
    OsmContext *c = calloc(1, sizeof *c);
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
        snprintf(err, err_size, "gl: osmesa: OSMesaCreateContextAttribs (core 3.3) failed");
        free(c);
        return NULL;
    }
    c->ops = &OSM_OPS;
    c->width = width;
    c->height = height;
    c->buffer = malloc((size_t)width * (size_t)height * 4);
    if (!c->buffer || osm_make_current((LevGlContext *)c) != 0) {
        snprintf(err, err_size, "gl: osmesa: cannot make the context current");
        osm_destroy((LevGlContext *)c);
        return NULL;
    }
    return (LevGlContext *)c;
}

static int osm_make_current(LevGlContext *gc)
{
    OsmContext *c = (OsmContext *)gc;
    if (!OSMesaMakeCurrent(c->ctx, c->buffer, GL_UNSIGNED_BYTE, c->width, c->height))
        return -1;
    OSMesaPixelStore(OSMESA_Y_UP, 0);   /* row 0 = top, like images */
    return 0;
}

static void osm_destroy(LevGlContext *gc)
{
    OsmContext *c = (OsmContext *)gc;
    if (!c)
        return;
    if (c->ctx)
        OSMesaDestroyContext(c->ctx);
    free(c->buffer);
    free(c);
}
