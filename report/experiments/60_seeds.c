/* Beyond the paper: the spread of every wind-driven number over the wind seeds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/series.h"
#include "experiments/sim.h"
#include "figures/figure.h"

static int run(report_ctx *ctx)
{
    if (ctx->nseedsets == 0) {
        snprintf(ctx->err, sizeof ctx->err, "no wind-driven numbers were recorded (the experiments before failed)");
        return 2;
    }
    report_block *t = report_table_begin(
        ctx, "seeds",
        "Every wind-driven number over the wind seeds: mean, standard deviation, extremes, coefficient of variation "
        "and the seeds needed for the mean to be within 5 % (95 % confidence, normal approximation)",
        "quantity\tunit\tsection\tseeds\tmean\tstd\tmin\tmax\tCV %\tseeds for +/-5 %");
    for (int i = 0; i < ctx->nseedsets; i++) {
        const report_seedset *s = &ctx->seedsets[i];
        report_stat st = report_stats(s->v, s->n);
        double cv = st.n > 1 && st.mean != 0 ? fabs(st.sd / st.mean) : NAN;
        double need = isfinite(cv) ? ceil(pow(1.96 * cv / 0.05, 2)) : NAN;
        char need_s[32];
        if (isfinite(need))
            snprintf(need_s, sizeof need_s, "%.0f", fmax(need, 1));
        else
            snprintf(need_s, sizeof need_s, "-");
        report_table_row(t, "%s\t%s\t%s\t%d of %d\t%.4g\t%.3g\t%.4g\t%.4g\t%.1f\t%s", s->label, s->unit, s->section,
                         st.n, s->n, st.mean, st.sd, st.min, st.max, 100 * cv, need_s);
    }
    report_text(ctx,
                "The paper shows one wind sample. The low-frequency part of the Davenport spectrum dominates a %g s "
                "record, so every number that depends on the gust varies from seed to seed; the table gives how much, "
                "and how many seeds a mean within 5 %% would need. Rows of the other sections show the mean with the "
                "standard deviation as +/-.",
                rs_duration(ctx, ctx->model));

    /* per-seed values divided by their mean, in two panels */
    rf_mem mem = {0};
    rp_figure f;
    rp_figure_init(&f, 1, 2);
    f.height_px = 900;
    int half = (ctx->nseedsets + 1) / 2;
    for (int panel = 0; panel < 2; panel++) {
        rp_panel *p = rp_add_panel(&f, panel ? "" : "Wind-driven numbers per seed, divided by their mean over the seeds",
                                   "wind seed (sim.seed + k)", "value / mean (1)");
        p->legend = RP_LEGEND_TOP_RIGHT;
        p->xmin = (double)ctx->model->def.sim.seed - 0.5;
        p->xmax = (double)ctx->model->def.sim.seed + ctx->seeds - 0.5;
        int i0 = panel ? half : 0, i1 = panel ? ctx->nseedsets : half;
        for (int i = i0; i < i1 && i - i0 < RP_MAX_SERIES; i++) {
            const report_seedset *s = &ctx->seedsets[i];
            report_stat st = report_stats(s->v, s->n);
            double *x = rf_alloc(&mem, s->n), *y = rf_alloc(&mem, s->n);
            if (!x || !y) break;
            for (int k = 0; k < s->n; k++) { /* dodged sideways a little per quantity */
                x[k] = (double)(ctx->model->def.sim.seed + (uint64_t)k) + 0.06 * (i - i0 - 0.5 * (i1 - i0 - 1));
                y[k] = st.mean != 0 ? s->v[k] / st.mean : NAN;
            }
            rp_series *sr = rp_add_series(p, x, y, s->n, s->label);
            if (sr) sr->draw = RP_POINTS;
        }
    }
    int st = report_figure(ctx, "seeds_spread",
                           "Every wind-driven number per wind seed, divided by its mean over the seeds (1 = the mean).",
                           &f);
    rf_mem_free(&mem);
    return st;
}

REPORT_EXPERIMENT("seeds", "Beyond the paper: spread over wind seeds", "every wind-driven number", run);
