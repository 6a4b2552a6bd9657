/* levitator — command-line entry point: dispatches to the subcommands of
 * lev_cli_commands (src/cli/cli_usage.c). */
#include "cli/cli.h"
#include "levitator/version.h"
#include "core/core_gsl.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* The standard streams, before anything is opened.  A missing 0, 1 or 2
 * (`levitator run ... >&-`) would be reused by the next open: CSV rows on
 * "stdout" would land inside the events file or the MP4.  Each missing one
 * becomes /dev/null.  SIGPIPE and SIGXFSZ are ignored, so that a reader that
 * went away (EPIPE) or a file-size limit (EFBIG, ulimit -f) is a failed
 * write: a runtime failure with a message, the temporaries removed, instead
 * of a silent death that leaves them behind. */
static void standard_streams(void)
{
    for (int fd = 0; fd <= 2; fd++) {
        if (fcntl(fd, F_GETFD) != -1 || errno != EBADF)
            continue;
        int nfd = open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
        if (nfd >= 0 && nfd != fd) {
            dup2(nfd, fd);
            close(nfd);
        }
    }
    signal(SIGPIPE, SIG_IGN);
    signal(SIGXFSZ, SIG_IGN);
}

int main(int argc, char **argv)
{
    standard_streams();
    lev_gsl_quiet();   /* GSL reports a status instead of abort() (core/core_gsl.h) */
    if (argc < 2) {
        lev_cli_usage(stderr, NULL);
        return LEV_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        lev_cli_usage(stdout, NULL);
        return LEV_EXIT_OK;
    }
    if (!strcmp(cmd, "--version")) {
        printf("levitator %s\n", LEV_VERSION);
        return LEV_EXIT_OK;
    }
    const LevCliCommand *c = lev_cli_find(cmd);
    if (c)
        return c->main(argc - 1, argv + 1);
    fprintf(stderr, "levitator: unknown command '%s'\n", cmd);
    lev_cli_usage(stderr, NULL);
    return LEV_EXIT_USAGE;
}
