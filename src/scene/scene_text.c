/* The key table's texts for messages and `levitator keys` (scene_internal.h):
 * a row's range as "must be ...", a choice list as "a, b or c".  Used by
 * scene_keys.c and scene_yaml.c; calls neither. */
#include "scene/scene_internal.h"

#include <math.h>
#include <stdio.h>

/* "must be > 0", "must be in [0, 1]", ... for x outside row r's range; NULL if inside. */
const char *levs_range_text(const KeyRow *r, double x, char *buf, size_t size)
{
    bool lo_ok = (r->flags & F_GT_MIN) ? x > r->lo : x >= r->lo;
    bool hi_ok = x <= r->hi;
    if (lo_ok && hi_ok)
        return NULL;
    const char *op = (r->flags & F_GT_MIN) ? ">" : ">=";
    if (isinf(r->hi))
        snprintf(buf, size, "must be %s %g", op, r->lo);
    else if (isinf(r->lo))
        snprintf(buf, size, "must be <= %g", r->hi);
    else if (r->flags & F_GT_MIN)
        snprintf(buf, size, "must be > %g and <= %g", r->lo, r->hi);
    else
        snprintf(buf, size, "must be in [%g, %g]", r->lo, r->hi);
    return buf;
}

int levs_choice_count(const char *choices)
{
    int k = 1;
    for (const char *p = choices; *p; p++)
        k += (*p == '|');
    return k;
}

/* "a, b or c" from "a|b|c". */
const char *levs_choice_list(const char *choices, char *buf, size_t size)
{
    size_t j = 0;
    int last = levs_choice_count(choices) - 1, i = 0;
    for (const char *p = choices; *p && j + 8 < size; p++) {
        if (*p == '|') {
            const char *sep = (++i == last) ? " or " : ", ";
            j += (size_t)snprintf(buf + j, size - j, "%s", sep);
        } else {
            buf[j++] = *p;
        }
    }
    buf[j < size ? j : size - 1] = '\0';
    return buf;
}
