/* HUD text: a FreeType glyph atlas (ASCII 32..126) in an R8 texture. */
#ifndef LEV_RENDER_TEXT_H
#define LEV_RENDER_TEXT_H

#include "render/gl/gl_context.h"

#include <stddef.h>

#define LEVR_FONT_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#define LEVR_GLYPH_FIRST 32
#define LEVR_GLYPH_COUNT 95

typedef struct LevrGlyph {
    float u0, v0, u1, v1;   /* atlas texture coordinates */
    int w, h;               /* px, bitmap size */
    int bx, by;             /* px, bearing: left and top relative to the pen on the baseline */
    float advance;          /* px */
} LevrGlyph;

typedef struct LevrFont {
    GLuint tex;             /* R8 atlas */
    int px;                 /* pixel size asked of FreeType */
    int ascent, descent;    /* px, above / below the baseline (descent > 0) */
    LevrGlyph g[LEVR_GLYPH_COUNT];
} LevrFont;

/* Rasterize the font at px pixels and upload the atlas (context current).
 * 0, or -1 with err filled. */
int levr_font_load(LevrFont *f, const char *path, int px, char *err, size_t err_size);
void levr_font_free(LevrFont *f);
/* Width of s in px. */
float levr_font_width(const LevrFont *f, const char *s);

#endif
