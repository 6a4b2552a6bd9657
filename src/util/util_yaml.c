/* The YAML loader (util_yaml.h): libyaml's events, checked one by one and
 * built into a yaml_document_t with libyaml's document API. */
#define _GNU_SOURCE /* tdestroy */
#include "util/util_yaml.h"

#include <search.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An anchor of the document: its name and its node. */
typedef struct {
    char *name;
    int id;
} Anchor;

/* The load in progress.  docs: documents started (the first is built, the
 * rest only checked); open[0..depth) the open collections' node ids, key[]
 * per open mapping the key node that waits for its value (0: none). */
typedef struct {
    yaml_document_t *doc;
    LevYamlError *err;
    long max_depth, max_nodes;
    long depth, nodes;
    int docs;
    int extra_line;     /* line of the second document's first node */
    int *open, *key;
    void *anchors;      /* tsearch tree of Anchor */
} Load;

static int anchor_cmp(const void *a, const void *b)
{
    return strcmp(((const Anchor *)a)->name, ((const Anchor *)b)->name);
}

static void anchor_free(void *a)
{
    free(((Anchor *)a)->name);
    free(a);
}

static LevYamlScan syntax(Load *l, const char *problem, const yaml_mark_t *at)
{
    l->err->problem = problem;
    l->err->line = (int)at->line + 1;
    return LEV_YAML_SCAN_SYNTAX;
}

/* Node id under its parent, the innermost of the `level` open collections:
 * the next item of a sequence, the key or the value of a mapping's next pair;
 * at level 0 it is the root (the document's first node). */
static LevYamlScan attach(Load *l, long level, int id)
{
    if (level == 0)
        return LEV_YAML_SCAN_OK;
    int parent = l->open[level - 1];
    int *key = &l->key[level - 1];
    int ok;
    if (l->doc->nodes.start[parent - 1].type == YAML_SEQUENCE_NODE) {
        ok = yaml_document_append_sequence_item(l->doc, parent, id);
    } else if (*key == 0) {
        *key = id;
        ok = 1;
    } else {
        ok = yaml_document_append_mapping_pair(l->doc, parent, *key, id);
        *key = 0;
    }
    return ok ? LEV_YAML_SCAN_OK : LEV_YAML_SCAN_NOMEM;
}

/* Record anchor name (may be NULL) for node id; a second anchor of the same
 * name is refused as libyaml's loader refuses it. */
static LevYamlScan anchor_add(Load *l, const yaml_char_t *name, int id, const yaml_mark_t *at)
{
    if (!name)
        return LEV_YAML_SCAN_OK;
    Anchor *a = malloc(sizeof *a);
    if (!a || !(a->name = strdup((const char *)name))) {
        free(a);
        return LEV_YAML_SCAN_NOMEM;
    }
    a->id = id;
    Anchor **slot = tsearch(a, &l->anchors, anchor_cmp);
    if (!slot) {
        anchor_free(a);
        return LEV_YAML_SCAN_NOMEM;
    }
    if (*slot != a) {
        anchor_free(a);
        return syntax(l, "found duplicate anchor", at);
    }
    return LEV_YAML_SCAN_OK;
}

/* Add the node of a scalar or collection start event ev to the document,
 * with the event's marks, its anchor and its place under its parent. */
static LevYamlScan build_node(Load *l, const yaml_event_t *ev)
{
    const yaml_char_t *anchor;
    int id;
    switch (ev->type) {
    case YAML_SCALAR_EVENT:
        id = yaml_document_add_scalar(l->doc, NULL, ev->data.scalar.value,
                                      (int)ev->data.scalar.length, ev->data.scalar.style);
        anchor = ev->data.scalar.anchor;
        break;
    case YAML_SEQUENCE_START_EVENT:
        id = yaml_document_add_sequence(l->doc, NULL, ev->data.sequence_start.style);
        anchor = ev->data.sequence_start.anchor;
        break;
    default:
        id = yaml_document_add_mapping(l->doc, NULL, ev->data.mapping_start.style);
        anchor = ev->data.mapping_start.anchor;
        break;
    }
    if (!id)
        return LEV_YAML_SCAN_NOMEM;
    yaml_node_t *n = &l->doc->nodes.start[id - 1];
    n->start_mark = ev->start_mark;
    n->end_mark = ev->end_mark;
    bool collection = ev->type != YAML_SCALAR_EVENT;
    LevYamlScan rc = anchor_add(l, anchor, id, &ev->start_mark);
    if (rc == LEV_YAML_SCAN_OK)   /* check() has counted a collection in depth already */
        rc = attach(l, collection ? l->depth - 1 : l->depth, id);
    if (rc == LEV_YAML_SCAN_OK && collection) {
        l->open[l->depth - 1] = id;
        l->key[l->depth - 1] = 0;
    }
    return rc;
}

/* An alias: its anchor's node, placed again. */
static LevYamlScan build_alias(Load *l, const yaml_event_t *ev)
{
    Anchor want = {(char *)ev->data.alias.anchor, 0};
    Anchor **hit = tfind(&want, &l->anchors, anchor_cmp);
    if (!hit)
        return syntax(l, "found undefined alias", &ev->start_mark);
    return attach(l, l->depth, (*hit)->id);
}

