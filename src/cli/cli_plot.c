/* levitator plot CSV... --out FILE.png [--labels a,b,...] [--title TEXT]
 *
 * Overlays runs (the CSVs of `levitator run`): height y, voltage v and fan
 * speed omega against time, one panel each (the paper's Figs. 9 and 10). */
#include "cli/cli.h"
#include "util/util_pathid.h"
#include "util/util_csvread.h"
#include "plot/plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_RUNS 8


int lev_cli_plot(int argc, char **argv)
{
    const char *files[MAX_RUNS], *out = NULL, *labels = NULL, *title = NULL;
    int n = 0;
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        int takes = !strcmp(o, "--out") || !strcmp(o, "--labels") || !strcmp(o, "--title");
        if (takes && k + 1 >= argc) {
            fprintf(stderr, "levitator: plot: %s needs a value\n", o);
            lev_cli_usage(stderr, "plot");
            return LEV_EXIT_USAGE;
        }
        if (!strcmp(o, "--out"))
            out = argv[++k];
        else if (!strcmp(o, "--labels"))
            labels = argv[++k];
        else if (!strcmp(o, "--title"))
            title = argv[++k];
        else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            lev_cli_usage(stdout, "plot");
            return LEV_EXIT_OK;
        } else if (o[0] == '-' && o[1] != '\0') {
            fprintf(stderr, "levitator: plot: unknown option '%s'\n", o);
            lev_cli_usage(stderr, "plot");
            return LEV_EXIT_USAGE;
        } else if (n == MAX_RUNS) {
            fprintf(stderr, "levitator: plot: at most %d CSV files\n", MAX_RUNS);
            return LEV_EXIT_USAGE;
        } else
            files[n++] = o;
    }
    if (n == 0 || !out) {
        fprintf(stderr, "levitator: plot: %s\n", n ? "no --out FILE.png" : "no CSV file");
        lev_cli_usage(stderr, "plot");
        return LEV_EXIT_USAGE;
    }
    {
        /* --out must not replace one of the CSV files, by any spelling */
        LevPathRole outs[1] = {{out, "--out"}}, ins[MAX_RUNS];
        for (int i = 0; i < n; i++)
            ins[i] = (LevPathRole){files[i], "an input CSV"};
        char perr[1024];
        if (lev_paths_check(outs, 1, ins, n, perr, sizeof perr) != 0) {
            fprintf(stderr, "levitator: plot: %s\n", perr);
            return LEV_EXIT_USAGE;
        }
    }
    /* labels: comma-separated, else the file names */
    char *lab_buf = labels ? strdup(labels) : NULL;
    const char *lab[MAX_RUNS];
    int nl = 0;
    if (lab_buf) {
        char *save = NULL;
        for (char *tok = strtok_r(lab_buf, ",", &save); tok && nl < MAX_RUNS;
             tok = strtok_r(NULL, ",", &save))
            lab[nl++] = tok;
    }
    for (int i = nl; i < n; i++)
        lab[i] = files[i];

    LevCsvTable t[MAX_RUNS];
    static double *col[MAX_RUNS][4];  /* t, y, v, omega */
    static const char *const names[4] = {"t", "y", "v", "omega"};
    char err[1024];
    int rc = LEV_EXIT_OK, loaded = 0;
    for (int i = 0; i < n && rc == LEV_EXIT_OK; i++) {
        if (lev_csvread(files[i], &t[i], err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            rc = LEV_EXIT_USAGE;
            break;
        }
        loaded++;
        for (int c = 0; c < 4; c++) {
            int j = lev_csvread_col(&t[i], names[c]);
            if (j < 0) {
                fprintf(stderr, "%s:%d: %s: missing column (a run CSV starts t,v,i_a,omega,y,vy)\n",
                        files[i], t[i].header_line, names[c]);
                rc = LEV_EXIT_USAGE;
                break;
            }
            col[i][c] = malloc(sizeof(double) * (size_t)(t[i].n_rows ? t[i].n_rows : 1));
            if (!col[i][c]) {
                rc = LEV_EXIT_RUNTIME;
                break;
            }
            for (int r = 0; r < t[i].n_rows; r++)
                col[i][c][r] = t[i].data[(size_t)r * (size_t)t[i].n_cols + (size_t)j];
        }
    }
    if (rc == LEV_EXIT_OK) {
        static const int colors[MAX_RUNS] = {LEVA_BLACK, LEVA_BLUE, LEVA_RED, LEVA_GREEN,
                                             LEVA_ORANGE, LEVA_PURPLE, LEVA_CYAN, LEVA_GREY};
        LevaSeries s[3][MAX_RUNS];
        for (int i = 0; i < n; i++)
            for (int p = 0; p < 3; p++)
                s[p][i] = (LevaSeries){col[i][0], col[i][p + 1], t[i].n_rows,
                                       p == 0 ? lab[i] : NULL, colors[i],
                                       i % 2 ? LEVA_DASH : LEVA_LINE, NULL};
        /* the height (the panel that matters) gets the most room */
        const double TOP = 1.0 - (title ? 62.0 : 12.0) / 1100.0;
        LevaPanel pan[3] = {
            {.title = "Sphere height", .ylabel = "y (m)", .series = s[0], .n_series = n,
             .cell = {0.0, 0.99, 0.52, TOP}},
            {.title = "Applied voltage", .ylabel = "v (V)", .series = s[1], .n_series = n,
             .cell = {0.0, 0.99, 0.26, 0.52}},
            {.title = "Fan speed", .xlabel = "t (s)", .ylabel = "ω (rad/s)", .series = s[2],
             .n_series = n, .cell = {0.0, 0.99, 0.0, 0.26}},
        };
        if (leva_plot_panels(out, 1000, 1100, 1, 3, title, pan, 3, err, sizeof err) != 0) {
            fprintf(stderr, "plot: %s\n", err);
            rc = LEV_EXIT_RUNTIME;
        }
    }
    for (int i = 0; i < loaded; i++) {
        for (int c = 0; c < 4; c++)
            free(col[i][c]);
        lev_csvread_free(&t[i]);
    }
    free(lab_buf);
    return rc;
}
