/* The renderer: a LevrFrame -> RGBA8 pixels with GL 3.3 core.
 *
 * CONVENTIONS
 *   - World frame of model.h: metres, y up, tube axis along y through
 *     x = z = 0, grille at y = 0, top cap at y = tube_length.
 *   - Matrices are GL's column-major float[16]: m[col * 4 + row].
 *   - Cameras and projections are computed in double (levr_project uses the
 *     same numbers as the draw) and handed to GL as float.
 *   - Quaternions in the frame are ODE's (w, x, y, z).
 *   - Viewports in GL pixels (origin bottom-left); the 2-D overlay and the
 *     output image use top-left origin.
 *
 * A frame: background gradient, then for each view of the layout the rig
 * (opaque parts, sphere, height scale; then the glass tube back faces and
 * front faces, blended), then the 2-D overlay (scale labels, HUD text, strip
 * chart).  Rendered into a 4x MSAA FBO, resolved by a blit, read back after
 * glFinish and flipped to top-row-first.
 */
#include "levitator/render.h"

#include "render/gl/gl_context.h"
#include "render/render_shaders.h"
#include "render/render_text.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- rig dimensions (m), fixed by the picture, not by the physics ---------- */
#define RIG_WALL       0.002    /* tube wall thickness */
#define RIG_FLOOR_Y   -0.130    /* floor under the base */
#define RIG_BASE_H     0.020    /* base plate thickness */
#define RIG_FLANGE_H   0.014    /* flange under the grille */
#define RIG_FAN_Y     -0.034    /* blade centre height */
#define RIG_SCALE_GAP  0.008    /* scale spine distance from the tube's outer wall */

#define UI_MAX_VERTS   60000    /* 2-D overlay vertices per layer per frame */
#define UI_FLOATS      8        /* x, y, u, v, r, g, b, a */

typedef struct Mesh {
    GLuint vao, vbo, ibo;
    GLsizei n_index;
} Mesh;

typedef struct Camera {
    double eye[3], target[3];
    double fovy;               /* rad */
    double vp[4];              /* viewport x, y, w, h: GL px, origin bottom-left */
    double view_proj[16];      /* column-major */
    double px_per_m;           /* px per metre at the target distance */
    int closeup;               /* 1: close-up (minor ticks, mm labels) */
} Camera;

typedef struct Layout {
    int n_views;
    Camera cam[2];
    /* tube_only[k]: no end of the tube is in view k, whose static layer is
     * then the glass of an endless tube seen by canon[k], the same camera
     * at target height 0: the picture of an endless vertical tube does not
     * change when the camera moves along it, so one layer serves all heights */
    int tube_only[2];
    Camera canon[2];
    int view_id[2];            /* LEVR_VIEW_* of each camera */
    double hud[4];             /* x, y (top-left), w, h: image px; hud[0] is the right edge */
    double chart[4];           /* x, y (top-left), w, h: image px; w = 0: none */
    int hud_font;              /* font of the HUD rows: 1 large, 0 small */
    double column_x;           /* px, left edge of the 2-D column (split), 0: none */
    double scene_w;            /* px, width of the 3-D part (resolved from MSAA) */
} Layout;

#define N_MODES 7              /* MODE_* below: one program each */
#define N_SPHERE_LOD 3
#define N_TUBE_LOD 2

/* What the static layer of a view depends on (compared bytewise). */
typedef struct ViewKey {
    double view_proj[16], vp[4], eye[3], px_per_m;
    double tube_length, tube_radius;
    int closeup, tube_layer, valid;
} ViewKey;

/* What the resolved picture of a view depends on: its camera and the
 * moving parts (compared bytewise; a view whose key did not change since it
 * was last drawn is not drawn again). */
typedef struct FrameKey {
    ViewKey view;
    double sphere_pos[3], sphere_quat[4], sphere_radius, fan_angle, setpoint;
    unsigned contacts;
    int tube_only;
} FrameKey;

struct LevrRenderer {
    LevGlContext *gl;
    int w, h, msaa;
    /* scene: the 3-D views, msaa samples, colour + depth/stencil; cache: the
     * static layer of each view (same format); out: single-sample colour,
     * the resolved views plus the 2-D overlay */
    GLuint fbo_scene, rb_scene_color, rb_scene_ds;
    GLuint fbo_cache, rb_cache_color, rb_cache_ds;
    GLuint fbo, rb_color;
    GLuint fbo_out, rb_out;    /* fbo + the 2-D overlay: what levr_pixels returns */
    ViewKey cached[2];         /* static layers held by fbo_cache */
    FrameKey drawn[2];         /* views held (resolved) by fbo */
    double dirty[2][4];        /* GL px rect of each view's moving parts when last drawn */
    GLuint prog_mesh[N_MODES], prog_ui;
    struct {
        GLint model, normal, viewproj, color, eye, light, sphere, shininess, specular;
    } um[N_MODES];
    int cur_mode;              /* program in use, -1: other */
    struct {
        GLint screen, atlas, textured;
    } uu;
    Mesh cyl, box, disk;
    Mesh sphere[N_SPHERE_LOD], tube[N_TUBE_LOD];
    GLuint ui_vao, ui_vbo;
    float *ui[3];              /* layers: 0 solid, 1 small font, 2 large font */
    int n_ui[3];               /* vertices */
    LevrFont font[2];          /* 0 small, 1 large */
    uint8_t *pixels;           /* w * h * 4, top row first */
    uint8_t *readback;         /* w * h * 4, bottom row first */
    LevrFrame fq;           /* the frame being drawn, quantized (quantize_frame) */
    char err[256];
    int timing;                /* LEVR_TIMING set: per-pass times on stderr */
    double tm_acc[5], tm_t0;
    long tm_n;
};

/* ---- small matrix helpers (column-major) ------------------------------------ */

static void m4_identity(double *m)
{
    memset(m, 0, 16 * sizeof *m);
    m[0] = m[5] = m[10] = m[15] = 1;
}

static void m4_mul(double *out, const double *a, const double *b)
{
    double r[16];
    for (int c = 0; c < 4; c++)
        for (int i = 0; i < 4; i++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + i] * b[c * 4 + k];
            r[c * 4 + i] = s;
        }
    memcpy(out, r, sizeof r);
}

static void m4_translate(double *m, double x, double y, double z)
{
    m4_identity(m);
    m[12] = x;
    m[13] = y;
    m[14] = z;
}

static void m4_scale(double *m, double x, double y, double z)
{
    m4_identity(m);
    m[0] = x;
    m[5] = y;
    m[10] = z;
}

/* Rotation by angle a (rad) about axis 0 = x, 1 = y, 2 = z. */
static void m4_rot(double *m, int axis, double a)
{
    m4_identity(m);
    double c = cos(a), s = sin(a);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    m[i * 4 + i] = c;
    m[i * 4 + j] = s;
    m[j * 4 + i] = -s;
    m[j * 4 + j] = c;
}

/* Unit quaternion (w, x, y, z) -> rotation. */
static void m4_quat(double *m, const double *q)
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double n = sqrt(w * w + x * x + y * y + z * z);
    if (!(n > 0)) {
        m4_identity(m);
        return;
    }
    w /= n; x /= n; y /= n; z /= n;
    m4_identity(m);
    m[0] = 1 - 2 * (y * y + z * z);
    m[1] = 2 * (x * y + w * z);
    m[2] = 2 * (x * z - w * y);
    m[4] = 2 * (x * y - w * z);
    m[5] = 1 - 2 * (x * x + z * z);
    m[6] = 2 * (y * z + w * x);
    m[8] = 2 * (x * z + w * y);
    m[9] = 2 * (y * z - w * x);
    m[10] = 1 - 2 * (x * x + y * y);
}

static void m4_lookat(double *m, const double *eye, const double *target)
{
    double f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
    double fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int k = 0; k < 3; k++)
        f[k] /= fl;
    double up[3] = {0, 1, 0};
    double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    double sl = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int k = 0; k < 3; k++)
        s[k] /= sl;
    double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
    m4_identity(m);
    for (int k = 0; k < 3; k++) {
        m[k * 4 + 0] = s[k];
        m[k * 4 + 1] = u[k];
        m[k * 4 + 2] = -f[k];
    }
    m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    m[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
}

static void m4_perspective(double *m, double fovy, double aspect, double znear, double zfar)
{
    double t = 1.0 / tan(fovy / 2);
    memset(m, 0, 16 * sizeof *m);
    m[0] = t / aspect;
    m[5] = t;
    m[10] = (zfar + znear) / (znear - zfar);
    m[11] = -1;
    m[14] = 2 * zfar * znear / (znear - zfar);
}

static void to_float(float *out, const double *in, int n)
{
    for (int k = 0; k < n; k++)
        out[k] = (float)in[k];
}