/* The checks of one event, in the documented order; the depth is counted
 * here (collection start and end). */
static LevYamlScan check(Load *l, const yaml_event_t *ev)
{
    const yaml_char_t *tag = NULL;
    switch (ev->type) {
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT:
        tag = ev->type == YAML_SEQUENCE_START_EVENT ? ev->data.sequence_start.tag
                                                     : ev->data.mapping_start.tag;
        l->nodes++;
        if (++l->depth > l->max_depth)
            return LEV_YAML_SCAN_DEEP;
        break;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
        l->depth--;
        break;
    case YAML_SCALAR_EVENT:
        tag = ev->data.scalar.tag;
        l->nodes++;
        if (memchr(ev->data.scalar.value, '\0', ev->data.scalar.length))
            return LEV_YAML_SCAN_NUL;
        break;
    default:
        break;
    }
    if (tag) {
        snprintf(l->err->tag, sizeof l->err->tag, "%s", (const char *)tag);
        return LEV_YAML_SCAN_TAG;
    }
    return l->nodes > l->max_nodes ? LEV_YAML_SCAN_MANY : LEV_YAML_SCAN_OK;
}

/* One event: checked, then (in the first document) built. */
static LevYamlScan step(Load *l, const yaml_event_t *ev)
{
    if (ev->type == YAML_DOCUMENT_START_EVENT) {
        if (++l->docs > 1)
            return LEV_YAML_SCAN_OK;
        if (!yaml_document_initialize(l->doc, ev->data.document_start.version_directive,
                                      ev->data.document_start.tag_directives.start,
                                      ev->data.document_start.tag_directives.end,
                                      ev->data.document_start.implicit, 1)) {
            l->docs = 0;   /* nothing to delete */
            return LEV_YAML_SCAN_NOMEM;
        }
        l->doc->start_mark = ev->start_mark;
        return LEV_YAML_SCAN_OK;
    }
    LevYamlScan rc = check(l, ev);
    if (rc != LEV_YAML_SCAN_OK)
        return rc;
    bool node = ev->type == YAML_SCALAR_EVENT || ev->type == YAML_ALIAS_EVENT ||
                ev->type == YAML_SEQUENCE_START_EVENT || ev->type == YAML_MAPPING_START_EVENT;
    if (l->docs > 1) {
        if (node && !l->extra_line)
            l->extra_line = (int)ev->start_mark.line + 1;
        return LEV_YAML_SCAN_OK;
    }
    switch (ev->type) {
    case YAML_ALIAS_EVENT:
        return build_alias(l, ev);
    case YAML_SCALAR_EVENT:
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT:
        return build_node(l, ev);
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
        /* check() already closed it: open[depth] is the collection ending */
        l->doc->nodes.start[l->open[l->depth] - 1].end_mark = ev->end_mark;
        return LEV_YAML_SCAN_OK;
    case YAML_DOCUMENT_END_EVENT:
        l->doc->end_implicit = ev->data.document_end.implicit;
        l->doc->end_mark = ev->end_mark;
        return LEV_YAML_SCAN_OK;
    default:
        return LEV_YAML_SCAN_OK;
    }
}

/* The event loop over the whole stream; *line follows the events. */
static LevYamlScan run(Load *l, yaml_parser_t *ps)
{
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(ps, &ev))
            return syntax(l, ps->problem ? ps->problem : "?", &ps->problem_mark);
        l->err->line = (int)ev.start_mark.line + 1;
        bool end = ev.type == YAML_STREAM_END_EVENT;
        LevYamlScan rc = step(l, &ev);
        yaml_event_delete(&ev);
        if (rc != LEV_YAML_SCAN_OK || end)
            return rc;
    }
}

LevYamlScan lev_yaml_load(const char *text, size_t len, long max_depth, long max_nodes,
                          yaml_document_t *doc, LevYamlError *err)
{
    memset(err, 0, sizeof *err);
    memset(doc, 0, sizeof *doc);
    Load l = {.doc = doc, .err = err, .max_depth = max_depth, .max_nodes = max_nodes};
    /* at most max_depth collections are open at once (check() refuses more) */
    l.open = malloc(sizeof *l.open * (size_t)(max_depth + 1));
    l.key = malloc(sizeof *l.key * (size_t)(max_depth + 1));
    yaml_parser_t ps;
    bool parser = l.open && l.key && yaml_parser_initialize(&ps);
    LevYamlScan rc = LEV_YAML_SCAN_NOMEM;
    if (parser) {
        yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
        rc = run(&l, &ps);
        yaml_parser_delete(&ps);
    }
    if (rc == LEV_YAML_SCAN_OK && l.docs > 1) {
        err->line = l.extra_line ? l.extra_line : err->line;
        rc = LEV_YAML_SCAN_MULTI;
    }
    if (rc == LEV_YAML_SCAN_OK && l.docs == 0 &&
        !yaml_document_initialize(doc, NULL, NULL, NULL, 1, 1))
        rc = LEV_YAML_SCAN_NOMEM;   /* an empty stream: a document without a root */
    if (rc != LEV_YAML_SCAN_OK && l.docs > 0)
        yaml_document_delete(doc);
    tdestroy(l.anchors, anchor_free);
    free(l.open);
    free(l.key);
    return rc;
}
