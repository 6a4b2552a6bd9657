/* The one YAML loader of the scene loader (src/scene/scene_yaml.c) and the
 * sweep loader (src/batch/batch_sweep.c): it walks libyaml's events once,
 * checks each event as it comes and builds the document tree from the events
 * it has checked.  libyaml's scanner costs time quadratic in the depth of
 * flow collections and a document node about 170 bytes, so a text is refused
 * at its first event past the limits, before more of it is built; anchors are
 * looked up in a tree (libyaml's own loader searches a list, quadratic in
 * the anchors: a 1 MB text of 60 000 anchors and aliases took 20-37 s). */
#ifndef LEV_UTIL_YAML_H
#define LEV_UTIL_YAML_H

#include <stddef.h>
#include <yaml.h>

typedef enum {
    LEV_YAML_SCAN_OK = 0,
    LEV_YAML_SCAN_SYNTAX,   /* libyaml could not parse it; problem says why */
    LEV_YAML_SCAN_DEEP,     /* nested deeper than max_depth */
    LEV_YAML_SCAN_MANY,     /* more than max_nodes values (collections and scalars) */
    LEV_YAML_SCAN_TAG,      /* an explicit tag (`!!python/object:...`) */
    LEV_YAML_SCAN_NUL,      /* a scalar with a NUL character */
    LEV_YAML_SCAN_MULTI,    /* a second document in the stream */
    LEV_YAML_SCAN_NOMEM
} LevYamlScan;

/* The limits of a scene's YAML (a scene file, a --set value, a log
 * descriptor): a scene nests 4 levels (input, setpoints, a pair), and a node
 * costs about 170 bytes (a pair is 3 nodes). */
#define LEV_YAML_SCENE_MAX_DEPTH 64
#define LEV_YAML_SCENE_MAX_NODES 1000000

/* What the loader refused, and where. */
typedef struct {
    int line;               /* 1-based line of the event (or of libyaml's problem) */
    const char *problem;    /* LEV_YAML_SCAN_SYNTAX: libyaml's words (a literal) */
    char tag[1024];         /* LEV_YAML_SCAN_TAG: the tag's text */
} LevYamlError;

/* Load the one document of text[0..len) into *doc.  At each event, in this
 * order: the depth (at a collection's start), a NUL (in a scalar), a tag, the
 * count; the first problem ends the load.  The events after the document are
 * checked the same way (a syntax error or a tag there is named as such), and
 * a second document is refused at the line of its first node.  Aliases and
 * anchors as libyaml's loader has them: an alias is its anchor's node (an
 * undefined alias or a duplicate anchor is LEV_YAML_SCAN_SYNTAX); every node
 * keeps its start and end marks, scalars their style.
 * Returns LEV_YAML_SCAN_OK with *doc to be freed by yaml_document_delete
 * (its root is NULL for an empty text), or the problem with *err filled and
 * nothing to free. */
LevYamlScan lev_yaml_load(const char *text, size_t len, long max_depth, long max_nodes,
                          yaml_document_t *doc, LevYamlError *err);

#endif