/* ---- meshes ------------------------------------------------------------------ */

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
static Mesh mesh_cylinder(int seg, int caps)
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

static Mesh mesh_box(void)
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

static Mesh mesh_sphere(int seg, int rings)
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
static Mesh mesh_disk(int seg)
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

static void mesh_free(Mesh *m)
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

static GLuint program(const char *vs_name, const char *fs_name, const char *fs_define,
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

/* ---- create / destroy -------------------------------------------------------- */

/* FBO with an RGBA8 colour and (ds != NULL) a depth24/stencil8 renderbuffer. */
static int make_fbo(GLuint *fbo, GLuint *color, GLuint *ds, int w, int h, int samples)
{
    glGenFramebuffers(1, fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
    glGenRenderbuffers(1, color);
    glBindRenderbuffer(GL_RENDERBUFFER, *color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
    if (ds) {
        glGenRenderbuffers(1, ds);
        glBindRenderbuffer(GL_RENDERBUFFER, *ds);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, *ds);
    }
    return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE ? 0 : -1;
}

LevrRenderer *levr_create(const LevRenderSpec *spec, char *err, size_t err_size)
{
    return levr_create_gl(spec, NULL, err, err_size);
}

const char *levr_gl_backend(const LevrRenderer *r)
{
    return levgl_backend(r->gl);
}

LevrRenderer *levr_create_gl(const LevRenderSpec *spec, const char *gl, char *err, size_t err_size)
{
    if (lev_render_spec_check(spec, false, false, err, err_size) != 0)
        return NULL;
    LevrRenderer *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, err_size, "render: out of memory");
        return NULL;
    }
    r->w = spec->width;
    r->h = spec->height;
    r->msaa = spec->msaa > 1 ? spec->msaa : 0;
    r->cur_mode = -1;
    r->timing = getenv("LEVR_TIMING") != NULL;
    r->gl = levgl_create(gl, 16, 16, err, err_size);   /* we draw into our own FBOs */
    if (!r->gl) {
        free(r);
        return NULL;
    }
    size_t npx = (size_t)r->w * (size_t)r->h * 4;
    r->pixels = calloc(npx, 1);
    r->readback = calloc(npx, 1);
    for (int k = 0; k < 3; k++)
        r->ui[k] = malloc((size_t)UI_MAX_VERTS * UI_FLOATS * sizeof(float));
    if (!r->pixels || !r->readback || !r->ui[0] || !r->ui[1] || !r->ui[2]) {
        snprintf(err, err_size, "render: out of memory");
        levr_destroy(r);
        return NULL;
    }
    if (make_fbo(&r->fbo, &r->rb_color, NULL, r->w, r->h, 0) != 0 ||
        make_fbo(&r->fbo_out, &r->rb_out, NULL, r->w, r->h, 0) != 0 ||
        make_fbo(&r->fbo_scene, &r->rb_scene_color, &r->rb_scene_ds, r->w, r->h, r->msaa) != 0 ||
        make_fbo(&r->fbo_cache, &r->rb_cache_color, &r->rb_cache_ds, r->w, r->h, r->msaa) != 0) {
        snprintf(err, err_size, "render: framebuffer %dx%d with %d samples is incomplete",
                 r->w, r->h, r->msaa);
        levr_destroy(r);
        return NULL;
    }
    for (int k = 0; k < N_MODES; k++) {
        char def[32];
        snprintf(def, sizeof def, "#define MODE %d\n", k);
        r->prog_mesh[k] = program("mesh.vert", "mesh.frag", def, err, err_size);
        if (!r->prog_mesh[k]) {
            levr_destroy(r);
            return NULL;
        }
#define UM(f, n) r->um[k].f = glGetUniformLocation(r->prog_mesh[k], n)
        UM(model, "u_model"); UM(normal, "u_normal"); UM(viewproj, "u_viewproj");
        UM(color, "u_color"); UM(eye, "u_eye"); UM(light, "u_light");
        UM(sphere, "u_sphere"); UM(shininess, "u_shininess"); UM(specular, "u_specular");
#undef UM
    }
    r->prog_ui = program("ui.vert", "ui.frag", NULL, err, err_size);
    if (!r->prog_ui) {
        levr_destroy(r);
        return NULL;
    }
    r->uu.screen = glGetUniformLocation(r->prog_ui, "u_screen");
    r->uu.atlas = glGetUniformLocation(r->prog_ui, "u_atlas");
    r->uu.textured = glGetUniformLocation(r->prog_ui, "u_textured");

    int small = r->h / 40 > 8 ? r->h / 40 : 8;
    int large = r->h / 27 > 9 ? r->h / 27 : 9;
    if (levr_font_load(&r->font[0], LEVR_FONT_PATH, small, err, err_size) != 0 ||
        levr_font_load(&r->font[1], LEVR_FONT_PATH, large, err, err_size) != 0) {
        levr_destroy(r);
        return NULL;
    }
    r->cyl = mesh_cylinder(48, 1);
    r->box = mesh_box();
    r->disk = mesh_disk(96);
    /* levels of detail: llvmpipe pays per triangle, so a sphere a few px
     * across gets a coarse mesh (see pick_lod) */
    r->sphere[0] = mesh_sphere(12, 6);
    r->sphere[1] = mesh_sphere(20, 10);
    r->sphere[2] = mesh_sphere(36, 18);
    r->tube[0] = mesh_cylinder(24, 0);
    r->tube[1] = mesh_cylinder(72, 0);

    glGenVertexArrays(1, &r->ui_vao);
    glBindVertexArray(r->ui_vao);
    glGenBuffers(1, &r->ui_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->ui_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)UI_MAX_VERTS * UI_FLOATS * sizeof(float)), NULL, GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, UI_FLOATS * sizeof(float), (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, UI_FLOATS * sizeof(float), (void *)(2 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, UI_FLOATS * sizeof(float), (void *)(4 * sizeof(float)));
    glBindVertexArray(0);
    if (glGetError() != GL_NO_ERROR) {
        snprintf(err, err_size, "render: GL error while creating the renderer");
        levr_destroy(r);
        return NULL;
    }
    return r;
}

void levr_destroy(LevrRenderer *r)
{
    if (!r)
        return;
    if (r->gl) {
        levgl_make_current(r->gl);
        mesh_free(&r->cyl);
        mesh_free(&r->box);
        mesh_free(&r->disk);
        for (int k = 0; k < N_SPHERE_LOD; k++)
            mesh_free(&r->sphere[k]);
        for (int k = 0; k < N_TUBE_LOD; k++)
            mesh_free(&r->tube[k]);
        levr_font_free(&r->font[0]);
        levr_font_free(&r->font[1]);
        if (r->ui_vao) {
            glDeleteVertexArrays(1, &r->ui_vao);
            glDeleteBuffers(1, &r->ui_vbo);
        }
        for (int k = 0; k < N_MODES; k++)
            if (r->prog_mesh[k])
                glDeleteProgram(r->prog_mesh[k]);
        if (r->prog_ui)
            glDeleteProgram(r->prog_ui);
        GLuint fbos[4] = {r->fbo, r->fbo_scene, r->fbo_cache, r->fbo_out};
        GLuint rbs[6] = {r->rb_color, r->rb_scene_color, r->rb_scene_ds, r->rb_cache_color,
                         r->rb_cache_ds, r->rb_out};
        glDeleteFramebuffers(4, fbos);
        glDeleteRenderbuffers(6, rbs);
        levgl_destroy(r->gl);
    }
    for (int k = 0; k < 3; k++)
        free(r->ui[k]);
    free(r->pixels);
    free(r->readback);
    free(r);
}

const uint8_t *levr_pixels(const LevrRenderer *r, int *w, int *h)
{
    if (w)
        *w = r->w;
    if (h)
        *h = r->h;
    return r->pixels;
}

const char *levr_last_error(const LevrRenderer *r)
{
    return r->err;
}

/* ---- layout and cameras ------------------------------------------------------ */

/* Camera looking at `target` from azimuth az and elevation el (rad) at the
 * distance that shows `height` m vertically (and `width` m horizontally). */
static void camera_frame(Camera *c, const double *target, double height, double width,
                         double az, double el, double fovy)
{
    double aspect = c->vp[2] / c->vp[3];
    double half = tan(fovy / 2);
    double d = height / 2 / half;
    double dw = width / 2 / (half * aspect);
    if (dw > d)
        d = dw;
    c->fovy = fovy;
    for (int k = 0; k < 3; k++)
        c->target[k] = target[k];
    c->eye[0] = target[0] + d * sin(az) * cos(el);
    c->eye[1] = target[1] + d * sin(el);
    c->eye[2] = target[2] + d * cos(az) * cos(el);
    double view[16], proj[16];
    m4_lookat(view, c->eye, c->target);
    m4_perspective(proj, fovy, aspect, d * 0.05, d * 20);
    m4_mul(c->view_proj, proj, view);
    c->px_per_m = c->vp[3] / (2 * d * half);
}

