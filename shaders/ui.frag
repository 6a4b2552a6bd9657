#version 330 core
// Solid shapes (u_textured = 0) or glyphs from the font atlas (coverage in .r).
// Antialiased lines (solid, v_uv.x > 0): v_uv.x = half width + 0.5 px, v_uv.y =
// px across the line from its centre; coverage = clamp(v_uv.x - |v_uv.y|, 0, 1).
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
uniform int u_textured;
out vec4 o_color;
void main()
{
    if (u_textured != 0)
        o_color = vec4(v_color.rgb, v_color.a * texture(u_atlas, v_uv).r);
    else if (v_uv.x > 0.0)
        o_color = vec4(v_color.rgb, v_color.a * clamp(v_uv.x - abs(v_uv.y), 0.0, 1.0));
    else
        o_color = v_color;
}
