/* Output identity against inputs and other outputs (see util_pathid.h). */
#include "util/util_pathid.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct PathId {
    bool valid;           /* something to compare */
    bool exists;          /* dev and ino are set */
    dev_t dev;
    ino_t ino;
    char resolved[PATH_MAX + NAME_MAX + 2];
} PathId;

/* The identity of path: device and inode when it exists (a regular file or a
 * folder), else realpath(folder) + "/" + name.  Not valid for "-", devices,
 * FIFOs and sockets (written in place, never replaced) and for a path whose
 * folder does not resolve (nothing can be written there either). */
static void path_id(const char *path, PathId *id)
{
    memset(id, 0, sizeof *id);
    if (!path || !*path || !strcmp(path, "-"))
        return;
    struct stat st;
    if (stat(path, &st) == 0) {
        if (!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
            return;
        id->valid = id->exists = true;
        id->dev = st.st_dev;
        id->ino = st.st_ino;
        if (!realpath(path, id->resolved))
            snprintf(id->resolved, sizeof id->resolved, "%s", path);
        return;
    }
    /* not there yet: the folder's real path and the name */
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/')
        dir[--len] = '\0';
    char *slash = strrchr(dir, '/');
    const char *name;
    char real[PATH_MAX];
    if (!slash) {
        name = path;
        if (!realpath(".", real))
            return;
    } else {
        *slash = '\0';
        name = path + (slash - dir) + 1;
        if (!realpath(slash == dir ? "/" : dir, real))
            return;
    }
    char base[NAME_MAX + 1];
    snprintf(base, sizeof base, "%.*s", (int)strcspn(name, "/"), name);
    id->valid = true;
    snprintf(id->resolved, sizeof id->resolved, "%s%s%s", real,
             real[strlen(real) - 1] == '/' ? "" : "/", base);
}

static bool same(const PathId *a, const PathId *b)
{
    if (!a->valid || !b->valid)
        return false;
    if (a->exists && b->exists)
        return a->dev == b->dev && a->ino == b->ino;
    return strcmp(a->resolved, b->resolved) == 0;
}

int lev_paths_check(const LevPathRole *outputs, int n_out, const LevPathRole *inputs, int n_in,
                    char *err, size_t err_size)
{
    PathId *out = calloc((size_t)(n_out > 0 ? n_out : 1), sizeof *out);
    PathId in;
    if (!out) {
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    int rc = 0;
    for (int i = 0; i < n_out; i++)
        path_id(outputs[i].path, &out[i]);
    for (int i = 0; rc == 0 && i < n_out; i++) {
        for (int j = 0; rc == 0 && j < n_in; j++) {
            path_id(inputs[j].path, &in);
            if (same(&out[i], &in)) {
                snprintf(err, err_size, "%s: %s is also %s (%s); an output never replaces an input",
                         outputs[i].path, outputs[i].what, inputs[j].what, inputs[j].path);
                rc = -1;
            }
        }
        for (int j = 0; rc == 0 && j < i; j++)
            if (same(&out[i], &out[j])) {
                snprintf(err, err_size, "%s: %s and %s (%s) name the same file", outputs[i].path,
                         outputs[i].what, outputs[j].what, outputs[j].path);
                rc = -1;
            }
    }
    free(out);
    return rc;
}

bool lev_path_within(const char *path, const char *dir)
{
    PathId id;
    char real[PATH_MAX];
    if (!path || !dir || !*dir || !realpath(dir, real))
        return false;
    path_id(path, &id);
    if (!id.valid)
        return false;
    size_t n = strlen(real);
    if (n == 1)
        return true;   /* dir is / */
    return !strncmp(id.resolved, real, n) && id.resolved[n] == '/';
}

int lev_path_nonempty(const char *path, const char *what, char *err, size_t err_size)
{
    if (path && !*path) {
        snprintf(err, err_size, "%s: an empty name is not a file or folder", what);
        return -1;
    }
    return 0;
}
