/* levitator fit: the calibrated scene (--out), the input scene's text with
 * the fitted values written in, comments and order kept; written to the
 * output's temporary file and loaded back before it is renamed. */
#include "cli/cli_fit.h"

#include "levitator/scene.h"
#include "util/util_yaml.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the calibrated scene: the input text with the fitted values written in --- */

typedef struct Edit {
    size_t at, end;       /* replace text[at, end) */
    char text[512];
} Edit;

static int cmp_edit(const void *a, const void *b)
{
    const Edit *x = a, *y = b;
    return x->at < y->at ? 1 : x->at > y->at ? -1 : 0;   /* from the end */
}

static yaml_node_t *map_get(yaml_document_t *d, yaml_node_t *map, const char *name)
{
    if (!map || map->type != YAML_MAPPING_NODE)
        return NULL;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key);
        if (k && k->type == YAML_SCALAR_NODE && !strcmp((const char *)k->data.scalar.value, name))
            return yaml_document_get_node(d, p->value);
    }
    return NULL;
}

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 8192, n = 0;
    char *t = malloc(cap);
    while (t) {
        if (n + 1 >= cap) {
            char *nt = realloc(t, cap * 2);
            if (!nt) {
                free(t);
                t = NULL;
                break;
            }
            t = nt;
            cap *= 2;
        }
        size_t got = fread(t + n, 1, cap - n - 1, f);
        n += got;
        if (!got)
            break;
    }
    fclose(f);
    if (t) {
        t[n] = '\0';
        *len = n;
    }
    return t;
}

/* How many places of the document hold node n (a sequence item, a pair's
 * key or value): 2 or more when an anchor's node is also used by an alias. */
static long node_uses(const yaml_document_t *d, const yaml_node_t *n)
{
    int id = (int)(n - d->nodes.start) + 1;
    long uses = 0;
    for (const yaml_node_t *x = d->nodes.start; x < d->nodes.top; x++) {
        if (x->type == YAML_SEQUENCE_NODE) {
            for (const yaml_node_item_t *i = x->data.sequence.items.start;
                 i < x->data.sequence.items.top; i++)
                uses += *i == id;
        } else if (x->type == YAML_MAPPING_NODE) {
            for (const yaml_node_pair_t *p = x->data.mapping.pairs.start;
                 p < x->data.mapping.pairs.top; p++)
                uses += (p->key == id) + (p->value == id);
        }
    }
    return uses;
}

/* The edit for one fitted scene key q in the scene's document doc: its value
 * replaced where the key is written (ed[*ne]), or the key inserted as the
 * first line of its section (block or flow), or else a new section appended
 * to tail (*tl bytes of tail_size).  0, or -1 with err when the key's value
 * or a section on its way is a node an anchor and an alias share: its text
 * is written once, so an edit there would change the other place too (and
 * two fitted keys would edit the same bytes twice). */
