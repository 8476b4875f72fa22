/* fss report: the context shared by the report's layers (docs/report.md).
 *
 *   experiments/NN_name.c  run the library, fill rows, describe figures (one file each)
 *   figures/               render figure descriptions (PLplot) into PNG / SVG files
 *   documents/             write report.html and summary.json from the context
 *   core/                  this context: rows, text blocks, settings, files, the run loop
 *
 * An experiment is one file report/experiments/NN_name.c ending with
 * REPORT_EXPERIMENT(key, title, ref, run); NN orders the report (the build
 * collects every such file). Its run function computes with the library, draws
 * its figures with report_figure() (figures/figure.h) and fills summary rows with
 * report_set_number() / report_set_bool(). The rows the issue requires are
 * declared in core/rows.c with the paper's value and the comparison rule, so an
 * experiment only supplies fss's number; a required row that no experiment
 * fills appears as "not yet implemented" (fss null).
 *
 * Every file goes to a temporary name in the output directory and is renamed
 * when the report is committed, report.html last: an interrupted report never
 * leaves a file that looks finished. */
#ifndef FSS_REPORT_CONTEXT_H
#define FSS_REPORT_CONTEXT_H

#include <stddef.h>
#include <stdio.h>

#include <jansson.h>

#include "fss/fss.h"
#include "report.h"

enum { REPORT_MAX_ROWS = 256, REPORT_MAX_FIGS = 64, REPORT_MAX_SETTINGS = 128, REPORT_MAX_FILES = 160 };
enum { REPORT_MAX_BLOCKS = 160, REPORT_MAX_SEEDSETS = 48 };

/* Return value of an experiment whose computation is not available yet; status of one
 * that --only left out. */
enum { REPORT_NOT_IMPLEMENTED = -1, REPORT_SKIPPED = -2 };

/* How a row's fss value is compared with the paper. paper is the paper's number for CMP_REL and
 * CMP_ABS, its bound for CMP_AT_MOST / CMP_AT_LEAST (the paper's own or its requirement's), its
 * yes/no answer (1/0) for CMP_BOOL, and absent for CMP_NONE. */
typedef enum {
    CMP_REL = 0,  /* match when |fss - paper| <= tol * |paper| */
    CMP_ABS,      /* match when |fss - paper| <= tol (unit of the row) */
    CMP_BOOL,     /* match when fss == paper (yes/no rows) */
    CMP_AT_MOST,  /* match when fss <= paper (an upper bound) */
    CMP_NONE,     /* the paper gives no number: not compared */
    CMP_AT_LEAST  /* match when fss >= paper (a lower bound) */
} report_cmp;

/* A row's status, decided by its rule alone (report_row_status). */
typedef enum { RS_MATCH = 0, RS_DIFFERS, RS_NO_PAPER, RS_NOT_COMPUTED } report_status;

typedef enum { RV_NONE = 0, RV_NUMBER, RV_BOOL } report_value_kind;

typedef struct {
    char id[48];
    char quantity[160];
    char unit[24];
    char section[24];       /* key of the experiment whose section shows the row */
    int has_paper;          /* 0: paper null (CMP_NONE) */
    double paper;           /* the paper's value or bound (booleans as 0/1), see report_cmp */
    report_cmp cmp;
    double tol;             /* CMP_REL (fraction) and CMP_ABS (unit of the row); 0 otherwise */
    report_value_kind kind; /* what fss is: none yet / number / boolean */
    double fss;
    double spread;          /* standard deviation over seeds; NaN: single value (JSON null) */
    char note[600];         /* how fss's number was obtained */
    char why[1400];         /* why fss's number differs from the paper's, when it does (report_row_why) */
} report_row;

typedef struct {
    char file[96];     /* file name in the output directory, e.g. "fig05_mean_wind.png" */
    char svg[96];      /* the SVG beside it, "" when none */
    char caption[400];
    char section[24];
} report_fig;

/* A run as a 3-D page (fss view; figures/view.h): file, what it shows, its section. */
typedef struct {
    char file[96];
    char caption[400];
    char section[24];
} report_view_file;

typedef struct {
    char section[24];  /* "" for the whole run */
    char name[96];
    char value[240];
} report_setting;

/* A paragraph or a table of a section (report_text, report_table_*), in the order added. */
typedef struct {
    char section[24];
    char id[48];       /* tables: id in summary.json ("sensitivity"); paragraphs: "" */
    int is_table;
    char caption[400]; /* tables */
    char *text;        /* paragraph text, or the table: rows of tab-separated cells, one per line, header first */
    size_t len, cap;
} report_block;