static void cam_whole(Camera *c, const LevrFrame *f, double x, double y, double w, double h)
{
    c->vp[0] = x; c->vp[1] = y; c->vp[2] = w; c->vp[3] = h;
    c->closeup = 0;
    double top = f->tube_length + 0.012, bottom = RIG_FLOOR_Y;
    double target[3] = {-0.02, 0.5 * (top + bottom), 0};
    camera_frame(c, target, (top - bottom) * 1.10, 0.34, 0.30, 0.10, 24 * M_PI / 180);
}

/* The close-up follows the sphere: view_h m shown vertically at least (more
 * when `width` m across needs it), target tx m right of the axis. */
static void cam_closeup(Camera *c, const LevrFrame *f, double x, double y, double w, double h,
                        double view_h, double width, double tx, Camera *canon, int *tube_only)
{
    c->vp[0] = x; c->vp[1] = y; c->vp[2] = w; c->vp[3] = h;
    c->closeup = 1;
    double aspect = w / h, shown = view_h;
    if (width / aspect > shown)
        shown = width / aspect;
    double sy = f->sphere_pos[1], ty = sy;
    double lo = RIG_FAN_Y - 0.01 + shown / 2, hi = f->tube_length + 0.03 - shown / 2;
    /* At the ends the camera stops (showing the fan and grille, or the cap).
     * It leaves them over a short stretch of the sphere's travel, s1..s2,
     * catching up to follow it 1:1 from where no end is in sight (s2: the
     * tube_only test below), since views of an end are the costly ones. */
    double s2 = 0.6 * shown + 0.026, s1 = lo + 0.2 * shown;
    double t2 = f->tube_length - 0.6 * shown - 0.026, t1 = hi - 0.2 * shown;
    if (s2 > s1 + 0.01 && s2 > lo && sy < s2)
        ty = sy <= s1 ? lo : lo + (sy - s1) * (s2 - lo) / (s2 - s1);
    if (t2 < t1 - 0.01 && t2 < hi && sy > t2)
        ty = sy >= t1 ? hi : t2 + (sy - t2) * (hi - t2) / (t1 - t2);
    if (ty < lo)
        ty = lo;
    if (ty > hi)
        ty = hi;
    double target[3] = {tx, ty, 0};
    camera_frame(c, target, view_h, width, 0.30, 0.12, 30 * M_PI / 180);
    if (canon) {
        /* rows seen, with a margin for perspective (the near and far sides of
         * the tube) and the elevation.  Checked: the steepest ray (elevation
         * + fovy / 2 below the horizontal) first meets the flange (y = 0) at
         * ty < 0.16 m, the topmost ray the cap at ty > L - 0.14 m; this
         * switches at ty ~ 0.19 m and L - 0.19 m.  Nothing else of the rig
         * is seen from there (the close-up has no floor). */
        double lo_vis = ty - 0.6 * shown - 0.02, hi_vis = ty + 0.6 * shown + 0.02;
        *tube_only = lo_vis > 0.005 && hi_vis < f->tube_length - 0.005;
        *canon = *c;
        double t0[3] = {tx, 0, 0};
        camera_frame(canon, t0, view_h, width, 0.30, 0.12, 30 * M_PI / 180);
    }
}

/* Height (px) of the HUD box: rows of the large font and the contact pills. */
static double hud_width(const LevrRenderer *r, int font)
{
    const LevrFont *big = &r->font[font];
    return levr_font_width(big, "setpoint") + big->px * 0.6 + levr_font_width(big, "000.000 s") + 16;
}

static double hud_height(const LevrRenderer *r, const LevrFrame *f, int font)
{
    const LevrFont *big = &r->font[font], *sm = &r->font[0];
    double line = big->ascent + big->descent + 3;
    int rows = 4 + (isfinite(f->setpoint) ? 1 : 0);
    return rows * line + sm->ascent + sm->descent + 14;
}

static void make_layout(const LevrRenderer *r, const LevrFrame *f, Layout *L)
{
    memset(L, 0, sizeof *L);
    double W = r->w, H = r->h;
    double pad = floor(H * 0.02);
    L->scene_w = W;
    /* HUD anchored at the top-right corner (hud[0] is its right edge) */
    L->hud[0] = W - pad;
    L->hud[1] = pad;
    L->hud_font = 1;
    if (!strcmp(f->camera, "track") || !strcmp(f->camera, "wide")) {
        L->n_views = 1;
        if (f->camera[0] == 't') {
            L->view_id[0] = LEVR_VIEW_CLOSEUP;
            /* the tube left of centre: the scale on its left, the HUD on the right */
            cam_closeup(&L->cam[0], f, 0, 0, W, H, 0.20, 0.16, 0.035, &L->canon[0], &L->tube_only[0]);
        } else {
            L->view_id[0] = LEVR_VIEW_WHOLE;
            cam_whole(&L->cam[0], f, 0, 0, W, H);
        }
        L->chart[2] = floor(W * 0.40);
        L->chart[3] = floor(H * 0.26);
        L->chart[0] = W - L->chart[2] - pad;
        L->chart[1] = H - L->chart[3] - pad;
    } else {
        /* split: the whole rig | the close-up, full height | HUD over the chart.
         * Nothing 2-D covers the 3-D views but the scale labels. */
        double x0 = floor(W * 0.30), x1 = floor(W * 0.66);
        L->n_views = 2;
        L->view_id[0] = LEVR_VIEW_WHOLE;
        L->view_id[1] = LEVR_VIEW_CLOSEUP;
        cam_whole(&L->cam[0], f, 0, 0, x0, H);
        cam_closeup(&L->cam[1], f, x0, 0, x1 - x0, H, 0.20, 0.125, -0.022, &L->canon[1], &L->tube_only[1]);
        L->column_x = x1;
        L->scene_w = x1;
        L->hud[2] = W - x1 - 2 * pad;
        L->hud_font = hud_width(r, 1) <= L->hud[2] ? 1 : 0;   /* the small font when narrow */
        L->hud[3] = hud_height(r, f, L->hud_font);
        L->chart[0] = x1 + pad;
        L->chart[1] = L->hud[1] + L->hud[3] + pad;
        L->chart[2] = W - x1 - 2 * pad;
        L->chart[3] = H - pad - L->chart[1];
    }
}

/* The moving parts on fixed grids far below a pixel (sphere 1 um, its
 * rotation 1e-6, fan blades 0.1 degree modulo the 72 degree blade
 * symmetry), so that a scene at rest draws the very same picture frame
 * after frame and the views need not be drawn again (FrameKey). */
static double quantize(double x, double step)
{
    return round(x / step) * step;
}

static void quantize_frame(const LevrFrame *in, LevrFrame *out)
{
    memcpy(out, in, sizeof *out);
    for (int k = 0; k < 3; k++)
        out->sphere_pos[k] = quantize(in->sphere_pos[k], 1e-6);
    for (int k = 0; k < 4; k++)
        out->sphere_quat[k] = quantize(in->sphere_quat[k], 1e-6);
    double sector = 2 * M_PI / 5, a = fmod(in->fan_angle, sector);
    if (!isfinite(a))
        a = 0;
    if (a < 0)
        a += sector;
    out->fan_angle = fmod(quantize(a, sector / 720), sector);
}

/* World -> image px through a camera (0, or -1 behind the camera). */
static int project(const Camera *c, const double *p, double *px, double *py)
{
    const double *m = c->view_proj;
    double cx = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
    double cy = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
    double cw = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
    if (!(cw > 1e-9))
        return -1;
    double gx = c->vp[0] + (cx / cw + 1) * 0.5 * c->vp[2];
    double gy = c->vp[1] + (cy / cw + 1) * 0.5 * c->vp[3];
    *px = gx;
    *py = gy;   /* GL px, bottom-up: the caller flips */
    return 0;
}

int levr_project(const LevrRenderer *r, const LevrFrame *f, int view,
                 const double xyz[3], double *px, double *py)
{
    static _Thread_local LevrFrame q;
    quantize_frame(f, &q);
    Layout L;
    make_layout(r, &q, &L);
    for (int k = 0; k < L.n_views; k++) {
        if (L.view_id[k] != view)
            continue;
        double gx, gy;
        if (project(&L.cam[k], xyz, &gx, &gy) != 0)
            return -1;
        *px = gx;
        *py = r->h - gy;
        return 0;
    }
    return -1;
}

/* ---- 3-D drawing -------------------------------------------------------------- */

enum { MODE_LIT = 0, MODE_GLASS, MODE_GRILLE, MODE_FLOOR, MODE_UNLIT, MODE_SPHERE, MODE_BLOB };

