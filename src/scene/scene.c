/* levitator — scene loading: a YAML file (libyaml) and `--set` overrides into
 * a LevModel.  Prefix: levs_
 *
 * Order (include/levitator/scene.h): lev_model_default(), the preset (from the
 * file or an override, wherever it is written), every key of the file, every
 * override in order, then the cross-checks, `hover`, and the CSV input.
 *
 * The key table levs_rows[] (scene_keys.c) is the single source of truth: one
 * row per dotted key with its kind, destination (offsetof into LevModel),
 * range and flags.  Adding a key of an existing kind is one line there.
 *
 * Messages (one per failed load, first error wins):
 *     FILE:LINE: KEY: what is wrong (got VALUE)     a key of the file
 *     --set KEY: what is wrong (got VALUE)          an override
 *     FILE: KEY: what is wrong                      a default broke a cross-check
 *     FILE:LINE: YAML syntax error: problem          malformed YAML
 *     FILE: cannot read: strerror                    missing file
 *     CSV:LINE: input.file: what is wrong            the samples of input.type csv
 */
#include "scene/scene_internal.h"

#include "util/util_csvread.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int levs_key_number(const LevModel *m, const char *key, double *value)
{
    int ri = levs_find_row(key);
    if (ri < 0 || levs_rows[ri].kind != K_NUM)
        return -1;
    memcpy(value, (const char *)m + levs_rows[ri].off, sizeof *value);
    return 0;
}

/* ---- entry points ------------------------------------------------------- */

static int load_text(Ctx *c, const char *text, size_t len, const char *const *ov, int n_ov)
{
    yaml_document_t doc;
    if (levs_load_doc(c, text, len, NULL, &doc) < 0)
        return -1;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    int rc = 0;
    if (root && !(root->type == YAML_MAPPING_NODE ||
                  (root->type == YAML_SCALAR_NODE && levs_is_null(root)))) {
        rc = levs_report(c, c->name, (int)root->start_mark.line + 1, NULL,
                    "a scene must be a mapping of keys (got %s)",
                    root->type == YAML_SEQUENCE_NODE ? "a sequence" : "a scalar");
    }
    bool map = rc == 0 && root && root->type == YAML_MAPPING_NODE;
    /* 1. the preset, wherever it is written */
    if (map) {
        for (yaml_node_pair_t *p = root->data.mapping.pairs.start; rc == 0 && p < root->data.mapping.pairs.top; p++) {
            yaml_node_t *k = yaml_document_get_node(&doc, p->key);
            if (k && k->type == YAML_SCALAR_NODE && !strcmp(levs_stext(k), "preset"))
                rc = levs_apply_preset(c, &levs_rows[levs_row("preset")], yaml_document_get_node(&doc, p->value));
        }
    }
    c->in_set = true;
    for (int i = 0; rc == 0 && i < n_ov; i++)
        rc = levs_apply_override(c, ov[i], true);
    c->in_set = false;
    /* 2. every key of the file */
    if (rc == 0 && map)
        rc = levs_walk_mapping(c, &doc, root, NULL);
    yaml_document_delete(&doc);
    /* 3. the overrides */
    c->in_set = true;
    for (int i = 0; rc == 0 && i < n_ov; i++)
        rc = levs_apply_override(c, ov[i], false);
    c->in_set = false;
    /* 4. design.* and plant.*: the design model is the scene as written (and
     * overridden) with design.* on top; plant.* changes the plant alone */
    if (rc == 0 && c->n_scoped > 0) {
        LevModel *m = c->m;
        m->design = m->p;
        m->has_design = true;
        for (int i = 0; i < c->n_scoped; i++)
            if (c->scoped[i].scope == SCOPE_DESIGN)
                *(double *)((char *)&m->design + c->scoped[i].off) = c->scoped[i].x;
        for (int i = 0; i < c->n_scoped; i++)
            if (c->scoped[i].scope == SCOPE_PLANT)
                *(double *)((char *)&m->p + c->scoped[i].off) = c->scoped[i].x;
    }
    if (rc == 0)
        rc = levs_cross_checks(c);
    if (rc == 0)
        rc = levs_resolve_hover(c);
    if (rc == 0 && c->m->input.type == LEV_INPUT_CSV)
        rc = levs_load_csv(c);
    if (rc == 0 && c->m->input.type == LEV_INPUT_LOG)
        rc = levs_load_log_input(c);
    if (rc == 0 && c->m->render_measured)
        rc = levs_load_render_measured(c);
    return rc;
}

static int load_common(const char *name, const char *dir, const char *text, size_t len,
                       const char *const *ov, int n_ov, LevModel *out, char *err, size_t err_size)
{
    Ctx *c = calloc(1, sizeof *c);
    if (err && err_size)
        err[0] = '\0';
    lev_model_default(out);
    snprintf(out->source, sizeof out->source, "%s", name);
    if (!c) {
        if (err && err_size)
            snprintf(err, err_size, "%s: out of memory", name);
        return -1;
    }
    c->m = out;
    c->name = name;
    c->dir = dir;
    c->err = err;
    c->err_size = err_size;
    int rc = load_text(c, text, len, ov, n_ov);
    for (size_t i = 0; i < levs_n_rows; i++)
        free(c->src[i].elem_line);
    free(c);
    if (rc < 0) {
        lev_model_free(out);
        return -1;
    }
    return 0;
}

int levs_scene_load_string(const char *name, const char *yaml_text, const char *const *overrides,
                           int n_overrides, LevModel *out, char *err, size_t err_size)
{
    return load_common(name, "", yaml_text, strlen(yaml_text), overrides, n_overrides, out, err,
                       err_size);
}

int levs_scene_load(const char *path, const char *const *overrides, int n_overrides, LevModel *out,
                    char *err, size_t err_size)
{
    FILE *f = fopen(path, "rbe");
    char *text = NULL;
    size_t len = 0, cap = 0;
    int e = 0;
    if (f) {
        for (;;) {
            if (len > LEVS_MAX_SCENE_BYTES) {   /* /dev/zero, a wrong file */
                e = EFBIG;
                break;
            }
            if (len + 4096 + 1 > cap) {
                size_t nc = cap ? 2 * cap : 16384;
                char *nt = realloc(text, nc);
                if (!nt) {
                    e = ENOMEM;
                    break;
                }
                text = nt;
                cap = nc;
            }
            size_t got_n = fread(text + len, 1, cap - len - 1, f);
            len += got_n;
            if (got_n == 0) {
                if (ferror(f))
                    e = errno ? errno : EIO;
                break;
            }
        }
        fclose(f);
    } else {
        e = errno;
    }
    if (e) {
        free(text);
        lev_model_default(out);
        if (err && err_size)
        {
            if (e == EFBIG)
                snprintf(err, err_size, "%s: cannot read: larger than %d bytes, not a scene", path,
                         LEVS_MAX_SCENE_BYTES);
            else
                snprintf(err, err_size, "%s: cannot read: %s", path, strerror(e));
        }
        return -1;
    }
    text[len] = '\0';
    /* folder of the scene, for input.file: "" (current directory), "/", "a/b" */
    const char *slash = strrchr(path, '/');
    size_t dl = slash ? (slash == path ? 1 : (size_t)(slash - path)) : 0;
    char *dir = malloc(dl + 1);
    if (!dir) {
        free(text);
        lev_model_default(out);
        if (err && err_size)
            snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }
    memcpy(dir, path, dl);
    dir[dl] = '\0';
    int rc = load_common(path, dir, text, len, overrides, n_overrides, out, err, err_size);
    free(dir);
    free(text);
    return rc;
}
