/* fss report: run every experiment of the paper and write DIR/report.html,
 * DIR/summary.json and the figures (framework: report.h). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "fss/sweep.h"
#include "fss_version.h"
#include "report.h"

/* The experiments, in the order of the paper. To add one: write its function
 * (it draws with report_figure and fills rows with report_set_number/bool)
 * and put it here in place of NULL. */
static const report_experiment experiments[] = {
    {"fig05", "Mean wind profile", "Sect. 3.1, Eq. (2), Fig. 5", report_exp_mean_wind},
    {"fig06", "Davenport spectrum and the gust filter", "Sect. 3.2, Eqs. (3)-(4), Fig. 6", report_exp_spectrum},
    {"fig08", "Wind force sample", "Sect. 3.3, Eq. (5), Fig. 8", report_exp_wind_force},
    {"fig13", "Step responses and natural frequencies", "Sect. 6, Fig. 13", report_exp_step},
    {"fig14", "Platform and terminal offsets under wind, no control", "Sect. 7, Figs. 14-15", report_exp_offsets},
    {"fig17", "Kinematic vibration compensation", "Sect. 8.1, Figs. 17-19", report_exp_kinematic},
    {"fig20", "Dynamic vibration suppression: gain sweep", "Sect. 8.2, Fig. 20", report_exp_sweep},
    {"fig21", "Dynamic vibration suppression at the best gain", "Sect. 8.2, Figs. 21-24", report_exp_best},
    {"seeds", "Beyond the paper: spread over wind seeds", "every wind-driven number", report_exp_seeds},
    {"sensitivity", "Beyond the paper: sensitivity to the modelling choices", "docs/assumptions.md", report_exp_sensitivity},
    {"presets", "Beyond the paper: the physical preset beside the paper preset", "both presets", report_exp_presets},
    {"require", "Requirements check: 10 mm RMS position, 8 arcmin pointing, v10 = 4 m/s", "Sects. 1, 8.2", report_exp_require},
};
enum { NEXP = sizeof experiments / sizeof experiments[0] };

/* Temporary files, removed by the signal handler if the run is interrupted. */
static char pending[2 * REPORT_MAX_FILES + 8][1300];
static volatile sig_atomic_t npending;

static void on_signal(int sig)
{
    for (int i = 0; i < npending; i++) unlink(pending[i]);
    signal(sig, SIG_DFL);
    raise(sig);
}

static void add_pending(const char *path)
{
    if (npending >= (int)(sizeof pending / sizeof pending[0])) return;
    snprintf(pending[npending], sizeof pending[0], "%s", path);
    npending = npending + 1;
}

static void tmp_name(const report_ctx *ctx, const char *file, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s.tmp.%ld", ctx->outdir, file, (long)getpid());
}

/* Register a file of the report: its temporary name goes into buf. */
static int register_file(report_ctx *ctx, const char *file, char *buf, size_t n)
{
    if (ctx->nfiles >= REPORT_MAX_FILES) {
        snprintf(ctx->err, sizeof ctx->err, "too many output files (at most %d)", REPORT_MAX_FILES);
        return 2;
    }
    for (int i = 0; i < ctx->nfiles; i++)
        if (!strcmp(ctx->files[i], file)) {
            snprintf(ctx->err, sizeof ctx->err, "output file %s written twice", file);
            return 2;
        }
    snprintf(ctx->files[ctx->nfiles++], sizeof ctx->files[0], "%s", file);
    tmp_name(ctx, file, buf, n);
    add_pending(buf);
    char part[1300];
    snprintf(part, sizeof part, "%s.part", buf);
    add_pending(part);
    return 0;
}

const char *report_footer(const report_ctx *ctx) { return ctx->footer; }