typedef struct Rgba {
    float r, g, b, a;
} Rgba;

typedef struct Material {
    int mode;
    float rgba[4];
    float shininess, specular;
} Material;

static const Material MAT_BASE   = {MODE_LIT, {0.17f, 0.19f, 0.23f, 1}, 30, 0.15f};
static const Material MAT_ANOD   = {MODE_LIT, {0.16f, 0.30f, 0.58f, 1}, 60, 0.45f};
static const Material MAT_MOTOR  = {MODE_LIT, {0.08f, 0.08f, 0.09f, 1}, 40, 0.35f};
static const Material MAT_STRUT  = {MODE_LIT, {0.35f, 0.38f, 0.45f, 1}, 50, 0.30f};
static const Material MAT_BLADE  = {MODE_LIT, {0.88f, 0.34f, 0.10f, 1}, 30, 0.25f};
static const Material MAT_GRILLE = {MODE_GRILLE, {0.26f, 0.27f, 0.29f, 1}, 20, 0.08f};
static const Material MAT_SPHERE = {MODE_SPHERE, {0.97f, 0.97f, 0.96f, 1}, 20, 0.10f};
static const Material MAT_FLOOR  = {MODE_FLOOR, {0.33f, 0.34f, 0.37f, 1}, 10, 0.05f};
static const Material MAT_TICK   = {MODE_UNLIT, {1.00f, 0.80f, 0.38f, 1}, 1, 0};
static const Material MAT_SETPT  = {MODE_UNLIT, {0.30f, 0.95f, 0.45f, 1}, 1, 0};
static const Material MAT_GLASS  = {MODE_GLASS, {0.70f, 0.85f, 1.00f, 0.07f}, 1, 0};
static const Material MAT_HILITE = {MODE_UNLIT, {1.00f, 0.30f, 0.20f, 0.55f}, 1, 0};

static void draw_mesh(LevrRenderer *r, const Mesh *m, const double *model, const Material *mat)
{
    float mf[16], nf[9];
    to_float(mf, model, 16);
    /* normal matrix = inverse transpose of the upper 3x3: columns divided by
     * their squared length (valid for rotation x axis-aligned scale). */
    for (int c = 0; c < 3; c++) {
        double l2 = model[c * 4] * model[c * 4] + model[c * 4 + 1] * model[c * 4 + 1] +
                    model[c * 4 + 2] * model[c * 4 + 2];
        for (int i = 0; i < 3; i++)
            nf[c * 3 + i] = (float)(model[c * 4 + i] / (l2 > 0 ? l2 : 1));
    }
    int k = mat->mode;
    if (r->cur_mode != k) {
        glUseProgram(r->prog_mesh[k]);
        r->cur_mode = k;
    }
    glUniformMatrix4fv(r->um[k].model, 1, GL_FALSE, mf);
    glUniformMatrix3fv(r->um[k].normal, 1, GL_FALSE, nf);
    glUniform4fv(r->um[k].color, 1, mat->rgba);
    glUniform1f(r->um[k].shininess, mat->shininess);
    glUniform1f(r->um[k].specular, mat->specular);
    glBindVertexArray(m->vao);
    glDrawElements(GL_TRIANGLES, m->n_index, GL_UNSIGNED_INT, (void *)0);
}

/* model = T(x, y, z) * S(sx, sy, sz) */
static void draw_ts(LevrRenderer *r, const Mesh *m, const Material *mat,
                    double x, double y, double z, double sx, double sy, double sz)
{
    double t[16], s[16];
    m4_translate(t, x, y, z);
    m4_scale(s, sx, sy, sz);
    m4_mul(t, t, s);
    draw_mesh(r, m, t, mat);
}

/* Coarser meshes where they are small on screen (radius in px at the target). */
static const Mesh *sphere_lod(const LevrRenderer *r, const Camera *c, double radius)
{
    double px = radius * c->px_per_m;
    return &r->sphere[px < 8 ? 0 : px < 20 ? 1 : 2];
}

static const Mesh *tube_lod(const LevrRenderer *r, const Camera *c, double radius)
{
    return &r->tube[radius * c->px_per_m < 16 ? 0 : 1];
}

/* The view's camera and light into every mesh program; occluder: the
 * sphere casts its soft shadow and occlusion (NULL: nothing does). */
static void view_uniforms(LevrRenderer *r, const Camera *c, const LevrFrame *occluder)
{
    float vp[16];
    to_float(vp, c->view_proj, 16);
    /* key light: high, in front and to the right of the rig */
    double l[3] = {0.35, 1.0, 0.45};
    double ln = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    for (int k = 0; k < N_MODES; k++) {
        glUseProgram(r->prog_mesh[k]);
        glUniformMatrix4fv(r->um[k].viewproj, 1, GL_FALSE, vp);
        glUniform3f(r->um[k].eye, (float)c->eye[0], (float)c->eye[1], (float)c->eye[2]);
        glUniform3f(r->um[k].light, (float)(l[0] / ln), (float)(l[1] / ln), (float)(l[2] / ln));
        if (occluder)
            glUniform4f(r->um[k].sphere, (float)occluder->sphere_pos[0], (float)occluder->sphere_pos[1],
                        (float)occluder->sphere_pos[2], (float)occluder->sphere_radius);
        else
            glUniform4f(r->um[k].sphere, 0, 0, 0, -1);
    }
    r->cur_mode = -1;
}

/* Height scale: spine and ticks beside the tube, on the camera's left (the
 * close-up draws only the ticks in view). */
static void draw_scale(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double L = f->tube_length, ro = f->tube_radius + RIG_WALL;
    double px = 1.0 / c->px_per_m;               /* m per px at the target */
    double th = 1.6 * px > 0.0008 ? 1.6 * px : 0.0008;
    double sx = -(ro + RIG_SCALE_GAP);
    double shown = c->vp[3] * px, lo = c->target[1] - shown, hi = c->target[1] + shown;
    draw_ts(r, &r->box, &MAT_TICK, sx, L / 2, 0, th, L, th);
    int n_minor = (int)floor(L / 0.01 + 1e-9);
    for (int k = 0; k <= n_minor; k++) {
        int major = k % 10 == 0, half = k % 5 == 0;
        if (!major && !c->closeup)
            continue;
        if (c->closeup && (0.01 * k < lo || 0.01 * k > hi))
            continue;
        double len = major ? 0.012 : half ? 0.008 : 0.004;
        if (!c->closeup)
            len = 0.014 * (px * 80 > 1 ? px * 80 : 1);
        draw_ts(r, &r->box, &MAT_TICK, sx - len / 2, 0.01 * k, 0, len, major ? th * 1.3 : th * 0.8, th);
    }
}

/* The glass of an endless tube (1 m above and below the target) for a
 * canonical close-up camera (Layout.canon). */
static void draw_tube_layer(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double ro = f->tube_radius + RIG_WALL;
    const Mesh *tube = tube_lod(r, c, ro);
    view_uniforms(r, c, NULL);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);
    draw_ts(r, tube, &MAT_GLASS, 0, c->target[1] - 1, 0, ro, 2, ro);
    glCullFace(GL_BACK);
    draw_ts(r, tube, &MAT_GLASS, 0, c->target[1] - 1, 0, ro, 2, ro);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
}

/* The static layer of a view: everything that depends only on the camera
 * and the tube (ViewKey), drawn in this order: opaque rig, height scale,
 * glass back faces, glass front faces (blended, no depth writes).  The
 * sphere's shadow does not fall on it. */
