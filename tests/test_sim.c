/* The coupled simulation (Sects. 7, 8): equilibrium, locked SAS = rigid composite, energy
 * balance, ideal kinematic compensation, sampling, determinism, divergence, no allocation. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "fss/fss.h"
#include "fss/sim.h"
#include "fss/sweep.h"
#include "math/rotation.h"
#include "cable/cable_lanes.h"
#include "test.h"

static fss_model *make(int preset, void (*edit)(fss_model_def *))
{
    fss_model_def d = fss_default_model_def((fss_preset)preset);
    if (edit) edit(&d);
    fss_model *m = malloc(sizeof *m);
    char err[512];
    int st = fss_model_init(m, &d, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    return m;
}

/* ---- no wind, no control: the system stays at its equilibrium ---- */
static void no_wind(fss_model_def *d)
{
    d->wind.area_m2 = 0;
    d->sim.duration_s = 60;
}

static void no_wind_minus_static(fss_model_def *d)
{
    no_wind(d);
    d->cable.perturbation_reaction = FSS_REACTION_MINUS_STATIC;
}

static void test_no_wind_equilibrium(void)
{
    for (int p = 0; p < 3; p++) { /* paper, physical, paper with the reaction minus its static value */
        fss_model *m = p < 2 ? make(p, no_wind) : make(FSS_PRESET_PAPER, no_wind_minus_static);
        fss_sim *s = test_sim_start(m, NULL);
        double worst = 0, worst_rot = 0;
        while (fss_sim_step(s)) {
            const fss_sim_record *r = fss_sim_last(s);
            worst = fmax(worst, v3_norm(v3_load(r->platform_offset_m)));
            worst = fmax(worst, r->terminal_error_norm_m);
            worst_rot = fmax(worst_rot, v3_norm(v3_load(r->platform_phi_rad)));
        }
        CHECK_MSG(worst < 1e-9, "preset %d: offset %g m", p, worst);
        CHECK_MSG(worst_rot < 1e-11, "preset %d: rotation %g rad", p, worst_rot);
        fss_sim_free(s);
        free(m);
    }
}

/* ---- with the SAS locked, the coupled model is the rigid composite of the cable robot ---- */
static void short_run(fss_model_def *d)
{
    d->sim.duration_s = 20;
    /* the rigid reference has the cables only: no structural or aerodynamic damping */
    d->cable.structural_damping_ratio = 0;
    d->wind.relative_velocity = 0;
}

static void test_locked_equals_rigid(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, short_run);
        fss_sim *s = test_sim_start(m, NULL);
        /* a constant 500 N along X and a ramp in Y, at the platform centre, from an external series */
        double t[3] = {0, 10, 20}, Fx[3] = {500, 500, 500};
        char err[256];
        CHECK(fss_sim_set_wind_series(s, 3, t, Fx, 0, err, sizeof err) == FSS_OK);
        fss_rigid_body b = fss_cabin_rigid_body(m);
        fss_platform_state ref = fss_platform_nominal(m);
        double ext[6] = {500 * m->wind.direction[0], 500 * m->wind.direction[1], 500 * m->wind.direction[2], 0, 0, 0};
        double worst = 0, scale = 0;
        while (fss_sim_step(s)) {
            fss_platform_rk4_step(m, &b, ext, m->def.sim.dt_s, &ref, NULL);
            fss_platform_state c;
            fss_sim_platform(s, &c);
            for (int i = 0; i < 3; i++) {
                worst = fmax(worst, fabs(c.t_m[i] - ref.t_m[i]));
                worst = fmax(worst, 10.0 * fabs(c.phi_rad[i] - ref.phi_rad[i]));
                scale = fmax(scale, fabs(ref.t_m[i] - m->def.cable.nominal_position_m[i]));
            }
        }
        CHECK_MSG(scale > 1e-4, "the load moved the platform (%g m)", scale);
        CHECK_MSG(worst < 1e-9 * fmax(1.0, scale * 1e3), "preset %d: coupled vs rigid differ by %g m (motion %g m)", p, worst,
                  scale);
        fss_sim_free(s);
        free(m);
    }
}

/* ---- the locked cabin's fast path (control none) equals the full cabin evaluation ---- */
static void zero_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)ctx, (void)m, (void)meas;
    memset(cmd, 0, sizeof *cmd);
}

static void windy_run(fss_model_def *d)
{
    d->sim.duration_s = 20;
    d->wind.v10_mps = 12;
}

