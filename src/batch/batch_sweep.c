/* Sweep files (see batch_sweep.h). */
#include "batch/batch_sweep.h"

#include "levitator/scene.h"
#include "util/util_yaml.h"

#include <errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

/* More cases than anyone runs on one folder (and the case number fits a long). */
#define LEV_SWEEP_MAX_CASES 100000000L
#define SWEEP_MAX_BYTES (16 * 1024 * 1024)
/* The bounds of a sweep file, checked event by event as the loader builds
 * the document (util_yaml.h; libyaml's scanner costs time quadratic in the depth of flow
 * collections) and before any value is tried against the scene: a sweep
 * nests five levels (samples.keys.K.uniform.[LO, HI]), a `set:` value a few
 * more; a `set:` of N keys costs N scene loads at load time. */
#define SWEEP_MAX_DEPTH 32
#define SWEEP_MAX_NODES 1000000L
#define SWEEP_MAX_SET 256
/* The Monte Carlo values drawn at load: samples.count x keys doubles */
#define SWEEP_MAX_SAMPLE_VALUES 20000000L

typedef struct P {
    LevSweep *sw;
    yaml_document_t *d;
    char *err;
    size_t n;
} P;

static int fail(P *p, const yaml_node_t *at, const char *key, const char *fmt, ...)
{
    char what[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    snprintf(p->err, p->n, "%s:%d: %s: %s", p->sw->path, at ? (int)at->start_mark.line + 1 : 0,
             key, what);
    return -1;
}

static yaml_node_t *node(P *p, int id) { return yaml_document_get_node(p->d, id); }

static const char *text(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

/* A mapping key's text (keys were checked to be scalars). */
static const char *name_of(const yaml_node_t *n)
{
    const char *s = text(n);
    return s ? s : "";
}

static bool plain(const yaml_node_t *n)
{
    return n->type == YAML_SCALAR_NODE && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
}

static int put(char *buf, size_t size, size_t *at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(buf + *at, size - *at, fmt, ap);
    va_end(ap);
    if (w < 0 || (size_t)w >= size - *at)
        return -1;
    *at += (size_t)w;
    return 0;
}

/* A YAML value back to flow text, as --set reads it: plain scalars as
 * written, quoted ones quoted, lists and mappings in brackets. */
static int flow(P *p, const yaml_node_t *v, char *buf, size_t size, size_t *at)
{
#define PUT(...) do { if (put(buf, size, at, __VA_ARGS__) != 0) return -1; } while (0)
    if (v->type == YAML_SCALAR_NODE) {
        const char *s = text(v);
        if (plain(v)) {
            PUT("%s", s);
        } else {
            PUT("\"");
            for (; *s; s++) {
                if (*s == '"' || *s == '\\')
                    PUT("\\%c", *s);
                else if ((unsigned char)*s < 0x20)
                    PUT("\\x%02x", (unsigned char)*s);
                else
                    PUT("%c", *s);
            }
            PUT("\"");
        }
    } else if (v->type == YAML_SEQUENCE_NODE) {
        PUT("[");
        for (yaml_node_item_t *i = v->data.sequence.items.start; i < v->data.sequence.items.top; i++) {
            if (i > v->data.sequence.items.start)
                PUT(", ");
            if (flow(p, node(p, *i), buf, size, at) != 0)
                return -1;
        }
        PUT("]");
    } else {
        PUT("{");
        for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
            if (q > v->data.mapping.pairs.start)
                PUT(", ");
            if (flow(p, node(p, q->key), buf, size, at) != 0)
                return -1;
            PUT(": ");
            if (flow(p, node(p, q->value), buf, size, at) != 0)
                return -1;
        }
        PUT("}");
    }
    return 0;
#undef PUT
}

static char *flow_dup(P *p, const yaml_node_t *v)
{
    char buf[16384];
    size_t at = 0;
    if (flow(p, v, buf, sizeof buf, &at) != 0)
        return NULL;
    return strdup(buf);
}

static int get_number(P *p, const yaml_node_t *v, const char *key, double *x)
{
    const char *s = text(v);
    char *end;
    if (!s || !plain(v) || !*s)
        return fail(p, v, key, "must be a number");
    errno = 0;
    *x = strtod(s, &end);
    if (*end || !isfinite(*x) || errno == ERANGE)
        return fail(p, v, key, "must be a finite number (got %s)", s);
    return 0;
}

static int get_u64(P *p, const yaml_node_t *v, const char *key, unsigned long long *x)
{
    const char *s = text(v);
    char *end;
    if (!s || !plain(v) || !*s || *s == '-' || *s == '+')
        return fail(p, v, key, "must be an integer >= 0 (got %s)", s ? s : "a list or mapping");
    errno = 0;
    *x = strtoull(s, &end, 10);
    if (*end || errno == ERANGE)
        return fail(p, v, key, "must be an integer >= 0 below 2^64 (got %s)", s);
    return 0;
}

static int check_mapping(P *p, const yaml_node_t *v, const char *key)
{
    if (!v || v->type != YAML_MAPPING_NODE)
        return fail(p, v, key, "must be a mapping");
    /* the duplicate check below is quadratic: no sweep mapping is this long */
    long n_pairs = (long)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
    if (n_pairs > SWEEP_MAX_SET)
        return fail(p, v, key, "%ld keys, more than %d", n_pairs, SWEEP_MAX_SET);
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        const char *k = text(node(p, q->key));
        if (!k)
            return fail(p, node(p, q->key), key, "keys must be names");
        for (yaml_node_pair_t *r = v->data.mapping.pairs.start; r < q; r++)
            if (!strcmp(text(node(p, r->key)) ? text(node(p, r->key)) : "", k))
                return fail(p, node(p, q->key), key, "duplicate key '%s' (first at line %d)", k,
                            (int)node(p, r->key)->start_mark.line + 1);
    }
    return 0;
}