/* Per-seed values of one wind-driven number (report_seed_values), for the "seeds" section. */
typedef struct {
    char section[24];
    char label[120];
    char unit[24];
    int n;
    double *v;         /* n values, seed order; NaN: the run had no value (e.g. did not diverge) */
} report_seedset;

/* Mean, standard deviation (n - 1), extremes of the finite values among n. */
typedef struct {
    int n;             /* finite values */
    double mean, sd, min, max;
} report_stat;
report_stat report_stats(const double *v, int n);

/* Headline results of one preset, shared by the later experiments (presets, require). */
typedef struct {
    int filled;        /* 1 once the preset's headline runs are done */
    double freq_hz[6]; /* step-response frequencies x, y, z, a, b, c */
    double v10_mps;
    report_stat none_rms_mm, none_max_mm, platform_max_mm, none_point_arcmin, ratio;
    report_stat kin_rms_mm, kin_point_arcmin, kin_diverge_s;
    int kin_diverged, kin_runs;
    double best_gain;
    report_stat dyn_rms_mm, dyn_point_arcmin, dyn_sas_mm, dyn_leg_N, dyn_corr;
    int dyn_diverged;
    report_stat rot_rms_mm, rot_point_arcmin, rot_sas_mm; /* gain_rot = -1 at the best gain */
    int rot_diverged;
    int sweep_ngains, sweep_seeds;
    double sweep_gain[64], sweep_mean_mm[64], sweep_sd_mm[64];
    int sweep_ndiv[64];              /* seeds that diverged at each gain */
    double ratio_mode, ratio_static; /* -(terminal X)/(platform X): lowest x-b mode, static X load */
    double stack_m;                  /* platform centre above the terminal */
    /* per seed (the first REPORT_SEED_PLOT): terminal RMS (mm) and pointing RMS (arcmin) of the
     * controllers none, kinematic, dynamic at the best gain, dynamic with gain_rot = -1, lqg (the
     * controllers section); seed_div: the run diverged (its RMS is up to then) */
    int seed_n[5];
    double seed_rms_mm[5][32], seed_point_arcmin[5][32];
    int seed_div[5][32];
} report_headline;
enum { REPORT_SEED_PLOT = 32 };

typedef struct report_ctx report_ctx;
typedef int (*report_fn)(report_ctx *ctx);
typedef struct report_progress_state report_progress_state;

typedef struct {
    const char *key;   /* short id: anchors, figure names, row sections ("fig05") */
    const char *title; /* section heading ("Mean wind profile") */
    const char *ref;   /* place in the paper ("Sect. 3.1, Fig. 5") */
    report_fn run;     /* NULL: not yet implemented */
} report_experiment;

/* The experiment of this file (report/experiments/NN_name.c): the build defines
 * REPORT_EXPERIMENT_SYMBOL for each such file and lists it in the report's order. */
#define REPORT_EXPERIMENT(key, title, ref, run) const report_experiment REPORT_EXPERIMENT_SYMBOL = {key, title, ref, run}

struct report_ctx {
    const fss_model *model;   /* the chosen preset (with --model/--set applied) */
    const fss_model *paper;   /* the paper preset (for the study with both presets) */
    const fss_model *physical;/* the physical preset */
    const fss_model *design[2]; /* the design models of paper and physical (NULL: none; experiments/runs.h) */
    const fss_model *fast;    /* the fast preset (FAST as built: the section "FAST as built") */
    const char *outdir;
    int seeds, jobs, quick, svg;
    const char *only;         /* --only KEYS, NULL: every experiment */
    const report_experiment *exp; /* the experiment running now */

    int nrows, nfigs, nsettings, nfiles;
    report_row rows[REPORT_MAX_ROWS];
    report_fig figs[REPORT_MAX_FIGS];
    int nviews;
    report_view_file views[8];
    report_setting settings[REPORT_MAX_SETTINGS];
    char files[REPORT_MAX_FILES][96]; /* final names of the files written (rename list) */
    int exp_status[64];               /* per experiment: 0 done, REPORT_NOT_IMPLEMENTED, REPORT_SKIPPED, >0 failed */
    double exp_seconds[64];
    char exp_message[64][600];
    char footer[256];                 /* provenance line drawn on every figure */
    int nblocks, nseedsets;
    int dropped_blocks, dropped_rows; /* beyond REPORT_MAX_BLOCKS / REPORT_MAX_ROWS: the experiment then fails (run.c) */
    report_block blocks[REPORT_MAX_BLOCKS];
    report_seedset seedsets[REPORT_MAX_SEEDSETS];
    report_headline head[2];          /* by preset (FSS_PRESET_PAPER, FSS_PRESET_PHYSICAL) */
    char err[600];                    /* message of the last failure */
    report_progress_state *prog;      /* progress on stderr (core/progress.c); NULL: none */
    int tty;                          /* stderr is a terminal: runs counted on the progress line */
    /* MPI ranks (core/ranks.c): every rank runs the same experiments; the parallel loops split
     * their units over the ranks and exchange the results */
    const report_ranks *ranks;        /* never NULL (one process: rank 0 of 1) */
    int rank, nranks;
    long unit_base;                   /* work units split so far (report_split): the next unit's owner */
    unsigned long long xseq;          /* exchanges so far: every rank must reach the same ones */
    double wait_s;                    /* wall time in the exchanges (waiting for the other ranks) */
    double loop_s;                    /* wall time in this rank's share of the parallel loops */
    int nfigs_drawn;                  /* figures drawn so far by every rank (their owners: report_figure) */
    int file_owner[REPORT_MAX_FILES]; /* the rank that drew files[i] */
    int output_failed;                /* a file could not be written (report_output_failed): exit 4, no report */
    char output_error[700];           /* which file and why */
};

