/* levitator imgdiff A B [--min-psnr DB] [--max-diff PERCENT] [--mask MASK.png]
 *                   [--diff OUT] [--update]
 *
 * Compares decoded pixels (RGB; PNG bytes depend on the zlib level), prints
 * the PSNR and the share of differing pixels, optionally writes an amplified
 * difference image.  A and B are two PNG files, or two folders whose PNG files
 * are paired by name (A the goldens, B the new renders).  MASK (same size, or
 * one mask for every pair) excludes its white pixels (any channel >= 128),
 * e.g. a HUD clock.  --update accepts B: every pair outside tolerance, and
 * every B file without a golden, is written over / into A.
 * Exit 0 within tolerance (or updated), 1 outside, 2 bad usage or an
 * unreadable file. */
#include "cli/cli.h"
#include "util/util_pathid.h"
#include "levitator/render.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define IMGDIFF_DEFAULT_PSNR 40.0   /* dB */
#define IMGDIFF_GAIN 8              /* difference image: |a - b| x gain */

typedef struct Opts {
    double min_psnr;        /* dB */
    double max_diff;        /* percent of compared pixels that may differ; NAN: no limit */
    const uint8_t *mask;    /* RGBA, or NULL */
    int mw, mh;
    bool update;
} Opts;

static int usage(const char *fmt, const char *a)
{
    fputs("imgdiff: ", stderr);
    fprintf(stderr, fmt, a);
    fputc('\n', stderr);
    lev_cli_usage(stderr, "imgdiff");
    return LEV_EXIT_USAGE;
}

static bool is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static bool exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* Accept the new image b_path as the golden a_path (re-encoded, atomically). */
static int update_golden(const char *a_path, const char *b_path)
{
    char err[512];
    uint8_t *b = NULL;
    int w, h;
    if (levr_png_read(b_path, &b, &w, &h, err, sizeof err) != 0 ||
        levr_png_write(a_path, b, w, h, err, sizeof err) != 0) {
        fprintf(stderr, "imgdiff: %s\n", err);
        free(b);
        return LEV_EXIT_USAGE;
    }
    free(b);
    printf("updated: %s (from %s)\n", a_path, b_path);
    return LEV_EXIT_OK;
}