static yaml_node_t *member(P *p, const yaml_node_t *map, const char *name)
{
    for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < map->data.mapping.pairs.top; q++) {
        const char *k = text(node(p, q->key));
        if (k && !strcmp(k, name))
            return node(p, q->value);
    }
    return NULL;
}

/* applies_to: plant | both -> *plant. */
static int get_applies_to(P *p, const yaml_node_t *v, const char *key, bool *plant)
{
    const char *s = v && v->type == YAML_SCALAR_NODE ? text(v) : "";
    if (strcmp(s, "plant") && strcmp(s, "both"))
        return fail(p, v, key, "must be plant (the plant alone, the controllers keep their "
                    "design model) or both");
    *plant = !strcmp(s, "plant");
    return 0;
}

static int parse_set(P *p, const yaml_node_t *v)
{
    LevSweep *sw = p->sw;
    if (check_mapping(p, v, "set") != 0)
        return -1;
    int n = (int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
    sw->set = calloc((size_t)n + 1, sizeof *sw->set);
    sw->set_line = calloc((size_t)n + 1, sizeof *sw->set_line);
    if (!sw->set || !sw->set_line)
        return fail(p, v, "set", "out of memory");
    yaml_node_t *scope = member(p, v, "applies_to");
    if (scope && get_applies_to(p, scope, "set.applies_to", &sw->set_plant) != 0)
        return -1;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        const char *k = text(node(p, q->key));
        if (!strcmp(k, "applies_to"))
            continue;
        char *val = flow_dup(p, node(p, q->value));
        /* applies_to: plant: a physical parameter for the plant alone */
        const char *pre = sw->set_plant && levs_key_is_param(k) ? "plant." : "";
        size_t len = strlen(pre) + strlen(k) + 2 + (val ? strlen(val) : 0);
        char *kv = val ? malloc(len) : NULL;
        if (!kv) {
            free(val);
            return fail(p, node(p, q->value), "set", "value too long or out of memory");
        }
        snprintf(kv, len, "%s%s=%s", pre, k, val);
        free(val);
        sw->set_line[sw->n_set] = (int)node(p, q->key)->start_mark.line + 1;
        sw->set[sw->n_set++] = kv;
    }
    return 0;
}