int report_figure(report_ctx *ctx, const char *name, const char *caption, rp_figure *f)
{
    if (ctx->nfigs >= REPORT_MAX_FIGS) {
        snprintf(ctx->err, sizeof ctx->err, "too many figures (at most %d)", REPORT_MAX_FIGS);
        return 2;
    }
    report_fig *g = &ctx->figs[ctx->nfigs];
    memset(g, 0, sizeof *g);
    snprintf(g->file, sizeof g->file, "%s.png", name);
    snprintf(g->caption, sizeof g->caption, "%s", caption);
    snprintf(g->section, sizeof g->section, "%s", ctx->exp ? ctx->exp->key : "");
    if (!f->footer) f->footer = ctx->footer;
    char tmp[1200];
    if (register_file(ctx, g->file, tmp, sizeof tmp)) return 2;
    if (rp_write(f, "pngcairo", tmp, ctx->err, sizeof ctx->err)) return 2;
    if (ctx->svg) {
        snprintf(g->svg, sizeof g->svg, "%s.svg", name);
        if (register_file(ctx, g->svg, tmp, sizeof tmp)) return 2;
        if (rp_write(f, "svgcairo", tmp, ctx->err, sizeof ctx->err)) return 2;
    }
    ctx->nfigs++;
    return 0;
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

void report_progress(int done, int total, void *user)
{
    const report_ctx *ctx = user;
    if (!ctx->tty) return;
    fprintf(stderr, "\r%s%d/%d runs", ctx->progress, done, total);
    fflush(stderr);
}

/* report_parallel on the library's thread pool (fss_parallel_for). */
typedef struct {
    int *status;
    int (*fn)(int, void *);
    void *user;
} par_job;

static void par_one(int i, void *arg)
{
    par_job *j = arg;
    j->status[i] = j->fn(i, j->user);
}

int report_parallel(const report_ctx *ctx, int n, int (*fn)(int i, void *user), void *user)
{
    if (n <= 0) return 0;
    par_job j = {calloc((size_t)n, sizeof(int)), fn, user};
    if (!j.status) return FSS_ERR_NOMEM;
    int r = fss_parallel_for(n, ctx->jobs, par_one, &j, NULL, NULL);
    for (int i = 0; i < n && !r; i++) r = j.status[i];
    free(j.status);
    return r;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* mkdir -p; a clear message when it fails or the directory is not writable. */
static int make_outdir(const char *dir)
{
    char buf[1024];
    if (strlen(dir) == 0 || strlen(dir) >= sizeof buf - 64) {
        fprintf(stderr, "fss report: --out '%s': expected a directory path (1 to %zu characters)\n", dir,
                sizeof buf - 65);
        return 2;
    }
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(buf, 0777) && errno != EEXIST) {
            fprintf(stderr, "fss report: --out '%s': cannot create the directory: %s: %s\n", dir, buf,
                    strerror(errno));
            return 2;
        }
        *p = '/';
    }
    if (mkdir(buf, 0777) && errno != EEXIST) {
        fprintf(stderr, "fss report: --out '%s': cannot create the directory: %s\n", dir, strerror(errno));
        return 2;
    }
    struct stat st;
    if (stat(dir, &st) || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "fss report: --out '%s': exists and is not a directory\n", dir);
        return 2;
    }
    snprintf(buf, sizeof buf, "%s/.fss-report-probe.%ld", dir, (long)getpid());
    FILE *fp = fopen(buf, "w");
    if (!fp) {
        fprintf(stderr, "fss report: --out '%s': the directory is not writable: %s\n", dir, strerror(errno));
        return 2;
    }
    fclose(fp);
    remove(buf);
    return 0;
}

/* Files the previous report in this directory wrote (its manifest); those not written again
 * are removed at commit so the directory holds one report, but only if still exactly as that
 * report left them (cli_manifest_remove_stale). */
static void remove_stale(const report_ctx *ctx)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/.fss-report-files", ctx->outdir);
    cli_manifest_remove_stale(path, ctx->outdir, ctx->files[0], ctx->nfiles, sizeof ctx->files[0]);
}

/* Rename every temporary file to its final name: report.html last, after
 * removing the old one so a half-renamed directory never looks finished. */
