/* State shared by the files of the renderer (src/render/render*.c): the
 * LevrRenderer itself, its cameras, layout and meshes, and the functions one
 * file of the renderer calls in another.  Not a public header: the API is
 * include/levitator/render.h and draw.h.
 *
 * CONVENTIONS
 *   - World frame of model.h: metres, y up, tube axis along y through
 *     x = z = 0, grille at y = 0, top cap at y = tube_length.
 *   - Matrices are GL's column-major double[16]: m[col * 4 + row].
 *   - Cameras and projections are computed in double (levr_project uses the
 *     same numbers as the draw) and handed to GL as float.
 *   - Quaternions in the frame are ODE's (w, x, y, z).
 *   - Viewports in GL pixels (origin bottom-left); the 2-D overlay and the
 *     output image use top-left origin.
 *
 * The files: render.c (create/destroy, levr_draw: one frame), render_math.c
 * (matrices), render_mesh.c (meshes, shaders), render_layout.c (layout,
 * cameras, levr_project), render_scene.c (3-D drawing, static and dynamic
 * layers, the caches), render_ui.c (2-D primitives), render_overlay.c (scale
 * labels, HUD, top view), render_chart.c (the strip chart).  See docs/design.md,
 * "Rendering pipeline".
 */
#ifndef LEV_RENDER_INTERNAL_H
#define LEV_RENDER_INTERNAL_H

#include "levitator/render.h"

#include "render/gl/gl_context.h"
#include "render/render_text.h"
#include "util/util_fmt.h"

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
#define RIG_GHOST_GAP  0.004    /* render.measured's ghost: from the tube's outer wall on +x */

/* x (m) of the centre of render.measured's ghost ball, beside the tube on +x
 * (the scale is on -x) */
#define RIG_GHOST_X(f) ((f)->tube_radius + RIG_WALL + RIG_GHOST_GAP + (f)->sphere_radius)

#define LEVR_CAMERA_AZIMUTH 0.30 /* rad, every view's camera from +z toward +x (top view too) */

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
    double contact_pos[3];     /* where the wall was touched in the frame's interval */
    int tube_only;
    double measured_y;         /* m, the ghost of render.measured (NaN: none) */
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
    LevrFrame fq;           /* the frame being drawn, quantized (levr_quantize_frame) */
    char err[256];
    int timing;                /* LEVR_TIMING set: per-pass times on stderr */
    double tm_acc[5], tm_t0;
    long tm_n;
};

enum { MODE_LIT = 0, MODE_GLASS, MODE_GRILLE, MODE_FLOOR, MODE_UNLIT, MODE_SPHERE, MODE_BLOB };

typedef struct Rgba {
    float r, g, b, a;
} Rgba;

/* colours of the 2-D overlay */
static const Rgba C_TEXT  = {0.93f, 0.94f, 0.96f, 1};
static const Rgba C_DIM   = {0.62f, 0.66f, 0.72f, 1};
static const Rgba C_TICK  = {1.00f, 0.80f, 0.38f, 1};
static const Rgba C_Y     = {0.30f, 0.80f, 1.00f, 1};
static const Rgba C_V     = {1.00f, 0.56f, 0.22f, 1};
static const Rgba C_SETPT = {0.30f, 0.95f, 0.45f, 1};
static const Rgba C_MEAS  = {0.95f, 0.45f, 0.90f, 1};   /* render.measured (the ghost's colour) */
static const Rgba C_PANEL = {0.04f, 0.05f, 0.07f, 0.72f};
static const Rgba C_GRID  = {1, 1, 1, 0.10f};
static const Rgba C_WARN  = {1.00f, 0.30f, 0.20f, 1};

/* ---- render_math.c: 4x4 matrices (column-major double[16]) ------------------ */
void levr_m4_identity(double *m);
void levr_m4_mul(double *out, const double *a, const double *b);   /* out = a b (out may alias) */
void levr_m4_translate(double *m, double x, double y, double z);
void levr_m4_scale(double *m, double x, double y, double z);
/* Rotation by angle a (rad) about axis 0 = x, 1 = y, 2 = z. */
void levr_m4_rot(double *m, int axis, double a);
/* Unit quaternion (w, x, y, z) -> rotation (normalized first; 0: identity). */
void levr_m4_quat(double *m, const double *q);
void levr_m4_lookat(double *m, const double *eye, const double *target);   /* up = +y */
void levr_m4_perspective(double *m, double fovy, double aspect, double znear, double zfar);
void levr_to_float(float *out, const double *in, int n);