static int parse_grid(P *p, const yaml_node_t *v)
{
    LevSweep *sw = p->sw;
    if (check_mapping(p, v, "grid") != 0)
        return -1;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        yaml_node_t *kn = node(p, q->key), *vn = node(p, q->value);
        const char *k = name_of(kn);
        char key[160];
        snprintf(key, sizeof key, "grid.%s", k);
        if (sw->n_grid == LEV_SWEEP_MAX_KEYS)
            return fail(p, kn, key, "more than %d grid keys", LEV_SWEEP_MAX_KEYS);
        if (strlen(k) >= sizeof sw->grid[0].key)
            return fail(p, kn, key, "key too long");
        if (!vn || vn->type != YAML_SEQUENCE_NODE ||
            vn->data.sequence.items.top == vn->data.sequence.items.start)
            return fail(p, vn ? vn : kn, key, "must be a non-empty list of values");
        LevSweepAxis *a = &sw->grid[sw->n_grid++];
        snprintf(a->key, sizeof a->key, "%s", k);
        a->line = (int)kn->start_mark.line + 1;
        int n = (int)(vn->data.sequence.items.top - vn->data.sequence.items.start);
        a->values = calloc((size_t)n, sizeof *a->values);
        if (!a->values)
            return fail(p, vn, key, "out of memory");
        for (int i = 0; i < n; i++) {
            a->values[i] = flow_dup(p, node(p, vn->data.sequence.items.start[i]));
            if (!a->values[i])
                return fail(p, node(p, vn->data.sequence.items.start[i]), key, "value too long");
            a->n = i + 1;
        }
    }
    return 0;
}

static int parse_seeds(P *p, const yaml_node_t *v)
{
    LevSweep *sw = p->sw;
    sw->has_seeds = true;
    if (v->type == YAML_SEQUENCE_NODE) {
        long n = (long)(v->data.sequence.items.top - v->data.sequence.items.start);
        if (n == 0)
            return fail(p, v, "seeds", "must not be empty");
        sw->seeds = calloc((size_t)n, sizeof *sw->seeds);
        if (!sw->seeds)
            return fail(p, v, "seeds", "out of memory");
        for (long i = 0; i < n; i++)
            if (get_u64(p, node(p, v->data.sequence.items.start[i]), "seeds", &sw->seeds[i]) != 0)
                return -1;
        sw->n_seeds = n;
        return 0;
    }
    if (v->type != YAML_MAPPING_NODE)
        return fail(p, v, "seeds", "must be a list of seeds or {from: S, count: N}");
    if (check_mapping(p, v, "seeds") != 0)
        return -1;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        const char *k = text(node(p, q->key));
        if (strcmp(k, "from") && strcmp(k, "count"))
            return fail(p, node(p, q->key), "seeds", "unknown key '%s' (from, count)", k);
    }
    yaml_node_t *f = member(p, v, "from"), *c = member(p, v, "count");
    if (!f || !c)
        return fail(p, v, "seeds", "needs both from and count");
    unsigned long long from, count;
    if (get_u64(p, f, "seeds.from", &from) != 0 || get_u64(p, c, "seeds.count", &count) != 0)
        return -1;
    if (count < 1 || count > (unsigned long long)LEV_SWEEP_MAX_CASES)
        return fail(p, c, "seeds.count", "must be in 1..%ld", LEV_SWEEP_MAX_CASES);
    if (from + count - 1 < from)
        return fail(p, c, "seeds.count", "from + count - 1 passes 2^64");
    /* the list is made after the case count is checked (lev_sweep_load) */
    sw->seeds_from = from;
    sw->n_seeds = (long)count;
    return 0;
}