static int commit(report_ctx *ctx)
{
    char final[1200], tmp[1200];
    snprintf(final, sizeof final, "%s/report.html", ctx->outdir);
    remove(final);
    remove_stale(ctx);
    int html = -1;
    for (int i = 0; i < ctx->nfiles; i++) {
        if (!strcmp(ctx->files[i], "report.html")) {
            html = i;
            continue;
        }
        tmp_name(ctx, ctx->files[i], tmp, sizeof tmp);
        snprintf(final, sizeof final, "%s/%s", ctx->outdir, ctx->files[i]);
        if (rename(tmp, final)) {
            fprintf(stderr, "fss report: cannot rename %s to %s: %s\n", tmp, final, strerror(errno));
            return 2;
        }
    }
    /* the manifest of this report, then the page itself */
    snprintf(final, sizeof final, "%s/.fss-report-files", ctx->outdir);
    if (cli_manifest_write(final, ctx->outdir, ctx->files[0], ctx->nfiles, sizeof ctx->files[0])) return 2;
    if (html >= 0) {
        tmp_name(ctx, "report.html", tmp, sizeof tmp);
        snprintf(final, sizeof final, "%s/report.html", ctx->outdir);
        if (rename(tmp, final)) {
            fprintf(stderr, "fss report: cannot rename %s to %s: %s\n", tmp, final, strerror(errno));
            return 2;
        }
    }
    npending = 0;
    return 0;
}

static void abort_all(void)
{
    for (int i = 0; i < npending; i++) unlink(pending[i]);
    npending = 0;
}

static int build_preset(const cli_model_opts *mo, const char *preset, fss_model *m)
{
    cli_model_opts o = *mo;
    o.preset = preset;
    return cli_resolve_model(&o, m);
}

