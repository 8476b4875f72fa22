/* Margins and Monte Carlo parts for the report's experiments (loops.h). */
#include "experiments/loops.h"

#include <stdlib.h>
#include <string.h>

#include "experiments/runs.h"
#include "fss/design.h"

int rs_loop_margins(const report_ctx *ctx, const fss_model_def *def, const fss_model_def *design, fss_margins *mg,
                    char *err, size_t errlen)
{
    fss_model_def dd;
    const fss_model_def *d = design ? design : rs_design_def(ctx, def, &dd) ? &dd : def;
    fss_model *m = malloc(sizeof *m), *md = malloc(sizeof *md);
    fss_controller c = {0};
    int rc = !m || !md ? FSS_ERR_NOMEM : fss_model_init(m, def, err, errlen);
    if (!rc) rc = fss_model_init(md, d, err, errlen);
    if (!rc) rc = fss_model_controller(md, &c, err, errlen);
    if (!rc) rc = fss_loop_margins(m, &c, mg, err, errlen);
    fss_controller_free(&c);
    free(m);
    free(md);
    return rc;
}

/* one loop's margins (a unit of the parallel batch: plain bytes) */
typedef struct {
    const report_ctx *ctx;
    const fss_model_def *defs;
    rs_margin_result *res;
} margin_batch;

static int margin_unit(int i, void *user)
{
    const margin_batch *b = user;
    rs_margin_result *r = &b->res[i];
    memset(r, 0, sizeof *r);
    r->rc = rs_loop_margins(b->ctx, &b->defs[i], NULL, &r->mg, r->err, sizeof r->err);
    return 0; /* told by rc */
}

int rs_margins_all(report_ctx *ctx, const fss_model_def *defs, int n, rs_margin_result *res)
{
    margin_batch b = {ctx, defs, res};
    return report_parallel(ctx, n, margin_unit, &b, &(report_slots){res, sizeof *res, sizeof *res, n}, 1);
}

int rs_robustness_part(const fss_model_def *nominal, const fss_model_def *design, const fss_uncertainty *u, int samples,
                       int first, int count, fss_sweep_run *runs, char *err, size_t errlen)
{
    unsigned char *skip = malloc((size_t)samples);
    if (!skip) return FSS_ERR_NOMEM;
    for (int i = 0; i < samples; i++) skip[i] = i < first || i >= first + count;
    fss_sweep_opts so = {0, 1, skip, NULL, NULL, NULL, NULL};
    int rc = fss_robustness_run(nominal, design, u, 1, samples, 1, 1, &so, runs, NULL, NULL, err, errlen);
    free(skip);
    return rc;
}
