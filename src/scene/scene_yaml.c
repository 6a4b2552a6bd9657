/* Scene loading: scalars, setting one key from a YAML node, walking the tree,
 * and --set overrides (see scene_internal.h). */
#include "scene/scene_internal.h"

#include "util/util_csvread.h"
#include "util/util_yaml.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- scalars ------------------------------------------------------------ */

const char *levs_stext(const yaml_node_t *n)
{
    return (const char *)n->data.scalar.value;
}

static bool is_plain(const yaml_node_t *n)
{
    return n->type == YAML_SCALAR_NODE && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
}

bool levs_is_null(const yaml_node_t *n)
{
    if (!is_plain(n))
        return false;
    const char *s = levs_stext(n);
    return !*s || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") || !strcmp(s, "NULL");
}

/* How a value reads in "(got ...)": plain scalars as written, quoted ones in
 * quotes (a quoted "3" is a string), collections by their kind. */
static const char *got(const yaml_node_t *n, char *buf, size_t size)
{
    if (n->type == YAML_MAPPING_NODE)
        return "a mapping";
    if (n->type == YAML_SEQUENCE_NODE)
        return "a sequence";
    if (levs_is_null(n))
        return "null";
    const char *s = levs_stext(n);
    const char *q = is_plain(n) ? "" : "\"";
    if (strlen(s) > 60)
        snprintf(buf, size, "%s%.57s...%s", q, s, q);
    else
        snprintf(buf, size, "%s%s%s", q, s, q);
    return buf;
}

/* Plain-scalar number.  0 ok, 1 not a number, 2 not finite. */
static int parse_num(const yaml_node_t *n, double *x)
{
    if (!is_plain(n) || levs_is_null(n))
        return 1;
    const char *s = levs_stext(n);
    const char *t = (*s == '+' || *s == '-') ? s + 1 : s;
    if (!strcmp(t, ".inf") || !strcmp(t, ".Inf") || !strcmp(t, ".INF") ||
        !strcmp(t, ".nan") || !strcmp(t, ".NaN") || !strcmp(t, ".NAN"))
        return 2;
    return lev_csvread_number(s, x);
}

static int parse_bool(const yaml_node_t *n, bool *b)
{
    if (!is_plain(n))
        return 1;
    const char *s = levs_stext(n);
    if (!strcmp(s, "true") || !strcmp(s, "True") || !strcmp(s, "TRUE")) {
        *b = true;
        return 0;
    }
    if (!strcmp(s, "false") || !strcmp(s, "False") || !strcmp(s, "FALSE")) {
        *b = false;
        return 0;
    }
    return 1;
}

static const char *kind_name(const yaml_node_t *n)
{
    return n->type == YAML_MAPPING_NODE ? "a mapping" : "a sequence";
}

/* A number for row r from node n, with the messages for every wrong kind. */
static int get_num(Ctx *c, const KeyRow *r, const yaml_node_t *n, const char *what, double *x)
{
    char b[80];
    if (n->type != YAML_SCALAR_NODE)
        return levs_vfail(c, n, r->name, "must be %s, not %s", what, kind_name(n));
    int e = parse_num(n, x);
    if (e == 2)
        return levs_vfail(c, n, r->name, "must be a finite number (got %s)", got(n, b, sizeof b));
    if (e == 1 && !is_plain(n))
        return levs_vfail(c, n, r->name, "must be %s, not a string (got %s)", what, got(n, b, sizeof b));
    if (e == 1)
        return levs_vfail(c, n, r->name, "must be %s (got %s)", what, got(n, b, sizeof b));
    return 0;
}

/* ---- setting one key ---------------------------------------------------- */