int cmd_report(int argc, char **argv)
{
    const char *out = "report";
    int seeds = -1, jobs = 0, quick = 0, no_svg = 0;
    const cli_opt opts[] = {
        {"--out", OPT_STRING, &out, NULL, "DIR", "output directory (created) [report]"},
        {"--seeds", OPT_INT, &seeds, NULL, "N", "wind seeds per wind-driven number, 1..1000 [10; 2 with --quick]"},
        {"--jobs", OPT_INT, &jobs, NULL, "J", "worker threads, 1..256 (0: the number of online CPUs) [0]"},
        {"--quick", OPT_FLAG, &quick, NULL, NULL, "shorter durations and coarser grids (a smoke test)"},
        {"--no-svg", OPT_FLAG, &no_svg, NULL, NULL, "write PNG figures only (no SVG beside them)"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("report",
                      "Reproduce the paper: run every experiment and write DIR/report.html, DIR/summary.json and the "
                      "figures (docs/report.md).",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (seeds == -1) seeds = quick ? 2 : 10;
    if (seeds < 1 || seeds > 1000) {
        fprintf(stderr, "fss report: --seeds %d: must be 1..1000\n", seeds);
        return 2;
    }
    if (jobs == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = n < 1 ? 1 : (n > 256 ? 256 : (int)n);
    }
    if (jobs < 1 || jobs > 256) {
        fprintf(stderr, "fss report: --jobs %d: must be 1..256\n", jobs);
        return 2;
    }
    if (!rp_device_available("pngcairo")) {
        fprintf(stderr, "fss report: the PLplot PNG device (pngcairo) is not available: install libplplot-dev and "
                        "plplot-driver-cairo, then rebuild\n");
        return 2;
    }

    fss_model *models = calloc(3, sizeof *models);
    report_ctx *ctx = calloc(1, sizeof *ctx);
    if (!models || !ctx) {
        fprintf(stderr, "fss report: out of memory\n");
        free(models);
        free(ctx);
        return 2;
    }
    int rc = 2;
    if (cli_resolve_model(&mo, &models[0]) || build_preset(&mo, "paper", &models[1]) ||
        build_preset(&mo, "physical", &models[2]))
        goto done;
    if (make_outdir(out)) goto done;

    ctx->model = &models[0];
    ctx->paper = &models[1];
    ctx->physical = &models[2];
    ctx->outdir = out;
    ctx->seeds = seeds;
    ctx->jobs = jobs;
    ctx->quick = quick;
    ctx->svg = !no_svg && rp_device_available("svgcairo");
    ctx->tty = isatty(2);
    snprintf(ctx->footer, sizeof ctx->footer, "fss %s (git %s), preset %s, model %016llx%s", FSS_VERSION,
             FSS_GIT_REV, fss_preset_name(ctx->model->def.preset), (unsigned long long)ctx->model->hash,
             quick ? ", quick" : "");
    report_rows_init(ctx);
    report_setting_add(ctx, "preset", "%s", fss_preset_name(ctx->model->def.preset));
    report_setting_add(ctx, "mode", "%s", quick ? "quick (--quick: shortened durations and grids)" : "full");
    report_setting_add(ctx, "wind seeds", "%d (base seed %llu; seed k uses base + k)", seeds,
                       (unsigned long long)ctx->model->def.sim.seed);
    report_setting_add(ctx, "worker threads", "%d", jobs);
    report_setting_add(ctx, "time step", "%g s (RK4)", ctx->model->def.sim.dt_s);
    report_setting_add(ctx, "model changes", "%s%s%d --set option(s)", mo.model ? "model file " : "",
                       mo.model ? mo.model : "", mo.n);

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);

    double t_all = now_s();
    clock_t cpu0 = clock();
    int failed = 0;
    for (int e = 0; e < NEXP; e++) {
        const report_experiment *x = &experiments[e];
        snprintf(ctx->progress, sizeof ctx->progress, "[%d/%d] %s (%s) ... ", e + 1, (int)NEXP, x->title, x->ref);
        fputs(ctx->progress, stderr);
        fflush(stderr);
        double t0 = now_s();
        ctx->exp = x;
        ctx->err[0] = 0;
        int st = x->run ? x->run(ctx) : REPORT_NOT_IMPLEMENTED;
        ctx->exp = NULL;
        ctx->exp_seconds[e] = now_s() - t0;
        ctx->exp_status[e] = st == REPORT_NOT_IMPLEMENTED ? st : (st ? 1 : 0);
        if (ctx->tty) fprintf(stderr, "\r%s%20s\r%s", ctx->progress, "", ctx->progress);
        if (st == REPORT_NOT_IMPLEMENTED) {
            fprintf(stderr, "not yet implemented\n");
        } else if (st) {
            failed++;
            snprintf(ctx->exp_message[e], sizeof ctx->exp_message[e], "%s", ctx->err[0] ? ctx->err : "error");
            fprintf(stderr, "FAILED: %s\n", ctx->exp_message[e]);
        } else {
            fprintf(stderr, "%.1f s\n", ctx->exp_seconds[e]);
        }
    }
    /* rows no experiment filled: say why */
    for (int i = 0; i < ctx->nrows; i++) {
        report_row *row = &ctx->rows[i];
        for (int e = 0; e < NEXP && row->kind == RV_NONE; e++)
            if (!strcmp(experiments[e].key, row->section) && ctx->exp_status[e] > 0)
                snprintf(row->note, sizeof row->note, "not computed: the experiment failed: %.500s",
                         ctx->exp_message[e]);
    }
    report_setting_add(ctx, "run time", "%.1f s wall, %.1f s CPU for the experiments (%d worker threads)",
                       now_s() - t_all, (double)(clock() - cpu0) / CLOCKS_PER_SEC, jobs);

    char tmp[1200];
    if (register_file(ctx, "summary.json", tmp, sizeof tmp) || report_write_summary(ctx, tmp) ||
        register_file(ctx, "report.html", tmp, sizeof tmp) ||
        report_write_html(ctx, experiments, NEXP, tmp)) {
        fprintf(stderr, "fss report: %s\n", ctx->err);
        goto done;
    }
    if (commit(ctx)) goto done;
    fprintf(stderr, "fss report: wrote %s/report.html, %s/summary.json and %d figure(s) in %.1f s%s\n", out, out,
            ctx->nfigs, now_s() - t_all, failed ? " (with failed experiments)" : "");
    rc = failed ? 1 : 0;

done:
    abort_all();
    if (ctx) report_blocks_free(ctx);
    free(models);
    free(ctx);
    return rc;
}
