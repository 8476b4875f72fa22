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
    {"best_rms", "terminal RMS error at the best lambda", "mm", "fig20", 4.3, CMP_REL, 0.10},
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
    if (ctx->nrows >= REPORT_MAX_ROWS) return NULL;
    report_row *r = &ctx->rows[ctx->nrows++];
    memset(r, 0, sizeof *r);
    snprintf(r->id, sizeof r->id, "%s", id);
    snprintf(r->quantity, sizeof r->quantity, "%s", quantity);
    snprintf(r->unit, sizeof r->unit, "%s", unit);
    snprintf(r->section, sizeof r->section, "%s", section);
    r->has_paper = !isnan(paper);
    r->paper = r->has_paper ? paper : 0;
    r->cmp = cmp;
    r->tol = tol;
    r->kind = RV_NONE;
    r->spread = NAN;
    r->status_override = -1;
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

int report_row_matches(const report_row *r)
{
    if (r->kind == RV_NONE || (r->kind == RV_NUMBER && !isfinite(r->fss))) return 0;
    if (r->status_override >= 0) return r->status_override;
    switch (r->cmp) {
    case CMP_REL: return r->has_paper && fabs(r->fss - r->paper) <= r->tol * fabs(r->paper);
    case CMP_ABS: return r->has_paper && fabs(r->fss - r->paper) <= r->tol;
    case CMP_BOOL: return r->has_paper && (r->fss != 0) == (r->paper != 0);
    case CMP_AT_MOST: return r->fss <= r->tol;
    case CMP_AT_LEAST: return r->fss >= r->tol;
    case CMP_NONE: return 1;
    }
    return 0;
}
