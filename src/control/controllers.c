/* The paper's vibration controllers (Sect. 8) behind the fss_controller interface.
 *   none:      the SAS is held at its nominal pose;
 *   kinematic: Sect. 8.1 — from each pose measurement, the SAS pose that puts the terminal
 *              back on target; the motion to it is executed during the next control cycle
 *              with constant acceleration (task space: B t_P and the orientation offset);
 *   dynamic:   Sect. 8.2 — B t_P'' = lambda (G R_C C R_B)^T a_C, B eps_P = lambda_rot (...)^T eps_C.
 * The "continuous" kinematic mode (ideal, continuous exact measurement) is not a controller:
 * the simulation prescribes the SAS pose from the true platform state (src/sim/sim.c).
 * Each law reads its parameters from the model it was made for (fss_builtin_ctx.m, its design
 * model), not from the model of the simulation that runs it. */
#include <string.h>

#include "control/ctrl_ops.h"
#include "fss/control.h"
#include "fss/model.h"
#include "math/rotation.h"
#include "plant/compensation.h"

/* A fresh run: the memory cleared, the law (kind, design model) kept. */
static void builtin_init(void *ctx, const fss_model *m)
{
    fss_builtin_ctx *c = ctx;
    (void)m;
    const fss_model *d = c->m;
    int kind = c->kind;
    memset(c, 0, sizeof *c);
    c->m = d;
    c->kind = kind;
}

static void none_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)ctx;
    (void)m;
    (void)meas;
    memset(cmd, 0, sizeof *cmd);
}

/* Sect. 8.2: acceleration feedback, rotated from the global frame into {B}. */
static void dynamic_update(void *ctx, const fss_model *sim_model, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)sim_model;
    const fss_model *m = ((const fss_builtin_ctx *)ctx)->m; /* the design model */
    if (!meas->accel_new) return; /* hold the last command */
    m3 RGB;
    if (m->def.control.frame == FSS_FRAME_NOMINAL) {
        /* the platform at its nominal orientation, the rotator at its actual angles (encoders):
         * G R_C(nominal) C R_B(thA, thB), Eq. (18) */
        m3 RCB = m3_mul(m3_rot_y(meas->thB_rad), m3_rot_x(meas->thA_rad));
        RGB = m3_mul(rot_exp(v3_load(m->def.cable.nominal_rotation_rad)), RCB);
        if (meas->ref_active) RGB = m3_mul(rot_exp(v3_load(meas->ref_phi_rad)), RGB); /* tracking: the planned tilt */
    } else {
        RGB = m3_load(meas->R_GB);
    }
    double s6[6];
    memcpy(s6, meas->accel_mps2, 3 * sizeof(double));
    memcpy(s6 + 3, meas->accel_radps2, 3 * sizeof(double));
    if (m->def.sensors.accel_specific_force) {
        /* a specific force f = R_GC^T (a - g) in {C}: a = R_GC f + g with the law's rotation, R_GC =
         * R_GB C R_B^T (the tilt's gravity leaks in as g x tilt) */
        m3 RCB = m3_mul(m3_rot_y(meas->thB_rad), m3_rot_x(meas->thA_rad));
        v3 a = v3_add(m3_mulv(m3_mul(RGB, m3_transpose(RCB)), v3_load(s6)), v3_load(m->def.gravity_mps2));
        v3_store(a, s6);
    }
    if (m->def.control.delay_compensation == FSS_DELAY_EXTRAPOLATE) {
        /* the sample stands for the acceleration d before now (the averaging's centre, T/2, plus the
         * hold's mean lag, T/2; instant: the hold's only): extrapolate the last two samples by d */
        fss_builtin_ctx *c = ctx;
        double f = m->def.sensors.accel_sampling == FSS_ACCEL_INSTANT ? 0.5 : 1.0;
        for (int i = 0; i < 6; i++) {
            double v = s6[i];
            s6[i] = v + f * (v - c->a_prev[i]);
            c->a_prev[i] = v;
        }
    }
    if (meas->ref_active) /* tracking: the plan's own acceleration is not a vibration (feedforward) */
        for (int i = 0; i < 3; i++) {
            s6[i] -= meas->ref_a_mps2[i];
            s6[3 + i] -= meas->ref_e_radps2[i];
        }
    v3 a = m3_tmulv(RGB, v3_load(s6));
    v3 e = m3_tmulv(RGB, v3_load(s6 + 3));
    v3_store(v3_scale(a, m->def.control.gain), cmd->a_mps2);
    v3_store(v3_scale(e, m->def.control.gain_rot), cmd->e_radps2);
}

/* Sect. 8.1: constant acceleration that reaches the compensating pose at the end of the next
 * cycle T from the SAS's present position and velocity: p* = p + v T + a T^2 / 2. */