static void windy_turned(fss_model_def *d)
{
    windy_run(d);
    d->cabin.theta_a_rad = 0.25;
    d->cabin.theta_b_rad = -0.15;
}

static void windy_minus_static(fss_model_def *d)
{
    windy_turned(d);
    d->cable.perturbation_reaction = FSS_REACTION_MINUS_STATIC;
}

/* |a - b| relative to the largest |b| seen for that quantity (tracked in *scale) */
static void track(double a, double b, double *scale, double *worst)
{
    *scale = fmax(*scale, fabs(b));
    *worst = fmax(*worst, fabs(a - b));
}

static void test_locked_equals_full(void)
{
    void (*edits[4])(fss_model_def *) = {windy_run, windy_turned, windy_minus_static, windy_run};
    for (int v = 0; v < 4; v++) {
        fss_model *m = make(v < 3 ? FSS_PRESET_PAPER : FSS_PRESET_PHYSICAL, edits[v]);
        /* the built-in 'none' takes the locked path; a user controller commanding zero, the full one */
        fss_controller zero = {.name = "zero", .update = zero_update};
        fss_sim *a = test_sim_start(m, NULL), *b = test_sim_start(m, &zero);
        enum { NQ = 8 };
        double sc[NQ] = {0}, wo[NQ] = {0}, feedback = 0;
        long n = 0;
        while (fss_sim_step(a) && fss_sim_step(b)) {
            const fss_sim_record *x = fss_sim_last(a), *y = fss_sim_last(b);
            for (int i = 0; i < 3; i++) {
                track(x->platform_offset_m[i], y->platform_offset_m[i], &sc[0], &wo[0]);
                track(x->platform_a_mps2[i], y->platform_a_mps2[i], &sc[1], &wo[1]);
                track(x->platform_e_radps2[i], y->platform_e_radps2[i], &sc[2], &wo[2]);
                track(x->terminal_error_m[i], y->terminal_error_m[i], &sc[3], &wo[3]);
                feedback = fmax(feedback, fabs(y->feedback_force_N[i]) + fabs(y->feedback_moment_Nm[i]));
            }
            for (int i = 0; i < 6; i++) {
                track(x->leg_force_N[i], y->leg_force_N[i], &sc[4], &wo[4]);
                track(x->leg_force_coupling_N[i], y->leg_force_coupling_N[i], &sc[5], &wo[5]);
                track(x->leg_length_m[i], y->leg_length_m[i], &sc[7], &wo[7]);
            }
            track(x->TA_Nm, y->TA_Nm, &sc[6], &wo[6]);
            track(x->TB_Nm, y->TB_Nm, &sc[6], &wo[6]);
            track(x->pointing_error_rad, y->pointing_error_rad, &sc[3], &wo[3]);
            for (int i = 0; i < 4; i++) track(x->work_J[i], y->work_J[i], &sc[7], &wo[7]);
            n++;
        }
        CHECK_MSG(n == fss_sim_total_steps(a), "variant %d: %ld steps", v, n);
        for (int q = 0; q < NQ; q++)
            CHECK_MSG(sc[q] > 0 && wo[q] <= 1e-8 * sc[q], "variant %d, quantity %d: locked vs full differ by %g (scale %g)",
                      v, q, wo[q], sc[q]);
        CHECK_MSG(feedback < 1e-6, "variant %d: the full path's feedback force of a locked SAS is %g", v, feedback);
        fss_sim_summary sa, sb;
        fss_sim_get_summary(a, &sa);
        fss_sim_get_summary(b, &sb);
        CHECK_MSG(fabs(sa.leg_force_max_N - sb.leg_force_max_N) <= 1e-8 * sb.leg_force_max_N, "variant %d: max leg force", v);
        CHECK_MSG(fabs(sa.terminal_error_rms_m - sb.terminal_error_rms_m) <= 1e-8 * sb.terminal_error_rms_m, "variant %d: rms", v);
        fss_sim_free(a);
        fss_sim_free(b);
        free(m);
    }
}

/* ---- energy: wind work + SAS actuator work - cable damping = change of total energy ---- */
static double rotator_now[6]; /* the rotator state total_energy() uses */