static int set_pairs(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (n->type != YAML_SEQUENCE_NODE)
        return levs_vfail(c, n, r->name, "must be a list of %s pairs (got %s)", r->choices, got(n, b, sizeof b));
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    LevPair *list = count ? calloc((size_t)count, sizeof *list) : NULL;
    /* the line of each pair, for the cross-checks (the file only) */
    int *lines = count && !c->in_set ? calloc((size_t)count, sizeof *lines) : NULL;
    if (count && (!list || (!c->in_set && !lines))) {
        free(list);
        free(lines);
        return levs_vfail(c, n, r->name, "out of memory");
    }
    const char *first = (r->flags & F_T_POSITIVE) ? "duration" : "time";
    for (int i = 0; i < count; i++) {
        yaml_node_t *e = yaml_document_get_node(d, n->data.sequence.items.start[i]);
        double v[2];
        bool ok = e && e->type == YAML_SEQUENCE_NODE &&
                  e->data.sequence.items.top - e->data.sequence.items.start == 2;
        for (int j = 0; ok && j < 2; j++) {
            yaml_node_t *s = yaml_document_get_node(d, e->data.sequence.items.start[j]);
            int pe = s ? parse_num(s, &v[j]) : 1;
            if (pe == 2) {
                free(list);
                free(lines);
                return levs_vfail(c, s, r->name, "element %d: must be finite numbers (got %s)", i + 1,
                             got(s, b, sizeof b));
            }
            ok = (pe == 0);
        }
        if (!ok) {
            free(list);
            free(lines);
            return levs_vfail(c, e ? e : n, r->name, "element %d must be a %s pair of numbers (got %s)",
                         i + 1, r->choices, e ? got(e, b, sizeof b) : "nothing");
        }
        const char *bad = NULL;
        if ((r->flags & F_T_POSITIVE) && !(v[0] > 0))
            bad = "must be > 0";
        else if ((r->flags & (F_T_STRICT | F_T_NONDECR)) && !(v[0] >= 0))
            bad = "must be >= 0";
        if (bad) {
            free(list);
            free(lines);
            return levs_vfail(c, e, r->name, "element %d: %s %s (got %g)", i + 1, first, bad, v[0]);
        }
        if (i > 0 && (((r->flags & F_T_STRICT) && !(v[0] > list[i - 1].t)) ||
                      ((r->flags & F_T_NONDECR) && !(v[0] >= list[i - 1].t)))) {
            double prev = list[i - 1].t;
            free(list);
            free(lines);
            return levs_vfail(c, e, r->name, "element %d: times must be %s (got %g after %g)", i + 1,
                         (r->flags & F_T_STRICT) ? "strictly increasing" : "non-decreasing", v[0], prev);
        }
        list[i].t = v[0];
        list[i].value = v[1];
        if (lines)
            lines[i] = (int)e->start_mark.line + 1;
    }
    char *base = (char *)c->m;
    LevPair **dst = (LevPair **)(base + r->off);
    free(*dst);
    *dst = list;
    RowSrc *src = &c->src[r - levs_rows];
    free(src->elem_line);
    src->elem_line = lines;
    *(int *)(base + r->off2) = count;
    return 0;
}

static int set_numlist(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (n->type != YAML_SEQUENCE_NODE)
        return levs_vfail(c, n, r->name, "must be a list of %d %s %d numbers (got %s)", r->nmin,
                     r->nmax == r->nmin + 1 ? "or" : "to", r->nmax, got(n, b, sizeof b));
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count < r->nmin || count > r->nmax)
        return levs_vfail(c, n, r->name, "must have %d %s %d entries (got %d)", r->nmin,
                     r->nmax == r->nmin + 1 ? "or" : "to", r->nmax, count);
    double v[16];   /* nmax <= 16 for every K_NUMLIST row */
    if (count > 16)
        return levs_vfail(c, n, r->name, "too many entries (got %d)", count);
    for (int i = 0; i < count; i++) {
        yaml_node_t *e = yaml_document_get_node(d, n->data.sequence.items.start[i]);
        if (get_num(c, r, e, "a number", &v[i]) < 0)
            return -1;
        char rb[80];
        const char *bad = levs_range_text(r, v[i], rb, sizeof rb);
        if (bad)
            return levs_vfail(c, e, r->name, "element %d %s (got %s)", i + 1, bad, got(e, b, sizeof b));
    }
    char *base = (char *)c->m;
    memcpy(base + r->off, v, (size_t)count * sizeof v[0]);
    *(int *)(base + r->off2) = count;
    return 0;
}

/* input.params: {kp: 1.5, ki: 1} -> "kp=1.5 ki=1" (file order, one space,
 * %.17g so that the plugin reads back the very doubles of the scene). At most
 * LEVS_MAX_PARAMS entries, checked before any work (the duplicate check below
 * compares each name with those before it). */
