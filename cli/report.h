/* fss report: the framework shared by the report's experiments.
 *
 * An experiment is one function (report_fn) in the table of cmd_report.c. It
 * computes with the library, draws its figures with report_figure() and fills
 * summary rows with report_set_number() / report_set_bool(). The rows the issue
 * requires are declared in report_rows.c with the paper's value and the
 * comparison rule, so an experiment only supplies fss's number; a required row
 * that no experiment fills appears as "not yet implemented" (fss null).
 *
 * Every file goes to a temporary name in the output directory and is renamed
 * in report_commit(), report.html last: an interrupted report never leaves a
 * file that looks finished. */
#ifndef FSS_REPORT_H
#define FSS_REPORT_H

#include <stdio.h>

#include "cli.h"
#include "report_plot.h"

enum { REPORT_MAX_ROWS = 128, REPORT_MAX_FIGS = 64, REPORT_MAX_SETTINGS = 96, REPORT_MAX_FILES = 160 };

/* Return value of an experiment whose computation is not available yet. */
enum { REPORT_NOT_IMPLEMENTED = -1 };

/* How a row's fss value is compared with the paper. */
typedef enum {
    CMP_REL = 0,  /* match when |fss - paper| <= tol * |paper| */
    CMP_ABS,      /* match when |fss - paper| <= tol (unit of the row) */
    CMP_BOOL,     /* match when fss == paper (yes/no rows) */
    CMP_AT_MOST,  /* match when fss <= tol (a bound the paper or its requirement states) */
    CMP_NONE      /* the paper gives no number: match when fss is available */
} report_cmp;

typedef enum { RV_NONE = 0, RV_NUMBER, RV_BOOL } report_value_kind;

typedef struct {
    char id[48];
    char quantity[160];
    char unit[24];
    char section[24];       /* key of the experiment whose section shows the row */
    int has_paper;          /* 0: paper null */
    double paper;           /* paper value (booleans as 0/1) */
    report_cmp cmp;
    double tol;
    report_value_kind kind; /* what fss is: none yet / number / boolean */
    double fss;
    double spread;          /* standard deviation over seeds; NaN: single value (JSON null) */
    int status_override;    /* -1: by cmp; 0 differs; 1 match (set by the experiment) */
    char note[600];
} report_row;

typedef struct {
    char file[96];     /* file name in the output directory, e.g. "fig05_mean_wind.png" */
    char svg[96];      /* the SVG beside it, "" when none */
    char caption[400];
    char section[24];
} report_fig;

typedef struct {
    char section[24];  /* "" for the whole run */
    char name[96];
    char value[240];
} report_setting;

typedef struct report_ctx report_ctx;
typedef int (*report_fn)(report_ctx *ctx);

typedef struct {
    const char *key;   /* short id: anchors, figure names, row sections ("fig05") */
    const char *title; /* section heading ("Mean wind profile") */
    const char *ref;   /* place in the paper ("Sect. 3.1, Fig. 5") */
    report_fn run;     /* NULL: not yet implemented */
} report_experiment;

struct report_ctx {
    const fss_model *model;   /* the chosen preset (with --model/--set applied) */
    const fss_model *paper;   /* the paper preset (for the study with both presets) */
    const fss_model *physical;/* the physical preset */
    const char *outdir;
    int seeds, jobs, quick, svg;
    const report_experiment *exp; /* the experiment running now */

    int nrows, nfigs, nsettings, nfiles;
    report_row rows[REPORT_MAX_ROWS];
    report_fig figs[REPORT_MAX_FIGS];
    report_setting settings[REPORT_MAX_SETTINGS];
    char files[REPORT_MAX_FILES][96]; /* final names of the files written (rename list) */
    int exp_status[64];               /* per experiment: 0 done, REPORT_NOT_IMPLEMENTED, >0 failed */
    double exp_seconds[64];
    char exp_message[64][600];
    char footer[256];                 /* provenance line drawn on every figure */
    char err[600];                    /* message of the last failure */
};

/* --- rows (report_rows.c) --- */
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
/* 1 match, 0 differs. */
int report_row_matches(const report_row *r);
/* Ids every summary.json must carry (NULL-terminated). */
extern const char *const report_required_ids[];

/* --- figures, settings, files (cmd_report.c) --- */
/* Draw f as DIR/<name>.png (and .svg) for the current experiment's section.
 * Returns 0, or non-zero with ctx->err set. */
int report_figure(report_ctx *ctx, const char *name, const char *caption, rp_figure *f);
/* A run setting shown in the report ("Fig. 5 grid", "191 heights from 10 to 200 m"). */
void report_setting_add(report_ctx *ctx, const char *name, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* The footer (provenance) line of every figure. */
const char *report_footer(const report_ctx *ctx);
/* Run fn(i, user) for i = 0..n-1 on ctx->jobs threads; each i must write only
 * its own results. Returns the first non-zero return value (by i), else 0. */
int report_parallel(const report_ctx *ctx, int n, int (*fn)(int i, void *user), void *user);
/* Full or quick value of a duration / grid size. */
double report_pick(const report_ctx *ctx, double full, double quick);

/* --- output (report_html.c, report_summary.c) --- */
/* Write DIR/report.html (temporary name) from ctx. */
int report_write_html(report_ctx *ctx, const report_experiment *exps, int nexp, const char *tmp_path);
/* Write DIR/summary.json (temporary name). */
int report_write_summary(report_ctx *ctx, const char *tmp_path);

/* --- experiments (report_wind.c, ...) --- */
int report_exp_mean_wind(report_ctx *ctx);   /* Fig. 5 */
int report_exp_spectrum(report_ctx *ctx);    /* Fig. 6 */
int report_exp_wind_force(report_ctx *ctx);  /* Fig. 8 */

#endif
