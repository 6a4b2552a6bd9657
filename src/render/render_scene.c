/* The 3-D views: materials, the rig's static layer (cached per camera), the
 * moving parts over it (sphere, fan, setpoint marker, contact highlights),
 * and what decides which pixels must be drawn again (ViewKey, FrameKey). */
#include "render/render_internal.h"

#include <math.h>
#include <string.h>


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
/* the blob shader as a soft ring (shininess 2); it clips to |xz| <= specular
 * m: 1 m keeps the whole ring */
static const Material MAT_GLOW   = {MODE_BLOB, {1.00f, 0.22f, 0.12f, 0.85f}, 2, 1.0f};
/* render.measured: the measured ball, translucent, beside the tube */
static const Material MAT_GHOST  = {MODE_LIT, {0.95f, 0.45f, 0.90f, 0.50f}, 20, 0.10f};

/* The ghost's centre: outside the tube on +x (the scale is on -x), at the
 * measured height; false when there is none at this time. */
static bool ghost_centre(const LevrFrame *f, double c[3])
{
    if (!f->has_measured || !isfinite(f->measured_y))
        return false;
    c[0] = RIG_GHOST_X(f);
    c[1] = f->measured_y + f->sphere_radius;
    c[2] = 0.0;
    return true;
}

static void draw_mesh(LevrRenderer *r, const Mesh *m, const double *model, const Material *mat)
{
    float mf[16], nf[9];
    levr_to_float(mf, model, 16);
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
    levr_m4_translate(t, x, y, z);
    levr_m4_scale(s, sx, sy, sz);
    levr_m4_mul(t, t, s);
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
    levr_to_float(vp, c->view_proj, 16);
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
/* The fan: five pitched blades at the simulated angle f->fan_angle (rad). */
static void draw_fan(LevrRenderer *r, const LevrFrame *f)
{
    for (int k = 0; k < 5; k++) {
        double a = f->fan_angle + 2 * M_PI * k / 5;
        double m[16], t[16];
        levr_m4_translate(m, 0, RIG_FAN_Y, 0);
        levr_m4_rot(t, 1, -a);   /* about +y; positive omega turns counter-clockwise from above */
        levr_m4_mul(m, m, t);
        levr_m4_translate(t, 0.0155, 0, 0);
        levr_m4_mul(m, m, t);
        levr_m4_rot(t, 0, 35 * M_PI / 180);
        levr_m4_mul(m, m, t);
        levr_m4_scale(t, 0.019, 0.0016, 0.011);
        levr_m4_mul(m, m, t);
        draw_mesh(r, &r->box, m, &MAT_BLADE);
    }
}

/* The sphere's shadow on the grille: a soft blob where the key light
 * projects the centre onto y = 0, spreading and fading with the height
 * (h = 0: a contact shadow under the sphere; gone above 8 cm).  ri: the
 * tube's inner radius (m). */
static void draw_shadow(LevrRenderer *r, const LevrFrame *f, double ri)
{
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
}

/* A wall contact (f->contacts & LEV_CONTACT_WALL): a soft red glow on the wall
 * where the sphere touches it (the side the centre is pushed to), or the
 * ring when there is no side to show.  ri, ro: the tube's radii (m). */
static void draw_wall_contact(LevrRenderer *r, const Camera *c, const LevrFrame *f, double ri,
                              double ro)
{
    /* where it touched: now, or earlier in the frame's interval (contact_pos) */
    const double *cp = isfinite(f->contact_pos[0]) ? f->contact_pos : f->sphere_pos;
    double dx = cp[0], dz = cp[2], d = sqrt(dx * dx + dz * dz);
    if (d > 1e-9) {
        /* a soft red ring (MODE_BLOB on a disk) on the wall round the contact,
         * the disk turned upright (Rz 90 deg: its normal along x) and then
         * about y so that its normal points along the centre's offset */
        double m[16], t[16], cr = ri + 0.0003, sz = 0.6 * f->sphere_radius;   /* see dynamic_rect */
        levr_m4_translate(m, cr * dx / d, cp[1], cr * dz / d);
        levr_m4_rot(t, 1, atan2(-dz, dx));
        levr_m4_mul(m, m, t);
        levr_m4_rot(t, 2, M_PI / 2);
        levr_m4_mul(m, m, t);
        levr_m4_scale(t, sz, 1, sz);
        levr_m4_mul(m, m, t);
        draw_mesh(r, &r->disk, m, &MAT_GLOW);
    } else {   /* no side to show: the ring */
        draw_ts(r, tube_lod(r, c, ro), &MAT_HILITE, 0, cp[1] - 0.006, 0,
                ro + 0.0005, 0.012, ro + 0.0005);
    }
}

static void draw_dynamic(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double L = f->tube_length, ri = f->tube_radius, ro = ri + RIG_WALL;
    view_uniforms(r, c, f);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    draw_fan(r, f);   /* five pitched blades at the simulated angle */
    draw_shadow(r, f, ri);   /* the sphere's shadow on the grille */
    if (isfinite(f->setpoint)) {   /* setpoint marker on the scale */
        double px = 1.0 / c->px_per_m;
        double th = 1.6 * px > 0.0008 ? 1.6 * px : 0.0008;
        double sx = -(ro + RIG_SCALE_GAP);
        double len = c->closeup ? 0.016 : 0.02 * (px * 80 > 1 ? px * 80 : 1);
        /* at the setpoint itself: like the ruler and the HUD, the setpoint
         * is the height of the sphere's lowest point */
        draw_ts(r, &r->box, &MAT_SETPT, sx + len / 2, f->setpoint, 0, len, th * 2.5, th * 2);
    }
    {   /* the sphere */
        double m[16], t[16];
        levr_m4_translate(m, f->sphere_pos[0], f->sphere_pos[1], f->sphere_pos[2]);
        levr_m4_quat(t, f->sphere_quat);
        levr_m4_mul(m, m, t);
        levr_m4_scale(t, f->sphere_radius, f->sphere_radius, f->sphere_radius);
        levr_m4_mul(m, m, t);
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
        draw_ts(r, tube, &MAT_GLASS, 0, f->setpoint - 0.006, 0, ro, 0.016, ro);

    glDisable(GL_CULL_FACE);
    glDisable(GL_STENCIL_TEST);
    /* contacts: a red glow on the wall where the sphere touches it (the
     * side the centre is pushed to), on the cap or grille disk */
    if (f->contacts & LEV_CONTACT_WALL)
        draw_wall_contact(r, c, f, ri, ro);
    double gc[3];
    if (ghost_centre(f, gc)) {   /* render.measured: blended over the scene, no depth writes */
        double m[16], t[16];
        levr_m4_translate(m, gc[0], gc[1], gc[2]);
        levr_m4_scale(t, f->sphere_radius, f->sphere_radius, f->sphere_radius);
        levr_m4_mul(m, m, t);
        glDepthMask(GL_FALSE);
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        draw_mesh(r, sphere_lod(r, c, f->sphere_radius), m, &MAT_GHOST);
        glDisable(GL_CULL_FACE);
        glDepthMask(GL_TRUE);
    }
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

int levr_rects_overlap(const double *a, const double *b)
{
    return a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}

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
        if (r->cached[k].valid && levr_rects_overlap(r->cached[k].vp, c->vp))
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
    levr_ui_gradient(r, c->vp[0], r->h - (c->vp[1] + c->vp[3]), c->vp[2], c->vp[3], top, bottom);
    levr_ui_flush(r);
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

void levr_blit_rect(GLuint from, GLuint to, const double *vp, GLbitfield what)
{
    GLint x0 = (GLint)vp[0], y0 = (GLint)vp[1], x1 = x0 + (GLint)vp[2], y1 = y0 + (GLint)vp[3];
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, what, GL_NEAREST);
}

void levr_frame_key(FrameKey *k, const Camera *c, const LevrFrame *f, int tube_only)
{
    memset(k, 0, sizeof *k);
    view_key(&k->view, c, f);
    memcpy(k->sphere_pos, f->sphere_pos, sizeof k->sphere_pos);
    memcpy(k->sphere_quat, f->sphere_quat, sizeof k->sphere_quat);
    k->sphere_radius = f->sphere_radius;
    k->fan_angle = f->fan_angle;
    k->setpoint = f->setpoint;
    k->contacts = f->contacts;
    memcpy(k->contact_pos, f->contact_pos, sizeof k->contact_pos);
    k->tube_only = tube_only;
    k->measured_y = f->has_measured ? f->measured_y : NAN;
}

/* Grow the GL px rect box (x0, y0, x1, y1) by the projection of the world
 * AABB lo..hi; -1 when a corner is behind the camera. */
static int bbox_add(const Camera *c, const double *lo, const double *hi, double *box)
{
    for (int k = 0; k < 8; k++) {
        double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]}, gx, gy;
        if (levr_cam_project(c, p, &gx, &gy) != 0)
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
void levr_dynamic_rect(const Camera *c, const LevrFrame *f, double *rect)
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
        /* the ring (0.6 sphere radius) or the 12 mm band, whichever is taller */
        double o = ro + 0.001, hy = fmax(0.007, 0.6 * f->sphere_radius + 0.001);
        double cy = isfinite(f->contact_pos[1]) ? f->contact_pos[1] : p[1];
        double lo[3] = {-o, cy - hy, -o}, hi[3] = {o, cy + hy, o};
        bad |= bbox_add(c, lo, hi, box);
    }
    double gc[3];
    if (ghost_centre(f, gc)) {   /* the ghost of render.measured */
        double lo[3] = {gc[0] - sr, gc[1] - sr, gc[2] - sr}, hi[3] = {gc[0] + sr, gc[1] + sr, gc[2] + sr};
        bad |= bbox_add(c, lo, hi, box);
    }
    if (isfinite(f->setpoint)) {   /* the marker (see draw_dynamic), generously */
        double px = 1.0 / c->px_per_m, th = 1.6 * px > 0.0008 ? 1.6 * px : 0.0008;
        double len = c->closeup ? 0.016 : 0.02 * (px * 80 > 1 ? px * 80 : 1);
        double sx = -(ro + RIG_SCALE_GAP), y = f->setpoint;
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
void levr_draw_view(LevrRenderer *r, int slot, const Camera *c, const Camera *canon,
                      const LevrFrame *f, const double *rect)
{
    ensure_static(r, slot, canon ? canon : c, f, canon != NULL);
    if (rect[2] <= 0 || rect[3] <= 0)
        return;
    levr_blit_rect(r->fbo_cache, r->fbo_scene, rect,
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
    levr_blit_rect(r->fbo_scene, r->fbo, rect, GL_COLOR_BUFFER_BIT);
}
