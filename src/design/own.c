/* The model's own controller (fss/design.h): the built-in law of control.kind, or lqg designed on the
 * model, alone or scheduled along a planned path; and the simulations that run it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/ctrl_ops.h"
#include "control/lqg_internal.h"
#include "design/design_internal.h"
#include "fss/design.h"
#include "fss/lqg.h"
#include "sim/sim_hooks.h"

int fss_model_controller(const fss_model *design, fss_controller *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    switch (design->def.control.kind) {
    case FSS_CONTROL_LQG:
    case FSS_CONTROL_ROBUST: {
        fss_lqg *c = NULL;
        int st = fss_lqg_create(design, &c, err, errlen);
        if (st) return st;
        *out = fss_lqg_controller(c);
        return FSS_OK;
    }
    case FSS_CONTROL_USER:
        if (err)
            snprintf(err, errlen, "control.kind=user: the model has no controller of its own; pass yours to fss_sim_create "
                                  "(examples/user_controller.c)");
        return FSS_ERR_INVALID;
    default: {
        fss_builtin_ctx *ctx = calloc(1, sizeof *ctx);
        if (!ctx) return FSS_ERR_NOMEM;
        *out = fss_builtin_controller(design, ctx);
        return FSS_OK;
    }
    }
}

int fss_model_controller_track(const fss_model *design, int n, const fss_track_point *p, fss_controller *out,
                               char *err, size_t errlen)
{
    if (fss_control_model_based(design->def.control.kind) && lqg_weights_of(&design->def)->track_design != FSS_LQG_TRACK_NOMINAL)
        return lqg_schedule_create(design, n, p, out, err, errlen);
    return fss_model_controller(design, out, err, errlen);
}

void fss_controller_free(fss_controller *c)
{
    if (!c) return;
    const ctrl_ops *o = ctrl_ops_of(c);
    if (o && o->free)
        o->free(c->ctx);
    else if (fss_builtin_kind(c) >= 0) /* fss_model_controller's built-in law: its memory */
        free(c->ctx);
    memset(c, 0, sizeof *c);
}

/* A simulation of m running c, which it releases (a built-in law runs in the simulation's own copy
 * of its memory: released here at once). */
static int sim_with(const fss_model *m, fss_controller *c, fss_sim **out, char *err, size_t errlen)
{
    int st = fss_sim_create(m, c, out, err, errlen);
    if (st || fss_builtin_kind(c) >= 0)
        fss_controller_free(c);
    else
        fss_sim_own_controller_(*out);
    return st;
}

int fss_model_sim_create(const fss_model *m, fss_sim **out, char *err, size_t errlen)
{
    *out = NULL;
    fss_controller c;
    int st = fss_model_controller(m, &c, err, errlen);
    return st ? st : sim_with(m, &c, out, err, errlen);
}

int fss_model_sim_create_track(const fss_model *m, int n, const fss_track_point *p, fss_sim **out, char *err,
                               size_t errlen)
{
    *out = NULL;
    fss_controller c;
    int st = fss_model_controller_track(m, n, p, &c, err, errlen);
    if (!st) st = sim_with(m, &c, out, err, errlen);
    if (!st && (st = fss_sim_set_track(*out, n, p, err, errlen))) {
        fss_sim_free(*out);
        *out = NULL;
    }
    return st;
}

int fss_model_sim_run(const fss_model *m, fss_sim_summary *summary, void (*on_step)(const fss_sim_record *rec, void *user),
                      void *user, char *err, size_t errlen)
{
    fss_sim *s;
    int st = fss_model_sim_create(m, &s, err, errlen);
    if (st) return st;
    while (fss_sim_step(s))
        if (on_step) on_step(fss_sim_last(s), user);
    if (summary) fss_sim_get_summary(s, summary);
    fss_sim_free(s);
    return FSS_OK;
}
