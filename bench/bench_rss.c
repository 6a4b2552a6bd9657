/* Memory benchmark: peak resident set size of `levitator run` for a short and
 * a long run, with CSV and with video, to show that memory stays flat however
 * long the run. Runs the CLI as a child and reads its rusage.
 * Usage: bench_rss LEVITATOR_BINARY */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

/* Peak RSS (MiB) of one run of argv, or -1. */
static double peak_rss(char *const argv[])
{
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        freopen("/dev/null", "w", stderr);
        execv(argv[0], argv);
        _exit(127);
    }
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return (double)ru.ru_maxrss / 1024.0;   /* ru_maxrss is in KiB on Linux */
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_rss LEVITATOR_BINARY\n");
        return 2;
    }
    char *lev = argv[1];
    char dir[] = "/tmp/levitator-rss-XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    char csv[64], mp4[64];
    snprintf(csv, sizeof csv, "%s/run.csv", dir);
    snprintf(mp4, sizeof mp4, "%s/run.mp4", dir);

    char *csv_short[] = {lev, "run", "scenes/wall_contact.yaml", "--set", "duration=60", "--set",
                         "output.csv_period=0.01", "--csv", csv, "--quiet", NULL};
    char *csv_long[] = {lev, "run", "scenes/wall_contact.yaml", "--set", "duration=3600", "--set",
                        "output.csv_period=0.01", "--csv", csv, "--quiet", NULL};
    char *vid_short[] = {lev, "run", "scenes/default.yaml", "--set", "duration=10", "--set",
                         "render.width=320", "--set", "render.height=240", "--video", mp4,
                         "--quiet", NULL};
    char *vid_long[] = {lev, "run", "scenes/default.yaml", "--set", "duration=60", "--set",
                        "render.width=320", "--set", "render.height=240", "--video", mp4,
                        "--quiet", NULL};
    double a = peak_rss(csv_short), b = peak_rss(csv_long);
    double c = peak_rss(vid_short), d = peak_rss(vid_long);
    printf("| %-46s | %12s | %10s |\n", "peak RSS (one run each)", "MiB", "long/short");
    printf("| %-46s | %5.1f / %4.1f | %9.2fx |\n", "CSV at 100 Hz: 60 s / 3600 s simulated", a, b,
           b / a);
    printf("| %-46s | %5.1f / %4.1f | %9.2fx |\n", "video 320x240 30 fps: 10 s / 60 s", c, d,
           d / c);
    unlink(csv);
    unlink(mp4);
    rmdir(dir);
    return (a < 0 || b < 0 || c < 0 || d < 0) ? 1 : 0;
}