static void draw_static(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double L = f->tube_length, ri = f->tube_radius, ro = ri + RIG_WALL;
    double base_top = RIG_FLOOR_Y + RIG_BASE_H;
    double flange_bot = -RIG_FLANGE_H;
    view_uniforms(r, c, NULL);
    /* the floor only in the whole rig: a close-up low in the tube would see
     * it far behind the rig, and higher up (tube layer) not */
    if (!c->closeup)
        draw_ts(r, &r->disk, &MAT_FLOOR, 0, RIG_FLOOR_Y, 0, 1.0, 1, 1.0);
    draw_ts(r, &r->box, &MAT_BASE, 0, RIG_FLOOR_Y + RIG_BASE_H / 2, 0, 0.20, RIG_BASE_H, 0.15);
    /* motor and shaft */
    draw_ts(r, &r->cyl, &MAT_MOTOR, 0, base_top, 0, 0.017, 0.050, 0.017);
    draw_ts(r, &r->cyl, &MAT_STRUT, 0, base_top + 0.050, 0, 0.0025, 0.030, 0.0025);
    /* three struts from the base to the flange */
    for (int k = 0; k < 3; k++) {
        double a = M_PI / 2 + 2 * M_PI * k / 3;
        draw_ts(r, &r->cyl, &MAT_STRUT, (ro + 0.012) * cos(a), base_top, (ro + 0.012) * sin(a),
                0.003, flange_bot - base_top, 0.003);
    }
    /* flange ring around the tube bottom (grille sits on it) and top cap */
    draw_ts(r, &r->cyl, &MAT_ANOD, 0, flange_bot, 0, ro + 0.016, RIG_FLANGE_H, ro + 0.016);
    draw_ts(r, &r->cyl, &MAT_ANOD, 0, L, 0, ro + 0.006, 0.012, ro + 0.006);
    /* fan hub (the blades turn: dynamic) */
    draw_ts(r, &r->cyl, &MAT_MOTOR, 0, RIG_FAN_Y - 0.006, 0, 0.007, 0.012, 0.007);
    /* grille (woven mesh, holes discarded in the shader) */
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1, -1);
    draw_ts(r, &r->disk, &MAT_GRILLE, 0, 0.0004, 0, ri + 0.001, 1, ri + 0.001);
    glDisable(GL_POLYGON_OFFSET_FILL);

    draw_scale(r, c, f);

    /* glass: back faces, then front faces */
    const Mesh *tube = tube_lod(r, c, ro);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);
    draw_ts(r, tube, &MAT_GLASS, 0, 0, 0, ro, L, ro);
    glCullFace(GL_BACK);
    draw_ts(r, tube, &MAT_GLASS, 0, 0, 0, ro, L, ro);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
}

/* The moving parts over the static layer.  The opaque ones (fan blades,
 * setpoint marker, sphere) mark the stencil, and the glass front faces are
 * blended again where it is set, so what lies inside the tube is seen
 * through the glass exactly once.  The sphere's shadow on the grille is a
 * translucent blob over the static layer (its glass included): no stencil. */
static void draw_dynamic(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double L = f->tube_length, ri = f->tube_radius, ro = ri + RIG_WALL;
    view_uniforms(r, c, f);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    /* fan: five pitched blades at the simulated angle */
    for (int k = 0; k < 5; k++) {
        double a = f->fan_angle + 2 * M_PI * k / 5;
        double m[16], t[16];
        m4_translate(m, 0, RIG_FAN_Y, 0);
        m4_rot(t, 1, -a);   /* about +y; positive omega turns counter-clockwise from above */
        m4_mul(m, m, t);
        m4_translate(t, 0.0155, 0, 0);
        m4_mul(m, m, t);
        m4_rot(t, 0, 35 * M_PI / 180);
        m4_mul(m, m, t);
        m4_scale(t, 0.019, 0.0016, 0.011);
        m4_mul(m, m, t);
        draw_mesh(r, &r->box, m, &MAT_BLADE);
    }
    /* the sphere's shadow on the grille: a soft blob where the key light
     * projects the centre onto y = 0, spreading and fading with the height
     * (h = 0: a contact shadow under the sphere; gone above 8 cm) */
    double h = f->sphere_pos[1] - f->sphere_radius;
    if (h < 0.08) {
        double l[3] = {0.35, 1.0, 0.45}, k = f->sphere_pos[1] / l[1];
        double bx = f->sphere_pos[0] - k * l[0], bz = f->sphere_pos[2] - k * l[2];
        double br = f->sphere_radius * (0.8 + 12 * (h > 0 ? h : 0));
        Material blob = {MODE_BLOB, {0, 0, 0, (float)(0.6 * (1 - h / 0.08))}, 1, (float)(ri + 0.001)};
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(-2, -2);
        glDepthMask(GL_FALSE);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        draw_ts(r, &r->disk, &blob, bx, 0.0006, bz, br, 1, br);
        glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
        glDepthMask(GL_TRUE);
        glDisable(GL_POLYGON_OFFSET_FILL);
    }
    if (isfinite(f->setpoint)) {   /* setpoint marker on the scale */
        double px = 1.0 / c->px_per_m;
        double th = 1.6 * px > 0.0008 ? 1.6 * px : 0.0008;
        double sx = -(ro + RIG_SCALE_GAP);
        double len = c->closeup ? 0.016 : 0.02 * (px * 80 > 1 ? px * 80 : 1);
        draw_ts(r, &r->box, &MAT_SETPT, sx + len / 2, f->setpoint + f->sphere_radius, 0,
                len, th * 2.5, th * 2);
    }
    {   /* the sphere */
        double m[16], t[16];
        m4_translate(m, f->sphere_pos[0], f->sphere_pos[1], f->sphere_pos[2]);
        m4_quat(t, f->sphere_quat);
        m4_mul(m, m, t);
        m4_scale(t, f->sphere_radius, f->sphere_radius, f->sphere_radius);
        m4_mul(m, m, t);
        glEnable(GL_CULL_FACE);   /* closed mesh, wound CCW seen from outside */
        glCullFace(GL_BACK);
        draw_mesh(r, sphere_lod(r, c, f->sphere_radius), m, &MAT_SPHERE);
        glDisable(GL_CULL_FACE);
    }
    /* the glass in front of what was just drawn: bands of the tube around
     * the sphere, the marker and the grille (the stencil limits it to them) */
    glStencilFunc(GL_EQUAL, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    const Mesh *tube = tube_lod(r, c, ro);
    /* a ray from the camera (looking down) meets the front wall up to
     * 2 ri tan(elevation) ~ 8 mm above the point behind it */
    double sy = f->sphere_pos[1], sr = f->sphere_radius;
    draw_ts(r, tube, &MAT_GLASS, 0, sy - sr - 0.002, 0, ro, 2 * sr + 0.012, ro);
    if (isfinite(f->setpoint))
        draw_ts(r, tube, &MAT_GLASS, 0, f->setpoint + f->sphere_radius - 0.006, 0, ro, 0.016, ro);

    glDisable(GL_CULL_FACE);
    glDisable(GL_STENCIL_TEST);
    /* contacts: a red glow band on the tube where the sphere touches it */
    if (f->contacts & LEV_CONTACT_WALL)
        draw_ts(r, tube_lod(r, c, ro), &MAT_HILITE, 0, f->sphere_pos[1] - 0.006, 0,
                ro + 0.0005, 0.012, ro + 0.0005);
    if (f->contacts & LEV_CONTACT_CAP)
        draw_ts(r, &r->disk, &MAT_HILITE, 0, L - 0.001, 0, ri, 1, ri);
    if (f->contacts & LEV_CONTACT_GRILLE)
        draw_ts(r, &r->disk, &MAT_HILITE, 0, 0.0012, 0, ri, 1, ri);
    glDepthMask(GL_TRUE);
}

static void view_scissor(const Camera *c)
{
    glViewport((GLint)c->vp[0], (GLint)c->vp[1], (GLsizei)c->vp[2], (GLsizei)c->vp[3]);
    glEnable(GL_SCISSOR_TEST);
    glScissor((GLint)c->vp[0], (GLint)c->vp[1], (GLsizei)c->vp[2], (GLsizei)c->vp[3]);
}

static void view_key(ViewKey *k, const Camera *c, const LevrFrame *f)
{
    memset(k, 0, sizeof *k);
    memcpy(k->view_proj, c->view_proj, sizeof k->view_proj);
    memcpy(k->vp, c->vp, sizeof k->vp);
    memcpy(k->eye, c->eye, sizeof k->eye);
    k->px_per_m = c->px_per_m;
    k->tube_length = f->tube_length;
    k->tube_radius = f->tube_radius;
    k->closeup = c->closeup;
    k->valid = 1;
}

static int rects_overlap(const double *a, const double *b)
{
    return a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}

static void ui_gradient(LevrRenderer *r, double x, double y, double w, double h, Rgba top, Rgba bottom);
static void ui_flush(LevrRenderer *r);

/* Make sure fbo_cache holds the static layer of camera c (slot k), drawing
 * it when the camera or the tube changed. */
static void ensure_static(LevrRenderer *r, int slot, const Camera *c, const LevrFrame *f,
                          int tube_layer)
{
    ViewKey key;
    view_key(&key, c, f);
    key.tube_layer = tube_layer;
    if (!memcmp(&key, &r->cached[slot], sizeof key))
        return;
    for (int k = 0; k < 2; k++)   /* layers this one paints over are gone */
        if (r->cached[k].valid && rects_overlap(r->cached[k].vp, c->vp))
            r->cached[k].valid = 0;
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_cache);
    view_scissor(c);
    glDepthMask(GL_TRUE);
    glStencilMask(0xff);
    glClearStencil(0);
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    /* background: a soft studio gradient */
    Rgba top = {0.20f, 0.23f, 0.28f, 1}, bottom = {0.06f, 0.07f, 0.09f, 1};
    glViewport(0, 0, r->w, r->h);
    ui_gradient(r, c->vp[0], r->h - (c->vp[1] + c->vp[3]), c->vp[2], c->vp[3], top, bottom);
    ui_flush(r);
    view_scissor(c);
    glEnable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    if (tube_layer)
        draw_tube_layer(r, c, f);
    else
        draw_static(r, c, f);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
    r->cached[slot] = key;
}

