/* The renderer: a LevrFrame -> RGBA8 pixels with GL 3.3 core.  This file
 * creates and destroys it and draws one frame (levr_draw); the conventions
 * and the other files are listed in render_internal.h.
 *
 * A frame: background gradient, then for each view of the layout the rig
 * (opaque parts, sphere, height scale; then the glass tube back faces and
 * front faces, blended), then the 2-D overlay (scale labels, HUD text, strip
 * chart).  Rendered into a 4x MSAA FBO, resolved by a blit, read back after
 * glFinish and flipped to top-row-first.
 */
#include "render/render_internal.h"
#include "util/util_clock.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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
        r->prog_mesh[k] = levr_program("mesh.vert", "mesh.frag", def, err, err_size);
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
    r->prog_ui = levr_program("ui.vert", "ui.frag", NULL, err, err_size);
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
    r->cyl = levr_mesh_cylinder(48, 1);
    r->box = levr_mesh_box();
    r->disk = levr_mesh_disk(96);
    /* levels of detail: llvmpipe pays per triangle, so a sphere a few px
     * across gets a coarse mesh (see pick_lod) */
    r->sphere[0] = levr_mesh_sphere(12, 6);
    r->sphere[1] = levr_mesh_sphere(20, 10);
    r->sphere[2] = levr_mesh_sphere(36, 18);
    r->tube[0] = levr_mesh_cylinder(24, 0);
    r->tube[1] = levr_mesh_cylinder(72, 0);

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
        levr_mesh_free(&r->cyl);
        levr_mesh_free(&r->box);
        levr_mesh_free(&r->disk);
        for (int k = 0; k < N_SPHERE_LOD; k++)
            levr_mesh_free(&r->sphere[k]);
        for (int k = 0; k < N_TUBE_LOD; k++)
            levr_mesh_free(&r->tube[k]);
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

/* ---- frame --------------------------------------------------------------------- */

/* LEVR_TIMING=1: glFinish after each pass and print the mean times to
 * stderr every 100 frames (a debug aid; the pixels do not change). */
static void tm_mark(LevrRenderer *r, int k)
{
    if (!r->timing)
        return;
    glFinish();
    double t = lev_wall_seconds();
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
    levr_quantize_frame(f, &r->fq);
    f = &r->fq;
    Layout L;
    levr_make_layout(r, f, &L);
    /* blending keeps the destination alpha at 1 (docs/design.md, "Platform facts") */
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_TRUE);
    for (int k = 0; k < L.n_views; k++) {
        FrameKey key;
        levr_frame_key(&key, &L.cam[k], f, L.tube_only[k]);
        if (memcmp(&key, &r->drawn[k], sizeof key) != 0) {
            for (int j = 0; j < 2; j++)   /* views this one paints over are gone */
                if (j != k && r->drawn[j].view.valid && levr_rects_overlap(r->drawn[j].view.vp, L.cam[k].vp))
                    r->drawn[j].view.valid = 0;
            /* the same camera: only the moving parts' rects of this frame and
             * the last one change (elsewhere fbo holds the static layer) */
            double now[4], rect[4];
            levr_dynamic_rect(&L.cam[k], f, now);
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
            levr_draw_view(r, k, &L.cam[k], L.tube_only[k] ? &L.canon[k] : NULL, f, rect);
            r->drawn[k] = key;
            memcpy(r->dirty[k], now, sizeof now);
        }
        tm_mark(r, 1 + k);
    }
    /* 2-D, single-sample, over a copy of the views: the column (split),
     * labels, HUD and chart */
    levr_blit_rect(r->fbo, r->fbo_out, (double[4]){0, 0, r->w, r->h}, GL_COLOR_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_out);
    glViewport(0, 0, r->w, r->h);
    if (L.column_x > 0) {
        glEnable(GL_SCISSOR_TEST);
        glScissor((GLint)L.column_x, 0, r->w - (GLint)L.column_x, r->h);
        glClearColor(0.09f, 0.10f, 0.12f, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
    }
    levr_overlay(r, &L, f);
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
