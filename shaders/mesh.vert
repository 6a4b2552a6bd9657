#version 330 core
// Meshes in the world frame (m, y up).  u_model: object -> world,
// u_normal: inverse-transpose of its 3x3 part, u_viewproj: world -> clip.
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal;
uniform mat4 u_viewproj;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_obj;
void main()
{
    vec4 w = u_model * vec4(a_pos, 1.0);
    v_world = w.xyz;
    v_normal = u_normal * a_normal;
    v_obj = a_pos;
    gl_Position = u_viewproj * w;
}
