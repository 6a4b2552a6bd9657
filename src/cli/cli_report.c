/* levitator report DIR [--out FILE.html]
 * (Re)builds the HTML report of a sweep folder from its case summaries
 * (DIR/sweep.json, DIR/cases/<k>/summary.json; see src/report/report.h), so a
 * sweep run by GNU Parallel or Slurm and collected afterwards gets the same
 * report.  Exit 0 written, 1 I/O failure, 2 bad usage or no such folder. */
#include "cli/cli.h"
#include "report/report.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>


int lev_cli_report(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    for (int k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--out") && k + 1 < argc) {
            out = argv[++k];
        } else if (!strcmp(argv[k], "--help") || !strcmp(argv[k], "-h")) {
            lev_cli_usage(stdout, "report");
            return LEV_EXIT_OK;
        } else if (argv[k][0] == '-' && argv[k][1]) {
            fprintf(stderr, "report: unknown or incomplete option '%s'\n", argv[k]);
            lev_cli_usage(stderr, "report");
            return LEV_EXIT_USAGE;
        } else if (!dir) {
            dir = argv[k];
        } else {
            fprintf(stderr, "report: too many arguments\n");
            lev_cli_usage(stderr, "report");
            return LEV_EXIT_USAGE;
        }
    }
    if (!dir) {
        fprintf(stderr, "report: a sweep folder is needed\n");
        lev_cli_usage(stderr, "report");
        return LEV_EXIT_USAGE;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "report: %s: not a folder\n", dir);
        return LEV_EXIT_USAGE;
    }
    char err[1024], def[4096];
    if (!out) {
        snprintf(def, sizeof def, "%.4000s/report.html", dir);
        out = def;
    }
    if (levrep_from_dir(dir, out, err, sizeof err) != 0) {
        fprintf(stderr, "report: %s\n", err);
        return LEV_EXIT_RUNTIME;
    }
    return LEV_EXIT_OK;
}