/* Compare one pair; print its numbers (prefixed with `name` in folder mode). */
static int compare_one(const char *a_path, const char *b_path, const char *name,
                       const char *diff_path, const Opts *o)
{
    char err[512];
    uint8_t *a = NULL, *b = NULL;
    int aw, ah, bw, bh;
    if (levr_png_read(a_path, &a, &aw, &ah, err, sizeof err) != 0 ||
        levr_png_read(b_path, &b, &bw, &bh, err, sizeof err) != 0) {
        fprintf(stderr, "imgdiff: %s\n", err);
        free(a);
        return LEV_EXIT_USAGE;
    }
    const char *pre = name ? name : "", *sep = name ? ": " : "";
    if (aw != bw || ah != bh) {
        printf("%s%ssize differs: %dx%d vs %dx%d\n", pre, sep, aw, ah, bw, bh);
        fprintf(stderr, "imgdiff: %s and %s differ in size\n", a_path, b_path);
        free(a);
        free(b);
        return o->update ? update_golden(a_path, b_path) : LEV_EXIT_RUNTIME;
    }
    if (o->mask && (o->mw != aw || o->mh != ah)) {
        fprintf(stderr, "imgdiff: --mask is %dx%d, %s is %dx%d\n", o->mw, o->mh, a_path, aw, ah);
        free(a);
        free(b);
        return LEV_EXIT_USAGE;
    }
    size_t n = (size_t)aw * (size_t)ah, ndiff = 0, ncmp = 0;
    double sse = 0;
    uint8_t *d = diff_path ? malloc(n * 4) : NULL;
    for (size_t i = 0; i < n; i++) {
        const uint8_t *mk = o->mask ? o->mask + 4 * i : NULL;
        bool masked = mk && (mk[0] >= 128 || mk[1] >= 128 || mk[2] >= 128);
        int differs = 0;
        for (int c = 0; c < 3; c++) {
            int e = masked ? 0 : (int)a[4 * i + c] - (int)b[4 * i + c];
            sse += (double)e * e;
            differs |= e != 0;
            if (d) {
                int v = abs(e) * IMGDIFF_GAIN;
                d[4 * i + c] = (uint8_t)(v > 255 ? 255 : v);
            }
        }
        if (d)
            d[4 * i + 3] = 255;
        ndiff += (size_t)differs;
        ncmp += !masked;
    }
    double mse = ncmp ? sse / (3.0 * (double)ncmp) : 0.0;
    double psnr = mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;   /* dB, unmasked pixels */
    double share = ncmp ? 100.0 * (double)ndiff / (double)ncmp : 0.0;    /* percent */
    if (isinf(psnr))
        printf("%s%spsnr: inf dB\n", pre, sep);
    else
        printf("%s%spsnr: %.2f dB\n", pre, sep, psnr);
    printf("%s%sdiffering pixels: %.4f %% (%zu of %zu compared)\n", pre, sep, share, ndiff, ncmp);
    bool ok = psnr >= o->min_psnr && !(share > o->max_diff);
    int rc = ok ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
    if (d && levr_png_write(diff_path, d, aw, ah, err, sizeof err) != 0) {
        fprintf(stderr, "imgdiff: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
    }
    if (!ok && !(psnr >= o->min_psnr))
        fprintf(stderr, "imgdiff: %s%sPSNR below %.2f dB\n", pre, sep, o->min_psnr);
    if (!ok && share > o->max_diff)
        fprintf(stderr, "imgdiff: %s%smore than %g %% of the pixels differ\n", pre, sep,
                o->max_diff);
    free(d);
    free(a);
    free(b);
    if (!ok && o->update)
        return update_golden(a_path, b_path);
    return rc;
}

static int has_png_ext(const char *s)
{
    size_t n = strlen(s);
    return n > 4 && !strcmp(s + n - 4, ".png");
}

static int name_cmp(const void *x, const void *y)
{
    return strcmp(*(char *const *)x, *(char *const *)y);
}

/* The *.png names of folder dir, sorted; NULL and *n = -1 when unreadable. */
static char **png_names(const char *dir, int *n)
{
    DIR *d = opendir(dir);
    *n = -1;
    if (!d)
        return NULL;
    char **v = NULL;
    int k = 0, cap = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (!has_png_ext(e->d_name))
            continue;
        if (k == cap) {
            cap = cap ? 2 * cap : 32;
            char **nv = realloc(v, sizeof *v * (size_t)cap);
            if (!nv)
                break;
            v = nv;
        }
        v[k++] = strdup(e->d_name);
    }
    closedir(d);
    qsort(v, (size_t)k, sizeof *v, name_cmp);
    *n = k;
    return v;
}

/* Folder mode: every PNG of B against the same name in A (a golden without a
 * new render, or a new render without a golden, is a failure unless --update
 * adds it). */
static int compare_dirs(const char *A, const char *B, const char *diff_dir, const Opts *o)
{
    int na, nb;
    char **an = png_names(A, &na), **bn = png_names(B, &nb);
    if (na < 0 || nb < 0) {
        fprintf(stderr, "imgdiff: cannot read folder %s: %s\n", na < 0 ? A : B, strerror(errno));
        for (int i = 0; i < na; i++) free(an[i]);
        for (int i = 0; i < nb; i++) free(bn[i]);
        free(an);
        free(bn);
        return LEV_EXIT_USAGE;
    }
    int worst = LEV_EXIT_OK, pairs = 0, failed = 0;
    int i = 0, j = 0;
    while (i < na || j < nb) {
        int c = i >= na ? 1 : j >= nb ? -1 : strcmp(an[i], bn[j]);
        char pa[4096], pb[4096], pd[4096];
        int rc;
        if (c < 0) {   /* golden without a new render */
            printf("%s: missing in %s\n", an[i], B);
            rc = LEV_EXIT_RUNTIME;
            i++;
        } else if (c > 0) {   /* a new render without a golden */
            snprintf(pa, sizeof pa, "%s/%s", A, bn[j]);
            snprintf(pb, sizeof pb, "%s/%s", B, bn[j]);
            printf("%s: no golden in %s\n", bn[j], A);
            rc = o->update ? update_golden(pa, pb) : LEV_EXIT_RUNTIME;
            j++;
        } else {
            snprintf(pa, sizeof pa, "%s/%s", A, an[i]);
            snprintf(pb, sizeof pb, "%s/%s", B, bn[j]);
            if (diff_dir)
                snprintf(pd, sizeof pd, "%s/%s", diff_dir, an[i]);
            rc = compare_one(pa, pb, an[i], diff_dir ? pd : NULL, o);
            pairs++;
            i++;
            j++;
        }
        failed += rc != LEV_EXIT_OK;
        if (rc == LEV_EXIT_USAGE || (rc == LEV_EXIT_RUNTIME && worst == LEV_EXIT_OK))
            worst = rc;
    }
    printf("folders: %d pairs, %d failed\n", pairs, failed);
    for (int k = 0; k < na; k++) free(an[k]);
    for (int k = 0; k < nb; k++) free(bn[k]);
    free(an);
    free(bn);
    return worst;
}