static int plan_edit(yaml_document_t *doc, yaml_node_t *root, const char *text,
                     const LevFitParam *q, Edit *ed, int *ne, char *tail, size_t tail_size,
                     size_t *tl, const char *scene, char *err, size_t err_size)
{
    if (q->kind != LEV_FIT_SCENE)
        return 0;
    char val[64];
    snprintf(val, sizeof val, "%.10g", q->value);
    /* walk the dotted key down the mapping */
    char key[96];
    snprintf(key, sizeof key, "%s", q->key);
    yaml_node_t *node = root, *parent = NULL;
    char *part = key, *dot;
    const char *missing = NULL;
    while (part) {
        dot = strchr(part, '.');
        if (dot)
            *dot = '\0';
        yaml_node_t *next = map_get(doc, node, part);
        if (!next) {
            missing = part;
            if (dot)
                *dot = '.';
            break;
        }
        if (node_uses(doc, next) > 1) {
            snprintf(err, err_size, "%s:%d: %s: the value is shared by an anchor and its alias "
                     "(one YAML node used in two places); the calibrated scene cannot change it "
                     "for this key alone: write the value out where the key is", scene,
                     (int)next->start_mark.line + 1, q->key);
            return -1;
        }
        parent = node;
        node = next;
        part = dot ? dot + 1 : NULL;
    }
    (void)parent;
    if (!missing && node->type == YAML_SCALAR_NODE) {
        ed[*ne].at = node->start_mark.index;
        ed[*ne].end = node->end_mark.index;
        snprintf(ed[*ne].text, sizeof ed[*ne].text, "%s", val);
        (*ne)++;
    } else if (missing && node && node->type == YAML_MAPPING_NODE &&
               node->data.mapping.style != YAML_FLOW_MAPPING_STYLE && node != root &&
               node->data.mapping.pairs.start < node->data.mapping.pairs.top) {
        /* insert as the section's first line, at its indentation */
        yaml_node_t *k0 = yaml_document_get_node(doc, node->data.mapping.pairs.start->key);
        size_t at = k0->start_mark.index - k0->start_mark.column;
        int col = (int)k0->start_mark.column;
        /* the rest of the key nests below (a.b.c with only a: written) */
        char rest[96];
        snprintf(rest, sizeof rest, "%s", missing);
        char line[512] = "";
        size_t ll = 0;
        int depth = 0;
        bool fits = true;   /* every piece within line[], so ll < sizeof line */
        for (char *r = rest, *d2; r && fits; r = d2 ? d2 + 1 : NULL, depth++) {
            d2 = strchr(r, '.');
            if (d2)
                *d2 = '\0';
            int w = snprintf(line + ll, sizeof line - ll, "%*s%s:%s%s", col + 2 * depth, "", r,
                             d2 ? "\n" : " ", d2 ? "" : val);
            fits = w >= 0 && (size_t)w < sizeof line - ll;
            ll += fits ? (size_t)w : 0;
        }
        int w = fits ? snprintf(line + ll, sizeof line - ll, "   # fitted\n") : -1;
        if (w < 0 || (size_t)w >= sizeof line - ll) {
            snprintf(err, err_size, "%s:%d: %s: its section is indented %d columns, wider than "
                     "the calibrated scene can insert a line into: write the key in the scene",
                     scene, (int)k0->start_mark.line + 1, q->key, col);
            return -1;
        }
        ed[*ne].at = ed[*ne].end = at;
        snprintf(ed[*ne].text, sizeof ed[*ne].text, "%s", line);
        (*ne)++;
    } else if (missing && !strchr(missing, '.') && node && node != root &&
               node->type == YAML_MAPPING_NODE &&
               node->data.mapping.style == YAML_FLOW_MAPPING_STYLE) {
        /* a flow section {a: 1}: the key first inside the brace (the node
         * starts at its anchor when it has one: &s {a: 1}) */
        const char *brace = strchr(text + node->start_mark.index, '{');
        ed[*ne].at = ed[*ne].end = (size_t)(brace - text) + 1;
        snprintf(ed[*ne].text, sizeof ed[*ne].text, "%s: %s%s", missing, val,
                 node->data.mapping.pairs.start < node->data.mapping.pairs.top ? ", " : "");
        (*ne)++;
    } else {
        /* a new section at the end of the file */
        int depth = 0;
        for (char *r = key, *d2; r && *tl < tail_size - 200; r = d2 ? d2 + 1 : NULL, depth++) {
            d2 = strchr(r, '.');
            if (d2)
                *d2 = '\0';
            *tl += (size_t)snprintf(tail + *tl, tail_size - *tl, "%*s%s:%s%s%s", 2 * depth, "", r,
                                   d2 ? "" : " ", d2 ? "" : val, d2 ? "\n" : "   # fitted\n");
        }
    }
    return 0;
}

/* The text with the edits ed[0 .. ne) applied, from the end (they are
 * sorted so), into a growing copy: malloc'ed, NULL out of memory. */
static char *apply_edits(const char *text, const Edit *ed, int ne)
{
    char *cur = strdup(text);
    for (int i = 0; cur && i < ne; i++) {
        size_t cl = strlen(cur), nl = strlen(ed[i].text);
        char *nt = malloc(cl - (ed[i].end - ed[i].at) + nl + 1);
        if (!nt) {
            free(cur);
            cur = NULL;
            break;
        }
        memcpy(nt, cur, ed[i].at);
        memcpy(nt + ed[i].at, ed[i].text, nl);
        strcpy(nt + ed[i].at + nl, cur + ed[i].end);
        free(cur);
        cur = nt;
    }
    return cur;
}

/* The scene text with each fitted scene key's value replaced where the file
 * writes it, inserted as the first line of its section where the section is
 * written in block style, or appended in a new section; comments and order
 * kept.  The log terms (not scene keys) become comments at the top.  Returns
 * malloc'd text, or NULL with err. */
