/* DIR/summary.json: {"preset", "seeds", "rows": [{"id", "quantity", "unit",
 * "paper", "fss", "fss_spread", "status", "note"}], "provenance"}.
 * paper is null where the paper gives no number; fss is a number, a boolean
 * (yes/no rows) or null (not yet implemented); fss_spread is the standard
 * deviation over the wind seeds, null for a single value. */
#include <math.h>
#include <stdlib.h>

#include "report.h"

static json_t *number_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static json_t *row_json(const report_row *r)
{
    json_t *o = json_object();
    json_object_set_new(o, "id", json_string(r->id));
    json_object_set_new(o, "quantity", json_string(r->quantity));
    json_object_set_new(o, "unit", json_string(r->unit));
    if (!r->has_paper)
        json_object_set_new(o, "paper", json_null());
    else if (r->cmp == CMP_BOOL)
        json_object_set_new(o, "paper", json_boolean(r->paper != 0));
    else
        json_object_set_new(o, "paper", json_real(r->paper));
    if (r->kind == RV_BOOL)
        json_object_set_new(o, "fss", json_boolean(r->fss != 0));
    else if (r->kind == RV_NUMBER)
        json_object_set_new(o, "fss", number_or_null(r->fss));
    else
        json_object_set_new(o, "fss", json_null());
    json_object_set_new(o, "fss_spread", r->kind == RV_NUMBER ? number_or_null(r->spread) : json_null());
    json_object_set_new(o, "status", json_string(report_row_matches(r) ? "match" : "differs"));
    json_object_set_new(o, "note", json_string(r->note));
    return o;
}

int report_write_summary(report_ctx *ctx, const char *tmp_path)
{
    json_t *root = json_object();
    json_object_set_new(root, "preset", json_string(fss_preset_name(ctx->model->def.preset)));
    json_object_set_new(root, "seeds", json_integer(ctx->seeds));
    json_t *rows = json_array();
    for (int i = 0; i < ctx->nrows; i++) json_array_append_new(rows, row_json(&ctx->rows[i]));
    json_object_set_new(root, "rows", rows);
    json_t *prov = cli_provenance(ctx->model);
    json_object_set_new(prov, "quick", json_boolean(ctx->quick));
    json_object_set_new(root, "provenance", prov);
    int st = json_dump_file(root, tmp_path, JSON_INDENT(2) | JSON_REAL_PRECISION(10) | JSON_PRESERVE_ORDER);
    json_decref(root);
    if (st) snprintf(ctx->err, sizeof ctx->err, "cannot write %s", tmp_path);
    return st ? 2 : 0;
}
