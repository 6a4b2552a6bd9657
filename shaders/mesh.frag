#version 330 core
// Materials of the rig.  Lighting: hemisphere ambient (sky/ground), one key
// light with an analytic soft shadow of the sphere, the sphere's ambient
// occlusion (I. Quilez, "sphere ambient occlusion"), Blinn-Phong specular.
in vec3 v_world;
in vec3 v_normal;
in vec3 v_obj;
// MODE (0 lit, 1 glass, 2 grille, 3 floor, 4 unlit, 5 sphere, 6 blob) is #defined by the
// renderer: one program per material.
#ifndef MODE
#define MODE 0
#endif
uniform vec4  u_color;       // albedo (rgb), alpha
uniform vec3  u_eye;         // m, camera position
uniform vec3  u_light;       // unit vector toward the key light
uniform vec4  u_sphere;      // centre (m), radius (m): occluder; radius <= 0: none
uniform float u_shininess;
uniform float u_specular;
out vec4 o_color;

float sphere_shadow(vec3 p)
{
    vec3 d = u_sphere.xyz - p;
    float t = dot(d, u_light);
    if (t <= 0.0)
        return 1.0;
    float dist = length(d - t * u_light);             // ray-centre distance
    float pen = u_sphere.w * 0.25 + t * 0.12;          // penumbra grows with distance
    return smoothstep(u_sphere.w - pen, u_sphere.w + pen, dist);
}

float sphere_ao(vec3 p, vec3 n)
{
    vec3 d = u_sphere.xyz - p;
    float l2 = dot(d, d);
    float c = max(dot(n, d * inversesqrt(l2)), 0.0);
    return 1.0 - c * u_sphere.w * u_sphere.w / l2;
}

vec3 shade(vec3 albedo, vec3 n, bool occluded)
{
    vec3 v = normalize(u_eye - v_world);
    float sky = 0.5 + 0.5 * n.y;
    vec3 amb = mix(vec3(0.30, 0.29, 0.28), vec3(0.58, 0.60, 0.64), sky);
    float sh = 1.0, ao = 1.0;
    if (occluded && u_sphere.w > 0.0) {
        sh = sphere_shadow(v_world);
        ao = sphere_ao(v_world, n);
    }
    float diff = max(dot(n, u_light), 0.0);
    vec3 h = normalize(u_light + v);
    float spec = pow(max(dot(n, h), 0.0), u_shininess) * u_specular;
    // a weak fill from the camera side keeps the near faces readable
    float fill = max(dot(n, v), 0.0) * 0.18;
    return albedo * (amb * ao + vec3(0.55) * diff * sh + fill) + vec3(spec * sh);
}

void main()
{
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing)
        n = -n;
    if (MODE == 1) {                                 // glass: fresnel-ish rim
        vec3 v = normalize(u_eye - v_world);
        float c = abs(dot(n, v));
        float fres = pow(1.0 - c, 3.0);
        vec3 h = normalize(u_light + v);
        float spec = pow(max(dot(n, h), 0.0), 80.0) * 0.8;
        float a = u_color.a + (0.75 - u_color.a) * fres;
        o_color = vec4(u_color.rgb * (0.6 + 0.6 * fres) + vec3(spec), min(a + spec, 1.0));
        return;
    }
    if (MODE == 6) {                                 // soft shadow blob on a disk mesh:
        float d = length(v_obj.xz);                    // radial fall-off in the disk's frame,
        if (length(v_world.xz) > u_specular)           // clipped to u_specular m (the grille)
            discard;
        float a = 1.0 - smoothstep(0.15, 1.0, d);
        if (u_shininess > 1.5)                         // shininess 2: a ring
            a = smoothstep(0.35, 0.62, d) * (1.0 - smoothstep(0.72, 1.0, d));
        o_color = vec4(u_color.rgb, u_color.a * a);
        return;
    }
    if (MODE == 4) {
        o_color = u_color;
        return;
    }
    vec3 albedo = u_color.rgb;
    if (MODE == 2) {                                 // woven grille: square holes 3 mm pitch
        vec2 g = fract(v_world.xz / 0.003);
        if (g.x > 0.3 && g.y > 0.3)
            discard;
    }
    if (MODE == 5) {                                 // sphere: a soft stripe shows the
        float e = v_obj.y / 0.045;                     // spin (smooth: nothing to alias)
        albedo *= 1.0 - 0.10 * exp(-e * e);
    }
    vec3 c = shade(albedo, n, MODE != 5);
    float a = u_color.a;
    if (MODE == 3) {                                 // floor fades into the background
        float r = length(v_world.xz);
        a *= 1.0 - smoothstep(0.25, 0.9, r);
        c *= 0.55 + 0.45 * smoothstep(0.08, 0.30, r);  // contact darkening under the base
    }
    o_color = vec4(c, a);
}