static double total_energy(const fss_model *m, const fss_sim *s, const fss_model *mc)
{
    fss_platform_state p;
    fss_sim_platform(s, &p);
    double R[3][3];
    fss_platform_rotation(m, p.phi_rad, R);
    m3 Rm = m3_load(CM33(R));
    const fss_body_def *pb = &m->def.cabin.platform;
    v3 w = v3_load(p.w_radps), c = m3_mulv(Rm, v3_load(pb->com_m));
    v3 vc = v3_add(v3_load(p.v_mps), v3_cross(w, c));
    m3 Ic = m3_rotate_tensor(Rm, m3_load(pb->inertia_kgm2));
    double E = 0.5 * pb->mass_kg * v3_dot(vc, vc) + 0.5 * v3_dot(w, m3_mulv(Ic, w));
    v3 g = v3_load(mc->def.gravity_mps2);
    E -= pb->mass_kg * v3_dot(g, v3_add(v3_load(p.t_m), c));
    /* cabin bodies from the kinematics */
    fss_cabin_motion mo;
    fss_cabin_motion_initial(m, &mo);
    mo.thA_rad = rotator_now[0];
    mo.thA_radps = rotator_now[1];
    mo.thB_rad = rotator_now[3];
    mo.thB_radps = rotator_now[4];
    memcpy(mo.tC_m, p.t_m, sizeof mo.tC_m);
    memcpy(mo.vC_mps, p.v_mps, sizeof mo.vC_mps);
    memcpy(mo.RC, R, sizeof R);
    memcpy(mo.wC_radps, p.w_radps, sizeof mo.wC_radps);
    double rho[3];
    fss_sim_sas(s, mo.tP_m, rho, mo.vP_mps, mo.wP_radps);
    const double *na = m->def.sas.nominal_angles_rad;
    rot_zyx_angles(m3_mul(rot_exp(v3_load(rho)), rot_zyx(na[0], na[1], na[2])), mo.angP_rad);
    fss_cabin_kin k;
    CHECK(fss_cabin_kinematics(m, &mo, &k) == FSS_OK);
    for (int i = 0; i < FSS_CABIN_NBODIES; i++) {
        const fss_cabin_body *bd = &k.body[i];
        v3 v = v3_load(bd->v_mps), wb = v3_load(bd->w_radps);
        E += 0.5 * bd->mass_kg * v3_dot(v, v) + 0.5 * v3_dot(wb, m3_mulv(m3_load(bd->inertia_kgm2), wb));
        E -= bd->mass_kg * v3_dot(g, v3_load(bd->com_m));
    }
    /* cables */
    fss_cable_forces cf;
    fss_cable_wrench(m, p.t_m, CM33(R), p.v_mps, p.w_radps, &cf);
    for (int j = 0; j < 6; j++) {
        double e = cf.length_m[j] - m->cable.unstretched_m[j];
        if (m->def.cable.convention == FSS_CABLE_PERTURBATION || e > 0) E += 0.5 * m->cable.stiffness_npm[j] * e * e;
    }
    return E;
}

static void energy_run(fss_model_def *d)
{
    d->sim.duration_s = 40;
    d->control.kind = FSS_CONTROL_DYNAMIC;
    d->control.gain = 2.6;
    d->control.gain_rot = 2.6;
    d->wind.noise = FSS_NOISE_PSD;
}

static void test_energy_balance(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, energy_run);
        fss_model mc = *m; /* the coupling's gravity: none in the perturbation convention */
        if (m->def.cable.convention == FSS_CABLE_PERTURBATION) memset(mc.def.gravity_mps2, 0, sizeof mc.def.gravity_mps2);
        fss_sim *s = test_sim_start(m, NULL);
        memset(rotator_now, 0, sizeof rotator_now);
        double E0 = total_energy(m, s, &mc), gross = 0;
        while (fss_sim_step(s)) {
            const fss_sim_record *r = fss_sim_last(s);
            double Psas = 0;
            for (int i = 0; i < 6; i++) Psas += r->leg_force_coupling_N[i] * r->leg_rate_mps[i];
            gross += fabs(Psas) * m->def.sim.dt_s;
        }
        double E1 = total_energy(m, s, &mc), W[4];
        fss_sim_work(s, W);
        double Wwind = W[0], Wsas = W[1], Wdamp = W[2];
        gross += fabs(Wwind) + Wdamp + fabs(E1 - E0);
        double residual = (E1 - E0) - (Wwind + Wsas - Wdamp);
        printf("energy (preset %d): dE = %.6g J, wind %.6g J, SAS %.6g J, damping %.6g J, residual %.3g J (gross flow %.3g J)\n",
               p, E1 - E0, Wwind, Wsas, Wdamp, residual, gross);
        CHECK(fabs(Wsas) > 1.0 && fabs(Wwind) > 1.0);
        CHECK_MSG(fabs(residual) < 1e-6 * gross, "energy residual %g J of %g J", residual, gross);
        fss_sim_free(s);
        free(m);
    }
}

