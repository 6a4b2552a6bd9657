/* The loading context's messages and the key table's lookups, shared by the
 * files of src/scene (scene_internal.h): scene.c (entry points),
 * scene_yaml.c (the tree, one key, --set) and scene_check.c (cross-checks)
 * call these, and these call none of them. */
#include "scene/scene_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Write the one message: "FILE:LINE: KEY: text", "FILE: KEY: text" (line 0),
 * "--set KEY: text" (file NULL), "FILE:LINE: text" (key NULL).  Returns -1. */
int levs_report(Ctx *c, const char *file, int line, const char *key, const char *fmt, ...)
{
    if (c->err == NULL || c->err_size == 0 || c->err[0] != '\0')
        return -1;
    char head[700];
    if (file == NULL)
        snprintf(head, sizeof head, "--set %s: ", key ? key : "");
    else if (line > 0 && key)
        snprintf(head, sizeof head, "%s:%d: %s: ", file, line, key);
    else if (line > 0)
        snprintf(head, sizeof head, "%s:%d: ", file, line);
    else if (key)
        snprintf(head, sizeof head, "%s: %s: ", file, key);
    else
        snprintf(head, sizeof head, "%s: ", file);
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    snprintf(c->err, c->err_size, "%s%s", head, body);
    return -1;
}

/* A message about the value node of key `key` (while walking the file or an override). */
int levs_vfail(Ctx *c, const yaml_node_t *n, const char *key, const char *fmt, ...)
{
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    if (c->in_set)
        return levs_report(c, NULL, 0, key, "%s", body);
    return levs_report(c, c->name, (int)n->start_mark.line + 1, key, "%s", body);
}

/* A cross-check message naming row ri wherever its value came from. */
int levs_xfail(Ctx *c, size_t ri, const char *fmt, ...)
{
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    const RowSrc *s = &c->src[ri];
    if (s->src == SRC_SET)
        return levs_report(c, NULL, 0, levs_rows[ri].name, "%s", body);
    return levs_report(c, c->name, s->src == SRC_FILE ? s->line : 0, levs_rows[ri].name, "%s", body);
}

int levs_find_row(const char *name)
{
    for (size_t i = 0; i < levs_n_rows; i++)
        if (strcmp(levs_rows[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* True when `name` is a section: some key starts with "name.". */
bool levs_is_section(const char *name)
{
    size_t n = strlen(name);
    for (size_t i = 0; i < levs_n_rows; i++)
        if (strncmp(levs_rows[i].name, name, n) == 0 && levs_rows[i].name[n] == '.')
            return true;
    return false;
}
