/* input.type external: a controller in another process, in any language,
 * in lockstep with the simulation over its stdin and stdout.
 *
 * Protocol (docs/design.md, "Inputs and controllers"; docs/levitator.1):
 *     -> levitator-controller 1 sample_period=0.01 fields=t,y,setpoint,v_prev
 *     -> t y setpoint v_prev          one line per sample, %.17g, space separated
 *     <- voltage                      one line, a finite number
 * The command runs with the scene's folder as its working directory; its
 * stderr is ours.  It ignores SIGINT: an interrupt (Ctrl-C reaches the whole
 * foreground process group) stops the run at a step boundary and the
 * simulator then ends the controller itself, so the outputs hold whole
 * samples.  Ending it (destroy): close its stdin (a well-behaved controller
 * exits at end of file), wait up to END_GRACE_S, then SIGTERM, the same
 * again, then SIGKILL; always reaped (no zombie).  Writes block SIGPIPE for
 * the calling thread and consume a pending one, so a controller that died
 * gives an error message (EPIPE) instead of killing us. */
#define _GNU_SOURCE 1   /* pipe2 */
#include "control/control_law.h"
#include "control/control_internal.h"
#include "util/util_clock.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define END_GRACE_S 0.2      /* s, after closing its stdin, and again after SIGTERM */
#define LINE_MAX_BYTES 4096  /* an answer is a number: longer is garbage */

typedef struct External {
    pid_t pid;               /* -1 once reaped */
    int to_child;            /* its stdin (write end), -1 when closed */
    int from_child;          /* its stdout (read end) */
    double timeout;          /* s */
    const char *source;      /* scene, for messages */
    char what[256];          /* the command as written, for messages */
    char buf[LINE_MAX_BYTES];
    size_t len;              /* bytes in buf */
    int status;              /* wait status once reaped */
    bool pipe_ignored;       /* SIGPIPE was ignored when the controller started */
} External;

/* Reap the child without blocking: true once it is gone (status kept). */
static bool reaped(External *x)
{
    if (x->pid < 0)
        return true;
    pid_t r = waitpid(x->pid, &x->status, WNOHANG);
    if (r == x->pid || (r < 0 && errno == ECHILD)) {
        x->pid = -1;
        return true;
    }
    return false;
}

static bool wait_gone(External *x, double seconds)
{
    double end = lev_wall_seconds() + seconds;
    while (!reaped(x)) {
        if (lev_wall_seconds() >= end)
            return false;
        struct timespec ts = {0, 2000000};   /* 2 ms */
        nanosleep(&ts, NULL);
    }
    return true;
}

/* "exited with status 3", "was killed by signal 9", or "closed its stdout". */
static void describe_end(External *x, char *out, size_t n)
{
    wait_gone(x, 0.05);   /* a controller that closed its stdout is usually exiting */
    if (x->pid >= 0)
        snprintf(out, n, "closed its stdout");
    else if (WIFEXITED(x->status))
        snprintf(out, n, "exited with status %d", WEXITSTATUS(x->status));
    else if (WIFSIGNALED(x->status))
        snprintf(out, n, "was killed by signal %d", WTERMSIG(x->status));
    else
        snprintf(out, n, "ended");
}

static void external_destroy(void *ctx)
{
    External *x = ctx;
    if (!x)
        return;
    if (x->to_child >= 0)
        close(x->to_child);
    if (x->from_child >= 0)
        close(x->from_child);
    if (x->pid > 0 && !wait_gone(x, END_GRACE_S)) {
        kill(x->pid, SIGTERM);
        if (!wait_gone(x, END_GRACE_S)) {
            kill(x->pid, SIGKILL);
            while (x->pid > 0 && waitpid(x->pid, &x->status, 0) < 0 && errno == EINTR)
                ;
            x->pid = -1;
        }
    }
    free(x);
}

/* Write all of s to the non-blocking fd, waiting at most timeout s for room
 * in the pipe.  0, or an errno (ETIMEDOUT, EPIPE, ...). */
static int write_some(int fd, const char *s, size_t n, double timeout)
{
    int e = 0;
    double deadline = lev_wall_seconds() + timeout;
    while (n > 0) {
        ssize_t w = write(fd, s, n);
        if (w < 0 && errno == EAGAIN) {
            double left = deadline - lev_wall_seconds();
            if (left <= 0.0) {
                e = ETIMEDOUT;
                break;
            }
            struct pollfd pf = {fd, POLLOUT, 0};
            poll(&pf, 1, (int)ceil(left * 1e3));
            continue;
        }
        if (w < 0) {
            if (errno == EINTR)
                continue;
            e = errno;
            break;
        }
        s += w;
        n -= (size_t)w;
    }
    return e;
}

/* Write all of s to the controller's stdin, waiting at most input.timeout
 * for room in the pipe (the fd is non-blocking: a controller that answers
 * without reading its stdin must not hang us once the pipe is full), with
 * SIGPIPE blocked for this thread unless the process ignores it (the program
 * does, src/cli/main.c: then a write to a dead controller fails with EPIPE by
 * itself and the two mask calls per sample are saved; a library user's
 * disposition is left alone).  0, or an errno (ETIMEDOUT, EPIPE). */