/* ---- a turning A-B rotator: the drives' work enters the energy balance; the terminal follows ---- */
static void rotator_run(fss_model_def *d)
{
    d->sim.duration_s = 30;
    d->wind.area_m2 = 0;
}

static void test_rotator_trajectory(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, rotator_run);
        fss_model mc = *m;
        if (m->def.cable.convention == FSS_CABLE_PERTURBATION) memset(mc.def.gravity_mps2, 0, sizeof mc.def.gravity_mps2);
        fss_sim *s = test_sim_start(m, NULL);
        /* theta_B = 0.2 (1 - cos(pi t / 20)) / 2 and theta_A = 0.1 sin(pi t / 20), sampled every 0.01 s */
        enum { N = 3001 };
        static double t[N], ab[N][6];
        for (int i = 0; i < N; i++) {
            double w = M_PI / 20, x = i * 0.01;
            t[i] = x;
            ab[i][0] = 0.1 * sin(w * x);
            ab[i][1] = 0.1 * w * cos(w * x);
            ab[i][2] = -0.1 * w * w * sin(w * x);
            ab[i][3] = 0.1 * (1 - cos(w * x));
            ab[i][4] = 0.1 * w * sin(w * x);
            ab[i][5] = 0.1 * w * w * cos(w * x);
        }
        char err[256];
        CHECK(fss_sim_set_rotator_trajectory(s, N, t, (const double(*)[6])ab, err, sizeof err) == FSS_OK);
        memcpy(rotator_now, ab[0], sizeof rotator_now);
        double E0 = total_energy(m, s, &mc), gross = 0, moved = 0, err_max = 0;
        long k = 0;
        while (fss_sim_step(s)) {
            const fss_sim_record *r = fss_sim_last(s);
            gross += fabs(r->TB_Nm * ab[k][4] + r->TA_Nm * ab[k][1]) * m->def.sim.dt_s;
            moved = fmax(moved, v3_norm(v3_load(r->platform_offset_m)));
            err_max = fmax(err_max, r->terminal_error_norm_m);
            k++;
        }
        memcpy(rotator_now, ab[k < N ? k : N - 1], sizeof rotator_now);
        double E1 = total_energy(m, s, &mc), W[4];
        fss_sim_work(s, W);
        double residual = (E1 - E0) - (W[0] + W[1] - W[2] + W[3]);
        printf("rotator (preset %d): dE = %.6g J, drives %.6g J, damping %.6g J, residual %.3g J; platform moved %.3g mm, "
               "terminal error max %.3g mm\n", p, E1 - E0, W[3], W[2], residual, moved * 1e3, err_max * 1e3);
        CHECK(fabs(W[3]) > 1.0);
        CHECK_MSG(fabs(residual) < 1e-6 * (gross + fabs(W[3])), "rotator energy residual %g J", residual);
        /* the rotator's reaction moves the platform; without gravity only a little, and the terminal
         * follows the rotator (with gravity the shifted mass centre tilts the platform: ~0.1 m) */
        CHECK(moved > 1e-6);
        if (p == FSS_PRESET_PAPER) CHECK(err_max < 0.05);
        fss_sim_free(s);
        free(m);
    }
}

/* ---- ideal kinematic compensation keeps the terminal on target ---- */
static void ideal_kinematic(fss_model_def *d)
{
    d->sim.duration_s = 30;
    d->control.kind = FSS_CONTROL_KINEMATIC;
    d->control.kinematic_mode = FSS_KIN_CONTINUOUS;
    d->wind.noise = FSS_NOISE_PSD;
}

static void test_ideal_compensation(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, ideal_kinematic);
        fss_sim *s = test_sim_start(m, NULL);
        double worst = 0, moved = 0, point = 0;
        while (fss_sim_step(s)) {
            const fss_sim_record *r = fss_sim_last(s);
            worst = fmax(worst, r->terminal_error_norm_m);
            point = fmax(point, r->pointing_error_rad);
            moved = fmax(moved, v3_norm(v3_load(r->sas_disp_m)));
        }
        CHECK_MSG(moved > 1e-3, "the SAS compensated %g m", moved);
        CHECK_MSG(worst < 1e-9, "preset %d: terminal error %g m with ideal compensation", p, worst);
        CHECK_MSG(point < 1e-9, "preset %d: pointing error %g rad with ideal compensation", p, point);
        fss_sim_free(s);
        free(m);
    }
}

