/* input.type external: a controller in another process, in any language,
 * in lockstep with the simulation over its stdin and stdout.
 *
 * Protocol (docs/design.md, "Inputs and controllers"; docs/levitator.1):
 *     -> levitator-controller 1 sample_period=0.01 fields=t,y,setpoint,v_prev
 *        (input.protocol 2: "levitator-controller 2 ..." with the facts
 *        appended as more name=value words: dt, v_max, i_max, v_hover,
 *        omega_hover, i_hover, setpoint, A, B, C, D; matrices row-major,
 *        comma separated)
 *     -> t y setpoint v_prev          one line per sample, %.17g, space separated
 *     <- voltage                      one line, a finite number (levc_parse_answer)
 * Exactly one answer line per sample: a second line (sent before the next
 * sample) is an error, not read as the next answer.
 * The command runs with the scene's folder as its working directory, in a
 * process group of its own, with no descriptor of ours but its stdin and
 * stdout (every other one is marked close-on-exec in the child before the
 * exec); its stderr is ours.  It ignores SIGINT: an interrupt stops the run
 * at a step boundary (also while we wait for an answer: levc_set_stop_flag)
 * and the simulator then ends the controller itself, so the outputs hold
 * whole samples.  Ending it (destroy): close its stdin (a well-behaved
 * controller exits at end of file), wait up to END_GRACE_S, then SIGTERM to
 * its process group (children it started included, also when it exited
 * itself), the same again, then SIGKILL to the group; always reaped (no
 * zombie).  Writes block SIGPIPE for the calling thread and consume a
 * pending one, so a controller that died gives an error message (EPIPE)
 * instead of killing us. */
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
#define POLL_SLICE_MS 100    /* ms, the longest poll between looks at the stop flag */

static volatile int *stop_flag;   /* levc_set_stop_flag */

void levc_set_stop_flag(volatile int *flag) { stop_flag = flag; }

static bool stop_asked(void) { return stop_flag && *stop_flag; }

