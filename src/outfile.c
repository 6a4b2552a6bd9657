/* Atomic output files (see outfile.h). */
#include "outfile.h"

#include <errno.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int lev_outfile_open(LevOutFile *f, const char *path, char *err, size_t err_size)
{
    memset(f, 0, sizeof *f);
    if (strlen(path) >= sizeof f->path) {
        snprintf(err, err_size, "%s: path too long", path);
        return -1;
    }
    strcpy(f->path, path);
    if (!strcmp(path, "-")) {
        f->fp = stdout;
        return 0;
    }
    snprintf(f->tmp, sizeof f->tmp, "%s.tmp-XXXXXX", path);
    int fd = mkstemp(f->tmp);
    if (fd < 0) {
        snprintf(err, err_size, "%s: cannot write: %s", path, strerror(errno));
        f->tmp[0] = '\0';
        return -1;
    }
    mode_t mask = umask(0);   /* mkstemp makes 0600; give the usual 0666 & ~umask */
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) { /* not fatal: the data is still right */ }
    f->fp = fdopen(fd, "w");
    if (!f->fp) {
        snprintf(err, err_size, "%s: cannot write: %s", path, strerror(errno));
        close(fd);
        unlink(f->tmp);
        f->tmp[0] = '\0';
        return -1;
    }
    setvbuf(f->fp, NULL, _IOFBF, 1 << 16);
    return 0;
}

int lev_outfile_commit(LevOutFile *f, char *err, size_t err_size)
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
        unlink(f->tmp);
        f->tmp[0] = '\0';
        return -1;
    }
    if (rename(f->tmp, f->path) != 0) {
        snprintf(err, err_size, "%s: cannot rename into place: %s", f->path, strerror(errno));
        unlink(f->tmp);
        f->tmp[0] = '\0';
        return -1;
    }
    f->tmp[0] = '\0';
    return 0;
}

void lev_outfile_abort(LevOutFile *f)
{
    if (f->fp && f->fp != stdout)
        fclose(f->fp);
    f->fp = NULL;
    if (f->tmp[0])
        unlink(f->tmp);
    f->tmp[0] = '\0';
}