static char *calibrated_text(const LevFitSpec *s, const LevFitResult *res, char *err,
                             size_t err_size)
{
    size_t len;
    char *text = read_all(s->scene, &len);
    if (!text) {
        snprintf(err, err_size, "%s: cannot read: %s", s->scene, strerror(errno));
        return NULL;
    }
    /* the scene loaded already; the text is read again for its layout */
    yaml_document_t doc;
    LevYamlError ye;
    if (lev_yaml_load(text, len, LEV_YAML_SCENE_MAX_DEPTH, LEV_YAML_SCENE_MAX_NODES, &doc,
                      &ye) != LEV_YAML_SCAN_OK) {
        free(text);
        snprintf(err, err_size, "%s:%d: the scene changed while it was fitted (it no longer "
                 "loads)", s->scene, ye.line);
        return NULL;
    }
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    Edit *ed = calloc((size_t)s->n_par + 1, sizeof *ed);
    int ne = 0;
    char tail[8192] = "";
    size_t tl = 0;
    int planned = 0;
    for (int i = 0; ed && planned == 0 && i < s->n_par; i++)
        planned = plan_edit(&doc, root, text, &s->par[i], ed, &ne, tail, sizeof tail, &tl,
                            s->scene, err, err_size);
    yaml_document_delete(&doc);
    if (!ed || planned != 0) {
        if (!ed)
            snprintf(err, err_size, "fit: out of memory");
        free(ed);
        free(text);
        return NULL;
    }
    qsort(ed, (size_t)ne, sizeof *ed, cmp_edit);
    /* apply_edits needs them apart: each ends where (or before) the next begins */
    for (int i = 1; i < ne; i++)
        if (ed[i].end > ed[i - 1].at) {
            free(ed);
            free(text);
            snprintf(err, err_size, "%s: two fitted keys are written in the same place",
                     s->scene);
            return NULL;
        }
    char head[4096];
    size_t hl = (size_t)snprintf(head, sizeof head,
                                 "# Calibrated by `levitator fit` (%s, %s; fit on the %s model):\n",
                                 res->converged ? "converged" : "NOT CONVERGED",
                                 s->n_logs == 1 ? s->logs[0]->path : "several logs",
                                 fit_plant_name(s->plant));
    for (int i = 0; i < s->n_par && hl < sizeof head - 200; i++) {
        const LevFitParam *q = &s->par[i];
        hl += (size_t)snprintf(head + hl, sizeof head - hl, "#   %s = %.10g +- %.3g%s\n", q->key,
                               q->value, q->stderr_,
                               q->kind == LEV_FIT_SCENE ? "" : "   (a log term: put it in the log's "
                                                               "descriptor to replay)");
    }
    size_t total = hl + len + tl + 2;
    for (int i = 0; i < ne; i++)
        total += strlen(ed[i].text);
    char *outt = malloc(total);
    if (!outt) {
        free(ed);
        free(text);
        snprintf(err, err_size, "fit: out of memory");
        return NULL;
    }
    char *cur = apply_edits(text, ed, ne);   /* from the end, into a growing copy */
    free(ed);
    free(text);
    if (!cur) {
        free(outt);
        snprintf(err, err_size, "fit: out of memory");
        return NULL;
    }
    size_t cl = strlen(cur);
    snprintf(outt, total, "%s%s%s%s", head, cur, cl && cur[cl - 1] != '\n' ? "\n" : "", tail);
    free(cur);
    return outt;
}

/* Step 8: the calibrated scene into the open output of (its temporary file),
 * closed and loaded back.  0, or -1 with the message printed (exit 1; *of_open
 * false once closed). */
int lev_cli_fit_write_calibrated(const LevFitSpec *spec, const LevFitResult *res,
                                 const FitArgs *o, LevOutFile *of, bool *of_open)
{
    const char *const *sets = o->sets;
    int n_sets = o->n_sets;
    char err[2048];
    char *calib = calibrated_text(spec, res, err, sizeof err);
    if (!calib) {
        fprintf(stderr, "levitator fit: --out: %s\n", err);
        free(calib);
        return -1;
    }
    /* written to the temporary file beside the target (relative paths
     * resolve the same), loaded back, and only then renamed */
    fputs(calib, of->fp);
    if (lev_outfile_close(of, err, sizeof err) != 0) {
        *of_open = false;
        fprintf(stderr, "levitator fit: %s\n", err);
        free(calib);
        return -1;
    }
    LevModel cm;
    if (levs_scene_load(lev_outpath_file(&of->where), sets, n_sets, &cm, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --out: the calibrated scene does not load: %s\n", err);
        free(calib);
        return -1;
    }
    lev_model_free(&cm);
    free(calib);
    return 0;
}
