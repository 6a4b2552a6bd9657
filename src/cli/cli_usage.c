/* The one usage text of the program: each command's synopsis is written here
 * once, and both `levitator --help` and `levitator CMD --help` print it. */
#include "cli/cli.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Synopsis lines after "levitator NAME "; '\n' starts a continuation line,
 * indented under the first option.  `details` follow the synopsis in the
 * command's own --help only. */
const LevCliCommand lev_cli_commands[] = {
    {"run", lev_cli_run,
     "SCENE [--csv FILE|-] [--events FILE] [--summary FILE.json|-]\n"
     "[--video FILE.mp4|.mkv] [--frames DIR]\n"
     "[--snapshot T=FILE.png]... [--set KEY=VALUE]... [--quiet]\n"
     "[--model nonlinear|linear|paper-linear|paper-deviation]\n[--gl osmesa|egl|auto]",
     "\nSimulates SCENE (YAML, see `levitator keys`) and writes what is asked; a summary\n"
     "goes to stderr. Everything is checked before any output is opened.\n"
     "  --csv FILE|-        the run as CSV (t,v,i_a,omega,y,vy,v_cmd,x,z,grille,wall,cap;\n"
     "                      closed loop adds setpoint,y_meas,u,xhat_*, with nan where no\n"
     "                      observer; output.extra_columns adds vx,vz,radial,spin_*,f_*)\n"
     "  --events FILE       contact and saturation events as CSV, one row each, sorted\n"
     "                      by start; contacts closer than 10 ms are one event\n"
     "  --summary FILE|-    the run summary as JSON (y, contacts, saturation, control\n"
     "                      metrics per setpoint, expectations, a 200-point trace)\n"
     "  --video FILE        H.264 video of the run (.mp4 or .mkv, by extension)\n"
     "  --frames DIR        every video frame as DIR/frame_NNNNN.png\n"
     "  --snapshot T=FILE   the frame at time T (s) as PNG; repeatable\n"
     "  --set KEY=VALUE     override a scene key (YAML value); repeatable, later wins\n"
     "  --quiet             no summary on stderr\n"
     "  --model M           nonlinear: the 3-D ODE model (default); linear: the correct\n"
     "                      Jacobian at hover; paper-linear: the paper's model (eq. 28)\n"
     "                      as printed; paper-deviation: the same in deviations from hover\n"
     "  --gl B              OpenGL backend for rendering (default auto: EGL, else OSMesa)\n"},
    {"analyze", lev_cli_analyze,
     "SCENE [--json] [--paper] [--bode FILE] [--rlocus FILE] [--title TEXT]\n"
     "[--sample-period T] [--set KEY=VALUE]...",
     "\nLinearizes SCENE's model at hover; prints the matrices, G(s) = Y(s)/V(s), poles,\n"
     "zeros, ranks and margins of the correct Jacobian and of the paper's model (eq. 28).\n"
     "  --json              one JSON object instead (the correct model, or --paper)\n"
     "  --paper             JSON and --rlocus for the paper's model\n"
     "  --bode FILE         Bode plot of both models (.png, .pdf or .svg)\n"
     "  --rlocus FILE       root locus of 1 + K G(s), gains marked (.png, .pdf, .svg)\n"
     "  --title TEXT        the figures' title instead of the default\n"
     "  --sample-period T   also the zero-order-hold discrete model over T s (Ad, Bd)\n"
     "  --set KEY=VALUE     override a scene key; repeatable\n"},
    {"identify", lev_cli_identify,
     "[FILE.csv] [--json] [--plot FILE] [--spinup FILE] [--title TEXT]\n"
     "[--tm S] [--resistance OHM] [--inductance H] [--intercept]",
     "\nIdentifies the motor by least squares (paper Tables 3-4, eqs. 16-25).\n"
     "  FILE.csv            header voltage,current,speed,back_emf (V, A, rad/s, V); default\n"
     "                      " LEV_DATA_DIR "/paper_motor.csv; without back_emf,\n"
     "                      E_a = voltage - R current (R: --resistance)\n"
     "  --json              the fits and coefficients as JSON\n"
     "  --plot FILE         back-EMF and torque fits (paper Figs. 4, 6; .png, .pdf, .svg)\n"
     "  --spinup FILE       0 -> 9 V spin-up of the identified motor (paper Fig. 5)\n"
     "  --title TEXT        the figures' title instead of the default\n"
     "  --tm S              mechanical time constant t_m (s), default 0.18\n"
     "  --resistance OHM    armature resistance R, default 5.8\n"
     "  --inductance H      armature inductance L, default 1e-3\n"
     "  --intercept         take k and b from the fits with an intercept (as the paper did)\n"},
    {"fit", lev_cli_fit,
     "SCENE --log LOG.yaml [--log ...] --fit KEY[,KEY...] [--bounds KEY=LO:HI]...\n"
     "[--validate LOG.yaml]... [--starts N] [--jobs N] [--plant 1d|3d]\n"
     "[--json FILE|-] [--out CALIBRATED.yaml] [--plot FILE] [--set KEY=VALUE]...\n"
     "[--seed N] [--max-iter N]",
     "\nFits scene keys to measured logs (output error over the whole record: each log's\n"
     "input replayed, the simulated height against the measured one; GSL trust region).\n"
     "Exit 0 converged, 1 not converged (outputs written, marked), 2 bad input.\n"
     "  --log LOG.yaml      a measured log's descriptor (file, period, columns, units, ...);\n"
     "                      repeatable: one fit over every log\n"
     "  --fit KEY,...       numeric scene keys (fan.thrust_coeff, motor.time_constant,\n"
     "                      initial.vy, ...) and log.u_offset (the log's input unit),\n"
     "                      log.u_gain, log.y_offset (m), log.delay (s)\n"
     "  --bounds KEY=LO:HI  keep KEY within [LO, HI] (a smooth transform); repeatable\n"
     "  --validate LOG.yaml a log to check the fit on: frozen, and with log.u_offset and\n"
     "                      the initial motor state re-estimated; repeatable\n"
     "  --starts N          N starts: the scene's values, then spread within the bounds\n"
     "                      (the best kept; default 1)\n"
     "  --jobs N            worker processes for the starts or the Jacobian (default 1)\n"
     "  --plant 1d|3d       the model fitted: 1d, the vertical model without ODE (default),\n"
     "                      or 3d; the result is always re-simulated on the 3-D model\n"
     "  --json FILE|-       values, standard errors, correlations, fit % per log as JSON\n"
     "  --out FILE.yaml     the scene with the fitted values written in (log terms as comments)\n"
     "  --plot FILE         measured vs simulated height, input and residual per log\n"
     "                      (.png, .pdf or .svg)\n"
     "  --set KEY=VALUE     override a scene key before fitting; repeatable\n"
     "  --seed N            seed of the spread starts (default 1)\n"
     "  --max-iter N        trust-region iterations per start (default 100)\n"},
    {"plot", lev_cli_plot,
     "CSV... --out FILE.png|.pdf|.svg [--columns a,b,...] [--labels a,b,...]\n"
     "[--title TEXT] [--scene SCENE.yaml]",
     "\nOverlays up to 8 run CSVs against time, one panel per column.\n"
     "  --out FILE          the figure; the format follows the extension\n"
     "  --columns a,b,...   the columns to plot (default y,v,i_a,omega); a file with a\n"
     "                      setpoint column gets its setpoint history in the y panel\n"
     "  --labels a,b,...    one label per CSV, in order (default the file names)\n"
     "  --title TEXT        the figure's title\n"
     "  --scene SCENE.yaml  the scene that made the CSVs: with motor.model lag the\n"
     "                      labels say input u (%) and air speed a (m/s)\n"
     "                      (lag and pt2: the i_a panel says there is no current)\n"
     "nan cells (written by run for values that do not exist) are gaps in the lines.\n"},
    {"imgdiff", lev_cli_imgdiff,
     "A B [--min-psnr DB] [--max-diff PERCENT] [--mask MASK.png] [--diff OUT]\n"
     "[--update]",
     "\nCompares two PNG images, or two folders of PNG images paired by name (A the\n"
     "goldens, B the new renders); prints PSNR and the share of differing pixels.\n"
     "Exit 0 within tolerance, 1 outside (or a file missing on one side), 2 bad usage.\n"
     "  --min-psnr DB       the lowest PSNR that passes (default 40 dB)\n"
     "  --max-diff PERCENT  the largest share of differing pixels that passes\n"
     "  --mask MASK.png     ignore the pixels that are white in MASK (same size)\n"
     "  --diff OUT          the difference, amplified 8x (a folder in folder mode)\n"
     "  --update            accept B: write it over (or into) A where it fails\n"},
    {"test", lev_cli_test,
     "SCENE... [--jobs N] [--junit FILE.xml] [--summary FILE.json]\n"
     "[--report FILE.html] [--set KEY=VALUE]...",
     "\nEach scene is a test case: it passes when it runs and its expect: list holds.\n"
     "Exit 0 when every case passed, 1 otherwise, 2 for bad usage.\n"
     "  --jobs N            run N cases at a time (worker processes)\n"
     "  --junit FILE.xml    a JUnit XML report of the cases\n"
     "  --summary FILE.json the run summaries of every case as JSON\n"
     "  --report FILE.html  an HTML report of the cases\n"
     "  --set KEY=VALUE     override a scene key in every case; repeatable\n"},
    {"sweep", lev_cli_sweep,
     "SWEEP.yaml --out DIR [--jobs N] [--list | --case K | --shard I/N | --collect]\n"
     "[--quiet]",
     "\nRuns the cases of a sweep file (a scene and its grid, seeds and samples) into\n"
     "DIR/cases/K/, DIR/summary.csv and DIR/report.html; finished cases are not run\n"
     "again.\n"
     "  --out DIR           the sweep folder (required)\n"
     "  --jobs N            run N cases at a time (worker processes)\n"
     "  --list              print one command per case (for GNU Parallel), run nothing\n"
     "  --case K            run case K only\n"
     "  --shard I/N         run every N-th case from I (a Slurm array task)\n"
     "  --collect           build DIR/summary.csv (and the report) from the finished cases\n"
     "  --quiet             no progress on stderr\n"},
    {"report", lev_cli_report, "DIR [--out FILE.html]",
     "\nBuilds the HTML report of a sweep folder (DIR/sweep.json, DIR/cases/*/summary.json).\n"
     "  --out FILE.html     where to write it (default DIR/report.html)\n"},
    {"keys", lev_cli_keys, "",
     "\nPrints every scene key: its unit, its default (without a preset) and what it\n"
     "takes (kind, range or choices). A key the scene's input.type does not read is\n"
     "an error.\n"},
    {"fmu", lev_cli_fmu, "SCENE -o FILE.fmu [--fmi 2|3]",
     "\nPacks SCENE into a self-contained FMU (FMI 2.0 by default, or 3.0) for\n"
     "Co-Simulation: inputs voltage, setpoint, force; outputs y, vy, x, z, omega, ...;\n"
     "a parameter per scene number (README.md, \"Use it from Simulink / OpenModelica /\n"
     "FMPy\").\n"
     "  -o FILE.fmu         where to write it\n"
     "  --fmi 2|3           the FMI version (default 2)\n"},
    {NULL, NULL, NULL, NULL},
};

