/* GLSL sources embedded at build time from shaders/ (build/gen/shaders.c). */
#ifndef LEV_RENDER_SHADERS_H
#define LEV_RENDER_SHADERS_H

typedef struct LevrShaderSource {
    const char *name;     /* file name in shaders/, e.g. "mesh.frag" */
    const char *source;   /* GLSL text */
} LevrShaderSource;

/* Terminated by {NULL, NULL}. */
extern const LevrShaderSource levr_shader_sources[];

#endif
