#version 330 core
// Solid shapes (u_textured = 0) or glyphs from the font atlas (coverage in .r).
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
uniform int u_textured;
out vec4 o_color;
void main()
{
    if (u_textured != 0)
        o_color = vec4(v_color.rgb, v_color.a * texture(u_atlas, v_uv).r);
    else
        o_color = v_color;
}
