/* Atomic output files (see util_outfile.h). */
#include "util/util_outfile.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- owned folders ---------------------------------------------------------- */

#define MAX_OWNED 4
static char owned[MAX_OWNED][PATH_MAX];
static int n_owned;

/* path made absolute (the current folder before it), "." parts and repeated
 * slashes dropped; ".." kept as written.  0, or -1 when too long. */
static int lexical_abs(const char *path, char *out, size_t size)
{
    char raw[2 * PATH_MAX];
    if (path[0] == '/') {
        snprintf(raw, sizeof raw, "%s", path);
    } else {
        char cwd[PATH_MAX];
        if (!getcwd(cwd, sizeof cwd))
            return -1;
        if ((size_t)snprintf(raw, sizeof raw, "%s/%s", cwd, path) >= sizeof raw)
            return -1;
    }
    size_t n = 0;
    for (const char *p = raw; *p;) {
        while (*p == '/')
            p++;
        size_t len = strcspn(p, "/");
        if (len == 0)
            break;
        if (!(len == 1 && p[0] == '.')) {
            if (n + len + 2 > size)
                return -1;
            out[n++] = '/';
            memcpy(out + n, p, len);
            n += len;
        }
        p += len;
    }
    if (n == 0)
        out[n++] = '/';
    out[n] = '\0';
    return 0;
}

int lev_outdir_own(const char *dir, char *err, size_t err_size)
{
    char abs[PATH_MAX];
    if (!*dir || lexical_abs(dir, abs, sizeof abs) != 0) {
        snprintf(err, err_size, "%s: not a usable folder name", dir);
        return -1;
    }
    for (int i = 0; i < n_owned; i++)
        if (!strcmp(owned[i], abs))
            return 0;
    if (n_owned == MAX_OWNED)
        memmove(owned[0], owned[1], sizeof owned[0] * (MAX_OWNED - 1)), n_owned--;
    snprintf(owned[n_owned++], sizeof owned[0], "%s", abs);
    return 0;
}

/* The owned folder path lies in (its length in *root_len), or NULL. */
static const char *owner_of(const char *abs, size_t *root_len)
{
    for (int i = 0; i < n_owned; i++) {
        size_t l = strlen(owned[i]);
        if (!strncmp(abs, owned[i], l) && abs[l] == '/') {
            *root_len = l;
            return owned[i];
        }
    }
    return NULL;
}

/* Every folder between the owned root and the file: no links (lstat). */
static int check_no_links(const char *path, const char *abs, size_t root_len, char *err,
                          size_t err_size)
{
    char part[PATH_MAX];
    const char *last = strrchr(abs, '/');
    for (const char *p = abs + root_len + 1; p < last; p++) {
        const char *e = strchr(p, '/');
        if (!e || e > last)
            break;
        snprintf(part, sizeof part, "%.*s", (int)(e - abs), abs);
        struct stat st;
        if (lstat(part, &st) == 0 && !S_ISDIR(st.st_mode)) {
            snprintf(err, err_size, "%s: %s is %s inside the output folder; levitator never "
                     "writes through one (remove it)", path, part,
                     S_ISLNK(st.st_mode) ? "a symbolic link" : "not a folder");
            return -1;
        }
        p = e;
    }
    return 0;
}

