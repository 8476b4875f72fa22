/* The report's run loop: every experiment in order (the list the build generates from
 * report/experiments/NN_name.c), then summary.json and report.html, all under temporary names
 * until the report is committed (core/files.c). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/context.h"
#include "figures/plot.h"
#include "fss/sweep.h"
#include "fss_version.h"
#include "io/output_file.h"
#include "report.h"

/* The experiments, in the order of their file names (report_experiments.h is generated). */
#define REPORT_EXPERIMENT_ENTRY(sym) extern const report_experiment sym;
#include "report_experiments.h"
#undef REPORT_EXPERIMENT_ENTRY
#define REPORT_EXPERIMENT_ENTRY(sym) &sym,
static const report_experiment *const experiments[] = {
#include "report_experiments.h"
};
#undef REPORT_EXPERIMENT_ENTRY
enum { NEXP = sizeof experiments / sizeof experiments[0] };

const char *report_footer(const report_ctx *ctx) { return ctx->footer; }

const char *report_footer_models(const report_ctx *ctx, const fss_model *a, const fss_model *b, char *buf, size_t n)
{
    if (b && b->def.preset == a->def.preset && b->hash == a->hash) b = NULL;
    int k = snprintf(buf, n, "fss %s (git %s), preset %s, model %016llx", FSS_VERSION, FSS_GIT_REV,
                     fss_preset_name(a->def.preset), (unsigned long long)a->hash);
    if (b && k >= 0 && (size_t)k < n)
        k += snprintf(buf + k, n - (size_t)k, "; preset %s, model %016llx", fss_preset_name(b->def.preset),
                      (unsigned long long)b->hash);
    if (ctx->quick && k >= 0 && (size_t)k < n) snprintf(buf + k, n - (size_t)k, ", quick");
    return buf;
}

void report_setting_add(report_ctx *ctx, const char *name, const char *fmt, ...)
{
    if (ctx->nsettings >= REPORT_MAX_SETTINGS) return;
    report_setting *s = &ctx->settings[ctx->nsettings++];
    snprintf(s->section, sizeof s->section, "%s", ctx->exp ? ctx->exp->key : "");
    snprintf(s->name, sizeof s->name, "%s", name);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->value, sizeof s->value, fmt, ap);
    va_end(ap);
}

double report_pick(const report_ctx *ctx, double full, double quick) { return ctx->quick ? quick : full; }

/* report_parallel on the library's thread pool (fss_parallel_for): this rank's units. */
typedef struct {
    int *status;
    const int *todo;
    int (*fn)(int, void *);
    void *user;
} par_job;

static void par_one(int k, void *arg)
{
    par_job *j = arg;
    int i = j->todo[k];
    j->status[i] = j->fn(i, j->user);
}

