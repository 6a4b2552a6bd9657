/* levitator imgdiff A.png B.png [--min-psnr DB] [--diff OUT.png]
 * Compares decoded pixels (RGB; PNG bytes depend on the zlib level), prints
 * the PSNR and the share of differing pixels, optionally writes an amplified
 * difference image.  Exit 0 within tolerance, 1 outside, 2 bad usage or an
 * unreadable file. */
#include "cli/cli.h"
#include "levitator/render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IMGDIFF_DEFAULT_PSNR 40.0   /* dB */
#define IMGDIFF_GAIN 8              /* difference image: |a - b| x gain */


int lev_cli_imgdiff(int argc, char **argv)
{
    const char *a_path = NULL, *b_path = NULL, *diff_path = NULL;
    double min_psnr = IMGDIFF_DEFAULT_PSNR;
    for (int k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--min-psnr") && k + 1 < argc) {
            char *end;
            min_psnr = strtod(argv[++k], &end);
            if (*end || end == argv[k] || isnan(min_psnr)) {
                fprintf(stderr, "imgdiff: --min-psnr: '%s' is not a number\n", argv[k]);
                lev_cli_usage(stderr, "imgdiff");
                return LEV_EXIT_USAGE;
            }
        } else if (!strcmp(argv[k], "--diff") && k + 1 < argc) {
            diff_path = argv[++k];
        } else if (!strcmp(argv[k], "--help") || !strcmp(argv[k], "-h")) {
            lev_cli_usage(stdout, "imgdiff");
            return LEV_EXIT_OK;
        } else if (argv[k][0] == '-' && argv[k][1]) {
            fprintf(stderr, "imgdiff: unknown or incomplete option '%s'\n", argv[k]);
            lev_cli_usage(stderr, "imgdiff");
            return LEV_EXIT_USAGE;
        } else if (!a_path) {
            a_path = argv[k];
        } else if (!b_path) {
            b_path = argv[k];
        } else {
            fprintf(stderr, "imgdiff: too many arguments\n");
            lev_cli_usage(stderr, "imgdiff");
            return LEV_EXIT_USAGE;
        }
    }
    if (!b_path) {
        fprintf(stderr, "imgdiff: two images are needed\n");
        lev_cli_usage(stderr, "imgdiff");
        return LEV_EXIT_USAGE;
    }
    char err[512];
    uint8_t *a = NULL, *b = NULL;
    int aw, ah, bw, bh;
    if (levr_png_read(a_path, &a, &aw, &ah, err, sizeof err) != 0 ||
        levr_png_read(b_path, &b, &bw, &bh, err, sizeof err) != 0) {
        fprintf(stderr, "imgdiff: %s\n", err);
        free(a);
        return LEV_EXIT_USAGE;
    }
    if (aw != bw || ah != bh) {
        printf("size differs: %dx%d vs %dx%d\n", aw, ah, bw, bh);
        fprintf(stderr, "imgdiff: %s and %s differ in size\n", a_path, b_path);
        free(a);
        free(b);
        return LEV_EXIT_RUNTIME;
    }
    size_t n = (size_t)aw * (size_t)ah, ndiff = 0;
    double psnr = levr_psnr(a, b, n, &ndiff);   /* dB */
    uint8_t *d = diff_path ? malloc(n * 4) : NULL;
    for (size_t i = 0; d && i < n; i++) {
        for (int c = 0; c < 3; c++) {
            int v = abs((int)a[4 * i + c] - (int)b[4 * i + c]) * IMGDIFF_GAIN;
            d[4 * i + c] = (uint8_t)(v > 255 ? 255 : v);
        }
        d[4 * i + 3] = 255;
    }
    if (isinf(psnr))
        printf("psnr: inf dB\n");
    else
        printf("psnr: %.2f dB\n", psnr);
    printf("differing pixels: %.4f %% (%zu of %zu)\n", 100.0 * (double)ndiff / (double)n, ndiff, n);
    int rc = psnr >= min_psnr ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
    if (d && levr_png_write(diff_path, d, aw, ah, err, sizeof err) != 0) {
        fprintf(stderr, "imgdiff: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
    }
    if (rc == LEV_EXIT_RUNTIME && !(psnr >= min_psnr))
        fprintf(stderr, "imgdiff: PSNR below %.2f dB\n", min_psnr);
    free(d);
    free(a);
    free(b);
    return rc;
}