static void blit_rect(GLuint from, GLuint to, const double *vp, GLbitfield what)
{
    GLint x0 = (GLint)vp[0], y0 = (GLint)vp[1], x1 = x0 + (GLint)vp[2], y1 = y0 + (GLint)vp[3];
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, what, GL_NEAREST);
}

static void frame_key(FrameKey *k, const Camera *c, const LevrFrame *f, int tube_only)
{
    memset(k, 0, sizeof *k);
    view_key(&k->view, c, f);
    memcpy(k->sphere_pos, f->sphere_pos, sizeof k->sphere_pos);
    memcpy(k->sphere_quat, f->sphere_quat, sizeof k->sphere_quat);
    k->sphere_radius = f->sphere_radius;
    k->fan_angle = f->fan_angle;
    k->setpoint = f->setpoint;
    k->contacts = f->contacts;
    k->tube_only = tube_only;
}

/* Grow the GL px rect box (x0, y0, x1, y1) by the projection of the world
 * AABB lo..hi; -1 when a corner is behind the camera. */
static int bbox_add(const Camera *c, const double *lo, const double *hi, double *box)
{
    for (int k = 0; k < 8; k++) {
        double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]}, gx, gy;
        if (project(c, p, &gx, &gy) != 0)
            return -1;
        box[0] = fmin(box[0], gx);
        box[1] = fmin(box[1], gy);
        box[2] = fmax(box[2], gx);
        box[3] = fmax(box[3], gy);
    }
    return 0;
}

/* The screen rect (GL px x, y, w, h within the viewport; w = 0: none) that
 * draw_dynamic can touch: boxes around every moving part, 2 px margin. */
static void dynamic_rect(const Camera *c, const LevrFrame *f, double *rect)
{
    double L = f->tube_length, ri = f->tube_radius, ro = ri + RIG_WALL, sr = f->sphere_radius + 0.001;
    const double *p = f->sphere_pos;
    double box[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    int bad = 0;
    {   /* the sphere (its glass band is drawn only on its pixels) */
        double lo[3] = {p[0] - sr, p[1] - sr, p[2] - sr}, hi[3] = {p[0] + sr, p[1] + sr, p[2] + sr};
        bad |= bbox_add(c, lo, hi, box);
    }
    {   /* fan blades */
        double lo[3] = {-0.03, RIG_FAN_Y - 0.007, -0.03}, hi[3] = {0.03, RIG_FAN_Y + 0.007, 0.03};
        bad |= bbox_add(c, lo, hi, box);
    }
    double g = ri + 0.002;
    if (p[1] - f->sphere_radius < 0.08 || (f->contacts & LEV_CONTACT_GRILLE)) {   /* shadow blob, glow */
        double lo[3] = {-g, 0, -g}, hi[3] = {g, 0.002, g};
        bad |= bbox_add(c, lo, hi, box);
    }
    if (f->contacts & LEV_CONTACT_CAP) {
        double lo[3] = {-g, L - 0.002, -g}, hi[3] = {g, L, g};
        bad |= bbox_add(c, lo, hi, box);
    }
    if (f->contacts & LEV_CONTACT_WALL) {
        double o = ro + 0.001, lo[3] = {-o, p[1] - 0.007, -o}, hi[3] = {o, p[1] + 0.007, o};
        bad |= bbox_add(c, lo, hi, box);
    }
    if (isfinite(f->setpoint)) {   /* the marker (see draw_dynamic), generously */
        double px = 1.0 / c->px_per_m, th = 1.6 * px > 0.0008 ? 1.6 * px : 0.0008;
        double len = c->closeup ? 0.016 : 0.02 * (px * 80 > 1 ? px * 80 : 1);
        double sx = -(ro + RIG_SCALE_GAP), y = f->setpoint + f->sphere_radius;
        double lo[3] = {sx - 0.001, y - 2 * th - 0.001, -th - 0.001};
        double hi[3] = {sx + len + 0.001, y + 2 * th + 0.001, th + 0.001};
        bad |= bbox_add(c, lo, hi, box);
    }
    double x0 = c->vp[0], y0 = c->vp[1], x1 = x0 + c->vp[2], y1 = y0 + c->vp[3];
    if (!bad) {
        x0 = fmax(x0, floor(box[0]) - 2);
        y0 = fmax(y0, floor(box[1]) - 2);
        x1 = fmin(x1, ceil(box[2]) + 2);
        y1 = fmin(y1, ceil(box[3]) + 2);
    }
    rect[0] = x0;
    rect[1] = y0;
    rect[2] = x1 > x0 ? x1 - x0 : 0;
    rect[3] = y1 > y0 ? y1 - y0 : 0;
}

/* One view: static layer from the cache, moving parts, resolved into fbo,
 * all within rect (GL px; the whole viewport when the camera moved).
 * canon: the canonical camera when only the tube is in view (Layout). */
static void draw_view(LevrRenderer *r, int slot, const Camera *c, const Camera *canon,
                      const LevrFrame *f, const double *rect)
{
    ensure_static(r, slot, canon ? canon : c, f, canon != NULL);
    if (rect[2] <= 0 || rect[3] <= 0)
        return;
    blit_rect(r->fbo_cache, r->fbo_scene, rect,
              GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_scene);
    view_scissor(c);
    glScissor((GLint)rect[0], (GLint)rect[1], (GLsizei)rect[2], (GLsizei)rect[3]);
    glEnable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    if (canon) {   /* the scale moves with the camera: not in the tube layer */
        view_uniforms(r, c, NULL);
        draw_scale(r, c, f);
    }
    draw_dynamic(r, c, f);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
    blit_rect(r->fbo_scene, r->fbo, rect, GL_COLOR_BUFFER_BIT);
}

/* ---- 2-D overlay --------------------------------------------------------------- */


static const Rgba C_TEXT  = {0.93f, 0.94f, 0.96f, 1};
static const Rgba C_DIM   = {0.62f, 0.66f, 0.72f, 1};
static const Rgba C_TICK  = {1.00f, 0.80f, 0.38f, 1};
static const Rgba C_Y     = {0.30f, 0.80f, 1.00f, 1};
static const Rgba C_V     = {1.00f, 0.56f, 0.22f, 1};
static const Rgba C_SETPT = {0.30f, 0.95f, 0.45f, 1};
static const Rgba C_PANEL = {0.04f, 0.05f, 0.07f, 0.72f};
static const Rgba C_GRID  = {1, 1, 1, 0.10f};
static const Rgba C_WARN  = {1.00f, 0.30f, 0.20f, 1};

static void ui_vert(LevrRenderer *r, int layer, double x, double y, double u, double v, Rgba c)
{
    if (r->n_ui[layer] >= UI_MAX_VERTS)
        return;
    float *p = r->ui[layer] + (size_t)r->n_ui[layer]++ * UI_FLOATS;
    p[0] = (float)x; p[1] = (float)y; p[2] = (float)u; p[3] = (float)v;
    p[4] = c.r; p[5] = c.g; p[6] = c.b; p[7] = c.a;
}

static void ui_quad(LevrRenderer *r, int layer, const double *xy, const double *uv, const Rgba *c)
{
    if (r->n_ui[layer] + 6 > UI_MAX_VERTS)
        return;
    static const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int k = 0; k < 6; k++) {
        int i = order[k];
        ui_vert(r, layer, xy[2 * i], xy[2 * i + 1], uv ? uv[2 * i] : 0, uv ? uv[2 * i + 1] : 0, c[i]);
    }
}

static void ui_rect(LevrRenderer *r, double x, double y, double w, double h, Rgba c)
{
    double xy[8] = {x, y, x + w, y, x + w, y + h, x, y + h};
    Rgba cs[4] = {c, c, c, c};
    ui_quad(r, 0, xy, NULL, cs);
}

static void ui_gradient(LevrRenderer *r, double x, double y, double w, double h, Rgba top, Rgba bottom)
{
    double xy[8] = {x, y, x + w, y, x + w, y + h, x, y + h};
    Rgba cs[4] = {top, top, bottom, bottom};
    ui_quad(r, 0, xy, NULL, cs);
}

/* A line of `width` px with analytic antialiasing (ui.frag): the quad is one
 * px wider on each side than the line and carries the distance across it. */