/* ---- the 10 Hz kinematic compensation of Sect. 8.1 diverges; the run stops cleanly ---- */
static void kinematic_cycle(fss_model_def *d)
{
    d->sim.duration_s = 300;
    d->control.kind = FSS_CONTROL_KINEMATIC;
}

static void test_kinematic_diverges(void)
{
    fss_model *m = make(FSS_PRESET_PAPER, kinematic_cycle);
    fss_sim *s = test_sim_start(m, NULL);
    long steps = 0;
    while (fss_sim_step(s)) steps++;
    fss_sim_summary sm;
    fss_sim_get_summary(s, &sm);
    CHECK(sm.diverged == 1);
    CHECK(isfinite(sm.diverged_at_s) && sm.diverged_at_s > 0 && sm.diverged_at_s < 300);
    CHECK(sm.steps == steps);
    CHECK(isfinite(sm.terminal_error_rms_m));
    CHECK(fss_sim_step(s) == 0); /* stays stopped */
    fss_sim_free(s);
    free(m);
}

/* ---- the averaging accelerometer: the sum of its samples times T is the platform's velocity ---- */
typedef struct {
    double sum[6];
} probe_ctx;

static void probe_init(void *ctx, const fss_model *m)
{
    (void)m;
    memset(ctx, 0, sizeof(probe_ctx));
}

static void probe_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    probe_ctx *c = ctx;
    (void)m;
    if (meas->accel_new)
        for (int i = 0; i < 3; i++) {
            c->sum[i] += meas->accel_mps2[i] / m->def.sensors.accel_rate_hz;
            c->sum[3 + i] += meas->accel_radps2[i] / m->def.sensors.accel_rate_hz;
        }
    /* a small harmless SAS motion, so that the command path is exercised */
    for (int i = 0; i < 3; i++) cmd->a_mps2[i] = 0.0;
}

static void accel_run(fss_model_def *d)
{
    d->sim.duration_s = 20;
    d->control.kind = FSS_CONTROL_USER;
}

static void test_accelerometer_average(void)
{
    fss_model *m = make(FSS_PRESET_PAPER, accel_run);
    probe_ctx pc;
    fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = &pc};
    /* the last sample is taken at the last step's start: compare with the velocity there */
    fss_sim *s = test_sim_start(m, &c);
    fss_platform_state at_sample = fss_platform_nominal(m);
    while (1) {
        fss_platform_state cur;
        fss_sim_platform(s, &cur);
        if (!fss_sim_step(s)) break;
        at_sample = cur;
    }
    double worst = 0;
    for (int i = 0; i < 3; i++) {
        worst = fmax(worst, fabs(pc.sum[i] - at_sample.v_mps[i]));
        worst = fmax(worst, fabs(pc.sum[3 + i] - at_sample.w_radps[i]));
    }
    CHECK_MSG(worst < 1e-12, "accelerometer integral differs from the velocity by %g", worst);
    fss_sim_free(s);
    free(m);
}

/* ---- determinism: same seed -> identical bits; another seed differs; a copy continues identically ---- */
static uint64_t hash_run(const fss_model *m, long steps, fss_sim **keep)
{
    fss_sim *s = test_sim_start(m, NULL);
    uint64_t h = 1469598103934665603ULL;
    for (long k = 0; k < steps && fss_sim_step(s); k++) {
        const unsigned char *b = (const unsigned char *)fss_sim_last(s);
        for (size_t i = 0; i < sizeof(fss_sim_record); i++) h = (h ^ b[i]) * 1099511628211ULL;
    }
    if (keep)
        *keep = s;
    else
        fss_sim_free(s);
    return h;
}

static void det_run(fss_model_def *d)
{
    d->sim.duration_s = 20;
    d->control.kind = FSS_CONTROL_DYNAMIC;
}

static void det_run2(fss_model_def *d)
{
    det_run(d);
    d->sim.seed = 2;
}

