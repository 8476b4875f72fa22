/* report_figure: render an experiment's figure into the report (figure.h). */
#include "figures/figure.h"

#include <stdio.h>
#include <string.h>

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
    /* under several MPI ranks only rank 0 draws; a figure it cannot write stops every rank (the
     * others drew nothing and would go on) */
    int draw = ctx->rank == 0;
    if (report_file_register(ctx, g->file, tmp, sizeof tmp)) return 2;
    if (draw && rp_write(f, "pngcairo", tmp, ctx->err, sizeof ctx->err)) {
        if (ctx->nranks > 1) report_rank_fail(ctx, 4, "%s", ctx->err);
        return 2;
    }
    if (ctx->svg) {
        snprintf(g->svg, sizeof g->svg, "%s.svg", name);
        if (report_file_register(ctx, g->svg, tmp, sizeof tmp)) return 2;
        if (draw && rp_write(f, "svgcairo", tmp, ctx->err, sizeof ctx->err)) {
            if (ctx->nranks > 1) report_rank_fail(ctx, 4, "%s", ctx->err);
            return 2;
        }
    }
    ctx->nfigs++;
    return 0;
}
