/* The renderer's meshes (built once, uploaded as VAOs) and its shader programs
 * (the GLSL of shaders/, embedded at build time: render_shaders.h). */
#include "render/render_internal.h"
#include "render/render_shaders.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


typedef struct MeshBuild {
    float *v;       /* x y z nx ny nz */
    unsigned *i;
    int nv, ni, cap_v, cap_i;
} MeshBuild;

static int mb_vertex(MeshBuild *b, double x, double y, double z, double nx, double ny, double nz)
{
    if (b->nv == b->cap_v) {
        b->cap_v = b->cap_v ? 2 * b->cap_v : 256;
        b->v = realloc(b->v, (size_t)b->cap_v * 6 * sizeof *b->v);
    }
    float *p = b->v + (size_t)b->nv * 6;
    p[0] = (float)x; p[1] = (float)y; p[2] = (float)z;
    p[3] = (float)nx; p[4] = (float)ny; p[5] = (float)nz;
    return b->nv++;
}

static void mb_tri(MeshBuild *b, int a, int c, int d)
{
    if (b->ni + 3 > b->cap_i) {
        b->cap_i = b->cap_i ? 2 * b->cap_i : 768;
        b->i = realloc(b->i, (size_t)b->cap_i * sizeof *b->i);
    }
    b->i[b->ni++] = (unsigned)a;
    b->i[b->ni++] = (unsigned)c;
    b->i[b->ni++] = (unsigned)d;
}

static Mesh mb_upload(MeshBuild *b)
{
    Mesh m;
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)b->nv * 6 * sizeof(float)), b->v, GL_STATIC_DRAW);
    glGenBuffers(1, &m.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)((size_t)b->ni * sizeof(unsigned)), b->i, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)(3 * sizeof(float)));
    glBindVertexArray(0);
    m.n_index = b->ni;
    free(b->v);
    free(b->i);
    memset(b, 0, sizeof *b);
    return m;
}

/* Cylinder of radius 1 from y = 0 to y = 1; side triangles wound CCW seen
 * from outside (the glass pass culls by winding); caps if `caps`. */
Mesh levr_mesh_cylinder(int seg, int caps)
{
    MeshBuild b = {0};
    for (int s = 0; s <= seg; s++) {
        double a = 2 * M_PI * s / seg, c = cos(a), sn = sin(a);
        mb_vertex(&b, c, 0, sn, c, 0, sn);
        mb_vertex(&b, c, 1, sn, c, 0, sn);
    }
    for (int s = 0; s < seg; s++) {
        int a0 = 2 * s, a1 = 2 * (s + 1);
        mb_tri(&b, a0, a0 + 1, a1);
        mb_tri(&b, a1, a0 + 1, a1 + 1);
    }
    if (caps) {
        for (int top = 0; top < 2; top++) {
            double ny = top ? 1 : -1;
            int centre = mb_vertex(&b, 0, top, 0, 0, ny, 0);
            int first = b.nv;
            for (int s = 0; s <= seg; s++) {
                double a = 2 * M_PI * s / seg;
                mb_vertex(&b, cos(a), top, sin(a), 0, ny, 0);
            }
            for (int s = 0; s < seg; s++)
                mb_tri(&b, centre, first + s + 1, first + s);
        }
    }
    return mb_upload(&b);
}

Mesh levr_mesh_box(void)
{
    MeshBuild b = {0};
    for (int axis = 0; axis < 3; axis++)
        for (int sign = -1; sign <= 1; sign += 2) {
            int u = (axis + 1) % 3, v = (axis + 2) % 3, base = b.nv;
            for (int k = 0; k < 4; k++) {
                double p[3], n[3] = {0, 0, 0};
                p[axis] = 0.5 * sign;
                p[u] = (k == 1 || k == 2) ? 0.5 : -0.5;
                p[v] = (k >= 2) ? 0.5 : -0.5;
                n[axis] = sign;
                mb_vertex(&b, p[0], p[1], p[2], n[0], n[1], n[2]);
            }
            mb_tri(&b, base, base + 1, base + 2);
            mb_tri(&b, base, base + 2, base + 3);
        }
    return mb_upload(&b);
}

Mesh levr_mesh_sphere(int seg, int rings)
{
    MeshBuild b = {0};
    for (int r = 0; r <= rings; r++) {
        double th = M_PI * r / rings;
        for (int s = 0; s <= seg; s++) {
            double ph = 2 * M_PI * s / seg;
            double x = sin(th) * cos(ph), y = cos(th), z = sin(th) * sin(ph);
            mb_vertex(&b, x, y, z, x, y, z);
        }
    }
    for (int r = 0; r < rings; r++)
        for (int s = 0; s < seg; s++) {
            int a = r * (seg + 1) + s, c = a + seg + 1;
            mb_tri(&b, a, a + 1, c);
            mb_tri(&b, a + 1, c + 1, c);
        }
    return mb_upload(&b);
}

/* Disk of radius 1 in the plane y = 0, normal +y. */
Mesh levr_mesh_disk(int seg)
{
    MeshBuild b = {0};
    int centre = mb_vertex(&b, 0, 0, 0, 0, 1, 0);
    for (int s = 0; s <= seg; s++) {
        double a = 2 * M_PI * s / seg;
        mb_vertex(&b, cos(a), 0, sin(a), 0, 1, 0);
    }
    for (int s = 0; s < seg; s++)
        mb_tri(&b, centre, 2 + s, 1 + s);
    return mb_upload(&b);
}

void levr_mesh_free(Mesh *m)
{
    if (m->vao) {
        glDeleteVertexArrays(1, &m->vao);
        glDeleteBuffers(1, &m->vbo);
        glDeleteBuffers(1, &m->ibo);
    }
    memset(m, 0, sizeof *m);
}

/* ---- shaders ----------------------------------------------------------------- */

static const char *shader_source(const char *name)
{
    for (const LevrShaderSource *s = levr_shader_sources; s->name; s++)
        if (!strcmp(s->name, name))
            return s->source;
    return NULL;
}

/* Compile shaders/name; define (may be NULL) goes right after the #version line. */
static GLuint compile(GLenum type, const char *name, const char *define, char *err, size_t err_size)
{
    const char *src = shader_source(name);
    if (!src) {
        snprintf(err, err_size, "render: shader %s is not embedded", name);
        return 0;
    }
    const char *nl = strchr(src, '\n');
    const char *parts[3];
    GLint lens[3];
    int n = 0;
    if (define && nl) {
        parts[0] = src;
        lens[0] = (GLint)(nl + 1 - src);
        parts[1] = define;
        lens[1] = (GLint)strlen(define);
        parts[2] = nl + 1;
        lens[2] = (GLint)strlen(nl + 1);
        n = 3;
    } else {
        parts[0] = src;
        lens[0] = (GLint)strlen(src);
        n = 1;
    }
    GLuint s = glCreateShader(type);
    glShaderSource(s, n, parts, lens);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        snprintf(err, err_size, "render: shaders/%s: %s", name, log);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

GLuint levr_program(const char *vs_name, const char *fs_name, const char *fs_define,
                      char *err, size_t err_size)
{
    GLuint vs = compile(GL_VERTEX_SHADER, vs_name, NULL, err, err_size);
    if (!vs)
        return 0;
    GLuint fs = compile(GL_FRAGMENT_SHADER, fs_name, fs_define, err, err_size);
    if (!fs) {
        glDeleteShader(vs);
        return 0;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        snprintf(err, err_size, "render: linking %s + %s: %s", vs_name, fs_name, log);
        glDeleteProgram(p);
        return 0;
    }
    return p;
}