static int set_params(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (n->type != YAML_MAPPING_NODE && !levs_is_null(n))
        return levs_vfail(c, n, r->name, "must be a mapping of names to numbers (got %s)",
                          got(n, b, sizeof b));
    if (n->type == YAML_MAPPING_NODE &&
        n->data.mapping.pairs.top - n->data.mapping.pairs.start > LEVS_MAX_PARAMS)
        return levs_vfail(c, n, r->name, "at most %d parameters (got %ld)", LEVS_MAX_PARAMS,
                          (long)(n->data.mapping.pairs.top - n->data.mapping.pairs.start));
    size_t cap = 64, len = 0;
    char *out = malloc(cap);
    if (!out)
        return levs_vfail(c, n, r->name, "out of memory");
    out[0] = '\0';
    if (n->type == YAML_MAPPING_NODE) {
        for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
            yaml_node_t *k = yaml_document_get_node(d, p->key);
            yaml_node_t *v = yaml_document_get_node(d, p->value);
            const char *ks = k && k->type == YAML_SCALAR_NODE ? levs_stext(k) : "";
            if (!*ks || strpbrk(ks, " \t\n=@")) {
                free(out);
                return levs_vfail(c, k ? k : n, r->name, "parameter names must be words without "
                                  "spaces or '=' (got %s)", k ? got(k, b, sizeof b) : "nothing");
            }
            for (yaml_node_pair_t *q = n->data.mapping.pairs.start; q < p; q++) {
                yaml_node_t *k2 = yaml_document_get_node(d, q->key);
                if (k2 && k2->type == YAML_SCALAR_NODE && !strcmp(levs_stext(k2), ks)) {
                    free(out);
                    return levs_vfail(c, k, r->name, "duplicate parameter %s", ks);
                }
            }
            double x;
            int e = v && v->type == YAML_SCALAR_NODE ? parse_num(v, &x) : 1;
            const char *word = e != 0 && v && v->type == YAML_SCALAR_NODE &&
                               levs_param_word(levs_stext(v)) ? levs_stext(v) : NULL;
            if (e != 0 && !word) {
                free(out);
                return levs_vfail(c, v ? v : n, r->name, "%s: must be a finite number or one of "
                                  "%s (got %s)", ks, LEVS_PARAM_WORDS, v ? got(v, b, sizeof b)
                                  : "nothing");
            }
            char item[320];
            /* a word is kept as @word until every key is known (levs_resolve_hover) */
            int w = word ? snprintf(item, sizeof item, "%s%s=@%s", len ? " " : "", ks, word)
                         : snprintf(item, sizeof item, "%s%s=%.17g", len ? " " : "", ks, x);
            if (w < 0 || (size_t)w >= sizeof item) {
                free(out);
                return levs_vfail(c, k, r->name, "parameter name too long");
            }
            if (len + (size_t)w + 1 > cap) {
                cap = 2 * (len + (size_t)w + 1);
                char *o2 = realloc(out, cap);
                if (!o2) {
                    free(out);
                    return levs_vfail(c, n, r->name, "out of memory");
                }
                out = o2;
            }
            memcpy(out + len, item, (size_t)w + 1);
            len += (size_t)w;
        }
    }
    char **dst = (char **)((char *)c->m + r->off);
    free(*dst);
    *dst = out;
    return 0;
}

/* input.command: [python3, ctrl.py] -> a NULL-terminated argv. */
static int set_strlist(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (n->type != YAML_SEQUENCE_NODE)
        return levs_vfail(c, n, r->name, "must be a list of strings, the program and its arguments "
                          "(got %s)", got(n, b, sizeof b));
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count < 1)
        return levs_vfail(c, n, r->name, "must name a program (got an empty list)");
    char **argv = calloc((size_t)count + 1, sizeof *argv);
    if (!argv)
        return levs_vfail(c, n, r->name, "out of memory");
    for (int i = 0; i < count; i++) {
        yaml_node_t *e = yaml_document_get_node(d, n->data.sequence.items.start[i]);
        if (!e || e->type != YAML_SCALAR_NODE || (i == 0 && !*levs_stext(e))) {
            for (int j = 0; j < i; j++)
                free(argv[j]);
            free(argv);
            return levs_vfail(c, e ? e : n, r->name, "element %d must be a %s (got %s)", i + 1,
                              i == 0 ? "program name" : "string", e ? got(e, b, sizeof b) : "nothing");
        }
        argv[i] = strdup(levs_stext(e));
        if (!argv[i]) {
            for (int j = 0; j < i; j++)
                free(argv[j]);
            free(argv);
            return levs_vfail(c, n, r->name, "out of memory");
        }
    }
    char *base = (char *)c->m;
    char ***dst = (char ***)(base + r->off);
    int *nold = (int *)(base + r->off2);
    for (int j = 0; j < *nold; j++)
        free((*dst)[j]);
    free(*dst);
    *dst = argv;
    *nold = count;
    return 0;
}

