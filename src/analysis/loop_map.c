/* The sampled loop's one-period map: see loop_map.h and docs/stability.md. */
#include "analysis/loop_map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/ctrl_ops.h"
#include "fss/cable.h"
#include "fss/design.h"
#include "sim/sim_hooks.h"

int loop_base_steps(const fss_model *m)
{
    double dt = m->def.sim.dt_s, fp = m->def.sensors.pose_rate_hz, fa = m->def.sensors.accel_rate_hz;
    for (int k = 1; k <= 10000; k++) {
        double a = k * dt * fp, b = k * dt * fa;
        /* a sensor faster than the step samples every step */
        int ok_a = fp * dt >= 1.0 - 1e-9 || fabs(a - floor(a + 0.5)) < 1e-9 * k;
        int ok_b = fa * dt >= 1.0 - 1e-9 || fabs(b - floor(b + 0.5)) < 1e-9 * k;
        if (ok_a && ok_b) return k;
    }
    return -1;
}

/* ---- the tap ---- */

static void signals_get(const fss_measurement *m, double *z)
{
    memcpy(z, m->pose_t_m, 3 * sizeof *z);
    memcpy(z + 3, m->pose_phi_rad, 3 * sizeof *z);
    memcpy(z + 6, m->accel_mps2, 3 * sizeof *z);
    memcpy(z + 9, m->accel_radps2, 3 * sizeof *z);
    memcpy(z + 12, m->gyro_radps, 3 * sizeof *z);
}

/* the controller's signals z in m; the rotation of the measured pose with them (R_GB = R(phi) C R_B) */
static void signals_set(const fss_model *truth, fss_measurement *m, const double *z)
{
    double R[3][3], Rn[3][3], RCB[3][3];
    fss_platform_rotation(truth, m->pose_phi_rad, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double a = 0;
            for (int k = 0; k < 3; k++) a += R[k][i] * m->R_GB[k][j];
            RCB[i][j] = a;
        }
    memcpy(m->pose_t_m, z, 3 * sizeof *z);
    memcpy(m->pose_phi_rad, z + 3, 3 * sizeof *z);
    memcpy(m->accel_mps2, z + 6, 3 * sizeof *z);
    memcpy(m->accel_radps2, z + 9, 3 * sizeof *z);
    memcpy(m->gyro_radps, z + 12, 3 * sizeof *z);
    fss_platform_rotation(truth, m->pose_phi_rad, Rn);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double a = 0;
            for (int k = 0; k < 3; k++) a += Rn[i][k] * RCB[k][j];
            m->R_GB[i][j] = a;
        }
}

static void tap_init(void *ctx, const fss_model *m)
{
    loop_tap *t = ctx;
    memset(t->held, 0, sizeof t->held);
    if (t->inner.init) t->inner.init(t->inner.ctx, m);
}

static void tap_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    loop_tap *t = ctx;
    int k = t->k++, rec = k < t->P;
    fss_measurement mm;
    const fss_measurement *use = meas;
    if (rec && t->zs) signals_get(meas, t->zs + (size_t)k * LOOP_NM);
    if (t->cut && rec) {
        double z[LOOP_NM];
        for (int i = 0; i < LOOP_NM; i++) z[i] = t->mref[k * LOOP_NM + i] + (t->dm ? t->dm[k * LOOP_NM + i] : 0.0);
        mm = *meas;
        signals_set(t->truth, &mm, z);
        use = &mm;
    }
    fss_sas_command held;
    memcpy(held.a_mps2, t->held, 3 * sizeof(double));
    memcpy(held.e_radps2, t->held + 3, 3 * sizeof(double));
    fss_sas_command *out = t->hold ? &held : cmd;
    t->inner.update(t->inner.ctx, m, use, out);
    if (rec && t->y) {
        memcpy(t->y + (size_t)k * LOOP_NU, out->a_mps2, 3 * sizeof(double));
        memcpy(t->y + (size_t)k * LOOP_NU + 3, out->e_radps2, 3 * sizeof(double));
    }
    if (!t->hold) return;
    memcpy(t->held, held.a_mps2, 3 * sizeof(double));
    memcpy(t->held + 3, held.e_radps2, 3 * sizeof(double));
    if (t->cut && rec) { /* the plant's command: the reference's and the input */
        for (int i = 0; i < 3; i++) {
            cmd->a_mps2[i] = t->uref[k * LOOP_NU + i] + (t->du ? t->du[k * LOOP_NU + i] : 0.0);
            cmd->e_radps2[i] = t->uref[k * LOOP_NU + 3 + i] + (t->du ? t->du[k * LOOP_NU + 3 + i] : 0.0);
        }
    } else {
        *cmd = held;
    }
}