/* --- rows (core/rows.c) --- */
/* Put the required rows (paper values, comparison rules) into ctx. */
void report_rows_init(report_ctx *ctx);
/* The row id, or NULL. */
report_row *report_row_find(report_ctx *ctx, const char *id);
/* A new row beyond the required ones (in the current experiment's section);
 * paper_value NaN means the paper gives no number. Returns NULL when full. */
report_row *report_row_add(report_ctx *ctx, const char *id, const char *quantity, const char *unit,
                           double paper_value, report_cmp cmp, double tol);
/* fss's value of row id (spread NaN: one value), with a note (printf format). 0, or -1 if no such row. */
int report_set_number(report_ctx *ctx, const char *id, double value, double spread, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
int report_set_bool(report_ctx *ctx, const char *id, int value, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Why fss's value of row id differs from the paper's, when it does (printf format; shown in the
 * report's "differences" section and in summary.json). 0, or -1 if no such row. */
int report_row_why(report_ctx *ctx, const char *id, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* The row's status by its rule; its name ("match", "differs", "no paper value", "not computed"). */
report_status report_row_status(const report_row *r);
const char *report_status_name(report_status s);
/* The rule, as text: "match when |fss - paper| <= 10 % of |paper|", ... */
const char *report_rule(const report_row *r, char *buf, size_t n);
/* The comparison, as a word for programs: "relative", "absolute", "same answer", "at most", "at least", "none". */
const char *report_compare_name(report_cmp c);
/* The whole explanation of a row that differs: its why, the paper's value against fss's spread
 * over the seeds, and the --quick caveat ("" for a row that does not differ). */
const char *report_row_explain(const report_ctx *ctx, const report_row *r, char *buf, size_t n);
/* Ids every summary.json must carry (NULL-terminated). */
extern const char *const report_required_ids[];

/* --- settings, threads (core/run.c); registering a file (core/files.c) --- */
/* Register an output file of the report (name in the output directory); its temporary
 * name goes into buf. Returns 0, or non-zero with ctx->err set. */
int report_file_register(report_ctx *ctx, const char *file, char *buf, size_t n);
/* Finish a file of the report written through fp at its temporary name tmp_path (the file
 * "file" of the output directory): flushed, synced, closed and verified complete
 * (src/io/output_file.h). 0, or CLI exit status 4 (an output failure) with ctx->err naming the
 * file and why; then the whole report fails (report_output_failed). */
int report_file_finish(report_ctx *ctx, FILE *fp, const char *tmp_path, const char *file);
/* Mark an output failure (ctx->err says which file and why): the report stops after the current
 * experiment and exits with status 4, committing nothing. */
void report_output_failed(report_ctx *ctx);
/* A run setting shown in the report ("Fig. 5 grid", "191 heights from 10 to 200 m"). */
void report_setting_add(report_ctx *ctx, const char *name, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* The footer (provenance) line of every figure. */
const char *report_footer(const report_ctx *ctx);
/* The footer of a figure that shows models a and b (b may be NULL, or the same preset as a): fss
 * version, git revision and each one's preset and model hash, into buf. */
const char *report_footer_models(const report_ctx *ctx, const fss_model *a, const fss_model *b, char *buf, size_t n);
/* Where unit i of a parallel loop writes its result: size bytes at base + i * stride, for the
 * units i < count (count = 1: only unit 0 writes there, e.g. the one series a figure draws). */
typedef struct {
    void *base;
    size_t stride, size;
    int count;
} report_slots;
/* Run fn(i, user) for i = 0..n-1 on ctx->jobs threads and, under several MPI ranks, spread over
 * the ranks (report_split): unit i runs on its owner only and writes only its slots out[0..nout-1]
 * (plain bytes); afterwards every rank holds every unit's slots and return value. Returns the
 * first non-zero return value (by i), else 0. Every rank must call it with the same n. */
int report_parallel(report_ctx *ctx, int n, int (*fn)(int i, void *user), void *user, const report_slots *out,
                    int nout);

/* --- MPI ranks (core/ranks.c): the collective calls every rank makes in the same order --- */
/* The next n work units of a parallel loop: returns the base of their split (report_owner). */
long report_split(report_ctx *ctx, int n);
/* The rank that runs unit i of the loop whose split began at base: (base + i) mod ranks. */
int report_owner(const report_ctx *ctx, long base, int i);
/* Every unit's slots onto every rank: unit i's bytes travel from its owner (split base) to the
 * others. Collective; no-op for one rank. */
void report_share_slots(report_ctx *ctx, long base, int n, const report_slots *out, int nout);
/* Root's *len bytes at *buf to every rank: the others get a malloc'd copy in *buf (caller frees)
 * and its length in *len. Collective. */
void report_share_from(report_ctx *ctx, int root, void **buf, size_t *len);
/* Check that every rank has the same value (a status, a count); they always should: if not, the
 * ranks took different paths and every rank is stopped (report_rank_fail). Collective. */
void report_agree(report_ctx *ctx, int value, const char *what);
/* An error this rank alone met under several ranks (the others cannot follow it): print it,
 * remove the temporary files and stop every rank with exit status code (the CLI's: 1 internal,
 * 4 output). Does not return. */
void report_rank_fail(report_ctx *ctx, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4), noreturn));
/* Monotonic wall clock (s). */
double report_now_s(void);
/* --- the report's files (core/files.c) --- */
/* A file this rank writes for rank 0 (a figure it drew under draw_all): removed with the
 * temporary files. */
void report_pending_add(const char *path);
/* Remove the report's temporary files (and a rank's private directory, report_pending_dir). */
void report_remove_pending(void);
void report_pending_dir(const char *dir);
/* The signal handler of a run: removes the temporary files, then the signal's default action. */
void report_on_signal(int sig);
/* The temporary name of file of the report (in buf). */
void report_tmp_name(const report_ctx *ctx, const char *file, char *buf, size_t n);
/* 1 for the names a report writes (figures, documents, its manifest): their stale temporaries are removed */
int report_file_name(const char *name);
/* Rename every temporary file to its final name (report.html last); 0, or 4 when one could not be. */
int report_files_commit(report_ctx *ctx);

/* --- progress on stderr (core/progress.c): one counter of runs per experiment --- */
/* Announce n more runs of the current experiment (report_parallel and rs_run_all do it);
 * report_progress(done, total, ctx) then counts the batch's finished runs (called serialised
 * from the workers, the progress callback of fss_parallel_for and fss_sweep_gains). */
void report_runs_begin(report_ctx *ctx, int n);
void report_progress(int done, int total, void *ctx);
/* The progress of the run loop: a watchdog thread prints a line at least every interval_s
 * when stderr is not a terminal (tty = 0). */
report_progress_state *report_progress_start(int tty, double interval_s);
void report_progress_stop(report_progress_state *p);
void report_progress_begin(report_progress_state *p, int index, int count, const char *title, const char *ref);
void report_progress_end(report_progress_state *p, const char *result);
/* Full or quick value of a duration / grid size. */
double report_pick(const report_ctx *ctx, double full, double quick);

/* --- text, tables, per-seed values (core/blocks.c) --- */
/* A paragraph of the current section (plain text, escaped in the HTML). */
void report_text(report_ctx *ctx, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A table of the current section: header = tab-separated column names. Returns NULL when full. */
report_block *report_table_begin(report_ctx *ctx, const char *id, const char *caption, const char *header);
/* One row: fmt gives tab-separated cells. */
void report_table_row(report_block *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Record the per-seed values of a wind-driven number (copied) for the "seeds" section. */
void report_seed_values(report_ctx *ctx, const char *label, const char *unit, const double *v, int n);
/* Free what the blocks and seed sets hold. */
void report_blocks_free(report_ctx *ctx);

/* --- documents (documents/html.c, documents/summary.c) --- */
/* Write DIR/report.html (temporary name) from ctx. */
int report_write_html(report_ctx *ctx, const report_experiment *const *exps, int nexp, const char *tmp_path);
/* Write DIR/summary.json (temporary name). */
int report_write_summary(report_ctx *ctx, const char *tmp_path);
/* Provenance of the report: {"fss_version", "git_revision", "preset", "seed", "model_hash"}. */
json_t *report_provenance(const fss_model *m);

#endif