static void kinematic_update(void *ctx, const fss_model *sim_model, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)sim_model;
    fss_builtin_ctx *c = ctx;
    const fss_model *m = c->m; /* the design model */
    int rest = m->def.control.kinematic_mode == FSS_KIN_REST;
    if (rest && c->phase && meas->t_s + 1e-9 >= c->t_switch_s) { /* second half-cycle */
        memcpy(cmd->a_mps2, c->a2_mps2, sizeof c->a2_mps2);
        memcpy(cmd->e_radps2, c->e2_radps2, sizeof c->e2_radps2);
        c->phase = 0;
    }
    if (!meas->pose_new) return;
    double T = 1.0 / m->def.sensors.pose_rate_hz;
    double p_star[3], rho_star[3];
    if (meas->ref_active) /* tracking: the measured deviation applied to the planned pose now (feedforward) */
        fss_compensation_pose_ref(m, meas->thA_rad, meas->thB_rad, meas->ref_offset_m, meas->ref_phi_rad, meas->pose_t_m,
                                  meas->pose_phi_rad, p_star, rho_star);
    else
        fss_compensation_pose(m, meas->thA_rad, meas->thB_rad, meas->pose_t_m, meas->pose_phi_rad, p_star, rho_star);
    v3 p = v3_load(meas->sas_t_m), v = v3_load(meas->sas_v_mps);
    v3 r = v3_load(meas->sas_rho_rad), w = v3_load(meas->sas_w_radps);
    v3 a, e;
    if (rest) {
        /* a1 over [0, T/2], a2 over [T/2, T]: p(T) = p*, p'(T) = 0:
         * a1 = 4 (p* - p - 3 v T / 4) / T^2, a2 = -2 v / T - a1 */
        double k = 4.0 / (T * T);
        a = v3_scale(v3_sub(v3_sub(v3_load(p_star), p), v3_scale(v, 0.75 * T)), k);
        e = v3_scale(v3_sub(v3_sub(v3_load(rho_star), r), v3_scale(w, 0.75 * T)), k);
        v3_store(v3_sub(v3_scale(v, -2.0 / T), a), c->a2_mps2);
        v3_store(v3_sub(v3_scale(w, -2.0 / T), e), c->e2_radps2);
        c->t_switch_s = meas->t_s + 0.5 * T;
        c->phase = 1;
    } else {
        /* p* = p + v T + a T^2 / 2 */
        double k = 2.0 / (T * T);
        a = v3_scale(v3_sub(v3_sub(v3_load(p_star), p), v3_scale(v, T)), k);
        /* orientation: the same profile on the rotation-vector offset (small angles: rho' ~ w) */
        e = v3_scale(v3_sub(v3_sub(v3_load(rho_star), r), v3_scale(w, T)), k);
    }
    v3_store(a, cmd->a_mps2);
    v3_store(e, cmd->e_radps2);
}

const char *fss_control_name(int kind)
{
    static const char *const names[] = {"none", "kinematic", "dynamic", "user", "lqg", "robust"};
    return kind >= 0 && kind < 6 ? names[kind] : "unknown";
}

/* The law's memory for the loop analyses (fss/control.h): the previous accelerometer sample of the
 * delay compensation (the kinematic law's second half-cycle is set and spent within one pose period,
 * so it carries nothing from one period to the next). */
static int builtin_state_size(const void *ctx)
{
    (void)ctx;
    return 6;
}

static void builtin_get_state(const void *ctx, double *x) { memcpy(x, ((const fss_builtin_ctx *)ctx)->a_prev, 6 * sizeof *x); }

static void builtin_set_state(void *ctx, const double *x) { memcpy(((fss_builtin_ctx *)ctx)->a_prev, x, 6 * sizeof *x); }

int fss_controller_has_state(const fss_controller *c)
{
    return c && c->state_size && c->get_state && c->set_state;
}

fss_controller fss_builtin_controller(const fss_model *m, fss_builtin_ctx *ctx)
{
    fss_controller c;
    memset(&c, 0, sizeof c);
    memset(ctx, 0, sizeof *ctx);
    c.ctx = ctx;
    c.init = builtin_init;
    c.state_size = builtin_state_size;
    c.get_state = builtin_get_state;
    c.set_state = builtin_set_state;
    ctx->m = m;
    ctx->kind = FSS_CONTROL_NONE;
    switch (m->def.control.kind) {
    case FSS_CONTROL_DYNAMIC:
        c.name = "dynamic";
        c.update = dynamic_update;
        ctx->kind = FSS_CONTROL_DYNAMIC;
        break;
    case FSS_CONTROL_KINEMATIC:
        c.name = "kinematic";
        c.update = kinematic_update;
        ctx->kind = FSS_CONTROL_KINEMATIC;
        break;
    default:
        c.name = "none";
        c.update = none_update;
        break;
    }
    return c;
}

int fss_builtin_kind(const fss_controller *c)
{
    if (!c || c->init != builtin_init || !c->ctx) return -1;
    if (c->update != none_update && c->update != kinematic_update && c->update != dynamic_update) return -1;
    return ((const fss_builtin_ctx *)c->ctx)->kind;
}

void ctrl_object_init(void *ctx, const fss_model *m)
{
    const ctrl_object *o = ctx;
    if (o->ops->init) o->ops->init(ctx, m);
}