static int parse_samples(P *p, const yaml_node_t *v)
{
    LevSweep *sw = p->sw;
    if (check_mapping(p, v, "samples") != 0)
        return -1;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        const char *k = text(node(p, q->key));
        if (strcmp(k, "count") && strcmp(k, "seed") && strcmp(k, "keys") && strcmp(k, "applies_to"))
            return fail(p, node(p, q->key), "samples", "unknown key '%s' (count, seed, keys, "
                        "applies_to)", k);
    }
    yaml_node_t *scope = member(p, v, "applies_to");
    bool plant = true;
    if (scope && get_applies_to(p, scope, "samples.applies_to", &plant) != 0)
        return -1;
    sw->samples_both = !plant;
    yaml_node_t *c = member(p, v, "count"), *s = member(p, v, "seed"), *ks = member(p, v, "keys");
    if (!c || !s || !ks)
        return fail(p, v, "samples", "needs count, seed and keys");
    unsigned long long count, seed;
    if (get_u64(p, c, "samples.count", &count) != 0 || get_u64(p, s, "samples.seed", &seed) != 0)
        return -1;
    if (count < 1 || count > (unsigned long long)LEV_SWEEP_MAX_CASES)
        return fail(p, c, "samples.count", "must be in 1..%ld", LEV_SWEEP_MAX_CASES);
    if (seed > 0xffffffffULL)
        return fail(p, s, "samples.seed", "must be below 2^32 (GSL's MT19937 seed)");
    if (check_mapping(p, ks, "samples.keys") != 0)
        return -1;
    if (ks->data.mapping.pairs.top == ks->data.mapping.pairs.start)
        return fail(p, ks, "samples.keys", "must name at least one key");
    for (yaml_node_pair_t *q = ks->data.mapping.pairs.start; q < ks->data.mapping.pairs.top; q++) {
        yaml_node_t *kn = node(p, q->key), *dn = node(p, q->value);
        char key[160];
        snprintf(key, sizeof key, "samples.keys.%s", name_of(kn));
        if (sw->n_sample_keys == LEV_SWEEP_MAX_KEYS)
            return fail(p, kn, key, "more than %d keys", LEV_SWEEP_MAX_KEYS);
        if (strlen(name_of(kn)) >= sizeof sw->sample[0].key)
            return fail(p, kn, key, "key too long");
        LevSweepSample *sm = &sw->sample[sw->n_sample_keys++];
        snprintf(sm->key, sizeof sm->key, "%s", name_of(kn));
        sm->line = (int)kn->start_mark.line + 1;
        if (!dn || dn->type != YAML_MAPPING_NODE ||
            dn->data.mapping.pairs.top - dn->data.mapping.pairs.start != 1)
            return fail(p, dn ? dn : kn, key, "must be {uniform: [LO, HI]} or {normal: [MEAN, STD]}");
        const char *dist = name_of(node(p, dn->data.mapping.pairs.start->key));
        yaml_node_t *args = node(p, dn->data.mapping.pairs.start->value);
        if (!strcmp(dist, "uniform"))
            sm->dist = 0;
        else if (!strcmp(dist, "normal"))
            sm->dist = 1;
        else
            return fail(p, dn, key, "unknown distribution '%s' (uniform, normal)", dist);
        if (!args || args->type != YAML_SEQUENCE_NODE ||
            args->data.sequence.items.top - args->data.sequence.items.start != 2)
            return fail(p, args ? args : dn, key, "%s takes a list of two numbers", dist);
        if (get_number(p, node(p, args->data.sequence.items.start[0]), key, &sm->a) != 0 ||
            get_number(p, node(p, args->data.sequence.items.start[1]), key, &sm->b) != 0)
            return -1;
        if (sm->dist == 0 && !(sm->b > sm->a))
            return fail(p, args, key, "uniform [LO, HI] needs LO < HI (got [%g, %g])", sm->a, sm->b);
        if (sm->dist == 1 && !(sm->b >= 0))
            return fail(p, args, key, "normal [MEAN, STD] needs STD >= 0 (got %g)", sm->b);
    }
    sw->n_samples = (long)count;
    sw->samples_seed = (unsigned long)seed;
    return 0;
}

static int parse_list(P *p, const yaml_node_t *v, const char *key, char ***out, int *n)
{
    if (!v || v->type != YAML_SEQUENCE_NODE)
        return fail(p, v, key, "must be a list");
    int c = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
    *out = calloc((size_t)c + 1, sizeof **out);
    if (!*out)
        return fail(p, v, key, "out of memory");
    for (int i = 0; i < c; i++) {
        yaml_node_t *e = node(p, v->data.sequence.items.start[i]);
        if (!text(e))
            return fail(p, e, key, "element %d must be a string", i + 1);
        (*out)[i] = strdup(text(e));
        *n = i + 1;
    }
    return 0;
}

static int parse_outputs(P *p, const yaml_node_t *v)
{
    LevSweep *sw = p->sw;
    if (!v || v->type != YAML_SEQUENCE_NODE)
        return fail(p, v, "outputs", "must be a list of csv, events, video, snapshot");
    for (yaml_node_item_t *i = v->data.sequence.items.start; i < v->data.sequence.items.top; i++) {
        yaml_node_t *e = node(p, *i);
        const char *s = text(e);
        if (s && !strcmp(s, "csv")) sw->out_csv = true;
        else if (s && !strcmp(s, "events")) sw->out_events = true;
        else if (s && !strcmp(s, "video")) sw->out_video = true;
        else if (s && !strcmp(s, "snapshot")) sw->out_snapshot = true;
        else
            return fail(p, e, "outputs", "unknown output '%s' (csv, events, video, snapshot)",
                        s ? s : "a list or mapping");
    }
    return 0;
}

