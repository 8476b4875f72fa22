/* The summary rows of fss report: the rows the issue requires, with the
 * paper's values and how each is compared, and the setters the experiments use. */
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "core/context.h"

/* One required row. Tolerances: the precision the paper quotes its number
 * with (printed digits, or a value read off a figure). */
typedef struct {
    const char *id, *quantity, *unit, *section;
    double paper; /* NaN: the paper gives no number */
    report_cmp cmp;
    double tol;
} row_def;

#define NONE NAN
static const row_def required[] = {
    {"mean_wind_operational", "mean wind at the feed-cabin height (145 m), v10 = 4 m/s (Eq. 2)", "m/s", "fig05", 6.136,
     CMP_ABS, 0.0005},
    {"mean_wind_survival", "mean wind at the feed-cabin height (145 m), v10 = 8 m/s (Eq. 2)", "m/s", "fig05", 12.27,
     CMP_ABS, 0.005},
    {"freq_x", "first natural frequency along X (step response)", "Hz", "fig13", 0.24, CMP_REL, 0.10},
    {"freq_y", "first natural frequency along Y (step response)", "Hz", "fig13", 0.30, CMP_REL, 0.10},
    {"freq_z", "first natural frequency along Z (step response)", "Hz", "fig13", 0.55, CMP_REL, 0.10},
    {"freq_a", "first natural frequency about X (A, step response)", "Hz", "fig13", 0.30, CMP_REL, 0.10},
    {"freq_b", "first natural frequency about Y (B, step response)", "Hz", "fig13", 0.24, CMP_REL, 0.10},
    {"freq_c", "first natural frequency about Z (C, step response)", "Hz", "fig13", 0.84, CMP_REL, 0.10},
    {"platform_offset_max", "maximum offset of the cable-platform centre under wind, no control", "mm", "fig14",
     31.16, CMP_REL, 0.10},
    {"terminal_offset_max", "maximum offset of the terminal under wind, no control", "mm", "fig14", 82.14, CMP_REL,
     0.10},
    {"kinematic_diverges", "kinematic compensation (Sect. 8.1) diverges", "bool", "fig17", 1, CMP_BOOL, 0},
    {"best_gain", "acceleration gain lambda with the least terminal RMS error", "1", "fig20", 2.6, CMP_REL, 0.10},
    {"best_rms", "terminal RMS error at the best lambda, mean over all seeds", "mm", "fig21", 4.3, CMP_REL, 0.10},
    {"sas_displacement_max", "maximum SAS displacement in its base frame, dynamic suppression", "mm", "fig21", 50,
     CMP_REL, 0.20},
    {"leg_force_max", "maximum SAS leg driving force, dynamic suppression", "N", "fig21", NONE, CMP_NONE, 0},
    {"pointing_rms", "RMS pointing error, dynamic suppression, v10 = 4 m/s (requirement 8 arcmin)", "arcmin",
     "require", NONE, CMP_AT_MOST, 8.0},
};
#undef NONE

const char *const report_required_ids[] = {
    "mean_wind_operational", "mean_wind_survival", "freq_x", "freq_y", "freq_z", "freq_a", "freq_b", "freq_c",
    "platform_offset_max", "terminal_offset_max", "kinematic_diverges", "best_gain", "best_rms",
    "sas_displacement_max", "leg_force_max", "pointing_rms", NULL};

static report_row *new_row(report_ctx *ctx, const char *id, const char *quantity, const char *unit,
                           const char *section, double paper, report_cmp cmp, double tol)
{
    if (ctx->nrows >= REPORT_MAX_ROWS) {
        ctx->dropped_rows++; /* never silently: the experiment fails (report/core/run.c) */
        return NULL;
    }
    report_row *r = &ctx->rows[ctx->nrows++];
    memset(r, 0, sizeof *r);
    snprintf(r->id, sizeof r->id, "%s", id);
    snprintf(r->quantity, sizeof r->quantity, "%s", quantity);
    snprintf(r->unit, sizeof r->unit, "%s", unit);
    snprintf(r->section, sizeof r->section, "%s", section);
    /* a bound is the paper value of its row, whichever argument carries it */
    if ((cmp == CMP_AT_MOST || cmp == CMP_AT_LEAST) && isnan(paper)) paper = tol;
    if (cmp == CMP_NONE) paper = NAN;
    r->has_paper = !isnan(paper);
    r->paper = r->has_paper ? paper : 0;
    r->cmp = cmp;
    r->tol = cmp == CMP_REL || cmp == CMP_ABS ? tol : 0;
    r->kind = RV_NONE;
    r->spread = NAN;
    snprintf(r->note, sizeof r->note, "not yet implemented");
    return r;
}

void report_rows_init(report_ctx *ctx)
{
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++) {
        const row_def *d = &required[i];
        new_row(ctx, d->id, d->quantity, d->unit, d->section, d->paper, d->cmp, d->tol);
    }
}