static void ui_line(LevrRenderer *r, double x0, double y0, double x1, double y1, double width, Rgba c)
{
    double dx = x1 - x0, dy = y1 - y0, l = sqrt(dx * dx + dy * dy);
    if (!(l > 1e-9))
        return;
    double hw = width / 2, e = hw + 1;
    double nx = -dy / l * e, ny = dx / l * e;
    /* extend by half a width so consecutive segments join */
    double ex = dx / l * hw, ey = dy / l * hw;
    double xy[8] = {x0 - ex + nx, y0 - ey + ny, x1 + ex + nx, y1 + ey + ny,
                    x1 + ex - nx, y1 + ey - ny, x0 - ex - nx, y0 - ey - ny};
    double uv[8] = {hw + 0.5, e, hw + 0.5, e, hw + 0.5, -e, hw + 0.5, -e};
    Rgba cs[4] = {c, c, c, c};
    ui_quad(r, 0, xy, uv, cs);
}

static void ui_frame(LevrRenderer *r, double x, double y, double w, double h, double t, Rgba c)
{
    ui_rect(r, x, y, w, t, c);
    ui_rect(r, x, y + h - t, w, t, c);
    ui_rect(r, x, y + t, t, h - 2 * t, c);
    ui_rect(r, x + w - t, y + t, t, h - 2 * t, c);
}

/* Text with its baseline at y; align 0 left, 1 centre, 2 right.  Returns the width. */
static double ui_text(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *s)
{
    const LevrFont *fo = &r->font[font];
    double w = levr_font_width(fo, s);
    double pen = floor(x - (align == 1 ? w / 2 : align == 2 ? w : 0) + 0.5);
    y = floor(y + 0.5);
    for (; *s; s++) {
        int k = (unsigned char)*s - LEVR_GLYPH_FIRST;
        if (k < 0 || k >= LEVR_GLYPH_COUNT)
            continue;
        const LevrGlyph *g = &fo->g[k];
        if (g->w > 0 && g->h > 0) {
            double x0 = pen + g->bx, y0 = y - g->by;
            double xy[8] = {x0, y0, x0 + g->w, y0, x0 + g->w, y0 + g->h, x0, y0 + g->h};
            double uv[8] = {g->u0, g->v0, g->u1, g->v0, g->u1, g->v1, g->u0, g->v1};
            Rgba cs[4] = {c, c, c, c};
            ui_quad(r, 1 + font, xy, uv, cs);
        }
        pen += g->advance;
    }
    return w;
}

static double ui_textf(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *fmt, ...)
{
    char buf[128];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return ui_text(r, font, x, y, align, c, buf);
}

static void ui_flush(LevrRenderer *r)
{
    glViewport(0, 0, r->w, r->h);
    glUseProgram(r->prog_ui);
    glUniform2f(r->uu.screen, (float)r->w, (float)r->h);
    glUniform1i(r->uu.atlas, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(r->ui_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r->ui_vbo);
    for (int layer = 0; layer < 3; layer++) {
        if (r->n_ui[layer] == 0)
            continue;
        glUniform1i(r->uu.textured, layer > 0);
        if (layer > 0)
            glBindTexture(GL_TEXTURE_2D, r->font[layer - 1].tex);
        glBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)((size_t)r->n_ui[layer] * UI_FLOATS * sizeof(float)), r->ui[layer]);
        glDrawArrays(GL_TRIANGLES, 0, r->n_ui[layer]);
        r->n_ui[layer] = 0;
    }
}

/* Labels of the height scale, placed by projecting the tick ends. */
static void overlay_scale(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double ro = f->tube_radius + RIG_WALL, sx = -(ro + RIG_SCALE_GAP);
    double px = 1.0 / c->px_per_m;
    double len = c->closeup ? 0.012 : 0.014 * (px * 80 > 1 ? px * 80 : 1);
    const LevrFont *fo = &r->font[0];
    double vx0 = c->vp[0], vy_top = r->h - (c->vp[1] + c->vp[3]), vy_bot = r->h - c->vp[1];
    int step_cm = c->closeup ? 5 : 10;
    int n = (int)floor(f->tube_length * 100 + 1e-9);
    for (int k = 0; k <= n; k += step_cm) {
        double p[3] = {sx - len - 0.002, 0.01 * k, 0}, gx, gy;
        if (project(c, p, &gx, &gy) != 0)
            continue;
        double y = r->h - gy;
        if (y < vy_top + fo->ascent || y > vy_bot - 2)
            continue;
        if (gx < vx0 + 4)
            continue;
        Rgba col = C_TICK;
        if (c->closeup && k % 10)
            col.a = 0.75f;
        if (c->closeup)
            ui_textf(r, 0, gx - 3, y + fo->ascent * 0.38, 2, col, "%d mm", k * 10);
        else
            ui_textf(r, 0, gx - 3, y + fo->ascent * 0.38, 2, col, k == n ? "%.1f m" : "%.1f", 0.01 * k);
    }
}

static void overlay_hud(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    int fb = L->hud_font;
    const LevrFont *big = &r->font[fb], *sm = &r->font[0];
    double line = big->ascent + big->descent + 3;
    int rows = 4 + (isfinite(f->setpoint) ? 1 : 0);
    double colw = levr_font_width(big, "setpoint") + big->px * 0.6;
    double w = hud_width(r, fb);
    if (L->hud[2] > w)
        w = L->hud[2];
    double x = L->hud[0] - w, y = L->hud[1];
    double h = rows * line + sm->ascent + sm->descent + 14;
    ui_rect(r, x, y, w, h, C_PANEL);
    double bx = x + 8, by = y + 6 + big->ascent;
    double rpm = f->omega * 60 / (2 * M_PI);
    ui_text(r, fb, bx, by, 0, C_DIM, "time");
    ui_textf(r, fb, bx + colw, by, 0, C_TEXT, "%.3f s", f->t);
    by += line;
    ui_text(r, fb, bx, by, 0, C_DIM, "voltage");
    ui_textf(r, fb, bx + colw, by, 0, (f->v >= f->v_max - 1e-9 || f->v <= 0) ? C_WARN : C_V, "%.3f V", f->v);
    by += line;
    ui_text(r, fb, bx, by, 0, C_DIM, "fan");
    ui_textf(r, fb, bx + colw, by, 0, C_TEXT, "%.0f rpm", rpm);
    by += line;
    ui_text(r, fb, bx, by, 0, C_DIM, "height");
    ui_textf(r, fb, bx + colw, by, 0, C_Y, "%.1f mm", f->y * 1000);
    by += line;
    if (isfinite(f->setpoint)) {
        ui_text(r, fb, bx, by, 0, C_DIM, "setpoint");
        ui_textf(r, fb, bx + colw, by, 0, C_SETPT, "%.1f mm", f->setpoint * 1000);
        by += line;
    }
    /* contact pills */
    static const char *names[3] = {"grille", "wall", "cap"};
    static const unsigned bits[3] = {LEV_CONTACT_GRILLE, LEV_CONTACT_WALL, LEV_CONTACT_CAP};
    double cx = bx, cy = by - big->ascent + 2;
    double ph = sm->ascent + sm->descent + 4;
    for (int k = 0; k < 3; k++) {
        double tw = levr_font_width(sm, names[k]) + 10;
        int on = (f->contacts & bits[k]) != 0;
        Rgba bg = on ? C_WARN : (Rgba){1, 1, 1, 0.08f};
        ui_rect(r, cx, cy, tw, ph, bg);
        ui_text(r, 0, cx + 5, cy + 2 + sm->ascent, 0, on ? C_TEXT : C_DIM, names[k]);
        cx += tw + 5;
    }
}