/* A list of strings (expect:), each kept with its line in the file. */
static int set_textlist(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (levs_is_null(n)) {
        lev_textlist_free((LevTextList *)((char *)c->m + r->off));
        return 0;
    }
    if (n->type != YAML_SEQUENCE_NODE)
        return levs_vfail(c, n, r->name, "must be a list of strings (got %s)", got(n, b, sizeof b));
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    LevTextList l = {0};
    if (count > 0) {
        l.text = calloc((size_t)count, sizeof *l.text);
        l.line = calloc((size_t)count, sizeof *l.line);
        if (!l.text || !l.line) {
            free(l.text);
            free(l.line);
            return levs_vfail(c, n, r->name, "out of memory");
        }
    }
    for (int i = 0; i < count; i++) {
        yaml_node_t *e = yaml_document_get_node(d, n->data.sequence.items.start[i]);
        if (!e || e->type != YAML_SCALAR_NODE || levs_is_null(e)) {
            lev_textlist_free(&l);
            return levs_vfail(c, e ? e : n, r->name, "element %d must be a string (got %s)", i + 1,
                              e ? got(e, b, sizeof b) : "nothing");
        }
        l.text[i] = strdup(levs_stext(e));
        l.line[i] = c->in_set ? 0 : (int)e->start_mark.line + 1;
        l.n = i + 1;
        if (!l.text[i]) {
            lev_textlist_free(&l);
            return levs_vfail(c, n, r->name, "out of memory");
        }
    }
    LevTextList *dst = (LevTextList *)((char *)c->m + r->off);
    lev_textlist_free(dst);
    *dst = l;
    return 0;
}

/* Index of `s` in "a|b|c", or -1. */
static int choice_index(const char *choices, const char *s)
{
    size_t n = strlen(s);
    int i = 0;
    for (const char *p = choices; *p; i++) {
        const char *bar = strchr(p, '|');
        size_t len = bar ? (size_t)(bar - p) : strlen(p);
        if (len == n && strncmp(p, s, n) == 0)
            return i;
        if (!bar)
            break;
        p = bar + 1;
    }
    return -1;
}

int levs_apply_preset(Ctx *c, const KeyRow *r, const yaml_node_t *n)
{
    char b[80], cl[200];
    if (n->type != YAML_SCALAR_NODE || levs_is_null(n) || choice_index(r->choices, levs_stext(n)) < 0)
        return levs_vfail(c, n, r->name, "unknown preset; known: %s (got %s)",
                     levs_choice_list(r->choices, cl, sizeof cl), got(n, b, sizeof b));
    lev_params_preset(levs_stext(n), &c->m->p);   /* a known name (checked above) */
    lev_sensor_preset(levs_stext(n), &c->m->sensor);
    snprintf(c->m->preset, sizeof c->m->preset, "%s", levs_stext(n));
    return 0;
}

/* An integer key: in its range (or one of its choices), a whole number.  0,
 * or -1 with the message (levs_vfail). */