report_row *report_row_find(report_ctx *ctx, const char *id)
{
    for (int i = 0; i < ctx->nrows; i++)
        if (!strcmp(ctx->rows[i].id, id)) return &ctx->rows[i];
    return NULL;
}

report_row *report_row_add(report_ctx *ctx, const char *id, const char *quantity, const char *unit,
                           double paper_value, report_cmp cmp, double tol)
{
    report_row *r = report_row_find(ctx, id);
    if (r) return r;
    return new_row(ctx, id, quantity, unit, ctx->exp ? ctx->exp->key : "", paper_value, cmp, tol);
}

static int set_value(report_ctx *ctx, const char *id, report_value_kind kind, double v, double spread,
                     const char *fmt, va_list ap)
{
    report_row *r = report_row_find(ctx, id);
    if (!r) return -1;
    r->kind = kind;
    r->fss = v;
    r->spread = spread;
    vsnprintf(r->note, sizeof r->note, fmt, ap);
    return 0;
}

int report_set_number(report_ctx *ctx, const char *id, double value, double spread, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = set_value(ctx, id, RV_NUMBER, value, spread, fmt, ap);
    va_end(ap);
    return r;
}

int report_set_bool(report_ctx *ctx, const char *id, int value, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = set_value(ctx, id, RV_BOOL, value ? 1 : 0, NAN, fmt, ap);
    va_end(ap);
    return r;
}

int report_row_why(report_ctx *ctx, const char *id, const char *fmt, ...)
{
    report_row *r = report_row_find(ctx, id);
    if (!r) return -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->why, sizeof r->why, fmt, ap);
    va_end(ap);
    return 0;
}

report_status report_row_status(const report_row *r)
{
    if (r->kind == RV_NONE || (r->kind == RV_NUMBER && !isfinite(r->fss))) return RS_NOT_COMPUTED;
    if (r->cmp == CMP_NONE || !r->has_paper) return RS_NO_PAPER;
    int ok = 0;
    switch (r->cmp) {
    case CMP_REL: ok = fabs(r->fss - r->paper) <= r->tol * fabs(r->paper); break;
    case CMP_ABS: ok = fabs(r->fss - r->paper) <= r->tol; break;
    case CMP_BOOL: ok = (r->fss != 0) == (r->paper != 0); break;
    case CMP_AT_MOST: ok = r->fss <= r->paper; break;
    case CMP_AT_LEAST: ok = r->fss >= r->paper; break;
    case CMP_NONE: break;
    }
    return ok ? RS_MATCH : RS_DIFFERS;
}

const char *report_status_name(report_status s)
{
    switch (s) {
    case RS_MATCH: return "match";
    case RS_DIFFERS: return "differs";
    case RS_NO_PAPER: return "no paper value";
    default: return "not computed";
    }
}

const char *report_compare_name(report_cmp c)
{
    switch (c) {
    case CMP_REL: return "relative";
    case CMP_ABS: return "absolute";
    case CMP_BOOL: return "same answer";
    case CMP_AT_MOST: return "at most";
    case CMP_AT_LEAST: return "at least";
    default: return "none";
    }
}

const char *report_rule(const report_row *r, char *buf, size_t n)
{
    switch (r->cmp) {
    case CMP_REL: snprintf(buf, n, "match when |fss - paper| <= %g %% of |paper|", 100 * r->tol); break;
    case CMP_ABS: snprintf(buf, n, "match when |fss - paper| <= %g %s", r->tol, r->unit); break;
    case CMP_BOOL: snprintf(buf, n, "match when fss gives the paper's yes/no answer"); break;
    case CMP_AT_MOST: snprintf(buf, n, "match when fss <= %g %s (an upper bound)", r->paper, r->unit); break;
    case CMP_AT_LEAST: snprintf(buf, n, "match when fss >= %g %s (a lower bound)", r->paper, r->unit); break;
    default: snprintf(buf, n, "not compared: the paper gives no number"); break;
    }
    return buf;
}

const char *report_row_explain(const report_ctx *ctx, const report_row *r, char *buf, size_t n)
{
    buf[0] = 0;
    if (report_row_status(r) != RS_DIFFERS) return buf;
    size_t k = (size_t)snprintf(buf, n, "%s", r->why);
    /* the paper's single wind sample against fss's spread over the seeds */
    if (r->kind == RV_NUMBER && isfinite(r->spread) && r->spread > 0 && (r->cmp == CMP_REL || r->cmp == CMP_ABS) &&
        k < n)
        k += (size_t)snprintf(buf + k, n - k, "%sThe paper's %g is %.1f standard deviations of fss's spread over %d "
                              "wind seeds from fss's mean.", k ? " " : "", r->paper,
                              fabs(r->paper - r->fss) / r->spread, ctx->seeds);
    if (ctx->quick && k < n)
        k += (size_t)snprintf(buf + k, n - k, "%sThis is a --quick run (shortened records and grids): a smoke test, "
                              "not a result.", k ? " " : "");
    if (k == 0) snprintf(buf, n, "not explained by the experiment.");
    return buf;
}
