/* Backend choice for gl_context.h. */
#include "render/gl/gl_context.h"

#include <stdio.h>
#include <string.h>

/* Every backend's context struct begins with its ops pointer (a pointer to
 * a struct, converted, points to its first member). */
static const LevGlOps *ops_of(const LevGlContext *c)
{
    return *(const LevGlOps *const *)(const void *)c;
}

LevGlContext *levgl_create(const char *backend, int width, int height, char *err, size_t err_size)
{
    if (!backend || !strcmp(backend, "auto")) {
        char e1[256];
        LevGlContext *c = levgl_osmesa_create(width, height, e1, sizeof e1);
        if (c)
            return c;
        char e2[256];
        c = levgl_egl_create(width, height, e2, sizeof e2);
        if (!c)
            snprintf(err, err_size, "%s; %s", e1, e2);
        return c;
    }
    if (!strcmp(backend, "osmesa"))
        return levgl_osmesa_create(width, height, err, err_size);
    if (!strcmp(backend, "egl"))
        return levgl_egl_create(width, height, err, err_size);
    snprintf(err, err_size, "gl: backend '%s' is not osmesa, egl or auto", backend);
    return NULL;
}

int levgl_make_current(LevGlContext *c)
{
    return ops_of(c)->make_current(c);
}

void levgl_destroy(LevGlContext *c)
{
    if (c)
        ops_of(c)->destroy(c);
}

const char *levgl_backend(const LevGlContext *c)
{
    return ops_of(c)->name;
}
