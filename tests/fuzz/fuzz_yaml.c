/* levitator — differential libFuzzer target for the YAML loader
 * (lev_yaml_load, src/util/util_yaml.c) against libyaml's own loader.
 * Build and run: make fuzz-yaml FUZZ_SECONDS=600 (clang, ASan + UBSan).
 * Invariants: a text the loader accepts is one libyaml loads as at most one
 * document, with the same tree node for node, no tag and no NUL in it; a
 * syntax error is one libyaml refuses too; a second document is refused only
 * where libyaml finds two (or refuses the stream).  Anything else (a crash, a
 * sanitizer report, a leak, a broken invariant) aborts. */
#include "util/util_yaml.h"
#include "yaml_same.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    yaml_document_t a, b;
    LevYamlError e;
    int docs;
    LevYamlScan rc = lev_yaml_load((const char *)data, size, 64, 1000000, &a, &e);
    int ok = yaml_reference_load((const char *)data, size, &b, &docs);
    char why[256] = "";
    int good = 1;
    switch (rc) {
    case LEV_YAML_SCAN_OK:
        good = ok && docs <= 1 && yaml_same_tree(&a, &b, why, sizeof why);
        for (yaml_node_t *n = a.nodes.start; good && n < a.nodes.top; n++)
            if (n->type == YAML_SCALAR_NODE &&
                memchr(n->data.scalar.value, '\0', n->data.scalar.length))
                good = 0;
        yaml_document_delete(&a);
        break;
    case LEV_YAML_SCAN_SYNTAX:
        good = !ok && e.problem && e.line >= 1;
        break;
    case LEV_YAML_SCAN_MULTI:
        good = !ok || docs >= 2;
        break;
    default:
        good = e.line >= 1;
        break;
    }
    if (ok)
        yaml_document_delete(&b);
    if (!good) {
        fprintf(stderr, "fuzz_yaml: loader %d (line %d, %s), libyaml %d (%d documents): %s\n",
                (int)rc, e.line, e.problem ? e.problem : "-", ok, docs, why);
        abort();
    }
    return 0;
}
