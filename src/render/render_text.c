/* FreeType glyph atlas for the HUD (see render_text.h). */
#include "render/render_text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int levr_font_load(LevrFont *f, const char *path, int px, char *err, size_t err_size)
{
    memset(f, 0, sizeof *f);
    FT_Library lib;
    if (FT_Init_FreeType(&lib)) {
        snprintf(err, err_size, "render: FreeType initialisation failed");
        return -1;
    }
    FT_Face face;
    if (FT_New_Face(lib, path, 0, &face)) {
        snprintf(err, err_size, "render: %s: cannot load the font", path);
        FT_Done_FreeType(lib);
        return -1;
    }
    FT_Set_Pixel_Sizes(face, 0, (FT_UInt)px);
    f->px = px;
    f->ascent = (int)(face->size->metrics.ascender >> 6);
    f->descent = (int)(-face->size->metrics.descender >> 6);

    /* Shelf packing into a square-ish atlas, 1 px padding. */
    int aw = 16 * (px + 2), ah = 8 * (px + 4);
    unsigned char *atlas = calloc((size_t)aw * (size_t)ah, 1);
    if (!atlas) {
        FT_Done_Face(face);
        FT_Done_FreeType(lib);
        snprintf(err, err_size, "render: out of memory");
        return -1;
    }
    int x = 1, y = 1, row_h = 0;
    for (int c = 0; c < LEVR_GLYPH_COUNT; c++) {
        if (FT_Load_Char(face, (FT_ULong)(c + LEVR_GLYPH_FIRST), FT_LOAD_RENDER))
            continue;
        FT_GlyphSlot gs = face->glyph;
        int w = (int)gs->bitmap.width, h = (int)gs->bitmap.rows;
        if (x + w + 1 > aw) {
            x = 1;
            y += row_h + 1;
            row_h = 0;
        }
        if (y + h + 1 > ah)
            break;   /* cannot happen with the sizes above */
        for (int r = 0; r < h; r++)
            memcpy(atlas + (size_t)(y + r) * (size_t)aw + (size_t)x,
                   gs->bitmap.buffer + (size_t)r * (size_t)gs->bitmap.pitch, (size_t)w);
        LevrGlyph *g = &f->g[c];
        g->w = w;
        g->h = h;
        g->bx = gs->bitmap_left;
        g->by = gs->bitmap_top;
        g->advance = (float)gs->advance.x / 64.0f;
        g->u0 = (float)x / (float)aw;
        g->v0 = (float)y / (float)ah;
        g->u1 = (float)(x + w) / (float)aw;
        g->v1 = (float)(y + h) / (float)ah;
        x += w + 1;
        if (h > row_h)
            row_h = h;
    }
    FT_Done_Face(face);
    FT_Done_FreeType(lib);

    glGenTextures(1, &f->tex);
    glBindTexture(GL_TEXTURE_2D, f->tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, aw, ah, 0, GL_RED, GL_UNSIGNED_BYTE, atlas);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    free(atlas);
    return 0;
}

void levr_font_free(LevrFont *f)
{
    if (f->tex)
        glDeleteTextures(1, &f->tex);
    f->tex = 0;
}

float levr_font_width(const LevrFont *f, const char *s)
{
    float w = 0;
    for (; *s; s++) {
        int c = (unsigned char)*s - LEVR_GLYPH_FIRST;
        if (c >= 0 && c < LEVR_GLYPH_COUNT)
            w += f->g[c].advance;
    }
    return w;
}
