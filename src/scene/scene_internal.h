/* levitator — scene loading, shared by the files of src/scene/ (not public).
 *   scene_keys.c   the key table (one row per dotted key) and levs_keys_print
 *   scene_yaml.c   scalars, setting one key, walking the YAML tree, --set
 *   scene_check.c  after every key: cross-checks, `hover`, the CSV input
 *   scene.c        the loading context, messages and the entry points */
#ifndef LEV_SCENE_INTERNAL_H
#define LEV_SCENE_INTERNAL_H

#include "levitator/scene.h"

#include <yaml.h>

#include "util/util_yaml.h"

#include <stdbool.h>
#include <stddef.h>

/* A scene is text of a few kB; anything larger is the wrong file (or a
 * device such as /dev/zero) and is refused rather than read into memory. */
#define LEVS_MAX_SCENE_BYTES (16 * 1024 * 1024)
/* The deepest nesting of YAML collections and the most nodes of one
 * document (util_yaml.h): see levs_load_doc. */
#define LEVS_MAX_DEPTH LEV_YAML_SCENE_MAX_DEPTH
#define LEVS_MAX_NODES LEV_YAML_SCENE_MAX_NODES
/* The most rows of an input.type csv file (16 bytes each; a FIFO that never
 * ends is refused at this count rather than filling memory). */
#define LEVS_MAX_CSV_ROWS 10000000
/* The longest line of an input.type csv file (the rows are "t,v"). */
#define LEVS_MAX_CSV_LINE 4096
/* Room for the key table in the loading context (checked in scene_keys.c). */
#define LEVS_MAX_ROWS 256
/* input.params: at most this many name: number entries */
#define LEVS_MAX_PARAMS 256

typedef enum KeyKind {
    K_PRESET,   /* string naming a preset; applied before every other key */
    K_NUM,      /* double at off; range [lo, hi] (lo exclusive with F_GT_MIN) */
    K_INT,      /* int at off; range [lo, hi]; `choices` lists allowed values "0|1|2|4" */
    K_U64,      /* uint64_t at off, >= 0 */
    K_BOOL,     /* bool at off; YAML true/false */
    K_CHOICE,   /* one of `choices` "a|b|c"; set_choice() stores it */
    K_PATH,     /* malloc'd char * at off; relative to the scene's folder */
    K_PAIRS,    /* LevPair * at off, int count at off2; `choices` shows an element, "[t, V]" */
    K_NUMLIST,  /* double[nmax] at off, int count at off2; nmin..nmax entries in [lo, hi] */
    K_PARAMS,   /* malloc'd char * at off: a mapping of names to numbers as "a=1.5 b=2" (%.17g) */
    K_STRLIST,  /* malloc'd NULL-terminated char ** at off, int count at off2: a non-empty list of strings */
    K_TEXTLIST  /* LevTextList at off: a list of strings, each with its line */
} KeyKind;

enum {
    F_GT_MIN        = 1u << 0, /* number must be > lo (not >=) */
    F_HOVER         = 1u << 1, /* K_NUM also takes the string `hover`; bool flag at off2 */
    F_BOOL_ALIAS    = 1u << 2, /* K_CHOICE also takes true (first choice) / false (last) */
    F_T_STRICT      = 1u << 3, /* K_PAIRS: first members >= 0 and strictly increasing */
    F_T_NONDECR     = 1u << 4, /* K_PAIRS: first members >= 0 and non-decreasing */
    F_T_POSITIVE    = 1u << 5  /* K_PAIRS: first members are durations, > 0 */
};

typedef struct KeyRow {
    const char *name;           /* dotted key, as in --set */
    KeyKind kind;
    size_t off;                 /* offsetof(LevModel, field) */
    size_t off2;                /* list count (int) or hover flag (bool) */
    double lo, hi;              /* range of a number, of a list's entries */
    unsigned flags;             /* F_* */
    const char *choices;        /* see KeyKind */
    void (*set_choice)(LevModel *m, int index, const char *text);
    int nmin, nmax;             /* K_NUMLIST: entries allowed */
} KeyRow;

extern const KeyRow levs_rows[];
extern const size_t levs_n_rows;

enum { SRC_DEFAULT = 0, SRC_FILE, SRC_SET };

typedef struct RowSrc {
    int src;                    /* SRC_* */
    int line;                   /* 1-based line in the file (SRC_FILE) */
    int seq;                    /* order in which keys were set, 1.. (0 = default) */
    int *elem_line;             /* K_PAIRS from the file: line of each pair (malloc'd), else NULL */
} RowSrc;

/* A physical parameter given for one side only: design.KEY (what the
 * controllers believe) or plant.KEY (the plant alone); applied after every
 * other key, in order (scene.c, load_text). */
enum { SCOPE_DESIGN = 1, SCOPE_PLANT = 2 };
#define LEVS_MAX_SCOPED 512
typedef struct Scoped {
    int scope;                  /* SCOPE_* */
    size_t off;                 /* offsetof(LevParams, field) */
    double x;
} Scoped;

typedef struct Ctx {
    LevModel *m;
    const char *name;           /* scene file name in messages */
    const char *dir;            /* folder of the scene file ("" = current directory) */
    char *err;
    size_t err_size;
    bool in_set;                /* applying an override */
    int seq;
    RowSrc src[LEVS_MAX_ROWS];   /* levs_n_rows used */
    Scoped scoped[LEVS_MAX_SCOPED];
    int n_scoped;
} Ctx;

int levs_report(Ctx *c, const char *file, int line, const char *key, const char *fmt, ...);
int levs_vfail(Ctx *c, const yaml_node_t *n, const char *key, const char *fmt, ...);
int levs_xfail(Ctx *c, size_t ri, const char *fmt, ...);
int levs_find_row(const char *name);
bool levs_is_section(const char *name);
const char *levs_stext(const yaml_node_t *n);
bool levs_is_null(const yaml_node_t *n);
const char *levs_range_text(const KeyRow *r, double x, char *buf, size_t size);
const char *levs_choice_list(const char *choices, char *buf, size_t size);
int levs_choice_count(const char *choices);   /* words of "a|b|c" */
int levs_apply_preset(Ctx *c, const KeyRow *r, const yaml_node_t *n);
int levs_walk_mapping(Ctx *c, yaml_document_t *d, yaml_node_t *map, const char *prefix);
int levs_load_doc(Ctx *c, const char *text, size_t len, const char *set_key, yaml_document_t *doc);
int levs_apply_override(Ctx *c, const char *ov, bool only_preset);
size_t levs_row(const char *name);
/* The unit of a key's value (as `levitator keys` prints it: SI, "1" for a
 * pure number, "-" for words, flags and keys without one). */
const char *levs_key_unit(const char *name);
int levs_cross_checks(Ctx *c);
int levs_resolve_hover(Ctx *c);
/* The words input.params takes for a number, resolved on the design model
 * (lev_design_params) once every key is known: hover (= hover_voltage, V),
 * hover_omega (rad/s), hover_current (A), v_max (V), i_max (A), dt (s). */
#define LEVS_PARAM_WORDS "hover, hover_voltage, hover_omega, hover_current, v_max, i_max, dt"
bool levs_param_word(const char *s);
int levs_load_csv(Ctx *c);
int levs_load_log_input(Ctx *c);   /* input.type log (scene_log.c) */
int levs_load_render_measured(Ctx *c);   /* render.measured (scene_log.c) */

#endif