static int set_int(Ctx *c, const KeyRow *r, yaml_node_t *n)
{
    char *base = (char *)c->m;
    char b[80], rb[120];
    double x;
    if (get_num(c, r, n, "an integer", &x) < 0)
        return -1;
    /* out of range first: 1e9 is an integer, but not a width */
    const char *bad = r->choices ? NULL : levs_range_text(r, x, rb, sizeof rb);
    if (bad)
        return levs_vfail(c, n, r->name, "%s (got %s)", bad, got(n, b, sizeof b));
    char *end;
    errno = 0;
    long v = strtol(levs_stext(n), &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return levs_vfail(c, n, r->name, "must be an integer (got %s)", got(n, b, sizeof b));
    if (r->choices && choice_index(r->choices, levs_stext(n)) < 0)
        return levs_vfail(c, n, r->name, "must be %s (got %s)", levs_choice_list(r->choices, rb, sizeof rb),
                     got(n, b, sizeof b));
    bad = levs_range_text(r, (double)v, rb, sizeof rb);
    if (bad)
        return levs_vfail(c, n, r->name, "%s (got %s)", bad, got(n, b, sizeof b));
    *(int *)(base + r->off) = (int)v;
    return 0;
}

/* A 64-bit unsigned key (a seed): a whole number in [0, 2^64).  0, or -1
 * with the message (levs_vfail). */
static int set_u64(Ctx *c, const KeyRow *r, yaml_node_t *n)
{
    char *base = (char *)c->m;
    char b[80];
    double x;
    if (get_num(c, r, n, "an integer", &x) < 0)
        return -1;
    const char *s = levs_stext(n);
    if (x < 0)
        return levs_vfail(c, n, r->name, "must be >= 0 (got %s)", got(n, b, sizeof b));
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (*end != '\0' || *s == '-')
        return levs_vfail(c, n, r->name, "must be an integer (got %s)", got(n, b, sizeof b));
    if (errno == ERANGE)
        return levs_vfail(c, n, r->name, "must be < 2^64 (got %s)", got(n, b, sizeof b));
    *(uint64_t *)(base + r->off) = (uint64_t)v;
    return 0;
}

/* A choice key: one of its words (or a bool alias), handed to the row's
 * set_choice with its text.  0, or -1 with the message (levs_vfail). */
static int set_choice(Ctx *c, const KeyRow *r, yaml_node_t *n)
{
    char b[80], rb[120];
    bool v;
    if (n->type != YAML_SCALAR_NODE)
        return levs_vfail(c, n, r->name, "must be %s, not %s", levs_choice_list(r->choices, rb, sizeof rb),
                     kind_name(n));
    int i = choice_index(r->choices, levs_stext(n));
    if (i < 0 && (r->flags & F_BOOL_ALIAS) && parse_bool(n, &v) == 0)
        i = v ? 0 : levs_choice_count(r->choices) - 1;
    if (i < 0 || levs_is_null(n))
        return levs_vfail(c, n, r->name, "must be %s (got %s)", levs_choice_list(r->choices, rb, sizeof rb),
                     got(n, b, sizeof b));
    /* the text of the choice itself (a bool alias names no choice) */
    char name[64];
    const char *p = r->choices;
    for (int k = 0; k < i; k++)
        p = strchr(p, '|') + 1;
    size_t len = strcspn(p, "|");
    snprintf(name, sizeof name, "%.*s", (int)len, p);
    r->set_choice(c->m, i, name);
    return 0;
}

/* A file name key: a path written in the scene file is relative to the
 * scene's folder (one given with --set, or an absolute one, is taken as it
 * is); the new copy replaces the old one.  0, or -1 with the message
 * (levs_vfail). */
static int set_path(Ctx *c, const KeyRow *r, yaml_node_t *n)
{
    char *base = (char *)c->m;
    char b[80];
    if (n->type != YAML_SCALAR_NODE)
        return levs_vfail(c, n, r->name, "must be a file name, not %s", kind_name(n));
    const char *s = levs_stext(n);
    if (levs_is_null(n) || !*s)
        return levs_vfail(c, n, r->name, "must be a file name (got %s)", got(n, b, sizeof b));
    /* relative to the scene's folder when written in the file */
    const char *dir = (c->in_set || s[0] == '/') ? "" : c->dir;
    size_t len = strlen(dir) + 1 + strlen(s) + 1;
    char *path = malloc(len);
    if (!path)
        return levs_vfail(c, n, r->name, "out of memory");
    bool sep = *dir && dir[strlen(dir) - 1] != '/';
    snprintf(path, len, "%s%s%s", dir, sep ? "/" : "", s);
    char **dst = (char **)(base + r->off);
    free(*dst);
    *dst = path;
    return 0;
}

static int set_row(Ctx *c, size_t ri, yaml_document_t *d, yaml_node_t *n)
{
    const KeyRow *r = &levs_rows[ri];
    char *base = (char *)c->m;
    char b[80], rb[120];
    switch (r->kind) {
    case K_PRESET:
        break;   /* applied before every other key (preset_pass) */
    case K_NUM: {
        bool *hover = (r->flags & F_HOVER) ? (bool *)(base + r->off2) : NULL;
        if (hover && n->type == YAML_SCALAR_NODE && !strcmp(levs_stext(n), "hover")) {
            *hover = true;
            break;
        }
        double x;
        if (get_num(c, r, n, hover ? "a number or hover" : "a number", &x) < 0)
            return -1;
        const char *bad = levs_range_text(r, x, rb, sizeof rb);
        if (bad)
            return levs_vfail(c, n, r->name, "%s (got %s)", bad, got(n, b, sizeof b));
        *(double *)(base + r->off) = x;
        if (hover)
            *hover = false;
        break;
    }
    case K_INT:
        if (set_int(c, r, n) < 0)
            return -1;
        break;
    case K_U64:
        if (set_u64(c, r, n) < 0)
            return -1;
        break;
    case K_BOOL: {
        bool v;
        if (n->type != YAML_SCALAR_NODE)
            return levs_vfail(c, n, r->name, "must be true or false, not %s", kind_name(n));
        if (parse_bool(n, &v))
            return levs_vfail(c, n, r->name, "must be true or false (got %s)", got(n, b, sizeof b));
        *(bool *)(base + r->off) = v;
        break;
    }
    case K_CHOICE:
        if (set_choice(c, r, n) < 0)
            return -1;
        break;
    case K_PATH:
        if (set_path(c, r, n) < 0)
            return -1;
        break;
    case K_PAIRS:
        if (set_pairs(c, r, d, n) < 0)
            return -1;
        break;
    case K_NUMLIST:
        if (set_numlist(c, r, d, n) < 0)
            return -1;
        break;
    case K_PARAMS:
        if (set_params(c, r, d, n) < 0)
            return -1;
        break;
    case K_STRLIST:
        if (set_strlist(c, r, d, n) < 0)
            return -1;
        break;
    case K_TEXTLIST:
        if (set_textlist(c, r, d, n) < 0)
            return -1;
        break;
    }
    c->src[ri].src = c->in_set ? SRC_SET : SRC_FILE;
    c->src[ri].line = c->in_set ? 0 : (int)n->start_mark.line + 1;
    c->src[ri].seq = ++c->seq;
    return 0;
}

/* ---- walking the tree ---------------------------------------------------- */

int levs_walk_mapping(Ctx *c, yaml_document_t *d, yaml_node_t *map, const char *prefix);

/* design.KEY / plant.KEY (and the sections design:, plant:, design.sphere:
 * ...): KEY is a number of the physical parameters (LevParams: motor.*,
 * fan.*, sphere.*, tube.*, gravity), checked as the key itself is; its value
 * is kept aside for one side (scene.c applies it after every other key). */
static int apply_scoped(Ctx *c, yaml_document_t *d, const char *key, const char *inner,
                        int scope, yaml_node_t *key_node, yaml_node_t *v)
{
    const char *side = scope == SCOPE_DESIGN ? "design" : "plant";
    if (!*inner || levs_is_section(inner)) {
        if (levs_is_null(v))
            return 0;
        if (v->type != YAML_MAPPING_NODE) {
            char b[80];
            return levs_vfail(c, v, key, "must be a mapping of physical parameters such as "
                              "sphere: {mass: 0.002} (got %s)", got(v, b, sizeof b));
        }
        return levs_walk_mapping(c, d, v, key);
    }
    int ri = levs_find_row(inner);
    const size_t p0 = offsetof(LevModel, p);
    if (ri < 0 || levs_rows[ri].kind != K_NUM || levs_rows[ri].off < p0 ||
        levs_rows[ri].off >= p0 + sizeof(LevParams))
        return levs_vfail(c, key_node ? key_node : v, key, "unknown key (%s: takes the numbers "
                          "of motor, fan, sphere, tube and gravity)", side);
    if (c->n_scoped >= LEVS_MAX_SCOPED)
        return levs_vfail(c, v, key, "more than %d design./plant. values", LEVS_MAX_SCOPED);
    /* parse and check it as the key itself, then put the plant back */
    double *field = (double *)((char *)c->m + levs_rows[ri].off);
    double keep = *field;
    RowSrc src = c->src[ri];
    int rc = set_row(c, (size_t)ri, d, v);
    double x = *field;
    *field = keep;
    c->src[ri] = src;
    if (rc < 0)
        return -1;
    c->scoped[c->n_scoped++] = (Scoped){scope, levs_rows[ri].off - p0, x};
    return 0;
}

bool levs_key_is_param(const char *key)
{
    int ri = levs_find_row(key);
    const size_t p0 = offsetof(LevModel, p);
    return ri >= 0 && levs_rows[ri].kind == K_NUM && levs_rows[ri].off >= p0 &&
           levs_rows[ri].off < p0 + sizeof(LevParams);
}

/* Apply value node v to the dotted key `key` (a key of the table or a section). */
static int apply(Ctx *c, yaml_document_t *d, const char *key, yaml_node_t *key_node, yaml_node_t *v)
{
    for (int s = SCOPE_DESIGN; s <= SCOPE_PLANT; s++) {
        const char *w = s == SCOPE_DESIGN ? "design" : "plant";
        size_t n = strlen(w);
        if (!strncmp(key, w, n) && (key[n] == '\0' || key[n] == '.'))
            return apply_scoped(c, d, key, key[n] ? key + n + 1 : "", s, key_node, v);
    }
    int ri = levs_find_row(key);
    if (ri >= 0)
        return set_row(c, (size_t)ri, d, v);
    if (levs_is_section(key)) {
        if (levs_is_null(v))
            return 0;   /* "motor:" with every key commented out */
        if (v->type != YAML_MAPPING_NODE) {
            char b[80];
            return levs_vfail(c, v, key, "must be a mapping of %s.* keys (got %s)", key, got(v, b, sizeof b));
        }
        return levs_walk_mapping(c, d, v, key);
    }
    return levs_vfail(c, key_node ? key_node : v, key, "unknown key");
}

int levs_walk_mapping(Ctx *c, yaml_document_t *d, yaml_node_t *map, const char *prefix)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key);
        yaml_node_t *v = yaml_document_get_node(d, p->value);
        if (!k || !v || k->type != YAML_SCALAR_NODE || levs_is_null(k))
            return levs_vfail(c, k ? k : map, prefix ? prefix : "scene", "keys must be names");
        const char *ks = levs_stext(k);
        char key[256];
        if ((size_t)snprintf(key, sizeof key, "%s%s%s", prefix ? prefix : "", prefix ? "." : "", ks)
            >= sizeof key)
            return levs_vfail(c, k, prefix ? prefix : "scene", "key too long");
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *k2 = yaml_document_get_node(d, q->key);
            if (k2 && k2->type == YAML_SCALAR_NODE && !strcmp(levs_stext(k2), ks))
                return levs_vfail(c, k, key, "duplicate key (first at line %d)", (int)k2->start_mark.line + 1);
        }
        if (strchr(ks, '.') && !c->in_set) {
            /* dotted names are for --set; files nest */
            if (levs_find_row(key) >= 0 || levs_is_section(key)) {
                char sect[256];
                snprintf(sect, sizeof sect, "%.*s", (int)strcspn(ks, "."), ks);
                return levs_vfail(c, k, key, "unknown key (in a file, nest it: %s: {%s: ...})", sect,
                             ks + strlen(sect) + 1);
            }
            return levs_vfail(c, k, key, "unknown key");
        }
        if (apply(c, d, key, k, v) < 0)
            return -1;
    }
    return 0;
}

