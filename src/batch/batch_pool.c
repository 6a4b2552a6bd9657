#define _GNU_SOURCE 1   /* pipe2 */
/* The local pool (see batch_pool.h). */
#include "batch/batch_pool.h"

#include "run/run_job.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

/* A worker's messages: a case begins (len = -1), a case ended (exit, payload). */
typedef struct Msg {
    long k;
    int exit;
    long len;                   /* -1: begin; else the payload's bytes that follow */
} Msg;

int lev_pool_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

static int write_full(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* 0 done, 1 end of file before the first byte, -1 error or a short message. */
static int read_full(int fd, void *buf, size_t n)
{
    char *p = buf;
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, p + got, n - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r == 0)
            return got == 0 ? 1 : -1;
        if (r < 0)
            return -1;
        got += (size_t)r;
    }
    return 0;
}

static void worker(const LevPoolSpec *p, long *next, int fd)
{
    if (p->quiet_workers) {
        int nul = open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (nul >= 0) {
            dup2(nul, 2);
            close(nul);
        }
    }
    for (;;) {
        if (lev_job_stop)
            break;
        long i = __atomic_fetch_add(next, 1, __ATOMIC_SEQ_CST);
        if (i >= p->n)
            break;
        long k = p->cases[i];
        Msg m = {k, 0, -1};
        if (write_full(fd, &m, sizeof m) != 0)
            break;
        char *payload = NULL;
        size_t len = 0;
        m.exit = p->work(p->ctx, k, &payload, &len);
        m.len = payload ? (long)len : 0;
        int rc = write_full(fd, &m, sizeof m);
        if (rc == 0 && m.len > 0)
            rc = write_full(fd, payload, (size_t)m.len);
        free(payload);
        if (rc != 0)
            break;
    }
    fflush(NULL);
    _exit(0);
}

/* Fork up to jobs workers, each with a close-on-exec pipe back: pid[w],
 * fd[w] (the read end), running[w] = -1.  How many started (fewer when a
 * pipe or fork fails). */
static int start_workers(const LevPoolSpec *p, long *next, int jobs, pid_t *pid, int *fd,
                         long *running)
{
    int started = 0;
    for (int w = 0; w < jobs; w++) {
        int pp[2];
        /* close-on-exec: an external controller a worker starts must not hold
         * the pool's pipe (its children would keep the pool waiting) */
        if (pipe2(pp, O_CLOEXEC) != 0)
            break;
        pid_t c = fork();
        if (c < 0) {
            close(pp[0]);
            close(pp[1]);
            break;
        }
        if (c == 0) {
            close(pp[0]);
            for (int v = 0; v < w; v++)
                close(fd[v]);
            worker(p, next, pp[1]);
        }
        close(pp[1]);
        pid[w] = c;
        fd[w] = pp[0];
        running[w] = -1;
        started++;
    }
    return started;
}

/* Worker w's pipe is readable: a message (a case started, len < 0; or
 * done, with its payload, handed to p->done), or the end of the pipe (the
 * worker is reaped, *open_fds counts it off; a case in hand is reported as
 * failed with why the worker died). */
static void serve_worker(const LevPoolSpec *p, int w, const pid_t *pid, int *fd, long *running,
                         int *open_fds)
{
    Msg m;
    int rc = read_full(fd[w], &m, sizeof m);
    char *payload = NULL;
    if (rc == 0 && m.len > 0) {
        payload = malloc((size_t)m.len + 1);
        if (!payload || read_full(fd[w], payload, (size_t)m.len) != 0)
            rc = -1;
        else
            payload[m.len] = '\0';
    }
    if (rc != 0) {
        close(fd[w]);
        fd[w] = -1;
        (*open_fds)--;
        int st = 0;
        waitpid(pid[w], &st, 0);
        if (running[w] >= 0) {
            char why[128];
            if (WIFSIGNALED(st))
                snprintf(why, sizeof why, "worker died of signal %d", WTERMSIG(st));
            else
                snprintf(why, sizeof why, "worker exited with status %d", WEXITSTATUS(st));
            p->done(p->ctx, running[w], -1, why, strlen(why));
            running[w] = -1;
        }
        free(payload);
        return;
    }
    if (m.len < 0) {
        running[w] = m.k;
    } else {
        running[w] = -1;
        p->done(p->ctx, m.k, m.exit, payload, payload ? (size_t)m.len : 0);
    }
    free(payload);
}

int lev_pool_run(const LevPoolSpec *p)
{
    if (p->n <= 0)
        return 0;
    int jobs = p->jobs < 1 ? 1 : p->jobs;
    if (jobs > p->n)
        jobs = (int)p->n;
    long *next = mmap(NULL, sizeof *next, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (next == MAP_FAILED)
        return -1;
    *next = 0;
    pid_t *pid = calloc((size_t)jobs, sizeof *pid);
    int *fd = calloc((size_t)jobs, sizeof *fd);
    long *running = calloc((size_t)jobs, sizeof *running);   /* the case in hand, -1 none */
    if (!pid || !fd || !running) {
        free(pid);
        free(fd);
        free(running);
        munmap(next, sizeof *next);
        return -1;
    }
    lev_job_catch_signals();
    fflush(NULL);
    int started = start_workers(p, next, jobs, pid, fd, running);
    if (started == 0) {
        free(pid);
        free(fd);
        free(running);
        munmap(next, sizeof *next);
        return -1;
    }
    int open_fds = started;
    bool forwarded = false;
    struct pollfd *pf = calloc((size_t)started, sizeof *pf);
    while (open_fds > 0 && pf) {
        if (lev_job_stop && !forwarded) {
            /* a signal to the parent alone (kill PID): pass it on */
            for (int w = 0; w < started; w++)
                if (fd[w] >= 0)
                    kill(pid[w], lev_job_signal ? (int)lev_job_signal : SIGTERM);
            forwarded = true;
        }
        for (int w = 0; w < started; w++) {
            pf[w].fd = fd[w];
            pf[w].events = POLLIN;
            pf[w].revents = 0;
        }
        int r = poll(pf, (nfds_t)started, -1);
        if (r < 0)
            continue;   /* EINTR: a signal; forwarded at the top */
        for (int w = 0; w < started; w++) {
            if (fd[w] < 0 || !(pf[w].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            serve_worker(p, w, pid, fd, running, &open_fds);
        }
    }
    free(pf);
    free(pid);
    free(fd);
    free(running);
    munmap(next, sizeof *next);
    return lev_job_stop ? 128 + (lev_job_signal ? (int)lev_job_signal : SIGINT) : 0;
}
