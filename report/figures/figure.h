/* A figure of the report: an experiment describes it (figures/plot.h) and hands it
 * to report_figure, which renders it into the output directory and lists it in
 * the current experiment's section. */
#ifndef FSS_REPORT_FIGURES_FIGURE_H
#define FSS_REPORT_FIGURES_FIGURE_H

#include "core/context.h"
#include "figures/plot.h"

/* Draw f as DIR/<name>.png (and .svg) for the current experiment's section.
 * Returns 0, or non-zero with ctx->err set. */
int report_figure(report_ctx *ctx, const char *name, const char *caption, rp_figure *f);

#endif