const LevCliCommand *lev_cli_find(const char *name)
{
    for (const LevCliCommand *c = lev_cli_commands; c->name; c++)
        if (!strcmp(c->name, name))
            return c;
    return NULL;
}

/* "PREFIXlevitator NAME " then the synopsis, continuation lines aligned. */
static void synopsis(FILE *f, const char *prefix, const LevCliCommand *c)
{
    int indent = (int)(strlen(prefix) + strlen("levitator ") + strlen(c->name) + 1);
    fprintf(f, "%slevitator %s ", prefix, c->name);
    for (const char *s = c->synopsis; *s; s++) {
        fputc(*s, f);
        if (*s == '\n')
            fprintf(f, "%*s", indent, "");
    }
    fputc('\n', f);
}

void lev_cli_usage(FILE *f, const char *name)
{
    if (name) {
        const LevCliCommand *c = lev_cli_find(name);
        if (!c)
            return;
        synopsis(f, "usage: ", c);
        if (c->details)
            fputs(c->details, f);
        return;
    }
    for (const LevCliCommand *c = lev_cli_commands; c->name; c++)
        synopsis(f, c == lev_cli_commands ? "usage: " : "       ", c);
    fputs("       levitator --help | --version\n"
          "\n"
          "Simulates a pneumatic levitator (DC motor, fan, 2 g sphere in a tube) in 3D.\n"
          "Exit status: 0 success, 1 runtime failure, 2 bad usage or bad scene,\n"
          "3 an expectation of the scene failed (run),\n"
          "128 + signal when run is interrupted (SIGINT 130, SIGTERM 143).\n", f);
}

int lev_cli_usage_error(const char *name, const char *fmt, ...)
{
    fprintf(stderr, "levitator: %s: ", name);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    lev_cli_usage(stderr, name);
    return LEV_EXIT_USAGE;
}
