/* levitator report DIR [--out FILE.html]
 * (Re)builds the HTML report of a sweep folder from its case summaries
 * (DIR/sweep.json, DIR/cases/<k>/summary.json; see src/report/report.h), so a
 * sweep run by GNU Parallel or Slurm and collected afterwards gets the same
 * report.  Exit 0 written, 1 I/O failure, 2 bad usage or no such folder. */
#include "cli/cli.h"
#include "report/report.h"
#include "util/util_pathid.h"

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
    char err[9000], def[4096];
    if (lev_path_nonempty(dir, "the sweep folder", err, sizeof err) != 0 ||
        lev_path_nonempty(out, "--out", err, sizeof err) != 0) {
        fprintf(stderr, "report: %s\n", err);
        return LEV_EXIT_USAGE;
    }
    if (!out) {
        snprintf(def, sizeof def, "%.4000s/report.html", dir);
        out = def;
    }
    /* the page is no input: not DIR/sweep.json, DIR/summary.csv, nor a file
     * of the cases (their summary.json, run.csv, ...) */
    char meta[4200], csv[4200], cases[4200];
    snprintf(meta, sizeof meta, "%.4000s/sweep.json", dir);
    snprintf(csv, sizeof csv, "%.4000s/summary.csv", dir);
    snprintf(cases, sizeof cases, "%.4000s/cases", dir);
    LevPathRole outs[] = {{out, "--out"}};
    LevPathRole ins[] = {{meta, "the sweep's sweep.json"}, {csv, "the sweep's summary.csv"},
                         {cases, "the folder of the cases"}};
    if (lev_path_within(out, cases)) {
        fprintf(stderr, "report: %s: --out lies inside %s, among the case files the report "
                "reads; an output never replaces an input\n", out, cases);
        return LEV_EXIT_USAGE;
    }
    if (lev_paths_check(outs, 1, ins, 3, err, sizeof err) != 0) {
        fprintf(stderr, "report: %s\n", err);
        return LEV_EXIT_USAGE;
    }
    if (levrep_from_dir(dir, out, err, sizeof err) != 0) {
        fprintf(stderr, "report: %s\n", err);
        return LEV_EXIT_RUNTIME;
    }
    return LEV_EXIT_OK;
}
