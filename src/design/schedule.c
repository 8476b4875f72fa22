/* lqg scheduled along a planned path (fss_model_controller_track; docs/tracking.md): lqg is designed
 * about the unloaded nominal equilibrium, so a tracking run re-designs it about planned poses, each a
 * model with that pose and the planned rotator angles as its nominal (the lengths there by its own
 * statics): the middle of every control.lqg.track_interval_s of the plan (scheduled), or its middle
 * row (plan-mid). Design k runs for plan times [k, k + 1) x track_interval_s; at a hand-over the next
 * design takes the running state (fss_lqg_transfer: the states are deviations in both). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/ctrl_ops.h"
#include "control/lqg_internal.h"
#include "design/design_internal.h"
#include "fss/lqg.h"
#include "math/rotation.h"
#include "sim/track.h"

enum { MAX_DESIGNS = 64 };

typedef struct {
    const ctrl_ops *ops; /* first: a library controller (ctrl_ops.h) */
    int n, k;            /* designs, the present one */
    double dt_s;         /* plan time per design */
    fss_lqg **lqg;       /* the designs (owned) */
    fss_model **model;   /* their design models (owned) */
} lqg_schedule;

static fss_controller design_k(const lqg_schedule *S, int k) { return fss_lqg_controller(S->lqg[k]); }

static void sched_init(void *ctx, const fss_model *m)
{
    (void)m;
    lqg_schedule *S = ctx;
    S->k = 0;
    fss_controller c = design_k(S, 0);
    c.init(c.ctx, S->model[0]);
}

static void sched_update(void *ctx, const fss_model *sim_model, const fss_measurement *meas, fss_sas_command *cmd)
{
    lqg_schedule *S = ctx;
    if (S->n > 1) { /* the design of this part of the plan, handed the running state */
        int k = (int)floor(meas->t_s / S->dt_s);
        k = k < 0 ? 0 : k >= S->n ? S->n - 1 : k;
        if (k != S->k && !fss_lqg_transfer(S->lqg[k], S->lqg[S->k])) S->k = k;
    }
    fss_controller c = design_k(S, S->k);
    c.update(c.ctx, sim_model, meas, cmd);
}

static void sched_free(void *ctx)
{
    lqg_schedule *S = ctx;
    if (!S) return;
    for (int k = 0; k < S->n; k++) {
        if (S->lqg) fss_lqg_free(S->lqg[k]);
        if (S->model) free(S->model[k]);
    }
    free(S->lqg);
    free(S->model);
    free(S);
}

/* every design's state (the idle ones too) and the present one */
static int sched_copy(void *dst, const void *src)
{
    lqg_schedule *D = dst;
    const lqg_schedule *S = src;
    if (D->n != S->n) return FSS_ERR_INVALID;
    for (int k = 0; k < S->n; k++) {
        int st = fss_lqg_copy(D->lqg[k], S->lqg[k]);
        if (st) return st;
    }
    D->k = S->k;
    return FSS_OK;
}

static int sched_state_size(const void *ctx)
{
    const lqg_schedule *S = ctx;
    return fss_lqg_state_size(S->lqg[S->k]);
}

static void sched_state_io(void *ctx, double *x, int set)
{
    lqg_schedule *S = ctx;
    fss_lqg_state_io(S->lqg[S->k], x, set);
}

static long sched_saturated(const void *ctx)
{
    const lqg_schedule *S = ctx;
    return fss_lqg_saturated_steps(S->lqg[S->k]);
}

static void sched_pose_stats(const void *ctx, fss_lqg_pose_stats *out)
{
    const lqg_schedule *S = ctx;
    fss_lqg_pose_stats_get(S->lqg[S->k], out); /* (handed from design to design with the running state) */
}

static const ctrl_ops sched_ops = {sched_init, sched_copy, sched_state_size, sched_state_io, sched_saturated, sched_free,
                                   sched_pose_stats, NULL};

int lqg_schedule_create(const fss_model *design, int n, const fss_track_point *p, fss_controller *out, char *err,
                        size_t errlen)
{
    memset(out, 0, sizeof *out);
    const fss_model *m = design;
    int st = lqg_design_check(m, err, errlen); /* what the nominal design would refuse, with its message */
    if (st) return st;
    if (n < 2) {
        if (err) snprintf(err, errlen, "track: a track needs at least 2 samples");
        return FSS_ERR_INVALID;
    }
    static const double dL0[6] = {0};
    fss_series trk = {0};
    if ((st = fss_track_from_points(n, p, dL0, &trk, err, errlen))) return st;
    const fss_lqg_def *w = lqg_weights_of(&m->def);
    double span = trk.t[n - 1], dtk = w->track_interval_s;
    int K = w->track_design == FSS_LQG_TRACK_PLAN_MID ? 1 : (int)ceil(span / dtk - 1e-9);
    if (K < 1) K = 1;
    if (K > MAX_DESIGNS) {
        if (err) snprintf(err, errlen, "track: control.%s.track_interval_s=%g s: %d designs over the plan's %g s (at most %d)",
                          fss_control_name(m->def.control.kind), dtk, K, span, MAX_DESIGNS);
        fss_series_free(&trk);
        return FSS_ERR_INVALID;
    }
    lqg_schedule *S = calloc(1, sizeof *S);
    if (S) {
        S->ops = &sched_ops;
        S->n = K;
        S->dt_s = dtk;
        S->lqg = calloc((size_t)K, sizeof *S->lqg);
        S->model = calloc((size_t)K, sizeof *S->model);
    }
    st = S && S->lqg && S->model ? FSS_OK : FSS_ERR_NOMEM;
    char e2[400] = "";
    for (int k = 0; k < K && !st; k++) { /* design k about the planned pose at the middle of its interval */
        double tk = K == 1 ? trk.t[n / 2] : (k + 0.5) * dtk, q[FSS_TRK_NCOL];
        fss_track_at(&trk, fmin(tk, span), q, NULL, NULL);
        fss_model_def d = m->def;
        memcpy(d.cable.nominal_position_m, q + FSS_TRK_T, sizeof d.cable.nominal_position_m);
        v3_store(rot_log(m3_mul(rot_exp(v3_load(q + FSS_TRK_PHI)), rot_exp(v3_load(m->def.cable.nominal_rotation_rad)))),
                 d.cable.nominal_rotation_rad);
        d.cabin.theta_a_rad = q[FSS_TRK_THA];
        d.cabin.theta_b_rad = q[FSS_TRK_THB];
        if (!(S->model[k] = malloc(sizeof *S->model[k]))) st = FSS_ERR_NOMEM;
        if (!st) st = fss_model_init(S->model[k], &d, e2, sizeof e2);
        if (!st) st = fss_lqg_create(S->model[k], &S->lqg[k], e2, sizeof e2);
    }
    fss_series_free(&trk);
    if (st) {
        if (err) snprintf(err, errlen, "track: the lqg design about a planned pose: %s", e2[0] ? e2 : fss_status_string(st));
        sched_free(S);
        return st;
    }
    out->name = fss_control_name(m->def.control.kind);
    out->init = ctrl_object_init;
    out->update = sched_update;
    out->ctx = S;
    return FSS_OK;
}