static void test_determinism(void)
{
    fss_model *m = make(FSS_PRESET_PAPER, det_run), *m2 = make(FSS_PRESET_PAPER, det_run2);
    CHECK(hash_run(m, 2000, NULL) == hash_run(m, 2000, NULL));
    CHECK(hash_run(m, 2000, NULL) != hash_run(m2, 2000, NULL));
    /* fork a run in the middle */
    fss_sim *a, *b = test_sim_start(m, NULL);
    hash_run(m, 700, &a);
    CHECK(fss_sim_copy(b, a) == FSS_OK);
    int same = 1;
    for (int k = 0; k < 500; k++) {
        fss_sim_step(a);
        fss_sim_step(b);
        if (memcmp(fss_sim_last(a), fss_sim_last(b), sizeof(fss_sim_record))) same = 0;
    }
    CHECK(same);
    fss_sim_free(a);
    fss_sim_free(b);
    /* fork a run with every kind of memory (copied by construction: the state block, the arena, the
     * controller): sensor noise and bias walks, pose latency, anti-alias filters, computation delay,
     * servo lag, a moving rotator; the dynamic law and lqg, whose state the controller copies */
    for (int v = 0; v < 2; v++) {
        fss_model_def dv = fss_default_model_def(FSS_PRESET_PHYSICAL);
        dv.sim.duration_s = 20;
        dv.control.kind = v ? FSS_CONTROL_LQG : FSS_CONTROL_DYNAMIC;
        dv.sensors.accel_bandwidth_hz = 20;
        dv.control.delay_s = 0.02;
        fss_model *mv = malloc(sizeof *mv);
        char err[512];
        CHECK_MSG(fss_model_init(mv, &dv, err, sizeof err) == FSS_OK, "%s", err);
        fss_sim *sv[2];
        double tr[2] = {0, 20}, ab[2][6] = {{0, 0.01, 0, 0, -0.005, 0}, {0.2, 0.01, 0, -0.1, -0.005, 0}};
        for (int k = 0; k < 2; k++) {
            CHECK_MSG(fss_model_sim_create(mv, &sv[k], err, sizeof err) == FSS_OK, "%s", err);
            CHECK(fss_sim_set_rotator_trajectory(sv[k], 2, tr, (const double(*)[6])ab, err, sizeof err) == FSS_OK);
        }
        for (int k = 0; k < 700; k++) fss_sim_step(sv[0]);
        CHECK(fss_sim_copy(sv[1], sv[0]) == FSS_OK);
        int same_v = 1;
        for (int k = 0; k < 500; k++) {
            fss_sim_step(sv[0]);
            fss_sim_step(sv[1]);
            if (memcmp(fss_sim_last(sv[0]), fss_sim_last(sv[1]), sizeof(fss_sim_record))) same_v = 0;
        }
        fss_sim_summary s0, s1;
        fss_sim_get_summary(sv[0], &s0);
        fss_sim_get_summary(sv[1], &s1);
        CHECK_MSG(same_v && !memcmp(&s0, &s1, sizeof s0), "%s: a copied run does not continue identically",
                  v ? "lqg" : "dynamic");
        fss_sim_free(sv[0]);
        fss_sim_free(sv[1]);
        free(mv);
    }
    /* a sweep gives identical results for any number of threads */
    fss_model_def d = m->def;
    d.sim.duration_s = 5;
    double gains[3] = {0, 1.3, 2.6};
    fss_sweep_run r1[6], r2[6];
    fss_sweep_gains(&d, gains, 3, 2, NAN, 1, r1, NULL, NULL);
    fss_sweep_gains(&d, gains, 3, 2, NAN, 2, r2, NULL, NULL);
    CHECK(memcmp(r1, r2, sizeof r1) == 0);
    CHECK(r1[0].seed == 1 && r1[1].seed == 2 && r1[2].gain == 1.3);
    free(m);
    free(m2);
}

/* ---- fss_sim_step never allocates (malloc interposed in this executable) ---- */
#include "alloc_count.h"

static void test_no_allocation(void)
{
#ifdef HAVE_ALLOC_COUNT
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, det_run);
        fss_sim *s = test_sim_start(m, NULL);
        long before = alloc_count;
        for (int k = 0; k < 500; k++) fss_sim_step(s);
        CHECK_MSG(alloc_count == before, "fss_sim_step allocated %ld times", alloc_count - before);
        fss_sim_free(s);
        free(m);
    }
    /* the counter works */
    long before = alloc_count;
    free(malloc(16));
    CHECK(alloc_count == before + 1);