/* A message of the loader at line (a file) or about override set_key. */
static int load_fail(Ctx *c, const char *set_key, int line, const char *fmt, const char *arg)
{
    if (set_key)
        return levs_report(c, NULL, 0, set_key, fmt, arg);
    return levs_report(c, c->name, line, NULL, fmt, arg);
}

/* Load one YAML document from text.  Returns 0 with *doc loaded (root may be
 * NULL: an empty text), or -1 after a message.  For a file (c->in_set false)
 * the message names the file and line; for an override, `--set KEY:`.
 * The loader (util_yaml.h) refuses, at the first event past it: nesting
 * deeper than LEVS_MAX_DEPTH (libyaml's scanner costs time quadratic in the
 * depth of flow collections, and a scene nests four levels at most), more
 * than LEVS_MAX_NODES nodes (a document node costs about 170 bytes: 16 MB of
 * "1," would take 1.2 GB), an explicit tag (`!!python/object:...`: a scene
 * has no typed values, and a silently ignored tag would change nothing the
 * user can see), a scalar with a NUL character (C strings would end there:
 * "duration\0evil" would read as duration) and a second document. */
int levs_load_doc(Ctx *c, const char *text, size_t len, const char *set_key, yaml_document_t *doc)
{
    LevYamlError e;
    char lim[64];
    switch (lev_yaml_load(text, len, LEVS_MAX_DEPTH, LEVS_MAX_NODES, doc, &e)) {
    case LEV_YAML_SCAN_OK:
        return 0;
    case LEV_YAML_SCAN_SYNTAX:
        return load_fail(c, set_key, e.line, "YAML syntax error: %s", e.problem);
    case LEV_YAML_SCAN_NOMEM:
        return levs_report(c, c->name, 0, NULL, "out of memory");
    case LEV_YAML_SCAN_DEEP:
        snprintf(lim, sizeof lim, "%d", LEVS_MAX_DEPTH);
        return load_fail(c, set_key, e.line, "YAML nested deeper than %s levels; a scene nests 4",
                         lim);
    case LEV_YAML_SCAN_NUL:
        return load_fail(c, set_key, e.line, "a string with a NUL character (\\0)%s is not allowed",
                         "");
    case LEV_YAML_SCAN_TAG:
        return load_fail(c, set_key, e.line,
                         "YAML tag '%s' is not allowed (a scene has no tagged values)", e.tag);
    case LEV_YAML_SCAN_MANY:
        snprintf(lim, sizeof lim, "%d", LEVS_MAX_NODES);
        return load_fail(c, set_key, e.line,
                         "more than %s YAML values; put long inputs in input.file", lim);
    case LEV_YAML_SCAN_MULTI:
        return load_fail(c, set_key, e.line, "more than one YAML document%s",
                         set_key ? "" : "; a scene is one mapping");
    }
    return -1;
}