int report_parallel(report_ctx *ctx, int n, int (*fn)(int i, void *user), void *user, const report_slots *out,
                    int nout)
{
    if (n <= 0) return 0;
    long base = report_split(ctx, n);
    int *status = calloc((size_t)n, sizeof(int)), *todo = calloc((size_t)n, sizeof(int));
    report_slots *all = calloc((size_t)nout + 1, sizeof *all);
    if (!status || !todo || !all) {
        free(status);
        free(todo);
        free(all);
        if (ctx->nranks > 1) report_rank_fail(ctx, 1, "out of memory (a loop of %d units)", n);
        return FSS_ERR_NOMEM;
    }
    int nt = 0;
    for (int i = 0; i < n; i++)
        if (report_owner(ctx, base, i) == ctx->rank) todo[nt++] = i;
    par_job j = {status, todo, fn, user};
    report_runs_begin(ctx, nt);
    double t0 = report_now_s();
    if (fss_parallel_for(nt, ctx->jobs, par_one, &j, report_progress, ctx))
        for (int k = 0; k < nt; k++) status[todo[k]] = FSS_ERR_NOMEM;
    ctx->loop_s += report_now_s() - t0;
    /* the results and the return values of the other ranks' units */
    if (nout > 0) memcpy(all, out, (size_t)nout * sizeof *all);
    all[nout] = (report_slots){status, sizeof(int), sizeof(int), n};
    report_share_slots(ctx, base, n, all, nout + 1);
    int r = 0;
    for (int i = 0; i < n && !r; i++) r = status[i];
    free(status);
    free(todo);
    free(all);
    return r;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void one_bcast(void *user, int root, void *buf, size_t n) { (void)user, (void)root, (void)buf, (void)n; }
static void one_abort(void *user, int code)
{
    (void)user;
    exit(code);
}
static const report_ranks one_process = {0, 1, one_bcast, one_abort, NULL, 0, NULL};

/* The figures other ranks drew (draw_all) to rank 0, into their temporary names: 0, or 4 on
 * rank 0 when one could not be written (then the report is not committed). Collective. */
static int gather_figures(report_ctx *ctx)
{
    int rc = 0;
    for (int i = 0; i < ctx->nfiles; i++) {
        int r = ctx->file_owner[i];
        if (r == 0) continue;
        char path[1300];
        void *buf = NULL;
        size_t len = 0;
        if (ctx->rank == r) { /* read the private copy */
            snprintf(path, sizeof path, "%s/%s", ctx->ranks->privdir, ctx->files[i]);
            FILE *fp = fopen(path, "rb");
            long n = -1;
            if (fp && !fseek(fp, 0, SEEK_END) && (n = ftell(fp)) >= 0 && !fseek(fp, 0, SEEK_SET) &&
                (buf = malloc((size_t)n + 1)) && fread(buf, 1, (size_t)n, fp) == (size_t)n)
                len = (size_t)n;
            else
                report_rank_fail(ctx, 4, "cannot read back %s: %s", path, strerror(errno));
            fclose(fp);
            remove(path);
        }
        report_share_from(ctx, r, &buf, &len);
        if (ctx->rank == 0 && !rc) { /* written and verified as every file of the report */
            report_tmp_name(ctx, ctx->files[i], path, sizeof path);
            FILE *fp = fopen(path, "wb");
            if (!fp || fwrite(buf, 1, len, fp) != len) {
                snprintf(ctx->err, sizeof ctx->err, "cannot write %s/%s: %s", ctx->outdir, ctx->files[i], strerror(errno));
                if (fp) fclose(fp);
                rc = 4; /* an output could not be written (the CLI's exit code 4) */
            } else {
                rc = report_file_finish(ctx, fp, path, ctx->files[i]);
            }
            if (rc) fprintf(stderr, "fss report: %s\n", ctx->err);
        }
        free(buf);
    }
    return rc;
}

int report_device_available(const char *device) { return rp_device_available(device); }

/* 1 when key is one of the comma-separated keys in list. */
static int key_listed(const char *list, const char *key)
{
    size_t n = strlen(key);
    for (const char *p = list; *p;) {
        size_t m = strcspn(p, ",");
        if (m == n && !strncmp(p, key, n)) return 1;
        p += m;
        if (*p) p++;
    }
    return 0;
}

int report_check_only(const char *only, char *err, size_t errlen)
{
    char key[64];
    for (const char *p = only; ; ) {
        size_t m = strcspn(p, ",");
        snprintf(key, sizeof key, "%.*s", (int)(m < sizeof key - 1 ? m : sizeof key - 1), p);
        int found = 0;
        for (int e = 0; e < NEXP; e++) found |= m < sizeof key && !strcmp(experiments[e]->key, key);
        if (!found) {
            int k = snprintf(err, errlen, "--only '%s': '%s' is not an experiment (one of", only, key);
            for (int e = 0; e < NEXP && k > 0 && (size_t)k < errlen; e++)
                k += snprintf(err + k, errlen - (size_t)k, "%s %s", e ? "," : "", experiments[e]->key);
            if (k > 0 && (size_t)k < errlen) snprintf(err + k, errlen - (size_t)k, ")");
            return 2;
        }
        p += m;
        if (!*p) return 0;
        p++;
    }
}

/* --only into a directory that holds a report of more sections: say, before the runs, that its
 * figures of the other sections go when this report is committed (remove_stale). */
static void warn_only_replaces(const report_options *o)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/summary.json", o->outdir);
    json_t *old = json_load_file(path, 0, NULL);
    size_t i;
    json_t *fig;
    int n = 0;
    char sections[300] = "";
    json_array_foreach(json_object_get(old, "figures"), i, fig)
    {
        const char *sec = json_string_value(json_object_get(fig, "section"));
        if (!sec || key_listed(o->only, sec)) continue;
        n += 1 + (json_string_value(json_object_get(fig, "svg")) != NULL);
        if (!key_listed(sections, sec) && strlen(sections) + strlen(sec) + 2 < sizeof sections)
            snprintf(sections + strlen(sections), sizeof sections - strlen(sections), "%s%s", sections[0] ? "," : "", sec);
    }
    if (n)
        fprintf(stderr, "fss report: warning: --only %s into %s, which holds a report with %d figure file%s of other sections "
                        "(%s): this report replaces it and removes them when it is written (another --out keeps it)\n",
                o->only, o->outdir, n, n == 1 ? "" : "s", sections);
    json_decref(old);
}