/* ---- render_mesh.c: meshes and shader programs ------------------------------ */
/* Cylinder of radius 1 from y = 0 to y = 1 (caps if `caps`). */
Mesh levr_mesh_cylinder(int seg, int caps);
Mesh levr_mesh_box(void);                 /* unit cube centred at the origin */
Mesh levr_mesh_sphere(int seg, int rings); /* unit sphere */
Mesh levr_mesh_disk(int seg);             /* radius 1 in y = 0, normal +y */
void levr_mesh_free(Mesh *m);
/* Program of the embedded shaders vs_name + fs_name; fs_define (may be NULL)
 * goes right after the fragment shader's #version line.  0 with err filled. */
GLuint levr_program(const char *vs_name, const char *fs_name, const char *fs_define,
                    char *err, size_t err_size);

/* ---- render_layout.c: layout and cameras ------------------------------------ */
double levr_hud_label_width(const LevrRenderer *r, int font);                /* px, label column */
double levr_pill_row_width(const LevrRenderer *r);                           /* px, contact pills */
double levr_hud_width(const LevrRenderer *r, int font);                      /* px */
double levr_hud_height(const LevrRenderer *r, const LevrFrame *f, int font); /* px */
void levr_make_layout(const LevrRenderer *r, const LevrFrame *f, Layout *L);
/* The moving parts of in on grids far below a pixel (see FrameKey). */
void levr_quantize_frame(const LevrFrame *in, LevrFrame *out);
/* World -> GL px (bottom-up) through a camera: 0, or -1 behind the camera. */
int levr_cam_project(const Camera *c, const double *p, double *px, double *py);

/* ---- render_scene.c: the 3-D views ------------------------------------------ */
int levr_rects_overlap(const double *a, const double *b);   /* x, y, w, h rects */
void levr_blit_rect(GLuint from, GLuint to, const double *vp, GLbitfield what);
void levr_frame_key(FrameKey *k, const Camera *c, const LevrFrame *f, int tube_only);
/* GL px rect (x, y, w, h; w = 0: none) that the moving parts can touch. */
void levr_dynamic_rect(const Camera *c, const LevrFrame *f, double *rect);
/* One view into r->fbo within rect (GL px); canon: the tube-only camera or NULL. */
void levr_draw_view(LevrRenderer *r, int slot, const Camera *c, const Camera *canon,
                    const LevrFrame *f, const double *rect);

/* ---- render_ui.c: the 2-D primitives; render_overlay.c: the overlay --------- */
/* Vertical gradient (image px, top-left origin) into the solid layer. */
void levr_ui_gradient(LevrRenderer *r, double x, double y, double w, double h, Rgba top, Rgba bottom);
/* Draw and empty the 2-D layers into the bound framebuffer. */
void levr_ui_flush(LevrRenderer *r);
/* Scale labels, panel dividers, HUD and strip chart of frame f. */
void levr_overlay(LevrRenderer *r, const Layout *L, const LevrFrame *f);
void levr_ui_rect(LevrRenderer *r, double x, double y, double w, double h, Rgba c);
/* A line of `width` px with analytic antialiasing. */
void levr_ui_line(LevrRenderer *r, double x0, double y0, double x1, double y1, double width, Rgba c);
void levr_ui_frame(LevrRenderer *r, double x, double y, double w, double h, double t, Rgba c);
/* Text with its baseline at y; align 0 left, 1 centre, 2 right.  Returns the width. */
double levr_ui_text(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *s);
double levr_ui_textf(LevrRenderer *r, int font, double x, double y, int align, Rgba c,
                     const char *fmt, ...) __attribute__((format(printf, 7, 8)));
/* snprintf of "%.*f" that never prints a negative zero ("-0.0" -> "0.0"):
 * util's (util/util_fmt.h), under the render layer's name. */
#define levr_fmt_fixed lev_fmt_fixed_exact

/* ---- render_chart.c: the strip chart ---------------------------------------- */
/* The plot area of the chart (image px: x, y top-left, w, h); w = 0: no chart. */
void levr_chart_area(const LevrRenderer *r, const Layout *L, double area[4]);
void levr_overlay_chart(LevrRenderer *r, const Layout *L, const LevrFrame *f);
/* The chart's ranges in SI units (m; V or A): render.chart.*_range, else automatic. */
void levr_chart_ranges(const LevrFrame *f, double left[2], double rng[2]);

#endif