static int parse_root(P *p, const yaml_node_t *root)
{
    LevSweep *sw = p->sw;
    if (!root || root->type != YAML_MAPPING_NODE)
        return fail(p, root, "sweep", "must be a mapping (scene:, set:, grid:, seeds:, samples:, "
                                      "outputs:, snapshot:, report:)");
    if (check_mapping(p, root, "sweep") != 0)
        return -1;
    const yaml_node_t *scene = NULL, *snapshot = NULL, *outputs = NULL;
    for (yaml_node_pair_t *q = root->data.mapping.pairs.start; q < root->data.mapping.pairs.top; q++) {
        yaml_node_t *kn = node(p, q->key), *v = node(p, q->value);
        const char *k = text(kn);
        int rc = 0;
        if (!strcmp(k, "scene")) {
            if (!text(v) || !*text(v))
                return fail(p, v, "scene", "must be a file name");
            scene = v;
            sw->scene_line = (int)kn->start_mark.line + 1;
        } else if (!strcmp(k, "set")) {
            rc = parse_set(p, v);
        } else if (!strcmp(k, "grid")) {
            rc = parse_grid(p, v);
        } else if (!strcmp(k, "seeds")) {
            rc = parse_seeds(p, v);
        } else if (!strcmp(k, "samples")) {
            rc = parse_samples(p, v);
        } else if (!strcmp(k, "outputs")) {
            outputs = v;
            rc = parse_outputs(p, v);
        } else if (!strcmp(k, "snapshot")) {
            snapshot = v;
            sw->snapshot_line = (int)kn->start_mark.line + 1;
            rc = get_number(p, v, "snapshot", &sw->snapshot_t);
            if (rc == 0 && sw->snapshot_t < 0)
                rc = fail(p, v, "snapshot", "must be a time >= 0 s (got %g)", sw->snapshot_t);
        } else if (!strcmp(k, "report")) {
            if (check_mapping(p, v, "report") != 0)
                return -1;
            for (yaml_node_pair_t *r = v->data.mapping.pairs.start; r < v->data.mapping.pairs.top; r++) {
                const char *rk = text(node(p, r->key));
                if (strcmp(rk, "metrics"))
                    return fail(p, node(p, r->key), "report", "unknown key '%s' (metrics)", rk);
                rc = parse_list(p, node(p, r->value), "report.metrics", &sw->report_metrics,
                                &sw->n_report_metrics);
            }
        } else {
            return fail(p, kn, k, "unknown key (scene, set, grid, seeds, samples, outputs, "
                                  "snapshot, report)");
        }
        if (rc != 0)
            return -1;
    }
    if (!scene)
        return fail(p, root, "scene", "missing: the scene file of the sweep");
    if (sw->out_snapshot && !snapshot)
        return fail(p, outputs, "outputs", "snapshot needs its time: snapshot: T (s)");
    if (snapshot && !sw->out_snapshot)
        return fail(p, snapshot, "snapshot", "set, but outputs: does not list snapshot");
    /* the scene, relative to the sweep file's folder */
    const char *s = text(scene);
    const char *slash = strrchr(sw->path, '/');
    if (s[0] == '/' || !slash)
        snprintf(sw->scene, sizeof sw->scene, "%s", s);
    else
        snprintf(sw->scene, sizeof sw->scene, "%.*s/%s", (int)(slash - sw->path), sw->path, s);
    return 0;
}

int lev_sweep_n_overrides(const LevSweep *sw)
{
    return sw->n_set + sw->n_grid + sw->n_sample_keys + (sw->has_seeds ? 1 : 0);
}

void lev_sweep_free_overrides(char **ov, int n)
{
    for (int i = 0; i < n; i++)
        free(ov[i]);
}

/* Case k -> grid point, sample, seed index. */
static void split(const LevSweep *sw, long k, long *g, long *s, long *e)
{
    *e = k % sw->n_seeds;
    *s = (k / sw->n_seeds) % sw->n_samples;
    *g = k / sw->n_seeds / sw->n_samples;
}