/* Split "a.b=value": key trimmed into key[], value pointer into *value. */
static int split_override(Ctx *c, const char *ov, char *key, size_t size, const char **value)
{
    const char *eq = strchr(ov, '=');
    if (!eq)
        return levs_report(c, NULL, 0, ov, "expected KEY=VALUE");
    const char *a = ov, *z = eq;
    while (a < z && (*a == ' ' || *a == '\t'))
        a++;
    while (z > a && (z[-1] == ' ' || z[-1] == '\t'))
        z--;
    if (a == z)
        return levs_report(c, NULL, 0, ov, "empty key before '='");
    if ((size_t)(z - a) >= size)
        return levs_report(c, NULL, 0, ov, "key too long");
    memcpy(key, a, (size_t)(z - a));
    key[z - a] = '\0';
    *value = eq + 1;
    return 0;
}

/* Apply one override "a.b=value"; value parsed as YAML.  If only_preset,
 * apply it only when its key is `preset` (the first pass). */
int levs_apply_override(Ctx *c, const char *ov, bool only_preset)
{
    char key[256];
    const char *value = NULL;
    if (only_preset) {
        /* malformed overrides are reported in their turn, after the file's keys */
        const char *a = ov + strspn(ov, " \t");
        if (strncmp(a, "preset", 6) != 0 || a[6 + strspn(a + 6, " \t")] != '=')
            return 0;
    }
    if (split_override(c, ov, key, sizeof key, &value) < 0)
        return -1;
    bool preset = !strcmp(key, "preset");
    if (only_preset != preset)
        return 0;
    yaml_document_t doc;
    if (levs_load_doc(c, value, strlen(value), key, &doc) < 0)
        return -1;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    int rc;
    if (!root) {
        rc = levs_report(c, NULL, 0, key, "missing value after '='");
    } else if (preset) {
        rc = levs_apply_preset(c, &levs_rows[levs_find_row("preset")], root);
        if (rc == 0) {
            size_t ri = (size_t)levs_find_row("preset");
            c->src[ri].src = SRC_SET;
            c->src[ri].seq = ++c->seq;
        }
    } else {
        rc = apply(c, &doc, key, NULL, root);
    }
    yaml_document_delete(&doc);
    return rc;
}