int lev_outdir_prepare(const char *dir, const char *rel, const char *const *names, int n_names,
                       bool clean_tmp, char *err, size_t err_size)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, err_size, "%s: %s", dir, strerror(errno));
        return -1;
    }
    char shown[4200];
    snprintf(shown, sizeof shown, "%s", dir);
    mode_t mask = umask(0);
    umask(mask);
    for (const char *p = rel; p && *p;) {
        size_t len = strcspn(p, "/");
        char part[NAME_MAX + 1];
        if (len == 0 || len > NAME_MAX) {
            p += len + (p[len] == '/');
            continue;
        }
        snprintf(part, sizeof part, "%.*s", (int)len, p);
        size_t sl = strlen(shown);
        snprintf(shown + sl, sizeof shown - sl, "/%s", part);
        if (mkdirat(fd, part, 0777 & ~mask) != 0 && errno != EEXIST) {
            snprintf(err, err_size, "%s: %s", shown, strerror(errno));
            close(fd);
            return -1;
        }
        int sub = openat(fd, part, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub < 0) {
            struct stat st;
            bool link = fstatat(fd, part, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode);
            snprintf(err, err_size, "%s: %s inside the output folder; levitator never writes "
                     "through one (remove it)", shown, link ? "a symbolic link" : "not a folder");
            close(fd);
            return -1;
        }
        close(fd);
        fd = sub;
        p += len + (p[len] == '/');
    }
    for (int i = 0; i < n_names; i++) {
        struct stat st;
        if (fstatat(fd, names[i], &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
            unlinkat(fd, names[i], 0);   /* the link, never the file it names */
    }
    /* temporaries of a run killed with SIGKILL: NAME.tmp-XXXXXX */
    int dfd = clean_tmp ? dup(fd) : -1;
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    struct dirent *e;
    while (d && (e = readdir(d))) {
        const char *t = strstr(e->d_name, ".tmp-");
        if (t && strlen(t) == strlen(".tmp-XXXXXX") && t != e->d_name) {
            struct stat st;
            if (fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
                (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)))
                unlinkat(fd, e->d_name, 0);
        }
    }
    if (d)
        closedir(d);
    else if (dfd >= 0)
        close(dfd);
    close(fd);
    return 0;
}

int lev_outpath_begin(LevOutPath *o, const char *path, bool allow_direct, char *err,
                      size_t err_size)
{
    memset(o, 0, sizeof *o);
    if (strlen(path) >= sizeof o->path || !*path) {
        snprintf(err, err_size, "%s: not a usable file name", path);
        return -1;
    }
    strcpy(o->path, path);
    strcpy(o->final, path);
    struct stat st, lst;
    char abs[PATH_MAX];
    size_t root_len = 0;
    if (n_owned > 0 && lexical_abs(path, abs, sizeof abs) == 0 && owner_of(abs, &root_len)) {
        /* inside a folder the program owns: no link is followed (see the header) */
        if (check_no_links(path, abs, root_len, err, err_size) != 0)
            return -1;
        if (lstat(path, &lst) == 0 && !S_ISREG(lst.st_mode) && !S_ISLNK(lst.st_mode)) {
            snprintf(err, err_size, "%s: %s inside the output folder", path,
                     S_ISDIR(lst.st_mode) ? "is a folder, not a file" : "not a regular file");
            return -1;
        }
        goto make_tmp;   /* a link there is replaced by the rename */
    }
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            snprintf(err, err_size, "%s: is a folder, not a file", path);
            return -1;
        }
        if (!S_ISREG(st.st_mode)) {
            if (!allow_direct) {
                snprintf(err, err_size, "%s: not a regular file (this output needs one)", path);
                return -1;
            }
            o->direct = true;   /* /dev/null, a FIFO: nothing to protect, write in place */
            return 0;
        }
        if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
            char real[PATH_MAX];
            if (!realpath(path, real) || strlen(real) >= sizeof o->final - 16) {
                snprintf(err, err_size, "%s: cannot resolve the symbolic link: %s", path,
                         strerror(errno));
                return -1;
            }
            strcpy(o->final, real);
        }
    } else if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
        snprintf(err, err_size, "%s: a symbolic link to nothing", path);
        return -1;
    }
