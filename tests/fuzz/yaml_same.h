/* The reference for the project's YAML loader (src/util/util_yaml.c):
 * libyaml's own loader over the whole stream, and a node-by-node comparison
 * of two documents.  Shared by tests/util/test_yaml.c and the differential
 * fuzzer tests/fuzz/fuzz_yaml.c. */
#ifndef LEV_TEST_YAML_SAME_H
#define LEV_TEST_YAML_SAME_H

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <yaml.h>

/* libyaml's tree of text's first document into *doc, the rest of the stream
 * parsed as yaml_parser_load parses it.  1: the whole stream loaded (*doc to
 * delete) and *n_docs documents in it; 0: libyaml refused it (nothing to
 * delete). */
static int yaml_reference_load(const char *text, size_t len, yaml_document_t *doc, int *n_docs)
{
    yaml_parser_t ps;
    *n_docs = 0;
    if (!yaml_parser_initialize(&ps))
        return 0;
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    int ok = yaml_parser_load(&ps, doc);
    *n_docs = ok && yaml_document_get_root_node(doc) ? 1 : 0;
    while (ok) {
        yaml_document_t more;
        if (!yaml_parser_load(&ps, &more)) {
            yaml_document_delete(doc);
            ok = 0;
            break;
        }
        int empty = !yaml_document_get_root_node(&more);
        yaml_document_delete(&more);
        if (empty)
            break;
        (*n_docs)++;
    }
    yaml_parser_delete(&ps);
    return ok;
}

static int yaml_same_fail(char *why, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, n, fmt, ap);
    va_end(ap);
    return 0;
}

static int yaml_same_mark(const yaml_mark_t *a, const yaml_mark_t *b, const char *what, long id,
                          char *why, size_t n)
{
    if (a->index == b->index && a->line == b->line && a->column == b->column)
        return 1;
    return yaml_same_fail(why, n, "node %ld: %s mark %zu:%zu (%zu) vs %zu:%zu (%zu)", id, what,
                          a->line, a->column, a->index, b->line, b->column, b->index);
}

/* The items or pairs of nodes x and y, which have the same type. */
static int yaml_same_children(const yaml_node_t *x, const yaml_node_t *y, long id, char *why,
                              size_t n)
{
    if (x->type == YAML_SCALAR_NODE) {
        if (x->data.scalar.length != y->data.scalar.length ||
            memcmp(x->data.scalar.value, y->data.scalar.value, x->data.scalar.length) ||
            x->data.scalar.style != y->data.scalar.style)
            return yaml_same_fail(why, n, "node %ld: scalar '%s' vs '%s'", id,
                                  (const char *)x->data.scalar.value,
                                  (const char *)y->data.scalar.value);
        return 1;
    }
    if (x->type == YAML_SEQUENCE_NODE) {
        long k = x->data.sequence.items.top - x->data.sequence.items.start;
        if (k != y->data.sequence.items.top - y->data.sequence.items.start ||
            x->data.sequence.style != y->data.sequence.style ||
            memcmp(x->data.sequence.items.start, y->data.sequence.items.start,
                   sizeof(yaml_node_item_t) * (size_t)k))
            return yaml_same_fail(why, n, "node %ld: sequence items differ", id);
        return 1;
    }
    long k = x->data.mapping.pairs.top - x->data.mapping.pairs.start;
    if (k != y->data.mapping.pairs.top - y->data.mapping.pairs.start ||
        x->data.mapping.style != y->data.mapping.style)
        return yaml_same_fail(why, n, "node %ld: mapping pairs differ", id);
    for (long i = 0; i < k; i++)
        if (x->data.mapping.pairs.start[i].key != y->data.mapping.pairs.start[i].key ||
            x->data.mapping.pairs.start[i].value != y->data.mapping.pairs.start[i].value)
            return yaml_same_fail(why, n, "node %ld: pair %ld differs", id, i);
    return 1;
}

/* Node by node: both loaders number the nodes in the order of the events,
 * so equal ids mean equal structure.  1 when equal, else 0 with why. */
static int yaml_same_tree(yaml_document_t *a, yaml_document_t *b, char *why, size_t n)
{
    long na = a->nodes.top - a->nodes.start, nb = b->nodes.top - b->nodes.start;
    if (na != nb)
        return yaml_same_fail(why, n, "%ld nodes vs %ld", na, nb);
    if (!yaml_same_mark(&a->start_mark, &b->start_mark, "document start", 0, why, n) ||
        !yaml_same_mark(&a->end_mark, &b->end_mark, "document end", 0, why, n))
        return 0;
    for (long i = 0; i < na; i++) {
        const yaml_node_t *x = &a->nodes.start[i], *y = &b->nodes.start[i];
        if (x->type != y->type)
            return yaml_same_fail(why, n, "node %ld: type %d vs %d", i + 1, x->type, y->type);
        if (strcmp((const char *)x->tag, (const char *)y->tag))
            return yaml_same_fail(why, n, "node %ld: tag %s vs %s", i + 1, x->tag, y->tag);
        if (!yaml_same_mark(&x->start_mark, &y->start_mark, "start", i + 1, why, n) ||
            !yaml_same_mark(&x->end_mark, &y->end_mark, "end", i + 1, why, n) ||
            !yaml_same_children(x, y, i + 1, why, n))
            return 0;
    }
    return 1;
}

#endif