typedef struct External {
    pid_t pid;               /* -1 once reaped */
    pid_t pgid;              /* its process group (= its first pid), 0 before the start */
    int to_child;            /* its stdin (write end), -1 when closed */
    int from_child;          /* its stdout (read end) */
    double timeout;          /* s */
    const char *source;      /* scene, for messages */
    char what[256];          /* the command as written, for messages */
    char buf[LINE_MAX_BYTES];
    size_t len;              /* bytes in buf */
    int status;              /* wait status once reaped */
    long samples;            /* sample lines sent */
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

/* Wait until the controller is reaped and no process is left in its group. */
static bool group_gone(External *x, double seconds)
{
    double end = lev_wall_seconds() + seconds;
    for (;;) {
        reaped(x);
        if (x->pid < 0 && kill(-x->pgid, 0) != 0 && errno == ESRCH)
            return true;
        if (lev_wall_seconds() >= end)
            return false;
        struct timespec ts = {0, 2000000};   /* 2 ms */
        nanosleep(&ts, NULL);
    }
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
    bool gone = x->pid < 0 || wait_gone(x, END_GRACE_S);
    if (x->pgid > 0) {
        /* the group: the controller if it is still there, and whatever it
         * left running (sh -c 'daemon & exec ctl'); the group's id cannot be
         * reused while one of its members lives */
        if (kill(-x->pgid, SIGTERM) == 0 && !(gone = group_gone(x, END_GRACE_S)))
            kill(-x->pgid, SIGKILL);
    } else if (!gone) {
        kill(x->pid, SIGTERM);
        if (!wait_gone(x, END_GRACE_S))
            kill(x->pid, SIGKILL);
    }
    while (x->pid > 0 && waitpid(x->pid, &x->status, 0) < 0 && errno == EINTR)
        ;
    x->pid = -1;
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

/* One line from the child within the timeout, into line (without the
 * newline; *len bytes, NULs kept, then a NUL).  0; -1 on end of file, -2 on
 * timeout, -3 on a line too long, -4 on a read error (errno in *e), -5 when
 * the stop flag was set (SIGINT, SIGTERM) while waiting. */
static int read_line(External *x, char *line, size_t size, size_t *len, int *e)
{
    double deadline = lev_wall_seconds() + x->timeout;
    for (;;) {
        char *nl = memchr(x->buf, '\n', x->len);
        if (nl) {
            size_t k = (size_t)(nl - x->buf);
            size_t c = k < size - 1 ? k : size - 1;
            memcpy(line, x->buf, c);
            line[c] = '\0';
            *len = c;
            memmove(x->buf, nl + 1, x->len - k - 1);
            x->len -= k + 1;
            return 0;
        }
        if (x->len >= sizeof x->buf)
            return -3;
        if (stop_asked())
            return -5;
        double left = deadline - lev_wall_seconds();
        if (left <= 0.0)
            return -2;
        struct pollfd pf = {x->from_child, POLLIN, 0};
        int ms = (int)ceil(left * 1e3);
        int r = poll(&pf, 1, ms < POLL_SLICE_MS ? ms : POLL_SLICE_MS);
        if (r < 0) {
            if (errno == EINTR)
                continue;   /* a signal: the stop flag is looked at above */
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
    /* an answer must come only after its sample: anything already there is a
     * second line for the last one (the two would desynchronise silently) */
    struct pollfd pf = {x->from_child, POLLIN, 0};
    if (x->len == 0 && poll(&pf, 1, 0) == 1 && (pf.revents & POLLIN)) {
        ssize_t r = read(x->from_child, x->buf, sizeof x->buf);
        if (r > 0)
            x->len = (size_t)r;
    }
    if (x->len > 0) {
        if (x->samples == 0)
            levc_set_err(err, err_size, "%s: input.command: %s wrote before the first sample "
                         "('%.40s...'): answer each sample with exactly one line", x->source,
                         x->what, x->buf);
        else
            levc_set_err(err, err_size, "%s: input.command: %s sent more than one line for the "
                         "sample before t = %.6f s ('%.40s...'): answer each sample with exactly "
                         "one line", x->source, x->what, s->t, x->buf);
        return -1;
    }
    x->samples++;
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
    size_t len = 0;
    int rc = read_line(x, line, sizeof line, &len, &e);
    if (rc == -5) {
        levc_set_err(err, err_size, "%s: input.command: %s: interrupted while waiting for the "
                     "answer at t = %.6f s", x->source, x->what, s->t);
        return -1;
    }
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
    double v;
    if (levc_parse_answer(line, len, &v) != 0) {
        bool nul = memchr(line, '\0', len) != NULL;
        levc_set_err(err, err_size, "%s: input.command: %s answered '%.60s%s' at t = %.6f s, not "
                     "a finite voltage%s", x->source, x->what, line, nul ? "\\0..." : "", s->t,
                     nul ? " (a NUL byte inside the line)" : "");
        return -1;
    }
    *u = v;
    return 0;
}

int levc_parse_answer(const char *line, size_t n, double *v)
{
    /* one number, blanks (and a Windows \r) around it allowed; the bytes are
     * copied so that strtod stops at the end of the line and a NUL inside
     * the line is seen as one ("3.3\0junk" is not 3.3) */
    char buf[LINE_MAX_BYTES];
    if (n >= sizeof buf || memchr(line, '\0', n))
        return -1;
    memcpy(buf, line, n);
    buf[n] = '\0';
    char *a = buf + strspn(buf, " \t");
    char *end;
    errno = 0;
    double x = strtod(a, &end);
    bool ok = end != a && errno != ERANGE;
    end += strspn(end, " \t\r");
    if (!ok || *end != '\0' || !isfinite(x))
        return -1;
    *v = x;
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

/* The child after fork: stdin from in_fd, stdout to out_fd, a process group
 * of its own, no descriptor of ours, in the scene's folder dir, then exec
 * input.command; a failure is reported as an errno on ex_fd (negative: chdir,
 * positive: exec).  Only async-signal-safe calls until exec. */
static _Noreturn void exec_child(const LevInputSpec *in, const char *dir, int in_fd, int out_fd,
                                 int ex_fd)
{
    /* the child: only async-signal-safe calls until exec */
    int e;
    setpgid(0, 0);                 /* a group of its own: ended with the run, children included */
    signal(SIGINT, SIG_IGN);       /* the simulator ends it (see the top of the file) */
    signal(SIGPIPE, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    if (dup2(in_fd, 0) < 0 || dup2(out_fd, 1) < 0) {
        e = errno;
        (void)!write(ex_fd, &e, sizeof e);
        _exit(127);
    }
    /* no descriptor of ours reaches the controller (a sweep worker's
     * pipe would keep the pool waiting for a controller's children, and
     * could be written to), also those a library opened without
     * O_CLOEXEC; the report pipe ex_fd is close-on-exec already */
    if (close_range(3, ~0U, CLOSE_RANGE_CLOEXEC) != 0)
        for (int fd = 3; fd < 4096; fd++)
            fcntl(fd, F_SETFD, FD_CLOEXEC);
    if (chdir(dir) != 0) {
        e = -errno;   /* negative: chdir, positive: exec */
        (void)!write(ex_fd, &e, sizeof e);
        _exit(127);
    }
    execvp(in->command[0], in->command);
    e = errno;
    (void)!write(ex_fd, &e, sizeof e);
    _exit(127);
}

/* The handshake line into hello (size bytes): "levitator-controller
 * PROTOCOL sample_period=T fields=...", with protocol 2 also the facts
 * (levc_facts: dt, limits, hover, setpoint, A, B, C, D).  Its length. */
static int hello_line(const LevModel *m, double T, char *hello, size_t size)
{
    const LevInputSpec *in = &m->input;
    int n = snprintf(hello, size,
                     "levitator-controller %d sample_period=%.17g fields=t,y,setpoint,v_prev",
                     in->protocol >= 2 ? 2 : 1, T);
    if (in->protocol >= 2) {
        LevCtrlFacts f;
        levc_facts(m, T, &f);
        n += snprintf(hello + n, size - (size_t)n, " dt=%.17g v_max=%.17g i_max=%.17g "
                      "v_hover=%.17g omega_hover=%.17g i_hover=%.17g setpoint=%.17g", f.dt,
                      f.v_max, f.i_max, f.v_hover, f.omega_hover, f.i_hover, f.setpoint);
        const struct { const char *name; const double *v; int count; } mat[] = {
            {"A", &f.A[0][0], 16}, {"B", &f.B[0][0], 8}, {"C", f.C, 4}, {"D", f.D, 2}};
        for (int k = 0; k < 4; k++)
            for (int i = 0; i < mat[k].count; i++)
                n += snprintf(hello + n, size - (size_t)n, "%s%s%s%.17g", i ? "" : " ",
                              i ? "" : mat[k].name, i ? "," : "=", mat[k].v[i]);
    }
    n += snprintf(hello + n, size - (size_t)n, "\n");
    return n;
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
    if (pid == 0)
        exec_child(in, dir, in_p[0], out_p[1], ex_p[1]);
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
    setpgid(pid, pid);   /* as the child does: whichever runs first (EACCES after its exec) */
    x->pgid = pid;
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
    char hello[2048];
    int n = hello_line(m, T, hello, sizeof hello);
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
