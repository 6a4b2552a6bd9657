/* Atomic output files (see util_outfile.h). */
#include "util/util_outfile.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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
    f->fp = fopen(lev_outpath_file(&f->where), "w");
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
