/* The YAML pre-scan (util_yaml.h). */
#include "util/util_yaml.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <yaml.h>

LevYamlScan lev_yaml_prescan(const char *text, size_t len, long max_depth, long max_nodes,
                             int *line, char *tag, size_t tag_size)
{
    *line = 0;
    if (tag_size)
        tag[0] = '\0';
    yaml_parser_t ps;
    if (!yaml_parser_initialize(&ps))
        return LEV_YAML_SCAN_NOMEM;
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    long depth = 0, nodes = 0;
    LevYamlScan rc = LEV_YAML_SCAN_OK;
    for (bool done = false; !done && rc == LEV_YAML_SCAN_OK;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&ps, &ev)) {
            rc = LEV_YAML_SCAN_SYNTAX;
            break;
        }
        const yaml_char_t *t = NULL;
        *line = (int)ev.start_mark.line + 1;
        switch (ev.type) {
        case YAML_STREAM_END_EVENT:
            done = true;
            break;
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT:
            t = ev.type == YAML_SEQUENCE_START_EVENT ? ev.data.sequence_start.tag
                                                     : ev.data.mapping_start.tag;
            nodes++;
            if (++depth > max_depth)
                rc = LEV_YAML_SCAN_DEEP;
            break;
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            depth--;
            break;
        case YAML_SCALAR_EVENT:
            t = ev.data.scalar.tag;
            nodes++;
            if (memchr(ev.data.scalar.value, '\0', ev.data.scalar.length))
                rc = LEV_YAML_SCAN_NUL;
            break;
        default:
            break;
        }
        if (rc == LEV_YAML_SCAN_OK && t) {
            if (tag_size)
                snprintf(tag, tag_size, "%s", (const char *)t);
            rc = LEV_YAML_SCAN_TAG;
        }
        if (rc == LEV_YAML_SCAN_OK && nodes > max_nodes)
            rc = LEV_YAML_SCAN_MANY;
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&ps);
    return rc;
}