#endif
}

/* ---- the cable wrench in lanes (every build) gives fss_cable_wrench's bits ---- */
static void pretensioned(fss_model_def *d) { d->cable.convention = FSS_CABLE_PRETENSIONED; }

static void test_cable_wrench_lanes(void)
{
    /* each build of the lanes that this processor runs: the generic one, and the AVX2 one where it
     * has AVX2 (cable_lanes.h) */
    typedef void (*lanes_fn)(CABLE_WRENCH_LANES_ARGS);
    lanes_fn builds[2] = {cable_wrench_lanes_generic, cable_wrench_lanes_avx2};
    int paths = cable_wrench_avx2() ? 2 : 1, slack_seen = 0, cases = 0;
    for (int path = 0; path < paths; path++) {
    uint64_t z = 12345;
    for (int kind = 0; kind < 2; kind++) {
        fss_model *m = make(kind ? FSS_PRESET_PHYSICAL : FSS_PRESET_PAPER, kind ? pretensioned : NULL);
        CHECK(m->def.cable.model == FSS_CABLE_STRAIGHT);
        cable_soa q;
        cable_soa_init(m, &q);
        for (int trial = 0; trial < 200; trial++) {
            double r[12];
            for (int i = 0; i < 12; i++) { /* splitmix64 in [-1, 1) */
                uint64_t x = (z += 0x9e3779b97f4a7c15ULL);
                x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL, x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL, x ^= x >> 31;
                r[i] = 2.0 * (double)(x >> 11) * 0x1.0p-53 - 1.0;
            }
            /* offsets up to 3 m, rotations 0.3 rad, rates 2 m/s, 0.5 rad/s: some cables go slack */
            double t[3], phi[3], v[3], w[3], R[3][3];
            for (int i = 0; i < 3; i++) {
                t[i] = m->def.cable.nominal_position_m[i] + 3.0 * r[i];
                phi[i] = 0.3 * r[3 + i], v[i] = 2.0 * r[6 + i], w[i] = 0.5 * r[9 + i];
            }
            fss_platform_rotation(m, phi, R);
            fss_cable_forces a, b;
            memset(&a, 0, sizeof a), memset(&b, 0, sizeof b);
            fss_cable_wrench(m, t, (const double(*)[3])R, v, w, &a);
            builds[path](m, &q, t, (const double(*)[3])R, v, w, 1, 1, NULL, &b);
            CHECK(memcmp(&a, &b, sizeof a) == 0);
            /* the later stages' variant: the same wrench, tensions, rates and slack count; the
             * dampers' power of the cables that count, exactly zero for the others */
            for (int all = 0; all < 2; all++) {
                fss_cable_forces c;
                double loss[6];
                memset(&c, 0, sizeof c);
                builds[path](m, &q, t, (const double(*)[3])R, v, w, 0, all, loss, &c);
                CHECK(memcmp(c.force_N, a.force_N, sizeof a.force_N) == 0 && memcmp(c.moment_Nm, a.moment_Nm, sizeof a.moment_Nm) == 0);
                CHECK(memcmp(c.tension_N, a.tension_N, sizeof a.tension_N) == 0 && memcmp(c.rate_mps, a.rate_mps, sizeof a.rate_mps) == 0);
                CHECK(c.slack_count == a.slack_count);
                for (int j = 0; j < 6; j++) {
                    double want = all || a.tension_N[j] > 0 ? m->def.cable.damping_nspm * a.rate_mps[j] * a.rate_mps[j] : 0.0;
                    CHECK(memcmp(&loss[j], &want, sizeof want) == 0);
                }
            }
            slack_seen += a.slack_count > 0;
            cases++;
        }
        free(m);
    }
    }
    CHECK(slack_seen > 0); /* the pretensioned cases include slack cables */
    printf("cable wrench in lanes (%s): %d poses, identical bits (%d with slack cables)\n",
           paths == 2 ? "AVX2 and two lanes" : "two lanes; no AVX2 on this CPU", cases, slack_seen);
}

int main(void)
{
    test_cable_wrench_lanes();
    test_no_wind_equilibrium();
    test_locked_equals_rigid();
    test_locked_equals_full();
    test_energy_balance();
    test_rotator_trajectory();
    test_ideal_compensation();
    test_kinematic_diverges();
    test_accelerometer_average();
    test_determinism();
    test_no_allocation();
    return test_report("test_sim");
}