static int tap_state_size(const void *ctx)
{
    const loop_tap *t = ctx;
    return t->inner.state_size(t->inner.ctx) + (t->hold ? 6 : 0);
}

static void tap_get_state(const void *ctx, double *x)
{
    const loop_tap *t = ctx;
    t->inner.get_state(t->inner.ctx, x);
    if (t->hold) memcpy(x + t->inner.state_size(t->inner.ctx), t->held, sizeof t->held);
}

static void tap_set_state(void *ctx, const double *x)
{
    loop_tap *t = ctx;
    t->inner.set_state(t->inner.ctx, x);
    if (t->hold) memcpy(t->held, x + t->inner.state_size(t->inner.ctx), sizeof t->held);
}

/* ---- the map ---- */

int loop_map_open(const fss_model *m0, const fss_controller *c, int tap, loop_map *L, char *err, size_t errlen)
{
    memset(L, 0, sizeof *L);
    int P = loop_base_steps(m0);
    if (P < 0) {
        if (err)
            snprintf(err, errlen, "sensors.pose_rate_hz=%g, sensors.accel_rate_hz=%g: no common sampling period within 1e4 "
                                  "steps of sim.dt_s=%g", m0->def.sensors.pose_rate_hz, m0->def.sensors.accel_rate_hz,
                     m0->def.sim.dt_s);
        return FSS_ERR_INVALID;
    }
    int own = c == NULL;
    if (own && tap) { /* the model's own controller, designed here on the model as given */
        int st = fss_model_controller(m0, &L->own, err, errlen);
        if (st) return st;
        c = &L->own;
    }
    int builtin = c ? fss_builtin_kind(c) : -1;
    if (c && (tap || builtin < 0) && !fss_controller_has_state(c)) {
        if (err)
            snprintf(err, errlen, "the controller '%s' has no state callbacks (state_size, get_state, set_state: "
                                  "fss/control.h): its loop cannot be analysed", c->name ? c->name : "(unnamed)");
        loop_map_close(L);
        return FSS_ERR_INVALID;
    }
    if (c && builtin == FSS_CONTROL_KINEMATIC && tap &&
        ((const fss_builtin_ctx *)c->ctx)->m->def.control.kinematic_mode == FSS_KIN_CONTINUOUS) {
        if (err)
            snprintf(err, errlen, "control.kinematic_mode=continuous: the ideal compensation prescribes the SAS pose from "
                                  "the true platform state; it is no sampled loop with a command to cut");
        loop_map_close(L);
        return FSS_ERR_INVALID;
    }
    L->m = malloc(sizeof *L->m);
    if (!L->m) {
        loop_map_close(L);
        return FSS_ERR_NOMEM;
    }
    fss_model_def d = m0->def;
    if (c || !fss_control_model_based(d.control.kind)) {
        /* (the model's own lqg keeps them: its Kalman filter is designed from the sensor noise on this
         * model; the draws are the same in both copies of a central difference and cancel) */
        d.sensors.pose_noise_m = d.sensors.pose_noise_rad = 0;
        d.sensors.accel_noise_mps2 = d.sensors.accel_noise_radps2 = 0;
        d.sensors.gyro_noise_radps = d.sensors.accel_bias_walk_mps2_per_rts = d.sensors.gyro_bias_walk_radps_per_rts = 0;
    }
    /* the truth's random pose imperfections off (every controller): a dropout or a jitter makes the loop
     * time-varying, and the correlated error is a disturbance; the deterministic ones (scale factors,
     * misalignments, channel gains, transport delay) are part of the analysed loop */
    memset(d.sensors.pose_gm_sigma_m, 0, sizeof d.sensors.pose_gm_sigma_m);
    memset(d.sensors.pose_gm_sigma_rad, 0, sizeof d.sensors.pose_gm_sigma_rad);
    d.sensors.pose_dropout_probability = 0;
    d.sensors.pose_latency_jitter_s = 0;
    /* the truth's faults off (docs/sim.md, "Faults"): the analysed loop is the nominal one; an outage makes it
     * time-varying and a saturated leg is a limit, both outside a linear map */
    d.sensors.pose_outage_duration_s = 0;
    d.sas.leg_saturated = 0;
    d.wind.generator = FSS_GEN_FILTER; /* unused (the wind is replaced by zero) but cheap to create */
    d.sim.start = FSS_START_REST;
    d.control.lqg.alignment_max_s = d.control.robust.alignment_max_s = 0; /* (the model's own: its steady state) */
    /* warm-up: whole periods covering the pose latency, so that the analysed period sees poses that
     * were taken after t = 0 (the lqg filter skips earlier ones) */
    int lat = m0->timing.pose_latency_steps, warm = P * (1 + (lat + P - 1) / P);
    d.sim.duration_s = d.sim.dt_s * (3.0 * P + 2.0 + warm);
    d.sim.stats_from_s = 0; /* (the map's short runs keep no statistics) */
    L->P = P;
    L->T = P * d.sim.dt_s;
    int st = fss_model_init(L->m, &d, err, errlen);
    fss_controller run = {0};
    if (!st && c && (tap || builtin < 0)) {
        L->tap = calloc(1, sizeof *L->tap);
        if (!L->tap) st = FSS_ERR_NOMEM;
        if (!st) {
            loop_tap *t = L->tap;
            t->inner = *c;
            t->truth = L->m;
            t->hold = tap;
            t->P = P;
            run = (fss_controller){.name = c->name, .init = tap_init, .update = tap_update, .ctx = t,
                                   .state_size = tap_state_size, .get_state = tap_get_state, .set_state = tap_set_state};
        }
    } else if (!st && c) {
        run = *c; /* a built-in law: each simulation runs it in its own copy of its memory */
    }
    /* one simulation to run from, one to run: the model's own controller designed for each (the same
     * design twice), or the given one (behind the tap: shared, its memory set with the loop state) */
    if (!st) st = c ? fss_sim_create(L->m, &run, &L->base, err, errlen) : fss_model_sim_create(L->m, &L->base, err, errlen);
    if (!st) st = c ? fss_sim_create(L->m, &run, &L->work, err, errlen) : fss_model_sim_create(L->m, &L->work, err, errlen);
    /* the wind replaced by zero (wind.model = field: by its aerodynamic damping about the mean wind), and no
     * wind on the lumped chains either */
    /* the analysed loop is the controller's steady state: a start-up transient (lqg's initial alignment) ended */
    const ctrl_ops *ops = ctrl_ops_of(c);
    if (!st && ops && ops->steady) ops->steady(c->ctx);
    if (!st) st = fss_sim_set_wind_linear_(L->base, err, errlen);
    if (!st) fss_sim_set_still_air_(L->base);
    if (!st) {
        fss_sim_set_detail(L->base, 0);
        /* from rest, so that every sampler has a past */
        for (int k = 0; k < warm && !st; k++)
            if (!fss_sim_step(L->base)) st = FSS_ERR_NOCONV;
    }
    if (!st) {
        L->n = fss_sim_loop_size_(L->base);
        L->x0 = malloc((size_t)L->n * sizeof(double));
        if (!L->x0) st = FSS_ERR_NOMEM;
    }
    if (!st) fss_sim_loop_get_(L->base, L->x0);
    if (st) {
        if (err && !err[0]) snprintf(err, errlen, "the sampled loop: %s", fss_status_string(st));
        loop_map_close(L);
    }
    return st;
}

int loop_map_apply(loop_map *L, const double *x, const double *W, double *x1)
{
    static const double W0[6] = {0};
    int st = fss_sim_copy(L->work, L->base);
    if (st) return st;
    fss_sim_loop_set_(L->work, x);
    fss_sim_set_ext_wrench_(L->work, W ? W : W0);
    if (L->tap) L->tap->k = 0;
    for (int k = 0; k < L->P; k++)
        if (!fss_sim_step(L->work)) return FSS_ERR_NOCONV;
    fss_sim_loop_get_(L->work, x1);
    return FSS_OK;
}

void loop_map_close(loop_map *L)
{
    fss_sim_free(L->base);
    fss_sim_free(L->work);
    free(L->x0);
    free(L->tap);
    free(L->m);
    fss_controller_free(&L->own);
    memset(L, 0, sizeof *L);
}
