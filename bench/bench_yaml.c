/* YAML loading benchmark: median wall time of the project's loader
 * (lev_yaml_load: checked events built into the tree, anchors in a search
 * tree) against libyaml's own loader (yaml_parser_load, which looks each
 * alias up in a list), on the default scene and on a text of N anchors each
 * aliased once (the hostile case: the list makes libyaml's load quadratic).
 * Usage: bench_yaml SCENE REPS */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/util_clock.h"
#include "util/util_yaml.h"

enum { MAX_REPS = 51, N_ANCHORS = 20000 };

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One load of text by the project's loader (ours) or by libyaml's; 0 when a
 * tree was built. */
static int load_once(const char *text, size_t len, int ours)
{
    yaml_document_t doc;
    int ok;
    if (ours) {
        LevYamlError e;
        ok = lev_yaml_load(text, len, 64, 1000000, &doc, &e) == LEV_YAML_SCAN_OK;
    } else {
        yaml_parser_t ps;
        if (!yaml_parser_initialize(&ps))
            return -1;
        yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
        ok = yaml_parser_load(&ps, &doc);
        yaml_parser_delete(&ps);
    }
    if (ok)
        yaml_document_delete(&doc);
    return ok ? 0 : -1;
}

/* Median ms of reps loads. */
static double median_ms(const char *text, size_t len, int ours, int reps)
{
    double t[MAX_REPS];
    for (int r = 0; r < reps; r++) {
        double t0 = lev_wall_seconds();
        if (load_once(text, len, ours) != 0) {
            fprintf(stderr, "bench_yaml: the text did not load\n");
            exit(1);
        }
        t[r] = (lev_wall_seconds() - t0) * 1e3;
    }
    qsort(t, (size_t)reps, sizeof *t, cmp_double);
    return t[reps / 2];
}

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *s = f ? malloc(1 << 20) : NULL;
    *len = s ? fread(s, 1, (1 << 20) - 1, f) : 0;
    if (f)
        fclose(f);
    return s;
}

/* "a: [&a0 0,&a1 1,...]\nb: [*aN-1,...,*a0]\n" */
static char *anchors_text(int n, size_t *len)
{
    size_t cap = (size_t)n * 24 + 64, at = 0;
    char *s = malloc(cap);
    if (!s)
        return NULL;
    at += (size_t)snprintf(s + at, cap - at, "a: [");
    for (int i = 0; i < n; i++)
        at += (size_t)snprintf(s + at, cap - at, "%s&a%d %d", i ? "," : "", i, i);
    at += (size_t)snprintf(s + at, cap - at, "]\nb: [");
    for (int i = 0; i < n; i++)
        at += (size_t)snprintf(s + at, cap - at, "%s*a%d", i ? "," : "", n - 1 - i);
    at += (size_t)snprintf(s + at, cap - at, "]\n");
    *len = at;
    return s;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: bench_yaml SCENE REPS\n");
        return 2;
    }
    int reps = atoi(argv[2]);
    if (reps < 1 || reps > MAX_REPS)
        reps = 5;
    size_t n_scene, n_anchor;
    char *scene = read_file(argv[1], &n_scene);
    char *anchor = anchors_text(N_ANCHORS, &n_anchor);
    if (!scene || !anchor) {
        fprintf(stderr, "bench_yaml: cannot read %s\n", argv[1]);
        return 1;
    }
    double s_ours = median_ms(scene, n_scene, 1, reps * 10);
    double s_ref = median_ms(scene, n_scene, 0, reps * 10);
    int slow = reps < 3 ? reps : 3;   /* libyaml's anchor load takes seconds */
    double a_ours = median_ms(anchor, n_anchor, 1, reps);
    double a_ref = median_ms(anchor, n_anchor, 0, slow);
    char head[96];
    snprintf(head, sizeof head, "YAML load (ours vs libyaml's loader), median");
    printf("| %-46s | %12s | %10s |\n", head, "ms", "x libyaml");
    printf("| %-46s | %12.3f | %10.2f |\n", "default scene, libyaml yaml_parser_load", s_ref, 1.0);
    printf("| %-46s | %12.3f | %10.2f |\n", "default scene, lev_yaml_load", s_ours, s_ours / s_ref);
    snprintf(head, sizeof head, "%d anchors + aliases, libyaml", N_ANCHORS);
    printf("| %-46s | %12.1f | %10.2f |\n", head, a_ref, 1.0);
    snprintf(head, sizeof head, "%d anchors + aliases, lev_yaml_load", N_ANCHORS);
    printf("| %-46s | %12.1f | %10.4f |\n", head, a_ours, a_ours / a_ref);
    free(scene);
    free(anchor);
    return 0;
}