int lev_sweep_params(const LevSweep *sw, long k, const char **key, const char **txt,
                     char *buf, size_t buf_size, unsigned long long *seed)
{
    long g, s, e;
    split(sw, k, &g, &s, &e);
    int n = 0;
    /* the last grid key varies fastest */
    long rest = g;
    long idx[LEV_SWEEP_MAX_KEYS];
    for (int i = sw->n_grid - 1; i >= 0; i--) {
        idx[i] = rest % sw->grid[i].n;
        rest /= sw->grid[i].n;
    }
    for (int i = 0; i < sw->n_grid; i++) {
        key[n] = sw->grid[i].key;
        txt[n++] = sw->grid[i].values[idx[i]];
    }
    size_t at = 0;
    for (int j = 0; j < sw->n_sample_keys; j++) {
        int w = snprintf(buf + at, buf_size - at, "%.17g",
                         sw->sample_values[s * sw->n_sample_keys + j]);
        key[n] = sw->sample[j].key;
        txt[n++] = buf + at;
        at += (size_t)w + 1;
    }
    if (seed)
        *seed = sw->has_seeds ? sw->seeds[e] : 0;
    return n;
}

/* "plant." for the i-th parameter of a case (grid keys first, then the
 * sample keys) when it is a sample key of a plant-only samples: and a
 * physical parameter; "" otherwise. */
static const char *sample_prefix(const LevSweep *sw, int i, const char *key)
{
    return i >= sw->n_grid && !sw->samples_both && levs_key_is_param(key) ? "plant." : "";
}

int lev_sweep_overrides(const LevSweep *sw, long k, char **ov)
{
    int n = 0;
    for (int i = 0; i < sw->n_set; i++)
        if (!(ov[n++] = strdup(sw->set[i])))
            goto oom;
    const char *key[2 * LEV_SWEEP_MAX_KEYS], *txt[2 * LEV_SWEEP_MAX_KEYS];
    char buf[40 * LEV_SWEEP_MAX_KEYS];
    unsigned long long seed;
    int np = lev_sweep_params(sw, k, key, txt, buf, sizeof buf, &seed);
    for (int i = 0; i < np; i++) {
        const char *pre = sample_prefix(sw, i, key[i]);
        size_t len = strlen(pre) + strlen(key[i]) + strlen(txt[i]) + 2;
        if (!(ov[n] = malloc(len)))
            goto oom;
        snprintf(ov[n++], len, "%s%s=%s", pre, key[i], txt[i]);
    }
    if (sw->has_seeds) {
        if (!(ov[n] = malloc(32)))
            goto oom;
        snprintf(ov[n++], 32, "seed=%llu", seed);
    }
    return n;
oom:
    lev_sweep_free_overrides(ov, n);
    return -1;
}

/* Load the scene with the fixed overrides and one more; the scene's message
 * is rephrased as the sweep file's. */
static int try_scene(P *p, int n_set, const char *extra, int line, const char *key)
{
    LevSweep *sw = p->sw;
    const char **ov = calloc((size_t)sw->n_set + 1, sizeof *ov);
    if (!ov)
        return -1;
    int n = 0;
    for (int i = 0; i < n_set; i++)
        ov[n++] = sw->set[i];
    if (extra)
        ov[n++] = extra;
    LevModel m;
    char e[1024];
    int rc = levs_scene_load(sw->scene, ov, n, &m, e, sizeof e);
    free(ov);
    if (rc != 0) {
        snprintf(p->err, p->n, "%s:%d: %s: %s", sw->path, line, key, e);
        return -1;
    }
    double duration = m.duration;
    lev_model_free(&m);
    if (sw->out_snapshot && sw->snapshot_t > duration) {
        snprintf(p->err, p->n, "%s:%d: snapshot: %g s is past the end of the run (duration %g s%s%s)",
                 sw->path, sw->snapshot_line, sw->snapshot_t, duration, extra ? " with " : "",
                 extra ? extra : "");
        return -1;
    }
    return 0;
}

/* Load the sweep file's one YAML document (util_yaml.h): nesting, the count
 * of values, explicit tags (a sweep has no typed values, as a scene has
 * none), NUL characters and a second document are refused at their line, at
 * the first event past them.  0, or -1 with err. */