make_tmp:;
    /* FINAL.tmp-XXXXXX, with the name part cut so that it fits NAME_MAX: a
     * valid 250-character name must stay writable (the suffix is 11) */
    const char *slash = strrchr(o->final, '/');
    size_t dir_len = slash ? (size_t)(slash - o->final) + 1 : 0;
    size_t base_len = strlen(o->final) - dir_len;
    const size_t suffix = strlen(".tmp-XXXXXX");
    if (base_len + suffix > NAME_MAX)
        base_len = NAME_MAX - suffix;
    if (snprintf(o->tmp, sizeof o->tmp, "%.*s.tmp-XXXXXX", (int)(dir_len + base_len), o->final) >=
        (int)sizeof o->tmp) {
        snprintf(err, err_size, "%s: path too long", path);
        o->tmp[0] = '\0';
        return -1;
    }
    int fd = mkstemp(o->tmp);
    if (fd >= 0)
        fcntl(fd, F_SETFD, FD_CLOEXEC);   /* not into an external controller */
    if (fd < 0) {
        snprintf(err, err_size, "%s: cannot write: %s", path, strerror(errno));
        o->tmp[0] = '\0';
        return -1;
    }
    mode_t mask = umask(0);   /* mkstemp makes 0600; give the usual 0666 & ~umask */
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) { /* not fatal: the data is still right */ }
    close(fd);
    return 0;
}

int lev_outpath_probe(const char *path, bool allow_direct, char *err, size_t err_size)
{
    LevOutPath o;
    if (lev_outpath_begin(&o, path, allow_direct, err, err_size) != 0)
        return -1;
    lev_outpath_abort(&o);
    return 0;
}

const char *lev_outpath_file(const LevOutPath *o)
{
    return o->direct ? o->final : o->tmp;
}

int lev_outpath_commit(LevOutPath *o, char *err, size_t err_size)
{
    if (o->direct || !o->tmp[0])
        return 0;
    if (rename(o->tmp, o->final) != 0) {
        snprintf(err, err_size, "%s: cannot rename into place: %s", o->path, strerror(errno));
        unlink(o->tmp);
        o->tmp[0] = '\0';
        return -1;
    }
    o->tmp[0] = '\0';
    return 0;
}

void lev_outpath_abort(LevOutPath *o)
{
    if (o->tmp[0])
        unlink(o->tmp);
    o->tmp[0] = '\0';
}

int lev_outfile_open(LevOutFile *f, const char *path, char *err, size_t err_size)
{
    memset(f, 0, sizeof *f);
    snprintf(f->path, sizeof f->path, "%s", path);
    if (!strcmp(path, "-")) {
        f->fp = stdout;
        return 0;
    }
    if (lev_outpath_begin(&f->where, path, true, err, err_size) != 0)
        return -1;
    f->fp = fopen(lev_outpath_file(&f->where), "we");
    if (!f->fp) {
        snprintf(err, err_size, "%s: cannot write: %s", path, strerror(errno));
        lev_outpath_abort(&f->where);
        return -1;
    }
    setvbuf(f->fp, NULL, _IOFBF, 1 << 16);
    return 0;
}

int lev_outfile_commit(LevOutFile *f, char *err, size_t err_size)
{
    if (lev_outfile_close(f, err, err_size) != 0)
        return -1;
    return lev_outfile_rename(f, err, err_size);
}

int lev_outfile_rename(LevOutFile *f, char *err, size_t err_size)
{
    return lev_outpath_commit(&f->where, err, err_size);
}

int lev_outfile_close(LevOutFile *f, char *err, size_t err_size)
{
    if (!f->fp)
        return 0;
    if (f->fp == stdout) {
        f->fp = NULL;
        if (fflush(stdout) != 0) {
            snprintf(err, err_size, "stdout: write failed: %s", strerror(errno));
            return -1;
        }
        return 0;
    }
    int bad = ferror(f->fp);
    int saved = errno;
    if (fclose(f->fp) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    f->fp = NULL;
    if (bad) {
        snprintf(err, err_size, "%s: write failed: %s", f->path, strerror(saved));
        lev_outpath_abort(&f->where);
        return -1;
    }
    return 0;
}

void lev_outfile_abort(LevOutFile *f)
{
    if (f->fp && f->fp != stdout)
        fclose(f->fp);
    f->fp = NULL;
    lev_outpath_abort(&f->where);
}
