/* Progress of the report on stderr: one line per experiment and one run counter
 * per experiment. On a terminal the counter updates in place after each run; in
 * a log (stderr not a terminal) a line "[k/n] i/m runs, t s" follows at least
 * every 10 s while an experiment runs, from a watchdog thread. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "core/context.h"

struct report_progress_state {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    pthread_t thread;
    int thread_ok, stop;
    int tty;
    double interval_s;       /* log lines at least this often */
    /* the running experiment */
    int running, index, count;
    char line[320];          /* "[k/n] title (ref) ... " */
    int line_open;           /* the line above is printed without its newline */
    double t0, last_s;       /* its start, the last line printed (monotonic s) */
    int done, total, base;   /* runs finished / announced in this experiment; finished before this batch */
};

static double mono_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A log line for the running experiment (mutex held). */
static void log_line(report_progress_state *p, double now)
{
    if (p->line_open) fputc('\n', stderr);
    p->line_open = 0;
    if (p->total > 0)
        fprintf(stderr, "[%d/%d] %d/%d runs, %.0f s\n", p->index + 1, p->count, p->done, p->total, now - p->t0);
    else
        fprintf(stderr, "[%d/%d] running, %.0f s\n", p->index + 1, p->count, now - p->t0);
    fflush(stderr);
    p->last_s = now;
}

static void *watchdog(void *arg)
{
    report_progress_state *p = arg;
    pthread_mutex_lock(&p->mu);
    while (!p->stop) {
        double now = mono_s();
        if (p->running && now - p->last_s >= p->interval_s) log_line(p, now);
        double wait = p->running ? p->last_s + p->interval_s - now : p->interval_s;
        if (wait < 0.05) wait = 0.05;
        struct timespec until;
        clock_gettime(CLOCK_REALTIME, &until);
        double s = (double)until.tv_sec + 1e-9 * (double)until.tv_nsec + wait;
        until.tv_sec = (time_t)s;
        until.tv_nsec = (long)((s - (double)until.tv_sec) * 1e9);
        pthread_cond_timedwait(&p->cv, &p->mu, &until);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

report_progress_state *report_progress_start(int tty, double interval_s)
{
    report_progress_state *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->cv, NULL);
    p->tty = tty;
    p->interval_s = interval_s;
    if (!tty) p->thread_ok = !pthread_create(&p->thread, NULL, watchdog, p);
    return p;
}

void report_progress_stop(report_progress_state *p)
{
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->stop = 1;
    pthread_cond_signal(&p->cv);
    pthread_mutex_unlock(&p->mu);
    if (p->thread_ok) pthread_join(p->thread, NULL);
    pthread_cond_destroy(&p->cv);
    pthread_mutex_destroy(&p->mu);
    free(p);
}

void report_progress_begin(report_progress_state *p, int index, int count, const char *title, const char *ref)
{
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->running = 1;
    p->index = index;
    p->count = count;
    p->done = p->total = p->base = 0;
    snprintf(p->line, sizeof p->line, "[%d/%d] %s (%s) ... ", index + 1, count, title, ref);
    fputs(p->line, stderr);
    fflush(stderr);
    p->line_open = 1;
    p->t0 = p->last_s = mono_s();
    pthread_mutex_unlock(&p->mu);
}

void report_progress_end(report_progress_state *p, const char *result)
{
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->running = 0;
    if (p->tty) fprintf(stderr, "\r%s%20s\r%s", p->line, "", p->line);
    else if (!p->line_open) fprintf(stderr, "[%d/%d] finished: ", p->index + 1, p->count);
    fprintf(stderr, "%s\n", result);
    fflush(stderr);
    p->line_open = 0;
    pthread_mutex_unlock(&p->mu);
}

void report_runs_begin(report_ctx *ctx, int n)
{
    report_progress_state *p = ctx->prog;
    if (!p || n <= 0) return;
    pthread_mutex_lock(&p->mu);
    p->base = p->done;
    p->total += n;
    pthread_mutex_unlock(&p->mu);
}

void report_progress(int done, int total, void *user)
{
    const report_ctx *ctx = user;
    report_progress_state *p = ctx->prog;
    (void)total;
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    p->done = p->base + done;
    if (p->tty) {
        fprintf(stderr, "\r%s%d/%d runs", p->line, p->done, p->total);
        fflush(stderr);
    }
    pthread_mutex_unlock(&p->mu);
}