static int write_all(const External *x, const char *s, size_t n)
{
    const int fd = x->to_child;
    const double timeout = x->timeout;
    if (x->pipe_ignored)
        return write_some(fd, s, n, timeout);
    sigset_t pipe_set, old;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
    int e = write_some(fd, s, n, timeout);
    if (e == EPIPE) {
        /* consume the SIGPIPE raised for this write unless one was already pending */
        sigset_t pend;
        sigpending(&pend);
        if (sigismember(&pend, SIGPIPE) && !sigismember(&old, SIGPIPE)) {
            const struct timespec zero = {0, 0};
            sigtimedwait(&pipe_set, NULL, &zero);
        }
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return e;
}

/* One line from the child within the timeout, into line (NUL-terminated,
 * without the newline).  0; -1 on end of file, -2 on timeout, -3 on a line
 * too long, -4 on a read error (errno in *e). */
static int read_line(External *x, char *line, size_t size, int *e)
{
    double deadline = lev_wall_seconds() + x->timeout;
    for (;;) {
        char *nl = memchr(x->buf, '\n', x->len);
        if (nl) {
            size_t k = (size_t)(nl - x->buf);
            size_t c = k < size - 1 ? k : size - 1;
            memcpy(line, x->buf, c);
            line[c] = '\0';
            memmove(x->buf, nl + 1, x->len - k - 1);
            x->len -= k + 1;
            return 0;
        }
        if (x->len >= sizeof x->buf)
            return -3;
        double left = deadline - lev_wall_seconds();
        if (left <= 0.0)
            return -2;
        struct pollfd pf = {x->from_child, POLLIN, 0};
        int r = poll(&pf, 1, (int)ceil(left * 1e3));
        if (r < 0) {
            if (errno == EINTR)
                continue;   /* a signal: the run loop sees its flag after this sample */
            *e = errno;
            return -4;
        }
        if (r == 0)
            continue;       /* the deadline check above decides */
        ssize_t n = read(x->from_child, x->buf + x->len, sizeof x->buf - x->len);
        if (n < 0) {
            if (errno == EINTR || errno == EAGAIN)
                continue;
            *e = errno;
            return -4;
        }
        if (n == 0)
            return -1;
        x->len += (size_t)n;
    }
}

static int external_step(void *ctx, const LevCtrlSample *s, double *u, char *err,
                         size_t err_size)
{
    External *x = ctx;
    char out[200];
    int n = snprintf(out, sizeof out, "%.17g %.17g %.17g %.17g\n", s->t, s->y, s->setpoint,
                     s->v_prev);
    int e = write_all(x, out, (size_t)n);
    if (e) {
        char how[80];
        if (e == EPIPE)
            describe_end(x, how, sizeof how);
        else if (e == ETIMEDOUT)
            snprintf(how, sizeof how, "did not read its stdin within input.timeout = %g s",
                     x->timeout);
        else
            snprintf(how, sizeof how, "cannot be written to: %s", strerror(e));
        levc_set_err(err, err_size, "%s: input.command: %s %s at t = %.6f s", x->source, x->what,
                     how, s->t);
        return -1;
    }
    char line[LINE_MAX_BYTES];
    int rc = read_line(x, line, sizeof line, &e);
    if (rc == -1) {
        char how[80];
        describe_end(x, how, sizeof how);
        levc_set_err(err, err_size, "%s: input.command: %s %s at t = %.6f s (no answer to the "
                     "sample)", x->source, x->what, how, s->t);
        return -1;
    }
    if (rc == -2) {
        levc_set_err(err, err_size, "%s: input.command: %s did not answer within input.timeout = "
                     "%g s at t = %.6f s (flush stdout after each line)", x->source, x->what,
                     x->timeout, s->t);
        return -1;
    }
    if (rc == -3 || rc == -4) {
        levc_set_err(err, err_size, "%s: input.command: %s: %s at t = %.6f s", x->source, x->what,
                     rc == -3 ? "an answer longer than 4096 bytes" : strerror(e), s->t);
        return -1;
    }
    /* the line: one number, blanks (and a Windows \r) around it allowed */
    char *a = line + strspn(line, " \t");
    char *end;
    errno = 0;
    double v = strtod(a, &end);
    bool ok = end != a && errno != ERANGE;
    end += strspn(end, " \t\r");
    if (!ok || *end != '\0' || !isfinite(v)) {
        levc_set_err(err, err_size, "%s: input.command: %s answered '%.60s' at t = %.6f s, not a "
                     "finite voltage", x->source, x->what, line, s->t);
        return -1;
    }
    *u = v;
    return 0;
}

/* The scene's folder ("." for a bare file name). */
static void scene_dir(const char *source, char *dir, size_t n)
{
    const char *slash = strrchr(source, '/');
    if (!slash)
        snprintf(dir, n, ".");
    else if (slash == source)
        snprintf(dir, n, "/");
    else
        snprintf(dir, n, "%.*s", (int)(slash - source), source);
}

int levc_external_open(const LevModel *m, double T, LevcLaw *out, char *err, size_t err_size)
{
    const LevInputSpec *in = &m->input;
    External *x = calloc(1, sizeof *x);
    if (!x) {
        levc_set_err(err, err_size, "%s: out of memory", m->source);
        return -1;
    }
    x->pid = -1;
    x->to_child = x->from_child = -1;
    x->timeout = in->timeout;
    x->source = m->source;
    size_t w = 0;
    for (int k = 0; k < in->n_command && w < sizeof x->what; k++)
        w += (size_t)snprintf(x->what + w, sizeof x->what - w, "%s%s", k ? " " : "'",
                              in->command[k]);
    if (w < sizeof x->what - 1)
        snprintf(x->what + w, sizeof x->what - w, "'");
    char dir[1024];
    scene_dir(strcmp(m->source, "<default>") ? m->source : ".", dir, sizeof dir);

    int in_p[2], out_p[2], ex_p[2];   /* child's stdin, child's stdout, exec failure report */
    if (pipe2(in_p, O_CLOEXEC) != 0) {
        levc_set_err(err, err_size, "%s: input.command: pipe: %s", m->source, strerror(errno));
        free(x);
        return -1;
    }
    if (pipe2(out_p, O_CLOEXEC) != 0) {
        levc_set_err(err, err_size, "%s: input.command: pipe: %s", m->source, strerror(errno));
        close(in_p[0]);
        close(in_p[1]);
        free(x);
        return -1;
    }
    if (pipe2(ex_p, O_CLOEXEC) != 0) {
        levc_set_err(err, err_size, "%s: input.command: pipe: %s", m->source, strerror(errno));
        close(in_p[0]);
        close(in_p[1]);
        close(out_p[0]);
        close(out_p[1]);
        free(x);
        return -1;
    }
    fflush(NULL);   /* no buffered output of ours duplicated into the child */
    pid_t pid = fork();
    if (pid == 0) {
        /* the child: only async-signal-safe calls until exec */
        int e;
        signal(SIGINT, SIG_IGN);       /* the simulator ends it (see the top of the file) */
        signal(SIGPIPE, SIG_DFL);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, NULL);
        if (dup2(in_p[0], 0) < 0 || dup2(out_p[1], 1) < 0) {
            e = errno;
            (void)!write(ex_p[1], &e, sizeof e);
            _exit(127);
        }
        if (chdir(dir) != 0) {
            e = -errno;   /* negative: chdir, positive: exec */
            (void)!write(ex_p[1], &e, sizeof e);
            _exit(127);
        }
        execvp(in->command[0], in->command);
        e = errno;
        (void)!write(ex_p[1], &e, sizeof e);
        _exit(127);
    }
    int fe = errno;
    close(in_p[0]);
    close(out_p[1]);
    close(ex_p[1]);
    if (pid < 0) {
        levc_set_err(err, err_size, "%s: input.command: cannot start %s: fork: %s", m->source,
                     x->what, strerror(fe));
        close(in_p[1]);
        close(out_p[0]);
        close(ex_p[0]);
        free(x);
        return -1;
    }
    x->pid = pid;
    x->to_child = in_p[1];
    fcntl(x->to_child, F_SETFL, fcntl(x->to_child, F_GETFL) | O_NONBLOCK);
    x->from_child = out_p[0];
    /* exec succeeded when the report pipe closes empty (O_CLOEXEC) */
    int ce = 0;
    ssize_t r;
    do
        r = read(ex_p[0], &ce, sizeof ce);
    while (r < 0 && errno == EINTR);
    close(ex_p[0]);
    if (r == (ssize_t)sizeof ce) {
        if (ce < 0)
            levc_set_err(err, err_size, "%s: input.command: cannot start %s: cannot enter the "
                         "scene's folder %s: %s", m->source, x->what, dir, strerror(-ce));
        else
            levc_set_err(err, err_size, "%s: input.command: cannot start %s: %s", m->source,
                         x->what, strerror(ce));
        external_destroy(x);
        return -1;
    }
    char hello[160];
    int n = snprintf(hello, sizeof hello,
                     "levitator-controller 1 sample_period=%.17g fields=t,y,setpoint,v_prev\n", T);
    struct sigaction cur;
    x->pipe_ignored = sigaction(SIGPIPE, NULL, &cur) == 0 && cur.sa_handler == SIG_IGN;
    int e = write_all(x, hello, (size_t)n);
    if (e) {
        char how[80];
        if (e == EPIPE)
            describe_end(x, how, sizeof how);
        else
            snprintf(how, sizeof how, "cannot be written to: %s", strerror(e));
        levc_set_err(err, err_size, "%s: input.command: %s %s before the first sample",
                     m->source, x->what, how);
        external_destroy(x);
        return -1;
    }
    *out = (LevcLaw){x, external_step, external_destroy};
    return 0;
}
