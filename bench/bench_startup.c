/* Start-up benchmark: wall time (median of REPEATS) and peak resident set size
 * of `levitator --version`, of a CSV-only 0.1 s run, and of bench_startup_min
 * (a program linking only ODE, GSL and libyaml: the floor). A command that
 * draws nothing must not pay for the renderer (docs/design.md, Layers and
 * interfaces): the CSV run's ratio to the floor is the figure to watch.
 * Each command runs as a child (fork + exec); its rusage gives the peak RSS.
 * Usage: bench_startup LEVITATOR_BINARY MIN_BINARY [REPEATS] */
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One run of argv: wall time (ms) and peak RSS (MiB) from its rusage; -1 if
 * it failed. */
static double once(char *const argv[], double *rss)
{
    double t0 = now();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
            _exit(127);
        execv(argv[0], argv);
        _exit(127);
    }
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    *rss = (double)ru.ru_maxrss / 1024.0;   /* KiB on Linux */
    return 1e3 * (now() - t0);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_startup LEVITATOR_BINARY MIN_BINARY [REPEATS]\n");
        return 2;
    }
    int reps = argc > 3 ? atoi(argv[3]) : 21;
    if (reps < 1 || reps > 101)
        reps = 21;
    char *version[] = {argv[1], "--version", NULL};
    char *csv[] = {argv[1], "run", "scenes/hover.yaml", "--set", "duration=0.1", "--csv",
                   "/dev/null", "--quiet", NULL};
    char *min[] = {argv[2], NULL};
    /* The three interleaved, so that the load of a shared machine weighs on
     * each alike; medians of the times, the largest peak RSS. */
    char *const *cmd[3] = {min, version, csv};
    double t[3][101], rss[3] = {0, 0, 0};
    for (int r = 0; r < reps; r++)
        for (int k = 0; k < 3; k++) {
            double m = 0;
            t[k][r] = once(cmd[k], &m);
            if (t[k][r] < 0) {
                fprintf(stderr, "bench_startup: %s %s failed\n", cmd[k][0],
                        cmd[k][1] ? cmd[k][1] : "");
                return 1;
            }
            if (m > rss[k])
                rss[k] = m;
        }
    for (int k = 0; k < 3; k++)
        qsort(t[k], (size_t)reps, sizeof t[k][0], cmp_double);
    double tm = t[0][reps / 2], tv = t[1][reps / 2], tc = t[2][reps / 2];
    double rm = rss[0], rv = rss[1], rc = rss[2];
    printf("| %-46s | %12s | %10s |\n", "start-up (fork+exec to exit, median)", "ms / MiB",
           "x floor");
    printf("| %-46s | %5.1f / %4.1f | %9.1fx |\n", "floor: ODE + GSL + libyaml only", tm, rm, 1.0);
    printf("| %-46s | %5.1f / %4.1f | %9.1fx |\n", "levitator --version", tv, rv, tv / tm);
    printf("| %-46s | %5.1f / %4.1f | %9.1fx |\n", "run hover 0.1 s, CSV only (/dev/null)", tc, rc,
           tc / tm);
    return 0;
}
