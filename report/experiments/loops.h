/* The report's controllers on plants they were not designed on (docs/margins.md): the margins of a
 * sampled loop and a part of a Monte Carlo over an uncertainty set, each a unit of a parallel batch
 * (report_parallel) that writes only its results. */
#ifndef FSS_REPORT_EXPERIMENTS_LOOPS_H
#define FSS_REPORT_EXPERIMENTS_LOOPS_H

#include "core/context.h"
#include "fss/margins.h"
#include "fss/robustness.h"

/* The margins of the sampled loop of def's plant with its controller (fss_loop_margins), designed on
 * design, or (NULL) on rs_design_def's model when there is one, else on def. FSS_OK or an error
 * (message in err). */
int rs_loop_margins(const report_ctx *ctx, const fss_model_def *def, const fss_model_def *design, fss_margins *mg,
                    char *err, size_t errlen);

/* The margins of n loops (rs_loop_margins of defs[i], designed as there) as one parallel batch of the report
 * (threads and ranks): res[i] its status, message and margins. 0, or non-zero with ctx->err set when the
 * batch could not run (a loop's error is its rc). */
typedef struct {
    int rc;
    char err[240];
    fss_margins mg;
} rs_margin_result;
int rs_margins_all(report_ctx *ctx, const fss_model_def *defs, int n, rs_margin_result *res);

/* Samples first .. first + count - 1 of a Monte Carlo of samples truth models (fss_robustness_run: the
 * controller designed on design, one wind seed: nominal's, sample seed 1, one thread) into runs[first ..]
 * (runs: samples slots; the others are not touched). FSS_OK or an error (message in err). */
int rs_robustness_part(const fss_model_def *nominal, const fss_model_def *design, const fss_uncertainty *u, int samples,
                       int first, int count, fss_sweep_run *runs, char *err, size_t errlen);

#endif