static int load_doc(const char *path, const char *text, size_t len, yaml_document_t *doc,
                    char *err, size_t err_size)
{
    LevYamlError e;
    switch (lev_yaml_load(text, len, SWEEP_MAX_DEPTH, SWEEP_MAX_NODES, doc, &e)) {
    case LEV_YAML_SCAN_OK:
        return 0;
    case LEV_YAML_SCAN_SYNTAX:
        snprintf(err, err_size, "%s:%d: sweep: YAML: %s", path, e.line, e.problem);
        break;
    case LEV_YAML_SCAN_NOMEM:
        snprintf(err, err_size, "%s: out of memory", path);
        break;
    case LEV_YAML_SCAN_DEEP:
        snprintf(err, err_size, "%s:%d: sweep: YAML nested deeper than %d levels", path, e.line,
                 SWEEP_MAX_DEPTH);
        break;
    case LEV_YAML_SCAN_NUL:
        snprintf(err, err_size, "%s:%d: sweep: a string with a NUL character (\\0) is "
                 "not allowed", path, e.line);
        break;
    case LEV_YAML_SCAN_TAG:   /* the message quotes at most 200 bytes of a tag */
        snprintf(err, err_size, "%s:%d: sweep: YAML tag '%.200s' is not allowed (a sweep "
                 "has no tagged values)", path, e.line, e.tag);
        break;
    case LEV_YAML_SCAN_MANY:
        snprintf(err, err_size, "%s:%d: sweep: more than %ld YAML values", path, e.line,
                 SWEEP_MAX_NODES);
        break;
    case LEV_YAML_SCAN_MULTI:
        snprintf(err, err_size, "%s:%d: sweep: more than one YAML document; a sweep is one "
                 "mapping", path, e.line);
        break;
    }
    return -1;
}

/* The one case-count check: seeds x samples x grid points, refused (with the
 * product named) before anything is allocated for the cases or created on
 * disk.  0, or -1 with err. */
static int check_count(LevSweep *sw, char *err, size_t err_size)
{
    char what[1024];
    size_t at = 0;
    long double total = 1;
    int line = 0;
    what[0] = '\0';
#define TERM(N, NAME, LINE)                                                                  \
    do {                                                                                    \
        total *= (long double)(N);                                                          \
        at += (size_t)snprintf(what + at, at < sizeof what ? sizeof what - at : 0, "%s%ld %s", \
                               at ? " x " : "", (long)(N), NAME);                           \
        if (!line) line = (LINE);                                                           \
    } while (0)
    for (int i = 0; i < sw->n_grid; i++)
        TERM(sw->grid[i].n, sw->grid[i].key, sw->grid[i].line);
    if (sw->n_sample_keys > 0)
        TERM(sw->n_samples, "samples", sw->sample[0].line);
    if (sw->has_seeds)
        TERM(sw->n_seeds, "seeds", 0);
#undef TERM
    if (total > (long double)LEV_SWEEP_MAX_CASES) {
        snprintf(err, err_size, "%s:%d: sweep: %s = %.0Lf cases, more than the %ld a sweep may "
                 "have; split it into several sweeps", sw->path, line ? line : 1,
                 what, total, LEV_SWEEP_MAX_CASES);
        return -1;
    }
    if ((long double)sw->n_samples * sw->n_sample_keys > (long double)SWEEP_MAX_SAMPLE_VALUES) {
        snprintf(err, err_size, "%s:%d: samples: %ld samples x %d keys = %.0Lf values drawn at "
                 "load, more than %ld", sw->path, sw->sample[0].line, sw->n_samples,
                 sw->n_sample_keys, (long double)sw->n_samples * sw->n_sample_keys,
                 SWEEP_MAX_SAMPLE_VALUES);
        return -1;
    }
    sw->n_grid_points = 1;
    for (int i = 0; i < sw->n_grid; i++)
        sw->n_grid_points *= sw->grid[i].n;
    sw->n_cases = (long)total;
    return 0;
}

