/* The one pre-scan of a YAML text before libyaml builds its document (the
 * scene loader, src/scene/scene_yaml.c, and the sweep loader,
 * src/batch/batch_sweep.c): libyaml's scanner costs time quadratic in the
 * depth of flow collections and a document node about 170 bytes, so a text
 * is refused at its first event past the limits, before any document is
 * built. */
#ifndef LEV_UTIL_YAML_H
#define LEV_UTIL_YAML_H

#include <stddef.h>

typedef enum {
    LEV_YAML_SCAN_OK = 0,
    LEV_YAML_SCAN_SYNTAX,   /* libyaml could not parse it (the loader words the error) */
    LEV_YAML_SCAN_DEEP,     /* nested deeper than max_depth */
    LEV_YAML_SCAN_MANY,     /* more than max_nodes values (collections and scalars) */
    LEV_YAML_SCAN_TAG,      /* an explicit tag (`!!python/object:...`) */
    LEV_YAML_SCAN_NUL,      /* a scalar with a NUL character */
    LEV_YAML_SCAN_NOMEM
} LevYamlScan;

/* Walk the events of text[0..len) and stop at the first problem, checked in
 * this order at each event: depth (at a collection's start), a NUL (in a
 * scalar), a tag, the count.  *line: the 1-based line of that event; tag
 * (tag_size bytes) receives the tag's text for LEV_YAML_SCAN_TAG. */
LevYamlScan lev_yaml_prescan(const char *text, size_t len, long max_depth, long max_nodes,
                             int *line, char *tag, size_t tag_size);

#endif