/* Seconds between progress lines in a log: 10, or FSS_REPORT_PROGRESS_S (0.1..3600; for tests). */
static double progress_interval_s(void)
{
    const char *e = getenv("FSS_REPORT_PROGRESS_S");
    char *end;
    double v = e ? strtod(e, &end) : 10.0;
    return e && end != e && !*end && v >= 0.1 && v <= 3600 ? v : 10.0;
}

int report_run(const report_options *o)
{
    report_ctx *ctx = calloc(1, sizeof *ctx);
    const report_ranks *ranks = o->ranks && o->ranks->size > 1 ? o->ranks : &one_process;
    if (!ctx) {
        fprintf(stderr, "fss report: out of memory\n");
        if (ranks->size > 1) ranks->abort(ranks->user, 1); /* the others would wait for this rank */
        return 1;
    }
    int rc = 2;
    ctx->ranks = ranks;
    ctx->rank = ranks->rank;
    ctx->nranks = ranks->size;
    if (ranks->rank > 0 && ranks->privdir && ranks->privdir[0])
        report_pending_dir(ranks->privdir);
    ctx->model = o->model;
    ctx->paper = o->paper;
    ctx->physical = o->physical;
    ctx->design[0] = o->design_paper;
    ctx->design[1] = o->design_physical;
    ctx->fast = o->fast;
    ctx->outdir = o->outdir;
    ctx->seeds = o->seeds;
    ctx->jobs = o->jobs;
    ctx->quick = o->quick;
    ctx->svg = o->svg;
    ctx->only = o->only;
    ctx->tty = isatty(2);
    ctx->prog = ctx->rank == 0 ? report_progress_start(ctx->tty, progress_interval_s()) : NULL; /* rank 0 speaks */
    snprintf(ctx->footer, sizeof ctx->footer, "fss %s (git %s), preset %s, model %016llx%s", FSS_VERSION,
             FSS_GIT_REV, fss_preset_name(ctx->model->def.preset), (unsigned long long)ctx->model->hash,
             o->quick ? ", quick" : "");
    report_rows_init(ctx);
    report_setting_add(ctx, "preset", "%s", fss_preset_name(ctx->model->def.preset));
    report_setting_add(ctx, "mode", "%s", o->quick ? "quick (--quick: shortened durations and grids)" : "full");
    report_setting_add(ctx, "wind seeds", "%d (base seed %llu; seed k uses base + k)", o->seeds,
                       (unsigned long long)ctx->model->def.sim.seed);
    report_setting_add(ctx, "worker threads", "%d%s", o->jobs, ctx->nranks > 1 ? " per rank" : "");
    report_setting_add(ctx, "MPI ranks", "%d%s", ctx->nranks,
                       ctx->nranks > 1 ? " (mpirun: the runs split over the ranks, rank 0 writes the report)" : "");
    report_setting_add(ctx, "time step", "%g s (RK4)", ctx->model->def.sim.dt_s);
    if (o->only) report_setting_add(ctx, "sections", "only %s (--only); the others are skipped", o->only);
    report_setting_add(ctx, "model changes", "%s%s%d --set option(s)", o->model_file ? "model file " : "",
                       o->model_file ? o->model_file : "", o->n_set);
    for (int k = 0; k < 2; k++)
        if (ctx->design[k])
            report_setting_add(ctx, k ? "design model, physical" : "design model, paper",
                               "%016llx: every controller is designed on its run's model with the design model's differences "
                               "(--design-model, --design-set) and runs on the run's model", (unsigned long long)ctx->design[k]->hash);

    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}; /* as every command (cli.c) */
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
        struct sigaction sa, old;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = report_on_signal;
        if (sigaction(sigs[k], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue; /* keep an inherited ignore */
        sigaction(sigs[k], &sa, NULL);
    }
    signal(SIGXFSZ, SIG_IGN); /* beyond ulimit -f a write fails (EFBIG), is reported, exit 4 */
    if (ctx->rank == 0 && o->only) warn_only_replaces(o);
    if (ctx->rank == 0) { /* the temporaries of reports into this directory that were killed */
        long pid = 0;
        int n = fss_file_remove_stale(o->outdir, NULL, report_file_name, &pid);
        if (n)
            fprintf(stderr, "fss report: note: removed %d temporary file%s left in %s by a report that no longer runs (pid %ld)\n",
                    n, n == 1 ? "" : "s", o->outdir, pid);
    }

    double t_all = now_s();
    clock_t cpu0 = clock();
    int failed = 0;
    for (int e = 0; e < NEXP; e++) {
        const report_experiment *x = experiments[e];
        report_progress_begin(ctx->prog, e, NEXP, x->title, x->ref);
        if (ctx->only && !key_listed(ctx->only, x->key)) {
            ctx->exp_status[e] = REPORT_SKIPPED;
            report_progress_end(ctx->prog, "skipped (--only)");
            continue;
        }
        double t0 = now_s();
        ctx->exp = x;
        ctx->err[0] = 0;
        int db = ctx->dropped_blocks, dr = ctx->dropped_rows;
        int st = x->run ? x->run(ctx) : REPORT_NOT_IMPLEMENTED;
        if (!st && (ctx->dropped_blocks > db || ctx->dropped_rows > dr)) { /* a full report: an error, not a shorter one */
            snprintf(ctx->err, sizeof ctx->err, "the report is full: %d text/table block(s) and %d row(s) dropped (at most %d "
                     "and %d: REPORT_MAX_BLOCKS, REPORT_MAX_ROWS in report/core/context.h)", ctx->dropped_blocks - db,
                     ctx->dropped_rows - dr, REPORT_MAX_BLOCKS, REPORT_MAX_ROWS);
            st = 1;
        }
        ctx->exp = NULL;
        if (ctx->output_failed) { /* a file could not be written: no report (only rank 0 writes: report_figure) */
            report_progress_end(ctx->prog, "FAILED: an output could not be written");
            report_progress_stop(ctx->prog);
            ctx->prog = NULL;
            fprintf(stderr, "fss report: %s; no report is written\n", ctx->output_error);
            rc = 4; /* an output could not be written (the CLI's exit code 4) */
            goto done;
        }
        ctx->exp_seconds[e] = now_s() - t0;
        ctx->exp_status[e] = st == REPORT_NOT_IMPLEMENTED ? st : (st ? 1 : 0);
        report_agree(ctx, ctx->exp_status[e], x->key); /* the same outcome on every rank */
        char result[700];
        if (st == REPORT_NOT_IMPLEMENTED) {
            snprintf(result, sizeof result, "not yet implemented");
        } else if (st) {
            failed++;
            snprintf(ctx->exp_message[e], sizeof ctx->exp_message[e], "%s", ctx->err[0] ? ctx->err : "error");
            snprintf(result, sizeof result, "FAILED: %s", ctx->exp_message[e]);
        } else {
            snprintf(result, sizeof result, "%.1f s", ctx->exp_seconds[e]);
        }
        report_progress_end(ctx->prog, result);
    }
    report_progress_stop(ctx->prog);
    ctx->prog = NULL;
    /* rows no experiment filled: say why */
    for (int i = 0; i < ctx->nrows; i++) {
        report_row *row = &ctx->rows[i];
        char note[sizeof row->note] = ""; /* built apart: row and message both live in ctx */
        for (int e = 0; e < NEXP && row->kind == RV_NONE; e++)
            if (!strcmp(experiments[e]->key, row->section) && ctx->exp_status[e] > 0)
                snprintf(note, sizeof note, "not computed: the experiment failed: %.500s", ctx->exp_message[e]);
            else if (!strcmp(experiments[e]->key, row->section) && ctx->exp_status[e] == REPORT_SKIPPED)
                snprintf(note, sizeof note, "not computed: section %s skipped (--only %.400s)", experiments[e]->key,
                         ctx->only);
        if (note[0])
            memcpy(row->note, note, sizeof note);
    }
    int gathered = ctx->nranks > 1 ? gather_figures(ctx) : 0;
    char split[300] = "";
    if (ctx->nranks > 1)
        snprintf(split, sizeof split,
                 "; rank 0: %.1f s in its share of the parallel loops, %.1f s waiting for the other ranks' results "
                 "(%llu exchanges)",
                 ctx->loop_s, ctx->wait_s, ctx->xseq);
    report_setting_add(ctx, "run time", "%.1f s wall, %.1f s CPU for the experiments (%d worker thread%s%s)%s",
                       now_s() - t_all, (double)(clock() - cpu0) / CLOCKS_PER_SEC, o->jobs, o->jobs == 1 ? "" : "s",
                       ctx->nranks > 1 ? " on rank 0" : "", split);
    if (ctx->rank != 0) { /* rank 0 writes the report; the others take its exit status */
        rc = failed ? 1 : 0;
        goto done;
    }
    if (gathered) {
        rc = gathered;
        goto done;
    }

    char tmp[1200];
    if (report_file_register(ctx, "summary.json", tmp, sizeof tmp) || report_write_summary(ctx, tmp) ||
        report_file_register(ctx, "report.html", tmp, sizeof tmp) ||
        report_write_html(ctx, experiments, NEXP, tmp)) {
        fprintf(stderr, "fss report: %s%s\n", ctx->err, ctx->output_failed ? "; no report is written" : "");
        if (ctx->output_failed) rc = 4; /* an output could not be written (the CLI's exit code 4) */
        goto done;
    }
    if (report_files_commit(ctx)) {
        rc = 4; /* the outputs could not be committed: an I/O failure */
        goto done;
    }
    fprintf(stderr, "fss report: wrote %s/report.html, %s/summary.json and %d figure(s) in %.1f s%s\n", o->outdir, o->outdir,
            ctx->nfigs, now_s() - t_all, failed ? " (with failed experiments)" : "");
    rc = failed ? 1 : 0;

done:
    if (ctx->nranks > 1) { /* rank 0's status on every rank */
        int v = rc, *p = &v;
        size_t n = sizeof v;
        report_share_from(ctx, 0, (void **)&p, &n);
        if (p != &v) {
            rc = n == sizeof v ? *p : 1;
            free(p);
        }
    }
    report_remove_pending();
    report_progress_stop(ctx->prog);
    report_blocks_free(ctx);
    free(ctx);
    return rc;
}