int lev_cli_imgdiff(int argc, char **argv)
{
    const char *a_path = NULL, *b_path = NULL, *diff_path = NULL, *mask_path = NULL;
    Opts o = {.min_psnr = IMGDIFF_DEFAULT_PSNR, .max_diff = NAN};
    for (int k = 1; k < argc; k++) {
        const char *a = argv[k];
        bool num = !strcmp(a, "--min-psnr") || !strcmp(a, "--max-diff");
        if ((num || !strcmp(a, "--diff") || !strcmp(a, "--mask")) && k + 1 >= argc)
            return usage("%s needs a value", a);
        if (num) {
            char *end;
            double v = strtod(argv[++k], &end);
            if (*end || end == argv[k] || isnan(v))
                return usage("%s: not a number", a);
            if (!strcmp(a, "--max-diff") && !(v >= 0.0 && v <= 100.0))
                return usage("%s: a percentage in [0, 100] is needed", a);
            if (!strcmp(a, "--min-psnr"))
                o.min_psnr = v;
            else
                o.max_diff = v;
        } else if (!strcmp(a, "--diff")) {
            diff_path = argv[++k];
        } else if (!strcmp(a, "--mask")) {
            mask_path = argv[++k];
        } else if (!strcmp(a, "--update")) {
            o.update = true;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            lev_cli_usage(stdout, "imgdiff");
            return LEV_EXIT_OK;
        } else if (a[0] == '-' && a[1]) {
            return usage("unknown option '%s'", a);
        } else if (!a_path) {
            a_path = a;
        } else if (!b_path) {
            b_path = a;
        } else {
            return usage("too many arguments%s", "");
        }
    }
    if (!b_path)
        return usage("two images or two folders are needed%s", "");
    bool da = is_dir(a_path), db = is_dir(b_path);
    if (da != db)
        return usage("%s: compare two files or two folders, not one of each", a_path);
    if (da && diff_path && !is_dir(diff_path))
        return usage("--diff %s: with folders, --diff names an existing folder", diff_path);
    uint8_t *mask = NULL;
    if (mask_path) {
        char err[512];
        if (levr_png_read(mask_path, &mask, &o.mw, &o.mh, err, sizeof err) != 0) {
            fprintf(stderr, "imgdiff: --mask: %s\n", err);
            return LEV_EXIT_USAGE;
        }
        o.mask = mask;
    }
    if (!da && diff_path) {
        /* --diff must not replace A or B, by any spelling */
        char err[1024];
        LevPathRole outs[1] = {{diff_path, "--diff"}};
        LevPathRole ins[2] = {{a_path, "image A"}, {b_path, "image B"}};
        if (lev_paths_check(outs, 1, ins, 2, err, sizeof err) != 0) {
            fprintf(stderr, "imgdiff: %s\n", err);
            free(mask);
            return LEV_EXIT_USAGE;
        }
    }
    int rc;
    if (da)
        rc = compare_dirs(a_path, b_path, diff_path, &o);
    else if (o.update && !exists(a_path))
        rc = update_golden(a_path, b_path);   /* a new golden */
    else
        rc = compare_one(a_path, b_path, NULL, diff_path, &o);
    free(mask);
    return rc;
}