int lev_sweep_load(const char *path, LevSweep *sw, char *err, size_t err_size)
{
    memset(sw, 0, sizeof *sw);
    snprintf(sw->path, sizeof sw->path, "%s", path);
    P p = {sw, NULL, err, err_size};
    FILE *f = fopen(path, "rbe");
    if (!f) {
        snprintf(err, err_size, "%s: cannot read: %s", path, strerror(errno));
        return -1;
    }
    char *buf = malloc(SWEEP_MAX_BYTES + 1);
    size_t len = buf ? fread(buf, 1, SWEEP_MAX_BYTES + 1, f) : 0;
    fclose(f);
    if (!buf || len > SWEEP_MAX_BYTES) {
        free(buf);
        snprintf(err, err_size, "%s: not a sweep file (too large)", path);
        return -1;
    }
    yaml_document_t doc;
    int loaded = load_doc(path, buf, len, &doc, err, err_size);
    free(buf);
    if (loaded < 0)
        return -1;
    p.d = &doc;
    int rc = parse_root(&p, yaml_document_get_root_node(&doc));
    yaml_document_delete(&doc);
    if (rc != 0) {
        lev_sweep_free(sw);
        return -1;
    }
    if (!sw->has_seeds)
        sw->n_seeds = 1;
    if (sw->n_samples == 0)
        sw->n_samples = 1;
    if (check_count(sw, err, err_size) != 0) {
        lev_sweep_free(sw);
        return -1;
    }
    if (sw->has_seeds && !sw->seeds) {   /* {from: S, count: N} */
        sw->seeds = calloc((size_t)sw->n_seeds, sizeof *sw->seeds);
        if (!sw->seeds) {
            snprintf(err, err_size, "%s: out of memory for %ld seeds", path, sw->n_seeds);
            lev_sweep_free(sw);
            return -1;
        }
        for (long i = 0; i < sw->n_seeds; i++)
            sw->seeds[i] = sw->seeds_from + (unsigned long long)i;
    }
    /* the Monte Carlo values, all drawn now */
    if (sw->n_sample_keys > 0) {
        sw->sample_values = calloc((size_t)sw->n_samples * (size_t)sw->n_sample_keys, sizeof(double));
        gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
        if (!sw->sample_values || !r) {
            gsl_rng_free(r);
            snprintf(err, err_size, "%s: out of memory for the samples", path);
            lev_sweep_free(sw);
            return -1;
        }
        gsl_rng_set(r, sw->samples_seed);
        for (long i = 0; i < sw->n_samples; i++)
            for (int j = 0; j < sw->n_sample_keys; j++) {
                const LevSweepSample *sm = &sw->sample[j];
                sw->sample_values[i * sw->n_sample_keys + j] =
                    sm->dist == 0 ? sm->a + (sm->b - sm->a) * gsl_rng_uniform(r)
                                  : sm->a + gsl_ran_gaussian(r, sm->b);
            }
        gsl_rng_free(r);
    }
    /* every value against the scene: the scene itself, each grid value, each
     * sample key (at its first drawn value), the seeds */
    P q = {sw, NULL, err, err_size};
    if (try_scene(&q, 0, NULL, sw->scene_line, "scene") != 0)
        goto bad;
    for (int i = 0; i < sw->n_set; i++) {
        char key[160];
        snprintf(key, sizeof key, "set.%.*s", (int)strcspn(sw->set[i], "="), sw->set[i]);
        if (try_scene(&q, i + 1, NULL, sw->set_line[i], key) != 0)
            goto bad;
    }
    for (int i = 0; i < sw->n_grid; i++)
        for (int v = 0; v < sw->grid[i].n; v++) {
            char kv[16384 + 160];
            snprintf(kv, sizeof kv, "%s=%s", sw->grid[i].key, sw->grid[i].values[v]);
            char key[160];
            snprintf(key, sizeof key, "grid.%s", sw->grid[i].key);
            if (try_scene(&q, sw->n_set, kv, sw->grid[i].line, key) != 0)
                goto bad;
        }
    for (int j = 0; j < sw->n_sample_keys; j++) {
        char kv[200];
        snprintf(kv, sizeof kv, "%s%s=%.17g", sample_prefix(sw, sw->n_grid + j, sw->sample[j].key),
                 sw->sample[j].key, sw->sample_values[j]);
        char key[160];
        snprintf(key, sizeof key, "samples.keys.%s", sw->sample[j].key);
        if (try_scene(&q, sw->n_set, kv, sw->sample[j].line, key) != 0)
            goto bad;
    }
    return 0;
bad:
    lev_sweep_free(sw);
    return -1;
}

void lev_sweep_free(LevSweep *sw)
{
    for (int i = 0; i < sw->n_set; i++)
        free(sw->set[i]);
    free(sw->set);
    free(sw->set_line);
    for (int i = 0; i < sw->n_grid; i++) {
        for (int v = 0; v < sw->grid[i].n; v++)
            free(sw->grid[i].values[v]);
        free(sw->grid[i].values);
    }
    free(sw->seeds);
    free(sw->sample_values);
    for (int i = 0; i < sw->n_report_metrics; i++)
        free(sw->report_metrics[i]);
    free(sw->report_metrics);
    char path[4096];
    memcpy(path, sw->path, sizeof path);
    memset(sw, 0, sizeof *sw);
    memcpy(sw->path, path, sizeof path);
}