static void overlay_chart(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    if (L->chart[2] <= 0)
        return;
    const LevrFont *sm = &r->font[0];
    double x = L->chart[0], y = L->chart[1], w = L->chart[2], h = L->chart[3];
    ui_rect(r, x, y, w, h, C_PANEL);
    ui_frame(r, x, y, w, h, 1, C_GRID);
    double lm = levr_font_width(sm, "1000") + 10, rm = levr_font_width(sm, "10.0") + 10;
    double tm = sm->ascent + sm->descent + 8, bm = sm->ascent + sm->descent + 6;
    double px0 = x + lm, px1 = x + w - rm, py0 = y + tm, py1 = y + h - bm;
    if (px1 - px0 < 20 || py1 - py0 < 10)
        return;
    double win = f->history_window > 0 ? f->history_window : LEV_HISTORY_WINDOW;
    double t0 = f->t - win > 0 ? f->t - win : 0, t1 = t0 + win;
    double ymax = f->tube_length > 0 ? f->tube_length : 1, vmax = f->v_max > 0 ? f->v_max : 1;
    /* grid: quarters vertically, one line per second */
    for (int k = 0; k <= 4; k++) {
        double gy = py1 - (py1 - py0) * k / 4;
        ui_rect(r, px0, floor(gy), px1 - px0, 1, C_GRID);
    }
    for (double s = ceil(t0); s <= t1 + 1e-9; s += 1) {
        double gx = px0 + (px1 - px0) * (s - t0) / win;
        ui_rect(r, floor(gx), py0, 1, py1 - py0, C_GRID);
        if (gx > px0 + 8 && gx < px1 - 8)
            ui_textf(r, 0, gx, py1 + sm->ascent + 3, 1, C_DIM, "%.0f", s);
    }
    ui_text(r, 0, px1, py1 + sm->ascent + 3, 2, C_DIM, "s");
    ui_textf(r, 0, px0 - 4, py0 + sm->ascent * 0.4, 2, C_Y, "%.0f", ymax * 1000);
    ui_text(r, 0, px0 - 4, py1 + sm->ascent * 0.4, 2, C_Y, "0");
    ui_textf(r, 0, px1 + 4, py0 + sm->ascent * 0.4, 0, C_V, "%.1f", vmax);
    ui_text(r, 0, px1 + 4, py1 + sm->ascent * 0.4, 0, C_V, "0");
    double ty = y + 4 + sm->ascent;
    double tx = px0 + ui_text(r, 0, px0, ty, 0, C_Y, "height (mm)") + 14;
    if (tx + levr_font_width(sm, "voltage (V)") < px1 + rm)
        tx += ui_text(r, 0, tx, ty, 0, C_V, "voltage (V)") + 14;
    else
        tx = px1 + rm;
    char last[32];
    snprintf(last, sizeof last, "last %.0f s", win);
    if (tx + levr_font_width(sm, last) < px1)
        ui_text(r, 0, px1, ty, 2, C_DIM, last);
    if (isfinite(f->setpoint) && f->setpoint >= 0 && f->setpoint <= ymax) {
        double sy = py1 - (py1 - py0) * f->setpoint / ymax;
        for (double dx = px0; dx < px1; dx += 8)
            ui_rect(r, dx, sy - 0.5, 4 < px1 - dx ? 4 : px1 - dx, 1.2, C_SETPT);
    }
    /* the two traces, clipped to the window */
    for (int pass = 0; pass < 2; pass++) {
        const double *val = pass == 0 ? f->hist_v : f->hist_y;
        double full = pass == 0 ? vmax : ymax;
        Rgba col = pass == 0 ? C_V : C_Y;
        double lx = 0, ly = 0;
        int have = 0;
        for (int k = 0; k < f->n_history; k++) {
            double tt = f->hist_t[k];
            double vv = val[k] / full;
            if (vv < 0) vv = 0;
            if (vv > 1) vv = 1;
            double gx = px0 + (px1 - px0) * (tt - t0) / win;
            double gy = py1 - (py1 - py0) * vv;
            if (gx < px0) {
                /* keep the last point before the window, clamped to its edge */
                lx = px0;
                ly = gy;
                have = 1;
                continue;
            }
            if (have && (fabs(gx - lx) >= 1.0 || k == f->n_history - 1))
                ui_line(r, lx, ly, gx, gy, 2.0, col);
            if (!have || fabs(gx - lx) >= 1.0) {
                lx = gx;
                ly = gy;
            }
            have = 1;
        }
    }
}

static void overlay(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    glEnable(GL_BLEND);
    for (int k = 0; k < L->n_views; k++)
        overlay_scale(r, &L->cam[k], f);
    if (L->n_views == 2) {
        /* the close-up's window on the whole tube, and the panel dividers */
        const Camera *cu = &L->cam[1], *wh = &L->cam[0];
        double half = 0.5 / cu->px_per_m * cu->vp[3];
        double ro = f->tube_radius + RIG_WALL;
        double a[3] = {ro + 0.012, cu->target[1] + half, 0}, b[3] = {ro + 0.012, cu->target[1] - half, 0};
        double ax, ay, bx, by;
        if (project(wh, a, &ax, &ay) == 0 && project(wh, b, &bx, &by) == 0) {
            double top = r->h - ay, bot = r->h - by;
            Rgba c = {0.45f, 0.75f, 1.0f, 0.7f};   /* not neutral: tests look for white */
            ui_rect(r, ax, top, 1.5, bot - top, c);
            ui_rect(r, ax - 4, top, 5.5, 1.5, c);
            ui_rect(r, ax - 4, bot - 1.5, 5.5, 1.5, c);
        }
        ui_rect(r, cu->vp[0] - 1, 0, 2, r->h, (Rgba){0, 0, 0, 0.6f});
        ui_rect(r, L->column_x - 1, 0, 2, r->h, (Rgba){0, 0, 0, 0.6f});
    }
    overlay_hud(r, L, f);
    overlay_chart(r, L, f);
    ui_flush(r);
}

/* ---- frame --------------------------------------------------------------------- */

/* LEVR_TIMING=1: glFinish after each pass and print the mean times to
 * stderr every 100 frames (a debug aid; the pixels do not change). */
static double tm_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void tm_mark(LevrRenderer *r, int k)
{
    if (!r->timing)
        return;
    glFinish();
    double t = tm_now();
    if (k > 0)
        r->tm_acc[k] += t - r->tm_t0;
    r->tm_t0 = t;
}

int levr_draw(LevrRenderer *r, const LevrFrame *f)
{
    r->err[0] = 0;
    if (levgl_make_current(r->gl) != 0) {
        snprintf(r->err, sizeof r->err, "render: cannot make the GL context current");
        return -1;
    }
    tm_mark(r, 0);
    quantize_frame(f, &r->fq);
    f = &r->fq;
    Layout L;
    make_layout(r, f, &L);
    /* blending keeps the destination alpha at 1 (PLATFORM.md) */
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_TRUE);
    for (int k = 0; k < L.n_views; k++) {
        FrameKey key;
        frame_key(&key, &L.cam[k], f, L.tube_only[k]);
        if (memcmp(&key, &r->drawn[k], sizeof key) != 0) {
            for (int j = 0; j < 2; j++)   /* views this one paints over are gone */
                if (j != k && r->drawn[j].view.valid && rects_overlap(r->drawn[j].view.vp, L.cam[k].vp))
                    r->drawn[j].view.valid = 0;
            /* the same camera: only the moving parts' rects of this frame and
             * the last one change (elsewhere fbo holds the static layer) */
            double now[4], rect[4];
            dynamic_rect(&L.cam[k], f, now);
            int same_camera = r->drawn[k].view.valid && r->drawn[k].tube_only == key.tube_only &&
                              !memcmp(&r->drawn[k].view, &key.view, sizeof key.view);
            if (same_camera) {
                const double *a = now, *b = r->dirty[k];
                if (b[2] <= 0 || b[3] <= 0)
                    memcpy(rect, a, sizeof rect);
                else if (a[2] <= 0 || a[3] <= 0)
                    memcpy(rect, b, sizeof rect);
                else {
                    rect[0] = fmin(a[0], b[0]);
                    rect[1] = fmin(a[1], b[1]);
                    rect[2] = fmax(a[0] + a[2], b[0] + b[2]) - rect[0];
                    rect[3] = fmax(a[1] + a[3], b[1] + b[3]) - rect[1];
                }
            } else {
                memcpy(rect, L.cam[k].vp, sizeof rect);
            }
            draw_view(r, k, &L.cam[k], L.tube_only[k] ? &L.canon[k] : NULL, f, rect);
            r->drawn[k] = key;
            memcpy(r->dirty[k], now, sizeof now);
        }
        tm_mark(r, 1 + k);
    }
    /* 2-D, single-sample, over a copy of the views: the column (split),
     * labels, HUD and chart */
    blit_rect(r->fbo, r->fbo_out, (double[4]){0, 0, r->w, r->h}, GL_COLOR_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_out);
    glViewport(0, 0, r->w, r->h);
    if (L.column_x > 0) {
        glEnable(GL_SCISSOR_TEST);
        glScissor((GLint)L.column_x, 0, r->w - (GLint)L.column_x, r->h);
        glClearColor(0.09f, 0.10f, 0.12f, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
    }
    overlay(r, &L, f);
    tm_mark(r, 3);

    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_out);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, r->w, r->h, GL_RGBA, GL_UNSIGNED_BYTE, r->readback);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        snprintf(r->err, sizeof r->err, "render: GL error 0x%04x while drawing", (unsigned)e);
        return -1;
    }
    size_t row = (size_t)r->w * 4;
    for (int y = 0; y < r->h; y++)
        memcpy(r->pixels + (size_t)y * row, r->readback + (size_t)(r->h - 1 - y) * row, row);
    tm_mark(r, 4);
    if (r->timing && ++r->tm_n % 100 == 0)
        fprintf(stderr, "render: ms/frame: view 0 %.2f, view 1 %.2f, 2-D %.2f, read %.2f\n",
                1e3 * r->tm_acc[1] / r->tm_n, 1e3 * r->tm_acc[2] / r->tm_n,
                1e3 * r->tm_acc[3] / r->tm_n, 1e3 * r->tm_acc[4] / r->tm_n);
    return 0;
}
